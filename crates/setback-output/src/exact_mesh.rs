//! Triangle meshes of exact-geometry documents (`setback-geometry` JSON), for
//! pictures of files written by any program.
//!
//! Every curved patch is tessellated on its own, with normals from its exact
//! partials: an `spatch` by [`setback_spatch::tessellate`] (`segments` per
//! side), a `rational_bezier_rect` on a `segments x segments` grid. Patches
//! do not share their seam vertices (a file need not say how its patches
//! meet), so the mesh is for looking at, not for manufacturing: the
//! conforming meshes of blends come from [`crate::mesh_vertex_blend`].
//!
//! A `plane` is unbounded and is meshed only when it carries a `"boundary"`
//! ([`PlaneBoundary`]): one loop of points, a list of loops of points, or
//! (with the model, [`mesh_document`]) a list of loops of pieces whose
//! S-patch sides are sampled. Points are projected onto the plane; loops may
//! run either way, and a region covered by an even number of loops is a hole
//! (so a face with holes is its outer loop plus one loop per hole).
//!
//! Groups are named by patch id; S-patches count as
//! [`PatchKind::VertexBlend`], tensor patches as [`PatchKind::EdgeBlend`] and
//! planes as [`PatchKind::Face`], which the renderer colours apart.

use crate::mesh::{Mesh, MeshGroup, PatchKind};
use crate::planar::{triangulate_region, PlanarError, PlanarRegion};
use glam::{DVec2, DVec3};
use setback_blend::exact::{PatchGeometry, PlaneBoundary, PlanePiece};
use setback_blend::{ExactModel, ExactPatch, GeometryDocument};
use setback_spatch::{tessellate, RationalSPatch, RationalTensorPatch};

/// Why a plane's boundary could not be meshed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("plane {id:?}: boundary {what}")]
pub struct BoundaryError {
    /// The plane's id.
    pub id: String,
    /// What is wrong.
    pub what: String,
}

/// Meshes every curved patch of `model` (S-patches and tensor patches) with
/// `segments` (at least 1) per side. Normals that the surface does not define
/// (at a singular point) are zero, which the renderer replaces by the facet
/// normal.
pub fn mesh_exact(model: &ExactModel, segments: usize) -> Mesh {
    let segments = segments.max(1);
    let mut mesh = Mesh::default();
    for (id, patch) in &model.patches {
        let piece = match patch {
            ExactPatch::SPatch(p) => mesh_spatch(p, segments),
            ExactPatch::Rect(r) => mesh_rect(r, segments),
            ExactPatch::Plane { .. } => continue,
        };
        let kind = match patch {
            ExactPatch::SPatch(_) => PatchKind::VertexBlend,
            _ => PatchKind::EdgeBlend,
        };
        append_group(&mut mesh, piece, id, kind);
    }
    mesh
}

/// Meshes the planes of `doc` that carry a `"boundary"` (see the module docs).
pub fn mesh_plane_boundaries(doc: &GeometryDocument) -> Result<Mesh, BoundaryError> {
    plane_boundaries(doc, None, 8)
}

/// As [`mesh_plane_boundaries`], also reading boundaries given as pieces
/// (`{"line": [p, q]}` and `{"patch": id, "side": s, "reversed": b}`, as
/// `setback round` writes them), whose S-patch sides are sampled from `model`.
fn plane_boundaries(
    doc: &GeometryDocument,
    model: Option<&ExactModel>,
    segments: usize,
) -> Result<Mesh, BoundaryError> {
    let mut mesh = Mesh::default();
    for rec in &doc.patches {
        let PatchGeometry::Plane {
            origin,
            normal,
            boundary: Some(boundary),
        } = &rec.geometry
        else {
            continue;
        };
        let err = |what: String| BoundaryError {
            id: rec.id.clone(),
            what,
        };
        let normal = DVec3::from_array(*normal).normalize();
        let origin = DVec3::from_array(*origin);
        if !normal.is_finite() || !origin.is_finite() {
            return Err(err("belongs to a plane without a finite normal".into()));
        }
        let loops = boundary_loops(boundary, model, segments).map_err(err)?;
        let mut piece = Mesh::default();
        let mut ids = Vec::with_capacity(loops.len());
        for lp in &loops {
            let mut ids_of_loop = Vec::with_capacity(lp.len());
            for &p in lp {
                piece.positions.push(p - normal * (p - origin).dot(normal));
                piece.normals.push(normal);
                ids_of_loop.push(piece.positions.len() as u32 - 1);
            }
            ids.push(ids_of_loop);
        }
        let region = PlanarRegion {
            origin,
            normal,
            loops: &ids,
            max_area: None,
            min_angle: None,
        };
        let (triangles, added) =
            triangulate_region(&region, &piece.positions).map_err(|e| err(planar_what(e)))?;
        for p in added {
            piece.positions.push(p);
            piece.normals.push(normal);
        }
        piece.triangles = triangles;
        append_group(&mut mesh, piece, &rec.id, PatchKind::Face);
    }
    Ok(mesh)
}

