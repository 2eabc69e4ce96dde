//! Approximation of an exact piece whose degree is above the cap: a
//! polynomial tensor patch of bidegree `(d, d)` fitted to the piece's
//! points by least squares, boundaries first.
//!
//! 1. The four corners are the exact corners.
//! 2. Each boundary curve is fitted on its own, from the exact boundary's
//!    points alone (ends fixed), so two pieces that share a boundary
//!    (the seam between neighbouring pieces of one S-patch, the same curve
//!    with the same parameter) get the same fitted curve: the seam is
//!    closed to rounding, and that curve is the edge's curve.
//! 3. The inner control points are the least-squares fit of what the
//!    boundary rows leave, on a tensor grid of Chebyshev-Lobatto points;
//!    on a tensor grid the least-squares problem separates:
//!    `C = P F P^T` with `P` the pseudo-inverse of the Bernstein collocation
//!    matrix's inner columns (Householder QR).
//!
//! Then the fit is measured against the exact piece on a finer grid
//! ([`Deviation`]): the largest distance and the largest angle between
//! unit normals. The S-patch sides stay exact curves (the neighbouring
//! plane and edge blend are exact): they lie within the measured distance
//! of the fitted surface. Tests: `tests/approx.rs`.

use glam::DVec3;
use setback_spatch::RationalTensorPatch;

/// Measured difference between a fit and the exact piece.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Deviation {
    /// Largest distance between points of the same parameter.
    pub position: f64,
    /// Largest angle between unit normals (radians).
    pub normal: f64,
}

impl Deviation {
    /// The larger of each.
    pub fn max(self, o: Deviation) -> Deviation {
        Deviation {
            position: self.position.max(o.position),
            normal: self.normal.max(o.normal),
        }
    }
}

/// Parameter samples per direction used to measure a fit.
pub const MEASURE_SAMPLES: usize = 41;

/// `B^d_c(t)`, `c = 0..=d`.
fn bernstein(d: usize, t: f64) -> Vec<f64> {
    let mut b = vec![0.0; d + 1];
    b[0] = 1.0;
    for k in 1..=d {
        for c in (1..=k).rev() {
            b[c] = (1.0 - t) * b[c] + t * b[c - 1];
        }
        b[0] *= 1.0 - t;
    }
    b
}

/// Chebyshev-Lobatto points on `[0, 1]`, both ends included.
fn nodes(count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / (count - 1) as f64).cos()))
        .collect()
}

