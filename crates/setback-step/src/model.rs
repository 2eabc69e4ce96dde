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

use crate::brep::{Curve, FaceSpec, ShellBuilder, Surface};
use crate::error::StepError;
use glam::DVec4;
use setback_blend::{EdgeBlend, SetbackVertexBlend};
use setback_solid::{BoundaryPiece, RoundedSolid};
use setback_spatch::{piece_degree, RationalBezierCurve, RationalSPatch, TensorPiece};

/// Open CASCADE's largest B-spline degree (`Geom_BSplineSurface::MaxDegree`).
pub const DEFAULT_MAX_DEGREE: usize = 25;

/// What the STEP writer does with the vertex blends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepOptions {
    /// The largest degree written; a vertex blend whose exact pieces are
    /// of higher degree is refused ([`StepError::DegreeAboveCap`]).
    /// Default [`DEFAULT_MAX_DEGREE`].
    pub max_degree: usize,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            max_degree: DEFAULT_MAX_DEGREE,
        }
    }
}

/// How one vertex blend was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexPieces {
    /// The vertex (0-based; 0 for a single blend).
    pub vertex: usize,
    /// Sides m of its S-patch.
    pub sides: usize,
    /// Bidegree N = n (m - 2) of its exact pieces.
    pub degree: usize,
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

/// The exact pieces of `patch`, checked against the degree cap and for
/// positive weights.
pub fn checked_pieces(
    vertex: usize,
    patch: &RationalSPatch,
    options: &StepOptions,
) -> Result<Vec<TensorPiece>, StepError> {
    let (m, n) = (patch.sides(), patch.depth());
    let degree = piece_degree(m, n);
    if degree > options.max_degree {
        return Err(StepError::DegreeAboveCap {
            vertex,
            sides: m,
            depth: n,
            degree,
            cap: options.max_degree,
        });
    }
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
pub fn spatch_faces(patch: &RationalSPatch, pieces: Vec<TensorPiece>) -> Vec<FaceSpec> {
    let m = patch.sides();
    pieces
        .into_iter()
        .map(|piece| {
            let k = piece.corner;
            let [_, before] = side_halves(patch, (k + m - 1) % m);
            let [after, _] = side_halves(patch, k);
            let loop_ = vec![
                Curve::Bezier(piece.patch.boundary_v0()),
                before,
                after,
                Curve::Bezier(piece.patch.boundary_u0().reversed()),
            ];
            FaceSpec {
                surface: Surface::Bezier(piece.patch),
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
    (&blend.patch, &blend.edge_blends)
}

/// A single vertex blend: its S-patch's pieces and its edge blend pieces,
/// an open shell.
pub fn vertex_blend_faces(
    blend: &SetbackVertexBlend,
    options: &StepOptions,
) -> Result<(Vec<FaceSpec>, Vec<VertexPieces>), StepError> {
    let (patch, edge_blends) = blend_parts(blend);
    let pieces = checked_pieces(0, patch, options)?;
    let mut faces = spatch_faces(patch, pieces);
    for (k, piece) in edge_blends.iter().enumerate() {
        faces.push(edge_face(piece, patch, blend.edge_side(k)));
    }
    Ok((faces, vec![pieces_report(0, patch)]))
}

fn pieces_report(vertex: usize, patch: &RationalSPatch) -> VertexPieces {
    VertexPieces {
        vertex,
        sides: patch.sides(),
        degree: piece_degree(patch.sides(), patch.depth()),
    }
}

/// Every face of a rounded solid: S-patch pieces, edge blend pieces and
/// trimmed planes, which close up into one shell.
pub fn rounded_solid_faces(
    solid: &RoundedSolid,
    options: &StepOptions,
) -> Result<(Vec<FaceSpec>, Vec<VertexPieces>), StepError> {
    let mut faces = Vec::new();
    let mut reports = Vec::with_capacity(solid.vertices.len());
    for (v, rv) in solid.vertices.iter().enumerate() {
        let (patch, _) = blend_parts(&rv.blend);
        let pieces = checked_pieces(v, patch, options)?;
        faces.extend(spatch_faces(patch, pieces));
        for (k, &e) in rv.edges.iter().enumerate() {
            let piece = solid.edge_piece(e, v as u32);
            faces.push(edge_face(piece, patch, rv.blend.edge_side(k)));
        }
        reports.push(pieces_report(v, patch));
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
