//! No blend overruns a face: two blends on one face (from opposite edges,
//! or an outer edge and a hole's) that would overlap are refused with the
//! face, the two edges and the largest radius that fits.

use setback_solid::{round, shapes, RoundError, RoundOptions, Solid};

fn tube(sides: usize, outer: f64, inner: f64) -> Solid {
    Solid::from_soup(&shapes::tube(sides, outer, inner, 1.0)).unwrap_or_else(|e| panic!("{e}"))
}

/// The refusal's face, edges and largest radius; panics on anything else.
fn refusal(s: &Solid, radius: f64) -> (u32, [u32; 2], f64) {
    match round(s, &RoundOptions::new(radius)) {
        Err(RoundError::FaceTooSmall {
            face,
            edges,
            largest_radius: Some(largest),
            ..
        }) => (face, edges, largest),
        Err(e) => panic!("radius {radius}: {e}"),
        Ok(_) => panic!("radius {radius} rounds"),
    }
}

#[test]
fn the_thin_tube_at_radius_0_24_is_refused_naming_an_end_face() {
    // Annuli 0.155 wide: strips 0.24 wide from both sides cannot fit.
    let s = tube(30, 0.8325, 0.6775);
    assert_eq!(s.faces().len(), 62);
    let (face, edges, largest) = refusal(&s, 0.24);
    assert!(
        s.faces()[face as usize].normal.z.abs() > 0.99,
        "face {face}"
    );
    assert_eq!(s.faces()[face as usize].loops.len(), 2);
    // One edge of the outer loop and one of the hole.
    let on_loop = |e: u32, l: usize| {
        let edge = s.edges()[e as usize];
        let lp = &s.faces()[face as usize].loops[l];
        lp.contains(&edge.a) && lp.contains(&edge.b)
    };
    assert!(
        (on_loop(edges[0], 0) && on_loop(edges[1], 1))
            || (on_loop(edges[0], 1) && on_loop(edges[1], 0)),
        "{edges:?}"
    );
    // Half the wall at most (the strips meet in the middle), and it rounds.
    assert!(largest < 0.0776 && largest > 0.05, "{largest}");
    let message = round(&s, &RoundOptions::new(0.24)).unwrap_err().to_string();
    assert!(
        message.contains("the largest radius that fits is about"),
        "{message}"
    );
    round(&s, &RoundOptions::new(0.98 * largest)).unwrap_or_else(|e| panic!("{e}"));
}
