//! The setback vertex blend: ONE rational S-patch of depth 3 that meets every
//! edge blend and every face of the vertex with exact G1 continuity
//! (paper sections 5-7, generalised as in `shared/notes/construction.md`).
//!
//! Every control point is set by exactly one rule, in this order:
//!
//! 1. **Corners**: the ends of the edge blends' sections at the setbacks and,
//!    for two-sided faces, the crossing of the two contact lines.
//! 2. **Edge sides** (eq. 26-28): the boundary row is the degree-elevated
//!    section arc; every point within distance 1 of the side is the blossom
//!    of the cubic triangular patch whose first two rows are that row and the
//!    edge blend's second row, on the triangle `(p_s, p_{s+1}, o_s)` with
//!    `o_s` where the lines `p_{s-1} p_s` and `p_{s+1} p_{s+2}` cross (the
//!    Loop-DeRose C1 condition).
//!    Then, beyond the paper, the end tangents of each convex face's spring
//!    curve are lengthened along the edges (which keeps G1 exactly), so
//!    that unequal setbacks do not make the spring curve hook.
//! 3. **Face sides** (Theorem 1, eq. 29-33): the points of `B_s` not fixed
//!    by the edge sides take eq. 32 and are projected onto the face plane
//!    (onto the contact line for the inner boundary points of a two-sided face).
//! 4. **Free points** (no `B_s`): the fullness rule, eq. 34 for `m = 6`.
//! 5. **The rest**: eq. 32-33.
//!
//! Only when the regularity check refuses that patch (beyond the paper):
//! the tangents are eased where setbacks differ ([`tangent_easing`]), the
//! face sides are aimed at the patch centre ([`FaceSideRule::TowardCentre`]),
//! and last every edge's tangent is eased; the first patch that passes
//! the check (with [`FALLBACK_SEARCH`]) is kept.
//! A patch the check accepts keeps the points of rules 1-5 bit for bit.
//!
//! Shape: the C1 rule extrapolates the edge blend's second row by the
//! barycentric coordinates of far domain corners, which grow with `m`; the
//! cross-boundary tangent is therefore scaled by `tan(pi/m) tan(2 pi/m)`
//! (the height of `(p_s, p_{s+1}, o_s)` over the apothem, 1 for the hexagon),
//! which keeps the paper's mu = 1/3 at m = 6 and stops the fold at many edges.

use crate::config::{ConfigError, EdgeFrame, FaceFrame, FaceSides, VertexConfig};
use crate::edge::EdgeBlend;
use crate::exact::{Continuity, GeometryDocument, SeamEnd};
use crate::fold_search::FoldSearch;
use crate::plan::{FacePart, Side, SidePlan};
use crate::report::Regularity;
use glam::{DVec2, DVec3, DVec4};
use setback_spatch::{
    affine, homogeneous, ControlNet, DomainPolygon, MultiIndexSet, RationalSPatch, SPatchError,
};
use std::f64::consts::PI;

/// Where the inner points of a face side's `B_s` are put before they are
/// projected onto the face plane (Theorem 1 leaves them free in the plane).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceSideRule {
    /// The paper's eq. 32: the index-weighted centroid of the net's corners.
    Centroid,
    /// Eq. 32 with every corner but the face side's two ends replaced by
    /// the fullness point (beyond the paper): the face side then
    /// heads for the patch centre that the free points (eq. 34) hold,
    /// instead of for corners across the domain. Used only when the
    /// centroid's patch is refused: with many sides the projected far
    /// corners pull the second row far into the face, `|J|` at the side
    /// grows to 10 to 300 times its value just inside, and the patch folds
    /// in a thin strip along the side. Random apexes of 3 to 24 edges with
    /// tight setbacks up to 20% apart (`SEED=11 cargo run --release -p
    /// setback-blend --example fold_detection 150`, and `SEED=12`): the
    /// fixed rules fold in 43 and 50 of 150, the construction with this
    /// fallback blends 146 and 150, none folded at the example's fine
    /// sampling (measured before [`FALLBACK_SEARCH`] and the last
    /// fallback).
    /// Where both are regular the centroid is fairer (mean-curvature range
    /// 3.8 against 4.3 / r on `pyramid12`), hence the order.
    TowardCentre,
}

/// How far the end tangents of a convex face's spring curve reach when the
/// face's two setbacks differ (beyond the paper; see
/// `reach_spring_tangents`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpringReach {
    /// Each tangent point goes 0.4 of its own corner's way to the
    /// contact-line crossing (the fixed rule).
    OwnWay,
    /// Both tangent points end level, as far from the crossing as the
    /// nearer corner's does under [`SpringReach::OwnWay`]: the farther
    /// corner's tangent is longer. A fallback, tried after the fixed
    /// rules' patch and the first four others are refused: in a narrow
    /// face (11 degrees) with setbacks 17% apart, the spring curve from the
    /// nearer corner turns back within the face's width and runs down to
    /// the farther one, and along the turn the patch is folded over at its
    /// side (an 8-edge convex apex, whatever the tangent lengths of the
    /// edges). Level, the curve turns while crossing the face, and the
    /// patch is regular. Tried first, it refused an 18-edge star apex that
    /// blends otherwise, hence the order.
    Level,
}

/// Choices of the construction beyond the vertex configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BlendOptions {
    /// Refuse a patch that folds or has a pole ([`BlendError::NotRegular`]).
    pub check_regularity: bool,
}

