//! Rounding a whole solid: a circular blend on every edge and ONE rational
//! S-patch at every vertex (Zhou & Qian 2010), exactly G1 everywhere.
//!
//! [`round`] works in four stages, each parallel over its elements:
//!
//! 1. **Stars.** Every vertex's [`VertexConfig`] from its star: edge
//!    directions, outward face normals, the radius of every edge (the
//!    default or the [`Params`] override), and the least feasible setback of
//!    every edge end (where the contact lines of its faces cross).
//! 2. **Setbacks.** Per edge of length `L` with setbacks `d_a`, `d_b` at its
//!    ends, `d_a + d_b <= (1 - min_run) L` must hold so that a straight piece
//!    of cylinder is left between the two vertex blends. Default setbacks
//!    ([`Setback::Factor`]) that ask for more are shrunk proportionally (never
//!    below their least feasible value) and reported as
//!    [`RoundNote::SetbackClamped`]; explicit ones ([`Setback::Absolute`],
//!    per-end overrides) that do not fit are refused with the largest that
//!    would. Every edge's remaining run is split in the middle:
//!    `run = (L - d_a - d_b) / 2` at both ends.
//! 3. **Vertex blends.** [`SetbackVertexBlend::new`] per vertex with those
//!    setbacks and runs, once per configuration up to translation (a vertex
//!    like an earlier one gets that blend moved). Its `edge_blends[k]` is
//!    exactly the piece of edge `k`'s blend from the setback to the middle
//!    of the edge, so an edge's blend is the two pieces of its end
//!    vertices, meeting at the middle
//!    section (the same circle there, seen from opposite ends: one piece's
//!    `v1` boundary is the other's reversed).
//! 4. **Faces.** Every face's trimmed boundary (contact lines and S-patch
//!    face sides, [`RoundedSolid::face_boundary`]) is checked: each loop must
//!    keep its orientation and no two of its segments may cross. A face too
//!    small for its radii is refused with the largest radius scale that fits.
//!
//! Nothing is returned half-done: any error stops [`round`] before a
//! [`RoundedSolid`] exists. [`RoundedSolid::to_document`] writes the exact
//! geometry; meshing is in `setback-output`'s `solid_mesh`.
//!
//! Modules: [`options`] (options, errors, notes), `planner` (stages 1 to 3),
//! `face` (stage 4, the trimmed faces) and `document` (the exact geometry).

mod document;
mod face;
pub mod options;
mod planner;

pub use face::BoundaryPiece;
pub use options::{
    Progress, RoundError, RoundNote, RoundOptions, Setback, DEFAULT_SETBACK_FACTOR,
    TESSELLATION_BEND_DEG, TESSELLATION_MIN_EDGES,
};

use crate::Solid;
use face::{boundary_polyline, face_walk};
use glam::DVec3;
use planner::{Planner, Prep, Settled, REGULARITY_RINGS};
use rayon::prelude::*;
use setback_blend::{EdgeBlend, SetbackVertexBlend, VertexConfig};
use setback_spatch::AxisRotation;
use std::cmp::Reverse;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One rounded vertex: its blend and which solid elements its star indices are.
#[derive(Clone, Debug)]
pub struct RoundedVertex {
    /// The S-patch and this vertex's edge blend pieces (`edge_blends[k]`
    /// runs from the setback to the middle of edge `edges[k]`).
    pub blend: SetbackVertexBlend,
    /// Solid edge ids, in star order (counter-clockwise from outside).
    pub edges: Vec<u32>,
    /// Solid face ids, `faces[k]` between `edges[k]` and `edges[k + 1]`.
    pub faces: Vec<u32>,
}

/// One rounded edge: where its two blend pieces are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoundedEdge {
    /// Its radius.
    pub radius: f64,
    /// Its length.
    pub length: f64,
    /// Setbacks at its ends `a` and `b`.
    pub setbacks: [f64; 2],
    /// Run of each piece: `(length - setbacks[0] - setbacks[1]) / 2`.
    pub run: f64,
    /// The edge's index in the star of `a` and of `b`.
    pub local: [usize; 2],
}

