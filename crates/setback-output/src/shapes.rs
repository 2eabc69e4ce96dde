//! Small closed meshes built from scratch, for examples and tests.
//!
//! Vertices are welded (shared between triangles) and normals point away from
//! the origin, so every shape passes [`Mesh::validate`] and is a closed
//! manifold according to [`Mesh::manifold_report`].

use crate::mesh::{Mesh, MeshGroup, PatchKind};
use glam::DVec3;
use std::collections::HashMap;

/// The regular tetrahedron with corners `(1,1,1)`, `(1,-1,-1)`, `(-1,1,-1)`,
/// `(-1,-1,1)`: four triangles in one [`PatchKind::Face`] group `"f0"`.
pub fn tetrahedron() -> Mesh {
    let positions = vec![
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(1.0, -1.0, -1.0),
        DVec3::new(-1.0, 1.0, -1.0),
        DVec3::new(-1.0, -1.0, 1.0),
    ];
    let triangles = vec![[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    let groups = vec![face_group("f0", 0..4)];
    convex(positions, triangles, groups)
}

/// The cube `[-1, 1]³`: twelve triangles, two per face, in six
/// [`PatchKind::Face`] groups `"f0"`…`"f5"`.
pub fn cube() -> Mesh {
    let positions = (0..8)
        .map(|i| {
            let s = |bit: u32| if i >> bit & 1 == 1 { 1.0 } else { -1.0 };
            DVec3::new(s(0), s(1), s(2))
        })
        .collect();
    // Each face as a quad of corner numbers (bit 0 = x, bit 1 = y, bit 2 = z).
    let quads = [
        [0, 2, 6, 4],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 1, 3, 2],
        [4, 5, 7, 6],
    ];
    let triangles = quads
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    let groups = (0..6)
        .map(|f| face_group(&format!("f{f}"), 2 * f..2 * f + 2))
        .collect();
    convex(positions, triangles, groups)
}

/// The unit sphere as an octahedron whose faces are cut into `segments²`
/// triangles (at least one) and projected onto the sphere.
///
/// There is one group per octant, `"o0"`…`"o7"`, whose kinds cycle through
/// face, edge blend and vertex blend so that every [`PatchKind`] appears;
/// seams between groups share their vertices, as in a blended solid.
pub fn sphere(segments: u32) -> Mesh {
    let n = segments.max(1) as i32;
    let mut index: HashMap<[i32; 3], u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut groups = Vec::new();
    for octant in 0..8 {
        let sign = |bit: i32| if octant >> bit & 1 == 1 { -1 } else { 1 };
        let (sx, sy, sz) = (sign(0), sign(1), sign(2));
        // Grid point (a, b) of the face has integer coordinates (a, b, n - a - b),
        // signed; the integer triple names the vertex exactly, so seams weld.
        let mut vertex = |a: i32, b: i32| {
            let key = [sx * a, sy * b, sz * (n - a - b)];
            *index.entry(key).or_insert_with(|| {
                let p = DVec3::new(key[0] as f64, key[1] as f64, key[2] as f64);
                positions.push(p.normalize());
                positions.len() as u32 - 1
            })
        };
        let start = triangles.len();
        for a in 0..n {
            for b in 0..n - a {
                triangles.push([vertex(a, b), vertex(a + 1, b), vertex(a, b + 1)]);
                if a + b + 2 <= n {
                    triangles.push([vertex(a + 1, b), vertex(a + 1, b + 1), vertex(a, b + 1)]);
                }
            }
        }
        groups.push(MeshGroup {
            name: format!("o{octant}"),
            kind: PatchKind::ALL[octant as usize % 3],
            triangles: start..triangles.len(),
        });
    }
    convex(positions, triangles, groups)
}

fn face_group(name: &str, triangles: std::ops::Range<usize>) -> MeshGroup {
    MeshGroup {
        name: name.to_owned(),
        kind: PatchKind::Face,
        triangles,
    }
}

/// Assembles a mesh of a convex shape around the origin: turns every triangle
/// counter-clockwise seen from outside and sets normals to the radial direction.
fn convex(positions: Vec<DVec3>, mut triangles: Vec<[u32; 3]>, groups: Vec<MeshGroup>) -> Mesh {
    for t in &mut triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        if (b - a).cross(c - a).dot(a + b + c) < 0.0 {
            t.swap(1, 2);
        }
    }
    Mesh {
        normals: positions.iter().map(|p| p.normalize()).collect(),
        positions,
        triangles,
        groups,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_is_closed_and_round() {
        for segments in [1, 2, 7] {
            let m = sphere(segments);
            let n = segments as usize;
            assert_eq!(m.triangles.len(), 8 * n * n);
            assert!(m.validate().is_ok());
            assert!(m.manifold_report().is_closed_manifold(), "{segments}");
            assert_eq!(m.euler_characteristic(), 2);
            assert!(m.signed_volume() > 0.0);
            assert!(m.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-15));
        }
        let fine = sphere(32);
        let exact = 4.0 / 3.0 * std::f64::consts::PI;
        assert!((fine.signed_volume() - exact).abs() < 0.01 * exact);
    }
}
