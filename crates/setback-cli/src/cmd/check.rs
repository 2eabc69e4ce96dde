//! `setback check`: the continuity claims of an exact-geometry file, seam by seam.

use crate::cli::CheckArgs;
use crate::failure::{Exit, Failure, Outcome};
use setback_blend::{
    Continuity, DocumentError, ExactModel, GeometryDocument, SeamCheck, Tolerances,
};
use std::path::Path;

/// Reads and validates an exact-geometry file; every failure is bad input
/// (exit 2) naming the file and, for JSON errors, the line and column.
pub fn read_model(path: &Path) -> Result<(GeometryDocument, ExactModel), Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| Failure::unreadable(path, e))?;
    let at = |e: DocumentError| Failure::input(format!("{}: {e}", path.display()));
    let doc = GeometryDocument::from_json(&text).map_err(at)?;
    let model = ExactModel::new(&doc).map_err(at)?;
    Ok((doc, model))
}

/// Runs the subcommand.
pub fn run(args: &CheckArgs) -> Outcome {
    let (_, model) = read_model(&args.file)?;
    // Given tolerances as given; the defaults allow for the rounding of
    // coordinates far from the origin.
    let floored = Tolerances::default().floored(&model);
    let tol = Tolerances {
        gap: args.gap_tol.unwrap_or(floored.gap),
        angle: args.angle_tol.unwrap_or(floored.angle),
    };
    let size = model.size();
    let checks = model.check(args.samples as usize);
    let failed = checks.iter().filter(|c| !c.meets(&tol, size)).count();
    let max_gap = checks.iter().map(|c| c.max_gap).fold(0.0, f64::max);
    let max_angle = checks.iter().map(|c| c.max_angle).fold(0.0, f64::max);
    let file = args.file.display().to_string();
    if args.json {
        let seams: Vec<serde_json::Value> = checks
            .iter()
            .map(|c| {
                serde_json::json!({
                    "seam": c.index,
                    "a": model.seams()[c.index].a.describe(),
                    "b": model.seams()[c.index].b.describe(),
                    "claim": claim(c),
                    "max_gap": c.max_gap,
                    "max_angle": c.max_angle,
                    "normals_agree": c.consistent,
                    "ok": c.meets(&tol, size),
                })
            })
            .collect();
        let report = serde_json::json!({
            "file": file,
            "size": size,
            "samples": args.samples,
            "tolerances": { "gap_relative": tol.gap, "gap": tol.gap * size, "angle": tol.angle },
            "seams": seams,
            "failed": failed,
            "max_gap": max_gap,
            "max_angle": max_angle,
            "ok": failed == 0,
        });
        say!(
            "{}",
            serde_json::to_string_pretty(&report).expect("JSON values serialise")
        );
    } else {
        say!("{}", table(&model, &checks, &tol, size).trim_end());
        let verdict = if failed == 0 {
            format!("{} seams, all meet their claims", checks.len())
        } else {
            format!("{failed} of {} seams FAIL their claims", checks.len())
        };
        say!(
            "{file}: {verdict}; max gap {max_gap:.1e} (allowed {:.1e} = {:.0e} x size {size:.3}), max angle {max_angle:.1e} rad (allowed {:.0e})",
            tol.gap * size,
            tol.gap,
            tol.angle
        );
    }
    if failed == 0 {
        Ok(())
    } else {
        Err(Failure::new(
            Exit::CheckFailed,
            format!("{file}: {failed} seams do not meet their claims"),
        ))
    }
}

fn claim(c: &SeamCheck) -> &'static str {
    match c.claimed {
        Continuity::G0 => "G0",
        Continuity::G1 => "G1",
    }
}

/// Why a seam fails, or "yes".
fn verdict(c: &SeamCheck, tol: &Tolerances, size: f64) -> &'static str {
    if c.meets(tol, size) {
        "yes"
    } else if c.max_gap > tol.gap * size {
        "NO: gap"
    } else if c.max_angle > tol.angle {
        "NO: angle"
    } else {
        "NO: normals flip"
    }
}

/// The seams as an aligned table.
fn table(model: &ExactModel, checks: &[SeamCheck], tol: &Tolerances, size: f64) -> String {
    let header = ["seam", "a", "b", "claim", "gap", "angle", "ok"].map(String::from);
    let mut rows = vec![header];
    for c in checks {
        rows.push([
            c.index.to_string(),
            model.seams()[c.index].a.describe(),
            model.seams()[c.index].b.describe(),
            claim(c).into(),
            number(c.max_gap),
            number(c.max_angle),
            verdict(c, tol, size).into(),
        ]);
    }
    let widths: Vec<usize> = (0..7)
        .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in &rows {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (cell, &w))| match k {
                // Numbers right-aligned, words left-aligned.
                0 | 4 | 5 => format!("{cell:>w$}"),
                _ => format!("{cell:<w$}"),
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}

/// `1.23e-15`, or `0` for an exact zero.
fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.2e}")
    }
}
