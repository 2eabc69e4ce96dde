//! Structured fuzzing of the vertex spec (`setback vertex --spec FILE.json`):
//! `VertexSpec::from_json`, `to_config` and `SetbackVertexBlend::new` on
//! mutated specs of the catalog and on random specs must return, never
//! panic or hang; a refusal names its field (or, for the geometry, its
//! edge or face); an accepted vertex is a G1 blend.
//!
//! A long run:
//! `PROPTEST_CASES=2000 cargo test -p setback-blend --test fuzz_specs -- --nocapture`.

#[path = "../../setback-solid/tests/support/alloc_meter.rs"]
mod alloc_meter;
#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;
#[path = "../../setback-solid/tests/support/json_mutate.rs"]
mod json_mutate;

use json_mutate::{apply, apply_text, edit, text, text_edit};
use proptest::prelude::*;
use serde_json::{json, Value};
use setback_blend::config::MAX_EDGES;
use setback_blend::{catalog, BlendError, ConfigError, SetbackVertexBlend, SpecError, VertexSpec};

/// Specs of catalog vertices (3 to 6 edges, reflex faces, two-sided
/// faces, unequal radii), the minimal spec and the documented example.
fn valid_specs() -> Vec<Value> {
    let mut specs: Vec<Value> = [
        "suitcase",
        "lbracket",
        "concave90-two",
        "star5",
        "threebeam",
        "suitcase-unequal",
    ]
    .iter()
    .map(|name| {
        let config = catalog::example(name).expect("catalog example").config;
        serde_json::from_str(&VertexSpec::from_config(&config).to_json()).unwrap()
    })
    .collect();
    specs.push(json!({ "edges": [
        { "direction": [-1, 0, 0] }, { "direction": [0, -1, 0] }, { "direction": [0, 0, -1] } ] }));
    specs.push(json!({
        "name": "corner", "vertex": [0, 0, 0], "radius": 1.0,
        "edges": [
            { "direction": [-1, 0, 0] },
            { "direction": [0, -1, 0], "radius": 0.5 },
            { "direction": [0, 0, -1], "setback": 2.0, "mu": 0.25, "run": 1.0 } ],
        "faces": [ { "normal": [0, 0, 1] }, { "normal": [1, 0, 0], "sides": "one" }, {} ],
        "fullness": 0.2 }));
    specs
}

/// Whether a field path like `edges[2].radius` names something the spec has.
fn field_exists(field: &str, spec: &VertexSpec) -> bool {
    let (head, rest) = field.split_once('[').unwrap_or((field, ""));
    let index = rest.split(']').next().and_then(|k| k.parse::<usize>().ok());
    match (head, index) {
        ("edges", Some(k)) | ("faces", Some(k)) => k < spec.edges.len(),
        ("edges" | "faces" | "vertex" | "radius" | "mu" | "setback_factor" | "fullness", None) => {
            true
        }
        _ => false,
    }
}

/// Parse, configure, blend; checks what each stage says.
fn exercise(text: &str) -> Result<String, TestCaseError> {
    let spec = match VertexSpec::from_json(text) {
        Ok(spec) => spec,
        Err(e) => {
            prop_assert!(
                matches!(e, SpecError::Syntax { line, .. } if line >= 1),
                "{e}"
            );
            return Ok("refused: Syntax".into());
        }
    };
    let config = match spec.to_config() {
        Ok(config) => config,
        Err(SpecError::Field { field, message }) => {
            prop_assert!(field_exists(&field, &spec), "{field}: {message}");
            return Ok("refused: Field".into());
        }
        Err(SpecError::Config(c)) => return Ok(format!("refused: Config {}", fuzz::variant(&c))),
        Err(e) => return Ok(format!("refused: {}", fuzz::variant(&e))),
    };
    match SetbackVertexBlend::new(&config) {
        Ok(blend) => {
            // Accepted means exact: G1 on every seam, up to the rounding of
            // the coordinates (`eps * extent`, seen over the smallest
            // radius and the flattest edge; see `setback-output/tests/
            // numerical_robustness.rs`). A vertex at 1e9 (found here) has
            // seams good to 2e-6 rad only: 9 times that floor.
            let r = blend.report(8, 4);
            let extent = config.vertex.abs().max_element() + config.size();
            let radius = config
                .edges
                .iter()
                .map(|e| e.radius)
                .fold(f64::INFINITY, f64::min);
            let bend = blend
                .edge_frames()
                .iter()
                .map(|f| (std::f64::consts::PI - f.alpha).abs())
                .fold(1.0, f64::min);
            let floor = f64::EPSILON * extent / (radius * bend);
            // A face normal may be off its edges by up to 1e-9 rad (the
            // NotPlanar tolerance): the seams on that face inherit about 3
            // times the tilt (found: a normal [6.4e-8, -6e-17, 0], 9.6e-10
            // off, gave 2.9e-9 rad).
            let tilt = (0..config.faces.len())
                .flat_map(|k| {
                    let n = config.faces[k].normal.normalize();
                    let next = (k + 1) % config.faces.len();
                    [k, next].map(|e| n.dot(config.edges[e].direction).asin().abs())
                })
                .fold(0.0, f64::max);
            let angle = 1e-10f64.max(100.0 * floor).max(10.0 * tilt);
            prop_assert!(
                r.max_angle() <= angle,
                "angle {:e} > {angle:e}",
                r.max_angle()
            );
            let gap = (1e-12 + 2.0 * tilt) * config.size() + 16.0 * f64::EPSILON * extent;
            prop_assert!(r.max_gap() <= gap, "gap {:e} > {gap:e}", r.max_gap());
            prop_assert!(r.consistent(), "normals disagree");
            Ok("blended".into())
        }
        Err(BlendError::Config(c)) => {
            // Geometry refusals name a local edge or face of the spec.
            let me = config.edges.len();
            let (edge, face) = config_place(&c);
            prop_assert!(
                edge.is_none_or(|k| k < me) && face.is_none_or(|k| k < me),
                "{c}"
            );
            Ok(format!("refused: Config {}", fuzz::variant(&c)))
        }
        Err(e @ BlendError::SPatch(_)) => Err(TestCaseError::fail(format!("a bug: {e}"))),
        Err(e) => Ok(format!("refused: {}", fuzz::variant(&e))),
    }
}

