//! Test support: the complex step, random nets and domain points, and the
//! crate-wide property tests.

use crate::curve::homogeneous;
use crate::domain::DomainPolygon;
use crate::jet::Scalar;
use crate::multi_index::MultiIndexSet;
use crate::spatch::RationalSPatch;
use glam::{DMat2, DVec2, DVec3, DVec4};
use num_complex::Complex64;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The complex step: `f'(x) = Im f(x + i h) / h`.
impl Scalar for Complex64 {
    fn constant(c: f64) -> Self {
        Complex64::new(c, 0.0)
    }
    fn scale(self, c: f64) -> Self {
        self * c
    }
}

/// A dual number (value and x-, y-partials) over the complex numbers: the
/// complex step of its partials gives second derivatives.
#[derive(Clone, Copy, Debug)]
pub struct CDual {
    pub v: Complex64,
    pub x: Complex64,
    pub y: Complex64,
}

impl Add for CDual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        CDual {
            v: self.v + o.v,
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}
impl Sub for CDual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        CDual {
            v: self.v - o.v,
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}
impl Mul for CDual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        CDual {
            v: self.v * o.v,
            x: self.x * o.v + self.v * o.x,
            y: self.y * o.v + self.v * o.y,
        }
    }
}
impl Div for CDual {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        CDual {
            v: q,
            x: (self.x - q * o.x) / o.v,
            y: (self.y - q * o.y) / o.v,
        }
    }
}
impl Neg for CDual {
    type Output = Self;
    fn neg(self) -> Self {
        CDual {
            v: -self.v,
            x: -self.x,
            y: -self.y,
        }
    }
}
impl Scalar for CDual {
    fn constant(c: f64) -> Self {
        let z = Complex64::new(0.0, 0.0);
        CDual {
            v: Complex64::new(c, 0.0),
            x: z,
            y: z,
        }
    }
    fn scale(self, c: f64) -> Self {
        CDual {
            v: self.v * c,
            x: self.x * c,
            y: self.y * c,
        }
    }
}

/// The complex step size.
pub const H: f64 = 1e-30;

/// A small deterministic generator (xorshift64*).
pub struct TestRng(u64);

impl TestRng {
    pub fn new(seed: u64) -> Self {
        TestRng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// A random net: points in [-1, 1]^3, weights in [0.5, 2].
pub fn random_control(sides: usize, depth: usize, rng: &mut TestRng) -> Vec<DVec4> {
    (0..MultiIndexSet::new(sides, depth).len())
        .map(|_| {
            let p = DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            homogeneous(p, rng.range(0.5, 2.0))
        })
        .collect()
}

/// A random patch over `domain`.
pub fn random_patch(domain: DomainPolygon, depth: usize, rng: &mut TestRng) -> RationalSPatch {
    let control = random_control(domain.sides(), depth, rng);
    RationalSPatch::new(domain, depth, control).unwrap()
}

/// A random affine image of the regular m-gon (well conditioned, counter-clockwise).
pub fn random_domain(sides: usize, rng: &mut TestRng) -> DomainPolygon {
    loop {
        let m = DMat2::from_cols(
            DVec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)),
            DVec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)),
        );
        let det = m.determinant();
        let norm = m.x_axis.length() * m.y_axis.length();
        if det > 0.2 * norm && norm > 0.1 {
            let offset = DVec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            return DomainPolygon::affine(sides, m, offset).unwrap();
        }
    }
}

/// A random point inside the domain (a random convex combination of the corners).
pub fn random_inside(domain: &DomainPolygon, rng: &mut TestRng) -> DVec2 {
    let w: Vec<f64> = (0..domain.sides())
        .map(|_| -rng.range(1e-12, 1.0).ln())
        .collect();
    let total: f64 = w.iter().sum();
    domain
        .corners()
        .iter()
        .zip(&w)
        .map(|(&c, &wi)| c * (wi / total))
        .sum()
}

/// The largest coordinate of the net's affine points (the scale for relative checks).
pub fn net_size(patch: &RationalSPatch) -> f64 {
    (0..patch.control().len())
        .map(|r| patch.point_weight(r).0.abs().max_element())
        .fold(0.0, f64::max)
}

