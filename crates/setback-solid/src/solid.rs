//! [`Solid`]: a validated boundary model of a polyhedral solid, with planar
//! faces (one outer loop, any holes), edges that know their two faces and
//! convexity, and the counter-clockwise ring of edges and faces around each
//! vertex. Built by [`Solid::from_soup`] (see [`crate::build`]).

use crate::merge::MergedFace;
use crate::polygon::newell;
use crate::{BoundingBox, BuildWarning, SolidError};
use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

/// A closed, oriented, 2-manifold polyhedral solid, possibly of several
/// shells (separate bodies, or cavities inside a body).
///
/// Vertices are only the true corners: points where three or more faces
/// meet. Every edge separates two different, non-coplanar faces.
#[derive(Clone, Debug)]
pub struct Solid {
    vertices: Vec<DVec3>,
    faces: Vec<Face>,
    edges: Vec<Edge>,
    rings: Vec<VertexRing>,
    face_shell: Vec<u32>,
    shell_count: usize,
    warnings: Vec<BuildWarning>,
    /// Edge id by (from, to) vertex pair, both directions.
    edge_index: HashMap<(u32, u32), u32>,
}

/// A planar face of a [`Solid`].
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Unit normal pointing out of the solid.
    pub normal: DVec3,
    /// The plane is `normal · p = offset`.
    pub offset: f64,
    /// Loops of vertex ids: the outer boundary first, counter-clockwise seen
    /// from outside (the face is on the left of each edge), then the holes,
    /// which therefore run clockwise.
    pub loops: Vec<Vec<u32>>,
    /// The soup polygons this face was merged from.
    pub source_polygons: Vec<u32>,
}

impl Face {
    /// The outer boundary loop.
    pub fn outer(&self) -> &[u32] {
        &self.loops[0]
    }

    /// The hole loops.
    pub fn holes(&self) -> &[Vec<u32>] {
        &self.loops[1..]
    }
}

/// An edge of a [`Solid`]: a straight segment between two faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// Start vertex.
    pub a: u32,
    /// End vertex.
    pub b: u32,
    /// `[left, right]` seen from outside looking along `a → b`: the left
    /// face's loop runs `a → b`, the right face's `b → a`.
    pub faces: [u32; 2],
    /// Whether the solid's interior angle at the edge is below pi (an
    /// outside corner); `false` for an inside corner (a concave edge).
    pub convex: bool,
    /// The interior dihedral angle, in (0, 2 pi): measured through the
    /// material, between the two faces.
    pub dihedral: f64,
}

impl Edge {
    /// The vertex at the other end from `v`.
    pub fn other(&self, v: u32) -> u32 {
        if v == self.a {
            self.b
        } else {
            self.a
        }
    }
}

/// The edges and faces around one vertex, counter-clockwise seen from
/// outside: `faces[i]` lies between `edges[i]` and `edges[i + 1]` (cyclically).
/// A face appears twice if its boundary passes through the vertex twice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VertexRing {
    /// Edge ids.
    pub edges: Vec<u32>,
    /// Face ids, `faces[i]` between `edges[i]` and `edges[i + 1]`.
    pub faces: Vec<u32>,
}

/// The geometry around one vertex ([`Solid::vertex_star`]), in the order of
/// its [`VertexRing`].
#[derive(Clone, Debug, PartialEq)]
pub struct VertexStar {
    /// The vertex.
    pub vertex: u32,
    /// Its position.
    pub position: DVec3,
    /// Its edges, counter-clockwise seen from outside.
    pub edges: Vec<StarEdge>,
    /// Its faces: `faces[i]` between `edges[i]` and `edges[i + 1]`.
    pub faces: Vec<StarFace>,
}

/// An edge seen from one of its vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarEdge {
    /// Edge id.
    pub edge: u32,
    /// The vertex at the other end.
    pub other: u32,
    /// Unit vector from the vertex along the edge.
    pub direction: DVec3,
    /// As [`Edge::convex`].
    pub convex: bool,
}

/// A face seen from one of its corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarFace {
    /// Face id.
    pub face: u32,
    /// The face's angle at the corner, in (0, 2 pi): above pi for a reflex corner.
    pub corner_angle: f64,
}

/// Where a directed loop edge sits: (face, loop, position in loop).
type Corner = (u32, u32, u32);

