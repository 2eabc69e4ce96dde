//! `setback round`: round every edge and vertex of a solid (a mesh file or
//! a built-in shape) and write it in every format asked for.
//!
//! The rounding, mesh, exact document, STEP file and pictures are made,
//! and the mesh checked, before the first file is written; the files are
//! then streamed from them, all or none ([`write_targets`]), so a failure
//! leaves no half-done output behind. The seam check runs beside all that
//! ([`compute_and`]): it does not hold the files back (a seam that misses
//! its claim exits 1 with the files written).

use crate::cli::RoundArgs;
use crate::cmd::render::read_failure;
use crate::failure::{Exit, Failure, Outcome};
use crate::picture::{draw, Look};
use crate::step::{solid_step, StepOutput};
use crate::stopwatch::Stopwatch;
use crate::write::{describe, targets, write_targets, FileContent};
use glam::DVec3;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use setback_blend::{GeometryDocument, Tolerances};
use setback_output::{
    mesh_rounded_solid_with_progress,
    solid_mesh::{resolution, SolidMeshResolution},
    Mesh, OutputFormat, RenderOptions, SolidMeshError, SolidMeshOptions,
};
use setback_solid::{
    read_path_mapped, round_with_progress, shapes, BuildOptions, Element, Format, Params,
    PolygonSoup, RoundError, RoundOptions, RoundedSolid, Setback, Solid, SourceMap,
};
use setback_step::StepOptions;
use std::io::IsTerminal;
use std::path::Path;

/// Seams are checked at this many parameters plus one.
pub const SEAM_SAMPLES: usize = 16;

/// Notes listed in full; the rest are counted.
const NOTES_SHOWN: usize = 8;

/// What to compute besides the rounding.
#[derive(Clone, Copy, Debug)]
pub struct Want {
    /// The triangle mesh.
    pub mesh: bool,
    /// The exact-geometry document.
    pub document: bool,
    /// The seam check of the exact patches (those the document would
    /// hold).
    pub check: bool,
    /// Progress bars on stderr.
    pub progress: bool,
    /// Each stage's wall time on stderr.
    pub timings: bool,
    /// The STEP B-rep, with these options.
    pub step: Option<StepOptions>,
}

/// A solid rounded, with what [`Want`] asked for.
pub struct Rounding {
    /// The solid.
    pub solid: Solid,
    /// Its rounding.
    pub rounded: RoundedSolid,
    /// Its mesh (empty unless wanted).
    pub mesh: Mesh,
    /// The mesh's segments and tolerance.
    pub resolution: SolidMeshResolution,
    /// The exact geometry, if wanted.
    pub document: Option<GeometryDocument>,
    /// The seam check, if wanted.
    pub seams: Option<SeamSummary>,
    /// The STEP file, if wanted.
    pub step: Option<StepOutput>,
}

/// A solid's polygons as given on the command line.
pub struct Model<'a> {
    /// What messages call it: the file's path or the shape's name.
    pub label: &'a str,
    /// Its polygons.
    pub soup: &'a PolygonSoup,
    /// Where they are in the file (`None` for built-in shapes, which count from 0).
    pub source: Option<&'a SourceMap>,
}

/// What a solid's files are made from, before its seam check ends.
pub struct Made<'a> {
    /// The mesh (empty unless wanted).
    pub mesh: &'a Mesh,
    /// The exact geometry, if wanted.
    pub document: Option<&'a GeometryDocument>,
    /// The STEP file, if wanted.
    pub step: Option<&'a StepOutput>,
}

impl Rounding {
    /// What files are made from.
    pub fn made(&self) -> Made<'_> {
        Made {
            mesh: &self.mesh,
            document: self.document.as_ref(),
            step: self.step.as_ref(),
        }
    }
}

/// Builds, rounds, meshes and checks `model`'s polygons (`params` names the
/// parameter file in its errors).
pub fn compute(
    model: &Model,
    build: &BuildOptions,
    options: &RoundOptions,
    mesh_options: &SolidMeshOptions,
    want: Want,
    params: Option<&Path>,
) -> Result<Rounding, Failure> {
    let (rounding, ()) = compute_and(
        model,
        build,
        options,
        mesh_options,
        want,
        params,
        |_| Ok(()),
    )?;
    Ok(rounding)
}

