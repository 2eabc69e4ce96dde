//! Exact conversions of 3- and 4-sided S-patches (paper section 2).
//!
//! In homogeneous form an S-patch is `H(p) = sum_i C(n, i) h_i l(p)^i`
//! (paper eq. 1-6, `h_i = [w_i b_i, w_i]`).
//!
//! * **m = 3.** On a triangle the embedding is the barycentric coordinates,
//!   `l = (1 - u - v, u, v)` with `(u, v)` the affine parameter fixed by
//!   `p = p_0 + u (p_1 - p_0) + v (p_2 - p_0)`. So the S-patch *is* the
//!   rational triangular patch with the same control points, composed with
//!   that affine map.
//! * **m = 4.** An affine image of the square is a parallelogram; with
//!   `p = p_0 + u (p_1 - p_0) + v (p_3 - p_0)` (so `p_2 = p_1 + p_3 - p_0`
//!   is `(1, 1)`) the embedding is bilinear:
//!   `l = ((1-u)(1-v), u(1-v), u v, (1-u) v)`, corner `k` of the domain at
//!   `(0,0), (1,0), (1,1), (0,1)` for `k = 0, 1, 2, 3`. Then
//!   `l^i = (1-u)^(n-a) u^a (1-v)^(n-b) v^b` with `a = i_1 + i_2`,
//!   `b = i_2 + i_3`, which is `B^n_a(u) B^n_b(v) / (C(n,a) C(n,b))`, so
//!   the S-patch is the tensor-product patch of bidegree `(n, n)` with
//!
//!   ```text
//!   R_ab = sum_{i : i_1 + i_2 = a, i_2 + i_3 = b} n!/(i_0! i_1! i_2! i_3!) / (C(n,a) C(n,b)) h_i
//!   ```
//!
//!   For [`DomainPolygon::regular(4)`](crate::DomainPolygon::regular)
//!   (corners `(1,0), (0,1), (-1,0), (0,-1)`, a square at 45 degrees to
//!   the axes) the map is `u = (1 - x + y)/2`, `v = (1 - x - y)/2`.
//!   S-patch side 0 is the tensor patch's `v = 0` boundary (same parameter),
//!   side 1 is `u = 1`, side 2 is `v = 1` reversed, side 3 is `u = 0` reversed.
//!
//! Both conversions return the patch and the affine map `p -> (u, v)`:
//! `S(p) = patch(map(p))`, and by the chain rule
//! `S_x = patch_u du/dx + patch_v dv/dx` with `(du/dx, dv/dx) = map.matrix2.x_axis`.

use crate::multi_index::{binomial, multinomial};
use crate::rect::RationalTensorPatch;
use crate::spatch::{RationalSPatch, SPatchError};
use crate::triangle::RationalTriangularPatch;
use glam::{DAffine2, DMat2, DVec4};

impl RationalSPatch {
    /// The affine map `p -> (u, v)` with `p = p_0 + u (p_1 - p_0) + v (p_last - p_0)`
    /// (`p_last` = corner 2 for a triangle, corner 3 for a parallelogram).
    fn parameter_map(&self, last: usize) -> DAffine2 {
        let d = self.domain();
        let (p0, p1, p2) = (d.corner(0), d.corner(1), d.corner(last));
        let inverse = DMat2::from_cols(p1 - p0, p2 - p0).inverse();
        DAffine2::from_mat2_translation(inverse, -(inverse * p0))
    }

    /// A 3-sided patch as the rational triangular patch with the same control
    /// points, and the affine map from the domain to its parameter
    /// (`(u, v)` = barycentric weights of corners 1 and 2): `S(p) = T(map(p))`.
    pub fn to_triangular(&self) -> Result<(RationalTriangularPatch, DAffine2), SPatchError> {
        if self.sides() != 3 {
            return Err(SPatchError::Unsupported(format!(
                "to_triangular needs 3 sides, not {}",
                self.sides()
            )));
        }
        let patch = RationalTriangularPatch::new(self.depth(), self.control().to_vec())
            .map_err(|e| SPatchError::Unsupported(e.to_string()))?;
        Ok((patch, self.parameter_map(2)))
    }

