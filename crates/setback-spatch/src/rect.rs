//! Rational tensor-product Bezier patches of any bidegree (the edge blends,
//! paper eq. 22-23, are of bidegree (2, 2)).
//!
//! ```text
//! R(u, v) = sum_ij B^p_i(u) B^q_j(v) [w b]_ij / sum_ij B^p_i(u) B^q_j(v) w_ij,
//! B^p_i(u) = C(p, i) u^i (1-u)^(p-i),      (u, v) in [0, 1]^2.
//! ```
//!
//! `control[i][j]` is homogeneous `[w b, w]`; `i = 0..=p` runs along `u`,
//! `j = 0..=q` along `v`.

use crate::axis_rotation::AxisRotation;
use crate::curve::{homogeneous, translate, RationalBezierCurve};
use crate::jet::{Dual2, Jet2, Scalar};
use crate::surface::{
    jet2_from_homogeneous, jet_from_homogeneous, PatchError, Surface, SurfaceJet, SurfaceJet2,
};
use glam::{DVec2, DVec3, DVec4};
use smallvec::SmallVec;

/// A rational tensor-product Bezier patch of bidegree `(p, q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalTensorPatch {
    /// `control[i][j]`, homogeneous, `(p+1)` rows of `(q+1)`.
    control: Vec<Vec<DVec4>>,
}

/// The Bernstein values `B^n_i(t)`, `i = 0..=n`, by the triangular recurrence
/// `B^d_i = (1-t) B^{d-1}_i + t B^{d-1}_{i-1}` (no binomials, stable on `[0, 1]`).
fn bernstein<T: Scalar>(n: usize, t: T) -> SmallVec<[T; 8]> {
    let one = T::constant(1.0);
    let s = one - t;
    let mut b: SmallVec<[T; 8]> = SmallVec::from_elem(T::constant(0.0), n + 1);
    b[0] = one;
    for d in 1..=n {
        b[d] = t * b[d - 1];
        for i in (1..d).rev() {
            b[i] = s * b[i] + t * b[i - 1];
        }
        b[0] = s * b[0];
    }
    b
}

/// The highest degree whose Bernstein jets [`RationalTensorPatch::jet`]
/// keeps on the stack (above it, the generic dual evaluation).
const STACK_DEGREE: usize = 7;

/// `(B^n_i(t), d/dt B^n_i(t))`, `i = 0..=n`, into `b[..=n]`: [`bernstein`]
/// on dual numbers in one variable, by the same operations in the same
/// order (`bernstein` on [`Dual2`] into a stack array costs the seam check
/// about a fifth more: `cargo bench -p setback-solid --bench seam_check`).
fn bernstein_jet(n: usize, t: f64, b: &mut [(f64, f64)]) {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0, a.1 * b.0 + a.0 * b.1);
    let t = (t, 1.0);
    let s = (1.0 - t.0, 0.0 - 1.0);
    b[0] = (1.0, 0.0);
    for d in 1..=n {
        b[d] = mul(t, b[d - 1]);
        for i in (1..d).rev() {
            let (x, y) = (mul(s, b[i]), mul(t, b[i - 1]));
            b[i] = (x.0 + y.0, x.1 + y.1);
        }
        b[0] = mul(s, b[0]);
    }
}

impl RationalTensorPatch {
    /// From homogeneous control points `control[i][j]` (non-empty, rectangular, finite).
    pub fn new(control: Vec<Vec<DVec4>>) -> Result<Self, PatchError> {
        let cols = control.first().map_or(0, Vec::len);
        if cols == 0 || control.iter().any(|row| row.len() != cols) {
            return Err(PatchError::Shape);
        }
        if let Some(k) = control.iter().flatten().position(|h| !h.is_finite()) {
            return Err(PatchError::NotFinite(k));
        }
        Ok(RationalTensorPatch { control })
    }

