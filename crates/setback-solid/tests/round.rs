//! Whole-solid rounding: exact seams, feasibility errors, clamps.

use glam::{DVec2, DVec3};
use setback_blend::{ExactModel, Tolerances};
use setback_solid::{
    round, shapes, PolygonSoup, RoundError, RoundNote, RoundOptions, Setback, Solid,
};

fn solid(soup: &PolygonSoup) -> Solid {
    Solid::from_soup(soup).unwrap_or_else(|e| panic!("{e}"))
}

/// Every seam of the exact document meets its G1 claim to 1e-10 rad and
/// 1e-12 of the model size.
fn check_exact(name: &str, s: &Solid, radius: f64) {
    let r = round(s, &RoundOptions::new(radius)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let doc = r.to_document();
    let model = ExactModel::new(&doc).unwrap_or_else(|e| panic!("{name}: {e}"));
    let size = model.size();
    let tol = Tolerances {
        gap: 1e-12,
        angle: 1e-10,
    };
    let checks = model.check(32);
    assert!(!checks.is_empty());
    for c in &checks {
        assert!(
            c.meets(&tol, size),
            "{name}: seam {} ({} / {}): gap {:e}, angle {:e}, consistent {}",
            c.index,
            c.a,
            c.b,
            c.max_gap,
            c.max_angle,
            c.consistent
        );
    }
    let irregular = r.irregular_vertices(6);
    assert!(
        irregular.is_empty(),
        "{name}: irregular S-patches at {irregular:?}"
    );
}

#[test]
fn cube_seams_are_exact() {
    check_exact("cube", &solid(&shapes::cube(1.0)), 0.1);
}

/// The five-pointed star base (non-convex) used by the solid tests.
fn star_base() -> Vec<DVec2> {
    let outer = shapes::regular_polygon(5, 2.0);
    let inner = shapes::regular_polygon(10, 0.8);
    (0..10)
        .map(|i| if i % 2 == 0 { outer[i / 2] } else { inner[i] })
        .collect()
}

/// The test suite: name, solid, radius.
pub fn suite() -> Vec<(String, Solid, f64)> {
    let mut out = vec![("cube".to_string(), solid(&shapes::cube(1.0)), 0.1)];
    for n in 4..=12 {
        out.push((
            format!("pyramid{n}"),
            solid(&shapes::regular_pyramid(n, 1.0, 1.5)),
            0.04,
        ));
    }
    out.extend([
        (
            "l_bracket".to_string(),
            solid(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0)),
            0.1,
        ),
        (
            "stepped_block".to_string(),
            solid(&shapes::stepped_block(4, 1.0, 0.5, 2.0)),
            0.1,
        ),
        (
            "plus_prism".to_string(),
            solid(&shapes::plus_prism(2.0, 1.0, 0.5)),
            0.1,
        ),
        (
            "star_pyramid".to_string(),
            solid(&shapes::pyramid(&star_base(), DVec3::new(0.0, 0.0, 1.0))),
            0.03,
        ),
        (
            "three_beam".to_string(),
            solid(&shapes::three_beam(3.0, 1.0)),
            0.1,
        ),
        (
            "plate_with_post".to_string(),
            solid(&shapes::plate_with_post(4.0, 1.0, 2.0, 3.0)),
            0.1,
        ),
        ("menger1".to_string(), solid(&shapes::menger_sponge(1)), 0.1),
        ("menger2".to_string(), solid(&shapes::menger_sponge(2)), 0.1),
    ]);
    out
}

#[test]
fn suite_seams_are_exact_and_patches_regular() {
    for (name, s, r) in suite() {
        check_exact(&name, &s, r);
    }
}