/// [`mesh_exact`] and then [`mesh_plane_boundaries`]: everything in the file
/// that can be drawn.
pub fn mesh_document(
    doc: &GeometryDocument,
    model: &ExactModel,
    segments: usize,
) -> Result<Mesh, BoundaryError> {
    let mut mesh = mesh_exact(model, segments);
    mesh.append(&plane_boundaries(doc, Some(model), segments)?);
    Ok(mesh)
}

/// The control nets of every curved patch of `model`, as line segments for
/// the renderer's overlay: S-patch neighbours as in
/// [`crate::control_net_lines`], tensor patches row by row and column by column.
pub fn exact_control_net_lines(model: &ExactModel) -> Vec<[DVec3; 2]> {
    let mut lines = Vec::new();
    for (_, patch) in &model.patches {
        match patch {
            ExactPatch::SPatch(p) => lines.extend(spatch_net_lines(p)),
            ExactPatch::Rect(r) => {
                let points: Vec<Vec<DVec3>> = r
                    .control()
                    .iter()
                    .map(|row| row.iter().map(|h| h.truncate() / h.w).collect())
                    .collect();
                for (i, row) in points.iter().enumerate() {
                    for (j, &p) in row.iter().enumerate() {
                        if let Some(&q) = row.get(j + 1) {
                            lines.push([p, q]);
                        }
                        if let Some(&q) = points.get(i + 1).and_then(|next| next.get(j)) {
                            lines.push([p, q]);
                        }
                    }
                }
            }
            ExactPatch::Plane { .. } => {}
        }
    }
    lines
}

/// Neighbouring control points of an S-patch: indices that differ by moving
/// one unit from a part to the next.
pub(crate) fn spatch_net_lines(patch: &RationalSPatch) -> Vec<[DVec3; 2]> {
    let set = patch.indices();
    let m = set.sides();
    let mut lines = Vec::new();
    for (r, index) in set.iter().enumerate() {
        for a in (0..m).filter(|&a| index[a] > 0) {
            let mut j = index.to_vec();
            j[a] -= 1;
            j[(a + 1) % m] += 1;
            if let Some(q) = set.rank(&j) {
                lines.push([patch.point_weight(r).0, patch.point_weight(q).0]);
            }
        }
    }
    lines
}

fn mesh_spatch(patch: &RationalSPatch, segments: usize) -> Mesh {
    let t = tessellate(patch, segments);
    Mesh {
        positions: t.positions,
        normals: t.normals.into_iter().map(defined).collect(),
        triangles: t.triangles,
        groups: Vec::new(),
    }
}

