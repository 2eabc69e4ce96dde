//! RGB8 pictures and their PNG encoding.

use std::io::{self, BufWriter, Write};
use std::path::Path;

/// An 8-bit sRGB picture, row-major from the top-left corner.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row by row from the top.
    pub pixels: Vec<[u8; 3]>,
}

impl Image {
    /// A picture filled with one colour.
    pub fn new(width: u32, height: u32, colour: [u8; 3]) -> Image {
        Image {
            width,
            height,
            pixels: vec![colour; width as usize * height as usize],
        }
    }

    /// The pixel at column `x`, row `y`, or `None` outside the picture.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 3]> {
        (x < self.width && y < self.height).then(|| self.pixels[self.index(x, y)])
    }

    /// Sets the pixel at column `x`, row `y`; does nothing outside the picture.
    pub fn set_pixel(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if (0..self.width as i64).contains(&x) && (0..self.height as i64).contains(&y) {
            let i = self.index(x as u32, y as u32);
            self.pixels[i] = colour;
        }
    }

    /// Copies `other` with its top-left corner at `(x, y)`, clipped to this picture.
    pub fn blit(&mut self, other: &Image, x: i64, y: i64) {
        for row in 0..other.height {
            for col in 0..other.width {
                let c = other.pixels[other.index(col, row)];
                self.set_pixel(x + col as i64, y + row as i64, c);
            }
        }
    }

    fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Encodes the picture as an 8-bit RGB PNG (sRGB). PNG cannot hold an
    /// empty picture: a zero width or height is an [`io::ErrorKind::InvalidInput`] error.
    pub fn write_png(&self, w: impl Write) -> io::Result<()> {
        if self.width == 0 || self.height == 0 {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "PNG needs a non-empty picture",
            ));
        }
        let mut w = BufWriter::new(w);
        let mut encoder = png::Encoder::new(&mut w, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(io::Error::other)?;
        writer
            .write_image_data(self.pixels.as_flattened())
            .map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)?;
        w.flush()
    }

    /// Writes the picture to a PNG file at `path`.
    pub fn save_png(&self, path: impl AsRef<Path>) -> io::Result<()> {
        self.write_png(std::fs::File::create(path)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_decodes_back() {
        let mut image = Image::new(5, 3, [10, 20, 30]);
        image.set_pixel(4, 2, [255, 0, 7]);
        image.set_pixel(-1, 9, [1, 1, 1]); // ignored
        let mut bytes = Vec::new();
        image.write_png(&mut bytes).unwrap();
        let decoder = png::Decoder::new(bytes.as_slice());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (5, 3));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&buf[..3], &[10, 20, 30]);
        assert_eq!(&buf[buf.len() - 3..], &[255, 0, 7]);
        assert_eq!(image.pixel(4, 2), Some([255, 0, 7]));
        assert_eq!(image.pixel(5, 0), None);
    }

    #[test]
    fn empty_picture_is_an_error() {
        let err = Image::new(0, 4, [0; 3]).write_png(Vec::new()).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }
}
