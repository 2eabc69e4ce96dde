//! Triangle meshes of whole rounded solids: watertight and 2-manifold by
//! construction (every seam vertex is computed once and shared, nothing is
//! welded by distance), oriented outward.
//!
//! Each edge gets its own segment count across, `k_e`, the least its
//! arc needs for the tolerance ([`edge_segments`]):
//!
//! - each vertex's S-patch is sampled with `K` segments per side in the
//!   interior, `K` the most of its edges' counts; an edge side has exactly
//!   its edge's `k_e` points (a strip joins it to the next ring in,
//!   [`DomainSampling::with_side_counts`]), a face side `K`; then its
//!   triangles are split until each is within the tolerance
//!   ([`setback_spatch::refine`]: an S-patch's parametrisation is far from
//!   uniform near the sides of many-sided domains, where rings alone
//!   converge only like `1/K`), keeping the edge sides' points and adding
//!   points to the face sides where their chords need them;
//! - each edge blend piece is a `(k_e + 1) x (along + 1)` grid whose `v = 0`
//!   row is the S-patch side's vertices reversed (`u = 1 - t`), and whose
//!   `v = 1` row (the middle of the edge) is the other piece's, reversed;
//! - each face is the planar region bounded by its loops of contact-line
//!   columns (`u0`/`u1` of the pieces) and S-patch face sides, triangulated
//!   by [`triangulate_region`] from these vertices alone (interior points
//!   only if [`SolidMeshOptions::face_min_angle`] asks for them).
//!
//! `along` is one segment per piece (the blend is straight along the edge)
//! unless [`SolidMeshOptions::max_aspect`] bounds the edge blend triangles'
//! length over width. So the triangle count grows with the curvature over
//! the tolerance, not with the size over the radius. [`estimate_triangles`]
//! refuses an unreasonable request before meshing; [`mesh_deviation`]
//! measures the result against the exact patches.

use crate::mesh::{Mesh, MeshGroup, PatchKind};
use crate::planar::{triangulate_region, PlanarError, PlanarRegion};
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;
use setback_solid::{BoundaryPiece, MovedCopy, Progress, RoundedSolid};
use setback_spatch::{
    tessellate_with, BasisTable, DomainSampling, PatchTessellation, RationalSPatch,
    RationalTensorPatch, RefineOptions,
};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How finely to mesh a rounded solid.
///
/// The chordal tolerance alone decides the density across the curved
/// patches; the flat faces take only their boundary's vertices and each
/// straight edge blend piece one segment along, unless the quality options
/// (`max_aspect`, `face_min_angle`) ask for more.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidMeshOptions {
    /// Chordal tolerance (a length); `None` takes [`RoundedSolid::tolerance`].
    pub tolerance: Option<f64>,
    /// Segments per S-patch side and across every edge blend, exactly (the
    /// S-patches are then not refined); `None` derives them per edge from
    /// the tolerance, with no upper bound.
    pub segments: Option<usize>,
    /// Least segments per side when derived from the tolerance
    /// (default [`DEFAULT_MIN_SEGMENTS`]).
    pub min_segments: usize,
    /// Longest side of an edge blend triangle along the edge relative to
    /// its side across (default [`DEFAULT_MAX_ASPECT`]: unbounded, one
    /// segment along each straight piece). An edge blend is a circular
    /// cylinder, straight along the edge: cutting it along the edge changes
    /// neither the chordal error nor the facet normals, so this bounds only
    /// the triangles' shape.
    pub max_aspect: f64,
    /// Add interior points to the faces where a triangle's smallest angle
    /// is below this many degrees (spade's Delaunay refinement; boundary
    /// edges stay whole, so the seams stay conforming). Default `None`: the
    /// faces are triangulated from their boundary's vertices alone.
    pub face_min_angle: Option<f64>,
    /// Refine each S-patch's triangles, and the chords of its face sides,
    /// until they are within the tolerance (the test of
    /// [`setback_spatch::refine`]) when the segments are derived from it;
    /// `false` keeps the ring sampling.
    pub refine_vertex_blends: bool,
    /// Refuse to mesh when the estimate of the triangles
    /// ([`estimate_triangles`]) exceeds this (default [`MAX_TRIANGLES`]).
    pub max_triangles: f64,
}

/// The default of [`SolidMeshOptions::min_segments`].
pub const DEFAULT_MIN_SEGMENTS: usize = 2;

