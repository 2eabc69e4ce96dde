//! Triangle meshes of blended surfaces, grouped by patch.

use glam::DVec3;
use std::ops::Range;

/// What a group of triangles comes from; pictures colour by it, as in the paper's figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PatchKind {
    /// A (trimmed) planar face of the polyhedron.
    Face,
    /// A circular edge blend.
    EdgeBlend,
    /// A setback vertex blend (one S-patch).
    VertexBlend,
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
}
