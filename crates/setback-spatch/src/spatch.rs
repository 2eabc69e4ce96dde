//! Rational regular S-patches (Loop & DeRose 1989; paper eq. 1-6).
//!
//! ```text
//! S(p) = sum_i w_i b_i B_i(l(p)) / sum_i w_i B_i(l(p)),
//! B_i(u) = n!/(i_1!..i_m!) u_1^i_1 .. u_m^i_m,
//! ```
//!
//! over a [`DomainPolygon`] with the embedding `l`. Evaluation works on the
//! homogeneous points `[w b, w]`: each basis term has at most `n` non-zero
//! exponents, so a term costs `n - 1` products of a power table plus four
//! multiply-adds, and the division waits until the end.

use crate::axis_rotation::AxisRotation;
use crate::basis::Monomials;
use crate::curve::{affine, homogeneous, translate, RationalBezierCurve};
use crate::domain::DomainPolygon;
use crate::fast::gradient::{GradientLayout, GradientSums};
use crate::fast::{self, ChunkOut, ChunkSample, TermLayout};
use crate::jet::{Dual2, Jet2, Scalar};
use crate::multi_index::{kept_by_size, MultiIndexSet};
use crate::surface::{
    jet2_from_homogeneous, jet_from_homogeneous, Jacobian, Surface, SurfaceJet, SurfaceJet2,
};
use accurate::dot::Dot2;
use accurate::traits::DotAccumulator;
use glam::{DVec2, DVec3, DVec4};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::Arc;

/// Why a control net does not make an S-patch.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SPatchError {
    /// Wrong number of control points for the sides and depth.
    #[error("a {sides}-sided S-patch of depth {depth} needs {expected} control points, got {got}")]
    WrongCount {
        /// Sides m.
        sides: usize,
        /// Depth n.
        depth: usize,
        /// C(n+m-1, m-1).
        expected: usize,
        /// Supplied.
        got: usize,
    },
    /// A control point was never set.
    #[error("control point {index:?} is missing")]
    Missing {
        /// The multi-index.
        index: Vec<u8>,
    },
    /// A control point or weight is NaN or infinite.
    #[error("control point {index:?} is not finite")]
    NotFinite {
        /// The multi-index.
        index: Vec<u8>,
    },
    /// Depth 0 or too many sides.
    #[error("unsupported S-patch size: {0}")]
    Unsupported(String),
}

/// A rational regular S-patch of `m >= 3` sides and depth `n >= 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalSPatch {
    domain: DomainPolygon,
    indices: MultiIndexSet,
    /// Homogeneous control points `[w b, w]`, in rank order. Shared, like
    /// `coeffs`: a patch is immutable, and a clone (every vertex blend's,
    /// into the exact model the seam check reads) copies no control net.
    control: Arc<[DVec4]>,
    /// The monomials `l^i`, sparse (shared, see [`term_tables`]).
    monomials: Arc<Monomials>,
    /// The terms regrouped for the `f64` fast path (shared).
    layout: Arc<TermLayout>,
    /// `multinomial(i) * control[i]`, the coefficients the evaluators sum,
    /// in the order of `layout` ([`Self::scaled`] gives them by rank).
    coeffs: Arc<[[f64; 4]]>,
}

/// Domain points prepared for the jets of many patches over one domain
/// and depth ([`RationalSPatch::sampled_jets_into`]): the embedding and its
/// powers, which depend on the points alone, computed once.
#[derive(Clone, Debug)]
pub struct JetSampling {
    domain: DomainPolygon,
    depth: usize,
    points: Vec<DVec2>,
    /// The jet kernel's power tables, one per chunk of points; empty for
    /// [`Self::untabulated`].
    powers: Vec<fast::DualLanes<{ fast::JET_LANES }>>,
    /// The whole patch's gradient monomials from those tables, a chunk's
    /// after another (`fast::jet_monomials`); empty where `powers` is.
    monomials: Vec<[f64; fast::JET_LANES]>,
}

impl JetSampling {
    /// The sampling of `points` for patches of `depth` over `domain`, with
    /// the power tables.
    pub fn new(domain: &DomainPolygon, depth: usize, points: Vec<DVec2>) -> Self {
        let powers = fast::jet_powers(domain, depth, &points);
        let monomials = if depth == 0 {
            Vec::new()
        } else {
            let layout = gradient_layout(&MultiIndexSet::new(domain.sides(), depth));
            fast::jet_monomials(&layout, &powers)
        };
        JetSampling {
            domain: domain.clone(),
            depth,
            points,
            powers,
            monomials,
        }
    }

    /// The sampling of `points` without the power tables: the jets come
    /// from the points each time, the same bit for bit. For a sampling
    /// used a few times, where writing the tables (96 bytes per point and
    /// side per unit of depth, and 8 per point and monomial) costs more
    /// than it saves.
    pub fn untabulated(domain: &DomainPolygon, depth: usize, points: Vec<DVec2>) -> Self {
        JetSampling {
            domain: domain.clone(),
            depth,
            points,
            powers: Vec::new(),
            monomials: Vec::new(),
        }
    }