    /// From affine points and weights, `points[i][j]`, `weights[i][j]`.
    pub fn from_points_weights(
        points: &[Vec<DVec3>],
        weights: &[Vec<f64>],
    ) -> Result<Self, PatchError> {
        if points.len() != weights.len()
            || points.iter().zip(weights).any(|(p, w)| p.len() != w.len())
        {
            return Err(PatchError::Shape);
        }
        Self::new(
            points
                .iter()
                .zip(weights)
                .map(|(p, w)| p.iter().zip(w).map(|(&p, &w)| homogeneous(p, w)).collect())
                .collect(),
        )
    }

    /// The same patch turned by `rotation` about the origin and moved by
    /// `by`: every homogeneous control point turned and [`translate`]d; an
    /// error if one leaves the finite numbers.
    pub fn moved(&self, rotation: AxisRotation, by: DVec3) -> Result<Self, PatchError> {
        let moved = |h: &DVec4| translate(rotation.apply_homogeneous(*h), by);
        Self::new(
            (self.control.iter())
                .map(|row| row.iter().map(moved).collect())
                .collect(),
        )
    }

    /// The bidegree `(p, q)`: degree in `u`, degree in `v`.
    pub fn degrees(&self) -> (usize, usize) {
        (self.control.len() - 1, self.control[0].len() - 1)
    }

    /// The homogeneous control points, `control()[i][j]`.
    pub fn control(&self) -> &[Vec<DVec4>] {
        &self.control
    }

    /// The homogeneous point `sum_ij B^p_i(u) B^q_j(v) [w b, w]_ij` for any scalar type.
    pub fn homogeneous<T: Scalar>(&self, u: T, v: T) -> [T; 4] {
        let (p, q) = self.degrees();
        let bu = bernstein(p, u);
        let bv = bernstein(q, v);
        let zero = T::constant(0.0);
        let mut acc = [zero; 4];
        for (row, &a) in self.control.iter().zip(&bu) {
            let mut inner = [zero; 4];
            for (c, &b) in row.iter().zip(&bv) {
                inner[0] = inner[0] + b.scale(c.x);
                inner[1] = inner[1] + b.scale(c.y);
                inner[2] = inner[2] + b.scale(c.z);
                inner[3] = inner[3] + b.scale(c.w);
            }
            for k in 0..4 {
                acc[k] = acc[k] + a * inner[k];
            }
        }
        acc
    }

    /// The point at `uv`.
    pub fn point(&self, uv: DVec2) -> DVec3 {
        let h = self.homogeneous(uv.x, uv.y);
        DVec3::new(h[0], h[1], h[2]) / h[3]
    }

    /// Point and exact partials `R_u`, `R_v`.
    ///
    /// The sums of [`Self::homogeneous`] on dual numbers without the
    /// partials that are zero (a Bernstein value in `u` has no `v`-partial):
    /// the same values, only a zero's sign may differ. Test:
    /// `jet_is_the_dual_evaluation`.
    pub fn jet(&self, uv: DVec2) -> SurfaceJet {
        let (p, q) = self.degrees();
        if p.max(q) > STACK_DEGREE {
            return jet_from_homogeneous(self.homogeneous(Dual2::var_x(uv.x), Dual2::var_y(uv.y)));
        }
        let mut bu = [(0.0, 0.0); STACK_DEGREE + 1];
        let mut bv = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(p, uv.x, &mut bu);
        bernstein_jet(q, uv.y, &mut bv);
        let rows = self.control.iter().map(|row| row_sums(row, &bv));
        jet_from_rows(rows.zip(bu))
    }

