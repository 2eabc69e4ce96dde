//! The setback vertex blend: ONE rational S-patch of depth 3 that meets every
//! edge blend and every face of the vertex with exact G1 continuity (paper
//! sections 5-7; the whole construction in `docs/construction.md`).
//!
//! Three stages, each a function:
//!
//! 1. `plan_sides`: which faces get one side and which two, and how
//!    much the tangents next to an overshooting spring curve shrink, from
//!    the paper's rules' patch;
//! 2. `build`: the control net by the five rules (`net.rs`) with
//!    the tangent lengths of [`crate::tangents`], for one recipe;
//! 3. `first_regular`: the first recipe of [`RECIPES`] whose patch passes
//!    the regularity check ([`crate::regularity`]).
//!
//! A patch the check accepts for the paper's rules keeps their points bit
//! for bit; the blend records the recipe that built it
//! ([`SetbackVertexBlend::recipe`]).

use crate::config::{ConfigError, EdgeFrame, FaceFrame, FaceSides, VertexConfig};
use crate::edge::EdgeBlend;
use crate::exact::GeometryDocument;
pub use crate::net::Rule;
use crate::net::{self, NetBuilder, NetInput, Targets};
use crate::plan::{FacePart, Side, SidePlan};
use crate::recipe::{setback_spread, FaceSideRule, Recipe, SpringReach, RECIPES};
use crate::regularity::{Regularity, RegularityCheck, Sampling};
use crate::seams::{push_vertex_seams, VertexPatchIds};
use crate::tangents;
use glam::DVec3;
use setback_spatch::{
    affine, AxisRotation, DomainPolygon, RationalBezierCurve, RationalSPatch, SPatchError,
};
use smallvec::SmallVec;
use std::f64::consts::PI;

pub use crate::recipe::tangent_easing;
pub use crate::regularity::FOLD_SEARCH_FROM;

/// Choices of the construction beyond the vertex configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BlendOptions {
    /// Refuse a patch that folds or has a pole ([`BlendError::NotRegular`]),
    /// trying the later recipes first. Default `true`.
    pub check_regularity: bool,
}

impl Default for BlendOptions {
    fn default() -> Self {
        BlendOptions {
            check_regularity: true,
        }
    }
}

/// How often the tangents next to an overshooting spring curve are shortened.
const MAX_SHAPE_STEPS: usize = 12;
/// By how much each time.
const SHRINK: f64 = 0.7;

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
    /// The S-patch would fold (whatever the recipe), and the setbacks of two neighbouring edges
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
    /// The S-patch would fold or have a pole, whatever the recipe.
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

/// A blended vertex: the edge blends and the vertex S-patch, exactly, with
/// the record of how they were built.
#[derive(Clone, Debug)]
pub struct SetbackVertexBlend {
    config: VertexConfig,
    edge_frames: Vec<EdgeFrame>,
    face_frames: Vec<FaceFrame>,
    plan: SidePlan,
    pub(crate) patch: RationalSPatch,
    edge_blends: Vec<EdgeBlend>,
    effective_mu: Vec<f64>,
    recipe: usize,
    pub(crate) rules: Vec<Rule>,
    shared_mismatch: f64,
}

/// The vertex and its derived geometry, as the stages read it.
struct Frames<'a> {
    config: &'a VertexConfig,
    edge: &'a [EdgeFrame],
    face: &'a [FaceFrame],
}

impl SetbackVertexBlend {
    /// Builds the blend; faces with [`FaceSides::Auto`] get one side unless
    /// its spring curve would leave the face, then two, so that every
    /// automatic face's spring curve stays on it
    /// ([`Self::spring_curve_inside`]; test
    /// `automatic_faces_keep_their_spring_curves` in `tests/catalog.rs`).
    pub fn new(config: &VertexConfig) -> Result<Self, BlendError> {
        Self::with_options(config, &BlendOptions::default())
    }

    /// Builds the blend with the given construction choices.
    pub fn with_options(config: &VertexConfig, options: &BlendOptions) -> Result<Self, BlendError> {
        let (edge_frames, face_frames) = config.validate()?;
        let frames = Frames {
            config,
            edge: &edge_frames,
            face: &face_frames,
        };
        refuse_two_sides_on_convex_faces(&frames)?;
        let planned = plan_sides(&frames)?;
        if !options.check_regularity {
            return Ok(planned.blend);
        }
        first_regular(&frames, planned)
    }

