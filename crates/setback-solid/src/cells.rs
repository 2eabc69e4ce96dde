//! Solids made of the cells of a rectilinear grid: the surface between
//! filled and empty cells, one quad per cell side, coplanar quads not merged
//! (that is [`crate::Solid::from_soup`]'s job). Polycubes, unions of boxes
//! and Menger sponges are made this way.
//!
//! Cells that touch only along an edge or at a corner make a non-manifold
//! surface; the builder reports those as [`crate::SolidError::NonManifoldEdge`]
//! and [`crate::SolidError::NonManifoldVertex`].

use crate::{BoundingBox, PolygonSoup};
use glam::DVec3;
use std::collections::HashSet;

/// The surface of the filled cells of the grid with the given plane
/// coordinates along x, y and z (each increasing); cell `[i, j, k]` spans
/// `xs[i]..xs[i + 1]` and so on. Outward orientation.
pub fn grid_cells(axes: [&[f64]; 3], filled: impl Fn([usize; 3]) -> bool) -> PolygonSoup {
    let cells = axes.map(|a| a.len().saturating_sub(1));
    let points = cells.map(|c| c + 1);
    let point_id = |p: [usize; 3]| p[0] + points[0] * (p[1] + points[1] * p[2]);
    let mut vertex_of = vec![u32::MAX; points.iter().product()];
    let mut soup = PolygonSoup::new();
    let is_filled = |c: [usize; 3]| (0..3).all(|a| c[a] < cells[a]) && filled(c);
    for k in 0..cells[2] {
        for j in 0..cells[1] {
            for i in 0..cells[0] {
                let cell = [i, j, k];
                if !is_filled(cell) {
                    continue;
                }
                for a in 0..3 {
                    for side in 0..2 {
                        let mut neighbour = cell;
                        // wrapping_sub: below 0 becomes huge, i.e. outside.
                        neighbour[a] = if side == 1 {
                            cell[a] + 1
                        } else {
                            cell[a].wrapping_sub(1)
                        };
                        if is_filled(neighbour) {
                            continue;
                        }
                        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                        // e_b × e_c = e_a: this order faces +a; reversed faces -a.
                        let mut square = [(0, 0), (1, 0), (1, 1), (0, 1)];
                        if side == 0 {
                            square.reverse();
                        }
                        let quad = square.map(|(db, dc)| {
                            let mut p = cell;
                            p[a] += side;
                            p[b] += db;
                            p[c] += dc;
                            let id = &mut vertex_of[point_id(p)];
                            if *id == u32::MAX {
                                *id = soup.add_vertex(DVec3::new(
                                    axes[0][p[0]],
                                    axes[1][p[1]],
                                    axes[2][p[2]],
                                ));
                            }
                            *id
                        });
                        soup.add_polygon(quad);
                    }
                }
            }
        }
    }
    soup
}

/// The union of unit cubes: cell `[x, y, z]` is the cube from `(x, y, z)` to
/// `(x + 1, y + 1, z + 1)`. Repeated cells count once.
///
/// ```
/// use setback_solid::{shapes, Solid, SolidError};
/// // Two cubes sharing only an edge: not a manifold.
/// let soup = shapes::polycube(&[[0, 0, 0], [1, 1, 0]]);
/// assert!(matches!(Solid::from_soup(&soup), Err(SolidError::NonManifoldEdge { .. })));
/// ```
pub fn polycube(cells: &[[i32; 3]]) -> PolygonSoup {
    let Some(first) = cells.first() else {
        return PolygonSoup::new();
    };
    let (mut lo, mut hi) = (*first, *first);
    for c in cells {
        for a in 0..3 {
            lo[a] = lo[a].min(c[a]);
            hi[a] = hi[a].max(c[a]);
        }
    }
    let set: HashSet<[i32; 3]> = cells.iter().copied().collect();
    let axes: [Vec<f64>; 3] = std::array::from_fn(|a| (lo[a]..=hi[a] + 1).map(f64::from).collect());
    grid_cells([&axes[0], &axes[1], &axes[2]], |c| {
        set.contains(&[0, 1, 2].map(|a| lo[a] + c[a] as i32))
    })
}

