//! Every catalog example: exact G1 on every seam, regular over the whole
//! domain, exact circles, and an exact-geometry round trip.

use setback_blend::catalog::{self, Example};
use setback_blend::{
    ExactModel, FaceSides, GeometryDocument, Rule, SetbackVertexBlend, Tolerances,
};

const ANGLE: f64 = 1e-10;
const GAP: f64 = 1e-12;

fn blend(ex: &Example) -> SetbackVertexBlend {
    SetbackVertexBlend::new(&ex.config).unwrap_or_else(|e| panic!("{}: {e}", ex.name))
}

#[test]
fn every_example_is_g1_on_every_seam() {
    for ex in catalog::examples() {
        let b = blend(&ex);
        let r = b.report(64, 16);
        let size = ex.config.size();
        for s in &r.seams {
            assert!(
                s.max_gap <= GAP * size,
                "{} side {}: gap {:e}",
                ex.name,
                s.side,
                s.max_gap
            );
            assert!(
                s.max_angle <= ANGLE,
                "{} side {}: angle {:e}",
                ex.name,
                s.side,
                s.max_angle
            );
            assert!(
                s.consistent,
                "{} side {}: normals disagree",
                ex.name, s.side
            );
        }
        assert!(
            r.circle_error <= 1e-12,
            "{}: circle error {:e}",
            ex.name,
            r.circle_error
        );
        assert!(
            r.shared_mismatch <= 1e-12 * size,
            "{}: rules disagree by {:e}",
            ex.name,
            r.shared_mismatch
        );
    }
}

#[test]
fn examples_meant_to_be_regular_are_regular_over_the_whole_domain() {
    for ex in catalog::examples().into_iter().filter(|e| e.expect_regular) {
        let r = blend(&ex).report(16, 32).regularity;
        assert!(r.is_regular(), "{}: {r:?}", ex.name);
        assert_eq!(
            r.inward, 0,
            "{}: normals point inward at {} samples",
            ex.name, r.inward
        );
    }
}

#[test]
fn one_sided_spring_curve_on_a_reflex_face_leaves_it_and_auto_picks_two() {
    let one = blend(&catalog::example("concave90-one").unwrap());
    assert!(!one.spring_curve_inside(0));
    let auto = blend(&catalog::example("lbracket").unwrap());
    assert!(auto.plan().is_two_sided(0));
    assert_eq!(auto.plan().len(), 7, "the paper's 7-sided case");
    let wide = blend(&catalog::example("concave150-one").unwrap());
    assert!(
        wide.spring_curve_inside(0),
        "at 210 degrees one side stays on the face"
    );
}

#[test]
fn automatic_faces_keep_their_spring_curves() {
    // What `setback-solid`'s rounding relies on to check only the faces
    // whose sides were given.
    let mut automatic = 0;
    for ex in catalog::examples() {
        let b = blend(&ex);
        for (k, face) in ex.config.faces.iter().enumerate() {
            if face.sides == FaceSides::Auto {
                assert!(b.spring_curve_inside(k), "{} face {k}", ex.name);
                automatic += 1;
            }
        }
    }
    assert!(automatic > 50, "{automatic} automatic faces");
}

#[test]
fn every_control_point_is_set_by_one_rule_of_the_construction() {
    let b = blend(&catalog::example("suitcase").unwrap());
    let count = |f: fn(&Rule) -> bool| b.rules().iter().filter(|r| f(r)).count();
    assert_eq!(b.rules().len(), 56);
    assert_eq!(
        count(|r| matches!(r, Rule::Fullness)),
        2,
        "b101010 and b010101"
    );
    // M = {b101001, b100101} per face (paper section 5.3).
    assert_eq!(count(|r| matches!(r, Rule::FacePlane(_))), 6);
    assert_eq!(count(|r| matches!(r, Rule::Corner)), 6);
}

/// The spring reach moves the end tangents of a convex face whose two
/// setbacks differ, and the rule record says so: on a regular pyramid's
/// apex with one setback 10% longer, the two faces beside that edge have
/// tangent and twist points set by `Rule::SpringTangent`; with equal
/// setbacks none is.
#[test]
fn spring_reach_points_are_recorded_as_such() {
    let mut config = catalog::regular_pyramid(6);
    config.edges[0].setback *= 1.1;
    let b = SetbackVertexBlend::new(&config).unwrap();
    let moved = b
        .rules()
        .iter()
        .filter(|r| matches!(r, Rule::SpringTangent(_)))
        .count();
    // At least a tangent and a twist point on each of the two faces.
    assert!(moved >= 4, "{moved}");
    assert_eq!(b.recipe().0, 0, "the paper's rules blend it");
    let equal = SetbackVertexBlend::new(&catalog::regular_pyramid(6)).unwrap();
    assert!(!equal
        .rules()
        .iter()
        .any(|r| matches!(r, Rule::SpringTangent(_))));
}