impl Default for BlendOptions {
    fn default() -> Self {
        BlendOptions {
            check_regularity: true,
        }
    }
}

/// The fewest edges at which the regularity check runs the fold search:
/// folds that hug a side between the rings were found from 9 edges on (a
/// 9-edge mixed apex; of 93 folds in 300 random apexes of 3 to 24 edges,
/// before the tangent easing, the rings missed 84, the search none; eased,
/// 27 and 25 folds in 150 each, the search missed none), none below: of
/// 1000 random vertices of 3 to 8 edges none folded at a far finer
/// sampling, and the search refused none (`cargo run --release -p
/// setback-blend --example fold_detection`, `SEED=11`, `SEED=12`,
/// `NMAX=8`). Below, the check costs what it did (`round` on menger:3 took
/// 1.9 times as long with the search at every vertex).
pub const FOLD_SEARCH_FROM: usize = 9;

/// The fold search a fallback's patch must pass: the whole domain, and the
/// band along the sides in rows half as deep (1/256 of the apothem). A
/// 20-edge mixed apex's eased patch passed the default search and turned
/// over in a strip the finer rows see (77 flips; `PROPTEST_CASES=150 cargo
/// test --release -p setback-blend --test random_vertices mixed`). The
/// fallbacks are less tried than the fixed rules, and run only on refused
/// vertices, so they can afford it.
pub const FALLBACK_SEARCH: FoldSearch = FoldSearch {
    interior: true,
    band: 32,
    ..FoldSearch::DEFAULT
};

/// How often the tangents next to an overshooting spring curve are shortened.
const MAX_SHAPE_STEPS: usize = 12;
/// By how much each time.
const SHRINK: f64 = 0.7;

/// Which rule set a control point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// A corner of the net.
    Corner,
    /// Boundary row of an edge side (degree elevation, eq. 26).
    EdgeBoundary(usize),
    /// Loop-DeRose C1 condition of an edge side (eq. 28).
    EdgeC1(usize),
    /// An edge side's C1 point moved along its edge to lengthen the spring
    /// curve of face side `s` (see `reach_spring_tangents`; beyond the paper).
    SpringTangent(usize),
    /// Face side: eq. 32 projected onto the face plane.
    FacePlane(usize),
    /// Two-sided face: eq. 32 projected onto a contact line.
    ContactLine(usize),
    /// Free point: the fullness rule (eq. 34).
    Fullness,
    /// Everything else: eq. 32-33.
    Centroid,
}

/// Why a vertex cannot be blended.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BlendError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The S-patch could not be assembled (a bug if it happens).
    #[error("S-patch construction failed: {0}")]
    SPatch(#[from] SPatchError),
    /// Two sides were asked for on a face whose corner is not reflex.
    #[error("face {face}: two sides are for reflex corners only (its corner is {angle_deg:.1} degrees); use one or auto")]
    TwoSidesOnConvexFace {
        /// The face.
        face: usize,
        /// Its corner angle.
        angle_deg: f64,
    },
    /// A spring curve that cannot be kept on its face.
    #[error("face {face}: the spring curve leaves the face even with shortened tangents; increase the setbacks of its edges")]
    SpringCurveLeavesFace {
        /// The face.
        face: usize,
    },
    /// The S-patch would fold (whatever the fallbacks), and the setbacks of two neighbouring edges
    /// differ by more than [`setback_spread_limit`] allows.
    #[error("the vertex blend would fold: the setbacks of edges {a} and {b} differ by {spread_percent:.1}%, and at a vertex of {edges} edges neighbouring setbacks may differ by about {limit_percent:.1}%; make them closer or equal")]
    UnequalSetbacks {
        /// One edge.
        a: usize,
        /// Its neighbour.
        b: usize,
        /// How much the larger setback exceeds the smaller, in percent.
        spread_percent: f64,
        /// [`setback_spread_limit`] for this many edges, in percent.
        limit_percent: f64,
        /// Edges at the vertex.
        edges: usize,
    },
    /// The S-patch would fold or have a pole, whatever the fallbacks.
    #[error("the vertex blend would fold or have a pole (min denominator {min_denominator:.2e}, min Jacobian {min_jacobian:.2e}, {flips} flips); try setbacks that are larger and alike on neighbouring edges")]
    NotRegular {
        /// Smallest relative denominator.
        min_denominator: f64,
        /// Smallest relative Jacobian.
        min_jacobian: f64,
        /// Jacobian flips between neighbouring samples, plus the sides
        /// along which the normal turns against the neighbour's.
        flips: usize,
    },
}

/// A blended vertex: the edge blends and the vertex S-patch, exactly.
#[derive(Clone, Debug)]
pub struct SetbackVertexBlend {
    /// The input.
    pub config: VertexConfig,
    /// Derived edge geometry.
    pub edge_frames: Vec<EdgeFrame>,
    /// Derived face geometry.
    pub face_frames: Vec<FaceFrame>,
    /// The sides of the S-patch.
    pub plan: SidePlan,
    /// The vertex blend.
    pub patch: RationalSPatch,
    /// One circular blend per edge.
    pub edge_blends: Vec<EdgeBlend>,
    /// The mu actually used per edge (after scaling with the domain).
    pub effective_mu: Vec<f64>,
    /// Where the face sides' inner points were put.
    pub face_rule: FaceSideRule,
    /// How far the spring curves' end tangents reach.
    pub spring_reach: SpringReach,
    /// Which rule set each control point (rank order).
    pub rules: Vec<Rule>,
    /// Largest disagreement where a second rule touched a point already set
    /// (distance between the two affine points, or from the required plane).
    pub shared_mismatch: f64,
}