    /// Whether the power tables are kept ([`Self::new`]).
    pub fn is_tabulated(&self) -> bool {
        !self.powers.is_empty() || self.points.is_empty()
    }

    /// Whether the tables serve patches of `depth` over `domain`.
    fn serves(&self, domain: &DomainPolygon, depth: usize) -> bool {
        self.is_tabulated() && self.depth == depth && self.domain == *domain
    }

    /// The domain.
    pub fn domain(&self) -> &DomainPolygon {
        &self.domain
    }

    /// The depth of the patches.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The points, in the order of the jets.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }
}

/// The basis terms along one side of the S-patches of one shape, at some
/// side parameters ([`RationalSPatch::side_terms`]): shared by every patch
/// of that shape, so that checking many seams tabulates them once.
#[derive(Clone, Debug, PartialEq)]
pub struct SideTerms {
    depth: usize,
    corners: Vec<DVec2>,
    side: usize,
    /// The ranks within distance 1 of the side.
    rows: Vec<usize>,
    /// `terms[j * rows.len() + q]`: the term of `rows[q]` at the `j`-th
    /// parameter.
    terms: Vec<Dual2>,
}

impl SideTerms {
    /// The side (0-based) the terms are along.
    pub fn side(&self) -> usize {
        self.side
    }
}

/// A control net under construction: every slot set once, then checked.
#[derive(Clone, Debug)]
pub struct ControlNet {
    indices: MultiIndexSet,
    slots: Vec<Option<DVec4>>,
}

impl ControlNet {
    /// An empty net for `sides` and `depth`.
    pub fn new(sides: usize, depth: usize) -> Self {
        let indices = MultiIndexSet::new(sides, depth);
        let slots = vec![None; indices.len()];
        ControlNet { indices, slots }
    }

    /// The index set.
    pub fn indices(&self) -> &MultiIndexSet {
        &self.indices
    }

    /// Sets the homogeneous point of rank `r`.
    pub fn set(&mut self, r: usize, h: DVec4) {
        self.slots[r] = Some(h);
    }

    /// The homogeneous point of rank `r`, if set.
    pub fn get(&self, r: usize) -> Option<DVec4> {
        self.slots[r]
    }

    /// Whether rank `r` is set.
    pub fn is_set(&self, r: usize) -> bool {
        self.slots[r].is_some()
    }

    /// The finished patch over `domain`; an error names the first unset point.
    pub fn build(self, domain: DomainPolygon) -> Result<RationalSPatch, SPatchError> {
        let mut control = Vec::with_capacity(self.slots.len());
        for (r, slot) in self.slots.iter().enumerate() {
            match slot {
                Some(h) => control.push(*h),
                None => {
                    return Err(SPatchError::Missing {
                        index: self.indices.get(r).to_vec(),
                    })
                }
            }
        }
        RationalSPatch::new(domain, self.indices.depth(), control)
    }
}

impl RationalSPatch {
    /// A patch from homogeneous control points in rank order (see [`MultiIndexSet`]).
    pub fn new(
        domain: DomainPolygon,
        depth: usize,
        control: Vec<DVec4>,
    ) -> Result<Self, SPatchError> {
        let sides = domain.sides();
        if depth == 0 || depth > 64 || sides > u16::MAX as usize {
            return Err(SPatchError::Unsupported(format!(
                "{sides} sides, depth {depth}"
            )));
        }
        // Counted before the set is built: a wrong count allocates nothing.
        let expected = MultiIndexSet::count(sides, depth);
        if expected != Some(control.len()) {
            return Err(SPatchError::WrongCount {
                sides,
                depth,
                expected: expected.unwrap_or(usize::MAX),
                got: control.len(),
            });
        }
        let indices = MultiIndexSet::new(sides, depth);
        if let Some(r) = control.iter().position(|h| !h.is_finite()) {
            return Err(SPatchError::NotFinite {
                index: indices.get(r).to_vec(),
            });
        }
        let (monomials, layout) = term_tables(&indices);
        let coeffs = layout.coefficients(&indices, &control);
        Ok(RationalSPatch {
            domain,
            indices,
            control: control.into(),
            monomials,
            layout,
            coeffs: coeffs.into(),
        })
    }

    /// A patch from affine points and weights in rank order.
    pub fn from_points_weights(
        domain: DomainPolygon,
        depth: usize,
        points: &[DVec3],
        weights: &[f64],
    ) -> Result<Self, SPatchError> {
        let control = points
            .iter()
            .zip(weights)
            .map(|(&p, &w)| homogeneous(p, w))
            .collect();
        Self::new(domain, depth, control)
    }

