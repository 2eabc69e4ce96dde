//! Continuity and quality of a vertex blend, from exact derivatives.
//!
//! Per seam: the largest positional gap and the largest angle between unit
//! normals (and whether the normals agree in orientation). Per patch:
//! regularity over the whole domain (the denominator stays positive and the
//! Jacobian `S_x x S_y` never vanishes or flips) and a fairness figure.

use crate::fold_search::FoldSearch;
use crate::plan::Side;
use crate::vertex::SetbackVertexBlend;
use glam::{DVec2, DVec3};
use setback_spatch::SurfaceJet;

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

/// Regularity of the S-patch over its whole domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regularity {
    /// Smallest denominator (weight sum) over the samples, relative to the largest.
    pub min_denominator: f64,
    /// Smallest `|S_x x S_y|` over the samples, relative to the median.
    pub min_jacobian: f64,
    /// Neighbouring samples whose Jacobians point apart (a fold).
    pub flips: usize,
    /// The smallest cosine between neighbouring samples' normals: how
    /// near the patch comes to a fold or a crease at this sampling (1 for
    /// a plane; above 0.9 on the catalog at 8 rings; 0 or less is a flip).
    pub min_cosine: f64,
    /// Samples whose normal points against the faces: its dot product with
    /// their normals' sum is negative. Counted only where every face normal
    /// is strictly on that sum's side (at a vertex whose faces face every
    /// way, like a saddle's or one with flat face corners, the sum says
    /// nothing; there the fold and seam checks cover the orientation).
    pub inward: usize,
}

impl Regularity {
    /// No pole, no fold, no degenerate point.
    pub fn is_regular(&self) -> bool {
        self.min_denominator > 1e-9 && self.min_jacobian > 1e-6 && self.flips == 0
    }

