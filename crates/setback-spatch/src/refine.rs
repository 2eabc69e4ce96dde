//! Refining a patch tessellation until it is within a chordal tolerance.
//!
//! **The test.** A triangle with domain vertices `x_a, x_b, x_c` and surface
//! vertices `P_a, P_b, P_c` *passes* when
//!
//! - at the midpoint of each of its edges and at its centroid (barycentric
//!   weights `w`, flat point `q = w_a P_a + w_b P_b + w_c P_c`), some surface
//!   point `S(x)` is within `tolerance` of `q`, with `x` the domain point
//!   `w_a x_a + w_b x_b + w_c x_c` or one Gauss-Newton step towards `q` from
//!   there, whichever is nearer (`probe_distances`). The distance from `q`
//!   to the surface is at most this, so passing bounds the chordal error
//!   measured at those points;
//! - its facet normal is within `max_normal_angle` of the exact normal at
//!   each of its vertices: a squashed domain triangle can pass the distance
//!   test and still cover its piece of surface the wrong way round.
//!
//! Where the chords of the fixed sides (below) are further from the surface
//! than `tolerance`, the distance test uses their largest error instead: the
//! interior cannot be finer than the boundary it leans on. A triangle with an
//! edge on a fixed side is not held to the normal test (cutting towards the
//! chord only tilts its facet further).
//!
//! **The refinement.** Each pass marks every splittable edge whose midpoint
//! fails, and for a triangle failing otherwise, its longest splittable edge
//! (in space); then, as in Rivara's longest-edge bisection, every triangle
//! with a marked edge gets its longest splittable edge marked too, so that it
//! is first cut across that one and its children do not thin out. Marked
//! edges are split at their domain midpoints, each triangle into two, three
//! or four, so the mesh stays conforming (both triangles of an edge see the
//! same mark). Interior edges are splittable, and boundary edges on sides
//! the caller does not fix: a fixed side keeps its samples, which a
//! neighbouring patch shares.

use crate::spatch::RationalSPatch;
use crate::tessellate::PatchTessellation;
use glam::{DVec2, DVec3};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

/// What a refined tessellation must meet (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineOptions {
    /// Largest distance of a triangle's probes from the surface (or the
    /// fixed sides' own largest chord error, if larger).
    pub tolerance: f64,
    /// Largest angle (radians) between a facet's normal and the exact
    /// normal at its vertices.
    pub max_normal_angle: f64,
    /// Edges shorter than this (in space) are never split. A chord no
    /// longer than the tolerance is within it wherever the surface's radius
    /// of curvature exceeds half the tolerance, so `tolerance` is a good
    /// value; it bounds the work where the test cannot be met.
    pub min_edge: f64,
    /// Most points the tessellation may have.
    pub max_points: usize,
}

/// What [`PatchTessellation::refine_to_tolerance`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Refinement {
    /// Passes that split something.
    pub passes: usize,
    /// Points added.
    pub added: usize,
    /// Whether every triangle now passes (false when the point budget, the
    /// pass limit or the levels ran out first).
    pub passed: bool,
}

/// Passes at most: each halves the marked edges, so 24 passes shrink an
/// edge by 2^24 (far below any useful tolerance).
const MAX_PASSES: usize = 24;

/// Bisections of one given triangle at most that its own failure may ask
/// for (its neighbours' may ask for more): 16 levels shrink its area 65536
/// times.
const MAX_LEVEL: u8 = 16;

/// The barycentric weights of the three edge midpoints (edge `c` joins
/// vertices `c` and `c + 1`) and of the centroid.
const PROBES: [[f64; 3]; 4] = [
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.5],
    [0.5, 0.0, 0.5],
    [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
];

fn edge_key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// Edge `c` of triangle `t`: from vertex `c` to vertex `c + 1`.
fn edge(t: &[u32; 3], c: usize) -> (u32, u32) {
    edge_key(t[c], t[(c + 1) % 3])
}

