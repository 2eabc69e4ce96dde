//! Shared by the criterion bench and the `spatch_table` example: random
//! patches and domain points, and the cases measured.
#![allow(dead_code)]

use setback_spatch::glam::{DVec2, DVec3};
use setback_spatch::{homogeneous, DomainPolygon, MultiIndexSet, RationalSPatch};

/// The (sides, depth) cases of the performance table.
pub const CASES: [(usize, usize); 9] = [
    (3, 3),
    (4, 3),
    (5, 3),
    (6, 3),
    (7, 3),
    (8, 3),
    (12, 3),
    (20, 3),
    (6, 5),
];

/// Segments per side of the tessellation cases.
pub const SEGMENTS: usize = 16;

/// Patches of the batch tessellation case.
pub const BATCH: usize = 64;

/// xorshift64*: deterministic and dependency-free.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// A patch over the regular m-gon with random points in [-1, 1]^3 and weights in [0.5, 2].
pub fn random_patch(sides: usize, depth: usize, rng: &mut Rng) -> RationalSPatch {
    let domain = DomainPolygon::regular(sides).unwrap();
    let control = (0..MultiIndexSet::new(sides, depth).len())
        .map(|_| {
            let p = DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            homogeneous(p, rng.range(0.5, 2.0))
        })
        .collect();
    RationalSPatch::new(domain, depth, control).unwrap()
}

/// `count` random points inside the polygon (random convex combinations of the corners).
pub fn random_points(domain: &DomainPolygon, count: usize, rng: &mut Rng) -> Vec<DVec2> {
    (0..count)
        .map(|_| {
            let w: Vec<f64> = (0..domain.sides()).map(|_| rng.range(1e-3, 1.0)).collect();
            let total: f64 = w.iter().sum();
            domain
                .corners()
                .iter()
                .zip(&w)
                .map(|(&c, &wi)| c * (wi / total))
                .sum()
        })
        .collect()
}

/// The CPU clock in GHz from /proc/cpuinfo (`cpu MHz` of the first core), if readable.
pub fn clock_ghz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("cpu MHz"))?;
    line.split(':')
        .nth(1)?
        .trim()
        .parse::<f64>()
        .ok()
        .map(|mhz| mhz / 1000.0)
}
