//! The exact geometry of a rounded solid as a `setback-geometry` document.

use super::{BoundaryPiece, RoundedSolid};
use setback_blend::exact::{PatchGeometry, PatchRecord, PlaneBoundary, PlanePiece};
use setback_blend::seams::{push_vertex_seams, VertexPatchIds};
use setback_blend::{Continuity, GeometryDocument, HealingRecord, SeamEnd};
use setback_spatch::affine;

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
        let vid = |v: u32| format!("v{v}");
        let eid = |e: u32, v: u32| {
            let end = if self.solid.edges()[e as usize].a == v {
                "a"
            } else {
                "b"
            };
            format!("e{e}{end}")
        };
        let fid = |f: u32| format!("f{f}");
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
        for (v, rv) in self.vertices.iter().enumerate() {
            let v = v as u32;
            // The vertex's edge k is solid edge rv.edges[k], its face k solid face rv.faces[k].
            let (edge, face) = (|k: usize| eid(rv.edges[k], v), |k: usize| fid(rv.faces[k]));
            let ids = VertexPatchIds {
                spatch: &vid(v),
                edge: &edge,
                face: &face,
            };
            push_vertex_seams(&mut doc, rv.blend.plan(), &ids);
        }
        for (e, edge) in self.solid.edges().iter().enumerate() {
            // At the middle the two pieces run across the edge in opposite directions.
            doc.push_seam(
                SeamEnd::boundary(&eid(e as u32, edge.a), "v1"),
                SeamEnd::boundary(&eid(e as u32, edge.b), "v1"),
                true,
                Continuity::G1,
            );
        }
        doc
    }
}