/// The default of [`SolidMeshOptions::max_aspect`]: no bound.
pub const DEFAULT_MAX_ASPECT: f64 = f64::INFINITY;

/// The default of [`SolidMeshOptions::max_triangles`]: 10^8 triangles, a
/// 5 GB binary STL.
pub const MAX_TRIANGLES: f64 = 1e8;

impl Default for SolidMeshOptions {
    fn default() -> Self {
        SolidMeshOptions {
            tolerance: None,
            segments: None,
            min_segments: DEFAULT_MIN_SEGMENTS,
            max_aspect: DEFAULT_MAX_ASPECT,
            face_min_angle: None,
            refine_vertex_blends: true,
            max_triangles: MAX_TRIANGLES,
        }
    }
}

/// Why a rounded solid could not be meshed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolidMeshError {
    /// A face's trimmed boundary could not be triangulated (it crosses
    /// itself at this resolution: the radii are too large for the face).
    #[error("face {face}: {source}: the radii are too large for this face")]
    Face {
        /// The face.
        face: u32,
        /// What the triangulation said.
        #[source]
        source: PlanarError,
    },
    /// The mesh asked for would be too large; found before meshing.
    #[error(
        "a mesh within tolerance {tolerance:e} would take about {estimate:.3e} triangles, \
         more than the limit of {limit:.0e}: ask for a larger tolerance"
    )]
    TooManyTriangles {
        /// The tolerance asked for.
        tolerance: f64,
        /// [`estimate_triangles`].
        estimate: f64,
        /// [`SolidMeshOptions::max_triangles`].
        limit: f64,
    },
}

/// The segment counts a mesh uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidMeshResolution {
    /// The most segments across any edge blend.
    pub segments: usize,
    /// The chordal tolerance.
    pub tolerance: f64,
}

/// The most segments any edge blend's arc needs for the tolerance (at
/// least `min_segments`), unless given (each edge uses its own,
/// [`edge_segments`]).
pub fn resolution(rounded: &RoundedSolid, options: &SolidMeshOptions) -> SolidMeshResolution {
    let tolerance = options.tolerance.unwrap_or_else(|| rounded.tolerance());
    let segments = options.segments.unwrap_or_else(|| {
        let most = (0..rounded.edges.len())
            .map(|e| arc_segments(rounded, e, tolerance))
            .fold(1.0, f64::max);
        (most.min(u32::MAX as f64) as usize).max(options.min_segments.max(1))
    });
    SolidMeshResolution {
        segments: segments.max(1),
        tolerance,
    }
}

/// Segments edge `e`'s arc needs for `tolerance`, as a real number (not
/// rounded, not bounded): the arc's angle over the angle of a chord whose
/// sagitta is the tolerance.
fn arc_segments(rounded: &RoundedSolid, e: usize, tolerance: f64) -> f64 {
    let re = &rounded.edges[e];
    let a = rounded.solid().edges()[e].a as usize;
    let alpha = rounded.vertices[a].blend.edge_frames()[re.local[0]].alpha;
    let step = 2.0 * (1.0 - tolerance / re.radius).clamp(-1.0, 1.0).acos();
    if step > 0.0 {
        ((PI - alpha) / step).ceil()
    } else {
        f64::INFINITY
    }
}

/// About how many triangles [`mesh_rounded_solid`] makes (before the
/// S-patches' refinement): per edge blend piece `2 k_e` per segment along,
/// per S-patch `sides * K^2`, per face about one per boundary vertex.
/// Cheap: no patch is evaluated.
pub fn estimate_triangles(rounded: &RoundedSolid, options: &SolidMeshOptions) -> f64 {
    let tolerance = options.tolerance.unwrap_or_else(|| rounded.tolerance());
    let least = options.min_segments.max(1) as f64;
    let across: Vec<f64> = (0..rounded.edges.len())
        .map(|e| match options.segments {
            Some(k) => k.max(1) as f64,
            None => arc_segments(rounded, e, tolerance).max(least),
        })
        .collect();
    let mut total = 0.0;
    for (e, &k) in across.iter().enumerate() {
        let along = along_segments(rounded, e, k, options.max_aspect);
        // Two pieces, 2k triangles per segment along; the faces' boundary
        // points on the two contact lines.
        total += 4.0 * k * along + 4.0 * along;
    }
    for rv in &rounded.vertices {
        let inner = rv
            .edges
            .iter()
            .map(|&e| across[e as usize])
            .fold(least, f64::max);
        let sides = rv.blend.patch().sides() as f64;
        // The S-patch, and the faces' boundary points on its face sides.
        total += sides * inner * inner + sides * inner;
    }
    total
}

