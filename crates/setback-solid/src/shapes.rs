//! Test solids as [`PolygonSoup`]s, outward oriented and closed: boxes,
//! prisms (L-bracket, stepped block, plus sign), pyramids, solids made of
//! grid cells (polycubes, box unions, the three-beam corner, a plate with a
//! post, Menger sponges), several separate boxes, and convex hulls.
//!
//! Coplanar polygons are not merged here (a box union's faces come in
//! pieces); [`crate::Solid::from_soup`] merges them.

use crate::{BoundingBox, PolygonSoup};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

pub use crate::cells::{
    box_union, grid_cells, menger_sponge, plate_with_post, polycube, three_beam,
};
pub use crate::hull::{convex_hull, random_convex_polytope};

/// The axis-aligned box from `min` to `max`: 8 vertices, 6 quads.
pub fn cuboid(min: DVec3, max: DVec3) -> PolygonSoup {
    let base = [
        DVec2::new(min.x, min.y),
        DVec2::new(max.x, min.y),
        DVec2::new(max.x, max.y),
        DVec2::new(min.x, max.y),
    ];
    prism(&base, max.z - min.z).translated(DVec3::new(0.0, 0.0, min.z))
}

/// The cube `[0, size]³`.
pub fn cube(size: f64) -> PolygonSoup {
    cuboid(DVec3::ZERO, DVec3::splat(size))
}

/// The polygon `base` (counter-clockwise seen from +z, simple, possibly
/// non-convex) extruded from `z = 0` to `z = height`: bottom, top, then one
/// quad per base edge.
pub fn prism(base: &[DVec2], height: f64) -> PolygonSoup {
    let n = base.len() as u32;
    let mut soup = PolygonSoup::new();
    for z in [0.0, height] {
        for p in base {
            soup.add_vertex(p.extend(z));
        }
    }
    soup.add_polygon((0..n).rev());
    soup.add_polygon(n..2 * n);
    for i in 0..n {
        let j = (i + 1) % n;
        soup.add_polygon([i, j, n + j, n + i]);
    }
    soup
}

/// A pyramid over `base` (counter-clockwise seen from +z, in the plane
/// `z = 0`, possibly non-convex) with its apex at `apex` (`apex.z > 0`).
/// For a valid solid every base edge must be seen from the apex's foot
/// point on its inner side (the base star-shaped around it).
pub fn pyramid(base: &[DVec2], apex: DVec3) -> PolygonSoup {
    let n = base.len() as u32;
    let mut soup = PolygonSoup::new();
    for p in base {
        soup.add_vertex(p.extend(0.0));
    }
    let top = soup.add_vertex(apex);
    soup.add_polygon((0..n).rev());
    for i in 0..n {
        soup.add_polygon([i, (i + 1) % n, top]);
    }
    soup
}

/// A pyramid over the regular `sides`-gon of circumradius `radius` centred
/// at the origin (`sides >= 3`), apex at height `height` above the centre.
pub fn regular_pyramid(sides: usize, radius: f64, height: f64) -> PolygonSoup {
    pyramid(
        &regular_polygon(sides, radius),
        DVec3::new(0.0, 0.0, height),
    )
}

/// The regular `n`-gon of circumradius `radius` around the origin, counter-
/// clockwise, first corner on the +x axis.
pub fn regular_polygon(n: usize, radius: f64) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            DVec2::new(radius * a.cos(), radius * a.sin())
        })
        .collect()
}

/// An L-shaped bracket: the L with legs `width` (along x) and `height`
/// (along y), both `thickness` thick, extruded by `depth` along z. One
/// concave edge (along z at `(thickness, thickness)`), and a reflex corner
/// in the two L-shaped faces.
pub fn l_bracket(width: f64, height: f64, thickness: f64, depth: f64) -> PolygonSoup {
    let t = thickness;
    prism(
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(width, 0.0),
            DVec2::new(width, t),
            DVec2::new(t, t),
            DVec2::new(t, height),
            DVec2::new(0.0, height),
        ],
        depth,
    )
}

/// A staircase block: `steps` steps of `tread` along x and `riser` along y,
/// highest at x = 0, extruded by `depth` along z. Has `steps - 1` concave edges.
pub fn stepped_block(steps: usize, tread: f64, riser: f64, depth: f64) -> PolygonSoup {
    let n = steps as f64;
    let mut profile = vec![DVec2::ZERO, DVec2::new(n * tread, 0.0)];
    for i in (0..steps).rev() {
        let y = (steps - i) as f64 * riser;
        profile.push(DVec2::new((i + 1) as f64 * tread, y));
        profile.push(DVec2::new(i as f64 * tread, y));
    }
    // The last corner, (0, steps * riser), is followed by the first, (0, 0).
    prism(&profile, depth)
}

/// A plus sign extruded by `height`: arms of width `width` reaching `arm`
/// from the centre along ±x and ±y. Four concave edges.
pub fn plus_prism(arm: f64, width: f64, height: f64) -> PolygonSoup {
    let (a, w) = (arm, width / 2.0);
    // One arm, counter-clockwise; the others are quarter turns of it.
    let mut arm_corners = [DVec2::new(w, -w), DVec2::new(a, -w), DVec2::new(a, w)];
    let mut profile = Vec::with_capacity(12);
    for _ in 0..4 {
        profile.extend(arm_corners);
        arm_corners = arm_corners.map(|p| p.perp()); // exact quarter turn
    }
    prism(&profile, height)
}

/// `k × k` separate cubes of side `size`, `gap` apart: `k²` shells.
pub fn box_grid(k: usize, size: f64, gap: f64) -> PolygonSoup {
    let mut soup = PolygonSoup::new();
    for i in 0..k {
        for j in 0..k {
            let min = DVec3::new(i as f64, j as f64, 0.0) * (size + gap);
            soup.append(&cuboid(min, min + DVec3::splat(size)));
        }
    }
    soup
}

/// A hollow box: the cube `[0, outer]³` with the cube of side `inner`
/// centred in it cut out (a cavity: a second shell facing inwards).
pub fn hollow_cube(outer: f64, inner: f64) -> PolygonSoup {
    let mut soup = cube(outer);
    let a = (outer - inner) / 2.0;
    let cavity = BoundingBox {
        min: DVec3::splat(a),
        max: DVec3::splat(a + inner),
    };
    soup.append(&cuboid(cavity.min, cavity.max).flipped());
    soup
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts() {
        let c = cube(1.0);
        assert_eq!((c.vertices.len(), c.polygons.len()), (8, 6));
        let p = regular_pyramid(5, 1.0, 1.0);
        assert_eq!((p.vertices.len(), p.polygons.len()), (6, 6));
        assert_eq!(l_bracket(2.0, 2.0, 0.5, 1.0).polygons.len(), 8);
        assert_eq!(stepped_block(3, 1.0, 1.0, 1.0).polygons.len(), 2 + 8);
        assert_eq!(plus_prism(2.0, 1.0, 1.0).polygons.len(), 2 + 12);
        assert_eq!(box_grid(3, 1.0, 0.5).polygons.len(), 54);
    }

    #[test]
    fn plus_profile_is_counter_clockwise() {
        let soup = plus_prism(2.0, 1.0, 1.0);
        let top: Vec<DVec3> = soup.polygons[1]
            .iter()
            .map(|&i| soup.vertices[i as usize])
            .collect();
        let n = crate::polygon::newell(&top);
        // Area of a plus: 2 * (4 * 1) - 1 = 7; Newell length is twice that.
        assert!((n.z - 14.0).abs() < 1e-12, "{n}");
    }
}
