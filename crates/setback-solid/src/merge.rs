//! From polygons to faces: adjacent coplanar polygons merge into one planar
//! face bounded by one outer loop and any number of holes, and vertices that
//! only two faces meet at (a straight corner on both loops) are dropped, the
//! edges either side becoming one.

use crate::halfedge::HalfEdges;
use crate::polygon::newell;
use crate::SolidError;
use glam::DVec3;

/// A planar face found by merging polygons.
pub(crate) struct MergedFace {
    /// The polygons it is made of, lowest first.
    pub polygons: Vec<u32>,
    /// Unit outward normal.
    pub normal: DVec3,
    /// Loops of vertex ids: the outer one (counter-clockwise seen from
    /// outside) first, then the holes (clockwise).
    pub loops: Vec<Vec<u32>>,
}

/// Groups polygons into faces by flood fill across shared edges: a polygon
/// joins the face of its neighbour when its normal is within `angular_tol`
/// of the face's first polygon's normal and all its corners lie within
/// `linear_tol` of that polygon's plane. Comparing with the first polygon,
/// not the neighbour, keeps slightly bent chains from drifting.
pub(crate) fn group_coplanar(
    he: &HalfEdges,
    polygons: &[Vec<u32>],
    vertices: &[DVec3],
    normals: &[DVec3],
    linear_tol: f64,
    angular_tol: f64,
) -> Vec<Vec<u32>> {
    let mut face_of = vec![u32::MAX; polygons.len()];
    let mut faces = Vec::new();
    let mut stack = Vec::new();
    for seed in 0..polygons.len() {
        if face_of[seed] != u32::MAX {
            continue;
        }
        let face = faces.len() as u32;
        let n = normals[seed];
        let corners = &polygons[seed];
        let offset = corners
            .iter()
            .map(|&v| n.dot(vertices[v as usize]))
            .sum::<f64>()
            / corners.len() as f64;
        let coplanar = |q: usize| {
            let m = normals[q];
            n.cross(m).length().atan2(n.dot(m)) <= angular_tol
                && polygons[q]
                    .iter()
                    .all(|&v| (n.dot(vertices[v as usize]) - offset).abs() <= linear_tol)
        };
        let mut members = vec![seed as u32];
        face_of[seed] = face;
        stack.push(seed as u32);
        while let Some(p) = stack.pop() {
            for h in he.of_polygon(p) {
                let q = he.polygon[he.twin[h as usize] as usize] as usize;
                if face_of[q] == u32::MAX && coplanar(q) {
                    face_of[q] = face;
                    members.push(q as u32);
                    stack.push(q as u32);
                }
            }
        }
        members.sort_unstable();
        faces.push(members);
    }
    faces
}

/// The boundary loops of each group of polygons, as vertex ids, outer loop
/// first; then drops the vertices that only two faces meet at.
pub(crate) fn merge_faces(
    he: &HalfEdges,
    groups: Vec<Vec<u32>>,
    vertices: &[DVec3],
    linear_tol: f64,
) -> Result<Vec<MergedFace>, SolidError> {
    let mut face_of = vec![0u32; groups.iter().map(Vec::len).sum()];
    for (f, group) in groups.iter().enumerate() {
        for &p in group {
            face_of[p as usize] = f as u32;
        }
    }
    let face_of_half_edge = |h: u32| face_of[he.polygon[h as usize] as usize];
    let is_boundary = |h: u32| face_of_half_edge(h) != face_of_half_edge(he.twin[h as usize]);

    // Edges between faces leaving each vertex: 2 means the vertex is not a
    // corner of the solid, only a point on the line where two faces meet.
    let mut degree = vec![0u32; vertices.len()];
    for h in 0..he.len() as u32 {
        if is_boundary(h) {
            degree[he.origin[h as usize] as usize] += 1;
        }
    }

    let mut seen = vec![false; he.len()];
    let mut faces = Vec::with_capacity(groups.len());
    for group in groups {
        let mut loops: Vec<Vec<u32>> = Vec::new();
        for &p in &group {
            for start in he.of_polygon(p) {
                if seen[start as usize] || !is_boundary(start) {
                    continue;
                }
                let open = || SolidError::InvalidMergedFace {
                    polygon: group[0],
                    reason: "its boundary does not close".into(),
                };
                let mut corners = Vec::new();
                let mut h = start;
                loop {
                    seen[h as usize] = true;
                    corners.push(he.origin[h as usize]);
                    h = next_on_boundary(he, h, &is_boundary).ok_or_else(open)?;
                    if h == start {
                        break;
                    }
                    if seen[h as usize] {
                        return Err(open()); // a cycle not through `start`
                    }
                }
                loops.push(corners);
            }
        }
        faces.push(shape_face(group, loops, vertices, &degree, linear_tol)?);
    }
    Ok(faces)
}

/// The boundary half-edge that follows boundary half-edge `h` around its
/// face: turning about `h`'s end vertex through the face's own polygons.
fn next_on_boundary(he: &HalfEdges, h: u32, is_boundary: &impl Fn(u32) -> bool) -> Option<u32> {
    let mut g = he.next[h as usize];
    // At most all half-edges leaving the vertex; bounded for safety.
    for _ in 0..he.len() {
        if is_boundary(g) {
            return Some(g);
        }
        g = he.next[he.twin[g as usize] as usize];
    }
    None
}

/// Orders a face's loops (outer first), computes its plane and drops
/// the corners that are not vertices of the solid.
fn shape_face(
    polygons: Vec<u32>,
    loops: Vec<Vec<u32>>,
    vertices: &[DVec3],
    degree: &[u32],
    linear_tol: f64,
) -> Result<MergedFace, SolidError> {
    let points = |l: &[u32]| l.iter().map(|&v| vertices[v as usize]).collect::<Vec<_>>();
    let areas: Vec<DVec3> = loops.iter().map(|l| newell(&points(l))).collect();
    let normal = areas.iter().sum::<DVec3>().normalize_or_zero();
    let outer: Vec<usize> = (0..loops.len())
        .filter(|&i| areas[i].dot(normal) > 0.0)
        .collect();
    if outer.len() != 1 {
        return Err(SolidError::InvalidMergedFace {
            polygon: polygons[0],
            reason: format!(
                "{} of its {} boundary loops run counter-clockwise, not 1",
                outer.len(),
                loops.len()
            ),
        });
    }
    let mut ordered = vec![loops[outer[0]].clone()];
    ordered.extend(
        (0..loops.len())
            .filter(|&i| i != outer[0])
            .map(|i| loops[i].clone()),
    );

    for l in &mut ordered {
        let straight = |k: usize| {
            let n = l.len();
            let v = l[k] as usize;
            let (a, b) = (
                vertices[l[(k + n - 1) % n] as usize],
                vertices[l[(k + 1) % n] as usize],
            );
            let p = vertices[v];
            degree[v] == 2
                && (b - a).cross(p - a).length() <= linear_tol * (b - a).length()
                && (p - a).dot(b - p) > 0.0
        };
        let keep: Vec<bool> = (0..l.len()).map(|k| !straight(k)).collect();
        let mut k = 0;
        l.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        if l.len() < 3 {
            return Err(SolidError::InvalidMergedFace {
                polygon: polygons[0],
                reason: "a boundary loop has fewer than 3 corners".into(),
            });
        }
    }
    Ok(MergedFace {
        polygons,
        normal,
        loops: ordered,
    })
}
