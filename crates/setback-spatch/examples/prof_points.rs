#[path = "../benches/common/mod.rs"]
mod common;
use common::*;
use setback_spatch::glam::DVec3;
fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let mut rng = Rng::new(7);
    let patch = random_patch(6, 3, &mut rng);
    let points = random_points(patch.domain(), 4096, &mut rng);
    let mut out = vec![DVec3::ZERO; points.len()];
    let mut acc = 0.0;
    for _ in 0..2000 {
        if mode == "single" {
            for &p in &points {
                acc += patch.point(p).x;
            }
        } else {
            patch.points_into(&points, &mut out);
            acc += out[7].x;
        }
    }
    println!("{acc}");
}
