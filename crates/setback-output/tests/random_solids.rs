//! Random solids through the whole pipeline: convex hulls of random points,
//! orthogonal polycubes grown at random (made 2-manifold by filling the
//! cells of every configuration that would touch only along an edge or at
//! a vertex), and pyramids over random star-shaped (non-convex) bases.
//!
//! Property: `round` with default options and a radius of 0.1 of the
//! shortest edge either succeeds, and then the mesh is closed, 2-manifold,
//! consistently oriented, of the input's Euler characteristic and positive
//! volume, and every seam of the exact document is G1 to 1e-10 rad, or to
//! `ANGLE_FACTOR` times the rounding floor where that is larger (gaps 1e-10
//! of the model size; see `angle_floor`); or it refuses with an error that
//! names a vertex, edge or face of the solid. Never a panic, never an invalid
//! output. Successes and refusals are counted per family (printed with
//! `--nocapture`); a family that refuses more than half its cases fails.
//!
//! CI runs 24 cases per family; more:
//! `PROPTEST_CASES=200 cargo test -p setback-output --test random_solids -- --nocapture`.

#[path = "../../setback-solid/tests/support/fuzz.rs"]
mod fuzz;

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use setback_blend::{ExactModel, Tolerances};
use setback_output::{mesh_rounded_solid, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundError, RoundOptions, Solid};
use std::cell::Cell;
use std::collections::{BTreeMap, HashSet};

/// Cells of a polycube.
type Cells = HashSet<[i32; 3]>;

const FACE_STEPS: [[i32; 3]; 6] = [
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
];

/// A connected polycube in the box `[0, size)^3`, made 2-manifold: see
/// [`grow`] and [`make_manifold`].
fn grow_polycube(size: i32, choices: &[usize]) -> Cells {
    let mut cells = grow(size, choices);
    make_manifold(&mut cells);
    cells
}

/// Cells grown from the middle of the box `[0, size)^3`: each step adds
/// the frontier cell `choice % frontier` (face neighbours of the set,
/// inside the box, in sorted order). Connected; not always manifold.
fn grow(size: i32, choices: &[usize]) -> Cells {
    let inside = |c: [i32; 3]| c.iter().all(|&x| (0..size).contains(&x));
    let mut cells: Cells = [[size / 2; 3]].into_iter().collect();
    for &choice in choices {
        let mut frontier: Vec<[i32; 3]> = cells
            .iter()
            .flat_map(|c| FACE_STEPS.map(|d| [c[0] + d[0], c[1] + d[1], c[2] + d[2]]))
            .filter(|&n| inside(n) && !cells.contains(&n))
            .collect();
        frontier.sort_unstable();
        frontier.dedup();
        if frontier.is_empty() {
            break;
        }
        cells.insert(frontier[choice % frontier.len()]);
    }
    cells
}

/// Fills cells until the set is well-composed (its boundary a 2-manifold):
/// no 2 x 2 square of cells around an edge with a diagonal pattern, no
/// 2 x 2 x 2 block whose filled (or empty) cells are two corners sharing
/// only a vertex. Every fill is inside the block of filled cells that asked
/// for it and face-adjacent to a filled cell, so the set stays connected and
/// within its box, and the loop ends.
fn make_manifold(cells: &mut Cells) {
    loop {
        let Some(fill) = critical_fill(cells) else {
            return;
        };
        cells.insert(fill);
    }
}

