//! Circular edge blends: rational tensor-product patches of degree (2, 2)
//! (paper eq. 22-23).
//!
//! The cross-section at distance `s` along the edge is the rational
//! quadratic arc `r0 = P + c q_after`, `r1 = P`, `r2 = P + c q_before`
//! (`P = V + s t`, `c = r / tan(alpha/2)`) with weights `(1, sin(alpha/2), 1)`:
//! an exact circle of radius `r` tangent to both faces. Row `j = 0` is the
//! section at the setback, row 2 lies `run` further along the edge and row 1
//! sits at `mu` between them, so `mu` sets the speed of the parametrisation
//! along the edge at the setback, which the vertex blend copies.

use crate::config::EdgeFrame;
use glam::{DVec3, DVec4};
use setback_spatch::{homogeneous, translate, AxisRotation, RationalTensorPatch};

/// The circular blend of one edge, from its setback onwards.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeBlend {
    /// Which edge of the vertex.
    pub edge: usize,
    /// Radius of the arc.
    pub radius: f64,
    /// A point on the rolling-ball axis (the arcs' centres) and its direction.
    pub axis: (DVec3, DVec3),
    /// Homogeneous control points `control[i][j]`: `i` across the edge (0 on
    /// the face after the edge, 2 on the face before), `j` along it.
    pub control: [[DVec4; 3]; 3],
}

impl EdgeBlend {
    /// The blend of edge `edge` at vertex `vertex` with the given frame,
    /// radius, setback `d`, run length and (effective) mu.
    pub fn new(
        edge: usize,
        vertex: DVec3,
        frame: &EdgeFrame,
        radius: f64,
        d: f64,
        run: f64,
        mu: f64,
    ) -> Self {
        let weight = (frame.alpha / 2.0).sin();
        let section = |s: f64| {
            let p = vertex + frame.t * s;
            [
                homogeneous(p + frame.q_after * frame.contact, 1.0),
                homogeneous(p, weight),
                homogeneous(p + frame.q_before * frame.contact, 1.0),
            ]
        };
        let row0 = section(d);
        let row2 = section(d + run);
        let mut control = [[DVec4::ZERO; 3]; 3];
        for i in 0..3 {
            control[i] = [row0[i], row0[i] * (1.0 - mu) + row2[i] * mu, row2[i]];
        }
        let bisector = (frame.q_after + frame.q_before).normalize();
        let centre = vertex + frame.t * d + bisector * (radius / (frame.alpha / 2.0).sin());
        EdgeBlend {
            edge,
            radius,
            axis: (centre, frame.t),
            control,
        }
    }

    /// The same blend turned by `rotation` about the origin and moved by
    /// `by`: its axis and every homogeneous control point turned and
    /// [`translate`]d, so that points it shares bit for bit with the
    /// S-patch ([`RationalSPatch::moved`](setback_spatch::RationalSPatch::moved)) stay shared.
    pub fn moved(&self, rotation: AxisRotation, by: DVec3) -> Self {
        let (point, direction) = self.axis;
        EdgeBlend {
            axis: (rotation.apply(point) + by, rotation.apply(direction)),
            control: (self.control)
                .map(|column| column.map(|h| translate(rotation.apply_homogeneous(h), by))),
            ..*self
        }
    }

    /// Homogeneous point of row `j` (along the edge), column `i` (across).
    pub fn row(&self, j: usize) -> [DVec4; 3] {
        [self.control[0][j], self.control[1][j], self.control[2][j]]
    }

    /// The patch, for evaluation (u across the edge, v along it).
    pub fn patch(&self) -> RationalTensorPatch {
        RationalTensorPatch::new(self.control.iter().map(|col| col.to_vec()).collect())
            .expect("a 3 x 3 net of finite points")
    }

    /// Distance of `p` from the rolling-ball axis.
    pub fn axis_distance(&self, p: DVec3) -> f64 {
        let (c, t) = self.axis;
        let d = p - c;
        (d - t * d.dot(t)).length()
    }
}
