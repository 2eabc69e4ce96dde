//! Renders a contact sheet of the test sphere in every style, with timings:
//! `cargo run --release --example render_gallery -- OUT.png`.

use glam::DVec3;
use setback_output::{render, shapes, sheet, RenderOptions, ZebraOptions};
use std::time::Instant;

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "gallery.png".into());

    // Full size: a 100k-triangle sphere at 1000×800, supersample 3.
    let big = shapes::sphere(112);
    for zebra in [None, Some(ZebraOptions::default())] {
        let options = RenderOptions {
            zebra,
            ..RenderOptions::default()
        };
        let start = Instant::now();
        let image = render(&big, &options);
        println!(
            "{} triangles, {}x{} ×{}, zebra {}: {:.0} ms",
            big.triangles.len(),
            image.width,
            image.height,
            options.supersample,
            options.zebra.is_some(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }

    let mesh = shapes::sphere(10);
    let octahedron_net: Vec<[DVec3; 2]> = {
        let axes = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            -DVec3::X,
            -DVec3::Y,
            -DVec3::Z,
        ];
        let mut lines = Vec::new();
        for (i, a) in axes.iter().enumerate() {
            for b in &axes[i + 1..] {
                if a.dot(*b) == 0.0 {
                    lines.push([*a * 1.15, *b * 1.15]);
                }
            }
        }
        lines
    };
    let mut inside_out = mesh.clone();
    inside_out.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    inside_out.groups.truncate(4);
    let small = RenderOptions {
        width: 400,
        height: 320,
        ..RenderOptions::default()
    };
    let cases = [
        ("shaded", &mesh, small.clone()),
        (
            "zebra",
            &mesh,
            RenderOptions {
                zebra: Some(ZebraOptions::default()),
                ..small.clone()
            },
        ),
        (
            "edges + seams",
            &mesh,
            RenderOptions {
                draw_edges: true,
                draw_seams: true,
                ..small.clone()
            },
        ),
        (
            "control net",
            &mesh,
            RenderOptions {
                overlay_lines: octahedron_net,
                draw_seams: true,
                ..small.clone()
            },
        ),
        ("inside out", &inside_out, small.clone()),
        (
            "big sphere, zebra 24",
            &big,
            RenderOptions {
                zebra: Some(ZebraOptions {
                    stripes: 24,
                    direction: DVec3::new(0.3, 0.0, 1.0),
                }),
                ..small.clone()
            },
        ),
    ];
    let pictures: Vec<_> = cases
        .into_iter()
        .map(|(name, m, o)| {
            (
                render(m, &o),
                format!("{name}\n{} triangles", m.triangles.len()),
            )
        })
        .collect();
    sheet(&pictures, 3).save_png(&out)?;
    println!("wrote {out}");
    Ok(())
}
