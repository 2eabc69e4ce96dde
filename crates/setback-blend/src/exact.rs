//! The exact-geometry JSON format (`setback-geometry`, version 1; see
//! `docs/geometry-format.md`): control nets, weights and planes, and the
//! seams between them, so that any program can evaluate the surfaces and
//! check the continuity claims independently.
//!
//! [`GeometryDocument`] is the file as data (serde); [`ExactModel`] is the
//! same after validation, ready to evaluate; [`ExactModel::check`] samples
//! every seam with exact derivatives.

use glam::{DVec2, DVec3, DVec4};
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;
use serde::{Deserialize, Serialize};
use setback_spatch::{
    homogeneous, DomainPolygon, MultiIndexSet, RationalSPatch, RationalTensorPatch, SideTerms,
    Surface, SurfaceJet,
};

/// The value of the `format` field.
pub const FORMAT: &str = "setback-geometry";
/// The version written.
pub const VERSION: u32 = 1;

/// A whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometryDocument {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// Every patch, ids unique.
    pub patches: Vec<PatchRecord>,
    /// Every seam.
    pub seams: Vec<SeamRecord>,
    /// How the input was made exact, for a rounded solid; optional (older
    /// documents and single vertices have none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healing: Option<HealingRecord>,
}

/// How a solid's input was healed to exact planes before rounding: every
/// claim of the document is about the healed solid, whose vertices are at
/// most `max_displacement` from the file's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HealingRecord {
    /// The input tolerance, in model units.
    pub input_tolerance: f64,
    /// The largest distance a vertex moved.
    pub max_displacement: f64,
}

/// One patch: an id and its geometry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchRecord {
    /// Unique in the file.
    pub id: String,
    /// The geometry, tagged by `"type"`.
    #[serde(flatten)]
    pub geometry: PatchGeometry,
}

/// The three kinds of patch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum PatchGeometry {
    /// A rational regular S-patch.
    Spatch {
        /// m.
        sides: usize,
        /// n.
        depth: usize,
        /// The corners, counter-clockwise.
        domain: Vec<[f64; 2]>,
        /// One entry per multi-index.
        control_points: Vec<IndexedPoint>,
    },
    /// A rational tensor-product Bezier patch.
    RationalBezierRect {
        /// Degrees along u and v.
        degree: [usize; 2],
        /// `control_points[i][j]`, i along u.
        control_points: Vec<Vec<WeightedPoint>>,
    },
    /// A plane (a face of the polyhedron).
    Plane {
        /// A point on it.
        origin: [f64; 3],
        /// Unit outward normal.
        normal: [f64; 3],
        /// Optional trimmed region.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        boundary: Option<PlaneBoundary>,
    },
}

/// A plane's trimmed region: its loops, the outer loop first and then the
/// holes, as points or as pieces (see `docs/geometry-format.md`). The
/// variants are tried in this order; a value of none of the shapes is
/// refused by [`GeometryDocument::from_json`] with an error naming the plane
/// ([`DocumentError::Patch`]; test `a_malformed_boundary_names_its_plane`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a loop of [x, y, z] points, a list of such loops, \
     or a list of loops of {\"line\": [p, q]} and {\"patch\", \"side\", \"reversed\"} pieces"
)]
pub enum PlaneBoundary {
    /// One loop of points, `[[x, y, z], ...]`.
    Loop(Vec<[f64; 3]>),
    /// A list of loops of points, `[[[x, y, z], ...], ...]`.
    Loops(Vec<Vec<[f64; 3]>>),
    /// A list of loops of pieces, as `setback round` writes them.
    Pieces(Vec<Vec<PlanePiece>>),
}

/// One piece of a plane's boundary loop, in the loop's direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PlanePiece {
    /// A straight piece from `line[0]` to `line[1]` (an edge blend's
    /// contact line with the face).
    Line {
        /// Its two ends.
        line: [[f64; 3]; 2],
    },
    /// Side `side` (1-based) of S-patch `patch`, run from `t = 1` to
    /// `t = 0` when `reversed`. The fields are in the file's key order.
    Side {
        /// The S-patch's id.
        patch: String,
        /// Whether the side is run backwards; default `false`.
        #[serde(default)]
        reversed: bool,
        /// The side, 1-based.
        side: usize,
    },
}

/// An S-patch control point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IndexedPoint {
    /// The multi-index, `sides` entries summing to `depth`.
    pub index: Vec<u32>,
    /// The affine point.
    pub point: [f64; 3],
    /// The weight.
    pub weight: f64,
}