impl SetbackVertexBlend {
    /// Builds the blend; faces with [`FaceSides::Auto`] get one side unless
    /// its spring curve would leave the face, then two.
    pub fn new(config: &VertexConfig) -> Result<Self, BlendError> {
        Self::with_options(config, &BlendOptions::default())
    }

    /// Builds the blend with the given construction choices.
    pub fn with_options(config: &VertexConfig, options: &BlendOptions) -> Result<Self, BlendError> {
        let (edge_frames, face_frames) = config.validate()?;
        let me = config.faces.len();
        for (k, f) in config.faces.iter().enumerate() {
            if f.sides == FaceSides::Two && (face_frames[k].angle < PI || face_frames[k].is_flat())
            {
                return Err(BlendError::TwoSidesOnConvexFace {
                    face: k,
                    angle_deg: face_frames[k].angle.to_degrees(),
                });
            }
        }
        let mut two: Vec<bool> = config
            .faces
            .iter()
            .map(|f| f.sides == FaceSides::Two)
            .collect();
        // Per-edge factor on mu: shortened where a convex face's spring
        // curve would overshoot the contact-line crossing.
        let mut shrink = vec![1.0; me];
        for _ in 0..MAX_SHAPE_STEPS {
            let plan = SidePlan::new(&two);
            let blend = build(
                config,
                &edge_frames,
                &face_frames,
                plan.clone(),
                &shrink,
                FaceSideRule::Centroid,
                SpringReach::OwnWay,
            )?;
            let leaving: Vec<usize> = (0..me)
                .filter(|&k| config.faces[k].sides == FaceSides::Auto && !two[k])
                .filter(|&k| !blend.spring_curve_inside(k))
                .collect();
            if leaving.is_empty() {
                if options.check_regularity {
                    if let Err(refusal) = blend.check_regular(&FoldSearch::default()) {
                        // Only a refused patch is changed: a regular one
                        // keeps the fixed rules' points bit for bit. Then
                        // `FALLBACKS` in order; a patch already built is
                        // not built again. (Moving the free control points
                        // until the samples pass, sessions 3 to 6, rescued
                        // none of 85 refusals in the test suite once its
                        // results were checked between samples.)
                        let staggered = blend
                            .rules
                            .iter()
                            .any(|r| matches!(r, Rule::SpringTangent(_)));
                        let mut tried =
                            vec![(shrink.clone(), FaceSideRule::Centroid, SpringReach::OwnWay)];
                        for shape in FALLBACKS {
                            let factors: Vec<f64> = shape
                                .tangents
                                .factors(config, plan.len())
                                .iter()
                                .zip(&shrink)
                                .map(|(e, f)| e * f)
                                .collect();
                            let key = (factors, shape.face_rule, shape.spring);
                            // Level spring tangents change nothing where no
                            // face's setbacks differ.
                            if tried.contains(&key)
                                || (shape.spring == SpringReach::Level && !staggered)
                            {
                                continue;
                            }
                            let retry = build(
                                config,
                                &edge_frames,
                                &face_frames,
                                plan.clone(),
                                &key.0,
                                shape.face_rule,
                                shape.spring,
                            )?;
                            tried.push(key);
                            let inside = (0..me).all(|k| retry.spring_curve_inside(k));
                            if inside && retry.check_regular(&FALLBACK_SEARCH).is_ok() {
                                return Ok(retry);
                            }
                        }
                        return Err(refusal);
                    }
                }
                return Ok(blend);
            }
            for k in leaving {
                if face_frames[k].angle > PI {
                    two[k] = true;
                } else {
                    shrink[k] *= SHRINK;
                    shrink[(k + 1) % me] *= SHRINK;
                }
            }
        }
        let plan = SidePlan::new(&two);
        let blend = build(
            config,
            &edge_frames,
            &face_frames,
            plan,
            &shrink,
            FaceSideRule::Centroid,
            SpringReach::OwnWay,
        )?;
        let face = (0..me)
            .find(|&k| !blend.spring_curve_inside(k))
            .unwrap_or(0);
        Err(BlendError::SpringCurveLeavesFace { face })
    }