/// `H.xyz / H.w` in complex arithmetic at `(x + i h dx, y + i h dy)`.
pub fn complex_point(patch: &RationalSPatch, p: DVec2, dx: f64, dy: f64) -> [Complex64; 3] {
    let h = patch.homogeneous(Complex64::new(p.x, H * dx), Complex64::new(p.y, H * dy));
    [h[0] / h[3], h[1] / h[3], h[2] / h[3]]
}

/// Partials by the complex step: `(S_x, S_y)`.
pub fn complex_step_partials(patch: &RationalSPatch, p: DVec2) -> (DVec3, DVec3) {
    let im = |c: [Complex64; 3]| DVec3::new(c[0].im, c[1].im, c[2].im) / H;
    (
        im(complex_point(patch, p, 1.0, 0.0)),
        im(complex_point(patch, p, 0.0, 1.0)),
    )
}

/// Second partials `(S_xx, S_xy, S_yy)` by the complex step of the dual-number partials.
pub fn complex_step_second(patch: &RationalSPatch, p: DVec2) -> (DVec3, DVec3, DVec3) {
    let z = Complex64::new(0.0, 0.0);
    let one = Complex64::new(1.0, 0.0);
    let at = |dx: f64, dy: f64| {
        let x = CDual {
            v: Complex64::new(p.x, H * dx),
            x: one,
            y: z,
        };
        let y = CDual {
            v: Complex64::new(p.y, H * dy),
            x: z,
            y: one,
        };
        let h = patch.homogeneous(x, y);
        [h[0] / h[3], h[1] / h[3], h[2] / h[3]]
    };
    let sx = at(1.0, 0.0);
    let sy = at(0.0, 1.0);
    let v = |f: &dyn Fn(usize) -> f64| DVec3::new(f(0), f(1), f(2)) / H;
    (v(&|c| sx[c].x.im), v(&|c| sy[c].x.im), v(&|c| sy[c].y.im))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::RationalBezierCurve;
    use crate::domain::DomainError;
    use crate::naive::NaiveSPatch;
    use proptest::prelude::*;

    #[test]
    fn embedding_is_a_partition_of_unity_with_linear_precision() {
        let mut rng = TestRng::new(1);
        for m in 3..=24 {
            for domain in [
                DomainPolygon::regular(m).unwrap(),
                random_domain(m, &mut rng),
            ] {
                let scale = domain
                    .corners()
                    .iter()
                    .map(|c| c.abs().max_element())
                    .fold(0.0, f64::max);
                let mut points: Vec<(DVec2, Option<(usize, f64)>)> = (0..40)
                    .map(|_| (random_inside(&domain, &mut rng), None))
                    .collect();
                for k in 0..m {
                    for t in [0.0, 1.0, rng.unit(), rng.unit(), 0.5] {
                        points.push((domain.side_point(k, t), Some((k, t))));
                    }
                }
                for (p, side) in points {
                    let l = domain.embed(p);
                    let sum: f64 = l.iter().sum();
                    assert!((sum - 1.0).abs() < 1e-13, "m = {m}: sum {sum} at {p}");
                    let back: DVec2 = l.iter().zip(domain.corners()).map(|(&w, &c)| c * w).sum();
                    assert!(
                        (back - p).length() < 1e-13 * scale,
                        "m = {m}: linear precision off by {:e} at {p}",
                        (back - p).length()
                    );
                    assert!(
                        l.iter().all(|&v| v > -1e-13),
                        "m = {m}: negative l at {p}: {l:?}"
                    );
                    if let Some((k, t)) = side {
                        for (j, &v) in l.iter().enumerate() {
                            if j != k && j != (k + 1) % m {
                                assert!(v.abs() < 1e-13, "m = {m}, side {k}: l_{j} = {v:e}");
                            }
                        }
                        assert!(
                            (l[(k + 1) % m] - t).abs() < 1e-13,
                            "m = {m}: l_k+1 = {} vs t = {t}",
                            l[(k + 1) % m]
                        );
                        assert!((l[k] - (1.0 - t)).abs() < 1e-13);
                    }
                }
            }
        }
    }

    #[test]
    fn sampled_jets_are_the_jets_bit_for_bit() {
        let mut rng = TestRng::new(31);
        for (m, depth) in [(3, 3), (6, 3), (5, 4), (12, 3), (7, 1)] {
            let domain = random_domain(m, &mut rng);
            // 11 points: two full chunks and a short one.
            let ps: Vec<DVec2> = (0..11).map(|_| random_inside(&domain, &mut rng)).collect();
            let tabulated = crate::JetSampling::new(&domain, depth, ps.clone());
            let untabulated = crate::JetSampling::untabulated(&domain, depth, ps.clone());
            assert!(tabulated.is_tabulated() && !untabulated.is_tabulated());
            let other = random_domain(m, &mut rng);
            for patch in [
                random_patch(domain.clone(), depth, &mut rng),
                // Another domain: the jets come from the points.
                random_patch(other, depth, &mut rng),
            ] {
                let (jets, dens) = patch.jets_and_denominators(&ps);
                for sampling in [&tabulated, &untabulated] {
                    let mut out = vec![crate::SurfaceJet::default(); ps.len()];
                    let mut d = vec![0.0; ps.len()];
                    patch.sampled_jets_into(sampling, &mut out, Some(&mut d));
                    assert_eq!(out, jets, "m {m} n {depth}");
                    let bits = |d: &[f64]| d.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&d), bits(&dens));
                    // The Jacobians alone: the jets' crosses, bit for bit.
                    let mut jacobians = vec![crate::Jacobian::default(); ps.len()];
                    patch.sampled_jacobians_into(sampling, &mut jacobians, Some(&mut d));
                    let jbits = |j: &crate::Jacobian| {
                        (
                            j.cross.to_array().map(f64::to_bits),
                            j.length_squared.to_bits(),
                        )
                    };
                    let crosses = jets.iter().map(|j| jbits(&crate::Jacobian::new(j.cross())));
                    assert!(jacobians.iter().map(jbits).eq(crosses));
                    assert_eq!(bits(&d), bits(&dens));
                }
            }
        }
    }

    #[test]
    fn sampled_side_jets_are_the_jets_on_the_side() {
        let mut rng = TestRng::new(32);
        for (m, depth) in [(3, 3), (6, 3), (5, 4), (12, 3), (24, 3), (7, 1)] {
            let domain = random_domain(m, &mut rng);
            let patch = random_patch(domain.clone(), depth, &mut rng);
            let size = net_size(&patch);
            for k in 0..m {
                let ps: Vec<DVec2> = (0..=6)
                    .map(|j| domain.side_point(k, j as f64 / 6.0))
                    .collect();
                let (_, full_dens) = patch.jets_and_denominators(&ps);
                let untabulated = crate::JetSampling::untabulated(&domain, depth, ps.clone());
                for sampling in [
                    crate::JetSampling::new(&domain, depth, ps.clone()),
                    untabulated,
                ] {
                    let mut side = vec![crate::SurfaceJet::default(); ps.len()];
                    let mut dens = vec![0.0; ps.len()];
                    patch.sampled_side_jets_into(k, &sampling, &mut side, Some(&mut dens));
                    // The side's Jacobians alone: its jets' crosses, bit for bit.
                    let mut jacobians = vec![crate::Jacobian::default(); ps.len()];
                    let one = std::iter::once((k, &sampling, &mut jacobians[..], None));
                    patch.sampled_sides_jacobians_into(one);
                    let jbits = |j: &crate::Jacobian| {
                        (
                            j.cross.to_array().map(f64::to_bits),
                            j.length_squared.to_bits(),
                        )
                    };
                    let crosses = side.iter().map(|j| jbits(&crate::Jacobian::new(j.cross())));
                    assert!(jacobians.iter().map(jbits).eq(crosses), "side {k}");
                    for ((p, s), (d, full_d)) in
                        ps.iter().zip(&side).zip(dens.iter().zip(&full_dens))
                    {
                        let full = patch.jet(*p);
                        let off = |a: DVec3, b: DVec3| (a - b).length() / b.length().max(size);
                        assert!(off(s.point, full.point) < 1e-12, "m {m} n {depth} side {k}");
                        assert!(off(s.du, full.du) < 1e-10, "m {m} n {depth} side {k}: du");
                        assert!(off(s.dv, full.dv) < 1e-10, "m {m} n {depth} side {k}: dv");
                        assert!(
                            (d - full_d).abs() <= 1e-12 * full_d.abs(),
                            "m {m} side {k}: {d} vs {full_d}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn side_terms_give_the_side_jets() {
        let mut rng = TestRng::new(11);
        for m in 3..=9 {
            for depth in 1..=4 {
                let domain = random_domain(m, &mut rng);
                let (a, b) = (
                    random_patch(domain.clone(), depth, &mut rng),
                    random_patch(domain, depth, &mut rng),
                );
                let ts = [0.0, rng.unit(), 0.5, 1.0, rng.unit()];
                for k in 0..m {
                    let terms = a.side_terms(k, &ts);
                    assert_eq!(terms.side(), k);
                    // Tabulated on `a`, summed for both: bit for bit.
                    for p in [&a, &b] {
                        let side = p.side_jets_from(&terms).expect("same shape");
                        assert_eq!(side, p.side_jets(k, &ts), "m {m} n {depth} side {k}");
                    }
                }
                let other = random_patch(random_domain(m, &mut rng), depth, &mut rng);
                assert_eq!(other.side_jets_from(&a.side_terms(0, &ts)), None);
                let deeper = random_patch(a.domain().clone(), depth + 1, &mut rng);
                assert_eq!(deeper.side_jets_from(&a.side_terms(0, &ts)), None);
            }
        }
    }

    #[test]
    fn side_jets_are_the_jets_on_the_side() {
        let mut rng = TestRng::new(7);
        for m in 3..=12 {
            for depth in 1..=4 {
                let patch = random_patch(random_domain(m, &mut rng), depth, &mut rng);
                let size = net_size(&patch);
                let ts = [0.0, rng.unit(), 0.5, rng.unit(), 1.0];
                for k in 0..m {
                    let side = patch.side_jets(k, &ts);
                    for (&t, s) in ts.iter().zip(&side) {
                        let full = patch.jet(patch.domain().side_point(k, t));
                        let off = |a: DVec3, b: DVec3| (a - b).length() / b.length().max(size);
                        assert!(
                            off(s.point, full.point) < 1e-12,
                            "m {m} n {depth} side {k} t {t}"
                        );
                        assert!(
                            off(s.du, full.du) < 1e-10,
                            "m {m} n {depth} side {k} t {t}: du"
                        );
                        assert!(
                            off(s.dv, full.dv) < 1e-10,
                            "m {m} n {depth} side {k} t {t}: dv"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn boundary_curves_are_the_patch_on_its_sides() {
        let mut rng = TestRng::new(2);
        for m in 3..=12 {
            for depth in 1..=5 {
                let domain = if depth % 2 == 0 {
                    DomainPolygon::regular(m).unwrap()
                } else {
                    random_domain(m, &mut rng)
                };
                let patch = random_patch(domain.clone(), depth, &mut rng);
                let size = net_size(&patch);
                for k in 0..m {
                    let curve: RationalBezierCurve = patch.boundary_curve(k);
                    assert_eq!(curve.degree(), depth);
                    for j in 0..=12 {
                        let t = j as f64 / 12.0;
                        let p = domain.side_point(k, t);
                        let e = (patch.point(p) - curve.point(t)).length();
                        assert!(e < 1e-13 * size, "m {m} n {depth} side {k} t {t}: {e:e}");
                        // Along the side, the derivative in the side direction is the curve's.
                        let jet = patch.jet(p);
                        let d = domain.corner(k + 1) - domain.corner(k);
                        let along = jet.du * d.x + jet.dv * d.y;
                        let e = (along - curve.derivative(t)).length();
                        assert!(
                            e < 1e-11 * size.max(curve.derivative(t).length()),
                            "m {m} n {depth} side {k} t {t}: tangent {e:e}"
                        );
                    }
                }
            }
        }
    }

    fn check_complex_step(patch: &RationalSPatch, p: DVec2, what: &str) {
        let jet = patch.jet(p);
        let (cx, cy) = complex_step_partials(patch, p);
        let scale = (jet.du.length() + jet.dv.length()).max(net_size(patch));
        let e = (jet.du - cx).length().max((jet.dv - cy).length());
        assert!(
            e <= 1e-12 * scale,
            "{what}: dual vs complex step {e:e} (scale {scale:e})"
        );
        let c0 = complex_point(patch, p, 0.0, 0.0);
        let point = DVec3::new(c0[0].re, c0[1].re, c0[2].re);
        assert!(
            (point - jet.point).length() <= 1e-13 * net_size(patch),
            "{what}: value"
        );
    }

    #[test]
    fn first_derivatives_match_the_complex_step() {
        let mut rng = TestRng::new(3);
        for m in 3..=12 {
            for depth in 1..=5 {
                let domain = random_domain(m, &mut rng);
                let patch = random_patch(domain.clone(), depth, &mut rng);
                let mut points: Vec<DVec2> =
                    (0..8).map(|_| random_inside(&domain, &mut rng)).collect();
                points.push(domain.side_point(rng.next_u64() as usize % m, rng.unit()));
                points.push(domain.corner(1));
                for p in points {
                    check_complex_step(&patch, p, &format!("m {m} n {depth} at {p}"));
                }
            }
        }
    }

    #[test]
    fn second_derivatives_match_the_complex_step_of_the_first() {
        let mut rng = TestRng::new(4);
        for m in 3..=12 {
            for depth in 1..=5 {
                let domain = random_domain(m, &mut rng);
                let patch = random_patch(domain.clone(), depth, &mut rng);
                for _ in 0..4 {
                    let p = random_inside(&domain, &mut rng);
                    let j2 = patch.jet2(p);
                    let (xx, xy, yy) = complex_step_second(&patch, p);
                    let scale =
                        (j2.duu.length() + j2.duv.length() + j2.dvv.length()).max(net_size(&patch));
                    let e = (j2.duu - xx)
                        .length()
                        .max((j2.duv - xy).length())
                        .max((j2.dvv - yy).length());
                    assert!(
                        e <= 1e-11 * scale,
                        "m {m} n {depth}: second partials off by {e:e} (scale {scale:e})"
                    );
                    assert!((j2.first.du - patch.jet(p).du).length() <= 1e-13 * scale);
                }
            }
        }
    }

    #[test]
    fn fast_generic_and_naive_evaluators_agree() {
        let mut rng = TestRng::new(5);
        for m in [3, 4, 5, 6, 7, 8, 12, 20] {
            for depth in 1..=5 {
                let domain = random_domain(m, &mut rng);
                let patch = random_patch(domain.clone(), depth, &mut rng);
                let naive = NaiveSPatch::new(&patch);
                let size = net_size(&patch);
                let ps: Vec<DVec2> = (0..21).map(|_| random_inside(&domain, &mut rng)).collect();
                let batch = patch.points(&ps);
                let (jets, dens) = patch.jets_and_denominators(&ps);
                for ((&p, &b), (jb, &wb)) in ps.iter().zip(&batch).zip(jets.iter().zip(&dens)) {
                    let h = patch.homogeneous(p.x, p.y);
                    let generic = DVec3::new(h[0], h[1], h[2]) / h[3];
                    let fast = patch.point(p);
                    assert!((fast - generic).length() < 1e-13 * size, "m {m} n {depth}");
                    assert!(
                        (b - generic).length() < 1e-13 * size,
                        "m {m} n {depth} batch"
                    );
                    assert!(
                        (naive.point(p) - generic).length() < 1e-12 * size,
                        "m {m} n {depth} naive"
                    );
                    let (jn, j) = (naive.jet(p), patch.jet(p));
                    let scale = (j.du.length() + j.dv.length()).max(size);
                    assert!(
                        (jn.du - j.du).length() < 1e-11 * scale
                            && (jn.dv - j.dv).length() < 1e-11 * scale,
                        "m {m} n {depth} naive jet {:e}",
                        (jn.du - j.du).length()
                    );
                    assert!((patch.denominator(p) - h[3]).abs() < 1e-13 * h[3].abs());
                    assert!((wb - h[3]).abs() < 1e-13 * h[3].abs());
                    assert!((jb.point - generic).length() < 1e-13 * size);
                }
            }
        }
    }

    #[test]
    fn from_corners_rejects_non_regular_and_clockwise_polygons() {
        // A convex pentagon that is not an affine image of the regular one.
        let mut corners = DomainPolygon::regular(5).unwrap().corners().to_vec();
        corners[3] *= 1.1;
        assert!(matches!(
            DomainPolygon::from_corners(corners),
            Err(DomainError::NotRegular {
                sides: 5,
                corner: 3,
                ..
            })
        ));
        // A convex quadrilateral that is not a parallelogram.
        let quad = vec![DVec2::ZERO, DVec2::X * 2.0, DVec2::new(1.5, 1.0), DVec2::Y];
        assert!(matches!(
            DomainPolygon::from_corners(quad),
            Err(DomainError::NotRegular { .. })
        ));
        // The regular hexagon clockwise.
        let mut hex = DomainPolygon::regular(6).unwrap().corners().to_vec();
        hex.reverse();
        assert!(matches!(
            DomainPolygon::from_corners(hex),
            Err(DomainError::NotRegular { .. })
        ));
        // A mirror image is clockwise too.
        let mirror = DMat2::from_cols(DVec2::X, -DVec2::Y);
        assert!(DomainPolygon::affine(7, mirror, DVec2::ZERO).is_err());
        // The accepted ones.
        let ok = DomainPolygon::regular(6)
            .unwrap()
            .corners()
            .iter()
            .map(|&c| c * 3.0 + DVec2::ONE)
            .collect();
        assert!(DomainPolygon::from_corners(ok).is_ok());
        assert_eq!(
            DomainPolygon::from_corners(vec![DVec2::ZERO, DVec2::X]),
            Err(DomainError::TooFewCorners(2))
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn random_nets_and_points(seed in any::<u64>(), m in 3usize..=12, depth in 1usize..=5,
                                  a in 0.0f64..1.0, b in 0.0f64..1.0, t in 0.0f64..=1.0, side in 0usize..12,
                                  affine in any::<bool>()) {
            let mut rng = TestRng::new(seed);
            let domain = if affine { random_domain(m, &mut rng) } else { DomainPolygon::regular(m).unwrap() };
            let patch = random_patch(domain.clone(), depth, &mut rng);
            let size = net_size(&patch);
            // An interior point from (a, b): between the centre and a side point.
            let p = domain.centre().lerp(domain.side_point(side % m, a), b);
            prop_assert!(domain.contains(p, 1e-12));
            let l = domain.embed(p);
            let back: DVec2 = l.iter().zip(domain.corners()).map(|(&w, &c)| c * w).sum();
            prop_assert!((back - p).length() < 1e-12);
            check_complex_step(&patch, p, "proptest interior");
            let q = domain.side_point(side % m, t);
            check_complex_step(&patch, q, "proptest boundary");
            let e = (patch.point(q) - patch.boundary_curve(side % m).point(t)).length();
            prop_assert!(e < 1e-13 * size, "boundary off by {:e}", e);
            // Affine invariance: a convex combination of nets gives the combination of... the
            // projective sum; here: scaling all weights leaves the surface unchanged.
            let scaled = RationalSPatch::new(domain.clone(), depth, patch.control().iter().map(|h| *h * 3.5).collect()).unwrap();
            prop_assert!((scaled.point(p) - patch.point(p)).length() < 1e-13 * size);
        }
    }
}

#[cfg(test)]
mod flop_tests {
    #[test]
    fn flop_formula() {
        assert_eq!(crate::position_flops(6, 3), 582);
        // m = 3, n = 1: 22 + 0 + 3 * 8 + 3.
        assert_eq!(crate::position_flops(3, 1), 49);
    }
}