/// The union of boxes, as grid cells between all their coordinates: the
/// surface is split wherever another box's side plane passes.
pub fn box_union(boxes: &[BoundingBox]) -> PolygonSoup {
    let axes: [Vec<f64>; 3] = std::array::from_fn(|a| {
        let mut c: Vec<f64> = boxes.iter().flat_map(|b| [b.min[a], b.max[a]]).collect();
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    });
    grid_cells([&axes[0], &axes[1], &axes[2]], |c| {
        let center =
            DVec3::from_array([0, 1, 2].map(|a| (axes[a][c[a]] + axes[a][c[a] + 1]) / 2.0));
        boxes.iter().any(|b| b.contains(center))
    })
}

/// The Menger sponge of the given level, as `20^level` unit cubes in a cube
/// of side `3^level`: level 0 is one cube, level 1 has genus 5. Its surface
/// is a closed 2-manifold (the cubes that touch along an edge also share
/// a face with a common neighbour). Practical up to level 3 or 4.
pub fn menger_sponge(level: u32) -> PolygonSoup {
    let side = 3usize.pow(level);
    let axis: Vec<f64> = (0..=side).map(|i| i as f64).collect();
    grid_cells([&axis, &axis, &axis], |c| {
        let mut c = c;
        for _ in 0..level {
            if c.iter().filter(|&&x| x % 3 == 1).count() >= 2 {
                return false;
            }
            c = c.map(|x| x / 3);
        }
        true
    })
}

/// A plate of `(2 holes + 1)^2` unit cells, one cell thick, with a square
/// through-hole at every cell of odd row and odd column: `holes^2` holes
/// in rows and columns, as in a perforated plate (its two large faces, with
/// all the holes, are the hard case of a face's checks).
pub fn perforated_plate(holes: usize) -> PolygonSoup {
    let side = 2 * holes + 1;
    let axis: Vec<f64> = (0..=side).map(|i| i as f64).collect();
    grid_cells([&axis, &axis, &[0.0, 1.0]], |[i, j, _]| {
        i % 2 == 0 || j % 2 == 0
    })
}

/// The corner where three square bars meet: the union of the boxes
/// `[0, length] × [0, width]²`, `[0, width] × [0, length] × [0, width]` and
/// `[0, width]² × [0, length]`. Vertex `(width, width, width)` has three
/// concave edges.
pub fn three_beam(length: f64, width: f64) -> PolygonSoup {
    let bar = |a: usize| {
        let mut max = DVec3::splat(width);
        max[a] = length;
        BoundingBox {
            min: DVec3::ZERO,
            max,
        }
    };
    box_union(&[bar(0), bar(1), bar(2)])
}

/// A square plate `[0, plate]² × [0, thickness]` with a square post of side
/// `post` and height `height` standing on its middle: the plate's top face
/// has a hole.
pub fn plate_with_post(plate: f64, thickness: f64, post: f64, height: f64) -> PolygonSoup {
    let (a, b) = ((plate - post) / 2.0, (plate + post) / 2.0);
    box_union(&[
        BoundingBox {
            min: DVec3::ZERO,
            max: DVec3::new(plate, plate, thickness),
        },
        BoundingBox {
            min: DVec3::new(a, a, thickness),
            max: DVec3::new(b, b, thickness + height),
        },
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_cell_is_a_cube() {
        let soup = polycube(&[[3, -2, 7]]);
        assert_eq!((soup.vertices.len(), soup.polygons.len()), (8, 6));
        let b = soup.bounding_box().unwrap();
        assert_eq!(b.min, DVec3::new(3.0, -2.0, 7.0));
    }

    #[test]
    fn inner_sides_are_left_out() {
        // Two cubes side by side: 10 unit squares, 12 grid points.
        let soup = polycube(&[[0, 0, 0], [1, 0, 0]]);
        assert_eq!((soup.vertices.len(), soup.polygons.len()), (12, 10));
    }

    #[test]
    fn menger_cube_counts() {
        assert_eq!(menger_sponge(0).polygons.len(), 6);
        // Level 1: 20 cubes; 8 corners show 3 sides each... in total 72 squares.
        assert_eq!(menger_sponge(1).polygons.len(), 72);
    }
}
