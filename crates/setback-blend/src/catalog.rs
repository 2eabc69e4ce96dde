//! Named example vertices: the paper's Fig. 1 configurations and its
//! parameter studies (Fig. 6-8).
//!
//! Every example uses radius 1 (unless it studies radii) and, unless it
//! studies them, setbacks of 1.5 times the larger of the radius and the
//! least feasible setback.

use crate::config::{FaceSides, VertexConfig};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// A named example.
#[derive(Clone, Debug)]
pub struct Example {
    /// Name, as `setback vertex --example NAME` takes it.
    pub name: &'static str,
    /// One line about it.
    pub summary: &'static str,
    /// The configuration.
    pub config: VertexConfig,
    /// Whether the example is meant to give a regular patch (studies of
    /// what goes wrong, like the one-sided 90 degree concave corner, are not).
    pub expect_regular: bool,
}

/// The default setback factor of the catalog.
pub const SETBACK_FACTOR: f64 = 1.5;

fn vertex(directions: &[DVec3], reflex: &[usize]) -> VertexConfig {
    let t: Vec<DVec3> = directions.iter().map(|d| d.normalize()).collect();
    let normals = VertexConfig::normals_from_directions(&t, reflex);
    VertexConfig::uniform(DVec3::ZERO, &t, &normals, 1.0, 1.0, 1.0 / 3.0)
        .with_setback_factor(SETBACK_FACTOR)
        .expect("catalog vertices are valid")
}

/// A vertex from directions and outward face normals given outright (for
/// flat face corners, where `t_k x t_{k+1}` is zero).
fn vertex_with_normals(directions: &[DVec3], normals: &[DVec3]) -> VertexConfig {
    VertexConfig::uniform(DVec3::ZERO, directions, normals, 1.0, 1.0, 1.0 / 3.0)
        .with_setback_factor(SETBACK_FACTOR)
        .expect("catalog vertices are valid")
}

/// The inner corner of a unit cube standing on an L of three unit cubes,
/// flush with the L's inner corner: the post's vertical edge (convex) runs
/// straight on down as a concave edge, and an edge of the top face runs on
/// from concave to convex. Faces 0 and 2 have flat (180 degree) corners.
pub fn straight_through() -> VertexConfig {
    vertex_with_normals(
        &[DVec3::Z, -DVec3::Z, DVec3::Y, -DVec3::Y],
        &[DVec3::Y, DVec3::X, DVec3::Z, -DVec3::X],
    )
}

/// The apex of a pyramid over `base` (counter-clockwise, around the origin) at height 1.
pub fn pyramid_apex(base: &[DVec2]) -> VertexConfig {
    let dirs: Vec<DVec3> = base.iter().map(|p| DVec3::new(p.x, p.y, -1.0)).collect();
    vertex(&dirs, &[])
}

/// The apex of a regular pyramid with `n` base corners and faces at 45-ish degrees.
pub fn regular_pyramid(n: usize) -> VertexConfig {
    let base: Vec<DVec2> = (0..n)
        .map(|k| DVec2::from_angle(TAU * k as f64 / n as f64))
        .collect();
    pyramid_apex(&base)
}

/// The L-bracket's inner corner generalised: the top face has a reflex
/// corner of `360 - concave_deg` degrees, the vertical edge is concave.
pub fn concave_corner(concave_deg: f64) -> VertexConfig {
    let a = concave_deg.to_radians();
    vertex(
        &[DVec3::new(a.cos(), a.sin(), 0.0), DVec3::X, -DVec3::Z],
        &[0],
    )
}

fn with_sides(mut c: VertexConfig, face: usize, sides: FaceSides) -> VertexConfig {
    c.faces[face].sides = sides;
    c
}

