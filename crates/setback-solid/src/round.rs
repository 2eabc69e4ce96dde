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
//!    setbacks and runs. Its `edge_blends[k]` is exactly the piece of edge
//!    `k`'s blend from the setback to the middle of the edge, so an edge's
//!    blend is the two pieces of its end vertices, meeting at the middle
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

use crate::round_params::{Params, ParamsError, ResolvedParams};
use crate::Solid;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use setback_blend::config::MIN_MU;
use setback_blend::exact::{PatchGeometry, PatchRecord};
use setback_blend::{
    BlendError, ConfigError, Continuity, EdgeBlend, EdgeSpec, FaceSides, FaceSpec,
    GeometryDocument, Regularity, SeamEnd, SetbackVertexBlend, Side, VertexConfig,
};
use setback_spatch::affine;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How the setbacks are chosen where no per-end override is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setback {
    /// `k * max(radius, least feasible setback)` at every edge end, shrunk
    /// proportionally (and reported) where an edge is too short for both.
    Factor(f64),
    /// The same distance at every edge end; refused where it does not fit.
    Absolute(f64),
}

impl Default for Setback {
    fn default() -> Self {
        Setback::Factor(DEFAULT_SETBACK_FACTOR)
    }
}

/// The default [`Setback::Factor`].
pub const DEFAULT_SETBACK_FACTOR: f64 = 1.5;

/// Everything [`round`] needs besides the solid.
#[derive(Clone, Debug, PartialEq)]
pub struct RoundOptions {
    /// Blend radius of every edge without an override (> 0).
    pub radius: f64,
    /// How setbacks are chosen.
    pub setback: Setback,
    /// The paper's mu for every edge without an override, in [0.001, 1): the
    /// edge blend's cross-boundary tangent at the setback is `mu * setback`
    /// long (the edge blend's middle control row sits that far beyond the
    /// setback, as with the paper's run = setback), scaled down for
    /// many-sided S-patches. Default 1/3. Where the run is shorter than the
    /// setback the tangent is capped at 0.9 of the run.
    pub mu: f64,
    /// The paper's lambda as a multiple of each vertex's mean radius: the
    /// S-patch's free control points sit at `vertex + fullness * r * nbar`.
    /// Default 0.
    pub fullness: f64,
    /// Chordal tolerance for meshing (an absolute length); `None` means 1 %
    /// of the smallest radius. Not used by [`round`] itself.
    pub tolerance: Option<f64>,
    /// Least straight run left on every edge, as a fraction of its length
    /// (in [0, 1)). Default 0.02.
    pub min_run: f64,
    /// Check every S-patch for regularity (no pole, fold or degenerate
    /// point) and report the irregular ones as [`RoundNote::IrregularPatch`].
    /// Costs about as much as the rounding itself; default `false`.
    pub check_regularity: bool,
    /// Per-element overrides.
    pub params: Params,
}

impl RoundOptions {
    /// Defaults with the given radius.
    pub fn new(radius: f64) -> Self {
        RoundOptions {
            radius,
            setback: Setback::default(),
            mu: 1.0 / 3.0,
            fullness: 0.0,
            tolerance: None,
            min_run: 0.02,
            check_regularity: false,
            params: Params::default(),
        }
    }
}

impl Default for RoundOptions {
    /// Radius 1 and the defaults of [`RoundOptions::new`].
    fn default() -> Self {
        RoundOptions::new(1.0)
    }
}

