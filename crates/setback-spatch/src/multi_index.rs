//! Multi-indices `i = (i_1, ..., i_m)` with `|i| = n`: the labels of an
//! S-patch's control points.
//!
//! **Order.** Lexicographic, largest first: `(n,0,..,0)` has rank 0 and
//! `(0,..,0,n)` the last rank, `C(n+m-1, m-1) - 1`. Ranking is a closed
//! formula (the combinatorial number system), unranking a table lookup;
//! neither searches.
//!
//! Sides are numbered from 0 here: side `k` joins domain corners `k` and
//! `k+1 (mod m)`. (The exact-geometry JSON numbers them from 1.)

use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::{Arc, OnceLock};
use std::thread::LocalKey;

/// All multi-indices of `m` parts summing to `n`, with rank and unrank.
///
/// The tables are shared: every set of the same sides and depth built on
/// one thread (up to [`MAX_SHARED_LEN`] indices) is one allocation, so a
/// set costs a lookup and cloning it a reference count, not a rebuild per
/// patch (test: `sets_of_one_size_share_their_tables`).
#[derive(Clone, Debug, PartialEq)]
pub struct MultiIndexSet {
    tables: Arc<IndexTables>,
}

/// The tables of a [`MultiIndexSet`], and lists derived from them when
/// first asked for.
#[derive(Debug)]
struct IndexTables {
    sides: usize,
    depth: usize,
    /// Flattened indices, `sides` entries each, in rank order.
    flat: Vec<u8>,
    /// `compositions[r * (sides + 2) + p]` = number of compositions of `r`
    /// into `p` parts.
    compositions: Vec<usize>,
    /// [`multinomial`] of every index, in rank order.
    multinomials: OnceLock<Vec<f64>>,
    /// [`MultiIndexSet::near_side`] of every side.
    near_sides: OnceLock<Vec<Vec<usize>>>,
    /// [`MultiIndexSet::free`].
    free: OnceLock<Vec<usize>>,
}

impl PartialEq for IndexTables {
    /// The same indices (the derived lists follow from them).
    fn eq(&self, other: &Self) -> bool {
        (self.sides, self.depth, &self.flat) == (other.sides, other.depth, &other.flat)
    }
}

/// The largest set whose tables are kept for reuse (every depth-3 set up
/// to 48 sides); larger ones are built each time.
pub const MAX_SHARED_LEN: usize = 20_000;

/// The most `(part, count)` pairs [`MultiIndexSet::rank_of`] ranks from
/// the parts alone (a vertex blend names its control points by 1 to 3).
pub const SPARSE_PARTS: usize = 8;

/// A per-thread cache of tables by `(sides, depth)`.
pub(crate) type SizeCache<T> = LocalKey<RefCell<FxHashMap<(usize, usize), T>>>;

/// The value `cache` keeps for `size` (`(sides, depth)`), built by `build`
/// the first time on this thread; where `keep` is false (a set larger than
/// [`MAX_SHARED_LEN`]), `build`'s value, not kept.
pub(crate) fn kept_by_size<T: Clone>(
    cache: &'static SizeCache<T>,
    size: (usize, usize),
    keep: bool,
    build: impl FnOnce() -> T,
) -> T {
    if !keep {
        return build();
    }
    cache.with(|cache| cache.borrow_mut().entry(size).or_insert_with(build).clone())
}

thread_local! {
    /// The shared tables by `(sides, depth)`.
    static SHARED: RefCell<FxHashMap<(usize, usize), Arc<IndexTables>>> =
        RefCell::new(FxHashMap::default());
}

impl MultiIndexSet {
    /// The set for `sides >= 1` parts and total `depth`.
    ///
    /// # Panics
    /// If `depth > 255` (the entries are stored as bytes).
    pub fn new(sides: usize, depth: usize) -> Self {
        assert!(depth <= u8::MAX as usize, "depth {depth} is too large");
        let shared = Self::count(sides, depth).is_some_and(|c| c <= MAX_SHARED_LEN);
        let tables = kept_by_size(&SHARED, (sides, depth), shared, || {
            Arc::new(IndexTables::new(sides, depth))
        });
        MultiIndexSet { tables }
    }

    /// Whether `self` and `other` share one allocation of tables.
    pub fn shares_tables_with(&self, other: &MultiIndexSet) -> bool {
        Arc::ptr_eq(&self.tables, &other.tables)
    }

