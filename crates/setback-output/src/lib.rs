//! Meshes, mesh files and pictures of blended surfaces.
//!
//! A [`Mesh`] is an indexed triangle mesh with exact vertex normals and one
//! [`MeshGroup`] per patch (face, edge blend or vertex blend). This crate
//! checks meshes ([`Mesh::validate`], [`Mesh::manifold_report`]), writes them
//! as STL, OBJ, PLY, glTF and GLB, and draws them without a GPU ([`render()`]),
//! with reflection lines ([`ZebraOptions`]) and contact sheets ([`sheet()`]).
//!
//! ```
//! use setback_output::{render, shapes, write_mesh, OutputFormat, RenderOptions, ZebraOptions};
//! use std::path::Path;
//!
//! let mesh = shapes::sphere(8); // a stand-in for a blended solid
//! assert!(mesh.manifold_report().is_closed_manifold());
//! assert_eq!(mesh.euler_characteristic(), 2);
//!
//! // Any mesh format, chosen by file name.
//! let format = OutputFormat::from_path(Path::new("sphere.glb"))?;
//! let mut glb = Vec::new();
//! write_mesh(&mesh, format, &mut glb)?;
//! assert_eq!(&glb[..4], b"glTF");
//!
//! // A small reflection-line picture, as PNG bytes.
//! let options = RenderOptions {
//!     width: 200,
//!     height: 160,
//!     zebra: Some(ZebraOptions::default()),
//!     ..RenderOptions::default()
//! };
//! let picture = render(&mesh, &options);
//! let mut png = Vec::new();
//! picture.write_png(&mut png)?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod blend_mesh; // meshes of vertex blends
pub mod colour; // one colour per patch kind
pub mod exact_mesh; // meshes of exact-geometry documents
pub mod gltf; // glTF 2.0 and GLB files
pub mod image; // RGB8 pictures and PNG
pub mod mesh; // triangle meshes grouped by patch, and their checks
pub mod obj; // Wavefront OBJ files
pub mod planar; // triangulating trimmed planar regions
pub mod ply; // Stanford PLY files
pub mod read; // reading back the mesh files written here
pub mod render; // software rendering without a GPU
pub mod shapes; // small closed meshes for examples and tests
pub mod sheet; // captions and contact sheets
pub mod solid_mesh; // watertight meshes of whole rounded solids
pub mod stl; // binary STL files

pub use blend_mesh::{control_net_lines, mesh_vertex_blend, MeshOptions};
pub use colour::kind_colour;
pub use exact_mesh::{
    exact_control_net_lines, mesh_document, mesh_exact, mesh_plane_boundaries, BoundaryError,
};
pub use gltf::{write_glb, write_gltf};
pub use image::Image;
pub use mesh::{EdgeUse, ManifoldReport, Mesh, MeshError, MeshGroup, PatchKind};
pub use obj::write_obj;
pub use planar::{triangulate_region, PlanarError, PlanarRegion};
pub use ply::{write_ply, PlyEncoding};
pub use read::{read_gltf, read_ply, ReadMeshError};
pub use render::{render, RenderOptions, ZebraOptions};
pub use sheet::{caption, sheet};
pub use solid_mesh::{
    mesh_rounded_solid, mesh_rounded_solid_with_progress, SolidMeshError, SolidMeshOptions,
    SolidMeshResolution,
};
pub use stl::write_stl;

use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The kinds of file the `setback` tools write, recognised by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutputFormat {
    /// Exact geometry as JSON (`.json`); written elsewhere, not by [`write_mesh`].
    Json,
    /// Binary glTF (`.glb`).
    Glb,
    /// glTF JSON with an embedded buffer (`.gltf`).
    Gltf,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// Binary STL (`.stl`).
    Stl,
    /// Binary little-endian PLY (`.ply`).
    Ply,
    /// A picture (`.png`), rendered with [`RenderOptions::default`].
    Png,
    /// Exact B-rep as STEP (`.step`, `.stp`); written elsewhere, not by [`write_mesh`].
    Step,
}

/// A path whose extension names no [`OutputFormat`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cannot tell the output format of {}: use .json, .glb, .gltf, .obj, .stl, .ply, .png or .step", .path.display())]
pub struct UnknownFormat {
    /// The path as given.
    pub path: PathBuf,
}

