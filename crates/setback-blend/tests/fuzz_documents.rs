//! Structured fuzzing of the exact-geometry JSON (`setback check`, `setback
//! render FILE.json`): `GeometryDocument::from_json`, `ExactModel::new` and
//! `ExactModel::check` on mutated valid documents must return, never panic
//! or hang, allocate at most a small multiple of the text, and name the
//! place of every refusal (line and column, patch id or seam number).
//!
//! CI runs a fixed seed and budget; a long run:
//! `PROPTEST_CASES=2000 cargo test -p setback-blend --test fuzz_documents -- --nocapture`.

#[path = "../../setback-solid/tests/support/alloc_meter.rs"]
mod alloc_meter;
#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;
#[path = "../../setback-solid/tests/support/json_mutate.rs"]
mod json_mutate;

use json_mutate::{apply, apply_text, edit, text, text_edit};
use proptest::prelude::*;
use serde_json::{json, Value};
use setback_blend::{catalog, DocumentError, ExactModel, GeometryDocument, SetbackVertexBlend};
use std::path::Path;

/// A few real documents: vertex blends with 6, 7 and 24 S-patch sides
/// (S-patches, edge blends, planes and every seam kind they have), and a
/// tiny hand-written one with a G0 seam between two curved patches.
fn valid_documents() -> Vec<Value> {
    let mut docs: Vec<Value> = ["suitcase", "concave90-two", "pyramid12"]
        .iter()
        .map(|name| {
            let config = catalog::example(name).expect("catalog example").config;
            let blend = SetbackVertexBlend::new(&config).expect("catalog blends");
            serde_json::from_str(&blend.to_document().to_json()).expect("valid JSON")
        })
        .collect();
    docs.push(tiny_document());
    docs
}

/// A flat depth-1 triangle S-patch, a bilinear patch sharing its side 1,
/// and a plane under both.
fn tiny_document() -> Value {
    let c = |k: f64| {
        let a = std::f64::consts::TAU * k / 3.0;
        [a.cos(), a.sin()]
    };
    json!({
        "format": "setback-geometry",
        "version": 1,
        "patches": [
            { "id": "s", "type": "spatch", "sides": 3, "depth": 1,
              "domain": [c(0.0), c(1.0), c(2.0)],
              "control_points": [
                  { "index": [1, 0, 0], "point": [0, 0, 0], "weight": 1 },
                  { "index": [0, 1, 0], "point": [1, 0, 0], "weight": 1 },
                  { "index": [0, 0, 1], "point": [0, 1, 0], "weight": 1 } ] },
            { "id": "r", "type": "rational_bezier_rect", "degree": [1, 1],
              "control_points": [
                  [ { "point": [0, 0, 0], "weight": 1 }, { "point": [0, -1, 0], "weight": 1 } ],
                  [ { "point": [1, 0, 0], "weight": 2 }, { "point": [1, -1, 0], "weight": 2 } ] ] },
            { "id": "p", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1],
              "boundary": [[{ "line": [[0, 0, 0], [1, 0, 0]] }]] }
        ],
        "seams": [
            { "a": { "patch": "s", "side": 1 }, "b": { "patch": "r", "boundary": "v0" },
              "continuity": "G0" },
            { "a": { "patch": "r", "boundary": "u1" }, "b": { "patch": "p" },
              "reversed": true, "continuity": "G1" }
        ]
    })
}

