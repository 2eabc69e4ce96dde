//! A closed shell's connected pieces as STEP solids: each piece with a
//! positive enclosed volume is a solid's outer boundary, each with a
//! negative one (its faces' outward normals point into it) a void, and a
//! void belongs to the one solid whose bounding box holds its own.
//! Tests: `tests/brep.rs` (`boxes_and_voids`).

use crate::brep::Shell;
use crate::error::StepError;
use crate::volume::face_fluxes;
use glam::DVec3;

/// One solid: the faces of its outer shell and of each void.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidShells {
    /// Face indices of the outer shell.
    pub outer: Vec<usize>,
    /// Face indices of each void.
    pub voids: Vec<Vec<usize>>,
    /// The enclosed volume (outer minus voids).
    pub volume: f64,
}

/// The faces of each connected piece (faces joined by shared edges).
pub fn components(shell: &Shell) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..shell.faces.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut first_face = vec![usize::MAX; shell.edges.len()];
    for (f, face) in shell.faces.iter().enumerate() {
        for u in face.loops.iter().flatten() {
            match first_face[u.edge] {
                usize::MAX => first_face[u.edge] = f,
                g => {
                    let (a, b) = (root(&mut parent, f), root(&mut parent, g));
                    parent[a] = b;
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; shell.faces.len()];
    for f in 0..shell.faces.len() {
        let r = root(&mut parent, f);
        if group_of[r] == usize::MAX {
            group_of[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of[r]].push(f);
    }
    groups
}

/// The solids of a closed shell, or an error for a void that is in no
/// solid's bounding box or in several.
pub fn solids(shell: &Shell) -> Result<Vec<SolidShells>, StepError> {
    let flux = face_fluxes(shell);
    let mut outers = Vec::new();
    let mut voids = Vec::new();
    for group in components(shell) {
        let volume: f64 = group.iter().map(|&f| flux[f]).sum();
        if volume > 0.0 {
            outers.push((
                bounds(shell, &group),
                SolidShells {
                    outer: group,
                    voids: Vec::new(),
                    volume,
                },
            ));
        } else {
            voids.push((bounds(shell, &group), group, volume));
        }
    }
    for (b, group, volume) in voids {
        let holders: Vec<usize> = (0..outers.len())
            .filter(|&k| contains(outers[k].0, b))
            .collect();
        let [k] = holders[..] else {
            return Err(StepError::Geometry(format!(
                "a void of {} faces (volume {volume:e}) lies in {} solids' bounding boxes, not one",
                group.len(),
                holders.len()
            )));
        };
        outers[k].1.voids.push(group);
        outers[k].1.volume += volume;
    }
    Ok(outers.into_iter().map(|(_, s)| s).collect())
}

fn bounds(shell: &Shell, faces: &[usize]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for u in faces
        .iter()
        .flat_map(|&f| shell.faces[f].loops.iter().flatten())
    {
        let e = &shell.edges[u.edge];
        for v in [e.start, e.end] {
            lo = lo.min(shell.vertices[v]);
            hi = hi.max(shell.vertices[v]);
        }
    }
    (lo, hi)
}

fn contains(outer: (DVec3, DVec3), inner: (DVec3, DVec3)) -> bool {
    outer.0.cmple(inner.0).all() && inner.1.cmple(outer.1).all()
}
