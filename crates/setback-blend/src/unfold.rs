//! Unfolding: when the fixed rules give a patch that the regularity check
//! refuses, move control points within the freedom that G1 leaves them
//! until it passes, instead of refusing the vertex.
//!
//! The freedom (every move keeps G1 exactly, by construction):
//!
//! - a point within distance 1 of an edge side (and not on the boundary)
//!   may slide along that edge's direction `t_k`: `t_k` lies in every
//!   tangent plane of the edge blend (a cylinder about an axis parallel to
//!   it) and in both face planes at the edge, so the S-patch's
//!   cross-boundary derivative changes only along `t_k` (as for
//!   [`Rule::SpringTangent`]);
//! - a point of a face side's `B_s` not on the boundary may move within the
//!   face plane (Theorem 1, eq. 29-33, needs only that `B_s` lies on it);
//! - a free point (in no `B_s`, eq. 34) may move anywhere.
//!
//! Boundary rows, corners and weights stay put, so the boundary curves
//! (section arcs, spring curves, contact lines) and the denominator do not
//! change. With the weights fixed the partials are linear in the control
//! points, `S_x = sum_r R_r,x b_r` with the rational basis
//! `R_r = w_r B_r / W`, and the Jacobian `S_x x S_y` is quadratic in the
//! moves.
//!
//! What is pursued is what the regularity check samples: the cosine between
//! the Jacobians of neighbouring samples (along and across the rings, at the
//! densities of the construction's check and of the reports) must reach
//! [`TARGET`], and the Jacobian on every side must point the neighbour's
//! way. Levenberg-Marquardt steps minimise the squared shortfalls plus a
//! small cost of the moves ([`MOVE_COST`]: without it a few points of
//! little influence went 0.8 of the vertex's size; with it 0.12 at most in
//! the cases measured); the moving points are chosen where the gradient of
//! the shortfall is largest, a few hundred more each round. The result
//! must pass the construction's own regularity check (unchanged), finer
//! samplings, a bound on creases (neighbouring normals, mean curvature)
//! and a seam check from exact derivatives, else the vertex is refused as
//! before. The finer checks came late (session 4): the search meets its
//! conditions at its samples and can fold or crease between them, and
//! with them it rescues few vertices (`examples/unfold_cost.rs`).
//!
//! Where the fixed rules fail (measured on the refused vertices of
//! `random_sweep` and of the property tests, 19 to 24 edges, with
//! `examples/fold_probe.rs`): next to a face side, or at the corner of a
//! face side and an edge side, the normal turns by more than 90 degrees
//! between the boundary samples and the ring of samples inside, where the
//! patch is stretched (the Jacobian 2 to 36 times the median): the face
//! sides' middle rows (eq. 32 projected) and the edge sides' C1 points
//! (eq. 28) near that corner. The free points matter little there
//! (fullness -3, -1, 1 or 3 instead of 0 made one of four regular), and
//! least-squares fairing of the whole patch (`fair`) folded it in many more
//! places (1125 flips instead of 1).

use crate::plan::Side;
use crate::report::SeamReport;
use crate::vertex::{Freedom, Rule, SetbackVertexBlend};
use glam::{DVec2, DVec3, DVec4};
use setback_spatch::{homogeneous, multinomial, RationalSPatch, SurfaceJet};

