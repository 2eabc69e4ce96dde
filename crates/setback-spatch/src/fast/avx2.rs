//! The sums written with AVX2 + FMA intrinsics: the compiler's own
//! vectorisation of the portable loops shuffles more than it computes.

use super::gradient::GradientLayout;
use super::{DualLanes, TermLayout, JET_LANES, LANES};
use std::arch::x86_64::*;

/// `H` for 8 points: per term, the product of its powers (2 vectors of
/// 4 points) and 4 x 2 fused multiply-adds into 8 accumulators.
///
/// # Safety
/// AVX2 and FMA must be available; every factor must index `powers`.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn sum_terms8(
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    powers: &[[f64; LANES]],
) -> [[f64; LANES]; 4] {
    debug_assert!(layout.factors.iter().all(|&f| (f as usize) < powers.len()));
    let pw = powers.as_ptr() as *const f64;
    macro_rules! load {
        ($f:expr) => {{
            let p = pw.add($f as usize * LANES);
            (_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(4)))
        }};
    }
    let z = _mm256_setzero_pd();
    let (mut x0, mut x1, mut y0, mut y1) = (z, z, z, z);
    let (mut z0, mut z1, mut w0, mut w1) = (z, z, z, z);
    let mut f = layout.factors.as_ptr();
    let mut c = coeffs.as_ptr();
    for (ci, &count) in layout.group_sizes.iter().enumerate() {
        let width = ci + 1;
        for _ in 0..count {
            let (mut t0, mut t1) = load!(*f);
            match width {
                1 => {}
                2 => {
                    let (a0, a1) = load!(*f.add(1));
                    t0 = _mm256_mul_pd(t0, a0);
                    t1 = _mm256_mul_pd(t1, a1);
                }
                3 => {
                    let (a0, a1) = load!(*f.add(1));
                    let (b0, b1) = load!(*f.add(2));
                    t0 = _mm256_mul_pd(_mm256_mul_pd(t0, a0), b0);
                    t1 = _mm256_mul_pd(_mm256_mul_pd(t1, a1), b1);
                }
                _ => {
                    for g in 1..width {
                        let (a0, a1) = load!(*f.add(g));
                        t0 = _mm256_mul_pd(t0, a0);
                        t1 = _mm256_mul_pd(t1, a1);
                    }
                }
            }
            let cc = &*c;
            let cx = _mm256_set1_pd(cc[0]);
            let cy = _mm256_set1_pd(cc[1]);
            let cz = _mm256_set1_pd(cc[2]);
            let cw = _mm256_set1_pd(cc[3]);
            x0 = _mm256_fmadd_pd(t0, cx, x0);
            x1 = _mm256_fmadd_pd(t1, cx, x1);
            y0 = _mm256_fmadd_pd(t0, cy, y0);
            y1 = _mm256_fmadd_pd(t1, cy, y1);
            z0 = _mm256_fmadd_pd(t0, cz, z0);
            z1 = _mm256_fmadd_pd(t1, cz, z1);
            w0 = _mm256_fmadd_pd(t0, cw, w0);
            w1 = _mm256_fmadd_pd(t1, cw, w1);
            f = f.add(width);
            c = c.add(1);
        }
    }
    let mut out = [[0.0; LANES]; 4];
    for (o, (a, b)) in out.iter_mut().zip([(x0, x1), (y0, y1), (z0, z1), (w0, w1)]) {
        _mm256_storeu_pd(o.as_mut_ptr(), a);
        _mm256_storeu_pd(o.as_mut_ptr().add(4), b);
    }
    out
}

