//! Output files: formats by extension, meshes and pictures of blends, and
//! writing bytes with errors that name the file.

use crate::failure::{Exit, Failure};
use crate::picture::{draw, Look};
use setback_blend::GeometryDocument;
use setback_blend::SetbackVertexBlend;
use setback_output::{mesh_vertex_blend, write_mesh, Mesh, MeshOptions, OutputFormat};
use setback_step::StepOptions;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// An output file and its format.
#[derive(Clone, Debug)]
pub struct Target {
    /// Where.
    pub path: PathBuf,
    /// What, by extension.
    pub format: OutputFormat,
}

/// The formats of `paths`, and that each can be written
/// ([`check_writable`]), checked before anything is computed.
pub fn targets(paths: &[PathBuf]) -> Result<Vec<Target>, Failure> {
    let targets = paths
        .iter()
        .map(|path| {
            OutputFormat::from_path(path)
                .map(|format| Target {
                    path: path.clone(),
                    format,
                })
                .map_err(Failure::input)
        })
        .collect::<Result<Vec<_>, _>>()?;
    for t in &targets {
        check_writable(&t.path)?;
    }
    Ok(targets)
}

/// Fails (exit 4) unless `path` can be written, so that a long computation
/// does not end in a typo: its folder exists and takes a new file (a probe
/// file is created there and removed at once), and `path` is neither a
/// folder nor a read-only file. The CLI tests `outputs_are_checked_first`
/// and `outputs_are_written_all_or_none` hold the evidence.
pub fn check_writable(path: &Path) -> Result<(), Failure> {
    use std::io::{Error, ErrorKind};
    let fail = |e: Error| Err(Failure::unwritable(path, e));
    let destination = destination(path);
    match std::fs::metadata(&destination) {
        Ok(m) if m.is_dir() => return fail(Error::other("it is a folder")),
        Ok(m) if m.permissions().readonly() => {
            return fail(Error::new(ErrorKind::PermissionDenied, "it is read-only"))
        }
        _ => {}
    }
    let dir = match destination.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        let what = if dir.exists() {
            "not a folder:"
        } else {
            "no folder"
        };
        return fail(Error::other(format!("{what} {}", dir.display())));
    }
    let probe = dir.join(format!(".setback-probe-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if e.kind() == ErrorKind::AlreadyExists => Ok(()),
        Err(e) => fail(Error::new(
            e.kind(),
            format!("the folder {} does not take new files", dir.display()),
        )),
    }
}

/// A PNG path that can be written ([`check_writable`]), or a usage error.
pub fn png_target(path: &Path) -> Result<(), Failure> {
    match OutputFormat::from_path(path) {
        Ok(OutputFormat::Png) => check_writable(path),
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
        OutputFormat::Step => {
            let name = "vertex blend";
            bytes = crate::step::blend_step(name, blend, &StepOptions::default())?
                .text
                .into_bytes()
        }
        OutputFormat::Png => draw(mesh, look)
            .write_png(&mut bytes)
            .map_err(|e| Failure::new(Exit::Internal, format!("PNG encoding failed: {e}")))?,
        mesh_format => write_mesh(mesh, mesh_format, &mut bytes)
            .map_err(|e| Failure::new(Exit::Internal, format!("the mesh is invalid: {e}")))?,
    }
    Ok(bytes)
}

/// Writes `bytes` to `path`, all or nothing (see [`write_all`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_all(&[(path, bytes)])
}

/// Writes every target, all or none ([`write_all_with`]), `contents[k]`
/// streamed into `targets[k]`'s temporary file.
pub fn write_targets(targets: &[Target], contents: &[FileContent]) -> Result<(), Failure> {
    let paths: Vec<&Path> = targets.iter().map(|t| t.path.as_path()).collect();
    write_all_with(&paths, &|k, w| contents[k].write_to(w))
}

/// What goes into one output file, checked and ready to be streamed: the
/// mesh formats are written from the mesh as the file is written, not
/// assembled in memory first.
pub enum FileContent<'a> {
    /// Bytes made already (a picture).
    Bytes(Vec<u8>),
    /// Text held elsewhere (a STEP file).
    Text(&'a str),
    /// The exact-geometry document, as [`GeometryDocument::to_json`] writes it.
    Json(&'a GeometryDocument),
    /// A mesh that [`Mesh::validate`]s, in a mesh format.
    Mesh(&'a Mesh, OutputFormat),
}

impl FileContent<'_> {
    /// A mesh file, once the mesh is known to be valid (so that writing it
    /// can fail only as a file can: exit 4, not a bug).
    pub fn mesh(mesh: &Mesh, format: OutputFormat) -> Result<FileContent<'_>, Failure> {
        mesh.validate()
            .map_err(|e| Failure::new(Exit::Internal, format!("the mesh is invalid: {e}")))?;
        Ok(FileContent::Mesh(mesh, format))
    }

    /// Writes the file's bytes to `w`.
    pub fn write_to(&self, w: &mut dyn Write) -> io::Result<()> {
        match self {
            FileContent::Bytes(bytes) => w.write_all(bytes),
            FileContent::Text(text) => w.write_all(text.as_bytes()),
            FileContent::Json(doc) => doc.write_json(w),
            FileContent::Mesh(mesh, format) => write_mesh(mesh, *format, w),
        }
    }

    /// The file's bytes in memory; fails as its writer does (a mesh too
    /// large for its format).
    pub fn into_bytes(self) -> io::Result<Vec<u8>> {
        match self {
            FileContent::Bytes(bytes) => Ok(bytes),
            content => {
                let mut bytes = Vec::new();
                content.write_to(&mut bytes)?;
                Ok(bytes)
            }
        }
    }
}

