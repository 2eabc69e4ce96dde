//! Rational S-patches (multi-sided Bezier surfaces, Loop & DeRose 1989) and
//! the rational Bezier curves and patches they meet, with exact derivatives.
//!
//! * [`RationalSPatch`] over a [`DomainPolygon`] (paper eq. 1-6): point,
//!   exact first and second partials for any [`Scalar`], batched `f64`
//!   fast paths ([`RationalSPatch::points_into`], [`RationalSPatch::jets_into`]).
//! * [`RationalTriangularPatch`], [`RationalTensorPatch`], [`RationalBezierCurve`],
//!   and the exact conversions of 3- and 4-sided S-patches to them
//!   ([`convert`]: paper section 2), and of any S-patch to m rational
//!   tensor-product pieces of bidegree `(n (m - 2), n (m - 2))` ([`tensor_pieces`]).
//! * [`mod@tessellate`]: ring samplings of the domain with exact shared seams,
//!   one patch at a time or many at once through a [`BasisTable`] (one matrix product).
//! * [`naive`]: the textbook term-by-term evaluator, the baseline of the benchmarks.
//!
//! ```
//! use setback_spatch::{DomainPolygon, RationalSPatch, MultiIndexSet};
//! use glam::{DVec2, DVec3, DVec4};
//!
//! // A flat hexagonal patch of depth 2 whose control points are the
//! // domain's own linear image: linear precision makes it the plane z = 0.
//! let domain = DomainPolygon::regular(6).unwrap();
//! let set = MultiIndexSet::new(6, 2);
//! let control: Vec<DVec4> = set
//!     .iter()
//!     .map(|i| {
//!         let p: DVec2 = i.iter().enumerate().map(|(k, &e)| domain.corner(k) * e as f64 / 2.0).sum();
//!         DVec4::new(p.x, p.y, 0.0, 1.0)
//!     })
//!     .collect();
//! let patch = RationalSPatch::new(domain, 2, control).unwrap();
//! let q = DVec2::new(0.3, -0.2);
//! assert!((patch.point(q) - DVec3::new(0.3, -0.2, 0.0)).length() < 1e-14);
//! assert!((patch.jet(q).normal() - DVec3::Z).length() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod axis_rotation; // the 24 rotations that map the axes onto the axes, exact
pub mod basis; // the S-patch basis functions without weights
pub mod convert; // exact conversions of 3- and 4-sided S-patches (paper section 2)
pub mod curve; // rational Bezier curves in homogeneous form
pub mod domain; // the domain polygon and its embedding into the simplex
mod fast; // the f64 fast path of S-patch evaluation
pub mod jet; // numbers that carry exact derivatives
pub mod multi_index; // multi-indices |i| = n, the labels of control points
pub mod naive; // the textbook evaluator, the baseline of the benchmarks
pub mod rect; // rational tensor-product Bezier patches
pub mod refine; // refining a tessellation to a chordal tolerance
pub mod spatch; // rational regular S-patches (paper eq. 1-6)
pub mod surface; // what every surface tells: point and exact partials
pub mod tensor_pieces; // an S-patch as m exact rational tensor-product pieces
pub mod tessellate; // triangulating S-patches with exact shared seams
#[cfg(test)]
mod testing; // test support: complex step, random nets and points
pub mod triangle; // rational triangular Bezier patches

pub use axis_rotation::AxisRotation;
pub use basis::SPatchBasis;
pub use curve::{affine, homogeneous, project_derivative, translate, RationalBezierCurve};
pub use domain::{DomainError, DomainPolygon};
pub use glam;
pub use jet::{Dual2, Jet2, Scalar};
pub use multi_index::{binomial, multinomial, MultiIndexSet};
pub use naive::NaiveSPatch;
pub use rect::{ColumnJets, LineJets, RationalTensorPatch};
pub use refine::{RefineOptions, Refinement};
pub use spatch::{position_flops, ControlNet, JetSampling, RationalSPatch, SPatchError, SideTerms};
pub use surface::{Jacobian, PatchError, Surface, SurfaceJet, SurfaceJet2};
pub use tensor_pieces::{piece_degree, TensorPiece};
pub use tessellate::{tessellate, tessellate_with, BasisTable, DomainSampling, PatchTessellation};
pub use triangle::RationalTriangularPatch;