/// The most sides unfolded (24 edges, the range tested): the search's cost
/// grows with the cube of the sides (samples times control points), an
/// estimated 30 s at 128 sides (without the cap, `fuzz_specs` ran for over
/// 10 minutes).
const MAX_SIDES: usize = 48;
/// Ring densities whose neighbour pairs are pursued: 8 is the
/// construction's check (`SetbackVertexBlend::new`), 12 what the property
/// tests' reports sample. (Pursued at 8 and 12 alone, the search can find
/// patches regular there that fold at 16 and 24 rings, or crease between
/// the samples; pursuing 16 as well did not rescue more under the checks
/// below and took 1.5 times as long.)
const RINGS: [usize; 2] = [8, 12];
/// Ring densities at which the result must be regular, besides the
/// construction's 8, one finer than the search's.
const CHECK_RINGS: [usize; 3] = [12, 16, 24];
/// The largest mean curvature (times the mean radius) an unfolded patch
/// may have at the samples of [`FAIR_RINGS`] rings: about 4 times the
/// largest of the fixed rules on regular pyramid apexes up to 24 edges (9.3
/// there; 0.6 to 3.9 on the catalog). Without it the search returned
/// patches regular at every sampling checked but with creases between the
/// samples (mean curvature up to 7000 / r, 1e13 / r at a pole-like pinch).
const MAX_MEAN_CURVATURE: f64 = 40.0;
/// Rings at which the curvature is bounded.
const FAIR_RINGS: usize = 8;
/// The least cosine between neighbouring samples' normals an unfolded
/// patch may have at [`CHECK_RINGS`]: fixed-rule patches on the catalog
/// and on pyramid apexes up to 24 edges have 0.91 at 8 rings, 0.96 at 16.
const MIN_COSINE: f64 = 0.7;
/// Samples per side for the orientation along the seams (twice the check's).
const SEAM_SAMPLES: usize = 32;
/// Cosine to reach between neighbouring samples' Jacobians (the check
/// needs more than 0).
const TARGET: f64 = 0.2;
/// Jacobian along the seam's normal to keep on the boundary, relative to
/// the median Jacobian: at least this (the check needs more than 0)...
const SEAM_TARGET: f64 = 0.02;
/// ... and at least this fraction of what the fixed rules gave: the
/// Jacobian on the boundary is the cross-boundary tangent, and the shorter
/// it gets, the more the rounding of the moves tilts the normal there.
const SEAM_KEEP: f64 = 0.5;
/// A round ends the search when every condition reaches this fraction of
/// its target (the move cost keeps the steps from reaching all targets).
const GOOD_ENOUGH: f64 = 0.5;
/// How far below its target a condition may end (the steps aim at the
/// targets exactly).
const SLACK: f64 = 1e-6;
/// Rounds of adding moving points.
const ROUNDS: usize = 6;
/// Levenberg-Marquardt steps per round.
const STEPS: usize = 30;
/// Tries per step, each with more damping and a shorter reach.
const TRIALS: usize = 12;
/// The longest move of one point in the first step, relative to the
/// vertex's size; doubled after each success, halved after each failure,
/// up to [`MAX_REACH`].
const REACH: f64 = 0.02;
/// The longest move of one point in one step, relative to the vertex's size.
const MAX_REACH: f64 = 0.25;
/// What moving points costs, next to the shortfalls (see `Problem::solve`).
const MOVE_COST: f64 = 0.1;
/// A round that leaves more than this fraction of the shortfall ends the
/// search.
const STALL: f64 = 0.5;
/// Control points added to the moving set per round.
const POINTS_PER_ROUND: usize = 200;
/// Largest angle (rad) between the unit normals along a seam of the
/// repaired patch (the construction gives about 1e-14; the tests allow 1e-10).
const MAX_SEAM_ANGLE: f64 = 1e-11;

/// One condition on the sampled Jacobians.
#[derive(Clone, Copy)]
enum Condition {
    /// Neighbouring samples: the cosine of their Jacobians.
    Pair(usize, usize),
    /// A boundary sample: its Jacobian along the neighbour's normal,
    /// relative to the median Jacobian, and the target for it.
    Seam(usize, DVec3, f64),
}

/// One scalar unknown: moving point `slot` by `value * direction`.
struct Unknown {
    slot: usize,
    direction: DVec3,
}

struct Problem {
    samples: Vec<DVec2>,
    conditions: Vec<Condition>,
    /// Partials of the patch at the samples before any move.
    base: Vec<SurfaceJet>,
    /// Median Jacobian length (the scale of the seam conditions).
    scale: f64,
    /// The vertex's size (`VertexConfig::size`).
    size: f64,
    /// Embedding, denominator and their gradients at every sample.
    embedding: Vec<Vec<(f64, DVec2)>>,
    /// `C(3, i)` per rank.
    multinomials: Vec<f64>,
    denominator: Vec<(f64, DVec2)>,
}

