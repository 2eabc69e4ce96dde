//! Real-like files: every built-in shape and the Platonic, Archimedean,
//! Catalan and Johnson solids of `setback_solid::polyhedra`, turned at
//! random and moved away from the origin, written as a file would hold
//! them (binary STL in float32, OBJ with 6 significant digits, OFF with 7)
//! and read back. Each must build (healed to exact planes, moving no vertex
//! farther than the input tolerance) and round at 5 % of its shortest edge
//! and at 2 % of its bounding-box diagonal, with a closed, consistently
//! oriented mesh and every seam of the exact document meeting its claim.
//!
//! The offsets are as far as the default input tolerance reaches for each
//! encoding (see `setback_solid::tolerance`): 50 diagonals for float32, 10
//! for 7 digits, 2 for 6 digits.
//!
//! A property test turns and moves random solids of the families; CI runs
//! 12 cases, more with `PROPTEST_CASES=100`.

use glam::{DQuat, DVec3};
use proptest::prelude::*;
use setback_blend::{ExactModel, Tolerances};
use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::{
    polyhedra, read_bytes, round, shapes, Format, PolygonSoup, RoundOptions, Solid,
};
use std::fmt::Write;

/// How a file holds the coordinates.
#[derive(Clone, Copy, Debug)]
enum Encoding {
    /// Binary STL: float32, triangles.
    Stl,
    /// OBJ text with this many significant digits.
    Obj(usize),
    /// OFF text with this many significant digits.
    Off(usize),
}

const ENCODINGS: [Encoding; 3] = [Encoding::Stl, Encoding::Obj(6), Encoding::Off(7)];

impl Encoding {
    /// How far from the origin, in diagonals.
    fn offset(self) -> f64 {
        match self {
            Encoding::Stl => 50.0,
            Encoding::Obj(d) | Encoding::Off(d) if d >= 7 => 10.0,
            _ => 2.0,
        }
    }

    fn write(self, soup: &PolygonSoup) -> (Vec<u8>, Format) {
        let num = |x: f64, d: usize| format!("{:.*e}", d - 1, x);
        match self {
            Encoding::Stl => (soup.to_stl_binary(), Format::Stl),
            Encoding::Obj(d) => {
                let mut s = String::new();
                for v in &soup.vertices {
                    let _ = writeln!(s, "v {} {} {}", num(v.x, d), num(v.y, d), num(v.z, d));
                }
                for p in &soup.polygons {
                    let ids: Vec<String> = p.iter().map(|i| (i + 1).to_string()).collect();
                    let _ = writeln!(s, "f {}", ids.join(" "));
                }
                (s.into_bytes(), Format::Obj)
            }
            Encoding::Off(d) => {
                let mut s = format!("OFF\n{} {} 0\n", soup.vertices.len(), soup.polygons.len());
                for v in &soup.vertices {
                    let _ = writeln!(s, "{} {} {}", num(v.x, d), num(v.y, d), num(v.z, d));
                }
                for p in &soup.polygons {
                    let ids: Vec<String> = p.iter().map(u32::to_string).collect();
                    let _ = writeln!(s, "{} {}", p.len(), ids.join(" "));
                }
                (s.into_bytes(), Format::Off)
            }
        }
    }
}

/// Every built-in shape (with its default size) and every polyhedron.
fn solids() -> Vec<(String, PolygonSoup)> {
    let mut out: Vec<(String, PolygonSoup)> = shapes::NAMES
        .iter()
        .map(|(name, _)| {
            let base = name.split(':').next().unwrap_or(name);
            (
                base.to_string(),
                shapes::by_name(base).expect("a built-in shape"),
            )
        })
        .collect();
    for family in [
        polyhedra::platonic(),
        polyhedra::archimedean(),
        polyhedra::catalan(),
        polyhedra::johnson(),
    ] {
        out.extend(family.into_iter().map(|(n, s)| (n.to_string(), s)));
    }
    out
}

/// The soup as a file of `enc` holds it before it is placed: for STL, the
/// triangles of the soup where it was made (triangulated exactly; turning
/// them afterwards keeps them triangles, as an exporter's are).
fn as_made(soup: &PolygonSoup, enc: Encoding) -> PolygonSoup {
    match enc {
        Encoding::Stl => read_bytes(soup.to_stl_ascii().as_bytes(), Format::Stl)
            .expect("the soup's own STL reads back"),
        _ => soup.clone(),
    }
}

/// `soup` turned by `rotation` about its centre and moved `offset`
/// diagonals away from the origin along `direction`.
fn place(soup: &PolygonSoup, rotation: DQuat, direction: DVec3, offset: f64) -> PolygonSoup {
    let b = soup.bounding_box().expect("a soup with vertices");
    let (c, diag) = (b.center(), b.diagonal());
    let mut s = soup.clone();
    let to = direction.normalize() * offset * diag;
    for v in &mut s.vertices {
        *v = rotation * (*v - c) + to;
    }
    s
}

