//! Looking for folds with samples that follow them.
//!
//! The domain is cut into one sector per side, `(t, rho) -> centre +
//! rho (side_point(s, t) - centre)`, each sector into a grid of cells in
//! `(t, rho)`. A cell is split into four, up to a number of times, when
//! its corners' Jacobians `S_x x S_y` turn apart by more than a threshold
//! (any pair of its four corners, diagonals included), when their lengths
//! differ too much, or, in the band along the side, when one leans more
//! than 60 degrees away from the side's normal at the same `t`. A fold is
//!
//! - a pair of corners pointing apart in a cell that is not split further
//!   (in a larger one the normal may turn that far on a regular surface,
//!   round a sharp edge blend), or
//! - a column of samples in the band (one `t`, from the side inwards)
//!   along which the normal turns over against the side's and back: a
//!   fold can do so without `|J|` vanishing and faster than any two
//!   samples show (a 21-edge apex: 180 degrees and back within 1/100 of
//!   the apothem). Turning past 90 degrees without coming back is no fold
//!   (beside a sharp concave edge blend; see [`over_and_back`]).
//!
//! Fixed rings miss folds that hug a side between two rings (a 9-edge
//! mixed apex folded at depth 1/24 to 2/24 of the apothem and passed 8
//! rings plus the two outer rings of 24); the cells next to such a fold
//! turn, stretch or lean well before it, so the search goes down there.
//!
//! This is sampling, not a proof: a fold smaller than the finest cell,
//! inside cells whose corners agree, is not seen.

use crate::report::Regularity;
use crate::vertex::SetbackVertexBlend;
use glam::{DVec2, DVec3};
use rustc_hash::{FxHashMap, FxHashSet};

/// How the search samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoldSearch {
    /// Cells per sector along `t` and along `rho` to start with.
    pub base: usize,
    /// Whether to start with the whole sector; otherwise only with its
    /// last row, `rho >= 1 - 1 / base` (when rings sample the rest).
    pub interior: bool,
    /// Rows of cells in the last row's place, `rho >= 1 - 1 / base`, with
    /// twice the cells along `t`: folds start at the sides and hug them.
    pub band: u32,
    /// How many times a starting cell may be halved (both ways).
    pub levels: u32,
    /// A cell is split when two of its corners' Jacobians have a cosine below this,
    pub refine_below: f64,
    /// or when the longest of them is more than this times the shortest.
    pub length_spread: f64,
    /// Whether to stop at the first level that finds a fold (then `flips`
    /// counts that level's only): a refusal needs one, and a badly folded
    /// 24-edge patch took seconds to search to the end.
    pub stop_at_fold: bool,
}

impl FoldSearch {
    /// The band along the sides, `rho >= 7/8`, in 16 rows of 16 cells per
    /// side, 1/128 of the apothem deep (folds 1/100 thin were found there),
    /// each halved up to 4 times (to 1/256 of the side by 1/2048 of the
    /// apothem) where its corners' normals turn by more than about 18
    /// degrees, the Jacobian's length changes 4 times (slivers 1/500
    /// thin, between two rows, show so) or a normal leans. The
    /// construction's check samples the interior on rings.
    pub const DEFAULT: FoldSearch = FoldSearch {
        base: 8,
        interior: false,
        band: 16,
        levels: 4,
        refine_below: 0.95,
        length_spread: 4.0,
        stop_at_fold: false,
    };
}

impl Default for FoldSearch {
    /// [`FoldSearch::DEFAULT`].
    fn default() -> Self {
        FoldSearch::DEFAULT
    }
}

/// A cell of sector `side`: `(t, rho)` from `(i, j)` to `(i + w, j + h)`
/// in units of `2^-UNIT_BITS`, halved `depth` times from its starting cell.
#[derive(Clone, Copy)]
struct Cell {
    side: usize,
    i: u32,
    j: u32,
    w: u32,
    h: u32,
    depth: u32,
}

/// Sample coordinates are integers in units of `2^-UNIT_BITS`.
const UNIT_BITS: u32 = 16;

