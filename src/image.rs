//! Rendered images: linear colour in memory, sRGB in PNG files.

use crate::Color;
use std::path::Path;

/// A linear-RGB image, row-major from the top-left pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` linear colours.
    pub pixels: Vec<Color>,
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// Encoding or writing the PNG failed.
    #[error("cannot write PNG {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// The sRGB transfer function applied to a linear value in `[0, 1]` (clamped), as a byte.
#[must_use]
pub fn linear_to_srgb8(x: f64) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let s = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

impl Image {
    /// A black image.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Image {
        Image { width, height, pixels: vec![Color::ZERO; width as usize * height as usize] }
    }

    /// The colour of pixel `(x, y)`.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Option<Color> {
        (x < self.width && y < self.height).then(|| self.pixels[(y * self.width + x) as usize])
    }

    /// The image as an opaque 8-bit sRGB pixmap.
    #[must_use]
    pub fn to_pixmap(&self) -> Option<tiny_skia::Pixmap> {
        let mut pixmap = tiny_skia::Pixmap::new(self.width, self.height)?;
        for (dst, c) in pixmap.pixels_mut().iter_mut().zip(&self.pixels) {
            let [r, g, b] = [c.x, c.y, c.z].map(linear_to_srgb8);
            *dst = tiny_skia::ColorU8::from_rgba(r, g, b, 255).premultiply();
        }
        Some(pixmap)
    }

    /// Writes the image as an sRGB-encoded PNG.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), ImageError> {
        let path = path.as_ref();
        let err = |message: String| ImageError::Write { path: path.display().to_string(), message };
        let pixmap = self.to_pixmap().ok_or_else(|| err("the image is empty".into()))?;
        pixmap.save_png(path).map_err(|e| err(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_the_standard_curve() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        assert_eq!(linear_to_srgb8(0.5), 188); // 0.5 linear is 0.7354 in sRGB
        assert_eq!(linear_to_srgb8(0.002), 7); // the linear toe: 12.92 x
        assert_eq!(linear_to_srgb8(7.0), 255);
        assert_eq!(linear_to_srgb8(f64::NAN), 0);
    }
}
