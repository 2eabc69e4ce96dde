use glam::{DVec2, DVec3};
use setback_blend::{catalog, SetbackVertexBlend};
fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let h: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let base: Vec<DVec2> = (0..n)
        .map(|k| {
            DVec2::from_angle(
                std::f64::consts::TAU
                    * (k as f64 + std::env::var("OFF").map_or(0.0, |s| s.parse().unwrap()))
                    / n as f64,
            ) / h
        })
        .collect();
    let c = catalog::pyramid_apex(&base);
    let b = SetbackVertexBlend::new(&c).unwrap();
    let r = b.report(32, 16);
    println!(
        "m {} mu_eff {:.4} setback {:.3} radius {} contact {:.3} minset {:?}",
        b.plan.len(),
        b.effective_mu[0],
        c.edges[0].setback,
        c.edges[0].radius,
        b.edge_frames[0].contact,
        c.minimum_setbacks().unwrap()[0]
    );
    for s in r.seams.iter().take(4) {
        println!("{s:?}");
    }
    println!("{:?}", r.regularity);
    for k in 0..2 {
        println!("face {k} inside {}", b.spring_curve_inside(k));
    }
    let _ = DVec3::ZERO;
}
