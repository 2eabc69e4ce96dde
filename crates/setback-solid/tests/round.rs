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
/// 1e-12 of the model size, and every S-patch is regular.
fn check_exact(name: &str, s: &Solid, radius: f64) {
    let r = round(s, &RoundOptions::new(radius)).unwrap_or_else(|e| panic!("{name}: {e}"));
    check_exact_rounded(name, &r);
}

fn check_exact_rounded(name: &str, r: &setback_solid::RoundedSolid) {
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
            model.seams()[c.index].a.describe(),
            model.seams()[c.index].b.describe(),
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
/// The model of the patches themselves (the seam check of `setback
/// round`) holds the document's patches and seams and checks as the
/// document does; a corrupted S-patch (one control point next to a side
/// moved) fails its seams there, and no other patch's, though its tables of
/// side terms are shared with the other patches of its shape.
#[test]
fn exact_model_checks_as_the_document_does() {
    let r = round(&solid(&shapes::menger_sponge(1)), &RoundOptions::new(0.1)).unwrap();
    let from_doc = ExactModel::new(&r.to_document()).unwrap();
    let mut model = r.to_exact_model();
    let ids = |m: &ExactModel| {
        m.patches
            .iter()
            .map(|(id, _)| id.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(ids(&model), ids(&from_doc));
    assert_eq!(model.seams(), from_doc.seams());
    let (size, tol) = (model.size(), Tolerances::default());
    let (ours, theirs) = (model.check(16), from_doc.check(16));
    assert_eq!(ours.len(), theirs.len());
    for (a, b) in ours.iter().zip(&theirs) {
        assert!(a.meets(&tol, size) && b.meets(&tol, size), "{a:?} {b:?}");
        assert!((a.max_gap - b.max_gap).abs() <= 1e-13 * size, "{a:?} {b:?}");
        assert!((a.max_angle - b.max_angle).abs() <= 1e-11, "{a:?} {b:?}");
    }
    let setback_blend::exact::ExactPatch::SPatch(p) = &model.patches[3].1 else {
        panic!("v3 is an S-patch");
    };
    let mut control = p.control().to_vec();
    let r1 = p.indices().near_side(1)[1];
    control[r1] += glam::DVec4::new(0.0, 0.0, 1e-6, 0.0);
    let corrupt = setback_spatch::RationalSPatch::new(p.domain().clone(), p.depth(), control);
    model.patches[3].1 = setback_blend::exact::ExactPatch::SPatch(Box::new(corrupt.unwrap()));
    let failed: Vec<String> = model
        .check(16)
        .into_iter()
        .filter(|c| !c.meets(&tol, size))
        .map(|c| model.seams()[c.index].a.describe())
        .collect();
    assert!(!failed.is_empty(), "the corrupted patch passes");
    assert!(
        failed.iter().all(|a| a.starts_with("v3 side ")),
        "{failed:?}"
    );
}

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
        (
            "perforated3".to_string(),
            solid(&shapes::perforated_plate(3)),
            0.1,
        ),
    ]);
    out
}

#[test]
fn suite_seams_are_exact_and_patches_regular() {
    for (name, s, r) in suite() {
        check_exact(&name, &s, r);
    }
}

fn cube() -> Solid {
    solid(&shapes::cube(1.0))
}

fn with_setback(radius: f64, setback: Setback) -> RoundOptions {
    RoundOptions {
        setback,
        ..RoundOptions::new(radius)
    }
}

#[test]
fn default_setbacks_are_clamped_and_reported() {
    // 1.5 * 0.4 at both ends of unit edges: 1.2 > 0.98, shrunk to 0.49 each.
    let s = cube();
    let r = round(&s, &RoundOptions::new(0.4)).unwrap();
    assert_eq!(r.notes.len(), 12);
    for n in &r.notes {
        let RoundNote::SetbackClamped {
            requested, used, ..
        } = n
        else {
            panic!("{n}")
        };
        assert!(
            (requested[0] - 0.6).abs() < 1e-12 && (used[0] - 0.49).abs() < 1e-12,
            "{n}"
        );
        assert!(n.to_string().contains("do not fit"));
    }
    for e in &r.edges {
        assert!((e.run - 0.01).abs() < 1e-12 && e.setbacks == [0.49, 0.49]);
    }
    check_exact_rounded("clamped cube", &r);
    // Nothing clamped when it fits.
    assert!(round(&s, &RoundOptions::new(0.1)).unwrap().notes.is_empty());
}