/// Parses, validates and checks; the outcome's label, after checking that
/// a refusal names its place and that a model's checks are sane.
fn exercise(text: &str) -> Result<String, TestCaseError> {
    let (result, bytes) = alloc_meter::peak(|| {
        GeometryDocument::from_json(text).and_then(|doc| ExactModel::new(&doc).map(|m| (doc, m)))
    });
    // Parsing holds the text's tree; a model, its evaluation tables. Both
    // are bounded by what the text lists.
    prop_assert!(
        bytes <= 48 * text.len() + (1 << 20),
        "{bytes} bytes for {} bytes of text",
        text.len()
    );
    match result {
        Ok((doc, model)) => {
            let checks = model.check(4);
            prop_assert_eq!(checks.len(), doc.seams.len());
            for c in &checks {
                prop_assert!(!c.max_gap.is_nan() && !c.max_angle.is_nan(), "{:?}", c);
                prop_assert!(c.max_gap >= 0.0 && c.max_angle >= 0.0, "{:?}", c);
            }
            Ok("accepted".into())
        }
        Err(e) => {
            let lines = text.lines().count().max(1);
            match &e {
                DocumentError::Syntax { line, column, .. } => {
                    prop_assert!(*line >= 1 && *line <= lines, "{e} (column {column})")
                }
                DocumentError::Patch { id, .. } => {
                    prop_assert!(e.to_string().starts_with(&format!("patch {id:?}: ")), "{e}");
                }
                DocumentError::Seam { index, .. } => {
                    let doc = GeometryDocument::from_json(text).expect("parsed before");
                    prop_assert!(*index < doc.seams.len(), "{e}");
                    prop_assert!(e.to_string().starts_with(&format!("seam {index}: ")), "{e}");
                }
                DocumentError::Format { .. } => {}
            }
            Ok(format!("refused: {}", fuzz::variant(&e)))
        }
    }
}

#[test]
fn mutated_documents() {
    let tally = fuzz::fuzz_edits(
        "mutated_documents",
        1000,
        &valid_documents(),
        edit(),
        1..5,
        apply,
        |doc| exercise(&text(doc)),
    );
    // The budget reaches every stage: some documents pass, some fail each check.
    for label in ["accepted", "refused: Syntax", "refused: Patch"] {
        assert!(tally.contains_key(label), "no {label:?} in {tally:?}");
    }
}

#[test]
fn damaged_document_text() {
    let docs: Vec<String> = valid_documents().iter().map(text).collect();
    fuzz::fuzz_edits(
        "damaged_document_text",
        500,
        &docs,
        text_edit(),
        1..4,
        apply_text,
        |t| exercise(t),
    );
}

/// The control points of an S-patch carry their indices: any order is the
/// same patch, bit for bit.
#[test]
fn control_point_order_does_not_matter() {
    let doc = valid_documents().swap_remove(0);
    let reference = ExactModel::new(&serde_json::from_value(doc.clone()).unwrap())
        .unwrap()
        .check(8);
    assert!(reference.iter().all(|c| c.max_angle < 1e-10));
    let count = doc["patches"][0]["control_points"]
        .as_array()
        .unwrap()
        .len();
    fuzz::fuzz(
        "control_point_order",
        100,
        Just((0..count).collect::<Vec<usize>>()).prop_shuffle(),
        |order| {
            let mut d = doc.clone();
            let points = d["patches"][0]["control_points"].as_array_mut().unwrap();
            let shuffled: Vec<Value> = order.iter().map(|&i| points[i].clone()).collect();
            *points = shuffled;
            let model = ExactModel::new(&serde_json::from_value(d).unwrap()).unwrap();
            prop_assert_eq!(model.check(8), reference.clone());
            Ok("same".into())
        },
    );
}

/// An S-patch document with `sides` domain corners (regular) and the given
/// depth and control points.
fn spatch_claim(sides: u64, depth: u64, corners: usize, points: Value) -> String {
    let domain: Vec<[f64; 2]> = (0..corners)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / corners as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    text(&json!({
        "format": "setback-geometry", "version": 1,
        "patches": [{ "id": "big", "type": "spatch", "sides": sides, "depth": depth,
                      "domain": domain, "control_points": points }],
        "seams": []
    }))
}

