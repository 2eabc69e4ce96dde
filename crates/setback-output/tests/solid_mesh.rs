//! Meshes of whole rounded solids: closed, 2-manifold, outward, of the
//! solid's topology, converging in volume as the tolerance shrinks.

#[path = "../../setback-solid/tests/support/alloc_meter.rs"]
mod alloc_meter;

use glam::{DVec2, DVec3};
use setback_output::{mesh_rounded_solid, Mesh, PatchKind, SolidMeshOptions};
use setback_solid::{round, shapes, PolygonSoup, RoundOptions, RoundedSolid, Solid};

fn solid(soup: &PolygonSoup) -> Solid {
    Solid::from_soup(soup).unwrap_or_else(|e| panic!("{e}"))
}

fn star_base() -> Vec<DVec2> {
    let outer = shapes::regular_polygon(5, 2.0);
    let inner = shapes::regular_polygon(10, 0.8);
    (0..10)
        .map(|i| if i % 2 == 0 { outer[i / 2] } else { inner[i] })
        .collect()
}

/// Name, solid, radius, whether it is convex.
fn suite() -> Vec<(String, Solid, f64, bool)> {
    let mut out = vec![("cube".to_string(), solid(&shapes::cube(1.0)), 0.1, true)];
    for n in 4..=12 {
        out.push((
            format!("pyramid{n}"),
            solid(&shapes::regular_pyramid(n, 1.0, 1.5)),
            0.04,
            true,
        ));
    }
    let arrow = [
        DVec2::new(1.5, 0.0),
        DVec2::new(-1.0, 1.0),
        DVec2::new(-0.3, 0.0),
        DVec2::new(-1.0, -1.0),
    ];
    out.extend([
        (
            "l_bracket".into(),
            solid(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0)),
            0.1,
            false,
        ),
        (
            "stepped_block".into(),
            solid(&shapes::stepped_block(4, 1.0, 0.5, 2.0)),
            0.1,
            false,
        ),
        (
            "plus_prism".into(),
            solid(&shapes::plus_prism(2.0, 1.0, 0.5)),
            0.1,
            false,
        ),
        (
            "star_pyramid".into(),
            solid(&shapes::pyramid(&star_base(), DVec3::Z)),
            0.03,
            false,
        ),
        (
            "arrow_pyramid".into(),
            solid(&shapes::pyramid(&arrow, DVec3::Z)),
            0.03,
            false,
        ),
        (
            "three_beam".into(),
            solid(&shapes::three_beam(3.0, 1.0)),
            0.1,
            false,
        ),
        (
            // Edges running straight on through a vertex (flat face corners).
            "corner_post".into(),
            solid(&shapes::corner_post()),
            0.15,
            false,
        ),
        (
            "plate_with_post".into(),
            solid(&shapes::plate_with_post(4.0, 1.0, 2.0, 3.0)),
            0.1,
            false,
        ),
        (
            "box_grid".into(),
            solid(&shapes::box_grid(2, 1.0, 0.5)),
            0.1,
            true,
        ),
        (
            "menger1".into(),
            solid(&shapes::menger_sponge(1)),
            0.1,
            false,
        ),
        (
            "menger2".into(),
            solid(&shapes::menger_sponge(2)),
            0.1,
            false,
        ),
    ]);
    out
}

