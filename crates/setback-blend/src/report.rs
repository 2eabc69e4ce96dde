//! Continuity and quality of a vertex blend, from exact derivatives.
//!
//! Per seam: the largest positional gap and the largest angle between unit
//! normals (and whether the normals agree in orientation). Per patch:
//! regularity over the whole domain (the denominator stays positive and the
//! Jacobian `S_x x S_y` never vanishes or flips) and a fairness figure.

use crate::plan::Side;
use crate::regularity::{self, FoldSearch, Regularity};
use crate::vertex::SetbackVertexBlend;
use glam::{DVec2, DVec3};
use setback_spatch::{Jacobian, SurfaceJet};

/// What the S-patch side meets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Neighbour {
    /// Edge blend `k`, along its section at the setback.
    EdgeBlend(usize),
    /// Face `k` (a plane).
    Face(usize),
}

/// Continuity along one seam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeamReport {
    /// The S-patch side (0-based).
    pub side: usize,
    /// What it meets.
    pub neighbour: Neighbour,
    /// Largest distance between the two surfaces' points.
    pub max_gap: f64,
    /// Largest angle between the unit normals, radians.
    pub max_angle: f64,
    /// Whether the normals point the same way at every sample.
    pub consistent: bool,
}

/// The whole report for a vertex blend.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendReport {
    /// One per S-patch side.
    pub seams: Vec<SeamReport>,
    /// Regularity of the S-patch.
    pub regularity: Regularity,
    /// Range of Gaussian curvature times r^2 over the S-patch.
    pub gaussian_range: (f64, f64),
    /// Range of mean curvature times r.
    pub mean_range: (f64, f64),
    /// Largest error of the edge blends against their circles, relative to r.
    pub circle_error: f64,
    /// Disagreement between rules on shared control points.
    pub shared_mismatch: f64,
}

impl BlendReport {
    /// Largest gap over all seams.
    pub fn max_gap(&self) -> f64 {
        self.seams.iter().map(|s| s.max_gap).fold(0.0, f64::max)
    }

    /// Largest normal angle over all seams.
    pub fn max_angle(&self) -> f64 {
        self.seams.iter().map(|s| s.max_angle).fold(0.0, f64::max)
    }

    /// Whether every seam's normals agree in orientation.
    pub fn consistent(&self) -> bool {
        self.seams.iter().all(|s| s.consistent)
    }

    /// A fairness figure: the spread of mean curvature times r (0 for a sphere).
    pub fn fairness(&self) -> f64 {
        self.mean_range.1 - self.mean_range.0
    }
}

/// Angle between two vectors, robust near 0 (atan2 of |a x b| and a . b).
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

impl SetbackVertexBlend {
    /// Checks every seam at `samples + 1` parameters and the domain on a
    /// grid of `rings` concentric polygons and by the default
    /// [`FoldSearch`] (the worst of both).
    pub fn report(&self, samples: usize, rings: usize) -> BlendReport {
        let seams = (0..self.plan().len())
            .map(|s| self.seam_report(s, samples))
            .collect();
        let (on_rings, gaussian_range, mean_range) = self.curvature_on_rings(rings);
        // The rings and the search that follows folds along the sides
        // (and over the whole domain where ring samples point apart).
        let regularity = regularity::confirm(&self.patch, &on_rings, &FoldSearch::DEFAULT);
        let circle_error = self
            .edge_blends()
            .iter()
            .map(|e| {
                let patch = e.patch();
                let mut worst: f64 = 0.0;
                for a in 0..=samples {
                    for c in 0..=4 {
                        let p = patch.point(DVec2::new(a as f64 / samples as f64, c as f64 / 4.0));
                        worst = worst.max((e.axis_distance(p) - e.radius).abs() / e.radius);
                    }
                }
                worst
            })
            .fold(0.0, f64::max);
        BlendReport {
            seams,
            regularity,
            gaussian_range,
            mean_range,
            circle_error,
            shared_mismatch: self.shared_mismatch(),
        }
    }