    /// The patch along the line of parameter `v`: each row's sum at `v`
    /// (and its `v`-partial) computed once, so that [`LineJets::jet`] at any
    /// `u` costs the sum over the rows alone, [`Self::jet`] at `(u, v)` bit
    /// for bit (`tests::line_jets_are_the_jets`).
    pub fn line_at_v(&self, v: f64) -> LineJets<'_> {
        let (p, q) = self.degrees();
        if p.max(q) > STACK_DEGREE {
            return LineJets {
                patch: self,
                v,
                rows: Vec::new(),
            };
        }
        let mut bv = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(q, v, &mut bv);
        let rows = self.control.iter().map(|row| row_sums(row, &bv)).collect();
        LineJets {
            patch: self,
            v,
            rows,
        }
    }

    /// The patch along the line of parameter `u`: the Bernstein jets at `u`
    /// computed once, and the rows whose value and `u`-partial there are
    /// both zero (all rows but one or two at `u` = 0 or 1) left out of the
    /// sums, so that [`ColumnJets::jet`] at any `v` is [`Self::jet`] at
    /// `(u, v)` but for the sign of a zero coordinate
    /// (`tests::column_jets_are_the_jets`).
    pub fn line_at_u(&self, u: f64) -> ColumnJets<'_> {
        let (p, q) = self.degrees();
        if p.max(q) > STACK_DEGREE {
            return ColumnJets {
                patch: self,
                u,
                rows: Vec::new(),
            };
        }
        let mut bu = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(p, u, &mut bu);
        let rows = (0..=p)
            .map(|i| (i, bu[i]))
            .filter(|&(_, b)| b != (0.0, 0.0));
        ColumnJets {
            patch: self,
            u,
            rows: rows.collect(),
        }
    }

    /// The points at every `(us[i], vs[j])`, as `out[i][j]`: [`Self::point`]
    /// at each, bit for bit (the same sums in the same order), with each
    /// row's sum at a `v` formed once for all the `us`: about `k (p + 1)
    /// (q + 1) + k^2 (p + 1)` products for `k` by `k` points instead of `k^2
    /// (p + 1) (q + 1)`. Test: `grids_are_the_points_and_jets`.
    pub fn points_on_grid(&self, us: &[f64], vs: &[f64]) -> Vec<Vec<DVec3>> {
        let (p, q) = self.degrees();
        let bu: Vec<SmallVec<[f64; 8]>> = us.iter().map(|&u| bernstein(p, u)).collect();
        let mut out = vec![Vec::with_capacity(vs.len()); us.len()];
        for &v in vs {
            let bv = bernstein(q, v);
            let rows: Vec<DVec4> = (self.control.iter())
                .map(|row| {
                    row.iter()
                        .zip(&bv)
                        .fold(DVec4::ZERO, |s, (&c, &b)| s + c * b)
                })
                .collect();
            for (points, a) in out.iter_mut().zip(&bu) {
                let h = rows
                    .iter()
                    .zip(a)
                    .fold(DVec4::ZERO, |h, (&r, &a)| h + r * a);
                points.push(h.truncate() / h.w);
            }
        }
        out
    }

    /// The jets at every `(us[i], vs[j])`, as `out[i][j]`: [`Self::jet`] at
    /// each (bit for bit up to degree [`STACK_DEGREE`] in both directions;
    /// above, the same values but for the sign of a zero), with each row's
    /// sum and `v`-partial at a `v` formed once for all the `us`. Test:
    /// `grids_are_the_points_and_jets`.
    pub fn jets_on_grid(&self, us: &[f64], vs: &[f64]) -> Vec<Vec<SurfaceJet>> {
        let (p, q) = self.degrees();
        let bernstein_jets = |n: usize, t: f64| {
            let mut b = vec![(0.0, 0.0); n + 1];
            bernstein_jet(n, t, &mut b);
            b
        };
        let bu: Vec<Vec<(f64, f64)>> = us.iter().map(|&u| bernstein_jets(p, u)).collect();
        let mut out = vec![Vec::with_capacity(vs.len()); us.len()];
        for &v in vs {
            let bv = bernstein_jets(q, v);
            let rows: Vec<(DVec4, DVec4)> =
                self.control.iter().map(|row| row_sums(row, &bv)).collect();
            for (jets, a) in out.iter_mut().zip(&bu) {
                jets.push(jet_from_rows(rows.iter().copied().zip(a.iter().copied())));
            }
        }
        out
    }

    /// Point with exact first and second partials `R_uu`, `R_uv`, `R_vv`.
    pub fn jet2(&self, uv: DVec2) -> SurfaceJet2 {
        jet2_from_homogeneous(self.homogeneous(Jet2::var_x(uv.x), Jet2::var_y(uv.y)))
    }

    /// The unit normal `R_u x R_v / |R_u x R_v|`.
    pub fn normal(&self, uv: DVec2) -> DVec3 {
        self.jet(uv).normal()
    }

    /// The boundary `u = 0`: a curve in `v` of degree q, control `[0][j]`.
    pub fn boundary_u0(&self) -> RationalBezierCurve {
        RationalBezierCurve::new(self.control[0].clone())
    }

    /// The boundary `u = 1`: a curve in `v`, control `[p][j]`.
    pub fn boundary_u1(&self) -> RationalBezierCurve {
        RationalBezierCurve::new(self.control[self.control.len() - 1].clone())
    }

    /// The boundary `v = 0`: a curve in `u` of degree p, control `[i][0]`.
    pub fn boundary_v0(&self) -> RationalBezierCurve {
        RationalBezierCurve::new(self.control.iter().map(|row| row[0]).collect())
    }

    /// The boundary `v = 1`: a curve in `u`, control `[i][q]`.
    pub fn boundary_v1(&self) -> RationalBezierCurve {
        RationalBezierCurve::new(self.control.iter().map(|row| row[row.len() - 1]).collect())
    }
}

