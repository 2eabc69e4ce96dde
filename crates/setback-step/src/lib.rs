//! Exact STEP output (ISO 10303-21, AP214 `AUTOMOTIVE_DESIGN`) of setback's
//! rounded solids and vertex blends.
//!
//! A rounded solid is one `MANIFOLD_SOLID_BREP` with a closed shell; a
//! single vertex blend an open shell of its pieces. Every surface is exact:
//! planes; the edge blends as rational B-splines of bidegree (2, 2)
//! (circular cylinders); every S-patch as its m rational tensor pieces of
//! bidegree `n (m - 2)` ([`setback_spatch::tensor_pieces`]) up to a degree
//! cap ([`StepOptions::max_degree`]), fitted within it above ([`approx`]). Every edge has its exact
//! curve: lines, circular arcs, S-patch sides as rational Bezier curves.
//!
//! Modules, one concept each: [`part21`] (the file's text), [`brep`] (faces,
//! welded vertices and shared edges, topology checks), [`solids`] (a
//! closed shell's solids and voids), [`model`] (setback's
//! geometry as faces), [`writer`] (the entities), [`volume`] (the enclosed
//! volume from the exact surfaces), [`error`].

#![warn(missing_docs)]

pub mod approx;
pub mod brep;
pub mod error;
pub mod model;
pub mod part21;
pub mod solids;
pub mod volume;
pub mod writer;

pub use approx::Deviation;
pub use brep::{Curve, FaceSpec, Shell, ShellBuilder, Surface};
pub use error::StepError;
pub use model::{StepOptions, VertexPieces, DEFAULT_MAX_DEGREE, DEFAULT_TOLERANCE};
pub use solids::SolidShells;
pub use volume::volume;
pub use writer::write_step;

use setback_blend::SetbackVertexBlend;
use setback_solid::RoundedSolid;

/// Points closer than this fraction of the model's size are one vertex.
pub const WELD_FRACTION: f64 = 1e-9;
/// The geometric uncertainty written, as a fraction of the model's size.
pub const UNCERTAINTY_FRACTION: f64 = 1e-6;

/// A model ready to write: its shell, how its vertex blends were written,
/// its size (bounding-box diagonal) and volume.
#[derive(Clone, Debug)]
pub struct StepModel {
    /// The shell (closed for a rounded solid).
    pub shell: Shell,
    /// One entry per vertex blend.
    pub vertices: Vec<VertexPieces>,
    /// The bounding-box diagonal of the shell's vertices.
    pub size: f64,
    /// The enclosed volume from the exact surfaces ([`volume()`]), for a
    /// closed shell.
    pub volume: Option<f64>,
    /// The solids of a closed shell: connected pieces, voids in their solid.
    pub solids: Option<Vec<SolidShells>>,
}

impl StepModel {
    /// A rounded solid as one closed shell.
    pub fn rounded_solid(solid: &RoundedSolid, options: &StepOptions) -> Result<Self, StepError> {
        let (faces, vertices) = model::rounded_solid_faces(solid, options)?;
        Self::from_faces(faces, vertices, true)
    }

    /// A single vertex blend as an open shell.
    pub fn vertex_blend(
        blend: &SetbackVertexBlend,
        options: &StepOptions,
    ) -> Result<Self, StepError> {
        let (faces, vertices) = model::vertex_blend_faces(blend, options)?;
        Self::from_faces(faces, vertices, false)
    }

    fn from_faces(
        faces: Vec<FaceSpec>,
        vertices: Vec<VertexPieces>,
        closed: bool,
    ) -> Result<Self, StepError> {
        let size = faces_size(&faces);
        let shell = model::build_shell(faces, WELD_FRACTION * size, closed)?;
        let solids = if closed {
            Some(solids::solids(&shell)?)
        } else {
            None
        };
        let volume = solids.as_ref().map(|s| s.iter().map(|s| s.volume).sum());
        Ok(StepModel {
            shell,
            vertices,
            size,
            volume,
            solids,
        })
    }

    /// The largest normal angle a seam may have: 0 where every piece is
    /// exact (rounding only), else twice the largest normal deviation of a
    /// fit (a seam between two fitted pieces).
    pub fn g1_bound(&self) -> f64 {
        self.vertices
            .iter()
            .filter_map(|v| v.fitted.map(|(_, d)| 2.0 * d.normal))
            .fold(0.0, f64::max)
    }

    /// The exchange file, the product named `name`. The header's
    /// description says what it is and, for a closed shell, gives the
    /// volume computed from the exact surfaces (`setback volume V`), which
    /// a reader can check its own against.
    pub fn to_step(&self, name: &str) -> String {
        let mut description = vec![if self.shell.closed {
            "setback exact rounded solid".to_string()
        } else {
            "setback exact vertex blend".to_string()
        }];
        description.push(format!(
            "setback g1 bound {}",
            part21::real(self.g1_bound())
        ));
        if let (Some(v), Some(s)) = (self.volume, &self.solids) {
            description.push(format!("setback volume {}", part21::real(v)));
            description.push(format!("setback solids {}", s.len()));
        }
        write_step(
            &self.shell,
            self.solids.as_deref(),
            name,
            &description,
            UNCERTAINTY_FRACTION * self.size,
        )
    }
}

/// The bounding-box diagonal of the faces' curve ends.
fn faces_size(faces: &[FaceSpec]) -> f64 {
    let mut lo = glam::DVec3::splat(f64::INFINITY);
    let mut hi = glam::DVec3::splat(f64::NEG_INFINITY);
    for c in faces.iter().flat_map(|f| f.loops.iter().flatten()) {
        for p in [c.point(0.0), c.point(1.0)] {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (hi - lo).length().max(f64::MIN_POSITIVE)
}
