//! Rational triangular Bezier patches of any degree.
//!
//! ```text
//! T(u, v) = sum_{i+j+k=n} w_ijk b_ijk B_ijk(u, v) / sum w_ijk B_ijk(u, v),
//! B_ijk   = n! / (i! j! k!) * b0^i b1^j b2^k,
//! (b0, b1, b2) = (1 - u - v, u, v),
//! ```
//!
//! **Parameter convention.** `(u, v)` are the barycentric weights of corners
//! 1 and 2; corner 0 is at `(0, 0)`, corner 1 at `(1, 0)`, corner 2 at
//! `(0, 1)`. The index `(i, j, k)` weights corners 0, 1, 2, and the control
//! points are stored in [`MultiIndexSet::new(3, n)`](MultiIndexSet) order
//! (lexicographic, largest first: `(n,0,0)`, `(n-1,1,0)`, `(n-1,0,1)`, ..).
//! Side `s` (0-based) runs from corner `s` to `s + 1 (mod 3)`, exactly as
//! for an S-patch, so a 3-sided S-patch with the same control net is this
//! patch composed with the affine map from its domain to the parameter
//! triangle (paper section 2; see [`crate::convert`]).

use crate::curve::{affine, homogeneous, RationalBezierCurve};
use crate::jet::{Dual2, Jet2, Scalar};
use crate::multi_index::{multinomial, MultiIndexSet};
use crate::surface::{
    jet2_from_homogeneous, jet_from_homogeneous, PatchError, Surface, SurfaceJet, SurfaceJet2,
};
use glam::{DVec2, DVec3, DVec4};
use smallvec::SmallVec;

/// A rational triangular Bezier patch of degree `n >= 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalTriangularPatch {
    indices: MultiIndexSet,
    /// Homogeneous control points `[w b, w]` in rank order.
    control: Vec<DVec4>,
    /// `multinomial(i) * control[i]`.
    scaled: Vec<DVec4>,
}

impl RationalTriangularPatch {
    /// From homogeneous control points `[w b, w]` in
    /// `MultiIndexSet::new(3, degree)` order (`(n+1)(n+2)/2` of them).
    pub fn new(degree: usize, control: Vec<DVec4>) -> Result<Self, PatchError> {
        if degree > u8::MAX as usize {
            return Err(PatchError::Shape);
        }
        let indices = MultiIndexSet::new(3, degree);
        if control.len() != indices.len() {
            return Err(PatchError::WrongCount {
                expected: indices.len(),
                got: control.len(),
            });
        }
        if let Some(r) = control.iter().position(|h| !h.is_finite()) {
            return Err(PatchError::NotFinite(r));
        }
        let scaled = indices
            .iter()
            .zip(&control)
            .map(|(i, h)| *h * multinomial(i))
            .collect();
        Ok(RationalTriangularPatch {
            indices,
            control,
            scaled,
        })
    }

    /// From affine points and weights in the same order.
    pub fn from_points_weights(
        degree: usize,
        points: &[DVec3],
        weights: &[f64],
    ) -> Result<Self, PatchError> {
        if points.len() != weights.len() {
            return Err(PatchError::Shape);
        }
        let control = points
            .iter()
            .zip(weights)
            .map(|(&p, &w)| homogeneous(p, w))
            .collect();
        Self::new(degree, control)
    }

    /// The degree `n`.
    pub fn degree(&self) -> usize {
        self.indices.depth()
    }

    /// The index set `{(i, j, k) : i + j + k = n}` that orders the control points.
    pub fn indices(&self) -> &MultiIndexSet {
        &self.indices
    }

    /// Homogeneous control points in rank order.
    pub fn control(&self) -> &[DVec4] {
        &self.control
    }

    /// The homogeneous control point `(i, j, k)`, if `i + j + k = n`.
    pub fn control_at(&self, i: usize, j: usize, k: usize) -> Option<DVec4> {
        let index = [
            u8::try_from(i).ok()?,
            u8::try_from(j).ok()?,
            u8::try_from(k).ok()?,
        ];
        self.indices.rank(&index).map(|r| self.control[r])
    }

    /// Affine point and weight of rank `r`.
    pub fn point_weight(&self, r: usize) -> (DVec3, f64) {
        affine(self.control[r])
    }

    /// The homogeneous point `sum B_ijk(u, v) [w b, w]_ijk` for any scalar type.
    pub fn homogeneous<T: Scalar>(&self, u: T, v: T) -> [T; 4] {
        let n = self.degree();
        let one = T::constant(1.0);
        let bary = [one - u - v, u, v];
        // powers[c][e] = bary_c^e.
        let mut powers: SmallVec<[[T; 3]; 16]> = SmallVec::from_elem([one; 3], n + 1);
        for e in 1..=n {
            for c in 0..3 {
                powers[e][c] = powers[e - 1][c] * bary[c];
            }
        }
        let zero = T::constant(0.0);
        let mut acc = [zero; 4];
        for (i, c) in self.indices.iter().zip(&self.scaled) {
            let term =
                powers[i[0] as usize][0] * powers[i[1] as usize][1] * powers[i[2] as usize][2];
            acc[0] = acc[0] + term.scale(c.x);
            acc[1] = acc[1] + term.scale(c.y);
            acc[2] = acc[2] + term.scale(c.z);
            acc[3] = acc[3] + term.scale(c.w);
        }
        acc
    }

