//! Rounded solids and a vertex blend as STEP shells: closed, oriented,
//! edges shared once, exact volume.

use setback_solid::{round, shapes, RoundOptions, Solid};
use setback_step::{StepModel, StepOptions};

fn rounded(name: &str, radius: f64) -> setback_solid::RoundedSolid {
    let solid = Solid::from_soup(&shapes::by_name(name).unwrap()).unwrap();
    round(&solid, &RoundOptions::new(radius)).unwrap()
}

#[test]
fn rounded_cube_is_one_closed_shell() {
    let r = rounded("cube", 0.1);
    let model = StepModel::rounded_solid(&r, &StepOptions::default()).unwrap();
    let s = &model.shell;
    assert!(s.closed);
    // 8 vertices x 6 pieces, 12 edges x 2 pieces, 6 planes.
    assert_eq!(s.faces.len(), 8 * 6 + 12 * 2 + 6);
    // Euler: V - E + F = 2 for one closed shell of genus 0.
    let chi = s.vertices.len() as i64 - s.edges.len() as i64 + s.faces.len() as i64;
    assert_eq!(chi, 2);
    let v = model.volume.unwrap();
    assert!(v > 0.9 && v < 1.0, "{v}");
    let text = model.to_step("cube");
    assert!(text.contains("MANIFOLD_SOLID_BREP") && text.contains("CLOSED_SHELL"));
    assert!(model.vertices.iter().all(|p| p.degree == 12));
}

#[test]
fn volume_rule_has_converged() {
    for (name, radius) in [("cube", 0.1), ("pyramid:4", 0.1)] {
        let r = rounded(name, radius);
        let model = StepModel::rounded_solid(&r, &StepOptions::default()).unwrap();
        let fine = setback_step::volume::volume_with(&model.shell, 24, 4);
        let default = model.volume.unwrap();
        assert!(
            ((default - fine) / fine).abs() < 1e-12,
            "{name}: {default} vs {fine}"
        );
    }
}

/// A grid of nine separate unit cubes: most vertex blends are moved copies
/// of others (`RoundedSolid::moved_copies`), whose pieces are the
/// original's moved; the shell still closes, and its volume is nine times
/// the rounded cube's.
#[test]
fn a_box_grid_is_nine_rounded_cubes() {
    let grid = rounded("box_grid:3", 0.1);
    assert!(grid.moved_copies().iter().flatten().count() >= 48);
    let options = StepOptions::default();
    let model = StepModel::rounded_solid(&grid, &options).unwrap();
    assert!(model.shell.closed);
    let cube = StepModel::rounded_solid(&rounded("cube", 0.1), &options).unwrap();
    let (v, one) = (model.volume.unwrap(), cube.volume.unwrap());
    assert!(((v - 9.0 * one) / v).abs() < 1e-12, "{v} vs 9 x {one}");
}
