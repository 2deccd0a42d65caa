//! Rendered images: linear colour in memory (`f32` per channel), sRGB in PNG files.
//!
//! The tracer works in `f64`; an image stores each pixel's colour rounded to `f32`
//! ([`as_stored`]), 12 bytes a pixel, so the largest image (16384 × 16384) takes 3.2 GB.
//! [`Image::try_new`] reports an allocation that fails instead of aborting, and
//! [`Image::write_png`] encodes row by row, so writing a PNG needs only a few megabytes
//! beyond the image itself.

use crate::Color;
use glam::Vec3;
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// A linear-RGB image, row-major from the top-left pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` linear colours, each the traced `f64` colour rounded to `f32`.
    pub pixels: Vec<Vec3>,
}

/// Why an image could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The pixels do not fit in memory.
    #[error("cannot allocate {} for a {width}x{height} image", crate::limits::fmt_bytes(*bytes))]
    Allocation {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The bytes its pixels need.
        bytes: u128,
    },
    /// Encoding the PNG, or writing it to its destination, failed.
    #[error("cannot write PNG: {message}")]
    Encode {
        /// What went wrong.
        message: String,
    },
    /// The destination refused the bytes (a full disk, a closed pipe); the I/O error keeps
    /// its kind.
    #[error("cannot write PNG: {cause}")]
    Output {
        /// What the system said.
        cause: std::io::Error,
    },
    /// Writing the PNG file failed.
    #[error("cannot write PNG {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// The text chunk (keyword, text) every PNG rayscope writes carries, so that a file can be
/// known as one of its outputs: only such files are removed as steps or slides left over
/// from an earlier run.
pub const PNG_SOFTWARE: (&str, &str) = ("Software", "rayscope");

/// Adds [`PNG_SOFTWARE`] to a PNG about to be written.
fn mark<W: Write>(encoder: &mut png::Encoder<'_, W>) -> Result<(), png::EncodingError> {
    encoder.add_text_chunk(PNG_SOFTWARE.0.to_owned(), PNG_SOFTWARE.1.to_owned())
}

/// `pixmap` as PNG bytes (8-bit RGBA, alpha not premultiplied, as `Pixmap::encode_png`
/// writes it), marked sRGB and as rayscope's ([`PNG_SOFTWARE`]). Every drawing rayscope
/// saves (diagrams, slides, charts, heatmaps) is encoded here.
pub fn encode_pixmap_png(pixmap: &tiny_skia::Pixmap) -> Result<Vec<u8>, png::EncodingError> {
    use crate::memory::{self, Needed};
    // The encoder's buffers (its filtered rows and the compressed bytes, which grow as
    // `Vec`s do) would abort where memory runs out: the copy below is made fallibly, and
    // room for them is tried first.
    let raw = pixmap.pixels().len() * 4;
    let oom = |e: memory::OutOfMemory| {
        png::EncodingError::IoError(std::io::Error::new(std::io::ErrorKind::OutOfMemory, e.to_string()))
    };
    let mut rgba = memory::vec_with_capacity(raw, Needed::PngEncoder).map_err(oom)?;
    memory::room_for(raw.saturating_add(raw / 2), Needed::PngEncoder).map_err(oom)?;
    for p in pixmap.pixels() {
        let c = p.demultiply();
        rgba.extend([c.red(), c.green(), c.blue(), c.alpha()]);
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, pixmap.width(), pixmap.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    mark(&mut encoder)?;
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&rgba)?;
    writer.finish()?;
    Ok(bytes)
}

/// How many bytes from its start a PNG that rayscope wrote holds its mark within: the
/// `tEXt` chunk comes right after the header and the sRGB chunk, at byte 50.
pub const PNG_MARK_WITHIN: usize = 256;

/// A transparent pixmap of `width` × `height`, or `None` if the size is 0 or its memory
/// cannot be had. `tiny_skia::Pixmap::new` aborts the program when the allocation fails;
/// this tries the allocation first, so that a run that asks for too much memory ends with
/// an error that says so.
#[must_use]
pub fn try_pixmap(width: u32, height: u32) -> Option<tiny_skia::Pixmap> {
    let size = tiny_skia::IntSize::from_wh(width, height)?;
    let bytes = usize::try_from(u64::from(width) * u64::from(height) * 4).ok()?;
    let mut data = Vec::new();
    data.try_reserve_exact(bytes).ok()?;
    data.resize(bytes, 0);
    tiny_skia::Pixmap::from_vec(data, size)
}

