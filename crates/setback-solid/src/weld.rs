//! Exact vertex welding: positions that are bitwise equal (after turning
//! `-0.0` into `0.0`) become one vertex. Never by distance: merging nearly
//! equal points is a modelling decision this crate does not make silently.

use glam::DVec3;
use std::collections::HashMap;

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
    index: HashMap<[u64; 3], u32>,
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

/// For each vertex, the lowest index with exactly the same position.
pub(crate) fn representatives(vertices: &[DVec3]) -> Vec<u32> {
    let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(vertices.len());
    vertices
        .iter()
        .enumerate()
        .map(|(i, &p)| *first.entry(key(p)).or_insert(i as u32))
        .collect()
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
        assert_eq!(representatives(&v), vec![0, 1, 0, 1, 4]);
    }
}
