//! Regularity of regular-pyramid apex blends for many edge counts.
use setback_blend::catalog::regular_pyramid;
use setback_blend::SetbackVertexBlend;

fn main() {
    for n in [3, 4, 6, 8, 12, 16, 20, 24, 32] {
        let c = regular_pyramid(n);
        let b = SetbackVertexBlend::new(&c).unwrap();
        let r = b.report(64, 32);
        println!(
            "n={n:>2} m={:>2} gap {:.1e} angle {:.1e} minden {:.2e} minjac {:.2e} flips {} inward {} H*r {:.2}..{:.2} mu_eff {:.3}",
            b.plan().len(), r.max_gap(), r.max_angle(), r.regularity.min_denominator, r.regularity.min_jacobian,
            r.regularity.flips, r.regularity.inward, r.mean_range.0, r.mean_range.1, b.effective_mu()[0]
        );
    }
}
