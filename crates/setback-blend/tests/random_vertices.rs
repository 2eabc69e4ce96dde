//! Property tests over random vertex configurations: convex and mixed
//! pyramid apexes with 3 to 24 edges, concave corners and saddles, random
//! radii per edge, random setbacks per edge (neighbours up to 20% apart),
//! random runs and mu; vertices where an edge runs straight on through (a
//! flat face corner). Every blend is G1 along every seam to 1e-10 rad, its
//! gaps are within 1e-12 of the vertex's size, its normals agree, and it is
//! regular over the whole domain (at the report's 12 rings, at 24, and by a
//! fold search finer than the construction's own). Every vertex must be
//! blended, up to 24 edges (until session 8 only up to 16); since
//! session 9 no known vertex of these families is refused.
//! More: `PROPTEST_CASES=300 cargo test --release -p setback-blend --test
//! random_vertices`; other seeds with `PROPTEST_RNG_SEED=N`.

#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use setback_blend::catalog::concave_corner;
use setback_blend::{
    BlendError, BlendOptions, FaceSideRule, FoldSearch, SetbackVertexBlend, SpringReach,
    VertexConfig,
};

/// Per-edge radii, then per-edge setbacks: `factor` times the largest of
/// the radii and the least feasible setbacks, times the edge's `spread`
/// (cyclically; 1 to 1.2, so neighbours differ by up to 20%, within
/// `setback_spread_limit` for any number of edges).
fn finish(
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

fn apex(n: usize, jitter: &[f64], star: &[f64], height: f64) -> VertexConfig {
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

/// The fold search the accepted blends must pass, finer than the
/// construction's own: the whole domain, and the band along the sides in
/// rows half as deep (1/256 of the apothem), as `FALLBACK_SEARCH` samples
/// a fallback's patch, but split sooner. Written out, so that a change to
/// the construction's searches does not change this test.
const FINER: FoldSearch = FoldSearch {
    base: 8,
    interior: true,
    band: 32,
    levels: 4,
    refine_below: 0.97,
    length_spread: 3.0,
    stop_at_fold: false,
};

/// A vertex spec of `tests/corpus/vertices`.
fn corpus_vertex(name: &str) -> VertexConfig {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/vertices");
    let text = std::fs::read_to_string(dir.join(name)).expect("corpus file");
    setback_blend::VertexSpec::from_json(&text)
        .unwrap()
        .to_config()
        .unwrap()
}

/// Builds `c` and checks the blend ([`check_blend`]); a refusal fails.
fn check(c: &VertexConfig) -> Result<(), TestCaseError> {
    match SetbackVertexBlend::new(c) {
        Ok(b) => check_blend(c, &b),
        Err(e) => Err(TestCaseError::fail(format!(
            "refused {} edges: {e}",
            c.edges.len()
        ))),
    }
}

/// The claims for a blend of `c`: regular under a search finer than the
/// construction's own, G1 and closed along every seam, exact edge blends.
fn check_blend(c: &VertexConfig, b: &SetbackVertexBlend) -> Result<(), TestCaseError> {
    // Finer than the construction's own check, so that this can fail.
    let fine = b.regularity_confirmed(&b.regularity_first_order(24), &FINER);
    prop_assert!(
        fine.is_regular(),
        "at 24 rings and the finer search: {fine:?}; face sides {:?}",
        b.face_rule
    );
    let r = b.report(32, 12);
    let size = c.size();
    prop_assert!(r.max_angle() <= 1e-10, "angle {:e}", r.max_angle());
    prop_assert!(r.max_gap() <= 1e-12 * size, "gap {:e}", r.max_gap());
    prop_assert!(r.consistent(), "normals disagree along a seam");
    prop_assert!(r.regularity.is_regular(), "{:?}", r.regularity);
    prop_assert!(r.circle_error <= 1e-12);
    Ok(())
}

proptest! {
    // A fixed seed and 32 cases, unless PROPTEST_RNG_SEED / PROPTEST_CASES say otherwise.
    #![proptest_config(ProptestConfig { max_global_rejects: 100_000, ..fuzz::config(32) })]

    #[test]
    fn convex_apexes(n in 3usize..=24, jitter in prop::collection::vec(-1.0f64..1.0, 24),
                     height in 0.3f64..2.0, radii in prop::collection::vec(0.3f64..1.5, 1..6),
                     factor in 1.2f64..3.0, spread in prop::collection::vec(1.0f64..1.2, 1..8), runs in prop::collection::vec(0.5f64..2.0, 1..4), mu in 0.2f64..0.5) {
        let c = finish(apex(n, &jitter, &[1.0], height), &radii, factor, &spread, &runs, mu);
        prop_assume!(c.is_some());
        check(&c.unwrap())?;
    }

    #[test]
    fn mixed_apexes(n in 3usize..=24, jitter in prop::collection::vec(-1.0f64..1.0, 24),
                    star in prop::collection::vec(0.4f64..1.6, 24), height in 0.3f64..2.0,
                    radii in prop::collection::vec(0.3f64..1.5, 1..6), factor in 1.2f64..3.0, spread in prop::collection::vec(1.0f64..1.2, 1..8),
                    runs in prop::collection::vec(0.5f64..2.0, 1..4), mu in 0.2f64..0.5) {
        let c = finish(apex(n, &jitter, &star, height), &radii, factor, &spread, &runs, mu);
        prop_assume!(c.is_some());
        check(&c.unwrap())?;
    }

    #[test]
    fn concave_corners(angle in 60.0f64..170.0, radii in prop::collection::vec(0.3f64..1.5, 3),
                       factor in 1.2f64..3.0, spread in prop::collection::vec(1.0f64..1.2, 1..8), runs in prop::collection::vec(0.5f64..2.0, 3), mu in 0.2f64..0.5) {
        let c = finish(concave_corner(angle), &radii, factor, &spread, &runs, mu);
        prop_assume!(c.is_some());
        check(&c.unwrap())?;
    }

    #[test]
    fn saddles(n in 2usize..=6, lift in prop::collection::vec(0.2f64..1.2, 12),
               radii in prop::collection::vec(0.3f64..1.5, 1..4), factor in 1.2f64..3.0, spread in prop::collection::vec(1.0f64..1.2, 1..8)) {
        // 2n edges alternating below and above the horizon: n convex, n concave.
        let dirs: Vec<DVec3> = (0..2 * n)
            .map(|k| {
                let p = DVec2::from_angle(k as f64 / (2 * n) as f64 * std::f64::consts::TAU);
                let z = if k % 2 == 0 { -lift[k] } else { lift[k] };
                DVec3::new(p.x, p.y, z).normalize()
            })
            .collect();
        let normals = VertexConfig::normals_from_directions(&dirs, &[]);
        let c = VertexConfig::uniform(DVec3::ZERO, &dirs, &normals, 1.0, 1.0, 1.0 / 3.0);
        let c = finish(c, &radii, factor, &spread, &[1.0], 1.0 / 3.0);
        prop_assume!(c.is_some());
        check(&c.unwrap())?;
    }

    #[test]
    fn straight_through_edges(gaps in prop::collection::vec(0.3f64..1.0, 2..6),
                              lift in prop::collection::vec(-0.8f64..0.8, 7),
                              radii in prop::collection::vec(0.3f64..1.5, 1..5),
                              factor in 1.2f64..3.0, spread in prop::collection::vec(1.0f64..1.2, 1..8), runs in prop::collection::vec(0.5f64..2.0, 1..4),
                              mu in 0.2f64..0.5) {
        // Edges +z and -z in one line with the half-plane x > 0 of y = 0
        // between them (a face with a flat corner), then a fan of edges
        // around the other side at random azimuths and heights.
        let total: f64 = gaps.iter().sum();
        // Each face of the fan turns less than half a turn (else it would
        // sweep through the flat face).
        prop_assume!(gaps.iter().all(|g| g / total < 0.45));
        let mut azimuth = 0.0;
        let mut dirs = vec![DVec3::Z, -DVec3::Z];
        for (k, g) in gaps[..gaps.len() - 1].iter().enumerate() {
            azimuth += g / total * std::f64::consts::TAU;
            let p = DVec2::from_angle(azimuth);
            dirs.push(DVec3::new(p.x, p.y, lift[k]).normalize());
        }
        let mut normals = VertexConfig::normals_from_directions(&dirs, &[]);
        normals[0] = DVec3::Y;
        let c = VertexConfig::uniform(DVec3::ZERO, &dirs, &normals, 1.0, 1.0, 1.0 / 3.0);
        // Real edges: bent by more than 10 degrees, open by more than 20
        // (near-flat edges are another test's business).
        let Ok((edges, _)) = c.frames() else { return Err(TestCaseError::reject("invalid")) };
        prop_assume!(edges.iter().all(|e| (0.35..2.8).contains(&e.alpha)));
        let c = finish(c, &radii, factor, &spread, &runs, mu);
        prop_assume!(c.is_some());
        let c = c.unwrap();
        prop_assert!(c.frames().unwrap().1[0].is_flat());
        check(&c)?;
    }
}

/// The 19-edge mixed apex that the property tests refused before the
/// unfolding (`mixed_apexes` at 300 cases, shrunk by proptest): the fixed
/// rules' patch has ring samples pointing apart (the normal turns by more
/// than 90 degrees between the boundary samples of face 14's side and the
/// ring inside), and the search over the whole domain that this sends
/// finds the fold (session 3's unfolding returned a patch for it that was
/// regular at 8 to 24 rings and folded at 48). The face sides toward the
/// centre blend it: that patch's 8 rings point apart too, but at 64 rings
/// none do, nor at a grid 1/64 of each side by 1/1000 of the apothem over
/// `rho >= 0.4` (neighbours' normals within 3.6 degrees; measured in
/// session 8), and the finer search finds no fold.
#[test]
fn folded_mixed_apex_blends_toward_centre() {
    let mut jitter = [0.0; 24];
    jitter[14] = 0.4887322074937842;
    jitter[15] = -0.3030274402231999;
    let mut star = [0.4; 24];
    star[14] = 1.253633800872768;
    star[16] = 1.5667419044094557;
    let spread = [1.0, 1.0702502587494374];
    let c = finish(
        apex(19, &jitter, &star, 1.5021329615643382),
        &[0.3],
        1.2,
        &spread,
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks");
    let fixed = SetbackVertexBlend::with_options(
        &c,
        &BlendOptions {
            check_regularity: false,
        },
    )
    .unwrap();
    let rings = fixed.regularity_first_order(8);
    assert!(rings.flips > 0);
    let confirmed = fixed.regularity_confirmed(&rings, &FoldSearch::default());
    assert!(confirmed.flips > 0, "{confirmed:?}");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule, FaceSideRule::TowardCentre);
    assert!(b.regularity_first_order(64).is_regular());
    check_blend(&c, &b).unwrap();
}

/// Found with `PROPTEST_RNG_SEED=11` (mixed apexes, shrunk): a 17-edge
/// concave star with a nearly flat concave edge (bend 3e-4 rad), whose
/// S-patch side there is a section 9e-5 long between spring curves about 7
/// long. The net is G1 to 7e-12 rad (double-double evaluation), but plain
/// `f64` sums in the jet put the normals 1.87e-10 rad off; the jet's
/// compensated sums give 3e-11.
#[test]
fn many_edged_concave_star_meets_the_g1_bound() {
    let mut jitter = [0.0; 24];
    jitter[..3].copy_from_slice(&[
        0.14848702445894293,
        -0.5188817010107523,
        0.21579062862987883,
    ]);
    let mut star = [0.4; 24];
    star[..3].copy_from_slice(&[1.480467655386567, 0.8715101350171711, 0.5852225363579979]);
    let c = finish(
        apex(17, &jitter, &star, 1.1810535226341699),
        &[0.3],
        2.66217313577657,
        &[1.0, 1.147633558592074],
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks");
    check(&c).unwrap();
}

/// Found with `PROPTEST_RNG_SEED=1` (convex apexes, shrunk): a 15-edge
/// convex apex with radii from 0.36 to 1.37 and setbacks up to 13% apart
/// whose fixed-rule patch turns over along face 3's side (4 flips). The
/// unfolding (sessions 3 to 6) found a patch regular at 8 to 24 rings, but
/// with a crease (mean curvature 1271 / r); the eased tangents
/// fold too. With the face sides toward the centre
/// (`FaceSideRule::TowardCentre`) it blends.
#[test]
fn convex_apex_with_unequal_radii_blends_toward_centre() {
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
    let c = finish(
        apex(15, &j, &[1.0], 1.761071828775663),
        &radii,
        1.2392144609198485,
        &spread,
        &[1.5343706324818465],
        0.24791429246293825,
    )
    .expect("feasible setbacks");
    let fixed = SetbackVertexBlend::with_options(
        &c,
        &BlendOptions {
            check_regularity: false,
        },
    )
    .unwrap();
    assert!(fixed.report(32, 12).regularity.flips > 0);
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule, FaceSideRule::TowardCentre);
    check_blend(&c, &b).unwrap();
}

/// Found with `PROPTEST_RNG_SEED=1 PROPTEST_CASES=300` (convex apexes,
/// shrunk): an 8-edge convex apex with setbacks 1.2 times the least and
/// radii 0.3 and 0.9 side by side, whose fixed-rule patch folds along the
/// side of face 2 (11 degrees wide, setbacks 17% apart): the spring curve
/// from the nearer corner turns back within the face's width, and along
/// the turn the patch is folded over at its side, whatever the tangent
/// lengths of the edges (14 flips with every fallback of session 8). With
/// the spring tangents ending level (`SpringReach::Level`) it blends.
#[test]
fn eight_edge_convex_apex_with_tight_setbacks_blends() {
    let mut jitter = [0.0; 24];
    jitter[1..4].copy_from_slice(&[-0.7495648128358352, 0.6333389657121758, -0.6449765879837678]);
    let c = finish(
        apex(8, &jitter, &[1.0], 1.9193609869778265),
        &[0.3, 0.3, 0.8950616695243097, 0.3],
        1.2,
        &[1.1732106553497361, 1.0, 1.0],
        &[0.5],
        0.2,
    )
    .expect("feasible setbacks");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.spring_reach, SpringReach::Level);
    check_blend(&c, &b).unwrap();
}

/// From `SPREAD=0.2 random_sweep 400` (case 51): a 24-edge star apex with
/// faces as narrow as 5.5 degrees, so setbacks 55 to 222 times the radii
/// (neighbours up to 15% apart). Every patch of session 8 folded; with
/// every edge's tangent eased by 0.3 and the face sides toward the centre
/// it blends (eased by 0.2 it folds in 4 columns, by 0.4 in 470).
#[test]
fn narrow_faced_24_edge_apex_blends() {
    let c = corpus_vertex("narrow-faces-24-edges.json");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule, FaceSideRule::TowardCentre);
    check_blend(&c, &b).unwrap();
}

