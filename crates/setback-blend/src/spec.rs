//! The vertex spec: a small JSON file that describes one polyhedral vertex to
//! blend, as `setback vertex --spec FILE.json` reads it.
//!
//! Only the edge directions are required; everything else has a default:
//!
//! ```
//! use setback_blend::{spec::VertexSpec, SetbackVertexBlend};
//!
//! let text = r#"{
//!   "name": "corner",
//!   "vertex": [0, 0, 0],
//!   "radius": 1.0,
//!   "edges": [
//!     { "direction": [-1, 0, 0] },
//!     { "direction": [0, -1, 0], "radius": 0.5 },
//!     { "direction": [0, 0, -1], "setback": 2.0, "mu": 0.25, "run": 1.0 }
//!   ],
//!   "faces": [
//!     { "normal": [0, 0, 1] },
//!     { "normal": [1, 0, 0], "sides": "one" },
//!     {}
//!   ],
//!   "fullness": 0.2
//! }"#;
//! let spec = VertexSpec::from_json(text)?;
//! let config = spec.to_config()?;
//! assert_eq!(config.edges[1].radius, 0.5);
//! assert_eq!(config.edges[2].setback, 2.0);
//! assert_eq!(config.edges[2].mu, 0.25);
//! // Missing setbacks: 1.5 times the larger of the radius and the least feasible setback.
//! assert!((config.edges[0].setback - 1.5).abs() < 1e-12);
//! // A missing normal is t_k x t_{k+1}: the face's corner is below 180 degrees.
//! assert_eq!(config.faces[2].normal, glam::DVec3::Y);
//! let blend = SetbackVertexBlend::new(&config)?;
//! assert_eq!(blend.plan().len(), 6); // 3 edge sides, 3 face sides
//! assert!(blend.report(16, 8).consistent());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Fields
//!
//! Top level (unknown fields are an error, so that typos are caught):
//!
//! | field | default | meaning |
//! | --- | --- | --- |
//! | `name` | none | a label for reports and captions |
//! | `vertex` | `[0, 0, 0]` | the vertex position |
//! | `edges` | required | at least 3 edges, counter-clockwise seen from outside the solid |
//! | `faces` | derived | one per edge: `faces[k]` lies between `edges[k]` and `edges[k+1]` (cyclically) |
//! | `radius` | none | the radius of every edge that does not give its own |
//! | `mu` | 1/3 | the mu of every edge that does not give its own |
//! | `setback_factor` | 1.5 | missing setbacks are this times the larger of the edge's radius and its least feasible setback (> 1) |
//! | `fullness` | 0 | the paper's lambda: how far the free control points sit out along the mean face normal (a length) |
//! | `scale_mu` | `true` | scale the cross-boundary tangents with the number of S-patch sides (see [`crate::vertex`]) |
//!
//! Each edge:
//!
//! | field | default | meaning |
//! | --- | --- | --- |
//! | `direction` | required | from the vertex along the edge (any non-zero length) |
//! | `radius` | top-level `radius`, else 1 | radius of the circular edge blend (> 0) |
//! | `setback` | from `setback_factor` | distance from the vertex along the edge where the edge blend ends |
//! | `mu` | top-level `mu` | in [0.001, 1): where the edge blend's second row sits |
//! | `run` | the setback | length of edge blend drawn beyond the setback (> 0) |
//!
//! Each face:
//!
//! | field | default | meaning |
//! | --- | --- | --- |
//! | `normal` | `t_k x t_{k+1}` normalised | outward unit normal (any non-zero length); required for a reflex face (corner above 180 degrees) |
//! | `sides` | `"auto"` | `"auto"`, `"one"` or `"two"`: how many S-patch sides the face gets |
//!
//! `faces` may be left out altogether when every face's corner is below 180
//! degrees. Errors name the field, 0-based as in the file:
//! `edges[2].radius: must be positive, got -1`; syntax errors name the line
//! and column.