    /// The blend of `config`, this blend's configuration turned by an axis
    /// rotation and moved by a translation (the same
    /// [`VertexConfig::congruence`] key), without building it: every point
    /// of the patch, the edge blends, the frames and the contact-line
    /// crossings turned and moved, the rest kept. The construction's
    /// choices depend on the vertex's place only through its coordinate
    /// scale, which such a move keeps, and on its measures, which a
    /// rotation keeps: this is the blend `config` gets, but for the
    /// rounding of its points (and of a measure at its threshold). `None`
    /// for a configuration with another key or one that does not validate
    /// (its vertex out of range), or points the move takes out of the
    /// finite numbers. Tests:
    /// `a_moved_blend_is_the_blend_of_the_moved_configuration`,
    /// `a_turned_blend_is_the_blend_of_the_turned_configuration`.
    pub fn moved_to(&self, config: &VertexConfig) -> Option<Self> {
        let (key, to_key) = config.congruence();
        let (own_key, own_to_key) = self.config.congruence();
        if key != own_key {
            return None;
        }
        self.turned_to(config, to_key.inverse().after(&own_to_key))
    }

    /// [`Self::moved_to`] where the rotation is known: the blend of
    /// `config`, this blend's configuration turned by `rotation` and moved
    /// ([`VertexConfig::turns_into`]); `None` if it is not, or as
    /// [`Self::moved_to`].
    pub fn turned_to(&self, config: &VertexConfig, rotation: AxisRotation) -> Option<Self> {
        if !self.config.turns_into(rotation, config) || config.validate().is_err() {
            return None;
        }
        let by = config.vertex - rotation.apply(self.config.vertex);
        let turn = |v: DVec3| rotation.apply(v);
        let edge_frames = (self.edge_frames.iter())
            .map(|f| EdgeFrame {
                t: turn(f.t),
                q_after: turn(f.q_after),
                q_before: turn(f.q_before),
                ..*f
            })
            .collect();
        let face_frames = (self.face_frames.iter())
            .map(|f| FaceFrame {
                crossing: f.crossing.map(|c| turn(c) + by),
                ..*f
            })
            .collect();
        Some(SetbackVertexBlend {
            config: config.clone(),
            edge_frames,
            face_frames,
            plan: self.plan.clone(),
            patch: self.patch.moved(rotation, by).ok()?,
            edge_blends: self
                .edge_blends
                .iter()
                .map(|e| e.moved(rotation, by))
                .collect(),
            effective_mu: self.effective_mu.clone(),
            recipe: self.recipe,
            rules: self.rules.clone(),
            shared_mismatch: self.shared_mismatch,
        })
    }

    /// The input.
    pub fn config(&self) -> &VertexConfig {
        &self.config
    }

    /// Derived edge geometry, one per edge.
    pub fn edge_frames(&self) -> &[EdgeFrame] {
        &self.edge_frames
    }

    /// Derived face geometry, one per face.
    pub fn face_frames(&self) -> &[FaceFrame] {
        &self.face_frames
    }

    /// The sides of the S-patch.
    pub fn plan(&self) -> &SidePlan {
        &self.plan
    }

    /// The vertex blend.
    pub fn patch(&self) -> &RationalSPatch {
        &self.patch
    }

    /// One circular blend per edge.
    pub fn edge_blends(&self) -> &[EdgeBlend] {
        &self.edge_blends
    }

    /// The mu used per edge (the whole chain of [`crate::tangents`]).
    pub fn effective_mu(&self) -> &[f64] {
        &self.effective_mu
    }

    /// The recipe that built the patch: its index in [`RECIPES`] (0, the
    /// paper's rules, unless their patch was refused) and the recipe.
    pub fn recipe(&self) -> (usize, Recipe) {
        (self.recipe, RECIPES[self.recipe])
    }

    /// Where the face sides' inner points were put (the recipe's).
    pub fn face_rule(&self) -> FaceSideRule {
        RECIPES[self.recipe].face_sides
    }

    /// How far the spring curves' end tangents reach (the recipe's).
    pub fn spring_reach(&self) -> SpringReach {
        RECIPES[self.recipe].spring_reach
    }

    /// Which rule set each control point (rank order).
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// Largest disagreement where a second rule touched a point already set
    /// (distance between the two affine points, or from the required plane).
    pub fn shared_mismatch(&self) -> f64 {
        self.shared_mismatch
    }