/// A tensor-patch control point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightedPoint {
    /// The affine point.
    pub point: [f64; 3],
    /// The weight.
    pub weight: f64,
}

/// One end of a seam.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeamEnd {
    /// The patch id.
    pub patch: String,
    /// S-patch side, 1-based.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<usize>,
    /// Tensor-patch boundary: `u0`, `u1`, `v0` or `v1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<String>,
}

impl SeamEnd {
    /// What messages call it: `v0 side 3`, `e2a v0`.
    pub fn describe(&self) -> String {
        match (&self.side, &self.boundary) {
            (Some(s), _) => format!("{} side {s}", self.patch),
            (None, Some(b)) => format!("{} {b}", self.patch),
            (None, None) => self.patch.clone(),
        }
    }
}

/// The continuity a seam claims.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Continuity {
    /// Positional.
    G0,
    /// Tangent-plane.
    G1,
}

/// A seam between two patches.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeamRecord {
    /// Always a curved patch.
    pub a: SeamEnd,
    /// A curved patch or a plane.
    pub b: SeamEnd,
    /// Whether t on `a` is 1 - t on `b`.
    #[serde(default)]
    pub reversed: bool,
    /// What the file claims.
    pub continuity: Continuity,
}

/// What is wrong with a document.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DocumentError {
    /// Not JSON, or not of the format's shape.
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde said.
        message: String,
    },
    /// The wrong `format` or `version`.
    #[error("not a setback-geometry version 1 file (format {format:?}, version {version})")]
    Format {
        /// The format field.
        format: String,
        /// The version field.
        version: u32,
    },
    /// A patch that cannot be evaluated.
    #[error("patch {id:?}: {what}")]
    Patch {
        /// Its id.
        id: String,
        /// What is wrong.
        what: String,
    },
    /// A seam that names what is not there.
    #[error("seam {index}: {what}")]
    Seam {
        /// 0-based position in `seams`.
        index: usize,
        /// What is wrong.
        what: String,
    },
}

impl GeometryDocument {
    /// An empty document.
    pub fn new() -> Self {
        GeometryDocument {
            format: FORMAT.into(),
            version: VERSION,
            patches: Vec::new(),
            seams: Vec::new(),
            healing: None,
        }
    }

    /// Parses a file's text; errors carry the line and column, or the id
    /// of a plane whose `boundary` is of none of [`PlaneBoundary`]'s shapes.
    pub fn from_json(text: &str) -> Result<Self, DocumentError> {
        let doc: GeometryDocument = serde_json::from_str(text).map_err(|e| {
            let syntax = DocumentError::Syntax {
                line: e.line(),
                column: e.column(),
                message: json_reason(&e),
            };
            match e.classify() {
                serde_json::error::Category::Data => bad_plane_boundary(text).unwrap_or(syntax),
                _ => syntax,
            }
        })?;
        if doc.format != FORMAT || doc.version != VERSION {
            return Err(DocumentError::Format {
                format: doc.format,
                version: doc.version,
            });
        }
        Ok(doc)
    }

    /// The file's text (pretty-printed; floats round-trip exactly).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("documents serialise")
    }

    /// Writes [`Self::to_json`]'s text to `w` as it is produced; fails only
    /// as `w` does.
    pub fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        serde_json::to_writer_pretty(w, self).map_err(std::io::Error::from)
    }

    /// Adds an S-patch.
    pub fn push_spatch(&mut self, id: &str, patch: &RationalSPatch) {
        let control_points = patch
            .indices()
            .iter()
            .enumerate()
            .map(|(r, i)| {
                let (p, w) = patch.point_weight(r);
                IndexedPoint {
                    index: i.iter().map(|&e| e as u32).collect(),
                    point: p.to_array(),
                    weight: w,
                }
            })
            .collect();
        self.patches.push(PatchRecord {
            id: id.into(),
            geometry: PatchGeometry::Spatch {
                sides: patch.sides(),
                depth: patch.depth(),
                domain: patch
                    .domain()
                    .corners()
                    .iter()
                    .map(|c| c.to_array())
                    .collect(),
                control_points,
            },
        });
    }

    /// Adds a tensor patch from homogeneous control points `control[i][j]`.
    pub fn push_rect(&mut self, id: &str, control: &[Vec<DVec4>]) {
        let rows: Vec<Vec<WeightedPoint>> = control
            .iter()
            .map(|col| {
                col.iter()
                    .map(|h| WeightedPoint {
                        point: (h.truncate() / h.w).to_array(),
                        weight: h.w,
                    })
                    .collect()
            })
            .collect();
        let degree = [
            rows.len().saturating_sub(1),
            rows.first().map_or(0, |c| c.len().saturating_sub(1)),
        ];
        self.patches.push(PatchRecord {
            id: id.into(),
            geometry: PatchGeometry::RationalBezierRect {
                degree,
                control_points: rows,
            },
        });
    }

    /// Adds a plane.
    pub fn push_plane(&mut self, id: &str, origin: DVec3, normal: DVec3) {
        self.patches.push(PatchRecord {
            id: id.into(),
            geometry: PatchGeometry::Plane {
                origin: origin.to_array(),
                normal: normal.to_array(),
                boundary: None,
            },
        });
    }

    /// Adds a seam.
    pub fn push_seam(&mut self, a: SeamEnd, b: SeamEnd, reversed: bool, continuity: Continuity) {
        self.seams.push(SeamRecord {
            a,
            b,
            reversed,
            continuity,
        });
    }
}