impl Surface for RationalTensorPatch {
    fn point(&self, uv: DVec2) -> DVec3 {
        RationalTensorPatch::point(self, uv)
    }
    fn jet(&self, uv: DVec2) -> SurfaceJet {
        RationalTensorPatch::jet(self, uv)
    }
    fn jet2(&self, uv: DVec2) -> SurfaceJet2 {
        RationalTensorPatch::jet2(self, uv)
    }
}

/// A [`RationalTensorPatch`] along one line of constant `v`
/// ([`RationalTensorPatch::line_at_v`]).
#[derive(Clone, Debug)]
pub struct LineJets<'a> {
    patch: &'a RationalTensorPatch,
    v: f64,
    /// Each row's sum at `v` and its `v`-partial; empty above
    /// [`STACK_DEGREE`], where the jets are the patch's own.
    rows: Vec<(DVec4, DVec4)>,
}

impl LineJets<'_> {
    /// The patch's jet at `(u, v)`.
    pub fn jet(&self, u: f64) -> SurfaceJet {
        if self.rows.is_empty() {
            return self.patch.jet(DVec2::new(u, self.v));
        }
        let mut bu = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(self.rows.len() - 1, u, &mut bu);
        jet_from_rows(self.rows.iter().copied().zip(bu))
    }

    /// A normal of the patch at `(u, v)`, of some positive length:
    /// `(w H_u - w_u H) x (w H_v - w_v H)` over the first three
    /// homogeneous coordinates, which is `w^4` times `jet(u).cross()`
    /// (`w^2 S_u = w H_u - w_u H`), without the projection's nine
    /// divisions. Test: `line_jets_are_the_jets`.
    pub fn normal(&self, u: f64) -> DVec3 {
        if self.rows.is_empty() {
            return self.patch.jet(DVec2::new(u, self.v)).cross();
        }
        let mut bu = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(self.rows.len() - 1, u, &mut bu);
        let [h, h_u, h_v] = homogeneous_from_rows(self.rows.iter().copied().zip(bu));
        let scaled = |d: DVec4| d.truncate() * h.w - h.truncate() * d.w;
        scaled(h_u).cross(scaled(h_v))
    }
}

