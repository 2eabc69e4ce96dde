//! A [`Shell`] as an AP214 exchange file: the product structure, units and
//! context, then the geometry (points, lines, rational B-spline curves and
//! surfaces, planes) and the topology (vertices, edges, oriented edges,
//! loops, faces; closed shells in a `MANIFOLD_SOLID_BREP` or a
//! `BREP_WITH_VOIDS` per solid, or an open shell in a
//! `SHELL_BASED_SURFACE_MODEL`).
//!
//! A rational Bezier curve or patch is written as the rational B-spline
//! with one span: knots `0, 1`, each of multiplicity degree + 1. Weights
//! are scaled so that the largest is 1 (the same curve or surface).

use crate::brep::{Curve, Shell, Surface};
use crate::part21::{boolean, ids, list, real, reals, string, triple, Id, Part21};
use crate::solids::SolidShells;
use glam::{DVec3, DVec4};
use setback_spatch::affine;

/// The length unit written: the model's numbers are millimetres.
pub const LENGTH_UNIT: &str = "(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))";

/// Writes `shell` (named `name` in the product structure, `description`
/// in the header) with geometric uncertainty `uncertainty` (model units)
/// as a complete exchange file: with `solids`, one `MANIFOLD_SOLID_BREP`
/// (or `BREP_WITH_VOIDS`) per solid; without, one open shell.
pub fn write_step(
    shell: &Shell,
    solids: Option<&[SolidShells]>,
    name: &str,
    description: &[String],
    uncertainty: f64,
) -> String {
    let mut p = Part21::new();
    let context = context(&mut p, uncertainty);
    let edges = edges(&mut p, shell);
    let origin = placement(&mut p, DVec3::ZERO, DVec3::Z, DVec3::X);
    let mut items = vec![origin];
    let kind = match solids {
        Some(solids) => {
            for solid in solids {
                items.push(solid_brep(&mut p, shell, &edges, solid, name));
            }
            "ADVANCED_BREP_SHAPE_REPRESENTATION"
        }
        None => {
            let all: Vec<usize> = (0..shell.faces.len()).collect();
            let faces = faces(&mut p, shell, &edges, &all, false);
            let s = p.add(&format!("OPEN_SHELL('',{})", ids(&faces)));
            items.push(p.add(&format!(
                "SHELL_BASED_SURFACE_MODEL({},({s}))",
                string(name)
            )));
            "MANIFOLD_SURFACE_SHAPE_REPRESENTATION"
        }
    };
    let representation = p.add(&format!(
        "{kind}({},{},{context})",
        string(name),
        ids(&items)
    ));
    product(&mut p, name, representation);
    p.finish(name, description)
}

/// Vertex points and edge curves, one per edge of the shell.
fn edges(p: &mut Part21, shell: &Shell) -> Vec<Id> {
    let vertices: Vec<Id> = shell
        .vertices
        .iter()
        .map(|&v| {
            let point = point(p, v);
            p.add(&format!("VERTEX_POINT('',{point})"))
        })
        .collect();
    shell
        .edges
        .iter()
        .map(|e| {
            let curve = curve(p, &e.curve);
            let (a, b) = (vertices[e.start], vertices[e.end]);
            p.add(&format!("EDGE_CURVE('',{a},{b},{curve},.T.)"))
        })
        .collect()
}

/// One solid: its outer closed shell and its voids, each void's faces
/// written turned over (normals out of the void) in a closed shell that
/// an `ORIENTED_CLOSED_SHELL` turns back.
fn solid_brep(p: &mut Part21, shell: &Shell, edges: &[Id], solid: &SolidShells, name: &str) -> Id {
    let outer = faces(p, shell, edges, &solid.outer, false);
    let outer = p.add(&format!("CLOSED_SHELL('',{})", ids(&outer)));
    if solid.voids.is_empty() {
        return p.add(&format!("MANIFOLD_SOLID_BREP({},{outer})", string(name)));
    }
    let voids: Vec<Id> = solid
        .voids
        .iter()
        .map(|v| {
            let faces = faces(p, shell, edges, v, true);
            let closed = p.add(&format!("CLOSED_SHELL('',{})", ids(&faces)));
            p.add(&format!("ORIENTED_CLOSED_SHELL('',*,{closed},.F.)"))
        })
        .collect();
    p.add(&format!(
        "BREP_WITH_VOIDS({},{outer},{})",
        string(name),
        ids(&voids)
    ))
}

/// The faces `which`, turned over (surface and loops reversed) with `flip`.
fn faces(p: &mut Part21, shell: &Shell, edges: &[Id], which: &[usize], flip: bool) -> Vec<Id> {
    which
        .iter()
        .map(|&f| {
            let f = &shell.faces[f];
            let bounds: Vec<Id> = f
                .loops
                .iter()
                .enumerate()
                .map(|(k, lp)| {
                    let uses: Vec<Id> = lp
                        .iter()
                        .map(|u| {
                            let e = edges[u.edge];
                            p.add(&format!("ORIENTED_EDGE('',*,*,{e},{})", boolean(u.forward)))
                        })
                        .collect();
                    let lp = p.add(&format!("EDGE_LOOP('',{})", ids(&uses)));
                    let kind = if k == 0 {
                        "FACE_OUTER_BOUND"
                    } else {
                        "FACE_BOUND"
                    };
                    p.add(&format!("{kind}('',{lp},{})", boolean(!flip)))
                })
                .collect();
            let surface = surface(p, &f.surface);
            p.add(&format!(
                "ADVANCED_FACE('',{},{surface},{})",
                ids(&bounds),
                boolean(!flip)
            ))
        })
        .collect()
}

