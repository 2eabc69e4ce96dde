//! The shape parameters do what the paper says (Fig. 6): fullness moves the
//! patch centre monotonically outward; a larger mu on one edge pushes the
//! spring curves of that edge's two faces towards the contact-line
//! crossing and leaves the third alone; fairing keeps G1 exactly.

use glam::DVec3;
use setback_blend::{catalog, BlendError, Rule, SetbackVertexBlend};

fn centre_height(fullness: f64) -> f64 {
    let mut c = catalog::example("suitcase").unwrap().config;
    c.fullness = fullness;
    let b = SetbackVertexBlend::new(&c).unwrap();
    let nbar = c.faces.iter().map(|f| f.normal).sum::<DVec3>().normalize();
    (b.patch().point(b.patch().domain().centre()) - c.vertex).dot(nbar)
}

#[test]
fn fullness_moves_the_centre_monotonically() {
    let heights: Vec<f64> = [-0.5, 0.0, 0.5, 1.0, 2.0]
        .iter()
        .map(|&f| centre_height(f))
        .collect();
    for w in heights.windows(2) {
        assert!(w[1] > w[0] + 1e-6, "{heights:?}");
    }
}

/// Distance from the middle of face k's spring curve to the crossing.
fn spring_gap(b: &SetbackVertexBlend, face: usize) -> f64 {
    let s = b
        .plan()
        .sides
        .iter()
        .position(|&s| {
            s == setback_blend::Side::Face {
                face,
                part: setback_blend::FacePart::Whole,
            }
        })
        .unwrap();
    (b.patch().boundary_curve(s).point(0.5)
        - b.face_frames()[face]
            .crossing
            .expect("the suitcase's faces cross"))
    .length()
}

#[test]
fn mu_moves_the_spring_curves_of_its_edge_only() {
    let low = SetbackVertexBlend::new(&catalog::example("suitcase-mu13").unwrap().config).unwrap();
    let high = SetbackVertexBlend::new(&catalog::example("suitcase-mu78").unwrap().config).unwrap();
    // Edge 0 bounds faces 0 and 2.
    for face in [0, 2] {
        assert!(
            spring_gap(&high, face) < spring_gap(&low, face) - 1e-3,
            "face {face}"
        );
    }
    assert!((spring_gap(&high, 1) - spring_gap(&low, 1)).abs() < 1e-12);
}

#[test]
fn fairing_keeps_every_seam_g1_and_the_patch_regular() {
    let mut faired = 0;
    for ex in catalog::examples()
        .into_iter()
        .filter(|e| e.config.edges.len() <= 6)
    {
        let plain = SetbackVertexBlend::new(&ex.config).unwrap();
        let Ok(b) = plain.faired() else { continue };
        faired += 1;
        let r = b.report(32, 8);
        assert!(r.max_angle() <= 1e-10, "{}: {:e}", ex.name, r.max_angle());
        assert!(
            r.max_gap() <= 1e-12 * ex.config.size(),
            "{}: {:e}",
            ex.name,
            r.max_gap()
        );
        assert!(r.regularity.is_regular(), "{}", ex.name);
        // Only the movable points moved, and the rule record says which:
        // a point keeps its rule and its coordinates, or is Rule::Fairing.
        for (rank, (rule, before)) in b.rules().iter().zip(plain.rules()).enumerate() {
            let moved = b.patch().control()[rank] != plain.patch().control()[rank];
            if matches!(rule, Rule::Fairing) {
                assert!(
                    matches!(before, Rule::Fullness | Rule::Centroid | Rule::FacePlane(_)),
                    "{}: {before:?} moved",
                    ex.name
                );
            } else {
                assert_eq!(rule, before, "{}", ex.name);
                assert!(!moved, "{}: rank {rank} moved as {rule:?}", ex.name);
            }
        }
        assert!(b.rules().contains(&Rule::Fairing), "{}", ex.name);
    }
    assert!(faired >= 12, "only {faired} examples could be faired");
}

/// Setbacks that differ between neighbouring edges by more than
/// `setback_spread_limit` can make the patch fold whatever the recipe;
/// the refusal says which edges and by how much. Within the limit the
/// blend is regular. (At 12 edges the later recipes blend far shorter
/// edges, so the refusal is tested at 6.)
#[test]
fn unequal_neighbouring_setbacks_are_refused_with_the_limit() {
    use setback_blend::vertex::setback_spread_limit;
    let base = catalog::regular_pyramid(6);
    let limit = setback_spread_limit(6);
    let with = |f: f64| {
        let mut c = base.clone();
        c.edges[5].setback *= f;
        SetbackVertexBlend::new(&c)
    };
    assert!(with(1.0 - 0.5 * limit).is_ok());
    // Shortened by 30%: its neighbours' setbacks exceed it by 42.9%.
    match with(0.7) {
        Err(BlendError::UnequalSetbacks {
            a,
            b,
            spread_percent,
            edges,
            ..
        }) => {
            assert!((a, b) == (4, 5) || (a, b) == (5, 0), "edges {a}, {b}");
            assert!((spread_percent - 100.0 * (1.0 / 0.7 - 1.0)).abs() < 1e-9);
            assert_eq!(edges, 6);
        }
        other => panic!("expected UnequalSetbacks, got {other:?}"),
    }
}
