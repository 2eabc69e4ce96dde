//! No mesh makes a writer or the renderer panic: invalid ones are errors.

use glam::DVec3;
use proptest::prelude::*;
use setback_output::{render, write_mesh, Mesh, MeshGroup, OutputFormat, PatchKind, RenderOptions};

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -2.0..2.0f64,
        1 => Just(0.0),
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, 1e300, -1e-300]),
    ]
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// Meshes that are often, but not always, valid.
fn mesh() -> impl Strategy<Value = Mesh> {
    (0usize..12)
        .prop_flat_map(|n| {
            (
                prop::collection::vec(vec3(), n),
                prop::collection::vec(vec3(), n.saturating_sub(1)..=n),
                prop::collection::vec(prop::array::uniform3(0..(n as u32 + 2)), 0..20),
                prop::collection::vec((0usize..25, 0usize..25, 0usize..3), 0..4),
            )
        })
        .prop_map(|(positions, normals, triangles, groups)| Mesh {
            positions,
            normals,
            triangles,
            groups: groups
                .into_iter()
                .enumerate()
                .map(|(k, (a, b, kind))| MeshGroup {
                    name: format!("g {k}"),
                    kind: PatchKind::ALL[kind],
                    triangles: a.min(b)..a.max(b),
                })
                .collect(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn writers_and_renderer_never_panic(mesh in mesh()) {
        let valid = mesh.validate().is_ok();
        // (PNG output is the renderer at full size: checked small below.)
        for format in OutputFormat::ALL.into_iter().filter(|&f| f != OutputFormat::Png) {
            let result = write_mesh(&mesh, format, Vec::new());
            // Exact JSON and STEP are not mesh formats: always refused.
            if matches!(format, OutputFormat::Json | OutputFormat::Step) {
                prop_assert!(result.is_err());
            } else {
                prop_assert_eq!(result.is_ok(), valid, "{:?}", format);
            }
        }
        let options = RenderOptions { width: 24, height: 16, supersample: 2, draw_edges: true, draw_seams: true,
            overlay_lines: mesh.positions.windows(2).map(|w| [w[0], w[1]]).collect(), ..RenderOptions::default() };
        let image = render(&mesh, &options);
        prop_assert_eq!(image.pixels.len(), 24 * 16);
        let _ = (mesh.manifold_report(), mesh.euler_characteristic(), mesh.area(), mesh.signed_volume());
    }
}