    /// The S-patch side that meets edge blend `k`.
    pub fn edge_side(&self, k: usize) -> usize {
        self.plan.edge_side(k)
    }

    /// The S-patch's regularity at `sampling`.
    pub fn regularity(&self, sampling: &Sampling) -> Regularity {
        sampling.regularity(&self.patch)
    }

    /// The S-patch's regularity by the construction's `check`, with the
    /// orientation of every side against its edge blend or face.
    pub fn checked_regularity(&self, check: &RegularityCheck) -> Regularity {
        // Each edge blend along its side v = 0, its rows summed once.
        let edge_patches: Vec<_> = self.edge_blends.iter().map(|e| e.patch()).collect();
        let edge_sides: Vec<_> = edge_patches.iter().map(|p| p.line_at_v(0.0)).collect();
        let across = |s: usize, ts: &[f64]| -> Vec<DVec3> {
            match self.plan.sides[s] {
                // The S-patch runs the section backwards: t <-> u = 1 - t.
                Side::Edge(k) => {
                    let us: SmallVec<[f64; 32]> = ts.iter().map(|t| 1.0 - t).collect();
                    edge_sides[k].normals_at(&us)
                }
                Side::Face { face, .. } => vec![self.config.faces[face].normal; ts.len()],
            }
        };
        check.regularity(&self.patch, self.config.edges.len(), &across)
    }

    /// Whether the one-sided spring curve of face `k` stays in what is left
    /// of the face beside the edge blends ([`SpringRegion`]) at its samples
    /// [`SPRING_CURVE_SAMPLES`]. `true` for two-sided faces. Where the
    /// control points of the curve's piece over the samples' span lie in
    /// the region by a margin (a convex corner's), every sample does, and
    /// the samples are not computed: the same verdict.
    pub fn spring_curve_inside(&self, k: usize) -> bool {
        let Some(s) = self.plan.sides.iter().position(|&s| {
            s == Side::Face {
                face: k,
                part: FacePart::Whole,
            }
        }) else {
            return true;
        };
        let region = SpringRegion::of(self, k);
        let curve = self.patch.boundary_curve(s);
        let span = (
            SPRING_CURVE_SAMPLES[0],
            SPRING_CURVE_SAMPLES[SPRING_CURVE_SAMPLES.len() - 1],
        );
        region.holds_hull(&curve.segment(span.0, span.1))
            || curve
                .points_at(&SPRING_CURVE_SAMPLES)
                .iter()
                .all(|&p| region.contains(p))
    }

    /// Every one-sided spring curve stays on its face.
    fn spring_curves_inside(&self) -> bool {
        (0..self.config.edges.len()).all(|k| self.spring_curve_inside(k))
    }
}

/// What is left of face `k` beside the edge blends, where its one-sided
/// spring curve must stay: inside the face's corner, out of both edge
/// blends' strips beyond the setbacks, and for a convex corner beyond both
/// contact lines (inside the triangle of the setback points and the
/// crossing), for a flat corner beyond the nearer of its two parallel
/// contact lines.
struct SpringRegion<'a> {
    vertex: DVec3,
    /// The edges before and after the face, and their setbacks.
    a: &'a EdgeFrame,
    b: &'a EdgeFrame,
    setbacks: (f64, f64),
    /// The face's unit normal, corner angle, and whether the corner is flat.
    normal: DVec3,
    corner: f64,
    flat: bool,
    /// How far a point may be past a line and count as on it.
    tol: f64,
}

impl<'a> SpringRegion<'a> {
    /// Face `k`'s region at `blend`'s vertex.
    fn of(blend: &'a SetbackVertexBlend, k: usize) -> Self {
        let next = (k + 1) % blend.edge_frames.len();
        let config = &blend.config;
        SpringRegion {
            vertex: config.vertex,
            a: &blend.edge_frames[k],
            b: &blend.edge_frames[next],
            setbacks: (config.edges[k].setback, config.edges[next].setback),
            normal: config.faces[k].normal.normalize(),
            corner: blend.face_frames[k].angle,
            flat: blend.face_frames[k].is_flat(),
            tol: 1e-9 * config.size(),
        }
    }

