//! Triangle counts and measured chordal deviation of rounded solids over a
//! grid of radii and tolerances, as a Markdown table (the table of
//! `docs/meshes.md`), with the default mesh options.
//!
//! ```text
//! cargo run --release -p setback-output --example mesh_table -- [MODEL,...] [RADIUS,...] [TOLERANCE,...]
//! ```
//!
//! Defaults: `cube,menger:2`, `0.1,0.01,0.001`, `1e-2,1e-3,1e-4`. `MODEL` is
//! `cube` or `menger:N`. The deviation is measured against the exact
//! patches ([`mesh_deviation`]: edge midpoints and centroids of every
//! curved triangle); a request over the triangle limit is shown as refused.

use setback_output::solid_mesh::mesh_deviation;
use setback_output::{SolidMeshError, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundOptions, Solid};
use std::time::Instant;

fn model(name: &str) -> PolygonSoup {
    match name.split_once(':') {
        Some(("menger", n)) => shapes::menger_sponge(n.parse().expect("a level")),
        _ if name == "cube" => shapes::cube(1.0),
        _ => panic!("unknown model {name}: use cube or menger:N"),
    }
}

fn list<T: std::str::FromStr>(arg: Option<&String>, default: &str) -> Vec<T> {
    arg.map_or(default, |s| s.as_str())
        .split(',')
        .map(|s| {
            s.parse()
                .unwrap_or_else(|_| panic!("{s:?} is not a number"))
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let models: Vec<String> = list(args.get(1), "cube,menger:2");
    let radii: Vec<f64> = list(args.get(2), "0.1,0.01,0.001");
    let tolerances: Vec<f64> = list(args.get(3), "1e-2,1e-3,1e-4");
    println!("| model | radius | tolerance | triangles | vertex / edge / face blends | deviation | deviation / tolerance | mesh and measure (s) |");
    println!("|---|---:|---:|---:|---|---:|---:|---:|");
    for name in &models {
        let solid = Solid::from_soup(&model(name)).expect("a valid solid");
        for &radius in &radii {
            let rounded = round(&solid, &RoundOptions::new(radius)).expect("roundable");
            for &tolerance in &tolerances {
                let options = SolidMeshOptions {
                    tolerance: Some(tolerance),
                    ..SolidMeshOptions::default()
                };
                let t = Instant::now();
                match mesh_deviation(&rounded, &options) {
                    Ok(dev) => {
                        let [v, e, f] = dev.triangles;
                        println!(
                            "| {name} | {radius} | {tolerance:e} | {} | {v} / {e} / {f} | {:.3e} | {:.2} | {:.2} |",
                            v + e + f,
                            dev.max(),
                            dev.max() / tolerance,
                            t.elapsed().as_secs_f64()
                        );
                    }
                    Err(SolidMeshError::TooManyTriangles { estimate, .. }) => println!(
                        "| {name} | {radius} | {tolerance:e} | refused: about {estimate:.2e} | | | | |"
                    ),
                    Err(e) => println!("| {name} | {radius} | {tolerance:e} | failed: {e} | | | | |"),
                }
            }
        }
    }
}
