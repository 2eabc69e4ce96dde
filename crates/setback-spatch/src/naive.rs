//! The textbook evaluator: the baseline the fast paths are measured against.
//!
//! It evaluates paper eq. 1-6 literally, term by term, as a textbook states
//! them and as a first implementation would:
//!
//! * every signed area `sigma_j(p) = (p_j - p) x (p_{j+1} - p) / 2` from the
//!   corners, every `pi_k = prod_{j != k-1, k} sigma_j` as its own product
//!   (`O(m^2)`), `l_k = pi_k / sum_j pi_j`;
//! * for every multi-index `i`, the multinomial `n! / (i_1! .. i_m!)` from
//!   factorials, and `prod_k l_k^{i_k}` with `powf` for all `m` factors
//!   (zero exponents included);
//! * `S = sum w_i b_i B_i / sum w_i B_i` from the affine points and weights.
//!
//! [`NaiveSPatch::jet`] differentiates the same formulas analytically, term
//! by term (product and quotient rules; `O(m^3)` for the embedding's
//! gradient, `O(m^2)` per term). It is for checking and for measuring, not
//! for use: [`RationalSPatch`] gives the same values far faster.

use crate::multi_index::MultiIndexSet;
use crate::spatch::RationalSPatch;
use crate::surface::SurfaceJet;
use glam::{DVec2, DVec3};

/// An S-patch stored as a textbook would: corners, indices, points, weights.
#[derive(Clone, Debug, PartialEq)]
pub struct NaiveSPatch {
    corners: Vec<DVec2>,
    indices: MultiIndexSet,
    points: Vec<DVec3>,
    weights: Vec<f64>,
}

/// `k!` as a float, by a loop.
pub fn factorial(k: usize) -> f64 {
    (1..=k).fold(1.0, |acc, j| acc * j as f64)
}

impl NaiveSPatch {
    /// The same patch as `patch`, in textbook storage.
    pub fn new(patch: &RationalSPatch) -> Self {
        let (points, weights) = (0..patch.control().len())
            .map(|r| patch.point_weight(r))
            .unzip();
        NaiveSPatch {
            corners: patch.domain().corners().to_vec(),
            indices: patch.indices().clone(),
            points,
            weights,
        }
    }

    /// The signed areas `sigma_j(p)` and their gradients.
    fn areas(&self, p: DVec2) -> Vec<(f64, DVec2)> {
        let m = self.corners.len();
        (0..m)
            .map(|j| {
                let (a, b) = (self.corners[j], self.corners[(j + 1) % m]);
                let s = 0.5 * (a - p).perp_dot(b - p);
                (s, 0.5 * DVec2::new(a.y - b.y, b.x - a.x))
            })
            .collect()
    }

    /// The embedding `l(p)` (paper eq. 6), each `pi_k` as its own product.
    pub fn embed(&self, p: DVec2) -> Vec<f64> {
        let m = self.corners.len();
        let sigma = self.areas(p);
        let pi: Vec<f64> = (0..m)
            .map(|k| {
                (0..m)
                    .filter(|&j| j != (k + m - 1) % m && j != k)
                    .map(|j| sigma[j].0)
                    .product()
            })
            .collect();
        let total: f64 = pi.iter().sum();
        pi.iter().map(|v| v / total).collect()
    }

    /// The embedding and its gradient, by the product and quotient rules.
    pub fn embed_with_gradient(&self, p: DVec2) -> Vec<(f64, DVec2)> {
        let m = self.corners.len();
        let sigma = self.areas(p);
        let skip = |k: usize, j: usize| j == (k + m - 1) % m || j == k;
        let pi: Vec<(f64, DVec2)> = (0..m)
            .map(|k| {
                let value: f64 = (0..m)
                    .filter(|&j| !skip(k, j))
                    .map(|j| sigma[j].0)
                    .product();
                let grad: DVec2 = (0..m)
                    .filter(|&j| !skip(k, j))
                    .map(|j| {
                        let rest: f64 = (0..m)
                            .filter(|&i| !skip(k, i) && i != j)
                            .map(|i| sigma[i].0)
                            .product();
                        sigma[j].1 * rest
                    })
                    .sum();
                (value, grad)
            })
            .collect();
        let total: f64 = pi.iter().map(|v| v.0).sum();
        let total_grad: DVec2 = pi.iter().map(|v| v.1).sum();
        pi.iter()
            .map(|&(v, g)| (v / total, (g * total - total_grad * v) / (total * total)))
            .collect()
    }

    /// The surface point at `p`, term by term.
    pub fn point(&self, p: DVec2) -> DVec3 {
        let l = self.embed(p);
        let n = self.indices.depth();
        let mut numerator = DVec3::ZERO;
        let mut denominator = 0.0;
        for (r, i) in self.indices.iter().enumerate() {
            let mut basis = factorial(n);
            for &e in i {
                basis /= factorial(e as usize);
            }
            for (k, &e) in i.iter().enumerate() {
                basis *= l[k].powf(e as f64);
            }
            numerator += self.points[r] * (self.weights[r] * basis);
            denominator += self.weights[r] * basis;
        }
        numerator / denominator
    }

    /// Point and partials, every term differentiated analytically.
    pub fn jet(&self, p: DVec2) -> SurfaceJet {
        let l = self.embed_with_gradient(p);
        let n = self.indices.depth();
        let (mut num, mut num_x, mut num_y) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
        let (mut den, mut den_grad) = (0.0, DVec2::ZERO);
        for (r, i) in self.indices.iter().enumerate() {
            let mut multi = factorial(n);
            for &e in i {
                multi /= factorial(e as usize);
            }
            let mut basis = multi;
            for (k, &e) in i.iter().enumerate() {
                basis *= l[k].0.powf(e as f64);
            }
            // d/dp prod_k l_k^{i_k} = sum_k i_k l_k^{i_k-1} grad l_k prod_{j != k} l_j^{i_j}.
            let mut grad = DVec2::ZERO;
            for (k, &e) in i.iter().enumerate() {
                if e == 0 {
                    continue;
                }
                let mut rest = multi * e as f64 * l[k].0.powf(e as f64 - 1.0);
                for (j, &f) in i.iter().enumerate() {
                    if j != k {
                        rest *= l[j].0.powf(f as f64);
                    }
                }
                grad += l[k].1 * rest;
            }
            let w = self.weights[r];
            num += self.points[r] * (w * basis);
            num_x += self.points[r] * (w * grad.x);
            num_y += self.points[r] * (w * grad.y);
            den += w * basis;
            den_grad += grad * w;
        }
        SurfaceJet {
            point: num / den,
            du: (num_x * den - num * den_grad.x) / (den * den),
            dv: (num_y * den - num * den_grad.y) / (den * den),
        }
    }
}
