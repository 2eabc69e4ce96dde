//! A polyhedral vertex to be blended: its edges, faces, radii and setbacks.
//!
//! Edges are listed counter-clockwise seen from outside the solid; face `k`
//! lies between edge `k` and edge `k+1` (cyclically). Face `k`'s interior at
//! the vertex is swept by turning `t_k` counter-clockwise about the face's
//! outward normal until it reaches `t_{k+1}`; the turn is the face's corner
//! angle, which may be reflex (more than 180 degrees) at convex-concave
//! vertices.

use glam::DVec3;
use setback_spatch::AxisRotation;
use std::f64::consts::{PI, TAU};

/// How many S-patch sides a face gets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FaceSides {
    /// One side if the one-sided spring curve stays inside the face, else two.
    #[default]
    Auto,
    /// One side: a spring curve from one edge blend to the next (paper section 5).
    One,
    /// Two straight sides along the contact lines, meeting at their
    /// intersection (paper section 6, the 7-sided case).
    Two,
}

/// One edge at the vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSpec {
    /// Unit direction from the vertex along the edge.
    pub direction: DVec3,
    /// Radius of the circular edge blend (> 0).
    pub radius: f64,
    /// Setback: distance from the vertex along the edge where the edge blend ends.
    pub setback: f64,
    /// Paper's mu: the edge blend's second row sits at `mu` of the run (default 1/3).
    pub mu: f64,
    /// Length of edge blend drawn beyond the setback.
    pub run: f64,
}

/// One face at the vertex, between edge `k` and edge `k+1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceSpec {
    /// Unit outward normal.
    pub normal: DVec3,
    /// Side choice for this face.
    pub sides: FaceSides,
}

/// A vertex with everything the blend needs.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexConfig {
    /// The vertex.
    pub vertex: DVec3,
    /// Edges, counter-clockwise seen from outside.
    pub edges: Vec<EdgeSpec>,
    /// Faces; `faces[k]` lies between `edges[k]` and `edges[k+1]`.
    pub faces: Vec<FaceSpec>,
    /// Paper's lambda (eq. 34): the free control points sit at
    /// `vertex + fullness * nbar` (a length; 0 puts them at the vertex).
    pub fullness: f64,
    /// Scale the cross-boundary tangents with the domain so that many-sided
    /// patches do not fold (see [`crate::vertex`]); `false` uses mu as given.
    pub scale_mu: bool,
}

/// A configuration up to a translation ([`VertexConfig::translation_key`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TranslationKey(Vec<u64>);

/// The smallest power of two at or above `x >= 0` (0 for 0, the least
/// normal number below it; `x` itself if that is not finite or the power
/// would not be).
fn power_of_two_at_or_above(x: f64) -> f64 {
    const FRACTION: u64 = (1 << 52) - 1;
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    if x < f64::MIN_POSITIVE {
        return f64::MIN_POSITIVE;
    }
    let bits = x.to_bits();
    let exponent = bits >> 52;
    match (bits & FRACTION, exponent) {
        (0, _) => x,
        (_, e) if e + 1 >= 0x7ff => x,
        (_, e) => f64::from_bits((e + 1) << 52),
    }
}

