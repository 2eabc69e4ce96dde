//! `setback vertex`: blend one vertex and write it in every format asked for.

use crate::cli::VertexArgs;
use crate::failure::{Failure, Outcome};
use crate::picture::blend_look;
use crate::report::{full_report, report, summary_line};
use crate::source;
use crate::write::{blend_bytes, blend_mesh, describe, targets, write_targets, Target};
use setback_output::{Mesh, OutputFormat};
use std::path::Path;

/// Runs the subcommand.
pub fn run(args: &VertexArgs) -> Outcome {
    let targets = targets(&args.outputs)?;
    if let Some(spec) = &args.source.spec {
        refuse_to_overwrite(spec, &targets)?;
    }
    let named = source::load(&args.source, &args.overrides)?;
    let blend = &named.blend;
    let mesh = if targets.iter().any(|t| t.format != OutputFormat::Json) {
        blend_mesh(&named.name, blend, args.segments)?
    } else {
        Mesh::default()
    };
    let look = blend_look(blend, &args.picture, args.size);
    // Every file's bytes, then all files or none.
    let files = targets
        .iter()
        .map(|t| blend_bytes(blend, &mesh, t.format, &look))
        .collect::<Result<Vec<_>, _>>()?;
    write_targets(&targets, &files)?;
    for t in &targets {
        say!(
            "wrote {} ({})",
            t.path.display(),
            describe(t.format, &mesh, &look)
        );
    }
    let r = report(blend);
    if args.report {
        say!("{}", full_report(&named.name, blend, &r).trim_end());
    } else {
        say!("{}", summary_line(&named.name, blend, &r));
    }
    Ok(())
}

/// `-o corner.json` with `--spec corner.json` would replace the spec by
/// exact geometry: a usage error.
fn refuse_to_overwrite(spec: &Path, targets: &[Target]) -> Result<(), Failure> {
    let Ok(spec) = spec.canonicalize() else {
        return Ok(()); // An unreadable spec fails on its own.
    };
    match targets
        .iter()
        .find(|t| t.path.canonicalize().is_ok_and(|p| p == spec))
    {
        Some(t) => Err(Failure::input(format!(
            "-o {} would overwrite the vertex spec it is made from",
            t.path.display()
        ))),
        None => Ok(()),
    }
}