/// Whether a PNG file that starts with `head` (its first [`PNG_MARK_WITHIN`] bytes, or
/// fewer) carries rayscope's mark, the `tEXt` chunk [`PNG_SOFTWARE`]. The one test of
/// "rayscope wrote this image" for PNGs.
#[must_use]
pub fn png_head_has_mark(head: &[u8]) -> bool {
    let (keyword, text) = PNG_SOFTWARE;
    let mark = [b"tEXt", keyword.as_bytes(), b"\0", text.as_bytes()].concat();
    head.starts_with(b"\x89PNG\r\n\x1a\n") && head.windows(mark.len()).any(|w| w == mark)
}

/// Whether the file at `path` is a PNG that rayscope wrote (see [`png_head_has_mark`]).
#[must_use]
pub fn is_rayscope_png(path: &Path) -> bool {
    let mut head = Vec::with_capacity(PNG_MARK_WITHIN);
    let Ok(file) = std::fs::File::open(path) else { return false };
    std::io::Read::read_to_end(&mut std::io::Read::take(file, PNG_MARK_WITHIN as u64), &mut head).is_ok()
        && png_head_has_mark(&head)
}

/// The sRGB transfer function applied to a linear value in `[0, 1]` (clamped), as a byte.
#[must_use]
pub fn linear_to_srgb8(x: f64) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let s = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

/// A colour as an [`Image`] stores it: each channel rounded to the nearest `f32`, given
/// back as `f64`. [`Image::get`] of a rendered pixel is exactly `as_stored` of the colour
/// its ray tree returns.
#[must_use]
pub fn as_stored(color: Color) -> Color {
    color.as_vec3().as_dvec3()
}

/// The 8-bit sRGB bytes (`r, g, b` per pixel) of a row of linear pixels.
fn srgb_row(row: &[Vec3], out: &mut [u8]) {
    for (c, o) in row.iter().zip(out.chunks_exact_mut(3)) {
        o[0] = linear_to_srgb8(f64::from(c.x));
        o[1] = linear_to_srgb8(f64::from(c.y));
        o[2] = linear_to_srgb8(f64::from(c.z));
    }
}

/// Rows are converted to sRGB in bands of about this many bytes (in parallel) before they
/// are compressed.
const PNG_BAND_BYTES: usize = 4 << 20;

