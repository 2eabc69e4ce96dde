//! Building a [`Solid`] from a [`PolygonSoup`]: tolerances
//! ([`BuildOptions`]), what can be wrong ([`SolidError`]), what was repaired
//! ([`BuildWarning`]), and the steps in order:
//!
//! 1. indices in range, at least 3 corners per polygon, finite coordinates,
//!    a size the arithmetic can take ([`MIN_MODEL_SIZE`], [`MAX_COORDINATE`]);
//! 2. the input tolerance ([`InputTolerance`]) chosen, and vertices that
//!    are the same point by it welded (a warning says how many);
//! 3. each polygon: no zero-length edge, no repeated corner, non-zero area,
//!    planar, outline not self-intersecting;
//! 4. half-edges: closed (no open edge), manifold (two polygons per edge, one
//!    fan per vertex), consistently oriented;
//! 5. each shell encloses volume, positive (negative for a cavity): shells
//!    that are inside out are flipped, with a warning;
//! 6. adjacent coplanar polygons merged into faces with holes, and vertices
//!    where only two faces meet dropped;
//! 7. healed to exact planes ([`crate::heal`]): every vertex on the
//!    least-squares planes of its faces, refused where that moves a vertex
//!    farther than the tolerance or changes the model.
//!
//! Not checked: intersections between different faces (a solid passing
//! through itself, or two shells overlapping).

use crate::halfedge::HalfEdges;
use crate::heal::heal;
use crate::merge::{group_coplanar, merge_faces};
use crate::polygon::{self, newell, planarity_deviation};
use crate::shells::{inside_out, Shell};
use crate::tolerance::InputTolerance;
use crate::{weld, BoundingBox, PolygonSoup, Solid};
use glam::DVec3;
use std::fmt;
use thiserror::Error;

/// How a solid is built.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BuildOptions {
    /// The input tolerance in model units: points closer than this are the
    /// same point, corners this close to a plane lie on it (welding,
    /// planarity, coplanar merging, collinear corners, healing). `None`
    /// (the default) derives it from the coordinates
    /// ([`InputTolerance::from_points`]).
    pub input_tolerance: Option<f64>,
}

