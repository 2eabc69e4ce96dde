//! Why a model cannot be written as STEP.

/// A refusal: what and where, in the model's own numbering.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A vertex blend's exact pieces are of higher degree than the cap.
    #[error("vertex {vertex}: its {sides}-sided S-patch of depth {depth} converts exactly to pieces of degree {degree} = {depth} x ({sides} - 2), above the STEP degree cap {cap} (--step-max-degree); approximation within the cap is not implemented")]
    DegreeAboveCap {
        /// The solid's vertex (0-based).
        vertex: usize,
        /// Sides m of its S-patch.
        sides: usize,
        /// Depth n.
        depth: usize,
        /// n (m - 2).
        degree: usize,
        /// The cap.
        cap: usize,
    },
    /// A converted piece has a Bernstein weight that is not positive.
    #[error("vertex {vertex}: piece {piece} of its S-patch has a Bernstein weight {weight:e}, not positive")]
    NonPositiveWeight {
        /// The solid's vertex.
        vertex: usize,
        /// The piece (domain corner).
        piece: usize,
        /// The smallest weight.
        weight: f64,
    },
    /// A piece of geometry could not be built.
    #[error("{0}")]
    Geometry(String),
    /// The faces do not close up: an edge used other than once in each direction.
    #[error("the shell is not closed and consistently oriented: the edge from {from:?} to {to:?} is used {forward} times forwards and {backward} times backwards")]
    BadEdgeUse {
        /// One end.
        from: [f64; 3],
        /// The other end.
        to: [f64; 3],
        /// Uses from `from` to `to`.
        forward: usize,
        /// Uses from `to` to `from`.
        backward: usize,
    },
    /// An edge starts and ends at the same point.
    #[error("a boundary curve from {0:?} closes on itself")]
    ClosedCurve([f64; 3]),
}