    /// The size `C(n+m-1, m-1)` of the set for `sides` parts and total
    /// `depth`, without building it: `None` for `sides == 0` or a size that
    /// does not fit a `usize`. Lets callers refuse a size before allocating.
    pub fn count(sides: usize, depth: usize) -> Option<usize> {
        let n = depth.checked_add(sides.checked_sub(1)?)?;
        let k = depth.min(sides - 1);
        // After step j, acc = C(n, j + 1): exact, and increasing for j < k <= n / 2.
        let mut acc: u128 = 1;
        for j in 0..k {
            acc = acc.checked_mul((n - j) as u128)? / (j as u128 + 1);
            if acc > usize::MAX as u128 {
                return None;
            }
        }
        usize::try_from(acc).ok()
    }

    /// Number of parts `m`.
    pub fn sides(&self) -> usize {
        self.tables.sides
    }

    /// Total `n`.
    pub fn depth(&self) -> usize {
        self.tables.depth
    }

    /// Number of multi-indices, `C(n+m-1, m-1)`.
    pub fn len(&self) -> usize {
        self.tables.flat.len() / self.tables.sides.max(1)
    }

    /// Whether the set is empty (never, for `sides >= 1`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The multi-index of rank `r`.
    pub fn get(&self, r: usize) -> &[u8] {
        &self.tables.flat[r * self.tables.sides..(r + 1) * self.tables.sides]
    }