/// An empty cell whose filling removes one critical configuration.
fn critical_fill(cells: &Cells) -> Option<[i32; 3]> {
    let lo = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap());
    let hi = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).max().unwrap());
    let at = |c: [i32; 3]| cells.contains(&c);
    // Every 2 x 2 x 2 block whose lowest cell is `b`.
    for x in lo[0] - 1..=hi[0] {
        for y in lo[1] - 1..=hi[1] {
            for z in lo[2] - 1..=hi[2] {
                let block: Vec<[i32; 3]> = (0..8)
                    .map(|k| [x + (k & 1), y + (k >> 1 & 1), z + (k >> 2 & 1)])
                    .collect();
                let filled: Vec<[i32; 3]> = block.iter().copied().filter(|&c| at(c)).collect();
                let empty: Vec<[i32; 3]> = block.iter().copied().filter(|&c| !at(c)).collect();
                let opposite = |a: [i32; 3], b: [i32; 3]| (0..3).all(|i| a[i] != b[i]);
                // Vertex contact: two filled cells at opposite corners only.
                if filled.len() == 2 && opposite(filled[0], filled[1]) {
                    let a = filled[0];
                    return empty.into_iter().find(|&e| adjacent(e, a));
                }
                // Its complement: two empty cells at opposite corners only.
                if empty.len() == 2 && opposite(empty[0], empty[1]) {
                    return Some(empty[0]);
                }
                // Edge contact: one of the block's six 2 x 2 squares (the
                // four cells around a grid edge) filled on a diagonal only.
                for axis in 0..3 {
                    for side in 0..2 {
                        let square: Vec<[i32; 3]> = block
                            .iter()
                            .copied()
                            .filter(|c| c[axis] == [x, y, z][axis] + side)
                            .collect();
                        let f: Vec<[i32; 3]> = square.iter().copied().filter(|&c| at(c)).collect();
                        let diagonal =
                            f.len() == 2 && (0..3).filter(|&i| f[0][i] != f[1][i]).count() == 2;
                        if diagonal {
                            return square.into_iter().find(|&c| !at(c));
                        }
                    }
                }
            }
        }
    }
    None
}

fn adjacent(a: [i32; 3], b: [i32; 3]) -> bool {
    (0..3).map(|i| (a[i] - b[i]).abs()).sum::<i32>() == 1
}

/// A pyramid over the star-shaped polygon with corners at the given angle
/// gaps (normalised to a full turn, each below a half turn) and radii,
/// apex straight above the centre at `height`.
fn star_pyramid(corners: &[(f64, f64)], height: f64) -> PolygonSoup {
    let total: f64 = corners.iter().map(|c| c.0).sum();
    let mut angle = 0.0;
    let base: Vec<DVec2> = corners
        .iter()
        .map(|&(gap, r)| {
            angle += gap / total * std::f64::consts::TAU;
            DVec2::from_angle(angle) * r
        })
        .collect();
    shapes::pyramid(&base, DVec3::new(0.0, 0.0, height))
}

#[derive(Clone, Debug)]
enum Family {
    /// Hull of `n` random points on the sphere.
    Polytope { n: usize, seed: u64 },
    /// A polycube grown in a box of side 4.
    Polycube { choices: Vec<usize> },
    /// A pyramid over a star-shaped base.
    StarPyramid {
        corners: Vec<(f64, f64)>,
        height: f64,
    },
}

/// Seam angles may exceed 1e-10 rad only up to this many times
/// [`angle_floor`] (600 random solids: at most 24 times).
const ANGLE_FACTOR: f64 = 100.0;

/// The rounding floor of the seam normals: coordinates of magnitude
/// `extent` carry `eps * extent`, seen over the blend (`radius`) and
/// amplified by the flattest edge (an S-patch side of `radius * bend`):
/// `eps * extent / (radius * min(bend, 1))`. (A unit ridge of 179.99
/// degrees, radius 0.05: 7.6e-11 rad measured, 1.5 times this floor.)
fn angle_floor(s: &Solid, radius: f64) -> f64 {
    let extent = s
        .vertices()
        .iter()
        .map(|p| p.abs().max_element())
        .fold(0.0, f64::max);
    let bend = s
        .edges()
        .iter()
        .map(|e| (std::f64::consts::PI - e.dihedral).abs())
        .fold(1.0, f64::min);
    f64::EPSILON * extent / (radius * bend)
}

