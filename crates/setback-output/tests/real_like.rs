//! Real-like files: every built-in shape and the Platonic, Archimedean,
//! Catalan and Johnson solids of `setback_solid::polyhedra`, turned at
//! random and moved away from the origin, written as a file would hold
//! them (`setback_solid::real_like`: binary STL in float32, OBJ and OFF
//! with 6 and 7 significant digits) and read back. Each must build (healed to exact planes, moving no vertex
//! farther than the input tolerance) and round at 5 % of its shortest edge
//! and at 2 % of its bounding-box diagonal, with a closed, consistently
//! oriented mesh and every seam of the exact document meeting its claim.
//!
//! The offsets are [`REACH`] times as far as the default input tolerance
//! reaches for each encoding (`Encoding::offset`: 50 diagonals for float32,
//! 10 for 7 digits, 2 for 6 digits). At the full reach a tolerance capped
//! at 1e-4 of the size can fall below a 6-digit file's noise, and a face may
//! then stay split (docs/real-files.md has the count).
//!
//! A property test turns and moves random solids of the families; CI runs
//! 12 cases, more with `PROPTEST_CASES=100`.

use proptest::prelude::*;
use setback_blend::{ExactModel, Tolerances};
use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::real_like::{Encoding, ENCODINGS};
use setback_solid::{
    polyhedra, read_bytes, round, shapes, Format, PolygonSoup, RoundOptions, Solid,
};

/// How far the solids are placed, as a fraction of each encoding's reach.
const REACH: f64 = 0.75;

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

/// Builds, rounds at both radii, meshes and checks; `Err` says what failed.
fn check(name: &str, file: (Vec<u8>, Format), enc: Encoding, seams: bool) -> Result<(), String> {
    let (bytes, format) = file;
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

/// Runs a family: every solid in every encoding, seams checked.
fn family(names: &[&str]) {
    let all = solids();
    let mut failures = Vec::new();
    let mut count = 0;
    for (i, (name, soup)) in all.iter().enumerate() {
        if !names.is_empty() && !names.contains(&name.as_str()) {
            continue;
        }
        for (k, &enc) in ENCODINGS.iter().enumerate() {
            let seed = (i * ENCODINGS.len() + k) as u64;
            count += 1;
            if let Err(e) = check(name, enc.real_like(soup, seed, REACH), enc, true) {
                failures.push(e);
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
    fn any_pose_rounds(index in 0usize..40, seed in any::<u64>(), enc in 0usize..5, far in 0.0f64..REACH) {
        let all: Vec<(String, PolygonSoup)> = solids().into_iter().skip(shapes::NAMES.len()).collect();
        let (name, soup) = &all[index % all.len()];
        let enc = ENCODINGS[enc % ENCODINGS.len()];
        if let Err(e) = check(name, enc.real_like(soup, seed, far), enc, false) {
            prop_assert!(false, "{}", e);
        }
    }
}
