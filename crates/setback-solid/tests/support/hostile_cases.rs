//! The table of hostile inputs: each a file (its name picks the reader), the
//! rounding asked for, what the library must answer (a read, build or
//! rounding error of a given variant, or a repair with a warning), the
//! fragments its message must contain (the place: line, triangle, polygon,
//! vertex, edge, face), and the exit status of `setback round`.
//!
//! Driven through the library by `setback-solid/tests/hostile.rs` and
//! through the binary by `setback-cli/tests/hostile_cli.rs`.

#![allow(dead_code)]

use glam::{DVec2, DVec3};
use setback_solid::{
    read_bytes, round, shapes, BuildWarning, Format, Params, PolygonSoup, ReadError, RoundError,
    RoundOptions, Setback, Solid, SolidError,
};

/// What the library answered.
#[derive(Debug)]
pub enum Outcome {
    /// The file could not be read.
    Read(ReadError),
    /// The polygons are not a solid.
    Build(SolidError),
    /// The solid cannot be rounded as asked.
    Round(RoundError),
    /// Rounded, after these repairs.
    Rounded(Vec<BuildWarning>),
}

/// One hostile input.
pub struct Case {
    /// What it is.
    pub name: &'static str,
    /// File name (its extension picks the reader).
    pub file: &'static str,
    /// The file's contents.
    pub bytes: Vec<u8>,
    /// `-r`: the radius.
    pub radius: f64,
    /// `--setback`: an explicit setback at every edge end.
    pub setback: Option<f64>,
    /// `--params`: a parameter file.
    pub params: Option<&'static str>,
    /// What the library must answer.
    pub expect: fn(&Outcome) -> bool,
    /// Fragments of the message (the error, or the repair's warning).
    pub says: &'static [&'static str],
    /// Exit status of `setback round`.
    pub exit: i32,
    /// The command line refuses the value itself (clap's own message
    /// naming the flag), before any file is read.
    pub flag: Option<&'static str>,
}

impl Case {
    /// The rounding options of the case.
    pub fn options(&self) -> Result<RoundOptions, RoundError> {
        let mut o = RoundOptions::new(self.radius);
        if let Some(d) = self.setback {
            o.setback = Setback::Absolute(d);
        }
        if let Some(p) = self.params {
            o.params = Params::from_json(p)?;
        }
        Ok(o)
    }

    /// Read, build, round.
    pub fn run(&self) -> Outcome {
        let ext = self.file.rsplit('.').next().unwrap();
        let format = Format::from_extension(ext).expect("a mesh extension");
        let soup = match read_bytes(&self.bytes, format) {
            Ok(s) => s,
            Err(e) => return Outcome::Read(e),
        };
        let solid = match Solid::from_soup(&soup) {
            Ok(s) => s,
            Err(e) => return Outcome::Build(e),
        };
        match self.options().and_then(|o| round(&solid, &o)) {
            Ok(_) => Outcome::Rounded(solid.warnings().to_vec()),
            Err(e) => Outcome::Round(e),
        }
    }
}

impl Outcome {
    /// The message the user sees: the error, or the warnings.
    pub fn message(&self) -> String {
        match self {
            Outcome::Read(e) => e.to_string(),
            Outcome::Build(e) => e.to_string(),
            Outcome::Round(e) => e.to_string(),
            Outcome::Rounded(w) => w
                .iter()
                .map(|w| w.to_string())
                .collect::<Vec<_>>()
                .join("; "),
        }
    }
}

fn obj(s: &PolygonSoup) -> Vec<u8> {
    s.to_obj_string().into_bytes()
}

fn off(s: &PolygonSoup) -> Vec<u8> {
    s.to_off_string().into_bytes()
}

/// `text` with its `n`-th line (1-based) replaced.
fn with_line(text: &[u8], n: usize, line: &str) -> Vec<u8> {
    let text = String::from_utf8(text.to_vec()).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[n - 1] = line;
    (lines.join("\n") + "\n").into_bytes()
}

