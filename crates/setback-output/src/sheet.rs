//! Captions and contact sheets: pictures tiled in a grid with text under each.
//!
//! Text is drawn with the public-domain 8×8 bitmap font of the `font8x8`
//! crate, scaled [`TEXT_SCALE`] times; characters it lacks print as `?`.
//! A `\n` in a caption starts a new line.

use crate::image::Image;
use font8x8::UnicodeFonts;

/// How many pixels wide and tall each font pixel is drawn.
pub const TEXT_SCALE: u32 = 2;
/// Height of one line of text, with spacing.
pub const LINE_HEIGHT: u32 = 8 * TEXT_SCALE + 4;

const PAPER: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [30, 30, 35];
/// Space around pictures and captions.
const PAD: u32 = 8;

/// Width in pixels of the longest line of `text`.
pub fn text_width(text: &str) -> u32 {
    text.lines()
        .map(|l| l.chars().count() as u32)
        .max()
        .unwrap_or(0)
        * 8
        * TEXT_SCALE
}

/// Height in pixels of the lines of `text` (zero for an empty text).
pub fn text_height(text: &str) -> u32 {
    text.lines().count() as u32 * LINE_HEIGHT
}

/// Draws `text` with its top-left corner at `(x, y)`, clipped to the picture.
pub fn draw_text(image: &mut Image, x: i64, y: i64, text: &str, colour: [u8; 3]) {
    let s = TEXT_SCALE as i64;
    for (row, line) in text.lines().enumerate() {
        let top = y + row as i64 * LINE_HEIGHT as i64 + 2;
        for (col, c) in line.chars().enumerate() {
            let left = x + col as i64 * 8 * s;
            for (gy, bits) in glyph(c).iter().enumerate() {
                for gx in 0..8 {
                    if bits >> gx & 1 == 1 {
                        for (dx, dy) in (0..s).flat_map(|dx| (0..s).map(move |dy| (dx, dy))) {
                            image.set_pixel(left + gx * s + dx, top + gy as i64 * s + dy, colour);
                        }
                    }
                }
            }
        }
    }
}

/// The 8×8 bitmap of `c`: one byte per row, least significant bit leftmost.
fn glyph(c: char) -> [u8; 8] {
    font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::LATIN_FONTS.get(c))
        .or_else(|| font8x8::GREEK_FONTS.get(c))
        .or_else(|| font8x8::BASIC_FONTS.get('?'))
        .unwrap_or([0; 8])
}

/// `image` with `text` centred in a white strip below it (widened if the text
/// is wider than the picture).
pub fn caption(image: &Image, text: &str) -> Image {
    sheet(&[(image.clone(), text.to_owned())], 1)
}

/// Tiles pictures with their captions in a grid of `columns` columns (at least
/// one), row by row, on white. Every cell is as large as the largest picture
/// (and caption); pictures and captions are centred in their cells. An empty
/// list gives a blank `1 × 1` picture.
pub fn sheet(images: &[(Image, String)], columns: usize) -> Image {
    if images.is_empty() {
        return Image::new(1, 1, PAPER);
    }
    let columns = columns.clamp(1, images.len());
    let rows = images.len().div_ceil(columns);
    let picture_height = images.iter().map(|(i, _)| i.height).max().unwrap_or(0);
    let caption_height = images
        .iter()
        .map(|(_, t)| text_height(t))
        .max()
        .unwrap_or(0);
    let cell_width = images
        .iter()
        .map(|(i, t)| i.width.max(text_width(t)))
        .max()
        .unwrap_or(0);
    let cell_height = picture_height + caption_height;
    let mut out = Image::new(
        columns as u32 * (cell_width + PAD) + PAD,
        rows as u32 * (cell_height + PAD) + PAD,
        PAPER,
    );
    for (k, (picture, text)) in images.iter().enumerate() {
        let left = PAD + (k % columns) as u32 * (cell_width + PAD);
        let top = PAD + (k / columns) as u32 * (cell_height + PAD);
        let centred = |w: u32| i64::from(left + (cell_width - w) / 2);
        out.blit(
            picture,
            centred(picture.width),
            i64::from(top + (picture_height - picture.height) / 2),
        );
        for (row, line) in text.lines().enumerate() {
            let y = i64::from(top + picture_height) + (row as u32 * LINE_HEIGHT) as i64;
            draw_text(&mut out, centred(text_width(line)), y, line, INK);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sheet_layout() {
        let red = Image::new(30, 20, [255, 0, 0]);
        let blue = Image::new(10, 40, [0, 0, 255]);
        let items = vec![
            (red.clone(), "a".to_owned()),
            (blue, "two\nlines".to_owned()),
            (red, String::new()),
        ];
        let s = sheet(&items, 2);
        let cell_w = 30.max(text_width("lines"));
        let cell_h = 40 + 2 * LINE_HEIGHT;
        assert_eq!(s.width, 2 * (cell_w + PAD) + PAD);
        assert_eq!(s.height, 2 * (cell_h + PAD) + PAD);
        // Red picture centred in the first cell.
        let x = PAD + (cell_w - 30) / 2;
        let y = PAD + (40 - 20) / 2;
        assert_eq!(s.pixel(x, y), Some([255, 0, 0]));
        assert_eq!(s.pixel(x - 1, y), Some(PAPER));
        assert_eq!(s.pixel(0, 0), Some(PAPER));
        // Some ink in the first caption strip.
        let strip_top = PAD + 40;
        let ink = (strip_top..strip_top + LINE_HEIGHT)
            .flat_map(|y| (PAD..PAD + cell_w).map(move |x| (x, y)))
            .filter(|&(x, y)| s.pixel(x, y) == Some(INK))
            .count();
        assert!(ink > 10);
        assert_eq!(sheet(&[], 3), Image::new(1, 1, PAPER));
    }

    #[test]
    fn caption_widens_for_long_text() {
        let image = Image::new(10, 10, [0, 0, 0]);
        let c = caption(&image, "a long caption");
        assert_eq!(c.width, text_width("a long caption") + 2 * PAD);
        assert_eq!(c.height, 10 + LINE_HEIGHT + 2 * PAD);
    }

    #[test]
    fn glyphs_render_letters() {
        let mut image = Image::new(16, 16 + 4, PAPER);
        draw_text(&mut image, 0, 0, "I", INK);
        let inked = image.pixels.iter().filter(|&&p| p == INK).count();
        assert!(inked > 8 && inked % 4 == 0, "{inked}"); // 2×2 blocks
        assert_ne!(glyph('θ'), glyph('\u{2603}'));
    }
}
