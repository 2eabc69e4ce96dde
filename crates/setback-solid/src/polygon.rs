//! Geometry of one planar polygon given by its corners: Newell normal,
//! planarity, projection to the plane, self-intersection and triangulation.

use glam::{DVec2, DVec3};

/// Newell's vector of a closed polygon: its direction is the normal by the
/// right-hand rule and its length twice the area (exact for planar polygons).
pub(crate) fn newell(points: &[DVec3]) -> DVec3 {
    let Some(&origin) = points.first() else {
        return DVec3::ZERO;
    };
    // Relative to a corner, for precision far from the origin.
    let mut n = DVec3::ZERO;
    for (i, &p) in points.iter().enumerate() {
        let q = points[(i + 1) % points.len()];
        n += (p - origin).cross(q - origin);
    }
    n
}

/// Largest distance of a corner from the plane with unit normal `normal`
/// through the corners' centroid, and which corner it is.
pub(crate) fn planarity_deviation(points: &[DVec3], normal: DVec3) -> (f64, usize) {
    let centroid = points.iter().sum::<DVec3>() / points.len().max(1) as f64;
    points
        .iter()
        .enumerate()
        .map(|(i, &p)| (normal.dot(p - centroid).abs(), i))
        .fold((0.0, 0), |best, d| if d.0 > best.0 { d } else { best })
}

/// Unit vectors `(u, v)` with `u × v = normal` (for a unit `normal`).
pub(crate) fn plane_basis(normal: DVec3) -> (DVec3, DVec3) {
    let u = normal.any_orthonormal_vector();
    (u, normal.cross(u))
}

/// The points in plane coordinates; counter-clockwise about `normal` stays
/// counter-clockwise.
pub(crate) fn project(points: &[DVec3], normal: DVec3) -> Vec<DVec2> {
    let (u, v) = plane_basis(normal);
    let origin = points.first().copied().unwrap_or(DVec3::ZERO);
    points
        .iter()
        .map(|&p| DVec2::new(u.dot(p - origin), v.dot(p - origin)))
        .collect()
}

/// The first pair of edges `(i, j)`, `i < j`, of the closed outline that
/// cross, touch or overlap, with distances up to `tol` counting as touching.
/// Edge `i` runs from corner `i` to corner `i + 1`. Neighbouring edges only
/// count when they fold back onto each other.
pub(crate) fn self_intersection(points: &[DVec2], tol: f64) -> Option<(usize, usize)> {
    let n = points.len();
    let seg = |i: usize| (points[i], points[(i + 1) % n]);
    // Neighbouring edges meet at their shared corner; they overlap only when
    // the corner is a zero-angle spike.
    for i in 0..n {
        let (a, b) = seg(i);
        let c = points[(i + 2) % n];
        let (e, f) = (b - a, c - b);
        if e.perp_dot(f).abs() <= tol * e.length().max(f.length()) && e.dot(f) < 0.0 {
            let j = (i + 1) % n;
            return Some((i.min(j), i.max(j)));
        }
    }
    // Other pairs: only edges whose boxes, widened by `tol`, meet can.
    let boxes: Vec<(DVec2, DVec2)> = (0..n)
        .map(|i| {
            let (a, b) = seg(i);
            (a.min(b) - DVec2::splat(tol), a.max(b) + DVec2::splat(tol))
        })
        .collect();
    let adjacent = |(i, j): (usize, usize)| (i + 1) % n == j || (j + 1) % n == i;
    box_pairs(&boxes)
        .into_iter()
        .filter(|&pair| !adjacent(pair))
        .filter(|&(i, j)| {
            let ((a, b), (c, d)) = (seg(i), seg(j));
            segments_meet(a, b, c, d, tol)
        })
        .min()
}

