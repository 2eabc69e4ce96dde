//! Concentric rings of domain samples, and the regularity they show.

use super::samplings::{ring_sampling, side_sampling};
use super::Regularity;
use glam::{DVec2, DVec3};
use setback_spatch::{Jacobian, RationalSPatch};

/// Domain samples on concentric polygons: ring `q` of `rings` is the
/// domain polygon scaled by `q / rings` about its centre, with `q` points
/// per side (ring 0 is the centre).
pub fn ring_samples(patch: &RationalSPatch, rings: usize) -> Vec<Vec<DVec2>> {
    ring_samples_in(patch, rings, 0..rings + 1)
}

/// Rings `which` of [`ring_samples`] alone (the band's two of 24 without
/// the 22 inside them).
pub fn ring_samples_in(
    patch: &RationalSPatch,
    rings: usize,
    which: std::ops::Range<usize>,
) -> Vec<Vec<DVec2>> {
    let domain = patch.domain();
    let m = domain.sides();
    let centre = domain.centre();
    which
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
/// Jacobians come from the control points near each side alone
/// ([`BoundaryJacobians`]).
pub fn on_rings(patch: &RationalSPatch, rings: usize, from: usize) -> Regularity {
    on_rings_with(patch, rings, from, None)
}

/// [`on_rings`] with the outer ring taken from `boundary` where its points
/// include the ring's (its points a side a multiple of `rings`): the same
/// Jacobians at the same points.
pub fn on_rings_with(
    patch: &RationalSPatch,
    rings: usize,
    from: usize,
    boundary: Option<&BoundaryJacobians>,
) -> Regularity {
    InnerRings::new(patch, rings, from).regularity(patch, boundary)
}

/// The Jacobians `S_x x S_y` and denominators of a ring sampling but its
/// outer ring, the boundary's: the part of [`on_rings_with`] that does not
/// need [`BoundaryJacobians`], so that it can run beside them.
#[derive(Clone, Debug)]
pub struct InnerRings {
    rings: usize,
    from: usize,
    jacobians: Vec<Jacobian>,
    dens: Vec<f64>,
}

impl InnerRings {
    /// Rings `from..rings` of `rings` rings over `patch`'s domain.
    pub fn new(patch: &RationalSPatch, rings: usize, from: usize) -> Self {
        let from = from.min(rings);
        // Ring 0 is the centre: with no ring beyond it, it is not the boundary.
        let inner_to = if rings == 0 { 1 } else { rings };
        let sampling = ring_sampling(patch, rings, from, inner_to);
        let count = sampling.points().len();
        // Room for the outer ring too: it is appended.
        let all = count + patch.domain().sides() * rings;
        let mut jacobians = Vec::with_capacity(all);
        jacobians.resize(count, Jacobian::default());
        let mut dens = Vec::with_capacity(all);
        dens.resize(count, 0.0);
        patch.sampled_jacobians_into(&sampling, &mut jacobians, Some(&mut dens));
        InnerRings {
            rings,
            from,
            jacobians,
            dens,
        }
    }

    /// The sampling's regularity ([`on_rings_with`]), its outer ring taken
    /// from `boundary` where its points include the ring's.
    pub fn regularity(
        self,
        patch: &RationalSPatch,
        boundary: Option<&BoundaryJacobians>,
    ) -> Regularity {
        let InnerRings {
            rings,
            from,
            mut jacobians,
            mut dens,
        } = self;
        if rings > 0 {
            let (j, d) = (&mut jacobians, &mut dens);
            match boundary.filter(|b| b.per_side % rings == 0) {
                Some(b) => b.append_ring(rings, j, d),
                None => BoundaryJacobians::new(patch, rings).append_ring(rings, j, d),
            }
        }
        let m = patch.domain().sides();
        assess(&jacobians, m, from..=rings, &dens)
    }
}

/// The Jacobians `S_x x S_y` and denominators of a patch at `per_side`
/// points a side of its domain's boundary, from each side's corner on
/// (side `s`'s point `j` at parameter `j / per_side`), from the side jets
/// ([`RationalSPatch::sampled_sides_jacobians_into`]: the `(n + 1) + (m -
/// 2) n` terms near the side instead of all; the same as the full sums to
/// rounding, `setback-spatch`'s `sampled_side_jets_are_the_jets_on_the_side`).
/// The outer ring of `r` rings is every `(per_side / r)`th of them:
/// `j / r` and `j k / (r k)` are the same parameter.
#[derive(Clone, Debug)]
pub struct BoundaryJacobians {
    per_side: usize,
    jacobians: Vec<Jacobian>,
    dens: Vec<f64>,
}

impl BoundaryJacobians {
    /// The Jacobians at `per_side >= 1` points a side.
    pub fn new(patch: &RationalSPatch, per_side: usize) -> Self {
        let m = patch.domain().sides();
        let mut jacobians = vec![Jacobian::default(); m * per_side];
        let mut dens = vec![0.0; m * per_side];
        // From each corner on; a side's far corner is the next side's first.
        let samplings: Vec<_> = (0..m).map(|s| side_sampling(patch, s, per_side)).collect();
        let sides = jacobians
            .chunks_exact_mut(per_side)
            .zip(dens.chunks_exact_mut(per_side));
        patch.sampled_sides_jacobians_into(
            (samplings.iter().zip(sides).enumerate())
                .map(|(s, (sampling, (side, side_dens)))| (s, &**sampling, side, Some(side_dens))),
        );
        BoundaryJacobians {
            per_side,
            jacobians,
            dens,
        }
    }

    /// Side `s`'s `per_side + 1` parameters `t` and the Jacobians there,
    /// from corner `s` (`t = 0`) to corner `s + 1` (`t = 1`, the next
    /// side's first).
    pub fn side(&self, s: usize) -> impl Iterator<Item = (f64, DVec3)> + '_ {
        let n = self.per_side;
        let m = self.jacobians.len() / n;
        let next = (s + 1) % m * n;
        (0..=n).map(move |j| {
            let at = if j == n { next } else { s * n + j };
            (j as f64 / n as f64, self.jacobians[at].cross)
        })
    }

    /// Appends the outer ring of `rings` rings (`rings` points a side;
    /// `rings` divides `per_side`).
    fn append_ring(&self, rings: usize, jacobians: &mut Vec<Jacobian>, dens: &mut Vec<f64>) {
        debug_assert_eq!(self.per_side % rings, 0);
        let step = self.per_side / rings;
        jacobians.extend(self.jacobians.iter().step_by(step));
        dens.extend(self.dens.iter().step_by(step));
    }
}

