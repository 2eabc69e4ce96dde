//! The `setback` binary, run in temporary folders: every subcommand, every
//! output format (checked by content), and the error paths with their exit
//! statuses and one-line messages.

use setback_blend::{catalog, ExactModel, GeometryDocument, Tolerances};
use std::path::{Path, PathBuf};

mod common;
use common::{fails, files, ok, read, setback_in, stl_triangles, tmp};

fn png_size(path: impl AsRef<Path>) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::Cursor::new(read(path)));
    let reader = decoder.read_info().expect("a PNG");
    let info = reader.info();
    (info.width, info.height)
}

/// Which pixels of a PNG differ from its top-left one (the background).
fn png_silhouette(path: impl AsRef<Path>) -> Vec<bool> {
    let decoder = png::Decoder::new(std::io::Cursor::new(read(path)));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).expect("a frame");
    let step = frame.line_size / frame.width as usize;
    let pixels = &pixels[..frame.buffer_size()];
    let background = &pixels[..step];
    pixels.chunks(step).map(|p| p != background).collect()
}

/// Parses an exact-geometry file and checks every seam at the default tolerances.
fn check_exact(path: &Path) -> usize {
    let text = String::from_utf8(read(path)).unwrap();
    let doc = GeometryDocument::from_json(&text).unwrap();
    let model = ExactModel::new(&doc).unwrap();
    let checks = model.check(32);
    for c in &checks {
        assert!(c.meets(&Tolerances::default(), model.size()), "{c:?}");
    }
    checks.len()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn help_for_every_subcommand_has_examples() {
    let dir = tmp();
    let top = ok(dir.path(), &["--help"]);
    assert!(top.stdout.contains("Exit status"));
    for sub in [
        "demo", "examples", "vertex", "sheet", "check", "render", "round",
    ] {
        let r = ok(dir.path(), &[sub, "--help"]);
        assert!(top.stdout.contains(sub), "{sub} is listed");
        assert!(r.stdout.contains("Examples:"), "{sub}: {}", r.stdout);
        assert!(r.stdout.contains(&format!("setback {sub}")), "{sub}");
    }
    assert!(ok(dir.path(), &["--version"])
        .stdout
        .starts_with("setback "));
}

#[test]
fn examples_lists_and_shows_the_catalog() {
    let dir = tmp();
    let r = ok(dir.path(), &["examples"]);
    let names: Vec<&str> = r
        .stdout
        .lines()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    let expected: Vec<&str> = catalog::examples().iter().map(|e| e.name).collect();
    assert_eq!(names, expected);
    let one = ok(dir.path(), &["examples", "lbracket"]);
    assert!(one.stdout.contains("7 sides"), "{}", one.stdout);
    fails(
        dir.path(),
        &["examples", "lbracket2"],
        2,
        &["unknown example", "lbracket"],
    );
}

#[test]
fn a_spec_from_examples_gives_the_same_blend() {
    let dir = tmp();
    let d = dir.path();
    let spec = ok(d, &["examples", "lbracket", "--spec"]).stdout;
    write(d, "corner.json", &spec);
    ok(
        d,
        &["vertex", "--spec", "corner.json", "-o", "from-spec.json"],
    );
    ok(
        d,
        &["vertex", "--example", "lbracket", "-o", "from-example.json"],
    );
    assert_eq!(
        read(d.join("from-spec.json")),
        read(d.join("from-example.json"))
    );
    assert_eq!(check_exact(&d.join("from-spec.json")), 7 + 2 * 3);
    fails(
        d,
        &["vertex", "--spec", "corner.json", "-o", "corner.json"],
        2,
        &["overwrite"],
    );
}

#[test]
fn vertex_writes_every_format() {
    let dir = tmp();
    let d = dir.path();
    let files = [
        "v.json", "v.glb", "v.gltf", "v.obj", "v.stl", "v.ply", "v.png",
    ];
    let mut args = vec![
        "vertex",
        "--example",
        "pyramid5",
        "--size",
        "320x240",
        "--net",
    ];
    for f in &files {
        args.extend(["-o", f]);
    }
    let r = ok(d, &args);
    for f in &files {
        assert!(r.stdout.contains(&format!("wrote {f}")), "{}", r.stdout);
    }
    let summary = r.stdout.lines().last().unwrap();
    assert!(
        summary.starts_with("pyramid5: 10-sided S-patch"),
        "{summary}"
    );
    assert!(
        summary.contains("max gap") && summary.contains("regular yes"),
        "{summary}"
    );

    // Exact JSON: 10 S-patch sides, 2 plane seams per edge blend.
    assert_eq!(check_exact(&d.join("v.json")), 10 + 2 * 5);

    let triangles = stl_triangles(&read(d.join("v.stl")));
    assert!(triangles > 1000);

    let obj = String::from_utf8(read(d.join("v.obj"))).unwrap();
    let count = |prefix: &str| obj.lines().filter(|l| l.starts_with(prefix)).count();
    assert_eq!(count("v "), count("vn "));
    assert_eq!(count("f "), triangles);
    for group in ["g v", "g e0", "g e4", "g f0", "g f4"] {
        assert!(obj.lines().any(|l| l == group), "{group}");
    }

    let ply = read(d.join("v.ply"));
    let header = String::from_utf8_lossy(&ply[..300.min(ply.len())]);
    assert!(header.starts_with("ply\nformat binary_little_endian 1.0\n"));
    assert!(
        header.contains(&format!("element face {triangles}\n")),
        "{header}"
    );

    let glb = read(d.join("v.glb"));
    assert_eq!(&glb[..4], b"glTF");
    assert_eq!(u32::from_le_bytes(glb[4..8].try_into().unwrap()), 2);
    assert_eq!(
        u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
        glb.len()
    );

    let gltf: serde_json::Value = serde_json::from_slice(&read(d.join("v.gltf"))).unwrap();
    assert_eq!(gltf["asset"]["version"], "2.0");
    assert!(gltf["buffers"][0]["uri"]
        .as_str()
        .unwrap()
        .starts_with("data:"));

    assert_eq!(png_size(d.join("v.png")), (320, 240));
}

#[test]
fn overrides_and_specs() {
    let dir = tmp();
    let d = dir.path();
    let r = ok(
        d,
        &[
            "vertex",
            "-e",
            "suitcase",
            "--radius",
            "0.5",
            "--mu",
            "0.25",
            "--fullness",
            "0.2",
            "-o",
            "s.json",
            "--report",
        ],
    );
    assert!(
        r.stdout.contains("edge blend 2"),
        "full report: {}",
        r.stdout
    );
    check_exact(&d.join("s.json"));
    write(
        d,
        "corner.json",
        r#"{
  "radius": 0.8,
  "edges": [
    { "direction": [-1, 0, 0] },
    { "direction": [0, -1, 0], "radius": 0.5 },
    { "direction": [0, 0, -1], "setback": 2.0 }
  ],
  "faces": [ {}, { "sides": "one" }, {} ]
}"#,
    );
    let r = ok(
        d,
        &[
            "vertex",
            "--spec",
            "corner.json",
            "-o",
            "c.json",
            "-o",
            "c.png",
            "--zebra",
            "--size",
            "200x160",
        ],
    );
    assert!(r.stdout.contains("corner: 6-sided S-patch"), "{}", r.stdout);
    assert!(
        r.stdout.contains("normals agree, regular yes"),
        "{}",
        r.stdout
    );
    check_exact(&d.join("c.json"));
    assert_eq!(png_size(d.join("c.png")), (200, 160));
}

