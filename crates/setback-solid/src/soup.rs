//! [`PolygonSoup`]: indexed polygons without connectivity, as files hold them.
//!
//! Every reader returns one and every shape generator in [`crate::shapes`]
//! makes one; [`crate::Solid::from_soup`] turns one into a validated solid.
//! The writers for the file formats live beside their readers
//! ([`PolygonSoup::to_obj_string`], [`PolygonSoup::to_off_string`],
//! [`PolygonSoup::to_stl_ascii`], [`PolygonSoup::to_stl_binary`]).

use crate::BoundingBox;
use glam::DVec3;

/// Indexed polygons as read from a file: no connectivity and no checks beyond
/// what the file format itself demands.
///
/// Each polygon lists indices into `vertices` counter-clockwise seen from
/// outside the solid, so the right-hand rule gives the outward normal.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygonSoup {
    /// Vertex positions.
    pub vertices: Vec<DVec3>,
    /// Polygons as lists of indices into `vertices`, outward orientation.
    pub polygons: Vec<Vec<u32>>,
}

impl PolygonSoup {
    /// An empty soup.
    pub fn new() -> PolygonSoup {
        PolygonSoup::default()
    }

    /// Appends a vertex and returns its index.
    pub fn add_vertex(&mut self, p: DVec3) -> u32 {
        self.vertices.push(p);
        (self.vertices.len() - 1) as u32
    }

    /// Appends a polygon given by vertex indices (outward orientation).
    pub fn add_polygon(&mut self, indices: impl IntoIterator<Item = u32>) {
        self.polygons.push(indices.into_iter().collect());
    }

    /// Appends a polygon given by positions, adding one new vertex per corner.
    pub fn add_polygon_points(&mut self, points: impl IntoIterator<Item = DVec3>) {
        let polygon = points.into_iter().map(|p| self.add_vertex(p)).collect();
        self.polygons.push(polygon);
    }

    /// Appends all of `other`, shifting its indices past this soup's vertices.
    pub fn append(&mut self, other: &PolygonSoup) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.polygons.extend(
            other
                .polygons
                .iter()
                .map(|p| p.iter().map(|&i| i + base).collect()),
        );
    }

    /// The soup moved by `offset`.
    pub fn translated(mut self, offset: DVec3) -> PolygonSoup {
        for v in &mut self.vertices {
            *v += offset;
        }
        self
    }

    /// The soup with every polygon's orientation reversed (turned inside out).
    pub fn flipped(mut self) -> PolygonSoup {
        for p in &mut self.polygons {
            p.reverse();
        }
        self
    }

    /// The box around all vertices (used or not), `None` when there are none.
    pub fn bounding_box(&self) -> Option<BoundingBox> {
        BoundingBox::from_points(self.vertices.iter().copied())
    }

    /// Number of triangles the polygons split into (`n - 2` for an n-gon).
    pub fn triangle_count(&self) -> usize {
        self.polygons
            .iter()
            .map(|p| p.len().saturating_sub(2))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn append_shifts_indices() {
        let mut a = PolygonSoup::new();
        a.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y]);
        let b = a.clone().translated(DVec3::Z);
        a.append(&b);
        assert_eq!(a.vertices.len(), 6);
        assert_eq!(a.polygons[1], vec![3, 4, 5]);
        assert_eq!(a.vertices[3], DVec3::Z);
        assert_eq!(a.triangle_count(), 2);
    }

    #[test]
    fn flipped_reverses() {
        let mut a = PolygonSoup::new();
        a.add_polygon_points([DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ONE]);
        assert_eq!(a.flipped().polygons[0], vec![3, 2, 1, 0]);
    }
}
