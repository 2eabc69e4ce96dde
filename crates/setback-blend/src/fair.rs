//! Fairing: choose the control points the G1 construction leaves free by
//! minimising a fairness energy instead of the paper's rules.
//!
//! Movable: the free points (no `B_s`) and the eq. 32 points in all three
//! coordinates, and the face-side points of Theorem 1 within their face
//! plane (so every `B_s` of a face side stays on its plane and G1 holds
//! exactly). Everything the edge sides, the corners and the contact lines
//! fix stays put. With the weights fixed, the surface is linear in the
//! control points, `S(p) = sum_i R_i(p) b_i` with the rational basis
//! `R_i = w_i B_i / sum_j w_j B_j`, so the thin-plate energy of the surface
//! over the domain, sampled on concentric rings,
//!
//! ```text
//! E = sum_p |S_xx(p)|^2 + 2 |S_xy(p)|^2 + |S_yy(p)|^2
//! ```
//!
//! is quadratic in the movable coordinates: a linear least-squares problem,
//! solved by conjugate gradients on the normal equations (the exact second
//! derivatives of `R_i` come from [`Jet2`] numbers).
//!
//! The moved points go through the net builder, so the faired blend's
//! [`SetbackVertexBlend::rules`] names them [`Rule::Fairing`] (test
//! `fairing_keeps_every_seam_g1_and_the_patch_regular`).

use crate::net::NetBuilder;
use crate::plan::Side;
use crate::vertex::{BlendError, Rule, SetbackVertexBlend};
use glam::DVec3;
use setback_spatch::{homogeneous, Jet2, RationalSPatch, SPatchBasis, Scalar};

/// Rings of domain samples for the energy.
const FAIR_RINGS: usize = 8;
/// Conjugate-gradient iterations at most.
const MAX_ITERATIONS: usize = 400;

/// One scalar unknown: control point `rank` moves by `value * direction`.
struct Unknown {
    rank: usize,
    direction: DVec3,
}

impl SetbackVertexBlend {
    /// The same blend with its movable control points faired (see the
    /// module docs). G1 along every seam is kept exactly; fullness is not
    /// used (the energy decides the interior). Refuses (`NotRegular`) when
    /// the faired patch would fold, which happens at many-sided vertices.
    pub fn faired(&self) -> Result<SetbackVertexBlend, BlendError> {
        let patch = &self.patch;
        let count = patch.indices().len();
        let mut points: Vec<DVec3> = (0..count).map(|r| patch.point_weight(r).0).collect();
        let weights: Vec<f64> = (0..count).map(|r| patch.point_weight(r).1).collect();
        let unknowns = self.movable_unknowns();
        if unknowns.is_empty() {
            return Ok(self.clone());
        }
        let rows = energy_rows(patch, &weights);
        let x = least_squares(&rows, &unknowns, &points);
        for (u, v) in unknowns.iter().zip(&x) {
            points[u.rank] += u.direction * *v;
        }
        // Fixed points keep their homogeneous coordinates bit for bit; the
        // moved ones are recorded as Rule::Fairing.
        let mut net = NetBuilder::from_patch(patch, self.rules());
        for u in &unknowns {
            net.replace(
                u.rank,
                homogeneous(points[u.rank], weights[u.rank]),
                Rule::Fairing,
            );
        }
        let (faired, rules, _) = net.finish(patch.domain().clone())?;
        let mut out = self.clone();
        out.patch = faired;
        out.rules = rules;
        let r = out.regularity(&crate::regularity::Sampling::rings(24));
        if !r.is_regular() {
            return Err(BlendError::NotRegular {
                min_denominator: r.min_denominator,
                min_jacobian: r.min_jacobian,
                flips: r.flips,
            });
        }
        Ok(out)
    }

    /// The scalar unknowns, in rank order: three coordinates of each free
    /// and eq. 32-33 point, two in-plane directions of each face-side point.
    fn movable_unknowns(&self) -> Vec<Unknown> {
        let mut unknowns = Vec::new();
        for (r, rule) in self.rules().iter().enumerate() {
            let dirs: Vec<DVec3> = match *rule {
                Rule::Fullness | Rule::Centroid => vec![DVec3::X, DVec3::Y, DVec3::Z],
                Rule::FacePlane(s) => {
                    let Side::Face { face, .. } = self.plan().sides[s] else {
                        continue;
                    };
                    let n = self.config().faces[face].normal.normalize();
                    let e1 = n.any_orthonormal_vector();
                    vec![e1, n.cross(e1)]
                }
                _ => continue,
            };
            unknowns.extend(
                dirs.into_iter()
                    .map(|direction| Unknown { rank: r, direction }),
            );
        }
        unknowns
    }
}

