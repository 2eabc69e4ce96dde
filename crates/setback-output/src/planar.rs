//! Triangulating planar regions (trimmed faces) whose boundary vertices are
//! shared with the neighbouring patches.
//!
//! The region is given by loops of existing mesh vertices; a constrained
//! Delaunay triangulation (the `spade` crate) keeps every loop edge, Delaunay
//! refinement adds interior points only (constraint edges are never split,
//! so the seams stay conforming), the triangles outside the region (by
//! the even-odd rule over all loops, so holes work) are dropped, and slivers
//! of nearly collinear boundary points are flipped away.

use glam::{DVec2, DVec3};
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

/// Why a region could not be triangulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanarError {
    /// A loop with fewer than three vertices.
    #[error("a boundary loop needs at least 3 vertices, got {0}")]
    ShortLoop(usize),
    /// Loop edges that cross (the trimmed face would be self-intersecting).
    #[error("boundary edges cross near ({x:.6}, {y:.6}) in the face plane")]
    Crossing {
        /// Face-plane coordinates.
        x: f64,
        /// Face-plane coordinates.
        y: f64,
    },
    /// A coordinate spade cannot take (NaN or too large).
    #[error("a boundary point is not finite")]
    NotFinite,
}

/// A planar region to triangulate.
pub struct PlanarRegion<'a> {
    /// Point on the plane.
    pub origin: DVec3,
    /// Unit outward normal; triangles come out counter-clockwise about it.
    pub normal: DVec3,
    /// Loops of vertex ids into `positions` (orientation does not matter).
    pub loops: &'a [Vec<u32>],
    /// Add interior points for well-shaped triangles no larger than this area.
    pub max_area: Option<f64>,
    /// Add interior points where a triangle's smallest angle is below this
    /// (degrees; spade's refinement, which keeps the boundary edges whole,
    /// so small angles between boundary edges stay). `None` with `max_area`
    /// `None`: the boundary's vertices only.
    pub min_angle: Option<f64>,
}

/// The smallest angle refinement aims for when only an area is given (degrees).
pub const DEFAULT_MIN_ANGLE: f64 = 25.0;

/// The triangles of the region, plus the interior points it added (their
/// ids continue from `positions.len()`).
pub fn triangulate_region(
    region: &PlanarRegion,
    positions: &[DVec3],
) -> Result<(Vec<[u32; 3]>, Vec<DVec3>), PlanarError> {
    let n = region.normal.normalize();
    let e1 = n.any_orthonormal_vector();
    let e2 = n.cross(e1);
    let to2 = |p: DVec3| {
        let d = p - region.origin;
        DVec2::new(d.dot(e1), d.dot(e2))
    };
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::new();
    // spade vertex index -> mesh id.
    let mut ids: Vec<u32> = Vec::new();
    let mut handles = rustc_hash::FxHashMap::default();
    for lp in region.loops {
        if lp.len() < 3 {
            return Err(PlanarError::ShortLoop(lp.len()));
        }
        for &id in lp {
            let q = to2(positions[id as usize]);
            if !q.is_finite() {
                return Err(PlanarError::NotFinite);
            }
            if let std::collections::hash_map::Entry::Vacant(e) = handles.entry(id) {
                let h = cdt
                    .insert(Point2::new(q.x, q.y))
                    .map_err(|_| PlanarError::NotFinite)?;
                if h.index() == ids.len() {
                    ids.push(id);
                }
                e.insert(h);
            }
        }
    }
    for lp in region.loops {
        for i in 0..lp.len() {
            let (a, b) = (handles[&lp[i]], handles[&lp[(i + 1) % lp.len()]]);
            if a == b {
                continue;
            }
            if cdt.can_add_constraint(a, b) {
                cdt.add_constraint(a, b);
            } else if !cdt.exists_constraint(a, b) {
                let p = to2(positions[lp[i] as usize]);
                return Err(PlanarError::Crossing { x: p.x, y: p.y });
            }
        }
    }
    if region.max_area.is_some() || region.min_angle.is_some() {
        let angle = region.min_angle.unwrap_or(DEFAULT_MIN_ANGLE);
        let mut params = RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .keep_constraint_edges()
            .with_angle_limit(AngleLimit::from_deg(angle));
        if let Some(max_area) = region.max_area {
            params = params.with_max_allowed_area(max_area);
        }
        cdt.refine(params);
    }
    let mut added = Vec::new();
    for v in cdt.vertices().skip(ids.len()) {
        let p = v.position();
        added.push(region.origin + e1 * p.x + e2 * p.y);
        ids.push(positions.len() as u32 + added.len() as u32 - 1);
    }
    let inside = classify(&cdt);
    let mut triangles: Vec<[u32; 3]> = cdt
        .inner_faces()
        .filter(|f| inside[f.index()])
        // spade's faces are counter-clockwise in (e1, e2), i.e. about n.
        .map(|f| f.vertices().map(|v| ids[v.index()]))
        .collect();
    let mut all = positions.to_vec();
    all.extend_from_slice(&added);
    flip_slivers(&mut triangles, &all);
    Ok((triangles, added))
}