/// Why a soup is not the boundary of a solid. Vertex and polygon numbers are
/// indices into the soup (counting from 0); of vertices that are the same
/// point the lowest index is named.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SolidError {
    /// No polygons at all.
    #[error("the soup has no polygons")]
    Empty,
    /// A polygon refers to a vertex that does not exist.
    #[error("polygon {polygon}: vertex index {index} is out of range ({vertex_count} vertices)")]
    IndexOutOfRange {
        /// The polygon.
        polygon: u32,
        /// The bad index.
        index: u32,
        /// How many vertices there are.
        vertex_count: usize,
    },
    /// A polygon with fewer than three corners.
    #[error("polygon {polygon} has {count} corners, at least 3 are needed")]
    TooFewVertices {
        /// The polygon.
        polygon: u32,
        /// How many corners it has.
        count: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} is not finite: {position}")]
    NonFiniteVertex {
        /// The vertex.
        vertex: u32,
        /// Its position.
        position: DVec3,
    },
    /// The model is too large or too small for double precision: areas,
    /// volumes and tolerances (up to fourth powers of lengths) would
    /// overflow or underflow, and every later check would say something
    /// wrong (a cube of side 1e80 "intersects itself", one of 1e-100 "has
    /// zero area").
    #[error("the model is {size:e} across and its coordinates reach {extent:e}: supported are models at least {MIN_MODEL_SIZE:e} across with coordinates up to {MAX_COORDINATE:e}; scale the model")]
    SizeOutOfRange {
        /// The bounding box's longest side.
        size: f64,
        /// The largest coordinate magnitude.
        extent: f64,
    },
    /// Two consecutive corners of a polygon coincide (within tolerance).
    #[error("polygon {polygon}: the edge from vertex {a} to vertex {b} has length {length:e}, at most the tolerance")]
    ZeroLengthEdge {
        /// The polygon.
        polygon: u32,
        /// Start vertex.
        a: u32,
        /// End vertex.
        b: u32,
        /// Its length.
        length: f64,
    },
    /// A polygon passes through the same point twice (the same vertex, or
    /// two vertices at exactly the same position), not consecutively.
    #[error(
        "polygon {polygon} is degenerate: its corners {first} and {second} are the same point"
    )]
    RepeatedVertex {
        /// The polygon.
        polygon: u32,
        /// The first vertex.
        first: u32,
        /// The later vertex at the same position (may equal `first`).
        second: u32,
    },
    /// A polygon whose area is zero within tolerance (its height, area over
    /// longest edge, is at most the tolerance).
    #[error("polygon {polygon} has zero area ({area:e})")]
    ZeroAreaPolygon {
        /// The polygon.
        polygon: u32,
        /// Its area.
        area: f64,
    },
    /// A polygon whose corners do not lie in one plane.
    #[error("polygon {polygon} is not planar: vertex {vertex} is {deviation:e} from the polygon's plane (tolerance {tolerance:e})")]
    NonPlanarPolygon {
        /// The polygon.
        polygon: u32,
        /// The corner farthest from the plane.
        vertex: u32,
        /// Its distance from the plane (Newell normal through the centroid).
        deviation: f64,
        /// The distance allowed.
        tolerance: f64,
    },
    /// A polygon whose outline crosses or touches itself.
    #[error("polygon {polygon} intersects itself: its edge {:?} meets its edge {:?}", edges[0], edges[1])]
    SelfIntersectingPolygon {
        /// The polygon.
        polygon: u32,
        /// The two edges that meet, as vertex pairs.
        edges: [[u32; 2]; 2],
    },
    /// An edge with a polygon on one side only: the surface has a hole.
    #[error("the surface is open: the edge from vertex {a} to vertex {b} (polygon {polygon}) has no polygon on its other side")]
    OpenSurface {
        /// Start vertex, as the polygon runs.
        a: u32,
        /// End vertex.
        b: u32,
        /// The one polygon along it.
        polygon: u32,
    },
    /// An edge shared by three or more polygons.
    #[error("non-manifold edge between vertices {a} and {b}: {} polygons use it ({polygons:?})", polygons.len())]
    NonManifoldEdge {
        /// Lower vertex.
        a: u32,
        /// Higher vertex.
        b: u32,
        /// The polygons along it.
        polygons: Vec<u32>,
    },
    /// Two polygons run along their shared edge in the same direction: one
    /// of them faces the wrong way.
    #[error("inconsistent orientation: polygons {} and {} both run from vertex {a} to vertex {b}", polygons[0], polygons[1])]
    InconsistentOrientation {
        /// Start vertex.
        a: u32,
        /// End vertex.
        b: u32,
        /// The two polygons.
        polygons: [u32; 2],
    },
    /// The polygons around a vertex form several separate fans: solids
    /// touching at a point (or along an edge, where the edge is fine but
    /// its end vertices are not).
    #[error("non-manifold vertex {vertex}: its polygons form {fans} separate fans (bodies touching at a point)")]
    NonManifoldVertex {
        /// The vertex.
        vertex: u32,
        /// Number of fans.
        fans: usize,
    },
    /// A closed shell that encloses no volume (its mean thickness, volume
    /// over area, is at most the tolerance): two sheets lying on each other.
    #[error("the shell of polygon {polygon} encloses no volume (signed volume {volume:e})")]
    FlatShell {
        /// The lowest polygon of the shell.
        polygon: u32,
        /// Its signed volume.
        volume: f64,
    },
    /// Healing to exact planes would move a vertex farther than the input
    /// tolerance: the faces around it are not planar enough to be planes.
    #[error("vertex {vertex} at {position}: healing the faces to exact planes would move it by {displacement:e}, more than the input tolerance {tolerance:e} (the faces around it are not planar; a larger --input-tolerance heals it)")]
    HealingMovesTooFar {
        /// The vertex (soup index).
        vertex: u32,
        /// Its position.
        position: DVec3,
        /// How far it would move.
        displacement: f64,
        /// The input tolerance.
        tolerance: f64,
    },
    /// Healing to exact planes would change the model.
    #[error("vertex {vertex}: healing the faces to exact planes would change the model: {change}")]
    HealingChangesModel {
        /// The vertex (soup index).
        vertex: u32,
        /// What would happen.
        change: ModelChange,
    },
    /// Coplanar polygons merged into something that is not a face with one
    /// outer boundary (only possible for nearly degenerate input).
    #[error(
        "the coplanar polygons merged with polygon {polygon} do not form a valid face: {reason}"
    )]
    InvalidMergedFace {
        /// The lowest polygon of the face.
        polygon: u32,
        /// What is wrong.
        reason: String,
    },
}