/// Segments along each piece of edge `e` for `k` across: the arc's
/// segment length times `max_aspect` ([`SolidMeshOptions::max_aspect`]),
/// at least one.
fn along_segments(rounded: &RoundedSolid, e: usize, k: f64, max_aspect: f64) -> f64 {
    let re = &rounded.edges[e];
    let a = rounded.solid().edges()[e].a as usize;
    let alpha = rounded.vertices[a].blend.edge_frames()[re.local[0]].alpha;
    let across = re.radius * (PI - alpha) / k;
    (re.run / (max_aspect.max(0.1) * across)).ceil().max(1.0)
}

/// Segments across each edge blend: as many as its own arc needs for the
/// tolerance (at least `min_segments`, with no upper bound), or the given
/// `segments` for all.
pub fn edge_segments(rounded: &RoundedSolid, options: &SolidMeshOptions) -> Vec<usize> {
    let tolerance = options.tolerance.unwrap_or_else(|| rounded.tolerance());
    let lo = options.min_segments.max(1);
    (0..rounded.edges.len())
        .map(|e| match options.segments {
            Some(k) => k.max(1),
            None => {
                let re = &rounded.edges[e];
                let v = rounded.solid().edges()[e].a;
                let first = arc_segments(rounded, e, tolerance);
                let mut n = (first.min(u32::MAX as f64) as usize).max(lo);
                // The grid is uniform in the rational arc's parameter, whose
                // steps are not quite equal in angle: add segments until
                // every chord's sagitta is within the tolerance (the steps
                // differ by a bounded factor, so this ends long before the
                // bound, which only guards against a NaN).
                let section = rounded.edge_piece(e as u32, v).patch();
                let most = 16 * n + 64;
                while n < most && arc_sagitta(&section, re.radius, n) > tolerance {
                    n += 1;
                }
                n
            }
        })
        .collect()
}

/// The largest sagitta of the chords of the `v = 0` section of an edge
/// blend piece (a circular arc of `radius`) at `u = i / n`.
fn arc_sagitta(patch: &RationalTensorPatch, radius: f64, n: usize) -> f64 {
    let p: Vec<DVec3> = (0..=n)
        .map(|i| patch.jet(DVec2::new(i as f64 / n as f64, 0.0)).point)
        .collect();
    p.windows(2)
        .map(|w| {
            let half = 0.5 * w[0].distance(w[1]);
            radius - (radius * radius - half * half).max(0.0).sqrt()
        })
        .fold(0.0, f64::max)
}

/// How the S-patches of one key are first sampled (rings with `K` segments,
/// each side with its own count, [`DomainSampling::with_side_counts`]), and
/// the basis there for batches of patches (uniform counts only).
struct Sampling {
    ring: DomainSampling,
    table: Option<BasisTable>,
}

/// Most segments along one edge blend piece.
const MAX_ALONG: usize = 4096;

/// Most points one S-patch's refinement may add up to.
const MAX_SPATCH_POINTS: usize = 1 << 18;

/// Or this many times its ring sampling's points, if more (the ring alone
/// can be more than the bound above at small tolerances).
const REFINE_GROWTH: usize = 4;

/// Largest angle between an S-patch facet's normal and the exact normals at
/// its vertices that the refinement accepts (45 degrees, in radians).
const MAX_NORMAL_ANGLE: f64 = std::f64::consts::FRAC_PI_4;

/// Meshes a rounded solid: groups `v{i}` (S-patches), `e{j}a`/`e{j}b`
/// (edge blend pieces) and `f{k}` (faces), as in
/// [`RoundedSolid::to_document`].
pub fn mesh_rounded_solid(
    rounded: &RoundedSolid,
    options: &SolidMeshOptions,
) -> Result<Mesh, SolidMeshError> {
    mesh_rounded_solid_with_progress(rounded, options, &|_, _| {})
}

