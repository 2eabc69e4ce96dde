//! The control net of the vertex blend, built by the paper's five rules
//! (sections 5-7, eq. 26-34) over one [`NetBuilder`], every point by
//! exactly one rule, in this order:
//!
//! 1. **Corners**: the ends of the edge blends' sections at the setbacks
//!    and, for two-sided faces, the crossing of the two contact lines.
//! 2. **Edge sides** (eq. 26-28): the boundary row is the degree-elevated
//!    section arc; every point within distance 1 of the side is the
//!    blossom of the cubic triangular patch whose first two rows are that
//!    row and the edge blend's second row, on the triangle `(p_s, p_{s+1},
//!    o_s)` with `o_s` where the lines `p_{s-1} p_s` and `p_{s+1} p_{s+2}`
//!    cross (the Loop-DeRose C1 condition). Then the spring reach
//!    ([`crate::tangents::reach_spring_curves`]) replaces some of them.
//! 3. **Face sides** (Theorem 1, eq. 29-33): the points of `B_s` not fixed
//!    by the edge sides take eq. 32 (or the recipe's
//!    [`FaceSideRule`]) and are projected onto the face plane (onto the
//!    contact line for the inner boundary points of a two-sided face).
//! 4. **Free points** (no `B_s`): the fullness rule, eq. 34 for `m = 6`.
//! 5. **The rest**: eq. 32-33.

use crate::config::{EdgeFrame, FaceFrame, VertexConfig};
use crate::edge::EdgeBlend;
use crate::plan::{FacePart, Side, SidePlan};
use crate::recipe::FaceSideRule;
use glam::{DVec2, DVec3, DVec4};
use setback_spatch::{
    affine, homogeneous, ControlNet, DomainPolygon, MultiIndexSet, RationalSPatch, SPatchError,
};

/// Which rule set a control point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// A corner of the net.
    Corner,
    /// Boundary row of an edge side (degree elevation, eq. 26).
    EdgeBoundary(usize),
    /// Loop-DeRose C1 condition of an edge side (eq. 28).
    EdgeC1(usize),
    /// An edge side's C1 point moved along its edge to lengthen the spring
    /// curve of face side `s` (the spring reach, [`crate::tangents`]).
    SpringTangent(usize),
    /// Face side: eq. 32 projected onto the face plane.
    FacePlane(usize),
    /// Two-sided face: eq. 32 projected onto a contact line.
    ContactLine(usize),
    /// Free point: the fullness rule (eq. 34).
    Fullness,
    /// Everything else: eq. 32-33.
    Centroid,
    /// Moved by fairing ([`crate::fair`]) from where its first rule put it.
    Fairing,
}

/// What the rules read: the vertex, its sides and its edge blends.
pub(crate) struct NetInput<'a> {
    pub config: &'a VertexConfig,
    pub edge_frames: &'a [EdgeFrame],
    pub face_frames: &'a [FaceFrame],
    pub plan: &'a SidePlan,
    pub domain: &'a DomainPolygon,
    pub edge_blends: &'a [EdgeBlend],
    pub effective_mu: &'a [f64],
}

/// A control net being built, with the rule that set each point.
///
/// [`Self::set`] keeps the first rule's point and records how far a later
/// rule's disagrees ([`Self::mismatch`]); [`Self::replace`] is the one way
/// to move a point already set, and records the rule that moved it.
pub(crate) struct NetBuilder {
    set: MultiIndexSet,
    net: ControlNet,
    rules: Vec<Option<Rule>>,
    mismatch: f64,
}

impl NetBuilder {
    pub fn new(m: usize) -> Self {
        let set = MultiIndexSet::new(m, 3);
        let count = set.len();
        NetBuilder {
            set,
            net: ControlNet::new(m, 3),
            rules: vec![None; count],
            mismatch: 0.0,
        }
    }

    /// A builder holding the finished (depth-3) net of `patch`, every point
    /// with its rule from `rules`, for a later stage that moves points by
    /// [`Self::replace`].
    pub fn from_patch(patch: &RationalSPatch, rules: &[Rule]) -> Self {
        debug_assert_eq!(patch.depth(), 3, "blend nets are cubic");
        let mut b = NetBuilder::new(patch.sides());
        for (r, (&h, &rule)) in patch.control().iter().zip(rules).enumerate() {
            b.set(r, h, rule);
        }
        b
    }

