//! Exact conversion of an S-patch of any number of sides into rational
//! tensor-product Bezier pieces, one per corner of the domain.
//!
//! **Why it is exact.** The embedding (paper eq. 6) is
//! `l_k = pi_k / sum_j pi_j` with `pi_k = prod_{j != k-1, k} sigma_j`, each
//! area `sigma_j` affine in the domain point `p`. In homogeneous form the
//! S-patch is `H(p) = sum_i C(n, i) h_i l(p)^i`, and all `l_k` share the
//! denominator `D = sum_j pi_j`, so `H = [X, W] / D^n` with
//!
//! ```text
//! [X, W](p) = sum_i C(n, i) h_i pi(p)^i,     pi^i = prod_k pi_k^(i_k) = prod_j sigma_j^(n - i_j - i_{j+1}),
//! ```
//!
//! a vector of polynomials of total degree `N = n (m - 2)` in `p`. The
//! point `X / W` does not see `D^n`: it cancels between numerator and
//! denominator.
//!
//! **Why bidegree `(N, N)`.** Over a quadrilateral `q00, q10, q11, q01`
//! of the domain, mapped from the unit square by
//! `p(s, t) = (1-s)(1-t) q00 + s(1-t) q10 + s t q11 + (1-s) t q01`, each
//! coordinate of `p` is of degree 1 in `s` and 1 in `t`, so each affine
//! `sigma_j(p(s, t))` is bilinear, with Bernstein coefficients its values
//! at the four corners, and a product of `N` of them is of bidegree
//! `(N, N)`. Products of Bernstein polynomials are formed on the scaled
//! coefficients `C(d, a) C(d, b) f_ab`, for which the product is a plain
//! two-dimensional convolution (`B^d_a B^e_c = C(d,a) C(e,c) / C(d+e, a+c)
//! B^(d+e)_(a+c)` in each direction).
//!
//! **The pieces.** Piece `k` is the quadrilateral (centre, middle of side
//! `k - 1`, corner `k`, middle of side `k`), so the m pieces tile the
//! polygon and each polygon side is the union of two piece boundaries:
//!
//! - `s = 1` (`t` from the middle of side `k - 1` to corner `k`) is side
//!   `k - 1` for its parameter in `[1/2, 1]`;
//! - `t = 1` (`s` from the middle of side `k` to corner `k`) is side `k`
//!   for its parameter from `1/2` down to `0`;
//! - `s = 0` of piece `k` and `t = 0` of piece `k + 1` are the same segment
//!   (centre to the middle of side `k`) with the same linear parameter, so
//!   the two pieces have the same boundary control points there.
//!
//! On side `k - 1` only `pi_{k-1}` and `pi_k` survive, and the piece's
//! boundary is the side's degree-`n` curve with its homogeneous form
//! multiplied by a positive scalar polynomial of degree `N - n` (the areas
//! of the sides not at that side's ends): the same points, a different
//! rational parametrisation.
//!
//! **Weights.** Inside the domain every `sigma_j > 0`; on a piece only
//! `sigma_{k-1}` (zero on `s = 1`) and `sigma_k` (zero on `t = 1`) have
//! zero corner values, and `pi_k` contains neither. So every Bernstein
//! coefficient of `pi_k^n` is positive, and with all the S-patch's weights
//! positive every Bernstein weight of every piece is positive
//! ([`TensorPiece::min_weight`]). The known zero areas are set exactly, so
//! the boundaries on the polygon sides carry no rounding from them.
//!
//! Tests: `pieces_agree_with_the_s_patch` (points and first partials at
//! random points, m = 3..8, 10, 12), `seams_share_control_points`,
//! `sides_are_the_s_patch_boundary_curves`, `weights_are_positive`.

use crate::multi_index::multinomial;
use crate::rect::RationalTensorPatch;
use crate::spatch::RationalSPatch;
use crate::surface::PatchError;
use glam::{DVec2, DVec4};
use std::ops::{AddAssign, Mul};