/// Denominator range, smallest Jacobian relative to the median, and flips
/// between neighbours along and across rings, from the Jacobians `jac` of
/// `rings` of a ring sampling over `m` sides, one after the other (ring
/// `q` has `m q` samples, ring 0 the centre alone, as [`ring_samples`]
/// lists them), and the denominators at the same samples.
pub(crate) fn assess(
    jac: &[Jacobian],
    m: usize,
    rings: std::ops::RangeInclusive<usize>,
    dens: &[f64],
) -> Regularity {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { assess_avx2(jac, m, rings, dens) };
    }
    assess_with(jac, m, rings, dens)
}

/// [`assess`] compiled for AVX2: the same operations (none fused), so
/// the same figures.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn assess_avx2(
    jac: &[Jacobian],
    m: usize,
    rings: std::ops::RangeInclusive<usize>,
    dens: &[f64],
) -> Regularity {
    assess_with(jac, m, rings, dens)
}

/// [`assess`]'s body.
#[inline(always)]
fn assess_with(
    jac: &[Jacobian],
    m: usize,
    rings: std::ops::RangeInclusive<usize>,
    dens: &[f64],
) -> Regularity {
    let max_den = dens.iter().cloned().fold(f64::MIN, f64::max);
    let min_den = dens.iter().cloned().fold(f64::MAX, f64::min);
    // The smallest and the median length in the order of `total_cmp`: the
    // values a sort would put first and in the middle, without the sort,
    // from integer keys in that order. A square root keeps the order of
    // its arguments, so these are the square roots of the smallest and
    // the median squared length, bit for bit.
    let mut keys: Vec<i64> = jac
        .iter()
        .map(|j| total_order_key(j.length_squared))
        .collect();
    let (least, most) = (keys.iter().min(), keys.iter().max());
    let (least, most) = (*least.expect("a sample"), *most.expect("a sample"));
    let mid = keys.len() / 2;
    let smallest = from_total_order_key(least).sqrt();
    let median = from_total_order_key(nth_key(&mut keys, mid, least, most)).sqrt();
    let mut pairs = PairCosines::default();
    let mut pair = |a: Jacobian, b: Jacobian| {
        pairs.add(a.cross.dot(b.cross), a.length_squared, b.length_squared)
    };
    let ring_len = |q: usize| (m * q).max(1);
    let mut inner_start = 0;
    for q in rings.start() + 1..=*rings.end() {
        let (inner, count) = (ring_len(q - 1), ring_len(q));
        let start = inner_start + inner;
        let (inside, ring) = (&jac[inner_start..start], &jac[start..start + count]);
        // Along the ring (the last with the first), then across to the
        // ring inside: the figures do not depend on the pairs' order
        // (`PairCosines::add`).
        for w in ring.windows(2) {
            pair(w[0], w[1]);
        }
        pair(ring[count - 1], ring[0]);
        for (&a, nearest) in ring.iter().zip(nearest_inner(count, inner)) {
            pair(a, inside[nearest]);
        }
        inner_start = start;
    }
    Regularity {
        min_denominator: min_den / max_den,
        min_jacobian: smallest / median,
        flips: pairs.flips,
        min_cosine: pairs.min_cosine,
        inward: 0,
    }
}

