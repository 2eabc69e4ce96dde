//! Meshes of every catalog vertex blend are conforming: every interior
//! edge is used by exactly two triangles in opposite directions, no
//! triangle is degenerate, seam vertices are shared, normals are unit and
//! come from the exact surfaces.

use setback_blend::{catalog, SetbackVertexBlend};
use setback_output::{mesh_vertex_blend, MeshOptions, PatchKind};

#[test]
fn catalog_meshes_are_conforming_and_well_shaped() {
    for ex in catalog::examples() {
        let blend = SetbackVertexBlend::new(&ex.config).unwrap();
        for options in [
            MeshOptions::default(),
            MeshOptions {
                segments: 5,
                along: 2,
                face_area: None,
            },
        ] {
            let mesh = mesh_vertex_blend(&blend, &options).unwrap();
            mesh.validate().unwrap();
            let rep = mesh.manifold_report();
            assert_eq!(rep.nonmanifold_edges, 0, "{}: {rep:?}", ex.name);
            assert_eq!(rep.misoriented_edges, 0, "{}: {rep:?}", ex.name);
            assert_eq!(rep.degenerate_triangles, 0, "{}: {rep:?}", ex.name);
            // The open boundary is only the far ends: no seam is left open.
            // A disc has Euler characteristic 1.
            assert_eq!(mesh.euler_characteristic(), 1, "{}", ex.name);
            for n in &mesh.normals {
                assert!((n.length() - 1.0).abs() < 1e-9, "{}: normal {n:?}", ex.name);
            }
            let kinds = mesh.triangle_kinds();
            for kind in [
                PatchKind::Face,
                PatchKind::EdgeBlend,
                PatchKind::VertexBlend,
            ] {
                assert!(kinds.contains(&kind));
            }
        }
    }
}

#[test]
fn mesh_normals_agree_with_the_triangles() {
    // Exact normals point the way the triangles wind: outward.
    let blend = SetbackVertexBlend::new(&catalog::example("threebeam").unwrap().config).unwrap();
    let mesh = mesh_vertex_blend(&blend, &MeshOptions::default()).unwrap();
    for t in 0..mesh.triangles.len() {
        let facet = mesh.triangle_normal(t).unwrap();
        for &i in &mesh.triangles[t] {
            assert!(facet.dot(mesh.normals[i as usize]) > 0.5, "triangle {t}");
        }
    }
}
