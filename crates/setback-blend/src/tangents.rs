//! The lengths of the cross-boundary tangents, in one place.
//!
//! The C1 rule (eq. 28) copies each edge blend's second row into the
//! S-patch, so the tangent across an edge side is as long as the edge
//! blend's: `mu * run` for an edge of straight run `run`. Its `mu` is
//! set by a chain of factors, each with its reason:
//!
//! 1. **mu** of the edge (the paper's `mu = 1/3`, [`crate::EdgeSpec::mu`]).
//! 2. **The domain scale** [`tangent_scale`]`(m) = tan(pi/m) tan(2 pi/m)`
//!    (with `scale_mu`, the default): the C1 rule extrapolates the edge
//!    blend's second row by the barycentric coordinates of far domain
//!    corners, which grow with `m`; the scale is the height of the C1
//!    triangle `(p_s, p_{s+1}, o_s)` over the apothem, 1 for the hexagon,
//!    so it keeps the paper's mu at `m = 6` and stops the fold at many
//!    edges (`catalog`'s `pyramid12` and up).
//! 3. **The overshoot shrink**: `0.7^k` on both edges of a convex face
//!    whose spring curve leaves the face, `k` the times it did so while
//!    the sides were planned (stage 1 of [`crate::vertex`]).
//! 4. **The easing** of the recipe ([`crate::recipe::TangentRule`]):
//!    `tangent_scale(m)^-easing`, which spares an edge part of the scale.
//!
//! `mu` is the product, clamped to `(0, 1)` ([`effective_mu`]). Last,
//! 5. **the spring reach** (`reach_spring_tangents`): on a convex face
//!    whose two setbacks differ, the end tangents of the spring curve
//!    are lengthened along the edges, which the C1 rule's tangent of step
//!    1-4 does not do: at many edges it is tiny beside the spring curve,
//!    and the spring curve, which must dip towards the crossing
//!    to arrive at the nearer end, hooks there (`random_vertices`' property
//!    tests, setbacks up to 20% apart).
//!
//! Any tangent length keeps every seam exactly G1.

use crate::config::FaceFrame;
use crate::net::{NetBuilder, NetInput, Rule};
use crate::plan::{FacePart, Side};
use crate::recipe::{setback_spread, tangent_easing, SpringReach, TangentRule};
use crate::VertexConfig;
use glam::DVec3;
use setback_spatch::{affine, homogeneous};
use std::f64::consts::PI;

/// The scale for the cross-boundary tangent on an m-sided domain:
/// height of the C1 triangle over the apothem, `tan(pi/m) tan(2 pi/m)`.
pub fn tangent_scale(m: usize) -> f64 {
    let a = PI / m as f64;
    a.tan() * (2.0 * a).tan()
}

/// The mu of every edge from the factors of steps 3 and 4 (`factors[k]`,
/// the overshoot shrink times the easing): `mu * scale * factor`, clamped
/// to `[1e-6, 1 - 1e-6]`.
pub fn effective_mu(config: &VertexConfig, m: usize, factors: &[f64]) -> Vec<f64> {
    let scale = if config.scale_mu {
        tangent_scale(m)
    } else {
        1.0
    };
    config
        .edges
        .iter()
        .zip(factors)
        .map(|(e, f)| (e.mu * scale * f).clamp(1e-6, 1.0 - 1e-6))
        .collect()
}

/// The per-edge factors on mu that a tangent rule sets (step 4): 1 where the
/// tangents are not scaled, and with `config.scale_mu` off.
pub fn tangent_factors(rule: TangentRule, config: &VertexConfig, m: usize) -> Vec<f64> {
    let me = config.edges.len();
    let scale = if config.scale_mu {
        tangent_scale(m)
    } else {
        1.0
    };
    (0..me)
        .map(|k| {
            let easing = match rule {
                TangentRule::Full => 0.0,
                TangentRule::EasedAtUnequal => tangent_easing(
                    setback_spread(config, (k + me - 1) % me).max(setback_spread(config, k)),
                ),
                TangentRule::EveryEdge(easing) => easing,
            };
            scale.powf(-easing)
        })
        .collect()
}

/// How far a convex face's spring curve leaves each corner at least: this
/// fraction of the way to the contact-line crossing.
pub const SPRING_REACH: f64 = 0.4;
/// How much further the corner's twist point moves, in units of the
/// tangent point's move: moving the tangent point alone folds more; the
/// twist must follow, by 2.5 to 3 times.
const TWIST_FOLLOW: f64 = 3.0;
/// The relative difference of a face's two setbacks at which its spring
/// tangents reach [`SPRING_REACH`]; below, in proportion.
const FULL_STAGGER: f64 = 0.05;