/// For each vertex, `Some(copy)` if its S-patch is an earlier vertex's
/// turned and moved ([`RoundedSolid::moved_copies`]) with the same
/// sampling `keys`: then its tessellation is that one's turned and moved,
/// the one it would get on its own but for rounding (and for a refinement
/// verdict that rounding decides, at a probe exactly at its bound;
/// `docs/performance.md`, "Whole solids"). Test:
/// `moved_copies_are_meshed_as_their_own` in `tests/solid_mesh.rs`.
fn moved_copies(
    rounded: &RoundedSolid,
    keys: &[(usize, usize, Vec<usize>)],
) -> Vec<Option<MovedCopy>> {
    let copies = rounded.moved_copies();
    let same_sampling = |v: usize, c: &MovedCopy| keys[c.of] == keys[v];
    (copies.into_iter().enumerate())
        .map(|(v, copy)| copy.filter(|c| same_sampling(v, c)))
        .collect()
}

/// Where each patch's own vertices start in the mesh.
struct Layout {
    /// Per vertex: first id of its S-patch samples.
    spatch: Vec<u32>,
    /// Per edge: first id of its pieces' inner rows.
    edge: Vec<u32>,
    /// Per edge: segments along each piece.
    along: Vec<usize>,
    /// Ids before the faces' interior points.
    total: u32,
}

/// [`mesh_rounded_solid`], calling `progress(done, total)` as vertices and
/// faces are meshed.
pub fn mesh_rounded_solid_with_progress(
    rounded: &RoundedSolid,
    options: &SolidMeshOptions,
    progress: Progress,
) -> Result<Mesh, SolidMeshError> {
    build(rounded, options, progress, false).map(|(mesh, _)| mesh)
}

