//! Circular edge blends and setback vertex blends: one rational S-patch per
//! polyhedral vertex, G1 to every edge blend and face (Zhou & Qian 2010).
//!
//! A [`VertexConfig`] describes the vertex (edges counter-clockwise seen from
//! outside, faces between them, radii, setbacks, mu, fullness);
//! [`SetbackVertexBlend::new`] builds the circular [`EdgeBlend`]s and the
//! S-patch, or says why it cannot; [`SetbackVertexBlend::report`] checks
//! every seam with exact derivatives; [`GeometryDocument`] is the exact JSON.
//!
//! ```
//! use setback_blend::{catalog, SetbackVertexBlend, ExactModel};
//!
//! // The paper's Fig. 1a: three convex edges at right angles.
//! let config = catalog::example("suitcase").unwrap().config;
//! let blend = SetbackVertexBlend::new(&config).unwrap();
//! assert_eq!(blend.patch().sides(), 6); // 3 edge sides + 3 face sides
//!
//! let report = blend.report(32, 8);
//! assert!(report.max_angle() < 1e-12); // G1 to rounding, along every seam
//! assert!(report.regularity.is_regular());
//!
//! // The exact geometry, checked independently after a JSON round trip.
//! let json = blend.to_document().to_json();
//! let model = ExactModel::new(&setback_blend::GeometryDocument::from_json(&json).unwrap()).unwrap();
//! assert!(model.check(32).iter().all(|seam| seam.max_angle < 1e-12));
//! ```

pub mod catalog; // named example vertices (the paper's Fig. 1 and more)
pub mod config; // a vertex to blend: edges, faces, radii, setbacks; its frames
pub mod edge; // circular edge blends, degree (2, 2)
pub mod exact; // the exact-geometry JSON document and its checker
pub mod fair; // fairing the free control points by a thin-plate energy
pub(crate) mod net; // the control net by the paper's five rules over one builder
pub mod plan; // the S-patch's sides in order around the vertex
pub mod recipe; // the recipes, tried in order, the first the paper's
pub mod regularity; // no pole and no fold: rings and the fold search
pub mod report; // continuity and quality of a blend, from exact derivatives
pub mod seams; // a vertex blend's seams in a document
pub mod spec; // the vertex spec JSON file
pub mod tangents; // the cross-boundary tangents' lengths, in one place
pub mod vertex; // the setback vertex blend: stages and result

pub use config::{
    ConfigError, EdgeFrame, EdgeSpec, FaceFrame, FaceSides, FaceSpec, TranslationKey, VertexConfig,
};
pub use edge::EdgeBlend;
pub use exact::{
    Continuity, DocumentError, ExactModel, ExactPatch, GeometryDocument, HealingRecord,
    PlaneBoundary, PlanePiece, SeamCheck, SeamEnd, Tolerances,
};
pub use plan::{FacePart, Side, SidePlan};
pub use recipe::{FaceSideRule, Recipe, SpringReach, TangentRule, RECIPES};
pub use regularity::{FoldSearch, Regularity, RegularityCheck, Sampling};
pub use report::{BlendReport, Neighbour, SeamReport};
pub use seams::{push_vertex_seams, VertexPatchIds};
pub use spec::{SpecError, VertexSpec};
pub use vertex::{BlendError, BlendOptions, Rule, SetbackVertexBlend};