/// Whether segments `ab` and `cd` share a point, up to distance `tol`.
fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2, tol: f64) -> bool {
    let side = |p: DVec2, q: DVec2, r: DVec2| {
        // Signed distance of r from the line pq (zero within tol).
        let len = (q - p).length();
        let s = (q - p).perp_dot(r - p);
        if s.abs() <= tol * len {
            0
        } else {
            s.signum() as i32
        }
    };
    let (s1, s2) = (side(a, b, c), side(a, b, d));
    let (s3, s4) = (side(c, d, a), side(c, d, b));
    if s1 * s2 < 0 && s3 * s4 < 0 {
        return true; // proper crossing
    }
    // Touching: an endpoint within tol of the other segment.
    point_segment_distance(c, a, b) <= tol
        || point_segment_distance(d, a, b) <= tol
        || point_segment_distance(a, c, d) <= tol
        || point_segment_distance(b, c, d) <= tol
}

fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t).distance(p)
}

/// Splits a simple planar polygon (counter-clockwise about its Newell normal)
/// into triangles of corner indices, by ear clipping: correct for non-convex
/// polygons too. Degenerate input still yields `n - 2` triangles.
pub(crate) fn triangulate(points: &[DVec3]) -> Vec<[usize; 3]> {
    let normal = newell(points).normalize_or_zero();
    let p = project(points, normal);
    let mut left: Vec<usize> = (0..points.len()).collect();
    let mut triangles = Vec::with_capacity(points.len().saturating_sub(2));
    while left.len() > 3 {
        let m = left.len();
        let corner = |k: usize| (left[(k + m - 1) % m], left[k], left[(k + 1) % m]);
        let is_ear = |k: usize| {
            let (a, b, c) = corner(k);
            let convex = (p[b] - p[a]).perp_dot(p[c] - p[b]) > 0.0;
            convex
                && left.iter().all(|&o| {
                    o == a || o == b || o == c || !inside_triangle(p[o], p[a], p[b], p[c])
                })
        };
        // Without an ear (only for degenerate input) cut any corner.
        let k = (0..m).find(|&k| is_ear(k)).unwrap_or(0);
        let (a, b, c) = corner(k);
        triangles.push([a, b, c]);
        left.remove(k);
    }
    if left.len() == 3 {
        triangles.push([left[0], left[1], left[2]]);
    }
    triangles
}

/// Whether `p` lies in the closed counter-clockwise triangle `abc`.
fn inside_triangle(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    (b - a).perp_dot(p - a) >= 0.0
        && (c - b).perp_dot(p - b) >= 0.0
        && (a - c).perp_dot(p - c) >= 0.0
}

/// Whether the closed segments `ab` and `cd` share a point (touching and
/// collinear overlap count), orientation values within `eps` being zero.
fn segments_meet_oriented(a: DVec2, b: DVec2, c: DVec2, d: DVec2, eps: f64) -> bool {
    if a.x.max(b.x) < c.x.min(d.x)
        || c.x.max(d.x) < a.x.min(b.x)
        || a.y.max(b.y) < c.y.min(d.y)
        || c.y.max(d.y) < a.y.min(b.y)
    {
        return false;
    }
    let sign = |x: f64| {
        if x > eps {
            1
        } else if x < -eps {
            -1
        } else {
            0
        }
    };
    let o1 = sign((b - a).perp_dot(c - a));
    let o2 = sign((b - a).perp_dot(d - a));
    let o3 = sign((d - c).perp_dot(a - c));
    let o4 = sign((d - c).perp_dot(b - c));
    // On the segment pq, given collinear: within its extent.
    let within = |p: DVec2, q: DVec2, x: DVec2| (x - p).dot(x - q) <= eps;
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0) {
        return true;
    }
    (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}

/// Checks loops of points in the plane with normal `normal`: the first
/// counter-clockwise about the normal, the rest clockwise, no two segments
/// crossing; `Err((how, near))` otherwise (see [`check_region`]).
#[cfg(test)]
pub(crate) fn check_loops(normal: DVec3, loops: &[Vec<DVec3>]) -> Result<(), (String, DVec3)> {
    check_region(normal, loops, &[]).map_err(|f| (f.how.to_string(), f.near))
}