/// The mesh, and if `domain` the domain point of every S-patch sample
/// (ids `0..len`, the S-patches' vertices come first).
fn build(
    rounded: &RoundedSolid,
    options: &SolidMeshOptions,
    progress: Progress,
    domain: bool,
) -> Result<(Mesh, Vec<DVec2>), SolidMeshError> {
    let solid = rounded.solid();
    let res = resolution(rounded, options);
    let estimate = estimate_triangles(rounded, options);
    if estimate.is_nan() || estimate > options.max_triangles {
        return Err(SolidMeshError::TooManyTriangles {
            tolerance: res.tolerance,
            estimate,
            limit: options.max_triangles,
        });
    }
    let k = res.segments;
    let (nv, ne, nf) = (
        solid.vertices().len(),
        solid.edges().len(),
        solid.faces().len(),
    );
    let total_work = nv + nf;
    let done = AtomicUsize::new(0);
    let tick = |n: usize| progress(done.fetch_add(n, Ordering::Relaxed) + n, total_work);

    // Segments across each edge blend, and per vertex the S-patch's
    // interior count and its sides' counts (an edge side has its edge's).
    let arcs = edge_segments(rounded, options);
    let side_counts = |v: usize, counts: &[usize]| -> Vec<usize> {
        let rv = &rounded.vertices[v];
        let mut sides = vec![0usize; rv.blend.patch().sides()];
        for &e in &rv.edges {
            let edge = solid.edges()[e as usize];
            let end = usize::from(edge.a != v as u32);
            sides[rv.blend.edge_side(rounded.edges[e as usize].local[end])] = counts[e as usize];
        }
        sides
    };
    let counts = arcs;
    // Edge sides (a count of at least 1) are fixed: the edge blend's grid
    // has the same points. Face sides (0) are free.
    let edge_sides =
        |v: usize| -> Vec<bool> { side_counts(v, &counts).iter().map(|&n| n > 0).collect() };
    let refining = options.refine_vertex_blends && options.segments.is_none();
    let refine = RefineOptions {
        tolerance: res.tolerance,
        max_normal_angle: MAX_NORMAL_ANGLE,
        min_edge: res.tolerance,
        max_points: MAX_SPATCH_POINTS,
    };
    let keys: Vec<(usize, usize, Vec<usize>)> = (0..nv)
        .into_par_iter()
        .map(|v| {
            let mut sides = side_counts(v, &counts);
            let inner = sides
                .iter()
                .copied()
                .max()
                .unwrap_or(k)
                .max(options.min_segments.max(1));
            // Face sides start at the interior's count; the refinement below
            // splits their chords where they need it.
            for n in &mut sides {
                if *n == 0 {
                    *n = inner;
                }
            }
            (sides.len(), inner, sides)
        })
        .collect();
    // A moved copy of an earlier S-patch gets that one's tessellation moved.
    let copies = moved_copies(rounded, &keys);
    // One sampling per distinct key (sides, interior count, side counts).
    let mut key_index: HashMap<&(usize, usize, Vec<usize>), usize> = HashMap::default();
    let mut members: Vec<Vec<usize>> = Vec::new();
    for (v, key) in keys
        .iter()
        .enumerate()
        .filter(|&(v, _)| copies[v].is_none())
    {
        let next = key_index.len();
        let i = *key_index.entry(key).or_insert(next);
        if i == members.len() {
            members.push(Vec::new());
        }
        members[i].push(v);
    }
    let samplings: Vec<Sampling> = members
        .par_iter()
        .map(|vs| {
            let (_, inner, sides) = &keys[vs[0]];
            let patch = rounded.vertices[vs[0]].blend.patch();
            let ring = DomainSampling::with_side_counts(patch.domain(), *inner, sides);
            let uniform = sides.iter().all(|n| n == inner);
            let table = (uniform && vs.len() >= 4)
                .then(|| BasisTable::new(&ring, ring.sides(), patch.depth()));
            Sampling { ring, table }
        })
        .collect();

    // S-patches: batched products over chunks of patches sharing a uniform
    // sampling, one patch at a time otherwise; then each refined until its
    // triangles are within the tolerance (boundary samples kept).
    let chunks: Vec<(usize, &[usize])> = members
        .iter()
        .enumerate()
        .flat_map(|(i, vs)| vs.chunks(64).map(move |c| (i, c)))
        .collect();
    let mut spatches: Vec<Option<PatchTessellation>> = vec![None; nv];
    let results: Vec<(&[usize], Vec<PatchTessellation>)> = chunks
        .par_iter()
        .map(|&(i, vs)| {
            let s = &samplings[i];
            let patches: Vec<&RationalSPatch> = vs
                .iter()
                .map(|&v| rounded.vertices[v].blend.patch())
                .collect();
            let mut tess = match &s.table {
                Some(table) => table.evaluate(&patches),
                None => patches
                    .iter()
                    .map(|p| tessellate_with(p, &s.ring))
                    .collect(),
            };
            if refining {
                for ((t, patch), &v) in tess.iter_mut().zip(&patches).zip(vs) {
                    // A fine ring keeps room to refine: its own points
                    // count against the budget.
                    let budget = RefineOptions {
                        max_points: refine.max_points.max(REFINE_GROWTH * t.domain_points.len()),
                        ..refine
                    };
                    t.refine_to_tolerance(patch, &budget, &edge_sides(v));
                }
            }
            tick(vs.len());
            (vs, tess)
        })
        .collect();
    for (vs, tess) in results {
        for (&v, t) in vs.iter().zip(tess) {
            spatches[v] = Some(t);
        }
    }
    let moved: Vec<Option<PatchTessellation>> = copies
        .par_iter()
        .map(|copy| {
            let c = (*copy)?;
            tick(1);
            let original = spatches[c.of].as_ref().expect("an original");
            Some(original.moved(c.rotation, c.by))
        })
        .collect();
    let spatches: Vec<PatchTessellation> = spatches
        .into_iter()
        .zip(moved)
        .map(|(t, moved)| t.or(moved).expect("every vertex is in one chunk or a copy"))
        .collect();

    // Along counts: the arc's segment length times the aspect.
    let along: Vec<usize> = (0..ne)
        .map(|e| {
            let n = along_segments(rounded, e, counts[e] as f64, options.max_aspect);
            (n as usize).clamp(1, MAX_ALONG)
        })
        .collect();

    let mut layout = Layout {
        spatch: Vec::with_capacity(nv),
        edge: Vec::with_capacity(ne),
        along,
        total: 0,
    };
    let mut next = 0usize;
    for t in &spatches {
        layout.spatch.push(next as u32);
        next += t.positions.len();
    }
    for (&c, &along) in counts.iter().zip(&layout.along) {
        layout.edge.push(next as u32);
        next += (c + 1) * (2 * along - 1);
    }
    assert!(next < u32::MAX as usize / 2, "too many mesh vertices");
    layout.total = next as u32;

    let mut positions = vec![DVec3::ZERO; next];
    let mut normals = vec![DVec3::ZERO; next];
    for (t, &base) in spatches.iter().zip(&layout.spatch) {
        let base = base as usize;
        positions[base..base + t.positions.len()].copy_from_slice(&t.positions);
        normals[base..base + t.normals.len()].copy_from_slice(&t.normals);
    }

    // Edge pieces: inner rows (j >= 1) of piece a, then of piece b without the shared middle row.
    let edge_values: Vec<(Vec<DVec3>, Vec<DVec3>)> = (0..ne)
        .into_par_iter()
        .map(|e| {
            let edge = solid.edges()[e];
            let along = layout.along[e];
            let k = counts[e];
            let mut p = Vec::with_capacity((k + 1) * (2 * along - 1));
            let mut n = Vec::with_capacity(p.capacity());
            for (v, rows) in [(edge.a, 1..=along), (edge.b, 1..=along - 1)] {
                let patch = rounded.edge_piece(e as u32, v).patch();
                for i in 0..=k {
                    for j in rows.clone() {
                        let jet =
                            patch.jet(DVec2::new(i as f64 / k as f64, j as f64 / along as f64));
                        p.push(jet.point);
                        n.push(jet.normal());
                    }
                }
            }
            (p, n)
        })
        .collect();
    for (e, (p, n)) in edge_values.into_iter().enumerate() {
        let base = layout.edge[e] as usize;
        positions[base..base + p.len()].copy_from_slice(&p);
        normals[base..base + n.len()].copy_from_slice(&n);
    }

    let grids = Grids {
        rounded,
        layout: &layout,
        counts: &counts,
        boundary: &|v: usize| &spatches[v].boundary,
    };

    // Faces: loops of existing ids, triangulated in parallel.
    let face_results: Vec<Result<FaceMesh, SolidMeshError>> = (0..nf as u32)
        .into_par_iter()
        .map(|f| {
            let r = mesh_face(&grids, f, &positions, options.face_min_angle);
            tick(1);
            r
        })
        .collect();

    // Assemble: S-patches, edge pieces, faces, in element order.
    let mut mesh = Mesh {
        positions,
        normals,
        triangles: Vec::new(),
        groups: Vec::with_capacity(nv + 2 * ne + nf),
    };
    let group = |mesh: &mut Mesh,
                 name: String,
                 kind: PatchKind,
                 tris: &mut dyn Iterator<Item = [u32; 3]>| {
        let start = mesh.triangles.len();
        mesh.triangles.extend(tris);
        let end = mesh.triangles.len();
        mesh.groups.push(MeshGroup {
            name,
            kind,
            triangles: start..end,
        });
    };
    for (v, (t, &base)) in spatches.iter().zip(&layout.spatch).enumerate() {
        group(
            &mut mesh,
            RoundedSolid::vertex_id(v as u32),
            PatchKind::VertexBlend,
            &mut t.triangles.iter().map(|t| t.map(|i| i + base)),
        );
    }
    for (e, &k) in counts.iter().enumerate() {
        let edge = solid.edges()[e];
        for v in [edge.a, edge.b] {
            let g = grids.grid(e as u32, v);
            let along = layout.along[e];
            let mut tris = (0..k).flat_map(|i| {
                let g = &g;
                (0..along).flat_map(move |j| {
                    let (a, b, c, d) = (g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
                    [[a, b, c], [a, c, d]]
                })
            });
            group(
                &mut mesh,
                rounded.edge_piece_id(e as u32, v),
                PatchKind::EdgeBlend,
                &mut tris,
            );
        }
    }
    for (f, result) in face_results.into_iter().enumerate() {
        let (tris, added) = result?;
        let base = mesh.positions.len() as u32;
        let normal = solid.faces()[f].normal;
        mesh.positions.extend_from_slice(&added);
        mesh.normals
            .extend(std::iter::repeat_n(normal, added.len()));
        // Interior points are numbered from `layout.total` in `mesh_face`.
        let shift = |i: u32| {
            if i >= layout.total {
                i - layout.total + base
            } else {
                i
            }
        };
        group(
            &mut mesh,
            RoundedSolid::face_id(f as u32),
            PatchKind::Face,
            &mut tris.iter().map(|t| t.map(shift)),
        );
    }
    let domain_points = if domain {
        (0..nv)
            .flat_map(|v| spatches[v].domain_points.iter().copied())
            .collect()
    } else {
        Vec::new()
    };
    Ok((mesh, domain_points))
}

/// How far a mesh is from the exact surfaces it approximates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshDeviation {
    /// Triangles of the S-patches, the edge blends and the faces.
    pub triangles: [usize; 3],
    /// Largest distance from the S-patches of the midpoints of their
    /// triangles' edges and of their centroids (closest points by Newton
    /// iteration from the domain points of the triangle's vertices).
    pub vertex_blends: f64,
    /// Largest distance from the edge blends' cylinders of the same points
    /// (exact: the distance from the axis minus the radius).
    pub edge_blends: f64,
}

