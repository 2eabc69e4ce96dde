//! Healing to exact planes: after coplanar polygons have merged into faces,
//! every face gets its least-squares plane and every vertex moves to the
//! point nearest to the planes of its faces (their exact intersection where
//! three meet, least squares where more do); faces are refitted and vertices
//! moved again until nothing moves ([`heal`]). The healed solid is planar to
//! rounding, so every exactness claim of the rounding holds for it.
//!
//! Healing refuses ([`SolidError::HealingMovesTooFar`],
//! [`SolidError::HealingChangesModel`]) where a vertex would move farther
//! than the input tolerance, a face would turn over, an edge would collapse
//! or the iteration does not settle. A solid that is planar to rounding
//! already is returned unchanged, bit for bit. Tests: this module's, and the
//! `real_like` integration tests.

use crate::build::ModelChange;
use crate::merge::MergedFace;
use crate::tolerance::InputTolerance;
use crate::{Solid, SolidError};
use glam::{DMat3, DVec3};

/// Rounds of refitting and moving before healing gives up.
pub const MAX_HEALING_ROUNDS: usize = 200;

/// A face plane is settled when every vertex of the face is within this
/// many machine epsilons (times the model's extent) of it: rounding.
const SETTLED_ULPS: f64 = 16.0;

/// What healing did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Healing {
    /// The largest distance a vertex moved.
    pub max_displacement: f64,
    /// The solid vertex that moved farthest (`None` if none moved).
    pub vertex: Option<u32>,
    /// Rounds of refitting and moving (0: the solid was planar already).
    pub rounds: usize,
}

/// The plane `normal · x = offset` of a face.
#[derive(Clone, Copy, Debug)]
struct Plane {
    normal: DVec3,
    offset: f64,
}

/// `solid` with every face on its least-squares plane and every vertex on
/// its faces' planes (see the [module docs](self)); `tol` bounds how far a
/// vertex may move.
pub(crate) fn heal(solid: Solid, tol: &InputTolerance) -> Result<(Solid, Healing), SolidError> {
    let original: Vec<DVec3> = solid.vertices().to_vec();
    let face_vertices: Vec<Vec<u32>> = solid.faces().iter().map(distinct_corners).collect();
    let mut vertex_faces: Vec<Vec<u32>> = vec![Vec::new(); original.len()];
    for (f, vs) in face_vertices.iter().enumerate() {
        for &v in vs {
            vertex_faces[v as usize].push(f as u32);
        }
    }
    let bounds = solid.bounding_box();
    let scale = bounds.min.abs().max(bounds.max.abs()).max_element() + bounds.size().max_element();
    let settled = SETTLED_ULPS * f64::EPSILON * scale;

    let pencils = straight_corners(&solid, tol);
    let mut points = original.clone();
    let mut rounds = 0;
    let planes = loop {
        let mut planes = fit_planes(&solid, &face_vertices, &points)?;
        for pencil in &pencils {
            pencil.impose(&mut planes, &face_vertices[pencil.turned as usize], &points);
        }
        let (residual, v, f) = worst_residual(&planes, &face_vertices, &points);
        if residual <= settled {
            break planes;
        }
        if rounds == MAX_HEALING_ROUNDS {
            return Err(SolidError::HealingChangesModel {
                vertex: solid.source_vertex(v),
                change: ModelChange::DoesNotSettle {
                    polygon: solid.faces()[f as usize].source_polygons[0],
                    residual,
                    rounds,
                },
            });
        }
        for (v, p) in points.iter_mut().enumerate() {
            *p = nearest_to_planes(*p, vertex_faces[v].iter().map(|&f| planes[f as usize]));
        }
        rounds += 1;
    };
    if rounds == 0 {
        return Ok((solid, Healing::default()));
    }
    let healing = check_displacements(&solid, &original, &points, tol)?;
    check_edges(&solid, &points, tol)?;
    let merged: Vec<MergedFace> = solid
        .faces()
        .iter()
        .zip(&planes)
        .map(|(face, plane)| MergedFace {
            polygons: face.source_polygons.clone(),
            normal: plane.normal,
            loops: face.loops.clone(),
        })
        .collect();
    let rebuilt = Solid::assemble_again(&solid, &points, merged)?;
    Ok((rebuilt, Healing { rounds, ..healing }))
}

/// Three faces that must meet in one line: at a corner where a face's loop
/// runs straight on (within the input tolerance), the faces across its two
/// edges there meet it along the same line. Fitted separately, their
/// planes would meet in two lines at a tiny angle, whose contact lines
/// cross far away; healing turns the plane of `turned` about the line of
/// the other two instead. Test: `straight_corners_heal_to_one_line`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pencil {
    /// The face whose loop runs straight on through the corner.
    face: u32,
    /// The face across the edge arriving at the corner.
    across: u32,
    /// The face across the edge leaving it: its plane is turned to contain
    /// the line of `face` and `across`.
    turned: u32,
}

