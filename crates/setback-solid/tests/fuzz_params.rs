//! Structured fuzzing of the parameter file (`setback round --params
//! FILE.json`): `Params::from_json` and `round` on an L-bracket with
//! mutated valid files. No panic, no hang; a refusal names the entry
//! (`edges[2]`) or the solid's vertex or edge; a rounding that succeeds is
//! G1 on every seam of its exact document.
//!
//! A long run:
//! `PROPTEST_CASES=2000 cargo test -p setback-solid --test fuzz_params -- --nocapture`.

#[path = "support/alloc_meter.rs"]
mod alloc_meter;
#[path = "support/fuzz.rs"]
mod fuzz;
#[path = "support/json_mutate.rs"]
mod json_mutate;

use json_mutate::{apply, apply_text, edit, text, text_edit};
use proptest::prelude::*;
use serde_json::{json, Value};
use setback_blend::{ExactModel, Tolerances};
use setback_solid::{round, shapes, Params, ParamsError, RoundError, RoundOptions, Solid};

/// The L-bracket 3 x 2 x 1, 0.5 thick: 12 vertices, 18 edges, one concave.
fn bracket() -> Solid {
    Solid::from_soup(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0)).unwrap()
}

/// Valid files for the bracket: ids and positions, radii, mu, setbacks.
fn valid_params(solid: &Solid) -> Vec<Value> {
    let p = |v: u32| solid.vertices()[v as usize].to_array();
    // The longest edge gets explicit setbacks at both ends.
    let length = |e: &setback_solid::Edge| {
        (solid.vertices()[e.a as usize] - solid.vertices()[e.b as usize]).length()
    };
    let long = (0..solid.edges().len())
        .max_by(|&i, &j| length(&solid.edges()[i]).total_cmp(&length(&solid.edges()[j])))
        .unwrap();
    let e0 = solid.edges()[long];
    let e5 = solid.edges()[5];
    vec![
        json!({ "edges": [ { "edge": 0, "radius": 0.05 }, { "edge": 3, "mu": 0.25 } ] }),
        json!({
            "edges": [ { "edge": [p(e5.a), p(e5.b)], "radius": 0.08, "mu": 0.4 } ],
            "setbacks": [ { "vertex": e0.a, "edge": long, "setback": 0.3 },
                          { "vertex": p(e0.b), "edge": [p(e0.a), p(e0.b)], "setback": 0.25 } ]
        }),
        json!({ "sharp": [] , "edges": [], "setbacks": [] }),
        json!({ "sharp": [7] }),
    ]
}

/// Parses and rounds; checks where a refusal points and what a success is.
fn exercise(solid: &Solid, text: &str) -> Result<String, TestCaseError> {
    let (parsed, heap) = alloc_meter::peak(|| Params::from_json(text));
    prop_assert!(heap <= 64 * text.len() + (1 << 20), "{heap} bytes");
    let params = match parsed {
        Ok(p) => p,
        Err(e) => {
            prop_assert!(
                matches!(e, ParamsError::Syntax { line, .. } if line >= 1),
                "{e}"
            );
            return Ok("refused: Syntax".into());
        }
    };
    let options = RoundOptions {
        params: params.clone(),
        ..RoundOptions::new(0.1)
    };
    match round(solid, &options) {
        Ok(rounded) => {
            let model = ExactModel::new(&rounded.to_document())
                .map_err(|e| TestCaseError::fail(format!("the exact document is invalid: {e}")))?;
            let tol = Tolerances {
                gap: 1e-12,
                angle: 1e-10,
            };
            let size = model.size();
            for c in model.check(8) {
                prop_assert!(c.meets(&tol, size), "{c:?}");
            }
            Ok("rounded".into())
        }
        Err(RoundError::Params(ParamsError::Unknown { entry, what }))
        | Err(RoundError::Params(ParamsError::BadValue { entry, what })) => {
            prop_assert!(entry_exists(&entry, &params), "{entry}: {what}");
            Ok("refused: Params".into())
        }
        Err(e) => {
            let ids = named_ids(&e);
            let (nv, ne) = (solid.vertices().len() as u32, solid.edges().len() as u32);
            prop_assert!(ids.0.iter().all(|&v| v < nv), "{e}");
            prop_assert!(ids.1.iter().all(|&x| x < ne), "{e}");
            Ok(format!("refused: {}", fuzz::variant(&e)))
        }
    }
}

/// Whether `edges[2]`, `setbacks[0]` or `sharp[1]` is in the file.
fn entry_exists(entry: &str, p: &Params) -> bool {
    let (list, rest) = entry.split_once('[').unwrap_or((entry, ""));
    let k: usize = rest.trim_end_matches(']').parse().unwrap_or(usize::MAX);
    match list {
        "edges" => k < p.edges.len(),
        "setbacks" => k < p.setbacks.len(),
        "sharp" => k < p.sharp.len(),
        _ => false,
    }
}

