//! Rational Bezier curves in homogeneous form.
//!
//! A control point is stored as `[w x, w y, w z, w]`; the curve is
//! `C(t) = P(t).xyz / P(t).w` with `P(t) = sum_j B^n_j(t) P_j`.

use glam::{DVec3, DVec4};
use smallvec::SmallVec;

/// Lifts an affine point and weight to homogeneous coordinates `[w p, w]`.
pub fn homogeneous(point: DVec3, weight: f64) -> DVec4 {
    (point * weight).extend(weight)
}

/// Projects a homogeneous point back: `(point, weight)`.
pub fn affine(h: DVec4) -> (DVec3, f64) {
    (h.truncate() / h.w, h.w)
}

/// A homogeneous point moved by `by`: `[w b + w by, w]`, each coordinate
/// rounded once (a fused multiply-add), so that equal points stay equal.
pub fn translate(h: DVec4, by: DVec3) -> DVec4 {
    DVec4::new(
        h.w.mul_add(by.x, h.x),
        h.w.mul_add(by.y, h.y),
        h.w.mul_add(by.z, h.z),
        h.w,
    )
}

/// The derivative of `h.xyz / h.w` given `h` and its derivative `dh`.
pub fn project_derivative(h: DVec4, dh: DVec4) -> DVec3 {
    (dh.truncate() * h.w - h.truncate() * dh.w) / (h.w * h.w)
}

/// A rational Bezier curve of any degree.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalBezierCurve {
    /// Homogeneous control points `[w x, w y, w z, w]`; degree = len - 1.
    pub points: Vec<DVec4>,
}

impl RationalBezierCurve {
    /// From homogeneous control points (at least one).
    pub fn new(points: Vec<DVec4>) -> Self {
        assert!(!points.is_empty(), "a curve needs a control point");
        RationalBezierCurve { points }
    }

    /// From affine points and weights.
    pub fn from_points_weights(points: &[DVec3], weights: &[f64]) -> Self {
        Self::new(
            points
                .iter()
                .zip(weights)
                .map(|(&p, &w)| homogeneous(p, w))
                .collect(),
        )
    }

    /// The degree `n`.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The homogeneous point and its derivative at `t` (de Casteljau).
    pub fn eval_homogeneous(&self, t: f64) -> (DVec4, DVec4) {
        // On the stack up to degree 7: this runs for every sample of a
        // spring curve.
        const ON_STACK: usize = 8;
        let n = self.points.len();
        if n <= ON_STACK {
            let mut pts = [DVec4::ZERO; ON_STACK];
            pts[..n].copy_from_slice(&self.points);
            de_casteljau(&mut pts[..n], t)
        } else {
            de_casteljau(&mut self.points.clone(), t)
        }
    }

    /// The point at `t`.
    pub fn point(&self, t: f64) -> DVec3 {
        affine(self.eval_homogeneous(t).0).0
    }

    /// The points at `ts`, bit for bit [`Self::point`] at each: the same
    /// de Casteljau steps with the parameters in lanes, so that the
    /// divisions of many points overlap (a spring curve's check samples 63).
    /// Test: `points_at_is_point_bit_for_bit`.
    pub fn points_at(&self, ts: &[f64]) -> Vec<DVec3> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX, checked just above.
            return unsafe { self.points_at_avx(ts) };
        }
        self.points_at_lanes(ts)
    }

    /// [`Self::points_at`] with the lanes four to a register: the same
    /// products and sums (no fused multiply-add), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn points_at_avx(&self, ts: &[f64]) -> Vec<DVec3> {
        self.points_at_lanes(ts)
    }

    #[inline(always)]
    fn points_at_lanes(&self, ts: &[f64]) -> Vec<DVec3> {
        const LANES: usize = 8;
        let n = self.points.len();
        let mut out = Vec::with_capacity(ts.len());
        // The de Casteljau levels, on the stack up to degree 7.
        let mut level: smallvec::SmallVec<[[[f64; LANES]; 4]; 8]> =
            smallvec::smallvec![[[0.0; LANES]; 4]; n];
        for chunk in ts.chunks(LANES) {
            let mut t = [0.0; LANES];
            t[..chunk.len()].copy_from_slice(chunk);
            for (row, p) in level.iter_mut().zip(&self.points) {
                *row = p.to_array().map(|c| [c; LANES]);
            }
            // `DVec4::lerp`, `a (1 - t) + b t`, lane by lane.
            let s = t.map(|t| 1.0 - t);
            for width in (1..n).rev() {
                for j in 0..width {
                    let (head, tail) = level.split_at_mut(j + 1);
                    let (a, b) = (&mut head[j], &tail[0]);
                    for (a, b) in a.iter_mut().zip(b) {
                        for l in 0..LANES {
                            a[l] = a[l] * s[l] + b[l] * t[l];
                        }
                    }
                }
            }
            // `DVec3 / f64`, lane by lane: the divisions side by side.
            let [x, y, z, w] = &level[0];
            let [x, y, z] =
                [x, y, z].map(|c| std::array::from_fn::<f64, LANES, _>(|l| c[l] / w[l]));
            out.extend((0..chunk.len()).map(|l| DVec3::new(x[l], y[l], z[l])));
        }
        out
    }

    /// The derivative `dC/dt` at `t`.
    pub fn derivative(&self, t: f64) -> DVec3 {
        let (h, dh) = self.eval_homogeneous(t);
        project_derivative(h, dh)
    }

    /// The same curve one degree higher: `Q_j = j/(n+1) P_{j-1} + (1 - j/(n+1)) P_j`.
    pub fn elevate(&self) -> Self {
        let n = self.degree();
        let p = &self.points;
        let mut q = Vec::with_capacity(n + 2);
        q.push(p[0]);
        for j in 1..=n {
            let a = j as f64 / (n + 1) as f64;
            q.push(p[j - 1] * a + p[j] * (1.0 - a));
        }
        q.push(p[n]);
        Self::new(q)
    }

    /// The piece over `[t0, t1]` (`0 <= t0 < t1 <= 1`), its parameter
    /// running over `[0, 1]`: a rational Bezier curve of the same degree
    /// whose control points, where the weights are positive, hold it in
    /// their convex hull: the outer edges of two de Casteljau triangles,
    /// the piece over `[0, t1]` and of that the piece from `t0 / t1` on,
    /// on the stack up to degree 7.
    /// Test: `segments_are_the_curve`.
    pub fn segment(&self, t0: f64, t1: f64) -> Self {
        let mut level: SmallVec<[DVec4; 8]> = self.points.iter().copied().collect();
        let n = level.len();
        let mut head: SmallVec<[DVec4; 8]> = SmallVec::with_capacity(n);
        head.push(level[0]);
        for r in 1..n {
            for i in 0..n - r {
                level[i] = level[i].lerp(level[i + 1], t1);
            }
            head.push(level[0]);
        }
        let (t, mut piece) = (t0 / t1, vec![DVec4::ZERO; n]);
        piece[n - 1] = head[n - 1];
        for r in 1..n {
            for i in 0..n - r {
                head[i] = head[i].lerp(head[i + 1], t);
            }
            piece[n - 1 - r] = head[n - 1 - r];
        }
        Self::new(piece)
    }

    /// The curve with its parameter reversed, `t -> 1 - t`.
    pub fn reversed(&self) -> Self {
        Self::new(self.points.iter().rev().copied().collect())
    }
}

