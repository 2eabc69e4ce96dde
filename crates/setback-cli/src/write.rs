//! Output files: formats by extension, meshes and pictures of blends, and
//! writing bytes with errors that name the file.

use crate::failure::{Exit, Failure};
use crate::picture::{draw, Look};
use setback_blend::SetbackVertexBlend;
use setback_output::{mesh_vertex_blend, write_mesh, Mesh, MeshOptions, OutputFormat};
use std::path::{Path, PathBuf};

/// An output file and its format.
#[derive(Clone, Debug)]
pub struct Target {
    /// Where.
    pub path: PathBuf,
    /// What, by extension.
    pub format: OutputFormat,
}

/// The formats of `paths`, checked before anything is computed.
pub fn targets(paths: &[PathBuf]) -> Result<Vec<Target>, Failure> {
    paths
        .iter()
        .map(|path| {
            OutputFormat::from_path(path)
                .map(|format| Target {
                    path: path.clone(),
                    format,
                })
                .map_err(Failure::input)
        })
        .collect()
}

/// Fails (exit 4) unless every target's folder exists, so that a long
/// computation does not end in a typo.
pub fn folders_exist(targets: &[Target]) -> Result<(), Failure> {
    for t in targets {
        match t.path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
                return Err(Failure::new(
                    Exit::WriteFailed,
                    format!(
                        "cannot write {}: no folder {}",
                        t.path.display(),
                        dir.display()
                    ),
                ))
            }
            _ => {}
        }
    }
    Ok(())
}

/// A PNG path, or a usage error.
pub fn png_target(path: &Path) -> Result<(), Failure> {
    match OutputFormat::from_path(path) {
        Ok(OutputFormat::Png) => Ok(()),
        _ => Err(Failure::input(format!(
            "{}: the picture must be a .png file",
            path.display()
        ))),
    }
}

/// The mesh options for `segments` per S-patch side.
pub fn mesh_options(segments: u32) -> MeshOptions {
    let segments = segments as usize;
    MeshOptions {
        segments,
        along: (segments / 2).max(2),
        ..MeshOptions::default()
    }
}

/// The conforming mesh of a blend.
pub fn blend_mesh(name: &str, blend: &SetbackVertexBlend, segments: u32) -> Result<Mesh, Failure> {
    mesh_vertex_blend(blend, &mesh_options(segments)).map_err(|e| {
        Failure::new(
            Exit::Internal,
            format!("{name}: the blend could not be meshed: {e}"),
        )
    })
}

/// The bytes of `target` for a blend (exact JSON, a mesh file or a picture).
pub fn blend_bytes(
    blend: &SetbackVertexBlend,
    mesh: &Mesh,
    format: OutputFormat,
    look: &Look,
) -> Result<Vec<u8>, Failure> {
    let mut bytes = Vec::new();
    match format {
        OutputFormat::Json => bytes = blend.to_document().to_json().into_bytes(),
        OutputFormat::Png => draw(mesh, look)
            .write_png(&mut bytes)
            .map_err(|e| Failure::new(Exit::Internal, format!("PNG encoding failed: {e}")))?,
        mesh_format => write_mesh(mesh, mesh_format, &mut bytes)
            .map_err(|e| Failure::new(Exit::Internal, format!("the mesh is invalid: {e}")))?,
    }
    Ok(bytes)
}

/// Writes `bytes` to `path`.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    std::fs::write(path, bytes).map_err(|e| Failure::unwritable(path, e))
}

/// Creates folder `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| Failure::unwritable(dir, e))
}

/// A few words about what a file of `format` holds.
pub fn describe(format: OutputFormat, mesh: &Mesh, look: &Look) -> String {
    let triangles = mesh.triangles.len();
    match format {
        OutputFormat::Json => "exact geometry".into(),
        OutputFormat::Glb => format!("binary glTF, {triangles} triangles"),
        OutputFormat::Gltf => format!("glTF, {triangles} triangles"),
        OutputFormat::Obj => format!("OBJ, {triangles} triangles"),
        OutputFormat::Stl => format!("binary STL, {triangles} triangles"),
        OutputFormat::Ply => format!("binary PLY, {triangles} triangles"),
        OutputFormat::Png => format!(
            "{}x{} {}picture",
            look.size.0,
            look.size.1,
            if look.zebra { "reflection-line " } else { "" }
        ),
    }
}