    /// All multi-indices in rank order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[u8]> + '_ {
        self.tables.flat.chunks_exact(self.tables.sides.max(1))
    }

    /// The rank of `index`, or `None` if it has the wrong length or sum.
    ///
    /// Indices ranked before `i` are those larger at the first differing
    /// position `k`; with `r_k = n - (i_1 + .. + i_{k-1})` left, they number
    /// `sum_k N(r_k - i_k - 1, m - k)`, `N(r, p)` the compositions of `r` into
    /// `p` parts (the hockey-stick identity sums the values above `i_k`).
    pub fn rank(&self, index: &[u8]) -> Option<usize> {
        if index.len() != self.tables.sides
            || index.iter().map(|&e| e as usize).sum::<usize>() != self.tables.depth
        {
            return None;
        }
        let mut left = self.tables.depth;
        let mut rank = 0;
        let stride = self.tables.sides + 2;
        for (k, &e) in index
            .iter()
            .enumerate()
            .take(self.tables.sides.saturating_sub(1))
        {
            // Past the last non-zero entry nothing is ranked before.
            if left == 0 {
                break;
            }
            let e = e as usize;
            if left > e {
                rank += self.tables.compositions[(left - e - 1) * stride + self.tables.sides - k];
            }
            left -= e;
        }
        Some(rank)
    }

    /// The rank of `sum_j count_j e_{k_j}` given as `(part, count)` pairs
    /// (parts taken mod m, repeated parts add up), or `None` if the counts
    /// do not sum to the depth.
    ///
    /// Up to [`SPARSE_PARTS`] pairs it is ranked from the parts alone, in
    /// as many steps as there are parts: between two non-zero parts with
    /// `L` units left, the zero entries `a..=b` add `sum_k N(L - 1, m - k)`
    /// to the rank in [`Self::rank`]'s sum, which the hockey-stick identity
    /// makes `N(L, m - a) - N(L, m - b - 1)`. Test:
    /// `rank_of_is_the_rank_of_the_index`.
    pub fn rank_of(&self, parts: &[(usize, usize)]) -> Option<usize> {
        if parts.len() > SPARSE_PARTS {
            return self.rank_of_dense(parts);
        }
        let (m, n) = (self.tables.sides, self.tables.depth);
        // The non-zero parts by position, repeats added up (a few parts:
        // plain scans and an insertion, no search).
        let (mut sorted, mut len) = ([(0usize, 0usize); SPARSE_PARTS], 0);
        for &(k, c) in parts {
            let k = if k < m { k } else { k % m };
            if c == 0 {
                continue;
            }
            if let Some(same) = sorted[..len].iter_mut().find(|(q, _)| *q == k) {
                same.1 = same.1.checked_add(c)?;
                continue;
            }
            let mut at = len;
            while at > 0 && sorted[at - 1].0 > k {
                sorted[at] = sorted[at - 1];
                at -= 1;
            }
            sorted[at] = (k, c);
            len += 1;
        }
        let sum = sorted[..len]
            .iter()
            .try_fold(0usize, |s, &(_, c)| s.checked_add(c));
        if sum != Some(n) {
            return None;
        }
        let stride = m + 2;
        let compositions = |r: usize, p: usize| self.tables.compositions[r * stride + p];
        let (mut rank, mut left, mut next) = (0, n, 0);
        for &(p, e) in &sorted[..len] {
            if p > next {
                rank += compositions(left, m - next) - compositions(left, m - p);
            }
            // The last position adds nothing (the sum stops before it).
            if p + 1 < m && left > e {
                rank += compositions(left - e - 1, m - p);
            }
            left -= e;
            next = p + 1;
        }
        Some(rank)
    }

    /// [`Self::rank_of`] through the dense index, for many pairs.
    fn rank_of_dense(&self, parts: &[(usize, usize)]) -> Option<usize> {
        let m = self.tables.sides;
        let mut index = vec![0u8; m];
        for &(k, c) in parts {
            let slot = &mut index[k % m];
            *slot = slot.checked_add(u8::try_from(c).ok()?)?;
        }
        self.rank(&index)
    }

    /// Ranks of the boundary row of side `k`: `(n-j) e_k + j e_{k+1}` for
    /// `j = 0..=n`, in the order of the side's parameter.
    pub fn boundary_row(&self, k: usize) -> Vec<usize> {
        (0..=self.tables.depth)
            .map(|j| {
                self.rank_of(&[(k, self.tables.depth - j), (k + 1, j)])
                    .expect("valid index")
            })
            .collect()
    }

    /// Ranks of `B_k` (paper eq. 21): `i0 + e_j` with `i0` on side `k` at
    /// depth `n - 1` and any `j`: the points within distance 1 of side `k`,
    /// which alone fix the value and first derivatives along it (listed
    /// once per set, for every side).
    pub fn near_side(&self, k: usize) -> Vec<usize> {
        self.near_sides()[k].clone()
    }

    /// [`Self::near_side`] of every side, in one pass over the set: an
    /// index is near side `k` only if part `k` or `k + 1` is non-zero (or
    /// the depth is at most 1), so each index tries the sides beside its
    /// non-zero parts alone. Ranks only grow and an index tries a side at
    /// most twice in a row, so each list is in rank order without repeats.
    fn near_sides(&self) -> &[Vec<usize>] {
        self.tables.near_sides.get_or_init(|| {
            let m = self.tables.sides;
            let mut sides = vec![Vec::new(); m];
            for (r, i) in self.iter().enumerate() {
                let beside = (0..m).filter(|&p| self.tables.depth <= 1 || i[p] > 0);
                for k in beside.flat_map(|p| [(p + m - 1) % m, p]) {
                    let near = &mut sides[k];
                    if near.last() != Some(&r) && self.distance_to_side(i, k) <= 1 {
                        near.push(r);
                    }
                }
            }
            sides
        })
    }

    /// Distance of `index` from side `k`: `n - i_k - i_{k+1}` (sides mod
    /// m; a side below m and the next one without a division, as the
    /// per-set tables ask for every index and side).
    pub fn distance_to_side(&self, index: &[u8], k: usize) -> usize {
        let m = self.tables.sides;
        let k = if k < m { k } else { k % m };
        let next = if k + 1 < m { k + 1 } else { 0 };
        self.tables.depth - index[k] as usize - if m > 1 { index[next] as usize } else { 0 }
    }

    /// Ranks of the indices in no `B_k`: they shape the interior only.
    pub fn free(&self) -> Vec<usize> {
        let free = self.tables.free.get_or_init(|| {
            let mut near_any = vec![false; self.len()];
            for &r in self.near_sides().iter().flatten() {
                near_any[r] = true;
            }
            (0..self.len()).filter(|&r| !near_any[r]).collect()
        });
        free.clone()
    }

    /// [`multinomial`] of every index, in rank order (computed once per set).
    pub fn multinomials(&self) -> &[f64] {
        self.tables
            .multinomials
            .get_or_init(|| self.iter().map(multinomial).collect())
    }
}