impl SetbackVertexBlend {
    /// Moves the control points that G1 leaves free (see the module docs)
    /// until the patch passes the regularity check; `None` if it does not.
    pub(crate) fn unfolded(&self) -> Option<SetbackVertexBlend> {
        if self.plan.len() > MAX_SIDES {
            return None;
        }
        let freedom = self.freedoms();
        let problem = self.problem()?;
        let set = self.patch.indices();
        let weights: Vec<f64> = (0..set.len())
            .map(|r| self.patch.point_weight(r).1)
            .collect();

        // The moving points (slots) with their basis partials at every
        // sample, and the unknowns.
        let mut slot_rank: Vec<usize> = Vec::new();
        let mut slot_of = vec![usize::MAX; set.len()];
        let mut rx: Vec<Vec<f64>> = Vec::new();
        let mut ry: Vec<Vec<f64>> = Vec::new();
        let mut unknowns: Vec<Unknown> = Vec::new();
        let mut x: Vec<f64> = Vec::new();

        let mut last_loss = f64::INFINITY;
        for _ in 0..ROUNDS {
            let moves = slot_moves(&slot_rank, &unknowns, &x);
            let (sx, sy) = problem.partials(&rx, &ry, &moves);
            let values = problem.values(&sx, &sy);
            let violated: Vec<usize> = (0..values.len())
                .filter(|&k| values[k] < GOOD_ENOUGH * problem.target(k))
                .collect();
            // Done, or the last round's points did not help enough.
            let loss = problem.loss(&values);
            if violated.is_empty() || loss > STALL * last_loss {
                break;
            }
            last_loss = loss;
            // New moving points: where the gradient of the shortfall
            // (sum over the violated conditions of deficit^2) is largest,
            // among the points that may move and do not yet.
            let mut pull: Vec<(usize, DVec3, DVec3)> = Vec::new();
            for &k in &violated {
                let deficit = problem.target(k) - values[k];
                for (p, g) in problem.gradients(k, &sx, &sy) {
                    pull.push((p, sy[p].cross(g) * deficit, g.cross(sx[p]) * deficit));
                }
            }
            pull.sort_by_key(|e| e.0);
            let mut score = vec![0.0; set.len()];
            let mut gradient = vec![DVec3::ZERO; set.len()];
            for group in pull.chunk_by(|a, b| a.0 == b.0) {
                let p = group[0].0;
                let (ax, ay) = group
                    .iter()
                    .fold((DVec3::ZERO, DVec3::ZERO), |(a, b), e| (a + e.1, b + e.2));
                for (r, g) in gradient.iter_mut().enumerate() {
                    if freedom[r].is_some() && slot_of[r] == usize::MAX {
                        let (bx, by) = problem.basis_partials(p, r, set.get(r), weights[r]);
                        *g += ax * bx + ay * by;
                    }
                }
            }
            for (r, f) in freedom.iter().enumerate() {
                if let Some((_, dirs)) = f {
                    score[r] = dirs.iter().map(|d| d.dot(gradient[r]).abs()).sum();
                }
            }
            let mut order: Vec<usize> = (0..set.len()).filter(|&r| score[r] > 0.0).collect();
            if order.is_empty() {
                break;
            }
            order.sort_by(|&a, &b| score[b].total_cmp(&score[a]));
            for &r in order.iter().take(POINTS_PER_ROUND) {
                let slot = slot_rank.len();
                slot_rank.push(r);
                slot_of[r] = slot;
                let (cx, cy): (Vec<f64>, Vec<f64>) = (0..problem.samples.len())
                    .map(|p| problem.basis_partials(p, r, set.get(r), weights[r]))
                    .unzip();
                rx.push(cx);
                ry.push(cy);
                let (_, dirs) = freedom[r].as_ref().expect("movable");
                for &direction in dirs {
                    unknowns.push(Unknown { slot, direction });
                    x.push(0.0);
                }
            }
            problem.solve(&rx, &ry, &slot_rank, &unknowns, &mut x);
        }
        if slot_rank.is_empty() {
            return None;
        }

        // Apply the moves: homogeneous point + weight * move, weights kept.
        let moves = slot_moves(&slot_rank, &unknowns, &x);
        let mut control = self.patch.control().to_vec();
        let mut rules = self.rules.clone();
        for (slot, &r) in slot_rank.iter().enumerate() {
            if moves[slot] != DVec3::ZERO {
                let w = control[r].w;
                control[r] += DVec4::from((moves[slot] * w, 0.0));
                rules[r] = Rule::Unfold(freedom[r].as_ref().expect("movable").0);
            }
        }
        let patch =
            RationalSPatch::new(self.patch.domain().clone(), self.patch.depth(), control).ok()?;
        let out = SetbackVertexBlend {
            patch,
            rules,
            ..self.clone()
        };
        out.passes_unfolded().then_some(out)
    }