/// A segment named in a [`RegionFault`]: segment `seg` (from point `seg` to
/// the next) of loop `lp` of the region or of its container.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    /// Of the region checked.
    Region { lp: usize, seg: usize },
    /// Of the container it must lie in.
    Container { lp: usize, seg: usize },
}

/// Why loops are not a valid region: what happens, the two segments
/// involved, and a point near the trouble.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RegionFault {
    pub how: &'static str,
    pub parts: [Part; 2],
    pub near: DVec3,
}

/// Checks that `loops` (points in the plane with normal `normal`; outer loop
/// first) bound a valid region inside `container` (loops of the same kind;
/// none: no container): the outer loop counter-clockwise about the normal
/// and the holes clockwise, no two segments of either crossing or touching,
/// every hole inside the outer loop and outside the other holes, and every
/// loop inside the container. Segments are swept in x, so the cost is about
/// `n log n` for `n` segments that do not overlap much.
pub(crate) fn check_region(
    normal: DVec3,
    loops: &[Vec<DVec3>],
    container: &[Vec<DVec3>],
) -> Result<(), RegionFault> {
    let (e1, e2) = plane_basis(normal);
    let origin = loops
        .first()
        .and_then(|l| l.first())
        .copied()
        .unwrap_or(DVec3::ZERO);
    let to2 = |l: &Vec<DVec3>| -> Vec<DVec2> {
        l.iter()
            .map(|&p| DVec2::new((p - origin).dot(e1), (p - origin).dot(e2)))
            .collect()
    };
    let flat: Vec<Vec<DVec2>> = loops.iter().map(to2).collect();
    let outside: Vec<Vec<DVec2>> = container.iter().map(to2).collect();
    let back = |q: DVec2| origin + e1 * q.x + e2 * q.y;
    let size = flat
        .iter()
        .chain(&outside)
        .flatten()
        .fold(0.0f64, |m, q| m.max(q.abs().max_element()));
    let eps = 1e-12 * size * size;
    let fault = |how, parts: [Part; 2], q: DVec2| RegionFault {
        how,
        parts,
        near: back(q),
    };
    for (i, l) in flat.iter().enumerate() {
        if (i == 0) != (signed_area(l) > 0.0) {
            let far = farthest_segment(l, 0);
            let parts = [
                Part::Region { lp: i, seg: 0 },
                Part::Region { lp: i, seg: far },
            ];
            return Err(fault("turns inside out", parts, l[0]));
        }
    }
    crossings(&flat, &outside, eps).map_err(|[s, t]| {
        let how = match t {
            Part::Container { .. } => "leaves the face",
            Part::Region { .. } => "crosses itself",
        };
        let Part::Region { lp, seg } = s else {
            unreachable!("region first")
        };
        fault(how, [s, t], flat[lp][seg])
    })?;
    // No crossings: one point per loop tells where the whole loop lies.
    let margin = 1e-9 * size;
    let (region, container) = (
        LoopBoxes::new(&flat, margin),
        LoopBoxes::new(&outside, margin),
    );
    for (i, l) in flat.iter().enumerate() {
        if !outside.is_empty() && !container.inside(l[0]) {
            let (lp, seg) = nearest_segment(l[0], &outside);
            let parts = [Part::Region { lp: i, seg: 0 }, Part::Container { lp, seg }];
            return Err(fault("leaves the face", parts, l[0]));
        }
        if i == 0 {
            continue;
        }
        let mut wrong = None;
        if !winds(l[0], &flat[0]) {
            wrong = Some(("has a hole outside its outer boundary", 0));
        } else if let Some(j) = region.winding(l[0]).find(|&j| j != 0 && j != i) {
            wrong = Some(("has holes inside each other", j));
        }
        if let Some((how, j)) = wrong {
            let (_, seg) = nearest_segment(l[0], &flat[j..=j]);
            let parts = [Part::Region { lp: i, seg: 0 }, Part::Region { lp: j, seg }];
            return Err(fault(how, parts, l[0]));
        }
    }
    Ok(())
}

