//! Renders every catalog vertex blend (shaded and zebra) into a directory.
use setback_blend::{catalog, SetbackVertexBlend};
use setback_output::{mesh_vertex_blend, render, MeshOptions, RenderOptions, ZebraOptions};

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/gallery".into());
    std::fs::create_dir_all(&dir).unwrap();
    for ex in catalog::examples() {
        let b = SetbackVertexBlend::new(&ex.config).unwrap();
        let mesh = mesh_vertex_blend(
            &b,
            &MeshOptions {
                face_area: std::env::var("NOREFINE").ok().map_or(Some(0.02), |_| None),
                ..Default::default()
            },
        )
        .unwrap();
        let rep = mesh.manifold_report();
        println!("{} tris {} {:?}", ex.name, mesh.triangles.len(), rep);
        let mut opts = RenderOptions {
            width: 500,
            height: 400,
            ..Default::default()
        };
        opts.view_direction = (b
            .config()
            .faces
            .iter()
            .map(|f| f.normal)
            .sum::<glam::DVec3>())
        .normalize_or_zero()
            + glam::DVec3::new(0.3, -0.2, 0.1);
        render(&mesh, &opts)
            .save_png(format!("{dir}/{}.png", ex.name))
            .unwrap();
        opts.zebra = Some(ZebraOptions::default());
        render(&mesh, &opts)
            .save_png(format!("{dir}/{}-zebra.png", ex.name))
            .unwrap();
    }
}