thread_local! {
    /// The largest seam angle seen by this thread's family, over
    /// [`angle_floor`].
    static WORST: Cell<f64> = const { Cell::new(0.0) };
}

impl Family {
    fn soup(&self) -> PolygonSoup {
        match self {
            Family::Polytope { n, seed } => shapes::random_convex_polytope(*n, *seed),
            Family::Polycube { choices } => {
                let cells: Vec<[i32; 3]> = grow_polycube(4, choices).into_iter().collect();
                shapes::polycube(&cells)
            }
            Family::StarPyramid { corners, height } => star_pyramid(corners, *height),
        }
    }
}

fn shortest_edge(s: &Solid) -> f64 {
    let p = s.vertices();
    s.edges()
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .fold(f64::INFINITY, f64::min)
}

/// The ids an error message names (`vertex 3`, `edge 12`, `face 0`),
/// checked against the solid's counts. At least one must be there.
fn names_a_place(message: &str, s: &Solid) -> bool {
    let words: Vec<&str> = message.split(|c: char| !c.is_alphanumeric()).collect();
    let mut named = 0;
    for w in words.windows(2) {
        let limit = match w[0] {
            "vertex" | "vertices" => s.vertices().len(),
            "edge" => s.edges().len(),
            "face" => s.faces().len(),
            _ => continue,
        };
        if let Ok(id) = w[1].parse::<usize>() {
            if id >= limit {
                return false;
            }
            named += 1;
        }
    }
    named > 0
}

/// Whether some vertex of `s` has two opposite edges: an edge running
/// straight on through it (a convex edge continuing as a concave one, as
/// where a step meets a wall), so that a face has a flat corner there.
fn has_straight_through(s: &Solid) -> bool {
    (0..s.vertices().len() as u32).any(|v| {
        let star = s.vertex_star(v);
        star.edges.iter().enumerate().any(|(i, a)| {
            star.edges[i + 1..]
                .iter()
                .any(|b| a.direction.dot(b.direction) < -1.0 + 1e-12)
        })
    })
}

/// Builds, rounds, meshes and checks one solid; the outcome's label.
fn exercise(family: &Family) -> Result<String, TestCaseError> {
    let soup = family.soup();
    let solid = match Solid::from_soup(&soup) {
        Ok(s) => s,
        // The generators make valid solids.
        Err(e) => return Err(TestCaseError::fail(format!("not a solid: {e}"))),
    };
    let radius = 0.1 * shortest_edge(&solid);
    let rounded = match round(&solid, &RoundOptions::new(radius)) {
        Ok(r) => r,
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                !matches!(e, RoundError::Options(_) | RoundError::Params(_)),
                "{message}"
            );
            prop_assert!(names_a_place(&message, &solid), "names no place: {message}");
            return Ok(format!("refused: {}", fuzz::variant(&e)));
        }
    };
    // Coarse: the topology is the point. (The default options make about
    // 200,000 triangles for a 20-point hull whose radius is 0.1 of its
    // shortest edge.)
    let coarse = SolidMeshOptions {
        segments: Some(8),
        max_aspect: 1e3,
        ..SolidMeshOptions::default()
    };
    let mesh = mesh_rounded_solid(&rounded, &coarse)
        .map_err(|e| TestCaseError::fail(format!("rounded, but the mesh failed: {e}")))?;
    prop_assert!(mesh.validate().is_ok(), "{:?}", mesh.validate());
    let report = mesh.manifold_report();
    prop_assert!(report.is_closed_manifold(), "{report:?}");
    prop_assert_eq!(mesh.euler_characteristic(), solid.euler_characteristic());
    prop_assert!(mesh.signed_volume() > 0.0);
    let model = ExactModel::new(&rounded.to_document())
        .map_err(|e| TestCaseError::fail(format!("invalid exact document: {e}")))?;
    let size = model.size();
    let floor = angle_floor(&solid, radius);
    let tol = Tolerances {
        gap: 1e-10,
        angle: 1e-10f64.max(ANGLE_FACTOR * floor),
    };
    for c in model.check(16) {
        prop_assert!(c.meets(&tol, size), "{c:?} (tolerance {:e} rad)", tol.angle);
        WORST.with(|w| w.set(w.get().max(c.max_angle / floor)));
    }
    Ok(if has_straight_through(&solid) {
        "rounded, with a straight-through edge".into()
    } else {
        "rounded".into()
    })
}

