//! High-dynamic-range maps: Radiance HDR (RGBE) and OpenEXR, decoded by the `image` crate
//! into linear `f32` RGB, within the same limits as PNG maps.

use crate::Color;
use crate::limits::{self, MAX_ENVIRONMENT_TEXELS, MAX_RADIANCE};
use image::{ImageFormat, ImageReader, Limits};
use std::io::Cursor;
use std::path::Path;

/// A linear map format, known by its file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Format {
    /// Radiance RGBE (`.hdr`).
    Hdr,
    /// OpenEXR (`.exr`).
    Exr,
}

impl Format {
    /// The format of `path` by its extension (any case); `None` for anything else (a PNG).
    pub(super) fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "hdr" => Some(Format::Hdr),
            "exr" => Some(Format::Exr),
            _ => None,
        }
    }

    /// How messages name it.
    pub(super) fn name(self) -> &'static str {
        match self {
            Format::Hdr => "Radiance HDR",
            Format::Exr => "OpenEXR",
        }
    }

    /// What every file of the format starts with, and how messages show it.
    fn signature(self) -> (&'static [u8], &'static str) {
        match self {
            Format::Hdr => (b"#?", "#?RADIANCE"),
            Format::Exr => (&[0x76, 0x2f, 0x31, 0x01], "the bytes 76 2f 31 01"),
        }
    }

    fn image_format(self) -> ImageFormat {
        match self {
            Format::Hdr => ImageFormat::Hdr,
            Format::Exr => ImageFormat::OpenExr,
        }
    }
}

/// What the decoder may allocate: the decoded image at the texel limit as RGBA `f32`
/// (16 bytes a texel), twice over for the decoder's own buffers.
const MAX_DECODER_BYTES: u64 = 32 * MAX_ENVIRONMENT_TEXELS;

/// The size and linear texels of an HDR or EXR file's bytes.
///
/// The header's size is checked against the texel limit before anything is decoded.
/// Components must be finite and at most [`MAX_RADIANCE`]; negative ones (which some
/// filters leave behind) are read as 0. A decoder that panics on a corrupt file is reported
/// as an error, not a crash.
pub(super) fn decode(bytes: &[u8], format: Format) -> Result<(u32, u32, Vec<Color>), String> {
    let (magic, shown) = format.signature();
    if !bytes.starts_with(magic) {
        return Err(format!(
            "it is not in {} format: it does not start with {shown} (is the extension right?)",
            format.name()
        ));
    }
    let reader = || {
        let mut reader = ImageReader::with_format(Cursor::new(bytes), format.image_format());
        let mut limits = Limits::default();
        limits.max_alloc = Some(MAX_DECODER_BYTES);
        reader.limits(limits);
        reader
    };
    let (width, height) = reader().into_dimensions().map_err(|e| describe(&e))?;
    limits::environment_texels(width, height)?;
    // The decoder aborts where its buffers do not fit, so room for the most this needs at
    // once is tried first: the decoded RGB image (32-bit floats, 12 bytes a texel) beside
    // the texels it becomes (24 bytes each). That also covers an EXR with alpha, whose
    // 16-byte texels and their RGB copy are alive together before the texels are made.
    let count = width as usize * height as usize;
    crate::memory::room_for(count.saturating_mul(12 + 24), crate::memory::Needed::Decoder)
        .map_err(|e| e.to_string())?;
    let decoded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| reader().decode()))
        .map_err(|_| "the decoder failed on it (the file is corrupt)".to_string())?
        .map_err(|e| describe(&e))?
        .into_rgb32f();
    if decoded.width() != width || decoded.height() != height {
        return Err(format!(
            "its header says {width} × {height} texels but {} × {} were decoded",
            decoded.width(),
            decoded.height()
        ));
    }
    let mut texels =
        crate::memory::vec_with_capacity(count, crate::memory::Needed::Texels).map_err(|e| e.to_string())?;
    for (i, rgb) in decoded.as_raw().chunks_exact(3).enumerate() {
        let c = Color::new(f64::from(rgb[0]), f64::from(rgb[1]), f64::from(rgb[2]));
        if !c.is_finite() || c.max_element() > MAX_RADIANCE {
            let (x, y) = (i % width as usize, i / width as usize);
            return Err(format!(
                "texel ({x}, {y}) is ({}, {}, {}): components must be finite and at most {}",
                limits::fmt_f32(rgb[0]),
                limits::fmt_f32(rgb[1]),
                limits::fmt_f32(rgb[2]),
                limits::fmt_number(MAX_RADIANCE)
            ));
        }
        texels.push(c.max(Color::ZERO));
    }
    Ok((width, height, texels))
}

/// The decoder's error in words (the caller names the file).
fn describe(e: &image::ImageError) -> String {
    match e {
        image::ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            "the file is cut short".into()
        }
        image::ImageError::Limits(_) => {
            format!("{e} (the limit is {MAX_ENVIRONMENT_TEXELS} texels in all, as many as 8192 × 4096)")
        }
        image::ImageError::Decoding(_) => decoding_words(&e.to_string()),
        // The HDR decoder reads rows top to bottom only (`-Y H +X W`).
        image::ImageError::Unsupported(_) if e.to_string().contains("Orientation") => {
            let text = e.to_string();
            let given = text.split("Orientation").nth(1).map_or("", str::trim);
            format!(
                "its header's size line gives the orientation `{given}`, which cannot be read: \
                 only `-Y H +X W` (rows from the top, texels from the left) can"
            )
        }
        _ => e.to_string(),
    }
}

/// A decoding error without the `image` crate's framing (`Format error decoding OpenExr:
/// invalid: …`), with the decoders' terse phrases for a damaged file put in words.
fn decoding_words(message: &str) -> String {
    let detail = message.split_once(": ").map_or(message, |(_, rest)| rest);
    let detail = detail.strip_prefix("invalid: ").unwrap_or(detail);
    match detail {
        "reference to missing bytes" => {
            "the file is cut short or damaged (it points to data past its end)".into()
        }
        // The HDR decoder's words for a size in its header that does not parse.
        other if other.contains("dimension value") => {
            "a size in its header (the `-Y H +X W` line) is not a whole number above 0".into()
        }
        other => format!("it is damaged or not in this format ({other})"),
    }
}