impl Image {
    /// A black image. Its pixels are allocated like any `Vec`, so if they do not fit in
    /// memory the process aborts; [`Image::try_new`] returns an error instead.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Image {
        Image { width, height, pixels: vec![Vec3::ZERO; width as usize * height as usize] }
    }

    /// A black image, or [`ImageError::Allocation`] if its pixels do not fit in memory
    /// (or in the address space).
    pub fn try_new(width: u32, height: u32) -> Result<Image, ImageError> {
        let error = || ImageError::Allocation { width, height, bytes: Image::bytes_for(width, height) };
        let count = (width as usize).checked_mul(height as usize).ok_or_else(error)?;
        let fits = count.checked_mul(size_of::<Vec3>()).is_some_and(|b| isize::try_from(b).is_ok());
        if !fits {
            return Err(error());
        }
        let mut pixels = Vec::new();
        pixels.try_reserve_exact(count).map_err(|_| error())?;
        pixels.resize(count, Vec3::ZERO);
        Ok(Image { width, height, pixels })
    }

    /// The bytes the pixels of a `width × height` image take (12 a pixel).
    #[must_use]
    pub fn bytes_for(width: u32, height: u32) -> u128 {
        u128::from(width) * u128::from(height) * size_of::<Vec3>() as u128
    }

    /// The colour of pixel `(x, y)`: the stored `f32` colour as `f64`.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Option<Color> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.pixels.get(y as usize * self.width as usize + x as usize).map(|p| p.as_dvec3())
    }

    /// The image as an opaque 8-bit sRGB pixmap; `None` if its memory cannot be had (the
    /// allocation is tried first, so that a failure is an error, not an abort).
    #[must_use]
    pub fn to_pixmap(&self) -> Option<tiny_skia::Pixmap> {
        // At its own size each pixel maps to itself.
        self.to_pixmap_shrunk(self.width, self.height)
    }

    /// The image shrunk to `width` × `height` (each at most the image's), nearest pixel, as
    /// an opaque 8-bit sRGB pixmap: a large render shown small is never copied whole.
    /// `None` if a size is 0 or the memory cannot be had.
    #[must_use]
    pub fn to_pixmap_shrunk(&self, width: u32, height: u32) -> Option<tiny_skia::Pixmap> {
        let (width, height) = (width.min(self.width), height.min(self.height));
        let mut pixmap = try_pixmap(width, height)?;
        let (sx, sy) = (f64::from(self.width) / f64::from(width), f64::from(self.height) / f64::from(height));
        let mut rgb = [0; 3];
        for (y, row) in pixmap.pixels_mut().chunks_exact_mut(width as usize).enumerate() {
            let from = ((y as f64 + 0.5) * sy) as usize;
            let from = from.min(self.height as usize - 1) * self.width as usize;
            for (x, dst) in row.iter_mut().enumerate() {
                let at = (((x as f64 + 0.5) * sx) as usize).min(self.width as usize - 1);
                let c = self.pixels.get(from + at).copied().unwrap_or(Vec3::ZERO);
                srgb_row(std::slice::from_ref(&c), &mut rgb);
                *dst = tiny_skia::ColorU8::from_rgba(rgb[0], rgb[1], rgb[2], 255).premultiply();
            }
        }
        Some(pixmap)
    }

    /// Why the image cannot be encoded, if it cannot.
    fn check_encodable(&self) -> Result<(), ImageError> {
        let expected = self.width as usize * self.height as usize;
        let message = if expected == 0 {
            "the image is empty".to_owned()
        } else if self.pixels.len() != expected {
            format!("a {}x{} image has {} pixels, not {expected}", self.width, self.height, self.pixels.len())
        } else {
            return Ok(());
        };
        Err(ImageError::Encode { message })
    }

    /// Writes the image to `w` as an 8-bit sRGB PNG (RGB, no alpha), a band of rows at a
    /// time: beyond the image it needs a few megabytes, whatever its size. `w` is flushed
    /// at the end; a failing `w` is an [`ImageError::Encode`].
    pub fn write_png<W: Write>(&self, mut w: W) -> Result<(), ImageError> {
        self.check_encodable()?;
        let encode = |e: png::EncodingError| match e {
            png::EncodingError::IoError(cause) => ImageError::Output { cause },
            other => ImageError::Encode { message: other.to_string() },
        };
        let io = |cause: std::io::Error| ImageError::Output { cause };
        let row_bytes = self.width as usize * 3;
        let band_rows = (PNG_BAND_BYTES / row_bytes).max(1);
        let mut band = Vec::new();
        band.try_reserve_exact(band_rows * row_bytes)
            .map_err(|e| ImageError::Encode { message: e.to_string() })?;
        band.resize(band_rows * row_bytes, 0);

        let mut encoder = png::Encoder::new(&mut w, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // An sRGB chunk, so that viewers and tools that read colour spaces take the bytes as
        // the sRGB they are.
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        mark(&mut encoder).map_err(encode)?;
        // fdeflate's fast mode: on rtiow-final at 1024x576 the render command takes 6% less
        // time than with the default, for a file 11% larger.
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header().map_err(encode)?;
        let mut stream = writer.stream_writer().map_err(encode)?;
        for rows in self.pixels.chunks(band_rows * self.width as usize) {
            let out = &mut band[..rows.len() * 3];
            out.par_chunks_mut(row_bytes)
                .zip(rows.par_chunks(self.width as usize))
                .for_each(|(o, row)| srgb_row(row, o));
            stream.write_all(out).map_err(io)?;
        }
        stream.finish().map_err(encode)?;
        writer.finish().map_err(encode)?;
        w.flush().map_err(io)
    }

    /// Writes the image as an sRGB-encoded PNG file (see [`Image::write_png`]), replacing
    /// the file whole or not at all (see [`crate::output`]).
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), ImageError> {
        let path = path.as_ref();
        let error = |message: String| ImageError::Write { path: crate::limits::shown_path(path), message };
        self.check_encodable().map_err(|e| error(encode_message(e)))?;
        crate::output::write_file(path, |w| self.write_png(w).map_err(ImageError::into_io)).map_err(|e| {
            match e {
                crate::output::OutputError::Write { cause, .. } => error(cause.to_string()),
                other => error(other.to_string()),
            }
        })
    }
}

