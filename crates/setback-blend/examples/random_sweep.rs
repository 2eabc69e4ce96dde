//! Builds many random vertices and counts what fails, and which recipe
//! (`setback_blend::RECIPES`) built each blend (exploration aid).
use glam::DVec3;
use setback_blend::{catalog, SetbackVertexBlend, VertexConfig};

mod common;
use common::{apex_directions, Lcg};

fn main() {
    let cases: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let mut rng = Lcg(7);
    let (mut ok, mut refused, mut bad) = (0, 0, 0);
    let mut by_recipe = [0usize; setback_blend::RECIPES.len()];
    for case in 0..cases {
        let nmax: f64 = std::env::var("NMAX").map_or(24.0, |s| s.parse().unwrap());
        let n = 3 + (rng.next() * (nmax - 2.0)) as usize;
        let star = rng.next() < 0.5 && std::env::var("CONVEX").is_err();
        let jitter: f64 = std::env::var("JITTER").map_or(0.35, |s| s.parse().unwrap());
        let (dirs, h) = apex_directions(&mut rng, n, jitter, star);
        let normals = VertexConfig::normals_from_directions(&dirs, &[]);
        let mu: f64 = std::env::var("MU").map_or(1.0 / 3.0, |s| s.parse().unwrap());
        let mut c = VertexConfig::uniform(DVec3::ZERO, &dirs, &normals, 1.0, 1.0, mu);
        c.fullness = std::env::var("FULL").map_or(0.0, |s| s.parse().unwrap());
        for e in &mut c.edges {
            e.radius = if std::env::var("EQUAL_R").is_ok() {
                1.0
            } else {
                rng.range(0.3, 1.5)
            };
        }
        let factor = if std::env::var("FACTOR").is_ok() {
            1.5
        } else {
            rng.range(1.2, 3.0)
        };
        let c = match c.with_setback_factor(factor) {
            Ok(c) => c,
            Err(e) => {
                refused += 1;
                if case < 1000 {
                    println!("case {case} n={n} refused: {e}");
                }
                continue;
            }
        };
        let mut c = c;
        if std::env::var("UNIFORM_RUN").is_ok() {
            for e in &mut c.edges {
                e.run = 1.0;
            }
        }
        if let Ok(spread) = std::env::var("SPREAD") {
            let spread: f64 = spread.parse().unwrap();
            let d = c.edges.iter().map(|e| e.setback).fold(0.0, f64::max);
            for e in &mut c.edges {
                e.setback = d * (1.0 + spread * rng.next());
            }
        }
        if std::env::var("UNIFORM_SETBACK").is_ok() {
            let d = c.edges.iter().map(|e| e.setback).fold(0.0, f64::max);
            for e in &mut c.edges {
                e.setback = d;
            }
        }
        match SetbackVertexBlend::new(&c) {
            Err(e) => {
                refused += 1;
                println!("case {case} n={n} refused: {e}");
                // DUMP=dir writes each refused vertex as a spec (for `fold_probe`).
                if let Ok(dir) = std::env::var("DUMP") {
                    let spec = setback_blend::VertexSpec::from_config(&c).to_json();
                    std::fs::write(format!("{dir}/case{case}.json"), spec)
                        .expect("DUMP is writable");
                }
            }
            Ok(b) => {
                by_recipe[b.recipe().0] += 1;
                let b = if std::env::var("FAIR").is_ok() {
                    b.faired().unwrap_or(b)
                } else {
                    b
                };
                let r = b.report(32, 16);
                let good = r.max_angle() <= 1e-10
                    && r.max_gap() <= 1e-12 * c.size()
                    && r.consistent()
                    && r.regularity.is_regular();
                if good {
                    ok += 1
                } else {
                    bad += 1;
                    if std::env::var("DETAIL").is_ok() {
                        for s in r.seams.iter().filter(|s| !s.consistent) {
                            println!("  {s:?}");
                        }
                        println!(
                            "  dirs {:?}",
                            c.edges.iter().map(|e| e.direction).collect::<Vec<_>>()
                        );
                    }
                    println!("case {case} n={n} star={star} h={h:.2} m={} angle {:.1e} gap {:.1e} cons {} reg {:?}", b.plan().len(), r.max_angle(), r.max_gap(), r.consistent(), r.regularity);
                }
            }
        }
    }
    let _ = catalog::examples;
    println!("ok {ok} refused {refused} bad {bad}; blends by recipe {by_recipe:?}");
}