/// The vertex and edge ids a rounding error names.
fn named_ids(e: &RoundError) -> (Vec<u32>, Vec<u32>) {
    match e {
        RoundError::Vertex { vertex, .. } | RoundError::SpringCurveLeavesFace { vertex, .. } => {
            (vec![*vertex], vec![])
        }
        RoundError::SetbackTooSmall { vertex, edge, .. } => (vec![*vertex], vec![*edge]),
        RoundError::SetbackTooLarge {
            edge,
            vertices,
            vertex,
            ..
        } => (vec![vertices[0], vertices[1], *vertex], vec![*edge]),
        RoundError::RadiusTooLargeForEdge { edge, vertices, .. } => {
            (vertices.to_vec(), vec![*edge])
        }
        RoundError::SharpEdgesUnsupported { edges } => (vec![], edges.clone()),
        _ => (vec![], vec![]),
    }
}

#[test]
fn mutated_params_on_a_bracket() {
    let solid = bracket();
    let files = valid_params(&solid);
    // The valid files themselves: three round, the sharp one is refused.
    let labels: Vec<String> = files
        .iter()
        .map(|f| exercise(&solid, &text(f)).unwrap())
        .collect();
    assert_eq!(
        labels,
        [
            "rounded",
            "rounded",
            "rounded",
            "refused: SharpEdgesUnsupported"
        ]
    );
    let tally = fuzz::fuzz_edits("mutated_params", 500, &files, edit(), 1..4, apply, |f| {
        exercise(&solid, &text(f))
    });
    for label in ["rounded", "refused: Syntax", "refused: Params"] {
        assert!(tally.contains_key(label), "no {label:?} in {tally:?}");
    }
}

#[test]
fn damaged_params_text() {
    let solid = bracket();
    let files: Vec<String> = valid_params(&solid).iter().map(text).collect();
    fuzz::fuzz_edits(
        "damaged_params_text",
        200,
        &files,
        text_edit(),
        1..3,
        apply_text,
        |t| exercise(&solid, t),
    );
}

/// Every file of `tests/corpus/params` on the bracket: `ok-*` files round
/// and are G1; `err-*` files are refused with the message in `EXPECTED`.
/// `err-tiny-mu.json` was found by `mutated_params`: mu 2.5e-10 was
/// accepted, and the seams of its S-patches were off by 1e-8 rad (the
/// cross-boundary tangent drowned in rounding); mu below 0.001 is refused.
#[test]
fn corpus() {
    const EXPECTED: &[(&str, &str)] = &[
        (
            "err-tiny-mu.json",
            "parameter file, edges[1]: mu 0.00000000025 must be in [0.001, 1)",
        ),
        (
            "err-edge-out-of-range.json",
            "parameter file, edges[0]: no edge 4294967295 (the solid has 18)",
        ),
        (
            "err-negative-radius.json",
            "parameter file, edges[0]: radius -0.05 must be a positive number",
        ),
        (
            "err-no-such-vertex.json",
            "parameter file, setbacks[0]: no vertex at",
        ),
        ("err-unknown-field.json", "parameter file, line 1, column"),
        (
            "err-huge-setback.json",
            "setback 1000000000 at vertex 0 does not fit",
        ),
        (
            "err-huge-radius.json",
            "edge 0 radius is 1e300: lengths and coordinates from 1e-50 to 1e50",
        ),
    ];
    let solid = bracket();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/params");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        seen += 1;
        let t = std::fs::read_to_string(&path).unwrap();
        let label = exercise(&solid, &t).unwrap_or_else(|e| panic!("{name}: {e}"));
        let result = Params::from_json(&t)
            .map_err(RoundError::from)
            .and_then(|params| {
                round(
                    &solid,
                    &RoundOptions {
                        params,
                        ..RoundOptions::new(0.1)
                    },
                )
            });
        if name.starts_with("ok-") {
            assert_eq!(label, "rounded", "{name}");
        } else {
            let (_, message) = EXPECTED
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("{name}: add its expected message to EXPECTED"));
            let e = result.err().unwrap_or_else(|| panic!("{name}: accepted"));
            assert!(e.to_string().contains(message), "{name}: {e}");
        }
    }
    assert_eq!(seen, EXPECTED.len() + 2);
}

/// The same floor on mu wherever a user gives it.
#[test]
fn tiny_mu_is_refused_everywhere() {
    let options = RoundOptions {
        mu: 1e-9,
        ..RoundOptions::new(0.1)
    };
    let e = round(&bracket(), &options).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid option: mu 0.000000001 must be in [0.001, 1)"
    );
    // At the floor the seams still meet 1e-10 rad (measured: 1.3e-11).
    let options = RoundOptions {
        mu: setback_blend::config::MIN_MU,
        ..RoundOptions::new(0.1)
    };
    let rounded = round(&bracket(), &options).unwrap();
    let model = ExactModel::new(&rounded.to_document()).unwrap();
    let worst = model
        .check(16)
        .iter()
        .map(|c| c.max_angle)
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst:e}");
}