impl IndexTables {
    fn new(sides: usize, depth: usize) -> Self {
        let mut compositions = vec![0usize; (sides + 2) * (depth + 1)];
        for (r, row) in compositions.chunks_exact_mut(sides + 2).enumerate() {
            for (p, c) in row.iter_mut().enumerate() {
                *c = if p == 0 {
                    usize::from(r == 0)
                } else {
                    binomial(r + p - 1, p - 1)
                };
            }
        }
        let mut flat = Vec::with_capacity(compositions[depth * (sides + 2) + sides] * sides);
        push_all(&mut flat, sides, depth);
        IndexTables {
            sides,
            depth,
            flat,
            compositions,
            multinomials: OnceLock::new(),
            near_sides: OnceLock::new(),
            free: OnceLock::new(),
        }
    }
}

/// Appends every index of `sides >= 1` parts summing to `depth`, in
/// descending lexicographic order: from `depth e_1` on, the next is the
/// last part before the final one that is not 0 giving one unit to the
/// part after it, which gathers all the units after it too.
fn push_all(flat: &mut Vec<u8>, sides: usize, depth: usize) {
    let mut current = vec![0u8; sides];
    current[0] = depth as u8;
    let last = sides - 1;
    loop {
        flat.extend_from_slice(&current);
        let Some(j) = (0..last).rev().find(|&j| current[j] > 0) else {
            return;
        };
        current[j] -= 1;
        let rest = current[j + 1..].iter().sum::<u8>() + 1;
        current[j + 1..].fill(0);
        current[j + 1] = rest;
    }
}

/// `n choose k` (exact for the sizes used here).
pub fn binomial(n: usize, k: usize) -> usize {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    (0..k).fold(1usize, |acc, j| acc * (n - j) / (j + 1))
}

