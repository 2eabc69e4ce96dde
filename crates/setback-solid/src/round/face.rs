//! Trimmed faces: a face minus its edge-blend strips and vertex-blend
//! regions, walked as [`BoundaryPiece`]s and checked as a planar region.

use super::planner::Planner;
use crate::polygon::{check_region, Part};
use crate::Solid;
use glam::DVec3;
use setback_blend::{EdgeBlend, SetbackVertexBlend, Side};
use setback_spatch::affine;

/// One piece of a trimmed face's boundary, in the direction of the face's
/// loop (the face on the left, seen from outside).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BoundaryPiece {
    /// The contact line of `edge` on this face: from the S-patch of `from`
    /// along `from`'s piece to the middle, then along `to`'s piece to its
    /// S-patch. On `from`'s piece it is boundary `u0` (the face after the
    /// edge at `from`), on `to`'s piece boundary `u1`.
    Contact {
        /// The edge.
        edge: u32,
        /// Start vertex.
        from: u32,
        /// End vertex.
        to: u32,
    },
    /// The S-patch of `vertex`: its `sides`, in this order, each walked
    /// backwards (from `t = 1` to `t = 0`).
    Spring {
        /// The vertex.
        vertex: u32,
        /// S-patch side indices (0-based).
        sides: Vec<usize>,
    },
}

/// Face `f`'s boundary loops as pieces, in loop order (see [`BoundaryPiece`]).
pub(super) fn face_walk<'b>(
    solid: &Solid,
    f: u32,
    plan_of: &dyn Fn(u32) -> &'b setback_blend::SidePlan,
) -> Vec<Vec<BoundaryPiece>> {
    let face = &solid.faces()[f as usize];
    face.loops
        .iter()
        .map(|lp| {
            let n = lp.len();
            let mut pieces = Vec::with_capacity(2 * n);
            for k in 0..n {
                let (v, w) = (lp[k], lp[(k + 1) % n]);
                let e = solid.edge_between(v, w).expect("loop edges are edges");
                pieces.push(BoundaryPiece::Contact {
                    edge: e,
                    from: v,
                    to: w,
                });
                // At w the loop arrives along e: face f is ring(w).faces[i]
                // with ring(w).edges[i + 1] == e.
                let ring = solid.ring(w);
                let m = ring.edges.len();
                let i = (0..m)
                    .find(|&i| ring.faces[i] == f && ring.edges[(i + 1) % m] == e)
                    .expect("the loop's face is in the ring");
                let plan = plan_of(w);
                let sides: Vec<usize> = (0..plan.len())
                    .rev()
                    .filter(|&s| matches!(plan.sides[s], Side::Face { face, .. } if face == i))
                    .collect();
                pieces.push(BoundaryPiece::Spring { vertex: w, sides });
            }
            pieces
        })
        .collect()
}

/// A loop's points: contact lines by their ends, S-patch sides sampled at
/// `samples` segments each, no point repeated.
pub(super) fn boundary_polyline<'b>(
    pieces: &[BoundaryPiece],
    piece: &dyn Fn(u32, u32) -> &'b EdgeBlend,
    blend_of: &dyn Fn(u32) -> &'b SetbackVertexBlend,
    samples: usize,
) -> Vec<DVec3> {
    let mut pts: Vec<DVec3> = Vec::new();
    for p in pieces {
        match p {
            BoundaryPiece::Contact { edge, from, .. } => {
                // u0 at the setback; the end is the next spring's start.
                pts.push(affine(piece(*edge, *from).control[0][0]).0);
            }
            BoundaryPiece::Spring { vertex, sides } => {
                let patch = blend_of(*vertex).patch();
                for &s in sides {
                    let curve = patch.boundary_curve(s);
                    for j in (1..=samples).rev() {
                        pts.push(curve.point(j as f64 / samples as f64));
                    }
                }
            }
        }
    }
    pts
}

/// For each segment of [`boundary_polyline`]'s loop (from point `k` to
/// `k + 1`), the edge whose blend it bounds: a contact line's edge, and for
/// a spring curve the edge the loop arrives along.
pub(super) fn segment_edges(pieces: &[BoundaryPiece], samples: usize) -> Vec<u32> {
    let mut edges = Vec::new();
    let mut last = match pieces.last() {
        Some(BoundaryPiece::Spring { .. }) | None => pieces.iter().find_map(|p| match p {
            BoundaryPiece::Contact { edge, .. } => Some(*edge),
            BoundaryPiece::Spring { .. } => None,
        }),
        Some(BoundaryPiece::Contact { edge, .. }) => Some(*edge),
    }
    .unwrap_or(u32::MAX);
    for p in pieces {
        match p {
            BoundaryPiece::Contact { edge, .. } => {
                last = *edge;
                edges.push(*edge);
            }
            BoundaryPiece::Spring { sides, .. } => {
                edges.extend(std::iter::repeat_n(last, sides.len() * samples));
            }
        }
    }
    edges
}