    /// Sides of the domain.
    pub fn sides(&self) -> usize {
        self.set.sides()
    }

    /// The rank of a depth-3 multi-index given as `(corner, units)` parts
    /// (corners mod m, repeated corners adding up), [`cubic_rank`].
    pub fn rank(&self, parts: &[(usize, usize)]) -> usize {
        let m = self.set.sides();
        let mut corners = [0; 3];
        let mut len = 0;
        for &(k, units) in parts {
            for _ in 0..units {
                assert!(len < 3, "depth-3 index");
                corners[len] = k % m;
                len += 1;
            }
        }
        assert_eq!(len, 3, "depth-3 index");
        cubic_rank(m, corners)
    }

    /// Sets point `r` by `rule`, unless a rule set it already: then the
    /// first point stays and the disagreement is recorded.
    pub fn set(&mut self, r: usize, h: DVec4, rule: Rule) {
        match self.net.get(r) {
            Some(old) => {
                let (p, w) = affine(old);
                let (q, u) = affine(h);
                self.mismatch = self.mismatch.max((p - q).length()).max((w - u).abs());
            }
            None => {
                self.net.set(r, h);
                self.rules[r] = Some(rule);
            }
        }
    }

    /// Moves point `r`, already set, to `h`, and records `rule` as its rule.
    pub fn replace(&mut self, r: usize, h: DVec4, rule: Rule) {
        debug_assert!(self.net.is_set(r), "replace a point that is set");
        self.net.set(r, h);
        self.rules[r] = Some(rule);
    }

    /// Records how far a point a rule would put on a plane is off it.
    fn record_mismatch(&mut self, distance: f64) {
        self.mismatch = self.mismatch.max(distance);
    }

    /// Point `r`, set before.
    pub fn get(&self, r: usize) -> DVec4 {
        self.net.get(r).expect("set before use")
    }

    /// The finished net: the patch on `domain`, the rule of every point,
    /// and the largest disagreement of a later rule with an earlier one.
    pub fn finish(
        self,
        domain: DomainPolygon,
    ) -> Result<(RationalSPatch, Vec<Rule>, f64), SPatchError> {
        let rules = self
            .rules
            .iter()
            .map(|r| r.expect("every point set"))
            .collect();
        Ok((self.net.build(domain)?, rules, self.mismatch))
    }
}

/// Rule 1: the corners.
pub(crate) fn set_corners(b: &mut NetBuilder, input: &NetInput) {
    for (c, side) in input.plan.sides.iter().enumerate() {
        let corner = match *side {
            Side::Edge(k) => input.edge_blends[k].control[2][0],
            Side::Face {
                face,
                part: FacePart::Whole | FacePart::ToCrossing,
            } => input.edge_blends[face].control[0][0],
            Side::Face {
                face,
                part: FacePart::FromCrossing,
            } => homogeneous(
                input.face_frames[face]
                    .crossing
                    .expect("two-sided faces are reflex, so their contact lines cross"),
                1.0,
            ),
        };
        b.set(b.rank(&[(c, 3)]), corner, Rule::Corner);
    }
}