    /// Whether an unfolded patch is acceptable: the construction's check,
    /// the reports' samplings, and G1 along every seam from exact derivatives.
    fn passes_unfolded(&self) -> bool {
        let size = self.config.size();
        self.check_regular().is_ok()
            && CHECK_RINGS.iter().all(|&q| {
                let r = self.regularity_first_order(q);
                r.is_regular() && r.min_cosine >= MIN_COSINE
            })
            && (0..self.plan.len()).all(|s| {
                // The batched jets first; their plain sums are noisier, so
                // a seam they fail is measured again with the accurate ones.
                let good = |r: SeamReport| {
                    r.consistent && r.max_angle <= MAX_SEAM_ANGLE && r.max_gap <= 1e-13 * size
                };
                good(self.seam_report_batched(s, SEAM_SAMPLES))
                    || good(self.seam_report(s, SEAM_SAMPLES))
            })
            && {
                // Last, as the dearest (second derivatives, one point at a time).
                let (_, _, (low, high)) = self.regularity(FAIR_RINGS);
                low.abs().max(high.abs()) <= MAX_MEAN_CURVATURE
            }
    }

    /// Per control point: how it may move without losing G1, if at all.
    fn freedoms(&self) -> Vec<Option<(Freedom, Vec<DVec3>)>> {
        let set = self.patch.indices();
        let m = self.plan.len();
        let v = self.config.vertex;
        let scale = self.config.size().max(v.abs().max_element());
        (0..set.len())
            .map(|r| {
                let index = set.get(r);
                let near: Vec<usize> = (0..m)
                    .filter(|&s| set.distance_to_side(index, s) <= 1)
                    .collect();
                if near.iter().any(|&s| set.distance_to_side(index, s) == 0) {
                    return None; // boundary rows stay
                }
                let edges: Vec<usize> = near
                    .iter()
                    .filter_map(|&s| match self.plan.sides[s] {
                        Side::Edge(k) => Some(k),
                        Side::Face { .. } => None,
                    })
                    .collect();
                let faces: Vec<usize> = near
                    .iter()
                    .filter_map(|&s| match self.plan.sides[s] {
                        Side::Face { face, .. } => Some(face),
                        Side::Edge(_) => None,
                    })
                    .collect();
                match (edges.as_slice(), faces.as_slice()) {
                    ([], []) => Some((Freedom::Free, vec![DVec3::X, DVec3::Y, DVec3::Z])),
                    // Along the edge only where its blend's own
                    // cross-boundary tangent is well above the rounding of
                    // the coordinates (as for the spring tangents).
                    (&[k], _) => (self.effective_mu[k] * self.config.edges[k].run > 1e-6 * scale)
                        .then(|| (Freedom::AlongEdge(k), vec![self.edge_frames[k].t])),
                    ([], &[f, ..]) if faces.iter().all(|&g| g == f) => {
                        let n = self.config.faces[f].normal.normalize();
                        let e1 = n.any_orthonormal_vector();
                        Some((Freedom::InFace(f), vec![e1, n.cross(e1)]))
                    }
                    _ => None,
                }
            })
            .collect()
    }

