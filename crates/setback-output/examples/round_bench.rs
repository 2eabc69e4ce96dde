//! Times rounding and meshing of large solids and prints a Markdown table.
//!
//! ```text
//! cargo run --release -p setback-output --example round_bench
//! ```
//!
//! Each model runs in a child process of its own (this binary with
//! `--one MODEL RADIUS TOLERANCE`), so that the peak resident memory it
//! reports (`VmHWM`, what `/usr/bin/time -v` calls "Maximum resident set
//! size") belongs to that model alone. Times are wall-clock seconds.

use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundOptions, Solid};
use std::time::Instant;

fn model(name: &str) -> PolygonSoup {
    let (base, arg) = name.split_once(':').unwrap_or((name, "1"));
    let n: usize = arg.parse().expect("a number after ':'");
    match base {
        "cube" => shapes::cube(1.0),
        "menger" => shapes::menger_sponge(n as u32),
        "box_grid" => shapes::box_grid(n, 1.0, 0.5),
        "pyramid" => shapes::regular_pyramid(n, 1.0, 1.5),
        "perforated" => shapes::perforated_plate(n),
        _ => panic!("unknown model {name}"),
    }
}

fn peak_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

/// Runs one model and prints one tab-separated line.
fn one(name: &str, radius: f64, tolerance: f64) {
    let t = Instant::now();
    let solid = Solid::from_soup(&model(name)).expect("a valid solid");
    let t_solid = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let options = RoundOptions {
        tolerance: Some(tolerance),
        ..RoundOptions::new(radius)
    };
    let rounded = round(&solid, &options).expect("roundable");
    let t_round = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mesh = mesh_rounded_solid(&rounded, &SolidMeshOptions::default()).expect("meshable");
    let t_mesh = t.elapsed().as_secs_f64();
    let k = setback_output::solid_mesh::resolution(&rounded, &SolidMeshOptions::default()).segments;
    let t = Instant::now();
    let mut stl = Vec::new();
    setback_output::write_stl(&mesh, &mut stl).expect("in memory");
    let t_write = t.elapsed().as_secs_f64();
    let closed = mesh.manifold_report().is_closed_manifold()
        && mesh.euler_characteristic() == solid.euler_characteristic();
    println!(
        "{name}\t{}\t{}\t{}\t{radius}\t{tolerance}\t{k}\t{}\t{}\t{t_solid:.3}\t{t_round:.3}\t{t_mesh:.3}\t{t_write:.3}\t{:.0}\t{closed}\t{:.6} (input {:.6})",
        solid.vertices().len(),
        solid.edges().len(),
        solid.faces().len(),
        mesh.positions.len(),
        mesh.triangles.len(),
        peak_mib(),
        mesh.signed_volume(),
        solid.volume(),
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 5 && args[1] == "--one" {
        one(&args[2], args[3].parse().unwrap(), args[4].parse().unwrap());
        return;
    }
    let runs = [
        ("cube", 0.1, 0.01),
        ("pyramid:4", 0.04, 0.01),
        ("pyramid:6", 0.04, 0.01),
        ("pyramid:8", 0.04, 0.01),
        ("pyramid:12", 0.04, 0.01),
        ("menger:1", 0.1, 0.01),
        ("menger:2", 0.1, 0.01),
        ("menger:3", 0.1, 0.01),
        ("menger:3", 0.1, 0.001),
        ("box_grid:10", 0.1, 0.01),
        ("box_grid:32", 0.1, 0.01),
        ("perforated:40", 0.1, 0.01),
    ];
    println!("| model | vertices | edges | faces | radius | tolerance | k | mesh vertices | triangles | solid (s) | round (s) | mesh (s) | STL (s) | total (s) | peak RSS (MiB) | closed 2-manifold | mesh volume |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|");
    let exe = std::env::current_exe().expect("own path");
    for (name, radius, tol) in runs {
        let out = std::process::Command::new(&exe)
            .args(["--one", name, &radius.to_string(), &tol.to_string()])
            .output()
            .expect("runs");
        let line = String::from_utf8_lossy(&out.stdout);
        let f: Vec<&str> = line.trim().split('\t').collect();
        if f.len() < 16 {
            println!(
                "| {name} | failed: {} |",
                String::from_utf8_lossy(&out.stderr).trim()
            );
            continue;
        }
        let total: f64 = f[9..13].iter().map(|x| x.parse::<f64>().unwrap()).sum();
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {total:.2} | {} | {} | {} |",
            f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10], f[11], f[12], f[13], f[14], f[15]
        );
    }
}
