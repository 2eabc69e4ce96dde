//! Test solids as [`PolygonSoup`]s, outward oriented and closed: boxes,
//! prisms (L-bracket, stepped block, plus sign), pyramids, solids made of
//! grid cells (polycubes, box unions, the three-beam corner, a plate with a
//! post, Menger sponges), several separate boxes, convex hulls, and a block
//! whose top face passes one vertex twice.
//!
//! Coplanar polygons are not merged here (a box union's faces come in
//! pieces); [`crate::Solid::from_soup`] merges them.

use crate::{BoundingBox, PolygonSoup};
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::f64::consts::TAU;

pub use crate::cells::{
    box_union, grid_cells, menger_sponge, perforated_plate, plate_with_post, polycube, three_beam,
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

/// A tube (an annular prism): regular `sides`-gons of circumradius `outer`
/// and `inner` (`inner < outer`, both around the z axis, corners at the
/// same angles) from `z = 0` to `z = height`. The end faces are annuli,
/// written as one quad per side (merged into one face with a hole).
pub fn tube(sides: usize, outer: f64, inner: f64, height: f64) -> PolygonSoup {
    let n = sides as u32;
    let mut soup = PolygonSoup::new();
    // Vertex ids: ring r (0 outer bottom, 1 outer top, 2 inner bottom, 3 inner top).
    for (radius, z) in [(outer, 0.0), (outer, height), (inner, 0.0), (inner, height)] {
        for p in regular_polygon(sides, radius) {
            soup.add_vertex(p.extend(z));
        }
    }
    let id = |ring: u32, i: u32| ring * n + i % n;
    for i in 0..n {
        let j = i + 1;
        soup.add_polygon([id(0, i), id(0, j), id(1, j), id(1, i)]); // outside
        soup.add_polygon([id(2, j), id(2, i), id(3, i), id(3, j)]); // inside
        soup.add_polygon([id(1, i), id(1, j), id(3, j), id(3, i)]); // top
        soup.add_polygon([id(0, j), id(0, i), id(2, i), id(2, j)]); // bottom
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

/// A triangular prism 1 high whose edge along z, at the origin, has a
/// dihedral angle of `angle_deg` degrees between faces 3 long.
pub fn wedge(angle_deg: f64) -> PolygonSoup {
    let a = angle_deg.to_radians();
    prism(
        &[
            DVec2::ZERO,
            DVec2::new(3.0, 0.0),
            DVec2::new(3.0 * a.cos(), 3.0 * a.sin()),
        ],
        1.0,
    )
}

/// A unit cube standing on an L-shaped base of three unit cubes, flush
/// with the L's inner corner. At that corner, `(1, 1, 1)`, the post's
/// vertical edge (convex) runs straight on down as a concave edge and an
/// edge of the base's top runs straight on from concave to convex: two
/// faces have flat corners there (where a step meets a wall, the same).
pub fn corner_post() -> PolygonSoup {
    crate::cells::polycube(&[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 1]])
}

/// The built-in shapes of [`by_name`]: `(name, what it is)`. A `:N` takes
/// a whole number, with the default and the accepted range given.
pub const NAMES: [(&str, &str); 12] = [
    ("cube", "the unit cube"),
    (
        "menger:LEVEL",
        "Menger sponge of 20^LEVEL unit cubes (default 1, 0 to 4)",
    ),
    (
        "box_grid:K",
        "K x K separate unit cubes 0.5 apart (default 3, 1 to 32)",
    ),
    (
        "pyramid:N",
        "regular N-sided pyramid, radius 1, height 1.5 (default 4, 3 to 64)",
    ),
    (
        "l_bracket",
        "L-bracket 3 x 2, 0.5 thick, 1 deep: one concave edge",
    ),
    (
        "stepped_block:N",
        "staircase of N steps 1 x 0.5, 2 deep (default 4, 1 to 64)",
    ),
    ("plus_prism", "plus sign 4 x 4, arms 1 wide, 0.5 high"),
    (
        "three_beam",
        "corner of three 3 x 1 x 1 bars: three concave edges",
    ),
    (
        "plate_with_post",
        "4 x 4 plate, 1 thick, with a 2 x 2 x 3 post",
    ),
    (
        "hollow_cube",
        "cube of side 3 with a cube of side 1 cut out inside",
    ),
    (
        "corner_post",
        "unit cube on an L of three: edges run straight on through a vertex",
    ),
    (
        "perforated:N",
        "plate of (2N+1)^2 unit cells, 1 thick, with N x N square holes (default 3, 1 to 64)",
    ),
];

/// A built-in shape by name (see [`NAMES`]), for demos, tests and the
/// command line: `cube`, `menger:LEVEL`, `box_grid:K`, `pyramid:N`,
/// `l_bracket`, `stepped_block:N`, `plus_prism`, `three_beam`,
/// `plate_with_post`, `hollow_cube`, `corner_post`, `perforated:N`.
/// Underscores and hyphens are optional (`lbracket`, `three-beam`), and so
/// is `:N` (`menger` is `menger:1`).
/// `None` for an unknown name or a number that is not a whole number in
/// range.
///
/// ```
/// use setback_solid::shapes::by_name;
/// assert_eq!(by_name("pyramid:6").unwrap().polygons.len(), 7);
/// assert_eq!(by_name("lbracket"), by_name("l_bracket:"));
/// assert!(by_name("menger:9").is_none() && by_name("teapot").is_none());
/// ```
pub fn by_name(name: &str) -> Option<PolygonSoup> {
    let (base, arg) = match name.trim().split_once(':') {
        Some((base, "")) => (base, None),
        Some((base, arg)) => (base, Some(arg.trim().parse::<usize>().ok()?)),
        None => (name.trim(), None),
    };
    let base: String = base
        .chars()
        .filter(|c| !matches!(c, '_' | '-'))
        .collect::<String>()
        .to_ascii_lowercase();
    let number = |default: usize, range: std::ops::RangeInclusive<usize>| {
        let n = arg.unwrap_or(default);
        range.contains(&n).then_some(n)
    };
    let plain = arg.is_none();
    Some(match base.as_str() {
        "cube" if plain => cube(1.0),
        "menger" => crate::cells::menger_sponge(number(1, 0..=4)? as u32),
        "boxgrid" => box_grid(number(3, 1..=32)?, 1.0, 0.5),
        "pyramid" => regular_pyramid(number(4, 3..=64)?, 1.0, 1.5),
        "lbracket" if plain => l_bracket(3.0, 2.0, 0.5, 1.0),
        "steppedblock" => stepped_block(number(4, 1..=64)?, 1.0, 0.5, 2.0),
        "plusprism" if plain => plus_prism(2.0, 1.0, 0.5),
        "threebeam" if plain => three_beam(3.0, 1.0),
        "platewithpost" if plain => plate_with_post(4.0, 1.0, 2.0, 3.0),
        "hollowcube" if plain => hollow_cube(3.0, 1.0),
        "cornerpost" if plain => corner_post(),
        "perforated" => perforated_plate(number(3, 1..=64)?),
        _ => return None,
    })
}

/// A block whose top face has two pyramidal pockets whose square openings
/// touch at one corner (2, 2, 0): the top face passes that vertex twice, so
/// its boundary is one figure-eight loop through it. 17 vertices, 14 faces.
pub fn touching_pockets() -> PolygonSoup {
    let mut soup = PolygonSoup::new();
    let mut grid = HashMap::new();
    let mut at = |soup: &mut PolygonSoup, x: i32, y: i32, z: i32| {
        *grid
            .entry((x, y, z))
            .or_insert_with(|| soup.add_vertex(DVec3::new(x as f64, y as f64, z as f64)))
    };
    let pockets = [(1, 1), (2, 2)];
    for y in 0..4 {
        for x in 0..4 {
            if !pockets.contains(&(x, y)) {
                let quad = [(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)]
                    .map(|(x, y)| at(&mut soup, x, y, 0));
                soup.add_polygon(quad);
            }
        }
    }
    for (x, y) in pockets {
        let apex = soup.add_vertex(DVec3::new(x as f64 + 0.5, y as f64 + 0.5, -1.0));
        let c =
            [(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)].map(|(x, y)| at(&mut soup, x, y, 0));
        for i in 0..4 {
            soup.add_polygon([c[i], c[(i + 1) % 4], apex]);
        }
    }
    let corners = [(0, 0), (4, 0), (4, 4), (0, 4)];
    for i in 0..4 {
        let ((x0, y0), (x1, y1)) = (corners[i], corners[(i + 1) % 4]);
        let (dx, dy) = ((x1 - x0) / 4, (y1 - y0) / 4);
        let mut side = vec![at(&mut soup, x0, y0, -2), at(&mut soup, x1, y1, -2)];
        side.extend(
            (0..=4)
                .rev()
                .map(|k| at(&mut soup, x0 + k * dx, y0 + k * dy, 0)),
        );
        soup.add_polygon(side);
    }
    let bottom = corners.map(|(x, y)| at(&mut soup, x, y, -2));
    soup.add_polygon(bottom.into_iter().rev());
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
    fn every_name_builds_a_solid() {
        for (name, _) in NAMES {
            let plain = name.split(':').next().unwrap();
            let soup = by_name(plain).unwrap_or_else(|| panic!("{name}"));
            crate::Solid::from_soup(&soup).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(by_name("menger:0").unwrap().polygons.len(), 6);
        assert_eq!(by_name("three-beam"), by_name("three_beam"));
        assert_eq!(by_name("Box_Grid:2").unwrap().polygons.len(), 24);
        let plate = crate::Solid::from_soup(&by_name("perforated:4").unwrap()).unwrap();
        assert_eq!(plate.genus(), 16);
        for bad in [
            "menger:5",
            "menger:x",
            "pyramid:2",
            "cube:2",
            "box_grid:0",
            "",
            "sphere",
        ] {
            assert!(by_name(bad).is_none(), "{bad}");
        }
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