/// What serde_json says of `e`, without its ` at line L column C` (the
/// syntax errors of documents, vertex specs and parameter files carry the
/// line and column as fields).
pub fn json_reason(e: &serde_json::Error) -> String {
    let text = e.to_string();
    text.split(" at line")
        .next()
        .unwrap_or_default()
        .to_string()
}

/// The first plane of `text` (JSON with a `patches` list) whose `boundary`
/// is of none of [`PlaneBoundary`]'s shapes, as an error naming it.
fn bad_plane_boundary(text: &str) -> Option<DocumentError> {
    #[derive(Deserialize)]
    struct Patches {
        patches: Vec<serde_json::Value>,
    }
    let loose: Patches = serde_json::from_str(text).ok()?;
    loose.patches.iter().find_map(|patch| {
        if patch.get("type")?.as_str()? != "plane" {
            return None;
        }
        let refusal = PlaneBoundary::deserialize(patch.get("boundary")?).err()?;
        Some(DocumentError::Patch {
            id: patch.get("id")?.as_str()?.to_owned(),
            what: format!("boundary must be {refusal}"),
        })
    })
}

impl Default for GeometryDocument {
    fn default() -> Self {
        Self::new()
    }
}

impl SeamEnd {
    /// S-patch `patch`, side `side` (0-based here, written 1-based).
    pub fn side(patch: &str, side: usize) -> Self {
        SeamEnd {
            patch: patch.into(),
            side: Some(side + 1),
            boundary: None,
        }
    }
    /// Tensor patch `patch`, boundary `name`.
    pub fn boundary(patch: &str, name: &str) -> Self {
        SeamEnd {
            patch: patch.into(),
            side: None,
            boundary: Some(name.into()),
        }
    }
    /// A plane.
    pub fn plane(patch: &str) -> Self {
        SeamEnd {
            patch: patch.into(),
            side: None,
            boundary: None,
        }
    }
}

/// A patch ready to evaluate.
#[derive(Clone, Debug)]
pub enum ExactPatch {
    /// An S-patch.
    SPatch(Box<RationalSPatch>),
    /// A tensor patch.
    Rect(RationalTensorPatch),
    /// A plane through `origin` with unit `normal`.
    Plane {
        /// A point on it.
        origin: DVec3,
        /// Unit normal.
        normal: DVec3,
    },
}

/// A validated document: every patch evaluable, every seam resolvable.
#[derive(Clone, Debug)]
pub struct ExactModel {
    /// Patches in file order with their ids.
    pub patches: Vec<(String, ExactPatch)>,
    seams: Vec<SeamRecord>,
    by_id: HashMap<String, usize>,
    /// Per seam, where its two patches are in `patches`: the ids resolved
    /// once, not at every check.
    ends: Vec<[usize; 2]>,
}

/// The result of sampling one seam.
#[derive(Clone, Debug, PartialEq)]
pub struct SeamCheck {
    /// Position in the file's `seams` (its ends: [`SeamEnd::describe`]).
    pub index: usize,
    /// What the file claims.
    pub claimed: Continuity,
    /// Largest positional gap.
    pub max_gap: f64,
    /// Largest angle between unit normals (radians).
    pub max_angle: f64,
    /// Whether the normals agree in orientation everywhere.
    pub consistent: bool,
}

