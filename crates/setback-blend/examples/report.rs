//! Prints the continuity and quality report of every catalog example.
use setback_blend::catalog;
use setback_blend::SetbackVertexBlend;

fn main() {
    let filter: Option<String> = std::env::args().nth(1);
    println!(
        "{:<18} {:>3} {:>10} {:>10} {:>5} {:>9} {:>9} {:>5} {:>6} {:>16}",
        "example", "m", "gap", "angle", "cons", "minden", "minjac", "flips", "inward", "H*r range"
    );
    for ex in catalog::examples() {
        if filter.as_deref().is_some_and(|f| !ex.name.contains(f)) {
            continue;
        }
        match SetbackVertexBlend::new(&ex.config) {
            Ok(b) => {
                let b = if std::env::var("FAIR").is_ok() {
                    match b.faired() {
                        Ok(f) => f,
                        Err(e) => {
                            println!("{:<18} faired: {e}", ex.name);
                            continue;
                        }
                    }
                } else {
                    b
                };
                let r = b.report(64, 24);
                println!(
                    "{:<18} {:>3} {:>10.2e} {:>10.2e} {:>5} {:>9.2e} {:>9.2e} {:>5} {:>6} {:>7.2}..{:<7.2} mismatch {:.1e} circle {:.1e}",
                    ex.name, b.plan().len(), r.max_gap(), r.max_angle(), r.consistent(), r.regularity.min_denominator,
                    r.regularity.min_jacobian, r.regularity.flips, r.regularity.inward, r.mean_range.0, r.mean_range.1, r.shared_mismatch, r.circle_error
                );
            }
            Err(e) => println!("{:<18} error: {e}", ex.name),
        }
    }
}
