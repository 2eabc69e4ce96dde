//! The table of docs/real-files.md: every built-in shape and the Platonic,
//! Archimedean, Catalan and Johnson solids, turned and moved away from the
//! origin as in `setback-output/tests/real_like.rs`, written as binary STL
//! (float32), OBJ with 6 significant digits and OFF with 7, read back and
//! rounded at 5 % of the shortest edge and 2 % of the diagonal; plus the
//! thin tube of 30 sides at radius 0.24. Prints one Markdown row per family:
//! rounds, and refusals by kind.
//!
//! `cargo run --release -p setback-solid --example real_files`

#[path = "../src/polyhedra.rs"]
#[allow(dead_code)]
mod polyhedra;

mod hull {
    pub use setback_solid::shapes::convex_hull;
}

use glam::{DQuat, DVec3};
use setback_solid::{read_bytes, round, shapes, Format, RoundOptions};
#[allow(unused_imports)]
use setback_solid::{PolygonSoup, Solid};
use std::collections::BTreeMap;
use std::fmt::Write;

/// (name, digits or 0 for float32 STL, offset in diagonals)
const ENCODINGS: [(&str, usize, f64); 3] = [("stl", 0, 50.0), ("obj", 6, 2.0), ("off", 7, 10.0)];

fn write(soup: &PolygonSoup, kind: &str, digits: usize) -> (Vec<u8>, Format) {
    let num = |x: f64| format!("{:.*e}", digits.max(1) - 1, x);
    let mut s = String::new();
    match kind {
        "stl" => (soup.to_stl_binary(), Format::Stl),
        "obj" => {
            for v in &soup.vertices {
                let _ = writeln!(s, "v {} {} {}", num(v.x), num(v.y), num(v.z));
            }
            for p in &soup.polygons {
                let ids: Vec<String> = p.iter().map(|i| (i + 1).to_string()).collect();
                let _ = writeln!(s, "f {}", ids.join(" "));
            }
            (s.into_bytes(), Format::Obj)
        }
        _ => {
            let _ = writeln!(s, "OFF\n{} {} 0", soup.vertices.len(), soup.polygons.len());
            for v in &soup.vertices {
                let _ = writeln!(s, "{} {} {}", num(v.x), num(v.y), num(v.z));
            }
            for p in &soup.polygons {
                let ids: Vec<String> = p.iter().map(u32::to_string).collect();
                let _ = writeln!(s, "{} {}", p.len(), ids.join(" "));
            }
            (s.into_bytes(), Format::Off)
        }
    }
}

fn pose(seed: u64) -> (DQuat, DVec3) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let q = DQuat::from_xyzw(next(), next(), next(), next()).normalize();
    let d = DVec3::new(next(), next(), next());
    (q, if d.length() > 1e-3 { d } else { DVec3::X })
}

fn place(soup: &PolygonSoup, seed: u64, offset: f64) -> PolygonSoup {
    let (q, d) = pose(seed);
    let b = soup.bounding_box().expect("vertices");
    let mut s = soup.clone();
    for v in &mut s.vertices {
        *v = q * (*v - b.center()) + d.normalize() * offset * b.diagonal();
    }
    s
}

/// "rounds", or the kind of refusal (the error variant's name).
fn outcome(soup: &PolygonSoup, kind: &str, digits: usize) -> String {
    let kind_of = |debug: String| {
        debug
            .split(|c: char| !c.is_alphanumeric())
            .next()
            .unwrap_or("")
            .to_string()
    };
    let (bytes, format) = write(soup, kind, digits);
    let soup = match read_bytes(&bytes, format) {
        Ok(s) => s,
        Err(e) => return format!("read: {}", kind_of(format!("{e:?}"))),
    };
    let solid = match Solid::from_soup(&soup) {
        Ok(s) => s,
        Err(e) => return format!("build: {}", kind_of(format!("{e:?}"))),
    };
    let p = solid.vertices();
    let shortest = solid
        .edges()
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .fold(f64::MAX, f64::min);
    for radius in [0.05 * shortest, 0.02 * solid.bounding_box().diagonal()] {
        if let Err(e) = round(&solid, &RoundOptions::new(radius)) {
            return format!("round: {}", kind_of(format!("{e:?}")));
        }
    }
    "rounds".into()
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
    for (family, solids) in &families {
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        for (_, soup) in solids {
            for (kind, digits, offset) in ENCODINGS {
                // STL: the soup's own triangles, turned afterwards.
                let made = if kind == "stl" {
                    read_bytes(soup.to_stl_ascii().as_bytes(), Format::Stl).expect("reads")
                } else {
                    soup.clone()
                };
                *counts
                    .entry(outcome(&place(&made, seed, offset), kind, digits))
                    .or_default() += 1;
                seed += 1;
            }
        }
        let total: usize = counts.values().sum();
        let ok = counts.remove("rounds").unwrap_or(0);
        let refused: Vec<String> = counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
        println!("| {family} | {total} | {ok} | {} |", refused.join(", "));
    }
    // The tube of the issue: end annuli 0.155 wide, radius 0.24.
    let tube = tube_soup(30, 0.8325, 0.6775);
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

/// The annular prism (as `shapes::tube`), written out for older versions.
fn tube_soup(n: usize, outer: f64, inner: f64) -> PolygonSoup {
    let mut soup = PolygonSoup::new();
    for (r, z) in [(outer, 0.0), (outer, 1.0), (inner, 0.0), (inner, 1.0)] {
        for p in shapes::regular_polygon(n, r) {
            soup.add_vertex(p.extend(z));
        }
    }
    let n = n as u32;
    let id = |ring: u32, i: u32| ring * n + i % n;
    for i in 0..n {
        let j = i + 1;
        soup.add_polygon([id(0, i), id(0, j), id(1, j), id(1, i)]);
        soup.add_polygon([id(2, j), id(2, i), id(3, i), id(3, j)]);
        soup.add_polygon([id(1, i), id(1, j), id(3, j), id(3, i)]);
        soup.add_polygon([id(0, j), id(0, i), id(2, i), id(2, j)]);
    }
    soup
}
