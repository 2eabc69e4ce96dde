//! The planner: per-vertex configurations, per-edge setbacks and runs, the
//! vertex blends, and the largest radius scale that lets a face fit.

use super::options::{
    describe_blend_error, RoundError, RoundOptions, Setback, DEFAULT_SETBACK_FACTOR,
};
use crate::round_params::ResolvedParams;
use crate::Solid;
use setback_blend::config::MIN_MU;
use setback_blend::{BlendError, EdgeSpec, FaceSides, FaceSpec, SetbackVertexBlend, VertexConfig};

/// A vertex's configuration before setbacks, with its least setbacks.
pub(super) struct Prep {
    pub(super) config: VertexConfig,
    pub(super) minimum: Vec<f64>,
}

impl Prep {
    /// The largest radius and least feasible setback of the vertex's edges.
    pub(super) fn vertex_setback(&self) -> f64 {
        self.config
            .edges
            .iter()
            .zip(&self.minimum)
            .map(|(e, &m)| e.radius.max(m))
            .fold(0.0, f64::max)
    }
}

/// An edge's setbacks and run.
pub(super) struct Settled {
    pub(super) length: f64,
    pub(super) setbacks: [f64; 2],
    pub(super) run: f64,
    /// What the factor rule asked for, when it was clamped.
    pub(super) requested: Option<[f64; 2]>,
}

/// Concentric rings of samples for [`RoundOptions::check_regularity`].
pub(super) const REGULARITY_RINGS: usize = 4;

/// The largest mu handed to a piece (short runs): the tangent is then
/// shorter than `mu * setback`, still exactly G1.
const MAX_PIECE_MU: f64 = 0.9;

/// Relative margin above the least setback that clamping keeps.
const FLOOR_MARGIN: f64 = 1e-3;

pub(super) struct Planner<'a> {
    pub(super) solid: &'a Solid,
    pub(super) options: &'a RoundOptions,
    pub(super) params: ResolvedParams,
    /// Per edge: its index in the ring of `a` and of `b`.
    pub(super) local: Vec<[usize; 2]>,
}

impl<'a> Planner<'a> {
    pub(super) fn new(solid: &'a Solid, options: &'a RoundOptions) -> Result<Self, RoundError> {
        let o = options;
        if !(o.radius.is_finite() && o.radius > 0.0) {
            return Err(RoundError::Options(format!(
                "radius {} must be a positive number",
                o.radius
            )));
        }
        match o.setback {
            Setback::Factor(k) if !(k.is_finite() && k > 1.0) => {
                return Err(RoundError::Options(format!(
                    "setback factor {k} must be a number above 1"
                )))
            }
            Setback::Absolute(d) if !(d.is_finite() && d > 0.0) => {
                return Err(RoundError::Options(format!(
                    "setback {d} must be a positive number"
                )))
            }
            _ => {}
        }
        if !(MIN_MU..1.0).contains(&o.mu) {
            return Err(RoundError::Options(format!(
                "mu {} must be in [{MIN_MU}, 1)",
                o.mu
            )));
        }
        if !o.fullness.is_finite() {
            return Err(RoundError::Options("fullness must be finite".into()));
        }
        if !(o.min_run >= 0.0 && o.min_run < 1.0) {
            return Err(RoundError::Options(format!(
                "min_run {} must be in [0, 1)",
                o.min_run
            )));
        }
        if let Some(t) = o.tolerance {
            if !(t.is_finite() && t > 0.0) {
                return Err(RoundError::Options(format!(
                    "tolerance {t} must be a positive number"
                )));
            }
        }
        let params = o.params.resolve(solid)?;
        if !params.sharp.is_empty() {
            return Err(RoundError::SharpEdgesUnsupported {
                edges: params.sharp.clone(),
            });
        }
        let local = solid
            .edges()
            .iter()
            .enumerate()
            .map(|(e, edge)| {
                let at = |v: u32| {
                    solid
                        .ring(v)
                        .edges
                        .iter()
                        .position(|&x| x as usize == e)
                        .expect("an edge is in its ends' rings")
                };
                [at(edge.a), at(edge.b)]
            })
            .collect();
        Ok(Planner {
            solid,
            options,
            params,
            local,
        })
    }