#[test]
fn radius_too_large_for_an_edge_names_it_and_the_largest() {
    let err = round(&cube(), &RoundOptions::new(0.6)).unwrap_err();
    let RoundError::RadiusTooLargeForEdge {
        minimum,
        largest_radius,
        length,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(*length, 1.0);
    assert!((minimum[0] - 0.6).abs() < 1e-12);
    assert!((largest_radius - 0.49 / 1.001).abs() < 1e-9, "{err}");
    // An upper bound: the edge fits, the faces may need a little less.
    match round(&cube(), &RoundOptions::new(*largest_radius)) {
        Ok(_) | Err(RoundError::FaceTooSmall { .. }) => {}
        Err(e) => panic!("{e}"),
    }
    assert!(round(&cube(), &RoundOptions::new(0.9 * largest_radius)).is_ok());
    // The Menger sponge at 0.1 of its own size (2.7 cells) does not fit its unit cells.
    let m = solid(&shapes::menger_sponge(2));
    let err = round(&m, &RoundOptions::new(0.9)).unwrap_err();
    assert!(
        err.to_string().contains("largest radius that fits"),
        "{err}"
    );
}

#[test]
fn explicit_setbacks_are_refused_not_clamped() {
    let err = round(&cube(), &with_setback(0.1, Setback::Absolute(0.6))).unwrap_err();
    let RoundError::SetbackTooLarge { largest, .. } = err else {
        panic!("{err}")
    };
    // The same setback at both ends: at most half the room of 0.98.
    assert!((largest - 0.49).abs() < 1e-12);
    let err = round(&cube(), &with_setback(0.1, Setback::Absolute(0.05))).unwrap_err();
    let RoundError::SetbackTooSmall { minimum, .. } = err else {
        panic!("{err}")
    };
    assert!((minimum - 0.1).abs() < 1e-12);
    let r = round(&cube(), &with_setback(0.1, Setback::Absolute(0.3))).unwrap();
    assert!(r.edges.iter().all(|e| e.setbacks == [0.3, 0.3]));
    check_exact_rounded("absolute setbacks", &r);

    // One explicit end: the default end gives way, the explicit one never.
    let s = cube();
    let e = &s.edges()[0];
    let text = format!(
        r#"{{"setbacks": [{{"vertex": {}, "edge": 0, "setback": 0.95}}]}}"#,
        e.a
    );
    let options = RoundOptions {
        params: setback_solid::Params::from_json(&text).unwrap(),
        ..RoundOptions::new(0.05)
    };
    let err = round(&s, &options).unwrap_err();
    assert!(
        matches!(err, RoundError::SetbackTooLarge { edge: 0, .. }),
        "{err}"
    );
    let text = text.replace("0.95", "0.92");
    let options = RoundOptions {
        params: setback_solid::Params::from_json(&text).unwrap(),
        ..RoundOptions::new(0.05)
    };
    let r = round(&s, &options).unwrap();
    assert_eq!(r.edges[0].setbacks[0], 0.92);
    assert!((r.edges[0].setbacks[1] - 0.06).abs() < 1e-12);
    assert_eq!(r.notes.len(), 1);
    check_exact_rounded("one explicit end", &r);
}

#[test]
fn per_edge_radii_and_mu_from_a_parameter_file() {
    let s = cube();
    let options = RoundOptions {
        params: setback_solid::Params::from_json(
            r#"{"edges": [{"edge": 0, "radius": 0.2}, {"edge": 5, "radius": 0.05, "mu": 0.2}]}"#,
        )
        .unwrap(),
        ..RoundOptions::new(0.1)
    };
    let r = round(&s, &options).unwrap();
    assert_eq!(r.edges[0].radius, 0.2);
    assert_eq!(r.edges[5].radius, 0.05);
    assert_eq!(r.radius_range(), (0.05, 0.2));
    check_exact_rounded("per-edge radii", &r);
}

#[test]
fn sharp_edges_are_refused() {
    let options = RoundOptions {
        params: setback_solid::Params::from_json(r#"{"sharp": [3, 1]}"#).unwrap(),
        ..RoundOptions::new(0.1)
    };
    let err = round(&cube(), &options).unwrap_err();
    assert_eq!(err, RoundError::SharpEdgesUnsupported { edges: vec![1, 3] });
    assert!(err.to_string().contains("not supported"));
}

#[test]
fn bad_options_are_refused() {
    for (o, what) in [
        (RoundOptions::new(-1.0), "radius"),
        (RoundOptions::new(f64::NAN), "radius"),
        (with_setback(0.1, Setback::Factor(0.5)), "factor"),
        (
            RoundOptions {
                mu: 1.5,
                ..RoundOptions::new(0.1)
            },
            "mu",
        ),
        (
            RoundOptions {
                min_run: 1.0,
                ..RoundOptions::new(0.1)
            },
            "min_run",
        ),
    ] {
        let err = round(&cube(), &o).unwrap_err();
        assert!(
            matches!(err, RoundError::Options(_)) && err.to_string().contains(what),
            "{err}"
        );
    }
}

/// Two 2 x 2 blocks joined by a 0.2 wide neck: the top and bottom faces
/// cannot take radii of 0.1 and more (the neck's contact lines meet).
fn dumbbell() -> Solid {
    let profile = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 0.9),
        (4.0, 0.9),
        (4.0, 0.0),
        (6.0, 0.0),
        (6.0, 2.0),
        (4.0, 2.0),
        (4.0, 1.1),
        (2.0, 1.1),
        (2.0, 2.0),
        (0.0, 2.0),
    ]
    .map(|(x, y)| DVec2::new(x, y));
    solid(&shapes::prism(&profile, 1.0))
}