    /// Refuses a patch with a pole or a fold: the denominator and the
    /// Jacobian on 8 rings of samples and on the two outer rings of 24
    /// (batched exact first derivatives),
    /// and the normal along every side, which must face the way its face's
    /// or edge blend's does (a patch can fold over at a side between the
    /// ring samples: found on a random convex polytope, G1 to 1e-13 rad but
    /// turned over along a face side), and from [`FOLD_SEARCH_FROM`] edges
    /// on `search` ([`FoldSearch::default`] for the fixed rules' patch,
    /// [`FALLBACK_SEARCH`] for the fallbacks'). Ring samples pointing
    /// apart are not a fold by themselves: they send `search` over the
    /// whole domain at any number of edges, and its folds decide
    /// ([`Self::regularity_confirmed`]).
    pub(crate) fn check_regular(&self, search: &FoldSearch) -> Result<(), BlendError> {
        let r = self.regularity_first_order(8);
        // Folds start along the boundary, and can hide between 8 rings
        // (a 13-edge mixed apex folded at 24 rings, 59 flips, and passed
        // at 8 and 12): the two outer rings of 24 again.
        let band = self.regularity_near_boundary(24, 23);
        let turned = (0..self.plan.len())
            .filter(|&s| !self.seam_report_batched(s, 16).consistent)
            .count();
        // Folds also hug the sides closer than 1/24 of the apothem (down
        // to 1/100 at 22 edges), from 9 edges on: the search that follows
        // them, graded towards the sides. Ring samples pointing apart are
        // looked at closer by it, over the whole domain, at any number of
        // edges (`regularity_confirmed`). It runs only on what passed the
        // rest.
        let mut r = r.worst_with(&band);
        let unflipped = Regularity { flips: 0, ..r };
        if unflipped.is_regular()
            && turned == 0
            && (r.flips > 0 || self.config.edges.len() >= FOLD_SEARCH_FROM)
        {
            let search = FoldSearch {
                stop_at_fold: true,
                ..*search
            };
            r = self.regularity_confirmed(&r, &search);
        }
        r.flips += turned;
        if r.is_regular() {
            return Ok(());
        }
        let me = self.config.edges.len();
        let limit = setback_spread_limit(me);
        let spread = |k: usize| setback_spread(&self.config, k);
        let worst = (0..me).max_by(|&i, &j| spread(i).total_cmp(&spread(j)));
        match worst {
            Some(k) if spread(k) > limit => Err(BlendError::UnequalSetbacks {
                a: k,
                b: (k + 1) % me,
                spread_percent: 100.0 * spread(k),
                limit_percent: 100.0 * limit,
                edges: me,
            }),
            _ => Err(BlendError::NotRegular {
                min_denominator: r.min_denominator,
                min_jacobian: r.min_jacobian,
                flips: r.flips,
            }),
        }
    }

    /// The S-patch side that meets edge blend `k`.
    pub fn edge_side(&self, k: usize) -> usize {
        self.plan.edge_side(k)
    }

    /// Whether the one-sided spring curve of face `k` stays in what is left
    /// of the face beside the edge blends: inside the face's corner, out of
    /// both edge blends' strips beyond the setbacks, and for a convex corner
    /// beyond both contact lines (inside the triangle of the setback points
    /// and the crossing), for a flat corner beyond the nearer of its two
    /// parallel contact lines. `true` for two-sided faces.
    pub fn spring_curve_inside(&self, k: usize) -> bool {
        let Some(s) = self.plan.sides.iter().position(|&s| {
            s == Side::Face {
                face: k,
                part: FacePart::Whole,
            }
        }) else {
            return true;
        };
        let me = self.edge_frames.len();
        let next = (k + 1) % me;
        let v = self.config.vertex;
        let (a, b) = (&self.edge_frames[k], &self.edge_frames[next]);
        let (da, db) = (
            self.config.edges[k].setback,
            self.config.edges[next].setback,
        );
        let normal = self.config.faces[k].normal.normalize();
        let corner = self.face_frames[k].angle;
        let flat = self.face_frames[k].is_flat();
        let tol = 1e-9 * self.config.size();
        let curve = self.patch.boundary_curve(s);
        (1..64).all(|j| {
            let p = curve.point(j as f64 / 64.0) - v;
            let mut turn = a.t.cross(p).dot(normal).atan2(a.t.dot(p));
            if turn < 0.0 {
                turn += 2.0 * PI;
            }
            let in_corner = turn <= corner;
            let (ha, hb) = (p.dot(a.q_after) - a.contact, p.dot(b.q_before) - b.contact);
            let in_strip_a = p.dot(a.t) > da + tol && ha < -tol;
            let in_strip_b = p.dot(b.t) > db + tol && hb < -tol;
            let beyond = if flat {
                ha.max(hb) >= -tol
            } else {
                ha >= -tol && hb >= -tol
            };
            in_corner && !in_strip_a && !in_strip_b && (corner > PI || beyond)
        })
    }
}

/// About how much the setbacks of neighbouring edges may differ (as a
/// fraction of the smaller) at a vertex of `edges` edges before the blend
/// folds: `0.19 + 4 / edges^2`, a guide for the refusal's message. Measured
/// on regular pyramid apexes with one edge's setback changed, by bisection
/// (`cargo run --release -p setback-blend --example stagger`, with every
/// fallback): a shorter edge between two longer ones is the hard case,
/// 24% at 6 edges, 22% at 8, 23% at 12, 19% at 24 in sessions 7 and 8;
/// since session 9's fallbacks 29% at 6, 28% at 8, 26% at 12, 24.5% at 24
/// (a longer one may exceed its neighbours by 200% up to 8 edges, 119% at
/// 12, 84% at 24). Random apexes are harder: with every fallback, 24-edge
/// ones with neighbours 22.6% apart fold, hence the guide stays below.
/// Success is not monotonic in the setback: at 16 edges one edge at half
/// its neighbours' setback blends (`setback-solid`'s `unequal_setbacks`
/// test), beyond the bisection's 20%.
pub fn setback_spread_limit(edges: usize) -> f64 {
    0.19 + 4.0 / (edges * edges) as f64
}

