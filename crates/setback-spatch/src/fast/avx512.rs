//! The jet kernel's gradient sums and the seam check's compensated sums
//! written with AVX-512 intrinsics: the 8 points of a chunk in the lanes
//! of one register, lane for lane the fused multiply-adds of the AVX2
//! sums in the same order, so the jets are the same bit for bit (`fast`'s
//! `jet_kernels_agree_bit_for_bit`).

use super::gradient::GradientLayout;
use super::{DualLanes, JET_LANES};
use std::arch::x86_64::*;

/// A dual number's value and partials for the 8 lanes.
type Dual8 = (__m512d, __m512d, __m512d);

/// The entry's value and partials.
///
/// # Safety
/// AVX-512F must be available.
#[inline(always)]
unsafe fn load(e: &DualLanes<JET_LANES>) -> Dual8 {
    (
        _mm512_loadu_pd(e.v.as_ptr()),
        _mm512_loadu_pd(e.x.as_ptr()),
        _mm512_loadu_pd(e.y.as_ptr()),
    )
}

/// The sums `acc` of the 4 homogeneous coordinates, stored.
///
/// # Safety
/// AVX-512F must be available.
#[inline(always)]
unsafe fn store(acc: &[Dual8; 4]) -> [DualLanes<JET_LANES>; 4] {
    let mut out = [DualLanes::<JET_LANES>::ZERO; 4];
    for (o, (v, x, y)) in out.iter_mut().zip(acc) {
        _mm512_storeu_pd(o.v.as_mut_ptr(), *v);
        _mm512_storeu_pd(o.x.as_mut_ptr(), *x);
        _mm512_storeu_pd(o.y.as_mut_ptr(), *y);
    }
    out
}

/// [`super::compensated_sums_avx2`] of two points' terms at once: the first
/// point's four homogeneous coordinates in the low half of each register,
/// the second's in the high half, lane for lane the same operations (Dot2),
/// so each point's sums are its own bit for bit (`testing`'s
/// `side_terms_give_the_side_jets`). `terms` gives each control point with
/// its term at the two points.
///
/// # Safety
/// AVX-512F must be available.
#[target_feature(enable = "avx512f")]
pub unsafe fn compensated_sums_pair(
    terms: impl Iterator<Item = (glam::DVec4, crate::Dual2, crate::Dual2)>,
) -> [[crate::Dual2; 4]; 2] {
    let zero = _mm512_setzero_pd();
    // Dot2's running sum and the sum of its errors, for v, x and y.
    let (mut p, mut r) = ([zero; 3], [zero; 3]);
    for (c, s, t) in terms {
        let c = c.to_array();
        let b = _mm512_broadcast_f64x4(_mm256_loadu_pd(c.as_ptr()));
        for (k, (a0, a1)) in [(s.v, t.v), (s.x, t.x), (s.y, t.y)].into_iter().enumerate() {
            let a = _mm512_insertf64x4::<1>(_mm512_set1_pd(a0), _mm256_set1_pd(a1));
            let h = _mm512_mul_pd(a, b);
            let product_error = _mm512_fmsub_pd(a, b, h);
            let sum = _mm512_add_pd(p[k], h);
            let z = _mm512_sub_pd(sum, p[k]);
            let sum_error = _mm512_add_pd(
                _mm512_sub_pd(p[k], _mm512_sub_pd(sum, z)),
                _mm512_sub_pd(h, z),
            );
            r[k] = _mm512_add_pd(_mm512_add_pd(r[k], product_error), sum_error);
            p[k] = sum;
        }
    }
    let mut out = [[0.0; 8]; 3];
    for k in 0..3 {
        _mm512_storeu_pd(out[k].as_mut_ptr(), _mm512_add_pd(r[k], p[k]));
    }
    let point = |half: usize| {
        std::array::from_fn(|q| crate::Dual2 {
            v: out[0][4 * half + q],
            x: out[1][4 * half + q],
            y: out[2][4 * half + q],
        })
    };
    [point(0), point(1)]
}

/// [`super::gradient::gradient_sum`] for a chunk's 8 points in one
/// register: two `G_k` at a time (8 accumulators, each coefficient
/// broadcast into a multiply-add with the monomial, `j` in order), then
/// `H += l_k G_k` for each, `k` in order, into 12 accumulators (32
/// registers hold them).
///
/// # Safety
/// AVX-512F must be available.
#[target_feature(enable = "avx512f,avx2,fma")]
pub unsafe fn gradient_sum8(
    layout: &GradientLayout,
    coeffs: &[[f64; 4]],
    mono: &[[f64; JET_LANES]],
    powers: &[DualLanes<JET_LANES>],
) -> [DualLanes<JET_LANES>; 4] {
    let (per, m, n) = (layout.monomials(), layout.sides, layout.depth);
    assert!(coeffs.len() == per * m && mono.len() == per && powers.len() >= m * n);
    let mp = mono.as_ptr() as *const f64;
    let z = _mm512_setzero_pd();
    let mut h = [(z, z, z); 4];
    for k in (0..m).step_by(2) {
        let both = k + 1 < m;
        let c0 = coeffs.as_ptr().add(k * per) as *const f64;
        let c1 = c0.add(4 * per);
        let mut a = [z; 8];
        if both {
            for j in 0..per {
                let mj = _mm512_loadu_pd(mp.add(j * JET_LANES));
                for q in 0..4 {
                    a[q] = _mm512_fmadd_pd(_mm512_set1_pd(*c0.add(4 * j + q)), mj, a[q]);
                    a[4 + q] = _mm512_fmadd_pd(_mm512_set1_pd(*c1.add(4 * j + q)), mj, a[4 + q]);
                }
            }
        } else {
            for j in 0..per {
                let mj = _mm512_loadu_pd(mp.add(j * JET_LANES));
                for q in 0..4 {
                    a[q] = _mm512_fmadd_pd(_mm512_set1_pd(*c0.add(4 * j + q)), mj, a[q]);
                }
            }
        }
        for s in 0..1 + usize::from(both) {
            let (lv, lx, ly) = load(&powers[(k + s) * n]);
            for q in 0..4 {
                let g = a[4 * s + q];
                h[q].0 = _mm512_fmadd_pd(lv, g, h[q].0);
                h[q].1 = _mm512_fmadd_pd(lx, g, h[q].1);
                h[q].2 = _mm512_fmadd_pd(ly, g, h[q].2);
            }
        }
    }
    let depth = _mm512_set1_pd(n as f64);
    for hq in &mut h {
        hq.1 = _mm512_mul_pd(hq.1, depth);
        hq.2 = _mm512_mul_pd(hq.2, depth);
    }
    store(&h)
}