#[test]
fn a_face_too_small_for_its_radii_is_refused_with_the_largest_scale() {
    let s = dumbbell();
    for radius in [0.12, 0.15, 0.3] {
        let Err(err) = round(&s, &RoundOptions::new(radius)) else {
            panic!("radius {radius} fits");
        };
        let RoundError::FaceTooSmall {
            face,
            largest_scale: Some(scale),
            ..
        } = &err
        else {
            panic!("{err}")
        };
        assert!(s.faces()[*face as usize].normal.z.abs() > 0.5, "{err}");
        let largest = radius * scale;
        // The neck's contact lines meet at r = 0.1.
        assert!((0.085..=0.1).contains(&largest), "{err}");
        assert!(round(&s, &RoundOptions::new(largest)).is_ok(), "{largest}");
    }
    check_exact("dumbbell", &s, 0.08);
}

#[test]
fn too_sharp_edges_name_the_solid_vertex_and_edge() {
    // A prism over a 2.9 degree wedge.
    let s = solid(&shapes::prism(
        &[DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(10.0, 0.5)],
        1.0,
    ));
    let err = round(&s, &RoundOptions::new(0.01)).unwrap_err();
    let RoundError::Vertex {
        vertex, message, ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(s.vertices()[*vertex as usize].x, 0.0, "{err}");
    assert!(message.contains("too sharp"), "{err}");
    // The edge named is the solid's vertical edge at the wedge.
    let id: u32 = message
        .split_whitespace()
        .nth(1)
        .and_then(|w| w.trim_end_matches(':').parse().ok())
        .unwrap();
    let e = s.edges()[id as usize];
    let (a, b) = (s.vertices()[e.a as usize], s.vertices()[e.b as usize]);
    assert!(
        a.truncate() == DVec2::ZERO && b.truncate() == DVec2::ZERO,
        "{err}"
    );
}

#[test]
fn progress_counts_every_vertex() {
    let s = solid(&shapes::menger_sponge(1));
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let last = std::sync::Mutex::new((0, 0));
    setback_solid::round_with_progress(&s, &RoundOptions::new(0.1), &|d, t| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut l = last.lock().unwrap();
        l.0 = l.0.max(d);
        l.1 = t;
    })
    .unwrap();
    assert_eq!(calls.into_inner(), 40);
    assert_eq!(*last.lock().unwrap(), (40, 40));
}