    /// Seam `s` at `samples + 1` parameters, from the single-point jets
    /// (compensated sums: the accurate normals).
    pub(crate) fn seam_report(&self, s: usize, samples: usize) -> SeamReport {
        let jets: Vec<SurfaceJet> = regularity::side_points(&self.patch, s, samples)
            .iter()
            .map(|&p| self.patch.jet(p))
            .collect();
        self.seam_report_from(s, &jets)
    }

    /// The seam report from the S-patch's jets at the side's samples.
    fn seam_report_from(&self, s: usize, jets: &[SurfaceJet]) -> SeamReport {
        let samples = jets.len() - 1;
        let mut rep = SeamReport {
            side: s,
            neighbour: Neighbour::Face(0),
            max_gap: 0.0,
            max_angle: 0.0,
            consistent: true,
        };
        let edge_patch = match self.plan().sides[s] {
            Side::Edge(k) => Some(self.edge_blends()[k].patch()),
            Side::Face { .. } => None,
        };
        for (j, a) in jets.iter().enumerate() {
            let t = j as f64 / samples as f64;
            let (gap, normal) = match self.plan().sides[s] {
                Side::Edge(k) => {
                    rep.neighbour = Neighbour::EdgeBlend(k);
                    // The S-patch runs the section backwards: t <-> u = 1 - t.
                    let e = edge_patch
                        .as_ref()
                        .expect("edge side")
                        .jet(DVec2::new(1.0 - t, 0.0));
                    ((a.point - e.point).length(), e.normal())
                }
                Side::Face { face, .. } => {
                    rep.neighbour = Neighbour::Face(face);
                    let n = self.config().faces[face].normal.normalize();
                    ((a.point - self.config().vertex).dot(n).abs(), n)
                }
            };
            let na = a.normal();
            rep.max_gap = rep.max_gap.max(gap);
            let angle = angle_between(na, normal);
            rep.max_angle = rep.max_angle.max(angle.min(std::f64::consts::PI - angle));
            rep.consistent &= na.dot(normal) > 0.0;
        }
        rep
    }

    /// Regularity and curvature ranges on `rings` rings (second
    /// derivatives at every sample, the accurate jets).
    fn curvature_on_rings(&self, rings: usize) -> (Regularity, (f64, f64), (f64, f64)) {
        let radius = self.config().edges.iter().map(|e| e.radius).sum::<f64>()
            / self.config().edges.len() as f64;
        let nbar = self.config().faces.iter().map(|f| f.normal).sum::<DVec3>();
        let meaningful = nbar.length() > 1e-9
            && self
                .config()
                .faces
                .iter()
                .all(|f| f.normal.dot(nbar) > 1e-9 * nbar.length());
        let samples = regularity::ring_samples(&self.patch, rings);
        let (mut kmin, mut kmax, mut hmin, mut hmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut inward = 0;
        let mut dens = Vec::new();
        let jac: Vec<Jacobian> = samples
            .iter()
            .flatten()
            .map(|&p| {
                dens.push(self.patch.denominator(p));
                let j2 = self.patch.jet2(p);
                let c = j2.first.cross();
                if meaningful && c.dot(nbar) < 0.0 {
                    inward += 1;
                }
                let (k, h) = j2.curvatures();
                if k.is_finite() && h.is_finite() {
                    kmin = kmin.min(k * radius * radius);
                    kmax = kmax.max(k * radius * radius);
                    hmin = hmin.min(h * radius);
                    hmax = hmax.max(h * radius);
                }
                Jacobian::new(c)
            })
            .collect();
        let m = self.patch.domain().sides();
        let mut r = regularity::rings::assess(&jac, m, 0..=rings, &dens);
        r.inward = inward;
        (r, (kmin, kmax), (hmin, hmax))
    }
}
