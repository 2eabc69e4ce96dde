//! What every parametric surface here can tell: a point, its exact first
//! and second partial derivatives, the normal and the curvatures.

use glam::{DVec2, DVec3};

/// Position and exact first partials at a parameter point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceJet {
    /// The surface point.
    pub point: DVec3,
    /// dS/du.
    pub du: DVec3,
    /// dS/dv.
    pub dv: DVec3,
}

impl SurfaceJet {
    /// `du x dv` (not normalised): its length is the area scale, its sign the orientation.
    pub fn cross(&self) -> DVec3 {
        self.du.cross(self.dv)
    }

    /// The unit normal `du x dv / |du x dv|` (NaN where the surface is singular).
    pub fn normal(&self) -> DVec3 {
        self.cross().normalize()
    }
}

/// A Jacobian `S_x x S_y` ([`SurfaceJet::cross`]) with its squared
/// length, as a regularity check reads it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Jacobian {
    /// `S_x x S_y`.
    pub cross: DVec3,
    /// `cross.length_squared()`.
    pub length_squared: f64,
}

impl Jacobian {
    /// The Jacobian `cross` with its squared length.
    pub fn new(cross: DVec3) -> Self {
        Jacobian {
            cross,
            length_squared: cross.length_squared(),
        }
    }
}

/// Position with exact first and second partials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceJet2 {
    /// Position and first partials.
    pub first: SurfaceJet,
    /// d2S/du2.
    pub duu: DVec3,
    /// d2S/dudv.
    pub duv: DVec3,
    /// d2S/dv2.
    pub dvv: DVec3,
}

impl SurfaceJet2 {
    /// Gaussian and mean curvature `(K, H)` from the two fundamental forms
    /// (sign of H: positive where the surface bends away from its normal).
    pub fn curvatures(&self) -> (f64, f64) {
        let SurfaceJet { du, dv, .. } = self.first;
        let n = self.first.normal();
        let (e, f, g) = (du.dot(du), du.dot(dv), dv.dot(dv));
        let (l, m, nn) = (self.duu.dot(n), self.duv.dot(n), self.dvv.dot(n));
        let det = e * g - f * f;
        let k = (l * nn - m * m) / det;
        let h = -(e * nn - 2.0 * f * m + g * l) / (2.0 * det);
        (k, h)
    }
}

/// A parametric surface with exact derivatives.
pub trait Surface {
    /// The point at parameter `uv`.
    fn point(&self, uv: DVec2) -> DVec3 {
        self.jet(uv).point
    }
    /// Point and first partials at `uv`.
    fn jet(&self, uv: DVec2) -> SurfaceJet;
    /// Point, first and second partials at `uv`.
    fn jet2(&self, uv: DVec2) -> SurfaceJet2;
}

/// Why a control net does not make a triangular or tensor-product patch.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PatchError {
    /// Wrong number of control points for the degree(s).
    #[error("expected {expected} control points, got {got}")]
    WrongCount {
        /// What the degree(s) need.
        expected: usize,
        /// Supplied.
        got: usize,
    },
    /// A control point or weight is NaN or infinite.
    #[error("control point {0} is not finite")]
    NotFinite(usize),
    /// No control points, or rows of different lengths.
    #[error("the control net is empty or not rectangular")]
    Shape,
}

/// The surface jet of `h.xyz / h.w` from a homogeneous point carried as dual numbers.
pub(crate) fn jet_from_homogeneous(h: [crate::jet::Dual2; 4]) -> SurfaceJet {
    let w = h[3];
    let q = [h[0] / w, h[1] / w, h[2] / w];
    SurfaceJet {
        point: DVec3::new(q[0].v, q[1].v, q[2].v),
        du: DVec3::new(q[0].x, q[1].x, q[2].x),
        dv: DVec3::new(q[0].y, q[1].y, q[2].y),
    }
}

/// The second-order jet of `h.xyz / h.w` from a homogeneous point carried as [`crate::Jet2`].
pub(crate) fn jet2_from_homogeneous(h: [crate::jet::Jet2; 4]) -> SurfaceJet2 {
    let w = h[3];
    let q = [h[0] / w, h[1] / w, h[2] / w];
    let v = |f: fn(&crate::jet::Jet2) -> f64| DVec3::new(f(&q[0]), f(&q[1]), f(&q[2]));
    SurfaceJet2 {
        first: SurfaceJet {
            point: v(|j| j.v),
            du: v(|j| j.x),
            dv: v(|j| j.y),
        },
        duu: v(|j| j.xx),
        duv: v(|j| j.xy),
        dvv: v(|j| j.yy),
    }
}