/// All examples, in a stable order.
pub fn examples() -> Vec<Example> {
    let suitcase = vertex(&[-DVec3::X, -DVec3::Y, -DVec3::Z], &[]);
    let star = {
        let radii = [1.5, 0.35, 1.5, 1.5, 0.35];
        let base: Vec<DVec2> = (0..5)
            .map(|k| DVec2::from_angle(TAU * k as f64 / 5.0) * radii[k])
            .collect();
        pyramid_apex(&base)
    };
    let arrow = pyramid_apex(&[
        DVec2::new(1.5, 0.0),
        DVec2::new(-1.0, 1.0),
        DVec2::new(-0.3, 0.0),
        DVec2::new(-1.0, -1.0),
    ]);
    let saddle = vertex(
        &[
            DVec3::new(1.0, 0.0, -0.6),
            DVec3::new(0.0, 1.0, 0.6),
            DVec3::new(-1.0, 0.0, -0.6),
            DVec3::new(0.0, -1.0, 0.6),
        ],
        &[],
    );
    let threebeam = vertex(
        &[
            DVec3::X,
            -DVec3::Z,
            DVec3::Y,
            -DVec3::X,
            DVec3::Z,
            -DVec3::Y,
        ],
        &[],
    );
    // The mu study needs room: a long setback and a short run keep the
    // spring curve of mu = 7/8 on its faces.
    let roomy = {
        let mut c = suitcase.clone();
        for e in &mut c.edges {
            e.setback = 3.0;
            e.run = 1.5;
        }
        c
    };
    let mut mu78 = roomy.clone();
    mu78.edges[0].mu = 7.0 / 8.0;
    let mut full = suitcase.clone();
    full.fullness = 1.0;
    let unequal = {
        let mut c = suitcase.clone();
        for (e, (r, f)) in c
            .edges
            .iter_mut()
            .zip([(1.0, 1.5), (0.6, 2.5), (0.35, 4.0)])
        {
            e.radius = r;
            e.setback = f;
            e.run = f;
        }
        c
    };
    let straight = straight_through();
    let straight_unequal = {
        // Unequal radii across each flat corner: its two contact lines are
        // parallel but apart, and the spring curve steps between them.
        let mut c = straight.clone();
        for (e, r) in c.edges.iter_mut().zip([1.0, 0.5, 0.7, 1.0]) {
            e.radius = r;
        }
        c
    };
    let ex = |name, summary, config, expect_regular| Example {
        name,
        summary,
        config,
        expect_regular,
    };
    vec![
        ex(
            "suitcase",
            "3 convex edges at right angles (Fig. 1a)",
            suitcase.clone(),
            true,
        ),
        ex(
            "pyramid4",
            "apex of a square pyramid: 4 convex edges (Fig. 1b)",
            regular_pyramid(4),
            true,
        ),
        ex(
            "pyramid5",
            "apex of a regular pentagonal pyramid",
            regular_pyramid(5),
            true,
        ),
        ex(
            "pyramid6",
            "apex of a regular hexagonal pyramid (Fig. 1c)",
            regular_pyramid(6),
            true,
        ),
        ex(
            "pyramid8",
            "apex of a regular octagonal pyramid",
            regular_pyramid(8),
            true,
        ),
        ex(
            "pyramid12",
            "apex of a regular 12-gon pyramid",
            regular_pyramid(12),
            true,
        ),
        ex(
            "lbracket",
            "L-bracket inner corner: one concave edge, top face reflex (Fig. 1d)",
            concave_corner(90.0),
            true,
        ),
        ex(
            "arrow4",
            "4 edges, one concave: pyramid over a dart (Fig. 1e)",
            arrow,
            true,
        ),
        ex(
            "saddle4",
            "4 edges, two concave, alternating (Fig. 1f)",
            saddle,
            true,
        ),
        ex(
            "star5",
            "5 edges, two concave: pyramid over a star (Fig. 1g)",
            star,
            true,
        ),
        ex(
            "threebeam",
            "three orthogonal bars: 3 convex + 3 concave edges (Fig. 1h)",
            threebeam,
            true,
        ),
        ex(
            "straight4",
            "4 edges in two straight lines: a post on an L-shaped base, two flat face corners",
            straight,
            true,
        ),
        ex(
            "straight4-unequal",
            "study: the straight-through vertex with radii 1, 0.5, 0.7, 1",
            straight_unequal,
            true,
        ),
        ex(
            "suitcase-mu13",
            "study: mu = 1/3 on every edge, long setbacks (Fig. 6a)",
            roomy,
            true,
        ),
        ex(
            "suitcase-mu78",
            "study: mu = 7/8 on edge 0, 1/3 elsewhere (Fig. 6b)",
            mu78,
            true,
        ),
        ex(
            "suitcase-full0",
            "study: fullness 0 (Fig. 6c)",
            suitcase.clone(),
            true,
        ),
        ex("suitcase-full1", "study: fullness 1 (Fig. 6d)", full, true),
        ex(
            "concave150-one",
            "study: 150 degree concave corner, one face side (Fig. 7a)",
            with_sides(concave_corner(150.0), 0, FaceSides::One),
            true,
        ),
        ex(
            "concave150-two",
            "study: 150 degree concave corner, two face sides",
            with_sides(concave_corner(150.0), 0, FaceSides::Two),
            true,
        ),
        ex(
            "concave90-one",
            "study: 90 degree concave corner, one face side (Fig. 7b: folds)",
            with_sides(concave_corner(90.0), 0, FaceSides::One),
            false,
        ),
        ex(
            "concave90-two",
            "study: 90 degree concave corner, two face sides (Fig. 8)",
            with_sides(concave_corner(90.0), 0, FaceSides::Two),
            true,
        ),
        ex(
            "suitcase-unequal",
            "study: unequal radii 1, 0.6, 0.35 and setbacks",
            unequal,
            true,
        ),
    ]
}

/// The example called `name`.
pub fn example(name: &str) -> Option<Example> {
    examples().into_iter().find(|e| e.name == name)
}