impl PatchTessellation {
    /// Splits triangles until every one passes the test of the module docs
    /// for `patch`. Boundary edges of the sides `s` with `fixed[s]` are never
    /// split; the other sides' lists in [`PatchTessellation::boundary`] gain
    /// the points added on them, in order. New points get exact normals;
    /// triangles stay counter-clockwise in the domain.
    ///
    /// # Panics
    /// If `fixed.len()` is not the number of sides, or the tessellation's
    /// ids are out of range.
    pub fn refine_to_tolerance(
        &mut self,
        patch: &RationalSPatch,
        options: &RefineOptions,
        fixed: &[bool],
    ) -> Refinement {
        assert_eq!(fixed.len(), self.boundary.len(), "one flag per side");
        let cos_max = options.max_normal_angle.cos();
        let mut out = Refinement::default();
        // What is known to pass (vertices never move, so this stays true).
        let mut edge_ok: HashMap<(u32, u32), bool> =
            HashMap::with_capacity_and_hasher(2 * self.triangles.len(), Default::default());
        let tolerance = options.tolerance.max(self.fixed_chord_error(patch, fixed));
        let mut tri_ok = vec![false; self.triangles.len()];
        // Bisections since the given triangle (a bound on the work where the
        // test cannot be met, as near a fixed side coarser than the tolerance).
        let mut level = vec![0u8; self.triangles.len()];
        for _ in 0..MAX_PASSES {
            // Splittable edges: interior ones (of two triangles), and
            // boundary ones on free sides.
            let mut uses: HashMap<(u32, u32), u8> =
                HashMap::with_capacity_and_hasher(2 * self.triangles.len(), Default::default());
            for t in &self.triangles {
                for c in 0..3 {
                    *uses.entry(edge(t, c)).or_insert(0) += 1;
                }
            }
            for (ids, _) in self.boundary.iter().zip(fixed).filter(|(_, &f)| !f) {
                for w in ids.windows(2) {
                    *uses.entry(edge_key(w[0], w[1])).or_insert(0) += 1;
                }
            }
            let min_edge2 = options.min_edge * options.min_edge;
            let mut long: HashSet<(u32, u32)> =
                HashSet::with_capacity_and_hasher(uses.len(), Default::default());
            long.extend(
                uses.iter()
                    .filter(|&(e, &n)| {
                        n == 2
                            && self.positions[e.0 as usize]
                                .distance_squared(self.positions[e.1 as usize])
                                >= min_edge2
                    })
                    .map(|(&e, _)| e),
            );
            let fixed_edge = |e: (u32, u32)| uses.get(&e) != Some(&2);
            let splittable = |e: (u32, u32)| long.contains(&e);

            // Every probe not yet known, evaluated in one batch; an edge
            // shared by two triangles once (its midpoint is the same point
            // from both, bit for bit).
            let most = 4 * tri_ok.iter().filter(|&&ok| !ok).count();
            let mut probe_at: Vec<DVec2> = Vec::with_capacity(most);
            let mut flat: Vec<DVec3> = Vec::with_capacity(most);
            let mut probe_of: Vec<(usize, usize)> = Vec::with_capacity(most);
            let mut queued: HashSet<(u32, u32)> =
                HashSet::with_capacity_and_hasher(most, Default::default());
            for (i, t) in self.triangles.iter().enumerate() {
                if tri_ok[i] {
                    continue;
                }
                for (p, w) in PROBES.iter().enumerate() {
                    if p < 3 {
                        let e = edge(t, p);
                        if !splittable(e) || edge_ok.contains_key(&e) || !queued.insert(e) {
                            continue;
                        }
                    }
                    let (x, q) = self.probe(t, w);
                    probe_at.push(x);
                    flat.push(q);
                    probe_of.push((i, p));
                }
            }
            let distance = probe_distances(patch, &probe_at, &flat, tolerance);

            // Mark failing edges; a triangle failing at its centroid or by
            // its normal marks its longest splittable edge.
            let mut marked: HashMap<(u32, u32), u32> = HashMap::default();
            let mut failed = vec![false; self.triangles.len()];
            for (&(i, p), &d) in probe_of.iter().zip(&distance) {
                let t = &self.triangles[i];
                let within = d <= tolerance;
                if p < 3 {
                    edge_ok.insert(edge(t, p), within);
                    if !within {
                        marked.insert(edge(t, p), u32::MAX);
                    }
                } else {
                    // A triangle on a fixed side leans on a chord the caller
                    // chose: cutting towards that chord only tilts it further.
                    let on_fixed = (0..3).any(|c| fixed_edge(edge(t, c)));
                    let follows = on_fixed || self.facet_follows_normals(t, cos_max);
                    failed[i] = !within || !follows;
                }
            }
            for (i, t) in self.triangles.iter().enumerate() {
                if failed[i] && level[i] < MAX_LEVEL {
                    if let Some(c) = self.longest_splittable_edge(t, &splittable) {
                        marked.insert(edge(t, c), u32::MAX);
                    }
                }
            }
            // Longest-edge closure.
            loop {
                let mut grew = false;
                for t in &self.triangles {
                    if !(0..3).any(|c| marked.contains_key(&edge(t, c))) {
                        continue;
                    }
                    if let Some(c) = self.longest_splittable_edge(t, &splittable) {
                        grew |= marked.insert(edge(t, c), u32::MAX).is_none();
                    }
                }
                if !grew {
                    break;
                }
            }
            for (i, t) in self.triangles.iter().enumerate() {
                tri_ok[i] = tri_ok[i]
                    || (!failed[i]
                        && (0..3).all(|c| {
                            !splittable(edge(t, c)) || edge_ok.get(&edge(t, c)) == Some(&true)
                        }));
            }
            if marked.is_empty() {
                out.passed = tri_ok.iter().all(|&ok| ok);
                return out;
            }
            if self.domain_points.len() + marked.len() > options.max_points {
                return out;
            }

            // New points at the marked edges' midpoints, with exact jets.
            let mut keys: Vec<(u32, u32)> = marked.keys().copied().collect();
            keys.sort_unstable();
            let mids: Vec<DVec2> = keys
                .iter()
                .map(|&(a, b)| {
                    0.5 * (self.domain_points[a as usize] + self.domain_points[b as usize])
                })
                .collect();
            let jets = patch.jets(&mids);
            for ((key, x), jet) in keys.iter().zip(mids).zip(jets) {
                marked.insert(*key, self.domain_points.len() as u32);
                self.domain_points.push(x);
                self.positions.push(jet.point);
                self.normals.push(jet.normal());
            }
            out.added += keys.len();
            out.passes += 1;

            // Split each triangle by its marked edges; the free sides gain
            // their new points.
            let mut triangles = Vec::with_capacity(self.triangles.len() + 3 * keys.len());
            let mut ok = Vec::with_capacity(triangles.capacity());
            let mut levels = Vec::with_capacity(triangles.capacity());
            for (i, t) in self.triangles.iter().enumerate() {
                let mid = |c: usize| marked.get(&edge(t, c)).copied();
                let longest = self.longest_splittable_edge(t, &splittable).unwrap_or(0);
                let children = split(*t, [mid(0), mid(1), mid(2)], longest);
                let kept = children.len() == 1;
                ok.extend(std::iter::repeat_n(kept && tri_ok[i], children.len()));
                let next = if kept {
                    level[i]
                } else {
                    level[i].saturating_add(1)
                };
                levels.extend(std::iter::repeat_n(next, children.len()));
                triangles.extend(children);
            }
            self.triangles = triangles;
            tri_ok = ok;
            level = levels;
            for ids in &mut self.boundary {
                let mut with: Vec<u32> = Vec::with_capacity(2 * ids.len());
                for w in ids.windows(2) {
                    with.push(w[0]);
                    with.extend(marked.get(&edge_key(w[0], w[1])));
                }
                with.extend(ids.last());
                *ids = with;
            }
        }
        out
    }

