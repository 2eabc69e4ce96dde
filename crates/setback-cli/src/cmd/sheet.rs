//! `setback sheet`: several blends side by side with captions, in one PNG.

use crate::cli::{PictureArgs, SheetArgs};
use crate::failure::{Failure, Outcome};
use crate::picture::{blend_look, caption_text, draw, tile};
use crate::source::{self, Named};
use crate::write::{blend_mesh, png_target, write_file};
use rayon::prelude::*;
use setback_output::{Image, Mesh};

/// Runs the subcommand.
pub fn run(args: &SheetArgs) -> Outcome {
    png_target(&args.output)?;
    if args.example.is_empty() && args.spec.is_empty() {
        return Err(Failure::input(
            "give at least one --example NAME or --spec FILE.json",
        ));
    }
    let mut named = Vec::new();
    for name in &args.example {
        named.push(source::example(name, &args.overrides)?);
    }
    for path in &args.spec {
        named.push(source::spec_file(path, &args.overrides)?);
    }
    let pictures = named
        .par_iter()
        .map(|n| {
            let mesh = blend_mesh(&n.name, &n.blend, args.segments)?;
            Ok(captioned(n, &mesh, &args.picture, args.size))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let count = pictures.len();
    let sheet = tile(pictures, args.columns);
    let mut bytes = Vec::new();
    sheet
        .write_png(&mut bytes)
        .map_err(|e| Failure::new(crate::failure::Exit::Internal, e))?;
    write_file(&args.output, &bytes)?;
    say!(
        "wrote {} ({count} pictures, {}x{})",
        args.output.display(),
        sheet.width,
        sheet.height
    );
    Ok(())
}

/// A blend's picture with its caption (name and summary).
pub fn captioned(
    n: &Named,
    mesh: &Mesh,
    picture: &PictureArgs,
    size: (u32, u32),
) -> (Image, String) {
    let image = draw(mesh, &blend_look(&n.blend, picture, size));
    let summary = n.summary.trim_start_matches("study: ");
    (image, caption_text(&n.name, summary, size.0))
}
