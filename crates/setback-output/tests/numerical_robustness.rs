//! Numerically hard solids, each either rounded within stated tolerances
//! (mesh closed and 2-manifold with the input's Euler characteristic;
//! every seam of the exact document G1) or refused with an error naming
//! the place.
//!
//! Tolerances. Gaps are relative to the largest coordinate magnitude
//! `extent` (positions carry rounding `eps * extent`): at most `1e-14 *
//! extent`. Angles are absolute: 1e-10 rad, or where larger 100 times the
//! rounding floor `eps * extent / (radius * min(bend, 1))` (the rounding of
//! the coordinates, seen over the size of the blend, amplified by the
//! flattest edge, whose faces' normals are `bend` apart). Every measured
//! figure is printed (`--nocapture`), with its ratio to the floor.

use glam::{DVec2, DVec3};
use setback_blend::ExactModel;
use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundError, RoundOptions, Solid};

/// What a rounding measured.
#[derive(Debug)]
struct Measured {
    max_angle: f64,
    max_gap: f64,
    extent: f64,
    /// The rounding floor of the seam angles.
    floor: f64,
}

/// Builds, rounds with `radius`, meshes (closed, manifold, Euler
/// characteristic kept) and checks every seam.
fn measure(name: &str, soup: &PolygonSoup, radius: f64) -> Result<Measured, RoundError> {
    let solid = Solid::from_soup(soup).unwrap_or_else(|e| panic!("{name}: {e}"));
    let rounded = round(&solid, &RoundOptions::new(radius))?;
    let options = SolidMeshOptions {
        segments: Some(8),
        max_aspect: 1e3,
        ..SolidMeshOptions::default()
    };
    let mesh = mesh_rounded_solid(&rounded, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
    let report = mesh.manifold_report();
    assert!(report.is_closed_manifold(), "{name}: {report:?}");
    assert_eq!(
        mesh.euler_characteristic(),
        solid.euler_characteristic(),
        "{name}"
    );
    let model = ExactModel::new(&rounded.to_document()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let checks = model.check(32);
    assert!(
        checks.iter().all(|c| c.consistent),
        "{name}: normals disagree"
    );
    let extent = solid
        .vertices()
        .iter()
        .map(|p| p.abs().max_element())
        .fold(0.0, f64::max);
    let bend = solid
        .edges()
        .iter()
        .map(|e| (std::f64::consts::PI - e.dihedral).abs())
        .fold(1.0, f64::min);
    let m = Measured {
        max_angle: checks.iter().map(|c| c.max_angle).fold(0.0, f64::max),
        max_gap: checks.iter().map(|c| c.max_gap).fold(0.0, f64::max),
        extent,
        floor: f64::EPSILON * extent / (radius * bend),
    };
    eprintln!(
        "{name:<34} radius {radius:<8.1e} extent {extent:<8.1e} bend {bend:<8.1e} angle {:.1e} rad ({:.1} floors), gap {:.1e} ({:.1} eps*extent)",
        m.max_angle,
        m.max_angle / m.floor,
        m.max_gap,
        m.max_gap / (f64::EPSILON * extent)
    );
    Ok(m)
}

/// Asserts the gap bound and `angle <= max(1e-10, 100 floors)`.
fn within(name: &str, m: &Measured) {
    let angle = 1e-10f64.max(100.0 * m.floor);
    assert!(m.max_gap <= 1e-14 * m.extent, "{name}: gap {:e}", m.max_gap);
    assert!(
        m.max_angle <= angle,
        "{name}: angle {:e} > {angle:e}",
        m.max_angle
    );
}

/// A house: a 2 x 1 block with a roof whose two halves meet at a ridge of
/// dihedral `180 - bend` degrees, extruded 1 along z.
fn house(bend_deg: f64) -> PolygonSoup {
    let h = (bend_deg.to_radians() / 2.0).tan();
    shapes::prism(
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0 + h),
            DVec2::new(0.0, 1.0),
        ],
        1.0,
    )
}

#[test]
fn nearly_flat_edges() {
    // Ridges of 179.9 and 179.99 degrees round; the seam normals lose
    // about 1.2e-14 / bend rad (7.6e-11 at 179.99 degrees).
    for bend in [0.1, 0.01] {
        let name = format!("ridge of {} degrees", 180.0 - bend);
        let m = measure(&name, &house(bend), 0.05).unwrap_or_else(|e| panic!("{name}: {e}"));
        within(&name, &m);
    }
    // Flatter than MIN_BEND (1e-4 rad, 0.0057 degrees) but higher than the
    // input tolerance (4 float32 spacings at the largest coordinate, about
    // 9.5e-7 here): refused, naming the edge.
    let name = "ridge of 180 - 3e-3 degrees";
    let e = measure(name, &house(3e-3), 0.05).unwrap_err();
    let message = e.to_string();
    assert!(matches!(e, RoundError::Vertex { .. }), "{name}: {message}");
    assert!(message.contains("is flat: faces"), "{name}: {message}");
    // A ridge within the input tolerance is no ridge: the two roof faces
    // merge and are healed to one plane, a box again, rounded.
    for bend in [5e-5, 1e-8] {
        let name = format!("ridge of 180 - {bend:e} degrees");
        let m = measure(&name, &house(bend), 0.05).unwrap();
        within(&name, &m);
    }
}