impl MeshDeviation {
    /// The larger of the two deviations (faces are planar: 0).
    pub fn max(&self) -> f64 {
        self.vertex_blends.max(self.edge_blends)
    }
}

/// Meshes `rounded` and measures the chordal deviation of the result:
/// at the midpoint of every curved triangle's edges and at its centroid,
/// the distance to the exact patch the triangle belongs to.
pub fn mesh_deviation(
    rounded: &RoundedSolid,
    options: &SolidMeshOptions,
) -> Result<MeshDeviation, SolidMeshError> {
    let (mesh, domain) = build(rounded, options, &|_, _| {}, true)?;
    let solid = rounded.solid();
    let samples = |t: &[u32; 3]| -> [(DVec3, [f64; 3]); 4] {
        let p = t.map(|i| mesh.positions[i as usize]);
        let w = |a: f64, b: f64, c: f64| (a * p[0] + b * p[1] + c * p[2], [a, b, c]);
        [
            w(0.5, 0.5, 0.0),
            w(0.0, 0.5, 0.5),
            w(0.5, 0.0, 0.5),
            w(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0),
        ]
    };
    let mut out = MeshDeviation::default();
    let per_group: Vec<(usize, f64)> = mesh
        .groups
        .par_iter()
        .map(|g| {
            let tris = &mesh.triangles[g.triangles.clone()];
            let id: usize = g.name[1..]
                .trim_end_matches(['a', 'b'])
                .parse()
                .expect("a group name of the solid mesher");
            let worst = match g.kind {
                PatchKind::Face => 0.0,
                PatchKind::EdgeBlend => {
                    let edge = solid.edges()[id];
                    let v = if g.name.ends_with('a') {
                        edge.a
                    } else {
                        edge.b
                    };
                    let piece = rounded.edge_piece(id as u32, v);
                    tris.iter()
                        .flat_map(samples)
                        .map(|(q, _)| (piece.axis_distance(q) - piece.radius).abs())
                        .fold(0.0, f64::max)
                }
                PatchKind::VertexBlend => {
                    let patch = rounded.vertices[id].blend.patch();
                    let mut worst = 0.0f64;
                    for t in tris {
                        let d = t.map(|i| domain[i as usize]);
                        for (q, w) in samples(t) {
                            let mut x = w[0] * d[0] + w[1] * d[1] + w[2] * d[2];
                            let mut dist = f64::INFINITY;
                            for _ in 0..8 {
                                let jet = patch.jet(x);
                                let r = jet.point - q;
                                dist = dist.min(r.length());
                                // Gauss-Newton on |S(x) - q|^2.
                                let (a, b, c) =
                                    (jet.du.dot(jet.du), jet.du.dot(jet.dv), jet.dv.dot(jet.dv));
                                let (g0, g1) = (jet.du.dot(r), jet.dv.dot(r));
                                let det = a * c - b * b;
                                if det.abs() < 1e-300 {
                                    break;
                                }
                                let step = DVec2::new(c * g0 - b * g1, a * g1 - b * g0) / det;
                                x -= step;
                                if step.length() < 1e-15 {
                                    break;
                                }
                            }
                            dist = dist.min((patch.point(x) - q).length());
                            worst = worst.max(dist);
                        }
                    }
                    worst
                }
            };
            (g.kind as usize, worst)
        })
        .collect();
    for (g, (kind, worst)) in mesh.groups.iter().zip(per_group) {
        let slot = match g.kind {
            PatchKind::VertexBlend => 0,
            PatchKind::EdgeBlend => 1,
            PatchKind::Face => 2,
        };
        out.triangles[slot] += g.triangles.len();
        if kind == PatchKind::VertexBlend as usize {
            out.vertex_blends = out.vertex_blends.max(worst);
        } else if kind == PatchKind::EdgeBlend as usize {
            out.edge_blends = out.edge_blends.max(worst);
        }
    }
    Ok(out)
}

