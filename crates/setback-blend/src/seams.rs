//! The seams around one vertex blend in an exact-geometry document, for
//! the vertex's own document and for a solid's.

use crate::exact::{Continuity, GeometryDocument, SeamEnd};
use crate::plan::{Side, SidePlan};

/// The ids of the patches around one vertex blend in a document.
pub struct VertexPatchIds<'a> {
    /// The S-patch.
    pub spatch: &'a str,
    /// The edge blend (or the piece of it at this vertex) of the vertex's
    /// edge `k`: its `v0` boundary is the section at the setback, `u0` lies
    /// on face `k`, `u1` on face `k - 1`.
    pub edge: &'a dyn Fn(usize) -> String,
    /// The plane of the vertex's face `k` (between edges `k` and `k + 1`).
    pub face: &'a dyn Fn(usize) -> String,
}

/// Pushes every G1 seam of one vertex blend: each S-patch side with its
/// edge blend's `v0` (reversed: the S-patch runs the section from `u = 1`
/// to 0) or its face plane, in side order; then each edge blend's `u0`
/// and `u1` with its two face planes, in edge order.
pub fn push_vertex_seams(doc: &mut GeometryDocument, plan: &SidePlan, ids: &VertexPatchIds) {
    for (s, side) in plan.sides.iter().enumerate() {
        let (across, reversed) = match *side {
            Side::Edge(k) => (SeamEnd::boundary(&(ids.edge)(k), "v0"), true),
            Side::Face { face, .. } => (SeamEnd::plane(&(ids.face)(face)), false),
        };
        doc.push_seam(
            SeamEnd::side(ids.spatch, s),
            across,
            reversed,
            Continuity::G1,
        );
    }
    let me = plan
        .sides
        .iter()
        .filter(|s| matches!(s, Side::Edge(_)))
        .count();
    for k in 0..me {
        let before = (k + me - 1) % me;
        for (boundary, face) in [("u0", k), ("u1", before)] {
            doc.push_seam(
                SeamEnd::boundary(&(ids.edge)(k), boundary),
                SeamEnd::plane(&(ids.face)(face)),
                false,
                Continuity::G1,
            );
        }
    }
}