#[test]
fn bad_numbers_and_names_are_usage_errors() {
    let dir = tmp();
    let d = dir.path();
    fn v<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["vertex", "--example", "suitcase", "-o", "x.png"];
        args.extend(extra);
        args
    }
    fails(
        d,
        &v(&["--radius", "-1"]),
        2,
        &["--radius", "positive", "setback vertex --help"],
    );
    fails(
        d,
        &v(&["--radius", "nan"]),
        2,
        &["--radius", "not a finite number"],
    );
    fails(d, &v(&["--radius", "inf"]), 2, &["--radius"]);
    fails(d, &v(&["--mu", "1.5"]), 2, &["--mu"]);
    fails(d, &v(&["--size", "10x10"]), 2, &["--size"]);
    fails(d, &v(&["--segments", "0"]), 2, &["--segments"]);
    fails(d, &v(&["--frobnicate"]), 2, &["--frobnicate"]);
    fails(
        d,
        &["vertex", "--example", "suitcas", "-o", "x.png"],
        2,
        &["unknown example \"suitcas\"", "suitcase"],
    );
    fails(
        d,
        &["vertex", "--example", "suitcase", "-o", "x.iges"],
        2,
        &["x.iges"],
    );
    fails(d, &["vertex", "-o", "x.png"], 2, &["--example"]);
    fails(d, &["vertex", "--example", "suitcase"], 2, &["--output"]);
    assert!(
        !d.join("x.png").exists(),
        "nothing written on a usage error"
    );
}

