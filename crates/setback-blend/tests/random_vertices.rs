//! Property tests over random vertex configurations: convex and mixed
//! pyramid apexes with 3 to 24 edges, concave corners and saddles, random
//! radii per edge, random setbacks per edge (neighbours up to 20% apart),
//! random runs and mu; vertices where an edge runs straight on through (a
//! flat face corner). Every vertex of these families is blended, and every
//! blend is G1 along every seam to 1e-10 rad, its gaps are within 1e-12 of
//! the vertex's size, its normals agree, and it is regular over the whole
//! domain (at the report's 12 rings, at 24, and by a fold search finer
//! than the construction's own).
//! More: `PROPTEST_CASES=300 cargo test --release -p setback-blend --test
//! random_vertices`; other seeds with `PROPTEST_RNG_SEED=N`. The named
//! tests below are vertices these families found that need a recipe
//! beyond the paper's rules (`docs/construction.md`).

#[path = "support/apexes.rs"]
mod apexes;
#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;

use apexes::{apex, corpus_vertex, finish};
use glam::{DVec2, DVec3};
use proptest::prelude::*;
use setback_blend::catalog::concave_corner;
use setback_blend::{
    BlendError, BlendOptions, FaceSideRule, FoldSearch, Sampling, SetbackVertexBlend, SpringReach,
    VertexConfig,
};

/// The fold search the accepted blends must pass, finer than the
/// construction's own: the whole domain, and the band along the sides in
/// rows half as deep (1/256 of the apothem), as `RegularityCheck::LATER_RECIPE`
/// samples a later recipe's patch, but split sooner. Written out, so that a change to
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
    let fine = b.regularity(&Sampling::Confirmed {
        rings: 24,
        search: FINER,
    });
    prop_assert!(
        fine.is_regular(),
        "at 24 rings and the finer search: {fine:?}; face sides {:?}",
        b.face_rule()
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

/// The paper's rules' patch of a 19-edge mixed apex has ring samples
/// pointing apart (the normal turns by more than 90 degrees between the
/// boundary samples of face 14's side and the ring inside), and the
/// search over the whole domain that this sends finds the fold. The face
/// sides toward the centre blend it: that patch's 8 rings point apart
/// too, but at 64 rings none do, and the finer search finds no fold.
#[test]
fn folded_mixed_apex_blends_toward_centre() {
    let c = apexes::folded_mixed_apex();
    let fixed = SetbackVertexBlend::with_options(
        &c,
        &BlendOptions {
            check_regularity: false,
        },
    )
    .unwrap();
    let rings = fixed.regularity(&Sampling::rings(8));
    assert!(rings.flips > 0);
    let confirmed = fixed.regularity(&Sampling::Confirmed {
        rings: 8,
        search: FoldSearch::DEFAULT,
    });
    assert!(confirmed.flips > 0, "{confirmed:?}");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule(), FaceSideRule::TowardCentre);
    assert_eq!(b.recipe().0, 2);
    assert!(b.regularity(&Sampling::rings(64)).is_regular());
    check_blend(&c, &b).unwrap();
}

/// A 17-edge concave star with a nearly flat concave edge (bend 3e-4
/// rad), whose S-patch side there is a section 9e-5 long between spring
/// curves about 7 long. The net is G1 to 7e-12 rad (double-double
/// evaluation), but plain `f64` sums in the jet put the normals 1.87e-10
/// rad off; the jet's compensated sums give 3e-11.
#[test]
fn many_edged_concave_star_meets_the_g1_bound() {
    check(&apexes::many_edged_concave_star()).unwrap();
}

/// A 15-edge convex apex with radii from 0.36 to 1.37 and setbacks up to
/// 13% apart whose paper-rule patch turns over along face 3's side (4
/// flips); the eased tangents fold too. With the face sides toward the
/// centre (`FaceSideRule::TowardCentre`) it blends.
#[test]
fn convex_apex_with_unequal_radii_blends_toward_centre() {
    let c = apexes::convex_apex_with_unequal_radii();
    let fixed = SetbackVertexBlend::with_options(
        &c,
        &BlendOptions {
            check_regularity: false,
        },
    )
    .unwrap();
    assert!(fixed.report(32, 12).regularity.flips > 0);
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule(), FaceSideRule::TowardCentre);
    assert_eq!(b.recipe().0, 2);
    check_blend(&c, &b).unwrap();
}