/// [`compute`], running `then` on what is made as soon as the mesh and the
/// STEP file are, beside the seam check (a command writes its files while
/// the check ends), and returning what it returns too.
pub fn compute_and<T: Send>(
    model: &Model,
    build: &BuildOptions,
    options: &RoundOptions,
    mesh_options: &SolidMeshOptions,
    want: Want,
    params: Option<&Path>,
    then: impl FnOnce(&Made) -> Result<T, Failure> + Send,
) -> Result<(Rounding, T), Failure> {
    let mut clock = Stopwatch::new(want.timings);
    let label = model.label;
    let solid = Solid::from_soup_with(model.soup, build).map_err(|e| build_failure(model, e))?;
    clock.lap("build");
    let (nv, nf) = (solid.vertices().len(), solid.faces().len());
    let show = want.progress;

    let b = bar(show, nv, "rounding");
    let rounded = round_with_progress(&solid, options, &|done, _| b.set_position(done as u64))
        .map_err(|e| round_failure(model, &solid, params, e));
    b.finish_and_clear();
    let rounded = rounded?;
    clock.lap("round");

    let resolution = resolution(&rounded, mesh_options);
    let document = want.document.then(|| rounded.to_document());
    if want.document {
        clock.lap("exact document");
    }
    // The seam check reads the rounding alone: it runs beside the mesh,
    // the STEP file and `then`, so that a small solid's short stages fill
    // both cores (each stage's time below is its own, and they overlap).
    let (made, seams) = rayon::join(
        || -> Result<_, Failure> {
            let mut clock = Stopwatch::new(want.timings);
            let mesh = checked_mesh(model, &rounded, mesh_options, want, nv + nf)?;
            let step = want
                .step
                .map(|o| solid_step(label, &rounded, &o))
                .transpose()?;
            if want.step.is_some() {
                clock.lap("STEP");
            }
            let made = Made {
                mesh: &mesh,
                document: document.as_ref(),
                step: step.as_ref(),
            };
            let then = then(&made)?;
            Ok((mesh, step, then))
        },
        || want.check.then(|| seam_summary(&rounded, want.timings)),
    );
    let (mesh, step, then) = made?;
    clock.lap("mesh, files and seam check, side by side");
    let rounding = Rounding {
        solid,
        rounded,
        mesh,
        resolution,
        document,
        seams,
        step,
    };
    Ok((rounding, then))
}

/// The mesh of `rounded` if `want`ed (else an empty one), refused unless
/// it is closed and consistently oriented; its progress bar counts `work`.
fn checked_mesh(
    model: &Model,
    rounded: &RoundedSolid,
    options: &SolidMeshOptions,
    want: Want,
    work: usize,
) -> Result<Mesh, Failure> {
    if !want.mesh {
        return Ok(Mesh::default());
    }
    let mut clock = Stopwatch::new(want.timings);
    let b = bar(want.progress, work, "meshing");
    let mesh =
        mesh_rounded_solid_with_progress(rounded, options, &|done, _| b.set_position(done as u64));
    b.finish_and_clear();
    let mesh = mesh.map_err(|e| {
        let exit = match e {
            SolidMeshError::TooManyTriangles { .. } => Exit::BadInput,
            SolidMeshError::Face { .. } => Exit::Infeasible,
        };
        Failure::new(exit, format!("{}: {e}", model.label))
    })?;
    clock.lap("mesh");
    check_mesh(model.label, &mesh)?;
    clock.lap("mesh check (closed, oriented)");
    Ok(mesh)
}

/// The seam check of `rounded`'s exact patches ([`SEAM_SAMPLES`] a seam),
/// in numbers.
fn seam_summary(rounded: &RoundedSolid, timings: bool) -> SeamSummary {
    let mut clock = Stopwatch::new(timings);
    let model = rounded.to_exact_model();
    let checks = model.check(SEAM_SAMPLES);
    let tol = Tolerances::default().floored(&model);
    let size = model.size();
    let summary = SeamSummary {
        angle_tol: tol.angle,
        count: checks.len(),
        failed: checks.iter().filter(|c| !c.meets(&tol, size)).count(),
        max_gap: checks.iter().map(|c| c.max_gap).fold(0.0, f64::max),
        max_angle: checks.iter().map(|c| c.max_angle).fold(0.0, f64::max),
    };
    clock.lap("seam check");
    summary
}

/// A solid that cannot be built, numbered as its file counts, with the
/// lines of what it names (built-in shapes count from 0).
fn build_failure(model: &Model, e: setback_solid::SolidError) -> Failure {
    let label = model.label;
    match model.source {
        Some(source) => Failure::input(format!("{label}: {}", source.locate(e))),
        None => Failure::input(format!("{label}: {e}")),
    }
}