/// How healing would change a model ([`SolidError::HealingChangesModel`]).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ModelChange {
    /// A face through the vertex would turn over.
    #[error("the face of polygon {polygon} would turn over")]
    FaceTurnsOver {
        /// The face's lowest polygon.
        polygon: u32,
    },
    /// The vertex and another would meet.
    #[error("it and vertex {other} would meet (the edge between them {length:e} long)")]
    EdgeCollapses {
        /// The other vertex (soup index).
        other: u32,
        /// The edge's healed length.
        length: f64,
    },
    /// The iteration does not settle.
    #[error("it does not settle on the plane of the face of polygon {polygon} ({residual:e} off after {rounds} rounds)")]
    DoesNotSettle {
        /// The face's lowest polygon.
        polygon: u32,
        /// The vertex's distance from the plane.
        residual: f64,
        /// Rounds done.
        rounds: usize,
    },
}

/// The least model size (bounding box's longest side) [`Solid::from_soup`] accepts.
pub const MIN_MODEL_SIZE: f64 = 1e-50;
/// The largest coordinate magnitude [`Solid::from_soup`] accepts.
pub const MAX_COORDINATE: f64 = 1e50;

/// Something the builder repaired.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildWarning {
    /// Vertices at the same point as a lower-numbered vertex (within the
    /// input tolerance) were merged with it.
    WeldedVertices {
        /// How many vertices were merged away.
        count: usize,
    },
    /// A shell was inside out (negative volume, or positive for a cavity)
    /// and its polygons were reversed.
    FlippedShell {
        /// Lowest polygon of the shell.
        first_polygon: u32,
        /// Number of polygons in the shell.
        polygons: usize,
        /// Its signed volume before flipping.
        volume: f64,
    },
}