use crate::config::{ConfigError, EdgeSpec, FaceSides, FaceSpec, VertexConfig};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The default `setback_factor` (the catalog's).
pub const DEFAULT_SETBACK_FACTOR: f64 = crate::catalog::SETBACK_FACTOR;
/// The default mu.
pub const DEFAULT_MU: f64 = 1.0 / 3.0;
/// The radius of an edge when neither it nor the top level gives one.
pub const DEFAULT_RADIUS: f64 = 1.0;

/// A vertex spec file as data.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexSpec {
    /// A label for reports and captions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The vertex position.
    #[serde(default)]
    pub vertex: [f64; 3],
    /// The edges, counter-clockwise seen from outside.
    pub edges: Vec<SpecEdge>,
    /// The faces; empty means every normal is derived.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faces: Vec<SpecFace>,
    /// Radius of every edge without its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Mu of every edge without its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Missing setbacks are this times max(radius, least feasible setback).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setback_factor: Option<f64>,
    /// The paper's lambda, a length.
    #[serde(default)]
    pub fullness: f64,
    /// Scale the cross-boundary tangents with the domain.
    #[serde(default = "yes")]
    pub scale_mu: bool,
}

fn yes() -> bool {
    true
}

/// One edge of a [`VertexSpec`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecEdge {
    /// From the vertex along the edge.
    pub direction: [f64; 3],
    /// Blend radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Setback from the vertex.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setback: Option<f64>,
    /// The paper's mu.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Edge blend drawn beyond the setback.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<f64>,
}

/// One face of a [`VertexSpec`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecFace {
    /// Outward normal; derived from the edges when missing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f64; 3]>,
    /// How many S-patch sides the face gets.
    #[serde(default)]
    pub sides: FaceSides,
}

/// What is wrong with a vertex spec.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// Not JSON, or not of the spec's shape (unknown fields included).
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde said.
        message: String,
    },
    /// A value out of range, named by its path (`edges[2].radius`).
    #[error("{field}: {message}")]
    Field {
        /// The path of the field, 0-based indices.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The numbers are fine one by one, but the vertex cannot be blended.
    #[error(transparent)]
    Config(#[from] ConfigError),
}

fn field(field: impl Into<String>, message: impl Into<String>) -> SpecError {
    SpecError::Field {
        field: field.into(),
        message: message.into(),
    }
}

fn positive(name: &str, value: f64) -> Result<f64, SpecError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(field(name, format!("must be positive, got {value}")))
    }
}

fn open_unit(name: &str, value: f64) -> Result<f64, SpecError> {
    if (crate::config::MIN_MU..1.0).contains(&value) {
        Ok(value)
    } else {
        Err(field(
            name,
            format!(
                "must be at least {} and below 1, got {value}",
                crate::config::MIN_MU
            ),
        ))
    }
}

fn vector(name: &str, v: [f64; 3]) -> Result<DVec3, SpecError> {
    let d = DVec3::from_array(v);
    if !d.is_finite() {
        Err(field(name, "is not a finite vector"))
    } else if d.length() < 1e-12 {
        Err(field(name, "has zero length"))
    } else if (d.length() - 1.0).abs() < 1e-14 {
        // Already unit: keep it bit for bit, so that specs round-trip.
        Ok(d)
    } else {
        Ok(d.normalize())
    }
}

impl VertexSpec {
    /// Parses a spec file's text; syntax errors carry the line and column.
    pub fn from_json(text: &str) -> Result<Self, SpecError> {
        serde_json::from_str(text).map_err(|e| SpecError::Syntax {
            line: e.line(),
            column: e.column(),
            message: crate::exact::json_reason(&e),
        })
    }

