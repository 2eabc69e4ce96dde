//! A boundary model ready for STEP: faces with their exact surfaces and
//! loops of exact curves, vertices welded by position, every edge stored
//! once and used by its faces forwards or backwards.
//!
//! Faces are given as data (a surface and loops of oriented curves, each
//! curve from its start to its end in the loop's direction); the builder
//! finds the shared vertices and edges and checks the topology:
//! in a closed shell every edge is used exactly once in each direction (so
//! the faces close up and are oriented alike), in an open shell at most so.
//! Tests: `tests/brep.rs`.

use crate::error::StepError;
use glam::DVec3;
use rustc_hash::FxHashMap;
use setback_spatch::{RationalBezierCurve, RationalTensorPatch};

/// An exact curve, oriented from its start to its end.
#[derive(Clone, Debug, PartialEq)]
pub enum Curve {
    /// The segment from the first point to the second.
    Line(DVec3, DVec3),
    /// A rational Bezier curve on `[0, 1]`.
    Bezier(RationalBezierCurve),
}

impl Curve {
    /// The point at parameter `t` in `[0, 1]`.
    pub fn point(&self, t: f64) -> DVec3 {
        match self {
            Curve::Line(a, b) => a.lerp(*b, t),
            Curve::Bezier(c) => c.point(t),
        }
    }

    /// The derivative at `t`.
    pub fn derivative(&self, t: f64) -> DVec3 {
        match self {
            Curve::Line(a, b) => *b - *a,
            Curve::Bezier(c) => c.derivative(t),
        }
    }

    /// The same curve walked the other way.
    pub fn reversed(&self) -> Curve {
        match self {
            Curve::Line(a, b) => Curve::Line(*b, *a),
            Curve::Bezier(c) => Curve::Bezier(c.reversed()),
        }
    }
}

/// An exact surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// The plane through `origin` with unit `normal` (the outward side).
    Plane {
        /// A point of the plane.
        origin: DVec3,
        /// Its unit normal.
        normal: DVec3,
    },
    /// A rational tensor-product Bezier patch on `[0, 1]^2`, its normal
    /// `R_u x R_v` the outward side.
    Bezier(RationalTensorPatch),
}

/// A face as given: its surface and loops (outer first), each a list of
/// curves end to end, the face on the left seen from the outward side.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceSpec {
    /// The surface.
    pub surface: Surface,
    /// Outer loop first, then holes.
    pub loops: Vec<Vec<Curve>>,
}

/// One use of an edge in a loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeUse {
    /// Index into [`Shell::edges`].
    pub edge: usize,
    /// Whether the loop walks the edge's curve from its start to its end.
    pub forward: bool,
}

/// An edge: its end vertices and its curve, from `start` to `end`.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    /// Index into [`Shell::vertices`].
    pub start: usize,
    /// Index into [`Shell::vertices`].
    pub end: usize,
    /// The curve.
    pub curve: Curve,
}

/// A face of the built shell.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// The surface.
    pub surface: Surface,
    /// Outer loop first; each a list of edge uses.
    pub loops: Vec<Vec<EdgeUse>>,
}

/// A shell: welded vertices, edges stored once, faces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shell {
    /// Vertex points.
    pub vertices: Vec<DVec3>,
    /// Edges.
    pub edges: Vec<Edge>,
    /// Faces.
    pub faces: Vec<Face>,
    /// Whether every edge is used once in each direction.
    pub closed: bool,
}

/// Points welded on a grid of cells of size `tol`: two points within `tol`
/// are one.
struct Weld {
    tol: f64,
    cells: FxHashMap<[i64; 3], Vec<usize>>,
    points: Vec<DVec3>,
}

impl Weld {
    fn new(tol: f64) -> Self {
        Weld {
            tol,
            cells: FxHashMap::default(),
            points: Vec::new(),
        }
    }

    fn cell(&self, p: DVec3) -> [i64; 3] {
        (p / self.tol).floor().as_i64vec3().to_array()
    }

    /// The index of the point within `tol` of `p`, added if there is none.
    fn index(&mut self, p: DVec3) -> usize {
        let c = self.cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = [c[0] + dx, c[1] + dy, c[2] + dz];
                    if let Some(found) = self.cells.get(&key).and_then(|list| {
                        list.iter()
                            .copied()
                            .find(|&i| self.points[i].distance(p) <= self.tol)
                    }) {
                        return found;
                    }
                }
            }
        }
        let i = self.points.len();
        self.points.push(p);
        self.cells.entry(c).or_default().push(i);
        i
    }
}

/// Builds a [`Shell`] from [`FaceSpec`]s.
pub struct ShellBuilder {
    vertices: Weld,
    middles: Weld,
    /// (lower vertex, higher vertex, welded middle) -> edge.
    edge_of: FxHashMap<(usize, usize, usize), usize>,
    shell: Shell,
}

impl ShellBuilder {
    /// A builder welding points closer than `tol`.
    pub fn new(tol: f64) -> Self {
        ShellBuilder {
            vertices: Weld::new(tol),
            middles: Weld::new(tol),
            edge_of: FxHashMap::default(),
            shell: Shell::default(),
        }
    }

    /// Adds a face; its curves become edge uses (new edges or shared ones).
    pub fn add_face(&mut self, face: FaceSpec) -> Result<(), StepError> {
        let mut loops = Vec::with_capacity(face.loops.len());
        for lp in face.loops {
            let uses = lp
                .into_iter()
                .map(|c| self.edge_use(c))
                .collect::<Result<Vec<_>, _>>()?;
            loops.push(uses);
        }
        self.shell.faces.push(Face {
            surface: face.surface,
            loops,
        });
        Ok(())
    }

    fn edge_use(&mut self, curve: Curve) -> Result<EdgeUse, StepError> {
        let (a, b) = (curve.point(0.0), curve.point(1.0));
        let (start, end) = (self.vertices.index(a), self.vertices.index(b));
        if start == end {
            return Err(StepError::ClosedCurve(a.to_array()));
        }
        let middle = self.middles.index(curve.point(0.5));
        let key = (start.min(end), start.max(end), middle);
        let edges = &mut self.shell.edges;
        let edge = *self.edge_of.entry(key).or_insert_with(|| {
            edges.push(Edge { start, end, curve });
            edges.len() - 1
        });
        Ok(EdgeUse {
            edge,
            forward: self.shell.edges[edge].start == start,
        })
    }

    /// The shell; with `closed`, an error unless every edge is used once in
    /// each direction; otherwise unless no edge is used twice the same way.
    pub fn finish(mut self, closed: bool) -> Result<Shell, StepError> {
        let mut counts = vec![[0usize; 2]; self.shell.edges.len()];
        for u in self
            .shell
            .faces
            .iter()
            .flat_map(|f| f.loops.iter().flatten())
        {
            counts[u.edge][usize::from(!u.forward)] += 1;
        }
        let bad = |c: [usize; 2]| {
            if closed {
                c != [1, 1]
            } else {
                c[0] > 1 || c[1] > 1
            }
        };
        if let Some((e, c)) = counts.iter().enumerate().find(|(_, &c)| bad(c)) {
            let edge = &self.shell.edges[e];
            return Err(StepError::BadEdgeUse {
                from: self.vertices.points[edge.start].to_array(),
                to: self.vertices.points[edge.end].to_array(),
                forward: c[0],
                backward: c[1],
            });
        }
        self.shell.vertices = self.vertices.points;
        self.shell.closed = counts.iter().all(|&c| c == [1, 1]);
        Ok(self.shell)
    }
}
