//! The domain polygon of a regular S-patch and its embedding into the simplex.
//!
//! A regular S-patch lives on an affine image of the regular m-gon with
//! corners `p_0 .. p_{m-1}` counter-clockwise. The embedding (paper eq. 6) is
//!
//! ```text
//! l_k(p) = pi_k(p) / sum_j pi_j(p),   pi_k = prod_{j != k-1, k} sigma_j,
//! sigma_j(p) = signed area of the triangle (p, p_j, p_{j+1}),
//! ```
//!
//! which on such polygons equals the Wachspress coordinates: a partition of
//! unity with linear precision, `sum_k l_k(p) p_k = p`. On side `k` only
//! `l_k` and `l_{k+1}` are non-zero and `l_{k+1}` is the side's parameter.

use crate::jet::{Dual2, Scalar};
use glam::{DMat2, DVec2};
use std::f64::consts::TAU;

/// Why a polygon cannot be the domain of a regular S-patch.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DomainError {
    /// Fewer than three corners.
    #[error("a domain polygon needs at least 3 corners, got {0}")]
    TooFewCorners(usize),
    /// A coordinate is NaN or infinite.
    #[error("domain corner {0} is not finite")]
    NotFinite(usize),
    /// Not an affine image of the regular polygon, or clockwise.
    #[error("the domain is not a counter-clockwise affine image of the regular {sides}-gon (corner {corner} is off by {error:.3e})")]
    NotRegular {
        /// Number of corners.
        sides: usize,
        /// First corner that does not fit.
        corner: usize,
        /// Its distance from where it should be.
        error: f64,
    },
}

/// A counter-clockwise affine image of the regular m-gon.
#[derive(Clone, Debug, PartialEq)]
pub struct DomainPolygon {
    corners: Vec<DVec2>,
    /// The centroid of the corners: the areas are evaluated relative to it,
    /// which keeps them accurate for a polygon far from the origin.
    origin: DVec2,
    /// `sigma_j(p) = a_j + b_j x' + c_j y'` with `(x', y') = p - origin`:
    /// the areas are affine in `p`.
    areas: Vec<[f64; 3]>,
}

impl DomainPolygon {
    /// The regular m-gon on the unit circle with corner `k` at angle `2 pi k / m`.
    pub fn regular(sides: usize) -> Result<Self, DomainError> {
        if sides < 3 {
            return Err(DomainError::TooFewCorners(sides));
        }
        Ok(Self::from_corners_unchecked(Self::regular_corners(sides)))
    }

    /// The image of the regular m-gon under `p -> matrix * p + offset`.
    pub fn affine(sides: usize, matrix: DMat2, offset: DVec2) -> Result<Self, DomainError> {
        let corners: Vec<DVec2> = Self::regular_corners(sides.max(3))
            .into_iter()
            .map(|p| matrix * p + offset)
            .collect();
        Self::from_corners(corners)
    }

    /// A given polygon, checked to be a counter-clockwise affine image of the
    /// regular polygon (elsewhere the embedding loses linear precision).
    pub fn from_corners(corners: Vec<DVec2>) -> Result<Self, DomainError> {
        let m = corners.len();
        if m < 3 {
            return Err(DomainError::TooFewCorners(m));
        }
        if let Some(k) = corners.iter().position(|p| !p.is_finite()) {
            return Err(DomainError::NotFinite(k));
        }
        // The affine map fixed by the first three corners must carry the rest.
        let reg = Self::regular_corners(m);
        let src = DMat2::from_cols(reg[1] - reg[0], reg[2] - reg[0]);
        let dst = DMat2::from_cols(corners[1] - corners[0], corners[2] - corners[0]);
        let matrix = dst * src.inverse();
        let scale = matrix.determinant().abs().sqrt();
        for (k, (&r, &c)) in reg.iter().zip(&corners).enumerate() {
            let error = (matrix * (r - reg[0]) + corners[0] - c).length();
            // Written so that a NaN error also rejects.
            let fits = error <= 1e-9 * scale.max(f64::MIN_POSITIVE);
            if !fits || matrix.determinant() <= 0.0 {
                return Err(DomainError::NotRegular {
                    sides: m,
                    corner: k,
                    error,
                });
            }
        }
        Ok(Self::from_corners_unchecked(corners))
    }

    fn regular_corners(m: usize) -> Vec<DVec2> {
        (0..m)
            .map(|k| {
                let a = TAU * k as f64 / m as f64;
                DVec2::new(a.cos(), a.sin())
            })
            .collect()
    }