impl OutputFormat {
    /// Every format, in declaration order.
    pub const ALL: [OutputFormat; 8] = [
        OutputFormat::Json,
        OutputFormat::Glb,
        OutputFormat::Gltf,
        OutputFormat::Obj,
        OutputFormat::Stl,
        OutputFormat::Ply,
        OutputFormat::Png,
        OutputFormat::Step,
    ];

    /// The format named by the extension of `path`, in any letter case.
    pub fn from_path(path: &Path) -> Result<OutputFormat, UnknownFormat> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        OutputFormat::ALL
            .into_iter()
            .find(|f| {
                f.extension().eq_ignore_ascii_case(extension)
                    || (*f == OutputFormat::Step && extension.eq_ignore_ascii_case("stp"))
            })
            .ok_or_else(|| UnknownFormat {
                path: path.to_owned(),
            })
    }

    /// The usual file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            OutputFormat::Json => "json",
            OutputFormat::Glb => "glb",
            OutputFormat::Gltf => "gltf",
            OutputFormat::Obj => "obj",
            OutputFormat::Stl => "stl",
            OutputFormat::Ply => "ply",
            OutputFormat::Png => "png",
            OutputFormat::Step => "step",
        }
    }
}

/// Writes `mesh` in `format`: a mesh file, or for [`OutputFormat::Png`] a
/// picture rendered with the default options.
///
/// [`OutputFormat::Json`] holds exact geometry, which a mesh does not have: it
/// is an [`io::ErrorKind::Unsupported`] error. An invalid mesh is an
/// [`io::ErrorKind::InvalidInput`] error.
pub fn write_mesh(mesh: &Mesh, format: OutputFormat, w: impl Write) -> io::Result<()> {
    match format {
        OutputFormat::Json => Err(io::Error::new(
            io::ErrorKind::Unsupported,
            "JSON output holds exact geometry, not a mesh",
        )),
        OutputFormat::Step => Err(io::Error::new(
            io::ErrorKind::Unsupported,
            "STEP output holds exact geometry, not a mesh",
        )),
        OutputFormat::Glb => write_glb(mesh, w),
        OutputFormat::Gltf => write_gltf(mesh, w),
        OutputFormat::Obj => write_obj(mesh, w),
        OutputFormat::Stl => write_stl(mesh, w),
        OutputFormat::Ply => write_ply(mesh, PlyEncoding::BinaryLittleEndian, w),
        OutputFormat::Png => render(mesh, &RenderOptions::default()).write_png(w),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        for f in OutputFormat::ALL {
            let name = format!("out/blend.{}", f.extension().to_uppercase());
            assert_eq!(OutputFormat::from_path(Path::new(&name)), Ok(f));
        }
        assert_eq!(
            OutputFormat::from_path(Path::new("blend.STP")),
            Ok(OutputFormat::Step)
        );
        let err = OutputFormat::from_path(Path::new("blend.iges")).unwrap_err();
        assert!(err.to_string().contains("blend.iges"));
        assert!(OutputFormat::from_path(Path::new("noext")).is_err());
    }

    #[test]
    fn write_mesh_dispatches() {
        let mesh = shapes::tetrahedron();
        let mut out = Vec::new();
        write_mesh(&mesh, OutputFormat::Stl, &mut out).unwrap();
        assert_eq!(out.len(), 84 + 4 * 50);
        out.clear();
        write_mesh(&mesh, OutputFormat::Obj, &mut out).unwrap();
        assert!(out.starts_with(b"# setback"));
        out.clear();
        write_mesh(&mesh, OutputFormat::Ply, &mut out).unwrap();
        assert!(out.starts_with(b"ply\nformat binary_little_endian"));
        out.clear();
        write_mesh(&mesh, OutputFormat::Png, &mut out).unwrap();
        assert!(out.starts_with(b"\x89PNG"));
        for exact in [OutputFormat::Json, OutputFormat::Step] {
            let err = write_mesh(&mesh, exact, Vec::new()).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::Unsupported);
        }
    }

    #[test]
    fn empty_mesh_in_every_format() {
        for f in OutputFormat::ALL
            .into_iter()
            .filter(|&f| f != OutputFormat::Json && f != OutputFormat::Step)
        {
            let mut out = Vec::new();
            write_mesh(&Mesh::default(), f, &mut out).unwrap();
            assert!(!out.is_empty(), "{f:?}");
        }
    }
}

/// The README's library examples, compiled and run as doc tests.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeExamples;