    /// A 4-sided patch as a tensor-product patch of bidegree `(n, n)` (module
    /// docs give `R_ab`), and the affine map from the domain to `[0, 1]^2`:
    /// `S(p) = R(map(p))`.
    pub fn to_tensor(&self) -> Result<(RationalTensorPatch, DAffine2), SPatchError> {
        if self.sides() != 4 {
            return Err(SPatchError::Unsupported(format!(
                "to_tensor needs 4 sides, not {}",
                self.sides()
            )));
        }
        let n = self.depth();
        let mut control = vec![vec![DVec4::ZERO; n + 1]; n + 1];
        for (i, h) in self.indices().iter().zip(self.control()) {
            let a = (i[1] + i[2]) as usize;
            let b = (i[2] + i[3]) as usize;
            let c = multinomial(i) / (binomial(n, a) as f64 * binomial(n, b) as f64);
            control[a][b] += *h * c;
        }
        let patch = RationalTensorPatch::new(control)
            .map_err(|e| SPatchError::Unsupported(e.to_string()))?;
        Ok((patch, self.parameter_map(3)))
    }
}

#[cfg(test)]
mod tests {
    use crate::domain::DomainPolygon;
    use crate::surface::{Surface, SurfaceJet2};
    use crate::testing::{net_size, random_domain, random_inside, random_patch, TestRng};
    use glam::{DAffine2, DVec2, DVec3, DVec4};

    /// The S-patch's second-order jet from the converted patch's, by the chain rule.
    fn chain(j: SurfaceJet2, map: &DAffine2) -> SurfaceJet2 {
        let (a, b) = (map.matrix2.x_axis, map.matrix2.y_axis); // d(u,v)/dx, d(u,v)/dy
        let f = j.first;
        let mut out = j;
        out.first.du = f.du * a.x + f.dv * a.y;
        out.first.dv = f.du * b.x + f.dv * b.y;
        out.duu = j.duu * (a.x * a.x) + j.duv * (2.0 * a.x * a.y) + j.dvv * (a.y * a.y);
        out.duv = j.duu * (a.x * b.x) + j.duv * (a.x * b.y + a.y * b.x) + j.dvv * (a.y * b.y);
        out.dvv = j.duu * (b.x * b.x) + j.duv * (2.0 * b.x * b.y) + j.dvv * (b.y * b.y);
        out
    }

    fn assert_close(s: SurfaceJet2, c: SurfaceJet2, size: f64, what: &str) {
        let scale1 = size.max(s.first.du.length() + s.first.dv.length());
        let scale2 = size.max(s.duu.length() + s.duv.length() + s.dvv.length());
        let e0 = (s.first.point - c.first.point).length();
        let e1 = (s.first.du - c.first.du)
            .length()
            .max((s.first.dv - c.first.dv).length());
        let e2 = (s.duu - c.duu)
            .length()
            .max((s.duv - c.duv).length())
            .max((s.dvv - c.dvv).length());
        assert!(e0 < 1e-13 * size, "{what}: point off by {e0:e}");
        assert!(e1 < 1e-13 * scale1, "{what}: first partials off by {e1:e}");
        assert!(e2 < 1e-12 * scale2, "{what}: second partials off by {e2:e}");
    }

    fn sample_points(domain: &DomainPolygon, rng: &mut TestRng) -> Vec<DVec2> {
        let mut ps: Vec<DVec2> = (0..30).map(|_| random_inside(domain, rng)).collect();
        for k in 0..domain.sides() {
            ps.push(domain.corner(k));
            ps.push(domain.side_point(k, rng.unit()));
        }
        ps
    }

