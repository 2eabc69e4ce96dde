//! Fairing: choose the control points the G1 construction leaves free by
//! minimising a fairness energy instead of the paper's fixed rules.
//!
//! Movable: the free points (no `B_s`) and the eq. 32 points in all three
//! coordinates, and the face-side points of Theorem 1 within their face
//! plane (so every `B_s` of a face side stays on its plane and G1 holds
//! exactly). Everything the edge sides, the corners and the contact lines
//! fix stays put. The weights are those of the construction (all movable
//! points have weight 1), so for fixed weights the energy
//!
//! ```text
//! E = sum_i | mean_{j ~ i} b_j - b_i |^2,   j ~ i  <=>  j = i - e_a + e_{a +- 1}
//! ```
//!
//! (the umbrella operator of the control net, a discrete thin-plate energy)
//! is quadratic in the movable coordinates: a linear least-squares problem,
//! solved by conjugate gradients on the normal equations.

use crate::plan::Side;
use crate::vertex::{Rule, SetbackVertexBlend};
use glam::DVec3;
use setback_spatch::{homogeneous, RationalSPatch};

/// One scalar unknown: control point `rank` moves by `value * direction`.
struct Unknown {
    rank: usize,
    direction: DVec3,
}

impl SetbackVertexBlend {
    /// The same blend with its movable control points faired (see the
    /// module docs). G1 along every seam is kept exactly; fullness is not
    /// used (the energy decides the interior).
    pub fn faired(&self) -> SetbackVertexBlend {
        let patch = &self.patch;
        let set = patch.indices();
        let m = set.sides();
        let count = set.len();
        let mut points: Vec<DVec3> = (0..count).map(|r| patch.point_weight(r).0).collect();
        let weights: Vec<f64> = (0..count).map(|r| patch.point_weight(r).1).collect();

        let mut unknowns = Vec::new();
        let mut first_unknown = vec![usize::MAX; count];
        for (r, rule) in self.rules.iter().enumerate() {
            let dirs: Vec<DVec3> = match *rule {
                Rule::Fullness | Rule::Centroid => vec![DVec3::X, DVec3::Y, DVec3::Z],
                Rule::FacePlane(s) => {
                    let Side::Face { face, .. } = self.plan.sides[s] else {
                        continue;
                    };
                    let n = self.config.faces[face].normal.normalize();
                    let e1 = n.any_orthonormal_vector();
                    vec![e1, n.cross(e1)]
                }
                _ => continue,
            };
            first_unknown[r] = unknowns.len();
            unknowns.extend(
                dirs.into_iter()
                    .map(|direction| Unknown { rank: r, direction }),
            );
        }
        if unknowns.is_empty() {
            return self.clone();
        }

        // Rows of the umbrella operator: (rank, coefficient) lists.
        let rows: Vec<Vec<(usize, f64)>> = (0..count)
            .map(|r| {
                let i = set.get(r);
                let mut nb = Vec::new();
                for a in 0..m {
                    if i[a] == 0 {
                        continue;
                    }
                    for b in [(a + 1) % m, (a + m - 1) % m] {
                        let mut j = i.to_vec();
                        j[a] -= 1;
                        j[b] += 1;
                        nb.push(set.rank(&j).expect("a valid index"));
                    }
                }
                let c = 1.0 / nb.len() as f64;
                let mut row: Vec<(usize, f64)> = nb.into_iter().map(|q| (q, c)).collect();
                row.push((r, -1.0));
                row
            })
            .filter(|row| row.iter().any(|&(q, _)| first_unknown[q] != usize::MAX))
            .collect();

        // Residual of row k at the current points: sum_j c_j b_j.
        let residual = |points: &[DVec3]| -> Vec<DVec3> {
            rows.iter()
                .map(|row| row.iter().map(|&(q, c)| points[q] * c).sum())
                .collect()
        };
        // A x: the residual change for unknown values x.
        let apply = |x: &[f64]| -> Vec<DVec3> {
            let mut moved = vec![DVec3::ZERO; count];
            for (u, &v) in unknowns.iter().zip(x) {
                moved[u.rank] += u.direction * v;
            }
            rows.iter()
                .map(|row| row.iter().map(|&(q, c)| moved[q] * c).sum())
                .collect()
        };
        // A^T y.
        let apply_t = |y: &[DVec3]| -> Vec<f64> {
            let mut per_point = vec![DVec3::ZERO; count];
            for (row, &yk) in rows.iter().zip(y) {
                for &(q, c) in row {
                    per_point[q] += yk * c;
                }
            }
            unknowns
                .iter()
                .map(|u| per_point[u.rank].dot(u.direction))
                .collect()
        };

        // CGNR: minimise |A x + r0|^2.
        let r0 = residual(&points);
        let mut x = vec![0.0; unknowns.len()];
        let mut g: Vec<f64> = apply_t(&r0).into_iter().map(|v| -v).collect();
        let mut p = g.clone();
        let mut gg: f64 = g.iter().map(|v| v * v).sum();
        let start = gg;
        for _ in 0..(4 * unknowns.len()).min(2000) {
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
        for (u, v) in unknowns.iter().zip(&x) {
            points[u.rank] += u.direction * *v;
        }
        let control = points
            .iter()
            .zip(&weights)
            .map(|(&p, &w)| homogeneous(p, w))
            .collect();
        let mut out = self.clone();
        out.patch = RationalSPatch::new(patch.domain().clone(), patch.depth(), control)
            .expect("same net, finite points");
        out
    }
}
