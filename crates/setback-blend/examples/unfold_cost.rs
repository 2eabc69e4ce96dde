//! What unfolding costs: regular 24-edge pyramid apexes with one edge's
//! setback scaled, so that the fixed rules' patch folds; each is unfolded
//! (with the number of moved points) or refused, and timed.
//!
//! `cargo run --release -p setback-blend --example unfold_cost`
use setback_blend::{catalog, Rule, SetbackVertexBlend};
use std::time::Instant;

fn main() {
    println!("| edges | setback factor | result | seconds |");
    println!("|---:|---:|---|---:|");
    for n in [12usize, 24] {
        for factor in [0.7, 0.75, 0.8, 2.5, 4.0, 6.0] {
            let mut c = catalog::regular_pyramid(n);
            c.edges[0].setback *= factor;
            let start = Instant::now();
            let result = SetbackVertexBlend::new(&c);
            let seconds = start.elapsed().as_secs_f64();
            let what = match result {
                Ok(b) => {
                    let moved = b
                        .rules
                        .iter()
                        .filter(|r| matches!(r, Rule::Unfold(_)))
                        .count();
                    match moved {
                        0 => "regular as built".to_string(),
                        _ => format!("unfolded ({moved} points moved)"),
                    }
                }
                Err(e) => format!("refused: {}", e.to_string().split(':').next().unwrap_or("")),
            };
            println!("| {n} | {factor} | {what} | {seconds:.3} |");
        }
    }
}