/// What is wrong with a vertex configuration.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// Fewer than three edges.
    #[error("a vertex needs at least 3 edges, got {0}")]
    TooFewEdges(usize),
    /// More edges than [`MAX_EDGES`]: the S-patch's size and cost grow with
    /// the fourth power of the edge count.
    #[error("a vertex with {0} edges is too many to blend (at most {MAX_EDGES})")]
    TooManyEdges(usize),
    /// Faces and edges do not pair up.
    #[error("{edges} edges need {edges} faces, got {faces}")]
    FaceCount {
        /// Edges.
        edges: usize,
        /// Faces.
        faces: usize,
    },
    /// A NaN or infinite number.
    #[error("{what} is not a finite number")]
    NotFinite {
        /// Which value.
        what: String,
    },
    /// A coordinate or length outside [`MIN_LENGTH`, `MAX_LENGTH`], where
    /// the construction's products (fourth powers of lengths in the
    /// regularity check) overflow or underflow.
    #[error("{}{what} is {value:e}: lengths and coordinates from {MIN_LENGTH:e} to {MAX_LENGTH:e} are supported", edge.map_or(String::new(), |k| format!("edge {k} ")))]
    OutOfRange {
        /// The edge whose value it is, if any.
        edge: Option<usize>,
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A zero direction or normal.
    #[error("{what} has zero length")]
    ZeroVector {
        /// Which vector.
        what: String,
    },
    /// Two edges in the same direction.
    #[error("edges {a} and {b} are parallel")]
    ParallelEdges {
        /// First edge.
        a: usize,
        /// Second edge.
        b: usize,
    },
    /// A face normal that is not perpendicular to its two edges.
    #[error("face {face} is not planar: its normal is off its edge {edge} by {angle:.3e} rad")]
    NotPlanar {
        /// The face.
        face: usize,
        /// The edge.
        edge: usize,
        /// Angle between normal and edge, minus 90 degrees.
        angle: f64,
    },
    /// Neighbouring faces in one plane: the edge between them is no edge.
    #[error("edge {edge} is flat: faces {before} and {after} are coplanar (dihedral angle {angle_deg:.6} degrees)")]
    CoplanarFaces {
        /// The edge.
        edge: usize,
        /// Face before it.
        before: usize,
        /// Face after it.
        after: usize,
        /// The dihedral angle.
        angle_deg: f64,
    },
    /// A non-positive radius.
    #[error("edge {edge}: radius {radius} must be positive")]
    BadRadius {
        /// The edge.
        edge: usize,
        /// The radius.
        radius: f64,
    },
    /// A setback too small for the spring curve to clear the contact-line intersection.
    #[error("edge {edge}: setback {setback} is too small; it must exceed {minimum:.6} (where the contact lines of face {face} cross)")]
    SetbackTooSmall {
        /// The edge.
        edge: usize,
        /// The face whose contact lines cross there.
        face: usize,
        /// Given.
        setback: f64,
        /// The least setback that works.
        minimum: f64,
    },
    /// Other parameters out of range.
    #[error("edge {edge}: {what}")]
    BadParameter {
        /// The edge.
        edge: usize,
        /// What is wrong.
        what: String,
    },
    /// A dihedral angle too sharp for a circular blend with positive weights.
    #[error("edge {edge}: the faces meet at {angle_deg:.3} degrees, too sharp to blend (the least is {minimum_deg} degrees)")]
    TooSharp {
        /// The edge.
        edge: usize,
        /// Angle between the faces, inside the blend.
        angle_deg: f64,
        /// The least supported.
        minimum_deg: f64,
    },
}

/// The most edges a vertex may have: its S-patch has up to three sides per
/// edge and `C(m + 2, 3)` control points for `m` sides (64 edges: 128 to 192
/// sides); a vertex with more is refused before anything is allocated
/// (`too_many_edges_are_refused_before_building` in `tests/fuzz_specs.rs`).
pub const MAX_EDGES: usize = 64;

/// The least radius, setback and run of an edge (as for solids, whose
/// size must be at least `1e-50`).
pub const MIN_LENGTH: f64 = 1e-50;
/// The largest coordinate of the vertex and the largest radius, setback,
/// run and fullness (as for solids, whose coordinates must be at most
/// `1e50`). Beyond, the construction overflows: a vertex at 1.8e308 failed
/// with "S-patch construction failed", radii of 1e100 or 1e-100 "would fold".
pub const MAX_LENGTH: f64 = 1e50;

/// The least mu a user may give (specs, options, parameter files). The
/// S-patch copies the edge blend's cross-boundary tangent, `mu * setback`
/// long; below this the tangent is so short against the coordinates that
/// rounding shows in the seam normals (about `1e-14 / mu` radians: at
/// `mu = 1e-6`, 7e-9, above the `1e-9` that `setback check` allows).
pub const MIN_MU: f64 = 1e-3;