    /// Whether point `p` is in the region.
    fn contains(&self, p: DVec3) -> bool {
        let (a, b, tol) = (self.a, self.b, self.tol);
        let (da, db) = self.setbacks;
        let p = p - self.vertex;
        let (ha, hb) = (p.dot(a.q_after) - a.contact, p.dot(b.q_before) - b.contact);
        let in_strip_a = p.dot(a.t) > da + tol && ha < -tol;
        let in_strip_b = p.dot(b.t) > db + tol && hb < -tol;
        let beyond = if self.flat {
            ha.max(hb) >= -tol
        } else {
            ha >= -tol && hb >= -tol
        };
        !in_strip_a
            && !in_strip_b
            && (self.corner > PI || beyond)
            && within_corner(p, a.t, b.t, self.normal, self.corner, self.flat)
    }

    /// Whether every point of `piece` is in the region, shown by its
    /// control points: at a convex corner the region is four half-planes
    /// (beyond both contact lines, which keeps it out of the strips, and
    /// inside both rays of the corner), and where the weights are positive
    /// every point of the piece is a convex combination of the control
    /// points, so it is inside a half-plane they are all inside. The
    /// control points must be inside by half the tolerance (beyond the
    /// contact lines) and twice [`CORNER_MARGIN`] (off the rays, from as
    /// far from the vertex as the farthest of them), far more than the
    /// rounding of a sample, so that [`Self::contains`] holds at every
    /// sample of the piece. `false` where it does not show it (test:
    /// `tests::hulls_inside_have_their_samples_inside`).
    fn holds_hull(&self, piece: &RationalBezierCurve) -> bool {
        if self.flat || self.corner >= PI || piece.points.iter().any(|h| h.w <= 0.0) {
            return false;
        }
        let points: SmallVec<[DVec3; 8]> = piece
            .points
            .iter()
            .map(|&h| affine(h).0 - self.vertex)
            .collect();
        let far = points.iter().map(|p| p.length()).fold(0.0, f64::max);
        let off_rays = 2.0 * CORNER_MARGIN * far;
        let (a, b) = (self.a, self.b);
        // `(n, c, least)`: inside where `p . n - c >= least`.
        let half_planes = [
            (a.q_after, a.contact, -0.5 * self.tol),
            (b.q_before, b.contact, -0.5 * self.tol),
            (self.normal.cross(a.t), 0.0, off_rays),
            (b.t.cross(self.normal), 0.0, off_rays),
        ];
        half_planes
            .iter()
            .all(|&(n, c, least)| points.iter().all(|p| p.dot(n) - c > least))
    }
}

/// Whether `p` turns by at most `corner` from `from` about `normal` (the
/// turn in `[0, 2 pi)` as `atan2` gives it; `to` is the direction at
/// `corner`, a flat corner's `to` is `-from`). Where `p` is off both rays by
/// more than [`CORNER_MARGIN`] radians their cross products' signs decide,
/// nearer them the angle itself: the verdict of the angle alone
/// (`tests::within_corner_is_the_angle_test`), without an `atan2` at almost
/// every sample of a spring curve.
fn within_corner(p: DVec3, from: DVec3, to: DVec3, normal: DVec3, corner: f64, flat: bool) -> bool {
    let margin = CORNER_MARGIN * p.length();
    let y = from.cross(p).dot(normal);
    let clear = |side: f64| side.abs() > margin;
    let by_angle = || {
        let mut turn = y.atan2(from.dot(p));
        if turn < 0.0 {
            turn += 2.0 * PI;
        }
        turn <= corner
    };
    if flat {
        return if clear(y) { y > 0.0 } else { by_angle() };
    }
    // The signed turn from `to` to `p`: positive beyond the corner's far ray.
    let past = to.cross(p).dot(normal);
    match (clear(y), clear(past), corner < PI) {
        // A convex corner: inside where `p` is left of `from` and right of `to`.
        (true, _, true) if y < 0.0 => false,
        (true, true, true) => past < 0.0,
        // A reflex corner: outside only in the convex wedge from `to` to `from`.
        (true, _, false) if y > 0.0 => true,
        (_, true, false) if past < 0.0 => true,
        (true, true, false) => false,
        _ => by_angle(),
    }
}

/// The parameters at which [`SetbackVertexBlend::spring_curve_inside`]
/// samples a spring curve: `j / 64`, `j = 1..=63`, its ends left out.
const SPRING_CURVE_SAMPLES: [f64; 63] = {
    let mut ts = [0.0; 63];
    let mut j = 0;
    while j < 63 {
        ts[j] = (j + 1) as f64 / 64.0;
        j += 1;
    }
    ts
};