    /// The same patch turned by `rotation` about the origin and moved by
    /// `by`: the weights kept, every homogeneous control point turned and
    /// [`translate`]d, the evaluation tables shared. The turn is exact, so
    /// the turned patch's points and derivatives are the turned ones bit for
    /// bit; the move rounds. An error if a point leaves the finite numbers.
    /// Tests: `translated_patch_is_the_patch_moved`,
    /// `rotated_patch_is_the_patch_turned`.
    pub fn moved(&self, rotation: AxisRotation, by: DVec3) -> Result<Self, SPatchError> {
        let control: Vec<DVec4> = (self.control.iter())
            .map(|&h| translate(rotation.apply_homogeneous(h), by))
            .collect();
        if let Some(r) = control.iter().position(|h| !h.is_finite()) {
            return Err(SPatchError::NotFinite {
                index: self.indices.get(r).to_vec(),
            });
        }
        let coeffs = self.layout.coefficients(&self.indices, &control);
        Ok(RationalSPatch {
            domain: self.domain.clone(),
            indices: self.indices.clone(),
            control: control.into(),
            monomials: self.monomials.clone(),
            layout: self.layout.clone(),
            coeffs: coeffs.into(),
        })
    }

    /// Whether this patch is `other` [`moved`](Self::moved) by `rotation`
    /// and `by`, bit for bit.
    pub fn is_move_of(&self, other: &RationalSPatch, rotation: AxisRotation, by: DVec3) -> bool {
        self.domain == other.domain
            && self.depth() == other.depth()
            && self.control.len() == other.control.len()
            && (self.control.iter())
                .zip(other.control.iter())
                .all(|(h, g)| *h == translate(rotation.apply_homogeneous(*g), by))
    }

    /// Number of sides m.
    pub fn sides(&self) -> usize {
        self.domain.sides()
    }

    /// Depth n.
    pub fn depth(&self) -> usize {
        self.indices.depth()
    }

    /// The domain polygon.
    pub fn domain(&self) -> &DomainPolygon {
        &self.domain
    }

    /// The multi-index set, which orders the control points.
    pub fn indices(&self) -> &MultiIndexSet {
        &self.indices
    }

    /// Homogeneous control points in rank order.
    pub fn control(&self) -> &[DVec4] {
        &self.control
    }

