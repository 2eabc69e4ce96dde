//! Triangle counts per patch kind, chordal deviation and meshing time of
//! one rounded solid, with the default mesh options, and with the S-patches'
//! ring sampling alone (the baseline of their refinement, in the same run).
//!
//! ```text
//! cargo run --release -p setback-output --example mesh_stats -- MODEL RADIUS [TOLERANCE|-] [MAX_ASPECT] [SEGMENTS]
//! ```
//!
//! `MODEL` is `cube`, `menger:N`, `box_grid:N`, `pyramid:N` or `hull:N:SEED`
//! (the convex hull of N random points, `shapes::random_convex_polytope`);
//! for `hull` the radius is relative to the shortest edge. The tolerance
//! defaults to the rounded solid's (1 % of the smallest radius).

use setback_output::solid_mesh::{mesh_deviation, resolution};
use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundOptions, RoundedSolid, Solid};
use std::time::Instant;

fn model(name: &str) -> PolygonSoup {
    let parts: Vec<&str> = name.split(':').collect();
    let n = |i: usize| -> u64 { parts.get(i).map_or(1, |s| s.parse().expect("a number")) };
    match parts[0] {
        "cube" => shapes::cube(1.0),
        "menger" => shapes::menger_sponge(n(1) as u32),
        "box_grid" => shapes::box_grid(n(1) as usize, 1.0, 0.5),
        "pyramid" => shapes::regular_pyramid(n(1) as usize, 1.0, 1.5),
        "hull" => shapes::random_convex_polytope(n(1) as usize, n(2)),
        _ => panic!("unknown model {name}"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("cube", String::as_str);
    let mut radius: f64 = args.get(2).map_or(0.1, |s| s.parse().expect("a radius"));
    let solid = Solid::from_soup(&model(name)).expect("a valid solid");
    if name.starts_with("hull") {
        let p = solid.vertices();
        let shortest = solid
            .edges()
            .iter()
            .map(|e| p[e.a as usize].distance(p[e.b as usize]))
            .fold(f64::INFINITY, f64::min);
        radius *= shortest;
    }
    let options = RoundOptions {
        tolerance: args
            .get(3)
            .filter(|s| s.as_str() != "-")
            .map(|s| s.parse().expect("a tolerance")),
        ..RoundOptions::new(radius)
    };
    let rounded = round(&solid, &options).expect("roundable");
    let mut mesh_options = SolidMeshOptions::default();
    if let Some(a) = args.get(4) {
        mesh_options.max_aspect = a.parse().expect("an aspect");
    }
    if let Some(k) = args.get(5) {
        mesh_options.segments = Some(k.parse().expect("a segment count"));
    }
    // The ring sampling alone first: the baseline of the refinement.
    let ring = SolidMeshOptions {
        refine_vertex_blends: false,
        ..mesh_options
    };
    let base = report(name, "ring sampling", &solid, &rounded, &ring);
    let refined = report(name, "refined S-patches", &solid, &rounded, &mesh_options);
    println!(
        "refined / ring: {:.2}x the meshing time, {:.2}x the triangles",
        refined.0 / base.0,
        refined.1 as f64 / base.1 as f64
    );
}

/// Meshes, prints the statistics; returns the meshing time and triangles.
fn report(
    name: &str,
    label: &str,
    solid: &Solid,
    rounded: &RoundedSolid,
    mesh_options: &SolidMeshOptions,
) -> (f64, usize) {
    println!("{label}:");
    let t = Instant::now();
    let mesh = mesh_rounded_solid(rounded, mesh_options).expect("meshable");
    let t_mesh = t.elapsed().as_secs_f64();
    let closed = mesh.manifold_report().is_closed_manifold()
        && mesh.euler_characteristic() == solid.euler_characteristic();
    let dev = mesh_deviation(rounded, mesh_options).expect("meshable");
    // Triangle quality per kind: the smallest angle, and the largest angle
    // between a triangle's facet normal and its vertices' exact normals
    // (what smooth shading shows).
    for kind in setback_output::PatchKind::ALL {
        let (mut min_angle, mut normal_angle) = (180f64, 0f64);
        for g in mesh.groups.iter().filter(|g| g.kind == kind) {
            for t in g.triangles.clone() {
                let p = mesh.triangles[t].map(|i| mesh.positions[i as usize]);
                for c in 0..3 {
                    let (a, b) = (p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]);
                    min_angle = min_angle.min(a.angle_between(b).to_degrees());
                }
                if let Some(f) = mesh.triangle_normal(t) {
                    for &i in &mesh.triangles[t] {
                        let n = mesh.normals[i as usize];
                        normal_angle = normal_angle.max(f.angle_between(n).to_degrees());
                    }
                }
            }
        }
        println!("  {kind}: smallest angle {min_angle:.2} deg, facet vs vertex normals up to {normal_angle:.2} deg");
    }
    let res = resolution(rounded, mesh_options);
    println!(
        "{name} r={:.4e} tol={:.3e} k={} tris={} (vertex {} edge {} face {}) dev: vertex {:.3e} edge {:.3e} ({:.2} x tol) mesh {t_mesh:.3}s closed={closed}",
        rounded.radius_range().0,
        res.tolerance,
        res.segments,
        mesh.triangles.len(),
        dev.triangles[0],
        dev.triangles[1],
        dev.triangles[2],
        dev.vertex_blends,
        dev.edge_blends,
        dev.max() / res.tolerance,
    );
    (t_mesh, mesh.triangles.len())
}