fn rounded(name: &str, s: &Solid, r: f64) -> RoundedSolid {
    round(s, &RoundOptions::new(r)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn mesh(name: &str, r: &RoundedSolid, tolerance: f64) -> Mesh {
    let options = SolidMeshOptions {
        tolerance: Some(tolerance),
        ..SolidMeshOptions::default()
    };
    mesh_rounded_solid(r, &options).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn suite_meshes_are_closed_oriented_manifolds() {
    for (name, s, radius, convex) in suite() {
        let r = rounded(&name, &s, radius);
        let m = mesh(&name, &r, radius / 50.0);
        m.validate().unwrap();
        let rep = m.manifold_report();
        assert!(rep.is_closed_manifold(), "{name}: {rep:?}");
        assert_eq!(m.euler_characteristic(), s.euler_characteristic(), "{name}");
        // Every group is non-empty and named as in the exact document.
        assert_eq!(
            m.groups.len(),
            s.vertices().len() + 2 * s.edges().len() + s.faces().len()
        );
        assert!(m.groups.iter().all(|g| !g.triangles.is_empty()), "{name}");
        // Outward: the exact normals agree with the triangles' winding.
        for t in 0..m.triangles.len() {
            let facet = m.triangle_normal(t).unwrap();
            for &i in &m.triangles[t] {
                let n = m.normals[i as usize];
                assert!((n.length() - 1.0).abs() < 1e-9, "{name}: normal {n}");
                assert!(
                    facet.dot(n) > 0.3,
                    "{name}: triangle {t} against its normals"
                );
            }
        }
        let (v, v0) = (m.signed_volume(), s.volume());
        assert!(v > 0.0, "{name}: volume {v}");
        if convex {
            assert!(v < v0, "{name}: volume {v} not below the solid's {v0}");
        }
        // Close to the solid's: blends change the volume by O(r^2) per edge length.
        assert!((v - v0).abs() < 0.05 * v0, "{name}: volume {v} vs {v0}");
        // Within the chordal tolerance, measured against the exact patches.
        let options = SolidMeshOptions {
            tolerance: Some(radius / 50.0),
            ..SolidMeshOptions::default()
        };
        let dev = setback_output::solid_mesh::mesh_deviation(&r, &options).unwrap();
        let tol = radius / 50.0 * (1.0 + 1e-9);
        assert!(dev.max() <= tol, "{name}: {dev:?} vs {tol:e}");
    }
}

#[test]
fn volume_converges_as_the_tolerance_shrinks() {
    for (name, s, radius) in [
        ("cube", solid(&shapes::cube(1.0)), 0.2),
        (
            "pyramid6",
            solid(&shapes::regular_pyramid(6, 1.0, 1.5)),
            0.08,
        ),
        (
            "l_bracket",
            solid(&shapes::l_bracket(3.0, 2.0, 0.5, 1.0)),
            0.15,
        ),
        ("three_beam", solid(&shapes::three_beam(3.0, 1.0)), 0.2),
    ] {
        let r = rounded(name, &s, radius);
        let volumes: Vec<f64> = (0..5)
            .map(|i| mesh(name, &r, radius * 0.1 / 4f64.powi(i)).signed_volume())
            .collect();
        let diffs: Vec<f64> = volumes.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        for d in diffs.windows(2) {
            assert!(
                d[1] < d[0],
                "{name}: volume differences {diffs:?} do not decrease"
            );
        }
    }
}

#[test]
fn a_face_through_a_vertex_twice() {
    let s = solid(&shapes::touching_pockets());
    let r = rounded("pockets", &s, 0.05);
    let m = mesh("pockets", &r, 0.001);
    assert!(
        m.manifold_report().is_closed_manifold(),
        "{:?}",
        m.manifold_report()
    );
    assert_eq!(m.euler_characteristic(), s.euler_characteristic());
}

/// Per-edge segment counts, aspect-32 edge blends and refined S-patches: a
/// 20-point hull rounded at 0.1 of its shortest edge (default tolerance,
/// 1 % of the radius) is closed, every patch is within the tolerance
/// (measured against the exact surfaces at edge midpoints and centroids),
/// no S-patch facet leans more than 60 degrees from its vertices' normals,
/// and it has fewer than 100,000 triangles (72,218 when written: the
/// S-patches have 10,727 where their ring sampling alone had 4,226 at 4.4
/// times the tolerance; 1.66 million with one global count and aspect 4).
#[test]
fn small_radius_hull_is_coarse_and_within_tolerance() {
    let s = solid(&shapes::random_convex_polytope(20, 4));
    let p = s.vertices();
    let shortest = s
        .edges()
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .fold(f64::INFINITY, f64::min);
    let r = rounded("hull20", &s, 0.1 * shortest);
    let options = SolidMeshOptions::default();
    let m = mesh_rounded_solid(&r, &options).unwrap();
    assert!(m.manifold_report().is_closed_manifold());
    assert_eq!(m.euler_characteristic(), s.euler_characteristic());
    assert!(
        m.triangles.len() < 100_000,
        "{} triangles",
        m.triangles.len()
    );
    for g in m.groups.iter().filter(|g| g.kind == PatchKind::VertexBlend) {
        for t in g.triangles.clone() {
            let facet = m.triangle_normal(t).unwrap();
            for &i in &m.triangles[t] {
                let angle = facet.angle_between(m.normals[i as usize]).to_degrees();
                assert!(
                    angle < 60.0,
                    "{}: triangle {t} leans {angle} degrees",
                    g.name
                );
            }
        }
    }
    let dev = setback_output::solid_mesh::mesh_deviation(&r, &options).unwrap();
    let tol = r.tolerance();
    assert!(dev.max() <= tol * (1.0 + 1e-9), "{dev:?} vs {tol:e}");
}

/// The tolerance is a promise: below the arc counts a fixed cap of segments
/// would give (64 across a quarter circle of radius 0.1 is 7.5e-6 off the
/// cylinder), every patch is still within it.
#[test]
fn a_small_tolerance_is_met_on_every_patch() {
    let s = solid(&shapes::cube(1.0));
    let r = rounded("cube", &s, 0.1);
    let tolerance = 6e-6;
    let options = SolidMeshOptions {
        tolerance: Some(tolerance),
        ..SolidMeshOptions::default()
    };
    let dev = setback_output::solid_mesh::mesh_deviation(&r, &options).unwrap();
    assert!(dev.max() <= tolerance * (1.0 + 1e-9), "{dev:?}");
    let k = setback_output::solid_mesh::resolution(&r, &options).segments;
    assert!(k > 64, "{k} segments across");
}

/// An unreasonable request is refused before meshing, saying how many
/// triangles it would take: on one thread, so that the allocation meter
/// sees every byte, the refusal holds less than a mesh of a million
/// triangles would (over 10^8 are asked for).
#[test]
fn an_unreasonable_tolerance_is_refused_before_meshing() {
    let s = solid(&shapes::cube(1.0));
    let r = rounded("cube", &s, 0.1);
    let options = SolidMeshOptions {
        tolerance: Some(1e-12),
        ..SolidMeshOptions::default()
    };
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (result, bytes) =
        one_thread.install(|| alloc_meter::peak(|| mesh_rounded_solid(&r, &options)));
    let err = result.unwrap_err();
    let million_triangles = 1_000_000 * std::mem::size_of::<[u32; 3]>();
    assert!(bytes < million_triangles, "{bytes} bytes held");
    match err {
        setback_output::SolidMeshError::TooManyTriangles {
            estimate, limit, ..
        } => assert!(estimate > limit && limit == 1e8, "{estimate:e}"),
        e => panic!("{e}"),
    }
}

/// Lean: flat faces take only their boundary's vertices, each straight
/// edge blend piece one segment along, so the cube rounded at 0.001 (the
/// default tolerance, 1e-5) has fewer than twice the 1,236 triangles Open
/// CASCADE makes at the same deflection (`scripts/occ_fillet.py`), and is
/// still closed and within the tolerance.
#[test]
fn flat_and_straight_regions_are_not_refined() {
    let s = solid(&shapes::cube(1.0));
    let r = rounded("cube", &s, 0.001);
    let options = SolidMeshOptions::default();
    let m = mesh_rounded_solid(&r, &options).unwrap();
    assert!(m.manifold_report().is_closed_manifold());
    assert!(
        m.triangles.len() < 2 * 1236,
        "{} triangles",
        m.triangles.len()
    );
    // Every vertex a face uses is shared with a curved patch.
    let kinds = m.triangle_kinds();
    let mut curved = vec![false; m.positions.len()];
    for (t, tri) in m.triangles.iter().enumerate() {
        if kinds[t] != PatchKind::Face {
            tri.iter().for_each(|&i| curved[i as usize] = true);
        }
    }
    for (t, tri) in m.triangles.iter().enumerate() {
        if kinds[t] == PatchKind::Face {
            assert!(tri.iter().all(|&i| curved[i as usize]), "face triangle {t}");
        }
    }
    // Edge blend pieces: one segment along, 2 triangles per segment across.
    let k = setback_output::solid_mesh::edge_segments(&r, &options);
    let edge_triangles = kinds.iter().filter(|&&k| k == PatchKind::EdgeBlend).count();
    assert_eq!(edge_triangles, k.iter().map(|k| 4 * k).sum::<usize>());
    let dev = setback_output::solid_mesh::mesh_deviation(&r, &options).unwrap();
    assert!(dev.max() <= r.tolerance() * (1.0 + 1e-9), "{dev:?}");
}

/// A grid of boxes has few vertex configurations up to an axis rotation
/// and a translation: the S-patch of every vertex whose blend is an earlier
/// one's turned and moved gets that one's triangles, its points turned and
/// moved the same way, bit for bit; and the mesh is still a closed
/// manifold within the tolerance of every exact patch, its own included.
#[test]
fn moved_copies_are_meshed_as_their_own() {
    let s = solid(&shapes::box_grid(3, 1.0, 0.5));
    let r = rounded("box_grid:3", &s, 0.1);
    let m = mesh("box_grid:3", &r, 0.002);
    let group = |v: usize| {
        let name = RoundedSolid::vertex_id(v as u32);
        let g = m.groups.iter().find(|g| g.name == name).expect("a group");
        m.triangles[g.triangles.clone()].to_vec()
    };
    let copies = r.moved_copies();
    let mut turned = 0;
    for (v, copy) in copies.iter().enumerate() {
        let Some(c) = copy else { continue };
        let u = c.of;
        assert!(u < v);
        let moved = r.vertices[u].blend.patch().moved(c.rotation, c.by).unwrap();
        assert!(r.vertices[v].blend.patch().is_move_of(
            r.vertices[u].blend.patch(),
            c.rotation,
            c.by
        ));
        assert_eq!(moved.control(), r.vertices[v].blend.patch().control());
        turned += usize::from(c.rotation != setback_spatch::AxisRotation::IDENTITY);
        let (ours, theirs) = (group(v), group(u));
        assert_eq!(ours.len(), theirs.len(), "vertex {v} from {u}");
        for (a, b) in ours.iter().zip(&theirs) {
            for k in 0..3 {
                let (p, q) = (m.positions[a[k] as usize], m.positions[b[k] as usize]);
                assert_eq!(p, c.rotation.apply(q) + c.by, "vertex {v} from {u}");
            }
        }
    }
    let moved = copies.iter().flatten().count();
    assert!(
        moved >= 2 * r.vertices.len() / 3 && turned > 0,
        "{moved} moved, {turned} turned"
    );
    assert!(m.manifold_report().is_closed_manifold());
    let options = SolidMeshOptions {
        tolerance: Some(0.002),
        ..SolidMeshOptions::default()
    };
    let dev = setback_output::solid_mesh::mesh_deviation(&r, &options).unwrap();
    assert!(dev.max() <= 0.002 * (1.0 + 1e-9), "{dev:?}");
}