/// How much of the tangent scale an edge is spared when its setback and a
/// neighbour's differ by `spread` (0.2 for 20%): its tangent is scaled by
/// `tangent_scale(m)^(1 - easing)`, the easing growing linearly to 0.4 at
/// 20% apart. Equal setbacks keep the full scale. Tried only when the
/// full-scale patch is refused: eased everywhere, an 8- and a 9-edge mixed
/// apex that blend with the full scale folded. Tiny tangents next to
/// unequal setbacks make the spring curves hook and the patch fold along
/// the face sides; at 24 edges the eased tangent is 4.2 times longer.
/// Random apexes of up to 24 edges with setbacks up to 50% apart
/// (`SPREAD=0.5 NMAX=24 cargo run --release -p setback-blend --example
/// random_sweep 100`): 90 of 100 blend, against 61 with the full scale
/// (easing to 0.2: 75, 0.3: 83, 0.5: 72, 0.6: 47). Any tangent length
/// keeps every seam exactly G1.
pub fn tangent_easing(spread: f64) -> f64 {
    0.4 * (spread / 0.2).clamp(0.0, 1.0)
}

/// How much the setbacks of edges `k` and `k + 1` differ: the larger over
/// the smaller, less 1.
fn setback_spread(config: &VertexConfig, k: usize) -> f64 {
    let me = config.edges.len();
    let (x, y) = (config.edges[k].setback, config.edges[(k + 1) % me].setback);
    x.max(y) / x.min(y) - 1.0
}

/// How long the edge sides' cross-boundary tangents are, against the
/// fixed rules' `tangent_scale(m)` (a factor on each edge's mu).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tangents {
    /// The full scale.
    Full,
    /// Eased where neighbouring setbacks differ: `tangent_scale(m)^(1 -
    /// tangent_easing(spread))`, the spread the larger of the edge's with
    /// either neighbour.
    EasedAtUnequal,
    /// Every edge eased by the same amount: `tangent_scale(m)^(1 - easing)`.
    EveryEdge(f64),
}

impl Tangents {
    /// The per-edge factors on mu (1 where the tangents are not scaled).
    fn factors(self, config: &VertexConfig, m: usize) -> Vec<f64> {
        let me = config.edges.len();
        let scale = if config.scale_mu {
            tangent_scale(m)
        } else {
            1.0
        };
        (0..me)
            .map(|k| {
                let easing = match self {
                    Tangents::Full => 0.0,
                    Tangents::EasedAtUnequal => tangent_easing(
                        setback_spread(config, (k + me - 1) % me).max(setback_spread(config, k)),
                    ),
                    Tangents::EveryEdge(easing) => easing,
                };
                scale.powf(-easing)
            })
            .collect()
    }
}

/// One way to build the patch: a fallback's choices.
#[derive(Clone, Copy, Debug)]
struct Shape {
    tangents: Tangents,
    face_rule: FaceSideRule,
    spring: SpringReach,
}