/// Tolerances that decide whether a seam meets its claim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Largest gap, relative to the model's size.
    pub gap: f64,
    /// Largest normal angle in radians (G1 seams).
    pub angle: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            gap: 1e-9,
            angle: 1e-9,
        }
    }
}

impl Tolerances {
    /// How many rounding floors a seam may be off (see [`Tolerances::floored`]).
    pub const FLOOR_FACTOR: f64 = 1000.0;

    /// These tolerances, raised to [`Self::FLOOR_FACTOR`] times the rounding
    /// floor of `model` where that is larger. Coordinates of magnitude
    /// `extent` carry `eps * extent` of rounding, so gaps cannot be below
    /// `eps * extent` (relative: over the model's size) nor normal angles
    /// below `eps * extent` over the smallest curved patch. A unit cube at
    /// 1e6 from the origin, radius 0.1, has seams at 1e-8 rad; 1e-9 would
    /// fail it though the geometry is right.
    pub fn floored(self, model: &ExactModel) -> Tolerances {
        // One pass over the control points for all three.
        let boxes = model.boxes();
        let (extent, size, feature) = (
            extent_of(&boxes),
            size_of(&boxes),
            model.smallest_in(&boxes),
        );
        let floor = |over: f64| {
            let f = Self::FLOOR_FACTOR * f64::EPSILON * extent / over;
            if f.is_finite() {
                f
            } else {
                0.0
            }
        };
        Tolerances {
            gap: self.gap.max(floor(size)),
            angle: self.angle.max(floor(feature)),
        }
    }
}

impl SeamCheck {
    /// Whether the seam meets its claim within `tol` (`size` scales the gap).
    pub fn meets(&self, tol: &Tolerances, size: f64) -> bool {
        let g0 = self.max_gap <= tol.gap * size;
        match self.claimed {
            Continuity::G0 => g0,
            Continuity::G1 => g0 && self.max_angle <= tol.angle && self.consistent,
        }
    }
}

/// A point on a curved patch's boundary: position and exact partials.
enum Curved<'a> {
    S(&'a RationalSPatch, usize),
    R(&'a RationalTensorPatch, Boundary),
}

#[derive(Clone, Copy)]
enum Boundary {
    U0,
    U1,
    V0,
    V1,
}

impl Curved<'_> {
    /// The exact jets at the boundary parameters `ts`.
    fn jets(&self, ts: &[f64]) -> Vec<SurfaceJet> {
        match self {
            Curved::S(p, s) => p.side_jets(*s, ts),
            // Along v = 0 or 1 each row's sum is the same for every t: once.
            Curved::R(p, b @ (Boundary::V0 | Boundary::V1)) => {
                let line = p.line_at_v(if matches!(b, Boundary::V0) { 0.0 } else { 1.0 });
                ts.iter().map(|&t| line.jet(t)).collect()
            }
            // Along u = 0 or 1 one or two rows count.
            Curved::R(p, b @ (Boundary::U0 | Boundary::U1)) => {
                let line = p.line_at_u(if matches!(b, Boundary::U0) { 0.0 } else { 1.0 });
                ts.iter().map(|&t| line.jet(t)).collect()
            }
        }
    }
}

impl ExactModel {
    /// Validates a document.
    pub fn new(doc: &GeometryDocument) -> Result<Self, DocumentError> {
        let mut patches = Vec::with_capacity(doc.patches.len());
        let mut by_id = HashMap::default();
        for rec in &doc.patches {
            let err = |what: String| DocumentError::Patch {
                id: rec.id.clone(),
                what,
            };
            if by_id.insert(rec.id.clone(), patches.len()).is_some() {
                return Err(err("the id is used twice".into()));
            }
            patches.push((rec.id.clone(), exact_patch(&rec.geometry).map_err(err)?));
        }
        Self::with_seams(patches, by_id, doc.seams.clone())
    }

    /// The model of patches already evaluable and the seams between them,
    /// without a document: what [`Self::new`] makes of a document holding
    /// the same patches, with the same checks of ids and seams. A rounded
    /// solid's seam check evaluates its own patches this way.
    pub fn from_patches(
        patches: Vec<(String, ExactPatch)>,
        seams: Vec<SeamRecord>,
    ) -> Result<Self, DocumentError> {
        let mut by_id = HashMap::with_capacity_and_hasher(patches.len(), Default::default());
        for (i, (id, _)) in patches.iter().enumerate() {
            if by_id.insert(id.clone(), i).is_some() {
                return Err(DocumentError::Patch {
                    id: id.clone(),
                    what: "the id is used twice".into(),
                });
            }
        }
        Self::with_seams(patches, by_id, seams)
    }

