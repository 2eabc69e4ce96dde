//! Concentric rings of domain samples, and the regularity they show.

use super::samplings::{ring_sampling, side_sampling};
use super::Regularity;
use glam::{DVec2, DVec3};
use setback_spatch::{RationalSPatch, SurfaceJet};

/// Domain samples on concentric polygons: ring `q` of `rings` is the
/// domain polygon scaled by `q / rings` about its centre, with `q` points
/// per side (ring 0 is the centre).
pub fn ring_samples(patch: &RationalSPatch, rings: usize) -> Vec<Vec<DVec2>> {
    let domain = patch.domain();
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

/// Regularity on rings `from..=rings` of a sampling with `rings` rings,
/// from batched first derivatives (cheap enough to run on every vertex of
/// a large solid: the samples are kept once per domain and thread, see
/// [`super::samplings`]). The outer ring lies on the boundary, where the
/// jets come from the control points near each side alone
/// ([`outer_ring_jets`]).
pub fn on_rings(patch: &RationalSPatch, rings: usize, from: usize) -> Regularity {
    let from = from.min(rings);
    // Ring 0 is the centre: with no ring beyond it, it is not the boundary.
    let inner_to = if rings == 0 { 1 } else { rings };
    let sampling = ring_sampling(patch, rings, from, inner_to);
    let count = sampling.points().len();
    let mut jets = vec![SurfaceJet::default(); count];
    let mut dens = vec![0.0; count];
    patch.sampled_jets_into(&sampling, &mut jets, Some(&mut dens));
    if rings > 0 {
        outer_ring_jets(patch, rings, &mut jets, &mut dens);
    }
    let m = patch.domain().sides();
    let mut it = jets.iter().map(|j| j.cross());
    // Ring q of `ring_samples` has m q points, ring 0 the centre alone.
    let jac: Vec<Vec<DVec3>> = (from..=rings)
        .map(|q| {
            (0..(m * q).max(1))
                .map(|_| it.next().expect("one jet per sample"))
                .collect()
        })
        .collect();
    assess(&jac, &dens)
}

/// Appends the jets and denominators of the outer ring of `rings` rings
/// (on the boundary: `rings` points a side, from each side's corner on)
/// from the side jets ([`RationalSPatch::sampled_side_jets_into`]: the
/// `(n + 1) + (m - 2) n` terms near the side instead of all; the same as
/// the full sums to rounding, `setback-spatch`'s
/// `sampled_side_jets_are_the_jets_on_the_side`).
fn outer_ring_jets(
    patch: &RationalSPatch,
    rings: usize,
    jets: &mut Vec<SurfaceJet>,
    dens: &mut Vec<f64>,
) {
    let mut side = vec![SurfaceJet::default(); rings + 1];
    let mut side_dens = vec![0.0; rings + 1];
    for s in 0..patch.domain().sides() {
        let sampling = side_sampling(patch, s, rings);
        patch.sampled_side_jets_into(s, &sampling, &mut side, Some(&mut side_dens));
        // The last point is the next side's corner, its first.
        jets.extend_from_slice(&side[..rings]);
        dens.extend_from_slice(&side_dens[..rings]);
    }
}

/// Denominator range, smallest Jacobian relative to the median, and flips
/// between neighbours along and across rings, from the Jacobians `jac`
/// (one list a ring) and the denominators at the same samples.
pub(crate) fn assess(jac: &[Vec<DVec3>], dens: &[f64]) -> Regularity {
    let max_den = dens.iter().cloned().fold(f64::MIN, f64::max);
    let min_den = dens.iter().cloned().fold(f64::MAX, f64::min);
    let lengths: Vec<Vec<f64>> = jac
        .iter()
        .map(|ring| ring.iter().map(|c| c.length()).collect())
        .collect();
    let mut sorted: Vec<f64> = lengths.iter().flatten().copied().collect();
    // The smallest and the median in the order of `total_cmp`: the values
    // a sort would put first and in the middle, without the sort.
    let smallest = *sorted
        .iter()
        .min_by(|a, b| a.total_cmp(b))
        .expect("a sample");
    let mid = sorted.len() / 2;
    let median = *sorted.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1;
    let mut flips = 0;
    let mut min_cosine: f64 = 1.0;
    // A pair flips where its Jacobians point apart (or one vanishes).
    // `(a, |a|)` and `(b, |b|)`: the lengths computed once a sample.
    let mut pair = |(a, la): (DVec3, f64), (b, lb): (DVec3, f64)| {
        let cosine = a.dot(b) / (la * lb).max(f64::MIN_POSITIVE);
        min_cosine = min_cosine.min(cosine);
        flips += usize::from(cosine <= 0.0);
    };
    for q in 1..jac.len() {
        let count = jac[q].len();
        let inner_count = jac[q - 1].len();
        for i in 0..count {
            let at = |q: usize, i: usize| (jac[q][i], lengths[q][i]);
            pair(at(q, i), at(q, (i + 1) % count));
            let inner = nearest_inner(i, count, inner_count);
            pair(at(q, i), at(q - 1, inner));
        }
    }
    Regularity {
        min_denominator: min_den / max_den,
        min_jacobian: smallest / median,
        flips,
        min_cosine,
        inward: 0,
    }
}

/// The point of a ring of `inner` points nearest point `i` of the ring of
/// `count` around it: `i * inner / count` rounded half up, in integers
/// (what `f64::round` gives, `tests::nearest_inner_is_the_rounded_ratio`).
fn nearest_inner(i: usize, count: usize, inner: usize) -> usize {
    (2 * i * inner + count) / (2 * count) % inner
}

#[cfg(test)]
mod tests {
    use super::nearest_inner;

    #[test]
    fn nearest_inner_is_the_rounded_ratio() {
        let mut halves = 0;
        for m in 3..=24 {
            for q in 1..=64 {
                let (count, inner) = (m * q, (m * (q - 1)).max(1));
                for i in 0..count {
                    let ratio = i as f64 * inner as f64 / count as f64;
                    halves += usize::from(ratio.fract() == 0.5);
                    assert_eq!(
                        nearest_inner(i, count, inner),
                        ratio.round() as usize % inner
                    );
                }
            }
        }
        assert!(halves > 0, "ties rounded the same way");
    }
}