    /// The domain point and the flat point of triangle `t` at barycentric
    /// weights `w`.
    fn probe(&self, t: &[u32; 3], w: &[f64; 3]) -> (DVec2, DVec3) {
        let x = (0..3)
            .map(|c| w[c] * self.domain_points[t[c] as usize])
            .sum();
        let q = (0..3).map(|c| w[c] * self.positions[t[c] as usize]).sum();
        (x, q)
    }

    /// The largest error of the chords of the fixed sides at their midpoints.
    fn fixed_chord_error(&self, patch: &RationalSPatch, fixed: &[bool]) -> f64 {
        let chords: Vec<(u32, u32)> = self
            .boundary
            .iter()
            .zip(fixed)
            .filter(|(_, &f)| f)
            .flat_map(|(ids, _)| ids.windows(2).map(|w| (w[0], w[1])))
            .collect();
        let mids: Vec<DVec2> = chords
            .iter()
            .map(|&(a, b)| 0.5 * (self.domain_points[a as usize] + self.domain_points[b as usize]))
            .collect();
        let flat: Vec<DVec3> = chords
            .iter()
            .map(|&(a, b)| 0.5 * (self.positions[a as usize] + self.positions[b as usize]))
            .collect();
        probe_distances(patch, &mids, &flat, 0.0)
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// Whether the facet normal of `t` is within the angle of cosine
    /// `cos_max` of the exact normal at each vertex (true where those are
    /// undefined: a singular point decides nothing).
    fn facet_follows_normals(&self, t: &[u32; 3], cos_max: f64) -> bool {
        let p = t.map(|i| self.positions[i as usize]);
        let facet = (p[1] - p[0]).cross(p[2] - p[0]);
        let len = facet.length();
        t.iter().all(|&i| {
            let n = self.normals[i as usize];
            !n.is_finite() || facet.dot(n) >= cos_max * len * n.length()
        })
    }

    /// The index `c` of the longest edge (in space) of `t` that may be
    /// split, ties broken by index.
    fn longest_splittable_edge(
        &self,
        t: &[u32; 3],
        splittable: &impl Fn((u32, u32)) -> bool,
    ) -> Option<usize> {
        let length = |c: usize| {
            self.positions[t[c] as usize].distance_squared(self.positions[t[(c + 1) % 3] as usize])
        };
        (0..3)
            .filter(|&c| splittable(edge(t, c)))
            .max_by(|&a, &b| length(a).total_cmp(&length(b)).then(b.cmp(&a)))
    }
}

/// For each probe, an upper bound of the distance from the flat point
/// `flat[j]` to the patch: the smaller of its distances to the surface points
/// at the domain point `at[j]` and, where that is above `tolerance`, one
/// Gauss-Newton step from there (on `|S(x) - q|^2`, kept when it stays in
/// the domain). The step matters: the
/// parametrisation of a many-sided S-patch slides along the surface near
/// its sides, so `|S(x) - q|` alone is mostly that slide, several times the
/// distance to the surface, and refining by it alone over-refines.
fn probe_distances(
    patch: &RationalSPatch,
    at: &[DVec2],
    flat: &[DVec3],
    tolerance: f64,
) -> Vec<f64> {
    let surface = patch.points(at);
    let mut distance: Vec<f64> = surface
        .iter()
        .zip(flat)
        .map(|(s, q)| s.distance(*q))
        .collect();
    // The step only where the domain point alone fails.
    let far: Vec<usize> = (0..at.len())
        .filter(|&j| distance[j] > tolerance || distance[j].is_nan())
        .collect();
    if far.is_empty() {
        return distance;
    }
    let from: Vec<DVec2> = far.iter().map(|&j| at[j]).collect();
    let jets = patch.jets(&from);
    let domain = patch.domain();
    let stepped: Vec<DVec2> = jets
        .iter()
        .zip(&far)
        .map(|(jet, &j)| {
            let r = jet.point - flat[j];
            let (a, b, c) = (jet.du.dot(jet.du), jet.du.dot(jet.dv), jet.dv.dot(jet.dv));
            let (g0, g1) = (jet.du.dot(r), jet.dv.dot(r));
            let det = a * c - b * b;
            let y = at[j] - DVec2::new(c * g0 - b * g1, a * g1 - b * g0) / det;
            if det > 0.0 && y.is_finite() && domain.contains(y, 0.0) {
                y
            } else {
                at[j]
            }
        })
        .collect();
    let moved = patch.points(&stepped);
    for (&j, s) in far.iter().zip(&moved) {
        distance[j] = distance[j].min(s.distance(flat[j]));
    }
    distance
}

/// The children of triangle `t` whose edges `c` (from vertex `c` to `c + 1`)
/// have midpoints `mid[c]` where marked, counter-clockwise as `t`: bisected
/// across edge `longest` (marked whenever any is), then each half across
/// its own marked edge.
fn split(t: [u32; 3], mid: [Option<u32>; 3], longest: usize) -> Vec<[u32; 3]> {
    let r = longest;
    let v = [t[r], t[(r + 1) % 3], t[(r + 2) % 3]];
    let m = [mid[r], mid[(r + 1) % 3], mid[(r + 2) % 3]];
    let Some(m01) = m[0] else {
        debug_assert!(
            m.iter().all(Option::is_none),
            "the longest edge is marked first"
        );
        return vec![t];
    };
    let mut out = Vec::with_capacity(4);
    match m[1] {
        Some(m12) => out.extend([[m01, v[1], m12], [m01, m12, v[2]]]),
        None => out.push([m01, v[1], v[2]]),
    }
    match m[2] {
        Some(m20) => out.extend([[v[0], m01, m20], [m20, m01, v[2]]]),
        None => out.push([v[0], m01, v[2]]),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multi_index::MultiIndexSet;
    use crate::tessellate::{tessellate, tessellate_with, DomainSampling};
    use crate::testing::{random_domain, TestRng};
    use glam::DVec4;

    /// A regular random patch: the graph of a random height over the domain
    /// (control points over the domain's own linear image, unit weights, so
    /// linear precision makes `x, y` the domain point).
    fn patch(m: usize, seed: u64) -> RationalSPatch {
        let mut rng = TestRng::new(seed);
        let domain = random_domain(m, &mut rng);
        let set = MultiIndexSet::new(m, 3);
        let control = set
            .iter()
            .map(|i| {
                let p: DVec2 = i
                    .iter()
                    .enumerate()
                    .map(|(k, &e)| domain.corner(k) * e as f64 / 3.0)
                    .sum();
                DVec4::new(p.x, p.y, rng.range(-0.2, 0.2), 1.0)
            })
            .collect();
        RationalSPatch::new(domain, 3, control).unwrap()
    }

    fn options(tolerance: f64) -> RefineOptions {
        RefineOptions {
            tolerance,
            max_normal_angle: 0.5,
            min_edge: 0.0,
            max_points: 1 << 20,
        }
    }

    /// The largest `distance(x, q)` over the probes of every triangle.
    fn worst_over_probes(t: &PatchTessellation, distance: impl Fn(DVec2, DVec3) -> f64) -> f64 {
        let mut worst = 0.0f64;
        for tri in &t.triangles {
            for w in &PROBES {
                let (x, q) = t.probe(tri, w);
                worst = worst.max(distance(x, q));
            }
        }
        worst
    }

    /// The largest `distance(x, q)` over the midpoints of the chords of
    /// the given sides.
    fn worst_over_chords(
        t: &PatchTessellation,
        sides: &[Vec<u32>],
        distance: impl Fn(DVec2, DVec3) -> f64,
    ) -> f64 {
        let mut worst = 0.0f64;
        for ids in sides {
            for w in ids.windows(2) {
                let (a, b) = (w[0] as usize, w[1] as usize);
                let x = 0.5 * (t.domain_points[a] + t.domain_points[b]);
                let q = 0.5 * (t.positions[a] + t.positions[b]);
                worst = worst.max(distance(x, q));
            }
        }
        worst
    }

    /// The distance part of the test at the domain points alone (the
    /// parametric error, an upper bound of the distance).
    fn worst_probe(t: &PatchTessellation, patch: &RationalSPatch) -> f64 {
        worst_over_probes(t, |x, q| patch.point(x).distance(q))
    }

    /// The distance from `q` to the patch, by Gauss-Newton iteration from
    /// `x` with the exact single-point jets (independent of the refiner's
    /// batched probes): the least over the iterates inside the domain.
    fn distance_to_patch(patch: &RationalSPatch, mut x: DVec2, q: DVec3) -> f64 {
        let mut best = f64::INFINITY;
        for _ in 0..8 {
            let j = patch.jet(x);
            let r = j.point - q;
            best = best.min(r.length());
            let (a, b, c) = (j.du.dot(j.du), j.du.dot(j.dv), j.dv.dot(j.dv));
            let det = a * c - b * b;
            let step = DVec2::new(
                c * j.du.dot(r) - b * j.dv.dot(r),
                a * j.dv.dot(r) - b * j.du.dot(r),
            ) / det;
            if det <= 0.0 || det.is_nan() || !patch.domain().contains(x - step, 0.0) {
                break;
            }
            x -= step;
        }
        best
    }

    /// The largest distance of the probes (edge midpoints, centroids) from
    /// the patch.
    fn worst_distance(t: &PatchTessellation, patch: &RationalSPatch) -> f64 {
        worst_over_probes(t, |x, q| distance_to_patch(patch, x, q))
    }

    /// The largest angle between a facet's normal and its vertices' normals,
    /// over the triangles without an edge on the boundary.
    fn worst_normal_angle(t: &PatchTessellation) -> f64 {
        let boundary: std::collections::HashSet<(u32, u32)> = t
            .boundary
            .iter()
            .flat_map(|ids| ids.windows(2).map(|w| edge_key(w[0], w[1])))
            .collect();
        let mut worst = 0.0f64;
        for tri in &t.triangles {
            if (0..3).any(|c| boundary.contains(&edge(tri, c))) {
                continue;
            }
            let p = tri.map(|i| t.positions[i as usize]);
            let facet = (p[1] - p[0]).cross(p[2] - p[0]);
            for &i in tri {
                worst = worst.max(facet.angle_between(t.normals[i as usize]));
            }
        }
        worst
    }

    fn boundary_worst(t: &PatchTessellation, patch: &RationalSPatch) -> f64 {
        worst_over_chords(t, &t.boundary, |x, q| patch.point(x).distance(q))
    }

    fn area(t: &PatchTessellation, tri: &[u32; 3]) -> f64 {
        let p = tri.map(|i| t.domain_points[i as usize]);
        (p[1] - p[0]).perp_dot(p[2] - p[0])
    }

    /// Conforming and counter-clockwise, open only along the boundary lists,
    /// covering the same area, new points exact.
    fn assert_sound(t: &PatchTessellation, before: &PatchTessellation, patch: &RationalSPatch) {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::default();
        for tri in &t.triangles {
            assert!(area(t, tri) > 0.0, "a flipped or flat child");
            for c in 0..3 {
                *directed.entry((tri[c], tri[(c + 1) % 3])).or_insert(0) += 1;
            }
        }
        let mut open: Vec<(u32, u32)> = Vec::new();
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "edge {a}-{b} used twice the same way");
            if !directed.contains_key(&(b, a)) {
                open.push((a, b));
            }
        }
        let mut listed: Vec<(u32, u32)> = t
            .boundary
            .iter()
            .flat_map(|ids| ids.windows(2).map(|w| (w[0], w[1])))
            .collect();
        open.sort_unstable();
        listed.sort_unstable();
        assert_eq!(open, listed, "the open edges are the boundary lists'");
        let total = |t: &PatchTessellation| t.triangles.iter().map(|x| area(t, x)).sum::<f64>();
        let (a, b) = (total(t), total(before));
        assert!((a - b).abs() < 1e-12 * b, "area {a} != {b}");
        for (i, x) in t
            .domain_points
            .iter()
            .enumerate()
            .skip(before.domain_points.len())
        {
            let jet = patch.jet(*x);
            assert!(jet.point.distance(t.positions[i]) < 1e-12);
            assert!(jet.normal().distance(t.normals[i]) < 1e-9);
        }
    }

