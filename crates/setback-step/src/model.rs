//! setback's exact geometry as faces for the [`ShellBuilder`]:
//!
//! - each vertex blend's S-patch as its m exact tensor pieces
//!   ([`RationalSPatch::tensor_pieces`]); piece `k`'s loop is its unit
//!   square walked counter-clockwise: the seam to the centre's piece
//!   `k - 1`, the second half of S-patch side `k - 1`, the first half of
//!   side `k` backwards... (see [`spatch_faces`]);
//! - each edge blend piece as its rational patch of bidegree (2, 2) (an
//!   exact circular cylinder), bounded by the S-patch side it meets (both
//!   halves), its two contact lines and its section at the edge's middle;
//! - each plane face of a rounded solid with the loops of
//!   [`RoundedSolid::face_boundary`]: contact lines split at the edge's
//!   middle, S-patch sides split at their middles.
//!
//! Every S-patch side is written as its own two halves (exact de Casteljau
//! halves of the degree-n side curve) by every face that meets it, so the
//! two faces of each edge give the same curve and the builder stores it once.

use crate::approx::{measure, Deviation, Fitter};
use crate::brep::{Curve, FaceSpec, ShellBuilder, Surface};
use crate::error::StepError;
use glam::DVec4;
use rayon::prelude::*;
use setback_blend::{EdgeBlend, SetbackVertexBlend};
use setback_solid::{BoundaryPiece, RoundedSolid};
use setback_spatch::{
    piece_degree, AxisRotation, RationalBezierCurve, RationalSPatch, RationalTensorPatch,
    TensorPiece,
};

/// Open CASCADE's largest B-spline degree (`Geom_BSplineSurface::MaxDegree`).
pub const DEFAULT_MAX_DEGREE: usize = 25;

/// The highest degree a fit is made of, even under a higher cap: Open
/// CASCADE evaluates fitted nets of degree 25 about 1000 times less
/// accurately than we do (the least-squares nets carry small oscillating
/// parts that its polynomial evaluation amplifies: normals 2.3e-5 rad off
/// where ours are 2.8e-8 off, docs/step.md), while at degree 22 its normals
/// agree with our measurement.
pub const FIT_DEGREE: usize = 22;

/// The default fit tolerance above the degree cap, as a fraction of the
/// model's size (its bounding-box diagonal).
pub const DEFAULT_TOLERANCE: f64 = 1e-7;

/// What the STEP writer does with the vertex blends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOptions {
    /// The largest degree written, at least 2. A vertex blend whose exact
    /// pieces are of higher degree is fitted within it ([`crate::approx`]).
    /// Default [`DEFAULT_MAX_DEGREE`].
    pub max_degree: usize,
    /// The largest distance allowed between a fitted piece and the exact
    /// one, as a fraction of the model's size; a fit further off is
    /// refused ([`StepError::FitTooCoarse`]). Default [`DEFAULT_TOLERANCE`].
    pub tolerance: f64,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            max_degree: DEFAULT_MAX_DEGREE,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// How one vertex blend was written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexPieces {
    /// The vertex (0-based; 0 for a single blend).
    pub vertex: usize,
    /// Sides m of its S-patch.
    pub sides: usize,
    /// Bidegree N = n (m - 2) of its exact pieces.
    pub degree: usize,
    /// For pieces fitted within the cap: the degree written
    /// (`min(cap, FIT_DEGREE)`) and the
    /// largest deviation measured over its pieces. `None`: exact.
    pub fitted: Option<(usize, Deviation)>,
}

/// One piece as written: the exact piece, and its fit if above the cap.
pub struct WrittenPiece {
    /// The exact piece.
    pub exact: TensorPiece,
    /// The polynomial fit within the cap, if the exact degree is above it.
    pub fit: Option<RationalTensorPatch>,
}