/// Rule 2: every edge side's boundary row by degree elevation (eq. 26),
/// then the C1 rule (eq. 28).
pub(crate) fn set_edge_sides(b: &mut NetBuilder, input: &NetInput) {
    let m = input.plan.len();
    let domain = input.domain;
    for (s, side) in input.plan.sides.iter().enumerate() {
        let Side::Edge(k) = *side else { continue };
        let e = &input.edge_blends[k];
        let (r0, r1) = (e.row(0), e.row(1));
        b.set(b.rank(&[(s, 3)]), r0[2], Rule::EdgeBoundary(s));
        b.set(
            b.rank(&[(s, 2), (s + 1, 1)]),
            (r0[2] + r0[1] * 2.0) / 3.0,
            Rule::EdgeBoundary(s),
        );
        b.set(
            b.rank(&[(s, 1), (s + 1, 2)]),
            (r0[0] + r0[1] * 2.0) / 3.0,
            Rule::EdgeBoundary(s),
        );
        b.set(b.rank(&[(s + 1, 3)]), r0[0], Rule::EdgeBoundary(s));
        let o = line_crossing(
            domain.corner(s + m - 1),
            domain.corner(s),
            domain.corner(s + 1),
            domain.corner(s + 2),
        );
        let (ps, ps1) = (domain.corner(s), domain.corner(s + 1));
        // i0 = a e_s + b e_{s+1} with its second-row point R(i0).
        for (a, row1) in [(2, r1[2]), (1, r1[1]), (0, r1[0])] {
            let i0 = [(s, a), (s + 1, 2 - a)];
            let at_s = b.get(b.rank(&[i0[0], i0[1], (s, 1)]));
            let at_s1 = b.get(b.rank(&[i0[0], i0[1], (s + 1, 1)]));
            for j in (0..m).filter(|&j| j != s && j != (s + 1) % m) {
                let (u, vv, w) = barycentric(domain.corner(j), ps, ps1, o);
                let h = at_s * u + at_s1 * vv + row1 * w;
                b.set(b.rank(&[i0[0], i0[1], (j, 1)]), h, Rule::EdgeC1(s));
            }
        }
    }
}

/// The points rules 3 to 5 aim at: the net's corners and the patch centre.
pub(crate) struct Targets {
    corners: Vec<DVec3>,
    /// The patch centre the free points hold (eq. 34).
    full: DVec3,
}

impl Targets {
    pub fn new(b: &NetBuilder, config: &VertexConfig) -> Self {
        let m = b.sides();
        let corners = (0..m).map(|c| affine(b.get(b.rank(&[(c, 3)]))).0).collect();
        let nbar = config
            .faces
            .iter()
            .map(|f| f.normal.normalize())
            .sum::<DVec3>()
            .normalize_or_zero();
        Targets {
            corners,
            full: config.vertex + nbar * config.fullness,
        }
    }

    fn corner(&self, c: usize) -> DVec3 {
        self.corners[c % self.corners.len()]
    }

    /// Eq. 32 with every corner weight 1 (contact points and crossings).
    fn centroid(&self, index: &[u8]) -> DVec3 {
        index
            .iter()
            .zip(&self.corners)
            .map(|(&e, &p)| p * (e as f64 / 3.0))
            .sum()
    }

    /// Eq. 32 with every corner but side `s`'s two ends replaced by the
    /// centre ([`FaceSideRule::TowardCentre`]). The points this changes have
    /// one unit at a corner at least two sides away: the others are the
    /// edge sides'.
    fn toward_centre(&self, index: &[u8], s: usize) -> DVec3 {
        let m = self.corners.len();
        index
            .iter()
            .enumerate()
            .map(|(j, &e)| {
                let end = j == s || j == (s + 1) % m;
                (if end { self.corners[j] } else { self.full }) * (e as f64 / 3.0)
            })
            .sum()
    }
}

/// Rule 3: the rest of every face side's `B_s` onto its plane (Theorem 1).
pub(crate) fn set_face_sides(
    b: &mut NetBuilder,
    input: &NetInput,
    targets: &Targets,
    rule: FaceSideRule,
) {
    let config = input.config;
    let (me, v) = (config.edges.len(), config.vertex);
    let set = MultiIndexSet::new(input.plan.len(), 3);
    for (s, side) in input.plan.sides.iter().enumerate() {
        let Side::Face { face, part } = *side else {
            continue;
        };
        let normal = config.faces[face].normal.normalize();
        let on_plane = |p: DVec3| p - normal * (p - v).dot(normal);
        // The contact line this side runs along, if it is straight.
        let line = match part {
            FacePart::Whole => None,
            FacePart::ToCrossing => Some((targets.corner(s), input.edge_frames[face].t)),
            FacePart::FromCrossing => {
                Some((targets.corner(s + 1), input.edge_frames[(face + 1) % me].t))
            }
        };
        for r in set.near_side(s) {
            let index = set.get(r);
            if let Some(old) = b.net.get(r) {
                // Fixed by an edge side: it must already lie on the plane.
                let p = affine(old).0;
                b.record_mismatch((p - v).dot(normal).abs());
                continue;
            }
            let on_boundary = set.distance_to_side(index, s) == 0;
            let p = match rule {
                FaceSideRule::TowardCentre if !on_boundary => targets.toward_centre(index, s),
                _ => targets.centroid(index),
            };
            match line {
                Some((origin, dir)) if on_boundary => {
                    let q = origin + dir * (p - origin).dot(dir);
                    b.set(r, homogeneous(q, 1.0), Rule::ContactLine(s));
                }
                _ => b.set(r, homogeneous(on_plane(p), 1.0), Rule::FacePlane(s)),
            }
        }
    }
}

