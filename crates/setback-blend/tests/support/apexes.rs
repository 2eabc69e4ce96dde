//! The random-vertex families of the property tests (`random_vertices`),
//! and the vertices of those families that need a recipe beyond the
//! paper's rules, written out so that more than one test can build them.

#![allow(dead_code)]

use glam::{DVec2, DVec3};
use setback_blend::VertexConfig;

/// Per-edge radii, then per-edge setbacks: `factor` times the largest of
/// the radii and the least feasible setbacks, times the edge's `spread`
/// (cyclically; 1 to 1.2, so neighbours differ by up to 20%, within
/// `setback_spread_limit` for any number of edges).
pub fn finish(
    mut c: VertexConfig,
    radii: &[f64],
    factor: f64,
    spread: &[f64],
    runs: &[f64],
    mu: f64,
) -> Option<VertexConfig> {
    for (k, e) in c.edges.iter_mut().enumerate() {
        e.radius = radii[k % radii.len()];
        e.mu = mu;
    }
    let least = c.minimum_setbacks().ok()?;
    let d = factor * least.iter().chain(radii).cloned().fold(0.0, f64::max);
    for (k, e) in c.edges.iter_mut().enumerate() {
        e.setback = d * spread[k % spread.len()];
        e.run = d * runs[k % runs.len()];
    }
    Some(c)
}

/// A pyramid apex of `n` edges: edge `k` at azimuth `(k + 0.5 + 0.35
/// jitter[k]) / n` of a turn, `star[k]` out and `height` down.
pub fn apex(n: usize, jitter: &[f64], star: &[f64], height: f64) -> VertexConfig {
    let dirs: Vec<DVec3> = (0..n)
        .map(|k| {
            let a = (k as f64 + 0.5 + 0.35 * jitter[k % jitter.len()]) / n as f64
                * std::f64::consts::TAU;
            let p = DVec2::from_angle(a) * star[k % star.len()];
            DVec3::new(p.x, p.y, -height).normalize()
        })
        .collect();
    let normals = VertexConfig::normals_from_directions(&dirs, &[]);
    VertexConfig::uniform(DVec3::ZERO, &dirs, &normals, 1.0, 1.0, 1.0 / 3.0)
}