/// The vertex ids of the edge pieces' grids.
struct Grids<'a> {
    rounded: &'a RoundedSolid,
    layout: &'a Layout,
    counts: &'a [usize],
    boundary: &'a (dyn Fn(usize) -> &'a [Vec<u32>] + Sync),
}

impl Grids<'_> {
    /// `grid[i][j]` of edge `e`'s piece at vertex `v`: `i` across (0 on the
    /// face after the edge at `v`), `j` along (0 at the S-patch, `along` at
    /// the middle of the edge).
    fn grid(&self, e: u32, v: u32) -> Vec<Vec<u32>> {
        let k = self.counts[e as usize];
        let edge = self.rounded.solid().edges()[e as usize];
        let along = self.layout.along[e as usize];
        let base = self.layout.edge[e as usize];
        let spatch_row = |v: u32, end: usize| -> Vec<u32> {
            let rv = &self.rounded.vertices[v as usize];
            let side = rv
                .blend
                .edge_side(self.rounded.edges[e as usize].local[end]);
            let ids = &(self.boundary)(v as usize)[side];
            assert_eq!(ids.len(), k + 1, "the side's count is its edge's");
            let b = self.layout.spatch[v as usize];
            // The section runs backwards along the S-patch side: u = 1 - t.
            (0..=k).map(|i| ids[k - i] + b).collect()
        };
        let row0_a = spatch_row(edge.a, 0);
        let a_id = |i: usize, j: usize| -> u32 {
            if j == 0 {
                row0_a[i]
            } else {
                base + (i * along + j - 1) as u32
            }
        };
        if v == edge.a {
            return (0..=k)
                .map(|i| (0..=along).map(|j| a_id(i, j)).collect())
                .collect();
        }
        let row0_b = spatch_row(edge.b, 1);
        let base_b = base + ((k + 1) * along) as u32;
        (0..=k)
            .map(|i| {
                (0..=along)
                    .map(|j| match j {
                        0 => row0_b[i],
                        j if j == along => a_id(k - i, along),
                        j => base_b + (i * (along - 1) + j - 1) as u32,
                    })
                    .collect()
            })
            .collect()
    }

    /// The ids of face `f`'s boundary loops, in loop order.
    fn face_loops(&self, f: u32) -> Vec<Vec<u32>> {
        self.rounded
            .face_boundary(f)
            .iter()
            .map(|pieces| {
                let mut lp: Vec<u32> = Vec::new();
                for p in pieces {
                    match p {
                        BoundaryPiece::Contact { edge, from, to } => {
                            let g_from = self.grid(*edge, *from);
                            let g_to = self.grid(*edge, *to);
                            lp.extend(g_from[0].iter());
                            lp.extend(g_to[self.counts[*edge as usize]].iter().rev());
                        }
                        BoundaryPiece::Spring { vertex, sides } => {
                            let ids = (self.boundary)(*vertex as usize);
                            let b = self.layout.spatch[*vertex as usize];
                            for &s in sides {
                                lp.extend(ids[s].iter().rev().map(|&i| i + b));
                            }
                        }
                    }
                }
                lp.dedup();
                while lp.len() > 1 && lp.first() == lp.last() {
                    lp.pop();
                }
                lp
            })
            .collect()
    }
}