/// Found with the default seed (mixed apexes, shrunk) once the property
/// tests required blends up to 24 edges: an 18-edge star apex with one
/// edge (14) standing out, radii 0.3 and 1.03. The centroid's patch folds
/// (59129 flips under the search), eased (46085), toward the centre (1976)
/// and both (1034). The last folds 1/30 of the apothem inside edge 14's
/// side, near its end (t 0.70 to 0.88), where `|J|` climbs from 52 at
/// `rho = 0.8` to 3637 at the side: a boundary layer at an edge side.
/// With every edge's tangent eased and the face sides toward the centre,
/// the fourth fallback, it blended. Since folds are columns turned over and
/// back (session 8) the eased patch toward the centre blends it first:
/// its flags were samples turned past 90 degrees that do not come back.
#[test]
fn eighteen_edge_star_apex_with_a_ridge_blends() {
    let mut jitter = [0.0; 24];
    jitter[16] = 0.9344761344504051;
    jitter[17] = -0.902508467958768;
    let mut star = [0.4; 24];
    star[14] = 1.2158788417240312;
    let c = finish(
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
    .expect("feasible setbacks");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule, FaceSideRule::TowardCentre);
    check_blend(&c, &b).unwrap();
}

/// Folds that hug a side, missed by the fixed rings of the check before
/// the fold search (`setback_blend::fold_search`): each fixed-rule patch
/// passes 8 rings and the two outer rings of 24, folds at a finer
/// sampling, and is now refused.
///
/// The specs fix each edge's mu at what the rules of session 5 used
/// (`scale_mu: false`): the tangent easing for unequal setbacks
/// (`vertex::tangent_easing`) blends some of them regularly now.
///
/// - a 9-edge mixed apex (`mixed-fold-9-edges.json`, radii 5 times apart)
///   folded 1/24 to 2/24 of the apothem inside face 7's side;
/// - a random 22-edge apex (`tests/corpus/vertices/side-fold-22-edges.json`)
///   folded 1/100 inside a face side, along half of it;
/// - a random 17-edge apex (`sliver-fold-17-edges.json`) folded in a sliver
///   1/200 deep, 1/40 inside a face side, between every graded row of the
///   search, which finds it by the Jacobian's length dipping (from 1447 at
///   the side to 2 in the sliver);
/// - a random 21-edge apex (`turned-over-21-edges.json`) whose normal turns
///   over and back within 1/100 of the apothem inside a face side without
///   `|J|` vanishing: no two samples 1/4096 apart point apart, but the
///   normals there point away from the face's;
/// - a random 22-edge apex (`leaning-22-edges.json`) whose normals 1/60 inside
///   a face side point away from the face's between cells whose corners
///   agree to 18 degrees: found because they lean from the face's.
#[test]
fn folds_hugging_a_side_are_refused() {
    for c in [
        corpus_vertex("mixed-fold-9-edges.json"),
        corpus_vertex("side-fold-22-edges.json"),
        corpus_vertex("sliver-fold-17-edges.json"),
        corpus_vertex("turned-over-21-edges.json"),
        corpus_vertex("leaning-22-edges.json"),
    ] {
        let edges = c.edges.len();
        let fixed = SetbackVertexBlend::with_options(
            &c,
            &BlendOptions {
                check_regularity: false,
            },
        )
        .unwrap();
        assert!(fixed.regularity_first_order(8).is_regular(), "{edges}");
        assert_eq!(fixed.regularity_near_boundary(24, 23).flips, 0, "{edges}");
        let (found, _) = fixed.regularity_adaptive(&FoldSearch::default());
        assert!(found.flips > 0, "{edges} edges: {found:?}");
        // The folded patch is never returned: either a refusal, or the
        // face sides toward the centre (the only fallback with mu frozen)
        // and regular under the finer search.
        match SetbackVertexBlend::new(&c) {
            Err(BlendError::NotRegular { .. } | BlendError::UnequalSetbacks { .. }) => {}
            Ok(b) => {
                assert_eq!(b.face_rule, FaceSideRule::TowardCentre, "{edges} edges");
                let (fine, _) = b.regularity_adaptive(&FINER);
                assert!(fine.is_regular(), "{edges} edges: {fine:?}");
            }
            Err(e) => panic!("{edges} edges: {e}"),
        }
    }
}

