//! `setback examples`: the catalog, one line each, or one example in detail.

use crate::cli::ExamplesArgs;
use crate::failure::Outcome;
use crate::source::unknown_example;
use setback_blend::{catalog, SetbackVertexBlend, VertexSpec};

/// Runs the subcommand.
pub fn run(args: &ExamplesArgs) -> Outcome {
    let Some(name) = &args.name else {
        for ex in catalog::examples() {
            say!("{:<17} {}", ex.name, ex.summary);
        }
        return Ok(());
    };
    let ex = catalog::example(name).ok_or_else(|| unknown_example(name))?;
    if args.spec {
        let mut spec = VertexSpec::from_config(&ex.config);
        spec.name = Some(ex.name.to_string());
        say!("{}", spec.to_json());
        return Ok(());
    }
    let c = &ex.config;
    say!("{}: {}", ex.name, ex.summary);
    say!(
        "vertex ({}, {}, {}), fullness {}",
        c.vertex.x,
        c.vertex.y,
        c.vertex.z,
        c.fullness
    );
    say!(
        "  {:>4}  {:<28} {:>7} {:>8} {:>6} {:>6}",
        "edge",
        "direction",
        "radius",
        "setback",
        "mu",
        "run"
    );
    for (k, e) in c.edges.iter().enumerate() {
        let d = e.direction;
        say!(
            "  {k:>4}  {:<28} {:>7.3} {:>8.3} {:>6.3} {:>6.3}",
            triple(d),
            e.radius,
            e.setback,
            e.mu,
            e.run
        );
    }
    say!("  {:>4}  {:<28} sides", "face", "normal");
    for (k, f) in c.faces.iter().enumerate() {
        let n = f.normal;
        say!("  {k:>4}  {:<28} {:?}", triple(n), f.sides);
    }
    if let Ok(b) = SetbackVertexBlend::new(c) {
        let convex = b.edge_frames().iter().filter(|e| e.convex).count();
        say!(
            "{} convex and {} concave edges; the S-patch has {} sides{}",
            convex,
            c.edges.len() - convex,
            b.plan().len(),
            if ex.expect_regular {
                ""
            } else {
                " (a study of what goes wrong: not regular)"
            }
        );
    }
    Ok(())
}

/// `(x, y, z)` to three decimals, without negative zeros.
fn triple(v: glam::DVec3) -> String {
    let c = |x: f64| if x.abs() < 5e-4 { 0.0 } else { x };
    format!("({:.3}, {:.3}, {:.3})", c(v.x), c(v.y), c(v.z))
}