/// How far off a corner's rays (in radians) [`within_corner`] trusts the
/// signs of cross products: far above their rounding, and nearer the rays
/// it measures the angle.
const CORNER_MARGIN: f64 = 1e-9;

/// A face with [`FaceSides::Two`] needs a reflex corner.
fn refuse_two_sides_on_convex_faces(frames: &Frames) -> Result<(), BlendError> {
    for (k, f) in frames.config.faces.iter().enumerate() {
        let corner = &frames.face[k];
        if f.sides == FaceSides::Two && (corner.angle < PI || corner.is_flat()) {
            return Err(BlendError::TwoSidesOnConvexFace {
                face: k,
                angle_deg: corner.angle.to_degrees(),
            });
        }
    }
    Ok(())
}

/// The planned sides: the plan, the overshoot shrink per edge (step 3 of
/// [`crate::tangents`]), and the paper's rules' blend on them.
struct Planned {
    plan: SidePlan,
    shrink: Vec<f64>,
    blend: SetbackVertexBlend,
}

/// Stage 1: plans the sides. Every face starts as its [`FaceSides`] says
/// (auto as one side); while the paper's rules' spring curve of an auto
/// face leaves it, a reflex face gets two sides and a convex one's edges
/// [`SHRINK`] their tangents, at most [`MAX_SHAPE_STEPS`] times.
fn plan_sides(frames: &Frames) -> Result<Planned, BlendError> {
    let config = frames.config;
    let me = config.faces.len();
    let mut two: Vec<bool> = config
        .faces
        .iter()
        .map(|f| f.sides == FaceSides::Two)
        .collect();
    let mut shrink = vec![1.0; me];
    for _ in 0..MAX_SHAPE_STEPS {
        let plan = SidePlan::new(&two);
        let factors = mu_factors(&Recipe::PAPER, config, plan.len(), &shrink);
        let blend = build(frames, plan.clone(), &factors, 0)?;
        let leaving: Vec<usize> = (0..me)
            .filter(|&k| config.faces[k].sides == FaceSides::Auto && !two[k])
            .filter(|&k| !blend.spring_curve_inside(k))
            .collect();
        if leaving.is_empty() {
            return Ok(Planned {
                plan,
                shrink,
                blend,
            });
        }
        for k in leaving {
            if frames.face[k].angle > PI {
                two[k] = true;
            } else {
                shrink[k] *= SHRINK;
                shrink[(k + 1) % me] *= SHRINK;
            }
        }
    }
    let plan = SidePlan::new(&two);
    let factors = mu_factors(&Recipe::PAPER, config, plan.len(), &shrink);
    let blend = build(frames, plan, &factors, 0)?;
    let face = (0..me)
        .find(|&k| !blend.spring_curve_inside(k))
        .unwrap_or(0);
    Err(BlendError::SpringCurveLeavesFace { face })
}

/// The factors on mu of steps 3 and 4 of [`crate::tangents`]: the
/// recipe's easing times the overshoot shrink.
fn mu_factors(recipe: &Recipe, config: &VertexConfig, m: usize, shrink: &[f64]) -> Vec<f64> {
    tangents::tangent_factors(recipe.tangents, config, m)
        .iter()
        .zip(shrink)
        .map(|(e, f)| e * f)
        .collect()
}

/// Whether a later recipe's patch passes: every spring curve on its face
/// (stage 1 saw to it for the paper's rules) and regular by the finer
/// [`RegularityCheck::LATER_RECIPE`] (the paper's rules' patch is checked
/// by [`RegularityCheck::DEFAULT`]).
fn accepts(blend: &SetbackVertexBlend) -> bool {
    blend.spring_curves_inside()
        && blend
            .checked_regularity(&RegularityCheck::LATER_RECIPE)
            .is_regular()
}

