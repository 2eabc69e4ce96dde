//! What the random-vertex examples share: a seeded generator and the edge
//! directions of a random apex.
use glam::{DVec2, DVec3};

/// A linear congruential generator: the same cases on every machine.
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in `[0, 1)`.
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// The `n` edge directions of an apex: angles `jitter` of a step off a
/// regular polygon's, at radii 0.4 to 1.6 if `star`, at a random height
/// (returned too).
pub fn apex_directions(rng: &mut Lcg, n: usize, jitter: f64, star: bool) -> (Vec<DVec3>, f64) {
    let mut angles: Vec<f64> = (0..n)
        .map(|k| {
            (k as f64 + 0.5 + jitter * rng.range(-1.0, 1.0)) / n as f64 * std::f64::consts::TAU
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let base: Vec<DVec2> = angles
        .iter()
        .map(|&a| DVec2::from_angle(a) * if star { rng.range(0.4, 1.6) } else { 1.0 })
        .collect();
    let h = rng.range(0.3, 2.0);
    let dirs = base
        .iter()
        .map(|p| DVec3::new(p.x, p.y, -h).normalize())
        .collect();
    (dirs, h)
}