#[test]
fn infeasible_geometry_and_unwritable_files() {
    let dir = tmp();
    let d = dir.path();
    fails(
        d,
        &[
            "vertex",
            "-e",
            "suitcase",
            "--setback",
            "0.2",
            "-o",
            "x.json",
        ],
        3,
        &["suitcase", "edge 0", "setback 0.2 is too small"],
    );
    write(
        d,
        "flat.json",
        r#"{"edges": [{"direction": [1, 0, 0]}, {"direction": [0, 1, 0]}, {"direction": [-1, 0, 0]}, {"direction": [0, -1, 0]}],
            "faces": [{"normal": [0,0,1]}, {"normal": [0,0,1]}, {"normal": [0,0,1]}, {"normal": [0,0,1]}]}"#,
    );
    fails(
        d,
        &["vertex", "--spec", "flat.json", "-o", "x.json"],
        3,
        &["flat.json", "coplanar"],
    );
    fails(
        d,
        &["vertex", "-e", "suitcase", "-o", "no/such/dir/x.json"],
        4,
        &["cannot write", "no/such/dir/x.json"],
    );
}

#[test]
fn bad_spec_files_name_the_place() {
    let dir = tmp();
    let d = dir.path();
    fails(
        d,
        &["vertex", "--spec", "missing.json", "-o", "x.json"],
        2,
        &["cannot read missing.json"],
    );
    write(
        d,
        "syntax.json",
        "{\n  \"edges\": [\n    {\"direction\": [1, 0, 0]},\n  ]\n}",
    );
    fails(
        d,
        &["vertex", "--spec", "syntax.json", "-o", "x.json"],
        2,
        &["syntax.json", "line 4"],
    );
    write(
        d,
        "typo.json",
        "{\n  \"edges\": [\n    {\"direction\": [1, 0, 0], \"radiu\": 1}\n  ]\n}",
    );
    fails(
        d,
        &["vertex", "--spec", "typo.json", "-o", "x.json"],
        2,
        &["typo.json", "line 3", "unknown field `radiu`"],
    );
    write(
        d,
        "field.json",
        r#"{"edges": [{"direction": [-1, 0, 0]}, {"direction": [0, -1, 0], "radius": -1}, {"direction": [0, 0, -1]}]}"#,
    );
    fails(
        d,
        &["vertex", "--spec", "field.json", "-o", "x.json"],
        2,
        &["field.json: edges[1].radius: must be positive, got -1"],
    );
}