/// Rule 4: the free points, the fullness rule (eq. 34); then rule 5,
/// everything else, eq. 32-33 (corner weights are 1).
pub(crate) fn set_free_points_and_rest(b: &mut NetBuilder, targets: &Targets) {
    let set = MultiIndexSet::new(b.sides(), 3);
    for r in set.free() {
        b.set(r, homogeneous(targets.full, 1.0), Rule::Fullness);
    }
    for r in 0..set.len() {
        if !b.net.is_set(r) {
            b.set(
                r,
                homogeneous(targets.centroid(set.get(r)), 1.0),
                Rule::Centroid,
            );
        }
    }
}

/// Where line `a0 a1` crosses line `b0 b1`.
fn line_crossing(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> DVec2 {
    let (da, db) = (a1 - a0, b1 - b0);
    let t = (b0 - a0).perp_dot(db) / da.perp_dot(db);
    a0 + da * t
}

/// Barycentric coordinates of `p` with respect to triangle `(a, b, c)` (eq. 24-25).
fn barycentric(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> (f64, f64, f64) {
    let area = (b - a).perp_dot(c - a);
    let u = (b - p).perp_dot(c - p) / area;
    let v = (c - p).perp_dot(a - p) / area;
    (u, v, 1.0 - u - v)
}

/// The rank among the depth-3 multi-indices over `m` corners of
/// `e_a + e_b + e_c`: [`MultiIndexSet`]'s order (larger at the first
/// differing part first) is that of the sorted corners `a <= b <= c` as
/// words, so the indices before it are those from a smaller first corner,
/// `T3(m) - T3(m - a)`, from `a` and a smaller second, `T2(m - a) - T2(m -
/// b)`, and from `a`, `b` and a smaller third, `c - b` (`T2`, `T3` the
/// triangular and tetrahedral numbers). Test: `cubic_ranks_are_the_ranks`.
fn cubic_rank(m: usize, corners: [usize; 3]) -> usize {
    let [mut a, mut b, mut c] = corners;
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    if b > c {
        std::mem::swap(&mut b, &mut c);
    }
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    let t2 = |k: usize| k * (k + 1) / 2;
    let t3 = |k: usize| k * (k + 1) * (k + 2) / 6;
    t3(m) - t3(m - a) + t2(m - a) - t2(m - b) + (c - b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_ranks_are_the_ranks() {
        for m in [3, 4, 6, 7, 12, 25] {
            let set = MultiIndexSet::new(m, 3);
            let b = NetBuilder::new(m);
            for (a, bb, c) in
                (0..m).flat_map(|a| (0..m).flat_map(move |b| (0..m).map(move |c| (a, b, c))))
            {
                let expected = set.rank_of(&[(a, 1), (bb, 1), (c, 1)]);
                assert_eq!(
                    Some(cubic_rank(m, [a, bb, c])),
                    expected,
                    "m {m}: {a} {bb} {c}"
                );
            }
            // Parts as the rules give them: units, and corners past m.
            for k in 0..2 * m {
                assert_eq!(Some(b.rank(&[(k, 3)])), set.rank_of(&[(k, 3)]));
                let parts = [(k, 2), (k + 1, 1)];
                assert_eq!(Some(b.rank(&parts)), set.rank_of(&parts));
                let parts = [(k + m - 1, 1), (k, 1), (k + 1, 1)];
                assert_eq!(Some(b.rank(&parts)), set.rank_of(&parts));
            }
        }
    }
}
