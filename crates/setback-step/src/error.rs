//! Why a model cannot be written as STEP.

/// A refusal: what and where, in the model's own numbering.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A vertex blend's exact pieces are of higher degree than the cap,
    /// and their fit within it is further off than allowed.
    #[error("vertex {vertex}: its exact pieces are of degree {degree}, above the STEP degree cap {cap} (--step-max-degree), and their fit within it is {deviation:.1e} off, more than the {allowed:.1e} allowed (--step-tolerance x model size)")]
    FitTooCoarse {
        /// The solid's vertex (0-based).
        vertex: usize,
        /// n (m - 2).
        degree: usize,
        /// The cap.
        cap: usize,
        /// The fit's measured largest distance.
        deviation: f64,
        /// The tolerance.
        allowed: f64,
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