/// The multinomial `n! / (i_1! ... i_m!)` as a float.
pub fn multinomial(index: &[u8]) -> f64 {
    let mut left: usize = index.iter().map(|&e| e as usize).sum();
    let mut out = 1.0;
    // A zero part's factor is 1: skipped, the same product.
    for &e in index.iter().filter(|&&e| e > 0) {
        out *= binomial(left, e as usize) as f64;
        left -= e as usize;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_inverts_unrank_and_order_is_lexicographic_descending() {
        for (m, n) in [(3, 3), (6, 3), (5, 4), (12, 3), (1, 2), (4, 0)] {
            let set = MultiIndexSet::new(m, n);
            assert_eq!(set.len(), binomial(n + m - 1, m - 1));
            for (r, i) in set.iter().enumerate() {
                assert_eq!(set.rank(i), Some(r));
                assert_eq!(i.iter().map(|&e| e as usize).sum::<usize>(), n);
            }
            for r in 1..set.len() {
                assert!(set.get(r - 1) > set.get(r), "order at {r}");
            }
        }
    }

    #[test]
    fn index_sets_for_the_hexagon() {
        let set = MultiIndexSet::new(6, 3);
        assert_eq!(set.len(), 56);
        assert_eq!(
            set.boundary_row(5),
            vec![
                set.rank(&[0, 0, 0, 0, 0, 3]).unwrap(),
                set.rank(&[1, 0, 0, 0, 0, 2]).unwrap(),
                set.rank(&[2, 0, 0, 0, 0, 1]).unwrap(),
                set.rank(&[3, 0, 0, 0, 0, 0]).unwrap(),
            ]
        );
        // B_k: 3 choices of i0 at depth 2 on the side, times 6 of j, minus the 2 repeats (paper: |I1| + |I2| + |M| = 7 + 7 + 2).
        assert_eq!(set.near_side(0).len(), 16);
        // The paper's free points for m = 6: b101010 and b010101.
        let free: Vec<&[u8]> = set.free().iter().map(|&r| set.get(r)).collect();
        assert_eq!(free, vec![&[1, 0, 1, 0, 1, 0][..], &[0, 1, 0, 1, 0, 1][..]]);
        assert_eq!(set.rank(&[3, 0, 0]), None);
        assert_eq!(set.rank(&[1, 0, 0, 0, 0, 0]), None);
    }

    /// Every index, given by its non-zero parts in any order, split in
    /// two and with zero counts mixed in, ranks as [`MultiIndexSet::rank`]
    /// ranks it; counts of the wrong sum rank as nothing.
    #[test]
    fn rank_of_is_the_rank_of_the_index() {
        for (m, n) in [
            (1, 3),
            (2, 2),
            (3, 3),
            (6, 3),
            (7, 4),
            (12, 3),
            (5, 1),
            (4, 0),
        ] {
            let set = MultiIndexSet::new(m, n);
            for (r, i) in set.iter().enumerate() {
                let mut parts: Vec<(usize, usize)> = i
                    .iter()
                    .enumerate()
                    .filter(|(_, &e)| e > 0)
                    .map(|(k, &e)| (k, e as usize))
                    .collect();
                parts.reverse();
                assert_eq!(set.rank_of(&parts), Some(r), "m {m} n {n} {i:?}");
                // The first part split in two, one of them past m, and a zero count.
                if let Some(&(k, e)) = parts.first() {
                    let mut split = vec![(k + m, 1), (0, 0)];
                    split.extend(parts.iter().skip(1).copied());
                    split.push((k, e - 1));
                    assert_eq!(set.rank_of(&split), Some(r), "m {m} n {n} {i:?} split");
                }
            }
            assert_eq!(set.rank_of(&[(0, n + 1)]), None);
            if n > 0 {
                assert_eq!(set.rank_of(&[(0, n - 1)]), None);
            }
            let many: Vec<(usize, usize)> = (0..SPARSE_PARTS + 1).map(|k| (k, 0)).collect();
            let dense = [many.as_slice(), &[(m - 1, n)]].concat();
            assert_eq!(set.rank_of(&dense), set.rank_of(&[(m - 1, n)]));
        }
    }

    /// The one-pass lists are their definitions: `B_k` the indices within
    /// distance 1 of side `k`, the free ones those in no `B_k`.
    #[test]
    fn near_sides_and_free_are_their_definitions() {
        for (m, n) in [
            (1, 2),
            (2, 3),
            (3, 1),
            (3, 0),
            (4, 2),
            (6, 3),
            (7, 4),
            (16, 3),
        ] {
            let set = MultiIndexSet::new(m, n);
            let near = |k: usize, i: &[u8]| set.distance_to_side(i, k) <= 1;
            for k in 0..m {
                let by_scan: Vec<usize> = (0..set.len()).filter(|&r| near(k, set.get(r))).collect();
                assert_eq!(set.near_side(k), by_scan, "m {m} n {n} side {k}");
            }
            let free: Vec<usize> = (0..set.len())
                .filter(|&r| (0..m).all(|k| !near(k, set.get(r))))
                .collect();
            assert_eq!(set.free(), free, "m {m} n {n}");
        }
    }

    #[test]
    fn count_matches_len_and_refuses_overflow() {
        for (m, n) in [(3, 3), (6, 3), (5, 4), (12, 3), (1, 2), (4, 0), (48, 3)] {
            assert_eq!(
                MultiIndexSet::count(m, n),
                Some(MultiIndexSet::new(m, n).len())
            );
        }
        assert_eq!(MultiIndexSet::count(0, 3), None);
        assert_eq!(MultiIndexSet::count(4096, 32), None); // C(4127, 32) > 2^64
        assert_eq!(MultiIndexSet::count(usize::MAX, 1), Some(usize::MAX));
        assert_eq!(MultiIndexSet::count(usize::MAX, 2), None);
        assert_eq!(MultiIndexSet::count(3, usize::MAX), None);
        assert_eq!(MultiIndexSet::count(40, 12), Some(binomial(51, 12)));
    }

    #[test]
    fn sets_of_one_size_share_their_tables() {
        let (a, b) = (MultiIndexSet::new(7, 3), MultiIndexSet::new(7, 3));
        assert!(a.shares_tables_with(&b) && a == b);
        assert!(!a.shares_tables_with(&MultiIndexSet::new(7, 2)));
        // Past the limit each set has its own tables, equal all the same.
        let (m, n) = (60, 3);
        assert!(MultiIndexSet::count(m, n).unwrap() > MAX_SHARED_LEN);
        let (c, d) = (MultiIndexSet::new(m, n), MultiIndexSet::new(m, n));
        assert!(!c.shares_tables_with(&d) && c == d);
    }

    #[test]
    fn multinomials() {
        assert_eq!(multinomial(&[1, 1, 1]), 6.0);
        assert_eq!(multinomial(&[3, 0, 0, 0]), 1.0);
        assert_eq!(multinomial(&[2, 1, 0, 2]), 30.0);
    }
}