#[test]
fn document_planes_carry_their_trimmed_boundaries() {
    let r = round(
        &solid(&shapes::plate_with_post(4.0, 1.0, 2.0, 3.0)),
        &RoundOptions::new(0.1),
    )
    .unwrap();
    let doc = r.to_document();
    let json: serde_json::Value = serde_json::from_str(&doc.to_json()).unwrap();
    let holed = r
        .solid()
        .faces()
        .iter()
        .position(|f| f.loops.len() == 2)
        .unwrap();
    let plane = json["patches"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["id"] == format!("f{holed}"))
        .unwrap();
    let loops = plane["boundary"].as_array().unwrap();
    assert_eq!(loops.len(), 2);
    for lp in loops {
        let lines = lp
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p.get("line").is_some())
            .count();
        assert_eq!(lines, 4);
    }
    // Seams: S-patch sides, two per edge piece side, one per edge middle.
    let sides: usize = r.vertices.iter().map(|v| v.blend.plan().len()).sum();
    assert_eq!(doc.seams.len(), sides + 4 * r.edges.len() + r.edges.len());
}

#[test]
fn regularity_notes_match_the_check() {
    let options = RoundOptions {
        check_regularity: true,
        ..RoundOptions::new(0.01)
    };
    assert!(round(&cube(), &options).unwrap().notes.is_empty());
    // Random polytopes have nearly flat edges and slivers of faces, where
    // the vertex construction may fold: reported, not refused.
    let s = solid(&shapes::random_convex_polytope(40, 3));
    let r = round(&s, &options).unwrap();
    let noted: Vec<u32> = r
        .notes
        .iter()
        .filter_map(|n| match n {
            RoundNote::IrregularPatch { vertex, .. } => Some(*vertex),
            _ => None,
        })
        .collect();
    assert_eq!(noted, r.irregular_vertices(4));
    check_seams_only(&r);
}

/// The tangent planes agree along every seam even where a patch is
/// irregular (a folded patch's normal may turn over at a seam; where its
/// Jacobian nearly vanishes the normal is only good to about 1e-10).
fn check_seams_only(r: &setback_solid::RoundedSolid) {
    let model = ExactModel::new(&r.to_document()).unwrap();
    let size = model.size();
    for c in model.check(32) {
        assert!(
            c.max_gap <= 1e-12 * size && c.max_angle <= 1e-8,
            "seam {}: {c:?}",
            c.index
        );
    }
}

/// A grid of boxes has few vertex configurations up to an axis rotation
/// and a translation among its 216 vertices: every vertex whose
/// configuration is an earlier vertex's turned and moved gets that
/// vertex's blend turned and moved, bit for bit, which is its own blend but
/// for rounding (the same recipe, every control point within 1e-9 of the
/// vertex's size), and is one of the solid's moved copies (more than the
/// vertices alike up to a translation alone); every seam of the rounded
/// solid is exactly G1.
#[test]
fn congruent_vertices_share_one_build() {
    let r = round(
        &solid(&shapes::box_grid(3, 1.0, 0.5)),
        &RoundOptions::new(0.1),
    )
    .unwrap();
    let mut first = std::collections::HashMap::new();
    let mut first_moved = std::collections::HashMap::new();
    let (mut turned, mut moved) = (0, 0);
    for (v, rv) in r.vertices.iter().enumerate() {
        let config = rv.blend.config();
        let f = *first.entry(config.congruence().0).or_insert(v);
        if *first_moved.entry(config.translation_key()).or_insert(v) != v {
            moved += 1;
        }
        if f == v {
            continue;
        }
        turned += 1;
        let expected = r.vertices[f].blend.moved_to(config).unwrap();
        let bits = |b: &setback_blend::SetbackVertexBlend| {
            let points = b.patch().control().iter().map(|h| h.to_array());
            points.map(|a| a.map(f64::to_bits)).collect::<Vec<_>>()
        };
        assert_eq!(bits(&rv.blend), bits(&expected), "vertex {v} from {f}");
        assert_eq!(rv.blend.edge_blends(), expected.edge_blends(), "vertex {v}");
        let own = setback_blend::SetbackVertexBlend::new(config).unwrap();
        assert_eq!(own.recipe().0, rv.blend.recipe().0, "vertex {v}");
        for (p, q) in own.patch().control().iter().zip(rv.blend.patch().control()) {
            let off = (p.truncate() / p.w - q.truncate() / q.w).length();
            assert!(
                off <= 1e-9 * config.size(),
                "vertex {v}: a point is {off:e} off"
            );
        }
    }
    assert!(
        turned > moved && moved >= 2 * r.vertices.len() / 3,
        "{turned} turned, {moved} moved"
    );
    assert_eq!(r.moved_copies().iter().flatten().count(), turned);
    check_exact_rounded("box_grid:3", &r);
}