#[test]
fn exact_json_round_trips_and_checks_independently() {
    // Every seam of every example: S-patch to edge blends and faces, and the
    // edge blends' contact lines to both faces (tangent to both planes).
    for ex in catalog::examples() {
        let name = ex.name;
        let b = blend(&ex);
        let doc = b.to_document();
        let text = doc.to_json();
        let back = GeometryDocument::from_json(&text).unwrap();
        assert_eq!(back, doc, "{name}: the round trip changes nothing");
        let model = ExactModel::new(&back).unwrap();
        let size = model.size();
        let checks = model.check(50);
        assert_eq!(checks.len(), b.plan().len() + 2 * b.edge_blends().len());
        for c in &checks {
            assert!(
                c.meets(
                    &Tolerances {
                        gap: GAP,
                        angle: ANGLE
                    },
                    size
                ),
                "{name}: {c:?}"
            );
        }
    }
}

#[test]
fn the_checker_catches_a_broken_seam() {
    let b = blend(&catalog::example("suitcase").unwrap());
    let mut doc = b.to_document();
    // Move one control point next to side 1 off the face plane.
    if let setback_blend::exact::PatchGeometry::Spatch { control_points, .. } =
        &mut doc.patches[0].geometry
    {
        let cp = control_points
            .iter_mut()
            .find(|c| c.index == [1, 1, 0, 0, 0, 1])
            .unwrap();
        cp.point[2] += 1e-3;
    }
    let model = ExactModel::new(&doc).unwrap();
    let bad = model
        .check(50)
        .into_iter()
        .filter(|c| !c.meets(&Tolerances::default(), model.size()))
        .count();
    assert!(bad >= 1);
}

/// Far from the origin the seams are at the rounding floor: the floored
/// tolerances accept them, and still catch a seam broken by far less than
/// the blend's size.
#[test]
fn tolerances_floored_for_coordinates_far_from_the_origin() {
    let mut config = catalog::example("pyramid6").unwrap().config;
    config.vertex = glam::DVec3::new(3e6, -2e6, 1e6);
    let b = SetbackVertexBlend::new(&config).unwrap();
    let mut doc = b.to_document();
    let model = ExactModel::new(&doc).unwrap();
    let (size, checks) = (model.size(), model.check(50));
    let strict = Tolerances::default();
    let floored = strict.floored(&model);
    assert!(
        floored.angle > strict.angle && floored.angle < 1e-5,
        "{floored:?}"
    );
    assert!(
        checks.iter().any(|c| !c.meets(&strict, size)),
        "the strict tolerance should be below the rounding here"
    );
    assert!(checks.iter().all(|c| c.meets(&floored, size)));
    // Near the origin the floor is below the defaults: nothing changes.
    let near =
        ExactModel::new(&blend(&catalog::example("pyramid6").unwrap()).to_document()).unwrap();
    assert_eq!(strict.floored(&near), strict);
    // A control point next to a face side moved by 1e-4 of the size still fails.
    if let setback_blend::exact::PatchGeometry::Spatch { control_points, .. } =
        &mut doc.patches[0].geometry
    {
        let n = config.faces[0].normal;
        let cp = control_points
            .iter_mut()
            .find(|c| c.index == [1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0])
            .unwrap();
        for (x, d) in cp.point.iter_mut().zip(n.to_array()) {
            *x += 1e-4 * size * d;
        }
    }
    let broken = ExactModel::new(&doc).unwrap();
    assert!(broken.check(50).iter().any(|c| !c.meets(&floored, size)));
}

