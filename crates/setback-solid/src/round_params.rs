//! Per-element rounding parameters: radii and shape parameters of single
//! edges, setbacks at single (vertex, edge) ends, and edges asked to stay
//! sharp, read from a JSON file ([`Params::from_json`]).
//!
//! # The file
//!
//! ```json
//! {
//!   "edges": [
//!     { "edge": 12, "radius": 0.25 },
//!     { "edge": [[0, 0, 0], [1, 0, 0]], "radius": 0.05, "mu": 0.25 }
//!   ],
//!   "setbacks": [
//!     { "vertex": 3, "edge": 12, "setback": 0.4 },
//!     { "vertex": [0, 0, 0], "edge": [[0, 0, 0], [0, 0, 1]], "setback": 0.3 }
//!   ],
//!   "sharp": [7, [[1, 1, 0], [1, 1, 1]]]
//! }
//! ```
//!
//! Every key is optional. An **edge** is named by its id in the solid (as
//! errors and notes print them) or by the positions of its two end vertices
//! (in either order); a **vertex** by its id or its position. Positions
//! match the nearest vertex of the solid within `1e-6` of the model's
//! bounding-box diagonal; anything else is an error naming the entry.
//!
//! - `edges[].radius` (> 0) replaces the default radius of that edge;
//!   `edges[].mu` (in [0.001, 1)) its shape parameter (the paper's mu). Either
//!   may be left out.
//! - `setbacks[].setback` (> 0) is the setback of that edge at that vertex
//!   (which must be one of the edge's ends): an explicit value, used as given
//!   or refused, never clamped.
//! - `sharp` lists edges that should stay sharp. Keeping an edge sharp
//!   while rounding its neighbours is not supported by one-S-patch vertex
//!   blends: such a file is refused with
//!   [`crate::RoundError::SharpEdgesUnsupported`].
//!
//! Later entries for the same edge or end replace earlier ones.

use crate::Solid;
use glam::DVec3;
use serde::Deserialize;
use setback_blend::config::MIN_MU;
use std::collections::HashMap;

/// An edge, by id or by the positions of its ends.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum EdgeRef {
    /// The edge id in the solid.
    Id(u32),
    /// The positions of its two ends, in either order.
    Between([[f64; 3]; 2]),
}

/// A vertex, by id or by position.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum VertexRef {
    /// The vertex id in the solid.
    Id(u32),
    /// Its position.
    At([f64; 3]),
}

/// Overrides for one edge.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeParams {
    /// Which edge.
    pub edge: EdgeRef,
    /// Its radius, if not the default.
    #[serde(default)]
    pub radius: Option<f64>,
    /// Its mu, if not the default.
    #[serde(default)]
    pub mu: Option<f64>,
}

/// The setback of one edge at one of its ends.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetbackParams {
    /// The vertex (an end of the edge).
    pub vertex: VertexRef,
    /// The edge.
    pub edge: EdgeRef,
    /// Distance from the vertex along the edge where the edge blend ends.
    pub setback: f64,
}

/// Per-element overrides of [`crate::RoundOptions`]; see the module docs
/// for the file format.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Per-edge radius and mu.
    #[serde(default)]
    pub edges: Vec<EdgeParams>,
    /// Per-(vertex, edge) setbacks.
    #[serde(default)]
    pub setbacks: Vec<SetbackParams>,
    /// Edges to keep sharp (refused: not supported).
    #[serde(default)]
    pub sharp: Vec<EdgeRef>,
}

/// What is wrong with a parameter file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// Not JSON, or not of the format's shape.
    #[error("parameter file, line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// An entry names an edge or vertex the solid does not have.
    #[error("parameter file, {entry}: {what}")]
    Unknown {
        /// Which entry, e.g. `edges[2]`.
        entry: String,
        /// What does not exist.
        what: String,
    },
    /// A value out of range.
    #[error("parameter file, {entry}: {what}")]
    BadValue {
        /// Which entry.
        entry: String,
        /// What is wrong.
        what: String,
    },
}

/// Parameters resolved against a solid: solid ids only.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResolvedParams {
    /// Radius per edge id.
    pub radius: HashMap<u32, f64>,
    /// Mu per edge id.
    pub mu: HashMap<u32, f64>,
    /// Setback per (vertex id, edge id).
    pub setback: HashMap<(u32, u32), f64>,
    /// Edge ids asked to stay sharp, sorted.
    pub sharp: Vec<u32>,
}

impl Params {
    /// Parses a parameter file's text.
    pub fn from_json(text: &str) -> Result<Params, ParamsError> {
        serde_json::from_str(text).map_err(|e| ParamsError::Syntax {
            line: e.line(),
            column: e.column(),
            message: setback_blend::exact::json_reason(&e),
        })
    }

