//! Where a vertex comes from: a catalog example or a vertex spec file, with
//! the command line's overrides applied, blended.

use crate::cli::{Overrides, VertexSource};
use crate::failure::{Exit, Failure};
use setback_blend::{catalog, BlendError, SetbackVertexBlend, SpecError, VertexSpec};
use std::path::Path;

/// A blended vertex with what to call it.
pub struct Named {
    /// The example's name or the spec file's stem.
    pub name: String,
    /// One line about it (the example's summary, or the spec's file name).
    pub summary: String,
    /// The blend.
    pub blend: SetbackVertexBlend,
}

/// The vertex `source` names, with `overrides`, blended.
pub fn load(source: &VertexSource, overrides: &Overrides) -> Result<Named, Failure> {
    match (&source.example, &source.spec) {
        (Some(name), _) => example(name, overrides),
        (None, Some(path)) => spec_file(path, overrides),
        (None, None) => Err(Failure::input("give --example NAME or --spec FILE.json")),
    }
}

/// Catalog example `name`, with `overrides`, blended.
pub fn example(name: &str, overrides: &Overrides) -> Result<Named, Failure> {
    let ex = catalog::example(name).ok_or_else(|| unknown_example(name))?;
    let mut spec = VertexSpec::from_config(&ex.config);
    apply(&mut spec, overrides);
    let blend = blend(name, &spec)?;
    Ok(Named {
        name: ex.name.to_string(),
        summary: ex.summary.to_string(),
        blend,
    })
}

/// The vertex spec at `path`, with `overrides`, blended.
pub fn spec_file(path: &Path, overrides: &Overrides) -> Result<Named, Failure> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Failure::unreadable(path, e))?;
    let mut spec = VertexSpec::from_json(&text).map_err(|e| spec_failure(&label, e))?;
    apply(&mut spec, overrides);
    let blend = blend(&label, &spec)?;
    let stem = path
        .file_stem()
        .map_or_else(|| label.clone(), |s| s.to_string_lossy().into_owned());
    Ok(Named {
        name: spec.name.clone().unwrap_or(stem),
        summary: label,
        blend,
    })
}

/// Overrides act on the spec, so that its own defaults (its setback factor)
/// recompute what the override leaves open.
fn apply(spec: &mut VertexSpec, o: &Overrides) {
    if let Some(r) = o.radius {
        spec.radius = Some(r);
        for e in &mut spec.edges {
            e.radius = None;
            if o.setback.is_none() {
                e.setback = None;
                e.run = None;
            }
        }
    }
    if let Some(d) = o.setback {
        for e in &mut spec.edges {
            e.setback = Some(d);
            e.run = Some(d);
        }
    }
    if let Some(mu) = o.mu {
        spec.mu = Some(mu);
        for e in &mut spec.edges {
            e.mu = None;
        }
    }
    if let Some(f) = o.fullness {
        spec.fullness = f;
    }
}

fn blend(label: &str, spec: &VertexSpec) -> Result<SetbackVertexBlend, Failure> {
    let config = spec.to_config().map_err(|e| spec_failure(label, e))?;
    SetbackVertexBlend::new(&config).map_err(|e| match e {
        BlendError::Config(e) => Failure::new(Exit::Infeasible, format!("{label}: {e}")),
        other => Failure::new(Exit::Internal, format!("{label}: {other}")),
    })
}

fn spec_failure(label: &str, e: SpecError) -> Failure {
    let exit = match e {
        SpecError::Config(_) => Exit::Infeasible,
        SpecError::Syntax { .. } | SpecError::Field { .. } => Exit::BadInput,
    };
    Failure::new(exit, format!("{label}: {e}"))
}

/// "unknown example", with the nearest name when it is a likely typo.
pub fn unknown_example(name: &str) -> Failure {
    let nearest = catalog::examples()
        .into_iter()
        .map(|e| (edit_distance(name, e.name), e.name))
        .min();
    let hint = match nearest {
        Some((d, n)) if d <= 3 => format!("did you mean {n:?}? "),
        _ => String::new(),
    };
    Failure::input(format!(
        "unknown example {name:?} ({hint}`setback examples` lists them)"
    ))
}

/// Levenshtein distance.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_get_a_hint() {
        assert_eq!(edit_distance("suitcas", "suitcase"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        let f = unknown_example("pyramid7");
        assert!(f.message.contains("did you mean"), "{}", f.message);
        let f = unknown_example("teapot-with-handle");
        assert!(!f.message.contains("did you mean"), "{}", f.message);
    }

    #[test]
    fn overrides() {
        let none = Overrides::default();
        let plain = example("suitcase", &none).unwrap().blend;
        let radius = Overrides {
            radius: Some(0.5),
            ..Overrides::default()
        };
        let small = example("suitcase", &radius).unwrap().blend;
        assert!(small.config().edges.iter().all(|e| e.radius == 0.5));
        // Setbacks recomputed: 1.5 x max(0.5, least feasible = 0.5).
        assert!(small
            .config()
            .edges
            .iter()
            .all(|e| (e.setback - 0.75).abs() < 1e-12));
        let tight = Overrides {
            setback: Some(0.5),
            ..Overrides::default()
        };
        let f = example("suitcase", &tight).err().unwrap();
        assert_eq!(f.exit, Exit::Infeasible);
        assert!(f.message.contains("too small"), "{}", f.message);
        let mu = Overrides {
            mu: Some(0.25),
            fullness: Some(0.5),
            ..Overrides::default()
        };
        let b = example("suitcase", &mu).unwrap().blend;
        assert!(b.config().edges.iter().all(|e| e.mu == 0.25));
        assert_eq!(b.config().fullness, 0.5);
        assert_eq!(plain.config().edges[0].mu, 1.0 / 3.0);
    }
}
