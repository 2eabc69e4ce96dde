//! The palette: one colour per [`PatchKind`], shared by glTF materials and pictures.
//!
//! Colours are sRGB-encoded components in `[0, 1]`, as a colour picker shows
//! them. Lighting and glTF's `baseColorFactor` work in linear light; convert
//! with [`srgb_to_linear`] and back with [`linear_to_srgb`].

use crate::mesh::PatchKind;

/// The display colour of a patch kind, as in the paper's figures: faces light
/// grey-blue, edge blends warm yellow-orange, vertex blends red-pink (sRGB).
pub fn kind_colour(kind: PatchKind) -> [f32; 3] {
    match kind {
        PatchKind::Face => [0.72, 0.78, 0.88],
        PatchKind::EdgeBlend => [0.98, 0.74, 0.32],
        PatchKind::VertexBlend => [0.91, 0.38, 0.45],
    }
}

/// Decodes one sRGB component (`[0, 1]`) to linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes one linear-light component to sRGB, clamping to `[0, 1]`.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trip() {
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-5);
        }
        assert!((linear_to_srgb(2.0) - 1.0).abs() < 1e-6);
        assert_eq!(linear_to_srgb(-1.0), 0.0);
    }

    #[test]
    fn kinds_are_distinct_and_in_range() {
        let colours = PatchKind::ALL.map(kind_colour);
        assert!(colours.iter().flatten().all(|c| (0.0..=1.0).contains(c)));
        assert_ne!(colours[0], colours[1]);
        assert_ne!(colours[1], colours[2]);
    }
}