/// The bidegree `N = n (m - 2)` (in each direction) of the exact pieces of
/// an S-patch of `sides` sides and depth `depth`.
pub fn piece_degree(sides: usize, depth: usize) -> usize {
    depth * sides.saturating_sub(2)
}

/// One exact piece: the S-patch over a quadrilateral of its domain.
#[derive(Clone, Debug, PartialEq)]
pub struct TensorPiece {
    /// The domain corner the piece is at (piece `k` of [`RationalSPatch::tensor_pieces`]).
    pub corner: usize,
    /// The quadrilateral's corners `q00, q10, q11, q01` in the domain: the
    /// images of `(0,0), (1,0), (1,1), (0,1)`.
    pub quad: [DVec2; 4],
    /// The piece: `patch(s, t) = S(domain_point(s, t))` exactly.
    pub patch: RationalTensorPatch,
}

impl TensorPiece {
    /// The bilinear map from the unit square to the domain.
    pub fn domain_point(&self, st: DVec2) -> DVec2 {
        bilinear(&self.quad, st)
    }

    /// `(dp/ds, dp/dt)` of the bilinear map at `st`.
    pub fn domain_partials(&self, st: DVec2) -> (DVec2, DVec2) {
        let [q00, q10, q11, q01] = self.quad;
        let (s, t) = (st.x, st.y);
        (
            (q10 - q00) * (1.0 - t) + (q11 - q01) * t,
            (q01 - q00) * (1.0 - s) + (q11 - q10) * s,
        )
    }

    /// The smallest Bernstein weight (positive for an S-patch with
    /// positive weights; see the module docs).
    pub fn min_weight(&self) -> f64 {
        min_weight(&self.patch)
    }
}

/// The smallest homogeneous weight of a tensor patch's control net.
pub fn min_weight(patch: &RationalTensorPatch) -> f64 {
    patch
        .control()
        .iter()
        .flatten()
        .map(|h| h.w)
        .fold(f64::INFINITY, f64::min)
}

/// `C(n, k)` in floating point (no overflow at the degrees of many-sided pieces).
fn binomial_f64(n: usize, k: usize) -> f64 {
    (0..k.min(n - k)).fold(1.0, |acc, j| acc * (n - j) as f64 / (j + 1) as f64)
}

fn bilinear(quad: &[DVec2; 4], st: DVec2) -> DVec2 {
    let [q00, q10, q11, q01] = *quad;
    let (s, t) = (st.x, st.y);
    q00 * ((1.0 - s) * (1.0 - t)) + q10 * (s * (1.0 - t)) + q11 * (s * t) + q01 * ((1.0 - s) * t)
}

/// A scalar polynomial of bidegree `(d, d)` by scaled Bernstein
/// coefficients `C(d, a) C(d, b) f_ab`, row `a` along `s`.
#[derive(Clone, Debug)]
struct Scaled {
    degree: usize,
    coeffs: Vec<f64>,
}

impl Scaled {
    fn one() -> Self {
        Scaled {
            degree: 0,
            coeffs: vec![1.0],
        }
    }

    /// A bilinear polynomial from its values at `q00, q10, q11, q01`.
    fn bilinear(values: [f64; 4]) -> Self {
        let [f00, f10, f11, f01] = values;
        Scaled {
            degree: 1,
            coeffs: vec![f00, f01, f10, f11],
        }
    }

    /// The product: a two-dimensional convolution of the scaled coefficients.
    fn times(&self, other: &Scaled) -> Scaled {
        let degree = self.degree + other.degree;
        let mut coeffs = vec![0.0; (degree + 1) * (degree + 1)];
        add_convolution(&mut coeffs, self, &other.coeffs, other.degree);
        Scaled { degree, coeffs }
    }
}

