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
//!   samples show. Turning past 90 degrees without coming back is no fold
//!   (beside a sharp concave edge blend; see [`over_and_back`]).
//!
//! Fixed rings miss folds that hug a side between two rings; the cells
//! next to such a fold turn, stretch or lean well before it, so the search
//! goes down there (`folds_hugging_a_side_are_refused` in
//! `tests/random_vertices.rs`; how often each sampling misses a fold:
//! `cargo run --release -p setback-blend --example fold_detection`).
//!
//! This is sampling, not a proof: a fold smaller than the finest cell,
//! inside cells whose corners agree, is not seen.

use super::Regularity;
use glam::{DVec2, DVec3};
use rustc_hash::{FxHashMap, FxHashSet};
use setback_spatch::RationalSPatch;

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
    /// counts that level's only): a refusal needs one, and searching a
    /// badly folded many-sided patch to the end refines nearly every cell.
    pub stop_at_fold: bool,
}

impl FoldSearch {
    /// The band along the sides, `rho >= 7/8`, in 16 rows of 16 cells per
    /// side, 1/128 of the apothem deep, each halved up to 4 times (to
    /// 1/256 of the side by 1/2048 of the apothem) where its corners'
    /// normals turn by more than about 18 degrees, the Jacobian's length
    /// changes 4 times (a sliver between two rows shows so) or a normal
    /// leans. The construction's check samples the interior on rings.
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

/// Regularity from the adaptive search: the denominator and Jacobian
/// range over every sample it took, and the folds it found (as `flips`:
/// pairs of corners pointing apart and columns turned over and back, see
/// the module doc).
pub fn search_folds(patch: &RationalSPatch, search: &FoldSearch) -> Regularity {
    let mut samples = Samples::new(patch);
    let band_from = FULL - FULL / search.base as u32;
    let mut cells = starting_cells(search, patch.domain().sides());
    let mut found = Found {
        flips: 0,
        min_cosine: 1.0,
    };
    let mut turned_over = 0;
    while !cells.is_empty() {
        samples.evaluate(&cells, band_from);
        cells = refine(&cells, &samples.normals, search, band_from, &mut found);
        if search.stop_at_fold {
            turned_over = over_and_back(&samples.normals, band_from);
            if found.flips + turned_over > 0 {
                break;
            }
        }
    }
    // Stopping at a fold looked at the columns after the last level.
    if !search.stop_at_fold {
        turned_over = over_and_back(&samples.normals, band_from);
    }
    let mut lengths = samples.lengths;
    lengths.sort_by(f64::total_cmp);
    let median = lengths[lengths.len() / 2];
    Regularity {
        min_denominator: samples.min_den / samples.max_den,
        min_jacobian: lengths[0] / median.max(f64::MIN_POSITIVE),
        flips: found.flips + turned_over,
        min_cosine: found.min_cosine,
        inward: 0,
    }
}

/// `rho = 1` (and `t = 1`) in sample units.
const FULL: u32 = 1 << UNIT_BITS;

/// The cells to start with, sector by sector: the inner rows of the
/// sector when the search covers the interior, then its last row in
/// `search.band` thinner rows with twice the cells along `t`.
fn starting_cells(search: &FoldSearch, m: usize) -> Vec<Cell> {
    let step = FULL / search.base as u32;
    let base = search.base as u32;
    let mut cells = Vec::new();
    for side in 0..m {
        let inner_rows = if search.interior { base - 1 } else { 0 };
        for b in 0..inner_rows {
            for a in 0..base {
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
        let h = step / search.band;
        for row in 0..search.band {
            for a in 0..2 * base {
                cells.push(Cell {
                    side,
                    i: a * step / 2,
                    j: FULL - step + row * h,
                    w: step / 2,
                    h,
                    depth: 0,
                });
            }
        }
    }
    cells
}

/// The key of sample `(i, j)` of sector `s`; every sample at `rho = 0` is
/// the centre, one key for it.
fn key(s: usize, i: u32, j: u32) -> u64 {
    if j == 0 {
        return u64::MAX;
    }
    ((s as u64) << 40) | ((i as u64) << 20) | j as u64
}

/// Every sample taken: the Jacobian by key, the denominator range and the
/// Jacobians' lengths.
struct Samples<'a> {
    patch: &'a RationalSPatch,
    normals: FxHashMap<u64, DVec3>,
    min_den: f64,
    max_den: f64,
    lengths: Vec<f64>,
}

impl<'a> Samples<'a> {
    fn new(patch: &'a RationalSPatch) -> Self {
        Samples {
            patch,
            normals: FxHashMap::default(),
            min_den: f64::MAX,
            max_den: f64::MIN,
            lengths: Vec::new(),
        }
    }

    /// The domain point of sample `(i, j)` of sector `s`.
    fn point(&self, s: usize, i: u32, j: u32) -> DVec2 {
        let domain = self.patch.domain();
        let centre = domain.centre();
        let unit = FULL as f64;
        let (t, rho) = (i as f64 / unit, j as f64 / unit);
        centre + (domain.side_point(s, t) - centre) * rho
    }

    /// Evaluates the corners of `cells` not seen yet, in one batch, with
    /// the side's point at the same `t` for those in the band.
    fn evaluate(&mut self, cells: &[Cell], band_from: u32) {
        let mut at = Vec::new();
        let mut points: Vec<DVec2> = Vec::new();
        let mut queued = FxHashSet::default();
        for c in cells {
            for (i, j) in corners(c) {
                let side_point = (j >= band_from).then_some((i, FULL));
                for (i, j) in std::iter::once((i, j)).chain(side_point) {
                    let k = key(c.side, i, j);
                    if !self.normals.contains_key(&k) && queued.insert(k) {
                        at.push((c.side, i, j));
                        points.push(self.point(c.side, i, j));
                    }
                }
            }
        }
        let (jets, dens) = self.patch.jets_and_denominators(&points);
        for (&(side, i, j), (jet, d)) in at.iter().zip(jets.iter().zip(dens)) {
            let cross = jet.cross();
            self.lengths.push(cross.length());
            self.min_den = self.min_den.min(d);
            self.max_den = self.max_den.max(d);
            self.normals.insert(key(side, i, j), cross);
        }
    }
}

/// What the cells not split further show.
struct Found {
    /// Cells with two corners pointing apart.
    flips: usize,
    /// The smallest cosine between two corners of such a cell.
    min_cosine: f64,
}

/// Splits every suspect cell of `cells` into four (up to `search.levels`
/// times) and returns them; the others are judged into `found`. A cell is
/// suspect where two corners' Jacobians turn apart, their lengths differ
/// too much, or, in the band, one leans half-way to turning over against
/// the side's.
fn refine(
    cells: &[Cell],
    normals: &FxHashMap<u64, DVec3>,
    search: &FoldSearch,
    band_from: u32,
    found: &mut Found,
) -> Vec<Cell> {
    let mut finer = Vec::new();
    for c in cells {
        let n = corners(c).map(|(i, j)| normals[&key(c.side, i, j)]);
        let mut worst: f64 = 1.0;
        for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)] {
            let cosine = n[a].dot(n[b]) / (n[a].length() * n[b].length()).max(f64::MIN_POSITIVE);
            worst = worst.min(cosine);
        }
        // The Jacobian's length dips by orders of magnitude next to a
        // fold before its direction turns.
        let lengths_here = n.map(|v| v.length());
        let (shortest, longest) = lengths_here
            .iter()
            .fold((f64::MAX, 0.0f64), |(lo, hi), &l| (lo.min(l), hi.max(l)));
        let spread = longest / shortest.max(f64::MIN_POSITIVE);
        // Half-way to turning over against the side (cosine 0.5).
        let leaning = c.j + c.h > band_from
            && corners(c).into_iter().zip(&n).any(|((i, _), v)| {
                let side = normals[&key(c.side, i, FULL)];
                v.dot(side) < 0.5 * v.length() * side.length()
            });
        let suspect = worst < search.refine_below || spread > search.length_spread || leaning;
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
            found.min_cosine = found.min_cosine.min(worst);
            found.flips += usize::from(worst <= 0.0);
        }
    }
    finer
}

/// How far the normal may turn away and back along a line into the
/// band, beyond its net turn from the side (see [`over_and_back`]).
const EXCESS_TURN: f64 = std::f64::consts::FRAC_PI_2;

/// The columns of band samples (one sector, one `t`, from the side inwards
/// to `rho >= from`) along which the normal turns away and back: its
/// total turn from sample to sample exceeds its net turn, side to inner
/// end, by more than [`EXCESS_TURN`]. A regular patch turns its normal
/// from the side's towards the inside's without going back, far less than
/// [`EXCESS_TURN`] more than net; a fold turns out and back by more
/// (`folds_hugging_a_side_are_refused`, the corpus of
/// `tests/corpus/vertices`). Comparing each sample with its side's normal
/// alone would refuse patches whose normal turns past 90 degrees smoothly
/// next to a sharp concave edge.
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
