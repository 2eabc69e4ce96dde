//! Vertex welding. Readers weld exactly ([`Welder`]: positions that are
//! bitwise equal, after turning `-0.0` into `0.0`, become one vertex); the
//! solid builder welds what the input tolerance calls the same point
//! ([`representatives`]), with a warning that says how many.

use crate::tolerance::InputTolerance;
use glam::DVec3;
use rustc_hash::FxHashMap;

/// The hash key of a finite position: its bits with `-0.0` normalised to `0.0`.
fn key(p: DVec3) -> [u64; 3] {
    // `x + 0.0` turns -0.0 into +0.0 and leaves every other value alone.
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// Collects positions, giving equal positions the same index.
#[derive(Default)]
pub(crate) struct Welder {
    index: FxHashMap<[u64; 3], u32>,
    /// The distinct positions, in order of first appearance.
    pub vertices: Vec<DVec3>,
}

impl Welder {
    /// The index of `p`, adding it if it is new.
    pub fn insert(&mut self, p: DVec3) -> u32 {
        let next = self.vertices.len() as u32;
        let id = *self.index.entry(key(p)).or_insert(next);
        if id == next {
            self.vertices.push(p);
        }
        id
    }
}

/// For each vertex, the lowest index of a vertex that is the same point by
/// `tol` (bitwise equal positions always are). Greedy in index order: a
/// vertex joins the first earlier representative within `tol`, so chains of
/// near points do not drift.
pub(crate) fn representatives(vertices: &[DVec3], tol: &InputTolerance) -> Vec<u32> {
    let cell = tol.length;
    let cell_of = |p: DVec3| -> [i64; 3] {
        if cell > 0.0 {
            (p / cell).floor().as_i64vec3().to_array()
        } else {
            [0; 3]
        }
    };
    let mut exact: FxHashMap<[u64; 3], u32> = FxHashMap::default();
    exact.reserve(vertices.len());
    let mut grid: FxHashMap<[i64; 3], Vec<u32>> = FxHashMap::default();
    let mut out = Vec::with_capacity(vertices.len());
    for (i, &p) in vertices.iter().enumerate() {
        if let Some(&r) = exact.get(&key(p)) {
            out.push(r);
            continue;
        }
        let c = cell_of(p);
        let mut found = None;
        if cell > 0.0 {
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let k = [c[0] + dx, c[1] + dy, c[2] + dz];
                        for &r in grid.get(&k).into_iter().flatten() {
                            if tol.same_point(vertices[r as usize], p)
                                && found.is_none_or(|f| r < f)
                            {
                                found = Some(r);
                            }
                        }
                    }
                }
            }
        }
        let r = found.unwrap_or(i as u32);
        exact.insert(key(p), r);
        if r == i as u32 {
            grid.entry(c).or_default().push(r);
        }
        out.push(r);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welds_exactly_equal_positions_only() {
        let mut w = Welder::default();
        assert_eq!(w.insert(DVec3::new(0.0, 1.0, 2.0)), 0);
        assert_eq!(w.insert(DVec3::new(-0.0, 1.0, 2.0)), 0);
        assert_eq!(w.insert(DVec3::new(1e-300, 1.0, 2.0)), 1);
        assert_eq!(w.insert(DVec3::new(0.0, 1.0, 2.0)), 0);
        assert_eq!(w.vertices.len(), 2);
    }

    #[test]
    fn representatives_are_first_occurrences() {
        let v = [DVec3::X, DVec3::Y, DVec3::X, DVec3::Y, DVec3::Z];
        let exact = InputTolerance::given(0.0);
        assert_eq!(representatives(&v, &exact), vec![0, 1, 0, 1, 4]);
        // Within the tolerance: the same point, also across grid cells.
        let near = [
            DVec3::X,
            DVec3::X * (1.0 + 4e-7),
            DVec3::Y,
            DVec3::X * (1.0 - 4e-7),
        ];
        let t = InputTolerance::given(1e-6);
        assert_eq!(representatives(&near, &t), vec![0, 0, 2, 0]);
        let far = [DVec3::X, DVec3::X * 1.01];
        assert_eq!(representatives(&far, &t), vec![0, 1]);
    }
}