    /// The model, once every seam names curved patches (and sides or
    /// boundaries) that are there.
    fn with_seams(
        patches: Vec<(String, ExactPatch)>,
        by_id: HashMap<String, usize>,
        seams: Vec<SeamRecord>,
    ) -> Result<Self, DocumentError> {
        // The seams in parallel; the error is the first seam's.
        let resolved: Vec<Result<[usize; 2], DocumentError>> = seams
            .par_iter()
            .enumerate()
            .map(|(index, seam)| {
                let at = |end: &SeamEnd| {
                    (by_id.get(&end.patch).copied())
                        .ok_or_else(|| format!("no patch {:?}", end.patch))
                };
                let curved = |end: &SeamEnd| {
                    let i = at(end)?;
                    curved_end(&patches[i].1, end).map(|_| i)
                };
                let ends = curved(&seam.a).and_then(|a| match at(&seam.b)? {
                    b if matches!(patches[b].1, ExactPatch::Plane { .. }) => Ok([a, b]),
                    _ => Ok([a, curved(&seam.b)?]),
                });
                ends.map_err(|what| DocumentError::Seam { index, what })
            })
            .collect();
        Ok(ExactModel {
            ends: resolved.into_iter().collect::<Result<_, _>>()?,
            patches,
            seams,
            by_id,
        })
    }

    /// The seams, in the file's order (a [`SeamCheck`]'s `index` is its
    /// position here).
    pub fn seams(&self) -> &[SeamRecord] {
        &self.seams
    }

    /// The patch with id `id`.
    pub fn patch(&self, id: &str) -> Option<&ExactPatch> {
        self.by_id.get(id).map(|&i| &self.patches[i].1)
    }

    /// The largest absolute coordinate of any control point or plane origin.
    pub fn extent(&self) -> f64 {
        extent_of(&self.boxes())
    }

    /// The smallest diagonal of a curved patch's control-point box (the
    /// model's size if it has no curved patch).
    pub fn smallest_patch(&self) -> f64 {
        self.smallest_in(&self.boxes())
    }

    /// [`Self::smallest_patch`] from the patches' [`Self::boxes`].
    fn smallest_in(&self, boxes: &[(DVec3, DVec3)]) -> f64 {
        boxes
            .iter()
            .zip(&self.patches)
            .filter(|(_, (_, p))| !matches!(p, ExactPatch::Plane { .. }))
            .map(|((lo, hi), _)| (*hi - *lo).length())
            .filter(|d| *d > 0.0)
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.min(d))))
            .unwrap_or_else(|| size_of(boxes))
    }

    /// Each patch's box of its affine control points (a plane's: its
    /// origin), the patches in parallel.
    fn boxes(&self) -> Vec<(DVec3, DVec3)> {
        self.patches
            .par_iter()
            .map(|(_, patch)| {
                let mut b = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
                each_point(patch, &mut |p| b = (b.0.min(p), b.1.max(p)));
                b
            })
            .collect()
    }

    /// A size for relative tolerances: the diagonal of the control points' box.
    pub fn size(&self) -> f64 {
        size_of(&self.boxes())
    }

    /// Samples every seam at `samples + 1` parameters, the seams in
    /// parallel (each seam's result depends on that seam alone, so the
    /// report is the same on any number of threads). The S-patch sides'
    /// basis terms are tabulated once per shape and side ([`SideTables`]):
    /// the jets are those of [`RationalSPatch::side_jets`], bit for bit.
    pub fn check(&self, samples: usize) -> Vec<SeamCheck> {
        let samples = samples.max(1);
        let ts: Vec<f64> = (0..=samples).map(|j| j as f64 / samples as f64).collect();
        let reversed: Vec<f64> = ts.iter().map(|t| 1.0 - t).collect();
        let tables = SideTables::new(self, &ts, &reversed);
        self.seams
            .par_iter()
            .enumerate()
            .map(|(index, seam)| {
                let [ia, ib] = self.ends[index];
                let jets = |end: &SeamEnd, i: usize, backwards: bool| {
                    let at = if backwards { &reversed } else { &ts };
                    match curved_end(&self.patches[i].1, end).expect("validated") {
                        Curved::S(p, s) => tables
                            .get(i, s, backwards)
                            .and_then(|terms| p.side_jets_from(terms))
                            .unwrap_or_else(|| p.side_jets(s, at)),
                        curved => curved.jets(at),
                    }
                };
                let plane = match &self.patches[ib].1 {
                    ExactPatch::Plane { origin, normal } => Some((*origin, normal.normalize())),
                    _ => None,
                };
                let jets_a = jets(&seam.a, ia, false);
                let jets_b = plane.is_none().then(|| jets(&seam.b, ib, seam.reversed));
                let mut c = SeamCheck {
                    index,
                    claimed: seam.continuity,
                    max_gap: 0.0,
                    max_angle: 0.0,
                    consistent: true,
                };
                // The widest angle between the two normals' lines as its
                // sine and the cosine's size, so that one atan2 measures it.
                let mut widest = (0.0, 1.0);
                let mut finite = true;
                for (j, ja) in jets_a.iter().enumerate() {
                    let (gap, nb) = match (&plane, &jets_b) {
                        (Some((o, n)), _) => ((ja.point - *o).dot(*n).abs(), *n),
                        (None, Some(jb)) => ((ja.point - jb[j].point).length(), jb[j].normal()),
                        (None, None) => unreachable!(),
                    };
                    let na = ja.normal();
                    let (sine, cosine) = (na.cross(nb).length(), na.dot(nb));
                    if sine * widest.1 > widest.0 * cosine.abs() {
                        widest = (sine, cosine.abs());
                    }
                    c.max_gap = c.max_gap.max(gap);
                    c.consistent &= cosine > 0.0;
                    finite &= gap.is_finite() && sine.is_finite() && cosine.is_finite();
                }
                c.max_angle = widest.0.atan2(widest.1);
                if !finite {
                    c.max_gap = f64::INFINITY;
                    c.max_angle = f64::INFINITY;
                    c.consistent = false;
                }
                c
            })
            .collect()
    }
}