/// Builds, rounds at both radii, meshes and checks; `Err` says what failed.
fn check(name: &str, soup: &PolygonSoup, enc: Encoding, seams: bool) -> Result<(), String> {
    let (bytes, format) = enc.write(soup);
    let read = read_bytes(&bytes, format).map_err(|e| format!("{name} {enc:?}: {e}"))?;
    let solid = Solid::from_soup(&read).map_err(|e| format!("{name} {enc:?}: {e}"))?;
    let h = solid.healing();
    if h.max_displacement > solid.input_tolerance() {
        return Err(format!("{name} {enc:?}: healed by {h:?}"));
    }
    let p = solid.vertices();
    let shortest = solid
        .edges()
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .fold(f64::MAX, f64::min);
    let diag = solid.bounding_box().diagonal();
    for radius in [0.05 * shortest, 0.02 * diag] {
        let what = format!("{name} {enc:?} radius {radius:.4}");
        let rounded =
            round(&solid, &RoundOptions::new(radius)).map_err(|e| format!("{what}: {e}"))?;
        let options = SolidMeshOptions {
            segments: Some(2),
            ..SolidMeshOptions::default()
        };
        let mesh = mesh_rounded_solid(&rounded, &options).map_err(|e| format!("{what}: {e}"))?;
        let report = mesh.manifold_report();
        if report.boundary_edges + report.nonmanifold_edges + report.misoriented_edges > 0 {
            return Err(format!("{what}: mesh {report:?}"));
        }
        if seams {
            let doc = rounded.to_document();
            if doc.healing.map(|r| r.max_displacement) != Some(h.max_displacement) {
                return Err(format!(
                    "{what}: the document's healing record {:?}",
                    doc.healing
                ));
            }
            let model = ExactModel::new(&doc).map_err(|e| format!("{what}: {e}"))?;
            let tol = Tolerances::default().floored(&model);
            let size = model.size();
            if let Some(c) = model.check(8).iter().find(|c| !c.meets(&tol, size)) {
                return Err(format!(
                    "{what}: seam {} gap {:e} angle {:e}",
                    c.index, c.max_gap, c.max_angle
                ));
            }
        }
    }
    Ok(())
}

/// A rotation and direction from a seed (a small LCG: reproducible).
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

/// Cases known to be refused, with a part of the message: an edge running
/// straight on through a vertex (corner_post's step meeting its wall) is
/// no longer exactly straight after healing text coordinates, and the least
/// setback where its contact lines cross grows without bound.
const KNOWN_REFUSALS: [(&str, &str, &str); 1] =
    [("corner_post", "Off(7)", "even the least setbacks")];

/// Runs a family: every solid in every encoding (seams checked for the STL).
fn family(names: &[&str]) {
    let all = solids();
    let mut failures = Vec::new();
    let mut count = 0;
    for (i, (name, soup)) in all.iter().enumerate() {
        if !names.is_empty() && !names.contains(&name.as_str()) {
            continue;
        }
        for (k, enc) in ENCODINGS.iter().enumerate() {
            let (q, d) = pose((i * 3 + k) as u64);
            let placed = place(&as_made(soup, *enc), q, d, enc.offset());
            count += 1;
            let known = KNOWN_REFUSALS
                .iter()
                .find(|(n, e, _)| n == name && *e == format!("{enc:?}"));
            match (
                check(name, &placed, *enc, matches!(enc, Encoding::Stl)),
                known,
            ) {
                (Ok(()), None) => {}
                (Err(e), Some((_, _, why))) if e.contains(why) => {}
                (Ok(()), Some(_)) => failures.push(format!(
                    "{name} {enc:?} rounds now: take it off KNOWN_REFUSALS"
                )),
                (Err(e), _) => failures.push(e),
            }
        }
    }
    assert!(count > 0);
    assert!(
        failures.is_empty(),
        "{} of {count} failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn names(family: Vec<polyhedra::Named>) -> Vec<&'static str> {
    family.into_iter().map(|(n, _)| n).collect()
}

#[test]
fn built_in_shapes_from_real_like_files_round() {
    let shape_names: Vec<&str> = shapes::NAMES
        .iter()
        .map(|(n, _)| n.split(':').next().unwrap_or(n))
        .collect();
    family(&shape_names);
}

#[test]
fn platonic_solids_from_real_like_files_round() {
    family(&names(polyhedra::platonic()));
}

#[test]
fn archimedean_solids_from_real_like_files_round() {
    family(&names(polyhedra::archimedean()));
}

#[test]
fn catalan_solids_from_real_like_files_round() {
    family(&names(polyhedra::catalan()));
}

#[test]
fn johnson_solids_from_real_like_files_round() {
    family(&names(polyhedra::johnson()));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn any_pose_rounds(index in 0usize..40, seed in any::<u64>(), enc in 0usize..3, far in 0.0f64..1.0) {
        let all: Vec<(String, PolygonSoup)> = solids().into_iter().skip(shapes::NAMES.len()).collect();
        let (name, soup) = &all[index % all.len()];
        let enc = ENCODINGS[enc];
        let (q, d) = pose(seed);
        let placed = place(&as_made(soup, enc), q, d, far * enc.offset());
        if let Err(e) = check(name, &placed, enc, false) {
            prop_assert!(false, "{}", e);
        }
    }
}