/// `H` for one point: scalar term products, one 4-wide fused
/// multiply-add per term into two alternating accumulators.
///
/// # Safety
/// AVX2 and FMA must be available; every factor must index `powers`.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn sum_terms1(
    layout: &TermLayout,
    coeffs: &[[f64; 4]],
    powers: &[[f64; 1]],
) -> [f64; 4] {
    debug_assert!(layout.factors.iter().all(|&f| (f as usize) < powers.len()));
    let pw = powers.as_ptr() as *const f64;
    let mut f = layout.factors.as_ptr();
    let mut c = coeffs.as_ptr();
    macro_rules! term {
        ($width:expr) => {{
            let mut t = *pw.add(*f as usize);
            for g in 1..$width {
                t *= *pw.add(*f.add(g) as usize);
            }
            f = f.add($width);
            let h = _mm256_loadu_pd((*c).as_ptr());
            c = c.add(1);
            (_mm256_set1_pd(t), h)
        }};
    }
    let mut a0 = _mm256_setzero_pd();
    let mut a1 = _mm256_setzero_pd();
    for (ci, &count) in layout.group_sizes.iter().enumerate() {
        let width = ci + 1;
        for _ in 0..count / 2 {
            let (t, h) = term!(width);
            a0 = _mm256_fmadd_pd(t, h, a0);
            let (t, h) = term!(width);
            a1 = _mm256_fmadd_pd(t, h, a1);
        }
        if count % 2 == 1 {
            let (t, h) = term!(width);
            a0 = _mm256_fmadd_pd(t, h, a0);
        }
    }
    let mut out = [0.0; 4];
    _mm256_storeu_pd(out.as_mut_ptr(), _mm256_add_pd(a0, a1));
    out
}

/// [`super::gradient::gradient_sum`] for a chunk's 8 points in two
/// halves of 4: each `G_k` for both halves at once (8 accumulators, each
/// coefficient broadcast into two multiply-adds, `j` in order), kept in
/// `g`; then for each half `H += l_k G_k` of the four coordinates, `k` in
/// order (12 accumulators): 16 registers hold no more.
///
/// # Safety
/// AVX2 and FMA must be available.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn gradient_sum8(
    layout: &GradientLayout,
    coeffs: &[[f64; 4]],
    mono: &[[f64; JET_LANES]],
    powers: &[DualLanes<JET_LANES>],
    g: &mut [[[f64; JET_LANES]; 4]],
) -> [DualLanes<JET_LANES>; 4] {
    let (per, m, n) = (layout.monomials(), layout.sides, layout.depth);
    assert!(coeffs.len() == per * m && mono.len() == per && powers.len() >= m * n);
    assert_eq!(g.len(), m);
    let mp = mono.as_ptr() as *const f64;
    let z = _mm256_setzero_pd();
    for (k, gk) in g.iter_mut().enumerate() {
        let ck = coeffs.as_ptr().add(k * per) as *const f64;
        let mut a = [[z; 2]; 4];
        for j in 0..per {
            let lo = _mm256_loadu_pd(mp.add(j * JET_LANES));
            let hi = _mm256_loadu_pd(mp.add(j * JET_LANES + 4));
            for (q, aq) in a.iter_mut().enumerate() {
                let c = _mm256_broadcast_sd(&*ck.add(4 * j + q));
                aq[0] = _mm256_fmadd_pd(c, lo, aq[0]);
                aq[1] = _mm256_fmadd_pd(c, hi, aq[1]);
            }
        }
        for (gq, aq) in gk.iter_mut().zip(a) {
            _mm256_storeu_pd(gq.as_mut_ptr(), aq[0]);
            _mm256_storeu_pd(gq.as_mut_ptr().add(4), aq[1]);
        }
    }
    let depth = _mm256_set1_pd(n as f64);
    let mut h = [DualLanes::<JET_LANES>::ZERO; 4];
    for half in 0..2 {
        let off = 4 * half;
        // `H`, `H_x`, `H_y` of the four coordinates: 12 accumulators, each
        // `l_k` loaded once for all four.
        let mut acc = [[z; 3]; 4];
        for (k, gk) in g.iter().enumerate() {
            let lk = &powers[k * n];
            let lv = _mm256_loadu_pd(lk.v.as_ptr().add(off));
            let lx = _mm256_loadu_pd(lk.x.as_ptr().add(off));
            let ly = _mm256_loadu_pd(lk.y.as_ptr().add(off));
            for (aq, gq) in acc.iter_mut().zip(gk) {
                let gq = _mm256_loadu_pd(gq.as_ptr().add(off));
                aq[0] = _mm256_fmadd_pd(lv, gq, aq[0]);
                aq[1] = _mm256_fmadd_pd(lx, gq, aq[1]);
                aq[2] = _mm256_fmadd_pd(ly, gq, aq[2]);
            }
        }
        for (hq, [v, x, y]) in h.iter_mut().zip(acc) {
            _mm256_storeu_pd(hq.v.as_mut_ptr().add(off), v);
            _mm256_storeu_pd(hq.x.as_mut_ptr().add(off), _mm256_mul_pd(x, depth));
            _mm256_storeu_pd(hq.y.as_mut_ptr().add(off), _mm256_mul_pd(y, depth));
        }
    }
    h
}