    pub(super) fn radius(&self, e: u32) -> f64 {
        self.params
            .radius
            .get(&e)
            .copied()
            .unwrap_or(self.options.radius)
    }

    pub(super) fn mu(&self, e: u32) -> f64 {
        self.params.mu.get(&e).copied().unwrap_or(self.options.mu)
    }

    /// The explicit setback of edge `e` at vertex `v`, if any.
    pub(super) fn explicit(&self, v: u32, e: u32) -> Option<f64> {
        match self.params.setback.get(&(v, e)) {
            Some(&d) => Some(d),
            None => match self.options.setback {
                Setback::Absolute(d) => Some(d),
                Setback::Factor(_) => None,
            },
        }
    }

    pub(super) fn vertex_error(&self, v: u32, source: BlendError) -> RoundError {
        let ring = self.solid.ring(v);
        let (edges, faces) = (&ring.edges, &ring.faces);
        let message = describe_blend_error(&source, edges, faces);
        RoundError::Vertex {
            vertex: v,
            position: self.solid.vertices()[v as usize].to_array(),
            message,
            source,
        }
    }

    /// Vertex `v`'s configuration with radii times `scale` (setbacks to come).
    pub(super) fn prep(&self, v: u32, scale: f64) -> Result<Prep, RoundError> {
        let star = self.solid.vertex_star(v);
        let edges: Vec<EdgeSpec> = star
            .edges
            .iter()
            .map(|e| EdgeSpec {
                direction: e.direction,
                radius: self.radius(e.edge) * scale,
                setback: 1.0,
                mu: self.mu(e.edge),
                run: 1.0,
            })
            .collect();
        let mean_radius = edges.iter().map(|e| e.radius).sum::<f64>() / edges.len() as f64;
        let config = VertexConfig {
            vertex: star.position,
            edges,
            faces: star
                .faces
                .iter()
                .map(|f| FaceSpec {
                    normal: self.solid.faces()[f.face as usize].normal,
                    sides: FaceSides::Auto,
                })
                .collect(),
            fullness: self.options.fullness * mean_radius,
            scale_mu: true,
        };
        let minimum = config
            .minimum_setbacks()
            .map_err(|c| self.vertex_error(v, BlendError::Config(c)))?;
        Ok(Prep { config, minimum })
    }

    /// The setbacks of edge `e` from its ends' preps (radii times `scale`).
    pub(super) fn settle(&self, e: u32, preps: &[Prep], scale: f64) -> Result<Settled, RoundError> {
        self.settle_with(e, &|v| &preps[v as usize], scale)
    }