/// The smallest cosine between the Jacobians of neighbouring samples and
/// the pairs whose Jacobians point apart (or one vanishes).
#[derive(Clone, Copy, Debug, PartialEq)]
struct PairCosines {
    min_cosine: f64,
    flips: usize,
    /// What `dot^2 / (a2 b2)` must reach to leave both as they are
    /// ([`Self::add`]).
    square_bound: f64,
}

impl Default for PairCosines {
    fn default() -> Self {
        PairCosines {
            min_cosine: 1.0,
            flips: 0,
            square_bound: Self::square_bound(1.0),
        }
    }
}

impl PairCosines {
    /// Adds the pair of Jacobians whose dot product is `dot` and squared
    /// lengths `a2` and `b2`: its cosine `dot / max(|a| |b|, MIN_POSITIVE)`
    /// with `|a| = sqrt(a2)`. Most pairs are far from the smallest cosine
    /// so far and from a flip, and products show it without the square
    /// roots and the division: where `dot` is positive, `a2 b2` in a range
    /// where nothing overflows or underflows, and `dot^2` above `a2 b2`
    /// times the smallest cosine's square (and `2^-100`) by more than their
    /// rounding, the quotient is at least `min_cosine` and positive, and
    /// leaves both figures as they are (`tests::pair_cosines_are_the_quotients`).
    #[inline]
    fn add(&mut self, dot: f64, a2: f64, b2: f64) {
        const LOW: f64 = 9.332636185032189e-302; // 2^-1000
        const HIGH: f64 = 1.0715086071862673e301; // 2^1000
        let p = a2 * b2;
        // Few branches for the tests (`&`, not `&&`): almost every pair passes.
        if (dot > 0.0) & (LOW..=HIGH).contains(&p) & (dot * dot >= self.square_bound * p) {
            return;
        }
        self.add_exactly(dot, a2.sqrt() * b2.sqrt());
    }

