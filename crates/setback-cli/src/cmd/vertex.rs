//! `setback vertex`: blend one vertex and write it in every format asked for.

use crate::cli::VertexArgs;
use crate::failure::{Failure, Outcome};
use crate::picture::blend_look;
use crate::report::{full_report, report, summary_line};
use crate::source;
use crate::step::blend_step;
use crate::write::{
    blend_bytes, blend_mesh, describe, targets, write_targets, FileContent, Target,
};
use setback_output::{Mesh, OutputFormat};
use setback_step::StepOptions;
use std::path::Path;

/// Runs the subcommand.
pub fn run(args: &VertexArgs) -> Outcome {
    let targets = targets(&args.outputs)?;
    if let Some(spec) = &args.source.spec {
        refuse_to_overwrite(spec, &targets)?;
    }
    let named = source::load(&args.source, &args.overrides)?;
    let blend = &named.blend;
    let mesh = if targets
        .iter()
        .any(|t| !matches!(t.format, OutputFormat::Json | OutputFormat::Step))
    {
        blend_mesh(&named.name, blend, args.segments)?
    } else {
        Mesh::default()
    };
    let look = blend_look(blend, &args.picture, args.size);
    let step = targets
        .iter()
        .any(|t| t.format == OutputFormat::Step)
        .then(|| {
            let options = StepOptions {
                max_degree: args.step_max_degree as usize,
                tolerance: args.step_tolerance,
            };
            blend_step(&named.name, blend, &options)
        })
        .transpose()?;
    // Every file's bytes, then all files or none.
    let files = targets
        .iter()
        .map(|t| match t.format {
            OutputFormat::Step => Ok(step
                .as_ref()
                .expect("made for .step outputs")
                .text
                .clone()
                .into_bytes()),
            format => blend_bytes(blend, &mesh, format, &look),
        })
        .map(|bytes| bytes.map(FileContent::Bytes))
        .collect::<Result<Vec<_>, _>>()?;
    write_targets(&targets, &files)?;
    for t in &targets {
        say!(
            "wrote {} ({})",
            t.path.display(),
            describe(t.format, &mesh, &look)
        );
    }
    if let Some(step) = &step {
        say!("{}", step.summary);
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