/// The least bend of an edge (the angle between its faces' normals, in
/// radians) that is blended; flatter edges are refused as coplanar faces.
/// The edge blend's section is then an arc of `radius * bend`, an S-patch
/// side that short, and the C1 rule extrapolating from it loses about
/// `1.2e-14 / bend` rad in the seam normals (a unit block, radius 0.05:
/// 1.2e-10 at this limit, 7e-9 at 1.7e-6; below 1e-6 the patch folds).
pub const MIN_BEND: f64 = 1e-4;

/// The least opening angle between the faces at an edge, inside the blend.
pub const MIN_OPENING_DEG: f64 = 10.0;

/// Derived geometry of one edge: the rolling ball's cross-section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeFrame {
    /// Unit direction along the edge.
    pub t: DVec3,
    /// Unit vector perpendicular to `t` into face `k` (after the edge).
    pub q_after: DVec3,
    /// Unit vector perpendicular to `t` into face `k-1` (before the edge).
    pub q_before: DVec3,
    /// Angle between the two `q`s, in (0, pi): where the ball sits.
    pub alpha: f64,
    /// Contact distance `r / tan(alpha/2)` from the edge to each contact line.
    pub contact: f64,
    /// Whether the solid's interior angle at the edge is below 180 degrees.
    pub convex: bool,
}

/// Derived geometry of one face at the vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceFrame {
    /// Corner angle at the vertex in (0, 2 pi); exactly pi for a flat
    /// corner (its two edges run on in one line through the vertex).
    pub angle: f64,
    /// Where the contact lines of its two edges cross; `None` for a flat
    /// corner, whose contact lines are parallel.
    pub crossing: Option<DVec3>,
    /// Distance along edge `k` (before the face) to the foot of the
    /// crossing (0 for a flat corner: no crossing to clear).
    pub along_before: f64,
    /// Distance along edge `k+1` (after the face) to the foot of the crossing.
    pub along_after: f64,
}

impl FaceFrame {
    /// Whether the corner is flat: its edges run on in one line.
    pub fn is_flat(&self) -> bool {
        self.crossing.is_none()
    }
}

impl VertexConfig {
    /// A vertex from edge directions and face normals with one radius,
    /// setback and mu for all edges (run = setback).
    pub fn uniform(
        vertex: DVec3,
        directions: &[DVec3],
        normals: &[DVec3],
        radius: f64,
        setback: f64,
        mu: f64,
    ) -> Self {
        VertexConfig {
            vertex,
            edges: directions
                .iter()
                .map(|&d| EdgeSpec {
                    direction: d.normalize_or_zero(),
                    radius,
                    setback,
                    mu,
                    run: setback,
                })
                .collect(),
            faces: normals
                .iter()
                .map(|&n| FaceSpec {
                    normal: n.normalize_or_zero(),
                    sides: FaceSides::Auto,
                })
                .collect(),
            fullness: 0.0,
            scale_mu: true,
        }
    }