/// Why a trimmed face is not a valid region.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct FaceFault {
    /// What happens ("crosses itself", "leaves the face", ...).
    pub how: &'static str,
    /// The two edges whose blends meet or overrun.
    pub edges: [u32; 2],
    /// A point near the trouble.
    pub near: DVec3,
}

/// Spring-curve samples per S-patch side in the face check.
const FACE_CHECK_SAMPLES: usize = 8;

impl Planner<'_> {
    /// Checks face `f`'s trimmed region: its loops keep their orientation,
    /// cross neither each other nor the face's own boundary, its holes lie
    /// inside its outer loop and outside each other, and all of it inside
    /// the face ([`check_region`]).
    pub(super) fn check_face<'b>(
        &self,
        f: u32,
        blend_of: &dyn Fn(u32) -> &'b SetbackVertexBlend,
    ) -> Result<(), FaceFault> {
        let loops = face_walk(self.solid, f, &|v| blend_of(v).plan());
        let face = &self.solid.faces()[f as usize];
        let piece = |e: u32, v: u32| -> &'b EdgeBlend {
            let edge = self.solid.edges()[e as usize];
            let end = usize::from(edge.a != v);
            &blend_of(v).edge_blends()[self.local[e as usize][end]]
        };
        let samples = FACE_CHECK_SAMPLES;
        let polylines: Vec<Vec<DVec3>> = loops
            .iter()
            .map(|lp| boundary_polyline(lp, &piece, &|v| blend_of(v), samples))
            .collect();
        let container: Vec<Vec<DVec3>> = face
            .loops
            .iter()
            .map(|l| {
                l.iter()
                    .map(|&v| self.solid.vertices()[v as usize])
                    .collect()
            })
            .collect();
        check_region(face.normal, &polylines, &container).map_err(|fault| {
            let edge_of = |part: Part| match part {
                Part::Region { lp, seg } => segment_edges(&loops[lp], samples)[seg],
                Part::Container { lp, seg } => {
                    let l = &face.loops[lp];
                    let (a, b) = (l[seg], l[(seg + 1) % l.len()]);
                    self.solid.edge_between(a, b).expect("loop edges are edges")
                }
            };
            FaceFault {
                how: fault.how,
                edges: fault.parts.map(edge_of),
                near: fault.near,
            }
        })
    }

    /// The largest radius of the edges at face `f`'s vertices.
    pub(super) fn largest_radius_at_face(&self, f: u32) -> f64 {
        let face = &self.solid.faces()[f as usize];
        face.loops
            .iter()
            .flatten()
            .flat_map(|&v| self.solid.ring(v).edges.iter())
            .map(|&e| self.radius(e))
            .fold(0.0, f64::max)
    }

    /// The largest factor on all radii (with default setbacks scaling along)
    /// for which face `f` fits, by bisection; `None` if none does.
    pub(super) fn largest_scale(&self, f: u32) -> Option<f64> {
        let face = &self.solid.faces()[f as usize];
        let mut verts: Vec<u32> = face.loops.iter().flatten().copied().collect();
        verts.sort_unstable();
        verts.dedup();
        let fits = |scale: f64| -> bool {
            // The face's vertices, their edges' other ends (for the setbacks).
            let mut around: Vec<u32> = verts.clone();
            for &v in &verts {
                for &e in &self.solid.ring(v).edges {
                    around.push(self.solid.edges()[e as usize].other(v));
                }
            }
            around.sort_unstable();
            around.dedup();
            let mut preps = std::collections::HashMap::new();
            for &v in &around {
                match self.prep(v, scale) {
                    Ok(p) => preps.insert(v, p),
                    Err(_) => return false,
                };
            }
            let preps = &preps;
            let mut settled = std::collections::HashMap::new();
            for &v in &verts {
                for &e in &self.solid.ring(v).edges {
                    if settled.contains_key(&e) {
                        continue;
                    }
                    match self.settle_with(e, &|u| &preps[&u], scale) {
                        Ok(s) => settled.insert(e, s),
                        Err(_) => return false,
                    };
                }
            }
            let mut blends = std::collections::HashMap::new();
            for &v in &verts {
                match self.blend_with(v, &preps[&v], &|e| &settled[&e]) {
                    Ok(b) => blends.insert(v, b),
                    Err(_) => return false,
                };
            }
            let blends = &blends;
            self.check_face(f, &|v| &blends[&v]).is_ok()
        };
        let (mut lo, mut hi) = (1e-3, 1.0);
        if !fits(lo) {
            return None;
        }
        for _ in 0..24 {
            let mid = (lo * hi).sqrt();
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }
}