    /// The spec as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("specs serialise")
    }

    /// A spec that gives every value of `config` explicitly.
    pub fn from_config(config: &VertexConfig) -> Self {
        VertexSpec {
            name: None,
            vertex: config.vertex.to_array(),
            edges: config
                .edges
                .iter()
                .map(|e| SpecEdge {
                    direction: e.direction.to_array(),
                    radius: Some(e.radius),
                    setback: Some(e.setback),
                    mu: Some(e.mu),
                    run: Some(e.run),
                })
                .collect(),
            faces: config
                .faces
                .iter()
                .map(|f| SpecFace {
                    normal: Some(f.normal.to_array()),
                    sides: f.sides,
                })
                .collect(),
            radius: None,
            mu: None,
            setback_factor: None,
            fullness: config.fullness,
            scale_mu: config.scale_mu,
        }
    }

    /// The vertex configuration, with every default filled in. Checks every
    /// value on its own (naming the field) and the geometry as far as the
    /// default setbacks need it; [`crate::SetbackVertexBlend::new`] checks
    /// the rest (given setbacks that are too small, for one).
    pub fn to_config(&self) -> Result<VertexConfig, SpecError> {
        let me = self.edges.len();
        if me < 3 {
            return Err(field(
                "edges",
                format!("a vertex needs at least 3 edges, got {me}"),
            ));
        }
        if !self.faces.is_empty() && self.faces.len() != me {
            return Err(field(
                "faces",
                format!(
                    "{me} edges need {me} faces, got {} (or leave \"faces\" out)",
                    self.faces.len()
                ),
            ));
        }
        let vertex = DVec3::from_array(self.vertex);
        if !vertex.is_finite() {
            return Err(field("vertex", "is not a finite point"));
        }
        if !self.fullness.is_finite() {
            return Err(field("fullness", "is not a finite number"));
        }
        let radius = self
            .radius
            .map(|r| positive("radius", r))
            .transpose()?
            .unwrap_or(DEFAULT_RADIUS);
        let mu = self
            .mu
            .map(|m| open_unit("mu", m))
            .transpose()?
            .unwrap_or(DEFAULT_MU);
        let factor = self.setback_factor.unwrap_or(DEFAULT_SETBACK_FACTOR);
        if !(factor.is_finite() && factor > 1.0) {
            return Err(field(
                "setback_factor",
                format!("must be greater than 1, got {factor}"),
            ));
        }

        let mut edges = Vec::with_capacity(me);
        for (k, e) in self.edges.iter().enumerate() {
            let at = |name: &str| format!("edges[{k}].{name}");
            let direction = vector(&at("direction"), e.direction)?;
            let radius = e
                .radius
                .map(|r| positive(&at("radius"), r))
                .transpose()?
                .unwrap_or(radius);
            let mu =
                e.mu.map(|m| open_unit(&at("mu"), m))
                    .transpose()?
                    .unwrap_or(mu);
            let setback = e.setback.map(|s| positive(&at("setback"), s)).transpose()?;
            let run = e.run.map(|r| positive(&at("run"), r)).transpose()?;
            // Placeholders where missing; filled in once the minimum is known.
            edges.push(EdgeSpec {
                direction,
                radius,
                setback: setback.unwrap_or(f64::NAN),
                mu,
                run: run.unwrap_or(f64::NAN),
            });
        }

        let mut faces = Vec::with_capacity(me);
        for k in 0..me {
            let given = self.faces.get(k);
            let normal = match given.and_then(|f| f.normal) {
                Some(n) => vector(&format!("faces[{k}].normal"), n)?,
                None => {
                    let next = (k + 1) % me;
                    let c = edges[k].direction.cross(edges[next].direction);
                    if c.length() < 1e-9 {
                        return Err(field(
                            format!("faces[{k}].normal"),
                            format!(
                                "missing, and edges {k} and {next} are parallel, so it cannot be derived"
                            ),
                        ));
                    }
                    c.normalize()
                }
            };
            faces.push(FaceSpec {
                normal,
                sides: given.map_or(FaceSides::Auto, |f| f.sides),
            });
        }

        let mut config = VertexConfig {
            vertex,
            edges,
            faces,
            fullness: self.fullness,
            scale_mu: self.scale_mu,
        };
        let placeholder: Vec<bool> = config.edges.iter().map(|e| e.setback.is_nan()).collect();
        if placeholder.iter().any(|&p| p) {
            // The least setbacks do not depend on the setbacks themselves.
            let mut probe = config.clone();
            for e in &mut probe.edges {
                e.setback = 1.0;
                e.run = 1.0;
            }
            let minimum = probe.minimum_setbacks()?;
            for ((e, m), missing) in config.edges.iter_mut().zip(minimum).zip(placeholder) {
                if missing {
                    e.setback = factor * m.max(e.radius);
                }
            }
        }
        for e in &mut config.edges {
            if e.run.is_nan() {
                e.run = e.setback;
            }
        }
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;

    fn minimal() -> &'static str {
        r#"{ "edges": [ {"direction": [-1,0,0]}, {"direction": [0,-1,0]}, {"direction": [0,0,-1]} ] }"#
    }

    #[test]
    fn minimal_spec_is_the_catalog_suitcase() {
        let config = VertexSpec::from_json(minimal())
            .unwrap()
            .to_config()
            .unwrap();
        assert_eq!(config, catalog::example("suitcase").unwrap().config);
    }

    #[test]
    fn every_catalog_example_round_trips() {
        for ex in catalog::examples() {
            let text = VertexSpec::from_config(&ex.config).to_json();
            let back = VertexSpec::from_json(&text).unwrap().to_config().unwrap();
            assert_eq!(back, ex.config, "{}", ex.name);
        }
    }

    #[test]
    fn errors_name_the_field() {
        let err = |text: &str| {
            VertexSpec::from_json(text)
                .and_then(|s| s.to_config())
                .unwrap_err()
                .to_string()
        };
        let edges =
            r#"[{"direction":[-1,0,0]},{"direction":[0,-1,0]},{"direction":[0,0,-1],"radius":-1}]"#;
        assert_eq!(
            err(&format!(r#"{{"edges": {edges}}}"#)),
            "edges[2].radius: must be positive, got -1"
        );
        let e = err(&format!(r#"{{"edges": {edges}, "radius": 0}}"#));
        assert_eq!(e, "radius: must be positive, got 0");
        let e = err(
            r#"{"edges": [{"direction":[1,0,0]},{"direction":[0,1,0]},{"direction":[0,0,0]}]}"#,
        );
        assert_eq!(e, "edges[2].direction: has zero length");
        let e = err(r#"{"edges": [{"direction":[1,0,0]},{"direction":[0,1,0]}]}"#);
        assert!(
            e.starts_with("edges: a vertex needs at least 3 edges"),
            "{e}"
        );
        let e = err(
            r#"{"edges": [{"direction":[-1,0,0]},{"direction":[0,-1,0]},{"direction":[0,0,-1],"mu":1.5}]}"#,
        );
        assert!(
            e.starts_with("edges[2].mu: must be at least 0.001 and below 1"),
            "{e}"
        );
        let e = err(
            r#"{"edges": [{"direction":[-1,0,0]},{"direction":[0,-1,0]},{"direction":[0,0,-1]}], "faces": [{}]}"#,
        );
        assert!(e.starts_with("faces: 3 edges need 3 faces, got 1"), "{e}");
        let e = err(
            r#"{"edges": [{"direction":[-1,0,0]},{"direction":[1,0,0]},{"direction":[0,0,-1]}]}"#,
        );
        assert!(e.starts_with("faces[0].normal: missing"), "{e}");
    }

    #[test]
    fn syntax_errors_and_typos_have_line_and_column() {
        let e = VertexSpec::from_json(
            "{\n  \"edges\": [\n    {\"direction\": [1, 0, 0], \"radiu\": 2}\n  ]\n}",
        )
        .unwrap_err();
        match &e {
            SpecError::Syntax { line, message, .. } => {
                assert_eq!(*line, 3);
                assert!(message.contains("unknown field `radiu`"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let e = VertexSpec::from_json("{\n\"edges\": [,]}").unwrap_err();
        assert!(matches!(e, SpecError::Syntax { line: 2, .. }), "{e:?}");
        let e =
            VertexSpec::from_json(r#"{"edges": [], "faces": [{"sides": "three"}]}"#).unwrap_err();
        assert!(e.to_string().contains("unknown variant `three`"), "{e}");
    }

    #[test]
    fn given_setback_too_small_is_the_blend_error() {
        let text = r#"{"edges": [{"direction":[-1,0,0],"setback":0.5},{"direction":[0,-1,0]},{"direction":[0,0,-1]}]}"#;
        let config = VertexSpec::from_json(text).unwrap().to_config().unwrap();
        assert_eq!(config.edges[0].setback, 0.5);
        assert_eq!(config.edges[0].run, 0.5);
        let e = crate::SetbackVertexBlend::new(&config).unwrap_err();
        assert!(e.to_string().contains("setback 0.5 is too small"), "{e}");
    }
}