impl WrittenPiece {
    /// The piece of the S-patch turned by `rotation` and moved by `by`: the
    /// exact piece and the fit turned and moved
    /// ([`RationalTensorPatch::moved`]).
    pub fn moved(
        &self,
        rotation: AxisRotation,
        by: glam::DVec3,
    ) -> Result<WrittenPiece, StepError> {
        let moved = |p: &RationalTensorPatch| {
            p.moved(rotation, by)
                .map_err(|e| StepError::Geometry(format!("a moved piece: {e}")))
        };
        Ok(WrittenPiece {
            exact: TensorPiece {
                patch: moved(&self.exact.patch)?,
                ..self.exact.clone()
            },
            fit: self.fit.as_ref().map(moved).transpose()?,
        })
    }

    /// The surface written.
    pub fn surface(&self) -> &RationalTensorPatch {
        self.fit.as_ref().unwrap_or(&self.exact.patch)
    }
}

/// The S-patch side `s` as its two halves, `[0, 1/2]` and `[1/2, 1]`.
pub fn side_halves(patch: &RationalSPatch, s: usize) -> [Curve; 2] {
    let [a, b] = split_half(&patch.boundary_curve(s));
    [Curve::Bezier(a), Curve::Bezier(b)]
}

/// De Casteljau at `t = 1/2` on the homogeneous points: the two halves,
/// each reparametrised to `[0, 1]` (exact).
pub fn split_half(c: &RationalBezierCurve) -> [RationalBezierCurve; 2] {
    let mut row: Vec<DVec4> = c.points.clone();
    let n = row.len();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for level in 0..n {
        left.push(row[0]);
        right.push(row[n - 1 - level]);
        for i in 0..n - 1 - level {
            row[i] = (row[i] + row[i + 1]) * 0.5;
        }
    }
    right.reverse();
    [
        RationalBezierCurve::new(left),
        RationalBezierCurve::new(right),
    ]
}

/// Side `s` walked backwards (from `t = 1` to `t = 0`): both halves reversed.
fn side_backwards(patch: &RationalSPatch, s: usize) -> [Curve; 2] {
    let [a, b] = side_halves(patch, s);
    [b.reversed(), a.reversed()]
}

/// The pieces of `patch` as written: exact (positive weights checked) up
/// to the degree cap, fitted above it and measured, refused if a fit is
/// further than `options.tolerance * size` from the exact piece.
pub fn written_pieces(
    vertex: usize,
    patch: &RationalSPatch,
    options: &StepOptions,
    size: f64,
) -> Result<(Vec<WrittenPiece>, VertexPieces), StepError> {
    let (m, n) = (patch.sides(), patch.depth());
    let degree = piece_degree(m, n);
    let exact = exact_pieces(vertex, patch)?;
    let mut report = VertexPieces {
        vertex,
        sides: m,
        degree,
        fitted: None,
    };
    if degree <= options.max_degree {
        let pieces = exact
            .into_iter()
            .map(|exact| WrittenPiece { exact, fit: None });
        return Ok((pieces.collect(), report));
    }
    if options.max_degree < 2 {
        return Err(StepError::Geometry(format!(
            "the STEP degree cap {} is below 2",
            options.max_degree
        )));
    }
    let fit_degree = options.max_degree.min(FIT_DEGREE);
    let fitter = Fitter::new(fit_degree);
    let mut worst = Deviation::default();
    let pieces: Vec<WrittenPiece> = exact
        .into_iter()
        .map(|exact| {
            let fit = fitter.fit(&exact.patch);
            worst = worst.max(measure(&fit, &exact.patch));
            WrittenPiece {
                exact,
                fit: Some(fit),
            }
        })
        .collect();
    let allowed = options.tolerance * size;
    // Written so that a NaN deviation is refused too.
    let within = worst.position <= allowed;
    if !within {
        return Err(StepError::FitTooCoarse {
            vertex,
            degree,
            cap: options.max_degree,
            deviation: worst.position,
            allowed,
        });
    }
    report.fitted = Some((fit_degree, worst));
    Ok((pieces, report))
}

/// The exact pieces of `patch`, checked for positive weights.
fn exact_pieces(vertex: usize, patch: &RationalSPatch) -> Result<Vec<TensorPiece>, StepError> {
    let pieces = patch
        .tensor_pieces()
        .map_err(|e| StepError::Geometry(format!("vertex {vertex}: {e}")))?;
    if let Some(p) = pieces.iter().find(|p| p.min_weight() <= 0.0) {
        return Err(StepError::NonPositiveWeight {
            vertex,
            piece: p.corner,
            weight: p.min_weight(),
        });
    }
    Ok(pieces)
}