impl LineJets<'_> {
    /// [`Self::normal`] at each of `us`, bit for bit: the same products and
    /// sums (none fused) for four points side by side, with AVX where the
    /// CPU has it. Test: `line_jets_are_the_jets`.
    pub fn normals_at(&self, us: &[f64]) -> Vec<DVec3> {
        if self.rows.is_empty() {
            return us.iter().map(|&u| self.normal(u)).collect();
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX, checked just above.
            return unsafe { self.normals_at_avx(us) };
        }
        self.normals_at_lanes(us)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn normals_at_avx(&self, us: &[f64]) -> Vec<DVec3> {
        self.normals_at_lanes(us)
    }

    /// [`Self::normals_at`] with the loops' lengths known for the low
    /// degrees (edge blends are quadratic), point by point above.
    #[inline(always)]
    fn normals_at_lanes(&self, us: &[f64]) -> Vec<DVec3> {
        match self.rows.len() - 1 {
            1 => self.normals_of_degree::<1>(us),
            2 => self.normals_of_degree::<2>(us),
            3 => self.normals_of_degree::<3>(us),
            _ => us.iter().map(|&u| self.normal(u)).collect(),
        }
    }

    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops read best indexed
    fn normals_of_degree<const P: usize>(&self, us: &[f64]) -> Vec<DVec3> {
        const L: usize = 4;
        let mut out = Vec::with_capacity(us.len());
        for chunk in us.chunks(L) {
            let u: [f64; L] = std::array::from_fn(|l| chunk[l.min(chunk.len() - 1)]);
            let (b, b_u) = bernstein_jet_lanes::<L>(P, &u);
            // `homogeneous_from_rows` lane by lane: `[h, h_u, h_v]` by coordinate.
            let mut h = [[[0.0; L]; 4]; 3];
            for q in 0..4 {
                let (mut v, mut v_u, mut v_v) = ([0.0; L], [0.0; L], [0.0; L]);
                for (i, (inner, inner_v)) in self.rows[..=P].iter().enumerate() {
                    let (c, c_v) = (inner.to_array()[q], inner_v.to_array()[q]);
                    for l in 0..L {
                        v[l] += c * b[i][l];
                        v_u[l] += c * b_u[i][l];
                        v_v[l] += c_v * b[i][l];
                    }
                }
                (h[0][q], h[1][q], h[2][q]) = (v, v_u, v_v);
            }
            // `w H_u - w_u H` and `w H_v - w_v H`, then their cross product
            // as `DVec3::cross` computes it, lane by lane.
            let mut scaled = [[[0.0; L]; 3]; 2];
            for (sd, hd) in scaled.iter_mut().zip(&h[1..]) {
                for c in 0..3 {
                    for l in 0..L {
                        sd[c][l] = hd[c][l] * h[0][3][l] - h[0][c][l] * hd[3][l];
                    }
                }
            }
            let [a, b] = scaled;
            let mut n = [[0.0; L]; 3];
            for l in 0..L {
                n[0][l] = a[1][l] * b[2][l] - b[1][l] * a[2][l];
                n[1][l] = a[2][l] * b[0][l] - b[2][l] * a[0][l];
                n[2][l] = a[0][l] * b[1][l] - b[0][l] * a[1][l];
            }
            out.extend((0..chunk.len()).map(|l| DVec3::new(n[0][l], n[1][l], n[2][l])));
        }
        out
    }
}