    /// The samples and conditions, and what stays fixed about them.
    fn problem(&self) -> Option<Problem> {
        let domain = self.patch.domain();
        let m = domain.sides();
        let mut samples = Vec::new();
        let mut conditions = Vec::new();
        for &rings in &RINGS {
            let grid = self.ring_samples(rings);
            let mut start = Vec::new();
            for ring in &grid {
                start.push(samples.len());
                samples.extend_from_slice(ring);
            }
            // The neighbours of `report::assess`: along each ring, and the
            // nearest sample of the ring inside.
            for q in 1..grid.len() {
                let (count, inner) = (grid[q].len(), grid[q - 1].len());
                for i in 0..count {
                    let a = start[q] + i;
                    conditions.push(Condition::Pair(a, start[q] + (i + 1) % count));
                    let j = ((i as f64) * inner as f64 / count as f64).round() as usize % inner;
                    conditions.push(Condition::Pair(a, start[q - 1] + j));
                }
            }
        }
        for s in 0..m {
            let edge = match self.plan.sides[s] {
                Side::Edge(k) => Some(self.edge_blends[k].patch()),
                Side::Face { .. } => None,
            };
            for j in 0..=SEAM_SAMPLES {
                let t = j as f64 / SEAM_SAMPLES as f64;
                let normal = match (self.plan.sides[s], &edge) {
                    (Side::Edge(_), Some(e)) => e.jet(DVec2::new(1.0 - t, 0.0)).normal(),
                    (Side::Face { face, .. }, _) => self.config.faces[face].normal.normalize(),
                    _ => unreachable!("edge sides have edge blends"),
                };
                conditions.push(Condition::Seam(samples.len(), normal, 0.0));
                samples.push(domain.side_point(s, t));
            }
        }
        let base = self.patch.jets(&samples);
        let mut lengths: Vec<f64> = base.iter().map(|j| j.cross().length()).collect();
        lengths.sort_by(f64::total_cmp);
        let scale = lengths[lengths.len() / 2];
        if scale.is_nan() || scale <= 0.0 {
            return None;
        }
        for c in &mut conditions {
            if let Condition::Seam(a, n, target) = c {
                *target = SEAM_TARGET.max(SEAM_KEEP * base[*a].cross().dot(*n) / scale);
            }
        }
        // The denominator W and its gradient: the patch with points
        // (w_r, 0, 0) and unit weights is W itself, since the basis sums to 1.
        let set = self.patch.indices();
        let aux: Vec<DVec4> = (0..set.len())
            .map(|r| homogeneous(DVec3::new(self.patch.point_weight(r).1, 0.0, 0.0), 1.0))
            .collect();
        let aux = RationalSPatch::new(domain.clone(), self.patch.depth(), aux).ok()?;
        let denominator = aux
            .jets(&samples)
            .iter()
            .map(|j| (j.point.x, DVec2::new(j.du.x, j.dv.x)))
            .collect();
        let embedding = samples
            .iter()
            .map(|&p| domain.embed_with_gradient(p))
            .collect();
        Some(Problem {
            multinomials: set.iter().map(multinomial).collect(),
            samples,
            conditions,
            base,
            scale,
            size: self.config.size(),
            embedding,
            denominator,
        })
    }
}

/// Per slot, the sum of its unknowns' moves.
fn slot_moves(slot_rank: &[usize], unknowns: &[Unknown], x: &[f64]) -> Vec<DVec3> {
    let mut moves = vec![DVec3::ZERO; slot_rank.len()];
    for (u, &v) in unknowns.iter().zip(x) {
        moves[u.slot] += u.direction * v;
    }
    moves
}

impl Problem {
    fn target(&self, k: usize) -> f64 {
        match self.conditions[k] {
            Condition::Pair(..) => TARGET,
            Condition::Seam(_, _, target) => target,
        }
    }

    /// `(R_r,x, R_r,y)` of the point of rank `r` with `index` and weight `w`
    /// at sample `p`: `R_r = w B_r / W`, `B_r = C(3, i) l^i`.
    fn basis_partials(&self, p: usize, r: usize, index: &[u8], w: f64) -> (f64, f64) {
        let l = &self.embedding[p];
        let mut value = self.multinomials[r];
        let mut grad = DVec2::ZERO;
        for (k, &e) in index.iter().enumerate().filter(|(_, &e)| e > 0) {
            // d(value * l_k^e) = d(value) l_k^e + value e l_k^(e-1) dl_k.
            let (lk, gk) = l[k];
            let pow = lk.powi(e as i32);
            grad = grad * pow + gk * (value * e as f64 * lk.powi(e as i32 - 1));
            value *= pow;
        }
        let (wd, gw) = self.denominator[p];
        let g = (grad * wd - gw * value) * (w / (wd * wd));
        (g.x, g.y)
    }

