//! The recipes of the construction: which tangent lengths, face-side rule
//! and spring reach build the control net, in the order they are tried.
//!
//! [`RECIPES`] starts with the paper's rules (with the tangent scale and
//! the spring reach that every vertex gets, see [`crate::tangents`]); the
//! vertex blend is built by the first recipe whose patch passes the
//! regularity check, so a vertex that an earlier recipe blends is never
//! changed by a later one. Every recipe keeps every seam exactly G1: they
//! move only points that G1 leaves free. `docs/construction.md` tells which
//! named test needs each one.

use crate::config::VertexConfig;

/// How long the edge sides' cross-boundary tangents are, against the
/// tangent scale `tangent_scale(m)` of the paper's rules.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentRule {
    /// The full scale.
    Full,
    /// Eased where neighbouring setbacks differ: `tangent_scale(m)^(1 -
    /// tangent_easing(spread))`, the spread the larger of the edge's with
    /// either neighbour. Tiny tangents next to unequal setbacks make the
    /// spring curves hook and the patch fold along the face sides.
    EasedAtUnequal,
    /// Every edge eased by the same amount: `tangent_scale(m)^(1 - easing)`.
    EveryEdge(f64),
}

/// Where the inner points of a face side's `B_s` are put before they are
/// projected onto the face plane (Theorem 1 leaves them free in the plane).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceSideRule {
    /// The paper's eq. 32: the index-weighted centroid of the net's corners.
    Centroid,
    /// Eq. 32 with every corner but the face side's two ends replaced by
    /// the fullness point: the face side heads for the patch centre that
    /// the free points (eq. 34) hold, instead of for corners across the
    /// domain. With many sides the projected far corners pull the second
    /// row far into the face, `|J|` at the side grows far beyond its value
    /// just inside, and the patch folds in a thin strip along the side
    /// (`folded_mixed_apex_blends_toward_centre`). Where both are regular
    /// the centroid spreads the mean curvature less (`BlendReport`'s
    /// fairness figure), hence the order.
    TowardCentre,
}

/// How far the end tangents of a convex face's spring curve reach when
/// the face's two setbacks differ (see [`crate::tangents`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpringReach {
    /// Each tangent point goes [`crate::tangents::SPRING_REACH`] of its own
    /// corner's way to the contact-line crossing.
    OwnWay,
    /// Both tangent points end level, as far from the crossing as the
    /// nearer corner's does under [`SpringReach::OwnWay`]: the farther
    /// corner's tangent is longer. In a narrow face with setbacks far
    /// apart the spring curve from the nearer corner otherwise turns back
    /// within the face's width, and along the turn the patch folds over at
    /// its side (`eight_edge_convex_apex_with_tight_setbacks_blends`).
    /// Placed after the eased tangents of every edge: before them it
    /// refuses an 18-edge star apex that they blend
    /// (`eighteen_edge_star_apex_with_a_ridge_blends`). It changes nothing where no face's
    /// setbacks differ, so it is tried only where one does.
    Level,
}

/// One way to build the control net.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recipe {
    /// The cross-boundary tangents' lengths.
    pub tangents: TangentRule,
    /// The face sides' inner points.
    pub face_sides: FaceSideRule,
    /// The spring curves' end tangents.
    pub spring_reach: SpringReach,
}

impl Recipe {
    /// The paper's rules, with the full tangent scale and each spring
    /// tangent reaching its own way: [`RECIPES`]`[0]`.
    pub const PAPER: Recipe = Recipe {
        tangents: TangentRule::Full,
        face_sides: FaceSideRule::Centroid,
        spring_reach: SpringReach::OwnWay,
    };

    const fn toward_centre(tangents: TangentRule) -> Recipe {
        Recipe {
            tangents,
            face_sides: FaceSideRule::TowardCentre,
            spring_reach: SpringReach::OwnWay,
        }
    }
}

/// The recipes in the order they are tried; the first is the paper's.
/// What each changes and the test that needs it: `docs/construction.md`.
pub const RECIPES: [Recipe; 9] = [
    Recipe::PAPER,
    Recipe {
        tangents: TangentRule::EasedAtUnequal,
        face_sides: FaceSideRule::Centroid,
        spring_reach: SpringReach::OwnWay,
    },
    Recipe::toward_centre(TangentRule::Full),
    Recipe::toward_centre(TangentRule::EasedAtUnequal),
    Recipe::toward_centre(TangentRule::EveryEdge(0.4)),
    Recipe {
        tangents: TangentRule::Full,
        face_sides: FaceSideRule::Centroid,
        spring_reach: SpringReach::Level,
    },
    Recipe::toward_centre(TangentRule::EveryEdge(0.3)),
    Recipe::toward_centre(TangentRule::EveryEdge(0.35)),
    Recipe::toward_centre(TangentRule::EveryEdge(0.1)),
];

/// How much of the tangent scale an edge is spared when its setback and a
/// neighbour's differ by `spread` (0.2 for 20%): its tangent is scaled by
/// `tangent_scale(m)^(1 - easing)`, the easing growing linearly to 0.4 at
/// 20% apart; equal setbacks keep the full scale. Eased everywhere, an 8-
/// and a 9-edge mixed apex that blend with the full scale fold, hence only
/// where setbacks differ. How many random apexes with setbacks up to 50%
/// apart blend: `SPREAD=0.5 NMAX=24 cargo run --release -p setback-blend
/// --example random_sweep 100`.
pub fn tangent_easing(spread: f64) -> f64 {
    0.4 * (spread / 0.2).clamp(0.0, 1.0)
}

/// How much the setbacks of edges `k` and `k + 1` differ: the larger over
/// the smaller, less 1.
pub(crate) fn setback_spread(config: &VertexConfig, k: usize) -> f64 {
    let me = config.edges.len();
    let (x, y) = (config.edges[k].setback, config.edges[(k + 1) % me].setback);
    x.max(y) / x.min(y) - 1.0
}