    /// `multinomial(i) * control[i]` by rank `r`, the coefficients the
    /// evaluators sum: made where they are summed rather than kept beside
    /// `coeffs`, which holds the same products in term order (a third less
    /// memory a patch; the same bits, as the product is the same).
    #[inline]
    fn scaled(&self) -> impl Fn(usize) -> DVec4 + '_ {
        let multinomials = self.indices.multinomials();
        move |r| self.control[r] * multinomials[r]
    }

    /// Affine point and weight of rank `r`.
    pub fn point_weight(&self, r: usize) -> (DVec3, f64) {
        affine(self.control[r])
    }

    /// The homogeneous surface point `sum_i C(n,i) [w_i b_i, w_i] l(p)^i` for any
    /// scalar type (f64, dual numbers, complex step).
    pub fn homogeneous<T: Scalar>(&self, x: T, y: T) -> [T; 4] {
        let mut powers = smallvec::SmallVec::new();
        self.monomials.powers_into(&self.domain, x, y, &mut powers);
        let zero = T::constant(0.0);
        let mut acc = [zero; 4];
        let scaled = self.scaled();
        for r in 0..self.control.len() {
            let (c, term) = (scaled(r), self.monomials.term(r, &powers));
            acc[0] = acc[0] + term.scale(c.x);
            acc[1] = acc[1] + term.scale(c.y);
            acc[2] = acc[2] + term.scale(c.z);
            acc[3] = acc[3] + term.scale(c.w);
        }
        acc
    }

    /// The homogeneous point `[sum w_i b_i B_i(l(p)), sum w_i B_i(l(p))]`
    /// in `f64` by the fast path: the same sums as [`Self::homogeneous`]
    /// with the terms regrouped (and fused multiply-adds where the CPU has
    /// them), so it agrees with it to rounding, not bit for bit.
    pub fn homogeneous_f64(&self, p: DVec2) -> DVec4 {
        DVec4::from_array(fast::homogeneous(
            &self.domain,
            &self.layout,
            &self.coeffs,
            p,
        ))
    }

    /// The surface point at domain point `p`.
    pub fn point(&self, p: DVec2) -> DVec3 {
        let h = self.homogeneous_f64(p);
        h.truncate() / h.w
    }

    /// Surface points at many domain points: `out[j] = self.point(ps[j])`
    /// to rounding, evaluated several points at a time (vectorised across
    /// points). This is the fastest way to evaluate positions.
    ///
    /// # Panics
    /// If `out.len() != ps.len()`.
    pub fn points_into(&self, ps: &[DVec2], out: &mut [DVec3]) {
        fast::points(&self.domain, &self.layout, &self.coeffs, ps, out)
    }

    /// Surface points at many domain points (see [`Self::points_into`]).
    pub fn points(&self, ps: &[DVec2]) -> Vec<DVec3> {
        let mut out = vec![DVec3::ZERO; ps.len()];
        self.points_into(ps, &mut out);
        out
    }

    /// The denominator `sum_i w_i B_i(l(p))`: a pole where it vanishes.
    pub fn denominator(&self, p: DVec2) -> f64 {
        self.homogeneous_f64(p).w
    }

    /// Point and exact partials in the domain coordinates `x`, `y`.
    ///
    /// The sums over the control points are compensated (Dot2, Ogita, Rump
    /// and Oishi 2005: as accurate as twice the precision, then rounded), so
    /// the normal is good where plain sums lose digits: next to a side whose
    /// boundary curve is short against its neighbours (a nearly flat edge's
    /// section), a 34-sided patch gave normals 1.9e-10 rad off with plain
    /// `f64` sums and 7e-12 with these, as with double-double throughout.
    /// About twice the cost of [`Self::jets_into`]'s sums; use that for
    /// many points.
    pub fn jet(&self, p: DVec2) -> SurfaceJet {
        let mut powers = smallvec::SmallVec::new();
        self.compensated_jet(p, 0..self.control.len(), &mut powers)
    }

    /// Points and exact first partials along side `k` (0-based, from corner
    /// `k` to `k + 1`) at the side parameters `ts`: `out[j]` is
    /// [`Self::jet`] at `domain().side_point(k, ts[j])`, summed over the
    /// control points within distance 1 of the side alone
    /// ([`MultiIndexSet::near_side`], paper eq. 21). The other terms and their
    /// first partials vanish on the side, so this is the same jet with less
    /// rounding, at `(n + 1) + (m - 2) n` terms instead of all of them
    /// (16 of 56 at m = 6, n = 3). Test: `side_jets_are_the_jets_on_the_side`.
    pub fn side_jets(&self, k: usize, ts: &[f64]) -> Vec<SurfaceJet> {
        let rows = self.indices.near_side(k % self.sides());
        let mut powers = smallvec::SmallVec::new();
        ts.iter()
            .map(|&t| {
                let p = self.domain.side_point(k, t);
                self.compensated_jet(p, rows.iter().copied(), &mut powers)
            })
            .collect()
    }

    /// The terms of [`Self::side_jets`] along side `k` at `ts`, the same for
    /// every patch of this one's shape (sides, depth and domain): tabulated
    /// once, then summed with each patch's control points by
    /// [`Self::side_jets_from`].
    pub fn side_terms(&self, k: usize, ts: &[f64]) -> SideTerms {
        let rows = self.indices.near_side(k % self.sides());
        let mut powers = smallvec::SmallVec::new();
        let mut terms = Vec::with_capacity(rows.len() * ts.len());
        for &t in ts {
            let p = self.domain.side_point(k, t);
            let (x, y) = (Dual2::var_x(p.x), Dual2::var_y(p.y));
            self.monomials.powers_into(&self.domain, x, y, &mut powers);
            terms.extend(rows.iter().map(|&r| self.monomials.term(r, &powers)));
        }
        SideTerms {
            depth: self.depth(),
            corners: self.domain.corners().to_vec(),
            side: k,
            rows,
            terms,
        }
    }

    /// [`Self::side_jets`] along the side and at the parameters `terms` was
    /// tabulated for, bit for bit (the same terms, summed in the same
    /// order), or `None` if `terms` is of another shape. Test:
    /// `side_terms_give_the_side_jets`.
    pub fn side_jets_from(&self, terms: &SideTerms) -> Option<Vec<SurfaceJet>> {
        let fits = terms.depth == self.depth() && terms.corners == self.domain.corners();
        if !fits || terms.rows.is_empty() {
            return None;
        }
        let n = terms.rows.len();
        // The rows' scaled points once for every parameter.
        let scaled = self.scaled();
        let points: smallvec::SmallVec<[DVec4; 64]> =
            terms.rows.iter().map(|&r| scaled(r)).collect();
        let mut jets = Vec::with_capacity(terms.terms.len() / n);
        // Two parameters at a time; an odd last one alone.
        for pair in terms.terms.chunks(2 * n) {
            if pair.len() == 2 * n {
                let (s, t) = pair.split_at(n);
                jets.extend(compensated_sum_pair(&points, s, t));
            } else {
                jets.push(compensated_sum(
                    points.iter().copied().zip(pair.iter().copied()),
                ));
            }
        }
        Some(jets)
    }

    /// The jet at `p` from the control points `rows` alone, each homogeneous
    /// coordinate and its partials summed with Dot2 (see [`Self::jet`]);
    /// `powers` is scratch space kept across calls.
    fn compensated_jet(
        &self,
        p: DVec2,
        rows: impl Iterator<Item = usize>,
        powers: &mut smallvec::SmallVec<[Dual2; 64]>,
    ) -> SurfaceJet {
        let (x, y) = (Dual2::var_x(p.x), Dual2::var_y(p.y));
        self.monomials.powers_into(&self.domain, x, y, powers);
        let scaled = self.scaled();
        compensated_sum(rows.map(|r| (scaled(r), self.monomials.term(r, powers))))
    }

    /// The sums of the jets in gradient form: the layout of the patch's
    /// size (shared, see [`gradient_layout`], built at a size's first
    /// jets on a thread), the coefficients made for each batch of jets,
    /// not kept (at 12 sides 2.6 times the terms').
    fn gradient_sums(&self) -> GradientSums {
        GradientSums::new(gradient_layout(&self.indices), &self.control)
    }

    /// Points and exact first partials at many domain points:
    /// `out[j] = self.jet(ps[j])` to rounding, several points at a time by
    /// the `f64` fast path, from the patch's gradient in the embedding
    /// (Euler's identity: plain monomials of degree `n - 1`, the partials
    /// from the embedding's once a point; see `fast::gradient`).
    ///
    /// # Panics
    /// If `out.len() != ps.len()`.
    pub fn jets_into(&self, ps: &[DVec2], out: &mut [SurfaceJet]) {
        let out = &mut ChunkOut::new(out, None);
        fast::jets(&self.domain, &mut self.gradient_sums(), ps, out)
    }

    /// [`Self::jets`], and the denominators `sum_i w_i B_i(l(p))` at the
    /// same points from the same sums.
    pub fn jets_and_denominators(&self, ps: &[DVec2]) -> (Vec<SurfaceJet>, Vec<f64>) {
        let mut out = vec![SurfaceJet::default(); ps.len()];
        let mut denominators = vec![0.0; ps.len()];
        let sums = &mut self.gradient_sums();
        let jets = &mut ChunkOut::new(&mut out, Some(&mut denominators));
        fast::jets(&self.domain, sums, ps, jets);
        (out, denominators)
    }

    /// [`Self::jets_and_denominators`] at the points of `sampling`, bit for
    /// bit, into `out` and `denominators` (one per point): from the
    /// sampling's power tables where it is over this patch's domain and
    /// depth, else from its points. Test:
    /// `sampled_jets_are_the_jets_bit_for_bit`.
    ///
    /// # Panics
    /// If `out` or `denominators` is not one per point.
    pub fn sampled_jets_into(
        &self,
        sampling: &JetSampling,
        out: &mut [SurfaceJet],
        denominators: Option<&mut [f64]>,
    ) {
        self.sampled_into(sampling, &mut ChunkOut::new(out, denominators))
    }

    /// The Jacobians `S_x x S_y` of [`Self::sampled_jets_into`]'s jets
    /// ([`SurfaceJet::cross`]) with their squared lengths, bit for bit,
    /// without the jets, and the denominators: what a regularity check
    /// reads. Test:
    /// `sampled_jets_are_the_jets_bit_for_bit`.
    ///
    /// # Panics
    /// If `out` or `denominators` is not one per point.
    pub fn sampled_jacobians_into(
        &self,
        sampling: &JetSampling,
        out: &mut [Jacobian],
        denominators: Option<&mut [f64]>,
    ) {
        self.sampled_into(sampling, &mut ChunkOut::new(out, denominators))
    }

    /// The kernel's samples at the points of `sampling` into `out`, one
    /// per point.
    fn sampled_into(&self, sampling: &JetSampling, out: &mut ChunkOut<'_, impl ChunkSample>) {
        assert_eq!(out.len(), sampling.points.len(), "one sample per point");
        let sums = &mut self.gradient_sums();
        if sampling.serves(&self.domain, self.depth()) {
            let (powers, monomials) = (&sampling.powers, &sampling.monomials);
            fast::tabulated_jets(sums, powers, monomials, out)
        } else {
            fast::jets(&self.domain, sums, &sampling.points, out)
        }
    }

    /// Jets at the points of `sampling`, which lie on side `k` (0-based),
    /// from the control points within distance 1 of it alone (the other
    /// terms and their first partials vanish there), by the batched kernel
    /// in the gradient form of those terms
    /// (`fast::gradient::GradientLayout::near_side`): the jets of
    /// [`Self::sampled_jets_into`] to rounding, not bit for bit, at `m n`
    /// coefficients instead of `m C(m + n - 2, n - 1)` (36 of 936 at m =
    /// 12, n = 3), and, if asked for, the denominators there from the same
    /// sums. Test: `sampled_side_jets_are_the_jets_on_the_side`.
    ///
    /// # Panics
    /// If `out` or `denominators` is not one per point.
    pub fn sampled_side_jets_into(
        &self,
        k: usize,
        sampling: &JetSampling,
        out: &mut [SurfaceJet],
        denominators: Option<&mut [f64]>,
    ) {
        let out = ChunkOut::new(out, denominators);
        self.sampled_sides_into(std::iter::once((k, sampling, out)))
    }

    /// The Jacobians `S_x x S_y` of [`Self::sampled_side_jets_into`]'s
    /// jets ([`SurfaceJet::cross`]) with their squared lengths, bit for
    /// bit, without the jets, and the denominators, for each `(side,
    /// sampling, out, denominators)` of `sides` in turn, the sums' memory
    /// reused from one side to the next.
    ///
    /// # Panics
    /// As [`Self::sampled_side_jets_into`].
    pub fn sampled_sides_jacobians_into<'a>(
        &self,
        sides: impl Iterator<
            Item = (
                usize,
                &'a JetSampling,
                &'a mut [Jacobian],
                Option<&'a mut [f64]>,
            ),
        >,
    ) {
        let sides = sides.map(|(k, sampling, out, d)| (k, sampling, ChunkOut::new(out, d)));
        self.sampled_sides_into(sides)
    }

    /// The side sums' samples at each side's sampling, in turn, one per
    /// point.
    fn sampled_sides_into<'a, 'b, T: ChunkSample + 'b>(
        &self,
        sides: impl Iterator<Item = (usize, &'a JetSampling, ChunkOut<'b, T>)>,
    ) {
        let layouts = side_gradient_layouts(&self.indices);
        let mut sums: Option<GradientSums> = None;
        for (k, sampling, mut out) in sides {
            assert_eq!(out.len(), sampling.points.len(), "one sample per point");
            let layout = layouts[k % self.sides()].clone();
            let sums = match &mut sums {
                Some(sums) => {
                    sums.reset(layout, &self.control);
                    sums
                }
                None => sums.insert(GradientSums::new(layout, &self.control)),
            };
            if sampling.serves(&self.domain, self.depth()) {
                fast::tabulated_jets(sums, &sampling.powers, &[], &mut out)
            } else {
                fast::jets(&self.domain, sums, &sampling.points, &mut out)
            }
        }
    }

    /// Points and exact first partials at many domain points (see [`Self::jets_into`]).
    pub fn jets(&self, ps: &[DVec2]) -> Vec<SurfaceJet> {
        let mut out = vec![SurfaceJet::default(); ps.len()];
        self.jets_into(ps, &mut out);
        out
    }

    /// Point with exact first and second partials.
    pub fn jet2(&self, p: DVec2) -> SurfaceJet2 {
        jet2_from_homogeneous(self.homogeneous(Jet2::var_x(p.x), Jet2::var_y(p.y)))
    }

    /// Boundary `k` (0-based: from corner k to k+1) as a rational Bezier
    /// curve of degree n with the same parameter `t`.
    pub fn boundary_curve(&self, k: usize) -> RationalBezierCurve {
        RationalBezierCurve::new(
            self.indices
                .boundary_row(k % self.sides())
                .iter()
                .map(|&r| self.control[r])
                .collect(),
        )
    }

    /// Basis values times weights, `C(n,i) w_i l(p)^i`, one per control point,
    /// so that the homogeneous point is `sum_r out[r] * [b_r, 1]`. Used to
    /// tabulate many patches that share a sampling.
    pub fn weighted_basis_into(&self, p: DVec2, out: &mut [f64]) {
        let l = self.domain.embed(p);
        let scaled = self.scaled();
        for (r, o) in out.iter_mut().enumerate().take(self.control.len()) {
            let term: f64 = self
                .monomials
                .exponents(r)
                .iter()
                .map(|&(k, e)| l[k as usize].powi(e as i32))
                .product();
            *o = term * scaled(r).w;
        }
    }
}