impl SolidError {
    /// The same error with vertex numbers counted from `vertex_base` and
    /// polygon numbers from `polygon_base` (1 and 1 for OBJ, 0 and 0 for
    /// OFF, polygons 1 for STL facets): the file's own numbering.
    pub fn numbered_from(self, vertex_base: u32, polygon_base: u32) -> SolidError {
        let v = |x: u32| x + vertex_base;
        let p = |x: u32| x + polygon_base;
        use SolidError as E;
        match self {
            E::IndexOutOfRange {
                polygon,
                index,
                vertex_count,
            } => E::IndexOutOfRange {
                polygon: p(polygon),
                index: v(index),
                vertex_count,
            },
            E::TooFewVertices { polygon, count } => E::TooFewVertices {
                polygon: p(polygon),
                count,
            },
            E::NonFiniteVertex { vertex, position } => E::NonFiniteVertex {
                vertex: v(vertex),
                position,
            },
            E::ZeroLengthEdge {
                polygon,
                a,
                b,
                length,
            } => E::ZeroLengthEdge {
                polygon: p(polygon),
                a: v(a),
                b: v(b),
                length,
            },
            E::RepeatedVertex {
                polygon,
                first,
                second,
            } => E::RepeatedVertex {
                polygon: p(polygon),
                first: v(first),
                second: v(second),
            },
            E::ZeroAreaPolygon { polygon, area } => E::ZeroAreaPolygon {
                polygon: p(polygon),
                area,
            },
            E::NonPlanarPolygon {
                polygon,
                vertex,
                deviation,
                tolerance,
            } => E::NonPlanarPolygon {
                polygon: p(polygon),
                vertex: v(vertex),
                deviation,
                tolerance,
            },
            E::SelfIntersectingPolygon { polygon, edges } => E::SelfIntersectingPolygon {
                polygon: p(polygon),
                edges: edges.map(|e| e.map(v)),
            },
            E::OpenSurface { a, b, polygon } => E::OpenSurface {
                a: v(a),
                b: v(b),
                polygon: p(polygon),
            },
            E::NonManifoldEdge { a, b, polygons } => E::NonManifoldEdge {
                a: v(a),
                b: v(b),
                polygons: polygons.into_iter().map(p).collect(),
            },
            E::InconsistentOrientation { a, b, polygons } => E::InconsistentOrientation {
                a: v(a),
                b: v(b),
                polygons: polygons.map(p),
            },
            E::NonManifoldVertex { vertex, fans } => E::NonManifoldVertex {
                vertex: v(vertex),
                fans,
            },
            E::FlatShell { polygon, volume } => E::FlatShell {
                polygon: p(polygon),
                volume,
            },
            E::HealingMovesTooFar {
                vertex,
                position,
                displacement,
                tolerance,
            } => E::HealingMovesTooFar {
                vertex: v(vertex),
                position,
                displacement,
                tolerance,
            },
            E::HealingChangesModel { vertex, change } => E::HealingChangesModel {
                vertex: v(vertex),
                change: match change {
                    ModelChange::FaceTurnsOver { polygon } => ModelChange::FaceTurnsOver {
                        polygon: p(polygon),
                    },
                    ModelChange::EdgeCollapses { other, length } => ModelChange::EdgeCollapses {
                        other: v(other),
                        length,
                    },
                    ModelChange::DoesNotSettle {
                        polygon,
                        residual,
                        rounds,
                    } => ModelChange::DoesNotSettle {
                        polygon: p(polygon),
                        residual,
                        rounds,
                    },
                },
            },
            E::InvalidMergedFace { polygon, reason } => E::InvalidMergedFace {
                polygon: p(polygon),
                reason,
            },
            other @ (E::Empty | E::SizeOutOfRange { .. }) => other,
        }
    }
}

impl fmt::Display for BuildWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildWarning::WeldedVertices { count } => write!(
                f,
                "{count} vertices at the same point as an earlier vertex (within the input tolerance) were merged with it"
            ),
            BuildWarning::FlippedShell {
                first_polygon,
                polygons,
                volume,
            } => write!(
                f,
                "the shell of polygon {first_polygon} ({polygons} polygons) was inside out (signed volume {volume:e}); it was turned"
            ),
        }
    }
}

impl Solid {
    /// Builds a solid with the default [`BuildOptions`].
    ///
    /// ```
    /// use setback_solid::{shapes, Solid};
    /// let solid = Solid::from_soup(&shapes::cube(2.0)).unwrap();
    /// assert_eq!((solid.vertices().len(), solid.edges().len(), solid.faces().len()), (8, 12, 6));
    /// assert!((solid.volume() - 8.0).abs() < 1e-12);
    /// ```
    pub fn from_soup(soup: &PolygonSoup) -> Result<Solid, SolidError> {
        Solid::from_soup_with(soup, &BuildOptions::default())
    }

