//! Prints the S-patch performance table as Markdown, measured in one process.
//!
//! `cargo run --release -p setback-spatch --example spatch_table`
//!
//! Each rate is the best of 5 rounds of repeated runs (at least 0.15 s each)
//! with `std::time::Instant`. Positions and derivatives are at random
//! interior points of the regular m-gon; tessellation is at the ring
//! sampling with 16 segments per side. The batch path evaluates 64 patches
//! through one `BasisTable`; its GFLOP/s counts the matrix product's
//! `2 * 3S * K * 4P` flops over the whole call (projection included in the time).

#[path = "../benches/common/mod.rs"]
mod common;

use common::{clock_ghz, random_patch, random_points, Rng, BATCH, CASES, SEGMENTS};
use setback_spatch::glam::DVec3;
use setback_spatch::{
    position_flops, tessellate_with, BasisTable, DomainSampling, NaiveSPatch, RationalSPatch,
    SurfaceJet,
};
use std::hint::black_box;
use std::time::Instant;

/// Items per second of `run`, which processes `items` items: best of 5 rounds.
fn rate(items: usize, mut run: impl FnMut()) -> f64 {
    run(); // warm up
    let mut best = 0.0f64;
    for _ in 0..5 {
        let start = Instant::now();
        let mut reps = 0usize;
        while start.elapsed().as_secs_f64() < 0.15 {
            run();
            reps += 1;
        }
        best = best.max((reps * items) as f64 / start.elapsed().as_secs_f64());
    }
    best
}

fn si(x: f64) -> String {
    if x >= 1e9 {
        format!("{:.2} G", x / 1e9)
    } else if x >= 1e6 {
        format!("{:.2} M", x / 1e6)
    } else if x >= 1e3 {
        format!("{:.1} k", x / 1e3)
    } else {
        format!("{x:.0}")
    }
}

fn main() {
    let ghz = clock_ghz().unwrap_or(2.6);
    let peak = 16.0 * ghz; // 2 FMA units x 4 lanes (AVX2) x 2 flops, one core
    let avx512 = std::arch::is_x86_feature_detected!("avx512f");
    println!(
        "Clock {ghz:.3} GHz (/proc/cpuinfo); assumed one-core DP peak {peak:.1} GFLOP/s \
         (AVX2 + FMA: 2 FMA units x 4 lanes x 2 = 16 flop/cycle). The CPU {} AVX-512 \
         (dgemm of the matrixmultiply crate uses it when present; with two 512-bit FMA \
         units the peak would be {:.1} GFLOP/s, the last column).\n",
        if avx512 { "has" } else { "does not have" },
        2.0 * peak
    );
    println!("| m | n | K | flop/pt | point (pt/s) | points_into (pt/s) | naive (pt/s) | point / naive | points_into / naive | jet (pt/s) | jets_into (pt/s) | tessellate_with (samples/s) | batch, {BATCH} patches (samples/s) | batch GFLOP/s | % of AVX2 peak | % of AVX-512 peak |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut rng = Rng::new(7);
    for (m, n) in CASES {
        let patch = random_patch(m, n, &mut rng);
        let domain = patch.domain().clone();
        let points = random_points(&domain, 4096, &mut rng);
        let mut out = vec![DVec3::ZERO; points.len()];
        let naive = NaiveSPatch::new(&patch);

        let point = rate(points.len(), || {
            for &p in &points {
                black_box(patch.point(black_box(p)));
            }
        });
        let batch_points = rate(points.len(), || {
            patch.points_into(black_box(&points), &mut out);
            black_box(&out);
        });
        let naive_rate = rate(256, || {
            for &p in &points[..256] {
                black_box(naive.point(black_box(p)));
            }
        });
        let jet = rate(points.len(), || {
            for &p in &points {
                black_box(patch.jet(black_box(p)));
            }
        });
        let zero = SurfaceJet {
            point: DVec3::ZERO,
            du: DVec3::ZERO,
            dv: DVec3::ZERO,
        };
        let mut jet_out = vec![zero; points.len()];
        let jets = rate(points.len(), || {
            patch.jets_into(black_box(&points), &mut jet_out);
            black_box(&jet_out);
        });
        let sampling = DomainSampling::new(&domain, SEGMENTS);
        let s = sampling.len();
        let single = rate(s, || {
            black_box(tessellate_with(&patch, &sampling));
        });
        let patches: Vec<RationalSPatch> =
            (0..BATCH).map(|_| random_patch(m, n, &mut rng)).collect();
        let refs: Vec<&RationalSPatch> = patches.iter().collect();
        let table = BasisTable::new(&sampling, m, n);
        let mut positions = vec![DVec3::ZERO; s * BATCH];
        let mut normals = vec![DVec3::ZERO; s * BATCH];
        let batch = rate(s * BATCH, || {
            table.evaluate_into(&refs, &mut positions, &mut normals);
            black_box((&positions, &normals));
        });
        let gflops = batch / (s * BATCH) as f64 * table.product_flops(BATCH) / 1e9;
        println!(
            "| {m} | {n} | {} | {} | {} | {} | {} | {:.0}x | {:.0}x | {} | {} | {} | {} | {:.1} | {:.0}% | {:.0}% |",
            patch.control().len(),
            position_flops(m, n),
            si(point),
            si(batch_points),
            si(naive_rate),
            point / naive_rate,
            batch_points / naive_rate,
            si(jet),
            si(jets),
            si(single),
            si(batch),
            gflops,
            100.0 * gflops / peak,
            50.0 * gflops / peak
        );
    }
}
