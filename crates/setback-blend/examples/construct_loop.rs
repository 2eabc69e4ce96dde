//! Builds the bench's regular pyramid apexes many times in a loop, for a
//! profiler or a cycle counter (user-mode cycles do not depend on what else
//! runs on the machine, unlike wall time):
//!
//! ```text
//! perf stat -e cycles:u target/release/examples/construct_loop 6 2000 checked
//! perf record -g target/release/examples/construct_loop 6 2000 checked
//! ```
//!
//! Arguments: edges (default 3), vertices (default 1000), and `checked`
//! (the regularity check, the default) or `unchecked`.

use setback_blend::catalog::regular_pyramid;
use setback_blend::{BlendOptions, SetbackVertexBlend};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let edges: usize = args.get(1).map_or(3, |a| a.parse().expect("edges"));
    let count: usize = args.get(2).map_or(1000, |a| a.parse().expect("vertices"));
    let options = BlendOptions {
        check_regularity: args.get(3).is_none_or(|a| a != "unchecked"),
    };
    let config = regular_pyramid(edges);
    let t = Instant::now();
    for _ in 0..count {
        black_box(SetbackVertexBlend::with_options(black_box(&config), &options).expect("regular"));
    }
    let per = t.elapsed().as_secs_f64() / count as f64;
    println!(
        "{edges} edges, {count} vertices, {}: {:.1} us per vertex (wall)",
        if options.check_regularity {
            "checked"
        } else {
            "unchecked"
        },
        per * 1e6
    );
}