/// Inside or outside for every face: flood fill from the convex hull,
/// flipping at every constraint edge (the even-odd rule over the loops,
/// decided by topology rather than by a point test).
fn classify(cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>) -> Vec<bool> {
    let mut state: Vec<Option<bool>> = vec![None; cdt.num_all_faces()];
    let mut queue = std::collections::VecDeque::new();
    for e in cdt.convex_hull() {
        let f = e.rev().face();
        if let Some(inner) = f.as_inner() {
            let value = e.is_constraint_edge();
            if state[inner.index()].is_none() {
                state[inner.index()] = Some(value);
                queue.push_back(inner);
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let here = state[f.index()].expect("queued faces are set");
        for e in f.adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                if state[g.index()].is_none() {
                    state[g.index()] = Some(here ^ e.is_constraint_edge());
                    queue.push_back(g);
                }
            }
        }
    }
    state.into_iter().map(|s| s.unwrap_or(false)).collect()
}

/// Replaces every sliver (three nearly collinear boundary points) and its
/// neighbour across the long edge by the two triangles of the other diagonal.
fn flip_slivers(triangles: &mut [[u32; 3]], positions: &[DVec3]) {
    let area2 = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        (b - a).cross(c - a).length()
    };
    for _ in 0..3 {
        let mut changed = false;
        for i in 0..triangles.len() {
            let t = triangles[i];
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let longest = (b - a)
                .length_squared()
                .max((c - b).length_squared())
                .max((a - c).length_squared());
            if area2(&t) > 1e-9 * longest {
                continue;
            }
            // Rotate so that the long edge is t[2] -> t[0] (opposite t[1]).
            let r = (0..3)
                .max_by(|&x, &y| {
                    let len = |k: usize| {
                        (positions[t[(k + 2) % 3] as usize] - positions[t[k] as usize])
                            .length_squared()
                    };
                    len(x).total_cmp(&len(y))
                })
                .unwrap();
            let (pa, pb, pc) = (t[r], t[(r + 1) % 3], t[(r + 2) % 3]);
            // The neighbour holds the edge pa -> pc.
            let Some(j) = (0..triangles.len()).find(|&j| {
                j != i && (0..3).any(|k| triangles[j][k] == pa && triangles[j][(k + 1) % 3] == pc)
            }) else {
                continue;
            };
            let u = triangles[j];
            let k = (0..3).find(|&k| u[k] == pa).unwrap();
            let x = u[(k + 2) % 3];
            let (n1, n2) = ([pa, pb, x], [pb, pc, x]);
            if area2(&n1) > 1e-9 * longest && area2(&n2) > 1e-9 * longest {
                triangles[i] = n1;
                triangles[j] = n2;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_a_hole_keeps_its_boundary_and_drops_the_hole() {
        let mut positions = vec![];
        for &(x, y) in &[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 4.0),
            (0.0, 4.0),
            (1.0, 1.0),
            (3.0, 1.0),
            (3.0, 3.0),
            (1.0, 3.0),
        ] {
            positions.push(DVec3::new(x, y, 0.0));
        }
        let loops = vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]];
        for max_area in [None, Some(0.2)] {
            let region = PlanarRegion {
                origin: DVec3::ZERO,
                normal: DVec3::Z,
                loops: &loops,
                max_area,
                min_angle: None,
            };
            let (tris, added) = triangulate_region(&region, &positions).unwrap();
            let mut all = positions.clone();
            all.extend(added);
            let area: f64 = tris
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| all[i as usize]);
                    (b - a).cross(c - a).z / 2.0
                })
                .sum();
            assert!((area - 12.0).abs() < 1e-12, "area {area}");
            // Every triangle counter-clockwise about +z.
            for t in &tris {
                let [a, b, c] = t.map(|i| all[i as usize]);
                assert!((b - a).cross(c - a).z > 0.0);
            }
        }
    }

    #[test]
    fn crossing_loops_are_an_error() {
        let positions: Vec<DVec3> = [(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]
            .iter()
            .map(|&(x, y)| DVec3::new(x, y, 0.0))
            .collect();
        let loops = vec![vec![0, 1, 2, 3]];
        let region = PlanarRegion {
            origin: DVec3::ZERO,
            normal: DVec3::Z,
            loops: &loops,
            max_area: None,
            min_angle: None,
        };
        assert!(matches!(
            triangulate_region(&region, &positions),
            Err(PlanarError::Crossing { .. })
        ));
    }
}