/// Units (millimetre, radian, steradian), the uncertainty and the 3D context.
fn context(p: &mut Part21, uncertainty: f64) -> Id {
    let length = p.add(LENGTH_UNIT);
    let angle = p.add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
    let solid = p.add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
    let u = p.add(&format!(
        "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({}),{length},'distance_accuracy_value','confusion accuracy')",
        real(uncertainty)
    ));
    p.add(&format!(
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT(({u}))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT(({length},{angle},{solid}))\
         REPRESENTATION_CONTEXT('3D','3D context with units and uncertainty'))"
    ))
}

/// The product, its definition and the shape it is defined by.
fn product(p: &mut Part21, name: &str, representation: Id) {
    let name = string(name);
    let app = p.add("APPLICATION_CONTEXT('automotive design')");
    p.add(&format!(
        "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,{app})"
    ));
    let pc = p.add(&format!("PRODUCT_CONTEXT('',{app},'mechanical')"));
    let product = p.add(&format!("PRODUCT({name},{name},'',({pc}))"));
    p.add(&format!(
        "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,({product}))"
    ));
    let formation = p.add(&format!("PRODUCT_DEFINITION_FORMATION('','',{product})"));
    let pdc = p.add(&format!(
        "PRODUCT_DEFINITION_CONTEXT('part definition',{app},'design')"
    ));
    let definition = p.add(&format!(
        "PRODUCT_DEFINITION('design','',{formation},{pdc})"
    ));
    let shape = p.add(&format!("PRODUCT_DEFINITION_SHAPE('','',{definition})"));
    p.add(&format!(
        "SHAPE_DEFINITION_REPRESENTATION({shape},{representation})"
    ));
}

fn point(p: &mut Part21, x: DVec3) -> Id {
    p.add(&format!("CARTESIAN_POINT('',{})", triple(x)))
}

fn direction(p: &mut Part21, d: DVec3) -> Id {
    p.add(&format!("DIRECTION('',{})", triple(d.normalize())))
}

fn placement(p: &mut Part21, origin: DVec3, axis: DVec3, reference: DVec3) -> Id {
    let (o, a, r) = (
        point(p, origin),
        direction(p, axis),
        direction(p, reference),
    );
    p.add(&format!("AXIS2_PLACEMENT_3D('',{o},{a},{r})"))
}

/// Affine control points and weights scaled to a largest weight of 1.
fn points_weights(p: &mut Part21, control: &[DVec4], top: f64) -> (Vec<Id>, Vec<f64>) {
    control
        .iter()
        .map(|&h| {
            let (x, w) = affine(h);
            (point(p, x), w / top)
        })
        .unzip()
}

fn largest_weight<'a>(control: impl IntoIterator<Item = &'a DVec4>) -> f64 {
    control.into_iter().map(|h| h.w).fold(0.0, f64::max)
}

fn curve(p: &mut Part21, c: &Curve) -> Id {
    match c {
        Curve::Line(a, b) => {
            let start = point(p, *a);
            let d = direction(p, *b - *a);
            let v = p.add(&format!("VECTOR('',{d},{})", real(a.distance(*b))));
            p.add(&format!("LINE('',{start},{v})"))
        }
        Curve::Bezier(bezier) => {
            let top = largest_weight(&bezier.points);
            let (points, weights) = points_weights(p, &bezier.points, top);
            let d = bezier.degree();
            p.add(&format!(
                "(BOUNDED_CURVE()B_SPLINE_CURVE({d},{},.UNSPECIFIED.,.F.,.F.)\
                 B_SPLINE_CURVE_WITH_KNOTS(({m},{m}),(0.,1.),.UNSPECIFIED.)CURVE()\
                 GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_CURVE({})REPRESENTATION_ITEM(''))",
                ids(&points),
                reals(weights),
                m = d + 1
            ))
        }
    }
}

fn surface(p: &mut Part21, s: &Surface) -> Id {
    match s {
        Surface::Plane { origin, normal } => {
            let a = placement(p, *origin, *normal, normal.any_orthonormal_vector());
            p.add(&format!("PLANE('',{a})"))
        }
        Surface::Bezier(patch) => {
            let (du, dv) = patch.degrees();
            let top = largest_weight(patch.control().iter().flatten());
            let mut rows = Vec::with_capacity(du + 1);
            let mut weights = Vec::with_capacity(du + 1);
            for row in patch.control() {
                let (points, w) = points_weights(p, row, top);
                rows.push(ids(&points));
                weights.push(reals(w));
            }
            p.add(&format!(
                "(BOUNDED_SURFACE()B_SPLINE_SURFACE({du},{dv},{},.UNSPECIFIED.,.F.,.F.,.F.)\
                 B_SPLINE_SURFACE_WITH_KNOTS(({mu},{mu}),({mv},{mv}),(0.,1.),(0.,1.),.UNSPECIFIED.)\
                 GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_SURFACE({})\
                 REPRESENTATION_ITEM('')SURFACE())",
                list(rows),
                list(weights),
                mu = du + 1,
                mv = dv + 1
            ))
        }
    }
}
