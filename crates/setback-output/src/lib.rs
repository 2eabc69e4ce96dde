//! Meshes, mesh files and pictures of blended surfaces.

pub mod mesh;
pub mod shapes;

pub use mesh::{EdgeUse, ManifoldReport, Mesh, MeshError, MeshGroup, PatchKind};