/// The homogeneous point and derivative at `t` from the control points
/// `pts`, overwritten by the de Casteljau steps.
fn de_casteljau(pts: &mut [DVec4], t: f64) -> (DVec4, DVec4) {
    let n = pts.len();
    if n == 1 {
        return (pts[0], DVec4::ZERO);
    }
    for level in 1..n - 1 {
        for j in 0..n - level {
            pts[j] = pts[j].lerp(pts[j + 1], t);
        }
    }
    let d = (pts[1] - pts[0]) * (n - 1) as f64;
    (pts[0].lerp(pts[1], t), d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quarter_circle() -> RationalBezierCurve {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        RationalBezierCurve::from_points_weights(
            &[DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            &[1.0, s, 1.0],
        )
    }

    /// A rational cubic with unequal weights.
    fn weighted_cubic() -> RationalBezierCurve {
        RationalBezierCurve::from_points_weights(
            &[
                DVec3::ZERO,
                DVec3::new(1.0, 2.0, 0.5),
                DVec3::new(2.0, -1.0, 1.0),
                DVec3::X * 3.0,
            ],
            &[1.0, 0.3, 2.0, 1.0],
        )
    }

    #[test]
    fn points_at_is_point_bit_for_bit() {
        let mut seed = 7u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let ts: Vec<f64> = (0..=70).map(|j| j as f64 / 64.0 - 0.05).collect();
        for degree in 0..10 {
            let points = (0..=degree)
                .map(|_| DVec4::new(next() - 0.5, next() - 0.5, next() - 0.5, 0.5 + next()))
                .collect();
            let curve = RationalBezierCurve::new(points);
            let batch = curve.points_at(&ts);
            assert_eq!(batch.len(), ts.len());
            for (&t, p) in ts.iter().zip(&batch) {
                assert_eq!(
                    p.to_array(),
                    curve.point(t).to_array(),
                    "degree {degree}, t {t}"
                );
            }
        }
    }

    #[test]
    fn segments_are_the_curve() {
        let c = weighted_cubic();
        for (t0, t1) in [
            (0.0, 1.0),
            (1.0 / 64.0, 63.0 / 64.0),
            (0.25, 0.5),
            (0.0, 0.1),
        ] {
            let piece = c.segment(t0, t1);
            assert_eq!(piece.degree(), 3);
            for j in 0..=10 {
                let s = j as f64 / 10.0;
                let t = t0 + s * (t1 - t0);
                assert!(
                    (piece.point(s) - c.point(t)).length() < 1e-14,
                    "{t0} {t1} {s}"
                );
            }
        }
    }

    #[test]
    fn quarter_circle_is_exact_and_elevation_keeps_it() {
        let c = quarter_circle();
        let e = c.elevate().elevate();
        assert_eq!(e.degree(), 4);
        for j in 0..=20 {
            let t = j as f64 / 20.0;
            assert!((c.point(t).length() - 1.0).abs() < 1e-15);
            assert!((e.point(t) - c.point(t)).length() < 1e-15);
            assert!((e.derivative(t) - c.derivative(t)).length() < 1e-13);
            // Tangent of a circle is perpendicular to the radius.
            assert!(c.point(t).dot(c.derivative(t)).abs() < 1e-14);
        }
    }

    #[test]
    fn derivative_matches_a_central_difference() {
        let c = weighted_cubic();
        let h = 1e-6;
        for t in [0.0, 0.2, 0.5, 0.9, 1.0] {
            let fd = (c.point(t + h) - c.point(t - h)) / (2.0 * h);
            assert!((fd - c.derivative(t)).length() < 1e-6);
        }
        assert!((c.reversed().point(0.3) - c.point(0.7)).length() < 1e-15);
    }
}
