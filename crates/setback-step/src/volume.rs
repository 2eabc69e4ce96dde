//! The volume enclosed by a closed [`Shell`], from its exact surfaces, by
//! the divergence theorem: `V = 1/3 sum_faces int p . n dA`.
//!
//! - A Bezier face is parametrised by the unit square, so its term is
//!   `int int p . (R_u x R_v) du dv`, by a composite Gauss-Legendre rule.
//! - A plane face has `p . n = d` (its offset) everywhere, so its term is
//!   `d A` with the trimmed area `A = 1/2 sum_loops int n . (p x p') dt`
//!   (Green's theorem in the plane), lines in closed form, curves by the
//!   same rule.
//!
//! The face's loops are walked as the shell uses its edges. The result is
//! independent of any mesh; `tests/brep.rs` checks it on solids of known
//! volume (a cube of Bezier faces, a quarter cylinder).

use crate::brep::{Curve, Face, Shell, Surface};
use rayon::prelude::*;

/// Gauss-Legendre points per cell: the rule integrates polynomials of
/// degree 2 x 12 - 1 exactly on each cell, and the smooth rational
/// integrands of the pieces to rounding (`volume_rule_has_converged` in
/// `tests/solids.rs` compares it with 24 points on each of 4 cells: the
/// rounded cube's and pyramid's volumes agree to 2e-15).
pub const GAUSS_POINTS: usize = 12;
/// Cells per parameter direction (see [`GAUSS_POINTS`]).
pub const CELLS: usize = 2;

/// The Gauss-Legendre nodes and weights of `n` points on `[0, 1]`, by
/// Newton's method on the Legendre polynomial `P_n`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            // Chebyshev-like first guess for the i-th root on [-1, 1].
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                let (p, dp) = legendre(n, x);
                derivative = dp;
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre(n, x);
            derivative = if dp != 0.0 { dp } else { derivative };
            let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
            ((1.0 - x) / 2.0, w / 2.0)
        })
        .collect()
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

/// A composite rule on `[0, 1]`: `cells` equal cells of `points` nodes each.
fn composite(points: usize, cells: usize) -> Vec<(f64, f64)> {
    let rule = gauss_legendre(points);
    let h = 1.0 / cells as f64;
    (0..cells)
        .flat_map(|c| rule.iter().map(move |&(x, w)| ((c as f64 + x) * h, w * h)))
        .collect()
}

/// The enclosed volume of a closed shell (outward normals give a positive
/// volume), by the default rule.
pub fn volume(shell: &Shell) -> f64 {
    volume_with(shell, GAUSS_POINTS, CELLS)
}

/// The enclosed volume with `points` Gauss points on each of `cells` cells.
pub fn volume_with(shell: &Shell, points: usize, cells: usize) -> f64 {
    fluxes(shell, points, cells).iter().sum()
}

/// Each face's share `1/3 int p . n dA` of the volume, by the default rule.
pub fn face_fluxes(shell: &Shell) -> Vec<f64> {
    fluxes(shell, GAUSS_POINTS, CELLS)
}

fn fluxes(shell: &Shell, points: usize, cells: usize) -> Vec<f64> {
    let rule = composite(points, cells);
    shell
        .faces
        .par_iter()
        .map(|f| flux(shell, f, &rule) / 3.0)
        .collect()
}

/// `int p . n dA` over one face.
fn flux(shell: &Shell, face: &Face, rule: &[(f64, f64)]) -> f64 {
    match &face.surface {
        Surface::Bezier(patch) => {
            let nodes: Vec<f64> = rule.iter().map(|&(t, _)| t).collect();
            let jets = patch.jets_on_grid(&nodes, &nodes);
            let mut sum = 0.0;
            for (row, &(_, wu)) in jets.iter().zip(rule) {
                for (j, &(_, wv)) in row.iter().zip(rule) {
                    sum += wu * wv * j.point.dot(j.du.cross(j.dv));
                }
            }
            sum
        }
        Surface::Plane { origin, normal } => {
            let area: f64 = face
                .loops
                .iter()
                .flatten()
                .map(|u| {
                    let c = &shell.edges[u.edge].curve;
                    let sign = if u.forward { 1.0 } else { -1.0 };
                    sign * 0.5 * normal.dot(moment(c, rule))
                })
                .sum();
            origin.dot(*normal) * area
        }
    }
}

/// `int p x p' dt` along a curve.
fn moment(c: &Curve, rule: &[(f64, f64)]) -> glam::DVec3 {
    match c {
        Curve::Line(a, b) => a.cross(*b),
        Curve::Bezier(_) => rule
            .iter()
            .map(|&(t, w)| c.point(t).cross(c.derivative(t)) * w)
            .sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rule_integrates_polynomials() {
        for n in [1, 2, 5, 24] {
            let rule = gauss_legendre(n);
            assert!((rule.iter().map(|r| r.1).sum::<f64>() - 1.0).abs() < 1e-14);
            let d = 2 * n - 1;
            let integral: f64 = rule.iter().map(|&(x, w)| w * x.powi(d as i32)).sum();
            assert!((integral - 1.0 / (d + 1) as f64).abs() < 1e-14, "n {n}");
        }
    }
}