    /// The partials at every sample after the moves.
    fn partials(
        &self,
        rx: &[Vec<f64>],
        ry: &[Vec<f64>],
        moves: &[DVec3],
    ) -> (Vec<DVec3>, Vec<DVec3>) {
        let mut sx: Vec<DVec3> = self.base.iter().map(|j| j.du).collect();
        let mut sy: Vec<DVec3> = self.base.iter().map(|j| j.dv).collect();
        for (slot, d) in moves.iter().enumerate() {
            if *d == DVec3::ZERO {
                continue;
            }
            for (p, (a, b)) in sx.iter_mut().zip(sy.iter_mut()).enumerate() {
                *a += *d * rx[slot][p];
                *b += *d * ry[slot][p];
            }
        }
        (sx, sy)
    }

    /// Every condition's value.
    fn values(&self, sx: &[DVec3], sy: &[DVec3]) -> Vec<f64> {
        let jac = |p: usize| sx[p].cross(sy[p]);
        self.conditions
            .iter()
            .map(|c| match *c {
                Condition::Pair(a, b) => {
                    let (ja, jb) = (jac(a), jac(b));
                    ja.dot(jb) / (ja.length() * jb.length()).max(f64::MIN_POSITIVE)
                }
                Condition::Seam(a, n, _) => jac(a).dot(n) / self.scale,
            })
            .collect()
    }

    /// The gradient of condition `k` with respect to the Jacobian at each of
    /// its samples.
    fn gradients(&self, k: usize, sx: &[DVec3], sy: &[DVec3]) -> Vec<(usize, DVec3)> {
        let jac = |p: usize| sx[p].cross(sy[p]);
        match self.conditions[k] {
            Condition::Pair(a, b) => {
                let (ja, jb) = (jac(a), jac(b));
                let (la, lb) = (ja.length().max(1e-300), jb.length().max(1e-300));
                let (ua, ub) = (ja / la, jb / lb);
                let c = ua.dot(ub);
                vec![(a, (ub - ua * c) / la), (b, (ua - ub * c) / lb)]
            }
            Condition::Seam(a, n, _) => vec![(a, n / self.scale)],
        }
    }

    /// Sum of squared shortfalls below the targets.
    fn loss(&self, values: &[f64]) -> f64 {
        values
            .iter()
            .enumerate()
            .map(|(k, &v)| (self.target(k) - v).max(0.0).powi(2))
            .sum()
    }