/// Found with `PROPTEST_RNG_SEED=1 PROPTEST_CASES=300` (mixed apexes,
/// shrunk; session 9): a 22-edge star apex with two edges standing out
/// (6 and 11), radii 0.3 and 1.27, whose fixed-rule patch turns sharply
/// in a boundary layer along edge 6's side (`|J|` 135 times its median
/// there) and which every fallback of session 9's first seven folds (1 to
/// 1256 flips). With every edge's tangent eased by only 0.1 (0.05 and 0.15
/// blend too; 0.2 to 0.4 fold) and the face sides toward the centre it
/// blends.
#[test]
fn twenty_two_edge_star_apex_with_two_ridges_blends() {
    let mut jitter = [0.0; 24];
    jitter[6] = 0.3190571415815118;
    jitter[7] = -0.9930876726375525;
    let mut star = [0.4; 24];
    star[6] = 1.3332841847108987;
    star[11] = 1.4047774968462823;
    let c = finish(
        apex(22, &jitter, &star, 1.175807784072777),
        &[0.3, 0.3, 1.26760291298184],
        1.476841741922834,
        &[1.161375443990475, 1.182012989569797, 1.0],
        &[1.661109263749564],
        0.44011656924964015,
    )
    .expect("feasible setbacks");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule, FaceSideRule::TowardCentre);
    check_blend(&c, &b).unwrap();
}