/// Step 5 on every convex one-sided face whose setbacks differ, only as far
/// as they differ (equal setbacks keep the paper's tangents: lengthened
/// there, they made a convex hull's vertex blend dent, mean curvature
/// -0.4 / r), and only where the edge blends' own tangents are well above
/// the rounding of the coordinates (a point moved next to a tangent that
/// short would not agree with the edge blend's rounding: a run of 1e-9
/// gave 2.8e-7 rad).
pub(crate) fn reach_spring_curves(b: &mut NetBuilder, input: &NetInput, reach: SpringReach) {
    let config = input.config;
    let me = config.edges.len();
    let scale = config.size().max(config.coordinate_scale());
    let sound = |k: usize| input.effective_mu[k] * config.edges[k].run > 1e-6 * scale;
    for (s, side) in input.plan.sides.iter().enumerate() {
        let Side::Face {
            face,
            part: FacePart::Whole,
        } = *side
        else {
            continue;
        };
        let next = (face + 1) % me;
        let (da, db) = (config.edges[face].setback, config.edges[next].setback);
        let stagger = ((da - db).abs() / da.min(db) / FULL_STAGGER).min(1.0);
        if sound(face) && sound(next) && stagger > 0.0 {
            let along = [input.edge_frames[face].t, input.edge_frames[next].t];
            let face = &input.face_frames[face];
            reach_spring_tangents(b, face, along, stagger, reach, s);
        }
    }
}

/// Lengthens the end tangents of the spring curve of one-sided face side
/// `s` (convex corner) towards [`SPRING_REACH`] of the way from each corner
/// to the contact-line crossing, by the fraction `stagger` (the face's two
/// setbacks' relative difference over [`FULL_STAGGER`], at most 1), moving
/// each corner's twist point (`e_{s-1} + e_s + e_{s+1}`, resp.
/// `e_s + e_{s+1} + e_{s+2}`) [`TWIST_FOLLOW`] times as far. The points are
/// replaced in the builder with [`Rule::SpringTangent`].
///
/// Why it is exact: both points lie within distance 1 of the neighbouring
/// edge side and move along that edge's direction, which lies in every
/// tangent plane of the edge blend (a cylinder about a parallel axis) and
/// in both face planes; the S-patch's derivatives across the edge side
/// change only along that direction, so G1 with the edge blend and the
/// faces holds as before (Theorem 1's sets stay on their planes).
fn reach_spring_tangents(
    b: &mut NetBuilder,
    face: &FaceFrame,
    along: [DVec3; 2],
    stagger: f64,
    reach: SpringReach,
    s: usize,
) {
    let Some(crossing) = face.crossing else {
        return;
    };
    if face.angle >= PI {
        return;
    }
    let m = b.sides();
    let ends = [
        (
            along[0],
            s,
            b.rank(&[(s, 2), (s + 1, 1)]),
            b.rank(&[(s + m - 1, 1), (s, 1), (s + 1, 1)]),
        ),
        (
            along[1],
            s + 1,
            b.rank(&[(s, 1), (s + 1, 2)]),
            b.rank(&[(s, 1), (s + 1, 1), (s + 2, 1)]),
        ),
    ];
    // Each corner's way to the crossing, along its edge (negative along t:
    // the crossing is nearer the vertex).
    let corners = ends.map(|(_, corner, _, _)| affine(b.get(b.rank(&[(corner, 3)]))).0);
    let ways = [0, 1].map(|e| (crossing - corners[e]).dot(ends[e].0));
    let nearer = ways[0].abs().min(ways[1].abs());
    for (((t, _, tangent, twist), c), way) in ends.into_iter().zip(corners).zip(ways) {
        let (p, w) = affine(b.get(tangent));
        let now = (p - c).dot(t);
        let full = match reach {
            SpringReach::OwnWay => way * SPRING_REACH,
            // Left as far from the crossing as the nearer corner's point.
            SpringReach::Level => way - way.signum() * (1.0 - SPRING_REACH) * nearer,
        };
        let target = now + (full - now) * stagger;
        if target.abs() > now.abs() && target * now >= 0.0 {
            // Exactly along the edge, whatever the rounding of the crossing.
            let shift = t * (target - now);
            b.replace(tangent, homogeneous(p + shift, w), Rule::SpringTangent(s));
            let (q, wq) = affine(b.get(twist));
            b.replace(
                twist,
                homogeneous(q + shift * TWIST_FOLLOW, wq),
                Rule::SpringTangent(s),
            );
        }
    }
}
