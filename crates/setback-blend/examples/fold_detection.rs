//! How often does the regularity check miss a fold? Builds random apexes
//! (3 to `NMAX` edges, convex and star-shaped, per-edge radii 0.3 to 1.5
//! and setbacks up to 20% apart, `FMAX` the largest setback factor) with
//! the paper's rules alone and compares, against a sampling far finer than
//! either (64 rings, and along every side a grid 1/128 of the side by
//! 1/2000 of the apothem over `rho >= 0.9`, neighbours compared and each
//! column checked for a normal turned over against its side's and back):
//!
//! - the rings alone (8 rings and the outer two of 24), without the fold
//!   search;
//! - the check as built (`FoldSearch` from `FOLD_SEARCH_FROM` edges on);
//! - the construction as a whole (`SetbackVertexBlend::new`, with its
//!   later recipes for a refused patch): how many it blends, and whether each
//!   blend is regular at the fine sampling too.
//!
//! `cargo run --release -p setback-blend --example fold_detection -- CASES`
//! (`SEED=N`, `NMAX=24`, `FMAX=2`; the fine sampling is slow at many
//! edges; `DUMP=dir` writes each disagreement there as a
//! vertex spec, `case-N.json`, and each fold as `folded-N.json`).
//! `fold_detection -- a.json b.json ...` builds the given vertex specs with
//! `new` instead and checks each blend at the fine sampling.
use glam::{DVec2, DVec3};
use setback_blend::vertex::FOLD_SEARCH_FROM;
use setback_blend::{
    BlendOptions, FoldSearch, Sampling, SetbackVertexBlend, VertexConfig, VertexSpec,
};

mod common;
use common::{apex_directions, Lcg};

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name).map_or(default, |s| s.parse().expect("a number"))
}

/// Whether neighbouring samples of a fine grid along the sides have
/// normals pointing apart, or a column of it (one `t`, `rho` from 0.9 to
/// 1) turns over against its side's normal and back.
fn folds_along_sides(b: &SetbackVertexBlend) -> bool {
    let domain = b.patch().domain();
    let centre = domain.centre();
    let (nt, nr) = (128, 200);
    (0..domain.sides()).any(|s| {
        let points: Vec<DVec2> = (0..=nt)
            .flat_map(|i| {
                (0..=nr).map(move |j| {
                    let (t, rho) = (i as f64 / nt as f64, 0.9 + 0.1 * j as f64 / nr as f64);
                    centre + (domain.side_point(s, t) - centre) * rho
                })
            })
            .collect();
        let (jets, _) = b.patch().jets_and_denominators(&points);
        let n: Vec<DVec3> = jets.iter().map(|j| j.cross()).collect();
        let at = |i: usize, j: usize| n[i * (nr + 1) + j];
        // A column turned over against the side and back (as the search's
        // `over_and_back`, at this finer sampling).
        let over_and_back = |i: usize| {
            let side = at(i, nr);
            let total: f64 = (0..nr).map(|j| at(i, j).angle_between(at(i, j + 1))).sum();
            let net = at(i, 0).angle_between(side);
            (0..nr).any(|j| at(i, j).dot(side) <= 0.0) && total - net > std::f64::consts::FRAC_PI_2
        };
        (0..=nt).any(|i| {
            over_and_back(i)
                || (0..=nr).any(|j| {
                    (j < nr && at(i, j).dot(at(i, j + 1)) <= 0.0)
                        || (i < nt && at(i, j).dot(at(i + 1, j)) <= 0.0)
                })
        })
    })
}

/// The fine sampling: 64 rings and the grid along every side.
fn regular_by_truth(b: &SetbackVertexBlend) -> bool {
    b.regularity(&Sampling::rings(64)).is_regular() && !folds_along_sides(b)
}