/// Adds `f g` to `out`, scaled coefficients of bidegree `f.degree + e`, for
/// `g` of bidegree `e` with coefficients of any kind (numbers, homogeneous
/// points): the two-dimensional convolution, skipping `f`'s zeros.
fn add_convolution<T>(out: &mut [T], f: &Scaled, g: &[T], e: usize)
where
    T: Copy + AddAssign + Mul<f64, Output = T>,
{
    let d = f.degree;
    let w = d + e + 1;
    for a in 0..=d {
        for b in 0..=d {
            let fab = f.coeffs[a * (d + 1) + b];
            if fab == 0.0 {
                continue;
            }
            for c in 0..=e {
                let row = &g[c * (e + 1)..(c + 1) * (e + 1)];
                let out = &mut out[(a + c) * w + b..(a + c) * w + b + e + 1];
                for (o, &g) in out.iter_mut().zip(row) {
                    *o += g * fab;
                }
            }
        }
    }
}

impl RationalSPatch {
    /// The m exact pieces (module docs): piece `k` at corner `k`, each of
    /// bidegree `(N, N)` with `N = n (m - 2)`.
    pub fn tensor_pieces(&self) -> Result<Vec<TensorPiece>, PatchError> {
        (0..self.sides()).map(|k| self.corner_piece(k)).collect()
    }

    /// Piece `k`: the quadrilateral (centre, middle of side `k - 1`,
    /// corner `k`, middle of side `k`), with the areas known to vanish on
    /// its corners set to exactly zero.
    pub fn corner_piece(&self, k: usize) -> Result<TensorPiece, PatchError> {
        let d = self.domain();
        let m = d.sides();
        let before = (k + m - 1) % m;
        let quad = [
            d.centre(),
            d.side_point(before, 0.5),
            d.corner(k),
            d.side_point(k, 0.5),
        ];
        let mut sigmas = self.corner_areas(&quad);
        // sigma_{k-1} vanishes on s = 1 (q10, q11), sigma_k on t = 1 (q11, q01).
        sigmas[before][1] = 0.0;
        sigmas[before][2] = 0.0;
        sigmas[k % m][2] = 0.0;
        sigmas[k % m][3] = 0.0;
        let patch = self.piece_from_areas(&sigmas)?;
        Ok(TensorPiece {
            corner: k % m,
            quad,
            patch,
        })
    }

    /// The S-patch over any quadrilateral `q00, q10, q11, q01` inside its
    /// domain, as a rational tensor patch of bidegree `(N, N)`:
    /// `patch(s, t) = S(p(s, t))` for the bilinear `p`.
    pub fn tensor_piece(&self, quad: [DVec2; 4]) -> Result<RationalTensorPatch, PatchError> {
        self.piece_from_areas(&self.corner_areas(&quad))
    }

    /// `sigma_j` at the four corners of `quad`, one row per side `j`.
    fn corner_areas(&self, quad: &[DVec2; 4]) -> Vec<[f64; 4]> {
        let d = self.domain();
        let origin = d.origin();
        d.areas()
            .iter()
            .map(|a| quad.map(|q| a[0] + a[1] * (q.x - origin.x) + a[2] * (q.y - origin.y)))
            .collect()
    }

    /// `[X, W] = sum_i C(n, i) h_i pi^i` in Bernstein form, from the areas'
    /// corner values, nested as `sum_k pi_k (sum_{k' >= k} pi_k' (...))`
    /// ([`Self::nested_sum`]).
    fn piece_from_areas(&self, sigmas: &[[f64; 4]]) -> Result<RationalTensorPatch, PatchError> {
        let m = self.sides();
        let n = self.depth();
        let pis: Vec<Scaled> = (0..m)
            .map(|k| {
                (0..m)
                    .filter(|&j| j != (k + m - 1) % m && j != k)
                    .fold(Scaled::one(), |acc, j| {
                        acc.times(&Scaled::bilinear(sigmas[j]))
                    })
            })
            .collect();
        let degree = piece_degree(m, n);
        let mut index = vec![0u8; m];
        let sum = self.nested_sum(&pis, 0, n, &mut index);
        let control = (0..=degree)
            .map(|a| {
                (0..=degree)
                    .map(|b| {
                        let scale = binomial_f64(degree, a) * binomial_f64(degree, b);
                        sum.coeffs[a * (degree + 1) + b] / scale
                    })
                    .collect()
            })
            .collect();
        RationalTensorPatch::new(control)
    }

