//! STEP output from the command line: a closed solid, an open vertex
//! blend, and the refusal of a fit beyond the tolerance.

mod common;
use common::{fails, ok, read, tmp};

#[test]
fn rounded_cube_as_step() {
    let dir = tmp();
    let d = dir.path();
    let r = ok(
        d,
        &[
            "round", "cube", "--radius", "0.1", "-o", "c.step", "-o", "c.STP",
        ],
    );
    assert!(r.stdout.contains("step: 78 faces, 204 edges, 128 vertices, closed shell; 8 vertex blends exact (degree 12)"), "{}", r.stdout);
    assert!(r.stdout.contains("wrote c.step (exact B-rep, STEP AP214)"));
    let text = String::from_utf8(read(d.join("c.step"))).unwrap();
    assert_eq!(text, String::from_utf8(read(d.join("c.STP"))).unwrap());
    assert!(text.starts_with("ISO-10303-21;") && text.ends_with("END-ISO-10303-21;\n"));
    assert_eq!(text.matches("MANIFOLD_SOLID_BREP(").count(), 1);
    assert_eq!(text.matches("ADVANCED_FACE(").count(), 78);
    assert!(text.contains("'setback solids 1'") && text.contains("'setback g1 bound 0.0'"));
}

#[test]
fn vertex_blends_as_step() {
    let dir = tmp();
    let d = dir.path();
    let r = ok(d, &["vertex", "-e", "suitcase", "-o", "s.step"]);
    assert!(
        r.stdout
            .contains("open shell; 1 vertex blends exact (degree 12)"),
        "{}",
        r.stdout
    );
    let text = String::from_utf8(read(d.join("s.step"))).unwrap();
    assert!(text.contains("OPEN_SHELL(") && !text.contains("MANIFOLD_SOLID_BREP("));
    // Six edges: exact degree 30, fitted within the cap and reported.
    let r = ok(d, &["vertex", "-e", "threebeam", "-o", "t.step"]);
    assert!(
        r.stdout
            .contains("1 fitted within degree 22 (exact degree 30; vertices 0)"),
        "{}",
        r.stdout
    );
    // Twelve edges: exact degree 66, too far for one fit: exit 3, nothing written.
    fails(
        d,
        &["vertex", "-e", "pyramid12", "-o", "p.step"],
        3,
        &["vertex 0", "degree 66", "--step-tolerance"],
    );
    assert!(!d.join("p.step").exists());
    fails(
        d,
        &[
            "vertex",
            "-e",
            "suitcase",
            "--step-max-degree",
            "1",
            "-o",
            "x.step",
        ],
        2,
        &["--step-max-degree"],
    );
}
