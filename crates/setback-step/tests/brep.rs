//! The shell builder and the volume on solids of known shape, and the
//! entities written.

use glam::{DVec3, DVec4};
use setback_spatch::{homogeneous, RationalBezierCurve, RationalTensorPatch};
use setback_step::{volume, write_step, Curve, FaceSpec, ShellBuilder, StepError, Surface};

/// A bilinear patch through `q` (`q00, q10, q11, q01`) bounded by its four sides.
fn quad(q: [[f64; 3]; 4]) -> FaceSpec {
    let q = q.map(DVec3::from_array);
    let h = |p: DVec3| homogeneous(p, 1.0);
    let patch =
        RationalTensorPatch::new(vec![vec![h(q[0]), h(q[3])], vec![h(q[1]), h(q[2])]]).unwrap();
    FaceSpec {
        surface: Surface::Bezier(patch),
        loops: vec![(0..4).map(|k| Curve::Line(q[k], q[(k + 1) % 4])).collect()],
    }
}

fn cube_faces() -> Vec<FaceSpec> {
    [
        [[0., 0., 0.], [0., 1., 0.], [1., 1., 0.], [1., 0., 0.]],
        [[0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]],
        [[0., 0., 0.], [1., 0., 0.], [1., 0., 1.], [0., 0., 1.]],
        [[0., 1., 0.], [0., 1., 1.], [1., 1., 1.], [1., 1., 0.]],
        [[0., 0., 0.], [0., 0., 1.], [0., 1., 1.], [0., 1., 0.]],
        [[1., 0., 0.], [1., 1., 0.], [1., 1., 1.], [1., 0., 1.]],
    ]
    .into_iter()
    .map(quad)
    .collect()
}

fn build(faces: Vec<FaceSpec>, closed: bool) -> Result<setback_step::Shell, StepError> {
    let mut b = ShellBuilder::new(1e-9);
    for f in faces {
        b.add_face(f)?;
    }
    b.finish(closed)
}

#[test]
fn cube_of_bezier_faces_closes_with_volume_one() {
    let shell = build(cube_faces(), true).unwrap();
    assert!(shell.closed);
    assert_eq!(
        (shell.vertices.len(), shell.edges.len(), shell.faces.len()),
        (8, 12, 6)
    );
    assert!((volume(&shell) - 1.0).abs() < 1e-14);
    let text = write_step(
        &shell,
        Some(&setback_step::solids::solids(&shell).unwrap()),
        "cube",
        &[],
        1e-7,
    );
    assert_eq!(text.matches("EDGE_CURVE(").count(), 12);
    assert_eq!(text.matches("ORIENTED_EDGE(").count(), 24);
    assert_eq!(text.matches("ADVANCED_FACE(").count(), 6);
    assert_eq!(text.matches("RATIONAL_B_SPLINE_SURFACE(").count(), 6);
    assert!(text.contains("CLOSED_SHELL(") && text.contains("MANIFOLD_SOLID_BREP("));
    assert!(text.contains("ADVANCED_BREP_SHAPE_REPRESENTATION("));
}

#[test]
fn a_missing_or_flipped_face_is_refused() {
    let mut faces = cube_faces();
    faces.pop();
    assert!(matches!(
        build(faces.clone(), true),
        Err(StepError::BadEdgeUse {
            forward: 1,
            backward: 0,
            ..
        } | StepError::BadEdgeUse {
            forward: 0,
            backward: 1,
            ..
        })
    ));
    // Open, five faces are a valid shell; written as an open shell.
    let open = build(faces.clone(), false).unwrap();
    assert!(!open.closed);
    let text = write_step(&open, None, "box", &[], 1e-7);
    assert!(text.contains("OPEN_SHELL(") && text.contains("SHELL_BASED_SURFACE_MODEL("));
    // A face walked the wrong way uses its edges in the same direction as its neighbours.
    let mut flipped = cube_faces();
    let f = flipped.pop().unwrap();
    flipped.push(FaceSpec {
        surface: f.surface,
        loops: vec![f.loops[0].iter().rev().map(Curve::reversed).collect()],
    });
    assert!(matches!(
        build(flipped, true),
        Err(StepError::BadEdgeUse { .. })
    ));
}