impl ImageError {
    /// As an I/O error: the system's own error for [`ImageError::Output`] (so a closed
    /// pipe is still a closed pipe), any other wrapped.
    #[must_use]
    pub fn into_io(self) -> std::io::Error {
        match self {
            ImageError::Output { cause } => cause,
            other => std::io::Error::other(other),
        }
    }
}

/// The message of an encoding error, without the "cannot write PNG" prefix.
fn encode_message(e: ImageError) -> String {
    match e {
        ImageError::Encode { message } | ImageError::Write { message, .. } => message,
        ImageError::Output { cause } => cause.to_string(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shrunk_pixmap_takes_the_nearest_pixel_of_each_cell() {
        let mut image = Image::new(4, 2);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            *p = Vec3::splat(i as f32 / 8.0);
        }
        let small = image.to_pixmap_shrunk(2, 1).expect("a pixmap");
        let full = image.to_pixmap().expect("a pixmap");
        // Cell centres (1, 1) and (3, 1): pixels 5 and 7 of the row-major image.
        assert_eq!(small.pixels()[0], full.pixels()[5]);
        assert_eq!(small.pixels()[1], full.pixels()[7]);
        let same = image.to_pixmap_shrunk(9, 9).expect("never larger than the image");
        assert_eq!((same.width(), same.height()), (4, 2));
        assert_eq!(same.data(), full.data());
    }

    #[test]
    fn a_pixmap_too_large_for_memory_is_none_not_an_abort() {
        // 4 TiB: more than any machine here has, refused by the allocator.
        assert!(try_pixmap(1 << 20, 1 << 20).is_none());
        assert!(try_pixmap(0, 5).is_none());
        let p = try_pixmap(3, 2).expect("a small pixmap");
        assert_eq!((p.width(), p.height(), p.data().len()), (3, 2, 24));
        assert!(p.data().iter().all(|&b| b == 0), "transparent, as Pixmap::new makes it");
    }

    #[test]
    fn every_png_rayscope_writes_carries_its_mark_within_the_bytes_read_for_it() {
        let mut streamed = Vec::new();
        Image::new(300, 200).write_png(&mut streamed).unwrap();
        let drawn = encode_pixmap_png(&tiny_skia::Pixmap::new(300, 200).unwrap()).unwrap();
        for png in [&streamed, &drawn] {
            assert!(png_head_has_mark(&png[..PNG_MARK_WITHIN.min(png.len())]));
        }
        // Without the mark, or not a PNG at all, it is not rayscope's.
        let unmarked = String::from_utf8_lossy(&drawn).replace("rayscope", "rayscopf");
        assert!(!png_head_has_mark(unmarked.as_bytes()));
        assert!(!png_head_has_mark(&drawn[8..]));
    }

    #[test]
    fn srgb_encoding_matches_the_standard_curve() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        assert_eq!(linear_to_srgb8(0.5), 188); // 0.5 linear is 0.7354 in sRGB
        assert_eq!(linear_to_srgb8(0.002), 7); // the linear toe: 12.92 x
        assert_eq!(linear_to_srgb8(7.0), 255);
        assert_eq!(linear_to_srgb8(f64::NAN), 0);
    }

    #[test]
    fn an_image_too_large_for_the_address_space_is_an_error_not_an_abort() {
        let e = Image::try_new(u32::MAX, u32::MAX).unwrap_err();
        assert!(matches!(e, ImageError::Allocation { width: u32::MAX, height: u32::MAX, .. }));
        assert_eq!(e.to_string(), "cannot allocate 221.4 EB for a 4294967295x4294967295 image");
        // Within usize, but past isize::MAX bytes: also refused before any allocation.
        let e = Image::try_new(u32::MAX, 1 << 31).unwrap_err();
        assert!(e.to_string().starts_with("cannot allocate 110.7 EB for a 4294967295x2147483648"), "{e}");
        assert_eq!(Image::bytes_for(16384, 16384), 3_221_225_472);
        let err =
            ImageError::Allocation { width: 16384, height: 16384, bytes: Image::bytes_for(16384, 16384) };
        assert_eq!(err.to_string(), "cannot allocate 3.2 GB for a 16384x16384 image");
        let small = Image::try_new(3, 2).unwrap();
        assert_eq!(small, Image::new(3, 2));
        assert_eq!(small.pixels.len(), 6);
    }

    #[test]
    fn get_gives_the_stored_f32_colour_and_none_outside() {
        let mut image = Image::new(2, 2);
        let c = Color::new(0.1, 1.0 / 3.0, 2.5);
        image.pixels[3] = c.as_vec3();
        assert_eq!(image.get(1, 1), Some(as_stored(c)));
        assert_ne!(as_stored(c), c, "1/3 is not an f32");
        assert_eq!(image.get(2, 0), None);
        assert_eq!(image.get(0, 2), None);
    }

    /// A gradient with values below 0, above 1 and NaN.
    fn test_image(width: u32, height: u32) -> Image {
        let mut image = Image::new(width, height);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            let t = i as f32 / (width * height) as f32;
            *p = Vec3::new(t, 1.2 * t - 0.1, (i % 7) as f32 / 6.0);
        }
        if let Some(p) = image.pixels.get_mut(1) {
            p.y = f32::NAN;
        }
        image
    }

    fn decode(bytes: &[u8]) -> (png::OutputInfo, Vec<u8>) {
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info, buf)
    }

    /// The rendering intent of the PNG's sRGB chunk, if it has one.
    fn reader_srgb(bytes: &[u8]) -> Option<png::SrgbRenderingIntent> {
        png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap().info().srgb
    }

    #[test]
    fn the_streamed_png_decodes_to_the_srgb_bytes_of_every_pixel() {
        // The largest has more rows than one band holds: it is written in two.
        for (w, h) in [(1, 1), (7, 3), (700, 2100)] {
            let image = test_image(w, h);
            let mut bytes = Vec::new();
            image.write_png(&mut bytes).unwrap();
            let (info, data) = decode(&bytes);
            assert_eq!((info.width, info.height), (w, h));
            assert_eq!(info.color_type, png::ColorType::Rgb);
            assert_eq!(reader_srgb(&bytes), Some(png::SrgbRenderingIntent::Perceptual), "marked as sRGB");
            let expected: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|c| [c.x, c.y, c.z].map(|v| linear_to_srgb8(f64::from(v))))
                .collect();
            assert_eq!(data, expected, "{w}x{h}");
            // The pixmap the app shows holds the same bytes.
            let pixmap = image.to_pixmap().unwrap();
            let rgb: Vec<u8> = pixmap.pixels().iter().flat_map(|p| [p.red(), p.green(), p.blue()]).collect();
            assert_eq!(rgb, expected);
        }
    }

    #[test]
    fn png_errors_are_reported_not_panics() {
        let mut bytes = Vec::new();
        let e = Image::new(0, 5).write_png(&mut bytes).unwrap_err();
        assert_eq!(e.to_string(), "cannot write PNG: the image is empty");
        let mut broken = Image::new(4, 4);
        broken.pixels.pop();
        assert!(broken.write_png(&mut bytes).unwrap_err().to_string().contains("has 15 pixels, not 16"));

        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::new(std::io::ErrorKind::StorageFull, "disk full"))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let e = test_image(64, 64).write_png(Full).unwrap_err();
        assert!(e.to_string().contains("disk full"), "{e}");

        let dir = std::env::temp_dir().join(format!("rayscope-image-{}", std::process::id()));
        let e = test_image(2, 2).save_png(dir.join("missing").join("x.png")).unwrap_err();
        assert!(matches!(e, ImageError::Write { .. }), "{e}");
        assert!(e.to_string().starts_with("cannot write PNG "), "{e}");
    }

    #[test]
    fn save_png_writes_what_write_png_streams() {
        let image = test_image(33, 17);
        let path = std::env::temp_dir().join(format!("rayscope-image-{}.png", std::process::id()));
        image.save_png(&path).unwrap();
        let mut streamed = Vec::new();
        image.write_png(&mut streamed).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), streamed);
        let _ = std::fs::remove_file(&path);
    }
}