/// The faces of the S-patch's pieces. Piece `k`'s loop, its unit square
/// counter-clockwise: `t = 0` (centre to the middle of side `k - 1`, the
/// seam with piece `k - 1`), `s = 1` (second half of side `k - 1`, to
/// corner `k`), `t = 1` backwards (first half of side `k`, from corner `k`
/// to its middle), `s = 0` backwards (the seam with piece `k + 1`).
///
/// The seams are the written surface's own boundaries (a fit's fitted
/// boundary curves, the same for both pieces); the sides are exact.
pub fn spatch_faces(patch: &RationalSPatch, pieces: Vec<WrittenPiece>) -> Vec<FaceSpec> {
    let m = patch.sides();
    pieces
        .into_iter()
        .map(|piece| {
            let k = piece.exact.corner;
            let [_, before] = side_halves(patch, (k + m - 1) % m);
            let [after, _] = side_halves(patch, k);
            let surface = piece.surface().clone();
            let loop_ = vec![
                Curve::Bezier(surface.boundary_v0()),
                before,
                after,
                Curve::Bezier(surface.boundary_u0().reversed()),
            ];
            FaceSpec {
                surface: Surface::Bezier(surface),
                loops: vec![loop_],
            }
        })
        .collect()
}

/// The face of an edge blend piece that meets S-patch side `side` at its
/// row `v = 0`: loop `v = 0` (the side backwards), `u = 1` (contact line
/// on the face before the edge), `v = 1` backwards (the section at the
/// far end), `u = 0` backwards (contact line on the face after).
pub fn edge_face(piece: &EdgeBlend, patch: &RationalSPatch, side: usize) -> FaceSpec {
    let c = &piece.control;
    let point = |i: usize, j: usize| setback_spatch::affine(c[i][j]).0;
    let far = RationalBezierCurve::new(vec![c[0][2], c[1][2], c[2][2]]);
    let [first, second] = side_backwards(patch, side);
    FaceSpec {
        surface: Surface::Bezier(piece.patch()),
        loops: vec![vec![
            first,
            second,
            Curve::Line(point(2, 0), point(2, 2)),
            Curve::Bezier(far.reversed()),
            Curve::Line(point(0, 2), point(0, 0)),
        ]],
    }
}

/// The patch and the edge blends of a vertex blend (one place that reads
/// the blend's parts).
fn blend_parts(blend: &SetbackVertexBlend) -> (&RationalSPatch, &[EdgeBlend]) {
    (blend.patch(), blend.edge_blends())
}

/// A single vertex blend: its S-patch's pieces and its edge blend pieces,
/// an open shell.
pub fn vertex_blend_faces(
    blend: &SetbackVertexBlend,
    options: &StepOptions,
) -> Result<(Vec<FaceSpec>, Vec<VertexPieces>), StepError> {
    let (patch, edge_blends) = blend_parts(blend);
    let size = net_size(patch);
    let (pieces, report) = written_pieces(0, patch, options, size)?;
    let mut faces = spatch_faces(patch, pieces);
    for (k, piece) in edge_blends.iter().enumerate() {
        faces.push(edge_face(piece, patch, blend.edge_side(k)));
    }
    Ok((faces, vec![report]))
}

/// The bounding-box diagonal of a net's affine points.
fn net_size(patch: &RationalSPatch) -> f64 {
    let points = (0..patch.control().len()).map(|r| patch.point_weight(r).0);
    diagonal(points)
}

