use setback_blend::{catalog, ExactModel, GeometryDocument, SetbackVertexBlend};
use std::time::Instant;
#[test]
fn probe_edges() {
    for n in [12usize, 24, 32, 48, 64, 96] {
        let c = catalog::regular_pyramid(n);
        let t = Instant::now();
        let r = SetbackVertexBlend::new(&c);
        eprintln!(
            "n={n}: {:?} sides, {:.2}s",
            r.as_ref().map(|b| b.plan.len()).map_err(|e| e.to_string()),
            t.elapsed().as_secs_f64()
        );
    }
}
#[test]
fn probe_doc() {
    let sides = 40usize;
    let depth = 12usize;
    let domain: Vec<[f64; 2]> = (0..sides)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    let text = serde_json::json!({"format":"setback-geometry","version":1,"patches":[{"id":"v","type":"spatch","sides":sides,"depth":depth,"domain":domain,"control_points":[]}],"seams":[]}).to_string();
    let doc = GeometryDocument::from_json(&text).unwrap();
    let t = Instant::now();
    let r = ExactModel::new(&doc);
    eprintln!("{:?} {:.2}s", r.err(), t.elapsed().as_secs_f64());
}
#[test]
fn probe_degree() {
    let text = r#"{"format":"setback-geometry","version":1,"patches":[{"id":"e","type":"rational_bezier_rect","degree":[18446744073709551615,0],"control_points":[]}],"seams":[]}"#;
    let doc = GeometryDocument::from_json(text).unwrap();
    eprintln!("{:?}", ExactModel::new(&doc).err());
}