/// `s` centred on the origin and scaled by `k`.
fn scaled(s: &PolygonSoup, k: f64) -> PolygonSoup {
    let mut s = s.clone();
    let c = s.bounding_box().unwrap().center();
    s.vertices.iter_mut().for_each(|v| *v = (*v - c) * k);
    s
}

fn cube() -> PolygonSoup {
    shapes::cube(1.0)
}

/// Two 2 x 2 squares joined by a neck 0.2 wide and 1 long, 1 high.
fn dumbbell() -> PolygonSoup {
    let p = |x: f64, y: f64| DVec2::new(x, y);
    shapes::prism(
        &[
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 0.9),
            p(3.0, 0.9),
            p(3.0, 0.0),
            p(5.0, 0.0),
            p(5.0, 2.0),
            p(3.0, 2.0),
            p(3.0, 1.1),
            p(2.0, 1.1),
            p(2.0, 2.0),
            p(0.0, 2.0),
        ],
        1.0,
    )
}

/// The table.
pub fn cases() -> Vec<Case> {
    let c = cube();
    let case = |name, file, bytes, expect, says, exit| Case {
        name,
        file,
        bytes,
        radius: 0.1,
        setback: None,
        params: None,
        expect,
        says,
        exit,
        flag: None,
    };
    let mut out = vec![
        // --- Reading.
        case(
            "empty OBJ",
            "empty.obj",
            Vec::new(),
            |o| matches!(o, Outcome::Read(ReadError::Empty)),
            &["the file is empty"],
            2,
        ),
        case(
            "blank STL",
            "blank.stl",
            b"  \n\n".to_vec(),
            |o| matches!(o, Outcome::Read(ReadError::Empty)),
            &["the file is empty"],
            2,
        ),
        case(
            "vertices only",
            "points.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\n".to_vec(),
            |o| matches!(o, Outcome::Read(ReadError::NoPolygons)),
            &["defines no polygons"],
            2,
        ),
        case(
            "truncated binary STL",
            "cut.stl",
            {
                let b = c.to_stl_binary();
                b[..b.len() - 7].to_vec()
            },
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::StlTruncated {
                        first_incomplete: 11,
                        offset: 634,
                        ..
                    })
                )
            },
            &[
                "declares 12 triangles",
                "triangle 11 at byte 634 is cut off",
            ],
            2,
        ),
        case(
            "binary STL header claims 10^9 triangles",
            "lie.stl",
            {
                let mut b = c.to_stl_binary();
                b[80..84].copy_from_slice(&1_000_000_000u32.to_le_bytes());
                b
            },
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::StlTruncated {
                        declared: 1_000_000_000,
                        ..
                    })
                )
            },
            &["declares 1000000000 triangles", "triangle 12 at byte 684"],
            2,
        ),
        case(
            "too short for binary STL",
            "short.stl",
            b"hello".to_vec(),
            |o| matches!(o, Outcome::Read(ReadError::StlTooShort { len: 5 })),
            &["5 bytes"],
            2,
        ),
        case(
            "NaN in binary STL",
            "nan.stl",
            {
                let mut b = c.to_stl_binary();
                let at = 84 + 50 * 3 + 12 + 4;
                b[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
                b
            },
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::StlNonFinite {
                        triangle: 3,
                        offset: 250,
                        ..
                    })
                )
            },
            &["triangle 3 (byte 250)", "not finite"],
            2,
        ),
        case(
            "NaN coordinate",
            "nan.obj",
            with_line(&obj(&c), 3, "v 1 0 nan"),
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::NonFiniteCoordinate { line: 3, .. })
                )
            },
            &["line 3", "\"nan\" is not a finite number"],
            2,
        ),
        case(
            "infinite coordinate",
            "inf.off",
            with_line(&off(&c), 5, "1 inf 0"),
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::NonFiniteCoordinate { line: 5, .. })
                )
            },
            &["line 5", "\"inf\""],
            2,
        ),
        case(
            "coordinate beyond f64",
            "huge.stl",
            c.to_stl_ascii()
                .replacen("vertex 1 0 0", "vertex 1e400 0 0", 1)
                .into_bytes(),
            |o| matches!(o, Outcome::Read(ReadError::NonFiniteCoordinate { .. })),
            &["\"1e400\" is not a finite number"],
            2,
        ),
        case(
            "negative OFF index",
            "neg.off",
            with_line(&off(&c), 12, "4 0 -1 2 3"),
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::IndexOutOfRange {
                        line: 12,
                        index: -1,
                        ..
                    })
                )
            },
            &["line 12", "vertex index -1 is out of range (8 vertices)"],
            2,
        ),
        case(
            "OBJ index out of range",
            "range.obj",
            with_line(&obj(&c), 10, "f 1 2 99"),
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::IndexOutOfRange {
                        line: 10,
                        index: 99,
                        ..
                    })
                )
            },
            &["line 10", "vertex index 99 is out of range (8 vertices)"],
            2,
        ),
        case(
            "OBJ index 0",
            "zero.obj",
            with_line(&obj(&c), 10, "f 0 1 2"),
            |o| matches!(o, Outcome::Read(ReadError::ZeroIndex { line: 10 })),
            &["line 10", "vertex index 0"],
            2,
        ),
        case(
            "OFF header claims 10^9 vertices",
            "lie.off",
            with_line(&off(&c), 3, "1000000000 6 0"),
            |o| {
                matches!(
                    o,
                    Outcome::Read(ReadError::CountExceedsFile {
                        line: 3,
                        what: "vertices",
                        ..
                    })
                )
            },
            &[
                "line 3",
                "declares 1000000000 vertices but only 14 lines follow",
            ],
            2,
        ),
        // --- Building.
        case(
            "coordinates near f64::MAX",
            "huge.obj",
            obj(&scaled(&c, 3e307)),
            |o| matches!(o, Outcome::Build(SolidError::SizeOutOfRange { .. })),
            &["coordinates reach 1.5e307", "up to 1e50; scale the model"],
            2,
        ),
        // Before the size check: "polygon 0 intersects itself".
        case(
            "a cube 1e80 across",
            "1e80.obj",
            obj(&scaled(&c, 1e80)),
            |o| matches!(o, Outcome::Build(SolidError::SizeOutOfRange { .. })),
            &["the model is 1e80 across"],
            2,
        ),
        // Before the size check: "polygon 0 has zero area".
        case(
            "a cube 1e-100 across",
            "1e-100.obj",
            obj(&scaled(&c, 1e-100)),
            |o| matches!(o, Outcome::Build(SolidError::SizeOutOfRange { .. })),
            &["the model is 1e-100 across", "at least 1e-50 across"],
            2,
        ),
        case(
            "duplicate vertices (welded)",
            "soup.obj",
            {
                let mut s = PolygonSoup::new();
                for p in &c.polygons {
                    s.add_polygon_points(p.iter().map(|&i| c.vertices[i as usize]));
                }
                obj(&s)
            },
            |o| matches!(o, Outcome::Rounded(w) if w == &[BuildWarning::WeldedVertices { count: 16 }]),
            &["16 vertices at the same point as an earlier vertex (within the input tolerance) were merged"],
            0,
        ),
        case(
            "coincident corners in one polygon",
            "repeat.obj",
            {
                let mut s = PolygonSoup::new();
                for (x, y) in [(0., 0.), (2., 0.), (2., 2.), (1., 1.), (0., 2.)] {
                    s.add_vertex(DVec3::new(x, y, 0.0));
                }
                let again = s.add_vertex(DVec3::new(2.0, 0.0, 0.0));
                s.add_polygon([0, 1, 2, 3, 4, again, 3]);
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::RepeatedVertex { polygon: 0, .. })
                )
            },
            &["polygon 0 is degenerate"],
            2,
        ),
        case(
            "zero-length edge",
            "dup.obj",
            {
                let mut s = c.clone();
                let top = s.polygons[1].clone();
                s.polygons[1] = vec![top[0], top[1], top[1], top[2], top[3]];
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::ZeroLengthEdge { polygon: 1, .. })
                )
            },
            &["polygon 1: the edge from vertex"],
            2,
        ),
        case(
            "zero-area face",
            "sliver.obj",
            {
                let mut s = PolygonSoup::new();
                s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::X * 2.0]);
                s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y]);
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::ZeroAreaPolygon { polygon: 0, .. })
                )
            },
            &["polygon 0 has zero area"],
            2,
        ),
        case(
            "non-planar face",
            "bent.obj",
            {
                let mut s = c.clone();
                let v = s.polygons[1][2];
                s.vertices[v as usize].z += 0.01;
                obj(&s)
            },
            |o| matches!(o, Outcome::Build(SolidError::NonPlanarPolygon { .. })),
            &["is not planar: vertex", "from the polygon's plane"],
            2,
        ),
        case(
            "self-intersecting face",
            "star.obj",
            {
                let five = shapes::regular_polygon(5, 1.0);
                let mut s = PolygonSoup::new();
                s.add_polygon_points([0, 2, 4, 1, 3].map(|i| five[i].extend(0.0)));
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::SelfIntersectingPolygon { polygon: 0, .. })
                )
            },
            &["polygon 0 intersects itself: its edge"],
            2,
        ),
        case(
            "edge of three faces",
            "fin.obj",
            {
                let mut s = c.clone();
                let (a, b) = (s.polygons[0][0], s.polygons[0][1]);
                let tip = s.add_vertex(DVec3::new(0.5, -1.0, -1.0));
                s.add_polygon([a, b, tip]);
                obj(&s)
            },
            |o| matches!(o, Outcome::Build(SolidError::NonManifoldEdge { polygons, .. }) if polygons.len() == 3),
            &["non-manifold edge between vertices", "3 polygons use it"],
            2,
        ),
        case(
            "two cubes along an edge",
            "edge.obj",
            obj(&shapes::polycube(&[[0, 0, 0], [1, 1, 0]])),
            |o| matches!(o, Outcome::Build(SolidError::NonManifoldEdge { polygons, .. }) if polygons.len() == 4),
            &["non-manifold edge between vertices", "4 polygons use it"],
            2,
        ),
        case(
            "open surface",
            "open.off",
            {
                let mut s = c.clone();
                s.polygons.remove(3);
                off(&s)
            },
            |o| matches!(o, Outcome::Build(SolidError::OpenSurface { .. })),
            &[
                "the surface is open: the edge from vertex",
                "has no polygon on its other side",
            ],
            2,
        ),
        case(
            "one face reversed",
            "flip1.obj",
            {
                let mut s = c.clone();
                s.polygons[5].reverse();
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::InconsistentOrientation { .. })
                )
            },
            &["inconsistent orientation: polygons"],
            2,
        ),
        case(
            "inside out (turned)",
            "inside-out.obj",
            obj(&c.clone().flipped()),
            |o| matches!(o, Outcome::Rounded(w) if matches!(w[..], [BuildWarning::FlippedShell { polygons: 6, .. }])),
            &[
                "the shell of polygon 0 (6 polygons) was inside out",
                "it was turned",
            ],
            0,
        ),
        case(
            "two cubes at one vertex",
            "touch.obj",
            {
                let mut s = c.clone();
                s.append(&cube().translated(DVec3::ONE));
                obj(&s)
            },
            |o| {
                matches!(
                    o,
                    Outcome::Build(SolidError::NonManifoldVertex { fans: 2, .. })
                )
            },
            &["non-manifold vertex", "2 separate fans"],
            2,
        ),
        case(
            "two sheets back to back",
            "flat.obj",
            {
                let mut s = PolygonSoup::new();
                s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y]);
                s.add_polygon([0, 2, 1]);
                obj(&s)
            },
            |o| matches!(o, Outcome::Build(SolidError::FlatShell { polygon: 0, .. })),
            &["the shell of polygon 0 encloses no volume"],
            2,
        ),
        // --- Rounding.
        case(
            "radius larger than the model",
            "cube.off",
            off(&c),
            |o| matches!(o, Outcome::Round(RoundError::RadiusTooLargeForEdge { .. })),
            &[
                "edge",
                "radius 5 is too large",
                "the largest radius that fits is about",
            ],
            3,
        ),
        case(
            "a face too narrow for its radius",
            "dumbbell.obj",
            obj(&dumbbell()),
            |o| matches!(o, Outcome::Round(RoundError::FaceTooSmall { face: 0, .. })),
            &[
                "face 0: its radii are too large for it",
                "times the current ones fit",
            ],
            3,
        ),
        case(
            "5 degree wedge",
            "wedge.obj",
            obj(&shapes::wedge(5.0)),
            |o| matches!(o, Outcome::Round(RoundError::Vertex { .. })),
            &[
                "vertex",
                "edge",
                "too sharp to blend (the least is 10 degrees)",
            ],
            3,
        ),
        case(
            "101 edges at a vertex",
            "cone.obj",
            obj(&shapes::regular_pyramid(101, 1.0, 1.0)),
            |o| matches!(o, Outcome::Round(RoundError::Vertex { vertex: 101, .. })),
            &[
                "vertex 101",
                "101 edges meet here, too many to blend (at most 64)",
            ],
            3,
        ),
        case(
            "setbacks that collide",
            "cube.obj",
            obj(&c),
            |o| matches!(o, Outcome::Round(RoundError::SetbackTooLarge { .. })),
            &[
                "edge",
                "setback 0.6 at vertex",
                "does not fit; the largest that does is 0.49",
            ],
            3,
        ),
        case(
            "setback below the least feasible",
            "cube.obj",
            obj(&c),
            |o| matches!(o, Outcome::Round(RoundError::SetbackTooSmall { .. })),
            &[
                "vertex",
                "edge",
                "setback 0.05 is too small; it must exceed 0.1",
            ],
            3,
        ),
        case(
            "per-end setbacks that collide",
            "cube.obj",
            obj(&c),
            |o| {
                matches!(
                    o,
                    Outcome::Round(RoundError::SetbackTooLarge { edge: 0, .. })
                )
            },
            &["edge 0 (vertices", "does not fit"],
            3,
        ),
        case(
            "radius 0",
            "cube.obj",
            obj(&c),
            |o| matches!(o, Outcome::Round(RoundError::Options(_))),
            &["radius 0 must be a positive number"],
            2,
        ),
        case(
            "radius -1",
            "cube.obj",
            obj(&c),
            |o| matches!(o, Outcome::Round(RoundError::Options(_))),
            &["radius -1 must be a positive number"],
            2,
        ),
        case(
            "radius NaN",
            "cube.obj",
            obj(&c),
            |o| matches!(o, Outcome::Round(RoundError::Options(_))),
            &["radius NaN must be a positive number"],
            2,
        ),
    ];
    let set = |out: &mut Vec<Case>, name: &str, f: &dyn Fn(&mut Case)| {
        f(out.iter_mut().find(|c| c.name == name).expect("a case"));
    };
    set(&mut out, "radius larger than the model", &|c| {
        c.radius = 5.0
    });
    set(&mut out, "a face too narrow for its radius", &|c| {
        c.radius = 0.3
    });
    set(&mut out, "setbacks that collide", &|c| {
        c.setback = Some(0.6)
    });
    set(&mut out, "setback below the least feasible", &|c| {
        c.setback = Some(0.05)
    });
    set(&mut out, "per-end setbacks that collide", &|c| {
        c.params = Some(
            r#"{"setbacks": [{"vertex": 0, "edge": 0, "setback": 0.45}, {"vertex": 1, "edge": 0, "setback": 0.55}]}"#,
        )
    });
    set(&mut out, "radius 0", &|c| {
        c.radius = 0.0;
        c.flag = Some("--radius");
    });
    set(&mut out, "radius -1", &|c| {
        c.radius = -1.0;
        c.flag = Some("--radius");
    });
    set(&mut out, "radius NaN", &|c| {
        c.radius = f64::NAN;
        c.flag = Some("--radius");
    });
    out
}
