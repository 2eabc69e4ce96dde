//! Classic convex polyhedra generated from their definitions, for tests and
//! figures: the 5 Platonic solids, 11 Archimedean solids (all but the two
//! snubs), their 11 Catalan duals, and 16 Johnson solids (pyramids,
//! bipyramids, cupolae, and their elongations). Each is the convex hull
//! ([`convex_hull`]) of its vertex coordinates; a Catalan solid is the polar
//! dual of its Archimedean solid (one vertex per face, at `normal / offset`).
//! The Johnson solids have edge 1, the others the edge of their textbook
//! coordinates (2, or 2 sqrt 2 for the truncated tetrahedron). Test: every Archimedean and Johnson solid has all edges
//! of one length (this module's tests).

use crate::hull::convex_hull;
use crate::{PolygonSoup, Solid};
use glam::DVec3;

/// The golden ratio.
const PHI: f64 = 1.618_033_988_749_895;

/// A named polyhedron.
pub type Named = (&'static str, PolygonSoup);

/// The Platonic solids.
pub fn platonic() -> Vec<Named> {
    let inv = 1.0 / PHI;
    vec![
        (
            "tetrahedron",
            hull(&[[1., 1., 1.], [1., -1., -1.], [-1., 1., -1.], [-1., -1., 1.]]),
        ),
        ("cube", hull(&signed(&[[1., 1., 1.]]))),
        ("octahedron", hull(&all_perms(&[[1., 0., 0.]]))),
        ("icosahedron", hull(&even_perms(&[[0., 1., PHI]]))),
        (
            "dodecahedron",
            hull(&[signed(&[[1., 1., 1.]]), even_perms(&[[0., inv, PHI]])].concat()),
        ),
    ]
}

/// The Archimedean solids but the snub cube and snub dodecahedron.
pub fn archimedean() -> Vec<Named> {
    let s2 = 2f64.sqrt();
    let (p, p2, p3, inv) = (PHI, PHI * PHI, PHI * PHI * PHI, 1.0 / PHI);
    let truncated_tetrahedron: Vec<DVec3> = all_perms(&[[3., 1., 1.]])
        .into_iter()
        .filter(|v| v.to_array().iter().filter(|&&c| c < 0.0).count() % 2 == 0)
        .collect();
    vec![
        ("truncated tetrahedron", hull(&truncated_tetrahedron)),
        ("cuboctahedron", hull(&all_perms(&[[1., 1., 0.]]))),
        ("truncated cube", hull(&all_perms(&[[s2 - 1.0, 1., 1.]]))),
        ("truncated octahedron", hull(&all_perms(&[[0., 1., 2.]]))),
        (
            "rhombicuboctahedron",
            hull(&all_perms(&[[1., 1., 1.0 + s2]])),
        ),
        (
            "truncated cuboctahedron",
            hull(&all_perms(&[[1., 1.0 + s2, 1.0 + 2.0 * s2]])),
        ),
        (
            "icosidodecahedron",
            hull(&even_perms(&[[0., 0., p], [0.5, p / 2.0, p2 / 2.0]])),
        ),
        (
            "truncated dodecahedron",
            hull(&even_perms(&[
                [0., inv, 2.0 + p],
                [inv, p, 2.0 * p],
                [p, 2., p + 1.0],
            ])),
        ),
        (
            "truncated icosahedron",
            hull(&even_perms(&[
                [0., 1., 3.0 * p],
                [1., 2.0 + p, 2.0 * p],
                [p, 2., p3],
            ])),
        ),
        (
            "rhombicosidodecahedron",
            hull(&even_perms(&[
                [1., 1., p3],
                [p2, p, 2.0 * p],
                [2.0 + p, 0., p2],
            ])),
        ),
        (
            "truncated icosidodecahedron",
            hull(&even_perms(&[
                [inv, inv, 3.0 + p],
                [2.0 * inv, p, 1.0 + 2.0 * p],
                [inv, p2, -1.0 + 3.0 * p],
                [2.0 * p - 1.0, 2., 2.0 + p],
                [p, 3., 2.0 * p],
            ])),
        ),
    ]
}

/// The Catalan solids: the duals of [`archimedean`].
pub fn catalan() -> Vec<Named> {
    const NAMES: [&str; 11] = [
        "triakis tetrahedron",
        "rhombic dodecahedron",
        "triakis octahedron",
        "tetrakis hexahedron",
        "deltoidal icositetrahedron",
        "disdyakis dodecahedron",
        "rhombic triacontahedron",
        "triakis icosahedron",
        "pentakis dodecahedron",
        "deltoidal hexecontahedron",
        "disdyakis triacontahedron",
    ];
    archimedean()
        .iter()
        .zip(NAMES)
        .map(|((_, soup), name)| (name, dual(soup)))
        .collect()
}

/// Sixteen Johnson solids of edge 1: pyramids, cupolae, bipyramids and
/// their elongations (J1-J5, J7-J9, J12-J16, J18-J20).
pub fn johnson() -> Vec<Named> {
    let mut out = Vec::new();
    for (n, name) in [(4, "square pyramid"), (5, "pentagonal pyramid")] {
        out.push((name, hull(&pyramid(n, false, 0))));
    }
    for (n, name) in [
        (3, "triangular cupola"),
        (4, "square cupola"),
        (5, "pentagonal cupola"),
    ] {
        out.push((name, hull(&cupola(n, false))));
    }
    for (n, name) in [
        (3, "elongated triangular pyramid"),
        (4, "elongated square pyramid"),
        (5, "elongated pentagonal pyramid"),
    ] {
        out.push((name, hull(&pyramid(n, true, 0))));
    }
    for (n, name) in [(3, "triangular bipyramid"), (5, "pentagonal bipyramid")] {
        out.push((name, hull(&pyramid(n, false, 2))));
    }
    for (n, name) in [
        (3, "elongated triangular bipyramid"),
        (4, "elongated square bipyramid"),
        (5, "elongated pentagonal bipyramid"),
    ] {
        out.push((name, hull(&pyramid(n, true, 2))));
    }
    for (n, name) in [
        (3, "elongated triangular cupola"),
        (4, "elongated square cupola"),
        (5, "elongated pentagonal cupola"),
    ] {
        out.push((name, hull(&cupola(n, true))));
    }
    out
}

fn hull(points: &[impl Into<DVec3> + Copy]) -> PolygonSoup {
    let points: Vec<DVec3> = points.iter().map(|&p| p.into()).collect();
    convex_hull(&points).expect("the points span a volume")
}

/// Every sign combination of the non-zero coordinates.
fn signed(points: &[[f64; 3]]) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = Vec::new();
    for p in points {
        for mask in 0..8 {
            let q: [f64; 3] =
                std::array::from_fn(|i| if mask >> i & 1 == 1 { -p[i] } else { p[i] });
            let q = DVec3::from_array(q);
            if !out.contains(&q) {
                out.push(q);
            }
        }
    }
    out
}

