//! Regularity of a rational S-patch: no pole (the denominator stays
//! positive) and no fold (the Jacobian `S_x x S_y` never vanishes or turns
//! over), judged from samples with exact first derivatives.
//!
//! Three samplings, from cheap to thorough ([`Sampling`]): concentric
//! rings of the domain ([`rings`]), the adaptive fold search that follows
//! folds along the sides ([`fold_search`]), and rings whose flips the
//! search confirms. [`RegularityCheck`] is the construction's test of a
//! patch: rings, a band of finer rings, the orientation of every side
//! against what it meets, and the fold search, with its settings as a
//! value. Everything here sees the S-patch alone; what a side meets comes
//! in as the normal across it.
//!
//! This is sampling, not a proof; the evidence that it finds the folds
//! of the construction is `random_vertices`' `folds_hugging_a_side_are_refused`.

pub mod fold_search;
pub mod rings;
pub mod samplings;

pub use fold_search::{search_folds, FoldSearch};
pub use rings::{on_rings, on_rings_with, ring_samples, BoundaryJacobians, InnerRings};

use glam::{DVec2, DVec3};
use setback_spatch::RationalSPatch;

/// Regularity figures of an S-patch at one sampling.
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

/// How a patch is sampled for its regularity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// Rings `from..=rings` of `rings` concentric polygons (see
    /// [`ring_samples`]), from batched first derivatives; `from: 0` is the
    /// whole domain, `from` near `rings` the band along the boundary.
    Rings {
        /// Rings of the sampling.
        rings: usize,
        /// The innermost ring looked at.
        from: usize,
    },
    /// The adaptive fold search alone.
    Search(FoldSearch),
    /// The whole domain on `rings` rings, its flips confirmed by `search`
    /// ([`confirm`]).
    Confirmed {
        /// Rings of the sampling.
        rings: usize,
        /// The search that decides the folds.
        search: FoldSearch,
    },
}

impl Sampling {
    /// The whole domain on `rings` rings.
    pub const fn rings(rings: usize) -> Sampling {
        Sampling::Rings { rings, from: 0 }
    }

    /// The regularity of `patch` at this sampling.
    pub fn regularity(&self, patch: &RationalSPatch) -> Regularity {
        match *self {
            Sampling::Rings { rings, from } => on_rings(patch, rings, from),
            Sampling::Search(search) => search_folds(patch, &search),
            Sampling::Confirmed { rings, search } => {
                confirm(patch, &on_rings(patch, rings, 0), &search)
            }
        }
    }
}

/// `rings` (a ring sampling's regularity) with its flips looked at
/// closer: ring samples are 1/8 to 1/24 of the apothem apart, and there
/// two normals may point apart on a regular patch (beside a sharp edge
/// blend: a 23-edge apex's, turning 151 degrees, at 8 rings and not at
/// 64). So a pair of ring samples pointing apart sends `search` over the
/// whole domain, and the folds it finds are the flips; the rest of
/// `rings` (denominators, Jacobian lengths, inward samples) stands as
/// sampled, worst with the search's.
pub fn confirm(patch: &RationalSPatch, rings: &Regularity, search: &FoldSearch) -> Regularity {
    let search = FoldSearch {
        interior: search.interior || rings.flips > 0,
        ..*search
    };
    Regularity { flips: 0, ..*rings }.worst_with(&search_folds(patch, &search))
}

/// The construction's test of a patch, as settings.
///
/// The denominator and the Jacobian on [`Self::rings`] rings and on the
/// outer rings `band_from..=band_rings` of a finer sampling; the normal at
/// that sampling's `band_rings + 1` points of every side, which must face
/// the way the neighbour's does (a patch can turn over at a side between
/// the ring samples: a random convex polytope's patch, G1 to 1e-13 rad,
/// turns over along a face side); then, only on a patch that passed those, the
/// fold search, from [`Self::search_from`] edges on, or at any number
/// where ring samples point apart ([`confirm`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegularityCheck {
    /// Rings over the whole domain. Default 8.
    pub rings: usize,
    /// Rings of the finer sampling of the band along the boundary, where
    /// folds start (a 13-edge mixed apex folded at 24 rings and passed at
    /// 8 and 12), and the points a side where its orientation is checked
    /// (at least 1; a multiple of `rings` puts the rings' outer ring among
    /// its points). Default 24.
    pub band_rings: usize,
    /// Its innermost ring. Default 23 (the two outer rings).
    pub band_from: usize,
    /// The fold search; it stops at the first fold it finds.
    pub search: FoldSearch,
    /// The fewest edges at which the search runs on every patch. Default
    /// [`FOLD_SEARCH_FROM`].
    pub search_from: usize,
}