/// Why a solid cannot be rounded. Element ids are the solid's.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RoundError {
    /// An option out of range.
    #[error("invalid option: {0}")]
    Options(String),
    /// The parameter file does not fit the solid.
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// Some edges were asked to stay sharp.
    #[error("keeping edges sharp is not supported (edges {edges:?}): a setback vertex blend rounds every edge at its vertex, so all edges are rounded")]
    SharpEdgesUnsupported {
        /// The edges asked to stay sharp.
        edges: Vec<u32>,
    },
    /// A vertex that cannot be blended (its star is invalid for the blend).
    #[error("vertex {vertex} at {position:?}: {message}")]
    Vertex {
        /// The vertex.
        vertex: u32,
        /// Its position.
        position: [f64; 3],
        /// What is wrong, with the solid's edge and face ids.
        message: String,
        /// The blend's own error (its edge and face numbers are local to the vertex star).
        #[source]
        source: BlendError,
    },
    /// An explicit setback below the least feasible one.
    #[error("vertex {vertex}, edge {edge}: setback {setback} is too small; it must exceed {minimum:.6} (where the contact lines of the edge's faces cross)")]
    SetbackTooSmall {
        /// The vertex.
        vertex: u32,
        /// The edge.
        edge: u32,
        /// Given.
        setback: f64,
        /// The least feasible.
        minimum: f64,
    },
    /// An explicit setback that leaves no straight run on its edge.
    #[error("edge {edge} (vertices {} and {}, length {length:.6}): setback {setback} at vertex {vertex} does not fit; the largest that does is {largest:.6}", .vertices[0], .vertices[1])]
    SetbackTooLarge {
        /// The edge.
        edge: u32,
        /// Its ends.
        vertices: [u32; 2],
        /// Its length.
        length: f64,
        /// Where the setback is.
        vertex: u32,
        /// Given.
        setback: f64,
        /// The largest that fits: with the other end at its own value or
        /// least, or, where both ends ask for the same value, at both ends.
        largest: f64,
    },
    /// The least feasible setbacks at both ends of an edge overlap.
    #[error("edge {edge} (vertices {} and {}, length {length:.6}): radius {radius} is too large: even the least setbacks {:.6} and {:.6} leave no straight run; the largest radius that fits is about {largest_radius:.6}", .vertices[0], .vertices[1], .minimum[0], .minimum[1])]
    RadiusTooLargeForEdge {
        /// The edge.
        edge: u32,
        /// Its ends.
        vertices: [u32; 2],
        /// Its length.
        length: f64,
        /// Its radius.
        radius: f64,
        /// The least feasible setbacks at its ends.
        minimum: [f64; 2],
        /// About the largest radius (all radii around the edge scaled alike)
        /// for which the edge fits: an upper bound, its faces may need less.
        largest_radius: f64,
    },
    /// A face whose trimmed boundary crosses itself or turns inside out.
    #[error("face {face}: its radii are too large for it: the trimmed face {how} near {near:?}; {}", scale_hint(.largest_scale))]
    FaceTooSmall {
        /// The face.
        face: u32,
        /// What happens: "crosses itself" or "turns inside out".
        how: String,
        /// A point near the trouble.
        near: [f64; 3],
        /// The largest factor on the radii of the face's vertices that fits, if any.
        largest_scale: Option<f64>,
    },
    /// A one-sided face's spring curve leaves the face.
    #[error("vertex {vertex}: the spring curve on face {face} leaves the face")]
    SpringCurveLeavesFace {
        /// The vertex.
        vertex: u32,
        /// The face.
        face: u32,
    },
}

fn scale_hint(scale: &Option<f64>) -> String {
    match scale {
        Some(s) => format!("radii up to {s:.4} times the current ones fit"),
        None => "no smaller radius fits either (check the explicit setbacks)".into(),
    }
}

/// Something [`round`] changed or decided that the user should know.
#[derive(Clone, Debug, PartialEq)]
pub enum RoundNote {
    /// Default setbacks shrunk to fit their edge.
    SetbackClamped {
        /// The edge.
        edge: u32,
        /// Its ends.
        vertices: [u32; 2],
        /// Its length.
        length: f64,
        /// The setbacks the rule asked for, at `vertices[0]` and `vertices[1]`.
        requested: [f64; 2],
        /// The setbacks used.
        used: [f64; 2],
    },
    /// An S-patch that is not regular (with [`RoundOptions::check_regularity`]):
    /// its tangent planes still agree with its neighbours' along every seam,
    /// but it folds or degenerates (its normal may even turn over at a seam).
    /// Seen at nearly flat edges and sliver faces (random polytopes).
    IrregularPatch {
        /// The vertex.
        vertex: u32,
        /// What the check found.
        regularity: Regularity,
    },
}

