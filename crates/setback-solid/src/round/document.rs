//! The exact geometry of a rounded solid as a `setback-geometry` document.

use super::{BoundaryPiece, RoundedSolid};
use rayon::prelude::*;
use setback_blend::exact::{ExactPatch, PatchGeometry, PatchRecord, PlaneBoundary, PlanePiece};
use setback_blend::seams::{push_vertex_seams, VertexPatchIds};
use setback_blend::{Continuity, ExactModel, GeometryDocument, HealingRecord, SeamEnd};
use setback_spatch::{affine, RationalTensorPatch};

impl RoundedSolid {
    /// The exact geometry as a `setback-geometry` document:
    ///
    /// - `v{i}`: the S-patch of vertex `i`;
    /// - `e{j}a`, `e{j}b`: the two pieces of edge `j`'s blend, at its ends
    ///   `a` and `b` (`v0` at the setback, `v1` at the middle);
    /// - `f{k}`: the plane of face `k`, with its trimmed `boundary` (below);
    ///
    /// and every seam, all G1: each S-patch side with its edge piece (`v0`,
    /// reversed) or face plane, each piece's `u0`/`u1` with its two face
    /// planes, and `e{j}a v1` with `e{j}b v1` (reversed).
    ///
    /// A plane's `boundary` is a list of loops (outer first, in the face's
    /// loop direction, holes clockwise about the normal); each loop is a list
    /// of pieces, `{"line": [[x,y,z], [x,y,z]]}` (a contact line) or
    /// `{"patch": "v3", "side": 2, "reversed": true}` (an S-patch side,
    /// 1-based, walked from `t = 1` to `t = 0`).
    ///
    /// Its `healing` records the input tolerance and the largest distance a
    /// vertex moved when the solid was healed to exact planes.
    pub fn to_document(&self) -> GeometryDocument {
        let mut doc = GeometryDocument::new();
        doc.healing = Some(HealingRecord {
            input_tolerance: self.solid().input_tolerance(),
            max_displacement: self.solid().healing().max_displacement,
        });
        let (vid, eid, fid) = (
            Self::vertex_id,
            |e, v| self.edge_piece_id(e, v),
            Self::face_id,
        );
        for (v, rv) in self.vertices.iter().enumerate() {
            doc.push_spatch(&vid(v as u32), rv.blend.patch());
        }
        for (e, edge) in self.solid.edges().iter().enumerate() {
            for v in [edge.a, edge.b] {
                let piece = self.edge_piece(e as u32, v);
                doc.push_rect(&eid(e as u32, v), &piece.control.map(|c| c.to_vec()));
            }
        }
        for (f, face) in self.solid.faces().iter().enumerate() {
            let origin = self.solid.vertices()[face.loops[0][0] as usize];
            let loops: Vec<Vec<PlanePiece>> = self
                .face_boundary(f as u32)
                .iter()
                .map(|lp| {
                    lp.iter()
                        .flat_map(|p| match p {
                            BoundaryPiece::Contact { edge, from, to } => {
                                let a = affine(self.edge_piece(*edge, *from).control[0][0]).0;
                                let b = affine(self.edge_piece(*edge, *to).control[2][0]).0;
                                vec![PlanePiece::Line {
                                    line: [a.to_array(), b.to_array()],
                                }]
                            }
                            BoundaryPiece::Spring { vertex, sides } => sides
                                .iter()
                                .map(|s| PlanePiece::Side {
                                    patch: vid(*vertex),
                                    reversed: true,
                                    side: s + 1,
                                })
                                .collect(),
                        })
                        .collect()
                })
                .collect();
            doc.patches.push(PatchRecord {
                id: fid(f as u32),
                geometry: PatchGeometry::Plane {
                    origin: origin.to_array(),
                    normal: face.normal.to_array(),
                    boundary: Some(PlaneBoundary::Pieces(loops)),
                },
            });
        }
        self.push_seams(&mut doc);
        doc
    }

