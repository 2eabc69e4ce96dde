//! The jets of a whole S-patch from its gradient in the embedding
//! (Euler's identity), the jet kernel's form for every term.
//!
//! `H(l) = sum_{|i| = n} C(n, i) h_i l^i` is homogeneous of degree `n` in
//! `l`, so with `G_k = (dH / dl_k) / n = sum_{|j| = n - 1} C(n - 1, j)
//! h_{j + e_k} l^j`:
//!
//! ```text
//! H = sum_k l_k G_k,     H_x = n sum_k (l_k)_x G_k,     H_y = n sum_k (l_k)_y G_k.
//! ```
//!
//! The monomials `l^j` are plain numbers, not dual ones: the partials come
//! in once a point through `(l_k)_x, (l_k)_y`. A point costs `4 m C(m + n
//! - 2, n - 1)` multiply-adds for the `G_k` and `12 m` to finish, against
//! `17` operations a term (a dual product and 12 multiply-adds) summing the
//! terms: at `n = 3`, 597 against 952 at `m = 6`, 9032 against 13872 at
//! `m = 16`. Every kernel runs the same operations in the same order (the
//! `G_k` in `j` order, then the sums in `k` order), so the fused ones
//! agree bit for bit (`fast`'s `jet_kernels_agree_bit_for_bit`).

use super::{madd, DualLanes, JetKernel, JetSums, JET_LANES};
use crate::multi_index::{binomial, MultiIndexSet};
use glam::DVec4;
use std::sync::Arc;

/// The monomials `l^j` of degree `n - 1` and, for each `k`, the term
/// `j + e_k` of degree `n` each one's gradient coefficient comes from.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GradientLayout {
    pub sides: usize,
    pub depth: usize,
    /// Monomial `j`'s `n - 1` factors `l_k` (power-table slots `k n`, a
    /// part repeated as often as its exponent, parts in order) are
    /// `factors[(n - 1) j..(n - 1) (j + 1)]`.
    factors: Vec<u32>,
    /// `C(n - 1, j)` per monomial.
    multinomials: Vec<f64>,
    /// The rank of `j + e_k` among the patch's indices, at `k J + j`.
    terms: Vec<u32>,
}

impl GradientLayout {
    /// The layout for the patches of `indices` (depth at least 1).
    pub fn new(indices: &MultiIndexSet) -> Self {
        let (m, n) = (indices.sides(), indices.depth());
        let lower = MultiIndexSet::new(m, n - 1);
        let mut factors = Vec::with_capacity(lower.len() * (n - 1));
        for j in lower.iter() {
            for (k, &e) in j.iter().enumerate() {
                factors.extend(std::iter::repeat_n((k * n) as u32, e as usize));
            }
        }
        let terms = raised_ranks(indices, &lower);
        GradientLayout {
            sides: m,
            depth: n,
            factors,
            multinomials: lower.multinomials().to_vec(),
            terms,
        }
    }

    /// The layout of the terms near side `k` alone
    /// ([`MultiIndexSet::near_side`]): the `n` monomials of degree `n - 1`
    /// in `l_k` and `l_{k+1}`, whose gradient coefficients are exactly those
    /// terms. Every other monomial has a factor that vanishes on side `k`,
    /// so there these sums are the whole patch's to rounding, at `m n`
    /// coefficients instead of `m C(m + n - 2, n - 1)` (test:
    /// `sampled_side_jets_are_the_jets_on_the_side`).
    pub fn near_side(indices: &MultiIndexSet, k: usize) -> Self {
        let (m, n) = (indices.sides(), indices.depth());
        let next = (k + 1) % m;
        // `j = (n - 1 - a) e_k + a e_next`, by `a`.
        let lower: Vec<Vec<u8>> = (0..n)
            .map(|a| {
                let mut j = vec![0u8; m];
                j[k] += (n - 1 - a) as u8;
                j[next] += a as u8;
                j
            })
            .collect();
        let mut factors = Vec::with_capacity(n * (n - 1));
        for j in &lower {
            for (p, &e) in j.iter().enumerate() {
                factors.extend(std::iter::repeat_n((p * n) as u32, e as usize));
            }
        }
        let multinomials = (0..n).map(|a| binomial(n - 1, a) as f64).collect();
        let mut terms = Vec::with_capacity(m * n);
        for raised_part in 0..m {
            for j in &lower {
                let mut raised = j.clone();
                raised[raised_part] += 1;
                let rank = indices.rank(&raised).expect("j + e_k has depth n");
                terms.push(rank as u32);
            }
        }
        GradientLayout {
            sides: m,
            depth: n,
            factors,
            multinomials,
            terms,
        }
    }