    /// Validates `soup` as the boundary of a solid and builds the solid
    /// (see the [module docs](crate::build) for the steps).
    pub fn from_soup_with(soup: &PolygonSoup, options: &BuildOptions) -> Result<Solid, SolidError> {
        // 1. Indices, corner counts, finite coordinates; the tolerance.
        let vertices = &soup.vertices;
        check_indices(soup)?;
        if let Some(v) = vertices.iter().position(|p| !p.is_finite()) {
            return Err(SolidError::NonFiniteVertex {
                vertex: v as u32,
                position: vertices[v],
            });
        }
        let used = used_vertices(soup);
        let bounds = BoundingBox::from_points(used.iter().copied()).ok_or(SolidError::Empty)?;
        // Sides and magnitudes, not the diagonal: no squares to under- or
        // overflow. (A model of size 0 is a point: its edges have length
        // 0, said below.)
        let size = (bounds.max - bounds.min).max_element();
        let extent = bounds.min.abs().max(bounds.max.abs()).max_element();
        // Written so that NaN fails too.
        let size_ok = size >= MIN_MODEL_SIZE || size == 0.0;
        let extent_ok = extent <= MAX_COORDINATE;
        if !size_ok || !extent_ok {
            return Err(SolidError::SizeOutOfRange { size, extent });
        }
        // 2. The input tolerance; vertices that are the same point become one.
        let input = match options.input_tolerance {
            Some(t) => InputTolerance::given(t),
            None => InputTolerance::from_points(&used),
        };
        let tol = input.length;
        let mut warnings = Vec::new();
        let representative = weld::representatives(vertices, &input);
        let mut merged_away = vec![false; vertices.len()];
        for &v in soup.polygons.iter().flatten() {
            merged_away[v as usize] = representative[v as usize] != v;
        }
        let count = merged_away.iter().filter(|&&m| m).count();
        if count > 0 {
            warnings.push(BuildWarning::WeldedVertices { count });
        }
        let mut polygons: Vec<Vec<u32>> = soup
            .polygons
            .iter()
            .map(|p| p.iter().map(|&v| representative[v as usize]).collect())
            .collect();

        // 3. Each polygon on its own.
        let mut normals = Vec::with_capacity(polygons.len());
        for (p, (original, welded)) in soup.polygons.iter().zip(&polygons).enumerate() {
            normals.push(check_polygon(p as u32, original, welded, vertices, tol)?);
        }

        // 4. Closed, manifold, consistently oriented.
        let mut he = HalfEdges::build(&polygons, vertices.len())?;

        // 5. Shells the right way out.
        let (shell_of, shell_count) = he.shells();
        let shells = Shell::collect(&shell_of, shell_count, &polygons, vertices);
        if let Some(flat) = shells.iter().find(|s| s.volume.abs() <= tol * s.area) {
            return Err(SolidError::FlatShell {
                polygon: flat.polygons[0],
                volume: flat.volume,
            });
        }
        let flip = inside_out(&shells, &polygons, vertices);
        if flip.iter().any(|&f| f) {
            for (shell, _) in shells.iter().zip(&flip).filter(|(_, &f)| f) {
                warnings.push(BuildWarning::FlippedShell {
                    first_polygon: shell.polygons[0],
                    polygons: shell.polygons.len(),
                    volume: shell.volume,
                });
                for &p in &shell.polygons {
                    polygons[p as usize].reverse();
                    normals[p as usize] = -normals[p as usize];
                }
            }
            he = HalfEdges::build(&polygons, vertices.len())?;
        }

        // 6. Faces from coplanar polygons; only true corners stay vertices.
        let groups = group_coplanar(&he, &polygons, vertices, &normals, &input);
        let faces = merge_faces(&he, groups, vertices, &input)?;
        let solid = Solid::assemble(vertices, faces, warnings)?;

        // 7. Exact planes.
        let (mut solid, healing) = heal(solid, &input)?;
        solid.set_build_record(tol, healing);
        Ok(solid)
    }
}

/// The positions some polygon uses, each once, in vertex order.
fn used_vertices(soup: &PolygonSoup) -> Vec<DVec3> {
    let mut used = vec![false; soup.vertices.len()];
    for &v in soup.polygons.iter().flatten() {
        used[v as usize] = true;
    }
    soup.vertices
        .iter()
        .zip(used)
        .filter_map(|(&p, u)| u.then_some(p))
        .collect()
}

fn check_indices(soup: &PolygonSoup) -> Result<(), SolidError> {
    if soup.polygons.is_empty() {
        return Err(SolidError::Empty);
    }
    for (p, corners) in soup.polygons.iter().enumerate() {
        if corners.len() < 3 {
            return Err(SolidError::TooFewVertices {
                polygon: p as u32,
                count: corners.len(),
            });
        }
        if let Some(&index) = corners.iter().find(|&&v| v as usize >= soup.vertices.len()) {
            return Err(SolidError::IndexOutOfRange {
                polygon: p as u32,
                index,
                vertex_count: soup.vertices.len(),
            });
        }
    }
    Ok(())
}