/// Runs a family and fails if it refuses more than half of its cases;
/// `(rounded, rounded with a straight-through edge, total)`.
fn family(name: &str, strategy: impl Strategy<Value = Family>) -> (usize, usize, usize) {
    WORST.with(|w| w.set(0.0));
    let tally: BTreeMap<String, usize> = fuzz::fuzz(name, 24, strategy, |f| exercise(&f));
    let total: usize = tally.values().sum();
    let straight = tally
        .get("rounded, with a straight-through edge")
        .copied()
        .unwrap_or(0);
    let rounded = tally.get("rounded").copied().unwrap_or(0) + straight;
    eprintln!(
        "{name}: {rounded} of {total} rounded ({straight} with an edge running straight on through a vertex); worst seam angle {:.0} x the floor",
        WORST.with(Cell::get)
    );
    assert!(2 * rounded >= total, "{name} refuses too often: {tally:?}");
    (rounded, straight, total)
}

#[test]
fn random_convex_polytopes() {
    let _ = family(
        "convex polytopes",
        (6usize..24, any::<u64>()).prop_map(|(n, seed)| Family::Polytope { n, seed }),
    );
}

#[test]
fn random_polycubes() {
    let (rounded, straight, total) = family(
        "polycubes",
        prop::collection::vec(any::<usize>(), 1..14)
            .prop_map(|choices| Family::Polycube { choices }),
    );
    // Orthogonal solids have no reason to be refused, and about half of
    // them have a vertex where an edge runs straight on through it.
    assert_eq!(rounded, total, "every polycube rounds");
    assert!(straight > 0, "no polycube had a straight-through edge");
}

#[test]
fn random_star_pyramids() {
    let _ = family(
        "star pyramids",
        (
            prop::collection::vec((0.3..1.0f64, 0.4..1.5f64), 5..14),
            0.4..2.0f64,
        )
            .prop_map(|(corners, height)| Family::StarPyramid { corners, height }),
    );
}

/// The polycube generator keeps its promise: every polycube it makes is a
/// solid (connected, 2-manifold), and the repair is needed (raw growth
/// often touches along edges or at vertices, which the builder refuses).
#[test]
fn polycubes_are_made_manifold() {
    let mut refused_raw = 0;
    for seed in 0..200usize {
        let choices: Vec<usize> = (0..12)
            .map(|k| seed.wrapping_mul(7919) ^ (k * 104_729))
            .collect();
        let solid = |cells: &Cells| {
            Solid::from_soup(&shapes::polycube(
                &cells.iter().copied().collect::<Vec<_>>(),
            ))
        };
        solid(&grow_polycube(4, &choices)).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        refused_raw += usize::from(solid(&grow(4, &choices)).is_err());
    }
    assert!(
        refused_raw > 10,
        "raw growth was refused {refused_raw} times: the test proves little"
    );
}

/// A hull from `random_convex_polytopes` at 500 cases whose vertex 0 (an
/// 8-degree sliver face beside a 175-degree edge) can turn its S-patch over
/// along a face side between the regularity samples (G1 to 1e-13 rad,
/// normals opposite). The construction must blend it regularly: it rounds
/// and passes every check of `exercise` (closed, oriented, Euler
/// characteristic, G1 seams).
#[test]
fn hull_with_a_sliver_face_beside_a_flat_edge_rounds() {
    let family = Family::Polytope {
        n: 8,
        seed: 15436516614707499636,
    };
    assert_eq!(exercise(&family).unwrap(), "rounded");
}
