//! `setback round`, run in temporary folders: a built-in cube and an
//! L-bracket OBJ file rounded into every format (checked by content: exact
//! seams, closed meshes, counts), the summary, and the error paths with
//! their exit statuses and one-line messages.

use setback_blend::{Continuity, ExactModel, GeometryDocument};
use setback_solid::{read_path, shapes, PolygonSoup, Solid};
use std::collections::HashMap;
use std::path::Path;

mod common;
use common::{fails, files, ok, read, setback_in, stl_triangles, tmp};

/// Every seam of an exact-geometry file: gaps below 1e-9 of the model's
/// size, and G1 seams' normals within 1e-10 rad and on the same side.
/// Returns the number of seams.
fn check_exact(path: &Path) -> usize {
    let doc = GeometryDocument::from_json(&String::from_utf8(read(path)).unwrap()).unwrap();
    let model = ExactModel::new(&doc).unwrap();
    let checks = model.check(24);
    assert!(!checks.is_empty());
    for c in &checks {
        assert!(c.max_gap <= 1e-9 * model.size(), "{c:?}");
        if c.claimed == Continuity::G1 {
            assert!(c.max_angle <= 1e-10 && c.consistent, "{c:?}");
        }
    }
    checks.len()
}

/// A mesh read back: every (undirected) edge is used by exactly two
/// triangles, once in each direction, and it builds a solid of the same
/// Euler characteristic as the model rounded.
fn assert_closed(path: &Path, euler: i64) -> PolygonSoup {
    let soup = read_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut half_edges: HashMap<(u32, u32), usize> = HashMap::new();
    for polygon in &soup.polygons {
        for k in 0..polygon.len() {
            let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
            *half_edges.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &half_edges {
        let back = half_edges.get(&(b, a)).copied().unwrap_or(0);
        assert!(
            n == 1 && back == 1,
            "{}: edge {a}-{b} used {n} times this way and {back} times back",
            path.display()
        );
    }
    let solid = Solid::from_soup(&soup).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(solid.euler_characteristic(), euler, "{}", path.display());
    soup
}

/// The number in `line` after `prefix`, e.g. `mesh: 2436 triangles` -> 2436.
fn number_after(text: &str, prefix: &str) -> usize {
    let line = text
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line {prefix:?} in {text}"));
    line[prefix.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

const FORMATS: [&str; 7] = ["json", "glb", "gltf", "obj", "stl", "ply", "png"];

fn every_format(stem: &str) -> Vec<String> {
    FORMATS.iter().map(|f| format!("{stem}.{f}")).collect()
}

#[test]
fn a_built_in_cube_into_every_format() {
    let dir = tmp();
    let d = dir.path();
    let outputs = every_format("c");
    let mut args = vec!["round", "cube", "--radius", "0.2", "--size", "160x120"];
    for o in &outputs {
        args.extend(["-o", o.as_str()]);
    }
    let r = ok(d, &args);
    let s = &r.stdout;
    assert!(
        s.starts_with("cube: 8 vertices, 12 edges, 6 faces, 1 shell\n"),
        "{s}"
    );
    assert!(s.contains("rounded: 8 vertex blends (S-patches: 8 6-sided), 12 edge blends; radius 0.2, setbacks 1.5 x"), "{s}");
    assert!(s.contains("notes: no setback clamped\n"), "{s}");
    // 6 sides per S-patch, 2 plane seams per edge blend piece, 2 pieces meeting mid-edge.
    assert!(
        s.contains("check: 108 seams at 17 parameters each") && s.contains("all meet their claims"),
        "{s}"
    );
    for o in &outputs {
        assert!(s.contains(&format!("wrote {o} (")), "{o}: {s}");
    }
    let triangles = number_after(s, "mesh: ");

    assert_eq!(check_exact(&d.join("c.json")), 8 * 6 + 12 * 2 * 2 + 12);
    assert_eq!(stl_triangles(&read(d.join("c.stl"))), triangles);
    assert_closed(&d.join("c.stl"), 2);
    let obj = assert_closed(&d.join("c.obj"), 2);
    assert_eq!(obj.polygons.len(), triangles);

    let ply = read(d.join("c.ply"));
    let header = String::from_utf8_lossy(&ply[..300.min(ply.len())]);
    assert!(
        header.contains(&format!("element face {triangles}\n")),
        "{header}"
    );
    let glb = read(d.join("c.glb"));
    assert_eq!(&glb[..4], b"glTF");
    assert_eq!(
        u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
        glb.len()
    );
    let gltf: serde_json::Value = serde_json::from_slice(&read(d.join("c.gltf"))).unwrap();
    assert_eq!(gltf["asset"]["version"], "2.0");
    let png = png::Decoder::new(std::io::Cursor::new(read(d.join("c.png"))))
        .read_info()
        .unwrap();
    assert_eq!((png.info().width, png.info().height), (160, 120));

    // `setback check` agrees.
    let r = ok(d, &["check", "c.json"]);
    assert!(r.stdout.contains("all meet their claims"), "{}", r.stdout);
}

#[test]
fn an_obj_file_of_an_l_bracket() {
    let dir = tmp();
    let d = dir.path();
    let obj = shapes::l_bracket(3.0, 2.0, 0.5, 1.0).to_obj_string();
    std::fs::write(d.join("bracket.obj"), obj).unwrap();
    let r = ok(
        d,
        &[
            "round",
            "bracket.obj",
            "--radius",
            "0.1",
            "-o",
            "b.stl",
            "-o",
            "b.json",
            "-o",
            "b.obj",
        ],
    );
    let s = &r.stdout;
    assert!(
        s.starts_with("bracket.obj: 12 vertices, 18 edges, 8 faces, 1 shell\n"),
        "{s}"
    );
    // One concave edge: its two ends have 7-sided S-patches.
    assert!(s.contains("(S-patches: 10 6-sided, 2 7-sided)"), "{s}");
    assert!(s.contains("all meet their claims"), "{s}");
    check_exact(&d.join("b.json"));
    let triangles = number_after(s, "mesh: ");
    assert_eq!(stl_triangles(&read(d.join("b.stl"))), triangles);
    assert_closed(&d.join("b.stl"), 2);
    assert_closed(&d.join("b.obj"), 2);

    // The simplest command line just works: defaults for everything but R.
    let r = ok(
        d,
        &["round", "bracket.obj", "--radius", "0.1", "-o", "out.stl"],
    );
    assert!(r.stdout.contains("wrote out.stl"), "{}", r.stdout);
}

#[test]
fn notes_flags_and_quiet() {
    let dir = tmp();
    let d = dir.path();
    // R = 0.33 on a unit cube: every edge's setbacks 0.495 + 0.495 are clamped.
    let r = ok(d, &["round", "cube", "-r", "0.33", "-o", "c.json"]);
    let s = &r.stdout;
    assert!(
        s.contains("notes: 12 edges' setbacks clamped to fit them\n"),
        "{s}"
    );
    let listed = s.lines().filter(|l| l.starts_with("  edge ")).count();
    assert_eq!(listed, 8, "{s}");
    assert!(s.contains("  ... and 4 more\n"), "{s}");
    assert!(!s.contains("mesh: "), "no mesh for .json only: {s}");
    check_exact(&d.join("c.json"));

    // Explicit setbacks, mu, fullness, tolerance, segments, regularity; no check.
    let r = ok(
        d,
        &[
            "round",
            "pyramid:5",
            "--radius",
            "0.1",
            "--setback",
            "0.25",
            "--mu",
            "0.25",
            "--fullness",
            "0.2",
            "--segments",
            "4",
            "--check-regularity",
            "--no-check",
            "-o",
            "p.stl",
        ],
    );
    let s = &r.stdout;
    assert!(s.contains("radius 0.1, setback 0.25"), "{s}");
    assert!(s.contains("every S-patch regular"), "{s}");
    assert!(s.contains("(4 segments per S-patch side"), "{s}");
    assert!(s.contains("check: skipped (--no-check)"), "{s}");
    assert_closed(&d.join("p.stl"), 2);

    // A parameter file: one edge with its own radius.
    std::fs::write(
        d.join("params.json"),
        r#"{"edges": [{"edge": 0, "radius": 0.05}]}"#,
    )
    .unwrap();
    let r = ok(
        d,
        &[
            "round",
            "cube",
            "--radius",
            "0.1",
            "--params",
            "params.json",
            "-o",
            "c.json",
        ],
    );
    assert!(r.stdout.contains("radii 0.05 to 0.1"), "{}", r.stdout);
    check_exact(&d.join("c.json"));

    // --quiet: the files, nothing printed.
    let r = ok(
        d,
        &["round", "lbracket", "--radius", "0.1", "-q", "-o", "q.stl"],
    );
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    stl_triangles(&read(d.join("q.stl")));
}

#[test]
fn bad_input_is_exit_2() {
    let dir = tmp();
    let d = dir.path();
    std::fs::write(d.join("bad.obj"), "v 0 0 0\nv 1 0 0\nv zero 1 0\nf 1 2 3\n").unwrap();
    // A tetrahedron missing a face.
    std::fs::write(
        d.join("open.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n",
    )
    .unwrap();
    std::fs::write(
        d.join("params.json"),
        r#"{"edges": [{"edge": 0, "radius": 0.05}, {"edge": 99, "radius": 0.1}]}"#,
    )
    .unwrap();
    std::fs::write(d.join("syntax.json"), "{\"edges\": [\n  {\"edg\": 0}]}").unwrap();
    let round = |model: &str, extra: &[&str]| {
        let mut args = vec!["round", model];
        args.extend(extra);
        args.extend(["-o", "x.stl", "-o", "x.json"]);
        args.into_iter().map(String::from).collect::<Vec<String>>()
    };
    let cases: [(Vec<String>, &[&str]); 14] = [
        (
            round("missing.obj", &["--radius", "1"]),
            &["cannot read missing.obj", "No such file"],
        ),
        (
            round("bad.obj", &["--radius", "1"]),
            &["bad.obj", "line 3", "zero"],
        ),
        (
            round("open.obj", &["--radius", "0.1"]),
            &["open.obj", "open"],
        ),
        (
            round("teapot", &["--radius", "1"]),
            &["teapot", "built-in shape", "menger:LEVEL"],
        ),
        (round("menger:9", &["--radius", "1"]), &["menger:9"]),
        (round("cube", &["--radius", "0"]), &["--radius", "positive"]),
        (round("cube", &["--radius", "nan"]), &["--radius", "finite"]),
        (
            round("cube", &["--radius", "-1"]),
            &["--radius", "positive"],
        ),
        (round("cube", &[]), &["--radius"]),
        (round("cube", &["-r", "1", "--mu", "1"]), &["--mu"]),
        (
            round(
                "cube",
                &["-r", "1", "--setback", "1", "--setback-factor", "2"],
            ),
            &["--setback"],
        ),
        (
            round("cube", &["-r", "0.1", "--params", "params.json"]),
            &["params.json", "edges[1]", "99"],
        ),
        (
            round("cube", &["-r", "0.1", "--params", "syntax.json"]),
            &["syntax.json", "line 2", "edg"],
        ),
        (
            round("cube", &["-r", "0.1", "--params", "nope.json"]),
            &["cannot read nope.json"],
        ),
    ];
    for (args, needles) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        fails(d, &args, 2, needles);
    }
    fails(
        d,
        &["round", "cube", "-r", "1", "-o", "x.jpg"],
        2,
        &["x.jpg"],
    );
    fails(d, &["round", "cube", "-r", "0.1"], 2, &["--output"]);
    fails(
        d,
        &["round", "cube", "-r", "0.1", "-o", "no/such/folder/x.stl"],
        4,
        &["no/such/folder"],
    );
}

#[test]
fn infeasible_geometry_is_exit_3() {
    let dir = tmp();
    let d = dir.path();
    let both = |extra: &[&'static str]| {
        let mut args = vec!["round"];
        args.extend(extra);
        args.extend(["-o", "x.stl", "-o", "x.json", "-o", "x.png"]);
        args
    };
    // A radius too large for the unit cube's edges: names the edge and the largest radius.
    let r = fails(
        d,
        &both(&["cube", "--radius", "5"]),
        3,
        &[
            "cube: edge 0",
            "radius 5 is too large",
            "largest radius that fits is about 0.4",
        ],
    );
    let largest: f64 = r
        .stderr
        .trim_end()
        .rsplit(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // ...and a little less does fit.
    let r = format!("{}", 0.9 * largest);
    ok(d, &["round", "cube", "--radius", &r, "-o", "fits.json"]);

    // Explicit setbacks are refused, not clamped: too large for a 0.5 edge...
    fails(
        d,
        &both(&["lbracket", "--radius", "0.1", "--setback", "0.4"]),
        3,
        &[
            "lbracket: edge",
            "length 0.500000",
            "setback 0.4",
            "the largest that does is 0.245",
        ],
    );
    // ...or below the least feasible one.
    fails(
        d,
        &both(&["lbracket", "--radius", "0.2", "--setback", "0.1"]),
        3,
        &["vertex 0, edge 0", "too small", "must exceed 0.2"],
    );
    // A per-end setback from the parameter file that collides with the other end.
    std::fs::write(
        d.join("p.json"),
        r#"{"setbacks": [{"vertex": 0, "edge": 0, "setback": 0.95}]}"#,
    )
    .unwrap();
    fails(
        d,
        &both(&["cube", "--radius", "0.05", "--params", "p.json"]),
        3,
        &["edge 0", "setback 0.95 at vertex 0 does not fit", "largest"],
    );
}

#[test]
fn render_draws_the_faces_of_a_rounded_solid() {
    // `round` writes face boundaries as line and S-patch-side pieces.
    let dir = tmp();
    ok(
        dir.path(),
        &[
            "round",
            "lbracket",
            "--radius",
            "0.1",
            "-o",
            "l.json",
            "--no-check",
        ],
    );
    ok(
        dir.path(),
        &["render", "l.json", "-o", "l.png", "--size", "160x120"],
    );
    let doc =
        GeometryDocument::from_json(&std::fs::read_to_string(dir.path().join("l.json")).unwrap())
            .unwrap();
    let model = ExactModel::new(&doc).unwrap();
    let mesh = setback_output::mesh_document(&doc, &model, 4).unwrap();
    let faces = mesh
        .triangle_kinds()
        .iter()
        .filter(|k| **k == setback_output::PatchKind::Face)
        .count();
    assert!(faces > 0, "the planes were drawn");
    assert!(dir.path().join("l.png").exists());
}

#[test]
fn mu_from_the_librarys_least() {
    let dir = tmp();
    let least = setback_blend::config::MIN_MU.to_string();
    ok(
        dir.path(),
        &["round", "cube", "-r", "0.1", "--mu", &least, "-o", "c.json"],
    );
    check_exact(&dir.path().join("c.json"));
    std::fs::remove_file(dir.path().join("c.json")).unwrap();
    fails(
        dir.path(),
        &[
            "round", "cube", "-r", "0.1", "--mu", "0.0005", "-o", "c.json",
        ],
        2,
        &["--mu", &format!("[{least}, 1)")],
    );
}

#[test]
fn outputs_are_written_all_or_none() {
    let dir = tmp();
    let d = dir.path();
    // A missing folder is found before anything is computed.
    fails(
        d,
        &[
            "round",
            "cube",
            "-r",
            "0.1",
            "-o",
            "a.stl",
            "-o",
            "no/b.json",
        ],
        4,
        &["no/b.json"],
    );
    // A folder in the way of the last output: found before anything is
    // computed, and the first output is not written either.
    std::fs::create_dir(d.join("b.json")).unwrap();
    let args = ["round", "cube", "-r", "0.1", "-o", "a.stl", "-o", "b.json"];
    fails(d, &args, 4, &["b.json"]);
    assert!(!d.join("a.stl").exists());
    std::fs::write(d.join("a.stl"), "old").unwrap();
    fails(d, &args, 4, &["b.json"]);
    assert_eq!(read(d.join("a.stl")), b"old");
    assert_eq!(files(d), ["a.stl", "b.json"], "no temporaries left");
}

/// Every output path is checked before the model is read, so before
/// anything is rounded: a folder in the way, a file where a folder should
/// be, a missing folder and an unknown extension are each the error
/// reported for a model file that does not exist (reading it would fail
/// with its own message), naming the path, with nothing on stdout.
#[test]
fn outputs_are_checked_first() {
    let dir = tmp();
    let d = dir.path();
    std::fs::create_dir(d.join("x.stl")).unwrap();
    std::fs::write(d.join("plain"), "").unwrap();
    let cases: [(&str, i32, &str); 4] = [
        ("x.stl", 4, "folder"),
        ("plain/y.stl", 4, "not a folder"),
        ("missing/y.glb", 4, "no folder"),
        ("y.iges", 2, "y.iges"),
    ];
    let model = "absent.obj";
    let unreadable = setback_in(d, &["round", model, "-r", "0.1", "-o", "ok.glb"]);
    assert!(unreadable.code != 0 && unreadable.stderr.contains(model));
    for (path, code, why) in cases {
        let args = ["round", model, "-r", "0.1", "-o", "ok.glb", "-o", path];
        let r = fails(d, &args, code, &[path, why]);
        assert!(!r.stderr.contains(model), "{path}: {}", r.stderr);
        assert!(r.stdout.is_empty(), "{path}: {}", r.stdout);
    }
}

/// A tolerance that would take more than 10^8 triangles is refused before
/// meshing, saying how many; the mesh quality options are taken.
#[test]
fn mesh_options_and_an_unreasonable_tolerance() {
    let dir = tmp();
    let d = dir.path();
    let args = [
        "round",
        "cube",
        "-r",
        "0.1",
        "--tolerance",
        "1e-12",
        "-o",
        "c.stl",
    ];
    fails(d, &args, 2, &["triangles", "1e8", "larger tolerance"]);
    let lean = ok(d, &["round", "cube", "-r", "0.01", "-o", "a.stl"]);
    let dense = ok(
        d,
        &[
            "round",
            "cube",
            "-r",
            "0.01",
            "--max-aspect",
            "4",
            "--face-min-angle",
            "20",
            "-o",
            "b.stl",
        ],
    );
    let (a, b) = (
        number_after(&lean.stdout, "mesh: "),
        number_after(&dense.stdout, "mesh: "),
    );
    assert!(b > 2 * a, "{a} and {b} triangles");
    assert_closed(&d.join("b.stl"), 2);
    fails(
        d,
        &[
            "round",
            "cube",
            "-r",
            "0.1",
            "--face-min-angle",
            "40",
            "-o",
            "c.stl",
        ],
        2,
        &["40"],
    );
}

/// A unit cube with its corner at `(at, at, at)`, as OBJ.
fn cube_obj(at: f64) -> String {
    let mut text = String::new();
    for k in 0..8 {
        let c = |bit: usize| at + ((k >> bit) & 1) as f64;
        text.push_str(&format!("v {:?} {:?} {:?}\n", c(2), c(1), c(0)));
    }
    // Vertex k + 1 is at x = bit 2, y = bit 1, z = bit 0; outward loops.
    for f in [
        [1, 2, 4, 3],
        [5, 7, 8, 6],
        [1, 5, 6, 2],
        [3, 4, 8, 7],
        [1, 3, 7, 5],
        [2, 6, 8, 4],
    ] {
        text.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
    }
    text
}

#[test]
fn the_check_allows_for_coordinates_far_from_the_origin() {
    let dir = tmp();
    std::fs::write(dir.path().join("near.obj"), cube_obj(0.0)).unwrap();
    std::fs::write(dir.path().join("far.obj"), cube_obj(1e6)).unwrap();
    let near = ok(
        dir.path(),
        &["round", "near.obj", "-r", "0.1", "-o", "near.json"],
    );
    assert!(
        near.stdout
            .contains("(allowed 1.0e-9); all meet their claims"),
        "{}",
        near.stdout
    );
    // At 1e6 the seams are at 1e-8 rad, the rounding floor.
    let far = ok(
        dir.path(),
        &["round", "far.obj", "-r", "0.1", "-o", "far.json"],
    );
    let line = far
        .stdout
        .lines()
        .find(|l| l.starts_with("check: 108 seams at 17 parameters each"))
        .unwrap_or_else(|| panic!("{}", far.stdout));
    assert!(line.ends_with("all meet their claims"), "{line}");
    // 1000 eps 1e6 over the smallest patch (a few tenths): about 1e-6.
    let allowed: f64 = line
        .split("(allowed ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((1e-7..1e-5).contains(&allowed), "{line}");
    let max_angle: f64 = line
        .split("max angle ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(max_angle > 1e-9, "above the default tolerance: {line}");
    // `setback check` of the same file agrees, unless told otherwise.
    let check = ok(dir.path(), &["check", "far.json"]);
    assert!(
        check.stdout.contains("all meet their claims"),
        "{}",
        check.stdout
    );
    let strict = setback_in(dir.path(), &["check", "far.json", "--angle-tol", "1e-9"]);
    assert_eq!(strict.code, 1, "{}", strict.stdout);
}

#[test]
fn view_turns_the_camera() {
    let dir = tmp();
    let d = dir.path();
    let picture = |out: &str, view: &[&str]| {
        let mut args = vec![
            "round", "lbracket", "-r", "0.1", "-o", out, "--size", "64x48",
        ];
        args.extend(view);
        args.push("--no-check");
        ok(d, &args);
        read(d.join(out))
    };
    let auto = picture("auto.png", &[]);
    let front = picture("front.png", &["--view", "0,-1,0"]);
    let back = picture("back.png", &["--view", "0,1,0.5"]);
    assert_ne!(front, back);
    assert_ne!(auto, front);
    assert_eq!(picture("default.png", &["--view", "1,-1.3,0.9"]), auto);
    fails(
        d,
        &[
            "round", "cube", "-r", "0.1", "-o", "x.png", "--view", "0,0,0",
        ],
        2,
        &["--view", "zero"],
    );
}

/// A unit cube as OBJ with comments and blank lines, its vertex 7 (from 1)
/// lifted by `lift` off the top.
fn bent_cube_obj(lift: f64) -> String {
    format!(
        "# a cube\n\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n# top\nv 0 0 1\nv 1 0 1\nv 1 1 {}\nv 0 1 1\n\n\
         f 1 4 3 2\n# top\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
        1.0 + lift
    )
}

#[test]
fn errors_name_the_file_lines() {
    let d = tmp();
    let d = d.path();
    // Top face (OBJ face 2, line 15) bent by its corner, vertex 7 on line 10.
    std::fs::write(d.join("bent.obj"), bent_cube_obj(0.1)).unwrap();
    fails(
        d,
        &["round", "bent.obj", "-r", "0.1", "-o", "b.stl"],
        2,
        &[
            "bent.obj: polygon 2 is not planar",
            "(polygon 2 is on line 15, vertex 7 on line 10)",
            "; OBJ numbers: vertices and faces from 1",
        ],
    );
    // The same as OFF, counting from 0, with a comment between faces.
    let off = "OFF\n8 6 0\n# corners\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1.1\n0 1 1\n\n\
               4 0 3 2 1\n# top\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
    std::fs::write(d.join("bent.off"), off).unwrap();
    fails(
        d,
        &["round", "bent.off", "-r", "0.1", "-o", "b.stl"],
        2,
        &[
            "bent.off: polygon 1 is not planar",
            "(polygon 1 is on line 15, vertex ",
            "; OFF numbers: vertices and faces from 0",
        ],
    );
    // A rounding error names solid elements; the file's are added. The
    // cube's radius 0.6 leaves no run on an edge between solid vertices
    // that are file vertices on their lines.
    std::fs::write(d.join("cube.obj"), bent_cube_obj(0.0)).unwrap();
    let run = fails(
        d,
        &["round", "cube.obj", "-r", "0.6", "-o", "c.stl"],
        3,
        &[
            " is the file's vertex ",
            "(OBJ numbers: vertices and faces from 1)",
        ],
    );
    let lines = [3, 4, 5, 6, 8, 9, 10, 11];
    let named = run
        .stderr
        .split("the largest radius")
        .nth(1)
        .unwrap()
        .to_string();
    let mut found = 0;
    for (k, line) in lines.iter().enumerate() {
        if named.contains(&format!("the file's vertex {} (line {line})", k + 1)) {
            found += 1;
        }
    }
    assert_eq!(found, 2, "{}", run.stderr);
}

/// A unit cube whose top is two quads meeting along a ridge raised by
/// 8e-6: more than the input tolerance of its 7 digits, too little a bend
/// to blend. The refusal names the two faces as the file's polygons.
#[test]
fn a_flat_edge_names_the_file_polygons() {
    let d = tmp();
    let d = d.path();
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               v 0.5 0 1.000008\nv 0.5 1 1.000008\n\
               f 1 4 3 2\nf 1 2 6 9 5\nf 2 3 7 6\nf 3 4 8 10 7\nf 4 1 5 8\nf 5 9 10 8\nf 9 6 7 10\n";
    std::fs::write(d.join("ridge.obj"), obj).unwrap();
    let run = fails(
        d,
        &["round", "ridge.obj", "-r", "0.1", "-o", "r.stl"],
        3,
        &[
            "is flat: faces ",
            "(OBJ numbers: vertices and faces from 1)",
        ],
    );
    // The two top quads are OBJ faces 6 and 7, on lines 16 and 17.
    for named in [
        "the file's polygon 6 (line 16)",
        "the file's polygon 7 (line 17)",
    ] {
        assert!(run.stderr.contains(named), "{}", run.stderr);
    }
}

/// The summary names the vertex healing moved most as the file numbers it,
/// with its line.
#[test]
fn the_healing_summary_names_the_file_vertex() {
    let d = tmp();
    let d = d.path();
    // Corner 7 (line 10) 1e-6 above the top: within the 7 digits' tolerance.
    std::fs::write(d.join("lifted.obj"), bent_cube_obj(1e-6)).unwrap();
    let r = ok(d, &["round", "lifted.obj", "-r", "0.1", "-o", "l.stl"]);
    let named = "largest vertex displacement ";
    assert!(r.stdout.contains(named), "{}", r.stdout);
    let after = r.stdout.split("at the file's vertex ").nth(1).unwrap();
    let digits: String = after.chars().take_while(char::is_ascii_digit).collect();
    let vertex: usize = digits.parse().unwrap();
    let line = [3, 4, 5, 6, 8, 9, 10, 11][vertex - 1];
    assert!(
        r.stdout
            .contains(&format!("at the file's vertex {vertex} (line {line})")),
        "{}",
        r.stdout
    );
}
