//! Pictures: the camera for a vertex, render options, captions and sheets.

use crate::cli::PictureArgs;
use glam::DVec3;
use setback_blend::SetbackVertexBlend;
use setback_output::{control_net_lines, render, sheet, Image, Mesh, RenderOptions, ZebraOptions};

/// How to draw one picture.
#[derive(Clone, Debug)]
pub struct Look {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Reflection lines.
    pub zebra: bool,
    /// Lines drawn over the surface (a control net), empty for none.
    pub overlay: Vec<[DVec3; 2]>,
    /// Direction from the object towards the eye.
    pub view: DVec3,
    /// Draw the seams between patches as dark lines.
    pub seams: bool,
}

/// How far [`vertex_view`] turns away from the mean normal.
pub const TILT_DEG: f64 = 30.0;

/// The view of a vertex whose faces have these outward normals: from
/// outside along the mean normal, turned [`TILT_DEG`] so that no edge is seen
/// end-on (sideways, and for a vertex seen from above, towards the front).
pub fn vertex_view(normals: impl IntoIterator<Item = DVec3>) -> DVec3 {
    let mean: DVec3 = normals.into_iter().map(|n| n.normalize_or_zero()).sum();
    let Some(n) = mean.try_normalize() else {
        return RenderOptions::default().view_direction;
    };
    // Turn towards `aside`: for a mostly upward view the front (-y, a bit
    // of +x), else sideways about +z with a little from above.
    let aside = if n.z.abs() > 0.8 {
        DVec3::new(0.35, -1.0, 0.0)
    } else {
        DVec3::Z.cross(n).normalize_or_zero() + DVec3::Z * 0.6
    };
    let aside = (aside - n * aside.dot(n)).normalize_or_zero();
    let angle = TILT_DEG.to_radians();
    n * angle.cos() + aside * angle.sin()
}

/// The look of a blend's picture: seen from `--view`, by default by
/// [`vertex_view`], with its control net if asked for.
pub fn blend_look(blend: &SetbackVertexBlend, picture: &PictureArgs, size: (u32, u32)) -> Look {
    Look {
        size,
        zebra: picture.zebra,
        overlay: if picture.net {
            control_net_lines(blend)
        } else {
            Vec::new()
        },
        view: picture
            .view
            .unwrap_or_else(|| vertex_view(blend.config().faces.iter().map(|f| f.normal))),
        seams: false,
    }
}

/// Renders `mesh` as `look` says (supersampled, +z up, automatic framing).
pub fn draw(mesh: &Mesh, look: &Look) -> Image {
    let options = RenderOptions {
        width: look.size.0,
        height: look.size.1,
        view_direction: look.view,
        // Bands about the screen's vertical: horizontal reflection lines.
        zebra: look.zebra.then(|| ZebraOptions {
            stripes: 14,
            direction: look
                .view
                .cross(DVec3::Z.cross(look.view))
                .try_normalize()
                .unwrap_or(DVec3::Z),
        }),
        overlay_lines: look.overlay.clone(),
        draw_seams: look.seams,
        ..RenderOptions::default()
    };
    render(mesh, &options)
}

/// A caption of `name` and `summary`, the summary wrapped to the picture's
/// width (three lines at most).
pub fn caption_text(name: &str, summary: &str, width: u32) -> String {
    let chars = (width / setback_output::sheet::text_width("m").max(1)).max(8) as usize;
    let mut lines = vec![name.to_string()];
    let mut line = String::new();
    for word in summary.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > chars {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    if lines.len() > 4 {
        lines.truncate(4);
        let last = lines.last_mut().expect("four lines");
        last.truncate(chars.saturating_sub(3));
        last.push_str("...");
    }
    lines.join("\n")
}

/// Pictures in a grid, `columns` wide (default: up to 4).
pub fn tile(pictures: Vec<(Image, String)>, columns: Option<u32>) -> Image {
    let columns = columns.map_or(pictures.len().clamp(1, 4), |c| c as usize);
    sheet(&pictures, columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_look_from_outside() {
        let suitcase = [DVec3::X, DVec3::Y, DVec3::Z];
        let v = vertex_view(suitcase);
        assert!((v.length() - 1.0).abs() < 1e-12);
        let mean = DVec3::ONE.normalize();
        assert!((v.dot(mean) - TILT_DEG.to_radians().cos()).abs() < 1e-12);
        let apex = vertex_view([DVec3::new(1.0, 0.0, 1.0), DVec3::new(-1.0, 0.0, 1.0)]);
        assert!(apex.z > 0.8 && apex.y < 0.0);
        assert_eq!(vertex_view([]), RenderOptions::default().view_direction);
    }

    #[test]
    fn captions_wrap() {
        let text = caption_text("suitcase", "3 convex edges at right angles (Fig. 1a)", 360);
        assert_eq!(text, "suitcase\n3 convex edges at\nright angles (Fig. 1a)");
        let long = caption_text("x", &"word ".repeat(100), 160);
        assert_eq!(long.lines().count(), 4);
        assert!(long.ends_with("..."));
    }
}