impl Pencil {
    /// Turns `turned`'s plane (least little) to contain the direction of
    /// the line of `face` and `across`, through its corners' mean.
    fn impose(&self, planes: &mut [Plane], corners: &[u32], points: &[DVec3]) {
        let line = planes[self.face as usize]
            .normal
            .cross(planes[self.across as usize].normal)
            .normalize();
        let plane = &mut planes[self.turned as usize];
        let normal = (plane.normal - line * plane.normal.dot(line)).normalize();
        if !normal.is_finite() || !line.is_finite() {
            return;
        }
        let origin = points[corners[0] as usize];
        let mean = corners
            .iter()
            .map(|&v| normal.dot(points[v as usize] - origin))
            .sum::<f64>()
            / corners.len() as f64;
        *plane = Plane {
            normal,
            offset: normal.dot(origin) + mean,
        };
    }
}

/// Every corner of a face loop that runs straight on within `tol`, as a
/// [`Pencil`] (one per corner whose two edges have different faces across).
fn straight_corners(solid: &Solid, tol: &InputTolerance) -> Vec<Pencil> {
    let p = solid.vertices();
    let across = |f: u32, a: u32, b: u32| {
        let e = solid.edge_between(a, b).expect("loop edges are edges");
        let faces = solid.edges()[e as usize].faces;
        if faces[0] == f {
            faces[1]
        } else {
            faces[0]
        }
    };
    let mut pencils = Vec::new();
    for (f, face) in solid.faces().iter().enumerate() {
        let f = f as u32;
        for lp in &face.loops {
            let n = lp.len();
            for k in 0..n {
                let (u, v, w) = (lp[(k + n - 1) % n], lp[k], lp[(k + 1) % n]);
                let (pu, pv, pw) = (p[u as usize], p[v as usize], p[w as usize]);
                if (pv - pu).dot(pw - pv) <= 0.0 || !tol.on_line(pu, pw, pv) {
                    continue;
                }
                let (a, b) = (across(f, u, v), across(f, v, w));
                if a != b {
                    pencils.push(Pencil {
                        face: f,
                        across: a,
                        turned: b,
                    });
                }
            }
        }
    }
    pencils
}

/// The vertex ids of a face, each once.
fn distinct_corners(face: &crate::Face) -> Vec<u32> {
    let mut vs: Vec<u32> = face.loops.iter().flatten().copied().collect();
    vs.sort_unstable();
    vs.dedup();
    vs
}

/// Every face's least-squares plane through `points`, oriented like the
/// face; a face that would turn over is refused.
fn fit_planes(
    solid: &Solid,
    face_vertices: &[Vec<u32>],
    points: &[DVec3],
) -> Result<Vec<Plane>, SolidError> {
    solid
        .faces()
        .iter()
        .zip(face_vertices)
        .map(|(face, vs)| {
            let corners: Vec<DVec3> = vs.iter().map(|&v| points[v as usize]).collect();
            let plane = least_squares_plane(&corners, face.normal);
            if plane.normal.dot(face.normal) <= 0.0 {
                return Err(SolidError::HealingChangesModel {
                    vertex: solid.source_vertex(vs[0]),
                    change: ModelChange::FaceTurnsOver {
                        polygon: face.source_polygons[0],
                    },
                });
            }
            Ok(plane)
        })
        .collect()
}

/// The plane minimising the squared distances of `points`, its normal on
/// the side of `reference`.
fn least_squares_plane(points: &[DVec3], reference: DVec3) -> Plane {
    // Relative to the first point, for precision far from the origin.
    let origin = points[0];
    let centroid = points.iter().map(|&p| p - origin).sum::<DVec3>() / points.len() as f64;
    let mut c = [[0.0; 3]; 3];
    for &p in points {
        let d = (p - origin - centroid).to_array();
        for (i, row) in c.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += d[i] * d[j];
            }
        }
    }
    let mut normal = smallest_eigenvector(c);
    if normal.dot(reference) < 0.0 {
        normal = -normal;
    }
    Plane {
        normal,
        offset: normal.dot(origin) + normal.dot(centroid),
    }
}