/// The energy's rows: the second derivatives `S_xx`, `sqrt(2) S_xy`, `S_yy`
/// at every ring sample, as dense coefficient vectors over the control
/// points (the rational basis with `weights` fixed).
fn energy_rows(patch: &RationalSPatch, weights: &[f64]) -> Vec<Vec<f64>> {
    let count = weights.len();
    let basis = SPatchBasis::new(patch.domain().clone(), patch.depth());
    let mut b = vec![Jet2::default(); count];
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for p in crate::regularity::ring_samples(patch, FAIR_RINGS)
        .into_iter()
        .flatten()
    {
        basis.eval_into(Jet2::var_x(p.x), Jet2::var_y(p.y), &mut b);
        let w = b
            .iter()
            .zip(weights)
            .fold(Jet2::default(), |acc, (bi, &wi)| acc + bi.scale(wi));
        let r: Vec<Jet2> = b
            .iter()
            .zip(weights)
            .map(|(bi, &wi)| bi.scale(wi) / w)
            .collect();
        rows.push(r.iter().map(|j| j.xx).collect());
        rows.push(r.iter().map(|j| j.xy * std::f64::consts::SQRT_2).collect());
        rows.push(r.iter().map(|j| j.yy).collect());
    }
    rows
}

/// The unknowns' values that minimise `|A x + r0|^2`, `r0` the energy rows
/// at `points` and `A` the rows restricted to the unknowns, by conjugate
/// gradients on the normal equations (CGNR).
fn least_squares(rows: &[Vec<f64>], unknowns: &[Unknown], points: &[DVec3]) -> Vec<f64> {
    let count = points.len();
    let mut movable: Vec<usize> = unknowns.iter().map(|u| u.rank).collect();
    movable.dedup();
    let residual = |points: &[DVec3]| -> Vec<DVec3> {
        rows.iter()
            .map(|row| row.iter().zip(points).map(|(&c, &q)| q * c).sum())
            .collect()
    };
    let apply = |x: &[f64]| -> Vec<DVec3> {
        let mut moved = vec![DVec3::ZERO; count];
        for (u, &v) in unknowns.iter().zip(x) {
            moved[u.rank] += u.direction * v;
        }
        rows.iter()
            .map(|row| movable.iter().map(|&q| moved[q] * row[q]).sum())
            .collect()
    };
    let apply_t = |y: &[DVec3]| -> Vec<f64> {
        let mut per_point = vec![DVec3::ZERO; count];
        for (row, &yk) in rows.iter().zip(y) {
            for &q in &movable {
                per_point[q] += yk * row[q];
            }
        }
        unknowns
            .iter()
            .map(|u| per_point[u.rank].dot(u.direction))
            .collect()
    };

    let r0 = residual(points);
    let mut x = vec![0.0; unknowns.len()];
    let mut g: Vec<f64> = apply_t(&r0).into_iter().map(|v| -v).collect();
    let mut p = g.clone();
    let mut gg: f64 = g.iter().map(|v| v * v).sum();
    let start = gg;
    for _ in 0..unknowns.len().min(MAX_ITERATIONS) {
        if gg <= start * 1e-28 || gg == 0.0 {
            break;
        }
        let ap = apply(&p);
        let denom: f64 = ap.iter().map(|v| v.length_squared()).sum();
        if denom <= 0.0 {
            break;
        }
        let alpha = gg / denom;
        for (xi, pi) in x.iter_mut().zip(&p) {
            *xi += alpha * pi;
        }
        let atap = apply_t(&ap);
        for (gi, v) in g.iter_mut().zip(atap) {
            *gi -= alpha * v;
        }
        let gg_new: f64 = g.iter().map(|v| v * v).sum();
        let beta = gg_new / gg;
        gg = gg_new;
        for (pi, gi) in p.iter_mut().zip(&g) {
            *pi = gi + beta * *pi;
        }
    }
    x
}