impl Solid {
    /// Builds the edges, rings and shells of merged faces whose vertex ids
    /// index `positions`; unused positions are dropped and ids renumbered.
    pub(crate) fn assemble(
        positions: &[DVec3],
        merged: Vec<MergedFace>,
        warnings: Vec<BuildWarning>,
    ) -> Result<Solid, SolidError> {
        let mut new_id = vec![u32::MAX; positions.len()];
        let mut vertices = Vec::new();
        for f in &merged {
            for &v in f.loops.iter().flatten() {
                if new_id[v as usize] == u32::MAX {
                    new_id[v as usize] = vertices.len() as u32;
                    vertices.push(positions[v as usize]);
                }
            }
        }
        let faces: Vec<Face> = merged
            .into_iter()
            .map(|f| {
                let loops: Vec<Vec<u32>> = f
                    .loops
                    .iter()
                    .map(|l| l.iter().map(|&v| new_id[v as usize]).collect())
                    .collect();
                let corners = loops.iter().flatten().map(|&v| f.normal.dot(vertices[v as usize]));
                let offset = corners.sum::<f64>() / loops.iter().map(Vec::len).sum::<usize>() as f64;
                Face {
                    normal: f.normal,
                    offset,
                    loops,
                    source_polygons: f.polygons,
                }
            })
            .collect();

        let broken = |f: usize, reason: &str| SolidError::InvalidMergedFace {
            polygon: faces[f].source_polygons[0],
            reason: reason.to_owned(),
        };
        let mut corner_of: HashMap<(u32, u32), Corner> = HashMap::new();
        for (f, face) in faces.iter().enumerate() {
            for (l, lp) in face.loops.iter().enumerate() {
                for k in 0..lp.len() {
                    let key = (lp[k], lp[(k + 1) % lp.len()]);
                    if corner_of.insert(key, (f as u32, l as u32, k as u32)).is_some() {
                        return Err(broken(f, "an edge is traversed twice after merging"));
                    }
                }
            }
        }

        let mut edges = Vec::new();
        let mut edge_index = HashMap::with_capacity(corner_of.len());
        for (f, face) in faces.iter().enumerate() {
            for lp in &face.loops {
                for k in 0..lp.len() {
                    let (a, b) = (lp[k], lp[(k + 1) % lp.len()]);
                    if edge_index.contains_key(&(a, b)) {
                        continue;
                    }
                    let Some(&(right, _, _)) = corner_of.get(&(b, a)) else {
                        return Err(broken(f, "an edge lost its twin after merging"));
                    };
                    if right as usize == f {
                        return Err(broken(f, "an edge has the same face on both sides"));
                    }
                    let id = edges.len() as u32;
                    edge_index.insert((a, b), id);
                    edge_index.insert((b, a), id);
                    let (left, right_face) = (&faces[f], &faces[right as usize]);
                    let d = (vertices[b as usize] - vertices[a as usize]).normalize();
                    let phi = d
                        .dot(left.normal.cross(right_face.normal))
                        .atan2(left.normal.dot(right_face.normal));
                    edges.push(Edge {
                        a,
                        b,
                        faces: [f as u32, right],
                        convex: phi > 0.0,
                        dihedral: PI - phi,
                    });
                }
            }
        }

        // Rings: from the loop edge v → w of face f, the next edge
        // counter-clockwise is v → u, u being v's predecessor in that loop.
        let mut first_corner: Vec<Option<Corner>> = vec![None; vertices.len()];
        for (f, face) in faces.iter().enumerate() {
            for (l, lp) in face.loops.iter().enumerate() {
                for (k, &v) in lp.iter().enumerate() {
                    first_corner[v as usize].get_or_insert((f as u32, l as u32, k as u32));
                }
            }
        }
        let mut rings = Vec::with_capacity(vertices.len());
        for (v, start) in first_corner.iter().enumerate() {
            let start = start.expect("every vertex lies on a loop");
            let mut ring = VertexRing {
                edges: Vec::new(),
                faces: Vec::new(),
            };
            let mut at = start;
            loop {
                let (f, l, k) = at;
                let lp = &faces[f as usize].loops[l as usize];
                let n = lp.len();
                let w = lp[(k as usize + 1) % n];
                let u = lp[(k as usize + n - 1) % n];
                ring.edges.push(edge_index[&(v as u32, w)]);
                ring.faces.push(f);
                at = corner_of[&(v as u32, u)];
                if at == start {
                    break;
                }
                if ring.edges.len() > edges.len() {
                    return Err(broken(f as usize, "the faces around a vertex do not close"));
                }
            }
            rings.push(ring);
        }

        let (face_shell, shell_count) = shells_of_faces(faces.len(), &edges);
        Ok(Solid {
            vertices,
            faces,
            edges,
            rings,
            face_shell,
            shell_count,
            warnings,
            edge_index,
        })
    }

    /// Vertex positions.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// The faces.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// The edges.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The edges and faces around vertex `v`, counter-clockwise seen from
    /// outside. Panics if `v` is out of range.
    pub fn ring(&self, v: u32) -> &VertexRing {
        &self.rings[v as usize]
    }

    /// What was repaired while building: welded duplicate vertices, shells
    /// turned the right way out.
    pub fn warnings(&self) -> &[BuildWarning] {
        &self.warnings
    }

