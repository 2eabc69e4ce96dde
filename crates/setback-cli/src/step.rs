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
    let volume = model.volume;
    let s = &model.shell;
    let mut degrees: Vec<usize> = model.vertices.iter().map(|v| v.degree).collect();
    degrees.sort_unstable();
    degrees.dedup();
    let degrees: Vec<String> = degrees.iter().map(usize::to_string).collect();
    let summary = format!(
        "step: {} faces, {} edges, {} vertices, {} shell; {} vertex blends all exact (piece degree {}); {}{:.2} s",
        s.faces.len(),
        s.edges.len(),
        s.vertices.len(),
        if s.closed { "closed" } else { "open" },
        model.vertices.len(),
        degrees.join(", "),
        volume.map_or(String::new(), |v| format!("volume {v:.15e} (exact patches); ")),
        start.elapsed().as_secs_f64()
    );
    StepOutput { text, summary }
}

/// A refusal above the degree cap or for a bad weight is the geometry's
/// (exit 3); a shell that does not close is a bug (exit 5).
fn failure(label: &str, e: StepError) -> Failure {
    let exit = match e {
        StepError::DegreeAboveCap { .. } | StepError::NonPositiveWeight { .. } => Exit::Infeasible,
        _ => Exit::Internal,
    };
    Failure::new(exit, format!("{label}: STEP: {e}"))
}