/// Checks one polygon (`welded`: its corners after welding; `original`: as
/// in the soup, for messages) and returns its unit normal.
fn check_polygon(
    polygon: u32,
    original: &[u32],
    welded: &[u32],
    vertices: &[DVec3],
    tol: f64,
) -> Result<DVec3, SolidError> {
    let n = welded.len();
    let points: Vec<DVec3> = welded.iter().map(|&v| vertices[v as usize]).collect();
    let mut longest = 0.0f64;
    for k in 0..n {
        let length = points[k].distance(points[(k + 1) % n]);
        longest = longest.max(length);
        if welded[k] == welded[(k + 1) % n] || length <= tol {
            return Err(SolidError::ZeroLengthEdge {
                polygon,
                a: original[k],
                b: original[(k + 1) % n],
                length,
            });
        }
    }
    let mut sorted: Vec<(u32, usize)> = welded.iter().copied().zip(0..).collect();
    sorted.sort_unstable();
    if let Some(w) = sorted.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(SolidError::RepeatedVertex {
            polygon,
            first: original[w[0].1],
            second: original[w[1].1],
        });
    }
    let twice_area = newell(&points);
    let area = twice_area.length() / 2.0;
    if area <= 0.5 * tol * longest {
        return Err(SolidError::ZeroAreaPolygon { polygon, area });
    }
    let normal = twice_area / (2.0 * area);
    if n > 3 {
        let (deviation, k) = planarity_deviation(&points, normal);
        if deviation > tol {
            return Err(SolidError::NonPlanarPolygon {
                polygon,
                vertex: original[k],
                deviation,
                tolerance: tol,
            });
        }
        let flat = polygon::project(&points, normal);
        if let Some((i, j)) = polygon::self_intersection(&flat, tol) {
            let edge = |i: usize| [original[i], original[(i + 1) % n]];
            return Err(SolidError::SelfIntersectingPolygon {
                polygon,
                edges: [edge(i), edge(j)],
            });
        }
    }
    Ok(normal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use glam::DVec2;

    fn build(soup: &PolygonSoup) -> Result<Solid, SolidError> {
        Solid::from_soup(soup)
    }

    fn cube() -> PolygonSoup {
        shapes::cube(1.0)
    }

    #[test]
    fn malformed_soups() {
        assert_eq!(build(&PolygonSoup::new()).unwrap_err(), SolidError::Empty);

        let mut s = cube();
        s.polygons[2][1] = 8;
        assert!(matches!(
            build(&s).unwrap_err(),
            SolidError::IndexOutOfRange {
                polygon: 2,
                index: 8,
                vertex_count: 8
            }
        ));

        let mut s = cube();
        s.polygons[4].truncate(2);
        assert!(matches!(
            build(&s).unwrap_err(),
            SolidError::TooFewVertices {
                polygon: 4,
                count: 2
            }
        ));

        let mut s = cube();
        s.vertices[5].y = f64::NAN;
        assert!(matches!(
            build(&s).unwrap_err(),
            SolidError::NonFiniteVertex { vertex: 5, .. }
        ));
    }

    #[test]
    fn degenerate_polygons() {
        // A cube whose top quad has a corner twice in a row.
        let mut s = cube();
        let top = s.polygons[1].clone();
        s.polygons[1] = vec![top[0], top[1], top[1], top[2], top[3]];
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::ZeroLengthEdge { polygon: 1, .. }),
            "{e}"
        );

        // Two vertex indices at the same position, consecutive.
        let mut s = cube();
        let dup = s.add_vertex(s.vertices[top[1] as usize]);
        s.polygons[1] = vec![top[0], top[1], dup, top[2], top[3]];
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::ZeroLengthEdge { polygon: 1, a, b, length } if a == top[1] && b == dup && length == 0.0),
            "{e}"
        );

        // A corner visited twice, not consecutively: a degenerate polygon.
        let mut s = PolygonSoup::new();
        for (x, y) in [(0., 0.), (2., 0.), (2., 2.), (1., 1.), (0., 2.)] {
            s.add_vertex(DVec3::new(x, y, 0.0));
        }
        let again = s.add_vertex(DVec3::new(2.0, 0.0, 0.0));
        s.add_polygon([0, 1, 2, 3, 4, again, 3]);
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::RepeatedVertex { polygon: 0, .. }),
            "{e}"
        );

        // Collinear triangle: zero area.
        let mut s = PolygonSoup::new();
        s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::X * 2.0]);
        s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y]);
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::ZeroAreaPolygon { polygon: 0, .. }),
            "{e}"
        );
    }

    #[test]
    fn non_planar_quad() {
        let mut s = cube();
        // Lift one corner of the cube: its three quads bend.
        let v = s.polygons[1][2];
        s.vertices[v as usize].z += 0.01;
        let e = build(&s).unwrap_err();
        match e {
            SolidError::NonPlanarPolygon {
                deviation,
                tolerance,
                ..
            } => {
                assert!((deviation - 0.0025).abs() < 1e-5, "{deviation}");
                // Three significant digits: capped at 1e-4 of the size.
                assert!(
                    tolerance <= 1.01 * crate::tolerance::MAX_RELATIVE,
                    "{tolerance}"
                );
            }
            e => panic!("{e}"),
        }
        assert!(build(&s).unwrap_err().to_string().contains("is not planar"));
    }

    #[test]
    fn self_intersecting_outline() {
        // A pentagram: planar, non-zero Newell area, crossing itself.
        let five = shapes::regular_polygon(5, 1.0);
        let mut s = PolygonSoup::new();
        s.add_polygon_points([0, 2, 4, 1, 3].map(|i| five[i].extend(0.0)));
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::SelfIntersectingPolygon { polygon: 0, .. }),
            "{e}"
        );
    }

    #[test]
    fn open_surface() {
        let mut s = cube();
        s.polygons.remove(3);
        let e = build(&s).unwrap_err();
        assert!(matches!(e, SolidError::OpenSurface { .. }), "{e}");
        assert!(e
            .to_string()
            .starts_with("the surface is open: the edge from vertex"));
    }

    #[test]
    fn non_manifold_edge_with_three_polygons() {
        // A fin hanging off a cube edge.
        let mut s = cube();
        let (a, b) = (s.polygons[0][0], s.polygons[0][1]);
        let tip = s.add_vertex(DVec3::new(0.5, -1.0, -1.0));
        s.add_polygon([a, b, tip]);
        let e = build(&s).unwrap_err();
        assert!(
            matches!(&e, SolidError::NonManifoldEdge { polygons, .. } if polygons.len() == 3),
            "{e}"
        );
        // Two cubes sharing one edge: four polygons along it.
        let e = build(&shapes::polycube(&[[0, 0, 0], [1, 1, 0]])).unwrap_err();
        assert!(
            matches!(&e, SolidError::NonManifoldEdge { polygons, .. } if polygons.len() == 4),
            "{e}"
        );
    }

    #[test]
    fn inconsistent_orientation() {
        let mut s = cube();
        s.polygons[5].reverse();
        let e = build(&s).unwrap_err();
        assert!(
            matches!(
                e,
                SolidError::InconsistentOrientation {
                    polygons: [_, _],
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn two_cubes_touching_at_a_vertex() {
        // Separate vertex lists, welded where the corners coincide.
        let mut s = cube();
        s.append(&cube().translated(DVec3::ONE));
        let e = build(&s).unwrap_err();
        assert!(
            matches!(e, SolidError::NonManifoldVertex { fans: 2, .. }),
            "{e}"
        );
        // The same as a polycube.
        let e = build(&shapes::polycube(&[[0, 0, 0], [1, 1, 1]])).unwrap_err();
        assert!(
            matches!(e, SolidError::NonManifoldVertex { fans: 2, .. }),
            "{e}"
        );
    }

    #[test]
    fn inside_out_is_flipped_with_a_warning() {
        let solid = build(&cube().flipped()).unwrap();
        assert!((solid.volume() - 1.0).abs() < 1e-12);
        assert!(matches!(
            solid.warnings(),
            [BuildWarning::FlippedShell { first_polygon: 0, polygons: 6, volume }] if *volume < 0.0
        ));
        assert!(solid.warnings()[0].to_string().contains("inside out"));
    }

    #[test]
    fn flat_shell() {
        // Two triangles back to back: closed and manifold, but no volume.
        let mut s = PolygonSoup::new();
        s.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y]);
        s.add_polygon([0, 2, 1]);
        let e = build(&s).unwrap_err();
        assert!(matches!(e, SolidError::FlatShell { polygon: 0, .. }), "{e}");
    }

    #[test]
    fn cavity_is_not_flipped() {
        let solid = build(&shapes::hollow_cube(3.0, 1.0)).unwrap();
        assert!(solid.warnings().is_empty());
        assert_eq!(solid.shell_count(), 2);
        assert_eq!(solid.euler_characteristic(), 4);
        assert!((solid.volume() - 26.0).abs() < 1e-12);
        // Inside out as a whole: both shells flip.
        let solid = build(&shapes::hollow_cube(3.0, 1.0).flipped()).unwrap();
        assert_eq!(solid.warnings().len(), 2);
        assert!((solid.volume() - 26.0).abs() < 1e-12);
    }

    #[test]
    fn duplicate_vertices_are_welded_with_a_warning() {
        // Each face with its own four corners, as some OBJ exporters write.
        let c = cube();
        let mut s = PolygonSoup::new();
        for p in &c.polygons {
            s.add_polygon_points(p.iter().map(|&i| c.vertices[i as usize]));
        }
        let solid = build(&s).unwrap();
        assert_eq!(
            solid.warnings(),
            &[BuildWarning::WeldedVertices { count: 16 }]
        );
        assert_eq!(solid.vertices().len(), 8);
    }

    #[test]
    fn tolerances_are_relative_to_size() {
        for scale in [1e-6, 1.0, 1e6] {
            let base: Vec<DVec2> = shapes::regular_polygon(9, scale);
            let solid = build(&shapes::prism(&base, scale)).unwrap();
            assert_eq!(solid.faces().len(), 11, "scale {scale}");
        }
        // A slightly bent quad passes with the derived tolerance, healed,
        // and is refused with a tighter one.
        let mut s = cube();
        let v = s.polygons[1][2];
        s.vertices[v as usize].z += 1e-8;
        assert!(build(&s).unwrap().healing().max_displacement > 0.0);
        let tight = BuildOptions {
            input_tolerance: Some(1e-10),
        };
        assert!(Solid::from_soup_with(&s, &tight).is_err());
        let loose = BuildOptions {
            input_tolerance: Some(1e-6),
        };
        assert!(Solid::from_soup_with(&s, &loose).is_ok());
    }

    #[test]
    fn extreme_coordinates_do_not_panic() {
        let mut huge = cube();
        for v in &mut huge.vertices {
            *v = (*v - DVec3::splat(0.5)) * 3e307;
        }
        assert!(matches!(
            build(&huge).unwrap_err(),
            SolidError::SizeOutOfRange { extent, .. } if extent == 0.5 * 3e307
        ));
        let mut point = cube();
        point.vertices.iter_mut().for_each(|v| *v = DVec3::ONE);
        assert!(matches!(
            build(&point).unwrap_err(),
            SolidError::ZeroLengthEdge { .. }
        ));
        let tiny = cube().translated(DVec3::splat(-0.5));
        let tiny = PolygonSoup {
            vertices: tiny.vertices.iter().map(|&v| v * 1e-50).collect(),
            ..tiny.clone()
        };
        assert_eq!(build(&tiny).unwrap().faces().len(), 6);
        // Squared areas underflow below about 1e-75: refused by size.
        let tinier = PolygonSoup {
            vertices: tiny.vertices.iter().map(|&v| v * 1e-250).collect(),
            ..tiny
        };
        let e = build(&tinier).unwrap_err();
        assert!(matches!(e, SolidError::SizeOutOfRange { .. }), "{e}");
        assert!(
            e.to_string()
                .contains("supported are models at least 1e-50 across"),
            "{e}"
        );
    }
}