impl Surface for RationalSPatch {
    fn point(&self, uv: DVec2) -> DVec3 {
        RationalSPatch::point(self, uv)
    }
    fn jet(&self, uv: DVec2) -> SurfaceJet {
        RationalSPatch::jet(self, uv)
    }
    fn jet2(&self, uv: DVec2) -> SurfaceJet2 {
        RationalSPatch::jet2(self, uv)
    }
}

/// The evaluation tables of an index set, which depend on its sides and
/// depth alone.
type TermTables = (Arc<Monomials>, Arc<TermLayout>);

thread_local! {
    /// [`TermTables`] by `(sides, depth)`, for sets that share their tables.
    static TERM_TABLES: RefCell<FxHashMap<(usize, usize), TermTables>> =
        RefCell::new(FxHashMap::default());
}

/// The monomials and term layout of `indices`: built once per thread for
/// every size up to [`crate::multi_index::MAX_SHARED_LEN`] indices and
/// shared by the patches of that size, since a vertex blend builds one or
/// more patches of few sizes many times.
fn term_tables(indices: &MultiIndexSet) -> TermTables {
    kept_by_size(&TERM_TABLES, size_key(indices), kept(indices), || {
        (
            Arc::new(Monomials::new(indices)),
            Arc::new(TermLayout::new(indices)),
        )
    })
}