#[test]
fn sharp_edges_are_refused_below_ten_degrees() {
    let e = measure("5 degree wedge", &shapes::wedge(5.0), 0.05).unwrap_err();
    let message = e.to_string();
    assert!(
        matches!(e, RoundError::Vertex { .. }) && message.contains("too sharp to blend"),
        "{message}"
    );
    assert!(
        message.starts_with("vertex ") && message.contains(": edge "),
        "{message}"
    );
    // Just above the limit: rounded, within the floor.
    let m = measure("12 degree wedge", &shapes::wedge(12.0), 0.02).unwrap();
    within("12 degree wedge", &m);
}

#[test]
fn very_short_edges() {
    // A hexagonal prism with one side 1e-3 long (and 1e-4 long): radius 0.1
    // of it, beside unit-sized faces.
    for short in [1e-3, 1e-4] {
        let mut base = shapes::regular_polygon(6, 1.0);
        let d = (base[1] - base[0]).normalize();
        base[1] = base[0] + d * short;
        let name = format!("prism with a {short:e} side");
        let radius = 0.1 * short;
        let m = measure(&name, &shapes::prism(&base, 1.0), radius)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        within(&name, &m);
    }
}

#[test]
fn many_edges_at_a_vertex() {
    // A pyramid over a 24-gon: an S-patch of 48 sides at the apex.
    many_edges(24);
}

/// A pyramid over a 32-gon: 64 sides, too slow for every test run:
/// `cargo test -p setback-output --test numerical_robustness -- --ignored`.
#[test]
#[ignore]
fn many_edges_at_a_vertex_32() {
    many_edges(32);
}

fn many_edges(n: usize) {
    let name = format!("pyramid over a {n}-gon");
    let soup = shapes::regular_pyramid(n, 1.0, 1.5);
    let m = measure(&name, &soup, 0.01).unwrap_or_else(|e| panic!("{name}: {e}"));
    within(&name, &m);
}

#[test]
fn far_from_the_origin() {
    // The same solids moved by 1e3 and 1e6 along (1, 1, 1): the positions
    // keep eps * extent, the angles grow with extent / radius.
    let solids = [
        ("cube", shapes::cube(1.0), 0.1),
        ("l_bracket", shapes::l_bracket(3.0, 2.0, 0.5, 1.0), 0.1),
        (
            "pyramid over a 12-gon",
            shapes::regular_pyramid(12, 1.0, 1.5),
            0.04,
        ),
    ];
    for (name, soup, radius) in solids {
        for t in [0.0, 1e3, 1e6] {
            let name = format!("{name} moved by {t:e}");
            let m = measure(&name, &soup.clone().translated(DVec3::splat(t)), radius)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            within(&name, &m);
        }
    }
}

#[test]
fn tiny_and_huge_models() {
    // Scaled about the origin, the blends scale along: the same angles.
    for scale in [1e-6, 1e6] {
        for (name, soup, radius) in [
            (
                "cube",
                shapes::cube(1.0).translated(DVec3::splat(-0.5)),
                0.1,
            ),
            ("l_bracket", shapes::l_bracket(3.0, 2.0, 0.5, 1.0), 0.1),
        ] {
            let mut soup = soup;
            soup.vertices.iter_mut().for_each(|v| *v *= scale);
            let name = format!("{name} scaled by {scale:e}");
            let radius = radius * scale;
            let m = measure(&name, &soup, radius).unwrap_or_else(|e| panic!("{name}: {e}"));
            within(&name, &m);
            assert!(m.max_angle < 1e-12, "{name}: {:e}", m.max_angle);
        }
    }
    // A 1e-6 cube one unit from the origin: the coordinates keep 1e-16,
    // a millionth of the blend: G1 to about 1e-8 rad, not 1e-10.
    let soup = shapes::cube(1e-6).translated(DVec3::ONE);
    let m = measure("1e-6 cube at (1, 1, 1)", &soup, 1e-7).unwrap();
    within("1e-6 cube at (1, 1, 1)", &m);
}