/// The basis terms along the S-patch sides that seams name, at the check's
/// parameters (forwards, or backwards for a reversed end `b`), one table
/// per shape of patch (depth and domain), side and direction, for shapes
/// that two patches or more share: a solid's S-patches of one side count
/// share their domain, so their thousands of seams need a few dozen tables.
struct SideTables {
    /// The shape of each patch (shared S-patch shapes only).
    shape_of: Vec<Option<usize>>,
    /// By (shape, side, backwards).
    tables: HashMap<(usize, usize, bool), SideTerms>,
}

impl SideTables {
    fn new(model: &ExactModel, ts: &[f64], reversed: &[f64]) -> Self {
        let shape_of = shared_shapes(model);
        let mut tables = HashMap::default();
        for (seam, ends) in model.seams.iter().zip(&model.ends) {
            let ends = [(&seam.a, false, ends[0]), (&seam.b, seam.reversed, ends[1])];
            for (end, backwards, i) in ends {
                let Some(side) = end.side else {
                    continue;
                };
                if let (Some(shape), ExactPatch::SPatch(p)) = (shape_of[i], &model.patches[i].1) {
                    let at = if backwards { reversed } else { ts };
                    tables
                        .entry((shape, side - 1, backwards))
                        .or_insert_with(|| p.side_terms(side - 1, at));
                }
            }
        }
        SideTables { shape_of, tables }
    }

    fn get(&self, patch: usize, side: usize, backwards: bool) -> Option<&SideTerms> {
        let shape = self.shape_of[patch]?;
        self.tables.get(&(shape, side, backwards))
    }
}

/// For each patch, the shape (depth and domain corners, numbered) of an
/// S-patch whose shape another S-patch shares; `None` for the rest.
fn shared_shapes(model: &ExactModel) -> Vec<Option<usize>> {
    let key = |p: &ExactPatch| match p {
        ExactPatch::SPatch(p) => Some((
            p.depth(),
            p.domain()
                .corners()
                .iter()
                .map(|c| [c.x.to_bits(), c.y.to_bits()])
                .collect::<Vec<_>>(),
        )),
        _ => None,
    };
    let mut shapes: HashMap<_, (usize, usize)> = HashMap::default();
    let keys: Vec<_> = model.patches.iter().map(|(_, p)| key(p)).collect();
    for k in keys.iter().flatten() {
        let next = shapes.len();
        shapes.entry(k.clone()).or_insert((next, 0)).1 += 1;
    }
    keys.iter()
        .map(|k| {
            let (shape, count) = shapes[k.as_ref()?];
            (count >= 2).then_some(shape)
        })
        .collect()
}

