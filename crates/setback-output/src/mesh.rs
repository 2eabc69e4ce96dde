//! Triangle meshes of blended surfaces, grouped by patch.
//!
//! Besides the [`Mesh`] type itself this module holds the checks a mesh should
//! pass before it is written or trusted: [`Mesh::validate`] (indices, lengths,
//! finite numbers, group ranges) and [`Mesh::manifold_report`] (is it a closed,
//! consistently oriented surface?), plus the integral quantities
//! [`Mesh::area`], [`Mesh::signed_volume`] and [`Mesh::euler_characteristic`].

use glam::DVec3;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::ops::Range;

/// What a group of triangles comes from; pictures colour by it, as in the paper's figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PatchKind {
    /// A (trimmed) planar face of the polyhedron.
    Face,
    /// A circular edge blend.
    EdgeBlend,
    /// A setback vertex blend (one S-patch).
    VertexBlend,
}

impl PatchKind {
    /// All kinds, in declaration order.
    pub const ALL: [PatchKind; 3] = [
        PatchKind::Face,
        PatchKind::EdgeBlend,
        PatchKind::VertexBlend,
    ];

    /// A short lowercase identifier (`"face"`, `"edge_blend"`, `"vertex_blend"`),
    /// used as material name in OBJ and glTF files.
    pub fn name(self) -> &'static str {
        match self {
            PatchKind::Face => "face",
            PatchKind::EdgeBlend => "edge_blend",
            PatchKind::VertexBlend => "vertex_blend",
        }
    }
}

impl fmt::Display for PatchKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The triangles of one patch: a contiguous range of `Mesh::triangles`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshGroup {
    /// Patch id, as in the exact-geometry JSON (`"v0"`, `"e3"`, `"f1"`).
    pub name: String,
    /// What the patch is.
    pub kind: PatchKind,
    /// Indices into `Mesh::triangles`.
    pub triangles: Range<usize>,
}

/// An indexed triangle mesh with one normal per vertex.
///
/// Normals come from the exact surfaces, not from averaged facets. Vertices on a
/// seam are shared by the patches on both sides (the mesh is conforming by
/// construction), so a vertex normal is valid for both: the seams are G1.
/// Triangles are counter-clockwise seen from outside (right-handed, normal out).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit normal per vertex, same length as `positions`.
    pub normals: Vec<DVec3>,
    /// Vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Patches, in order; their ranges cover `triangles` without overlap.
    pub groups: Vec<MeshGroup>,
}

/// Why a mesh cannot be written: the first broken invariant [`Mesh::validate`] found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// `normals` and `positions` differ in length.
    #[error("mesh has {positions} positions but {normals} normals")]
    NormalCount {
        /// `positions.len()`.
        positions: usize,
        /// `normals.len()`.
        normals: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {index}, but the mesh has {vertices} vertices")]
    IndexOutOfRange {
        /// The triangle's index.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// `positions.len()`.
        vertices: usize,
    },
    /// A position or normal has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite position or normal")]
    NonFinite {
        /// The vertex index.
        vertex: usize,
    },
    /// A group's range is reversed, runs past the triangles, or overlaps the previous group.
    #[error("group {name:?} has triangle range {range:?}, which is out of order or out of bounds")]
    BadGroupRange {
        /// The group's name.
        name: String,
        /// The group's range.
        range: Range<usize>,
    },
}

impl From<MeshError> for std::io::Error {
    /// Writers report an invalid mesh as [`std::io::ErrorKind::InvalidInput`].
    fn from(e: MeshError) -> Self {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, e)
    }
}

/// How a mesh fails to be a closed, consistently oriented 2-manifold.
///
/// All counts are zero for a watertight surface such as a blended solid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ManifoldReport {
    /// Undirected edges used by exactly one triangle (holes, cracks at seams).
    pub boundary_edges: usize,
    /// Undirected edges used by three or more triangles.
    pub nonmanifold_edges: usize,
    /// Edges used by two triangles that traverse it in the same direction
    /// (one of them is flipped).
    pub misoriented_edges: usize,
    /// Triangles with a repeated or out-of-range index, or (nearly) zero area:
    /// `|(b - a) × (c - a)| <= 1e-12 · (longest edge)²`.
    pub degenerate_triangles: usize,
}

