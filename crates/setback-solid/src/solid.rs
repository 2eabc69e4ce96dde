//! [`Solid`]: a validated boundary model of a polyhedral solid, with planar
//! faces (one outer loop, any holes), edges that know their two faces and
//! convexity, and the counter-clockwise ring of edges and faces around each
//! vertex. Built by [`Solid::from_soup`] (see [`crate::build`]).

use crate::heal::Healing;
use crate::merge::MergedFace;
use crate::polygon::newell;
use crate::{BoundingBox, BuildWarning, SolidError};
use glam::DVec3;
use rustc_hash::FxHashMap;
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
    edge_index: FxHashMap<(u32, u32), u32>,
    /// Per vertex: its index in the soup it was built from.
    source_vertices: Vec<u32>,
    /// The input tolerance it was built with.
    input_tolerance: f64,
    /// What healing did.
    healing: Healing,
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
        let mut source_vertices = Vec::new();
        for f in &merged {
            for &v in f.loops.iter().flatten() {
                if new_id[v as usize] == u32::MAX {
                    new_id[v as usize] = vertices.len() as u32;
                    vertices.push(positions[v as usize]);
                    source_vertices.push(v);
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
                let corners = loops
                    .iter()
                    .flatten()
                    .map(|&v| f.normal.dot(vertices[v as usize]));
                let offset =
                    corners.sum::<f64>() / loops.iter().map(Vec::len).sum::<usize>() as f64;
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
        let mut corner_of: FxHashMap<(u32, u32), Corner> = FxHashMap::default();
        for (f, face) in faces.iter().enumerate() {
            for (l, lp) in face.loops.iter().enumerate() {
                for k in 0..lp.len() {
                    let key = (lp[k], lp[(k + 1) % lp.len()]);
                    if corner_of
                        .insert(key, (f as u32, l as u32, k as u32))
                        .is_some()
                    {
                        return Err(broken(f, "an edge is traversed twice after merging"));
                    }
                }
            }
        }

        let mut edges = Vec::new();
        let mut edge_index = FxHashMap::default();
        edge_index.reserve(corner_of.len());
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
            source_vertices,
            input_tolerance: 0.0,
            healing: Healing::default(),
        })
    }

    /// `solid` again with its vertices at `points` (indexed by its vertex
    /// ids) and its faces as `merged`: the same topology and numbering.
    pub(crate) fn assemble_again(
        solid: &Solid,
        points: &[DVec3],
        merged: Vec<MergedFace>,
    ) -> Result<Solid, SolidError> {
        let mut rebuilt = Solid::assemble(points, merged, solid.warnings.clone())?;
        debug_assert!(rebuilt
            .source_vertices
            .iter()
            .enumerate()
            .all(|(i, &v)| i as u32 == v));
        rebuilt.source_vertices = solid.source_vertices.clone();
        rebuilt.input_tolerance = solid.input_tolerance;
        Ok(rebuilt)
    }

    /// Records the input tolerance and what healing did.
    pub(crate) fn set_build_record(&mut self, input_tolerance: f64, healing: Healing) {
        self.input_tolerance = input_tolerance;
        self.healing = healing;
    }

    /// The index in the soup of vertex `v` (of exactly coincident or welded
    /// soup vertices, the lowest). Panics if `v` is out of range.
    pub fn source_vertex(&self, v: u32) -> u32 {
        self.source_vertices[v as usize]
    }

    /// The input tolerance the solid was built with, in model units
    /// ([`crate::tolerance`]).
    pub fn input_tolerance(&self) -> f64 {
        self.input_tolerance
    }

    /// What healing to exact planes did ([`crate::heal`]).
    pub fn healing(&self) -> Healing {
        self.healing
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
        let twice: DVec3 = face
            .loops
            .iter()
            .map(|l| newell(&self.loop_points(l)))
            .sum();
        twice.dot(face.normal) / 2.0
    }

    /// Total surface area.
    pub fn surface_area(&self) -> f64 {
        (0..self.faces.len() as u32)
            .map(|f| self.face_area(f))
            .sum()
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
    for (f, shell) in shell.iter_mut().enumerate() {
        let root = find(&mut parent, f as u32) as usize;
        if id[root] == u32::MAX {
            id[root] = count;
            count += 1;
        }
        *shell = id[root];
    }
    (shell, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{shapes, PolygonSoup};
    use glam::DVec2;
    use std::f64::consts::FRAC_PI_2;

    fn build(soup: &PolygonSoup) -> Solid {
        Solid::from_soup(soup).unwrap_or_else(|e| panic!("{e}"))
    }

    fn counts(s: &Solid) -> (usize, usize, usize) {
        (s.vertices().len(), s.edges().len(), s.faces().len())
    }

    /// Euler characteristic of the soup itself (every polygon a disk).
    fn soup_euler(soup: &PolygonSoup) -> i64 {
        let mut edges = std::collections::HashSet::new();
        for p in &soup.polygons {
            for k in 0..p.len() {
                let (a, b) = (p[k], p[(k + 1) % p.len()]);
                edges.insert((a.min(b), a.max(b)));
            }
        }
        let used: std::collections::HashSet<u32> =
            soup.polygons.iter().flatten().copied().collect();
        used.len() as i64 - edges.len() as i64 + soup.polygons.len() as i64
    }

    /// Checks every structural promise of a solid.
    fn check_invariants(s: &Solid) {
        let tol = 1e-9 * s.bounding_box().diagonal();
        let loop_has = |f: u32, a: u32, b: u32| {
            s.faces[f as usize]
                .loops
                .iter()
                .any(|l| (0..l.len()).any(|k| l[k] == a && l[(k + 1) % l.len()] == b))
        };
        for (f, face) in s.faces().iter().enumerate() {
            assert!((face.normal.length() - 1.0).abs() < 1e-12);
            for &v in face.loops.iter().flatten() {
                assert!((face.normal.dot(s.vertices[v as usize]) - face.offset).abs() <= tol);
            }
            for (i, l) in face.loops.iter().enumerate() {
                let pts: Vec<DVec3> = l.iter().map(|&v| s.vertices[v as usize]).collect();
                let a = newell(&pts).dot(face.normal);
                assert!(if i == 0 { a > 0.0 } else { a < 0.0 }, "face {f} loop {i}");
            }
            assert!(s.face_area(f as u32) > 0.0);
        }
        for e in s.edges() {
            assert!(loop_has(e.faces[0], e.a, e.b) && loop_has(e.faces[1], e.b, e.a));
            assert!(e.dihedral > 0.0 && e.dihedral < TAU && (e.dihedral - PI).abs() > 1e-6);
            assert_eq!(e.convex, e.dihedral < PI);
            assert_eq!(s.edge_between(e.b, e.a), s.edge_between(e.a, e.b));
        }
        let mut corners = 0;
        for v in 0..s.vertices().len() as u32 {
            let ring = s.ring(v);
            let n = ring.edges.len();
            assert!(n >= 3, "vertex {v} has {n} edges");
            assert_eq!(ring.faces.len(), n);
            corners += n;
            let star = s.vertex_star(v);
            for i in 0..n {
                let (e0, e1) = (star.edges[i], star.edges[(i + 1) % n]);
                // Face i lies between edges i and i + 1: its loop leaves v
                // along edge i and arrives along edge i + 1.
                assert!(loop_has(ring.faces[i], v, e0.other));
                assert!(loop_has(ring.faces[i], e1.other, v));
                assert!(star.faces[i].corner_angle > 0.0 && star.faces[i].corner_angle < TAU);
            }
        }
        assert_eq!(
            corners,
            s.faces()
                .iter()
                .flat_map(|f| &f.loops)
                .map(Vec::len)
                .sum::<usize>()
        );
        assert_eq!(s.euler_characteristic() % 2, 0);
    }

    #[test]
    fn cube() {
        let s = build(&shapes::cube(1.0));
        check_invariants(&s);
        assert_eq!(counts(&s), (8, 12, 6));
        assert!(s
            .edges()
            .iter()
            .all(|e| e.convex && (e.dihedral - FRAC_PI_2).abs() < 1e-12));
        assert_eq!(
            (s.euler_characteristic(), s.genus(), s.shell_count()),
            (2, 0, 1)
        );
        assert!((s.volume() - 1.0).abs() < 1e-12 && (s.surface_area() - 6.0).abs() < 1e-12);
        for v in 0..8 {
            let star = s.vertex_star(v);
            assert_eq!(star.edges.len(), 3);
            // Counter-clockwise seen from outside (from the corner's outward diagonal).
            let out = star.position - DVec3::splat(0.5);
            for i in 0..3 {
                let (d0, d1) = (star.edges[i].direction, star.edges[(i + 1) % 3].direction);
                assert!(d0.cross(d1).dot(out) > 0.0);
                assert!((star.faces[i].corner_angle - FRAC_PI_2).abs() < 1e-12);
            }
        }
        let b = s.bounding_box();
        assert_eq!((b.min, b.max), (DVec3::ZERO, DVec3::ONE));
    }

    #[test]
    fn triangulated_cube_from_stl_merges_to_six_faces() {
        for bytes in [
            shapes::cube(1.0).to_stl_binary(),
            shapes::cube(1.0).to_stl_ascii().into_bytes(),
        ] {
            let soup = crate::stl::read(&bytes).unwrap();
            assert_eq!(soup.polygons.len(), 12);
            let s = build(&soup);
            check_invariants(&s);
            assert_eq!(counts(&s), (8, 12, 6));
            assert!(s
                .faces()
                .iter()
                .all(|f| f.source_polygons.len() == 2 && f.loops[0].len() == 4));
        }
    }

    #[test]
    fn straight_vertices_between_two_faces_are_dropped() {
        // Two unit cubes side by side: the four corners where they meet lie
        // on straight edges of the 2 x 1 x 1 box.
        let soup = shapes::polycube(&[[0, 0, 0], [1, 0, 0]]);
        assert_eq!(soup.vertices.len(), 12);
        let s = build(&soup);
        check_invariants(&s);
        assert_eq!(counts(&s), (8, 12, 6));
        assert!((s.volume() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn l_bracket_has_a_concave_edge_and_reflex_corners() {
        let s = build(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0));
        check_invariants(&s);
        assert_eq!(counts(&s), (12, 18, 8));
        let concave: Vec<&Edge> = s.edges().iter().filter(|e| !e.convex).collect();
        assert_eq!(concave.len(), 1);
        assert!((concave[0].dihedral - 3.0 * FRAC_PI_2).abs() < 1e-12);
        let inner = concave[0].a;
        assert_eq!(s.vertices()[inner as usize].truncate(), DVec2::splat(0.5));
        let star = s.vertex_star(inner);
        let reflex: Vec<f64> = star
            .faces
            .iter()
            .map(|f| f.corner_angle)
            .filter(|&a| a > PI)
            .collect();
        assert_eq!(reflex.len(), 1);
        assert!((reflex[0] - 3.0 * FRAC_PI_2).abs() < 1e-12);
        assert_eq!(star.edges.iter().filter(|e| !e.convex).count(), 1);
        assert!((s.volume() - (3.0 * 0.5 + 1.5 * 0.5)).abs() < 1e-12);
    }

    #[test]
    fn plate_with_post_has_a_face_with_a_hole() {
        let soup = shapes::plate_with_post(4.0, 1.0, 2.0, 3.0);
        let s = build(&soup);
        check_invariants(&s);
        assert_eq!(counts(&s), (16, 24, 11));
        let holed: Vec<&Face> = s.faces().iter().filter(|f| f.loops.len() > 1).collect();
        assert_eq!(holed.len(), 1);
        assert_eq!(holed[0].normal, DVec3::Z);
        assert_eq!((holed[0].loops[0].len(), holed[0].loops[1].len()), (4, 4));
        assert_eq!(s.hole_count(), 1);
        assert_eq!(s.euler_characteristic(), 2);
        assert_eq!(s.edges().iter().filter(|e| !e.convex).count(), 4);
        assert!((s.volume() - (16.0 + 12.0)).abs() < 1e-12);
    }

    #[test]
    fn face_touching_itself_at_a_vertex() {
        let s = build(&crate::shapes::touching_pockets());
        check_invariants(&s);
        assert_eq!(counts(&s), (17, 28, 14));
        // The two openings form one hole loop, a figure eight through P.
        let top = s.faces().iter().position(|f| f.normal == DVec3::Z).unwrap() as u32;
        let face = &s.faces()[top as usize];
        assert_eq!(face.loops.len(), 2);
        assert_eq!(face.loops[1].len(), 8);
        assert_eq!(s.euler_characteristic(), 2);
        assert!((s.face_area(top) - 14.0).abs() < 1e-12);
        // Around P the top face comes twice, between the pockets' walls.
        let p = s
            .vertices()
            .iter()
            .position(|&v| v == DVec3::new(2.0, 2.0, 0.0))
            .unwrap() as u32;
        let ring = s.ring(p);
        assert_eq!(ring.faces.len(), 6);
        assert_eq!(ring.faces.iter().filter(|&&f| f == top).count(), 2);
        let star = s.vertex_star(p);
        let top_angles: Vec<f64> = star
            .faces
            .iter()
            .filter(|f| f.face == top)
            .map(|f| f.corner_angle)
            .collect();
        assert!(
            top_angles.iter().all(|a| (a - FRAC_PI_2).abs() < 1e-12),
            "{top_angles:?}"
        );
        assert!((s.volume() - (32.0 - 2.0 / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn pyramids() {
        for n in 3..=12 {
            let s = build(&shapes::regular_pyramid(n, 1.0, 1.5));
            check_invariants(&s);
            assert_eq!(counts(&s), (n + 1, 2 * n, n + 1), "n = {n}");
            assert!(s.edges().iter().all(|e| e.convex));
            let degrees: Vec<usize> = (0..=n as u32).map(|v| s.ring(v).edges.len()).collect();
            let base_corners = degrees.iter().filter(|&&d| d == 3).count();
            assert_eq!(base_corners, if n == 3 { 4 } else { n });
            assert!(degrees.contains(&n));
            assert_eq!(s.euler_characteristic(), 2);
        }
    }

    #[test]
    fn pyramid_over_a_star() {
        // A five-pointed star base (non-convex): five concave side edges.
        let outer = shapes::regular_polygon(5, 2.0);
        let inner = shapes::regular_polygon(10, 0.8);
        let base: Vec<DVec2> = (0..10)
            .map(|i| if i % 2 == 0 { outer[i / 2] } else { inner[i] })
            .collect();
        let s = build(&shapes::pyramid(&base, DVec3::new(0.0, 0.0, 1.0)));
        check_invariants(&s);
        assert_eq!(counts(&s), (11, 20, 11));
        assert_eq!(s.edges().iter().filter(|e| !e.convex).count(), 5);
        let bottom = s
            .faces()
            .iter()
            .position(|f| f.normal == -DVec3::Z)
            .unwrap() as u32;
        let reflex = (0..11)
            .flat_map(|v| s.vertex_star(v).faces)
            .filter(|f| f.face == bottom && f.corner_angle > PI)
            .count();
        assert_eq!(reflex, 5);
    }

    #[test]
    fn extruded_profiles() {
        let s = build(&shapes::stepped_block(4, 1.0, 0.5, 2.0));
        check_invariants(&s);
        assert_eq!(s.edges().iter().filter(|e| !e.convex).count(), 3);
        assert_eq!(s.faces().len(), 2 + 10);
        let s = build(&shapes::plus_prism(2.0, 1.0, 0.5));
        check_invariants(&s);
        assert_eq!(counts(&s), (24, 36, 14));
        assert_eq!(s.edges().iter().filter(|e| !e.convex).count(), 4);
        assert!((s.volume() - 3.5).abs() < 1e-12);
    }

    #[test]
    fn three_beam_corner() {
        let s = build(&shapes::three_beam(3.0, 1.0));
        check_invariants(&s);
        // Faces: 3 bar ends, 3 L-shaped faces on the coordinate planes, 6
        // bar sides. Vertices: 4 per bar end, the origin, (1, 1, 1) and the
        // three inner corners (1, 1, 0), (1, 0, 1), (0, 1, 1).
        assert_eq!(counts(&s), (17, 27, 12));
        let inner = s.vertices().iter().position(|&p| p == DVec3::ONE).unwrap() as u32;
        let star = s.vertex_star(inner);
        // Six edges around (1, 1, 1), alternately convex (along the bars)
        // and concave (where two bars meet).
        assert_eq!(star.edges.len(), 6);
        for i in 0..6 {
            assert_ne!(star.edges[i].convex, star.edges[(i + 1) % 6].convex);
        }
        assert!((s.volume() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn several_shells() {
        let s = build(&shapes::box_grid(3, 1.0, 0.5));
        check_invariants(&s);
        assert_eq!(counts(&s), (72, 108, 54));
        assert_eq!(
            (s.shell_count(), s.euler_characteristic(), s.genus()),
            (9, 18, 0)
        );
        assert!((s.volume() - 9.0).abs() < 1e-12);
        assert_eq!(s.shell_of_face(53), 8);
    }

    #[test]
    fn menger_sponges() {
        let s = build(&shapes::menger_sponge(0));
        assert_eq!(counts(&s), (8, 12, 6));

        let soup = shapes::menger_sponge(1);
        let s = build(&soup);
        check_invariants(&s);
        assert_eq!(s.euler_characteristic(), soup_euler(&soup));
        assert_eq!((s.euler_characteristic(), s.genus()), (-8, 5));
        assert!((s.volume() - 20.0).abs() < 1e-12);
        assert_eq!(counts(&s), (40, 72, 30));
        assert_eq!(s.hole_count(), 6);

        let soup = shapes::menger_sponge(2);
        let s = build(&soup);
        check_invariants(&s);
        assert_eq!(s.euler_characteristic(), soup_euler(&soup));
        assert!((s.volume() - 400.0).abs() < 1e-9);
        assert_eq!(counts(&s), (488, 984, 414));
        assert_eq!(s.hole_count(), 78);
        // 20 level-1 sponges (genus 5) glued along 24 annuli: genus 81.
        assert_eq!((s.euler_characteristic(), s.genus()), (-160, 81));
    }

    #[test]
    fn menger_sponge_level_3() {
        let soup = shapes::menger_sponge(3);
        let s = build(&soup);
        assert_eq!(s.euler_characteristic(), soup_euler(&soup));
        assert!((s.volume() - 8000.0).abs() < 1e-6);
        assert_eq!(counts(&s), (7912, 16920, 7326));
        assert_eq!(s.hole_count(), 1134);
        // 20 level-2 sponges (genus 81) glued along 24 level-2 carpets
        // (chi -8 each): chi of the body 20 * (1 - 81) + 24 * 8 = -1408.
        assert_eq!((s.euler_characteristic(), s.genus()), (-2816, 1409));
    }

    #[test]
    fn convex_hull_of_cube_corners_and_inner_points() {
        let mut points: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
            .collect();
        points.extend([DVec3::splat(0.5), DVec3::new(0.2, 0.3, 0.4)]);
        let s = build(&shapes::convex_hull(&points).unwrap());
        check_invariants(&s);
        assert_eq!(counts(&s), (8, 12, 6));
    }

    #[test]
    fn random_polytopes_satisfy_invariants() {
        for seed in 0..10 {
            let s = build(&shapes::random_convex_polytope(40, seed));
            check_invariants(&s);
            assert_eq!(s.euler_characteristic(), 2);
        }
    }
}