    /// Whether there is nothing in it.
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty() && self.setbacks.is_empty() && self.sharp.is_empty()
    }

    /// Resolves every reference against `solid` and checks every value.
    pub fn resolve(&self, solid: &Solid) -> Result<ResolvedParams, ParamsError> {
        let tol = 1e-6 * solid.bounding_box().diagonal();
        let mut out = ResolvedParams::default();
        for (i, e) in self.edges.iter().enumerate() {
            let entry = format!("edges[{i}]");
            let id = resolve_edge(solid, &e.edge, tol, &entry)?;
            if let Some(r) = e.radius {
                if !(r.is_finite() && r > 0.0) {
                    return Err(bad(&entry, format!("radius {r} must be a positive number")));
                }
                out.radius.insert(id, r);
            }
            if let Some(mu) = e.mu {
                if !(MIN_MU..1.0).contains(&mu) {
                    return Err(bad(&entry, format!("mu {mu} must be in [{MIN_MU}, 1)")));
                }
                out.mu.insert(id, mu);
            }
        }
        for (i, s) in self.setbacks.iter().enumerate() {
            let entry = format!("setbacks[{i}]");
            let edge = resolve_edge(solid, &s.edge, tol, &entry)?;
            let vertex = resolve_vertex(solid, &s.vertex, tol, &entry)?;
            let ends = solid.edges()[edge as usize];
            if vertex != ends.a && vertex != ends.b {
                return Err(bad(
                    &entry,
                    format!(
                        "vertex {vertex} is not an end of edge {edge} (vertices {} and {})",
                        ends.a, ends.b
                    ),
                ));
            }
            if !(s.setback.is_finite() && s.setback > 0.0) {
                return Err(bad(
                    &entry,
                    format!("setback {} must be a positive number", s.setback),
                ));
            }
            out.setback.insert((vertex, edge), s.setback);
        }
        for (i, e) in self.sharp.iter().enumerate() {
            out.sharp
                .push(resolve_edge(solid, e, tol, &format!("sharp[{i}]"))?);
        }
        out.sharp.sort_unstable();
        out.sharp.dedup();
        Ok(out)
    }
}

fn bad(entry: &str, what: String) -> ParamsError {
    ParamsError::BadValue {
        entry: entry.into(),
        what,
    }
}

fn resolve_vertex(solid: &Solid, v: &VertexRef, tol: f64, entry: &str) -> Result<u32, ParamsError> {
    match v {
        VertexRef::Id(id) if (*id as usize) < solid.vertices().len() => Ok(*id),
        VertexRef::Id(id) => Err(ParamsError::Unknown {
            entry: entry.into(),
            what: format!("no vertex {id} (the solid has {})", solid.vertices().len()),
        }),
        VertexRef::At(p) => {
            let p = DVec3::from_array(*p);
            let nearest = solid
                .vertices()
                .iter()
                .enumerate()
                .map(|(i, q)| (i, (*q - p).length()))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match nearest {
                Some((i, d)) if d <= tol => Ok(i as u32),
                _ => Err(ParamsError::Unknown {
                    entry: entry.into(),
                    what: format!("no vertex at {p} (within {tol:.3e})"),
                }),
            }
        }
    }
}

fn resolve_edge(solid: &Solid, e: &EdgeRef, tol: f64, entry: &str) -> Result<u32, ParamsError> {
    match e {
        EdgeRef::Id(id) if (*id as usize) < solid.edges().len() => Ok(*id),
        EdgeRef::Id(id) => Err(ParamsError::Unknown {
            entry: entry.into(),
            what: format!("no edge {id} (the solid has {})", solid.edges().len()),
        }),
        EdgeRef::Between([p, q]) => {
            let a = resolve_vertex(solid, &VertexRef::At(*p), tol, entry)?;
            let b = resolve_vertex(solid, &VertexRef::At(*q), tol, entry)?;
            solid
                .edge_between(a, b)
                .ok_or_else(|| ParamsError::Unknown {
                    entry: entry.into(),
                    what: format!("vertices {a} and {b} are not joined by an edge"),
                })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn parses_and_resolves() {
        let cube = Solid::from_soup(&shapes::cube(1.0)).unwrap();
        let text = r#"{
            "edges": [ { "edge": 0, "radius": 0.2 },
                       { "edge": [[0,0,0],[1,0,0]], "mu": 0.25 } ],
            "setbacks": [ { "vertex": [0,0,0], "edge": [[1,0,0],[0,0,0]], "setback": 0.3 } ]
        }"#;
        let p = Params::from_json(text).unwrap();
        let r = p.resolve(&cube).unwrap();
        assert_eq!(r.radius[&0], 0.2);
        let origin = cube
            .vertices()
            .iter()
            .position(|&v| v == DVec3::ZERO)
            .unwrap() as u32;
        let x = cube.vertices().iter().position(|&v| v == DVec3::X).unwrap() as u32;
        let e = cube.edge_between(origin, x).unwrap();
        assert_eq!(r.mu[&e], 0.25);
        assert_eq!(r.setback[&(origin, e)], 0.3);
    }

    #[test]
    fn errors_name_the_entry() {
        let cube = Solid::from_soup(&shapes::cube(1.0)).unwrap();
        let err = Params::from_json(r#"{"edges": [{"edge": 99, "radius": 1}]}"#)
            .unwrap()
            .resolve(&cube)
            .unwrap_err();
        assert!(err.to_string().contains("edges[0]"), "{err}");
        let err = Params::from_json(
            r#"{"setbacks": [{"vertex": [0,0,0], "edge": [[1,1,1],[1,1,0]], "setback": 1}]}"#,
        )
        .unwrap()
        .resolve(&cube)
        .unwrap_err();
        assert!(err.to_string().contains("not an end"), "{err}");
        let err = Params::from_json(r#"{"edges": [{"edge": [[0,0,0],[1,1,1]]}]}"#)
            .unwrap()
            .resolve(&cube)
            .unwrap_err();
        assert!(err.to_string().contains("not joined"), "{err}");
        let err = Params::from_json(r#"{"edge": []}"#).unwrap_err();
        assert!(matches!(err, ParamsError::Syntax { .. }), "{err}");
        let err = Params::from_json(r#"{"edges": [{"edge": 1, "radius": -1}]}"#)
            .unwrap()
            .resolve(&cube)
            .unwrap_err();
        assert!(err.to_string().contains("positive"), "{err}");
    }
}