/// The unit eigenvector of the smallest eigenvalue of the symmetric `a`,
/// by cyclic Jacobi rotations.
fn smallest_eigenvector(mut a: [[f64; 3]; 3]) -> DVec3 {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-300 || off <= 1e-18 * diag {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (cs, sn) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = cs * akp - sn * akq;
                row[q] = sn * akp + cs * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            a[p] = std::array::from_fn(|k| cs * rp[k] - sn * rq[k]);
            a[q] = std::array::from_fn(|k| sn * rp[k] + cs * rq[k]);
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = cs * vp - sn * vq;
                row[q] = sn * vp + cs * vq;
            }
        }
    }
    let k = (0..3)
        .min_by(|&i, &j| a[i][i].total_cmp(&a[j][j]))
        .expect("three eigenvalues");
    DVec3::new(v[0][k], v[1][k], v[2][k]).normalize()
}

/// The largest distance of a face's vertex from the face's plane, with the
/// vertex and the face.
fn worst_residual(
    planes: &[Plane],
    face_vertices: &[Vec<u32>],
    points: &[DVec3],
) -> (f64, u32, u32) {
    let mut worst = (0.0, 0, 0);
    for (f, (plane, vs)) in planes.iter().zip(face_vertices).enumerate() {
        for &v in vs {
            let d = (plane.normal.dot(points[v as usize]) - plane.offset).abs();
            if d > worst.0 {
                worst = (d, v, f as u32);
            }
        }
    }
    worst
}

/// The point nearest to `planes` in the least-squares sense, found as a
/// step from `p`; directions the planes leave free keep `p`'s value (a
/// small Tikhonov term: `(sum n n^T + eps I) step = sum n (d - n · p)`).
fn nearest_to_planes(p: DVec3, planes: impl Iterator<Item = Plane>) -> DVec3 {
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    for plane in planes {
        let n = plane.normal;
        a += DMat3::from_cols(n * n.x, n * n.y, n * n.z);
        b += n * (plane.offset - n.dot(p));
    }
    let eps = 1e-12 * (a.x_axis.x + a.y_axis.y + a.z_axis.z);
    let step = (a + DMat3::from_diagonal(DVec3::splat(eps))).inverse() * b;
    if step.is_finite() {
        p + step
    } else {
        p
    }
}

/// The largest displacement, refused beyond the tolerance.
fn check_displacements(
    solid: &Solid,
    original: &[DVec3],
    points: &[DVec3],
    tol: &InputTolerance,
) -> Result<Healing, SolidError> {
    let (v, displacement) = original
        .iter()
        .zip(points)
        .map(|(a, b)| a.distance(*b))
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (v, d)| if d > best.1 { (v, d) } else { best },
        );
    if !tol.is_zero(displacement) {
        return Err(SolidError::HealingMovesTooFar {
            vertex: solid.source_vertex(v as u32),
            position: original[v],
            displacement,
            tolerance: tol.length,
        });
    }
    Ok(Healing {
        max_displacement: displacement,
        vertex: (displacement > 0.0).then_some(v as u32),
        rounds: 0,
    })
}