/// [`bernstein_jet`] at `L` parameters side by side: the values and
/// `t`-partials of the degree-`n` basis, by basis function and lane, the
/// same operations.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lane loops read best indexed
fn bernstein_jet_lanes<const L: usize>(
    n: usize,
    t: &[f64; L],
) -> ([[f64; L]; STACK_DEGREE + 1], [[f64; L]; STACK_DEGREE + 1]) {
    // `mul(a, b) = (a.0 b.0, a.1 b.0 + a.0 b.1)` with `t = (t, 1)` and
    // `s = (1 - t, -1)`, as `bernstein_jet` has it.
    let (mut b, mut b_t) = ([[0.0; L]; STACK_DEGREE + 1], [[0.0; L]; STACK_DEGREE + 1]);
    let s: [f64; L] = std::array::from_fn(|l| 1.0 - t[l]);
    let s_t = 0.0 - 1.0;
    b[0] = [1.0; L];
    for d in 1..=n {
        for l in 0..L {
            (b[d][l], b_t[d][l]) = (t[l] * b[d - 1][l], 1.0 * b[d - 1][l] + t[l] * b_t[d - 1][l]);
        }
        for i in (1..d).rev() {
            for l in 0..L {
                let x = (s[l] * b[i][l], s_t * b[i][l] + s[l] * b_t[i][l]);
                let y = (t[l] * b[i - 1][l], 1.0 * b[i - 1][l] + t[l] * b_t[i - 1][l]);
                (b[i][l], b_t[i][l]) = (x.0 + y.0, x.1 + y.1);
            }
        }
        for l in 0..L {
            (b[0][l], b_t[0][l]) = (s[l] * b[0][l], s_t * b[0][l] + s[l] * b_t[0][l]);
        }
    }
    (b, b_t)
}

/// A [`RationalTensorPatch`] along one line of constant `u`
/// ([`RationalTensorPatch::line_at_u`]).
#[derive(Clone, Debug)]
pub struct ColumnJets<'a> {
    patch: &'a RationalTensorPatch,
    u: f64,
    /// The rows that count at `u`, with their Bernstein value and
    /// `u`-partial there; empty above [`STACK_DEGREE`], where the jets are
    /// the patch's own.
    rows: Vec<(usize, (f64, f64))>,
}

impl ColumnJets<'_> {
    /// The patch's jet at `(u, v)`.
    pub fn jet(&self, v: f64) -> SurfaceJet {
        if self.rows.is_empty() {
            return self.patch.jet(DVec2::new(self.u, v));
        }
        let q = self.patch.degrees().1;
        let mut bv = [(0.0, 0.0); STACK_DEGREE + 1];
        bernstein_jet(q, v, &mut bv);
        let control = &self.patch.control;
        jet_from_rows((self.rows.iter()).map(|&(i, bu)| (row_sums(&control[i], &bv), bu)))
    }
}

/// A row's sum `sum_j c_j B_j(v)` and its `v`-partial, from the Bernstein
/// jets `bv` at `v`.
fn row_sums(row: &[DVec4], bv: &[(f64, f64)]) -> (DVec4, DVec4) {
    let (mut inner, mut inner_v) = (DVec4::ZERO, DVec4::ZERO);
    for (&c, &(b, b_v)) in row.iter().zip(bv) {
        inner += c * b;
        inner_v += c * b_v;
    }
    (inner, inner_v)
}

/// `H` and its partials `H_u`, `H_v` from the rows' sums (in row order),
/// each with its row's Bernstein value and `u`-partial at `u`.
fn homogeneous_from_rows(rows: impl Iterator<Item = ((DVec4, DVec4), (f64, f64))>) -> [DVec4; 3] {
    let (mut h, mut h_u, mut h_v) = (DVec4::ZERO, DVec4::ZERO, DVec4::ZERO);
    for ((inner, inner_v), (a, a_u)) in rows {
        h += inner * a;
        h_u += inner * a_u;
        h_v += inner_v * a;
    }
    [h, h_u, h_v]
}

