//! The `f64` fast path of S-patch evaluation (internal).
//!
//! The generic evaluator ([`crate::RationalSPatch::homogeneous`]) walks the
//! multi-indices in rank order with a variable-length run of exponents per
//! term. This module evaluates the same sums with the terms regrouped by
//! their number `c` of non-zero exponents (so the inner product loop has a
//! fixed length per group), and, for batches, for several domain points at
//! once (structure of arrays: every step is the same for all points, so it
//! vectorises across points): 8 points for positions and for jets (value
//! and exact x-, y-partials in forward mode). On x86-64 CPUs with AVX2 and
//! FMA (detected at run time, no build flags) the sums are written with
//! intrinsics and the rest is compiled for those features, and where the
//! CPU has AVX-512 too the jets' sums take a chunk in one register
//! ([`JetKernel`]: the same jets bit for bit); elsewhere a portable copy
//! without fused multiply-adds runs. Jets sum a patch's gradient instead
//! of its terms ([`gradient`]): the whole patch's, or near a side that of
//! the terms near it (`RationalSPatch::sampled_side_jets_into`).
//!
//! The operation count is [`crate::spatch::position_flops`].

#![allow(clippy::needless_range_loop)] // lane loops read best indexed

use crate::domain::DomainPolygon;
use crate::multi_index::MultiIndexSet;
use crate::surface::{Jacobian, SurfaceJet};
use glam::{DVec2, DVec3, DVec4};
use smallvec::SmallVec;

/// Points evaluated together by the batch kernel.
pub(crate) const LANES: usize = 8;

/// Sizes up to which the one-point kernel keeps its buffers on the stack.
#[cfg(target_arch = "x86_64")]
const SMALL_SIDES: usize = 32;
#[cfg(target_arch = "x86_64")]
const SMALL_POWERS: usize = 128;

/// The terms of `sum_i C(n,i) c_i l^i` regrouped by their number of
/// non-zero exponents.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TermLayout {
    pub sides: usize,
    pub depth: usize,
    /// Number of terms with `c = 1, 2, ..` non-zero exponents.
    pub group_sizes: Vec<usize>,
    /// `c` power-table slots per term, in term order: `k * n + e - 1` for `l_k^e`.
    pub factors: Vec<u32>,
    /// The rank of each term, in term order.
    pub order: Vec<u32>,
}

impl TermLayout {
    /// The layout of all the terms of `indices`, in rank order within a
    /// group.
    pub fn new(indices: &MultiIndexSet) -> Self {
        let (m, n) = (indices.sides(), indices.depth());
        let cmax = m.min(n).max(1);
        let nonzero = |r: usize| indices.get(r).iter().filter(|&&e| e > 0).count();
        // The ranks of each group, then each term's slots in that order.
        let mut groups: Vec<Vec<u32>> = vec![Vec::new(); cmax];
        for r in 0..indices.len() {
            groups[nonzero(r) - 1].push(r as u32);
        }
        let order: Vec<u32> = groups.concat();
        let mut factors = Vec::with_capacity(
            groups
                .iter()
                .enumerate()
                .map(|(c, g)| (c + 1) * g.len())
                .sum(),
        );
        for &r in &order {
            let slots = indices
                .get(r as usize)
                .iter()
                .enumerate()
                .filter(|(_, &e)| e > 0);
            factors.extend(slots.map(|(k, &e)| (k * n + e as usize - 1) as u32));
        }
        TermLayout {
            sides: m,
            depth: n,
            group_sizes: groups.iter().map(Vec::len).collect(),
            factors,
            order,
        }
    }

    /// `multinomial(i) * control[i]` in term order.
    pub fn coefficients(&self, indices: &MultiIndexSet, control: &[DVec4]) -> Vec<[f64; 4]> {
        self.order
            .iter()
            .map(|&r| (control[r as usize] * indices.multinomials()[r as usize]).to_array())
            .collect()
    }
}

