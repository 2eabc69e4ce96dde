//! Meshes, mesh files and pictures of blended surfaces.

pub mod mesh;
pub mod obj;
pub mod ply;
pub mod shapes;
pub mod stl;

pub use mesh::{EdgeUse, ManifoldReport, Mesh, MeshError, MeshGroup, PatchKind};
pub use obj::write_obj;
pub use ply::{write_ply, PlyEncoding};
pub use stl::write_stl;