    /// Face normals for faces that are not reflex: `t_k x t_{k+1}` normalised.
    /// A face listed in `reflex` gets the opposite normal.
    pub fn normals_from_directions(directions: &[DVec3], reflex: &[usize]) -> Vec<DVec3> {
        let n = directions.len();
        (0..n)
            .map(|k| {
                let c = directions[k]
                    .cross(directions[(k + 1) % n])
                    .normalize_or_zero();
                if reflex.contains(&k) {
                    -c
                } else {
                    c
                }
            })
            .collect()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// A size for relative tolerances: the largest setback + run + radius,
    /// or a thousandth of [`Self::coordinate_scale`] if that is larger.
    pub fn size(&self) -> f64 {
        self.edges
            .iter()
            .map(|e| e.setback + e.run + e.radius)
            .fold(0.0, f64::max)
            .max(self.coordinate_scale() * 1e-3)
    }

    /// The power of two at or above the vertex's largest coordinate (0 at
    /// the origin): what the rounding of the blend's points grows with (a
    /// coordinate's rounding unit is the same up to the next power of two).
    /// It is all the construction reads of where the vertex is, besides
    /// adding it to points: configurations with one [`Self::translation_key`]
    /// get blends that are translations of each other. Test:
    /// `coordinate_scale_is_the_power_of_two_at_or_above`.
    pub fn coordinate_scale(&self) -> f64 {
        power_of_two_at_or_above(self.vertex.abs().max_element())
    }

    /// Everything of the configuration but where its vertex is, bit for
    /// bit (a zero's sign aside), with its [`Self::coordinate_scale`]: two
    /// configurations with the same key differ by a translation alone, and
    /// the blend of one, moved ([`crate::SetbackVertexBlend::moved_to`]),
    /// is the other's.
    pub fn translation_key(&self) -> TranslationKey {
        TranslationKey(self.key_bits(AxisRotation::IDENTITY).collect())
    }

    /// The [`Self::translation_key`] of this configuration turned by the
    /// axis rotation that makes it least, and that rotation (the first of
    /// [`AxisRotation::all`] if several do): configurations alike up to a
    /// translation and an axis rotation get one key, as the vertices of a
    /// Menger sponge or a grid of boxes do, and each turns into the key's
    /// by its rotation. Test: `congruent_configurations_share_a_key`.
    pub fn congruence(&self) -> (TranslationKey, AxisRotation) {
        // The head is the same under every rotation: the edges decide, each
        // rotation's compared lazily against the least so far.
        let identity = AxisRotation::IDENTITY;
        let mut least = (identity, self.edge_bits(identity).collect::<Vec<u64>>());
        for rotation in AxisRotation::all().skip(1) {
            if self.edge_bits(rotation).lt(least.1.iter().copied()) {
                least = (rotation, self.edge_bits(rotation).collect());
            }
        }
        let key = self.head_bits().into_iter().chain(least.1).collect();
        (TranslationKey(key), least.0)
    }

    /// Whether this configuration turned by `rotation` is `other` up to a
    /// translation (the same [`Self::translation_key`]).
    pub fn turns_into(&self, rotation: AxisRotation, other: &VertexConfig) -> bool {
        let identity = AxisRotation::IDENTITY;
        self.key_bits(rotation).eq(other.key_bits(identity))
    }

    /// The configuration turned by `rotation` about the origin: its vertex,
    /// edge directions and face normals (exactly: a signed permutation).
    pub fn rotated(&self, rotation: AxisRotation) -> Self {
        let mut turned = self.clone();
        turned.vertex = rotation.apply(self.vertex);
        for e in &mut turned.edges {
            e.direction = rotation.apply(e.direction);
        }
        for f in &mut turned.faces {
            f.normal = rotation.apply(f.normal);
        }
        turned
    }

    /// The key's numbers for the configuration turned by `rotation`; a
    /// zero's sign dropped (a rotation negates coordinates, zeros too).
    fn key_bits(&self, rotation: AxisRotation) -> impl Iterator<Item = u64> + '_ {
        self.head_bits().into_iter().chain(self.edge_bits(rotation))
    }

    /// The key's numbers that no rotation changes.
    fn head_bits(&self) -> [u64; 4] {
        [
            self.edges.len() as u64,
            self.coordinate_scale().to_bits(),
            self.fullness.to_bits(),
            u64::from(self.scale_mu),
        ]
    }

