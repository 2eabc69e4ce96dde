//! The 24 rotations that map the coordinate axes onto the coordinate axes.
//!
//! Such a rotation is a signed permutation matrix of determinant +1: it
//! moves a coordinate to another place and maybe negates it, so it is
//! exact in floating point, and a sum or product of rotated numbers is the
//! rotated sum or product, bit for bit (rounding to nearest is symmetric
//! under negation). The symmetries of a Menger sponge or a grid of boxes
//! are such rotations: a vertex blend built once serves every vertex whose
//! configuration is its image. Test: `rotations_are_the_24_proper_signed_permutations`.

use glam::{DVec3, DVec4};

/// A proper rotation by a signed permutation: coordinate `i` of the image
/// is coordinate `from[i]` of the point, negated where `negate[i]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct AxisRotation {
    from: [u8; 3],
    negate: [bool; 3],
}

impl AxisRotation {
    /// The identity.
    pub const IDENTITY: AxisRotation = AxisRotation {
        from: [0, 1, 2],
        negate: [false; 3],
    };

    /// All 24, the identity first.
    pub fn all() -> impl Iterator<Item = AxisRotation> {
        const PERMUTATIONS: [([u8; 3], bool); 6] = [
            ([0, 1, 2], false),
            ([1, 2, 0], false),
            ([2, 0, 1], false),
            ([0, 2, 1], true),
            ([2, 1, 0], true),
            ([1, 0, 2], true),
        ];
        PERMUTATIONS.into_iter().flat_map(|(from, odd)| {
            // An odd permutation needs an odd number of negations.
            (0..8u8)
                .map(|bits| [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0])
                .filter(move |n| (n.iter().filter(|&&b| b).count() % 2 == 1) == odd)
                .map(move |negate| AxisRotation { from, negate })
        })
    }

    /// The rotated vector.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        let c = p.to_array();
        DVec3::from_array(std::array::from_fn(|i| {
            let x = c[self.from[i] as usize];
            if self.negate[i] {
                -x
            } else {
                x
            }
        }))
    }

    /// The rotated homogeneous point: its weight kept.
    pub fn apply_homogeneous(&self, h: DVec4) -> DVec4 {
        self.apply(h.truncate()).extend(h.w)
    }

    /// The rotation that undoes this one.
    pub fn inverse(&self) -> AxisRotation {
        let mut inverse = AxisRotation::IDENTITY;
        for i in 0..3 {
            let j = self.from[i] as usize;
            inverse.from[j] = i as u8;
            inverse.negate[j] = self.negate[i];
        }
        inverse
    }

    /// This rotation after `first`: `a.after(b).apply(p) == a.apply(b.apply(p))`.
    pub fn after(&self, first: &AxisRotation) -> AxisRotation {
        let mut r = AxisRotation::IDENTITY;
        for i in 0..3 {
            let j = self.from[i] as usize;
            r.from[i] = first.from[j];
            r.negate[i] = self.negate[i] != first.negate[j];
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 24 are distinct rotations (orthogonal, determinant +1), closed
    /// under composition and inverse, and exact on every coordinate.
    #[test]
    fn rotations_are_the_24_proper_signed_permutations() {
        let all: Vec<AxisRotation> = AxisRotation::all().collect();
        assert_eq!(all.len(), 24);
        assert_eq!(all[0], AxisRotation::IDENTITY);
        let (x, y) = (
            DVec3::new(0.1, -2.5e-7, 3e8),
            DVec3::new(-1.0 / 3.0, 7.0, 0.2),
        );
        let images: std::collections::HashSet<[u64; 6]> = all
            .iter()
            .map(|r| {
                let (a, b) = (r.apply(x), r.apply(y));
                // Exact: the same numbers, moved and maybe negated.
                let mut sorted = a.abs().to_array();
                sorted.sort_by(f64::total_cmp);
                let mut expected = x.abs().to_array();
                expected.sort_by(f64::total_cmp);
                assert_eq!(sorted, expected);
                // Determinant +1: the cross product turns with the vectors.
                let c = r.apply(x.cross(y));
                assert!((a.cross(b) - c).length() <= 1e-15 * c.length());
                [a.x, a.y, a.z, b.x, b.y, b.z].map(f64::to_bits)
            })
            .collect();
        assert_eq!(images.len(), 24, "the rotations are distinct");
        for r in &all {
            assert_eq!(r.inverse().apply(r.apply(x)), x);
            assert_eq!(r.inverse().after(r), AxisRotation::IDENTITY);
            for s in &all {
                let rs = r.after(s);
                assert_eq!(rs.apply(y), r.apply(s.apply(y)));
                assert!(all.contains(&rs));
            }
        }
        let h = DVec4::new(1.0, 2.0, 3.0, 0.5);
        assert_eq!(all[5].apply_homogeneous(h).w, 0.5);
    }
}
