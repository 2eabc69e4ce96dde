//! What [`round`](super::round) takes and what it reports: [`RoundOptions`]
//! with its [`Setback`] rule, [`RoundError`] (with the solid's element ids)
//! and [`RoundNote`].

use crate::round_params::{Params, ParamsError};
use setback_blend::{BlendError, ConfigError, Regularity};
use std::fmt;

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

/// Edges bending by less than this many degrees count as facets of a
/// tessellated curved surface ([`RoundError::TessellatedSurface`]).
pub const TESSELLATION_BEND_DEG: f64 = 10.0;

/// With an edge too flat to blend, at least this many gently bending edges
/// make the model a tessellated surface; fewer leave the flat edge's own
/// message.
pub const TESSELLATION_MIN_EDGES: usize = 8;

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
    /// A face whose trimmed region (the face minus its edge-blend strips and
    /// vertex-blend regions) is not a valid region: two blends on it overlap
    /// or one overruns it.
    #[error("face {face}: its radii are too large for it: the trimmed face {how} near {near:?}, where the blends of edges {} and {} meet; {}", .edges[0], .edges[1], scale_hint(.largest_scale, .largest_radius))]
    FaceTooSmall {
        /// The face.
        face: u32,
        /// What happens: "crosses itself", "turns inside out", "leaves the
        /// face", "has a hole outside its outer boundary" or "has holes
        /// inside each other".
        how: String,
        /// The two edges whose blends meet or overrun (the same edge where
        /// one blend overruns the face by itself).
        edges: [u32; 2],
        /// A point near the trouble.
        near: [f64; 3],
        /// The largest factor on the radii of the face's vertices that fits, if any.
        largest_scale: Option<f64>,
        /// That factor times the largest radius at the face's vertices.
        largest_radius: Option<f64>,
    },
    /// Some edge is too flat to blend, and many edges bend only a little:
    /// the model is a tessellated curved surface, not a polyhedron.
    #[error("{gentle} of {total} edges bend by less than {bend_deg} degrees and {flat} by less than {min_bend:e} rad, too little to blend (the flattest, edge {edge} near {near:?}, by {flattest:.2e} rad): the model looks like a tessellated curved surface; setback rounds polyhedra, whose edges are meant as edges")]
    TessellatedSurface {
        /// Edges bending less than `bend_deg`.
        gentle: usize,
        /// All edges.
        total: usize,
        /// The bend counted as gentle, in degrees ([`TESSELLATION_BEND_DEG`]).
        bend_deg: f64,
        /// Edges bending less than `min_bend`.
        flat: usize,
        /// The least bend that can be blended, in radians (the blend's `MIN_BEND`).
        min_bend: f64,
        /// The flattest edge.
        edge: u32,
        /// Its middle.
        near: [f64; 3],
        /// Its bend, in radians.
        flattest: f64,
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

fn scale_hint(scale: &Option<f64>, radius: &Option<f64>) -> String {
    match (scale, radius) {
        (Some(s), Some(r)) => format!(
            "radii up to {s:.4} times the current ones fit (the largest radius that fits is about {r:.6})"
        ),
        (Some(s), None) => format!("radii up to {s:.4} times the current ones fit"),
        (None, _) => "no smaller radius fits either (check the explicit setbacks)".into(),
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

/// The blend error's message with the solid's edge and face ids (`edges`
/// and `faces` are the vertex's ring): the error is rebuilt with those ids
/// and written by its own `Display`.
pub(super) fn describe_blend_error(source: &BlendError, edges: &[u32], faces: &[u32]) -> String {
    let e = |k: usize| edges.get(k).map_or(usize::MAX, |&id| id as usize);
    let f = |k: usize| faces.get(k).map_or(usize::MAX, |&id| id as usize);
    match *source {
        BlendError::Config(ref c) => describe_config_error(c, edges, faces),
        BlendError::UnequalSetbacks {
            a,
            b,
            spread_percent,
            limit_percent,
            edges: count,
        } => BlendError::UnequalSetbacks {
            a: e(a),
            b: e(b),
            spread_percent,
            limit_percent,
            edges: count,
        }
        .to_string(),
        BlendError::SpringCurveLeavesFace { face } => {
            BlendError::SpringCurveLeavesFace { face: f(face) }.to_string()
        }
        BlendError::TwoSidesOnConvexFace { face, angle_deg } => BlendError::TwoSidesOnConvexFace {
            face: f(face),
            angle_deg,
        }
        .to_string(),
        ref other => other.to_string(),
    }
}

/// The faces (numbered in the vertex star) that `source`'s message names,
/// in its order.
pub(crate) fn blend_error_faces(source: &BlendError) -> Vec<usize> {
    match *source {
        BlendError::Config(ConfigError::NotPlanar { face, .. })
        | BlendError::Config(ConfigError::SetbackTooSmall { face, .. })
        | BlendError::SpringCurveLeavesFace { face }
        | BlendError::TwoSidesOnConvexFace { face, .. } => vec![face],
        BlendError::Config(ConfigError::CoplanarFaces { before, after, .. }) => {
            vec![before, after]
        }
        _ => Vec::new(),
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
