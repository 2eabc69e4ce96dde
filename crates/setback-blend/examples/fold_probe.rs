//! Where does a vertex blend fold, and what do the later recipes do to it?
//! Reads vertex specs (e.g. written by `DUMP=dir random_sweep`), builds each
//! with the paper's rules alone (no regularity check) and prints where the
//! check's neighbouring samples turn apart, then builds it as `new` does
//! and compares (exploration aid).
//!
//! `cargo run --release -p setback-blend --example fold_probe -- case37.json ...`
//! (`RINGS=24` for a finer look than the check's 8 rings; `NEW=1` shows
//! the same for the blend `new` returns).
use glam::DVec3;
use setback_blend::{BlendOptions, Sampling, SetbackVertexBlend, VertexSpec};

fn main() {
    let rings: usize = std::env::var("RINGS").map_or(8, |s| s.parse().unwrap());
    for path in std::env::args().skip(1) {
        let text = std::fs::read_to_string(&path).expect("readable spec");
        let config = VertexSpec::from_json(&text).unwrap().to_config().unwrap();
        let options = BlendOptions {
            check_regularity: false,
        };
        let fixed = SetbackVertexBlend::with_options(&config, &options).unwrap();
        println!(
            "{path}: {} edges, m {}, paper's rules: {:?}",
            config.edges.len(),
            fixed.plan().len(),
            fixed.regularity(&Sampling::rings(8))
        );
        worst_pairs(&fixed, rings);
        let clock = std::time::Instant::now();
        let built = SetbackVertexBlend::new(&config);
        let took = clock.elapsed();
        match built {
            Err(e) => println!("  new ({took:.2?}): {e}"),
            Ok(b) => {
                if std::env::var("NEW").is_ok() {
                    println!("  new's blend:");
                    worst_pairs(&b, rings);
                }
                let (before, after) = (fixed.report(32, 16), b.report(32, 16));
                let eased = b.effective_mu() != fixed.effective_mu();
                println!(
                    "  new ({took:.2?}): face sides {:?}, tangents eased {eased}; angle {:.1e} -> {:.1e} rad, H*r {:.2}..{:.2} -> {:.2}..{:.2}, regular {} -> {}",
                    b.face_rule(),
                    before.max_angle(),
                    after.max_angle(),
                    before.mean_range.0,
                    before.mean_range.1,
                    after.mean_range.0,
                    after.mean_range.1,
                    before.regularity.is_regular(),
                    after.regularity.is_regular()
                );
            }
        }
    }
}

/// The neighbouring samples (as the regularity check pairs them, on
/// `rings` rings) whose Jacobians turn furthest apart.
fn worst_pairs(blend: &SetbackVertexBlend, rings: usize) {
    let patch = blend.patch();
    let domain = patch.domain();
    let m = domain.sides();
    let centre = domain.centre();
    let sample = |q: usize, i: usize| {
        let (s, j) = (i / q, i % q);
        centre + (domain.side_point(s, j as f64 / q as f64) - centre) * (q as f64 / rings as f64)
    };
    let jac: Vec<Vec<DVec3>> = (0..=rings)
        .map(|q| {
            if q == 0 {
                return vec![patch.jet(centre).cross()];
            }
            (0..m * q)
                .map(|i| patch.jet(sample(q, i)).cross())
                .collect()
        })
        .collect();
    let mut lengths: Vec<f64> = jac.iter().flatten().map(|c| c.length()).collect();
    lengths.sort_by(f64::total_cmp);
    let median = lengths[lengths.len() / 2];
    let mut worst: Vec<(f64, usize, usize)> = Vec::new();
    for q in 1..=rings {
        let count = m * q;
        for i in 0..count {
            let c = jac[q][i].normalize();
            let inner = ((i as f64) * jac[q - 1].len() as f64 / count as f64).round() as usize
                % jac[q - 1].len();
            let along = c.dot(jac[q][(i + 1) % count].normalize());
            let across = c.dot(jac[q - 1][inner].normalize());
            worst.push((along.min(across), q, i));
        }
    }
    worst.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(cos, q, i) in worst.iter().take(6) {
        let s = i / q;
        println!(
            "  ring {q:>2}/{rings} side {s:>2} ({:?}) t {:.2}: neighbour cos {cos:.3}, |J|/median {:.2}",
            blend.plan().sides[s],
            (i % q) as f64 / q as f64,
            jac[q][i].length() / median
        );
    }
}