    #[test]
    fn refinement_meets_the_tolerance_and_keeps_fixed_sides() {
        for m in [3, 5, 6, 9, 14] {
            let patch = patch(m, 11 + m as u64);
            // A boundary well within the tolerance (the caller's part),
            // an interior too coarse for it.
            let sampling = DomainSampling::with_side_counts(patch.domain(), 4, &vec![32; m]);
            let mut t = tessellate_with(&patch, &sampling);
            let before = t.clone();
            let tol = 2.0 * boundary_worst(&before, &patch);
            assert!(
                worst_probe(&before, &patch) > 2.0 * tol,
                "m = {m}: nothing to refine"
            );
            let r = t.refine_to_tolerance(&patch, &options(tol), &vec![true; m]);
            assert!(r.passed && r.added > 0, "m = {m}: {r:?}");
            let worst = worst_distance(&t, &patch);
            assert!(worst <= tol * (1.0 + 1e-9), "m = {m}: {worst} > {tol}");
            assert!(worst_normal_angle(&t) <= 0.5 + 1e-9, "m = {m}");
            assert_eq!(t.boundary, before.boundary, "m = {m}");
            assert_sound(&t, &before, &patch);
        }
    }

    /// What lets a pass probe a shared edge once: both of its triangles
    /// put its midpoint at the same domain and flat point, bit for bit,
    /// before and after refinement.
    #[test]
    fn shared_edges_have_one_midpoint_probe() {
        for m in [3, 6, 9] {
            let patch = patch(m, 5 + m as u64);
            let sampling = DomainSampling::with_side_counts(patch.domain(), 3, &vec![8; m]);
            let mut t = tessellate_with(&patch, &sampling);
            let mut checked = 0;
            for round in 0..2 {
                let mut seen: HashMap<(u32, u32), (DVec2, DVec3)> = HashMap::default();
                for tri in &t.triangles {
                    for (c, w) in PROBES[..3].iter().enumerate() {
                        let (x, q) = t.probe(tri, w);
                        let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
                        if let Some((x0, q0)) = seen.insert(edge(tri, c), (x, q)) {
                            assert_eq!(bits(&x0.to_array()), bits(&x.to_array()), "m = {m}");
                            assert_eq!(bits(&q0.to_array()), bits(&q.to_array()), "m = {m}");
                            checked += 1;
                        }
                    }
                }
                if round == 0 {
                    t.refine_to_tolerance(&patch, &options(1e-4), &vec![false; m]);
                }
            }
            assert!(checked > 100, "m = {m}: {checked} shared edges");
        }
    }

