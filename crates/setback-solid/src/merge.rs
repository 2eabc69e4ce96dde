//! From polygons to faces: adjacent coplanar polygons merge into one planar
//! face bounded by one outer loop and any number of holes, and vertices that
//! only two faces meet at (a straight corner on both loops) are dropped, the
//! edges either side becoming one.

use crate::halfedge::HalfEdges;
use crate::polygon::newell;
use crate::tolerance::InputTolerance;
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
/// joins the face of its neighbour when its normal points to the same side
/// as the face's and all its corners lie on the face's plane by `tol`. The
/// face's plane is that of all its polygons so far (area-weighted normal
/// through the mean corner), so long chains of slightly bent polygons do not
/// drift and many float32 triangles of one face agree. Each face grows from
/// its largest polygon, whose plane rounded corners tilt least (a sliver of
/// a fan-triangulated face, as a seed, would turn its neighbours away); the
/// faces are numbered by their first polygon in the file. Test:
/// `a_fan_merges_whatever_its_first_triangle`.
pub(crate) fn group_coplanar(
    he: &HalfEdges,
    polygons: &[Vec<u32>],
    vertices: &[DVec3],
    normals: &[DVec3],
    tol: &InputTolerance,
) -> Vec<Vec<u32>> {
    let mut face_of = vec![u32::MAX; polygons.len()];
    let mut faces = Vec::new();
    let mut stack = Vec::new();
    let points =
        |q: usize| -> Vec<DVec3> { polygons[q].iter().map(|&v| vertices[v as usize]).collect() };
    let areas: Vec<f64> = (0..polygons.len())
        .map(|q| newell(&points(q)).length())
        .collect();
    let mut seeds: Vec<usize> = (0..polygons.len()).collect();
    seeds.sort_by(|&a, &b| areas[b].total_cmp(&areas[a]));
    for seed in seeds {
        if face_of[seed] != u32::MAX {
            continue;
        }
        let face = faces.len() as u32;
        let mut plane = GroupPlane::default();
        plane.add(&points(seed));
        let mut members = vec![seed as u32];
        face_of[seed] = face;
        stack.push(seed as u32);
        while let Some(p) = stack.pop() {
            for h in he.of_polygon(p) {
                let q = he.polygon[he.twin[h as usize] as usize] as usize;
                if face_of[q] != u32::MAX {
                    continue;
                }
                let corners = points(q);
                let (n, d) = plane.plane();
                let coplanar =
                    normals[q].dot(n) > 0.0 && corners.iter().all(|&c| tol.on_plane(n, d, c));
                if coplanar {
                    plane.add(&corners);
                    face_of[q] = face;
                    members.push(q as u32);
                    stack.push(q as u32);
                }
            }
        }
        members.sort_unstable();
        faces.push(members);
    }
    faces.sort_unstable_by_key(|members| members[0]);
    faces
}

/// The plane of a growing group of polygons.
#[derive(Default)]
struct GroupPlane {
    /// Sum of Newell vectors (twice the area times the normal).
    area: DVec3,
    /// Sum of corners, relative to the first corner.
    sum: DVec3,
    origin: Option<DVec3>,
    count: usize,
}

impl GroupPlane {
    fn add(&mut self, corners: &[DVec3]) {
        let origin = *self.origin.get_or_insert(corners[0]);
        self.area += newell(corners);
        self.sum += corners.iter().map(|&c| c - origin).sum::<DVec3>();
        self.count += corners.len();
    }

    /// Unit normal and offset.
    fn plane(&self) -> (DVec3, f64) {
        let n = self.area.normalize_or_zero();
        let origin = self.origin.unwrap_or(DVec3::ZERO);
        (
            n,
            n.dot(origin) + n.dot(self.sum / self.count.max(1) as f64),
        )
    }
}

/// The boundary loops of each group of polygons, as vertex ids, outer loop
/// first; then drops the vertices that only two faces meet at.
pub(crate) fn merge_faces(
    he: &HalfEdges,
    groups: Vec<Vec<u32>>,
    vertices: &[DVec3],
    tol: &InputTolerance,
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
        faces.push(shape_face(group, loops, vertices, &degree, tol)?);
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
    tol: &InputTolerance,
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
            degree[v] == 2 && tol.on_line(a, b, p) && (p - a).dot(b - p) > 0.0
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

#[cfg(test)]
mod tests {
    use crate::real_like::Encoding;
    use crate::{polyhedra, read_bytes, Solid};

    /// A truncated cube written as OBJ with 6 digits, its octagons as fans
    /// of triangles whose first one is a sliver: grown from the sliver, an
    /// octagon split in two and the edge between the halves was refused as
    /// flat; grown from its largest triangle it is one face.
    #[test]
    fn a_fan_merges_whatever_its_first_triangle() {
        let solids = polyhedra::archimedean();
        let (_, soup) = solids.iter().find(|(n, _)| *n == "truncated cube").unwrap();
        let (bytes, format) = Encoding::Obj(6).real_like(soup, 91, 1.0);
        let solid = Solid::from_soup(&read_bytes(&bytes, format).unwrap()).unwrap();
        assert_eq!(solid.faces().len(), 14);
        assert_eq!(solid.edges().len(), 36);
    }
}
