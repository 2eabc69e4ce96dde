//! STEP output: a rounded solid or a vertex blend as an exact B-rep
//! ([`setback_step`]), with the summary line that says what was written.

use crate::failure::{Exit, Failure};
use setback_blend::SetbackVertexBlend;
use setback_solid::RoundedSolid;
use setback_step::{StepError, StepModel, StepOptions};
use std::time::Instant;

/// A STEP file's text and what it holds.
#[derive(Clone, Debug)]
pub struct StepOutput {
    /// The exchange file.
    pub text: String,
    /// One line for the summary.
    pub summary: String,
}

/// A rounded solid as a closed shell (`label` names it in messages).
pub fn solid_step(
    label: &str,
    solid: &RoundedSolid,
    options: &StepOptions,
) -> Result<StepOutput, Failure> {
    let start = Instant::now();
    let model = StepModel::rounded_solid(solid, options).map_err(|e| failure(label, e))?;
    Ok(output(label, &model, start))
}

/// A single vertex blend as an open shell.
pub fn blend_step(
    name: &str,
    blend: &SetbackVertexBlend,
    options: &StepOptions,
) -> Result<StepOutput, Failure> {
    let start = Instant::now();
    let model = StepModel::vertex_blend(blend, options).map_err(|e| failure(name, e))?;
    Ok(output(name, &model, start))
}

fn output(name: &str, model: &StepModel, start: Instant) -> StepOutput {
    let text = model.to_step(name);
    let s = &model.shell;
    let summary = format!(
        "step: {} faces, {} edges, {} vertices, {} shell; {}; {}{:.2} s",
        s.faces.len(),
        s.edges.len(),
        s.vertices.len(),
        if s.closed { "closed" } else { "open" },
        vertex_blends(model),
        model.volume.map_or(String::new(), |v| format!(
            "volume {v:.15e} (its surfaces); "
        )),
        start.elapsed().as_secs_f64()
    );
    StepOutput { text, summary }
}

/// Which vertex blends are exact (their degrees) and which fitted (the
/// fitted ones by vertex, with the largest deviations).
fn vertex_blends(model: &StepModel) -> String {
    let degrees = |exact: bool| {
        let mut d: Vec<usize> = model
            .vertices
            .iter()
            .filter(|v| v.fitted.is_none() == exact)
            .map(|v| v.degree)
            .collect();
        d.sort_unstable();
        d.dedup();
        d.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let exact = model.vertices.iter().filter(|v| v.fitted.is_none()).count();
    let mut out = format!("{exact} vertex blends exact (degree {})", degrees(true));
    let fitted: Vec<_> = model
        .vertices
        .iter()
        .filter_map(|v| v.fitted.map(|f| (v.vertex, f)))
        .collect();
    if let Some(&(_, (cap, _))) = fitted.first() {
        let (position, normal) = fitted.iter().fold((0.0f64, 0.0f64), |(p, n), (_, (_, d))| {
            (p.max(d.position), n.max(d.normal))
        });
        let list: Vec<String> = fitted.iter().take(8).map(|(v, _)| v.to_string()).collect();
        let more = if fitted.len() > 8 { ", ..." } else { "" };
        out += &format!(
            ", {} fitted within degree {cap} (exact degree {}; vertices {}{more}): max deviation {position:.1e} position ({:.1e} of the size), {normal:.1e} rad normal",
            fitted.len(),
            degrees(false),
            list.join(", "),
            position / model.size
        );
    }
    out
}

/// A refusal for a fit too far off or for a bad weight is the geometry's
/// (exit 3); a shell that does not close is a bug (exit 5).
fn failure(label: &str, e: StepError) -> Failure {
    let exit = match e {
        StepError::FitTooCoarse { .. } | StepError::NonPositiveWeight { .. } => Exit::Infeasible,
        _ => Exit::Internal,
    };
    Failure::new(exit, format!("{label}: STEP: {e}"))
}
