//! Construction time per vertex: the edge blends and the S-patch, with and
//! without the regularity check, for m = 6, 12, 24 sides (3, 6, 12 edges),
//! and 48 sides (24 edges: the fold search runs from 9 edges on).
//!
//! `cargo bench -p setback-blend --bench construct` (one core:
//! `RAYON_NUM_THREADS=1 cargo bench ...`)

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use setback_blend::catalog::regular_pyramid;
use setback_blend::{BlendOptions, SetbackVertexBlend};
use std::hint::black_box;

fn construct(c: &mut Criterion) {
    let mut group = c.benchmark_group("construct");
    for edges in [3, 6, 12, 24] {
        if edges == 24 {
            // A third of a second per checked vertex.
            group.sample_size(10);
        }
        let config = regular_pyramid(edges);
        let m = 2 * edges;
        let unchecked = BlendOptions {
            check_regularity: false,
        };
        // On a thread of rayon's pool, as `round` builds its vertices: the
        // check's parts in parallel from 12 sides on, the other core free.
        group.bench_with_input(BenchmarkId::new("unchecked", m), &config, |b, c| {
            rayon::scope(|_| {
                b.iter(|| SetbackVertexBlend::with_options(black_box(c), &unchecked).unwrap())
            })
        });
        group.bench_with_input(BenchmarkId::new("checked", m), &config, |b, c| {
            rayon::scope(|_| b.iter(|| SetbackVertexBlend::new(black_box(c)).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, construct);
criterion_main!(benches);