    fn from_corners_unchecked(corners: Vec<DVec2>) -> Self {
        let m = corners.len();
        let origin = corners.iter().copied().sum::<DVec2>() / m as f64;
        let areas = (0..m)
            .map(|j| {
                let (a, b) = (corners[j] - origin, corners[(j + 1) % m] - origin);
                // 2 sigma = (a - p) x (b - p) = a x b - p x (b - a), all relative to the origin.
                [0.5 * a.perp_dot(b), 0.5 * (a.y - b.y), 0.5 * (b.x - a.x)]
            })
            .collect();
        DomainPolygon {
            corners,
            origin,
            areas,
        }
    }

    /// `sigma_j(p) = a + b x' + c y'` as `[a, b, c]`, one per side, with
    /// `(x', y') = p - origin()`.
    pub(crate) fn areas(&self) -> &[[f64; 3]] {
        &self.areas
    }

    /// The point the areas are evaluated relative to (the centroid).
    pub(crate) fn origin(&self) -> DVec2 {
        self.origin
    }

    /// Number of sides `m`.
    pub fn sides(&self) -> usize {
        self.corners.len()
    }

    /// The corners `p_0 .. p_{m-1}`, counter-clockwise.
    pub fn corners(&self) -> &[DVec2] {
        &self.corners
    }

    /// Corner `k` (mod m).
    pub fn corner(&self, k: usize) -> DVec2 {
        self.corners[k % self.corners.len()]
    }

    /// The point at parameter `t` on side `k`: `(1-t) p_k + t p_{k+1}`.
    pub fn side_point(&self, k: usize, t: f64) -> DVec2 {
        self.corner(k).lerp(self.corner(k + 1), t)
    }

    /// The centroid of the corners (the centre of the polygon).
    pub fn centre(&self) -> DVec2 {
        self.corners.iter().copied().sum::<DVec2>() / self.sides() as f64
    }

    /// Whether `p` is inside or on the polygon (within `tol` in area units).
    pub fn contains(&self, p: DVec2, tol: f64) -> bool {
        let q = p - self.origin;
        self.areas
            .iter()
            .all(|a| a[0] + a[1] * q.x + a[2] * q.y >= -tol)
    }

    /// The embedding `l(p)` into `out` (length m), for any scalar type.
    ///
    /// Cost: m areas, ~3m products (prefix and suffix products give every
    /// `pi_k` without division, so it is exact on the boundary), m quotients.
    pub fn embed_into<T: Scalar>(&self, x: T, y: T, out: &mut [T]) {
        let m = self.sides();
        debug_assert_eq!(out.len(), m);
        let x = x - T::constant(self.origin.x);
        let y = y - T::constant(self.origin.y);
        let sigma = |j: usize| {
            let a = &self.areas[j];
            T::constant(a[0]) + x.scale(a[1]) + y.scale(a[2])
        };
        // pi_k for k >= 1 excludes sigma_{k-1} and sigma_k: it is
        // prefix(k-1) * suffix(k+1). The areas are recomputed rather than
        // stored: two multiply-adds each, and no buffer.
        let mut prefix = T::constant(1.0);
        for (k, o) in out.iter_mut().enumerate().skip(1) {
            *o = prefix;
            prefix = prefix * sigma(k - 1);
        }
        let mut suffix = T::constant(1.0);
        for k in (1..m).rev() {
            out[k] = out[k] * suffix;
            suffix = suffix * sigma(k);
        }
        // pi_0 = sigma_1 ... sigma_{m-2}.
        out[0] = (1..m - 1).fold(T::constant(1.0), |acc, j| acc * sigma(j));
        let total = out.iter().fold(T::constant(0.0), |acc, &v| acc + v);
        let inverse = T::constant(1.0) / total;
        for v in out.iter_mut() {
            *v = *v * inverse;
        }
    }

    /// The embedding `l(p) = (l_0, .., l_{m-1})`.
    pub fn embed(&self, p: DVec2) -> Vec<f64> {
        let mut out = vec![0.0; self.sides()];
        self.embed_into(p.x, p.y, &mut out);
        out
    }

    /// The embedding and its gradient `(l_k, grad l_k)` for every k.
    pub fn embed_with_gradient(&self, p: DVec2) -> Vec<(f64, DVec2)> {
        let mut out = vec![Dual2::default(); self.sides()];
        self.embed_into(Dual2::var_x(p.x), Dual2::var_y(p.y), &mut out);
        out.into_iter()
            .map(|d| (d.v, DVec2::new(d.x, d.y)))
            .collect()
    }
}