impl SetbackVertexBlend {
    /// `rings` (a ring sampling's regularity) with its flips looked at
    /// closer: ring samples are 1/8 to 1/24 of the apothem apart, and
    /// there two normals may point apart on a regular patch (beside a
    /// sharp edge blend: a 23-edge apex's, turning 151 degrees, at 8 rings
    /// and not at 64). So a pair of ring samples pointing apart sends
    /// `search` over the whole domain, and the folds it finds are the
    /// flips; the rest of `rings` (denominators, Jacobian lengths, inward
    /// samples) stands as sampled, worst with the search's.
    pub fn regularity_confirmed(&self, rings: &Regularity, search: &FoldSearch) -> Regularity {
        let search = FoldSearch {
            interior: search.interior || rings.flips > 0,
            ..*search
        };
        let (found, _) = self.regularity_adaptive(&search);
        Regularity { flips: 0, ..*rings }.worst_with(&found)
    }

    /// Regularity from the adaptive search: the denominator and Jacobian
    /// range over every sample it took, and the folds it found (as
    /// `flips`: pairs of corners pointing apart and columns turned over
    /// and back, see the module doc), with how many points it evaluated.
    pub fn regularity_adaptive(&self, search: &FoldSearch) -> (Regularity, usize) {
        let domain = self.patch.domain();
        let m = domain.sides();
        let centre = domain.centre();
        let unit = (1u32 << UNIT_BITS) as f64;
        let point = |s: usize, i: u32, j: u32| {
            let (t, rho) = (i as f64 / unit, j as f64 / unit);
            centre + (domain.side_point(s, t) - centre) * rho
        };
        // Every sample at rho = 0 is the centre: one key for it.
        let key = |s: usize, i: u32, j: u32| -> u64 {
            if j == 0 {
                return u64::MAX;
            }
            ((s as u64) << 40) | ((i as u64) << 20) | j as u64
        };
        let mut normals: FxHashMap<u64, DVec3> = FxHashMap::default();
        let (mut min_den, mut max_den) = (f64::MAX, f64::MIN);
        let mut lengths: Vec<f64> = Vec::new();
        let mut flips = 0;
        let mut turned_over = 0;
        let mut min_cosine: f64 = 1.0;

        let full = 1u32 << UNIT_BITS;
        let step = full / search.base as u32;
        let mut cells = Vec::new();
        for side in 0..m {
            let inner_rows = if search.interior {
                search.base as u32 - 1
            } else {
                0
            };
            for b in 0..inner_rows {
                for a in 0..search.base as u32 {
                    cells.push(Cell {
                        side,
                        i: a * step,
                        j: b * step,
                        w: step,
                        h: step,
                        depth: 0,
                    });
                }
            }
            // The last row in thinner rows, with twice the cells along `t`.
            let h = step / search.band;
            for row in 0..search.band {
                for a in 0..2 * search.base as u32 {
                    let i = a * step / 2;
                    cells.push(Cell {
                        side,
                        i,
                        j: full - step + row * h,
                        w: step / 2,
                        h,
                        depth: 0,
                    });
                }
            }
        }
        while !cells.is_empty() {
            // Evaluate the corners not seen yet, in one batch, with the
            // side's point at the same `t` for those in the band.
            let mut at = Vec::new();
            let mut points: Vec<DVec2> = Vec::new();
            let mut queued = FxHashSet::default();
            for c in &cells {
                for (i, j) in corners(c) {
                    let side_point = (j >= full - step).then_some((i, full));
                    for (i, j) in std::iter::once((i, j)).chain(side_point) {
                        let k = key(c.side, i, j);
                        if !normals.contains_key(&k) && queued.insert(k) {
                            at.push((c.side, i, j));
                            points.push(point(c.side, i, j));
                        }
                    }
                }
            }
            let (jets, dens) = self.patch.jets_and_denominators(&points);
            for (&(side, i, j), (jet, d)) in at.iter().zip(jets.iter().zip(dens)) {
                let cross = jet.cross();
                lengths.push(cross.length());
                min_den = min_den.min(d);
                max_den = max_den.max(d);
                normals.insert(key(side, i, j), cross);
            }
            let mut finer = Vec::new();
            for c in &cells {
                let n = corners(c).map(|(i, j)| normals[&key(c.side, i, j)]);
                let mut worst: f64 = 1.0;
                for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)] {
                    let cosine =
                        n[a].dot(n[b]) / (n[a].length() * n[b].length()).max(f64::MIN_POSITIVE);
                    worst = worst.min(cosine);
                }
                // The Jacobian's length dips by orders of magnitude next to a
                // fold (a sliver 1/200 deep at 17 edges: 1447, 72, 2 from the
                // side inwards), before its direction turns.
                let lengths_here = n.map(|v| v.length());
                let (shortest, longest) = lengths_here
                    .iter()
                    .fold((f64::MAX, 0.0f64), |(lo, hi), &l| (lo.min(l), hi.max(l)));
                let spread = longest / shortest.max(f64::MIN_POSITIVE);
                // Half-way to turning over against the side (cosine 0.5).
                let leaning = c.j + c.h > full - step
                    && corners(c).into_iter().zip(&n).any(|((i, _), v)| {
                        let side = normals[&key(c.side, i, full)];
                        v.dot(side) < 0.5 * v.length() * side.length()
                    });
                let suspect =
                    worst < search.refine_below || spread > search.length_spread || leaning;
                if suspect && c.depth < search.levels && c.w > 1 && c.h > 1 {
                    let (w, h) = (c.w / 2, c.h / 2);
                    for (di, dj) in [(0, 0), (w, 0), (0, h), (w, h)] {
                        finer.push(Cell {
                            side: c.side,
                            i: c.i + di,
                            j: c.j + dj,
                            w,
                            h,
                            depth: c.depth + 1,
                        });
                    }
                } else {
                    min_cosine = min_cosine.min(worst);
                    flips += usize::from(worst <= 0.0);
                }
            }
            cells = finer;
            if search.stop_at_fold {
                turned_over = over_and_back(&normals, full - step);
                if flips + turned_over > 0 {
                    break;
                }
            }
        }
        // Stopping at a fold looked at the columns after the last level.
        if !search.stop_at_fold {
            turned_over = over_and_back(&normals, full - step);
        }
        lengths.sort_by(f64::total_cmp);
        let median = lengths[lengths.len() / 2];
        let regularity = Regularity {
            min_denominator: min_den / max_den,
            min_jacobian: lengths[0] / median.max(f64::MIN_POSITIVE),
            flips: flips + turned_over,
            min_cosine,
            inward: 0,
        };
        (regularity, lengths.len())
    }
}

