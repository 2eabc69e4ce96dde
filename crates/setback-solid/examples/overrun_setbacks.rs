//! Whether smaller default setbacks would let a refused face fit: tubes
//! (6 to 24 sides, walls 0.05 to 1 times the radius), flat pyramids, thin
//! prisms and wedges at radii 0.02 to 0.38; for every `FaceTooSmall` at the
//! default setback factor, the same radius with factor 1.01 (setbacks
//! almost at their least feasible values). Figures in docs/real-files.md.
//!
//! `cargo run --release -p setback-solid --example overrun_setbacks`

use setback_solid::{round, shapes, RoundError, RoundOptions, Setback, Solid};
fn main() {
    let mut cases = Vec::new();
    for sides in [6usize, 8, 12, 24] {
        for wall in [0.05, 0.2, 0.5, 1.0] {
            cases.push((
                format!("tube {sides} {wall}"),
                shapes::tube(sides, 1.0, 1.0 - wall * 0.999, 4.0),
            ));
        }
        cases.push((
            format!("pyramid {sides}"),
            shapes::regular_pyramid(sides, 1.0, 0.3),
        ));
        cases.push((
            format!("prism {sides}"),
            shapes::prism(&shapes::regular_polygon(sides, 1.0), 0.2),
        ));
    }
    for angle in [10.0, 20.0, 30.0] {
        cases.push((format!("wedge {angle}"), shapes::wedge(angle)));
    }
    let (mut refused, mut helped) = (0, 0);
    for (name, soup) in cases {
        let s = Solid::from_soup(&soup).unwrap();
        for k in (2..40).step_by(3) {
            let r = 0.01 * k as f64;
            let d = round(&s, &RoundOptions::new(r));
            if !matches!(d, Err(RoundError::FaceTooSmall { .. })) {
                continue;
            }
            refused += 1;
            let mut o = RoundOptions::new(r);
            o.setback = Setback::Factor(1.01);
            if round(&s, &o).is_ok() {
                helped += 1;
                println!("{name} r={r}: factor 1.01 rounds");
            }
        }
    }
    println!(
        "FaceTooSmall at the default factor: {refused}; of them rounding at factor 1.01: {helped}"
    );
}
