//! The S-patch basis functions without weights.
//!
//! ```text
//! B_i(p) = n! / (i_1! .. i_m!) * l_1(p)^i_1 .. l_m(p)^i_m      (paper eq. 1-2)
//! ```
//!
//! They depend only on the domain and the depth, not on a control net: a
//! rational S-patch is `S(p) = sum_i w_i b_i B_i(p) / sum_i w_i B_i(p)`, so
//! tabulating the `B_i` (and their derivatives) at a fixed sampling serves
//! every patch over the same domain (see [`crate::tessellate::BasisTable`]).

use crate::domain::DomainPolygon;
use crate::jet::{Dual2, Scalar};
use crate::multi_index::{multinomial, MultiIndexSet};
use glam::DVec2;
use smallvec::SmallVec;

/// The basis `B_i(l(p))` of an m-sided S-patch of depth n over a domain.
#[derive(Clone, Debug, PartialEq)]
pub struct SPatchBasis {
    domain: DomainPolygon,
    indices: MultiIndexSet,
    multinomials: Vec<f64>,
    monomials: Monomials,
}

/// The monomials `l^i = prod_k l_k^(i_k)` of an index set, kept sparse: an
/// index of depth `n` has at most `n` non-zero exponents of its `m`, so a
/// monomial costs at most `n - 1` products from a table of powers.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Monomials {
    depth: usize,
    /// Non-zero exponents `(part, exponent)` of every index, flattened.
    exponents: Vec<(u32, u8)>,
    /// Start of each index's run in `exponents` (len = count + 1).
    starts: Vec<u32>,
}

impl Monomials {
    pub(crate) fn new(indices: &MultiIndexSet) -> Self {
        let mut exponents = Vec::new();
        let mut starts = vec![0u32];
        for i in indices.iter() {
            exponents.extend(
                i.iter()
                    .enumerate()
                    .filter(|(_, &e)| e > 0)
                    .map(|(k, &e)| (k as u32, e)),
            );
            starts.push(exponents.len() as u32);
        }
        Monomials {
            depth: indices.depth(),
            exponents,
            starts,
        }
    }

    /// The non-zero exponents `(part, exponent)` of index `r`.
    #[inline]
    pub(crate) fn exponents(&self, r: usize) -> &[(u32, u8)] {
        &self.exponents[self.starts[r] as usize..self.starts[r + 1] as usize]
    }

    /// Fills `powers[k * n + e - 1] = l_k^e` for `e = 1..=n`, with `l` the
    /// embedding of `(x, y)` in `domain` (filled in place: a returned table
    /// of jets would be copied on the hot path of every evaluation).
    #[inline]
    pub(crate) fn powers_into<T: Scalar>(
        &self,
        domain: &DomainPolygon,
        x: T,
        y: T,
        powers: &mut SmallVec<[T; 64]>,
    ) {
        let (m, n) = (domain.sides(), self.depth);
        let zero = T::constant(0.0);
        let mut l: SmallVec<[T; 24]> = SmallVec::from_elem(zero, m);
        domain.embed_into(x, y, &mut l);
        powers.clear();
        powers.resize(m * n, zero);
        for (k, &lk) in l.iter().enumerate() {
            let mut p = lk;
            powers[k * n] = p;
            for e in 1..n {
                p = p * lk;
                powers[k * n + e] = p;
            }
        }
    }

    /// The monomial of index `r` from a table of [`Self::powers_into`].
    #[inline]
    pub(crate) fn term<T: Scalar>(&self, r: usize, powers: &[T]) -> T {
        let n = self.depth;
        let run = self.exponents(r);
        let at = |(k, e): (u32, u8)| powers[k as usize * n + e as usize - 1];
        run[1..].iter().fold(at(run[0]), |t, &ke| t * at(ke))
    }
}

impl SPatchBasis {
    /// The basis over `domain` at `depth >= 1`.
    ///
    /// # Panics
    /// If `depth == 0` or `depth > 255`.
    pub fn new(domain: DomainPolygon, depth: usize) -> Self {
        assert!(depth >= 1, "depth 0 has no basis to speak of");
        let indices = MultiIndexSet::new(domain.sides(), depth);
        let multinomials = indices.iter().map(multinomial).collect();
        let monomials = Monomials::new(&indices);
        SPatchBasis {
            domain,
            indices,
            multinomials,
            monomials,
        }
    }

    /// The domain polygon.
    pub fn domain(&self) -> &DomainPolygon {
        &self.domain
    }

    /// The multi-indices, which order the basis functions.
    pub fn indices(&self) -> &MultiIndexSet {
        &self.indices
    }

    /// Number of basis functions `C(n+m-1, m-1)`.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Never true (there is at least one basis function).
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// `B_i(l(x, y))` for every index in rank order into `out`, for any
    /// scalar type (so `Dual2` gives the gradients exactly).
    ///
    /// # Panics
    /// If `out.len() != self.len()`.
    pub fn eval_into<T: Scalar>(&self, x: T, y: T, out: &mut [T]) {
        assert_eq!(out.len(), self.len(), "one output per basis function");
        let mut powers = SmallVec::new();
        self.monomials.powers_into(&self.domain, x, y, &mut powers);
        for (r, o) in out.iter_mut().enumerate() {
            *o = self.monomials.term(r, &powers).scale(self.multinomials[r]);
        }
    }

    /// The basis values at `p`.
    pub fn eval(&self, p: DVec2) -> Vec<f64> {
        let mut out = vec![0.0; self.len()];
        self.eval_into(p.x, p.y, &mut out);
        out
    }

    /// The basis values and their exact `x`- and `y`-derivatives at `p`.
    ///
    /// # Panics
    /// If a slice's length is not `self.len()`.
    pub fn eval_with_gradient_into(
        &self,
        p: DVec2,
        values: &mut [f64],
        dx: &mut [f64],
        dy: &mut [f64],
    ) {
        let mut d = vec![Dual2::default(); self.len()];
        self.eval_into(Dual2::var_x(p.x), Dual2::var_y(p.y), &mut d);
        assert!(values.len() == d.len() && dx.len() == d.len() && dy.len() == d.len());
        for (j, b) in d.iter().enumerate() {
            values[j] = b.v;
            dx[j] = b.x;
            dy[j] = b.y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_a_partition_of_unity_and_matches_the_patch() {
        for m in [3, 5, 6, 9] {
            let domain = DomainPolygon::regular(m).unwrap();
            let basis = SPatchBasis::new(domain.clone(), 3);
            let p = DVec2::new(0.21, -0.13);
            let b = basis.eval(p);
            let sum: f64 = b.iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "m = {m}: sum {sum}");
            let mut v = vec![0.0; basis.len()];
            let mut dx = vec![0.0; basis.len()];
            let mut dy = vec![0.0; basis.len()];
            basis.eval_with_gradient_into(p, &mut v, &mut dx, &mut dy);
            assert_eq!(v, b);
            assert!(dx.iter().sum::<f64>().abs() < 1e-13);
            assert!(dy.iter().sum::<f64>().abs() < 1e-13);
        }
    }
}
