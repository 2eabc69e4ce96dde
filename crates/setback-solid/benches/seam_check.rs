//! The seam check of a rounded solid (`menger:2`, radius 0.1, 9168 seams
//! at 17 parameters): the exact model built from the rounding, and the
//! check itself, against the rounding it checks in the same run.
//!
//! `cargo bench -p setback-solid --bench seam_check`

use criterion::{criterion_group, criterion_main, Criterion};
use setback_solid::{round, shapes, RoundOptions, Solid};
use std::hint::black_box;

/// The parameters per seam of `setback round`'s check.
const SAMPLES: usize = 16;

fn seam_check(c: &mut Criterion) {
    let solid = Solid::from_soup(&shapes::menger_sponge(2)).expect("a valid solid");
    let options = RoundOptions::new(0.1);
    let rounded = round(&solid, &options).expect("menger:2 rounds");
    let model = rounded.to_exact_model();
    let mut group = c.benchmark_group("seam_check");
    group.sample_size(10);
    group.bench_function("round menger:2", |b| {
        b.iter(|| round(black_box(&solid), &options).unwrap())
    });
    group.bench_function("exact model", |b| {
        b.iter(|| black_box(&rounded).to_exact_model())
    });
    group.bench_function("check", |b| b.iter(|| black_box(&model).check(SAMPLES)));
    group.finish();
}

criterion_group!(benches, seam_check);
criterion_main!(benches);