#[test]
fn check_reports_seams_and_exit_statuses() {
    let dir = tmp();
    let d = dir.path();
    ok(d, &["vertex", "-e", "suitcase", "-o", "s.json"]);
    let r = ok(d, &["check", "s.json"]);
    let header = r.stdout.lines().next().unwrap();
    for column in ["seam", "a", "b", "claim", "gap", "angle", "ok"] {
        assert!(header.split_whitespace().any(|w| w == column), "{header}");
    }
    assert_eq!(r.stdout.lines().count(), 1 + 12 + 1);
    assert!(r
        .stdout
        .lines()
        .last()
        .unwrap()
        .contains("12 seams, all meet their claims"));

    let json = ok(d, &["check", "s.json", "--json", "--samples", "16"]);
    let report: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(report["ok"], true);
    assert_eq!(report["seams"].as_array().unwrap().len(), 12);
    assert_eq!(report["samples"], 16);

    // Move one S-patch control point next to side 1 off the face plane.
    let mut doc: serde_json::Value = serde_json::from_slice(&read(d.join("s.json"))).unwrap();
    let points = doc["patches"][0]["control_points"].as_array_mut().unwrap();
    let cp = points
        .iter_mut()
        .find(|c| c["index"] == serde_json::json!([1, 1, 0, 0, 0, 1]))
        .unwrap();
    cp["point"][2] = serde_json::json!(cp["point"][2].as_f64().unwrap() + 1e-3);
    write(
        d,
        "broken.json",
        &serde_json::to_string_pretty(&doc).unwrap(),
    );
    let r = fails(
        d,
        &["check", "broken.json"],
        1,
        &["broken.json", "do not meet their claims"],
    );
    assert!(
        r.stdout
            .lines()
            .any(|l| l.ends_with("NO: angle") || l.ends_with("NO: gap")),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("FAIL"), "{}", r.stdout);
    let r = setback_in(d, &["check", "broken.json", "--json"]);
    assert_eq!(r.code, 1);
    let report: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(report["ok"], false);
    // A looser tolerance lets it pass.
    ok(
        d,
        &[
            "check",
            "broken.json",
            "--gap-tol",
            "1e-2",
            "--angle-tol",
            "1e-1",
        ],
    );
}

#[test]
fn check_rejects_unreadable_files() {
    let dir = tmp();
    let d = dir.path();
    fails(
        d,
        &["check", "missing.json"],
        2,
        &["cannot read missing.json"],
    );
    write(
        d,
        "syntax.json",
        "{\n  \"format\": \"setback-geometry\",\n  \"version\": 1,\n  \"patches\": [,]\n}",
    );
    fails(
        d,
        &["check", "syntax.json"],
        2,
        &["syntax.json: line 4, column"],
    );
    write(
        d,
        "format.json",
        r#"{"format": "other", "version": 1, "patches": [], "seams": []}"#,
    );
    fails(
        d,
        &["check", "format.json"],
        2,
        &["format.json", "not a setback-geometry version 1 file"],
    );
    write(
        d,
        "patch.json",
        r#"{"format": "setback-geometry", "version": 1, "seams": [],
            "patches": [{"id": "r", "type": "rational_bezier_rect", "degree": [1, 1],
                         "control_points": [[{"point": [0, 0, 0], "weight": 1}]]}]}"#,
    );
    fails(
        d,
        &["check", "patch.json"],
        2,
        &["patch.json", "patch \"r\""],
    );
}