/// The jet from the rows' sums (in row order), each with its row's
/// Bernstein value and `u`-partial at `u`.
fn jet_from_rows(rows: impl Iterator<Item = ((DVec4, DVec4), (f64, f64))>) -> SurfaceJet {
    let [h, h_u, h_v] = homogeneous_from_rows(rows);
    let dual = |k: usize| Dual2 {
        v: h[k],
        x: h_u[k],
        y: h_v[k],
    };
    jet_from_homogeneous([dual(0), dual(1), dual(2), dual(3)])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A patch of bidegree `(p, q)` with random positive weights.
    fn random_patch(p: usize, q: usize, next: &mut impl FnMut() -> f64) -> RationalTensorPatch {
        let control: Vec<Vec<DVec4>> = (0..=p)
            .map(|_| {
                (0..=q)
                    .map(|_| DVec4::new(next() - 0.5, next(), next() * 3.0, 0.5 + next()))
                    .collect()
            })
            .collect();
        RationalTensorPatch::new(control).unwrap()
    }

    #[test]
    fn line_jets_are_the_jets() {
        let mut rng = crate::testing::TestRng::new(99);
        let mut next = || rng.unit();
        for (p, q) in [(1, 1), (2, 2), (2, 3), (3, 1), (7, 7), (8, 2), (2, 9)] {
            let patch = random_patch(p, q, &mut next);
            for v in [0.0, 1.0, next(), next()] {
                let line = patch.line_at_v(v);
                let us = [0.0, 1.0, next(), next(), next()];
                // The batched normals are the normals, bit for bit.
                let bits = |n: DVec3| n.to_array().map(f64::to_bits);
                let batch = line.normals_at(&us).into_iter().map(bits);
                assert!(
                    batch.eq(us.iter().map(|&u| bits(line.normal(u)))),
                    "({p}, {q})"
                );
                for u in us {
                    let (a, b) = (line.jet(u), patch.jet(DVec2::new(u, v)));
                    let bits = |j: SurfaceJet| {
                        [j.point, j.du, j.dv].map(|x| x.to_array().map(f64::to_bits))
                    };
                    assert_eq!(bits(a), bits(b), "({p}, {q}) at ({u}, {v})");
                    // `LineJets::normal` points along the jet's normal.
                    let (n, cross) = (line.normal(u), a.cross());
                    let cosine = n.dot(cross) / (n.length() * cross.length());
                    assert!(cosine > 1.0 - 1e-12, "({p}, {q}) at ({u}, {v}): {cosine}");
                }
            }
        }
    }

    #[test]
    fn column_jets_are_the_jets() {
        let mut rng = crate::testing::TestRng::new(98);
        let mut next = || rng.unit();
        for (p, q) in [(1, 1), (2, 2), (2, 3), (3, 1), (7, 7), (8, 2), (2, 9)] {
            let patch = random_patch(p, q, &mut next);
            for u in [0.0, 1.0, next(), next()] {
                let line = patch.line_at_u(u);
                for v in [0.0, 1.0, next(), next(), next()] {
                    let (a, b) = (line.jet(v), patch.jet(DVec2::new(u, v)));
                    assert_eq!(a, b, "({p}, {q}) at ({u}, {v})");
                }
            }
        }
    }

    #[test]
    fn grids_are_the_points_and_jets() {
        let mut rng = crate::testing::TestRng::new(97);
        let mut next = || rng.unit();
        for (p, q) in [
            (1, 1),
            (2, 2),
            (3, 1),
            (7, 7),
            (8, 2),
            (2, 9),
            (22, 22),
            (30, 30),
        ] {
            let patch = random_patch(p, q, &mut next);
            let us = [0.0, next(), 0.5, next(), 1.0];
            let vs = [1.0, next(), 0.0, next()];
            let (points, jets) = (patch.points_on_grid(&us, &vs), patch.jets_on_grid(&us, &vs));
            for (i, &u) in us.iter().enumerate() {
                for (j, &v) in vs.iter().enumerate() {
                    let uv = DVec2::new(u, v);
                    let bits = |x: DVec3| x.to_array().map(f64::to_bits);
                    assert_eq!(
                        bits(points[i][j]),
                        bits(patch.point(uv)),
                        "({p}, {q}) at {uv}"
                    );
                    assert_eq!(jets[i][j], patch.jet(uv), "({p}, {q}) at {uv}");
                    if p.max(q) <= STACK_DEGREE {
                        let jet_bits = |j: SurfaceJet| [j.point, j.du, j.dv].map(bits);
                        assert_eq!(jet_bits(jets[i][j]), jet_bits(patch.jet(uv)));
                    }
                }
            }
        }
    }

    /// A quarter of a cylinder of radius 1 around the z axis, height 2:
    /// bidegree (2, 1), the arc in u.
    fn cylinder() -> RationalTensorPatch {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let arc = [DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let points: Vec<Vec<DVec3>> = arc.iter().map(|&a| vec![a, a + DVec3::Z * 2.0]).collect();
        let weights = vec![vec![1.0, 1.0], vec![s, s], vec![1.0, 1.0]];
        RationalTensorPatch::from_points_weights(&points, &weights).unwrap()
    }

    #[test]
    fn cylinder_is_exact_with_exact_derivatives() {
        let c = cylinder();
        assert_eq!(c.degrees(), (2, 1));
        for a in 0..=8 {
            for b in 0..=8 {
                let uv = DVec2::new(a as f64 / 8.0, b as f64 / 8.0);
                let j2 = c.jet2(uv);
                let p = j2.first.point;
                assert!((p.truncate().length() - 1.0).abs() < 1e-15);
                assert!((p.z - 2.0 * uv.y).abs() < 1e-15);
                // The normal is radial and outward: at u = 0, R_u is along +y, R_v along +z.
                let n = j2.first.normal();
                assert!(
                    (n - p.truncate().extend(0.0)).length() < 1e-14,
                    "{n} at {p}"
                );
                assert!((j2.first.dv - DVec3::Z * 2.0).length() < 1e-14);
                assert!(j2.dvv.length() < 1e-14 && j2.duv.length() < 1e-14);
                // |R_u| is constant times the speed; R_uu has a component along -p.
                let (k, h) = j2.curvatures();
                assert!(
                    k.abs() < 1e-12 && (h.abs() - 0.5).abs() < 1e-12,
                    "K {k} H {h}"
                );
            }
        }
    }

    #[test]
    fn jet_is_the_dual_evaluation() {
        let mut rng = crate::testing::TestRng::new(7);
        let mut next = || rng.unit();
        for (p, q) in [(2, 2), (1, 3), (4, 2), (0, 1), (7, 2), (8, 1)] {
            let patch = random_patch(p, q, &mut next);
            for a in 0..=6 {
                for b in 0..=6 {
                    let uv =
                        DVec2::new(a as f64 / 6.0, if b == 6 { next() } else { b as f64 / 6.0 });
                    let dual = jet_from_homogeneous(
                        patch.homogeneous(Dual2::var_x(uv.x), Dual2::var_y(uv.y)),
                    );
                    assert_eq!(patch.jet(uv), dual, "({p}, {q}) at {uv}");
                }
            }
        }
    }

    #[test]
    fn boundaries_and_bernstein() {
        let c = cylinder();
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            assert!((c.boundary_u0().point(t) - c.point(DVec2::new(0.0, t))).length() < 1e-15);
            assert!((c.boundary_u1().point(t) - c.point(DVec2::new(1.0, t))).length() < 1e-15);
            assert!((c.boundary_v0().point(t) - c.point(DVec2::new(t, 0.0))).length() < 1e-15);
            assert!((c.boundary_v1().point(t) - c.point(DVec2::new(t, 1.0))).length() < 1e-15);
        }
        let b = bernstein(4, 0.3);
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((b[1] - 4.0 * 0.3 * 0.7f64.powi(3)).abs() < 1e-15);
        assert_eq!(
            RationalTensorPatch::new(vec![vec![DVec4::W], vec![]]),
            Err(PatchError::Shape)
        );
    }
}