/// Stage 3: the paper's rules' blend if the check accepts it, else the
/// first later recipe's that passes; a recipe that would build a net
/// already tried (same factors on mu, same rules) is skipped, and so is
/// [`SpringReach::Level`] where no spring tangent was lengthened. If none
/// passes, the paper's rules' refusal ([`refusal`]).
fn first_regular(frames: &Frames, planned: Planned) -> Result<SetbackVertexBlend, BlendError> {
    let Planned {
        plan,
        shrink,
        blend: paper,
    } = planned;
    let regularity = paper.checked_regularity(&RegularityCheck::DEFAULT);
    if regularity.is_regular() {
        return Ok(paper);
    }
    let staggered = paper
        .rules
        .iter()
        .any(|r| matches!(r, Rule::SpringTangent(_)));
    let key = |recipe: &Recipe| {
        let factors = mu_factors(recipe, frames.config, plan.len(), &shrink);
        (factors, recipe.face_sides, recipe.spring_reach)
    };
    let mut tried = vec![key(&RECIPES[0])];
    for (index, recipe) in RECIPES.iter().enumerate().skip(1) {
        let recipe_key = key(recipe);
        if tried.contains(&recipe_key) || (recipe.spring_reach == SpringReach::Level && !staggered)
        {
            continue;
        }
        let blend = build(frames, plan.clone(), &recipe_key.0, index)?;
        tried.push(recipe_key);
        if accepts(&blend) {
            return Ok(blend);
        }
    }
    Err(refusal(frames.config, &regularity))
}

/// The error for a vertex whose every recipe's patch is refused, from the
/// paper's rules' `regularity`: [`BlendError::UnequalSetbacks`] where two
/// neighbouring setbacks differ by more than [`setback_spread_limit`] (the
/// likely cause, and what to change), else [`BlendError::NotRegular`].
pub fn refusal(config: &VertexConfig, regularity: &Regularity) -> BlendError {
    let me = config.edges.len();
    let limit = setback_spread_limit(me);
    let spread = |k: usize| setback_spread(config, k);
    let worst = (0..me).max_by(|&i, &j| spread(i).total_cmp(&spread(j)));
    match worst {
        Some(k) if spread(k) > limit => BlendError::UnequalSetbacks {
            a: k,
            b: (k + 1) % me,
            spread_percent: 100.0 * spread(k),
            limit_percent: 100.0 * limit,
            edges: me,
        },
        _ => BlendError::NotRegular {
            min_denominator: regularity.min_denominator,
            min_jacobian: regularity.min_jacobian,
            flips: regularity.flips,
        },
    }
}

/// Stage 2: the blend of recipe `RECIPES[recipe]` on `plan`, with
/// `factors` on each edge's mu: the edge blends, then the net by the five
/// rules (`net.rs`) and the spring reach.
fn build(
    frames: &Frames,
    plan: SidePlan,
    factors: &[f64],
    recipe: usize,
) -> Result<SetbackVertexBlend, BlendError> {
    let config = frames.config;
    let m = plan.len();
    let domain = DomainPolygon::regular(m).map_err(|e| SPatchError::Unsupported(e.to_string()))?;
    let effective_mu = tangents::effective_mu(config, m, factors);
    let edge_blends: Vec<EdgeBlend> = (0..config.edges.len())
        .map(|k| {
            let e = &config.edges[k];
            let frame = &frames.edge[k];
            EdgeBlend::new(
                k,
                config.vertex,
                frame,
                e.radius,
                e.setback,
                e.run,
                effective_mu[k],
            )
        })
        .collect();
    let input = NetInput {
        config,
        edge_frames: frames.edge,
        face_frames: frames.face,
        plan: &plan,
        domain: &domain,
        edge_blends: &edge_blends,
        effective_mu: &effective_mu,
    };
    let Recipe {
        face_sides,
        spring_reach,
        ..
    } = RECIPES[recipe];
    let mut b = NetBuilder::new(m);
    net::set_corners(&mut b, &input);
    net::set_edge_sides(&mut b, &input);
    tangents::reach_spring_curves(&mut b, &input, spring_reach);
    let targets = Targets::new(&b, config);
    net::set_face_sides(&mut b, &input, &targets, face_sides);
    net::set_free_points_and_rest(&mut b, &targets);
    let (patch, rules, shared_mismatch) = b.finish(domain.clone())?;
    Ok(SetbackVertexBlend {
        config: config.clone(),
        edge_frames: frames.edge.to_vec(),
        face_frames: frames.face.to_vec(),
        plan,
        patch,
        edge_blends,
        effective_mu,
        recipe,
        rules,
        shared_mismatch,
    })
}