thread_local! {
    /// [`gradient_layout`] by `(sides, depth)`.
    static GRADIENT_LAYOUTS: RefCell<FxHashMap<(usize, usize), Arc<GradientLayout>>> =
        RefCell::new(FxHashMap::default());
}

/// The gradient form of `indices`' jets, kept per thread like [`term_tables`].
fn gradient_layout(indices: &MultiIndexSet) -> Arc<GradientLayout> {
    kept_by_size(&GRADIENT_LAYOUTS, size_key(indices), kept(indices), || {
        Arc::new(GradientLayout::new(indices))
    })
}

/// The gradient forms of the terms near each side, side by side.
type SideGradientLayouts = Arc<Vec<Arc<GradientLayout>>>;

thread_local! {
    /// [`side_gradient_layouts`] by `(sides, depth)`.
    static SIDE_GRADIENT_LAYOUTS: RefCell<FxHashMap<(usize, usize), SideGradientLayouts>> =
        RefCell::new(FxHashMap::default());
}

/// The gradient form of the terms near each side
/// ([`GradientLayout::near_side`]), kept per thread like [`term_tables`].
fn side_gradient_layouts(indices: &MultiIndexSet) -> SideGradientLayouts {
    kept_by_size(
        &SIDE_GRADIENT_LAYOUTS,
        size_key(indices),
        kept(indices),
        || {
            let layouts = (0..indices.sides())
                .map(|k| Arc::new(GradientLayout::near_side(indices, k)))
                .collect();
            Arc::new(layouts)
        },
    )
}