    /// `sum_j C(n, index + j) h_(index + j) pi^j` over the multisets `j` of
    /// `remaining` corners from `start` on, in scaled Bernstein form: the
    /// polynomial `F(start, r) = sum_{k >= start} pi_k F(k, r - 1)` with
    /// `index + e_k`, ending at the weighted control point. Each product is
    /// of one `pi_k` (degree `m - 2`) with a sum of lower degree, a few
    /// times fewer operations than forming every `pi^j` (at `m` = 12, `n` =
    /// 3, about 7 M multiply-adds a piece against 22 M).
    fn nested_sum(
        &self,
        pis: &[Scaled],
        start: usize,
        remaining: usize,
        index: &mut [u8],
    ) -> ScaledPoints {
        if remaining == 0 {
            let r = self
                .indices()
                .rank(index)
                .expect("a multiset of depth n is an index of the net");
            return ScaledPoints {
                degree: 0,
                coeffs: vec![self.control()[r] * multinomial(index)],
            };
        }
        let mut sum = ScaledPoints::zero(remaining * pis[0].degree);
        for k in start..pis.len() {
            index[k] += 1;
            let inner = self.nested_sum(pis, k, remaining - 1, index);
            sum.add_product(&pis[k], &inner);
            index[k] -= 1;
        }
        sum
    }
}

/// A polynomial of points, like [`Scaled`]: scaled Bernstein coefficients
/// of bidegree `(d, d)`, each a homogeneous point.
struct ScaledPoints {
    degree: usize,
    coeffs: Vec<DVec4>,
}

impl ScaledPoints {
    fn zero(degree: usize) -> Self {
        ScaledPoints {
            degree,
            coeffs: vec![DVec4::ZERO; (degree + 1) * (degree + 1)],
        }
    }