/// The signed area of a closed 2D loop (positive counter-clockwise).
fn signed_area(l: &[DVec2]) -> f64 {
    (0..l.len())
        .map(|k| l[k].perp_dot(l[(k + 1) % l.len()]))
        .sum::<f64>()
        / 2.0
}

/// Closed loops with their boxes in a [`BoxGrid`], for the loops a point
/// is inside: only a loop whose box (widened by a margin far above the
/// rounding of [`winds`]) holds the point can wind around it, as a ray
/// from a point outside a loop's box crosses it an even number of times.
struct LoopBoxes<'a> {
    loops: &'a [Vec<DVec2>],
    boxes: Vec<(DVec2, DVec2)>,
    grid: BoxGrid,
}

impl<'a> LoopBoxes<'a> {
    fn new(loops: &'a [Vec<DVec2>], margin: f64) -> Self {
        let boxes: Vec<(DVec2, DVec2)> = (loops.iter())
            .map(|l| {
                let start = (l.first().copied().unwrap_or_default(), DVec2::ZERO);
                let (lo, hi) = l
                    .iter()
                    .fold((start.0, start.0), |(lo, hi), &p| (lo.min(p), hi.max(p)));
                (lo - DVec2::splat(margin), hi + DVec2::splat(margin))
            })
            .collect();
        let grid = BoxGrid::new(&boxes);
        LoopBoxes { loops, boxes, grid }
    }

    /// The loops that wind around `q` ([`winds`]), in order.
    fn winding(&self, q: DVec2) -> impl Iterator<Item = usize> + '_ {
        let holds = move |&j: &usize| {
            let (lo, hi) = self.boxes[j];
            lo.x <= q.x && q.x <= hi.x && lo.y <= q.y && q.y <= hi.y
        };
        (self.grid.at(q).iter().copied())
            .filter(holds)
            .filter(move |&j| winds(q, &self.loops[j]))
    }

    /// Whether `q` is inside the region the loops bound together (crossing
    /// parity over all of them).
    fn inside(&self, q: DVec2) -> bool {
        self.winding(q).count() % 2 == 1
    }
}

/// Whether a ray from `q` in +x crosses the closed loop `l` an odd number of times.
fn winds(q: DVec2, l: &[DVec2]) -> bool {
    let mut odd = false;
    for k in 0..l.len() {
        let (a, b) = (l[k], l[(k + 1) % l.len()]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if x > q.x {
                odd = !odd;
            }
        }
    }
    odd
}

/// The (loop, segment) of `loops` nearest to `q`.
fn nearest_segment(q: DVec2, loops: &[Vec<DVec2>]) -> (usize, usize) {
    let mut best = (f64::MAX, 0, 0);
    for (lp, l) in loops.iter().enumerate() {
        for k in 0..l.len() {
            let d = point_segment_distance(q, l[k], l[(k + 1) % l.len()]);
            if d < best.0 {
                best = (d, lp, k);
            }
        }
    }
    (best.1, best.2)
}

/// The segment of `l` whose start is farthest from segment `k`'s start.
fn farthest_segment(l: &[DVec2], k: usize) -> usize {
    (0..l.len())
        .max_by(|&i, &j| l[i].distance(l[k]).total_cmp(&l[j].distance(l[k])))
        .unwrap_or(k)
}

/// One segment of [`crossings`], with the part it is.
struct Seg {
    a: DVec2,
    b: DVec2,
    part: Part,
}

