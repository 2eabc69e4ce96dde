//! `setback render`: a picture of an exact-geometry file or a mesh file.

use crate::cli::RenderArgs;
use crate::cmd::check::read_model;
use crate::failure::{Failure, Outcome};
use crate::picture::{draw, vertex_view, Look};
use crate::write::{png_target, write_file};
use glam::DVec3;
use setback_blend::ExactPatch;
use setback_output::{
    exact_control_net_lines, mesh_document, read_gltf, read_ply, triangulate_region, Mesh,
    MeshGroup, PatchKind, PlanarRegion, ReadMeshError,
};
use setback_solid::{read_path, Format, PolygonSoup, ReadError};
use std::path::Path;

/// Runs the subcommand.
pub fn run(args: &RenderArgs) -> Outcome {
    png_target(&args.output)?;
    let extension = args
        .file
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (mesh, overlay, view, what) = if extension == "json" {
        let (doc, model) = read_model(&args.file)?;
        let mesh = mesh_document(&doc, &model, args.segments as usize)
            .map_err(|e| Failure::input(format!("{}: {e}", args.file.display())))?;
        let overlay = if args.net {
            exact_control_net_lines(&model)
        } else {
            Vec::new()
        };
        // Seen from outside the faces the file's planes make, if any.
        let planes = model.patches.iter().filter_map(|(_, p)| match p {
            ExactPatch::Plane { normal, .. } => Some(*normal),
            _ => None,
        });
        let what = format!("{} patches", model.patches.len());
        (mesh, overlay, vertex_view(planes), what)
    } else if let Some(read) = mesh_reader(&extension) {
        let bytes = std::fs::read(&args.file).map_err(|e| Failure::unreadable(&args.file, e))?;
        let mesh =
            read(&bytes).map_err(|e| Failure::input(format!("{}: {e}", args.file.display())))?;
        let what = format!("a {} mesh", extension.to_ascii_uppercase());
        (
            mesh,
            Vec::new(),
            setback_output::RenderOptions::default().view_direction,
            what,
        )
    } else if Format::from_extension(&extension).is_some() {
        let soup = read_path(&args.file).map_err(|e| read_failure(&args.file, e))?;
        let mesh = soup_mesh(&soup);
        let what = format!("{} polygons", soup.polygons.len());
        (
            mesh,
            Vec::new(),
            setback_output::RenderOptions::default().view_direction,
            what,
        )
    } else {
        return Err(Failure::input(format!(
            "{}: cannot tell what this is: use an exact-geometry .json or a .stl, .obj, .off, .ply, .glb or .gltf mesh",
            args.file.display()
        )));
    };
    if mesh.triangles.is_empty() && overlay.is_empty() {
        return Err(Failure::input(format!(
            "{}: nothing to draw (no curved patch, and no plane with a boundary)",
            args.file.display()
        )));
    }
    let look = Look {
        size: args.size,
        zebra: args.zebra,
        overlay,
        view: args.view.unwrap_or(view),
        seams: false,
    };
    let mut bytes = Vec::new();
    draw(&mesh, &look)
        .write_png(&mut bytes)
        .map_err(|e| Failure::new(crate::failure::Exit::Internal, e))?;
    write_file(&args.output, &bytes)?;
    say!(
        "wrote {} ({}x{} picture of {what}, {} triangles)",
        args.output.display(),
        args.size.0,
        args.size.1,
        mesh.triangles.len()
    );
    Ok(())
}

/// A mesh file reader of this crate's for `extension` (lower case): the
/// formats `setback` writes that the polygon-soup readers do not take.
type MeshReader = fn(&[u8]) -> Result<Mesh, ReadMeshError>;

fn mesh_reader(extension: &str) -> Option<MeshReader> {
    const READERS: [(&str, MeshReader); 3] =
        [("ply", read_ply), ("glb", read_gltf), ("gltf", read_gltf)];
    READERS
        .iter()
        .find(|(e, _)| *e == extension)
        .map(|&(_, read)| read)
}

/// A mesh file that cannot be read: bad input naming the file (and the line).
pub fn read_failure(path: &Path, e: ReadError) -> Failure {
    match e {
        ReadError::Io { path, source } => Failure::unreadable(&path, source),
        // This names the file already.
        ReadError::UnknownFormat { .. } => Failure::input(e),
        other => Failure::input(format!("{}: {other}", path.display())),
    }
}

/// Flat-shaded triangles of a polygon soup: every polygon gets its own
/// vertices with its (Newell) normal and is triangulated in its plane, so
/// non-convex faces come out right. Degenerate polygons are left out.
pub fn soup_mesh(soup: &PolygonSoup) -> Mesh {
    let mut mesh = Mesh::default();
    for polygon in &soup.polygons {
        let points: Vec<DVec3> = polygon.iter().map(|&i| soup.vertices[i as usize]).collect();
        let normal: DVec3 = (0..points.len())
            .map(|k| points[k].cross(points[(k + 1) % points.len()]))
            .sum();
        let Some(normal) = normal.try_normalize() else {
            continue;
        };
        let base = mesh.positions.len() as u32;
        let local: Vec<u32> = (0..points.len() as u32).collect();
        let triangles = if points.len() == 3 {
            vec![[0, 1, 2]]
        } else {
            let region = PlanarRegion {
                origin: points[0],
                normal,
                loops: std::slice::from_ref(&local),
                max_area: None,
                min_angle: None,
            };
            match triangulate_region(&region, &points) {
                Ok((triangles, added)) if added.is_empty() => triangles,
                // A polygon that is not simple: a fan is the best guess.
                _ => (1..points.len() as u32 - 1)
                    .map(|k| [0, k, k + 1])
                    .collect(),
            }
        };
        mesh.positions.extend(&points);
        mesh.normals
            .extend(std::iter::repeat_n(normal, points.len()));
        mesh.triangles
            .extend(triangles.into_iter().map(|t| t.map(|i| i + base)));
    }
    mesh.groups.push(MeshGroup {
        name: "model".into(),
        kind: PatchKind::Face,
        triangles: 0..mesh.triangles.len(),
    });
    mesh
}