/// An 8-edge convex apex with setbacks 1.2 times the least and radii 0.3
/// and 0.9 side by side, whose paper-rule patch folds along the side of
/// face 2 (11 degrees wide, setbacks 17% apart): the spring curve from the
/// nearer corner turns back within the face's width, and along the turn
/// the patch is folded over at its side, whatever the tangent lengths of
/// the edges. With the spring tangents ending level (`SpringReach::Level`)
/// it blends.
#[test]
fn eight_edge_convex_apex_with_tight_setbacks_blends() {
    let c = apexes::eight_edge_convex_apex_with_tight_setbacks();
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.spring_reach(), SpringReach::Level);
    assert_eq!(b.recipe().0, 5);
    check_blend(&c, &b).unwrap();
}

/// A 24-edge star apex with faces as narrow as 5.5 degrees, so setbacks 55
/// to 222 times the radii (neighbours up to 15% apart). With every edge's
/// tangent eased by 0.3 and the face sides toward the centre it blends
/// (eased by 0.2 it folds in 4 columns, by 0.4 in 470).
#[test]
fn narrow_faced_24_edge_apex_blends() {
    let c = corpus_vertex("narrow-faces-24-edges.json");
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule(), FaceSideRule::TowardCentre);
    assert_eq!(b.recipe().0, 6);
    check_blend(&c, &b).unwrap();
}

/// An 18-edge star apex with one edge (14) standing out, radii 0.3 and
/// 1.03. The centroid's patch folds, eased or not, and so does the patch
/// toward the centre with the full tangents: 1/30 of the apothem inside
/// edge 14's side, near its end (t 0.70 to 0.88), where `|J|` climbs from
/// 52 at `rho = 0.8` to 3637 at the side, a boundary layer at an edge
/// side. Every edge's tangent eased by 0.4, toward the centre, blends it.
#[test]
fn eighteen_edge_star_apex_with_a_ridge_blends() {
    let c = apexes::eighteen_edge_star_apex_with_a_ridge();
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule(), FaceSideRule::TowardCentre);
    assert_eq!(b.recipe().0, 4);
    check_blend(&c, &b).unwrap();
}

/// Folds that hug a side, which the rings of the check miss and the fold
/// search (`setback_blend::regularity::fold_search`) finds: each
/// paper-rule patch passes 8 rings and the two outer rings of 24, folds at
/// a finer sampling, and is refused; a later recipe blends it regularly
/// or the vertex is refused.
///
/// The specs fix each edge's mu (`scale_mu: false`), so the only recipes
/// that change them are those of the face sides.
///
/// - a 9-edge mixed apex (`mixed-fold-9-edges.json`, radii 5 times apart)
///   folds 1/24 to 2/24 of the apothem inside face 7's side;
/// - a random 22-edge apex (`side-fold-22-edges.json`) folds 1/100 inside
///   a face side, along half of it;
/// - a random 17-edge apex (`sliver-fold-17-edges.json`) folds in a sliver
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
        assert!(
            fixed.regularity(&Sampling::rings(8)).is_regular(),
            "{edges}"
        );
        let band = Sampling::Rings {
            rings: 24,
            from: 23,
        };
        assert_eq!(fixed.regularity(&band).flips, 0, "{edges}");
        let found = fixed.regularity(&Sampling::Search(FoldSearch::DEFAULT));
        assert!(found.flips > 0, "{edges} edges: {found:?}");
        // The folded patch is never returned: either a refusal, or the
        // face sides toward the centre (the only recipe that changes a
        // net with mu fixed) and regular under the finer search.
        match SetbackVertexBlend::new(&c) {
            Err(BlendError::NotRegular { .. } | BlendError::UnequalSetbacks { .. }) => {}
            Ok(b) => {
                assert_eq!(b.face_rule(), FaceSideRule::TowardCentre, "{edges} edges");
                let fine = b.regularity(&Sampling::Search(FINER));
                assert!(fine.is_regular(), "{edges} edges: {fine:?}");
            }
            Err(e) => panic!("{edges} edges: {e}"),
        }
    }
}

/// A 22-edge star apex with two edges standing out (6 and 11), radii 0.3
/// and 1.27, whose paper-rule patch turns sharply in a boundary layer
/// along edge 6's side (`|J|` 135 times its median there) and which every
/// recipe before the last folds (1 to 1256 flips). With every edge's
/// tangent eased by only 0.1 (0.05 and 0.15 blend too; 0.2 to 0.4 fold)
/// and the face sides toward the centre it blends.
#[test]
fn twenty_two_edge_star_apex_with_two_ridges_blends() {
    let c = apexes::twenty_two_edge_star_apex_with_two_ridges();
    let b = SetbackVertexBlend::new(&c).unwrap();
    assert_eq!(b.face_rule(), FaceSideRule::TowardCentre);
    assert_eq!(b.recipe().0, 8);
    check_blend(&c, &b).unwrap();
}