/// The segments of the region's loops, then of the container's, sorted by
/// their smallest x (the order that decides which of several meetings
/// [`crossings`] reports).
fn segments(flat: &[Vec<DVec2>], outside: &[Vec<DVec2>]) -> Vec<Seg> {
    let mut segs: Vec<Seg> = Vec::new();
    for (loops, region) in [(flat, true), (outside, false)] {
        for (lp, l) in loops.iter().enumerate() {
            for seg in 0..l.len() {
                let part = if region {
                    Part::Region { lp, seg }
                } else {
                    Part::Container { lp, seg }
                };
                segs.push(Seg {
                    a: l[seg],
                    b: l[(seg + 1) % l.len()],
                    part,
                });
            }
        }
    }
    segs.sort_by(|s, t| s.a.x.min(s.b.x).total_cmp(&t.a.x.min(t.b.x)));
    segs
}

/// The first pair of segments that meet: of the region with each other
/// (neighbours only where they fold back), or of the region with the
/// container (the region's segment first). First means the least pair of
/// indices in [`segments`]' order; only pairs whose boxes meet can meet
/// ([`box_pairs`]).
fn crossings(flat: &[Vec<DVec2>], outside: &[Vec<DVec2>], eps: f64) -> Result<(), [Part; 2]> {
    let segs = segments(flat, outside);
    let boxes: Vec<(DVec2, DVec2)> = segs.iter().map(|s| (s.a.min(s.b), s.a.max(s.b))).collect();
    let mut pairs = box_pairs(&boxes);
    pairs.sort_unstable();
    let meet = |s: &Seg, t: &Seg| match (s.part, t.part) {
        (Part::Container { .. }, Part::Container { .. }) => false,
        (Part::Region { lp: l1, seg: k1 }, Part::Region { lp: l2, seg: k2 })
            if l1 == l2 && {
                let n = flat[l1].len();
                (k1 + 1) % n == k2 || (k2 + 1) % n == k1
            } =>
        {
            // Sharing an end: only a fold back along the same line is wrong.
            let n = flat[l1].len();
            let (p, q, r) = if (k1 + 1) % n == k2 {
                (s.a, s.b, t.b)
            } else {
                (t.a, t.b, s.b)
            };
            (q - p).perp_dot(r - p).abs() <= eps && (r - q).dot(p - q) > 0.0
        }
        _ => segments_meet_oriented(s.a, s.b, t.a, t.b, eps),
    };
    match pairs.into_iter().find(|&(i, j)| meet(&segs[i], &segs[j])) {
        None => Ok(()),
        Some((i, j)) => {
            let (s, t) = (&segs[i], &segs[j]);
            Err(match s.part {
                Part::Container { .. } => [t.part, s.part],
                Part::Region { .. } => [s.part, t.part],
            })
        }
    }
}

/// Closed boxes `(min, max)` bucketed in a uniform grid of about one box a
/// cell over their extent: each box in every cell it covers, in order.
struct BoxGrid {
    lo: DVec2,
    extent: DVec2,
    k: usize,
    cells: Vec<Vec<usize>>,
}

impl BoxGrid {
    fn new(boxes: &[(DVec2, DVec2)]) -> Self {
        let start = boxes.first().copied().unwrap_or_default();
        let (lo, hi) = (boxes.iter()).fold(start, |(lo, hi), &(a, b)| (lo.min(a), hi.max(b)));
        let k = (boxes.len() as f64).sqrt().ceil().max(1.0) as usize;
        let mut grid = BoxGrid {
            lo,
            extent: hi - lo,
            k,
            cells: vec![Vec::new(); k * k],
        };
        for (i, &(a, b)) in boxes.iter().enumerate() {
            let ((x0, y0), (x1, y1)) = (grid.cell_of(a), grid.cell_of(b));
            for x in x0..=x1 {
                for y in y0..=y1 {
                    grid.cells[x * k + y].push(i);
                }
            }
        }
        grid
    }