fn diagonal(points: impl Iterator<Item = glam::DVec3>) -> f64 {
    let (lo, hi) = points.fold(
        (
            glam::DVec3::splat(f64::INFINITY),
            glam::DVec3::splat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    );
    (hi - lo).length()
}

/// Every face of a rounded solid: S-patch pieces, edge blend pieces and
/// trimmed planes, which close up into one shell.
pub fn rounded_solid_faces(
    solid: &RoundedSolid,
    options: &StepOptions,
) -> Result<(Vec<FaceSpec>, Vec<VertexPieces>), StepError> {
    let size = diagonal(solid.solid().vertices().iter().copied());
    let written = written_per_vertex(solid, options, size)?;
    let per_vertex: Vec<_> = (written.into_par_iter().enumerate())
        .map(|(v, (pieces, report))| {
            let rv = &solid.vertices[v];
            let (patch, _) = blend_parts(&rv.blend);
            let mut faces = spatch_faces(patch, pieces);
            for (k, &e) in rv.edges.iter().enumerate() {
                let piece = solid.edge_piece(e, v as u32);
                faces.push(edge_face(piece, patch, rv.blend.edge_side(k)));
            }
            (faces, report)
        })
        .collect();
    let mut faces = Vec::new();
    let mut reports = Vec::with_capacity(per_vertex.len());
    for (f, r) in per_vertex {
        faces.extend(f);
        reports.push(r);
    }
    for (f, face) in solid.solid().faces().iter().enumerate() {
        let loops = solid
            .face_boundary(f as u32)
            .iter()
            .map(|lp| plane_loop(solid, lp))
            .collect();
        let origin = solid.solid().vertices()[face.loops[0][0] as usize];
        faces.push(FaceSpec {
            surface: Surface::Plane {
                origin,
                normal: face.normal,
            },
            loops,
        });
    }
    Ok((faces, reports))
}

/// Every vertex's S-patch pieces as written, in vertex order: converted
/// (and fitted) once for each original, moved for each of its copies
/// ([`RoundedSolid::moved_copies`]).
fn written_per_vertex(
    solid: &RoundedSolid,
    options: &StepOptions,
    size: f64,
) -> Result<Vec<(Vec<WrittenPiece>, VertexPieces)>, StepError> {
    let copies = solid.moved_copies();
    let originals = (0..solid.vertices.len())
        .into_par_iter()
        .map(|v| match copies[v] {
            Some(_) => Ok(None),
            None => written_pieces(v, solid.vertices[v].blend.patch(), options, size).map(Some),
        })
        .collect::<Result<Vec<_>, StepError>>()?;
    let moved = (copies.par_iter().enumerate())
        .map(|(v, copy)| {
            let Some(c) = *copy else {
                return Ok(None);
            };
            let (pieces, report) = originals[c.of].as_ref().expect("an original");
            let pieces = pieces.iter().map(|p| p.moved(c.rotation, c.by));
            let report = VertexPieces {
                vertex: v,
                ..*report
            };
            Ok(Some((pieces.collect::<Result<Vec<_>, _>>()?, report)))
        })
        .collect::<Result<Vec<_>, StepError>>()?;
    Ok((originals.into_iter().zip(moved))
        .map(|(original, moved)| original.or(moved).expect("an original or a copy"))
        .collect())
}

/// One loop of a trimmed plane face as curves.
fn plane_loop(solid: &RoundedSolid, pieces: &[BoundaryPiece]) -> Vec<Curve> {
    let mut curves = Vec::new();
    for p in pieces {
        match p {
            BoundaryPiece::Contact { edge, from, to } => {
                let a = &solid.edge_piece(*edge, *from).control;
                let b = &solid.edge_piece(*edge, *to).control;
                let point = |h: DVec4| setback_spatch::affine(h).0;
                curves.push(Curve::Line(point(a[0][0]), point(a[0][2])));
                curves.push(Curve::Line(point(b[2][2]), point(b[2][0])));
            }
            BoundaryPiece::Spring { vertex, sides } => {
                let (patch, _) = blend_parts(&solid.vertices[*vertex as usize].blend);
                for &s in sides {
                    curves.extend(side_backwards(patch, s));
                }
            }
        }
    }
    curves
}

/// Builds the shell of `faces`, welding within `tol`.
pub fn build_shell(
    faces: Vec<FaceSpec>,
    tol: f64,
    closed: bool,
) -> Result<crate::brep::Shell, StepError> {
    let mut builder = ShellBuilder::new(tol);
    for f in faces {
        builder.add_face(f)?;
    }
    builder.finish(closed)
}