/// The local edge and face a configuration error names.
fn config_place(c: &ConfigError) -> (Option<usize>, Option<usize>) {
    match *c {
        ConfigError::ParallelEdges { a, b } => (Some(a.max(b)), None),
        ConfigError::NotPlanar { face, edge, .. } => (Some(edge), Some(face)),
        ConfigError::CoplanarFaces {
            edge,
            before,
            after,
            ..
        } => (Some(edge), Some(before.max(after))),
        ConfigError::BadRadius { edge, .. }
        | ConfigError::BadParameter { edge, .. }
        | ConfigError::TooSharp { edge, .. } => (Some(edge), None),
        ConfigError::SetbackTooSmall { edge, face, .. } => (Some(edge), Some(face)),
        _ => (None, None),
    }
}

#[test]
fn mutated_specs() {
    let tally = fuzz::fuzz_edits(
        "mutated_specs",
        1000,
        &valid_specs(),
        edit(),
        1..4,
        apply,
        |spec| exercise(&text(spec)),
    );
    for label in ["blended", "refused: Syntax", "refused: Field"] {
        assert!(tally.contains_key(label), "no {label:?} in {tally:?}");
    }
}

#[test]
fn damaged_spec_text() {
    let specs: Vec<String> = valid_specs().iter().map(text).collect();
    fuzz::fuzz_edits(
        "damaged_spec_text",
        500,
        &specs,
        text_edit(),
        1..3,
        apply_text,
        |t| exercise(t),
    );
}

/// A number as a spec may give it: ordinary, extreme, or degenerate.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => 0.05..3.0f64,
        1 => prop::sample::select(vec![0.0, -1.0, 1e-300, 1e-9, 1e9, 1e300, 0.999_999_999, 1.0]),
    ]
}

/// Random specs: 3 to 12 edges pointing mostly downwards (apexes, with
/// upward ones making saddles and reflex faces), optional per-edge values.
fn random_spec() -> impl Strategy<Value = Value> {
    let edge = (
        -1.0..1.0f64,
        -1.0..1.0f64,
        -1.0..0.3f64,
        prop::option::weighted(0.3, number()),
        prop::option::weighted(0.1, number()),
        prop::option::weighted(0.2, 0.0..1.0f64),
        prop::option::weighted(0.2, number()),
    )
        .prop_map(|(x, y, z, radius, setback, mu, run)| {
            let mut e = json!({ "direction": [x, y, z] });
            for (key, v) in [
                ("radius", radius),
                ("setback", setback),
                ("mu", mu),
                ("run", run),
            ] {
                if let Some(v) = v {
                    e[key] = json!(v);
                }
            }
            e
        });
    (
        prop::collection::vec(edge, 3..=12),
        prop::option::of(number()),
        prop::option::of(1.0..4.0f64),
        -1.0..1.0f64,
    )
        .prop_map(|(mut edges, radius, factor, fullness)| {
            // Counter-clockwise seen from above: sort by angle about z.
            edges.sort_by(|a, b| {
                let angle = |e: &Value| {
                    let d = &e["direction"];
                    d[1].as_f64().unwrap().atan2(d[0].as_f64().unwrap())
                };
                angle(a).total_cmp(&angle(b))
            });
            let mut spec = json!({ "edges": edges, "fullness": fullness });
            if let Some(r) = radius {
                spec["radius"] = json!(r);
            }
            if let Some(f) = factor {
                spec["setback_factor"] = json!(f);
            }
            spec
        })
}

#[test]
fn random_specs() {
    let tally = fuzz::fuzz("random_specs", 500, random_spec(), |spec| {
        exercise(&text(&spec))
    });
    assert!(tally.contains_key("blended"), "{tally:?}");
}