#[test]
fn render_exact_files_and_meshes() {
    let dir = tmp();
    let d = dir.path();
    ok(
        d,
        &[
            "vertex",
            "-e",
            "threebeam",
            "-o",
            "t.json",
            "-o",
            "t.stl",
            "-o",
            "t.obj",
            "-o",
            "t.ply",
            "-o",
            "t.glb",
            "-o",
            "t.gltf",
        ],
    );
    let stl_triangle_count = stl_triangles(&read(d.join("t.stl")));
    for (input, extra) in [
        ("t.json", &["--zebra"][..]),
        ("t.json", &["--net"]),
        ("t.stl", &[]),
        ("t.obj", &[]),
        ("t.ply", &[]),
        ("t.glb", &[]),
        ("t.gltf", &["--zebra"]),
    ] {
        let mut args = vec!["render", input, "-o", "r.png", "--size", "240x180"];
        args.extend(extra);
        let r = ok(d, &args);
        assert!(r.stdout.starts_with("wrote r.png"), "{}", r.stdout);
        assert_eq!(png_size(d.join("r.png")), (240, 180));
        // Every mesh format setback writes is read whole.
        if input != "t.json" {
            let count = format!(" {stl_triangle_count} triangles)");
            assert!(r.stdout.contains(&count), "{input}: {}", r.stdout);
        }
    }
    // The GLB, read back from +Y up into the model's +Z up, has the
    // outline of the PLY (written in the model's axes).
    ok(d, &["render", "t.glb", "-o", "g.png", "--size", "120x90"]);
    ok(d, &["render", "t.ply", "-o", "p.png", "--size", "120x90"]);
    let (glb, ply) = (
        png_silhouette(d.join("g.png")),
        png_silhouette(d.join("p.png")),
    );
    let differ = glb.iter().zip(&ply).filter(|(a, b)| a != b).count();
    let covered = ply.iter().filter(|&&p| p).count();
    assert!(covered > 1000, "{covered} pixels drawn");
    assert!(differ < covered / 50, "{differ} of {covered} pixels differ");
    write(
        d,
        "cube.off",
        "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n\
         4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n",
    );
    let r = ok(
        d,
        &["render", "cube.off", "-o", "cube.png", "--size", "100x100"],
    );
    assert!(
        r.stdout.contains("6 polygons, 12 triangles"),
        "{}",
        r.stdout
    );
    // A plane with a boundary (an L-shaped face) is drawn; one without is not.
    write(
        d,
        "face.json",
        r#"{"format": "setback-geometry", "version": 1, "seams": [],
            "patches": [{"id": "f", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1],
                         "boundary": [[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]]}]}"#,
    );
    let r = ok(
        d,
        &["render", "face.json", "-o", "face.png", "--size", "100x100"],
    );
    assert!(r.stdout.contains("4 triangles"), "{}", r.stdout);
    write(
        d,
        "bare.json",
        r#"{"format": "setback-geometry", "version": 1, "seams": [],
            "patches": [{"id": "f", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1]}]}"#,
    );
    fails(
        d,
        &["render", "bare.json", "-o", "x.png"],
        2,
        &["bare.json", "nothing to draw"],
    );
    write(d, "bad.obj", "v 0 0 0\nv 1 0 0\nv zero 1 0\nf 1 2 3\n");
    fails(
        d,
        &["render", "bad.obj", "-o", "x.png"],
        2,
        &["bad.obj", "line 3"],
    );
    fails(
        d,
        &["render", "missing.stl", "-o", "x.png"],
        2,
        &["missing.stl"],
    );
    fails(
        d,
        &["render", "t.json", "-o", "x.jpg"],
        2,
        &["x.jpg", ".png"],
    );
    fails(
        d,
        &["render", "t.step", "-o", "x.png"],
        2,
        &["t.step", ".glb"],
    );
}

#[test]
fn sheet_of_examples() {
    let dir = tmp();
    let d = dir.path();
    let r = ok(
        d,
        &[
            "sheet",
            "-e",
            "suitcase-mu13",
            "-e",
            "suitcase-mu78",
            "--size",
            "160x120",
            "-o",
            "mu.png",
        ],
    );
    assert!(r.stdout.contains("2 pictures"), "{}", r.stdout);
    let (w, h) = png_size(d.join("mu.png"));
    assert!(w > 2 * 160 && h > 120, "{w}x{h}");
    fails(d, &["sheet", "-o", "empty.png"], 2, &["--example"]);
    fails(
        d,
        &["sheet", "-e", "nope", "-o", "x.png"],
        2,
        &["unknown example"],
    );
}