    /// The square of `min_cosine` (negative where it is), at least
    /// `2^-100`, raised by more than the rounding of the products it is
    /// compared in.
    fn square_bound(min_cosine: f64) -> f64 {
        const SMALLEST: f64 = 7.888609052210118e-31; // 2^-100, a cosine's square
        (min_cosine * min_cosine.abs()).max(SMALLEST) * (1.0 + 1e-12)
    }

    /// [`Self::add`] by the quotient itself, from the product of the
    /// lengths.
    fn add_exactly(&mut self, dot: f64, lengths: f64) {
        let cosine = dot / lengths.max(f64::MIN_POSITIVE);
        self.min_cosine = self.min_cosine.min(cosine);
        self.flips += usize::from(cosine <= 0.0);
        self.square_bound = Self::square_bound(self.min_cosine);
    }
}

/// `x`'s key in the order of `f64::total_cmp`, as that method computes it:
/// integers compare as the values do.
fn total_order_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// The value of a [`total_order_key`] (the map is its own inverse).
fn from_total_order_key(key: i64) -> f64 {
    f64::from_bits((key ^ (((key >> 63) as u64) >> 1) as i64) as u64)
}

/// The `n`th smallest of `keys`, whose smallest is `least` and largest
/// `most`: what `select_nth_unstable(n)` puts at `n`, from a histogram of
/// the keys in 256 bins of their range, bins in the keys' order, and a
/// selection among the few keys of the bin it falls in
/// (`tests::nth_key_is_the_selected_key`).
#[inline(always)]
fn nth_key(keys: &mut [i64], n: usize, least: i64, most: i64) -> i64 {
    const BINS: usize = 256;
    let span = most.wrapping_sub(least) as u64;
    if span == 0 {
        return least;
    }
    let shift = (64 - span.leading_zeros()).saturating_sub(BINS.trailing_zeros());
    let bin = |k: i64| (k.wrapping_sub(least) as u64 >> shift) as usize;
    let mut counts = [0u32; BINS];
    for &k in keys.iter() {
        counts[bin(k)] += 1;
    }
    let (mut below, mut at) = (0, 0);
    for (b, &count) in counts.iter().enumerate() {
        if below + count as usize > n {
            at = b;
            break;
        }
        below += count as usize;
    }
    // The bin's keys to the front, in place.
    let mut same = 0;
    for i in 0..keys.len() {
        if bin(keys[i]) == at {
            keys.swap(same, i);
            same += 1;
        }
    }
    *keys[..same].select_nth_unstable(n - below).1
}

/// For each point `i` of a ring of `count` points, the point of the ring of
/// `inner < count` points inside it nearest to it: `i * inner / count`
/// rounded half up, mod `inner`, kept as a quotient and a remainder instead
/// of divided out each time (`tests::nearest_inner_is_the_rounded_ratio`).
fn nearest_inner(count: usize, inner: usize) -> impl Iterator<Item = usize> {
    // (2 i inner + count) / (2 count) = quotient + remainder / (2 count).
    let (mut quotient, mut remainder) = (0, count);
    (0..count).map(move |_| {
        let nearest = if quotient == inner { 0 } else { quotient };
        remainder += 2 * inner;
        if remainder >= 2 * count {
            remainder -= 2 * count;
            quotient += 1;
        }
        nearest
    })
}

#[cfg(test)]
mod tests {
    use super::{from_total_order_key, nearest_inner, nth_key, total_order_key, PairCosines};

