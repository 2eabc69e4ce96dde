//! Polyhedral solids for `setback`: reading OBJ, OFF and STL files into a
//! [`PolygonSoup`], and turning a soup into a validated boundary model, a
//! [`Solid`], whose faces, edges and vertex stars the rounding stages use.
//!
//! ```
//! use setback_solid::{read_bytes, shapes, Format, Solid};
//!
//! // A box written as binary STL (12 triangles) and read back...
//! let stl = shapes::cuboid(glam::DVec3::ZERO, glam::DVec3::new(2.0, 1.0, 1.0)).to_stl_binary();
//! let soup = read_bytes(&stl, Format::Stl)?;
//! assert_eq!((soup.vertices.len(), soup.polygons.len()), (8, 12));
//!
//! // ...is a solid of 6 faces again: coplanar triangles merge.
//! let solid = Solid::from_soup(&soup)?;
//! assert_eq!((solid.vertices().len(), solid.edges().len(), solid.faces().len()), (8, 12, 6));
//! assert!(solid.edges().iter().all(|e| e.convex));
//! assert_eq!(solid.euler_characteristic(), 2);
//! assert!((solid.volume() - 2.0).abs() < 1e-12);
//!
//! // Around every corner: three edges, three right-angled faces.
//! let star = solid.vertex_star(0);
//! assert_eq!(star.edges.len(), 3);
//! assert!(star.faces.iter().all(|f| (f.corner_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12));
//!
//! // An L-bracket has a concave edge.
//! let bracket = Solid::from_soup(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0))?;
//! assert_eq!(bracket.edges().iter().filter(|e| !e.convex).count(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modules, one concept each:
//! - [`soup`] has [`PolygonSoup`], what readers return and generators make;
//!   [`polyhedra`] makes the classic convex polyhedra and [`real_like`]
//!   writes a soup as files from elsewhere hold it (turned, far from the
//!   origin, float32 or a few digits);
//! - [`read`] has [`read_path`], [`read_bytes`], [`Format`] and [`ReadError`];
//!   the formats are in [`obj`], [`off`] and [`stl`], each with its writer;
//! - [`build`] has [`Solid::from_soup`] with [`BuildOptions`], [`SolidError`]
//!   and [`BuildWarning`];
//! - [`source`] has [`SourceMap`]: where a soup's vertices and polygons are
//!   in their file, for errors in the file's own numbering and lines;
//! - [`solid`] has [`Solid`] and its [`Face`]s, [`Edge`]s, [`VertexRing`]s
//!   and [`VertexStar`]s;
//! - [`tolerance`] has [`InputTolerance`], what "the same point" and "on
//!   the plane" mean for input, and [`heal`] moves vertices onto exact
//!   face planes ([`Healing`]);
//! - [`shapes`] has the test solids;
//! - [`bbox`] has [`BoundingBox`].

#![warn(missing_docs)]

pub mod bbox;
pub mod build;
mod cells;
mod halfedge;
pub mod heal;
mod hull;
mod merge;
pub mod obj;
pub mod off;
mod polygon;
pub mod polyhedra;
pub mod read;
pub mod real_like;
pub mod round;
pub mod round_params;
pub mod shapes;
mod shells;
pub mod solid;
pub mod soup;
pub mod source;
pub mod stl;
mod text;
pub mod tolerance;
mod weld;

pub use bbox::BoundingBox;
pub use build::{BuildOptions, BuildWarning, ModelChange, SolidError};
pub use heal::Healing;
pub use read::{read_bytes, read_bytes_mapped, read_path, read_path_mapped, Format, ReadError};
pub use round::{
    round, round_with_progress, BoundaryPiece, MovedCopy, Progress, RoundError, RoundNote,
    RoundOptions, RoundedEdge, RoundedSolid, RoundedVertex, Setback,
};
pub use round_params::{Params, ParamsError};
pub use solid::{Edge, Face, Solid, StarEdge, StarFace, VertexRing, VertexStar};
pub use soup::PolygonSoup;
pub use source::{Element, ElementLine, LocatedError, SolidElement, SourceMap};
pub use tolerance::InputTolerance;