/// The largest absolute coordinate in `boxes` ([`ExactModel::extent`]).
fn extent_of(boxes: &[(DVec3, DVec3)]) -> f64 {
    boxes
        .iter()
        .map(|(lo, hi)| lo.abs().max(hi.abs()).max_element())
        .fold(0.0, f64::max)
}

/// The diagonal of the union of `boxes` ([`ExactModel::size`]).
fn size_of(boxes: &[(DVec3, DVec3)]) -> f64 {
    let (lo, hi) = boxes.iter().fold(
        (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN)),
        |(lo, hi), b| (lo.min(b.0), hi.max(b.1)),
    );
    if lo.x > hi.x {
        1.0
    } else {
        (hi - lo).length().max(f64::MIN_POSITIVE)
    }
}

/// Calls `f` for every affine control point of `patch` (a plane's origin).
fn each_point(patch: &ExactPatch, f: &mut dyn FnMut(DVec3)) {
    match patch {
        ExactPatch::SPatch(s) => (0..s.control().len()).for_each(|r| f(s.point_weight(r).0)),
        ExactPatch::Rect(r) => r
            .control()
            .iter()
            .flatten()
            .for_each(|h| f(h.truncate() / h.w)),
        ExactPatch::Plane { origin, .. } => f(*origin),
    }
}

/// The curve that `end` names on `patch`, or what is wrong with it.
fn curved_end<'m>(patch: &'m ExactPatch, end: &SeamEnd) -> Result<Curved<'m>, String> {
    match (patch, end.side, end.boundary.as_deref()) {
        (ExactPatch::SPatch(p), Some(s), None) if s >= 1 && s <= p.sides() => {
            Ok(Curved::S(p, s - 1))
        }
        (ExactPatch::SPatch(p), side, _) => Err(format!(
            "S-patch {:?} needs a side from 1 to {}, got {side:?}",
            end.patch,
            p.sides()
        )),
        (ExactPatch::Rect(p), None, Some(b)) => {
            let b = match b {
                "u0" => Boundary::U0,
                "u1" => Boundary::U1,
                "v0" => Boundary::V0,
                "v1" => Boundary::V1,
                other => return Err(format!("unknown boundary {other:?} (u0, u1, v0 or v1)")),
            };
            Ok(Curved::R(p, b))
        }
        (ExactPatch::Rect(_), ..) => Err(format!(
            "patch {:?} needs a boundary u0, u1, v0 or v1",
            end.patch
        )),
        (ExactPatch::Plane { .. }, ..) => Err(format!(
            "{:?} is a plane: it can only be seam end b",
            end.patch
        )),
    }
}

fn finite3(p: [f64; 3]) -> bool {
    p.iter().all(|v| v.is_finite())
}

/// The patch `g` describes, or what is wrong with it.
fn exact_patch(g: &PatchGeometry) -> Result<ExactPatch, String> {
    match g {
        PatchGeometry::Spatch {
            sides,
            depth,
            domain,
            control_points,
        } => spatch(*sides, *depth, domain, control_points),
        PatchGeometry::RationalBezierRect {
            degree,
            control_points,
        } => rect(*degree, control_points),
        PatchGeometry::Plane { origin, normal, .. } => plane(*origin, *normal),
    }
}

/// Why a control point's weight is refused, if it is: a corner is a point
/// of the surface and its weight the denominator there, so it must be
/// positive; elsewhere a weight may be negative (sharp edges give such
/// interior points) but not 0, which would leave the affine point
/// meaningless.
fn weight_refusal(weight: f64, corner: bool) -> Option<&'static str> {
    if corner && weight <= 0.0 {
        Some("a corner's weight must be positive")
    } else if weight == 0.0 {
        Some("weights must not be 0")
    } else {
        None
    }
}