    #[test]
    fn total_order_keys_order_as_total_cmp() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -1e-310,
            -0.0,
            0.0,
            1e-310,
            f64::MIN_POSITIVE,
            0.5,
            1.0,
            1e300,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for &a in &values {
            assert_eq!(
                from_total_order_key(total_order_key(a)).to_bits(),
                a.to_bits()
            );
            for &b in &values {
                assert_eq!(
                    total_order_key(a).cmp(&total_order_key(b)),
                    a.total_cmp(&b),
                    "{a} {b}"
                );
            }
        }
    }

    #[test]
    fn pair_cosines_are_the_quotients() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-310,
            -1e-310,
            1e-300,
            1e300,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        // A small linear congruential generator: the test needs spread, not quality.
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut skipped = 0;
        for run in 0..400 {
            let (mut fast, mut exact) = (PairCosines::default(), PairCosines::default());
            for k in 0..200 {
                // Squared lengths from 1e-150 to 1e150, so that their
                // products reach past both ends of the range the shortcut
                // takes, and some special ones.
                let mut squared =
                    || (next() * 2.0 + 1e-3) * 10f64.powi(((run % 13) as i32 - 6) * 25);
                let a2 = match k % 17 {
                    0 => special[(k / 17 + run) % special.len()].abs(),
                    _ => squared(),
                };
                let b2 = match k % 19 {
                    0 => special[(k / 19 + 2 * run) % special.len()].abs(),
                    _ => squared(),
                };
                let lengths = a2.sqrt() * b2.sqrt();
                // Cosines mostly near 1, some near the smallest so far or
                // below zero, some exactly at it.
                let cosine = match k % 5 {
                    0 => 1.0 - next() * 0.2,
                    1 => exact.min_cosine,
                    2 => 2.0 * next() - 1.0,
                    _ => 1.0 - next() * 1e-3,
                };
                let dot = if k % 23 == 0 {
                    special[(k / 23 + 3 * run) % special.len()]
                } else {
                    cosine * lengths
                };
                let before = fast;
                fast.add(dot, a2, b2);
                skipped += usize::from(fast == before);
                exact.add_exactly(dot, lengths);
                assert_eq!(fast.flips, exact.flips, "run {run} pair {k}");
                assert_eq!(
                    fast.min_cosine.to_bits(),
                    exact.min_cosine.to_bits(),
                    "run {run} pair {k}"
                );
            }
        }
        assert!(skipped > 20_000, "most pairs skip the division: {skipped}");
    }

    #[test]
    fn nth_key_is_the_selected_key() {
        // A small linear congruential generator: the test needs spread, not quality.
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state
        };
        for run in 0..300 {
            let len = 1 + (next() % 400) as usize;
            // Squared lengths near one another, spread over decades,
            // repeated, and the keys of special values (NaN of both signs).
            let keys: Vec<i64> = (0..len)
                .map(|_| {
                    let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
                    let x = match run % 5 {
                        0 => 1.0 + u * 1e-3,
                        1 => 10f64.powf(u * 40.0 - 20.0),
                        2 => (u * 4.0).floor(),
                        3 => [0.0, f64::INFINITY, f64::NAN, -f64::NAN, u][(next() % 5) as usize],
                        _ => f64::from_bits(next()),
                    };
                    total_order_key(x)
                })
                .collect();
            let (least, most) = (*keys.iter().min().unwrap(), *keys.iter().max().unwrap());
            for n in [0, len / 2, len - 1, (next() % len as u64) as usize] {
                let mut selected = keys.clone();
                let expected = *selected.select_nth_unstable(n).1;
                let mut histogram = keys.clone();
                assert_eq!(
                    nth_key(&mut histogram, n, least, most),
                    expected,
                    "run {run} n {n}"
                );
            }
        }
    }

    #[test]
    fn nearest_inner_is_the_rounded_ratio() {
        let mut halves = 0;
        for m in 3..=24 {
            for q in 1..=64 {
                let (count, inner) = (m * q, (m * (q - 1)).max(1));
                for (i, nearest) in nearest_inner(count, inner).enumerate() {
                    let ratio = i as f64 * inner as f64 / count as f64;
                    halves += usize::from(ratio.fract() == 0.5);
                    assert_eq!(nearest, ratio.round() as usize % inner);
                }
            }
        }
        assert!(halves > 0, "ties rounded the same way");
    }
}
