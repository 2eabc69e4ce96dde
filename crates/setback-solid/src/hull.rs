//! Convex hulls of point sets (incremental algorithm), for random convex
//! test polytopes. Output triangles; coplanar ones are merged by the builder.

use crate::PolygonSoup;
use glam::DVec3;
use std::collections::HashSet;

/// The convex hull of `points` as outward triangles, or `None` when the
/// points do not span a volume. Points on the hull's boundary but not at a
/// corner are left out. Quadratic time: meant for up to a few thousand points.
///
/// ```
/// use glam::DVec3;
/// use setback_solid::{shapes::convex_hull, Solid};
/// let corners: Vec<DVec3> = (0..8)
///     .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
///     .collect();
/// let hull = convex_hull(&corners).unwrap();
/// assert_eq!(hull.polygons.len(), 12);
/// assert_eq!(Solid::from_soup(&hull).unwrap().faces().len(), 6);
/// ```
pub fn convex_hull(points: &[DVec3]) -> Option<PolygonSoup> {
    let scale = points
        .iter()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
    let eps = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let [a, b, c, d] = initial_tetrahedron(points, eps)?;
    let mut faces: Vec<[usize; 3]> = vec![[a, b, c], [a, c, d], [a, d, b], [b, d, c]];
    // Orient outward: the fourth corner must be behind [a, b, c].
    if above(points, [a, b, c], points[d]) > 0.0 {
        for f in &mut faces {
            f.swap(1, 2);
        }
    }
    for (i, &p) in points.iter().enumerate() {
        if [a, b, c, d].contains(&i) {
            continue;
        }
        let visible: Vec<bool> = faces.iter().map(|&f| above(points, f, p) > eps).collect();
        if !visible.contains(&true) {
            continue;
        }
        let seen: HashSet<(usize, usize)> = faces
            .iter()
            .zip(&visible)
            .filter(|(_, &v)| v)
            .flat_map(|(f, _)| [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])])
            .collect();
        let mut next = Vec::with_capacity(faces.len() + 4);
        for (f, &v) in faces.iter().zip(&visible) {
            if !v {
                next.push(*f);
                continue;
            }
            // Horizon edges: visible on this side only.
            for (x, y) in [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])] {
                if !seen.contains(&(y, x)) {
                    next.push([x, y, i]);
                }
            }
        }
        faces = next;
    }
    let mut id = vec![u32::MAX; points.len()];
    let mut soup = PolygonSoup::new();
    for f in &faces {
        let tri = f.map(|v| {
            if id[v] == u32::MAX {
                id[v] = soup.add_vertex(points[v]);
            }
            id[v]
        });
        soup.add_polygon(tri);
    }
    Some(soup)
}

/// Signed distance-like measure of `p` above triangle `f` (positive on the
/// side its right-hand normal points to).
fn above(points: &[DVec3], f: [usize; 3], p: DVec3) -> f64 {
    let [a, b, c] = f.map(|i| points[i]);
    (b - a).cross(c - a).normalize_or_zero().dot(p - a)
}

/// Four points spanning a volume, chosen far apart.
fn initial_tetrahedron(points: &[DVec3], eps: f64) -> Option<[usize; 4]> {
    let farthest = |score: &dyn Fn(DVec3) -> f64| {
        (0..points.len()).max_by(|&i, &j| score(points[i]).total_cmp(&score(points[j])))
    };
    let a = farthest(&|p| -p.x)?;
    let b = farthest(&|p| p.distance(points[a]))?;
    let ab = points[b] - points[a];
    let c = farthest(&|p| ab.cross(p - points[a]).length())?;
    let normal = ab.cross(points[c] - points[a]).normalize_or_zero();
    let d = farthest(&|p| normal.dot(p - points[a]).abs())?;
    let spans = ab.length() > eps
        && ab.normalize().cross(points[c] - points[a]).length() > eps
        && normal.dot(points[d] - points[a]).abs() > eps;
    spans.then_some([a, b, c, d])
}

/// The hull of `n` pseudo-random points on the unit sphere (`n >= 4`),
/// reproducible from `seed`.
pub fn random_convex_polytope(n: usize, seed: u64) -> PolygonSoup {
    let mut state = seed ^ 0x9E37_79B9_7F4A_7C15;
    let mut uniform = move || {
        // xorshift64*: plenty for test shapes.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let points: Vec<DVec3> = (0..n.max(4))
        .map(|_| {
            let z = 2.0 * uniform() - 1.0;
            let phi = std::f64::consts::TAU * uniform();
            let r = (1.0 - z * z).sqrt();
            DVec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect();
    convex_hull(&points).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Solid;

    #[test]
    fn flat_points_have_no_hull() {
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ONE.with_z(0.0)];
        assert!(convex_hull(&flat).is_none());
        assert!(convex_hull(&[]).is_none());
    }

    #[test]
    fn random_polytopes_are_valid_convex_solids() {
        for seed in 0..20 {
            let soup = random_convex_polytope(60, seed);
            let solid = Solid::from_soup(&soup).unwrap();
            assert_eq!(solid.euler_characteristic(), 2);
            assert!(solid.edges().iter().all(|e| e.convex));
            assert!(solid.volume() > 0.0 && solid.volume() < 4.0 / 3.0 * std::f64::consts::PI);
        }
    }
}