#[inline(always)]
fn madd<const F: bool>(a: f64, b: f64, c: f64) -> f64 {
    if F {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// The embedding `l(p)` of `L` points into `powers[k * n]` and the powers
/// `l_k^e` into `powers[k * n + e - 1]`, the same arithmetic as
/// [`crate::DomainPolygon::embed_into`].
#[inline(always)]
fn embed_powers<const L: usize, const F: bool>(
    origin: DVec2,
    areas: &[[f64; 3]],
    depth: usize,
    x: &[f64; L],
    y: &[f64; L],
    sigma: &mut [[f64; L]],
    powers: &mut [[f64; L]],
) {
    let m = areas.len();
    let n = depth;
    let mut xo = [0.0; L];
    let mut yo = [0.0; L];
    for l in 0..L {
        xo[l] = x[l] - origin.x;
        yo[l] = y[l] - origin.y;
    }
    for (s, a) in sigma.iter_mut().zip(areas) {
        for l in 0..L {
            s[l] = madd::<F>(yo[l], a[2], madd::<F>(xo[l], a[1], a[0]));
        }
    }
    let mut prefix = [1.0; L];
    for k in 1..m {
        powers[k * n] = prefix;
        let s = &sigma[k - 1];
        for l in 0..L {
            prefix[l] *= s[l];
        }
    }
    let mut suffix = [1.0; L];
    for k in (1..m).rev() {
        let s = &sigma[k];
        let p = &mut powers[k * n];
        for l in 0..L {
            p[l] *= suffix[l];
            suffix[l] *= s[l];
        }
    }
    let mut p0 = [1.0; L];
    for s in &sigma[1..m - 1] {
        for l in 0..L {
            p0[l] *= s[l];
        }
    }
    powers[0] = p0;
    let mut total = [0.0; L];
    for k in 0..m {
        let p = &powers[k * n];
        for l in 0..L {
            total[l] += p[l];
        }
    }
    let mut inverse = [0.0; L];
    for l in 0..L {
        inverse[l] = 1.0 / total[l];
    }
    for k in 0..m {
        let base = k * n;
        let mut lk = powers[base];
        for l in 0..L {
            lk[l] *= inverse[l];
        }
        powers[base] = lk;
        let mut pe = lk;
        for e in 1..n {
            for l in 0..L {
                pe[l] *= lk[l];
            }
            powers[base + e] = pe;
        }
    }
}

/// `H = sum_r coeffs[r] * prod powers[factors]` for `L` points.
#[inline(always)]
fn sum_terms_lanes<const L: usize, const F: bool>(
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    powers: &[[f64; L]],
) -> [[f64; L]; 4] {
    let mut acc = [[0.0; L]; 4];
    let mut t = 0;
    let mut f = 0;
    #[inline(always)]
    fn add<const L: usize, const F: bool>(acc: &mut [[f64; L]; 4], term: &[f64; L], c: &[f64; 4]) {
        for (a, &cc) in acc.iter_mut().zip(c) {
            for l in 0..L {
                a[l] = madd::<F>(term[l], cc, a[l]);
            }
        }
    }
    for (ci, &count) in layout.group_sizes.iter().enumerate() {
        let c = ci + 1;
        let fs = &layout.factors[f..f + c * count];
        let cs = &coeffs[t..t + count];
        match c {
            1 => {
                for (fi, cc) in fs.iter().zip(cs) {
                    add::<L, F>(&mut acc, &powers[*fi as usize], cc);
                }
            }
            2 => {
                for (fi, cc) in fs.chunks_exact(2).zip(cs) {
                    let (a, b) = (&powers[fi[0] as usize], &powers[fi[1] as usize]);
                    let mut term = [0.0; L];
                    for l in 0..L {
                        term[l] = a[l] * b[l];
                    }
                    add::<L, F>(&mut acc, &term, cc);
                }
            }
            3 => {
                for (fi, cc) in fs.chunks_exact(3).zip(cs) {
                    let (a, b, d) = (
                        &powers[fi[0] as usize],
                        &powers[fi[1] as usize],
                        &powers[fi[2] as usize],
                    );
                    let mut term = [0.0; L];
                    for l in 0..L {
                        term[l] = a[l] * b[l] * d[l];
                    }
                    add::<L, F>(&mut acc, &term, cc);
                }
            }
            _ => {
                for (fi, cc) in fs.chunks_exact(c).zip(cs) {
                    let mut term = powers[fi[0] as usize];
                    for &g in &fi[1..] {
                        let p = &powers[g as usize];
                        for l in 0..L {
                            term[l] *= p[l];
                        }
                    }
                    add::<L, F>(&mut acc, &term, cc);
                }
            }
        }
        t += count;
        f += c * count;
    }
    acc
}

/// One point: the terms accumulate into two alternating `[f64; 4]`
/// accumulators (the compiler keeps each in one vector register).
#[inline(always)]
fn sum_terms_single<const F: bool>(
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    powers: &[[f64; 1]],
) -> [f64; 4] {
    let mut acc = [[0.0; 4]; 2];
    let mut t = 0;
    let mut f = 0;
    for (ci, &count) in layout.group_sizes.iter().enumerate() {
        let c = ci + 1;
        let fs = &layout.factors[f..f + c * count];
        for (j, (fi, cc)) in fs.chunks_exact(c).zip(&coeffs[t..t + count]).enumerate() {
            let mut term = powers[fi[0] as usize][0];
            for &g in &fi[1..] {
                term *= powers[g as usize][0];
            }
            let a = &mut acc[j & 1];
            for q in 0..4 {
                a[q] = madd::<F>(term, cc[q], a[q]);
            }
        }
        t += count;
        f += c * count;
    }
    [
        acc[0][0] + acc[1][0],
        acc[0][1] + acc[1][1],
        acc[0][2] + acc[1][2],
        acc[0][3] + acc[1][3],
    ]
}

#[inline(always)]
fn homogeneous_one<const F: bool>(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    p: DVec2,
) -> [f64; 4] {
    let areas = domain.areas();
    let m = areas.len();
    let mut sigma: SmallVec<[[f64; 1]; 32]> = SmallVec::from_elem([0.0], m);
    let mut powers: SmallVec<[[f64; 1]; 128]> = SmallVec::from_elem([0.0], m * layout.depth);
    embed_powers::<1, F>(
        domain.origin(),
        areas,
        layout.depth,
        &[p.x],
        &[p.y],
        &mut sigma,
        &mut powers,
    );
    sum_terms_single::<F>(layout, coeffs, &powers)
}

#[inline(always)]
fn points_impl<const F: bool>(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    ps: &[DVec2],
    out: &mut [DVec3],
) {
    let areas = domain.areas();
    let m = areas.len();
    let mut sigma = vec![[0.0; LANES]; m];
    let mut powers = vec![[0.0; LANES]; m * layout.depth];
    let mut chunks = ps.chunks_exact(LANES);
    let mut outs = out.chunks_exact_mut(LANES);
    for (pc, oc) in (&mut chunks).zip(&mut outs) {
        let mut x = [0.0; LANES];
        let mut y = [0.0; LANES];
        for l in 0..LANES {
            x[l] = pc[l].x;
            y[l] = pc[l].y;
        }
        embed_powers::<LANES, F>(
            domain.origin(),
            areas,
            layout.depth,
            &x,
            &y,
            &mut sigma,
            &mut powers,
        );
        let h = sum_terms_lanes::<LANES, F>(layout, coeffs, &powers);
        for l in 0..LANES {
            oc[l] = DVec3::new(h[0][l] / h[3][l], h[1][l] / h[3][l], h[2][l] / h[3][l]);
        }
    }
    for (p, o) in chunks.remainder().iter().zip(outs.into_remainder()) {
        let h = homogeneous_one::<F>(domain, layout, coeffs, *p);
        *o = DVec3::new(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn points_avx2(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    ps: &[DVec2],
    out: &mut [DVec3],
) {
    let areas = domain.areas();
    let m = areas.len();
    let mut sigma = vec![[0.0; LANES]; m];
    let mut powers = vec![[0.0; LANES]; m * layout.depth];
    let mut chunks = ps.chunks_exact(LANES);
    let mut outs = out.chunks_exact_mut(LANES);
    for (pc, oc) in (&mut chunks).zip(&mut outs) {
        let mut x = [0.0; LANES];
        let mut y = [0.0; LANES];
        for l in 0..LANES {
            x[l] = pc[l].x;
            y[l] = pc[l].y;
        }
        embed_powers::<LANES, true>(
            domain.origin(),
            areas,
            layout.depth,
            &x,
            &y,
            &mut sigma,
            &mut powers,
        );
        let h = avx2::sum_terms8(layout, coeffs, &powers);
        for l in 0..LANES {
            oc[l] = DVec3::new(h[0][l] / h[3][l], h[1][l] / h[3][l], h[2][l] / h[3][l]);
        }
    }
    for (p, o) in chunks.remainder().iter().zip(outs.into_remainder()) {
        let h = homogeneous_avx2(domain, layout, coeffs, *p);
        *o = DVec3::new(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn homogeneous_avx2(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    p: DVec2,
) -> [f64; 4] {
    let areas = domain.areas();
    let m = areas.len();
    let count = m * layout.depth;
    if m <= SMALL_SIDES && count <= SMALL_POWERS {
        // Fixed-size stack buffers: no heap, and no move of a large inline vector.
        let mut sigma = [[0.0; 1]; SMALL_SIDES];
        let mut powers = [[0.0; 1]; SMALL_POWERS];
        embed_powers::<1, true>(
            domain.origin(),
            areas,
            layout.depth,
            &[p.x],
            &[p.y],
            &mut sigma[..m],
            &mut powers[..count],
        );
        avx2::sum_terms1(layout, coeffs, &powers[..count])
    } else {
        let mut sigma = vec![[0.0; 1]; m];
        let mut powers = vec![[0.0; 1]; count];
        embed_powers::<1, true>(
            domain.origin(),
            areas,
            layout.depth,
            &[p.x],
            &[p.y],
            &mut sigma,
            &mut powers,
        );
        avx2::sum_terms1(layout, coeffs, &powers)
    }
}

/// The sums written with AVX2 + FMA intrinsics: the compiler's own
/// vectorisation of the portable loops shuffles more than it computes.
#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx512::compensated_sums_pair;
pub(crate) mod gradient; // the whole patch's jets from its gradient (Euler's identity)

/// Dot2 (Ogita, Rump and Oishi's compensated dot product, as
/// `accurate::dot::Dot2` computes it) of `sum_r term_r * c_r` for each of
/// the 4 homogeneous coordinates of `c_r` and each of the term's value and
/// two partials: the coordinates in the lanes of an AVX2 register, lane for
/// lane the operations of `Dot2` (an exact product by one fused
/// multiply-add, Knuth's two-sum, the errors summed plainly), so the sums
/// are the same bit for bit (`spatch`'s
/// `compensated_sums_agree_with_and_without_hardware_fma`).
///
/// # Safety
/// AVX2 and FMA must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(crate) unsafe fn compensated_sums_avx2(
    terms: impl Iterator<Item = (DVec4, crate::Dual2)>,
) -> [crate::Dual2; 4] {
    use std::arch::x86_64::*;
    let zero = _mm256_setzero_pd();
    // Dot2's running sum and the sum of its errors, for v, x and y.
    let (mut p, mut r) = ([zero; 3], [zero; 3]);
    for (c, term) in terms {
        let c = c.to_array();
        let b = _mm256_loadu_pd(c.as_ptr());
        for (k, t) in [term.v, term.x, term.y].into_iter().enumerate() {
            let a = _mm256_set1_pd(t);
            let h = _mm256_mul_pd(a, b);
            let product_error = _mm256_fmsub_pd(a, b, h);
            let sum = _mm256_add_pd(p[k], h);
            let z = _mm256_sub_pd(sum, p[k]);
            let sum_error = _mm256_add_pd(
                _mm256_sub_pd(p[k], _mm256_sub_pd(sum, z)),
                _mm256_sub_pd(h, z),
            );
            r[k] = _mm256_add_pd(_mm256_add_pd(r[k], product_error), sum_error);
            p[k] = sum;
        }
    }
    let mut out = [[0.0; 4]; 3];
    for k in 0..3 {
        _mm256_storeu_pd(out[k].as_mut_ptr(), _mm256_add_pd(r[k], p[k]));
    }
    std::array::from_fn(|q| crate::Dual2 {
        v: out[0][q],
        x: out[1][q],
        y: out[2][q],
    })
}

/// Whether the AVX2 + FMA copies can run here.
#[inline]
pub(crate) fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The homogeneous point at one domain point.
pub(crate) fn homogeneous(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    p: DVec2,
) -> [f64; 4] {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        // SAFETY: the CPU has the features the function was compiled for.
        return unsafe { homogeneous_avx2(domain, layout, coeffs, p) };
    }
    homogeneous_one::<false>(domain, layout, coeffs, p)
}

/// Surface points at many domain points (`out.len() == ps.len()`).
pub(crate) fn points(
    domain: &DomainPolygon,
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    ps: &[DVec2],
    out: &mut [DVec3],
) {
    assert_eq!(ps.len(), out.len(), "one output per domain point");
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        // SAFETY: the CPU has the features the function was compiled for.
        unsafe { points_avx2(domain, layout, coeffs, ps, out) };
        return;
    }
    points_impl::<false>(domain, layout, coeffs, ps, out)
}

/// How a chunk's power table becomes `H` and its partials (the gradient
/// form, [`gradient::GradientSums`]).
pub(crate) trait JetSums {
    /// The sides and depth of the power tables it reads.
    fn shape(&self) -> (usize, usize);

    /// The monomials of a chunk ([`gradient::GradientLayout::monomials`]).
    fn monomials(&self) -> usize;

    /// `H`, `H_x`, `H_y` at a chunk's points from its power table, by
    /// `kernel`, and from the chunk's monomials where the caller has them
    /// tabulated (the same values bit for bit: they are the same products).
    ///
    /// # Safety
    /// `kernel` must run on this CPU.
    unsafe fn sums(
        &mut self,
        kernel: JetKernel,
        powers: &[DualLanes<JET_LANES>],
        monomials: Option<&[[f64; JET_LANES]]>,
    ) -> [DualLanes<JET_LANES>; 4];
}

/// Lanes of the batched jet kernel: one AVX-512 register, two AVX2 ones.
pub(crate) const JET_LANES: usize = 8;

/// The instruction sets the jet kernel is written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JetKernel {
    /// AVX-512F (with AVX2 and FMA): a chunk's 8 points in one register.
    Avx512,
    /// AVX2 and FMA: a chunk's points in two halves of 4.
    Avx2,
    /// Plain Rust without fused multiply-adds.
    Portable,
}

impl JetKernel {
    /// Every kernel, best first.
    const ALL: [JetKernel; 3] = [JetKernel::Avx512, JetKernel::Avx2, JetKernel::Portable];

    /// Whether this CPU runs the kernel.
    fn runs_here(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            JetKernel::Avx512 => has_avx2_fma() && std::arch::is_x86_feature_detected!("avx512f"),
            JetKernel::Avx2 => has_avx2_fma(),
            JetKernel::Portable => true,
            #[cfg(not(target_arch = "x86_64"))]
            JetKernel::Avx512 => false,
        }
    }

    /// The best kernel this CPU runs.
    pub(crate) fn detected() -> JetKernel {
        Self::ALL
            .into_iter()
            .find(|k| k.runs_here())
            .expect("the portable kernel runs anywhere")
    }

    /// The kernels this CPU runs, best first.
    #[cfg(test)]
    fn available() -> impl Iterator<Item = JetKernel> {
        Self::ALL.into_iter().filter(|k| k.runs_here())
    }
}

/// A power-table entry of the jet kernel: value and x-, y-partials for `L` points.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub(crate) struct DualLanes<const L: usize> {
    pub v: [f64; L],
    pub x: [f64; L],
    pub y: [f64; L],
}

impl<const L: usize> DualLanes<L> {
    const ONE: Self = DualLanes {
        v: [1.0; L],
        x: [0.0; L],
        y: [0.0; L],
    };
    const ZERO: Self = DualLanes {
        v: [0.0; L],
        x: [0.0; L],
        y: [0.0; L],
    };

    #[inline(always)]
    fn mul<const F: bool>(&self, o: &Self) -> Self {
        let mut r = Self::ZERO;
        for l in 0..L {
            r.v[l] = self.v[l] * o.v[l];
            r.x[l] = madd::<F>(self.x[l], o.v[l], self.v[l] * o.x[l]);
            r.y[l] = madd::<F>(self.y[l], o.v[l], self.v[l] * o.y[l]);
        }
        r
    }
}

/// [`embed_powers`] carrying exact first partials (forward mode): the
/// embedding and `l_k^e` with their x- and y-derivatives.
#[inline(always)]
fn embed_powers_jet<const L: usize, const F: bool>(
    origin: DVec2,
    areas: &[[f64; 3]],
    depth: usize,
    x: &[f64; L],
    y: &[f64; L],
    sigma: &mut [DualLanes<L>],
    powers: &mut [DualLanes<L>],
) {
    let m = areas.len();
    let n = depth;
    for (s, a) in sigma.iter_mut().zip(areas) {
        for l in 0..L {
            s.v[l] = madd::<F>(
                y[l] - origin.y,
                a[2],
                madd::<F>(x[l] - origin.x, a[1], a[0]),
            );
            s.x[l] = a[1];
            s.y[l] = a[2];
        }
    }
    let mut prefix = DualLanes::<L>::ONE;
    for k in 1..m {
        powers[k * n] = prefix;
        prefix = prefix.mul::<F>(&sigma[k - 1]);
    }
    let mut suffix = DualLanes::<L>::ONE;
    for k in (1..m).rev() {
        powers[k * n] = powers[k * n].mul::<F>(&suffix);
        suffix = suffix.mul::<F>(&sigma[k]);
    }
    let mut p0 = DualLanes::<L>::ONE;
    for s in &sigma[1..m - 1] {
        p0 = p0.mul::<F>(s);
    }
    powers[0] = p0;
    let mut total = DualLanes::<L>::ZERO;
    for k in 0..m {
        let p = &powers[k * n];
        for l in 0..L {
            total.v[l] += p.v[l];
            total.x[l] += p.x[l];
            total.y[l] += p.y[l];
        }
    }
    let mut inverse = DualLanes::<L>::ZERO;
    for l in 0..L {
        let r = 1.0 / total.v[l];
        inverse.v[l] = r;
        inverse.x[l] = -total.x[l] * r * r;
        inverse.y[l] = -total.y[l] * r * r;
    }
    for k in 0..m {
        let base = k * n;
        let lk = powers[base].mul::<F>(&inverse);
        powers[base] = lk;
        let mut pe = lk;
        for e in 1..n {
            pe = pe.mul::<F>(&lk);
            powers[base + e] = pe;
        }
    }
}

/// The lanes of chunk `pc` (at most `L` points): a short last chunk
/// repeats its last point in the idle lanes.
#[inline(always)]
fn chunk_lanes<const L: usize>(pc: &[DVec2]) -> ([f64; L], [f64; L]) {
    let mut x = [0.0; L];
    let mut y = [0.0; L];
    for l in 0..L {
        let p = pc[l.min(pc.len() - 1)];
        x[l] = p.x;
        y[l] = p.y;
    }
    (x, y)
}

/// The jet of `H.xyz / H.w` at a chunk's lanes from `H` and its
/// partials: the point, `S_x` and `S_y`, each by coordinate, lane by
/// lane, the lanes side by side (`tests::chunk_outputs_project_lane_by_lane`).
#[inline(always)]
fn project<const L: usize>(h: &[DualLanes<L>; 4]) -> [[[f64; L]; 3]; 3] {
    let w = &h[3];
    // Plain loops: `array::from_fn` is not inlined here.
    let mut inv = [0.0; L];
    for l in 0..L {
        inv[l] = 1.0 / w.v[l];
    }
    let (mut point, mut du, mut dv) = ([[0.0; L]; 3], [[0.0; L]; 3], [[0.0; L]; 3]);
    for k in 0..3 {
        for l in 0..L {
            point[k][l] = h[k].v[l] * inv[l];
            du[k][l] = (h[k].x[l] - point[k][l] * w.x[l]) * inv[l];
            dv[k][l] = (h[k].y[l] - point[k][l] * w.y[l]) * inv[l];
        }
    }
    [point, du, dv]
}

/// `a x b` lane by lane, as `DVec3::cross` computes it, and its squared
/// length as `DVec3::length_squared` does.
#[inline(always)]
fn jacobian_lanes<const L: usize>(a: &[[f64; L]; 3], b: &[[f64; L]; 3]) -> [[f64; L]; 4] {
    let mut c = [[0.0; L]; 4];
    for l in 0..L {
        c[0][l] = a[1][l] * b[2][l] - b[1][l] * a[2][l];
        c[1][l] = a[2][l] * b[0][l] - b[2][l] * a[0][l];
        c[2][l] = a[0][l] * b[1][l] - b[0][l] * a[1][l];
        c[3][l] = c[0][l] * c[0][l] + c[1][l] * c[1][l] + c[2][l] * c[2][l];
    }
    c
}

/// [`project`] by `kernel`'s instructions: the same bits.
#[inline(always)]
fn project_by(kernel: JetKernel, h: &[DualLanes<JET_LANES>; 4]) -> [[[f64; JET_LANES]; 3]; 3] {
    match kernel {
        // SAFETY: `kernel` runs here (see the callers), and it has AVX2.
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx2 | JetKernel::Avx512 => unsafe { avx2::project8(h) },
        _ => project(h),
    }
}

/// [`jacobian_lanes`] by `kernel`'s instructions: the same bits.
#[inline(always)]
fn jacobians_by(
    kernel: JetKernel,
    a: &[[f64; JET_LANES]; 3],
    b: &[[f64; JET_LANES]; 3],
) -> [[f64; JET_LANES]; 4] {
    match kernel {
        // SAFETY: as in `project_by`.
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx2 | JetKernel::Avx512 => unsafe { avx2::jacobians8(a, b) },
        _ => jacobian_lanes(a, b),
    }
}

/// What the jet kernel makes of a point from its chunk's sums: its jet, or
/// its Jacobian alone.
pub(crate) trait ChunkSample: Sized {
    /// A chunk's sums `h` made samples into `out` (its first `out.len()`
    /// lanes) by `kernel`'s instructions (the same bits by every kernel).
    fn from_lanes(kernel: JetKernel, h: &[DualLanes<JET_LANES>; 4], out: &mut [Self]);
}

impl ChunkSample for SurfaceJet {
    #[inline(always)]
    fn from_lanes(kernel: JetKernel, h: &[DualLanes<JET_LANES>; 4], out: &mut [Self]) {
        let [point, du, dv] = project_by(kernel, h);
        let lane = |a: &[[f64; JET_LANES]; 3], l: usize| DVec3::new(a[0][l], a[1][l], a[2][l]);
        for (l, o) in out.iter_mut().enumerate() {
            *o = SurfaceJet {
                point: lane(&point, l),
                du: lane(&du, l),
                dv: lane(&dv, l),
            };
        }
    }
}

impl ChunkSample for Jacobian {
    /// `S_x x S_y` ([`SurfaceJet::cross`] of the jet, bit for bit) with its
    /// squared length.
    #[inline(always)]
    fn from_lanes(kernel: JetKernel, h: &[DualLanes<JET_LANES>; 4], out: &mut [Self]) {
        let [_, du, dv] = project_by(kernel, h);
        let [x, y, z, squared] = jacobians_by(kernel, &du, &dv);
        for (l, o) in out.iter_mut().enumerate() {
            *o = Jacobian {
                cross: DVec3::new(x[l], y[l], z[l]),
                length_squared: squared[l],
            };
        }
    }
}

/// Where the jet kernel puts its samples, one per point, and, if asked
/// for, the denominators.
pub(crate) struct ChunkOut<'a, T> {
    samples: &'a mut [T],
    denominators: Option<&'a mut [f64]>,
}

impl<'a, T: ChunkSample> ChunkOut<'a, T> {
    /// Into `samples` and, one per sample, `denominators`.
    pub fn new(samples: &'a mut [T], denominators: Option<&'a mut [f64]>) -> Self {
        if let Some(d) = &denominators {
            assert_eq!(samples.len(), d.len(), "one denominator per domain point");
        }
        ChunkOut {
            samples,
            denominators,
        }
    }

    /// The points there is room for.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Chunk `c`'s sums `h`, its points from `c L` on, made samples and
    /// denominators.
    #[inline(always)]
    fn store(&mut self, kernel: JetKernel, h: &[DualLanes<JET_LANES>; 4], c: usize) {
        let at = c * JET_LANES..(c * JET_LANES + JET_LANES).min(self.len());
        T::from_lanes(kernel, h, &mut self.samples[at.clone()]);
        if let Some(d) = self.denominators.as_deref_mut() {
            for (w, v) in d[at].iter_mut().zip(&h[3].v) {
                *w = *v;
            }
        }
    }
}

/// Jets (and denominators) at `ps` by `sums`, each chunk's power table
/// from its points (fused multiply-adds with `F`), into `out`.
#[inline(always)]
fn jets_impl<const F: bool, S: JetSums, T: ChunkSample>(
    kernel: JetKernel,
    domain: &DomainPolygon,
    sums: &mut S,
    ps: &[DVec2],
    out: &mut ChunkOut<'_, T>,
) {
    const L: usize = JET_LANES;
    let areas = domain.areas();
    let depth = sums.shape().1;
    let mut sigma = vec![DualLanes::<L>::ZERO; areas.len()];
    let mut powers = vec![DualLanes::<L>::ZERO; areas.len() * depth];
    for (c, pc) in ps.chunks(L).enumerate() {
        let (x, y) = chunk_lanes::<L>(pc);
        let origin = domain.origin();
        embed_powers_jet::<L, F>(origin, areas, depth, &x, &y, &mut sigma, &mut powers);
        // SAFETY: `kernel` runs here (see the callers).
        let h = unsafe { sums.sums(kernel, &powers, None) };
        out.store(kernel, &h, c);
    }
}

/// The power tables of [`jets_impl`] for every chunk of `ps`, one after
/// the other (`m * depth` entries a chunk): the same arithmetic, kept.
#[inline(always)]
fn jet_powers_impl<const F: bool>(
    domain: &DomainPolygon,
    depth: usize,
    ps: &[DVec2],
) -> Vec<DualLanes<JET_LANES>> {
    const L: usize = JET_LANES;
    let areas = domain.areas();
    let stride = areas.len() * depth;
    let mut sigma = vec![DualLanes::<L>::ZERO; areas.len()];
    let mut table = vec![DualLanes::<L>::ZERO; ps.len().div_ceil(L) * stride];
    for (pc, powers) in ps.chunks(L).zip(table.chunks_exact_mut(stride)) {
        let (x, y) = chunk_lanes::<L>(pc);
        embed_powers_jet::<L, F>(domain.origin(), areas, depth, &x, &y, &mut sigma, powers);
    }
    table
}

/// [`jets_impl`] from the power tables of [`jet_powers_impl`] and, unless
/// `monomials` is empty, the monomials of [`jet_monomials`] for the sums'
/// layout.
#[inline(always)]
fn tabulated_jets_impl<S: JetSums, T: ChunkSample>(
    kernel: JetKernel,
    sums: &mut S,
    table: &[DualLanes<JET_LANES>],
    monomials: &[[f64; JET_LANES]],
    out: &mut ChunkOut<'_, T>,
) {
    let ((m, depth), per) = (sums.shape(), sums.monomials());
    for (c, powers) in table.chunks_exact(m * depth).enumerate() {
        let mono = (!monomials.is_empty()).then(|| &monomials[c * per..(c + 1) * per]);
        // SAFETY: as in `jets_impl`.
        let h = unsafe { sums.sums(kernel, powers, mono) };
        out.store(kernel, &h, c);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn jets_avx2<S: JetSums, T: ChunkSample>(
    domain: &DomainPolygon,
    sums: &mut S,
    ps: &[DVec2],
    out: &mut ChunkOut<'_, T>,
) {
    jets_impl::<true, S, T>(JetKernel::Avx2, domain, sums, ps, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn jets_avx512<S: JetSums, T: ChunkSample>(
    domain: &DomainPolygon,
    sums: &mut S,
    ps: &[DVec2],
    out: &mut ChunkOut<'_, T>,
) {
    jets_impl::<true, S, T>(JetKernel::Avx512, domain, sums, ps, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn jet_powers_avx2(
    domain: &DomainPolygon,
    depth: usize,
    ps: &[DVec2],
) -> Vec<DualLanes<JET_LANES>> {
    jet_powers_impl::<true>(domain, depth, ps)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn tabulated_jets_avx2<S: JetSums, T: ChunkSample>(
    sums: &mut S,
    table: &[DualLanes<JET_LANES>],
    monomials: &[[f64; JET_LANES]],
    out: &mut ChunkOut<'_, T>,
) {
    tabulated_jets_impl(JetKernel::Avx2, sums, table, monomials, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn tabulated_jets_avx512<S: JetSums, T: ChunkSample>(
    sums: &mut S,
    table: &[DualLanes<JET_LANES>],
    monomials: &[[f64; JET_LANES]],
    out: &mut ChunkOut<'_, T>,
) {
    tabulated_jets_impl(JetKernel::Avx512, sums, table, monomials, out)
}

/// The power tables of the jet kernel at `ps` for patches of `depth` over
/// `domain`, as [`jets`] computes them on this CPU.
pub(crate) fn jet_powers(
    domain: &DomainPolygon,
    depth: usize,
    ps: &[DVec2],
) -> Vec<DualLanes<JET_LANES>> {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        // SAFETY: the CPU has the features the function was compiled for.
        return unsafe { jet_powers_avx2(domain, depth, ps) };
    }
    jet_powers_impl::<false>(domain, depth, ps)
}

/// The monomials of `layout` at every chunk of a power table of
/// [`jet_powers`], chunk after chunk: what the sums compute from the table
/// each time, the same products.
pub(crate) fn jet_monomials(
    layout: &gradient::GradientLayout,
    table: &[DualLanes<JET_LANES>],
) -> Vec<[f64; JET_LANES]> {
    let (per, chunk) = (layout.monomials(), layout.sides * layout.depth);
    let mut out = vec![[0.0; JET_LANES]; table.len() / chunk * per];
    for (powers, mono) in table.chunks_exact(chunk).zip(out.chunks_exact_mut(per)) {
        layout.monomials_into(powers, mono);
    }
    out
}

/// [`jets`] from the power tables of [`jet_powers`] (same domain, depth
/// and points) and, unless it is empty, the sums' layout's
/// [`jet_monomials`] of them: the same values bit for bit, without the
/// embedding.
pub(crate) fn tabulated_jets(
    sums: &mut impl JetSums,
    table: &[DualLanes<JET_LANES>],
    monomials: &[[f64; JET_LANES]],
    out: &mut ChunkOut<'_, impl ChunkSample>,
) {
    let kernel = JetKernel::detected();
    // SAFETY: the detected kernel runs here.
    unsafe { tabulated_jets_with(kernel, sums, table, monomials, out) }
}

/// [`tabulated_jets`] by `kernel`.
///
/// # Safety
/// `kernel` must run on this CPU.
unsafe fn tabulated_jets_with<S: JetSums, T: ChunkSample>(
    kernel: JetKernel,
    sums: &mut S,
    table: &[DualLanes<JET_LANES>],
    monomials: &[[f64; JET_LANES]],
    out: &mut ChunkOut<'_, T>,
) {
    let (m, depth) = sums.shape();
    let chunks = table.len() / (m * depth);
    assert_eq!(chunks, out.len().div_ceil(JET_LANES), "one table a chunk");
    let tabulated = monomials.len() == chunks * sums.monomials();
    assert!(monomials.is_empty() || tabulated, "the sums' monomials");
    match kernel {
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx512 => tabulated_jets_avx512(sums, table, monomials, out),
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx2 => tabulated_jets_avx2(sums, table, monomials, out),
        _ => tabulated_jets_impl(kernel, sums, table, monomials, out),
    }
}

/// Points and exact first partials (or what `out` keeps of them) at many
/// domain points by `sums`.
pub(crate) fn jets(
    domain: &DomainPolygon,
    sums: &mut impl JetSums,
    ps: &[DVec2],
    out: &mut ChunkOut<'_, impl ChunkSample>,
) {
    // SAFETY: the detected kernel runs here.
    unsafe { jets_with(JetKernel::detected(), domain, sums, ps, out) }
}

/// [`jets`] by `kernel`.
///
/// # Safety
/// `kernel` must run on this CPU.
unsafe fn jets_with<S: JetSums, T: ChunkSample>(
    kernel: JetKernel,
    domain: &DomainPolygon,
    sums: &mut S,
    ps: &[DVec2],
    out: &mut ChunkOut<'_, T>,
) {
    assert_eq!(ps.len(), out.len(), "one output per domain point");
    match kernel {
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx512 => jets_avx512(domain, sums, ps, out),
        #[cfg(target_arch = "x86_64")]
        JetKernel::Avx2 => jets_avx2(domain, sums, ps, out),
        _ => jets_impl::<false, S, T>(kernel, domain, sums, ps, out),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{net_size, random_domain, random_inside, random_patch, TestRng};

    #[test]
    fn portable_and_dispatched_kernels_agree_with_the_generic_evaluator() {
        let mut rng = TestRng::new(30);
        for (m, n) in [
            (3, 1),
            (3, 3),
            (4, 2),
            (5, 4),
            (6, 3),
            (7, 5),
            (12, 3),
            (20, 2),
            (9, 7),
        ] {
            let domain = random_domain(m, &mut rng);
            let patch = random_patch(domain.clone(), n, &mut rng);
            let layout = TermLayout::new(patch.indices());
            let coeffs = layout.coefficients(patch.indices(), patch.control());
            let size = net_size(&patch);
            // 19 points: two full batches and a remainder.
            let ps: Vec<DVec2> = (0..19).map(|_| random_inside(&domain, &mut rng)).collect();
            let mut portable = vec![DVec3::ZERO; ps.len()];
            points_impl::<false>(&domain, &layout, &coeffs, &ps, &mut portable);
            let mut dispatched = vec![DVec3::ZERO; ps.len()];
            points(&domain, &layout, &coeffs, &ps, &mut dispatched);
            let kernel = JetKernel::Portable;
            let gradient_layout = gradient::GradientLayout::new(patch.indices());
            let mut gradient_jets = vec![SurfaceJet::default(); ps.len()];
            let sums = &mut gradient::GradientSums::new(gradient_layout.into(), patch.control());
            let out = &mut ChunkOut::new(&mut gradient_jets, None);
            jets_impl::<false, _, _>(kernel, &domain, sums, &ps, out);
            jet_kernels_agree_bit_for_bit(&patch, &ps, &format!("m {m} n {n}"));
            for (j, &p) in ps.iter().enumerate() {
                let g = patch.homogeneous(p.x, p.y);
                let generic = DVec3::new(g[0], g[1], g[2]) / g[3];
                let one = homogeneous_one::<false>(&domain, &layout, &coeffs, p);
                assert!(
                    (DVec3::new(one[0], one[1], one[2]) / one[3] - generic).length() < 1e-13 * size
                );
                assert!(
                    (homogeneous(&domain, &layout, &coeffs, p)[3] - g[3]).abs()
                        < 1e-13 * g[3].abs()
                );
                assert!(
                    (portable[j] - generic).length() < 1e-13 * size,
                    "m {m} n {n}: portable"
                );
                assert!(
                    (dispatched[j] - generic).length() < 1e-13 * size,
                    "m {m} n {n}: dispatched"
                );
                let (jet, got) = (patch.jet(p), gradient_jets[j]);
                let error = [got.point - jet.point, got.du - jet.du, got.dv - jet.dv];
                assert!(
                    error.iter().all(|e| e.length() < 1e-10 * size),
                    "m {m} n {n}: portable jets {error:?}"
                );
            }
        }
    }

    /// The jet of `H.xyz / H.w` from `H` and its partials, lane `l`, one
    /// lane alone.
    fn project_jet<const L: usize>(h: &[DualLanes<L>; 4], l: usize) -> SurfaceJet {
        let inv = 1.0 / h[3].v[l];
        let point = DVec3::new(h[0].v[l], h[1].v[l], h[2].v[l]) * inv;
        let du = (DVec3::new(h[0].x[l], h[1].x[l], h[2].x[l]) - point * h[3].x[l]) * inv;
        let dv = (DVec3::new(h[0].y[l], h[1].y[l], h[2].y[l]) - point * h[3].y[l]) * inv;
        SurfaceJet { point, du, dv }
    }

    #[test]
    fn chunk_outputs_project_lane_by_lane() {
        let mut rng = TestRng::new(7);
        for _ in 0..200 {
            let mut h = [DualLanes::<JET_LANES>::ZERO; 4];
            for (q, d) in h.iter_mut().enumerate() {
                for l in 0..JET_LANES {
                    let scale = if q == 3 { 1.0 } else { 10.0 };
                    d.v[l] = rng.range(-scale, scale) + if q == 3 { 2.0 } else { 0.0 };
                    d.x[l] = rng.range(-scale, scale);
                    d.y[l] = rng.range(-scale, scale);
                }
            }
            for kernel in JetKernel::available() {
                let mut out = [SurfaceJet::default(); JET_LANES];
                let mut dens = [0.0; JET_LANES];
                ChunkOut::new(&mut out, Some(&mut dens)).store(kernel, &h, 0);
                let mut jacobians = [Jacobian::default(); JET_LANES];
                ChunkOut::new(&mut jacobians, None).store(kernel, &h, 0);
                for (l, o) in out.iter().enumerate() {
                    let one = project_jet(&h, l);
                    let bits = |j: &SurfaceJet| {
                        [j.point, j.du, j.dv].map(|v| v.to_array().map(f64::to_bits))
                    };
                    assert_eq!(bits(o), bits(&one), "{kernel:?} lane {l}");
                    assert_eq!(dens[l].to_bits(), h[3].v[l].to_bits());
                    let bits = |j: Jacobian| {
                        (
                            j.cross.to_array().map(f64::to_bits),
                            j.length_squared.to_bits(),
                        )
                    };
                    let expected = Jacobian::new(one.cross());
                    assert_eq!(bits(jacobians[l]), bits(expected), "{kernel:?} lane {l}");
                }
            }
        }
    }

    /// Every kernel this CPU runs gives the same jets as the best, bit for
    /// bit, from the points and from power tables (with and without their
    /// monomials tabulated), both in the gradient
    /// form of the whole patch and in that of the terms near side 0; the
    /// portable one (without fused multiply-adds) the same as itself both
    /// ways.
    fn jet_kernels_agree_bit_for_bit(patch: &crate::RationalSPatch, ps: &[DVec2], case: &str) {
        let (domain, depth) = (patch.domain(), patch.depth());
        let layouts = [
            gradient::GradientLayout::new(patch.indices()),
            gradient::GradientLayout::near_side(patch.indices(), 0),
        ]
        .map(std::sync::Arc::new);
        let run = |kernel: JetKernel| {
            // The tables of the embedding the kernel computes itself.
            let table = if kernel == JetKernel::Portable {
                jet_powers_impl::<false>(domain, depth, ps)
            } else {
                jet_powers(domain, depth, ps)
            };
            // Each layout's jets from the points, from the tables, and from
            // the tables with their monomials tabulated too.
            let mut jets = [(); 6].map(|_| vec![SurfaceJet::default(); ps.len()]);
            let mut dens = [(); 6].map(|_| vec![0.0; ps.len()]);
            let triples = jets.chunks_mut(3).zip(dens.chunks_mut(3));
            for (layout, (j, d)) in layouts.iter().zip(triples) {
                let sums = &mut gradient::GradientSums::new(layout.clone(), patch.control());
                let monomials = jet_monomials(layout, &table);
                let ([j0, j1, j2], [d0, d1, d2]) = (j, d) else {
                    unreachable!("three of each")
                };
                // SAFETY: `available` lists the kernels that run here.
                unsafe {
                    jets_with(kernel, domain, sums, ps, &mut ChunkOut::new(j0, Some(d0)));
                    let out = &mut ChunkOut::new(j1, Some(d1));
                    tabulated_jets_with(kernel, sums, &table, &[], out);
                    let out = &mut ChunkOut::new(j2, Some(d2));
                    tabulated_jets_with(kernel, sums, &table, &monomials, out);
                }
            }
            (jets, dens)
        };
        let bits = |jets: &[SurfaceJet]| -> Vec<[u64; 9]> {
            jets.iter()
                .map(|j| {
                    let [p, u, v] = [j.point, j.du, j.dv].map(|v| v.to_array().map(f64::to_bits));
                    [p[0], p[1], p[2], u[0], u[1], u[2], v[0], v[1], v[2]]
                })
                .collect()
        };
        let dens_bits = |d: &[f64]| d.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut fused = None;
        for kernel in JetKernel::available() {
            let (jets, dens) = run(kernel);
            for (form, at) in [("whole", 0), ("near side 0", 3)] {
                for from in [at + 1, at + 2] {
                    let tables = format!("{case}: {kernel:?} {form} from tables ({from})");
                    assert_eq!(bits(&jets[at]), bits(&jets[from]), "{tables}");
                    assert_eq!(dens_bits(&dens[at]), dens_bits(&dens[from]), "{tables}");
                }
            }
            if kernel == JetKernel::Portable {
                continue;
            }
            let both = (bits(&jets[0]), bits(&jets[3]));
            match &fused {
                None => fused = Some((kernel, both)),
                Some((best, b)) => assert_eq!(b, &both, "{case}: {kernel:?} vs {best:?}"),
            }
        }
    }
}