impl ManifoldReport {
    /// True when every count is zero: the mesh is a closed, oriented, non-degenerate surface.
    pub fn is_closed_manifold(&self) -> bool {
        *self == ManifoldReport::default()
    }
}

/// How often an undirected edge `(a, b)`, `a < b`, is traversed in each direction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EdgeUse {
    /// Triangles that traverse the edge from `a` to `b`.
    pub forward: u32,
    /// Triangles that traverse the edge from `b` to `a`.
    pub backward: u32,
}

impl EdgeUse {
    /// Total number of triangles using the edge.
    pub fn count(&self) -> u32 {
        self.forward + self.backward
    }
}

impl Mesh {
    /// Axis-aligned bounding box `(min, max)`; `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }

    /// Appends `other`, renumbering its vertices and groups (no welding).
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        let tbase = self.triangles.len();
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
        self.groups.extend(other.groups.iter().map(|g| MeshGroup {
            name: g.name.clone(),
            kind: g.kind,
            triangles: g.triangles.start + tbase..g.triangles.end + tbase,
        }));
    }

    /// The kind of patch triangle `t` belongs to.
    pub fn kind_of(&self, t: usize) -> Option<PatchKind> {
        self.groups
            .iter()
            .find(|g| g.triangles.contains(&t))
            .map(|g| g.kind)
    }

    /// Checks the invariants the file writers rely on: one normal per position,
    /// indices in range, finite numbers, and group ranges in increasing order,
    /// within `triangles` and without overlap. Gaps between groups are allowed
    /// (see [`Mesh::covering_groups`]).
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.normals.len() != self.positions.len() {
            return Err(MeshError::NormalCount {
                positions: self.positions.len(),
                normals: self.normals.len(),
            });
        }
        let vertices = self.positions.len();
        for (triangle, tri) in self.triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= vertices) {
                return Err(MeshError::IndexOutOfRange {
                    triangle,
                    index,
                    vertices,
                });
            }
        }
        let finite = |p: &DVec3| p.is_finite();
        if let Some(vertex) =
            (0..vertices).find(|&i| !finite(&self.positions[i]) || !finite(&self.normals[i]))
        {
            return Err(MeshError::NonFinite { vertex });
        }
        let mut end = 0;
        for g in &self.groups {
            let r = &g.triangles;
            if r.start < end || r.start > r.end || r.end > self.triangles.len() {
                return Err(MeshError::BadGroupRange {
                    name: g.name.clone(),
                    range: r.clone(),
                });
            }
            end = r.end;
        }
        Ok(())
    }

    /// The groups in triangle order, completed so that they cover every triangle
    /// exactly once: each gap becomes a [`PatchKind::Face`] group named
    /// `"ungrouped"`, empty groups are dropped, and ranges are clipped to the
    /// triangles (later groups lose overlapped triangles to earlier ones).
    pub fn covering_groups(&self) -> Vec<MeshGroup> {
        let n = self.triangles.len();
        let mut sorted: Vec<&MeshGroup> = self.groups.iter().collect();
        sorted.sort_by_key(|g| g.triangles.start);
        let mut out = Vec::with_capacity(sorted.len() + 1);
        let mut cursor = 0;
        let mut push = |name: &str, kind, range: Range<usize>| {
            if !range.is_empty() {
                out.push(MeshGroup {
                    name: name.to_owned(),
                    kind,
                    triangles: range,
                });
            }
        };
        for g in sorted {
            let start = g.triangles.start.clamp(cursor, n);
            let end = g.triangles.end.clamp(start, n);
            push("ungrouped", PatchKind::Face, cursor..start);
            push(&g.name, g.kind, start..end);
            cursor = end;
        }
        push("ungrouped", PatchKind::Face, cursor..n);
        out
    }

    /// The patch kind of every triangle (ungrouped triangles count as faces).
    pub fn triangle_kinds(&self) -> Vec<PatchKind> {
        let mut kinds = vec![PatchKind::Face; self.triangles.len()];
        for g in self.covering_groups() {
            kinds[g.triangles].fill(g.kind);
        }
        kinds
    }

    /// The corner positions of triangle `t`, or `None` if an index is out of range.
    pub fn triangle_positions(&self, t: usize) -> Option<[DVec3; 3]> {
        let tri = self.triangles.get(t)?;
        let p = |i: u32| self.positions.get(i as usize).copied();
        Some([p(tri[0])?, p(tri[1])?, p(tri[2])?])
    }

    /// The unit geometric normal of triangle `t` (from its CCW winding), or
    /// `None` if it is degenerate or has an out-of-range index.
    pub fn triangle_normal(&self, t: usize) -> Option<DVec3> {
        let [a, b, c] = self.triangle_positions(t)?;
        (b - a).cross(c - a).try_normalize()
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .filter_map(|t| self.triangle_positions(t))
            .map(|[a, b, c]| 0.5 * (b - a).cross(c - a).length())
            .sum()
    }

    /// Enclosed volume by the divergence theorem: positive for a closed mesh
    /// whose triangles are counter-clockwise seen from outside, negative if it
    /// is inside out, meaningless if it has holes.
    pub fn signed_volume(&self) -> f64 {
        // Measuring from the box centre keeps the terms small (less cancellation).
        let origin = self
            .bounds()
            .map_or(DVec3::ZERO, |(lo, hi)| 0.5 * (lo + hi));
        (0..self.triangles.len())
            .filter_map(|t| self.triangle_positions(t))
            .map(|[a, b, c]| (a - origin).dot((b - origin).cross(c - origin)) / 6.0)
            .sum()
    }

    /// Every undirected edge `(a, b)` with `a < b`, with how many triangles
    /// traverse it in each direction. Triangles with a repeated index contribute
    /// only their proper edges.
    pub fn edge_uses(&self) -> HashMap<(u32, u32), EdgeUse> {
        let mut uses: HashMap<(u32, u32), EdgeUse> =
            HashMap::with_capacity(self.triangles.len() * 2);
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if a == b {
                    continue;
                }
                let entry = uses.entry((a.min(b), a.max(b))).or_default();
                if a < b {
                    entry.forward += 1;
                } else {
                    entry.backward += 1;
                }
            }
        }
        uses
    }

    /// Counts the defects that keep the mesh from being a closed, oriented
    /// 2-manifold: in a watertight mesh every undirected edge is used by exactly
    /// two triangles, once in each direction.
    ///
    /// The same counts as [`Self::edge_uses`] gives, from the half-edges
    /// bucketed by their smaller vertex (a counting sort, linear in the
    /// triangles: a large mesh's check is two passes over its triangles,
    /// not millions of hash-map updates or a comparison sort).
    pub fn manifold_report(&self) -> ManifoldReport {
        let mut report = ManifoldReport::default();
        let (start, mut uses) = self.half_edges_by_vertex();
        for bucket in start.windows(2) {
            let bucket = &mut uses[bucket[0] as usize..bucket[1] as usize];
            bucket.sort_unstable();
            for edge in bucket.chunk_by(|a, b| a.0 == b.0) {
                let forward = edge.iter().filter(|(_, backward)| !backward).count();
                match edge.len() {
                    1 => report.boundary_edges += 1,
                    2 if forward != 1 => report.misoriented_edges += 1,
                    2 => {}
                    _ => report.nonmanifold_edges += 1,
                }
            }
        }
        report.degenerate_triangles = (0..self.triangles.len())
            .into_par_iter()
            .filter(|&t| self.is_degenerate(t))
            .count();
        report
    }

    /// Every proper edge of every triangle as `(larger index, backward)`
    /// in the bucket of its smaller index, `backward` where it runs from the
    /// larger to the smaller (not forward in [`EdgeUse`]): the uses of
    /// vertex `v`'s edges to larger indices are `uses[start[v]..start[v + 1]]`.
    fn half_edges_by_vertex(&self) -> (Vec<u32>, Vec<(u32, bool)>) {
        let proper = |&t: &[u32; 3]| {
            (0..3).filter_map(move |k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                (a != b).then_some((a.min(b), a.max(b), a > b))
            })
        };
        let vertices = self
            .triangles
            .iter()
            .flatten()
            .max()
            .map_or(0, |&i| i as usize + 1);
        let mut start = vec![0u32; vertices + 1];
        for (lo, _, _) in self.triangles.iter().flat_map(proper) {
            start[lo as usize + 1] += 1;
        }
        for v in 0..vertices {
            start[v + 1] += start[v];
        }
        let mut next = start.clone();
        let mut uses = vec![(0, false); start[vertices] as usize];
        for (lo, hi, backward) in self.triangles.iter().flat_map(proper) {
            uses[next[lo as usize] as usize] = (hi, backward);
            next[lo as usize] += 1;
        }
        (start, uses)
    }

    fn is_degenerate(&self, t: usize) -> bool {
        let [i, j, k] = self.triangles[t];
        if i == j || j == k || k == i {
            return true;
        }
        let Some([a, b, c]) = self.triangle_positions(t) else {
            return true;
        };
        let longest = (b - a)
            .length_squared()
            .max((c - b).length_squared())
            .max((a - c).length_squared());
        let twice_area = (b - a).cross(c - a).length();
        // Written so that a NaN area also counts as degenerate.
        twice_area.is_nan() || twice_area <= 1e-12 * longest
    }

    /// `V − E + F` of the surface the triangles span: `V` counts only vertices
    /// used by some triangle, `E` the distinct undirected edges. It is 2 for a
    /// closed surface of genus 0 (a blended convex polyhedron), `2 − 2g` for genus `g`.
    pub fn euler_characteristic(&self) -> i64 {
        let used: HashSet<u32> = self.triangles.iter().flatten().copied().collect();
        used.len() as i64 - self.edge_uses().len() as i64 + self.triangles.len() as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn tetrahedron_is_closed() {
        let m = shapes::tetrahedron();
        assert!(m.validate().is_ok());
        assert!(m.manifold_report().is_closed_manifold());
        assert_eq!(m.euler_characteristic(), 2);
        // Corners (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1): edge 2√2, volume 8/3.
        assert!((m.signed_volume() - 8.0 / 3.0).abs() < 1e-12);
        let face = 3f64.sqrt() / 4.0 * 8.0;
        assert!((m.area() - 4.0 * face).abs() < 1e-12);
    }

    #[test]
    fn cube_volume_area_euler() {
        let m = shapes::cube();
        assert!(m.validate().is_ok());
        assert_eq!(m.manifold_report(), ManifoldReport::default());
        assert_eq!(m.euler_characteristic(), 2);
        assert!((m.signed_volume() - 8.0).abs() < 1e-12);
        assert!((m.area() - 24.0).abs() < 1e-12);
        assert_eq!(m.groups.len(), 6);
        assert_eq!(m.covering_groups(), m.groups);
    }

    #[test]
    fn flipped_triangle_is_misoriented_and_volume_drops() {
        let mut m = shapes::cube();
        m.triangles[0].swap(1, 2);
        let r = m.manifold_report();
        assert_eq!(r.misoriented_edges, 3);
        assert_eq!(
            r.boundary_edges + r.nonmanifold_edges + r.degenerate_triangles,
            0
        );
        assert!(m.signed_volume() < 8.0);
    }

    #[test]
    fn inside_out_has_negative_volume() {
        let mut m = shapes::tetrahedron();
        for t in &mut m.triangles {
            t.swap(0, 1);
        }
        assert!(m.manifold_report().is_closed_manifold());
        assert!((m.signed_volume() + 8.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn holes_nonmanifold_and_degenerate() {
        let mut m = shapes::tetrahedron();
        m.triangles.pop();
        m.groups.clear();
        let r = m.manifold_report();
        assert_eq!(r.boundary_edges, 3);
        assert_eq!(m.euler_characteristic(), 1); // a disc
                                                 // A fourth triangle on edge (0, 1) and a degenerate sliver.
        m.positions.push(DVec3::new(5.0, 5.0, 5.0));
        m.normals.push(DVec3::Z);
        m.triangles.push([0, 1, 4]);
        m.triangles.push([0, 0, 1]);
        m.triangles.push([0, 1, 9]);
        let r = m.manifold_report();
        assert!(r.nonmanifold_edges >= 1);
        assert_eq!(r.degenerate_triangles, 2);
    }

    proptest::proptest! {
        /// The bucketed counts are those of the hashed edge uses, on
        /// triangle soups over few vertices (edges used 1 to many times,
        /// either way, and repeated indices).
        #[test]
        fn manifold_report_counts_the_edge_uses(
            triangles in proptest::collection::vec(proptest::array::uniform3(0u32..7), 0..40)
        ) {
            let m = Mesh { triangles, ..Mesh::default() };
            let mut expected = ManifoldReport::default();
            for u in m.edge_uses().values() {
                match u.count() {
                    1 => expected.boundary_edges += 1,
                    2 if u.forward != 1 => expected.misoriented_edges += 1,
                    2 => {}
                    _ => expected.nonmanifold_edges += 1,
                }
            }
            let r = m.manifold_report();
            proptest::prop_assert_eq!(
                (r.boundary_edges, r.misoriented_edges, r.nonmanifold_edges),
                (expected.boundary_edges, expected.misoriented_edges, expected.nonmanifold_edges)
            );
        }
    }

    #[test]
    fn validate_finds_each_problem() {
        let good = shapes::tetrahedron();
        let mut m = good.clone();
        m.normals.pop();
        assert!(matches!(m.validate(), Err(MeshError::NormalCount { .. })));
        let mut m = good.clone();
        m.triangles[2][1] = 17;
        assert!(matches!(
            m.validate(),
            Err(MeshError::IndexOutOfRange {
                triangle: 2,
                index: 17,
                ..
            })
        ));
        let mut m = good.clone();
        m.positions[3].y = f64::NAN;
        assert_eq!(m.validate(), Err(MeshError::NonFinite { vertex: 3 }));
        let mut m = good.clone();
        m.groups[0].triangles = 0..9;
        assert!(matches!(m.validate(), Err(MeshError::BadGroupRange { .. })));
        assert!(Mesh::default().validate().is_ok());
    }

    #[test]
    fn covering_groups_fill_gaps() {
        let mut m = shapes::cube();
        m.groups = vec![MeshGroup {
            name: "e0".into(),
            kind: PatchKind::EdgeBlend,
            triangles: 2..4,
        }];
        let cover = m.covering_groups();
        let ranges: Vec<_> = cover.iter().map(|g| g.triangles.clone()).collect();
        assert_eq!(ranges, vec![0..2, 2..4, 4..12]);
        assert_eq!(cover[0].name, "ungrouped");
        assert_eq!(m.triangle_kinds()[3], PatchKind::EdgeBlend);
        assert_eq!(m.triangle_kinds()[4], PatchKind::Face);
        assert!(Mesh::default().covering_groups().is_empty());
    }

    #[test]
    fn empty_mesh_quantities() {
        let m = Mesh::default();
        assert_eq!(m.area(), 0.0);
        assert_eq!(m.signed_volume(), 0.0);
        assert_eq!(m.euler_characteristic(), 0);
        assert!(m.manifold_report().is_closed_manifold());
    }
}