/// A 19-edge mixed apex whose paper-rule patch has ring samples pointing
/// apart and a fold the search finds (`mixed_apexes`, shrunk).
pub fn folded_mixed_apex() -> VertexConfig {
    let mut jitter = [0.0; 24];
    jitter[14] = 0.4887322074937842;
    jitter[15] = -0.3030274402231999;
    let mut star = [0.4; 24];
    star[14] = 1.253633800872768;
    star[16] = 1.5667419044094557;
    let spread = [1.0, 1.0702502587494374];
    finish(
        apex(19, &jitter, &star, 1.5021329615643382),
        &[0.3],
        1.2,
        &spread,
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks")
}

/// A 17-edge concave star with a nearly flat concave edge (bend 3e-4 rad).
pub fn many_edged_concave_star() -> VertexConfig {
    let mut jitter = [0.0; 24];
    jitter[..3].copy_from_slice(&[
        0.14848702445894293,
        -0.5188817010107523,
        0.21579062862987883,
    ]);
    let mut star = [0.4; 24];
    star[..3].copy_from_slice(&[1.480467655386567, 0.8715101350171711, 0.5852225363579979]);
    finish(
        apex(17, &jitter, &star, 1.1810535226341699),
        &[0.3],
        2.66217313577657,
        &[1.0, 1.147633558592074],
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks")
}

/// A 15-edge convex apex with radii from 0.36 to 1.37 and setbacks up to
/// 13% apart (`convex_apexes`, `PROPTEST_RNG_SEED=1`, shrunk).
pub fn convex_apex_with_unequal_radii() -> VertexConfig {
    let jitter = [
        0.20853001724973322,
        0.0,
        -0.4269676151964085,
        0.9570716092572713,
        -0.48249537956706795,
        -0.17929955964112826,
        0.0,
    ];
    let radii = [
        0.35560259483437606,
        0.41075684863337086,
        0.6698178117979882,
        1.3698646045329648,
    ];
    let spread = [
        1.0,
        1.044860532330542,
        1.072675979246653,
        1.0128591573622678,
        1.1312973217913582,
        1.068533046983897,
    ];
    let mut j = [0.0; 24];
    j[..7].copy_from_slice(&jitter);
    finish(
        apex(15, &j, &[1.0], 1.761071828775663),
        &radii,
        1.2392144609198485,
        &spread,
        &[1.5343706324818465],
        0.24791429246293825,
    )
    .expect("feasible setbacks")
}

/// An 8-edge convex apex with a face 11 degrees wide whose setbacks are
/// 17% apart (`convex_apexes`, `PROPTEST_RNG_SEED=1 PROPTEST_CASES=300`).
pub fn eight_edge_convex_apex_with_tight_setbacks() -> VertexConfig {
    let mut jitter = [0.0; 24];
    jitter[1..4].copy_from_slice(&[-0.7495648128358352, 0.6333389657121758, -0.6449765879837678]);
    finish(
        apex(8, &jitter, &[1.0], 1.9193609869778265),
        &[0.3, 0.3, 0.8950616695243097, 0.3],
        1.2,
        &[1.1732106553497361, 1.0, 1.0],
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks")
}

/// An 18-edge star apex with one edge (14) standing out, radii 0.3 and
/// 1.03 (`mixed_apexes`, shrunk).
pub fn eighteen_edge_star_apex_with_a_ridge() -> VertexConfig {
    let mut jitter = [0.0; 24];
    jitter[16] = 0.9344761344504051;
    jitter[17] = -0.902508467958768;
    let mut star = [0.4; 24];
    star[14] = 1.2158788417240312;
    finish(
        apex(18, &jitter, &star, 1.9348717284653127),
        &[0.3, 0.3, 0.3, 1.0254719731981226, 0.3],
        2.3735758794163706,
        &[
            1.0170961638226363,
            1.0,
            1.0,
            1.1242130165806126,
            1.1207553580923881,
        ],
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks")
}

/// A 22-edge star apex with two edges standing out (6 and 11), radii 0.3
/// and 1.27 (`mixed_apexes`, `PROPTEST_RNG_SEED=1 PROPTEST_CASES=300`).
pub fn twenty_two_edge_star_apex_with_two_ridges() -> VertexConfig {
    let mut jitter = [0.0; 24];
    jitter[6] = 0.3190571415815118;
    jitter[7] = -0.9930876726375525;
    let mut star = [0.4; 24];
    star[6] = 1.3332841847108987;
    star[11] = 1.4047774968462823;
    finish(
        apex(22, &jitter, &star, 1.175807784072777),
        &[0.3, 0.3, 1.26760291298184],
        1.476841741922834,
        &[1.161375443990475, 1.182012989569797, 1.0],
        &[1.661109263749564],
        0.44011656924964015,
    )
    .expect("feasible setbacks")
}

/// Every named vertex above, with its name.
pub fn named() -> Vec<(&'static str, VertexConfig)> {
    vec![
        ("folded-mixed-apex", folded_mixed_apex()),
        ("many-edged-concave-star", many_edged_concave_star()),
        (
            "convex-apex-unequal-radii",
            convex_apex_with_unequal_radii(),
        ),
        (
            "eight-edge-tight-setbacks",
            eight_edge_convex_apex_with_tight_setbacks(),
        ),
        (
            "eighteen-edge-ridge",
            eighteen_edge_star_apex_with_a_ridge(),
        ),
        (
            "twenty-two-edge-two-ridges",
            twenty_two_edge_star_apex_with_two_ridges(),
        ),
    ]
}

/// A vertex spec of `tests/corpus/vertices`.
pub fn corpus_vertex(name: &str) -> VertexConfig {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/vertices");
    let text = std::fs::read_to_string(dir.join(name)).expect("corpus file");
    setback_blend::VertexSpec::from_json(&text)
        .unwrap()
        .to_config()
        .unwrap()
}

/// The file names of `tests/corpus/vertices`, sorted.
pub fn corpus_names() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/vertices");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("corpus folder")
        .map(|e| {
            e.expect("corpus entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}