    /// Monomials per point.
    pub fn monomials(&self) -> usize {
        self.multinomials.len()
    }

    /// `C(n - 1, j) h_{j + e_k}` at `k J + j`: the coefficients of the `G_k`.
    pub fn coefficients(&self, control: &[DVec4]) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.terms.len());
        self.coefficients_into(control, &mut out);
        out
    }

    /// [`Self::coefficients`] appended to `out`.
    fn coefficients_into(&self, control: &[DVec4], out: &mut Vec<[f64; 4]>) {
        let per = self.monomials();
        for terms in self.terms.chunks_exact(per) {
            let scaled = terms.iter().zip(&self.multinomials);
            out.extend(scaled.map(|(&r, &c)| (control[r as usize] * c).to_array()));
        }
    }

    /// The monomials' values at a chunk's points from its power table, each
    /// the product of its factors in order (1 for depth 1).
    #[inline(always)]
    pub(crate) fn monomials_into<const L: usize>(
        &self,
        powers: &[DualLanes<L>],
        mono: &mut [[f64; L]],
    ) {
        let value = |f: u32| &powers[f as usize].v;
        match self.depth - 1 {
            0 => mono.fill([1.0; L]),
            1 => {
                for (out, &f) in mono.iter_mut().zip(&self.factors) {
                    *out = *value(f);
                }
            }
            2 => {
                for (out, f) in mono.iter_mut().zip(self.factors.chunks_exact(2)) {
                    let (a, b) = (value(f[0]), value(f[1]));
                    for l in 0..L {
                        out[l] = a[l] * b[l];
                    }
                }
            }
            w => {
                for (out, f) in mono.iter_mut().zip(self.factors.chunks_exact(w)) {
                    let mut p = *value(f[0]);
                    for &g in &f[1..] {
                        for l in 0..L {
                            p[l] *= value(g)[l];
                        }
                    }
                    *out = p;
                }
            }
        }
    }
}

/// The rank among `indices` (depth `n`) of `j + e_k` for every part `k`
/// and every `j` of `lower` (depth `n - 1`), at `k J + j`. Adding `e_k`
/// keeps the (lexicographic) order and reaches exactly the indices whose
/// part `k` is at least 1, so for each `k` these are those indices' ranks
/// in increasing order: one scan of the set a part, nothing ranked.
fn raised_ranks(indices: &MultiIndexSet, lower: &MultiIndexSet) -> Vec<u32> {
    let m = indices.sides();
    let mut terms = Vec::with_capacity(m * lower.len());
    for k in 0..m {
        let with_k = indices.iter().enumerate().filter(|(_, i)| i[k] > 0);
        terms.extend(with_k.map(|(r, _)| r as u32));
    }
    debug_assert_eq!(terms.len(), m * lower.len(), "one j + e_k per part and j");
    terms
}

/// `H`, `H_x`, `H_y` at a chunk's points from its monomials and power
/// table: for each `k` in order, `G_k` (one accumulator per homogeneous
/// coordinate, `j` in order) and then `H += l_k G_k` with its partials;
/// the partials times `n` at the end. Portable (fused multiply-adds with
/// `F`); the AVX2 and AVX-512 kernels (`gradient_sum8`) run the same
/// operations.
#[inline(always)]
pub(crate) fn gradient_sum<const L: usize, const F: bool>(
    layout: &GradientLayout,
    coeffs: &[[f64; 4]],
    mono: &[[f64; L]],
    powers: &[DualLanes<L>],
) -> [DualLanes<L>; 4] {
    let per = layout.monomials();
    let mut h = [DualLanes::<L>::ZERO; 4];
    for (k, ck) in coeffs.chunks_exact(per).enumerate() {
        let mut g = [[0.0; L]; 4];
        for (c, mj) in ck.iter().zip(mono) {
            for q in 0..4 {
                for l in 0..L {
                    g[q][l] = madd::<F>(c[q], mj[l], g[q][l]);
                }
            }
        }
        let lk = &powers[k * layout.depth];
        for q in 0..4 {
            for l in 0..L {
                h[q].v[l] = madd::<F>(lk.v[l], g[q][l], h[q].v[l]);
                h[q].x[l] = madd::<F>(lk.x[l], g[q][l], h[q].x[l]);
                h[q].y[l] = madd::<F>(lk.y[l], g[q][l], h[q].y[l]);
            }
        }
    }
    let n = layout.depth as f64;
    for hq in &mut h {
        for l in 0..L {
            hq.x[l] *= n;
            hq.y[l] *= n;
        }
    }
    h
}