    /// The key's numbers of each edge and the face after it, turned.
    fn edge_bits(&self, rotation: AxisRotation) -> impl Iterator<Item = u64> + '_ {
        let vector = move |v: DVec3| rotation.apply(v).to_array().map(|x| (x + 0.0).to_bits());
        self.edges.iter().zip(&self.faces).flat_map(move |(e, f)| {
            let [dx, dy, dz] = vector(e.direction);
            let [nx, ny, nz] = vector(f.normal);
            let [r, d, mu, run] = [e.radius, e.setback, e.mu, e.run].map(f64::to_bits);
            [dx, dy, dz, r, d, mu, run, nx, ny, nz, f.sides as u64]
        })
    }

    /// Checks everything and returns the derived edge and face frames.
    pub fn validate(&self) -> Result<(Vec<EdgeFrame>, Vec<FaceFrame>), ConfigError> {
        let (edges, faces) = self.frames()?;
        for (k, (e, minimum)) in self.edges.iter().zip(minimum_setbacks(&faces)).enumerate() {
            if e.setback <= minimum.0 * (1.0 + 1e-9) {
                return Err(ConfigError::SetbackTooSmall {
                    edge: k,
                    face: minimum.1,
                    setback: e.setback,
                    minimum: minimum.0,
                });
            }
        }
        Ok((edges, faces))
    }

    /// The least setback per edge: where the contact lines of its faces cross.
    pub fn minimum_setbacks(&self) -> Result<Vec<f64>, ConfigError> {
        let (_, faces) = self.frames()?;
        Ok(minimum_setbacks(&faces).into_iter().map(|m| m.0).collect())
    }

    /// Sets every setback (and run) to `factor` times the largest radius and
    /// least feasible setback of the vertex: one setback for the whole
    /// vertex, with room to spare. (Setbacks that differ between
    /// neighbouring edges make many-sided S-patches fold; see
    /// [`crate::vertex::setback_spread_limit`].)
    pub fn with_setback_factor(mut self, factor: f64) -> Result<Self, ConfigError> {
        let minimum = self.minimum_setbacks()?;
        let d = factor
            * self
                .edges
                .iter()
                .zip(&minimum)
                .map(|(e, &m)| m.max(e.radius))
                .fold(0.0, f64::max);
        for e in &mut self.edges {
            e.setback = d;
            e.run = d;
        }
        Ok(self)
    }

    /// The derived frames, with every check but the setbacks'.
    pub fn frames(&self) -> Result<(Vec<EdgeFrame>, Vec<FaceFrame>), ConfigError> {
        self.check_values()?;
        let t: Vec<DVec3> = self.edges.iter().map(|e| e.direction.normalize()).collect();
        let n: Vec<DVec3> = self.faces.iter().map(|f| f.normal.normalize()).collect();
        check_directions(&t, &n)?;
        let edges = self.edge_frames(&t, &n)?;
        let faces = self.face_frames(&t, &n, &edges);
        Ok((edges, faces))
    }

    /// The counts, and every number finite, in its range and non-zero
    /// where it must be.
    fn check_values(&self) -> Result<(), ConfigError> {
        let me = self.edges.len();
        if me < 3 {
            return Err(ConfigError::TooFewEdges(me));
        }
        if me > MAX_EDGES {
            return Err(ConfigError::TooManyEdges(me));
        }
        if self.faces.len() != me {
            return Err(ConfigError::FaceCount {
                edges: me,
                faces: self.faces.len(),
            });
        }
        finite(|| "vertex".into(), self.vertex.to_array())?;
        finite(|| "fullness".into(), [self.fullness])?;
        for (k, e) in self.edges.iter().enumerate() {
            finite(|| format!("edge {k} direction"), e.direction.to_array())?;
            finite(
                || format!("edge {k} radius/setback/mu/run"),
                [e.radius, e.setback, e.mu, e.run],
            )?;
            if e.direction.length() < 1e-12 {
                return Err(ConfigError::ZeroVector {
                    what: format!("edge {k} direction"),
                });
            }
            if e.radius <= 0.0 {
                return Err(ConfigError::BadRadius {
                    edge: k,
                    radius: e.radius,
                });
            }
            if !(e.mu > 0.0 && e.mu < 1.0) {
                return Err(ConfigError::BadParameter {
                    edge: k,
                    what: format!("mu {} must be in (0, 1)", e.mu),
                });
            }
            if e.run <= 0.0 {
                return Err(ConfigError::BadParameter {
                    edge: k,
                    what: format!("run {} must be positive", e.run),
                });
            }
            // (A setback of 0 or less is too small: `validate` says so.)
            for (name, v) in [("radius", e.radius), ("setback", e.setback), ("run", e.run)] {
                if v > 0.0 && !(MIN_LENGTH..=MAX_LENGTH).contains(&v) {
                    return Err(ConfigError::OutOfRange {
                        edge: Some(k),
                        what: name,
                        value: v,
                    });
                }
            }
        }
        for (what, v) in [
            ("the vertex", self.vertex.abs().max_element()),
            ("fullness", self.fullness.abs()),
        ] {
            if v > MAX_LENGTH {
                return Err(ConfigError::OutOfRange {
                    edge: None,
                    what,
                    value: v,
                });
            }
        }
        for (k, f) in self.faces.iter().enumerate() {
            finite(|| format!("face {k} normal"), f.normal.to_array())?;
            if f.normal.length() < 1e-12 {
                return Err(ConfigError::ZeroVector {
                    what: format!("face {k} normal"),
                });
            }
        }
        Ok(())
    }

    /// Each edge's frame (unit directions `t`, face normals `n`); refuses
    /// coplanar faces and too sharp an opening.
    fn edge_frames(&self, t: &[DVec3], n: &[DVec3]) -> Result<Vec<EdgeFrame>, ConfigError> {
        let me = t.len();
        let mut edges = Vec::with_capacity(me);
        for k in 0..me {
            let before = (k + me - 1) % me;
            let q_after = n[k].cross(t[k]).normalize();
            let q_before = t[k].cross(n[before]).normalize();
            let alpha = q_after.dot(q_before).clamp(-1.0, 1.0).acos();
            let opening_deg = alpha.to_degrees();
            let bend = PI - alpha;
            if bend.abs() < MIN_BEND || n[k].cross(n[before]).length() < MIN_BEND {
                return Err(ConfigError::CoplanarFaces {
                    edge: k,
                    before,
                    after: k,
                    angle_deg: 180.0 - bend.to_degrees(),
                });
            }
            if opening_deg < MIN_OPENING_DEG {
                return Err(ConfigError::TooSharp {
                    edge: k,
                    angle_deg: opening_deg,
                    minimum_deg: MIN_OPENING_DEG,
                });
            }
            let r = self.edges[k].radius;
            edges.push(EdgeFrame {
                t: t[k],
                q_after,
                q_before,
                alpha,
                contact: r / (alpha / 2.0).tan(),
                convex: q_after.dot(n[before]) < 0.0,
            });
        }
        Ok(edges)
    }

    /// Each face's frame: its angle at the vertex and where its two contact
    /// lines cross (none for a flat corner).
    fn face_frames(&self, t: &[DVec3], n: &[DVec3], edges: &[EdgeFrame]) -> Vec<FaceFrame> {
        let me = t.len();
        let mut faces = Vec::with_capacity(me);
        for k in 0..me {
            let next = (k + 1) % me;
            let (ta, tb) = (t[k], t[next]);
            if ta.cross(tb).length() < 1e-9 {
                // Antiparallel (parallel ones were refused): a flat corner.
                faces.push(FaceFrame {
                    angle: PI,
                    crossing: None,
                    along_before: 0.0,
                    along_after: 0.0,
                });
                continue;
            }
            let mut angle = ta.cross(tb).dot(n[k]).atan2(ta.dot(tb));
            if angle <= 0.0 {
                angle += TAU;
            }
            // Contact line of edge k in face k: V + s ta + c_k qa; of edge k+1: V + u tb + c_{k+1} qb.
            let (qa, ca) = (edges[k].q_after, edges[k].contact);
            let (qb, cb) = (edges[next].q_before, edges[next].contact);
            // Solve s ta - u tb = cb qb - ca qa in the face plane (2x2 by least squares).
            let rhs = qb * cb - qa * ca;
            let (a11, a12, a22) = (ta.dot(ta), -ta.dot(tb), tb.dot(tb));
            let (b1, b2) = (ta.dot(rhs), -tb.dot(rhs));
            let det = a11 * a22 - a12 * a12;
            let s = (b1 * a22 - a12 * b2) / det;
            let u = (a11 * b2 - a12 * b1) / det;
            faces.push(FaceFrame {
                angle,
                crossing: Some(self.vertex + ta * s + qa * ca),
                along_before: s,
                along_after: u,
            });
        }
        faces
    }
}

