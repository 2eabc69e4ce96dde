//! The continuity report of a vertex blend, as text.

use setback_blend::{BlendReport, Neighbour, SetbackVertexBlend};
use std::fmt::Write;

/// Seam samples and regularity rings of every report the tool prints.
pub const SAMPLES: usize = 64;
/// See [`SAMPLES`].
pub const RINGS: usize = 16;

/// The blend's report at the tool's sampling.
pub fn report(blend: &SetbackVertexBlend) -> BlendReport {
    blend.report(SAMPLES, RINGS)
}

/// One line: `NAME: 6-sided S-patch, 3 edge blends; max gap 1.1e-15, max angle 2.2e-16 rad, regular yes`.
pub fn summary_line(name: &str, blend: &SetbackVertexBlend, r: &BlendReport) -> String {
    format!(
        "{name}: {}-sided S-patch, {} edge blends; max gap {:.1e}, max angle {:.1e} rad, normals {}, regular {}",
        blend.plan().len(),
        blend.edge_blends().len(),
        r.max_gap(),
        r.max_angle(),
        if r.consistent() { "agree" } else { "FLIP" },
        if r.regularity.is_regular() { "yes" } else { "NO" },
    )
}

/// The full report: the summary line, one line per S-patch side, regularity
/// and curvature.
pub fn full_report(name: &str, blend: &SetbackVertexBlend, r: &BlendReport) -> String {
    let mut out = summary_line(name, blend, r);
    out.push('\n');
    let _ = writeln!(
        out,
        "  {:>4}  {:<14} {:>10} {:>10}  normals",
        "side", "meets", "gap", "angle"
    );
    for s in &r.seams {
        let meets = match s.neighbour {
            Neighbour::EdgeBlend(k) => format!("edge blend {k}"),
            Neighbour::Face(k) => format!("face {k}"),
        };
        let _ = writeln!(
            out,
            "  {:>4}  {:<14} {:>10.2e} {:>10.2e}  {}",
            s.side + 1,
            meets,
            s.max_gap,
            s.max_angle,
            if s.consistent { "agree" } else { "FLIP" }
        );
    }
    let g = &r.regularity;
    let _ = writeln!(
        out,
        "  regularity: min denominator {:.2e}, min Jacobian {:.2e} (of the median), {} folds, {} inward normals",
        g.min_denominator, g.min_jacobian, g.flips, g.inward
    );
    let _ = writeln!(
        out,
        "  curvature: K r^2 in [{:.3}, {:.3}], H r in [{:.3}, {:.3}]; edge blends off their circles by {:.1e} r",
        r.gaussian_range.0, r.gaussian_range.1, r.mean_range.0, r.mean_range.1, r.circle_error
    );
    out
}