    pub(super) fn settle_with<'p>(
        &self,
        e: u32,
        prep_of: &dyn Fn(u32) -> &'p Prep,
        scale: f64,
    ) -> Result<Settled, RoundError> {
        let edge = self.solid.edges()[e as usize];
        let ends = [edge.a, edge.b];
        let p = self.solid.vertices();
        let length = (p[edge.b as usize] - p[edge.a as usize]).length();
        let room = length * (1.0 - self.options.min_run);
        let radius = self.radius(e) * scale;
        let minimum = [0, 1].map(|i| prep_of(ends[i]).minimum[self.local[e as usize][i]]);
        let floor = minimum.map(|m| (m * (1.0 + FLOOR_MARGIN)).max(1e-3 * radius));
        let explicit = [0, 1].map(|i| self.explicit(ends[i], e));
        let factor = match self.options.setback {
            Setback::Factor(k) => k,
            Setback::Absolute(_) => DEFAULT_SETBACK_FACTOR,
        };
        for i in 0..2 {
            if let Some(d) = explicit[i] {
                if d <= minimum[i] * (1.0 + 1e-9) {
                    return Err(RoundError::SetbackTooSmall {
                        vertex: ends[i],
                        edge: e,
                        setback: d,
                        minimum: minimum[i],
                    });
                }
            }
        }
        // One default setback per vertex end: the factor times the largest
        // radius and least setback around the vertex. Setbacks that differ
        // between neighbouring edges make many-sided S-patches fold.
        let want = [0, 1]
            .map(|i| explicit[i].unwrap_or(factor * prep_of(ends[i]).vertex_setback().max(radius)));
        let done = |setbacks: [f64; 2], requested: Option<[f64; 2]>| {
            Ok(Settled {
                length,
                setbacks,
                run: (length - setbacks[0] - setbacks[1]) / 2.0,
                requested,
            })
        };
        if want[0] + want[1] <= room && room > 0.0 {
            return done(want, None);
        }
        let too_large = |i: usize, largest: f64| RoundError::SetbackTooLarge {
            edge: e,
            vertices: ends,
            length,
            vertex: ends[i],
            setback: want[i],
            largest,
        };
        match explicit {
            [None, None] => {
                if floor[0] + floor[1] > room {
                    // The least setbacks grow linearly with the radii.
                    let least = match minimum[0] + minimum[1] {
                        m if m > 0.0 => m * (1.0 + FLOOR_MARGIN),
                        _ => floor[0] + floor[1],
                    };
                    return Err(RoundError::RadiusTooLargeForEdge {
                        edge: e,
                        vertices: ends,
                        length,
                        radius,
                        minimum,
                        largest_radius: radius * room / least,
                    });
                }
                let s = room / (want[0] + want[1]);
                let mut d = want.map(|w| w * s);
                if d[0] < floor[0] {
                    d = [floor[0], room - floor[0]];
                } else if d[1] < floor[1] {
                    d = [room - floor[1], floor[1]];
                }
                done(d, Some(want))
            }
            [Some(x), None] if room - x >= floor[1] => done([x, room - x], Some(want)),
            [None, Some(y)] if room - y >= floor[0] => done([room - y, y], Some(want)),
            [Some(_), None] => Err(too_large(0, room - floor[1])),
            [None, Some(_)] => Err(too_large(1, room - floor[0])),
            // The same value at both ends (one setback for every edge): the
            // largest that fits both; else the largest with the other end kept.
            [Some(x), Some(y)] if x == y => Err(too_large(0, room / 2.0)),
            [Some(_), Some(y)] => Err(too_large(0, room - y)),
        }
    }

    /// Vertex `v`'s configuration with the settled setbacks and runs.
    pub(super) fn settled_config<'s>(
        &self,
        v: u32,
        prep: &Prep,
        settled_of: &dyn Fn(u32) -> &'s Settled,
    ) -> VertexConfig {
        let mut config = prep.config.clone();
        for (k, &e) in self.solid.ring(v).edges.iter().enumerate() {
            let s = settled_of(e);
            let end = usize::from(self.solid.edges()[e as usize].a != v);
            let d = s.setbacks[end];
            config.edges[k].setback = d;
            config.edges[k].run = s.run;
            // The S-patch sees only row 1 of the piece, `mu * run` beyond the
            // setback: keep that at `mu * setback` (the catalog's run =
            // setback convention), whatever the run.
            config.edges[k].mu = (prep.config.edges[k].mu * d / s.run).min(MAX_PIECE_MU);
        }
        config
    }

    /// Vertex `v`'s blend with the settled setbacks.
    pub(super) fn blend_with<'s>(
        &self,
        v: u32,
        prep: &Prep,
        settled_of: &dyn Fn(u32) -> &'s Settled,
    ) -> Result<SetbackVertexBlend, RoundError> {
        self.build(v, &self.settled_config(v, prep, settled_of))
    }

    /// Vertex `v`'s blend of `config`, its settled configuration.
    pub(super) fn build(
        &self,
        v: u32,
        config: &VertexConfig,
    ) -> Result<SetbackVertexBlend, RoundError> {
        let blend = SetbackVertexBlend::new(config).map_err(|b| self.vertex_error(v, b))?;
        let faces = &self.solid.ring(v).faces;
        // The construction keeps an automatic face's spring curve on it.
        for (k, &f) in faces.iter().enumerate() {
            if config.faces[k].sides != FaceSides::Auto && !blend.spring_curve_inside(k) {
                return Err(RoundError::SpringCurveLeavesFace { vertex: v, face: f });
            }
        }
        Ok(blend)
    }
}