/// Refuses a mesh that is not closed and consistently oriented (every edge
/// used once in each direction): that is a bug (exit 5), and nothing is
/// written.
fn check_mesh(label: &str, mesh: &Mesh) -> Result<(), Failure> {
    let r = mesh.manifold_report();
    if r.boundary_edges + r.nonmanifold_edges + r.misoriented_edges == 0 {
        return Ok(());
    }
    Err(Failure::new(
        Exit::Internal,
        format!(
            "{label}: the mesh is not a closed, consistently oriented surface ({} open, {} non-manifold, {} misoriented edges); this is a bug, nothing was written",
            r.boundary_edges, r.nonmanifold_edges, r.misoriented_edges
        ),
    ))
}

/// How pictures of rounded solids look: seams drawn, seen from `view`
/// (default: the renderer's).
pub fn solid_look(size: (u32, u32), zebra: bool, view: Option<DVec3>) -> Look {
    Look {
        size,
        zebra,
        overlay: Vec::new(),
        view: view.unwrap_or(RenderOptions::default().view_direction),
        seams: true,
    }
}

/// The bytes of a file of `format` (the document or mesh must have been wanted).
pub fn solid_bytes(r: &Rounding, format: OutputFormat, look: &Look) -> Result<Vec<u8>, Failure> {
    solid_file(&r.made(), format, look)?
        .into_bytes()
        .map_err(|e| Failure::new(Exit::Internal, format!("the mesh is invalid: {e}")))
}

/// A file of `format`, ready to be streamed (the document or mesh must
/// have been wanted): pictures are drawn here, the other formats written
/// as the file is.
pub fn solid_file<'a>(
    r: &Made<'a>,
    format: OutputFormat,
    look: &Look,
) -> Result<FileContent<'a>, Failure> {
    Ok(match format {
        OutputFormat::Json => FileContent::Json(r.document.expect("made for .json outputs")),
        OutputFormat::Step => FileContent::Text(&r.step.expect("made for .step outputs").text),
        OutputFormat::Png => {
            let mut bytes = Vec::new();
            draw(r.mesh, look)
                .write_png(&mut bytes)
                .map_err(|e| Failure::new(Exit::Internal, format!("PNG encoding failed: {e}")))?;
            FileContent::Bytes(bytes)
        }
        format => FileContent::mesh(r.mesh, format)?,
    })
}

/// The soup's vertex `v` as the file numbers it, with its line where the
/// format has lines ("the file's vertex 24 (line 26)"); a built-in shape's
/// as it is.
fn file_vertex(source: Option<&SourceMap>, v: u32) -> String {
    let vertex = Element::Vertex(v);
    source.map_or_else(|| vertex.to_string(), |s| s.describe(vertex))
}

