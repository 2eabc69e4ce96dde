//! Circular edge blends and setback vertex blends: one rational S-patch per
//! polyhedral vertex, G1 to every edge blend and face (Zhou & Qian 2010).

pub mod catalog;
pub mod config;
pub mod edge;
pub mod exact;
pub mod fair;
pub mod plan;
pub mod report;
pub mod spec;
pub mod vertex;

pub use config::{ConfigError, EdgeFrame, EdgeSpec, FaceFrame, FaceSides, FaceSpec, VertexConfig};
pub use edge::EdgeBlend;
pub use exact::{
    Continuity, DocumentError, ExactModel, ExactPatch, GeometryDocument, SeamCheck, SeamEnd,
    Tolerances,
};
pub use plan::{FacePart, Side, SidePlan};
pub use report::{BlendReport, Neighbour, Regularity, SeamReport};
pub use spec::{SpecError, VertexSpec};
pub use vertex::{BlendError, BlendOptions, FacePoints, Rule, SetbackVertexBlend};
