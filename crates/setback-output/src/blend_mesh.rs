//! Triangle meshes of vertex blends: the S-patch, the edge blends and a
//! piece of every face, sharing their seam vertices (conforming, no welding).
//!
//! The S-patch is sampled with `segments` per side; edge blend `k` reuses the
//! vertices of the S-patch side it meets for its `v = 0` row (the section
//! runs `u = 1 - t`), and each face piece is the planar region bounded by
//! the two edge blends' contact lines, the S-patch side(s) and an outer arc,
//! triangulated by [`crate::planar`] from those very vertices.

use crate::mesh::{Mesh, MeshGroup, PatchKind};
use crate::planar::{triangulate_region, PlanarError, PlanarRegion};
use glam::{DVec2, DVec3};
use setback_blend::{SetbackVertexBlend, Side};
use setback_spatch::tessellate;

/// How finely to mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// Segments per S-patch side and across each edge blend.
    pub segments: usize,
    /// Segments along each edge blend.
    pub along: usize,
    /// Refine face pieces to triangles of at most this area (relative to
    /// the square of the mean radius); `None` keeps only boundary vertices.
    pub face_area: Option<f64>,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            segments: 16,
            along: 8,
            face_area: Some(0.02),
        }
    }
}

impl MeshOptions {
    /// Segments so that a circular arc of `radius` spanning `angle` radians
    /// is within `tolerance` of its chords (at least 2).
    pub fn segments_for(radius: f64, angle: f64, tolerance: f64) -> usize {
        let ratio = (1.0 - tolerance / radius).clamp(-1.0, 1.0);
        let step = 2.0 * ratio.acos();
        if step > 0.0 {
            ((angle / step).ceil() as usize).clamp(2, 4096)
        } else {
            2
        }
    }
}

struct Builder {
    mesh: Mesh,
}

impl Builder {
    fn vertex(&mut self, p: DVec3, n: DVec3) -> u32 {
        self.mesh.positions.push(p);
        self.mesh.normals.push(n);
        (self.mesh.positions.len() - 1) as u32
    }

    fn group(&mut self, name: String, kind: PatchKind, triangles: Vec<[u32; 3]>) {
        let start = self.mesh.triangles.len();
        self.mesh.triangles.extend(triangles);
        let end = self.mesh.triangles.len();
        self.mesh.groups.push(MeshGroup {
            name,
            kind,
            triangles: start..end,
        });
    }
}

/// Meshes a vertex blend: S-patch `v`, edge blends `e{k}`, face pieces `f{k}`.
pub fn mesh_vertex_blend(
    blend: &SetbackVertexBlend,
    options: &MeshOptions,
) -> Result<Mesh, PlanarError> {
    let k = options.segments.max(1);
    let along = options.along.max(1);
    let mut b = Builder {
        mesh: Mesh::default(),
    };
    let me = blend.edge_blends().len();

    // The S-patch.
    let t = tessellate(blend.patch(), k);
    let base = b.mesh.positions.len() as u32;
    for (&p, &n) in t.positions.iter().zip(&t.normals) {
        b.vertex(p, n);
    }
    let side_ids: Vec<Vec<u32>> = t
        .boundary
        .iter()
        .map(|ids| ids.iter().map(|&i| i + base).collect())
        .collect();
    b.group(
        "v".into(),
        PatchKind::VertexBlend,
        t.triangles.iter().map(|tr| tr.map(|i| i + base)).collect(),
    );

    // Edge blends: grid (i across, j along); row j = 0 is the S-patch side.
    let mut contact_ids: Vec<[Vec<u32>; 2]> = Vec::with_capacity(me);
    for e in blend.edge_blends() {
        let patch = e.patch();
        let side = &side_ids[blend.edge_side(e.edge)];
        let mut grid = vec![vec![0u32; along + 1]; k + 1];
        for (i, col) in grid.iter_mut().enumerate() {
            col[0] = side[k - i];
            for (j, slot) in col.iter_mut().enumerate().skip(1) {
                let jet = patch.jet(DVec2::new(i as f64 / k as f64, j as f64 / along as f64));
                *slot = b.vertex(jet.point, jet.normal());
            }
        }
        let mut tris = Vec::with_capacity(2 * k * along);
        for i in 0..k {
            for j in 0..along {
                let (a, bb, c, d) = (
                    grid[i][j],
                    grid[i + 1][j],
                    grid[i + 1][j + 1],
                    grid[i][j + 1],
                );
                tris.push([a, bb, c]);
                tris.push([a, c, d]);
            }
        }
        b.group(format!("e{}", e.edge), PatchKind::EdgeBlend, tris);
        // u = 0 lies on the face after the edge, u = 1 on the face before.
        contact_ids.push([grid[0].clone(), grid[k].clone()]);
    }

    // Face pieces, counter-clockwise about the face normal: out along edge
    // k's contact line, an outer arc, back along edge k+1's, then the
    // S-patch side(s) from edge k+1 back to edge k.
    let v = blend.config().vertex;
    let mean_radius = blend.config().edges.iter().map(|e| e.radius).sum::<f64>() / me as f64;
    for face in 0..me {
        let next = (face + 1) % me;
        let normal = blend.config().faces[face].normal.normalize();
        let mut lp: Vec<u32> = contact_ids[face][0].clone();
        let (a_far, b_far) = (
            b.mesh.positions[*contact_ids[face][0].last().unwrap() as usize] - v,
            b.mesh.positions[*contact_ids[next][1].last().unwrap() as usize] - v,
        );
        let e1 = a_far.normalize();
        let e2 = normal.cross(e1);
        let mut end_angle = e2.dot(b_far).atan2(e1.dot(b_far));
        if end_angle <= 0.0 {
            end_angle += std::f64::consts::TAU;
        }
        let steps = ((end_angle / 0.2).ceil() as usize).max(2);
        for s in 1..steps {
            let f = s as f64 / steps as f64;
            let r = a_far.length() * (1.0 - f) + b_far.length() * f;
            let ang = end_angle * f;
            lp.push(b.vertex(v + (e1 * ang.cos() + e2 * ang.sin()) * r, normal));
        }
        lp.extend(contact_ids[next][1].iter().rev());
        // S-patch sides of this face, walked backwards from edge k+1 to edge k.
        let sides: Vec<usize> = (0..blend.plan().len())
            .filter(|&s| matches!(blend.plan().sides[s], Side::Face { face: f, .. } if f == face))
            .collect();
        for &s in sides.iter().rev() {
            let ids = &side_ids[s];
            lp.extend(ids[..ids.len() - 1].iter().rev());
        }
        // The loop closes at the first point (the start of edge k's contact line).
        lp.dedup();
        if lp.first() == lp.last() {
            lp.pop();
        }
        let region = PlanarRegion {
            origin: v,
            normal,
            loops: std::slice::from_ref(&lp),
            max_area: options.face_area.map(|a| a * mean_radius * mean_radius),
            min_angle: None,
        };
        let (tris, added) = triangulate_region(&region, &b.mesh.positions)?;
        for p in added {
            b.vertex(p, normal);
        }
        b.group(format!("f{face}"), PatchKind::Face, tris);
    }
    Ok(b.mesh)
}

/// The S-patch's control net as line segments (for the renderer's overlay):
/// every pair of indices that differ by moving one unit between
/// neighbouring parts.
pub fn control_net_lines(blend: &SetbackVertexBlend) -> Vec<[DVec3; 2]> {
    crate::exact_mesh::spatch_net_lines(blend.patch())
}