/// Runs the subcommand.
pub fn run(args: &RoundArgs) -> Outcome {
    let targets = targets(&args.outputs)?;
    let options = options(args)?;
    let mut clock = Stopwatch::new(args.timings);
    let (soup, source) = model(&args.model)?;
    clock.lap("read");
    let label = args.model.as_str();
    let defaults = SolidMeshOptions::default();
    let mesh_options = SolidMeshOptions {
        tolerance: options.tolerance,
        segments: args.segments.map(|k| k as usize),
        max_aspect: args.max_aspect.unwrap_or(defaults.max_aspect),
        face_min_angle: args.face_min_angle,
        max_triangles: args.max_triangles.unwrap_or(defaults.max_triangles),
        ..defaults
    };
    let want = Want {
        mesh: targets
            .iter()
            .any(|t| !matches!(t.format, OutputFormat::Json | OutputFormat::Step)),
        document: targets.iter().any(|t| t.format == OutputFormat::Json),
        check: !args.no_check,
        progress: !args.quiet && std::io::stderr().is_terminal(),
        timings: args.timings,
        step: targets
            .iter()
            .any(|t| t.format == OutputFormat::Step)
            .then_some(StepOptions {
                max_degree: args.step_max_degree as usize,
                tolerance: args.step_tolerance,
            }),
    };
    let build = BuildOptions {
        input_tolerance: args.input_tolerance,
    };
    let input = Model {
        label,
        soup: &soup,
        source: source.as_ref(),
    };
    let look = solid_look(args.size, args.zebra, args.view);
    // The files are written as soon as they can be made, beside the seam
    // check; the summary follows.
    let (r, ()) = compute_and(
        &input,
        &build,
        &options,
        &mesh_options,
        want,
        args.params.as_deref(),
        |made| {
            let mut clock = Stopwatch::new(args.timings);
            let files = targets
                .iter()
                .map(|t| solid_file(made, t.format, &look))
                .collect::<Result<Vec<_>, _>>()?;
            clock.lap("pictures");
            write_targets(&targets, &files)?;
            clock.lap("write");
            // See the end of `run`.
            std::mem::forget(files);
            Ok(())
        },
    )?;
    let mut clock = Stopwatch::new(args.timings);
    let Rounding {
        solid,
        rounded,
        mesh,
        resolution: res,
        seams,
        step,
        ..
    } = &r;
    let (nv, nf) = (solid.vertices().len(), solid.faces().len());
    let needs_mesh = want.mesh;

    // The summary, then what was written.
    if !args.quiet {
        say!(
            "{label}: {nv} vertices, {} edges, {nf} faces, {} shell{}{}",
            solid.edges().len(),
            solid.shell_count(),
            if solid.shell_count() == 1 { "" } else { "s" },
            match solid.genus() {
                0 => String::new(),
                g => format!(", genus {g}"),
            }
        );
        for w in solid.warnings() {
            say!("  note: {w}");
        }
        let healing = solid.healing();
        say!(
            "input tolerance {:.1e}{}; {}",
            solid.input_tolerance(),
            if args.input_tolerance.is_some() {
                " (given)"
            } else {
                " (from the coordinates)"
            },
            match healing.vertex {
                None => "faces planar, nothing healed".to_string(),
                Some(v) => format!(
                    "faces healed to exact planes: largest vertex displacement {:.1e} at {}",
                    healing.max_displacement,
                    file_vertex(source.as_ref(), solid.source_vertex(v))
                ),
            }
        );
        let setback = match options.setback {
            Setback::Absolute(d) => format!("setback {d}"),
            Setback::Factor(k) => format!("setbacks {k} x max(R, least feasible)"),
        };
        let (r_min, r_max) = rounded.radius_range();
        let radius = if r_min == r_max {
            format!("radius {r_min}")
        } else {
            format!("radii {r_min} to {r_max}")
        };
        say!(
            "rounded: {nv} vertex blends ({}), {} edge blends; {radius}, {setback}",
            sides(&rounded.vertices),
            rounded.edges.len()
        );
        let clamped = rounded
            .notes
            .iter()
            .filter(|n| matches!(n, setback_solid::RoundNote::SetbackClamped { .. }))
            .count();
        let irregular = rounded.notes.len() - clamped;
        let mut counts = vec![match clamped {
            0 => "no setback clamped".to_string(),
            1 => "1 edge's setbacks clamped to fit it".to_string(),
            n => format!("{n} edges' setbacks clamped to fit them"),
        }];
        if args.check_regularity {
            counts.push(match irregular {
                0 => "every S-patch regular".to_string(),
                n => format!("{n} S-patches NOT regular"),
            });
        }
        say!("notes: {}", counts.join(", "));
        for n in rounded.notes.iter().take(NOTES_SHOWN) {
            say!("  {n}");
        }
        if rounded.notes.len() > NOTES_SHOWN {
            say!("  ... and {} more", rounded.notes.len() - NOTES_SHOWN);
        }
        if needs_mesh {
            let segments = if args.segments.is_some() {
                "per S-patch side and across each edge blend"
            } else {
                "across the most curved edge blend"
            };
            say!(
                "mesh: {} triangles, {} vertices ({} segments {segments}, tolerance {:.1e})",
                mesh.triangles.len(),
                mesh.positions.len(),
                res.segments,
                res.tolerance
            );
        }
        if let Some(step) = step {
            say!("{}", step.summary);
        }
        match &seams {
            Some(s) => say!(
                "check: {} seams at {} parameters each: max gap {:.1e}, max angle {:.1e} rad (allowed {:.1e}); {}",
                s.count,
                SEAM_SAMPLES + 1,
                s.max_gap,
                s.max_angle,
                s.angle_tol,
                if s.failed == 0 {
                    "all meet their claims".to_string()
                } else {
                    format!("{} FAIL their claims", s.failed)
                }
            ),
            None => say!("check: skipped (--no-check)"),
        }
    }
    clock.lap("summary");
    for t in &targets {
        if !args.quiet {
            say!(
                "wrote {} ({})",
                t.path.display(),
                describe(t.format, mesh, &look)
            );
        }
    }
    let outcome = match seams {
        Some(s) if s.failed > 0 => Err(Failure::new(
            Exit::CheckFailed,
            format!(
                "{label}: {} of {} seams do not meet their claims (max gap {:.1e}, max angle {:.1e} rad, allowed {:.1e})",
                s.failed, s.count, s.max_gap, s.max_angle, s.angle_tol
            ),
        )),
        _ => Ok(()),
    };
    // The process ends next: its exit returns the model's memory at once,
    // where freeing its allocations one by one would take a large model's
    // tens of milliseconds.
    std::mem::forget((r, soup, source));
    outcome
}