/// No two edges parallel (antiparallel is fine), every face through its
/// two edges.
fn check_directions(t: &[DVec3], n: &[DVec3]) -> Result<(), ConfigError> {
    let me = t.len();
    for a in 0..me {
        for b in a + 1..me {
            // Opposite edges are fine: the three-beam corner has three
            // pairs, and an edge running straight on through the vertex
            // (a step meeting a wall) leaves a face with a flat corner.
            if t[a].cross(t[b]).length() < 1e-9 && t[a].dot(t[b]) > 0.0 {
                return Err(ConfigError::ParallelEdges { a, b });
            }
        }
    }
    for k in 0..me {
        for (edge, dir) in [(k, t[k]), ((k + 1) % me, t[(k + 1) % me])] {
            let off = n[k].dot(dir).asin().abs();
            if off > 1e-9 {
                return Err(ConfigError::NotPlanar {
                    face: k,
                    edge,
                    angle: off,
                });
            }
        }
    }
    Ok(())
}

/// `(minimum, face)` per edge: the farther contact-line crossing of its two faces.
fn minimum_setbacks(faces: &[FaceFrame]) -> Vec<(f64, usize)> {
    let me = faces.len();
    (0..me)
        .map(|k| {
            let before = (k + me - 1) % me;
            let a = (faces[before].along_after.max(0.0), before);
            let b = (faces[k].along_before.max(0.0), k);
            if a.0 >= b.0 {
                a
            } else {
                b
            }
        })
        .collect()
}