/// A face's triangles and the interior points they added.
type FaceMesh = (Vec<[u32; 3]>, Vec<DVec3>);

/// Triangulates face `f`; interior points get ids from `layout.total` on.
fn mesh_face(
    grids: &Grids,
    f: u32,
    positions: &[DVec3],
    min_angle: Option<f64>,
) -> Result<FaceMesh, SolidMeshError> {
    let loops = grids.face_loops(f);
    // Local numbering of the loop vertices.
    let mut local: HashMap<u32, u32> = HashMap::default();
    let mut global: Vec<u32> = Vec::new();
    let mut points: Vec<DVec3> = Vec::new();
    let local_loops: Vec<Vec<u32>> = loops
        .iter()
        .map(|lp| {
            lp.iter()
                .map(|&g| {
                    *local.entry(g).or_insert_with(|| {
                        global.push(g);
                        points.push(positions[g as usize]);
                        (global.len() - 1) as u32
                    })
                })
                .collect()
        })
        .collect();
    let face = &grids.rounded.solid().faces()[f as usize];
    let region = PlanarRegion {
        origin: points[0],
        normal: face.normal,
        loops: &local_loops,
        max_area: None,
        min_angle,
    };
    let (tris, added) = triangulate_region(&region, &points)
        .map_err(|source| SolidMeshError::Face { face: f, source })?;
    let n = global.len() as u32;
    let total = grids.layout.total;
    let tris = tris
        .into_iter()
        .map(|t| {
            t.map(|i| {
                if i < n {
                    global[i as usize]
                } else {
                    total + (i - n)
                }
            })
        })
        .collect();
    Ok((tris, added))
}