    /// Adds `f g`, of this degree ([`add_convolution`]).
    fn add_product(&mut self, f: &Scaled, g: &ScaledPoints) {
        debug_assert_eq!(f.degree + g.degree, self.degree, "the product's degree");
        add_convolution(&mut self.coeffs, f, &g.coeffs, g.degree);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::DomainPolygon;
    use crate::testing::{net_size, random_domain, random_patch, TestRng};

    fn domains(m: usize, rng: &mut TestRng) -> [DomainPolygon; 2] {
        [DomainPolygon::regular(m).unwrap(), random_domain(m, rng)]
    }

    #[test]
    fn degree_is_depth_times_sides_minus_two() {
        let mut rng = TestRng::new(40);
        assert_eq!(piece_degree(6, 3), 12);
        assert_eq!(piece_degree(12, 3), 30);
        for m in 3..=8 {
            for n in 1..=3 {
                let s = random_patch(DomainPolygon::regular(m).unwrap(), n, &mut rng);
                for piece in s.tensor_pieces().unwrap() {
                    assert_eq!(piece.patch.degrees(), (n * (m - 2), n * (m - 2)));
                }
            }
        }
    }

    #[test]
    fn pieces_agree_with_the_s_patch() {
        let mut rng = TestRng::new(41);
        for m in (3..=8).chain([10, 12]) {
            for n in 1..=3 {
                for domain in domains(m, &mut rng) {
                    let s = random_patch(domain, n, &mut rng);
                    let size = net_size(&s);
                    let mut worst = [0.0f64; 2];
                    for piece in s.tensor_pieces().unwrap() {
                        for _ in 0..20 {
                            let st = DVec2::new(rng.unit(), rng.unit());
                            let e = jet_error(&s, &piece, st);
                            worst = [worst[0].max(e[0]), worst[1].max(e[1])];
                        }
                    }
                    assert!(
                        worst[0] < 1e-13 * size && worst[1] < 1e-13,
                        "m {m} n {n}: point {:e}, partials {:e}",
                        worst[0],
                        worst[1]
                    );
                }
            }
        }
    }

    /// Point error, and first-partial error relative to the partials' size.
    fn jet_error(s: &RationalSPatch, piece: &TensorPiece, st: DVec2) -> [f64; 2] {
        let p = piece.domain_point(st);
        let (ps, pt) = piece.domain_partials(st);
        let exact = s.jet(p);
        let (ds, dt) = (
            exact.du * ps.x + exact.dv * ps.y,
            exact.du * pt.x + exact.dv * pt.y,
        );
        let got = piece.patch.jet(st);
        let scale = ds.length() + dt.length();
        [
            (got.point - exact.point).length(),
            (got.du - ds).length().max((got.dv - dt).length()) / scale,
        ]
    }

    #[test]
    fn seams_share_control_points() {
        let mut rng = TestRng::new(42);
        for m in 3..=8 {
            let s = random_patch(random_domain(m, &mut rng), 3, &mut rng);
            let pieces = s.tensor_pieces().unwrap();
            for k in 0..m {
                let a = pieces[k].patch.boundary_u0();
                let b = pieces[(k + 1) % m].patch.boundary_v0();
                for (x, y) in a.points.iter().zip(&b.points) {
                    let e = (*x - *y).length() / x.length().max(1.0);
                    assert!(e < 1e-14, "m {m} seam {k}: {e:e}");
                }
            }
        }
    }

    #[test]
    fn sides_are_the_s_patch_boundary_curves() {
        let mut rng = TestRng::new(43);
        for m in 3..=8 {
            let s = random_patch(random_domain(m, &mut rng), 3, &mut rng);
            let size = net_size(&s);
            for piece in s.tensor_pieces().unwrap() {
                let k = piece.corner;
                let before = s.boundary_curve((k + m - 1) % m);
                let after = s.boundary_curve(k);
                for j in 0..=10 {
                    let t = j as f64 / 10.0;
                    let on_before = piece.patch.boundary_u1().point(t);
                    let on_after = piece.patch.boundary_v1().point(t);
                    let e0 = (on_before - before.point(0.5 + 0.5 * t)).length();
                    let e1 = (on_after - after.point(0.5 - 0.5 * t)).length();
                    assert!(e0.max(e1) < 1e-13 * size, "m {m} corner {k}: {e0:e} {e1:e}");
                }
            }
        }
    }

    #[test]
    fn weights_are_positive() {
        let mut rng = TestRng::new(44);
        for m in 3..=8 {
            for domain in domains(m, &mut rng) {
                let s = random_patch(domain, 3, &mut rng);
                for piece in s.tensor_pieces().unwrap() {
                    assert!(piece.min_weight() > 0.0, "m {m}: {}", piece.min_weight());
                }
            }
        }
        // At corner k (s = t = 1) only pi_k is non-zero: the piece's corner
        // control point is the S-patch's corner point b_{n e_k}.
        let s = random_patch(DomainPolygon::regular(5).unwrap(), 3, &mut rng);
        for piece in s.tensor_pieces().unwrap() {
            let c = piece.patch.control();
            let corner = crate::curve::affine(c[c.len() - 1][c.len() - 1]).0;
            let mut index = [0u8; 5];
            index[piece.corner] = 3;
            let expected = s.point_weight(s.indices().rank(&index).unwrap()).0;
            assert!((corner - expected).length() < 1e-14, "{corner} {expected}");
        }
    }

    #[test]
    fn general_quadrilaterals_are_exact_too() {
        let mut rng = TestRng::new(45);
        let s = random_patch(DomainPolygon::regular(7).unwrap(), 2, &mut rng);
        let quad = [
            DVec2::new(-0.3, -0.2),
            DVec2::new(0.4, -0.3),
            DVec2::new(0.5, 0.35),
            DVec2::new(-0.2, 0.3),
        ];
        let patch = s.tensor_piece(quad).unwrap();
        let piece = TensorPiece {
            corner: 0,
            quad,
            patch,
        };
        for _ in 0..50 {
            let e = jet_error(&s, &piece, DVec2::new(rng.unit(), rng.unit()));
            assert!(e[0] < 1e-13 * net_size(&s) && e[1] < 1e-12, "{e:?}");
        }
    }
}