/// The cache key of `indices`' tables.
fn size_key(indices: &MultiIndexSet) -> (usize, usize) {
    (indices.sides(), indices.depth())
}

/// Whether `indices`' tables are kept per thread (see
/// [`crate::multi_index::MAX_SHARED_LEN`]).
fn kept(indices: &MultiIndexSet) -> bool {
    indices.len() <= crate::multi_index::MAX_SHARED_LEN
}

/// Floating-point operations per point of the `f64` position kernel
/// ([`RationalSPatch::point`], [`RationalSPatch::points_into`]), counting a
/// fused multiply-add as 2, for `m` sides and depth `n`:
///
/// ```text
/// embedding   2 (shift to the centroid) + 4m (areas sigma_j, 2 multiply-adds each)
///             + (m-2) + 2(m-1) + (m-3) (prefix, suffix and pi_0 products)
///             + (m-1) (sum) + 1 (reciprocal) + m (normalise)            = 9m - 5
/// powers      l_k^2 .. l_k^n                                            = m (n-1)
/// terms       per index i with c_i non-zero exponents:
///             (c_i - 1) products + 4 multiply-adds (8)                  = sum_i (c_i + 7)
/// projection  H.xyz / H.w                                               = 3
/// ```
///
/// For m = 6, n = 3 (56 terms: 6 with one non-zero exponent, 30 with two,
/// 20 with three): 49 + 12 + 518 + 3 = 582.
pub fn position_flops(sides: usize, depth: usize) -> usize {
    let (m, n) = (sides, depth);
    let terms: usize = MultiIndexSet::new(m, n)
        .iter()
        .map(|i| i.iter().filter(|&&e| e > 0).count() + 7)
        .sum();
    (9 * m - 5) + m * (n - 1) + terms + 3
}

/// The jet of `sum_r term_r * point_r` over `(point_r, term_r)` (the
/// control points scaled by their multinomials), each homogeneous
/// coordinate and its partials summed with Dot2. Dot2's error-free product
/// takes one fused multiply-add where the CPU has them (else the same exact
/// product, from `libm`'s `fma`), and with AVX2 the four coordinates go in
/// one register: the sums are the same bit for bit every way.
fn compensated_sum(terms: impl Iterator<Item = (DVec4, Dual2)>) -> SurfaceJet {
    #[cfg(target_arch = "x86_64")]
    if fast::has_avx2_fma() {
        // SAFETY: the CPU has AVX2 and FMA, checked just above.
        return jet_from_homogeneous(unsafe { fast::compensated_sums_avx2(terms) });
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has FMA, checked just above.
        return unsafe { compensated_sum_fma(terms) };
    }
    compensated_sum_portable(terms)
}

/// [`compensated_sum`] at two parameters, whose terms are `s` and `t`, over
/// the same `points`: with AVX-512 both in one register's halves, the same
/// sums bit for bit.
fn compensated_sum_pair(points: &[DVec4], s: &[Dual2], t: &[Dual2]) -> [SurfaceJet; 2] {
    #[cfg(target_arch = "x86_64")]
    if fast::JetKernel::detected() == fast::JetKernel::Avx512 {
        let terms = points
            .iter()
            .zip(s.iter().zip(t))
            .map(|(&c, (&s, &t))| (c, s, t));
        // SAFETY: the CPU has AVX-512F, checked just above.
        return unsafe { fast::compensated_sums_pair(terms) }.map(jet_from_homogeneous);
    }
    [s, t].map(|at| compensated_sum(points.iter().copied().zip(at.iter().copied())))
}

/// [`compensated_sum`] compiled with hardware FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn compensated_sum_fma(terms: impl Iterator<Item = (DVec4, Dual2)>) -> SurfaceJet {
    compensated_sum_portable(terms)
}