/// The S-patch of a vertex has up to three sides per edge and C(m + 2, 3)
/// control points: a spec of 1000 edges would ask for 4.5e9 of them (before
/// the fix: an allocation failure and abort). The count is refused first.
#[test]
fn too_many_edges_are_refused_before_building() {
    for n in [MAX_EDGES + 1, 1000, 100_000] {
        let edges: Vec<Value> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                json!({ "direction": [a.cos(), a.sin(), -1.0] })
            })
            .collect();
        let t = text(&json!({ "edges": edges }));
        let (e, bytes) = alloc_meter::peak(|| {
            let config = VertexSpec::from_json(&t).unwrap().to_config();
            config.map(|c| SetbackVertexBlend::new(&c).err())
        });
        assert_eq!(
            e,
            Err(SpecError::Config(ConfigError::TooManyEdges(n))),
            "{n}"
        );
        assert!(bytes < 32 * t.len() + (1 << 20), "{n} edges: {bytes} bytes");
        let message = SpecError::Config(ConfigError::TooManyEdges(n)).to_string();
        assert_eq!(
            message,
            format!("a vertex with {n} edges is too many to blend (at most {MAX_EDGES})")
        );
    }
    // The limit itself blends (a regular 24-gon apex: 48 sides, quickly).
    let apex = catalog::regular_pyramid(24);
    let blend = SetbackVertexBlend::new(&apex).expect("24 edges blend");
    assert_eq!(blend.plan().len(), 48);
}

/// A tiny mu gives seams off by up to 1e-8 rad (found by the parameter-file
/// fuzzer, `setback-solid/tests/fuzz_params.rs`): a spec refuses it,
/// naming the field.
#[test]
fn tiny_mu_is_refused_naming_the_field() {
    let t = r#"{"edges": [{"direction": [-1, 0, 0], "mu": 1e-9}, {"direction": [0, -1, 0]}, {"direction": [0, 0, -1]}]}"#;
    let e = VertexSpec::from_json(t).unwrap().to_config().unwrap_err();
    assert_eq!(
        e.to_string(),
        "edges[0].mu: must be at least 0.001 and below 1, got 0.000000001"
    );
    let at_floor = t.replace("1e-9", "0.001");
    let config = VertexSpec::from_json(&at_floor)
        .unwrap()
        .to_config()
        .unwrap();
    let r = SetbackVertexBlend::new(&config).unwrap().report(32, 8);
    assert!(r.max_angle() < 1e-10, "{:e}", r.max_angle());
}

/// Found by `mutated_specs` at 2000 cases: the star5 vertex moved to
/// x = 1e9 blends with seams off by 2e-6 rad. Not a construction error but
/// the rounding of coordinates 1e9 large (1e-7) seen over blends of radius
/// 1: the same vertex at the origin is good to 1e-15.
#[test]
fn a_vertex_far_from_the_origin_keeps_the_rounding_floor() {
    let config = catalog::example("star5").unwrap().config;
    let mut spec = VertexSpec::from_config(&config);
    let near = SetbackVertexBlend::new(&spec.to_config().unwrap()).unwrap();
    spec.vertex = [1e9, 0.0, 0.0];
    let far = SetbackVertexBlend::new(&spec.to_config().unwrap()).unwrap();
    let (near, far) = (near.report(8, 4).max_angle(), far.report(8, 4).max_angle());
    assert!(near < 1e-13, "{near:e}");
    let floor = f64::EPSILON * 1e9;
    assert!(far > floor && far < 100.0 * floor, "{far:e}");
}

/// Magnitudes outside 1e-50 to 1e50 are refused by name (found by
/// `mutated_specs` at 10000 cases: a vertex at 1.8e308 overflows inside
/// the construction, radii of 1e100 or 1e-100 give NaN Jacobians); within,
/// the blends are exact.
#[test]
fn extreme_magnitudes_are_refused_by_range() {
    let spec = |vertex: f64, radius: f64| {
        let t = format!(
            r#"{{"vertex": [{vertex:e}, 0, 0], "radius": {radius:e}, "edges": [{{"direction": [-1, 0, 0]}}, {{"direction": [0, -1, 0]}}, {{"direction": [0, 0, -1]}}]}}"#
        );
        VertexSpec::from_json(&t).unwrap()
    };
    for (vertex, radius, message) in [
        (f64::MAX, 1.0, "the vertex is 1.7976931348623157e308"),
        (1e60, 1.0, "the vertex is 1e60"),
        (0.0, 1e-100, "edge 0 radius is 1e-100"),
        (0.0, 1e100, "edge 0 radius is 1e100"),
    ] {
        let e = spec(vertex, radius).to_config().unwrap_err();
        assert!(
            matches!(e, SpecError::Config(ConfigError::OutOfRange { .. })),
            "{e:?}"
        );
        assert!(
            e.to_string().starts_with(message)
                && e.to_string().ends_with("from 1e-50 to 1e50 are supported"),
            "{e}"
        );
    }
    for radius in [1e-40, 1e40] {
        let config = spec(0.0, radius).to_config().unwrap();
        let r = SetbackVertexBlend::new(&config).unwrap().report(8, 4);
        assert!(
            r.max_angle() < 1e-13,
            "radius {radius:e}: {:e}",
            r.max_angle()
        );
    }
}