    /// The exact model of the patches themselves, for the seam check: the
    /// patches and seams of [`Self::to_document`] (same ids, same order),
    /// the S-patches and edge-blend pieces as built (not through their
    /// affine points and weights), the planes without their boundaries.
    pub fn to_exact_model(&self) -> ExactModel {
        let spatches = self.vertices.par_iter().enumerate().map(|(v, rv)| {
            let patch = ExactPatch::SPatch(Box::new(rv.blend.patch().clone()));
            (Self::vertex_id(v as u32), patch)
        });
        let pieces = self
            .solid
            .edges()
            .par_iter()
            .enumerate()
            .flat_map_iter(|(e, edge)| {
                [edge.a, edge.b].map(|v| {
                    let control = self.edge_piece(e as u32, v).control;
                    let rect =
                        RationalTensorPatch::new(control.iter().map(|c| c.to_vec()).collect())
                            .expect("an edge blend is a valid tensor patch");
                    (self.edge_piece_id(e as u32, v), ExactPatch::Rect(rect))
                })
            });
        let planes = self.solid.faces().par_iter().enumerate().map(|(f, face)| {
            let plane = ExactPatch::Plane {
                origin: self.solid.vertices()[face.loops[0][0] as usize],
                normal: face.normal.normalize(),
            };
            (Self::face_id(f as u32), plane)
        });
        let patches = spatches.chain(pieces).chain(planes).collect();
        let mut seams = GeometryDocument::new();
        self.push_seams(&mut seams);
        ExactModel::from_patches(patches, seams.seams)
            .expect("a rounded solid's seams name its own patches")
    }

    /// Every seam of the document, in its order (see [`Self::to_document`]).
    fn push_seams(&self, doc: &mut GeometryDocument) {
        let (vid, eid, fid) = (
            Self::vertex_id,
            |e, v| self.edge_piece_id(e, v),
            Self::face_id,
        );
        // Each vertex's seams into a document of its own, the vertices in
        // parallel, then all in the vertices' order.
        let per_vertex: Vec<_> = self
            .vertices
            .par_iter()
            .enumerate()
            .map(|(v, rv)| {
                let v = v as u32;
                // The vertex's edge k is solid edge rv.edges[k], its face k solid face rv.faces[k].
                let (edge, face) = (|k: usize| eid(rv.edges[k], v), |k: usize| fid(rv.faces[k]));
                let ids = VertexPatchIds {
                    spatch: &vid(v),
                    edge: &edge,
                    face: &face,
                };
                let mut own = GeometryDocument::new();
                push_vertex_seams(&mut own, rv.blend.plan(), &ids);
                own.seams
            })
            .collect();
        doc.seams.extend(per_vertex.into_iter().flatten());
        for (e, edge) in self.solid.edges().iter().enumerate() {
            // At the middle the two pieces run across the edge in opposite directions.
            doc.push_seam(
                SeamEnd::boundary(&eid(e as u32, edge.a), "v1"),
                SeamEnd::boundary(&eid(e as u32, edge.b), "v1"),
                true,
                Continuity::G1,
            );
        }
    }

    /// `e{j}a` or `e{j}b`: the id of the piece of edge `e`'s blend at its
    /// end `v`, in the exact document and in the meshes' groups.
    pub fn edge_piece_id(&self, e: u32, v: u32) -> String {
        let end = if self.solid.edges()[e as usize].a == v {
            "a"
        } else {
            "b"
        };
        patch_id("e", e, end)
    }

    /// `v{i}`: the id of vertex `i`'s S-patch, in the exact document and in
    /// the meshes' groups.
    pub fn vertex_id(v: u32) -> String {
        patch_id("v", v, "")
    }

    /// `f{k}`: the id of face `k`'s plane, in the exact document and in the
    /// meshes' groups.
    pub fn face_id(f: u32) -> String {
        patch_id("f", f, "")
    }
}

/// `{kind}{number}{end}`, written directly: a solid's ids number in the
/// tens of thousands, and `format!`'s machinery was most of their cost.
fn patch_id(kind: &str, number: u32, end: &str) -> String {
    let mut digits = itoa::Buffer::new();
    let digits = digits.format(number);
    let mut id = String::with_capacity(kind.len() + digits.len() + end.len());
    id.push_str(kind);
    id.push_str(digits);
    id.push_str(end);
    id
}