/// The seam check in numbers.
#[derive(Clone, Copy, Debug)]
pub struct SeamSummary {
    /// The largest normal angle allowed ([`Tolerances::floored`]).
    pub angle_tol: f64,
    /// Seams checked.
    pub count: usize,
    /// Seams that miss their claim.
    pub failed: usize,
    /// The largest gap.
    pub max_gap: f64,
    /// The largest normal angle of a G1 seam.
    pub max_angle: f64,
}

/// The rounding options of the command line, with the parameter file read.
fn options(args: &RoundArgs) -> Result<RoundOptions, Failure> {
    let mut options = RoundOptions::new(args.radius);
    if let Some(d) = args.setback {
        options.setback = Setback::Absolute(d);
    } else if let Some(k) = args.setback_factor {
        options.setback = Setback::Factor(k);
    }
    if let Some(mu) = args.mu {
        options.mu = mu;
    }
    options.fullness = args.fullness;
    options.min_run = args.min_run;
    options.tolerance = args.tolerance;
    options.check_regularity = args.check_regularity;
    if let Some(path) = &args.params {
        let text = std::fs::read_to_string(path).map_err(|e| Failure::unreadable(path, e))?;
        options.params = Params::from_json(&text)
            .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?;
    }
    Ok(options)
}

/// The polygons of MODEL: a mesh file (with where its elements are), or
/// else a built-in shape.
fn model(model: &str) -> Result<(PolygonSoup, Option<SourceMap>), Failure> {
    let path = Path::new(model);
    let mesh_extension = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| Format::from_extension(&e.to_ascii_lowercase()).is_some());
    if path.is_file() || mesh_extension {
        let (soup, source) = read_path_mapped(path).map_err(|e| read_failure(path, e))?;
        return Ok((soup, Some(source)));
    }
    let soup = shapes::by_name(model).ok_or_else(|| {
        let names: Vec<&str> = shapes::NAMES.iter().map(|(n, _)| *n).collect();
        Failure::input(format!(
            "{model:?} is neither a mesh file (.obj, .off, .stl) nor a built-in shape ({}; see `setback round --help`)",
            names.join(", ")
        ))
    })?;
    Ok((soup, None))
}

/// A rounding error: infeasible geometry (exit 3), except options and
/// parameter files (bad input, exit 2). Vertices and faces it names are
/// also given as the file's vertices and polygons, with their lines.
fn round_failure(model: &Model, solid: &Solid, params: Option<&Path>, e: RoundError) -> Failure {
    let label = model.label;
    let params = params.map_or_else(|| "--params".to_string(), |p| p.display().to_string());
    match e {
        RoundError::Options(_) => Failure::input(format!("{label}: {e}")),
        RoundError::Params(_) | RoundError::SharpEdgesUnsupported { .. } => {
            Failure::input(format!("{params}: {e}"))
        }
        _ => {
            let place = model
                .source
                .map(|s| s.describe_round_error(solid, &e))
                .unwrap_or_default();
            Failure::new(Exit::Infeasible, format!("{label}: {e}{place}"))
        }
    }
}

/// `3-sided x8, 6-sided x4`: how many S-patches of each side count.
fn sides(vertices: &[setback_solid::RoundedVertex]) -> String {
    let mut counts = std::collections::BTreeMap::new();
    for v in vertices {
        *counts.entry(v.blend.plan().len()).or_insert(0usize) += 1;
    }
    let parts: Vec<String> = counts
        .iter()
        .map(|(n, count)| format!("{count} {n}-sided"))
        .collect();
    format!("S-patches: {}", parts.join(", "))
}

/// A progress bar on stderr, or a hidden one.
fn bar(show: bool, total: usize, what: &'static str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{msg:>14} [{bar:40}] {pos}/{len} {elapsed}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    b.set_message(what);
    b
}