/// Size claims are refused by counting, before anything of that size is
/// allocated. Before the fix, (40, 12) asked for 6.3 TB and aborted, and
/// (4096, 32) overflowed computing the count.
#[test]
fn huge_spatch_claims_are_refused_before_allocating() {
    let point = json!({ "index": [1, 0, 0], "point": [0, 0, 0], "weight": 1 });
    let cases = [
        (4096, 32, 4096, json!([]), "has more than 2^64"),
        (
            40,
            12,
            40,
            json!([]),
            "0 control points, a 40-sided depth-12 S-patch has 158753389900",
        ),
        (
            24,
            32,
            24,
            json!([point]),
            "1 control points, a 24-sided depth-32 S-patch has",
        ),
        // One control point per index, but each index far too short: the
        // set (count x sides = 16 MB) is not built for them.
        (
            4000,
            1,
            4000,
            json!(vec![
                json!({ "index": [], "point": [0, 0, 0], "weight": 1 });
                4000
            ]),
            "control point index [] is not 4000 parts summing to 1",
        ),
        (4097, 1, 4097, json!([]), "unsupported S-patch: 4097 sides"),
        (
            3,
            33,
            3,
            json!([]),
            "unsupported S-patch: 3 sides, depth 33",
        ),
        (
            1_000_000_000,
            3,
            3,
            json!([]),
            "unsupported S-patch: 1000000000 sides",
        ),
        (u64::MAX, u64::MAX, 3, json!([]), "unsupported S-patch"),
        (5, 3, 4, json!([]), "domain has 4 corners for 5 sides"),
    ];
    for (sides, depth, corners, points, message) in cases {
        let t = spatch_claim(sides, depth, corners, points);
        let (result, bytes) =
            alloc_meter::peak(|| GeometryDocument::from_json(&t).and_then(|d| ExactModel::new(&d)));
        let e = result.expect_err("refused");
        assert!(
            matches!(&e, DocumentError::Patch { id, .. } if id == "big"),
            "({sides}, {depth}): {e:?}"
        );
        assert!(e.to_string().contains(message), "({sides}, {depth}): {e}");
        // Parsing alone takes up to about 20 times the text (serde buffers
        // flattened, tagged records).
        assert!(
            bytes < 32 * t.len() + (1 << 20),
            "({sides}, {depth}): {bytes} bytes"
        );
    }
}

/// `degree` is a usize: a huge one is refused, not overflowed in `degree + 1`
/// (a panic in debug builds).
#[test]
fn huge_degrees_are_refused() {
    for degree in [
        json!([u64::MAX, 0]),
        json!([0, u64::MAX]),
        json!([1_000_000_000, 1]),
    ] {
        let t = text(&json!({
            "format": "setback-geometry", "version": 1,
            "patches": [{ "id": "r", "type": "rational_bezier_rect", "degree": degree,
                          "control_points": [[{ "point": [0, 0, 0], "weight": 1 }]] }],
            "seams": []
        }));
        let e = ExactModel::new(&GeometryDocument::from_json(&t).unwrap()).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("patch \"r\": control points are not"),
            "{e}"
        );
    }
}

/// A plane's `boundary` of none of the three shapes (loop of points, loops
/// of points, loops of pieces) is refused with an error naming the plane
/// and the shapes; a well-formed one reads back as it was written.
#[test]
fn a_malformed_boundary_names_its_plane() {
    let mut doc = tiny_document();
    for bad in [
        json!("square"),
        json!([[{ "line": [[0, 0, 0]] }]]),
        json!([[{ "patch": "s", "side": -1 }]]),
        json!([[{ "patch": "s", "side": 1, "reversed": "yes" }]]),
        json!([[[0, 0]]]),
        json!({ "loops": [] }),
    ] {
        doc["patches"][2]["boundary"] = bad.clone();
        let e = GeometryDocument::from_json(&text(&doc)).unwrap_err();
        assert!(
            matches!(&e, DocumentError::Patch { id, .. } if id == "p"),
            "{bad}: {e}"
        );
        assert!(
            e.to_string()
                .starts_with("patch \"p\": boundary must be a loop of [x, y, z] points"),
            "{bad}: {e}"
        );
    }
    let pieces = |reversed: Value| {
        json!([[{ "patch": "s", "side": 1, "reversed": reversed },
                { "line": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]] }]])
    };
    doc["patches"][2]["boundary"] = pieces(Value::Null);
    doc["patches"][2]["boundary"][0][0]
        .as_object_mut()
        .unwrap()
        .remove("reversed");
    let read = GeometryDocument::from_json(&text(&doc)).unwrap();
    let written: Value = serde_json::from_str(&read.to_json()).unwrap();
    assert_eq!(written["patches"][2]["boundary"], pieces(json!(false)));
}