    #[test]
    fn free_sides_are_split_in_order_along_the_side() {
        for m in [3, 4, 7, 12] {
            let patch = patch(m, 3 + m as u64);
            // Sides 0 and 1 fixed and well within the tolerance, the rest free
            // and coarse.
            let counts: Vec<usize> = (0..m).map(|s| if s < 2 { 24 } else { 2 }).collect();
            let fixed: Vec<bool> = (0..m).map(|s| s < 2).collect();
            let mut t = tessellate_with(
                &patch,
                &DomainSampling::with_side_counts(patch.domain(), 2, &counts),
            );
            let before = t.clone();
            let mut fixed_only = before.clone();
            fixed_only.boundary.truncate(2);
            let tol = 2.0 * boundary_worst(&fixed_only, &patch);
            let r = t.refine_to_tolerance(&patch, &options(tol), &fixed);
            assert!(r.passed, "m = {m}: {r:?}");
            assert_eq!(t.boundary[..2], before.boundary[..2]);
            for (s, ids) in t.boundary.iter().enumerate().skip(2) {
                assert!(ids.len() > 3, "m = {m}: side {s} was not refined");
                assert_eq!(ids.first(), before.boundary[s].first());
                assert_eq!(ids.last(), before.boundary[s].last());
                // On the side, in order, and the chords within the tolerance.
                let (a, b) = (patch.domain().corner(s), patch.domain().corner(s + 1));
                let mut last = -1.0;
                for &i in ids {
                    let x = t.domain_points[i as usize];
                    let u = (x - a).dot(b - a) / (b - a).length_squared();
                    assert!((a + u * (b - a)).distance(x) < 1e-14 && u > last);
                    last = u;
                }
            }
            let worst = worst_distance(&t, &patch);
            assert!(worst <= tol * (1.0 + 1e-9), "m = {m}: {worst} > {tol}");
            let free =
                worst_over_chords(&t, &t.boundary[2..], |x, q| distance_to_patch(&patch, x, q));
            assert!(free <= tol * (1.0 + 1e-9), "m = {m}: {free} > {tol}");
            assert!(worst_normal_angle(&t) <= 0.5 + 1e-9, "m = {m}");
            assert_sound(&t, &before, &patch);
        }
    }