impl fmt::Display for RoundNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoundNote::SetbackClamped {
                edge,
                vertices,
                length,
                requested,
                used,
            } => write!(
                f,
                "edge {edge} (vertices {} and {}, length {length:.6}): setbacks {:.6} + {:.6} do not fit, used {:.6} + {:.6}",
                vertices[0], vertices[1], requested[0], requested[1], used[0], used[1]
            ),
            RoundNote::IrregularPatch { vertex, regularity } => write!(
                f,
                "vertex {vertex}: the S-patch is not regular ({} Jacobian flips, smallest Jacobian {:.2e} of the median, smallest weight sum {:.2e})",
                regularity.flips, regularity.min_jacobian, regularity.min_denominator
            ),
        }
    }
}

/// A progress callback: `(done, total)`, called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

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
    let done = AtomicUsize::new(0);
    let blends: Vec<SetbackVertexBlend> = first_error(
        (0..nv as u32)
            .into_par_iter()
            .map(|v| {
                let b = planner.blend(v, &preps[v as usize], &settled, 1.0);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, nv);
                b
            })
            .collect(),
    )?;
    // 4. Faces.
    let bad_face = (0..solid.faces().len() as u32)
        .into_par_iter()
        .find_first(|&f| planner.check_face(f, &|v| &blends[v as usize]).is_err());
    if let Some(f) = bad_face {
        let (how, near) = planner
            .check_face(f, &|v| &blends[v as usize])
            .expect_err("found failing");
        return Err(RoundError::FaceTooSmall {
            face: f,
            how,
            near: near.to_array(),
            largest_scale: planner.largest_scale(f),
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

/// The first error in element order, or all the values.
fn first_error<T>(results: Vec<Result<T, RoundError>>) -> Result<Vec<T>, RoundError> {
    results.into_iter().collect()
}

/// A vertex's configuration before setbacks, with its least setbacks.
struct Prep {
    config: VertexConfig,
    minimum: Vec<f64>,
}

impl Prep {
    /// The largest radius and least feasible setback of the vertex's edges.
    fn vertex_setback(&self) -> f64 {
        self.config
            .edges
            .iter()
            .zip(&self.minimum)
            .map(|(e, &m)| e.radius.max(m))
            .fold(0.0, f64::max)
    }
}

/// An edge's setbacks and run.
struct Settled {
    length: f64,
    setbacks: [f64; 2],
    run: f64,
    /// What the factor rule asked for, when it was clamped.
    requested: Option<[f64; 2]>,
}

/// Concentric rings of samples for [`RoundOptions::check_regularity`].
const REGULARITY_RINGS: usize = 4;

/// The largest mu handed to a piece (short runs): the tangent is then
/// shorter than `mu * setback`, still exactly G1.
const MAX_PIECE_MU: f64 = 0.9;

/// Relative margin above the least setback that clamping keeps.
const FLOOR_MARGIN: f64 = 1e-3;

struct Planner<'a> {
    solid: &'a Solid,
    options: &'a RoundOptions,
    params: ResolvedParams,
    /// Per edge: its index in the ring of `a` and of `b`.
    local: Vec<[usize; 2]>,
}

impl<'a> Planner<'a> {
    fn new(solid: &'a Solid, options: &'a RoundOptions) -> Result<Self, RoundError> {
        let o = options;
        if !(o.radius.is_finite() && o.radius > 0.0) {
            return Err(RoundError::Options(format!(
                "radius {} must be a positive number",
                o.radius
            )));
        }
        match o.setback {
            Setback::Factor(k) if !(k.is_finite() && k > 1.0) => {
                return Err(RoundError::Options(format!(
                    "setback factor {k} must be a number above 1"
                )))
            }
            Setback::Absolute(d) if !(d.is_finite() && d > 0.0) => {
                return Err(RoundError::Options(format!(
                    "setback {d} must be a positive number"
                )))
            }
            _ => {}
        }
        if !(MIN_MU..1.0).contains(&o.mu) {
            return Err(RoundError::Options(format!(
                "mu {} must be in [{MIN_MU}, 1)",
                o.mu
            )));
        }
        if !o.fullness.is_finite() {
            return Err(RoundError::Options("fullness must be finite".into()));
        }
        if !(o.min_run >= 0.0 && o.min_run < 1.0) {
            return Err(RoundError::Options(format!(
                "min_run {} must be in [0, 1)",
                o.min_run
            )));
        }
        if let Some(t) = o.tolerance {
            if !(t.is_finite() && t > 0.0) {
                return Err(RoundError::Options(format!(
                    "tolerance {t} must be a positive number"
                )));
            }
        }
        let params = o.params.resolve(solid)?;
        if !params.sharp.is_empty() {
            return Err(RoundError::SharpEdgesUnsupported {
                edges: params.sharp.clone(),
            });
        }
        let local = solid
            .edges()
            .iter()
            .enumerate()
            .map(|(e, edge)| {
                let at = |v: u32| {
                    solid
                        .ring(v)
                        .edges
                        .iter()
                        .position(|&x| x as usize == e)
                        .expect("an edge is in its ends' rings")
                };
                [at(edge.a), at(edge.b)]
            })
            .collect();
        Ok(Planner {
            solid,
            options,
            params,
            local,
        })
    }

    fn radius(&self, e: u32) -> f64 {
        self.params
            .radius
            .get(&e)
            .copied()
            .unwrap_or(self.options.radius)
    }

    fn mu(&self, e: u32) -> f64 {
        self.params.mu.get(&e).copied().unwrap_or(self.options.mu)
    }

    /// The explicit setback of edge `e` at vertex `v`, if any.
    fn explicit(&self, v: u32, e: u32) -> Option<f64> {
        match self.params.setback.get(&(v, e)) {
            Some(&d) => Some(d),
            None => match self.options.setback {
                Setback::Absolute(d) => Some(d),
                Setback::Factor(_) => None,
            },
        }
    }

    fn vertex_error(&self, v: u32, source: BlendError) -> RoundError {
        let ring = self.solid.ring(v);
        let (edges, faces) = (&ring.edges, &ring.faces);
        let message = match &source {
            BlendError::Config(c) => describe_config_error(c, edges, faces),
            // Local edge numbers to the solid's.
            BlendError::UnequalSetbacks { a, b, .. } => {
                let id = |k: &usize| edges.get(*k).copied().unwrap_or(u32::MAX);
                source.to_string().replacen(
                    &format!("edges {a} and {b}"),
                    &format!("edges {} and {}", id(a), id(b)),
                    1,
                )
            }
            other => other.to_string(),
        };
        RoundError::Vertex {
            vertex: v,
            position: self.solid.vertices()[v as usize].to_array(),
            message,
            source,
        }
    }

    /// Vertex `v`'s configuration with radii times `scale` (setbacks to come).
    fn prep(&self, v: u32, scale: f64) -> Result<Prep, RoundError> {
        let star = self.solid.vertex_star(v);
        let edges: Vec<EdgeSpec> = star
            .edges
            .iter()
            .map(|e| EdgeSpec {
                direction: e.direction,
                radius: self.radius(e.edge) * scale,
                setback: 1.0,
                mu: self.mu(e.edge),
                run: 1.0,
            })
            .collect();
        let mean_radius = edges.iter().map(|e| e.radius).sum::<f64>() / edges.len() as f64;
        let config = VertexConfig {
            vertex: star.position,
            edges,
            faces: star
                .faces
                .iter()
                .map(|f| FaceSpec {
                    normal: self.solid.faces()[f.face as usize].normal,
                    sides: FaceSides::Auto,
                })
                .collect(),
            fullness: self.options.fullness * mean_radius,
            scale_mu: true,
        };
        let minimum = config
            .minimum_setbacks()
            .map_err(|c| self.vertex_error(v, BlendError::Config(c)))?;
        Ok(Prep { config, minimum })
    }

    /// The setbacks of edge `e` from its ends' preps (radii times `scale`).
    fn settle(&self, e: u32, preps: &[Prep], scale: f64) -> Result<Settled, RoundError> {
        self.settle_with(e, &|v| &preps[v as usize], scale)
    }

    fn settle_with<'p>(
        &self,
        e: u32,
        prep_of: &dyn Fn(u32) -> &'p Prep,
        scale: f64,
    ) -> Result<Settled, RoundError> {
        let edge = self.solid.edges()[e as usize];
        let ends = [edge.a, edge.b];
        let p = self.solid.vertices();
        let length = (p[edge.b as usize] - p[edge.a as usize]).length();
        let room = length * (1.0 - self.options.min_run);
        let radius = self.radius(e) * scale;
        let minimum = [0, 1].map(|i| prep_of(ends[i]).minimum[self.local[e as usize][i]]);
        let floor = minimum.map(|m| (m * (1.0 + FLOOR_MARGIN)).max(1e-3 * radius));
        let explicit = [0, 1].map(|i| self.explicit(ends[i], e));
        let factor = match self.options.setback {
            Setback::Factor(k) => k,
            Setback::Absolute(_) => DEFAULT_SETBACK_FACTOR,
        };
        for i in 0..2 {
            if let Some(d) = explicit[i] {
                if d <= minimum[i] * (1.0 + 1e-9) {
                    return Err(RoundError::SetbackTooSmall {
                        vertex: ends[i],
                        edge: e,
                        setback: d,
                        minimum: minimum[i],
                    });
                }
            }
        }
        // One default setback per vertex end: the factor times the largest
        // radius and least setback around the vertex. Setbacks that differ
        // between neighbouring edges make many-sided S-patches fold.
        let want = [0, 1]
            .map(|i| explicit[i].unwrap_or(factor * prep_of(ends[i]).vertex_setback().max(radius)));
        let done = |setbacks: [f64; 2], requested: Option<[f64; 2]>| {
            Ok(Settled {
                length,
                setbacks,
                run: (length - setbacks[0] - setbacks[1]) / 2.0,
                requested,
            })
        };
        if want[0] + want[1] <= room && room > 0.0 {
            return done(want, None);
        }
        let too_large = |i: usize, largest: f64| RoundError::SetbackTooLarge {
            edge: e,
            vertices: ends,
            length,
            vertex: ends[i],
            setback: want[i],
            largest,
        };
        match explicit {
            [None, None] => {
                if floor[0] + floor[1] > room {
                    // The least setbacks grow linearly with the radii.
                    let least = match minimum[0] + minimum[1] {
                        m if m > 0.0 => m * (1.0 + FLOOR_MARGIN),
                        _ => floor[0] + floor[1],
                    };
                    return Err(RoundError::RadiusTooLargeForEdge {
                        edge: e,
                        vertices: ends,
                        length,
                        radius,
                        minimum,
                        largest_radius: radius * room / least,
                    });
                }
                let s = room / (want[0] + want[1]);
                let mut d = want.map(|w| w * s);
                if d[0] < floor[0] {
                    d = [floor[0], room - floor[0]];
                } else if d[1] < floor[1] {
                    d = [room - floor[1], floor[1]];
                }
                done(d, Some(want))
            }
            [Some(x), None] if room - x >= floor[1] => done([x, room - x], Some(want)),
            [None, Some(y)] if room - y >= floor[0] => done([room - y, y], Some(want)),
            [Some(_), None] => Err(too_large(0, room - floor[1])),
            [None, Some(_)] => Err(too_large(1, room - floor[0])),
            // The same value at both ends (one setback for every edge): the
            // largest that fits both; else the largest with the other end kept.
            [Some(x), Some(y)] if x == y => Err(too_large(0, room / 2.0)),
            [Some(_), Some(y)] => Err(too_large(0, room - y)),
        }
    }

    /// Vertex `v`'s blend with the settled setbacks.
    fn blend(
        &self,
        v: u32,
        prep: &Prep,
        settled: &[Settled],
        _scale: f64,
    ) -> Result<SetbackVertexBlend, RoundError> {
        self.blend_with(v, prep, &|e| &settled[e as usize])
    }

    fn blend_with<'s>(
        &self,
        v: u32,
        prep: &Prep,
        settled_of: &dyn Fn(u32) -> &'s Settled,
    ) -> Result<SetbackVertexBlend, RoundError> {
        let mut config = prep.config.clone();
        for (k, &e) in self.solid.ring(v).edges.iter().enumerate() {
            let s = settled_of(e);
            let end = usize::from(self.solid.edges()[e as usize].a != v);
            let d = s.setbacks[end];
            config.edges[k].setback = d;
            config.edges[k].run = s.run;
            // The S-patch sees only row 1 of the piece, `mu * run` beyond the
            // setback: keep that at `mu * setback` (the catalog's run =
            // setback convention), whatever the run.
            config.edges[k].mu = (prep.config.edges[k].mu * d / s.run).min(MAX_PIECE_MU);
        }
        let blend = SetbackVertexBlend::new(&config).map_err(|b| self.vertex_error(v, b))?;
        let faces = &self.solid.ring(v).faces;
        for (k, &f) in faces.iter().enumerate() {
            if !blend.spring_curve_inside(k) {
                return Err(RoundError::SpringCurveLeavesFace { vertex: v, face: f });
            }
        }
        Ok(blend)
    }

    /// Checks face `f`'s trimmed boundary: `Err((how, near))` if it crosses
    /// itself or a loop turns inside out.
    fn check_face<'b>(
        &self,
        f: u32,
        blend_of: &dyn Fn(u32) -> &'b SetbackVertexBlend,
    ) -> Result<(), (String, DVec3)> {
        let loops = face_walk(self.solid, f, &|v| blend_of(v).plan());
        let face = &self.solid.faces()[f as usize];
        let piece = |e: u32, v: u32| -> &'b EdgeBlend {
            let edge = self.solid.edges()[e as usize];
            let end = usize::from(edge.a != v);
            &blend_of(v).edge_blends()[self.local[e as usize][end]]
        };
        let polylines: Vec<Vec<DVec3>> = loops
            .iter()
            .map(|lp| boundary_polyline(lp, &piece, &|v| blend_of(v), 8))
            .collect();
        check_loops(face.normal, &polylines)
    }

    /// The largest factor on all radii (with default setbacks scaling along)
    /// for which face `f` fits, by bisection; `None` if none does.
    fn largest_scale(&self, f: u32) -> Option<f64> {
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

/// The ConfigError's message with the solid's edge and face ids.
fn describe_config_error(c: &ConfigError, edges: &[u32], faces: &[u32]) -> String {
    let e = |k: &usize| edges.get(*k).copied().unwrap_or(u32::MAX);
    let f = |k: &usize| faces.get(*k).copied().unwrap_or(u32::MAX);
    match c {
        ConfigError::ParallelEdges { a, b } => {
            format!("edges {} and {} are parallel", e(a), e(b))
        }
        ConfigError::NotPlanar { face, edge, angle } => format!(
            "face {} is not planar: its normal is off edge {} by {angle:.3e} rad",
            f(face),
            e(edge)
        ),
        ConfigError::CoplanarFaces {
            edge,
            before,
            after,
            ..
        } => format!(
            "edge {} is flat: faces {} and {} are coplanar",
            e(edge),
            f(before),
            f(after)
        ),
        ConfigError::BadRadius { edge, radius } => {
            format!("edge {}: radius {radius} must be positive", e(edge))
        }
        ConfigError::SetbackTooSmall {
            edge,
            face,
            setback,
            minimum,
        } => format!(
            "edge {}: setback {setback} is too small; it must exceed {minimum:.6} (where the contact lines of face {} cross)",
            e(edge),
            f(face)
        ),
        ConfigError::BadParameter { edge, what } => format!("edge {}: {what}", e(edge)),
        ConfigError::TooSharp {
            edge,
            angle_deg,
            minimum_deg,
        } => format!(
            "edge {}: the faces meet at {angle_deg:.3} degrees, too sharp to blend (the least is {minimum_deg} degrees)",
            e(edge)
        ),
        ConfigError::OutOfRange {
            edge: Some(k),
            what,
            value,
        } => format!(
            "edge {} {what} is {value:e}: lengths and coordinates from {:e} to {:e} are supported",
            e(k),
            setback_blend::config::MIN_LENGTH,
            setback_blend::config::MAX_LENGTH
        ),
        ConfigError::TooManyEdges(n) => format!(
            "{n} edges meet here, too many to blend (at most {})",
            setback_blend::config::MAX_EDGES
        ),
        other => format!("{other} (star edges {edges:?}, faces {faces:?})"),
    }
}

/// Face `f`'s boundary loops as pieces, in loop order (see [`BoundaryPiece`]).
fn face_walk<'b>(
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
fn boundary_polyline<'b>(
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

/// Whether the closed segments `ab` and `cd` share a point (touching and
/// collinear overlap count), orientation values within `eps` being zero.
fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2, eps: f64) -> bool {
    if a.x.max(b.x) < c.x.min(d.x)
        || c.x.max(d.x) < a.x.min(b.x)
        || a.y.max(b.y) < c.y.min(d.y)
        || c.y.max(d.y) < a.y.min(b.y)
    {
        return false;
    }
    let sign = |x: f64| {
        if x > eps {
            1
        } else if x < -eps {
            -1
        } else {
            0
        }
    };
    let o1 = sign((b - a).perp_dot(c - a));
    let o2 = sign((b - a).perp_dot(d - a));
    let o3 = sign((d - c).perp_dot(a - c));
    let o4 = sign((d - c).perp_dot(b - c));
    // On the segment pq, given collinear: within its extent.
    let within = |p: DVec2, q: DVec2, x: DVec2| (x - p).dot(x - q) <= eps;
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0) {
        return true;
    }
    (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}