/// A `(k+1) x (k+1)` grid, `u` across and `v` along, triangles
/// counter-clockwise in `(u, v)` so that they face along `r_u x r_v`.
fn mesh_rect(patch: &RationalTensorPatch, k: usize) -> Mesh {
    let mut mesh = Mesh::default();
    let id = |i: usize, j: usize| (i * (k + 1) + j) as u32;
    for i in 0..=k {
        for j in 0..=k {
            let jet = patch.jet(DVec2::new(i as f64 / k as f64, j as f64 / k as f64));
            mesh.positions.push(jet.point);
            mesh.normals.push(defined(jet.normal()));
        }
    }
    for i in 0..k {
        for j in 0..k {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    mesh
}

fn defined(n: DVec3) -> DVec3 {
    if n.is_finite() {
        n
    } else {
        DVec3::ZERO
    }
}

fn append_group(mesh: &mut Mesh, mut piece: Mesh, name: &str, kind: PatchKind) {
    piece.groups = vec![MeshGroup {
        name: name.to_owned(),
        kind,
        triangles: 0..piece.triangles.len(),
    }];
    mesh.append(&piece);
}

/// The loops of a plane's boundary as points, S-patch sides sampled from
/// `model` with `segments` per side; pieces need the model.
fn boundary_loops(
    boundary: &PlaneBoundary,
    model: Option<&ExactModel>,
    segments: usize,
) -> Result<Vec<Vec<DVec3>>, String> {
    let loops: Vec<Vec<DVec3>> = match boundary {
        PlaneBoundary::Loop(points) => {
            vec![points.iter().copied().map(DVec3::from_array).collect()]
        }
        PlaneBoundary::Loops(loops) => loops
            .iter()
            .map(|lp| lp.iter().copied().map(DVec3::from_array).collect())
            .collect(),
        PlaneBoundary::Pieces(loops) => {
            let model = model.ok_or("is given by pieces, which need the document's S-patches")?;
            loops
                .iter()
                .map(|pieces| piece_points(pieces, model, segments))
                .collect::<Result<_, _>>()?
        }
    };
    if loops.is_empty() {
        return Err("has no loop".into());
    }
    for (k, points) in loops.iter().enumerate() {
        if points.len() < 3 {
            return Err(format!(
                "loop {k} has {} points, at least 3 are needed",
                points.len()
            ));
        }
        if points.iter().any(|p| !p.is_finite()) {
            return Err(format!("loop {k} has a point that is not finite"));
        }
    }
    Ok(loops)
}

/// The points of one loop of pieces: each line's first point, each S-patch
/// side sampled with `segments` per side (its last point is the next
/// piece's first); repeated points once.
fn piece_points(
    pieces: &[PlanePiece],
    model: &ExactModel,
    segments: usize,
) -> Result<Vec<DVec3>, String> {
    let segments = segments.max(1);
    let mut points: Vec<DVec3> = Vec::new();
    for piece in pieces {
        match piece {
            PlanePiece::Line { line } => points.push(DVec3::from_array(line[0])),
            PlanePiece::Side {
                patch,
                side,
                reversed,
            } => {
                let Some(ExactPatch::SPatch(p)) = model.patch(patch) else {
                    return Err(format!("piece names {patch:?}, which is not an S-patch"));
                };
                if *side == 0 || *side > p.sides() {
                    return Err(format!(
                        "piece names side {side} of {patch:?}, which has {}",
                        p.sides()
                    ));
                }
                let curve = p.boundary_curve(side - 1);
                for j in 0..segments {
                    let t = j as f64 / segments as f64;
                    points.push(curve.point(if *reversed { 1.0 - t } else { t }));
                }
            }
        }
    }
    points.dedup();
    Ok(points)
}

fn planar_what(e: PlanarError) -> String {
    match e {
        PlanarError::ShortLoop(n) => format!("has a loop of {n} distinct points"),
        other => format!("cannot be triangulated: {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use setback_blend::{catalog, SetbackVertexBlend};

    fn suitcase_document() -> GeometryDocument {
        let ex = catalog::example("suitcase").unwrap();
        SetbackVertexBlend::new(&ex.config).unwrap().to_document()
    }

    #[test]
    fn every_curved_patch_becomes_a_group() {
        let doc = suitcase_document();
        let model = ExactModel::new(&doc).unwrap();
        let mesh = mesh_exact(&model, 6);
        mesh.validate().unwrap();
        let names: Vec<&str> = mesh.groups.iter().map(|g| g.name.as_str()).collect();
        assert_eq!(names, ["v", "e0", "e1", "e2"]);
        assert_eq!(mesh.groups[0].kind, PatchKind::VertexBlend);
        // 6 sides x 6^2 triangles, then 2 x 6 x 6 per edge blend.
        assert_eq!(mesh.groups[0].triangles.len(), 6 * 36);
        assert_eq!(mesh.groups[1].triangles.len(), 72);
        // Every patch is oriented: its triangles face along its vertex normals.
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let facet = mesh.triangle_normal(t).unwrap();
            let n: DVec3 = tri.iter().map(|&i| mesh.normals[i as usize]).sum();
            assert!(facet.dot(n) > 0.0, "triangle {t}");
        }
        // Planes without a boundary are not drawn.
        assert!(mesh_plane_boundaries(&doc).unwrap().triangles.is_empty());
    }

    #[test]
    fn planes_with_a_boundary_and_a_hole() {
        let mut doc = GeometryDocument::new();
        doc.push_plane("f", DVec3::ZERO, DVec3::Z);
        let square = |s: f64| vec![[-s, -s, 0.0], [s, -s, 0.0], [s, s, 0.0], [-s, s, 0.1]];
        let mut set_boundary = |b: PlaneBoundary| {
            if let PatchGeometry::Plane { boundary, .. } = &mut doc.patches[0].geometry {
                *boundary = Some(b);
            }
            mesh_plane_boundaries(&doc)
        };
        let mesh = set_boundary(PlaneBoundary::Loops(vec![square(2.0), square(1.0)])).unwrap();
        mesh.validate().unwrap();
        assert_eq!(mesh.groups[0].kind, PatchKind::Face);
        assert!((mesh.area() - 12.0).abs() < 1e-12, "{}", mesh.area());
        assert!(mesh.positions.iter().all(|p| p.z == 0.0), "projected");

        let e = set_boundary(PlaneBoundary::Loop(vec![[0.0; 3], [1.0, 0.0, 0.0]])).unwrap_err();
        assert_eq!(e.id, "f");
        assert!(e.to_string().contains("loop 0 has 2 points"), "{e}");
        let e = set_boundary(PlaneBoundary::Loops(Vec::new())).unwrap_err();
        assert!(e.to_string().contains("has no loop"), "{e}");
        let side = PlanePiece::Side {
            patch: "v".into(),
            reversed: true,
            side: 1,
        };
        let e = set_boundary(PlaneBoundary::Pieces(vec![vec![side]])).unwrap_err();
        assert!(e.to_string().contains("given by pieces"), "{e}");
    }

    /// A boundary of pieces is read with the model: its S-patch sides are
    /// sampled, and a piece naming a side the S-patch lacks is refused.
    #[test]
    fn pieces_name_sides_of_s_patches() {
        let mut doc = suitcase_document();
        let model = ExactModel::new(&doc).unwrap();
        let ExactPatch::SPatch(v) = &model.patches[0].1 else {
            panic!("the S-patch comes first")
        };
        let sides = v.sides();
        let piece = |side: usize| PlanePiece::Side {
            patch: "v".into(),
            reversed: false,
            side,
        };
        let index = doc.patches.len();
        doc.push_plane("g", DVec3::ZERO, DVec3::Z);
        let mut with = |pieces: Vec<PlanePiece>| {
            if let PatchGeometry::Plane { boundary, .. } = &mut doc.patches[index].geometry {
                *boundary = Some(PlaneBoundary::Pieces(vec![pieces]));
            }
            mesh_document(&doc, &model, 4)
        };
        let e = with(vec![piece(sides + 1)]).unwrap_err();
        assert_eq!(e.id, "g");
        assert!(e.to_string().contains(&format!("which has {sides}")), "{e}");
        let e = with(vec![PlanePiece::Side {
            patch: "e0".into(),
            reversed: false,
            side: 1,
        }])
        .unwrap_err();
        assert!(e.to_string().contains("not an S-patch"), "{e}");
        // One side, 4 samples, projected onto z = 0: a loop of 4 points.
        assert!(with(vec![piece(1)]).is_ok());
    }

    #[test]
    fn control_nets_of_every_curved_patch() {
        let doc = suitcase_document();
        let model = ExactModel::new(&doc).unwrap();
        let lines = exact_control_net_lines(&model);
        // 3 edge blends with 12 grid lines each, plus the S-patch's net.
        let ExactPatch::SPatch(p) = &model.patches[0].1 else {
            panic!("the S-patch comes first")
        };
        assert_eq!(lines.len(), 3 * 12 + spatch_net_lines(p).len());
    }
}
