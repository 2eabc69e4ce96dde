//! Explicit setbacks that differ too much between neighbouring edges of a
//! many-edged vertex make its S-patch fold: `round` refuses, naming the
//! vertex, the two edges (the solid's ids) and how much they may differ.

use setback_solid::{round, shapes, Params, RoundError, RoundOptions, Solid};

fn apex_case(spread: f64) -> (Solid, u32, Vec<u32>, Result<(), RoundError>) {
    let solid = Solid::from_soup(&shapes::regular_pyramid(16, 1.0, 1.5)).unwrap();
    let apex = (0..solid.vertices().len() as u32)
        .find(|&v| solid.ring(v).edges.len() == 16)
        .unwrap();
    let edges = solid.ring(apex).edges.clone();
    let setbacks: Vec<String> = edges
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let d = if k == 3 { 0.5 * (1.0 + spread) } else { 0.5 };
            format!(r#"{{ "vertex": {apex}, "edge": {e}, "setback": {d} }}"#)
        })
        .collect();
    let params =
        Params::from_json(&format!(r#"{{ "setbacks": [{}] }}"#, setbacks.join(","))).unwrap();
    let options = RoundOptions {
        params,
        ..RoundOptions::new(0.1)
    };
    let result = round(&solid, &options).map(|_| ());
    (solid, apex, edges, result)
}

#[test]
fn setbacks_alike_enough_round() {
    // 0.19 + 4 / 16^2 = 20.6% is the guide, conservative here: one edge
    // at 0.3 or 0.85 among setbacks of 0.5 (its neighbours 67% above it,
    // or it 70% above them) rounds. With the full tangent scale those two
    // folded (104 and 90 flips at 64 rings) and were passed by the rings
    // until the fold search; the easing for unequal setbacks
    // (`setback_blend::vertex::tangent_easing`) makes them regular. With
    // the face sides toward the centre as a further fallback, 0.25 (its
    // neighbours 100% above it) and 1.5 (200% above them) round too.
    for spread in [-0.5, -0.4, -0.3, -0.1, 0.1, 0.3, 0.5, 0.7, 2.0] {
        let result = apex_case(spread).3;
        assert!(result.is_ok(), "{spread}: {result:?}");
    }
}

#[test]
fn setbacks_too_unequal_are_refused_naming_the_edges() {
    // Edge 3 at 0.2 between neighbours at 0.5: they exceed it by 150%.
    let (_, apex, edges, result) = apex_case(-0.6);
    let Err(RoundError::Vertex {
        vertex, message, ..
    }) = result
    else {
        panic!("expected a vertex error, got {result:?}");
    };
    assert_eq!(vertex, apex);
    // Edge 3's setback is the odd one: its neighbour on one side is named.
    let pair = |a: usize, b: usize| format!("edges {} and {}", edges[a], edges[b]);
    let named = message.contains(&pair(2, 3)) || message.contains(&pair(3, 4));
    assert!(named, "{message}");
    assert!(message.contains("differ by 150.0%"), "{message}");
    assert!(
        message.contains("16 edges") && message.contains("about 20.6%"),
        "{message}"
    );
}