    /// The edge between vertices `a` and `b`, in either direction.
    pub fn edge_between(&self, a: u32, b: u32) -> Option<u32> {
        self.edge_index.get(&(a, b)).copied()
    }

    /// Number of shells: connected closed surfaces (separate bodies and cavities).
    pub fn shell_count(&self) -> usize {
        self.shell_count
    }

    /// The shell of face `f`.
    pub fn shell_of_face(&self, f: u32) -> u32 {
        self.face_shell[f as usize]
    }

    /// Directions, faces, corner angles and convexity around vertex `v`.
    /// Panics if `v` is out of range.
    ///
    /// ```
    /// use setback_solid::{shapes, Solid};
    /// let cube = Solid::from_soup(&shapes::cube(1.0)).unwrap();
    /// let star = cube.vertex_star(0);
    /// assert_eq!(star.edges.len(), 3);
    /// assert!(star.faces.iter().all(|f| (f.corner_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12));
    /// ```
    pub fn vertex_star(&self, v: u32) -> VertexStar {
        let ring = &self.rings[v as usize];
        let position = self.vertices[v as usize];
        let edges: Vec<StarEdge> = ring
            .edges
            .iter()
            .map(|&e| {
                let edge = &self.edges[e as usize];
                let other = edge.other(v);
                StarEdge {
                    edge: e,
                    other,
                    direction: (self.vertices[other as usize] - position).normalize(),
                    convex: edge.convex,
                }
            })
            .collect();
        let faces = ring
            .faces
            .iter()
            .enumerate()
            .map(|(i, &f)| {
                let n = self.faces[f as usize].normal;
                let (d0, d1) = (edges[i].direction, edges[(i + 1) % edges.len()].direction);
                let mut angle = n.dot(d0.cross(d1)).atan2(d0.dot(d1));
                if angle <= 0.0 {
                    angle += TAU;
                }
                StarFace {
                    face: f,
                    corner_angle: angle,
                }
            })
            .collect();
        VertexStar {
            vertex: v,
            position,
            edges,
            faces,
        }
    }

    /// Number of hole loops over all faces.
    pub fn hole_count(&self) -> usize {
        self.faces.iter().map(|f| f.loops.len() - 1).sum()
    }

    /// Euler characteristic of the surface, `V - E + F - H` with `H` the
    /// number of hole loops (a face with `h` holes counts `1 - h`). By the
    /// Euler–Poincaré formula it equals `2 (S - G)` for `S` shells of total
    /// genus `G`: 2 for a cube, -8 for a level-1 Menger sponge (genus 5).
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices.len() as i64 - self.edges.len() as i64 + self.faces.len() as i64
            - self.hole_count() as i64
    }

    /// Total genus (number of handles, "through holes") of all shells.
    pub fn genus(&self) -> i64 {
        (2 * self.shell_count as i64 - self.euler_characteristic()) / 2
    }

    /// Area of face `f` (holes subtracted).
    pub fn face_area(&self, f: u32) -> f64 {
        let face = &self.faces[f as usize];
        let twice: DVec3 = face.loops.iter().map(|l| newell(&self.loop_points(l))).sum();
        twice.dot(face.normal) / 2.0
    }

    /// Total surface area.
    pub fn surface_area(&self) -> f64 {
        (0..self.faces.len() as u32).map(|f| self.face_area(f)).sum()
    }

    /// Enclosed volume (cavities subtracted), by the divergence theorem.
    pub fn volume(&self) -> f64 {
        let c = self.bounding_box().center();
        let sum: f64 = (0..self.faces.len() as u32)
            .map(|f| {
                let face = &self.faces[f as usize];
                (face.offset - face.normal.dot(c)) * self.face_area(f)
            })
            .sum();
        sum / 3.0
    }

    /// The box around all vertices.
    pub fn bounding_box(&self) -> BoundingBox {
        BoundingBox::from_points(self.vertices.iter().copied()).expect("a solid has vertices")
    }

    fn loop_points(&self, l: &[u32]) -> Vec<DVec3> {
        l.iter().map(|&v| self.vertices[v as usize]).collect()
    }
}

/// Connected components of faces joined by edges.
fn shells_of_faces(face_count: usize, edges: &[Edge]) -> (Vec<u32>, usize) {
    let mut parent: Vec<u32> = (0..face_count as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for e in edges {
        let (a, b) = (find(&mut parent, e.faces[0]), find(&mut parent, e.faces[1]));
        parent[a.max(b) as usize] = a.min(b);
    }
    let mut id = vec![u32::MAX; face_count];
    let mut shell = vec![0; face_count];
    let mut count = 0;
    for f in 0..face_count {
        let root = find(&mut parent, f as u32) as usize;
        if id[root] == u32::MAX {
            id[root] = count;
            count += 1;
        }
        shell[f] = id[root];
    }
    (shell, count as usize)
}