/// About how much the setbacks of neighbouring edges may differ (as a
/// fraction of the smaller) at a vertex of `edges` edges before the blend
/// folds: `0.19 + 4 / edges^2`, a guide for the refusal's message, kept
/// below what regular pyramid apexes allow (a shorter edge between two
/// longer ones, by bisection: `cargo run --release -p setback-blend
/// --example stagger`), since random apexes are harder. Success is not monotonic in the setback: at
/// 16 edges one edge at half its neighbours' setback blends
/// (`setback-solid`'s `unequal_setbacks` test).
pub fn setback_spread_limit(edges: usize) -> f64 {
    0.19 + 4.0 / (edges * edges) as f64
}

impl SetbackVertexBlend {
    /// Adds the blend to an exact-geometry document: the S-patch `{prefix}v`,
    /// edge blends `{prefix}e{k}`, face planes `{prefix}f{k}`, and every seam
    /// between them ([`push_vertex_seams`]).
    pub fn write_exact(&self, doc: &mut GeometryDocument, prefix: &str) {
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
        let ids = VertexPatchIds {
            spatch: &vid,
            edge: &eid,
            face: &fid,
        };
        push_vertex_seams(doc, &self.plan, &ids);
    }

    /// The blend as an exact-geometry document of its own.
    pub fn to_document(&self) -> GeometryDocument {
        let mut doc = GeometryDocument::new();
        self.write_exact(&mut doc, "");
        doc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angle test that [`within_corner`] stands for.
    fn by_angle(p: DVec3, from: DVec3, normal: DVec3, corner: f64) -> bool {
        let mut turn = from.cross(p).dot(normal).atan2(from.dot(p));
        if turn < 0.0 {
            turn += 2.0 * PI;
        }
        turn <= corner
    }

    /// Where a spring curve's piece over the samples holds its hull in the
    /// region, every sample is in it; on the catalog and on random apexes
    /// (as `fold_detection` builds them) many hulls show it and some do not.
    #[test]
    fn hulls_inside_have_their_samples_inside() {
        let mut configs: Vec<VertexConfig> = crate::catalog::examples()
            .into_iter()
            .map(|e| e.config)
            .collect();
        for n in 3..=8 {
            configs.push(crate::catalog::regular_pyramid(n));
        }
        let (mut shown, mut sampled) = (0, 0);
        for config in &configs {
            let Ok(blend) = SetbackVertexBlend::new(config) else {
                continue;
            };
            for (s, side) in blend.plan.sides.iter().enumerate() {
                let &Side::Face { face, part } = side else {
                    continue;
                };
                if part != FacePart::Whole {
                    continue;
                }
                let region = SpringRegion::of(&blend, face);
                let curve = blend.patch.boundary_curve(s);
                let span = (
                    SPRING_CURVE_SAMPLES[0],
                    SPRING_CURVE_SAMPLES[SPRING_CURVE_SAMPLES.len() - 1],
                );
                if region.holds_hull(&curve.segment(span.0, span.1)) {
                    let samples = curve.points_at(&SPRING_CURVE_SAMPLES);
                    assert!(samples.iter().all(|&p| region.contains(p)), "face {face}");
                    shown += 1;
                } else {
                    sampled += 1;
                }
            }
        }
        assert!(
            shown > 20 && sampled > 0,
            "{shown} shown, {sampled} sampled"
        );
    }

    #[test]
    fn within_corner_is_the_angle_test() {
        let normal = DVec3::Z;
        let at = |a: f64| DVec3::new(a.cos(), a.sin(), 0.0);
        let mut checked = 0;
        for corner_deg in [5.0, 60.0, 90.0, 179.0, 180.0, 181.0, 270.0, 355.0] {
            let corner: f64 = f64::to_radians(corner_deg);
            let flat = corner_deg == 180.0;
            let (from, to) = (DVec3::X, at(corner));
            let to = if flat { -from } else { to };
            // Every degree around, and on and beside both rays.
            let mut turns: Vec<f64> = (0..360).map(|d| f64::to_radians(d as f64)).collect();
            for ray in [0.0, corner] {
                for off in [-1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6] {
                    turns.push(ray + off);
                }
            }
            for turn in turns {
                for length in [1e-3, 1.0, 1e3] {
                    let p = at(turn) * length;
                    assert_eq!(
                        within_corner(p, from, to, normal, corner, flat),
                        by_angle(p, from, normal, corner),
                        "corner {corner_deg} degrees, turn {turn}, length {length}"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 8 * (360 + 14) * 3);
    }
}
