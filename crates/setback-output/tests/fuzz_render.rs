//! Structured fuzzing of what `setback render FILE.json` does after the
//! document is validated: `mesh_document` (every curved patch tessellated,
//! planes with a "boundary" triangulated) and a small picture of it, on
//! mutated valid documents. No panic, no hang; a mesh that is made is
//! valid or refused by `Mesh::validate`, never a crash of the renderer.
//!
//! A long run:
//! `PROPTEST_CASES=2000 cargo test -p setback-output --test fuzz_render -- --nocapture`.

#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;
#[path = "../../setback-solid/tests/support/json_mutate.rs"]
mod json_mutate;

use json_mutate::{apply, edit, text};
use proptest::prelude::*;
use serde_json::{json, Value};
use setback_blend::{catalog, ExactModel, GeometryDocument, SetbackVertexBlend};
use setback_output::{mesh_document, render, RenderOptions};

/// Blend documents whose planes carry boundaries (loops of points, as
/// `setback render` reads them).
fn documents() -> Vec<Value> {
    ["suitcase", "lbracket", "concave90-two"]
        .iter()
        .map(|name| {
            let config = catalog::example(name).unwrap().config;
            let blend = SetbackVertexBlend::new(&config).unwrap();
            let mut doc: Value = serde_json::from_str(&blend.to_document().to_json()).unwrap();
            for p in doc["patches"].as_array_mut().unwrap() {
                if p["type"] == "plane" {
                    let v = |k: &str| {
                        glam::DVec3::from_array(serde_json::from_value(p[k].clone()).unwrap())
                    };
                    let (o, n) = (v("origin"), v("normal"));
                    let (e1, e2) = (
                        n.any_orthonormal_vector(),
                        n.cross(n.any_orthonormal_vector()),
                    );
                    let square = |r: f64, turn: f64| -> Vec<[f64; 3]> {
                        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                            .iter()
                            .map(|&(a, b)| (o + e1 * (a * r) + e2 * (b * r * turn)).to_array())
                            .collect()
                    };
                    // A square with a square hole (running the other way).
                    p["boundary"] = json!([square(3.0, 1.0), square(1.0, -1.0)]);
                }
            }
            doc
        })
        .collect()
}

#[test]
fn mutated_documents_mesh_and_render() {
    let tally = fuzz::fuzz_edits(
        "mesh_document",
        1000,
        &documents(),
        edit(),
        0..4,
        apply,
        |doc| {
            let Ok(doc) = GeometryDocument::from_json(&text(doc)) else {
                return Ok("refused: document".into());
            };
            let Ok(model) = ExactModel::new(&doc) else {
                return Ok("refused: model".into());
            };
            let mesh = match mesh_document(&doc, &model, 6) {
                Ok(mesh) => mesh,
                Err(e) => {
                    prop_assert!(e.to_string().starts_with("plane \""), "{e}");
                    return Ok("refused: boundary".into());
                }
            };
            let options = RenderOptions {
                width: 24,
                height: 16,
                supersample: 1,
                ..RenderOptions::default()
            };
            let image = render(&mesh, &options);
            prop_assert_eq!(image.pixels.len(), 24 * 16);
            Ok(match mesh.validate() {
                Ok(()) => "meshed".into(),
                Err(e) => format!("meshed, invalid: {}", fuzz::variant(&e)),
            })
        },
    );
    assert!(tally.contains_key("meshed"), "{tally:?}");
}