    /// Levenberg-Marquardt on the violated conditions, least-norm steps.
    fn solve(
        &self,
        rx: &[Vec<f64>],
        ry: &[Vec<f64>],
        slot_rank: &[usize],
        unknowns: &[Unknown],
        x: &mut [f64],
    ) {
        let mut lambda = 1e-3;
        let mut reach = REACH * self.size;
        let moves = slot_moves(slot_rank, unknowns, x);
        let (mut sx, mut sy) = self.partials(rx, ry, &moves);
        let mut values = self.values(&sx, &sy);
        // The cost of moving: a move of the vertex's size costs as much as
        // a shortfall of MOVE_COST in one condition.
        let mu = (MOVE_COST / self.size).powi(2);
        let mut loss = self.loss(&values) + mu * dot(x, x);
        for _ in 0..STEPS {
            let active: Vec<usize> = (0..values.len())
                .filter(|&k| values[k] < self.target(k))
                .collect();
            if active.iter().all(|&k| values[k] >= self.target(k) - SLACK) {
                return;
            }
            if active.is_empty() {
                return;
            }
            // Rows: d(condition) / d(unknown).
            let rows: Vec<Vec<f64>> = active
                .iter()
                .map(|&k| {
                    let mut per_slot = vec![DVec3::ZERO; slot_rank.len()];
                    for (p, g) in self.gradients(k, &sx, &sy) {
                        let (ax, ay) = (sy[p].cross(g), g.cross(sx[p]));
                        for (slot, v) in per_slot.iter_mut().enumerate() {
                            *v += ax * rx[slot][p] + ay * ry[slot][p];
                        }
                    }
                    unknowns
                        .iter()
                        .map(|u| per_slot[u.slot].dot(u.direction))
                        .collect()
                })
                .collect();
            let residual: Vec<f64> = active.iter().map(|&k| self.target(k) - values[k]).collect();
            let gram: Vec<Vec<f64>> = rows
                .iter()
                .map(|a| rows.iter().map(|b| dot(a, b)).collect())
                .collect();
            let trace = (0..gram.len()).map(|i| gram[i][i]).sum::<f64>() / gram.len() as f64;
            // The descent direction of the shortfall plus the move cost:
            // v = G^T residual - mu x.
            let v: Vec<f64> = (0..unknowns.len())
                .map(|u| {
                    rows.iter()
                        .zip(&residual)
                        .map(|(row, r)| row[u] * r)
                        .sum::<f64>()
                        - mu * x[u]
                })
                .collect();
            let gv: Vec<f64> = rows.iter().map(|row| dot(row, &v)).collect();
            let mut accepted = false;
            for _ in 0..TRIALS {
                // (G^T G + c I) step = v by Woodbury: step = (v - G^T z) / c
                // with (G G^T + c I) z = G v; c = mu + the damping.
                let c = mu + lambda * trace.max(1e-300);
                let Some(z) = solve_spd(&gram, c, &gv) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut step: Vec<f64> = (0..unknowns.len())
                    .map(|u| {
                        (v[u]
                            - rows
                                .iter()
                                .zip(&z)
                                .map(|(row, zi)| row[u] * zi)
                                .sum::<f64>())
                            / c
                    })
                    .collect();
                // No point moves further than `reach` in one step: the
                // conditions are far from linear over long moves.
                let longest = step.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                if longest > reach {
                    step.iter_mut().for_each(|v| *v *= reach / longest);
                }
                let trial: Vec<f64> = x.iter().zip(&step).map(|(a, b)| a + b).collect();
                let moves = slot_moves(slot_rank, unknowns, &trial);
                let (tx, ty) = self.partials(rx, ry, &moves);
                let tv = self.values(&tx, &ty);
                let tl = self.loss(&tv) + mu * dot(&trial, &trial);
                if tl < loss {
                    let slow = tl > (1.0 - 1e-4) * loss;
                    x.copy_from_slice(&trial);
                    (sx, sy, values, loss) = (tx, ty, tv, tl);
                    lambda = (lambda / 3.0).max(1e-9);
                    reach = (reach * 2.0).min(MAX_REACH * self.size);
                    accepted = !slow;
                    break;
                }
                lambda *= 4.0;
                reach *= 0.5;
            }
            if !accepted {
                return;
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves `(a + shift I) y = b` for symmetric positive semi-definite `a`
/// by Cholesky; `None` if it is not positive definite.
fn solve_spd(a: &[Vec<f64>], shift: f64, b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    // Rows of the lower factor L, a + shift I = L L^T.
    let mut l: Vec<Vec<f64>> = Vec::with_capacity(n);
    for (i, ai) in a.iter().enumerate().take(n) {
        let mut row = vec![0.0; i + 1];
        for (j, lj) in l.iter().enumerate() {
            row[j] = (ai[j] - dot(&row[..j], &lj[..j])) / lj[j];
        }
        let d = ai[i] + shift - dot(&row[..i], &row[..i]);
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        row[i] = d.sqrt();
        l.push(row);
    }
    // L z = b, then L^T y = z.
    let mut y = b.to_vec();
    for (i, li) in l.iter().enumerate() {
        y[i] = (y[i] - dot(&li[..i], &y[..i])) / li[i];
    }
    for i in (0..n).rev() {
        let tail: f64 = (i + 1..n).map(|k| l[k][i] * y[k]).sum();
        y[i] = (y[i] - tail) / l[i][i];
    }
    Some(y)
}