/// Refuses an edge that healing would shorten to nothing.
fn check_edges(solid: &Solid, points: &[DVec3], tol: &InputTolerance) -> Result<(), SolidError> {
    for edge in solid.edges() {
        let length = points[edge.a as usize].distance(points[edge.b as usize]);
        if tol.is_zero(length) {
            return Err(SolidError::HealingChangesModel {
                vertex: solid.source_vertex(edge.a),
                change: ModelChange::EdgeCollapses {
                    other: solid.source_vertex(edge.b),
                    length,
                },
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{shapes, BuildOptions, PolygonSoup};

    fn jittered(soup: &PolygonSoup, amount: f64, seed: u64) -> PolygonSoup {
        let mut s = soup.clone();
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for v in &mut s.vertices {
            *v += DVec3::new(next(), next(), next()) * amount;
        }
        s
    }

    fn planar_to_rounding(solid: &Solid) -> f64 {
        let mut worst: f64 = 0.0;
        for face in solid.faces() {
            for &v in face.loops.iter().flatten() {
                let p = solid.vertices()[v as usize];
                worst = worst.max((face.normal.dot(p) - face.offset).abs());
            }
        }
        worst
    }

    #[test]
    fn exact_solids_are_left_alone() {
        let soup = shapes::by_name("lbracket").unwrap();
        let solid = Solid::from_soup(&soup).unwrap();
        assert_eq!(solid.healing().rounds, 0);
        assert_eq!(solid.healing().max_displacement, 0.0);
    }

    #[test]
    fn jittered_cube_is_healed_to_exact_planes() {
        // Quads bent by 1e-6: within a tolerance of 1e-5, healed.
        let soup = jittered(&shapes::cube(1.0), 1e-6, 3);
        let options = BuildOptions {
            input_tolerance: Some(1e-5),
        };
        let solid = Solid::from_soup_with(&soup, &options).unwrap();
        let h = solid.healing();
        assert!(
            h.rounds >= 1 && h.max_displacement > 0.0 && h.max_displacement < 1e-5,
            "{h:?}"
        );
        assert!(
            planar_to_rounding(&solid) < 1e-14,
            "{}",
            planar_to_rounding(&solid)
        );
        assert_eq!(solid.faces().len(), 6);
    }

    #[test]
    fn many_sided_vertices_settle() {
        // Octahedron vertices (4 faces each) and a rhombic-like bipyramid of quads.
        let octahedron: Vec<DVec3> = [DVec3::X, DVec3::Y, DVec3::Z]
            .iter()
            .flat_map(|&a| [a, -a])
            .collect();
        let soup = jittered(&crate::hull::convex_hull(&octahedron).unwrap(), 1e-7, 5);
        let options = BuildOptions {
            input_tolerance: Some(1e-5),
        };
        let solid = Solid::from_soup_with(&soup, &options).unwrap();
        assert!(planar_to_rounding(&solid) < 1e-14);
        let soup = jittered(&shapes::by_name("lbracket").unwrap(), 1e-7, 7);
        let solid = Solid::from_soup_with(&soup, &options).unwrap();
        assert!(solid.healing().rounds >= 1);
        assert!(
            planar_to_rounding(&solid) < 1e-13,
            "{}",
            planar_to_rounding(&solid)
        );
    }

    #[test]
    fn too_far_is_refused_with_the_place() {
        // A house with a nearly flat roof (slope 0.01): its ridge vertex
        // moved sideways by 1e-3 leaves every polygon planar within 1e-4
        // (the roof quads bend by about 1e-5), but the ridge is where the
        // roof planes meet, farther than the tolerance: healing refuses.
        let house = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.01), (0.0, 1.0)];
        let base: Vec<glam::DVec2> = house.iter().map(|&(x, y)| glam::DVec2::new(x, y)).collect();
        let mut soup = shapes::prism(&base, 1.0);
        let ridge = soup
            .vertices
            .iter()
            .position(|p| (p.y - 1.01).abs() < 1e-12)
            .unwrap();
        soup.vertices[ridge].x += 1e-3;
        let options = BuildOptions {
            input_tolerance: Some(1e-4),
        };
        match Solid::from_soup_with(&soup, &options).unwrap_err() {
            SolidError::HealingMovesTooFar {
                vertex,
                displacement,
                tolerance,
                ..
            } => {
                assert_eq!(vertex as usize, ridge);
                assert!(
                    displacement > 2.0 * tolerance && tolerance == 1e-4,
                    "{displacement}"
                );
            }
            e => panic!("{e}"),
        }
        // With a tolerance above the displacement it heals.
        let options = BuildOptions {
            input_tolerance: Some(2e-3),
        };
        let solid = Solid::from_soup_with(&soup, &options).unwrap();
        assert!(solid.healing().max_displacement > 2e-4);
        assert!(planar_to_rounding(&solid) < 1e-14);
    }

    #[test]
    fn straight_corners_heal_to_one_line() {
        // The corner post (edges run straight on through a vertex), turned,
        // 10 sizes from the origin, with 7 significant digits.
        let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0);
        let mut soup = shapes::corner_post();
        for v in &mut soup.vertices {
            let p = q * *v + DVec3::new(17.0, -9.0, 21.0);
            *v = DVec3::from_array(p.to_array().map(|x| format!("{x:.6e}").parse().unwrap()));
        }
        let solid = Solid::from_soup(&soup).unwrap();
        let tol = InputTolerance::given(solid.input_tolerance());
        let pencils = straight_corners(&solid, &tol);
        assert!(!pencils.is_empty());
        // Every straight corner's two edges are parallel to rounding.
        let p = solid.vertices();
        for face in solid.faces() {
            for lp in &face.loops {
                let n = lp.len();
                for k in 0..n {
                    let (u, v, w) = (lp[(k + n - 1) % n], lp[k], lp[(k + 1) % n]);
                    let a = (p[v as usize] - p[u as usize]).normalize();
                    let b = (p[w as usize] - p[v as usize]).normalize();
                    if a.dot(b) > 0.5 {
                        assert!(a.cross(b).length() < 1e-12, "{}", a.cross(b).length());
                    }
                }
            }
        }
        assert!(planar_to_rounding(&solid) < 1e-13);
        let diagonal = solid.bounding_box().diagonal();
        crate::round(&solid, &crate::RoundOptions::new(0.02 * diagonal)).unwrap();
    }

    #[test]
    fn eigenvector_of_the_smallest_eigenvalue() {
        let a = [[4.0, 1.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 0.1]];
        let n = smallest_eigenvector(a);
        let m = DMat3::from_cols_array_2d(&a) * n;
        let lambda = m.dot(n);
        assert!((m - n * lambda).length() < 1e-12);
        assert!(lambda < 0.1);
    }
}