/// What is tried, in order, when the fixed rules' patch (full tangents,
/// [`FaceSideRule::Centroid`], [`SpringReach::OwnWay`]) is refused; the
/// first regular patch is taken, so a patch an earlier entry blends is
/// never changed by a later one.
///
/// - Every edge eased by 0.4 with the face sides toward the centre
///   (session 7): an 18-edge star apex with one edge standing out folded in
///   a boundary layer along that edge's side with every patch before it
///   (`|J|` 3637 at the side, 52 at `rho = 0.8`); since folds are columns
///   turned over and back (session 8) it blends earlier, toward the centre
///   with the eased tangents.
/// - Level spring tangents (session 9): an 8-edge convex apex (see
///   [`SpringReach::Level`]). Of 20 fold refusals in random apexes with
///   setbacks up to 30% apart and more jitter (`JITTER=0.9 SPREAD=0.3
///   DUMP=dir cargo run --release -p setback-blend --example random_sweep
///   300`) it blends none, nor does it with the other face rule or tangents.
/// - Every edge eased by 0.3, then 0.35, toward the centre (session 9):
///   of those 20, 8 blend at 0.3 and 2 more at 0.35 (easings 0.15, 0.2,
///   0.25 and 0.5 blend none of the rest); the narrow-faced 24-edge apex
///   of `SPREAD=0.2 ... random_sweep 400` blends at 0.3 (at 0.2 it folds in
///   4 columns, at 0.4 in 470). Too short, the tangents leave the spring
///   curves hooked; too long, the C1 rule's extrapolation folds the patch.
/// - Every edge eased by 0.1 toward the centre (session 9): a 22-edge star
///   apex with two edges standing out, from the property tests
///   (`PROPTEST_RNG_SEED=1`), folds with every entry before it and blends
///   eased by 0.05 to 0.15.
const FALLBACKS: [Shape; 8] = [
    Shape {
        tangents: Tangents::EasedAtUnequal,
        face_rule: FaceSideRule::Centroid,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::Full,
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::EasedAtUnequal,
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::EveryEdge(0.4),
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::Full,
        face_rule: FaceSideRule::Centroid,
        spring: SpringReach::Level,
    },
    Shape {
        tangents: Tangents::EveryEdge(0.3),
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::EveryEdge(0.35),
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
    Shape {
        tangents: Tangents::EveryEdge(0.1),
        face_rule: FaceSideRule::TowardCentre,
        spring: SpringReach::OwnWay,
    },
];

/// The scale for the cross-boundary tangent on an m-sided domain:
/// height of the C1 triangle over the apothem, `tan(pi/m) tan(2 pi/m)`.
pub fn tangent_scale(m: usize) -> f64 {
    let a = PI / m as f64;
    a.tan() * (2.0 * a).tan()
}

struct NetBuilder {
    net: ControlNet,
    rules: Vec<Option<Rule>>,
    mismatch: f64,
}

impl NetBuilder {
    fn set(&mut self, r: usize, h: DVec4, rule: Rule) {
        match self.net.get(r) {
            Some(old) => {
                let (p, w) = affine(old);
                let (q, u) = affine(h);
                self.mismatch = self.mismatch.max((p - q).length()).max((w - u).abs());
            }
            None => {
                self.net.set(r, h);
                self.rules[r] = Some(rule);
            }
        }
    }

    fn get(&self, r: usize) -> DVec4 {
        self.net.get(r).expect("set before use")
    }
}

fn build(
    config: &VertexConfig,
    edge_frames: &[EdgeFrame],
    face_frames: &[FaceFrame],
    plan: SidePlan,
    shrink: &[f64],
    face_rule: FaceSideRule,
    spring: SpringReach,
) -> Result<SetbackVertexBlend, BlendError> {
    let m = plan.len();
    let me = config.edges.len();
    let v = config.vertex;
    let domain = DomainPolygon::regular(m).map_err(|e| SPatchError::Unsupported(e.to_string()))?;
    let set = MultiIndexSet::new(m, 3);
    let scale = if config.scale_mu {
        tangent_scale(m)
    } else {
        1.0
    };
    let effective_mu: Vec<f64> = config
        .edges
        .iter()
        .zip(shrink)
        .map(|(e, f)| (e.mu * scale * f).clamp(1e-6, 1.0 - 1e-6))
        .collect();
    let edge_blends: Vec<EdgeBlend> = (0..me)
        .map(|k| {
            let e = &config.edges[k];
            EdgeBlend::new(
                k,
                v,
                &edge_frames[k],
                e.radius,
                e.setback,
                e.run,
                effective_mu[k],
            )
        })
        .collect();

    let mut b = NetBuilder {
        net: ControlNet::new(m, 3),
        rules: vec![None; set.len()],
        mismatch: 0.0,
    };
    let rank = |parts: &[(usize, usize)]| set.rank_of(parts).expect("depth-3 index");

    // 1. Corners.
    for (c, side) in plan.sides.iter().enumerate() {
        let corner = match *side {
            Side::Edge(k) => edge_blends[k].control[2][0],
            Side::Face {
                face,
                part: FacePart::Whole | FacePart::ToCrossing,
            } => edge_blends[face].control[0][0],
            Side::Face {
                face,
                part: FacePart::FromCrossing,
            } => homogeneous(
                face_frames[face]
                    .crossing
                    .expect("two-sided faces are reflex, so their contact lines cross"),
                1.0,
            ),
        };
        b.set(rank(&[(c, 3)]), corner, Rule::Corner);
    }

    // 2. Edge sides: boundary row by degree elevation, then the C1 rule.
    for (s, side) in plan.sides.iter().enumerate() {
        let Side::Edge(k) = *side else { continue };
        let e = &edge_blends[k];
        let (r0, r1) = (e.row(0), e.row(1));
        b.set(rank(&[(s, 3)]), r0[2], Rule::EdgeBoundary(s));
        b.set(
            rank(&[(s, 2), (s + 1, 1)]),
            (r0[2] + r0[1] * 2.0) / 3.0,
            Rule::EdgeBoundary(s),
        );
        b.set(
            rank(&[(s, 1), (s + 1, 2)]),
            (r0[0] + r0[1] * 2.0) / 3.0,
            Rule::EdgeBoundary(s),
        );
        b.set(rank(&[(s + 1, 3)]), r0[0], Rule::EdgeBoundary(s));
        let o = line_crossing(
            domain.corner(s + m - 1),
            domain.corner(s),
            domain.corner(s + 1),
            domain.corner(s + 2),
        );
        let (ps, ps1) = (domain.corner(s), domain.corner(s + 1));
        // i0 = a e_s + b e_{s+1} with its second-row point R(i0).
        for (a, row1) in [(2, r1[2]), (1, r1[1]), (0, r1[0])] {
            let i0 = [(s, a), (s + 1, 2 - a)];
            let at_s = b.get(rank(&[i0[0], i0[1], (s, 1)]));
            let at_s1 = b.get(rank(&[i0[0], i0[1], (s + 1, 1)]));
            for j in (0..m).filter(|&j| j != s && j != (s + 1) % m) {
                let (u, vv, w) = barycentric(domain.corner(j), ps, ps1, o);
                let h = at_s * u + at_s1 * vv + row1 * w;
                b.set(rank(&[i0[0], i0[1], (j, 1)]), h, Rule::EdgeC1(s));
            }
        }
    }

    // 2b. Spring-curve tangents on convex one-sided faces, only where the
    // edge blends' own cross-boundary tangents are well above the rounding
    // of the coordinates: the C1 rule's copy of a tangent that short agrees
    // with the edge blend's rounding, a moved point would not (a run of
    // 1e-9 gave 2.8e-7 rad).
    let scale = config.size().max(v.abs().max_element());
    let sound = |k: usize| effective_mu[k] * config.edges[k].run > 1e-6 * scale;
    for (s, side) in plan.sides.iter().enumerate() {
        if let Side::Face {
            face,
            part: FacePart::Whole,
        } = *side
        {
            let next = (face + 1) % me;
            // Only as far as the setbacks differ: equal ones keep the
            // paper's tangents (they do not hook, and the patch is fairer).
            let (da, db) = (config.edges[face].setback, config.edges[next].setback);
            let stagger = ((da - db).abs() / da.min(db) / FULL_STAGGER).min(1.0);
            if sound(face) && sound(next) && stagger > 0.0 {
                let along = [edge_frames[face].t, edge_frames[next].t];
                reach_spring_tangents(&mut b, &set, &face_frames[face], along, stagger, spring, s);
            }
        }
    }

    let corners: Vec<DVec3> = (0..m).map(|c| affine(b.get(rank(&[(c, 3)]))).0).collect();
    let corner_point = |c: usize| corners[c % m];
    // Eq. 32 with every corner weight 1 (contact points and crossings).
    let centroid = |index: &[u8]| -> DVec3 {
        index
            .iter()
            .zip(&corners)
            .map(|(&e, &p)| p * (e as f64 / 3.0))
            .sum()
    };

    // The patch centre the free points hold (eq. 34).
    let nbar = config
        .faces
        .iter()
        .map(|f| f.normal.normalize())
        .sum::<DVec3>()
        .normalize_or_zero();
    let full = v + nbar * config.fullness;
    // Eq. 32 with every corner but side `s`'s two ends replaced by the
    // centre (`FaceSideRule::TowardCentre`). The points this changes have
    // one unit at a corner at least two sides away: the others are the
    // edge sides'.
    let toward_centre = |index: &[u8], s: usize| -> DVec3 {
        index
            .iter()
            .enumerate()
            .map(|(j, &e)| {
                let end = j == s || j == (s + 1) % m;
                (if end { corners[j] } else { full }) * (e as f64 / 3.0)
            })
            .sum()
    };

    // 3. Face sides: the rest of B_s onto the plane (Theorem 1).
    for (s, side) in plan.sides.iter().enumerate() {
        let Side::Face { face, part } = *side else {
            continue;
        };
        let normal = config.faces[face].normal.normalize();
        let on_plane = |p: DVec3| p - normal * (p - v).dot(normal);
        // The contact line this side runs along, if it is straight.
        let line = match part {
            FacePart::Whole => None,
            FacePart::ToCrossing => Some((corner_point(s), edge_frames[face].t)),
            FacePart::FromCrossing => Some((corner_point(s + 1), edge_frames[(face + 1) % me].t)),
        };
        let near = set.near_side(s);
        for r in near {
            let index = set.get(r);
            if let Some(old) = b.net.get(r) {
                // Fixed by an edge side: it must already lie on the plane.
                let p = affine(old).0;
                b.mismatch = b.mismatch.max((p - v).dot(normal).abs());
                continue;
            }
            let on_boundary = set.distance_to_side(index, s) == 0;
            let p = match face_rule {
                FaceSideRule::TowardCentre if !on_boundary => toward_centre(index, s),
                _ => centroid(index),
            };
            match line {
                Some((origin, dir)) if on_boundary => {
                    let q = origin + dir * (p - origin).dot(dir);
                    b.set(r, homogeneous(q, 1.0), Rule::ContactLine(s));
                }
                _ => b.set(r, homogeneous(on_plane(p), 1.0), Rule::FacePlane(s)),
            }
        }
    }

    // 4. Free points: the fullness rule (eq. 34).
    for r in set.free() {
        b.set(r, homogeneous(full, 1.0), Rule::Fullness);
    }

    // 5. Everything else: eq. 32-33 (corner weights are 1).
    for r in 0..set.len() {
        if !b.net.is_set(r) {
            b.set(r, homogeneous(centroid(set.get(r)), 1.0), Rule::Centroid);
        }
    }

    let rules = b
        .rules
        .iter()
        .map(|r| r.expect("every point set"))
        .collect();
    let patch = b.net.build(domain)?;
    Ok(SetbackVertexBlend {
        config: config.clone(),
        edge_frames: edge_frames.to_vec(),
        face_frames: face_frames.to_vec(),
        plan,
        patch,
        edge_blends,
        effective_mu,
        face_rule,
        spring_reach: spring,
        rules,
        shared_mismatch: b.mismatch,
    })
}

/// How far a convex face's spring curve leaves each corner at least: this
/// fraction of the way to the contact-line crossing.
const SPRING_REACH: f64 = 0.4;
/// How much further the corner's twist point moves, in units of the
/// tangent point's move.
const TWIST_FOLLOW: f64 = 3.0;
/// The relative difference of a face's two setbacks at which its spring
/// tangents reach [`SPRING_REACH`]; below, in proportion.
const FULL_STAGGER: f64 = 0.05;

/// Lengthens the end tangents of the spring curve of one-sided face side
/// `s` (convex corner) towards [`SPRING_REACH`] of the way from each corner
/// to the contact-line crossing, by the fraction `stagger` (the face's two
/// setbacks' relative difference over [`FULL_STAGGER`], at most 1), moving
/// each corner's twist point (`e_{s-1} + e_s + e_{s+1}`, resp.
/// `e_s + e_{s+1} + e_{s+2}`) [`TWIST_FOLLOW`] times as far.
///
/// Why it is exact: both points lie within distance 1 of the neighbouring
/// edge side and move along that edge's direction, which lies in every
/// tangent plane of the edge blend (a cylinder about a parallel axis) and
/// in both face planes; the S-patch's derivatives across the edge side
/// change only along that direction, so G1 with the edge blend and the
/// faces holds as before (Theorem 1's sets stay on their planes).
///
/// Why: the C1 rule makes these tangents `|w| * mu * run` long, and the
/// tangent scale that keeps many-sided patches from folding makes that
/// tiny (2% of the spring curve at 12 edges). With unequal setbacks the
/// spring curve must dip towards the crossing to arrive at the nearer end,
/// and with tiny tangents it hooks there: 62 of 100 random apexes of up to
/// 24 edges with setbacks 20% apart folded; with this rule none, and none
/// of 100 with setbacks 50% apart (`random_sweep`; see the README). Moving
/// the tangent point alone folds more; the twist must follow, by 2.5 to 3
/// times (measured). With equal setbacks the paper's tangents are kept:
/// lengthened there, they made a convex hull's vertex blend dent (mean
/// curvature -0.4 / r) and its mesh 30 times further off the surface.
fn reach_spring_tangents(
    b: &mut NetBuilder,
    set: &MultiIndexSet,
    face: &FaceFrame,
    along: [DVec3; 2],
    stagger: f64,
    spring: SpringReach,
    s: usize,
) {
    let Some(crossing) = face.crossing else {
        return;
    };
    if face.angle >= PI {
        return;
    }
    let m = set.sides();
    let rank = |parts: &[(usize, usize)]| set.rank_of(parts).expect("depth-3 index");
    let ends = [
        (
            along[0],
            s,
            rank(&[(s, 2), (s + 1, 1)]),
            rank(&[(s + m - 1, 1), (s, 1), (s + 1, 1)]),
        ),
        (
            along[1],
            s + 1,
            rank(&[(s, 1), (s + 1, 2)]),
            rank(&[(s, 1), (s + 1, 1), (s + 2, 1)]),
        ),
    ];
    // Each corner's way to the crossing, along its edge (negative along t:
    // the crossing is nearer the vertex).
    let corners = ends.map(|(_, corner, _, _)| affine(b.get(rank(&[(corner, 3)]))).0);
    let ways = [0, 1].map(|e| (crossing - corners[e]).dot(ends[e].0));
    let nearer = ways[0].abs().min(ways[1].abs());
    for (((t, _, tangent, twist), c), way) in ends.into_iter().zip(corners).zip(ways) {
        let (p, w) = affine(b.get(tangent));
        let now = (p - c).dot(t);
        let full = match spring {
            SpringReach::OwnWay => way * SPRING_REACH,
            // Left as far from the crossing as the nearer corner's point.
            SpringReach::Level => way - way.signum() * (1.0 - SPRING_REACH) * nearer,
        };
        let reach = now + (full - now) * stagger;
        if reach.abs() > now.abs() && reach * now >= 0.0 {
            // Exactly along the edge, whatever the rounding of the crossing.
            let shift = t * (reach - now);
            let target = p + shift;
            b.net.set(tangent, homogeneous(target, w));
            let (q, wq) = affine(b.get(twist));
            b.net.set(twist, homogeneous(q + shift * TWIST_FOLLOW, wq));
            b.rules[tangent] = Some(Rule::SpringTangent(s));
            b.rules[twist] = Some(Rule::SpringTangent(s));
        }
    }
}

/// Where line `a0 a1` crosses line `b0 b1`.
fn line_crossing(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> DVec2 {
    let (da, db) = (a1 - a0, b1 - b0);
    let t = (b0 - a0).perp_dot(db) / da.perp_dot(db);
    a0 + da * t
}

/// Barycentric coordinates of `p` with respect to triangle `(a, b, c)` (eq. 24-25).
fn barycentric(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> (f64, f64, f64) {
    let area = (b - a).perp_dot(c - a);
    let u = (b - p).perp_dot(c - p) / area;
    let v = (c - p).perp_dot(a - p) / area;
    (u, v, 1.0 - u - v)
}

impl SetbackVertexBlend {
    /// Adds the blend to an exact-geometry document: the S-patch `v{prefix}`,
    /// edge blends `{prefix}e{k}`, face planes `{prefix}f{k}`, and every seam
    /// between them (S-patch to edge blends and faces, edge blends to faces).
    pub fn write_exact(&self, doc: &mut GeometryDocument, prefix: &str) {
        let me = self.edge_blends.len();
        let vid = format!("{prefix}v");
        let eid = |k: usize| format!("{prefix}e{k}");
        let fid = |k: usize| format!("{prefix}f{k}");
        doc.push_spatch(&vid, &self.patch);
        for e in &self.edge_blends {
            doc.push_rect(&eid(e.edge), &e.control.map(|c| c.to_vec()));
        }
        for (k, f) in self.config.faces.iter().enumerate() {
            doc.push_plane(&fid(k), self.config.vertex, f.normal.normalize());
        }
        for (s, side) in self.plan.sides.iter().enumerate() {
            let b = match *side {
                // The section runs u = 1 -> 0 along the S-patch side.
                Side::Edge(k) => {
                    doc.push_seam(
                        SeamEnd::side(&vid, s),
                        SeamEnd::boundary(&eid(k), "v0"),
                        true,
                        Continuity::G1,
                    );
                    continue;
                }
                Side::Face { face, .. } => SeamEnd::plane(&fid(face)),
            };
            doc.push_seam(SeamEnd::side(&vid, s), b, false, Continuity::G1);
        }
        for k in 0..me {
            let before = (k + me - 1) % me;
            doc.push_seam(
                SeamEnd::boundary(&eid(k), "u0"),
                SeamEnd::plane(&fid(k)),
                false,
                Continuity::G1,
            );
            doc.push_seam(
                SeamEnd::boundary(&eid(k), "u1"),
                SeamEnd::plane(&fid(before)),
                false,
                Continuity::G1,
            );
        }
    }

    /// The blend as an exact-geometry document of its own.
    pub fn to_document(&self) -> GeometryDocument {
        let mut doc = GeometryDocument::new();
        self.write_exact(&mut doc, "");
        doc
    }
}