    /// The cell holding `p` (the nearest one for a point outside).
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let axis = |x: f64, lo: f64, extent: f64| -> usize {
            if extent > 0.0 && x > lo {
                (((x - lo) / extent * self.k as f64) as usize).min(self.k - 1)
            } else {
                0
            }
        };
        (
            axis(p.x, self.lo.x, self.extent.x),
            axis(p.y, self.lo.y, self.extent.y),
        )
    }

    /// The boxes of the cell holding `p`: every box that holds `p` among them.
    fn at(&self, p: DVec2) -> &[usize] {
        let (x, y) = self.cell_of(p);
        &self.cells[x * self.k + y]
    }
}

/// Every pair `(i, j)`, `i < j`, of `boxes` (closed, `(min, max)`) that
/// meet, once each: a pair is taken in the [`BoxGrid`] cell that holds the
/// lowest corner of its overlap. A face's segments lie along its loops, so
/// this is about linear in their number where a sweep in x alone is
/// quadratic in each column of holes of an axis-aligned face (test:
/// `box_pairs_are_the_meeting_boxes`).
fn box_pairs(boxes: &[(DVec2, DVec2)]) -> Vec<(usize, usize)> {
    let grid = BoxGrid::new(boxes);
    let mut pairs = Vec::new();
    for (c, members) in grid.cells.iter().enumerate() {
        for (n, &i) in members.iter().enumerate() {
            for &j in &members[n + 1..] {
                let ((a0, a1), (b0, b1)) = (boxes[i], boxes[j]);
                let meet = a0.x <= b1.x && b0.x <= a1.x && a0.y <= b1.y && b0.y <= a1.y;
                let (x, y) = grid.cell_of(a0.max(b0));
                if meet && x * grid.k + y == c {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whole numbers below `n` from a small linear congruential generator
    /// seeded with `seed`: points on a coarse lattice, so that many shapes
    /// touch.
    fn lattice(seed: u64) -> impl FnMut(u64) -> f64 {
        let mut state = seed;
        move |n| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % n) as f64
        }
    }

    /// The loops that wind around a point, found through their boxes, are
    /// those [`winds`] finds among all: random rectangles and triangles,
    /// nested and apart, queried at random points, at their corners and on
    /// their sides.
    #[test]
    fn loop_boxes_find_the_loops_around_a_point() {
        let mut next = lattice(0x2545_f491_4f6c_dd1d);
        for case in 0..30 {
            let loops: Vec<Vec<DVec2>> = (0..1 + case * 3)
                .map(|k| {
                    let a = DVec2::new(next(16), next(16));
                    let d = DVec2::new(1.0 + next(6), 1.0 + next(6));
                    if k % 3 == 2 {
                        vec![a, a + DVec2::new(d.x, 0.0), a + d * 0.5]
                    } else {
                        vec![a, a + DVec2::new(d.x, 0.0), a + d, a + DVec2::new(0.0, d.y)]
                    }
                })
                .collect();
            let boxes = LoopBoxes::new(&loops, 1e-9 * 32.0);
            let mut queries: Vec<DVec2> = (0..40)
                .map(|_| DVec2::new(next(80) / 4.0, next(80) / 4.0))
                .collect();
            queries.extend(loops.iter().flat_map(|l| [l[0], (l[0] + l[1]) * 0.5]));
            for q in queries {
                let all: Vec<usize> = (0..loops.len()).filter(|&j| winds(q, &loops[j])).collect();
                assert_eq!(
                    boxes.winding(q).collect::<Vec<_>>(),
                    all,
                    "case {case} at {q}"
                );
                assert_eq!(boxes.inside(q), all.len() % 2 == 1);
            }
        }
    }

    /// The grid's pairs are exactly the meeting boxes, each once: random
    /// boxes on a coarse lattice (so that many touch at an edge or a corner),
    /// points and zero-width boxes among them, one box over all, and
    /// boxes in one column (the case a sweep in x alone is quadratic in).
    #[test]
    fn box_pairs_are_the_meeting_boxes() {
        let mut next = lattice(0x9e37_79b9_7f4a_7c15);
        for case in 0..40 {
            let count = 1 + case * 7;
            let mut boxes: Vec<(DVec2, DVec2)> = (0..count)
                .map(|_| {
                    let a = DVec2::new(next(20), next(20));
                    let b = a + DVec2::new(next(4), next(4));
                    (a, b)
                })
                .collect();
            if case % 3 == 0 {
                boxes.push((DVec2::splat(-1.0), DVec2::splat(30.0)));
            }
            if case % 5 == 0 {
                boxes.extend(
                    (0..20).map(|i| (DVec2::new(3.0, i as f64), DVec2::new(3.0, i as f64 + 1.0))),
                );
            }
            let meets = |(a0, a1): (DVec2, DVec2), (b0, b1): (DVec2, DVec2)| {
                a0.x <= b1.x && b0.x <= a1.x && a0.y <= b1.y && b0.y <= a1.y
            };
            let mut all = Vec::new();
            for i in 0..boxes.len() {
                for j in i + 1..boxes.len() {
                    if meets(boxes[i], boxes[j]) {
                        all.push((i, j));
                    }
                }
            }
            let mut got = box_pairs(&boxes);
            got.sort_unstable();
            assert_eq!(got, all, "case {case}");
        }
        assert!(box_pairs(&[]).is_empty());
    }

    /// Twice the signed area of a 2D polygon (positive when counter-clockwise).
    fn signed_area2(points: &[DVec2]) -> f64 {
        (0..points.len())
            .map(|i| points[i].perp_dot(points[(i + 1) % points.len()]))
            .sum()
    }

    fn square() -> Vec<DVec3> {
        vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]
    }

    #[test]
    fn newell_gives_normal_and_area() {
        assert_eq!(newell(&square()), DVec3::new(0.0, 0.0, 2.0));
        let far: Vec<DVec3> = square().iter().map(|&p| p + DVec3::splat(1e9)).collect();
        assert_eq!(newell(&far), DVec3::new(0.0, 0.0, 2.0));
    }

    #[test]
    fn planarity() {
        let mut q = square();
        q[2].z = 0.25;
        let n = newell(&q).normalize();
        let (d, _) = planarity_deviation(&q, n);
        assert!(d > 0.05, "{d}");
        assert_eq!(planarity_deviation(&square(), DVec3::Z).0, 0.0);
    }

    #[test]
    fn projection_keeps_orientation() {
        let p = project(&square(), DVec3::Z);
        assert!((signed_area2(&p) - 2.0).abs() < 1e-15);
        let p = project(&square(), -DVec3::Z);
        assert!((signed_area2(&p) + 2.0).abs() < 1e-15);
    }

    #[test]
    fn self_intersections() {
        let p = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| DVec2::new(x, y)).collect::<Vec<_>>();
        assert_eq!(
            self_intersection(&p(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)]), 1e-12),
            None
        );
        // Bow tie: edges 0 and 2 cross.
        assert_eq!(
            self_intersection(&p(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)]), 1e-12),
            Some((0, 2))
        );
        // Spike folding back.
        assert!(self_intersection(&p(&[(0., 0.), (2., 0.), (1., 0.), (1., 1.)]), 1e-12).is_some());
        // A corner touching another edge.
        let touch = p(&[(0., 0.), (4., 0.), (4., 2.), (2., 0.0), (0., 2.)]);
        assert!(self_intersection(&touch, 1e-12).is_some());
        // Collinear (180 degree) corners are fine.
        let straight = p(&[(0., 0.), (1., 0.), (2., 0.), (2., 1.), (0., 1.)]);
        assert_eq!(self_intersection(&straight, 1e-12), None);
    }

    #[test]
    fn triangulates_non_convex() {
        // An L: fan triangulation from corner 0 would be wrong from some corners.
        let l: Vec<DVec3> = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]
            .iter()
            .map(|&(x, y)| DVec3::new(x, y, 0.0))
            .collect();
        for start in 0..l.len() {
            let mut rotated = l.clone();
            rotated.rotate_left(start);
            let t = triangulate(&rotated);
            assert_eq!(t.len(), 4);
            let area: f64 = t
                .iter()
                .map(|&[a, b, c]| (rotated[b] - rotated[a]).cross(rotated[c] - rotated[a]).z / 2.0)
                .sum();
            assert!((area - 3.0).abs() < 1e-12);
            assert!(t
                .iter()
                .all(
                    |&[a, b, c]| (rotated[b] - rotated[a]).cross(rotated[c] - rotated[a]).z > 0.0
                ));
        }
    }

    fn v2(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn oriented_segment_meetings() {
        let eps = 1e-12;
        // Crossing, apart, touching at an end, collinear overlap, collinear apart.
        assert!(segments_meet_oriented(
            v2(0., 0.),
            v2(2., 2.),
            v2(0., 2.),
            v2(2., 0.),
            eps
        ));
        assert!(!segments_meet_oriented(
            v2(0., 0.),
            v2(1., 0.),
            v2(0., 1.),
            v2(1., 1.),
            eps
        ));
        assert!(segments_meet_oriented(
            v2(0., 0.),
            v2(1., 0.),
            v2(1., 0.),
            v2(1., 1.),
            eps
        ));
        assert!(segments_meet_oriented(
            v2(0., 0.),
            v2(2., 0.),
            v2(1., 0.),
            v2(3., 0.),
            eps
        ));
        assert!(!segments_meet_oriented(
            v2(0., 0.),
            v2(1., 0.),
            v2(2., 0.),
            v2(3., 0.),
            eps
        ));
        // A T: one end on the other segment's interior.
        assert!(segments_meet_oriented(
            v2(0., 0.),
            v2(2., 0.),
            v2(1., 0.),
            v2(1., 1.),
            eps
        ));
    }

    fn square_loop(c: f64, h: f64, ccw: bool) -> Vec<DVec3> {
        let mut l = vec![
            DVec3::new(c - h, c - h, 0.0),
            DVec3::new(c + h, c - h, 0.0),
            DVec3::new(c + h, c + h, 0.0),
            DVec3::new(c - h, c + h, 0.0),
        ];
        if !ccw {
            l.reverse();
        }
        l
    }

    #[test]
    fn loops_keep_orientation_and_do_not_cross() {
        // A square with a square hole.
        let ok = [square_loop(0.0, 2.0, true), square_loop(0.0, 1.0, false)];
        assert!(check_loops(DVec3::Z, &ok).is_ok());
        // The hole running the wrong way.
        let turned = [square_loop(0.0, 2.0, true), square_loop(0.0, 1.0, true)];
        assert_eq!(
            check_loops(DVec3::Z, &turned).unwrap_err().0,
            "turns inside out"
        );
        // Seen from below, the outer loop is clockwise.
        assert!(check_loops(-DVec3::Z, &ok[..1]).is_err());
        // A hole that sticks out through the outer loop.
        let crossing = [square_loop(0.0, 2.0, true), square_loop(1.5, 1.0, false)];
        assert_eq!(
            check_loops(DVec3::Z, &crossing).unwrap_err().0,
            "crosses itself"
        );
        // A bow tie has zero area: inside out.
        let bow = vec![DVec3::ZERO, DVec3::new(1., 1., 0.), DVec3::X, DVec3::Y];
        assert!(check_loops(DVec3::Z, &[bow]).is_err());
        // A loop folding back along itself.
        let spike = vec![
            DVec3::ZERO,
            DVec3::new(2., 0., 0.),
            DVec3::new(1., 0., 0.),
            DVec3::new(1., 1., 0.),
        ];
        assert!(check_loops(DVec3::Z, &[spike]).is_err());
    }
}
