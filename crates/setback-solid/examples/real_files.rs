//! The table of docs/real-files.md: every built-in shape and the Platonic,
//! Archimedean, Catalan and Johnson solids, turned and moved away from the
//! origin to the full reach of each encoding (`setback_solid::real_like`),
//! written as binary STL (float32) and as OBJ and OFF with 6 and 7
//! significant digits, read back and
//! rounded at 5 % of the shortest edge and 2 % of the diagonal; plus the
//! thin tube of 30 sides at radius 0.24. Prints one Markdown row per family:
//! rounds, and refusals by kind.
//!
//! `cargo run --release -p setback-solid --example real_files`

use setback_solid::real_like::ENCODINGS;
use setback_solid::{polyhedra, read_bytes, round, shapes, PolygonSoup, RoundOptions, Solid};
use std::collections::BTreeMap;

/// Nothing where the file rounds, else the kind of refusal (the stage and
/// the error variant's name) and its message.
fn outcome(file: (Vec<u8>, setback_solid::Format)) -> Result<(), (String, String)> {
    let kind_of = |debug: String| {
        debug
            .split(|c: char| !c.is_alphanumeric())
            .next()
            .unwrap_or("")
            .to_string()
    };
    let (bytes, format) = file;
    let soup = match read_bytes(&bytes, format) {
        Ok(s) => s,
        Err(e) => {
            return Err((
                format!("read: {}", kind_of(format!("{e:?}"))),
                e.to_string(),
            ))
        }
    };
    let solid = match Solid::from_soup(&soup) {
        Ok(s) => s,
        Err(e) => {
            return Err((
                format!("build: {}", kind_of(format!("{e:?}"))),
                e.to_string(),
            ))
        }
    };
    let p = solid.vertices();
    let shortest = solid
        .edges()
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .fold(f64::MAX, f64::min);
    for radius in [0.05 * shortest, 0.02 * solid.bounding_box().diagonal()] {
        if let Err(e) = round(&solid, &RoundOptions::new(radius)) {
            let kind = format!("round: {}", kind_of(format!("{e:?}")));
            return Err((kind, format!("radius {radius:.4e}: {e}")));
        }
    }
    Ok(())
}

fn main() {
    let mut shapes_family: Vec<(&str, PolygonSoup)> = Vec::new();
    for (name, _) in shapes::NAMES {
        let base = name.split(':').next().unwrap_or(name);
        shapes_family.push((base, shapes::by_name(base).expect("a shape")));
    }
    let families = [
        ("built-in shapes", shapes_family),
        ("Platonic", polyhedra::platonic()),
        ("Archimedean", polyhedra::archimedean()),
        ("Catalan", polyhedra::catalan()),
        ("Johnson (16)", polyhedra::johnson()),
    ];
    println!("| family | cases | round | refused (by kind) |");
    println!("|---|---|---|---|");
    let mut seed = 0u64;
    let mut refusals = Vec::new();
    for (family, solids) in &families {
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        for (name, soup) in solids {
            for enc in ENCODINGS {
                let file = enc.real_like(soup, seed, 1.0);
                let kind = match outcome(file) {
                    Ok(()) => "rounds".to_string(),
                    Err((kind, message)) => {
                        refusals.push(format!("{name} as {enc:?} (seed {seed}): {message}"));
                        kind
                    }
                };
                *counts.entry(kind).or_default() += 1;
                seed += 1;
            }
        }
        let total: usize = counts.values().sum();
        let ok = counts.remove("rounds").unwrap_or(0);
        let refused: Vec<String> = counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
        println!("| {family} | {total} | {ok} | {} |", refused.join(", "));
    }
    for refusal in &refusals {
        println!("\nRefused: {refusal}");
    }
    // A thin tube: end annuli 0.155 wide, radius 0.24.
    let tube = shapes::tube(30, 0.8325, 0.6775, 1.0);
    let tube_outcome = match Solid::from_soup(&tube).map(|s| round(&s, &RoundOptions::new(0.24))) {
        Ok(Ok(_)) => "rounds (blends overlap)".to_string(),
        Ok(Err(e)) => format!(
            "refused: {}",
            format!("{e:?}").split('{').next().unwrap_or("").trim()
        ),
        Err(e) => format!("build: {e}"),
    };
    println!("\nTube of 30 sides, outer radius 0.8325, inner 0.6775, radius 0.24: {tube_outcome}");
}