    #[test]
    fn coarse_fixed_sides_set_the_accuracy() {
        // Every side fixed at 3 chords, the tolerance far below their error:
        // the interior is refined to the chords' error, no further.
        let patch = patch(6, 17);
        let mut t = tessellate(&patch, 3);
        let before = t.clone();
        let floor = boundary_worst(&before, &patch);
        let r = t.refine_to_tolerance(&patch, &options(1e-6 * floor), &[true; 6]);
        assert!(r.passed, "{r:?}");
        assert!(worst_distance(&t, &patch) <= floor * (1.0 + 1e-9));
        assert!(
            t.domain_points.len() < 20 * before.domain_points.len(),
            "{r:?}"
        );
        assert_sound(&t, &before, &patch);
    }

    #[test]
    fn a_tessellation_that_passes_is_left_alone() {
        let patch = patch(6, 5);
        let mut t = tessellate(&patch, 4);
        let before = t.clone();
        let lax = RefineOptions {
            tolerance: 2.0 * worst_probe(&t, &patch),
            max_normal_angle: std::f64::consts::PI,
            min_edge: 0.0,
            max_points: 1 << 20,
        };
        let r = t.refine_to_tolerance(&patch, &lax, &[false; 6]);
        assert_eq!(
            r,
            Refinement {
                passes: 0,
                added: 0,
                passed: true
            }
        );
        assert_eq!(t, before);
    }

    #[test]
    fn the_point_budget_stops_the_refinement() {
        let patch = patch(7, 9);
        let mut t = tessellate(&patch, 2);
        let budget = t.domain_points.len() + 10;
        let strict = RefineOptions {
            max_points: budget,
            ..options(1e-9)
        };
        let r = t.refine_to_tolerance(&patch, &strict, &[false; 7]);
        assert!(!r.passed);
        assert!(t.domain_points.len() <= budget);
    }
}