    /// The worse figure of each, from two samplings of the same patch
    /// (flips and inward samples add up).
    pub fn worst_with(&self, other: &Regularity) -> Regularity {
        Regularity {
            min_denominator: self.min_denominator.min(other.min_denominator),
            min_jacobian: self.min_jacobian.min(other.min_jacobian),
            flips: self.flips + other.flips,
            min_cosine: self.min_cosine.min(other.min_cosine),
            inward: self.inward + other.inward,
        }
    }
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
        let seams = (0..self.plan.len())
            .map(|s| self.seam_report(s, samples))
            .collect();
        let (on_rings, gaussian_range, mean_range) = self.regularity(rings);
        // The rings and the search that follows folds along the sides
        // (and over the whole domain where ring samples point apart).
        let regularity = self.regularity_confirmed(&on_rings, &FoldSearch::default());
        let circle_error = self
            .edge_blends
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
            shared_mismatch: self.shared_mismatch,
        }
    }

    /// Seam `s` at `samples + 1` parameters, from the single-point jets
    /// (compensated sums: the accurate normals).
    pub(crate) fn seam_report(&self, s: usize, samples: usize) -> SeamReport {
        let jets: Vec<SurfaceJet> = self
            .side_points(s, samples)
            .iter()
            .map(|&p| self.patch.jet(p))
            .collect();
        self.seam_report_from(s, &jets)
    }

    /// [`Self::seam_report`] from batched jets: plain sums, several times
    /// faster, with normals to about 1e-10 rad at many sides instead of
    /// 1e-11 (for checks that run on every vertex of a solid).
    pub(crate) fn seam_report_batched(&self, s: usize, samples: usize) -> SeamReport {
        let jets = self.patch.jets(&self.side_points(s, samples));
        self.seam_report_from(s, &jets)
    }

    fn side_points(&self, s: usize, samples: usize) -> Vec<DVec2> {
        let domain = self.patch.domain();
        (0..=samples)
            .map(|j| domain.side_point(s, j as f64 / samples as f64))
            .collect()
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
        let edge_patch = match self.plan.sides[s] {
            Side::Edge(k) => Some(self.edge_blends[k].patch()),
            Side::Face { .. } => None,
        };
        for (j, a) in jets.iter().enumerate() {
            let t = j as f64 / samples as f64;
            let (gap, normal) = match self.plan.sides[s] {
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
                    let n = self.config.faces[face].normal.normalize();
                    ((a.point - self.config.vertex).dot(n).abs(), n)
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

    /// Domain samples on concentric polygons: ring `q` of `rings` is the
    /// polygon scaled by `q / rings` with `q` points per side.
    pub(crate) fn ring_samples(&self, rings: usize) -> Vec<Vec<DVec2>> {
        let domain = self.patch.domain();
        let m = domain.sides();
        let centre = domain.centre();
        (0..=rings)
            .map(|q| {
                if q == 0 {
                    return vec![centre];
                }
                (0..m * q)
                    .map(|i| {
                        let (s, j) = (i / q, i % q);
                        centre
                            + (domain.side_point(s, j as f64 / q as f64) - centre)
                                * (q as f64 / rings as f64)
                    })
                    .collect()
            })
            .collect()
    }

    /// Regularity and curvature ranges (second derivatives at every sample).
    pub(crate) fn regularity(&self, rings: usize) -> (Regularity, (f64, f64), (f64, f64)) {
        let radius = self.config.edges.iter().map(|e| e.radius).sum::<f64>()
            / self.config.edges.len() as f64;
        let nbar = self.config.faces.iter().map(|f| f.normal).sum::<DVec3>();
        let meaningful = nbar.length() > 1e-9
            && self
                .config
                .faces
                .iter()
                .all(|f| f.normal.dot(nbar) > 1e-9 * nbar.length());
        let samples = self.ring_samples(rings);
        let (mut kmin, mut kmax, mut hmin, mut hmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut inward = 0;
        let mut dens = Vec::new();
        let jac: Vec<Vec<DVec3>> = samples
            .iter()
            .map(|ring| {
                ring.iter()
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
                        c
                    })
                    .collect()
            })
            .collect();
        let mut r = assess(&jac, &dens);
        r.inward = inward;
        (r, (kmin, kmax), (hmin, hmax))
    }

    /// Regularity alone, from batched first derivatives (cheap enough to
    /// run on every vertex of a large solid).
    pub fn regularity_first_order(&self, rings: usize) -> Regularity {
        self.regularity_of_rings(rings, 0)
    }

    /// [`Self::regularity_first_order`] on the outer rings `from..=rings`
    /// alone (of a sampling with `rings` rings): a fine look at the band
    /// along the boundary, where folds start.
    pub fn regularity_near_boundary(&self, rings: usize, from: usize) -> Regularity {
        self.regularity_of_rings(rings, from.min(rings))
    }

    fn regularity_of_rings(&self, rings: usize, from: usize) -> Regularity {
        let mut samples = self.ring_samples(rings);
        samples.drain(..from);
        let flat: Vec<DVec2> = samples.iter().flatten().copied().collect();
        let (jets, dens) = self.patch.jets_and_denominators(&flat);
        let mut it = jets.iter().map(|j| j.cross());
        let jac: Vec<Vec<DVec3>> = samples
            .iter()
            .map(|ring| {
                ring.iter()
                    .map(|_| it.next().expect("one jet per sample"))
                    .collect()
            })
            .collect();
        assess(&jac, &dens)
    }
}

/// Denominator range, smallest Jacobian relative to the median, and flips
/// between neighbours along and across rings.
fn assess(jac: &[Vec<DVec3>], dens: &[f64]) -> Regularity {
    let max_den = dens.iter().cloned().fold(f64::MIN, f64::max);
    let min_den = dens.iter().cloned().fold(f64::MAX, f64::min);
    let mut lengths: Vec<f64> = jac.iter().flatten().map(|c| c.length()).collect();
    lengths.sort_by(|a, b| a.total_cmp(b));
    let median = lengths[lengths.len() / 2];
    let mut flips = 0;
    let mut min_cosine: f64 = 1.0;
    // A pair flips where its Jacobians point apart (or one vanishes).
    let mut pair = |a: DVec3, b: DVec3| {
        let cosine = a.dot(b) / (a.length() * b.length()).max(f64::MIN_POSITIVE);
        min_cosine = min_cosine.min(cosine);
        flips += usize::from(cosine <= 0.0);
    };
    for q in 1..jac.len() {
        let count = jac[q].len();
        let inner_count = jac[q - 1].len();
        for i in 0..count {
            pair(jac[q][i], jac[q][(i + 1) % count]);
            // The nearest point of the ring inside.
            let inner =
                ((i as f64) * inner_count as f64 / count as f64).round() as usize % inner_count;
            pair(jac[q][i], jac[q - 1][inner]);
        }
    }
    Regularity {
        min_denominator: min_den / max_den,
        min_jacobian: lengths[0] / median,
        flips,
        min_cosine,
        inward: 0,
    }
}
