//! S-patch evaluation throughput (criterion).
//!
//! `cargo bench -p setback-spatch --bench spatch -- --warm-up-time 1 --measurement-time 2`
//!
//! Groups (throughput in elements = points, or samples x patches):
//! `point` (one `RationalSPatch::point` per point), `points_into` (the
//! batched, vectorised position kernel), `naive` (the textbook evaluator),
//! `jet` (point and exact first partials, one point per call, with
//! compensated sums), `jet_plain_sums` (its baseline: the same terms summed
//! plainly), `jets_into`
//! (the same, batched), `tessellate_single` (`tessellate_with`: exact jets at
//! every sample of the ring sampling with 16 segments per side) and
//! `tessellate_batch` (64 patches through one `BasisTable`). The
//! `spatch_table` example prints the same cases as one Markdown table with
//! GFLOP/s.

#[path = "common/mod.rs"]
mod common;

use common::{random_patch, random_points, Rng, BATCH, CASES, SEGMENTS};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use setback_spatch::glam::DVec3;
use setback_spatch::{
    tessellate_with, BasisTable, DomainSampling, Dual2, NaiveSPatch, RationalSPatch, SurfaceJet,
};
use std::hint::black_box;

fn label(m: usize, n: usize) -> String {
    format!("m{m}_n{n}")
}

fn positions(c: &mut Criterion) {
    let mut rng = Rng::new(7);
    for (m, n) in CASES {
        let patch = random_patch(m, n, &mut rng);
        let points = random_points(patch.domain(), 4096, &mut rng);
        let mut out = vec![DVec3::ZERO; points.len()];
        let naive = NaiveSPatch::new(&patch);
        let id = label(m, n);

        let mut g = c.benchmark_group("point");
        g.throughput(Throughput::Elements(points.len() as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                for &p in &points {
                    black_box(patch.point(black_box(p)));
                }
            })
        });
        g.finish();

        let mut g = c.benchmark_group("points_into");
        g.throughput(Throughput::Elements(points.len() as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                patch.points_into(black_box(&points), &mut out);
                black_box(&out);
            })
        });
        g.finish();

        let mut g = c.benchmark_group("naive");
        g.throughput(Throughput::Elements(256));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                for &p in &points[..256] {
                    black_box(naive.point(black_box(p)));
                }
            })
        });
        g.finish();

        let zero = SurfaceJet {
            point: DVec3::ZERO,
            du: DVec3::ZERO,
            dv: DVec3::ZERO,
        };
        let mut jets = vec![zero; points.len()];
        let mut g = c.benchmark_group("jets_into");
        g.throughput(Throughput::Elements(points.len() as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                patch.jets_into(black_box(&points), &mut jets);
                black_box(&jets);
            })
        });
        g.finish();

        let mut g = c.benchmark_group("jet");
        g.throughput(Throughput::Elements(points.len() as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                for &p in &points {
                    black_box(patch.jet(black_box(p)));
                }
            })
        });
        g.finish();

        // The baseline for `jet`: the same terms with plain sums (the
        // homogeneous point alone, without the final division).
        let mut g = c.benchmark_group("jet_plain_sums");
        g.throughput(Throughput::Elements(points.len() as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                for &p in &points {
                    let (x, y) = (Dual2::var_x(p.x), Dual2::var_y(p.y));
                    black_box(patch.homogeneous(black_box(x), black_box(y)));
                }
            })
        });
        g.finish();
    }
}

fn tessellation(c: &mut Criterion) {
    let mut rng = Rng::new(8);
    for (m, n) in CASES {
        let patches: Vec<RationalSPatch> =
            (0..BATCH).map(|_| random_patch(m, n, &mut rng)).collect();
        let refs: Vec<&RationalSPatch> = patches.iter().collect();
        let sampling = DomainSampling::new(patches[0].domain(), SEGMENTS);
        let s = sampling.len();
        let id = label(m, n);

        let mut g = c.benchmark_group("tessellate_single");
        g.throughput(Throughput::Elements(s as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| black_box(tessellate_with(&patches[0], &sampling)))
        });
        g.finish();

        let table = BasisTable::new(&sampling, m, n);
        let mut positions = vec![DVec3::ZERO; s * BATCH];
        let mut normals = vec![DVec3::ZERO; s * BATCH];
        let mut g = c.benchmark_group("tessellate_batch");
        g.throughput(Throughput::Elements((s * BATCH) as u64));
        g.bench_function(BenchmarkId::from_parameter(&id), |b| {
            b.iter(|| {
                table.evaluate_into(&refs, &mut positions, &mut normals);
                black_box((&positions, &normals));
            })
        });
        g.finish();
    }
}

criterion_group!(benches, positions, tessellation);
criterion_main!(benches);