/// Writes every `(path, bytes)`, all or nothing ([`write_all_with`]).
pub fn write_all(files: &[(&Path, &[u8])]) -> Result<(), Failure> {
    let paths: Vec<&Path> = files.iter().map(|(path, _)| *path).collect();
    write_all_with(&paths, &|k, w| w.write_all(files[k].1))
}

/// Writes every file of `paths`, all or nothing, file `k` streamed by
/// `write(k, w)` (buffered): each goes to a temporary file next to its
/// destination (`.NAME.tmp-PID`), and only when every one is written are
/// they renamed into place. On failure the temporaries are removed and
/// every destination is left as it was (not created, or with its old
/// contents); only a rename failing after others succeeded (the folder was
/// writable a moment before) leaves those others replaced. A destination
/// that is a symbolic link is written through (the file it points to is
/// replaced); a replaced file keeps its permissions, and a read-only one is
/// refused, as writing it in place would be.
pub fn write_all_with(
    paths: &[&Path],
    write: &dyn Fn(usize, &mut dyn Write) -> io::Result<()>,
) -> Result<(), Failure> {
    let mut staged = Staged(Vec::with_capacity(paths.len()));
    for (k, &path) in paths.iter().enumerate() {
        let destination = destination(path);
        let temporary =
            stage(&destination, &|w| write(k, w)).map_err(|e| Failure::unwritable(path, e))?;
        staged.0.push((temporary, destination, path));
    }
    // Every file is written: now move them into place.
    while !staged.0.is_empty() {
        let (temporary, destination, path) = staged.0.remove(0);
        if let Err(e) = replace(&temporary, &destination) {
            let _ = std::fs::remove_file(&temporary);
            return Err(Failure::unwritable(path, e));
        }
    }
    Ok(())
}

/// Moves `temporary` onto `destination`, atomically: a reader sees the
/// old file or the new one. An existing destination is swapped with the
/// temporary (Linux's `renameat2` with `RENAME_EXCHANGE`) and its old
/// contents unlinked under the temporary's name: ext4 writes a file
/// renamed over another to disk at once (`auto_da_alloc`), which made
/// writing a small model's file several times slower (docs/performance.md,
/// "Threads and files"). Where the file system cannot swap, or nothing is
/// there yet, a plain rename.
fn replace(temporary: &Path, destination: &Path) -> io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        if renameat_with(CWD, temporary, CWD, destination, RenameFlags::EXCHANGE).is_ok() {
            let _ = std::fs::remove_file(temporary);
            return Ok(());
        }
    }
    std::fs::rename(temporary, destination)
}

/// Temporaries written but not yet renamed; removed when dropped (on
/// failure).
struct Staged<'a>(Vec<(PathBuf, PathBuf, &'a Path)>);

impl Drop for Staged<'_> {
    fn drop(&mut self) {
        for (temporary, _, _) in &self.0 {
            let _ = std::fs::remove_file(temporary);
        }
    }
}

/// Where `path` is really written: the file a symbolic link points to.
fn destination(path: &Path) -> PathBuf {
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match is_link.then(|| std::fs::canonicalize(path)) {
        Some(Ok(target)) => target,
        _ => path.to_path_buf(),
    }
}

/// Writes a new temporary file next to `destination` with `write`
/// (buffered) and returns its path. A destination that is a folder is
/// refused here, so that no rename fails later.
fn stage(
    destination: &Path,
    write: &dyn Fn(&mut dyn Write) -> io::Result<()>,
) -> io::Result<PathBuf> {
    use std::io::{BufWriter, Error, ErrorKind};
    let old = std::fs::metadata(destination).ok();
    match &old {
        Some(m) if m.is_dir() => return Err(Error::other("it is a folder")),
        Some(m) if m.permissions().readonly() => {
            return Err(Error::new(ErrorKind::PermissionDenied, "it is read-only"))
        }
        _ => {}
    }
    let name = destination
        .file_name()
        .ok_or_else(|| Error::new(ErrorKind::InvalidInput, "not a file name"))?;
    let dir = match destination.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut base = std::ffi::OsString::from(".");
    base.push(name);
    base.push(format!(".tmp-{}", std::process::id()));
    let mut temporary = dir.join(&base);
    let mut attempt = 0;
    let mut file = loop {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
        {
            Ok(file) => break file,
            // Left by an earlier run with the same id (or another -o of
            // the same name): try the next name.
            Err(e) if e.kind() == ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
                let mut next = base.clone();
                next.push(format!("-{attempt}"));
                temporary = dir.join(next);
            }
            Err(e) => return Err(e),
        }
    };
    let mut buffered = BufWriter::new(&mut file);
    let written = write(&mut buffered)
        .and_then(|()| buffered.flush())
        .and_then(|()| match &old {
            Some(m) => std::fs::set_permissions(&temporary, m.permissions()),
            None => Ok(()),
        });
    drop(buffered);
    drop(file);
    match written {
        Ok(()) => Ok(temporary),
        Err(e) => {
            let _ = std::fs::remove_file(&temporary);
            Err(e)
        }
    }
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
        OutputFormat::Step => "exact B-rep, STEP AP214".into(),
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