    /// The point at `uv = (u, v)`.
    pub fn point(&self, uv: DVec2) -> DVec3 {
        let h = self.homogeneous(uv.x, uv.y);
        DVec3::new(h[0], h[1], h[2]) / h[3]
    }

    /// Point and exact partials `d/du`, `d/dv` (forward-mode dual numbers).
    pub fn jet(&self, uv: DVec2) -> SurfaceJet {
        jet_from_homogeneous(self.homogeneous(Dual2::var_x(uv.x), Dual2::var_y(uv.y)))
    }

    /// Point with exact first and second partials.
    pub fn jet2(&self, uv: DVec2) -> SurfaceJet2 {
        jet2_from_homogeneous(self.homogeneous(Jet2::var_x(uv.x), Jet2::var_y(uv.y)))
    }

    /// The unit normal `T_u x T_v / |T_u x T_v|`.
    pub fn normal(&self, uv: DVec2) -> DVec3 {
        self.jet(uv).normal()
    }

    /// Side `s` (from corner `s` to `s + 1 mod 3`) as a rational Bezier curve
    /// of degree n with the side's own parameter `t` (the weight of corner `s + 1`).
    pub fn boundary_curve(&self, s: usize) -> RationalBezierCurve {
        RationalBezierCurve::new(
            self.indices
                .boundary_row(s % 3)
                .iter()
                .map(|&r| self.control[r])
                .collect(),
        )
    }

    /// The parameter of the point at `t` on side `s`: `(1-t) c_s + t c_{s+1}`
    /// with the corners `c_0 = (0,0)`, `c_1 = (1,0)`, `c_2 = (0,1)`.
    pub fn side_parameter(s: usize, t: f64) -> DVec2 {
        const C: [DVec2; 3] = [DVec2::ZERO, DVec2::X, DVec2::Y];
        C[s % 3].lerp(C[(s + 1) % 3], t)
    }
}

impl Surface for RationalTriangularPatch {
    fn point(&self, uv: DVec2) -> DVec3 {
        RationalTriangularPatch::point(self, uv)
    }
    fn jet(&self, uv: DVec2) -> SurfaceJet {
        RationalTriangularPatch::jet(self, uv)
    }
    fn jet2(&self, uv: DVec2) -> SurfaceJet2 {
        RationalTriangularPatch::jet2(self, uv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quadratic rational triangle whose three sides are quarter circles of
    /// the unit sphere (the interior is not on the sphere: an octant needs degree 4).
    fn octant() -> RationalTriangularPatch {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let set = MultiIndexSet::new(3, 2);
        let corners = [DVec3::X, DVec3::Y, DVec3::Z];
        let (points, weights): (Vec<DVec3>, Vec<f64>) = set
            .iter()
            .map(|i| {
                let nz: Vec<usize> = (0..3).filter(|&c| i[c] > 0).collect();
                if nz.len() == 1 {
                    (corners[nz[0]], 1.0)
                } else {
                    (corners[nz[0]] + corners[nz[1]], s)
                }
            })
            .unzip();
        RationalTriangularPatch::from_points_weights(2, &points, &weights).unwrap()
    }

    #[test]
    fn octant_boundaries_are_circles() {
        let t = octant();
        for s in 0..3 {
            let c = t.boundary_curve(s);
            for j in 0..=10 {
                let x = j as f64 / 10.0;
                let p = t.point(RationalTriangularPatch::side_parameter(s, x));
                assert!((p - c.point(x)).length() < 1e-15);
                assert!((p.length() - 1.0).abs() < 1e-15);
            }
        }
        // The normal of the sphere octant points outward along the position.
        let uv = DVec2::new(0.2, 0.3);
        let j = t.jet(uv);
        assert!(j.normal().dot(j.point) > 0.0);
        assert_eq!(t.control_at(0, 2, 0), Some(DVec4::new(0.0, 1.0, 0.0, 1.0)));
        assert_eq!(t.control_at(0, 2, 1), None);
    }

    #[test]
    fn jet2_matches_differentiated_jet() {
        let t = octant();
        let uv = DVec2::new(0.25, 0.4);
        let j2 = t.jet2(uv);
        let h = 1e-6;
        let ju = |d: f64| t.jet(uv + DVec2::new(d, 0.0));
        let jv = |d: f64| t.jet(uv + DVec2::new(0.0, d));
        let duu = (ju(h).du - ju(-h).du) / (2.0 * h);
        let duv = (jv(h).du - jv(-h).du) / (2.0 * h);
        let dvv = (jv(h).dv - jv(-h).dv) / (2.0 * h);
        assert!((duu - j2.duu).length() < 1e-7);
        assert!((duv - j2.duv).length() < 1e-7);
        assert!((dvv - j2.dvv).length() < 1e-7);
        assert!((j2.first.du - t.jet(uv).du).length() < 1e-14);
    }
}