/// An `spatch` record as a patch: counts, indices, weights checked.
fn spatch(
    sides: usize,
    depth: usize,
    domain: &[[f64; 2]],
    control_points: &[IndexedPoint],
) -> Result<ExactPatch, String> {
    if !(3..=4096).contains(&sides) || !(1..=32).contains(&depth) {
        return Err(format!("unsupported S-patch: {sides} sides, depth {depth}"));
    }
    if domain.len() != sides {
        return Err(format!(
            "domain has {} corners for {sides} sides",
            domain.len()
        ));
    }
    let domain =
        DomainPolygon::from_corners(domain.iter().map(|c| DVec2::from_array(*c)).collect())
            .map_err(|e| e.to_string())?;
    // Checked before the index set is built, whose size is then
    // bounded by the indices the file itself lists.
    let expected = MultiIndexSet::count(sides, depth);
    if expected != Some(control_points.len()) {
        return Err(format!(
            "{} control points, a {sides}-sided depth-{depth} S-patch has {}",
            control_points.len(),
            expected.map_or("more than 2^64".into(), |n| n.to_string())
        ));
    }
    let not_an_index = |cp: &IndexedPoint| {
        format!(
            "control point index {:?} is not {sides} parts summing to {depth}",
            cp.index
        )
    };
    if let Some(cp) = control_points.iter().find(|cp| cp.index.len() != sides) {
        return Err(not_an_index(cp));
    }
    let set = MultiIndexSet::new(sides, depth);
    let mut control = vec![None; set.len()];
    for cp in control_points {
        let index: Option<Vec<u8>> = cp.index.iter().map(|&e| u8::try_from(e).ok()).collect();
        let r = index
            .and_then(|i| set.rank(&i))
            .ok_or_else(|| not_an_index(cp))?;
        if !finite3(cp.point) || !cp.weight.is_finite() {
            return Err(format!("control point {:?} is not finite", cp.index));
        }
        let corner = cp.index.iter().any(|&e| e as usize == depth);
        if let Some(why) = weight_refusal(cp.weight, corner) {
            return Err(format!(
                "control point {:?} has weight {}: {why}",
                cp.index, cp.weight
            ));
        }
        if control[r]
            .replace(homogeneous(DVec3::from_array(cp.point), cp.weight))
            .is_some()
        {
            return Err(format!("control point {:?} is listed twice", cp.index));
        }
    }
    let control: Vec<DVec4> = control.into_iter().map(|c| c.expect("counted")).collect();
    RationalSPatch::new(domain, depth, control)
        .map(|p| ExactPatch::SPatch(Box::new(p)))
        .map_err(|e| e.to_string())
}

/// A `rational_bezier_rect` record as a patch: shape and weights checked.
fn rect(degree: [usize; 2], control_points: &[Vec<WeightedPoint>]) -> Result<ExactPatch, String> {
    // `len - 1 == degree`, not `len == degree + 1`: a degree of
    // usize::MAX must not overflow.
    let fits = |len: usize, degree: usize| len.checked_sub(1) == Some(degree);
    if !fits(control_points.len(), degree[0])
        || control_points.iter().any(|c| !fits(c.len(), degree[1]))
    {
        return Err(format!(
            "control points are not {} x {} for degree {degree:?}",
            degree[0] as u128 + 1,
            degree[1] as u128 + 1
        ));
    }
    if control_points
        .iter()
        .flatten()
        .any(|p| !finite3(p.point) || !p.weight.is_finite())
    {
        return Err("a control point is not finite".into());
    }
    let (nu, nv) = (degree[0], degree[1]);
    for (i, column) in control_points.iter().enumerate() {
        for (j, p) in column.iter().enumerate() {
            let corner = (i == 0 || i == nu) && (j == 0 || j == nv);
            if let Some(why) = weight_refusal(p.weight, corner) {
                return Err(format!(
                    "control point [{i}][{j}] has weight {}: {why}",
                    p.weight
                ));
            }
        }
    }
    let control = control_points
        .iter()
        .map(|c| {
            c.iter()
                .map(|p| homogeneous(DVec3::from_array(p.point), p.weight))
                .collect()
        })
        .collect();
    RationalTensorPatch::new(control)
        .map(ExactPatch::Rect)
        .map_err(|e| e.to_string())
}

/// A `plane` record: finite, with a non-zero normal (made unit).
fn plane(origin: [f64; 3], normal: [f64; 3]) -> Result<ExactPatch, String> {
    let n = DVec3::from_array(normal);
    if !finite3(origin) || !finite3(normal) || n.length() < 1e-300 {
        return Err("plane origin and normal must be finite, the normal non-zero".into());
    }
    Ok(ExactPatch::Plane {
        origin: DVec3::from_array(origin),
        normal: n.normalize(),
    })
}

impl ExactPatch {
    /// The curved surface, if any.
    pub fn surface(&self) -> Option<&dyn Surface> {
        match self {
            ExactPatch::SPatch(p) => Some(p.as_ref()),
            ExactPatch::Rect(p) => Some(p),
            ExactPatch::Plane { .. } => None,
        }
    }
}