#[test]
fn demo_writes_the_gallery() {
    let dir = tmp();
    let d = dir.path();
    let r = ok(d, &["demo", "--out", "gallery", "--size", "120x100"]);
    assert!(r.stdout.lines().count() <= 8, "a few lines: {}", r.stdout);
    let g = d.join("gallery");
    let n = catalog::examples().len();
    let count = |sub: &str| std::fs::read_dir(g.join(sub)).unwrap().count();
    assert_eq!(count("meshes"), 3 * n);
    assert_eq!(count("exact"), n);
    assert_eq!(count("pictures"), 2 * n);
    for sheet in ["fig1", "fig1-zebra", "mu", "fullness", "concave"] {
        let (w, _) = png_size(g.join("sheets").join(format!("{sheet}.png")));
        assert!(w > 120, "{sheet}");
    }
    assert_eq!(png_size(g.join("pictures/suitcase-zebra.png")), (120, 100));
    let report = String::from_utf8(read(g.join("report.txt"))).unwrap();
    for ex in catalog::examples() {
        assert!(report.contains(&format!("{}: ", ex.name)), "{}", ex.name);
    }
    check_exact(&g.join("exact/threebeam.json"));
    assert_eq!(count("solids"), 5 * 3);
    for solid in ["lbracket", "menger1", "threebeam"] {
        check_exact(&g.join(format!("solids/{solid}.json")));
        stl_triangles(&read(g.join(format!("solids/{solid}.stl"))));
        assert_eq!(
            png_size(g.join(format!("solids/{solid}-zebra.png"))),
            (120, 100)
        );
    }
    assert!(
        report.contains("menger1: menger:1 with radius 0.15"),
        "{report}"
    );
    stl_triangles(&read(g.join("meshes/pyramid12.stl")));
}

#[test]
fn no_arguments_runs_the_demo_here() {
    let dir = tmp();
    let r = ok(dir.path(), &[]);
    assert!(r.stdout.starts_with("setback demo:"), "{}", r.stdout);
    assert!(dir.path().join("setback-demo/report.txt").exists());
    assert!(dir.path().join("setback-demo/sheets/fig1.png").exists());
}

#[test]
fn mu_is_accepted_from_the_librarys_least_to_below_1() {
    let dir = tmp();
    let d = dir.path();
    let least = setback_blend::config::MIN_MU.to_string();
    let r = ok(
        d,
        &["vertex", "-e", "suitcase", "--mu", &least, "-o", "m.json"],
    );
    assert!(r.stdout.contains("regular yes"), "{}", r.stdout);
    check_exact(&d.join("m.json"));
    for mu in ["0.0009", "1e-6", "0", "-0.5", "1"] {
        fails(
            d,
            &["vertex", "-e", "suitcase", "--mu", mu, "-o", "x.json"],
            2,
            &["--mu", &format!("[{least}, 1)")],
        );
        fails(
            d,
            &["sheet", "-e", "suitcase", "--mu", mu, "-o", "x.png"],
            2,
            &["--mu", &format!("[{least}, 1)")],
        );
    }
    assert!(!d.join("x.json").exists() && !d.join("x.png").exists());
    // The help says the same range.
    for sub in ["vertex", "sheet", "round"] {
        let help = ok(d, &[sub, "--help"]).stdout;
        assert!(help.contains(&format!("in [{least}, 1)")), "{sub}: {help}");
        assert!(!help.contains("(0, 1)"), "{sub}: {help}");
    }
}

#[test]
fn several_outputs_are_written_all_or_none() {
    let dir = tmp();
    let d = dir.path();
    let args = ["vertex", "-e", "suitcase", "-o", "a.stl", "-o", "no/b.json"];
    fails(d, &args, 4, &["no/b.json"]);
    assert!(
        !d.join("a.stl").exists(),
        "a.stl written though b.json failed"
    );
    // A file there before keeps its contents; no temporary is left over.
    write(d, "a.stl", "old");
    fails(d, &args, 4, &["no/b.json"]);
    assert_eq!(read(d.join("a.stl")), b"old");
    // The last output a folder: refused before anything is renamed.
    std::fs::create_dir(d.join("c.png")).unwrap();
    fails(
        d,
        &["vertex", "-e", "suitcase", "-o", "a.stl", "-o", "c.png"],
        4,
        &["c.png", "folder"],
    );
    assert_eq!(read(d.join("a.stl")), b"old");
    assert_eq!(files(d), ["a.stl", "c.png"], "no temporaries left");
    // And when everything can be written, it is.
    ok(
        d,
        &["vertex", "-e", "suitcase", "-o", "a.stl", "-o", "b.json"],
    );
    stl_triangles(&read(d.join("a.stl")));
    check_exact(&d.join("b.json"));
}