/// [`super::project`] for a chunk's 8 lanes in two halves of 4: the same
/// operations in the same order, none fused, so the same bits.
///
/// # Safety
/// AVX2 must be available.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub unsafe fn project8(h: &[DualLanes<JET_LANES>; 4]) -> [[[f64; JET_LANES]; 3]; 3] {
    let mut out = [[[0.0; JET_LANES]; 3]; 3];
    let one = _mm256_set1_pd(1.0);
    for half in 0..2 {
        let o = 4 * half;
        macro_rules! ld {
            ($a:expr) => {
                _mm256_loadu_pd($a.as_ptr().add(o))
            };
        }
        let inv = _mm256_div_pd(one, ld!(h[3].v));
        let (wx, wy) = (ld!(h[3].x), ld!(h[3].y));
        for k in 0..3 {
            let point = _mm256_mul_pd(ld!(h[k].v), inv);
            let du = _mm256_mul_pd(_mm256_sub_pd(ld!(h[k].x), _mm256_mul_pd(point, wx)), inv);
            let dv = _mm256_mul_pd(_mm256_sub_pd(ld!(h[k].y), _mm256_mul_pd(point, wy)), inv);
            _mm256_storeu_pd(out[0][k].as_mut_ptr().add(o), point);
            _mm256_storeu_pd(out[1][k].as_mut_ptr().add(o), du);
            _mm256_storeu_pd(out[2][k].as_mut_ptr().add(o), dv);
        }
    }
    out
}

/// [`super::jacobian_lanes`] for 8 lanes in two halves of 4: the same
/// operations, none fused, so the same bits.
///
/// # Safety
/// AVX2 must be available.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub unsafe fn jacobians8(
    a: &[[f64; JET_LANES]; 3],
    b: &[[f64; JET_LANES]; 3],
) -> [[f64; JET_LANES]; 4] {
    let mut c = [[0.0; JET_LANES]; 4];
    for half in 0..2 {
        let o = 4 * half;
        macro_rules! ld {
            ($a:expr) => {
                _mm256_loadu_pd($a.as_ptr().add(o))
            };
        }
        let mut cross = [_mm256_setzero_pd(); 3];
        for (k, (i, j)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
            let ab = _mm256_mul_pd(ld!(a[i]), ld!(b[j]));
            let ba = _mm256_mul_pd(ld!(b[i]), ld!(a[j]));
            cross[k] = _mm256_sub_pd(ab, ba);
            _mm256_storeu_pd(c[k].as_mut_ptr().add(o), cross[k]);
        }
        let [x, y, z] = cross;
        let xy = _mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y));
        let squared = _mm256_add_pd(xy, _mm256_mul_pd(z, z));
        _mm256_storeu_pd(c[3].as_mut_ptr().add(o), squared);
    }
    c
}