/// A rounded solid: exact geometry of every blend, ready to write or mesh.
#[derive(Clone, Debug)]
pub struct RoundedSolid {
    solid: Solid,
    options: RoundOptions,
    /// Per solid vertex.
    pub vertices: Vec<RoundedVertex>,
    /// Per solid edge.
    pub edges: Vec<RoundedEdge>,
    /// What was adjusted (setback clamps, in edge order) and, with
    /// [`RoundOptions::check_regularity`], the irregular S-patches.
    pub notes: Vec<RoundNote>,
}

/// Rounds every edge and vertex of `solid`.
pub fn round(solid: &Solid, options: &RoundOptions) -> Result<RoundedSolid, RoundError> {
    round_with_progress(solid, options, &|_, _| {})
}

/// [`round`], calling `progress(done, total)` as vertex blends are built.
pub fn round_with_progress(
    solid: &Solid,
    options: &RoundOptions,
    progress: Progress,
) -> Result<RoundedSolid, RoundError> {
    let planner = Planner::new(solid, options)?;
    check_tessellation(solid)?;
    let nv = solid.vertices().len();
    let ne = solid.edges().len();

    // 1. Stars.
    let preps: Vec<Prep> = first_error(
        (0..nv as u32)
            .into_par_iter()
            .map(|v| planner.prep(v, 1.0))
            .collect(),
    )?;
    // 2. Setbacks.
    let settled: Vec<Settled> = first_error(
        (0..ne as u32)
            .into_par_iter()
            .map(|e| planner.settle(e, &preps, 1.0))
            .collect(),
    )?;
    // 3. Vertex blends.
    let blends = vertex_blends(&planner, &preps, &settled, progress)?;
    // 4. Faces.
    let bad_face = (0..solid.faces().len() as u32)
        .into_par_iter()
        .find_first(|&f| planner.check_face(f, &|v| &blends[v as usize]).is_err());
    if let Some(f) = bad_face {
        let fault = planner
            .check_face(f, &|v| &blends[v as usize])
            .expect_err("found failing");
        let largest_scale = planner.largest_scale(f);
        return Err(RoundError::FaceTooSmall {
            face: f,
            how: fault.how.to_string(),
            edges: fault.edges,
            near: fault.near.to_array(),
            largest_scale,
            largest_radius: largest_scale.map(|s| s * planner.largest_radius_at_face(f)),
        });
    }

    let irregular: Vec<RoundNote> = if options.check_regularity {
        (0..nv)
            .into_par_iter()
            .filter_map(|v| {
                let regularity = blends[v].report(4, REGULARITY_RINGS).regularity;
                (!regularity.is_regular()).then_some(RoundNote::IrregularPatch {
                    vertex: v as u32,
                    regularity,
                })
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut notes: Vec<RoundNote> = settled
        .iter()
        .enumerate()
        .filter_map(|(e, s)| {
            let edge = solid.edges()[e];
            s.requested.map(|requested| RoundNote::SetbackClamped {
                edge: e as u32,
                vertices: [edge.a, edge.b],
                length: s.length,
                requested,
                used: s.setbacks,
            })
        })
        .collect();
    notes.extend(irregular);
    let vertices = blends
        .into_iter()
        .enumerate()
        .map(|(v, blend)| {
            let ring = solid.ring(v as u32);
            RoundedVertex {
                blend,
                edges: ring.edges.clone(),
                faces: ring.faces.clone(),
            }
        })
        .collect();
    let edges = settled
        .iter()
        .enumerate()
        .map(|(e, s)| RoundedEdge {
            radius: planner.radius(e as u32),
            length: s.length,
            setbacks: s.setbacks,
            run: s.run,
            local: planner.local[e],
        })
        .collect();
    Ok(RoundedSolid {
        solid: solid.clone(),
        options: options.clone(),
        vertices,
        edges,
        notes,
    })
}

/// Stage 3: every vertex's blend, each configuration built once. A vertex
/// whose configuration is an earlier vertex's turned by an axis rotation
/// and moved (the same [`VertexConfig::congruence`] key: a grid of boxes
/// or a sponge has few configurations among many vertices) gets that
/// vertex's blend turned and moved ([`SetbackVertexBlend::turned_to`]),
/// which is its own blend but for rounding. The builds run the most edges
/// first, so that a solid's one many-edged apex starts at once, not after
/// the small vertices; the results, and the first error, are in vertex
/// order. Test:
/// `congruent_vertices_share_one_build` in `tests/round.rs`.
fn vertex_blends(
    planner: &Planner,
    preps: &[Prep],
    settled: &[Settled],
    progress: Progress,
) -> Result<Vec<SetbackVertexBlend>, RoundError> {
    let nv = preps.len();
    let configs: Vec<VertexConfig> = (0..nv as u32)
        .into_par_iter()
        .map(|v| planner.settled_config(v, &preps[v as usize], &|e| &settled[e as usize]))
        .collect();
    let first = first_congruent(&configs);
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, nv);
    let mut order: Vec<u32> = (0..nv as u32)
        .filter(|&v| first[v as usize].0 == v as usize)
        .collect();
    order.sort_by_key(|&v| Reverse(configs[v as usize].edges.len()));
    let mut own: Vec<Option<Result<SetbackVertexBlend, RoundError>>> = vec![None; nv];
    let built: Vec<_> = order
        .par_iter()
        .map(|&v| {
            let b = planner.build(v, &configs[v as usize]);
            tick();
            (v, b)
        })
        .collect();
    for (v, b) in built {
        own[v as usize] = Some(b);
    }
    // A vertex whose first failed has no result: the first's error comes
    // before it.
    let moved: Vec<Option<Result<SetbackVertexBlend, RoundError>>> = (0..nv)
        .into_par_iter()
        .map(|v| {
            let (f, to_key) = first[v];
            let Some(Ok(from)) = own[f].as_ref().filter(|_| f != v) else {
                return None;
            };
            let blend = from
                .turned_to(&configs[v], to_key.inverse().after(&first[f].1))
                .map(Ok)
                .unwrap_or_else(|| planner.build(v as u32, &configs[v]));
            tick();
            Some(blend)
        })
        .collect();
    own.into_iter()
        .zip(moved)
        .filter_map(|(own, moved)| own.or(moved))
        .collect()
}

/// For each configuration, the first one with its congruence key, and the
/// rotation that turns it into the key's ([`VertexConfig::congruence`]).
fn first_congruent<C: std::borrow::Borrow<VertexConfig> + Sync>(
    configs: &[C],
) -> Vec<(usize, AxisRotation)> {
    let keys: Vec<_> = configs
        .par_iter()
        .map(|c| c.borrow().congruence())
        .collect();
    let mut first = rustc_hash::FxHashMap::default();
    (keys.into_iter().enumerate())
        .map(|(v, (key, to_key))| (*first.entry(key).or_insert(v), to_key))
        .collect()
}

/// A vertex blend that is an earlier vertex's turned about the origin and
/// moved, bit for bit ([`RoundedSolid::moved_copies`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovedCopy {
    /// The earlier vertex.
    pub of: usize,
    /// The turn, before the move.
    pub rotation: AxisRotation,
    /// The move.
    pub by: DVec3,
}

/// Refuses a tessellated curved surface: an edge too flat to blend among
/// many gently bending ones ([`RoundError::TessellatedSurface`]). Test:
/// `tests/tessellated.rs`.
fn check_tessellation(solid: &Solid) -> Result<(), RoundError> {
    let bend = |e: &crate::Edge| (std::f64::consts::PI - e.dihedral).abs();
    let edges = solid.edges();
    let min_bend = setback_blend::config::MIN_BEND;
    let flat = edges.iter().filter(|e| bend(e) < min_bend).count();
    let gentle = edges
        .iter()
        .filter(|e| bend(e) < TESSELLATION_BEND_DEG.to_radians())
        .count();
    if flat == 0 || gentle < TESSELLATION_MIN_EDGES {
        return Ok(());
    }
    let (edge, e) = edges
        .iter()
        .enumerate()
        .min_by(|a, b| bend(a.1).total_cmp(&bend(b.1)))
        .expect("a flat edge exists");
    let p = solid.vertices();
    Err(RoundError::TessellatedSurface {
        gentle,
        total: edges.len(),
        bend_deg: TESSELLATION_BEND_DEG,
        flat,
        min_bend,
        edge: edge as u32,
        near: ((p[e.a as usize] + p[e.b as usize]) / 2.0).to_array(),
        flattest: bend(e),
    })
}

/// The first error in element order, or all the values.
fn first_error<T>(results: Vec<Result<T, RoundError>>) -> Result<Vec<T>, RoundError> {
    results.into_iter().collect()
}

impl RoundedSolid {
    /// The solid that was rounded.
    pub fn solid(&self) -> &Solid {
        &self.solid
    }

    /// The options it was rounded with.
    pub fn options(&self) -> &RoundOptions {
        &self.options
    }

    /// The smallest and largest edge radius.
    pub fn radius_range(&self) -> (f64, f64) {
        self.edges.iter().fold((f64::MAX, f64::MIN), |(lo, hi), e| {
            (lo.min(e.radius), hi.max(e.radius))
        })
    }

    /// The meshing tolerance: the option, or 1 % of the smallest radius.
    pub fn tolerance(&self) -> f64 {
        self.options
            .tolerance
            .unwrap_or_else(|| 0.01 * self.radius_range().0)
    }

    /// The piece of edge `e`'s blend that belongs to its end vertex `v`:
    /// from `v`'s setback (row `v0`, shared with `v`'s S-patch) to the
    /// middle of the edge (row `v1`). Panics if `v` is not an end of `e`.
    pub fn edge_piece(&self, e: u32, v: u32) -> &EdgeBlend {
        let edge = self.solid.edges()[e as usize];
        assert!(
            v == edge.a || v == edge.b,
            "vertex {v} is not an end of edge {e}"
        );
        let end = usize::from(edge.a != v);
        &self.vertices[v as usize].blend.edge_blends()[self.edges[e as usize].local[end]]
    }

    /// Face `f`'s trimmed boundary: one list of pieces per loop (outer loop
    /// first), in the loop's direction.
    pub fn face_boundary(&self, f: u32) -> Vec<Vec<BoundaryPiece>> {
        face_walk(&self.solid, f, &|v| self.vertices[v as usize].blend.plan())
    }

    /// Face `f`'s trimmed boundary as closed polylines (S-patch sides
    /// sampled at `samples` segments, contact lines by their ends).
    pub fn face_polylines(&self, f: u32, samples: usize) -> Vec<Vec<DVec3>> {
        let blend_of = |v: u32| &self.vertices[v as usize].blend;
        self.face_boundary(f)
            .iter()
            .map(|lp| boundary_polyline(lp, &|e, v| self.edge_piece(e, v), &blend_of, samples))
            .collect()
    }

    /// For each vertex, `Some(copy)` if its S-patch is an earlier vertex's
    /// turned and moved, bit for bit, as `round` makes the blends of
    /// vertices alike up to an axis rotation and a translation
    /// (`vertex_blends`): what is computed from that S-patch serves this one
    /// turned and moved. The earlier vertex is the first with the same
    /// [`VertexConfig::congruence`] key.
    pub fn moved_copies(&self) -> Vec<Option<MovedCopy>> {
        let configs: Vec<&VertexConfig> =
            self.vertices.iter().map(|rv| rv.blend.config()).collect();
        let firsts = first_congruent(&configs);
        (0..self.vertices.len())
            .into_par_iter()
            .map(|v| {
                let (u, to_key) = firsts[v];
                let (a, b) = (&self.vertices[u].blend, &self.vertices[v].blend);
                let rotation = to_key.inverse().after(&firsts[u].1);
                let by = b.config().vertex - rotation.apply(a.config().vertex);
                let copy = MovedCopy {
                    of: u,
                    rotation,
                    by,
                };
                (u != v && b.patch().is_move_of(a.patch(), rotation, by)).then_some(copy)
            })
            .collect()
    }

    /// Vertices whose S-patch is not regular (a pole, a fold or a degenerate
    /// point; [`setback_blend::Regularity::is_regular`]), sampled with the
    /// blend report's `rings` concentric rings.
    pub fn irregular_vertices(&self, rings: usize) -> Vec<u32> {
        (0..self.vertices.len())
            .into_par_iter()
            .filter(|&v| {
                !self.vertices[v]
                    .blend
                    .report(4, rings)
                    .regularity
                    .is_regular()
            })
            .map(|v| v as u32)
            .collect()
    }
}