#[cfg(unix)]
#[test]
fn a_replaced_output_keeps_its_permissions_and_links() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmp();
    let d = dir.path();
    write(d, "a.json", "old");
    std::fs::set_permissions(d.join("a.json"), std::fs::Permissions::from_mode(0o640)).unwrap();
    std::os::unix::fs::symlink("a.json", d.join("link.json")).unwrap();
    ok(d, &["vertex", "-e", "suitcase", "-o", "link.json"]);
    check_exact(&d.join("a.json"));
    // The old contents are gone with the temporary they were swapped into.
    assert_eq!(files(d), ["a.json", "link.json"], "no temporaries left");
    let link = std::fs::symlink_metadata(d.join("link.json")).unwrap();
    assert!(link.file_type().is_symlink(), "the link is still a link");
    let mode = std::fs::metadata(d.join("a.json"))
        .unwrap()
        .permissions()
        .mode();
    assert_eq!(mode & 0o777, 0o640);
    // A read-only output is refused, as writing it in place would be.
    std::fs::set_permissions(d.join("a.json"), std::fs::Permissions::from_mode(0o444)).unwrap();
    let before = read(d.join("a.json"));
    fails(
        d,
        &["vertex", "-e", "suitcase", "-o", "b.stl", "-o", "a.json"],
        4,
        &["a.json", "read-only"],
    );
    assert_eq!(read(d.join("a.json")), before);
    assert!(!d.join("b.stl").exists());
}

#[test]
fn view_turns_the_camera() {
    let dir = tmp();
    let d = dir.path();
    let small = ["--size", "64x48"];
    let vertex = |out: &str, view: &[&str]| {
        let mut args = vec!["vertex", "-e", "suitcase", "-o", out];
        args.extend(small);
        args.extend(view);
        ok(d, &args);
        read(d.join(out))
    };
    let auto = vertex("auto.png", &[]);
    let x = vertex("x.png", &["--view", "1,0,0"]);
    let y = vertex("y.png", &["--view", "0,-3,0"]);
    let negative = vertex("negative.png", &["--view", "-1,0,0"]);
    assert_ne!(x, y);
    assert_ne!(x, negative);
    assert_ne!(auto, x);
    // Not unit: the same picture.
    assert_eq!(vertex("x2.png", &["--view=2,0,0"]), x);
    // render, of exact geometry and of a mesh.
    ok(
        d,
        &["vertex", "-e", "suitcase", "-o", "s.json", "-o", "s.stl"],
    );
    for input in ["s.json", "s.stl"] {
        let mut pictures = Vec::new();
        for view in ["1,1,1", "0,1,0.2"] {
            let mut args = vec!["render", input, "-o", "r.png", "--view", view];
            args.extend(small);
            ok(d, &args);
            pictures.push(read(d.join("r.png")));
        }
        assert_ne!(pictures[0], pictures[1], "{input}");
    }
    // sheet.
    let mut sheets = Vec::new();
    for view in ["1,1,1", "1,-1,0.3"] {
        let mut args = vec!["sheet", "-e", "suitcase", "-o", "sh.png", "--view", view];
        args.extend(small);
        ok(d, &args);
        sheets.push(read(d.join("sh.png")));
    }
    assert_ne!(sheets[0], sheets[1]);
    // Zero, non-finite or malformed: a usage error naming the flag.
    for (view, says) in [
        ("0,0,0", "zero"),
        ("-0,0,0", "zero"),
        ("nan,0,1", "finite"),
        ("inf,0,1", "finite"),
        ("1,0", "direction like"),
        ("a,b,c", "direction like"),
    ] {
        for args in [
            vec!["vertex", "-e", "suitcase", "-o", "bad.png", "--view", view],
            vec!["render", "s.json", "-o", "bad.png", "--view", view],
            vec!["sheet", "-e", "suitcase", "-o", "bad.png", "--view", view],
        ] {
            fails(d, &args, 2, &["--view", says]);
        }
    }
    assert!(!d.join("bad.png").exists());
}
