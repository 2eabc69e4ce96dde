//! How unequal may neighbouring setbacks be? For regular pyramid apexes,
//! the largest factor by which one edge's setback may exceed the others'
//! (and fall short of them) with the blend still regular.
use setback_blend::{catalog, SetbackVertexBlend};
fn regular(n: usize, f: f64) -> bool {
    let mut c = catalog::regular_pyramid(n);
    c.edges[0].setback *= f;
    SetbackVertexBlend::new(&c).is_ok()
}
fn limit(n: usize, up: bool) -> f64 {
    let (mut lo, mut hi) = (1.0f64, if up { 3.0 } else { 0.3 });
    if regular(n, hi) {
        return hi;
    }
    for _ in 0..30 {
        let mid = (lo * hi).sqrt();
        if regular(n, mid) {
            lo = mid
        } else {
            hi = mid
        }
    }
    lo
}
fn main() {
    println!("edges  longer-by  shorter-by");
    for n in [3, 4, 5, 6, 8, 10, 12, 16, 20, 24] {
        println!(
            "{n:5}  {:8.1}%  {:8.1}%",
            (limit(n, true) - 1.0) * 100.0,
            (1.0 - limit(n, false)) * 100.0
        );
    }
}