/// The cyclic (even) permutations of each point, with every sign.
fn even_perms(points: &[[f64; 3]]) -> Vec<DVec3> {
    let cyclic: Vec<[f64; 3]> = points
        .iter()
        .flat_map(|&[a, b, c]| [[a, b, c], [b, c, a], [c, a, b]])
        .collect();
    signed(&cyclic)
}

/// All permutations of each point, with every sign.
fn all_perms(points: &[[f64; 3]]) -> Vec<DVec3> {
    let perms: Vec<[f64; 3]> = points
        .iter()
        .flat_map(|&[a, b, c]| {
            [
                [a, b, c],
                [b, c, a],
                [c, a, b],
                [b, a, c],
                [a, c, b],
                [c, b, a],
            ]
        })
        .collect();
    signed(&perms)
}

/// The regular `n`-gon of side 1 at height `z`, corners at angles
/// `offset + 2 pi k / n`.
fn ring(n: usize, z: f64, offset: f64) -> Vec<DVec3> {
    let r = 0.5 / (std::f64::consts::PI / n as f64).sin();
    (0..n)
        .map(|k| {
            let a = offset + std::f64::consts::TAU * k as f64 / n as f64;
            DVec3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

/// A regular `n`-gon of side 1 with `apexes` (0, 1 or 2) pyramids of edge 1
/// on it (0: a plain pyramid's base below an apex; 2: a bipyramid), and a
/// prism of height 1 between when `elongated`.
fn pyramid(n: usize, elongated: bool, apexes: usize) -> Vec<DVec3> {
    let r = 0.5 / (std::f64::consts::PI / n as f64).sin();
    let h = (1.0 - r * r).sqrt();
    let low = if elongated { -1.0 } else { 0.0 };
    let mut points = ring(n, 0.0, 0.0);
    if elongated {
        points.extend(ring(n, low, 0.0));
    }
    points.push(DVec3::new(0.0, 0.0, h));
    if apexes == 2 {
        points.push(DVec3::new(0.0, 0.0, low - h));
    }
    points
}

/// A cupola of edge 1: an `n`-gon above a `2n`-gon, joined by squares and
/// triangles; on a `2n`-gonal prism of height 1 when `elongated`.
fn cupola(n: usize, elongated: bool) -> Vec<DVec3> {
    let pi = std::f64::consts::PI;
    let (rt, rb) = (
        0.5 / (pi / n as f64).sin(),
        0.5 / (pi / (2 * n) as f64).sin(),
    );
    let (at, ab) = (rt * (pi / n as f64).cos(), rb * (pi / (2 * n) as f64).cos());
    let h = (1.0 - (ab - at) * (ab - at)).sqrt();
    let half = pi / (2 * n) as f64;
    let mut points = ring(2 * n, 0.0, half);
    points.extend(ring(n, h, 0.0));
    if elongated {
        points.extend(ring(2 * n, -1.0, half));
    }
    points
}

/// The polar dual of a convex polytope around its vertices' centroid.
fn dual(soup: &PolygonSoup) -> PolygonSoup {
    let solid = Solid::from_soup(soup).expect("a convex polytope");
    let c = solid.vertices().iter().sum::<DVec3>() / solid.vertices().len() as f64;
    let points: Vec<DVec3> = solid
        .faces()
        .iter()
        .map(|f| f.normal / (f.offset - f.normal.dot(c)))
        .collect();
    convex_hull(&points).expect("the dual spans a volume")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge_lengths(soup: &PolygonSoup) -> (f64, f64, usize, usize) {
        let s = Solid::from_soup(soup).unwrap();
        let lengths: Vec<f64> = s
            .edges()
            .iter()
            .map(|e| s.vertices()[e.a as usize].distance(s.vertices()[e.b as usize]))
            .collect();
        let lo = lengths.iter().copied().fold(f64::MAX, f64::min);
        let hi = lengths.iter().copied().fold(0.0, f64::max);
        (lo, hi, s.vertices().len(), s.faces().len())
    }

    #[test]
    fn uniform_edges_and_known_counts() {
        let expected: [(usize, usize); 11] = [
            (12, 8),
            (12, 14),
            (24, 14),
            (24, 14),
            (24, 26),
            (48, 26),
            (30, 32),
            (60, 32),
            (60, 32),
            (60, 62),
            (120, 62),
        ];
        for ((name, soup), (v, f)) in archimedean().iter().zip(expected) {
            let (lo, hi, nv, nf) = edge_lengths(soup);
            assert!(hi - lo < 1e-9 * hi, "{name}: {lo} {hi}");
            assert_eq!((nv, nf), (v, f), "{name}");
        }
        for ((name, soup), (f, v)) in catalan().iter().zip(expected) {
            let s = Solid::from_soup(soup).unwrap();
            assert_eq!((s.vertices().len(), s.faces().len()), (v, f), "{name}");
        }
        for (name, soup) in johnson().iter().chain(&platonic()) {
            let (lo, hi, _, _) = edge_lengths(soup);
            assert!(hi - lo < 1e-9, "{name}: {lo} {hi}");
        }
        assert_eq!(johnson().len(), 16);
    }
}
