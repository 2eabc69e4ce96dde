//! The domain samplings of the regularity check, kept once per thread:
//! the ring and side samples depend on the domain and the depth alone, so
//! every vertex blend of the same sides reuses their points, from its
//! [`TABULATED_FROM_USE`]th use on their power tables ([`JetSampling`])
//! instead of computing them again. The jets are the same bit for bit
//! either way (`setback-spatch`'s
//! `sampled_jets_are_the_jets_bit_for_bit`).

use glam::DVec2;
use rustc_hash::FxHashMap;
use setback_spatch::{JetSampling, RationalSPatch};
use std::cell::RefCell;
use std::rc::Rc;

/// The most sides whose samplings are kept: above it the terms outweigh
/// the embedding the table saves, and the tables grow with the square of
/// the sides.
pub const MAX_TABULATED_SIDES: usize = 24;

/// The most samplings a thread keeps (they are a few per size in use).
const MAX_KEPT: usize = 64;

/// The use of a sampling from which on it keeps its power tables: writing
/// them (new memory, page faults) costs more than the embedding they save
/// on a few uses, so the samplings of a small solid, used a few times a
/// thread, go without them.
pub const TABULATED_FROM_USE: usize = 24;

/// Which sample set of a patch's domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Samples {
    /// Rings `from..to` of [`super::ring_samples`] with `rings` rings.
    Rings {
        rings: usize,
        from: usize,
        to: usize,
    },
    /// [`side_sampling`] of one side.
    Side { side: usize, samples: usize },
}

/// A kept sampling's key: its sample set, sides and depth.
type Key = (Samples, usize, usize);

thread_local! {
    /// Samplings by key, with their uses so far.
    static KEPT: RefCell<FxHashMap<Key, (Rc<JetSampling>, usize)>> =
        RefCell::new(FxHashMap::default());
}

/// Rings `from..to` of `rings` rings over `patch`'s domain, flattened.
pub(crate) fn ring_sampling(
    patch: &RationalSPatch,
    rings: usize,
    from: usize,
    to: usize,
) -> Rc<JetSampling> {
    kept(patch, Samples::Rings { rings, from, to }, || {
        let to = to.min(rings + 1);
        let samples = super::rings::ring_samples_in(patch, rings, from.min(to)..to);
        samples.into_iter().flatten().collect()
    })
}

/// The first `samples` of [`super::side_points`] along side `s` of
/// `patch`'s domain: its far corner, the next side's first point, left out.
pub(crate) fn side_sampling(patch: &RationalSPatch, s: usize, samples: usize) -> Rc<JetSampling> {
    kept(patch, Samples::Side { side: s, samples }, || {
        let mut points = super::side_points(patch, s, samples);
        points.pop();
        points
    })
}

/// The kept sampling of `which` if it is over `patch`'s domain and depth
/// (tabulated at its [`TABULATED_FROM_USE`]th use), else a new one of the
/// points `build` gives, untabulated (kept where the sides allow).
fn kept(
    patch: &RationalSPatch,
    which: Samples,
    build: impl FnOnce() -> Vec<DVec2>,
) -> Rc<JetSampling> {
    let (domain, depth) = (patch.domain(), patch.depth());
    if domain.sides() > MAX_TABULATED_SIDES {
        return Rc::new(JetSampling::untabulated(domain, depth, build()));
    }
    let key = (which, domain.sides(), depth);
    KEPT.with(|kept| {
        let mut kept = kept.borrow_mut();
        if let Some((s, uses)) = kept.get_mut(&key).filter(|(s, _)| s.domain() == domain) {
            *uses += 1;
            if *uses == TABULATED_FROM_USE {
                *s = Rc::new(JetSampling::new(domain, depth, s.points().to_vec()));
            }
            return s.clone();
        }
        if kept.len() >= MAX_KEPT {
            kept.clear();
        }
        let s = Rc::new(JetSampling::untabulated(domain, depth, build()));
        kept.insert(key, (s.clone(), 1));
        s
    })
}