    #[test]
    fn three_sided_s_patch_is_the_triangular_patch() {
        let mut rng = TestRng::new(10);
        for depth in 1..=6 {
            for domain in [
                DomainPolygon::regular(3).unwrap(),
                random_domain(3, &mut rng),
            ] {
                let s = random_patch(domain.clone(), depth, &mut rng);
                let (t, map) = s.to_triangular().unwrap();
                assert_eq!(t.control(), s.control());
                let size = net_size(&s);
                for p in sample_points(&domain, &mut rng) {
                    let uv = map.transform_point2(p);
                    assert_close(
                        s.jet2(p),
                        chain(t.jet2(uv), &map),
                        size,
                        &format!("n {depth} at {p}"),
                    );
                    assert!((Surface::point(&t, uv) - s.point(p)).length() < 1e-13 * size);
                }
                // The corners go to (0,0), (1,0), (0,1) and the sides match.
                for (k, c) in [DVec2::ZERO, DVec2::X, DVec2::Y].into_iter().enumerate() {
                    assert!((map.transform_point2(domain.corner(k)) - c).length() < 1e-14);
                    assert_eq!(t.boundary_curve(k), s.boundary_curve(k));
                }
            }
        }
        assert!(
            random_patch(DomainPolygon::regular(4).unwrap(), 2, &mut rng)
                .to_triangular()
                .is_err()
        );
    }

    #[test]
    fn four_sided_s_patch_is_the_tensor_patch() {
        let mut rng = TestRng::new(11);
        for depth in 1..=6 {
            for domain in [
                DomainPolygon::regular(4).unwrap(),
                random_domain(4, &mut rng),
            ] {
                let s = random_patch(domain.clone(), depth, &mut rng);
                let (r, map) = s.to_tensor().unwrap();
                assert_eq!(r.degrees(), (depth, depth));
                let size = net_size(&s);
                for p in sample_points(&domain, &mut rng) {
                    let uv = map.transform_point2(p);
                    assert_close(
                        s.jet2(p),
                        chain(r.jet2(uv), &map),
                        size,
                        &format!("n {depth} at {p}"),
                    );
                }
                for (k, c) in [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y]
                    .into_iter()
                    .enumerate()
                {
                    assert!((map.transform_point2(domain.corner(k)) - c).length() < 1e-14);
                }
                // Side 0 is v = 0, side 1 is u = 1, side 2 is v = 1 reversed, side 3 is u = 0 reversed.
                let sides = [
                    r.boundary_v0(),
                    r.boundary_u1(),
                    r.boundary_v1().reversed(),
                    r.boundary_u0().reversed(),
                ];
                for (k, curve) in sides.iter().enumerate() {
                    for j in 0..=8 {
                        let t = j as f64 / 8.0;
                        let e = (curve.point(t) - s.boundary_curve(k).point(t)).length();
                        assert!(e < 1e-13 * size, "n {depth} side {k}: {e:e}");
                    }
                }
            }
        }
        // The map for the regular square: u = (1 - x + y)/2, v = (1 - x - y)/2.
        let s = random_patch(DomainPolygon::regular(4).unwrap(), 2, &mut rng);
        let (_, map) = s.to_tensor().unwrap();
        let p = DVec2::new(0.3, -0.1);
        let expected = DVec2::new((1.0 - p.x + p.y) / 2.0, (1.0 - p.x - p.y) / 2.0);
        assert!((map.transform_point2(p) - expected).length() < 1e-15);
        assert!(s.to_triangular().is_err());
        assert!(
            random_patch(DomainPolygon::regular(5).unwrap(), 2, &mut rng)
                .to_tensor()
                .is_err()
        );
    }

    #[test]
    fn tensor_coefficients_form_a_partition_of_unity() {
        // With every h_i = [0, 0, 0, 1] the S-patch's denominator is 1, so is R's.
        for depth in 1..=6 {
            let domain = DomainPolygon::regular(4).unwrap();
            let count = crate::multi_index::MultiIndexSet::new(4, depth).len();
            let s = crate::RationalSPatch::new(domain, depth, vec![DVec4::W; count]).unwrap();
            let (r, _) = s.to_tensor().unwrap();
            for row in r.control() {
                for h in row {
                    assert!(
                        (h.w - 1.0).abs() < 1e-14 && h.truncate() == DVec3::ZERO,
                        "{h}"
                    );
                }
            }
        }
    }
}