/// The fewest edges at which the regularity check runs the fold search on
/// every patch: folds that hug a side between the rings are found from 9
/// edges on (a 9-edge mixed apex, `tests/corpus/vertices/mixed-fold-9-edges.json`),
/// none below (1000 random vertices of 3 to 8 edges: `NMAX=8 cargo run
/// --release -p setback-blend --example fold_detection`), and below it the
/// check costs a ring sampling alone.
pub const FOLD_SEARCH_FROM: usize = 9;

/// The fewest sides of a patch whose check runs its parts in parallel:
/// below it a part is a few tens of microseconds, about what handing it to
/// another thread can cost.
pub const PARALLEL_FROM_SIDES: usize = 12;

impl RegularityCheck {
    /// The check of the paper's rules' patch: [`FoldSearch::DEFAULT`].
    pub const DEFAULT: RegularityCheck = RegularityCheck {
        rings: 8,
        band_rings: 24,
        band_from: 23,
        search: FoldSearch::DEFAULT,
        search_from: FOLD_SEARCH_FROM,
    };

    /// The check of a later recipe's patch: the fold search over the whole
    /// domain, and the band in rows half as deep (1/256 of the apothem).
    /// A 20-edge mixed apex's eased patch passed the default search and
    /// turned over in a strip the finer rows see (77 flips). A later recipe
    /// runs only on refused vertices, so it can afford it.
    pub const LATER_RECIPE: RegularityCheck = RegularityCheck {
        search: FoldSearch {
            interior: true,
            band: 32,
            ..FoldSearch::DEFAULT
        },
        ..RegularityCheck::DEFAULT
    };

    /// The regularity of `patch` by this check. `across(s, ts)` gives
    /// normals (of any length) of what side `s` meets at its parameters
    /// `ts` (0 to 1 from corner `s` to corner `s + 1`), one each; a side
    /// whose normal points against it at any sample adds one flip. `edges`
    /// is the number of edges at the vertex, for [`Self::search_from`].
    ///
    /// From [`PARALLEL_FROM_SIDES`] sides on, the rings inside the boundary
    /// run beside the boundary, the band and the sides (`rayon::join`), so
    /// that a solid's one large vertex does not hold up the others.
    pub fn regularity(
        &self,
        patch: &RationalSPatch,
        edges: usize,
        across: &(dyn Fn(usize, &[f64]) -> Vec<DVec3> + Sync),
    ) -> Regularity {
        // The boundary once, at the band's points: the rings' outer ring is
        // among them, and the sides' orientation is checked there. The
        // rings inside it run beside the boundary, the band and the sides.
        let sides = patch.domain().sides();
        let band_and_sides = || {
            let boundary = BoundaryJacobians::new(patch, self.band_rings.max(1));
            let band = on_rings_with(patch, self.band_rings, self.band_from, Some(&boundary));
            let ts: Vec<f64> = boundary.side(0).map(|(t, _)| t).collect();
            let turned = (0..sides)
                .filter(|&s| !side_agrees(&boundary, s, &across(s, &ts)))
                .count();
            (boundary, band, turned)
        };
        let inner = || InnerRings::new(patch, self.rings, 0);
        let ((boundary, band, turned), inner) = if sides >= PARALLEL_FROM_SIDES {
            rayon::join(band_and_sides, inner)
        } else {
            (band_and_sides(), inner())
        };
        let rings = inner.regularity(patch, Some(&boundary));
        let mut r = rings.worst_with(&band);
        let unflipped = Regularity { flips: 0, ..r };
        if unflipped.is_regular() && turned == 0 && (r.flips > 0 || edges >= self.search_from) {
            let search = FoldSearch {
                stop_at_fold: true,
                ..self.search
            };
            r = confirm(patch, &r, &search);
        }
        r.flips += turned;
        r
    }
}

impl Default for RegularityCheck {
    /// [`RegularityCheck::DEFAULT`].
    fn default() -> Self {
        RegularityCheck::DEFAULT
    }
}

/// Whether the patch's normal at `boundary`'s points of side `s` points
/// the way `across` (a normal of any length at each of them) does at
/// every one: the sign of the dot product of the two unnormalised
/// normals, the sign of their cosine without two square roots a point. A
/// vanishing normal does not agree.
pub fn side_agrees(boundary: &BoundaryJacobians, s: usize, across: &[DVec3]) -> bool {
    let mut side = boundary.side(s).zip(across);
    side.all(|((_, jacobian), n)| jacobian.dot(*n) > 0.0)
}

/// `samples + 1` points along side `s` of the patch's domain, evenly in `t`.
pub fn side_points(patch: &RationalSPatch, s: usize, samples: usize) -> Vec<DVec2> {
    let domain = patch.domain();
    (0..=samples)
        .map(|j| domain.side_point(s, j as f64 / samples as f64))
        .collect()
}