/// How far the normal may turn away and back along a line into the
/// band, beyond its net turn from the side (see [`over_and_back`]).
const EXCESS_TURN: f64 = std::f64::consts::FRAC_PI_2;

/// The columns of band samples (one sector, one `t`, from the side inwards
/// to `rho >= from`) along which the normal turns away and back: its
/// total turn from sample to sample exceeds its net turn, side to inner
/// end, by more than [`EXCESS_TURN`]. A regular patch turns its normal
/// from the side's towards the inside's without going back (at most 18
/// degrees more than net, beside a 151-degree concave edge); the folds of
/// the corpus went out to 90 to 99 degrees from the side's normal within
/// 1/60 of the apothem and back, 150 to 185 degrees in excess. (Comparing
/// each sample with its side's normal alone refused patches whose normal
/// turns past 90 degrees smoothly next to a sharp concave edge.)
fn over_and_back(normals: &FxHashMap<u64, DVec3>, from: u32) -> usize {
    // (sector and t, rho, normal), each column from the side inwards.
    let mut band: Vec<(u64, u32, DVec3)> = normals
        .iter()
        .filter(|&(&k, _)| k != u64::MAX && (k & 0xF_FFFF) as u32 >= from)
        .map(|(&k, &n)| (k >> 20, (k & 0xF_FFFF) as u32, n))
        .collect();
    band.sort_unstable_by_key(|&(column, j, _)| (column, std::cmp::Reverse(j)));
    band.chunk_by(|a, b| a.0 == b.0)
        .filter(|column| {
            let side = column[0].2;
            // The turns (arc cosines) only where the normal turned over.
            column.iter().any(|&(_, _, n)| n.dot(side) <= 0.0) && {
                let total: f64 = column
                    .windows(2)
                    .map(|w| w[0].2.angle_between(w[1].2))
                    .sum();
                let net = side.angle_between(column[column.len() - 1].2);
                total - net > EXCESS_TURN
            }
        })
        .count()
}

/// The four corners of a cell, counter-clockwise in `(t, rho)`.
fn corners(c: &Cell) -> [(u32, u32); 4] {
    let (i, j, w, h) = (c.i, c.j, c.w, c.h);
    [(i, j), (i + w, j), (i + w, j + h), (i, j + h)]
}