/// A whole patch's [`JetSums`] in gradient form: its coefficients, and the
/// scratch of a chunk (its monomials and room for its `G_k`).
pub(crate) struct GradientSums {
    layout: Arc<GradientLayout>,
    coeffs: Vec<[f64; 4]>,
    mono: Vec<[f64; JET_LANES]>,
    g: Vec<[[f64; JET_LANES]; 4]>,
}

impl GradientSums {
    /// The sums of the patch of homogeneous control points `control`.
    pub fn new(layout: Arc<GradientLayout>, control: &[DVec4]) -> Self {
        GradientSums {
            coeffs: layout.coefficients(control),
            mono: vec![[0.0; JET_LANES]; layout.monomials()],
            g: vec![[[0.0; JET_LANES]; 4]; layout.sides],
            layout,
        }
    }

    /// These sums made those of `layout` over `control`, in the memory
    /// they have: the same as [`Self::new`], for a caller that sums
    /// several layouts in turn (a patch's sides).
    pub fn reset(&mut self, layout: Arc<GradientLayout>, control: &[DVec4]) {
        self.coeffs.clear();
        layout.coefficients_into(control, &mut self.coeffs);
        self.mono.resize(layout.monomials(), [0.0; JET_LANES]);
        self.g.resize(layout.sides, [[0.0; JET_LANES]; 4]);
        self.layout = layout;
    }
}

impl JetSums for GradientSums {
    fn shape(&self) -> (usize, usize) {
        (self.layout.sides, self.layout.depth)
    }

    fn monomials(&self) -> usize {
        self.layout.monomials()
    }

    #[inline(always)]
    unsafe fn sums(
        &mut self,
        kernel: JetKernel,
        powers: &[DualLanes<JET_LANES>],
        monomials: Option<&[[f64; JET_LANES]]>,
    ) -> [DualLanes<JET_LANES>; 4] {
        let (layout, coeffs) = (&*self.layout, &self.coeffs[..]);
        let mono = match monomials {
            Some(tabulated) => tabulated,
            None => {
                layout.monomials_into(powers, &mut self.mono);
                &self.mono
            }
        };
        match kernel {
            #[cfg(target_arch = "x86_64")]
            JetKernel::Avx512 => super::avx512::gradient_sum8(layout, coeffs, mono, powers),
            #[cfg(target_arch = "x86_64")]
            JetKernel::Avx2 => {
                super::avx2::gradient_sum8(layout, coeffs, mono, powers, &mut self.g)
            }
            _ => gradient_sum::<JET_LANES, false>(layout, coeffs, mono, powers),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scan gives each `j + e_k` its rank, as ranking it does.
    #[test]
    fn raised_ranks_are_the_ranks() {
        for (m, n) in [(3, 1), (6, 3), (16, 3), (5, 4), (9, 7), (4, 9)] {
            let (indices, lower) = (MultiIndexSet::new(m, n), MultiIndexSet::new(m, n - 1));
            let terms = raised_ranks(&indices, &lower);
            let mut t = terms.iter();
            for k in 0..m {
                for j in lower.iter() {
                    let mut raised = j.to_vec();
                    raised[k] += 1;
                    let rank = indices.rank(&raised).map(|r| r as u32);
                    assert_eq!(t.next().copied(), rank, "m {m} n {n} k {k} j {j:?}");
                }
            }
        }
    }
}