/// Vertex specs given by name: whether `new` blends each, and whether the
/// blend is regular at the fine sampling.
fn check_specs(paths: &[String]) {
    for path in paths {
        let text = std::fs::read_to_string(path).expect("a readable spec");
        let c = VertexSpec::from_json(&text)
            .and_then(|s| s.to_config())
            .expect("a valid spec");
        match SetbackVertexBlend::new(&c) {
            Ok(b) => {
                let rings = b.regularity(&Sampling::rings(64));
                let sides = folds_along_sides(&b);
                let verdict = match (rings.is_regular(), sides) {
                    (true, false) => "regular".to_string(),
                    _ => format!("FOLDED (64 rings: {rings:?}; along the sides: {sides})"),
                };
                println!(
                    "{path}: blended ({:?} face sides, {:?} spring tangents), {verdict} at the fine sampling",
                    b.face_rule(), b.spring_reach()
                );
            }
            Err(e) => println!("{path}: refused: {e}"),
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a.ends_with(".json")) {
        return check_specs(&args);
    }
    let cases: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(100);
    let mut rng = Lcg(env("SEED", 11.0) as u64);
    let (nmax, fmax) = (env("NMAX", 24.0), env("FMAX", 2.0));
    let (mut built, mut folded, mut rings_missed, mut check_missed, mut false_alarms) =
        (0, 0, 0, 0, 0);
    let mut search_alarms = 0;
    let (mut blended, mut blended_folded) = (0, 0);
    for case in 0..cases {
        let n = 3 + (rng.next() * (nmax - 2.0)) as usize;
        let star = rng.next() < 0.5;
        let (dirs, _) = apex_directions(&mut rng, n, 0.35, star);
        let normals = VertexConfig::normals_from_directions(&dirs, &[]);
        let mu = rng.range(0.2, 0.5);
        let mut c = VertexConfig::uniform(DVec3::ZERO, &dirs, &normals, 1.0, 1.0, mu);
        let radii: Vec<f64> = (0..n).map(|_| rng.range(0.3, 1.5)).collect();
        for (e, &r) in c.edges.iter_mut().zip(&radii) {
            e.radius = r;
        }
        let Ok(least) = c.minimum_setbacks() else {
            continue;
        };
        let d = rng.range(1.2, fmax) * least.iter().chain(&radii).cloned().fold(0.0, f64::max);
        let run = rng.range(0.5, 2.0);
        for e in &mut c.edges {
            e.setback = d * rng.range(1.0, 1.2);
            e.run = d * run;
        }
        let options = BlendOptions {
            check_regularity: false,
        };
        let Ok(b) = SetbackVertexBlend::with_options(&c, &options) else {
            continue;
        };
        built += 1;
        let rings = b.regularity(&Sampling::rings(8)).is_regular()
            && b.regularity(&Sampling::Rings {
                rings: 24,
                from: 23,
            })
            .flips
                == 0;
        let searched = b
            .regularity(&Sampling::Search(FoldSearch::DEFAULT))
            .is_regular();
        let check = rings && (n < FOLD_SEARCH_FROM || searched);
        let truth = regular_by_truth(&b);
        if let Ok(nb) = SetbackVertexBlend::new(&c) {
            blended += 1;
            if !regular_by_truth(&nb) {
                blended_folded += 1;
                println!(
                    "case {case}: {n} edges, blended ({:?} face sides) but folded",
                    nb.face_rule()
                );
            }
        }
        if n < FOLD_SEARCH_FROM && truth && !searched {
            search_alarms += 1;
            println!("case {case}: {n} edges, regular, the search (not run below {FOLD_SEARCH_FROM} edges) would refuse it");
        }
        folded += usize::from(!truth);
        if rings && !truth {
            rings_missed += 1;
        }
        if let (Ok(dir), true) = (std::env::var("DUMP"), check != truth || !truth) {
            let name = if check != truth { "case" } else { "folded" };
            let path = std::path::Path::new(&dir).join(format!("{name}-{case}.json"));
            std::fs::write(path, VertexSpec::from_config(&c).to_json())
                .expect("DUMP is a directory");
        }
        if check && !truth {
            check_missed += 1;
            println!("case {case}: {n} edges, folded, passes the check");
        }
        if !check && truth {
            false_alarms += 1;
            println!("case {case}: {n} edges, regular, refused by the check");
        }
    }
    println!(
        "new blends {blended} of {built}, of which {blended_folded} fold at the fine sampling"
    );
    println!(
        "{built} built, {folded} folded at the fine sampling; the rings alone missed {rings_missed}, the check misses {check_missed}, refuses {false_alarms} regular ones; below {FOLD_SEARCH_FROM} edges the search would refuse {search_alarms} regular ones"
    );
}