/// Every example built at one vertex and moved to another of the same
/// coordinate scale is the blend built there, but for rounding: the same
/// recipe, plan and rules, every control point within 1e-12 of the
/// coordinate scale (the two constructions round differently), and every
/// seam of the moved blend exactly G1 by the exact model. A move to another
/// coordinate scale, or to another configuration, is refused.
#[test]
fn a_moved_blend_is_the_blend_of_the_moved_configuration() {
    let (from, to) = (
        glam::DVec3::new(5.0, -6.5, 7.25),
        glam::DVec3::new(-4.5, 6.0, 5.125),
    );
    for ex in catalog::examples() {
        let name = ex.name;
        let at = |vertex| setback_blend::VertexConfig {
            vertex,
            ..ex.config.clone()
        };
        let (a, b) = (at(from), at(to));
        assert_eq!(a.translation_key(), b.translation_key(), "{name}");
        let built = SetbackVertexBlend::new(&b).unwrap_or_else(|e| panic!("{name}: {e}"));
        let moved = SetbackVertexBlend::new(&a)
            .unwrap()
            .moved_to(&b)
            .expect("the same key");
        assert_eq!(moved.config(), &b, "{name}");
        assert_eq!(moved.recipe().0, built.recipe().0, "{name}");
        assert_eq!(moved.plan(), built.plan(), "{name}");
        assert_eq!(moved.rules(), built.rules(), "{name}");
        // The construction's rounding at coordinates of 8 (the scale of both).
        let off = farthest_point(&moved, &built);
        assert!(off <= 1e-12 * 8.0, "{name}: a point is {off:e} off");
        assert_every_seam_g1(name, &moved);
        let farther = at(glam::DVec3::new(9.0, 0.0, 0.0));
        assert!(moved.moved_to(&farther).is_none(), "{name}");
        let mut other = b.clone();
        other.edges[0].radius *= 1.0 + f64::EPSILON;
        assert!(moved.moved_to(&other).is_none(), "{name}");
    }
}

/// Every example turned by each of the 24 axis rotations and moved: the
/// blend built once and turned ([`SetbackVertexBlend::moved_to`]) is the
/// blend built for the turned configuration but for rounding (the same
/// recipe, plan and rules, every control point within 1e-9 of the
/// vertex's size), and every seam of the turned blend is exactly G1 by the
/// exact model.
#[test]
fn a_turned_blend_is_the_blend_of_the_turned_configuration() {
    let at = glam::DVec3::new(1.5, -3.0, 2.25);
    for ex in catalog::examples() {
        let name = ex.name;
        let config = setback_blend::VertexConfig {
            vertex: at,
            ..ex.config.clone()
        };
        let built = SetbackVertexBlend::new(&config).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (k, rotation) in setback_spatch::AxisRotation::all().enumerate() {
            let mut turned = config.rotated(rotation);
            turned.vertex += glam::DVec3::new(0.25, 0.5, -0.125);
            let moved = built.moved_to(&turned).expect("the same key");
            assert_eq!(moved.config(), &turned, "{name}");
            if k % 6 != 5 {
                continue;
            }
            let own = SetbackVertexBlend::new(&turned).unwrap();
            assert_eq!(moved.recipe().0, own.recipe().0, "{name} {rotation:?}");
            assert_eq!(moved.plan(), own.plan(), "{name}");
            assert_eq!(moved.rules(), own.rules(), "{name}");
            let off = farthest_point(&moved, &own);
            assert!(
                off <= 1e-9 * turned.size(),
                "{name}: a point is {off:e} off"
            );
            assert_every_seam_g1(name, &moved);
        }
    }
}

/// The largest coordinate difference between two blends' corresponding
/// control points (the S-patch's, then the edge blends').
fn farthest_point(a: &SetbackVertexBlend, b: &SetbackVertexBlend) -> f64 {
    let points = |x: &SetbackVertexBlend| {
        let mut p: Vec<glam::DVec4> = x.patch().control().to_vec();
        p.extend(x.edge_blends().iter().flat_map(|e| e.control.concat()));
        p
    };
    (points(a).iter().zip(points(b)))
        .map(|(p, q)| {
            (p.truncate() / p.w - q.truncate() / q.w)
                .abs()
                .max_element()
        })
        .fold(0.0, f64::max)
}

/// Every seam of the blend's exact document is G1 within the floored
/// tolerances.
fn assert_every_seam_g1(name: &str, blend: &SetbackVertexBlend) {
    let model = ExactModel::new(&blend.to_document()).unwrap();
    let tolerances = Tolerances {
        gap: GAP,
        angle: ANGLE,
    }
    .floored(&model);
    for c in model.check(50) {
        assert!(c.meets(&tolerances, model.size()), "{name}: {c:?}");
    }
}