/// The pseudo-inverse of a tall full-rank `rows x cols` matrix (row-major),
/// `cols x rows`, by Householder QR.
fn pseudo_inverse(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let (rows, cols) = (a.len(), a[0].len());
    let mut r: Vec<Vec<f64>> = a.to_vec();
    // Q^T accumulated on the identity.
    let mut qt: Vec<Vec<f64>> = (0..rows)
        .map(|i| (0..rows).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for k in 0..cols {
        let norm = (k..rows).map(|i| r[i][k] * r[i][k]).sum::<f64>().sqrt();
        let alpha = if r[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..rows).map(|i| r[i][k]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for m in [&mut r, &mut qt] {
            for j in 0..m[0].len() {
                let dot: f64 = (k..rows).map(|i| v[i - k] * m[i][j]).sum();
                let f = 2.0 * dot / vv;
                for i in k..rows {
                    m[i][j] -= f * v[i - k];
                }
            }
        }
    }
    // Solve R X = Q^T (first cols rows) by back substitution.
    let mut x = vec![vec![0.0; rows]; cols];
    for j in 0..rows {
        for i in (0..cols).rev() {
            let s: f64 = (i + 1..cols).map(|c| r[i][c] * x[c][j]).sum();
            x[i][j] = (qt[i][j] - s) / r[i][i];
        }
    }
    x
}

/// What a fit of degree `d` on `count` nodes needs: the nodes, the
/// collocation rows `B^d(t_i)` and the inner columns' pseudo-inverse.
pub struct Fitter {
    degree: usize,
    nodes: Vec<f64>,
    basis: Vec<Vec<f64>>,
    inner: Vec<Vec<f64>>,
}

impl Fitter {
    /// A fitter of degree `degree >= 2` on `2 degree + 1` nodes.
    pub fn new(degree: usize) -> Self {
        let nodes = nodes(2 * degree + 1);
        let basis: Vec<Vec<f64>> = nodes.iter().map(|&t| bernstein(degree, t)).collect();
        let inner_cols: Vec<Vec<f64>> = basis.iter().map(|row| row[1..degree].to_vec()).collect();
        let inner = pseudo_inverse(&inner_cols);
        Fitter {
            degree,
            nodes,
            basis,
            inner,
        }
    }

    /// A curve's control points from its points at the nodes, ends fixed.
    fn fit_curve(&self, samples: &[DVec3]) -> Vec<DVec3> {
        let d = self.degree;
        let (a, b) = (samples[0], samples[samples.len() - 1]);
        let rest: Vec<DVec3> = samples
            .iter()
            .zip(&self.basis)
            .map(|(&p, row)| p - a * row[0] - b * row[d])
            .collect();
        let mut out = vec![a];
        out.extend(
            self.inner
                .iter()
                .map(|prow| prow.iter().zip(&rest).map(|(&w, &p)| p * w).sum::<DVec3>()),
        );
        out.push(b);
        out
    }

    /// The polynomial patch fitted to the points of `exact`.
    pub fn fit(&self, exact: &RationalTensorPatch) -> RationalTensorPatch {
        let points = exact.points_on_grid(&self.nodes, &self.nodes);
        let control = self
            .fit_grid(&points)
            .into_iter()
            .map(|row| row.into_iter().map(|p| p.extend(1.0)).collect())
            .collect();
        RationalTensorPatch::new(control).expect("a finite fit of a finite patch")
    }

    /// The control net fitted to values `f[i][j]` at the node grid.
    fn fit_grid(&self, f: &[Vec<DVec3>]) -> Vec<Vec<DVec3>> {
        let d = self.degree;
        let k = self.nodes.len();
        let mut c = vec![vec![DVec3::ZERO; d + 1]; d + 1];
        let column = |j: usize| -> Vec<DVec3> { (0..k).map(|i| f[i][j]).collect() };
        let v0 = self.fit_curve(&column(0));
        let v1 = self.fit_curve(&column(k - 1));
        let u0 = self.fit_curve(&f[0]);
        let u1 = self.fit_curve(&f[k - 1]);
        for a in 0..=d {
            c[a][0] = v0[a];
            c[a][d] = v1[a];
            c[0][a] = u0[a];
            c[d][a] = u1[a];
        }
        // What the boundary rows leave at each grid point.
        let rest: Vec<Vec<DVec3>> = (0..k)
            .map(|i| {
                (0..k)
                    .map(|j| {
                        let (bi, bj) = (&self.basis[i], &self.basis[j]);
                        let mut s = f[i][j];
                        for a in 0..=d {
                            for b in [0, d] {
                                s -= c[a][b] * (bi[a] * bj[b]);
                            }
                        }
                        for a in [0, d] {
                            for b in 1..d {
                                s -= c[a][b] * (bi[a] * bj[b]);
                            }
                        }
                        s
                    })
                    .collect()
            })
            .collect();
        // C_inner = P rest P^T.
        let half: Vec<Vec<DVec3>> = self
            .inner
            .iter()
            .map(|prow| {
                (0..k)
                    .map(|j| (0..k).map(|i| rest[i][j] * prow[i]).sum())
                    .collect()
            })
            .collect();
        for (a, row) in half.iter().enumerate() {
            for (b, qrow) in self.inner.iter().enumerate() {
                c[a + 1][b + 1] = row.iter().zip(qrow).map(|(&p, &w)| p * w).sum();
            }
        }
        c
    }
}

/// The fit's deviation from `exact` on a `MEASURE_SAMPLES` square grid.
pub fn measure(fit: &RationalTensorPatch, exact: &RationalTensorPatch) -> Deviation {
    let n = MEASURE_SAMPLES - 1;
    let ts: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let (fitted, exact) = (fit.jets_on_grid(&ts, &ts), exact.jets_on_grid(&ts, &ts));
    let mut dev = Deviation::default();
    for (fitted, exact) in fitted.iter().zip(&exact) {
        for (a, b) in fitted.iter().zip(exact) {
            let (na, nb) = (a.normal(), b.normal());
            dev = dev.max(Deviation {
                position: a.point.distance(b.point),
                normal: na.cross(nb).length().atan2(na.dot(nb)),
            });
        }
    }
    dev
}