/// Deep nesting (in a `boundary`, or anywhere) is a syntax
/// error at serde_json's recursion limit, not a stack overflow.
#[test]
fn deep_nesting_is_a_syntax_error() {
    let depth = 100_000;
    let boundary = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
    let t = format!(
        r#"{{"format":"setback-geometry","version":1,"seams":[],"patches":[{{"id":"p","type":"plane","origin":[0,0,0],"normal":[0,0,1],"boundary":{boundary}}}]}}"#
    );
    let e = GeometryDocument::from_json(&t).unwrap_err();
    assert!(
        matches!(&e, DocumentError::Syntax { line: 1, .. })
            && e.to_string().contains("recursion limit"),
        "{e}"
    );
}

/// Every file of `tests/corpus/geometry`: `ok-*` files validate and meet
/// their claims; `err-*` files are refused with the message their first
/// line in `EXPECTED` gives (crashes found by the fuzzers stay here).
#[test]
fn corpus() {
    const EXPECTED: &[(&str, &str)] = &[
        (
            "err-degree-overflow.json",
            "patch \"e\": control points are not 18446744073709551616 x 1",
        ),
        (
            "err-spatch-40x12-no-points.json",
            "patch \"v\": 0 control points, a 40-sided depth-12 S-patch has 158753389900",
        ),
        (
            "err-duplicate-control-point.json",
            "patch \"v\": control point [3, 0, 0] is listed twice",
        ),
        ("err-duplicate-id.json", "patch \"s\": the id is used twice"),
        (
            "err-seam-side-zero.json",
            "seam 0: S-patch \"s\" needs a side from 1 to 3, got Some(0)",
        ),
        (
            "err-seam-plane-first.json",
            "seam 0: \"p\" is a plane: it can only be seam end b",
        ),
        ("err-nan-weight.json", "line 1, column"),
        (
            "err-zero-weight.json",
            "patch \"v\": control point [1, 1, 1] has weight 0: weights must not be 0",
        ),
        (
            "err-negative-corner-weight.json",
            "patch \"v\": control point [3, 0, 0] has weight -1: a corner's weight must be positive",
        ),
        (
            "err-zero-normal.json",
            "patch \"p\": plane origin and normal must be finite, the normal non-zero",
        ),
        (
            "err-wrong-version.json",
            "not a setback-geometry version 1 file",
        ),
        ("err-missing-seams.json", "missing field `seams`"),
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/geometry");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if !name.ends_with(".json") {
            continue;
        }
        seen += 1;
        let t = std::fs::read_to_string(&path).unwrap();
        exercise(&t).unwrap_or_else(|e| panic!("{name}: {e}"));
        let result = GeometryDocument::from_json(&t).and_then(|d| ExactModel::new(&d));
        if name.starts_with("ok-") {
            let model = result.unwrap_or_else(|e| panic!("{name}: {e}"));
            let size = model.size();
            for c in model.check(16) {
                assert!(c.meets(&Default::default(), size), "{name}: {c:?}");
            }
        } else {
            let (_, message) = EXPECTED
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("{name}: add its expected message to EXPECTED"));
            let e = result.err().unwrap_or_else(|| panic!("{name}: accepted"));
            assert!(e.to_string().contains(message), "{name}: {e}");
        }
    }
    assert!(seen > EXPECTED.len(), "corpus missing files: {seen}");
}