/// The quarter cylinder of radius 1 and height 2 about the z axis in the
/// first octant: an exact rational surface and four planes, two of them
/// bounded by arcs.
#[test]
fn quarter_cylinder_volume_is_exact() {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let (x, y, o) = (DVec3::X, DVec3::Y, DVec3::ZERO);
    let up = DVec3::Z * 2.0;
    let arc = |z: DVec3| {
        RationalBezierCurve::new(vec![
            homogeneous(x + z, 1.0),
            homogeneous(DVec3::new(1.0, 1.0, 0.0) + z, s),
            homogeneous(y + z, 1.0),
        ])
    };
    let rows: Vec<Vec<DVec4>> = arc(DVec3::ZERO)
        .points
        .iter()
        .map(|&h| vec![h, h + DVec4::new(0.0, 0.0, 2.0, 0.0) * h.w])
        .collect();
    let side = RationalTensorPatch::new(rows).unwrap();
    let plane = |origin: DVec3, normal: DVec3| Surface::Plane { origin, normal };
    let line = Curve::Line;
    let faces = vec![
        FaceSpec {
            surface: Surface::Bezier(side),
            loops: vec![vec![
                Curve::Bezier(arc(DVec3::ZERO)),
                line(y, y + up),
                Curve::Bezier(arc(up).reversed()),
                line(x + up, x),
            ]],
        },
        FaceSpec {
            surface: plane(o, -DVec3::Z),
            loops: vec![vec![
                Curve::Bezier(arc(DVec3::ZERO).reversed()),
                line(x, o),
                line(o, y),
            ]],
        },
        FaceSpec {
            surface: plane(up, DVec3::Z),
            loops: vec![vec![
                Curve::Bezier(arc(up)),
                line(y + up, up),
                line(up, x + up),
            ]],
        },
        FaceSpec {
            surface: plane(o, -DVec3::X),
            loops: vec![vec![
                line(y + up, y),
                line(y, o),
                line(o, up),
                line(up, y + up),
            ]],
        },
        FaceSpec {
            surface: plane(o, -DVec3::Y),
            loops: vec![vec![
                line(x, x + up),
                line(x + up, up),
                line(up, o),
                line(o, x),
            ]],
        },
    ];
    let shell = build(faces, true).unwrap();
    let v = volume(&shell);
    assert!((v - std::f64::consts::FRAC_PI_2).abs() < 1e-14, "{v}");
    let text = write_step(
        &shell,
        Some(&setback_step::solids::solids(&shell).unwrap()),
        "quarter",
        &[],
        1e-7,
    );
    assert_eq!(text.matches("RATIONAL_B_SPLINE_CURVE(").count(), 2);
    assert_eq!(text.matches("PLANE(").count(), 4);
    assert_eq!(text.matches("=LINE(").count(), 7);
}

/// Two unit cubes apart, and a cube with a cube-shaped void: two solids;
/// one solid with a void written as `BREP_WITH_VOIDS`.
#[test]
fn boxes_and_voids() {
    let shifted = |faces: Vec<FaceSpec>, by: DVec3, scale: f64, flip: bool| -> Vec<FaceSpec> {
        faces
            .into_iter()
            .map(|f| {
                let Surface::Bezier(patch) = f.surface else {
                    unreachable!()
                };
                let mut control: Vec<Vec<DVec4>> = patch
                    .control()
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|h| homogeneous(h.truncate() * scale + by, 1.0))
                            .collect()
                    })
                    .collect();
                let mut loop_: Vec<Curve> = f.loops[0]
                    .iter()
                    .map(|c| match c {
                        Curve::Line(a, b) => Curve::Line(*a * scale + by, *b * scale + by),
                        other => other.clone(),
                    })
                    .collect();
                if flip {
                    // Swap u and v: the normal turns over; walk the loop backwards.
                    control = (0..2)
                        .map(|j| (0..2).map(|i| control[i][j]).collect())
                        .collect();
                    loop_ = loop_.iter().rev().map(Curve::reversed).collect();
                }
                FaceSpec {
                    surface: Surface::Bezier(RationalTensorPatch::new(control).unwrap()),
                    loops: vec![loop_],
                }
            })
            .collect()
    };
    let mut two = cube_faces();
    two.extend(shifted(cube_faces(), DVec3::X * 3.0, 1.0, false));
    let shell = build(two, true).unwrap();
    let solids = setback_step::solids::solids(&shell).unwrap();
    assert_eq!(solids.len(), 2);
    assert!(solids
        .iter()
        .all(|s| (s.volume - 1.0).abs() < 1e-14 && s.voids.is_empty()));

    let mut hollow = shifted(cube_faces(), DVec3::ZERO, 3.0, false);
    hollow.extend(shifted(cube_faces(), DVec3::ONE, 1.0, true));
    let shell = build(hollow, true).unwrap();
    let solids = setback_step::solids::solids(&shell).unwrap();
    assert_eq!(solids.len(), 1);
    assert_eq!(solids[0].voids.len(), 1);
    assert!(
        (solids[0].volume - 26.0).abs() < 1e-12,
        "{}",
        solids[0].volume
    );
    let text = write_step(&shell, Some(&solids), "hollow", &[], 1e-7);
    assert!(text.contains("BREP_WITH_VOIDS(") && text.contains("ORIENTED_CLOSED_SHELL('',*,"));
}