/// Checks loops of points in the plane with normal `normal`: the first
/// counter-clockwise about the normal, the rest clockwise, no two segments
/// crossing.
fn check_loops(normal: DVec3, loops: &[Vec<DVec3>]) -> Result<(), (String, DVec3)> {
    let e1 = normal.any_orthonormal_vector();
    let e2 = normal.cross(e1);
    let origin = loops
        .first()
        .and_then(|l| l.first())
        .copied()
        .unwrap_or(DVec3::ZERO);
    let to2 = |p: DVec3| DVec2::new((p - origin).dot(e1), (p - origin).dot(e2));
    let flat: Vec<Vec<DVec2>> = loops
        .iter()
        .map(|l| l.iter().map(|&p| to2(p)).collect())
        .collect();
    let back = |q: DVec2| origin + e1 * q.x + e2 * q.y;
    let mut size: f64 = 0.0;
    for (i, l) in flat.iter().enumerate() {
        let area: f64 = (0..l.len())
            .map(|k| l[k].perp_dot(l[(k + 1) % l.len()]))
            .sum::<f64>()
            / 2.0;
        if (i == 0) != (area > 0.0) {
            return Err(("turns inside out".into(), back(l[0])));
        }
        for q in l {
            size = size.max(q.abs().max_element());
        }
    }
    // Segments as (min x, loop, index), swept in x.
    struct Seg {
        a: DVec2,
        b: DVec2,
        lp: usize,
        k: usize,
    }
    let mut segs: Vec<Seg> = Vec::new();
    for (lp, l) in flat.iter().enumerate() {
        for k in 0..l.len() {
            segs.push(Seg {
                a: l[k],
                b: l[(k + 1) % l.len()],
                lp,
                k,
            });
        }
    }
    segs.sort_by(|s, t| s.a.x.min(s.b.x).total_cmp(&t.a.x.min(t.b.x)));
    let eps = 1e-12 * size * size;
    for i in 0..segs.len() {
        let s = &segs[i];
        let xmax = s.a.x.max(s.b.x);
        for t in segs[i + 1..].iter() {
            if t.a.x.min(t.b.x) > xmax + 1e-12 * size {
                break;
            }
            let consecutive = s.lp == t.lp && {
                let n = flat[s.lp].len();
                (s.k + 1) % n == t.k || (t.k + 1) % n == s.k
            };
            let hit = if consecutive {
                // Sharing an end: only a fold back along the same line is wrong.
                let (p, q, r) = if (s.k + 1) % flat[s.lp].len() == t.k {
                    (s.a, s.b, t.b)
                } else {
                    (t.a, t.b, s.b)
                };
                (q - p).perp_dot(r - p).abs() <= eps && (r - q).dot(p - q) > 0.0
            } else {
                segments_meet(s.a, s.b, t.a, t.b, eps)
            };
            if hit {
                return Err(("crosses itself".into(), back(s.a)));
            }
        }
    }
    Ok(())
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
    pub fn to_document(&self) -> GeometryDocument {
        let mut doc = GeometryDocument::new();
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
            let loops: Vec<serde_json::Value> = self
                .face_boundary(f as u32)
                .iter()
                .map(|lp| {
                    let items: Vec<serde_json::Value> = lp
                        .iter()
                        .flat_map(|p| match p {
                            BoundaryPiece::Contact { edge, from, to } => {
                                let a = affine(self.edge_piece(*edge, *from).control[0][0]).0;
                                let b = affine(self.edge_piece(*edge, *to).control[2][0]).0;
                                vec![serde_json::json!({ "line": [a.to_array(), b.to_array()] })]
                            }
                            BoundaryPiece::Spring { vertex, sides } => sides
                                .iter()
                                .map(|s| {
                                    serde_json::json!({
                                        "patch": vid(*vertex), "side": s + 1, "reversed": true
                                    })
                                })
                                .collect(),
                        })
                        .collect();
                    serde_json::Value::Array(items)
                })
                .collect();
            doc.patches.push(PatchRecord {
                id: fid(f as u32),
                geometry: PatchGeometry::Plane {
                    origin: origin.to_array(),
                    normal: face.normal.to_array(),
                    boundary: Some(serde_json::Value::Array(loops)),
                },
            });
        }
        for (v, rv) in self.vertices.iter().enumerate() {
            let v = v as u32;
            let blend = &rv.blend;
            for (s, side) in blend.plan().sides.iter().enumerate() {
                match *side {
                    Side::Edge(k) => doc.push_seam(
                        SeamEnd::side(&vid(v), s),
                        SeamEnd::boundary(&eid(rv.edges[k], v), "v0"),
                        true,
                        Continuity::G1,
                    ),
                    Side::Face { face, .. } => doc.push_seam(
                        SeamEnd::side(&vid(v), s),
                        SeamEnd::plane(&fid(rv.faces[face])),
                        false,
                        Continuity::G1,
                    ),
                }
            }
            let me = rv.edges.len();
            for (k, &e) in rv.edges.iter().enumerate() {
                // u = 0 on the face after the edge, u = 1 on the face before.
                let (after, before) = (rv.faces[k], rv.faces[(k + me - 1) % me]);
                for (b, f) in [("u0", after), ("u1", before)] {
                    doc.push_seam(
                        SeamEnd::boundary(&eid(e, v), b),
                        SeamEnd::plane(&fid(f)),
                        false,
                        Continuity::G1,
                    );
                }
            }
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
