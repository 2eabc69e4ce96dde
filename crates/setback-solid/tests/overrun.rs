//! No blend overruns a face: two blends on one face (from opposite edges,
//! or an outer edge and a hole's) that would overlap are refused with the
//! face, the two edges and the largest radius that fits.

use glam::DVec3;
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

/// The largest radius a refusal names (a face's or an edge's).
fn named_largest(e: &RoundError) -> Option<f64> {
    match *e {
        RoundError::FaceTooSmall { largest_radius, .. } => largest_radius,
        RoundError::RadiusTooLargeForEdge { largest_radius, .. } => Some(largest_radius),
        _ => None,
    }
}

/// The largest radius the refusals allow, starting from a refusal at
/// `radius`: the named largest radius (shrunk while another face or edge
/// refuses) rounds at 97 %, and 10 % above it is refused.
fn largest_that_rounds(name: &str, s: &Solid, radius: f64) -> f64 {
    let first = round(s, &RoundOptions::new(radius)).expect_err("refused");
    let mut largest = named_largest(&first).unwrap_or_else(|| panic!("{name}: {first}"));
    for _ in 0..6 {
        match round(s, &RoundOptions::new(0.97 * largest)) {
            Ok(_) => {
                let above = round(s, &RoundOptions::new(1.1 * largest));
                assert!(above.is_err(), "{name}: {} rounds", 1.1 * largest);
                return largest;
            }
            Err(e) => match named_largest(&e) {
                Some(r) if r < largest => largest = r,
                _ => panic!("{name} at {}: {e}", 0.97 * largest),
            },
        }
    }
    panic!("{name}: no radius found that rounds");
}

#[test]
fn tubes_of_8_to_64_sides_round_below_the_largest_radius_and_refuse_above() {
    // Walls from 0.05 to 1 times the blend radius: the strips on the end
    // annuli overlap, and the end face is named.
    for sides in [8, 64] {
        for (wall, per_radius) in [(0.01, 0.05), (0.02, 0.3), (0.03, 1.0)] {
            let s = Solid::from_soup(&shapes::tube(sides, 1.0, 1.0 - wall, 4.0)).unwrap();
            let name = format!("tube of {sides} sides, wall {wall}");
            let radius = wall / per_radius;
            match round(&s, &RoundOptions::new(radius)) {
                Err(RoundError::FaceTooSmall { face, .. }) => {
                    assert!(
                        s.faces()[face as usize].normal.z.abs() > 0.99,
                        "{name}: face {face}"
                    )
                }
                Err(e @ RoundError::RadiusTooLargeForEdge { .. }) if per_radius < 0.1 => {
                    // Twenty wall widths: too large for the edges first.
                    assert!(
                        e.to_string().contains("the largest radius that fits"),
                        "{e}"
                    )
                }
                other => panic!("{name} at radius {radius}: {other:?}"),
            }
            let largest = largest_that_rounds(&name, &s, radius);
            assert!(largest <= 0.5 * wall + 1e-9, "{name}: {largest}");
        }
    }
}

#[test]
fn thin_slabs_narrow_faces_and_holes_near_the_boundary_round_below_the_largest_radius() {
    // (name, solid, a radius too large, the thinnest part): each rounds at
    // 97 % of the largest radius its refusal names, is refused 10 % above
    // it, and that radius is at most half the thinnest part.
    let cuboid = |x: f64, y: f64, z: f64| {
        Solid::from_soup(&shapes::cuboid(DVec3::ZERO, DVec3::new(x, y, z))).unwrap()
    };
    // A ring of unit cells around an off-centre hole: walls 1 and 2 wide,
    // the top and bottom faces' hole 1 from their outer boundary.
    let mut cells = Vec::new();
    for x in 0..4 {
        for y in 0..3 {
            if (x, y) != (1, 1) {
                cells.push([x, y, 0]);
            }
        }
    }
    let holed = Solid::from_soup(&shapes::polycube(&cells)).unwrap();
    assert_eq!(holed.hole_count(), 2);
    let cases = [
        ("thin slab 4 x 4 x 0.1", cuboid(4.0, 4.0, 0.1), 0.2, 0.1),
        ("narrow face 4 x 0.1 x 1", cuboid(4.0, 0.1, 1.0), 0.2, 0.1),
        ("hole near the boundary", holed, 1.5, 1.0),
    ];
    for (name, s, radius, thinnest) in cases {
        let largest = largest_that_rounds(name, &s, radius);
        assert!(largest <= 0.5 * thinnest + 1e-9, "{name}: {largest}");
    }
}