/// `Ok` if every value is finite, else the error naming `what()` (named
/// only then: `validate` runs on every vertex).
fn finite<const N: usize>(
    what: impl FnOnce() -> String,
    values: [f64; N],
) -> Result<(), ConfigError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ConfigError::NotFinite { what: what() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_scale_is_the_power_of_two_at_or_above() {
        let cases = [
            (0.0, 0.0),
            (1.0, 1.0),
            (1.5, 2.0),
            (3.0, 4.0),
            (4.0, 4.0),
            (4.000000000000001, 8.0),
            (9.0, 16.0),
            (0.3, 0.5),
            (1e-310, f64::MIN_POSITIVE),
            (f64::MAX, f64::MAX),
            (f64::INFINITY, f64::INFINITY),
        ];
        for (x, scale) in cases {
            assert_eq!(power_of_two_at_or_above(x), scale, "{x:e}");
        }
        let config = |vertex| VertexConfig {
            vertex,
            ..crate::catalog::regular_pyramid(4)
        };
        let at = |x: f64, y: f64, z: f64| config(DVec3::new(x, y, z)).coordinate_scale();
        assert_eq!(at(-5.0, 2.0, 7.9), 8.0);
        assert_eq!(at(0.0, -0.0, 0.0), 0.0);
    }

    /// A configuration turned by any axis rotation and moved has the
    /// configuration's congruence key, and its rotation turns it into the
    /// key's; the mirror image of an asymmetric vertex, or one radius
    /// changed by a rounding unit, has another key.
    #[test]
    fn congruent_configurations_share_a_key() {
        let config = VertexConfig {
            vertex: DVec3::new(3.0, -1.0, 2.0),
            ..crate::catalog::example("suitcase-unequal")
                .expect("in the catalog")
                .config
        };
        let (key, to_key) = config.congruence();
        assert_eq!(key, config.rotated(to_key).translation_key());
        for r in AxisRotation::all() {
            let mut other = config.rotated(r);
            other.vertex += DVec3::new(0.5, 0.25, -0.5);
            let (k, to) = other.congruence();
            assert_eq!(k, key, "{r:?}");
            assert_eq!(other.rotated(to).translation_key(), key, "{r:?}");
        }
        let mut mirrored = config.clone();
        for e in &mut mirrored.edges {
            e.direction.x = -e.direction.x;
        }
        for f in &mut mirrored.faces {
            f.normal.x = -f.normal.x;
        }
        mirrored.edges.reverse();
        mirrored.faces.reverse();
        mirrored.faces.rotate_left(1);
        assert_ne!(mirrored.congruence().0, key);
        let mut nudged = config.clone();
        nudged.edges[0].radius *= 1.0 + f64::EPSILON;
        assert_ne!(nudged.congruence().0, key);
    }
}
