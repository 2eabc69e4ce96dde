//! Rounds a whole polyhedral solid and writes meshes and/or exact geometry.
//!
//! ```text
//! cargo run --release -p setback-output --example round -- MODEL --radius R
//!     [--setback D | --setback-factor K] [--mu MU] [--fullness F] [--min-run FRACTION]
//!     [--params FILE.json] [--tolerance T] [--segments K]
//!     [-o OUT.stl|.obj|.ply|.glb|.gltf|.png|.json]... [--quiet] [--summary]
//! ```
//!
//! MODEL is a mesh file (OBJ, OFF, STL) or a built-in shape of
//! `setback_solid::shapes::by_name`: `cube`, `menger:LEVEL`, `box_grid:K`,
//! `pyramid:N`, `l_bracket`, `stepped_block:N`, `plus_prism`, `three_beam`,
//! `plate_with_post`, `hollow_cube`. The `setback round` command does the
//! same with a proper command line. A `.json` output is the
//! exact geometry (`setback-geometry`); the other extensions are meshes.
//! `--summary` prints one tab-separated line of counts, times and peak
//! memory (used by the `round_bench` example).

use indicatif::{ProgressBar, ProgressStyle};
use setback_output::{
    mesh_rounded_solid_with_progress, solid_mesh::resolution, write_mesh, OutputFormat,
    RenderOptions, SolidMeshOptions,
};
use setback_solid::{read_path, round_with_progress, shapes, Params, RoundOptions, Setback, Solid};
use std::path::{Path, PathBuf};
use std::time::Instant;

type Error = Box<dyn std::error::Error>;

/// Peak resident memory of this process in MiB (Linux), if known.
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

struct Args {
    model: String,
    options: RoundOptions,
    mesh: SolidMeshOptions,
    outputs: Vec<PathBuf>,
    quiet: bool,
    summary: bool,
}

fn parse() -> Result<Args, Error> {
    let mut it = std::env::args().skip(1);
    let mut model = None;
    let mut radius = None;
    let mut options = RoundOptions::default();
    let mut mesh = SolidMeshOptions::default();
    let mut outputs = Vec::new();
    let (mut quiet, mut summary) = (false, false);
    let value = |it: &mut dyn Iterator<Item = String>, flag: &str| -> Result<String, Error> {
        it.next()
            .ok_or_else(|| format!("{flag} needs a value").into())
    };
    while let Some(a) = it.next() {
        let num = |s: String| -> Result<f64, Error> {
            s.parse::<f64>()
                .map_err(|e| format!("{a}: {s}: {e}").into())
        };
        match a.as_str() {
            "--radius" | "-r" => radius = Some(num(value(&mut it, &a)?)?),
            "--setback" => options.setback = Setback::Absolute(num(value(&mut it, &a)?)?),
            "--setback-factor" => options.setback = Setback::Factor(num(value(&mut it, &a)?)?),
            "--mu" => options.mu = num(value(&mut it, &a)?)?,
            "--fullness" => options.fullness = num(value(&mut it, &a)?)?,
            "--min-run" => options.min_run = num(value(&mut it, &a)?)?,
            "--tolerance" => options.tolerance = Some(num(value(&mut it, &a)?)?),
            "--segments" => mesh.segments = Some(num(value(&mut it, &a)?)? as usize),
            "--params" => {
                let path = value(&mut it, &a)?;
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
                options.params = Params::from_json(&text).map_err(|e| format!("{path}: {e}"))?;
            }
            "-o" | "--output" => outputs.push(PathBuf::from(value(&mut it, &a)?)),
            "--quiet" | "-q" => quiet = true,
            "--summary" => summary = true,
            "--help" | "-h" => {
                println!("usage: round MODEL --radius R [--setback D | --setback-factor K] [--mu MU] [--fullness F] [--min-run F] [--params FILE] [--tolerance T] [--segments K] [-o OUT]... [--quiet] [--summary]");
                std::process::exit(0);
            }
            _ if a.starts_with('-') => return Err(format!("unknown option {a}").into()),
            _ => model = Some(a),
        }
    }
    options.radius = radius.ok_or("--radius R is required")?;
    Ok(Args {
        model: model.ok_or("a MODEL (file or built-in shape) is required")?,
        options,
        mesh,
        outputs,
        quiet,
        summary,
    })
}

