//! Orienting the shells (connected closed surfaces) of a solid: each shell's
//! signed volume must be positive, unless the shell bounds a cavity (lies
//! inside an odd number of other shells), where it must be negative.

use crate::polygon::newell;
use crate::BoundingBox;
use glam::DVec3;
use std::f64::consts::PI;

/// One shell: its polygons, box and signed volume.
pub(crate) struct Shell {
    pub polygons: Vec<u32>,
    pub bounds: BoundingBox,
    /// Positive when the polygons face away from the enclosed space.
    pub volume: f64,
    /// Surface area.
    pub area: f64,
}

impl Shell {
    /// Gathers shell `id`'s polygons, given each polygon's shell.
    pub fn collect(
        shell_of: &[u32],
        count: usize,
        polygons: &[Vec<u32>],
        vertices: &[DVec3],
    ) -> Vec<Shell> {
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (p, &s) in shell_of.iter().enumerate() {
            members[s as usize].push(p as u32);
        }
        members
            .into_iter()
            .map(|polygons_of| {
                let corners = || {
                    polygons_of
                        .iter()
                        .flat_map(|&p| polygons[p as usize].iter().map(|&v| vertices[v as usize]))
                };
                let bounds = BoundingBox::from_points(corners()).expect("shells are not empty");
                let volume = signed_volume(
                    polygons_of.iter().map(|&p| polygons[p as usize].as_slice()),
                    vertices,
                    bounds.center(),
                );
                let area = polygons_of
                    .iter()
                    .map(|&p| {
                        let corners: Vec<DVec3> = polygons[p as usize]
                            .iter()
                            .map(|&v| vertices[v as usize])
                            .collect();
                        newell(&corners).length() / 2.0
                    })
                    .sum();
                Shell {
                    polygons: polygons_of,
                    bounds,
                    volume,
                    area,
                }
            })
            .collect()
    }
}

/// Signed volume enclosed by closed polygons (fan-triangulated), computed
/// relative to `center` for precision.
pub(crate) fn signed_volume<'a>(
    polygons: impl Iterator<Item = &'a [u32]>,
    vertices: &[DVec3],
    center: DVec3,
) -> f64 {
    let mut six_v = 0.0;
    for p in polygons {
        let a = vertices[p[0] as usize] - center;
        for k in 1..p.len() - 1 {
            let b = vertices[p[k] as usize] - center;
            let c = vertices[p[k + 1] as usize] - center;
            six_v += a.dot(b.cross(c));
        }
    }
    six_v / 6.0
}

/// Winding number of the closed polygons around `point`: about +1 inside a
/// positively oriented surface, -1 inside an inside-out one, 0 outside.
fn winding_number<'a>(
    point: DVec3,
    polygons: impl Iterator<Item = &'a [u32]>,
    vertices: &[DVec3],
) -> f64 {
    let mut omega = 0.0;
    for p in polygons {
        let a = vertices[p[0] as usize] - point;
        for k in 1..p.len() - 1 {
            let b = vertices[p[k] as usize] - point;
            let c = vertices[p[k + 1] as usize] - point;
            // Van Oosterom & Strackee: signed solid angle of triangle abc.
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let num = a.dot(b.cross(c));
            let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
            omega += 2.0 * num.atan2(den);
        }
    }
    omega / (4.0 * PI)
}

/// Which shells are inside out: those whose volume sign disagrees with
/// their nesting depth (even depth: must enclose material, positive; odd
/// depth: a cavity, negative). Depth is counted with a corner of the shell
/// tested against every other shell whose box contains it.
pub(crate) fn inside_out(shells: &[Shell], polygons: &[Vec<u32>], vertices: &[DVec3]) -> Vec<bool> {
    shells
        .iter()
        .enumerate()
        .map(|(i, shell)| {
            let point = vertices[polygons[shell.polygons[0] as usize][0] as usize];
            let depth = shells
                .iter()
                .enumerate()
                .filter(|&(j, other)| {
                    j != i
                        && other.bounds.contains(shell.bounds.min)
                        && other.bounds.contains(shell.bounds.max)
                        && winding_number(
                            point,
                            other
                                .polygons
                                .iter()
                                .map(|&p| polygons[p as usize].as_slice()),
                            vertices,
                        )
                        .abs()
                            > 0.5
                })
                .count();
            let should_be_positive = depth % 2 == 0;
            (shell.volume > 0.0) != should_be_positive
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn cube_volume_and_winding() {
        let cube = shapes::cuboid(DVec3::ZERO, DVec3::new(2.0, 3.0, 4.0));
        let polys = || cube.polygons.iter().map(Vec::as_slice);
        assert!((signed_volume(polys(), &cube.vertices, DVec3::ZERO) - 24.0).abs() < 1e-12);
        assert!((winding_number(DVec3::ONE, polys(), &cube.vertices) - 1.0).abs() < 1e-12);
        assert!(winding_number(DVec3::splat(5.0), polys(), &cube.vertices).abs() < 1e-12);
        let flipped = cube.clone().flipped();
        let w = winding_number(
            DVec3::ONE,
            flipped.polygons.iter().map(Vec::as_slice),
            &cube.vertices,
        );
        assert!((w + 1.0).abs() < 1e-12);
    }

    #[test]
    fn cavity_stays_negative() {
        let mut soup = shapes::cuboid(DVec3::ZERO, DVec3::splat(3.0));
        soup.append(&shapes::cuboid(DVec3::ONE, DVec3::splat(2.0)).flipped());
        soup.append(&shapes::cuboid(DVec3::splat(5.0), DVec3::splat(6.0)).flipped());
        let shell_of: Vec<u32> = (0..18).map(|p| p / 6).collect();
        let shells = Shell::collect(&shell_of, 3, &soup.polygons, &soup.vertices);
        assert_eq!(
            inside_out(&shells, &soup.polygons, &soup.vertices),
            vec![false, false, true]
        );
    }
}
