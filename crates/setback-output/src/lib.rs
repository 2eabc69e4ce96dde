//! Meshes, mesh files and pictures of blended surfaces.

pub mod mesh;

pub use mesh::{Mesh, MeshGroup, PatchKind};