#[inline(always)]
fn compensated_sum_portable(terms: impl Iterator<Item = (DVec4, Dual2)>) -> SurfaceJet {
    // Value, d/dx, d/dy of each homogeneous coordinate.
    let mut acc = [[Dot2::<f64>::zero(); 3]; 4];
    for (point, term) in terms {
        for (sums, ck) in acc.iter_mut().zip(point.to_array()) {
            sums[0] = sums[0] + (term.v, ck);
            sums[1] = sums[1] + (term.x, ck);
            sums[2] = sums[2] + (term.y, ck);
        }
    }
    jet_from_homogeneous(acc.map(|[v, x, y]| Dual2 {
        v: v.dot(),
        x: x.dot(),
        y: y.dot(),
    }))
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use crate::testing::{random_domain, random_inside, random_patch, TestRng};
    use crate::Dual2;

    /// `compensated_sum` with hardware FMA, and with the four coordinates
    /// in one AVX2 register, is its portable form bit for bit (an exact
    /// product either way).
    #[test]
    fn compensated_sums_agree_with_and_without_hardware_fma() {
        if !std::arch::is_x86_feature_detected!("fma") {
            return;
        }
        let mut rng = TestRng::new(41);
        for (m, depth) in [(3, 3), (6, 3), (5, 4), (12, 3)] {
            let domain = random_domain(m, &mut rng);
            let patch = random_patch(domain.clone(), depth, &mut rng);
            let mut powers = smallvec::SmallVec::new();
            for _ in 0..20 {
                let p = random_inside(&domain, &mut rng);
                let (x, y) = (Dual2::var_x(p.x), Dual2::var_y(p.y));
                patch
                    .monomials
                    .powers_into(&patch.domain, x, y, &mut powers);
                let scaled = patch.scaled();
                let terms = || {
                    (0..patch.control.len()).map(|r| (scaled(r), patch.monomials.term(r, &powers)))
                };
                // SAFETY: the CPU has FMA, checked above.
                let fused = unsafe { super::compensated_sum_fma(terms()) };
                let portable = super::compensated_sum_portable(terms());
                assert_eq!(fused, portable, "m {m} n {depth}");
                if crate::fast::has_avx2_fma() {
                    // SAFETY: the CPU has AVX2 and FMA, checked just above.
                    let sums = unsafe { crate::fast::compensated_sums_avx2(terms()) };
                    let bits = |j: crate::SurfaceJet| {
                        [j.point, j.du, j.dv].map(|v| v.to_array().map(f64::to_bits))
                    };
                    let lanes = crate::surface::jet_from_homogeneous(sums);
                    assert_eq!(bits(lanes), bits(portable), "m {m} n {depth}: AVX2");
                }
            }
        }
    }
}

#[cfg(test)]
mod translation_tests {
    use crate::testing::{net_size, random_domain, random_inside, random_patch, TestRng};
    use crate::AxisRotation;
    use glam::DVec3;

    /// A translated patch is the patch moved: its points are the points
    /// plus the move (to the rounding of the coordinates), its derivatives
    /// the same, its weights and tables kept; a move to infinity is refused.
    #[test]
    fn translated_patch_is_the_patch_moved() {
        let mut rng = TestRng::new(7);
        for (m, depth) in [(3, 3), (6, 3), (5, 4), (12, 3)] {
            let domain = random_domain(m, &mut rng);
            let patch = random_patch(domain.clone(), depth, &mut rng);
            let by = DVec3::new(rng.range(-50.0, 50.0), 3.0, rng.range(-1e3, 1e3));
            let moved = patch.moved(AxisRotation::IDENTITY, by).expect("finite");
            let id = AxisRotation::IDENTITY;
            assert!(moved.is_move_of(&patch, id, by) && !patch.is_move_of(&moved, id, by));
            for (h, g) in patch.control().iter().zip(moved.control()) {
                assert_eq!(h.w, g.w);
            }
            let scale = net_size(&patch) + by.abs().max_element();
            for _ in 0..20 {
                let p = random_inside(&domain, &mut rng);
                let (a, b) = (patch.jet(p), moved.jet(p));
                let gap = (b.point - (a.point + by)).length();
                assert!(
                    gap < 1e-12 * scale,
                    "m {m}: the point moved by {gap:e} besides"
                );
                let turn = |u: DVec3, v: DVec3| (u - v).length() / u.length();
                assert!(turn(a.du, b.du) < 1e-9 && turn(a.dv, b.dv) < 1e-9, "m {m}");
            }
        }
        let domain = random_domain(4, &mut rng);
        let patch = random_patch(domain, 3, &mut rng);
        assert!(patch
            .moved(AxisRotation::IDENTITY, DVec3::splat(f64::MAX))
            .is_err());
    }

    /// A patch turned by an axis rotation has the turned points and
    /// derivatives, bit for bit, inside the domain and on its sides.
    #[test]
    fn rotated_patch_is_the_patch_turned() {
        let mut rng = TestRng::new(11);
        for (m, depth) in [(3, 3), (6, 3), (5, 4)] {
            let domain = random_domain(m, &mut rng);
            let patch = random_patch(domain.clone(), depth, &mut rng);
            for rotation in AxisRotation::all() {
                let turned = patch.moved(rotation, DVec3::ZERO).expect("finite");
                assert!(turned.is_move_of(&patch, rotation, DVec3::ZERO));
                for _ in 0..10 {
                    let p = random_inside(&domain, &mut rng);
                    let (a, b) = (patch.jet(p), turned.jet(p));
                    assert_eq!(b.point, rotation.apply(a.point), "m {m} {rotation:?}");
                    assert_eq!(b.du, rotation.apply(a.du), "m {m} {rotation:?}");
                    assert_eq!(b.dv, rotation.apply(a.dv), "m {m} {rotation:?}");
                }
            }
        }
    }
}