fn bar(quiet: bool, total: usize, what: &'static str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    // Hidden by indicatif itself when stderr is not a terminal.
    let b = ProgressBar::new(total as u64);
    b.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:40}] {pos}/{len} {elapsed}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    b.set_message(what);
    b
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Error> {
    let args = parse()?;
    let start = Instant::now();
    let soup = match shapes::by_name(&args.model) {
        Some(s) => s,
        None => read_path(Path::new(&args.model)).map_err(|e| format!("{}: {e}", args.model))?,
    };
    let solid = Solid::from_soup(&soup).map_err(|e| format!("{}: {e}", args.model))?;
    let t_solid = start.elapsed().as_secs_f64();

    let nv = solid.vertices().len();
    let b = bar(args.quiet || args.summary, nv, "rounding");
    let rounded = round_with_progress(&solid, &args.options, &|d, _| b.set_position(d as u64))?;
    b.finish_and_clear();
    let t_round = start.elapsed().as_secs_f64() - t_solid;
    if !args.quiet && !args.summary {
        for n in &rounded.notes {
            eprintln!("note: {n}");
        }
    }

    let needs_mesh = args.summary
        || args
            .outputs
            .iter()
            .any(|p| !OutputFormat::from_path(p).is_ok_and(|f| f == OutputFormat::Json));
    let mut mesh_options = args.mesh;
    mesh_options.tolerance = args.options.tolerance;
    let res = resolution(&rounded, &mesh_options);
    let t0 = Instant::now();
    let mesh = if needs_mesh {
        let total = nv + solid.faces().len();
        let b = bar(args.quiet || args.summary, total, "meshing");
        let m = mesh_rounded_solid_with_progress(&rounded, &mesh_options, &|d, _| {
            b.set_position(d as u64)
        })?;
        b.finish_and_clear();
        Some(m)
    } else {
        None
    };
    let t_mesh = t0.elapsed().as_secs_f64();

    let t0 = Instant::now();
    for path in &args.outputs {
        let format = OutputFormat::from_path(path)?;
        let file = std::io::BufWriter::new(
            std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?,
        );
        match format {
            OutputFormat::Json => {
                use std::io::Write;
                let mut file = file;
                file.write_all(rounded.to_document().to_json().as_bytes())?;
            }
            OutputFormat::Png => {
                let options = RenderOptions {
                    draw_seams: true,
                    ..RenderOptions::default()
                };
                setback_output::render(mesh.as_ref().expect("meshed"), &options).write_png(file)?;
            }
            f => write_mesh(mesh.as_ref().expect("meshed"), f, file)?,
        }
        if !args.quiet && !args.summary {
            eprintln!("wrote {}", path.display());
        }
    }
    let t_write = t0.elapsed().as_secs_f64();

    let (tris, verts) = mesh
        .as_ref()
        .map_or((0, 0), |m| (m.triangles.len(), m.positions.len()));
    if args.summary {
        let m = mesh.as_ref().expect("meshed");
        let rep = m.manifold_report();
        println!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.3}\t{:.3}\t{:.3}\t{:.3}\t{:.1}\t{}\t{:.9}\t{:.9}",
            args.model,
            nv,
            solid.edges().len(),
            solid.faces().len(),
            res.segments,
            verts,
            tris,
            t_solid,
            t_round,
            t_mesh,
            t_write,
            peak_mib().unwrap_or(f64::NAN),
            rep.is_closed_manifold() && m.euler_characteristic() == solid.euler_characteristic(),
            solid.volume(),
            m.signed_volume(),
        );
    } else if !args.quiet {
        eprintln!(
            "{}: {nv} vertices, {} edges, {} faces; k = {} (tolerance {:.3e}); mesh {verts} vertices, {tris} triangles; solid {t_solid:.2} s, round {t_round:.2} s, mesh {t_mesh:.2} s, write {t_write:.2} s; peak {:.0} MiB",
            args.model,
            solid.edges().len(),
            solid.faces().len(),
            res.segments,
            res.tolerance,
            peak_mib().unwrap_or(f64::NAN),
        );
    }
    Ok(())
}
