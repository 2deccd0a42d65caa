//! Environment maps: a latitude–longitude image seen by every ray that hits nothing.
//!
//! ```json
//! "environment": { "image": "sky.png", "intensity": 1, "rotation": 90 }
//! ```
//!
//! `image` is relative to the scene file and, by its extension, a Radiance HDR (`.hdr`) or
//! OpenEXR (`.exr`) file, read as linear radiance (values above 1 are kept: a sun can be
//! thousands of times brighter than the sky), or else a PNG (sRGB, converted to linear, so
//! at most 1). The direction `(x, y, z)` maps to longitude `atan2(x, −z) + rotation` (the
//! image centre is seen looking along −z) and latitude `acos(y)` (the top row is straight
//! up): texel column `i` of `W` has its centre at longitude `((i + ½)/W − ½)·2π`, row `j` of
//! `H` at latitude `(j + ½)/H·π`, and between centres the map is bilinear.

use crate::Color;
use crate::limits::MAX_ENVIRONMENT_BYTES;
use glam::DVec3;
use std::path::Path;

mod linear;

/// The eight bytes every PNG file starts with.
const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// The image size a PNG's header (its first chunk, `IHDR`) claims, read without decoding.
pub fn png_size(bytes: &[u8]) -> Result<(u32, u32), String> {
    if bytes.get(..8) != Some(&PNG_SIGNATURE[..]) {
        let looks_like = match bytes {
            [0xff, 0xd8, 0xff, ..] => " (it looks like a JPEG: convert it to PNG)",
            [b'#', b'?', ..] => " (it looks like a Radiance HDR file: name it .hdr)",
            [0x76, 0x2f, 0x31, 0x01, ..] => " (it looks like an OpenEXR file: name it .exr)",
            _ => " (is the extension right?)",
        };
        return Err(format!("not a PNG file (it does not start with the PNG signature){looks_like}"));
    }
    // Signature, then the IHDR chunk: length (4 bytes), "IHDR", width and height (big-endian).
    if bytes.get(12..16) != Some(&b"IHDR"[..]) {
        return Err("not a valid PNG file (its first chunk is not the IHDR header)".into());
    }
    let word = |at: usize| bytes.get(at..at + 4).and_then(|b| b.try_into().ok()).map(u32::from_be_bytes);
    match (word(16), word(20)) {
        (Some(width), Some(height)) => Ok((width, height)),
        _ => Err("not a valid PNG file (its header is cut short)".into()),
    }
}

/// A decoded latitude–longitude map.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Linear colours, row-major from the top; shared by a scene's clones (the app
    /// clones the scene on every change of a setting).
    pub texels: std::sync::Arc<Vec<Color>>,
    /// Multiplies every texel.
    pub intensity: f64,
    /// Turns the map about the vertical axis, in degrees.
    pub rotation_degrees: f64,
    /// The image file it was read from (`None` for a map made in code).
    pub source: Option<std::path::PathBuf>,
}

fn srgb_to_linear(c: u8) -> f64 {
    let s = f64::from(c) / 255.0;
    if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) }
}

/// The PNG decoder's error in words: a damaged chunk is named as such rather than printed
/// as the decoder's internal description of it.
fn png_words(e: &png::DecodingError) -> String {
    let text = e.to_string();
    match e {
        png::DecodingError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            "the file is cut short".into()
        }
        _ if text.contains("ChunkType") => {
            let what = text.split(':').next().unwrap_or("a bad chunk").trim().to_lowercase();
            format!("it is damaged: {what} (a part of the PNG file that the format does not know)")
        }
        _ => text,
    }
}

/// A PNG's size and linear texels (sRGB decoded), its header checked first.
///
/// Decoded with the `png` crate's memory limit raised to what the largest map allowed
/// needs (with its default of 64 MiB, a map whose rows take more than 64 MiB, such as one
/// 22 million 8-bit RGB texels wide, which the texel limit allows, is refused as "limits
/// are exceeded"), 16-bit channels cut to 8 and palettes and grey expanded. A texel whose
/// alpha is 0 once cut to 8 bits is black; alpha is otherwise ignored (the colour is the
/// colour stored).
fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<Color>), String> {
    let (width, height) = png_size(bytes)?;
    crate::limits::environment_texels(width, height)?;
    // Its buffers hold a few rows of up to 8 bytes a texel besides the image: four times
    // the largest 16-bit RGBA image allowed bounds them all.
    let most = crate::limits::MAX_ENVIRONMENT_TEXELS * 8 * 4;
    let limits = png::Limits { bytes: usize::try_from(most).unwrap_or(usize::MAX) };
    let mut decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes), limits);
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    // Chunks rayscope does not use are not unpacked: a small file's colour profile or text
    // could otherwise inflate to the limit above.
    decoder.set_ignore_iccp_chunk(true);
    decoder.set_ignore_text_chunk(true);
    let mut reader = decoder.read_info().map_err(|e| png_words(&e))?;
    let size = reader.output_buffer_size().ok_or("the decoded image would not fit in memory")?;
    let texel_count = width as usize * height as usize;
    let mut texels = crate::memory::vec_with_capacity(texel_count, crate::memory::Needed::Texels)
        .map_err(|e| e.to_string())?;
    let mut buf =
        crate::memory::vec_filled(size, 0u8, crate::memory::Needed::Decoder).map_err(|e| e.to_string())?;
    let info = reader.next_frame(&mut buf).map_err(|e| png_words(&e))?;
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("its palette could not be expanded".into()),
    };
    let (w, h) = (info.width as usize, info.height as usize);
    // The frame is the header's size, so this takes nothing more unless they differ.
    crate::memory::reserve_exact(&mut texels, w * h, crate::memory::Needed::Texels)
        .map_err(|e| e.to_string())?;
    for row in buf.chunks(info.line_size).take(h) {
        for px in row.chunks_exact(channels).take(w) {
            let (rgb, alpha) = match channels {
                1 => ([px[0]; 3], 255),
                2 => ([px[0]; 3], px[1]),
                3 => ([px[0], px[1], px[2]], 255),
                _ => ([px[0], px[1], px[2]], px[3]),
            };
            let [r, g, b] = if alpha == 0 { [0; 3] } else { rgb };
            texels.push(Color::new(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)));
        }
    }
    if texels.len() != w * h {
        return Err(format!("it holds {} of its {} texels", texels.len(), w * h));
    }
    Ok((info.width, info.height, texels))
}

impl Environment {
    /// Reads a PNG, a Radiance HDR (`.hdr`) or an OpenEXR (`.exr`) map, chosen by the
    /// file's extension; the error says what went wrong with which file.
    ///
    /// Only a regular file of at most [`MAX_ENVIRONMENT_BYTES`] is read, and the size its
    /// header claims is checked against
    /// [`MAX_ENVIRONMENT_TEXELS`](crate::limits::MAX_ENVIRONMENT_TEXELS) before anything is
    /// decoded, so a small file that claims a huge image cannot exhaust memory.
    pub fn load(path: &Path, intensity: f64, rotation_degrees: f64) -> Result<Environment, String> {
        let name = crate::limits::shorten(&path.to_string_lossy()).into_owned();
        let format = linear::Format::of(path);
        let what = format.map_or("PNG", linear::Format::name);
        let fail = |problem: String| format!("cannot read {what} {name}: {problem}");
        let bytes = crate::scene::read_regular_file(path, MAX_ENVIRONMENT_BYTES)
            .map_err(|e| fail(crate::limits::io_words(&e)))?;
        if bytes.is_empty() {
            return Err(fail("the file is empty".into()));
        }
        let (width, height, texels) = match format {
            Some(format) => linear::decode(&bytes, format).map_err(fail)?,
            None => decode_png(&bytes).map_err(fail)?,
        };
        Ok(Environment {
            width,
            height,
            texels: std::sync::Arc::new(texels),
            intensity,
            rotation_degrees,
            source: Some(path.to_owned()),
        })
    }

    /// The colour seen along the unit direction `d` (bilinear, wrapping in longitude).
    #[must_use]
    pub fn lookup(&self, d: DVec3) -> Color {
        let lon = d.x.atan2(-d.z) + self.rotation_degrees.to_radians();
        let lat = d.y.clamp(-1.0, 1.0).acos();
        let u = (lon / std::f64::consts::TAU + 0.5).rem_euclid(1.0);
        let v = lat / std::f64::consts::PI;
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let (x, y) = (u * w - 0.5, (v * h - 0.5).clamp(0.0, h - 1.0));
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |xi: f64, yi: f64| {
            let xi = (xi as i64).rem_euclid(i64::from(self.width)) as usize;
            let yi = (yi as i64).clamp(0, i64::from(self.height) - 1) as usize;
            self.texels[yi * self.width as usize + xi]
        };
        let top = texel(x0, y0) * (1.0 - fx) + texel(x0 + 1.0, y0) * fx;
        let bottom = texel(x0, y0 + 1.0) * (1.0 - fx) + texel(x0 + 1.0, y0 + 1.0) * fx;
        (top * (1.0 - fy) + bottom * fy) * self.intensity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_tone() -> Environment {
        // Top half white, bottom half red, 8 × 4.
        let texels = (0..32).map(|i| if i < 16 { Color::ONE } else { Color::new(1.0, 0.0, 0.0) }).collect();
        Environment {
            width: 8,
            height: 4,
            texels: std::sync::Arc::new(texels),
            intensity: 2.0,
            rotation_degrees: 0.0,
            source: None,
        }
    }

    #[test]
    fn up_is_the_top_row_and_down_the_bottom() {
        let e = two_tone();
        assert_eq!(e.lookup(DVec3::Y), Color::splat(2.0));
        assert_eq!(e.lookup(-DVec3::Y), Color::new(2.0, 0.0, 0.0));
    }

    #[test]
    fn the_header_size_is_read_without_decoding() {
        let mut png = PNG_SIGNATURE.to_vec();
        png.extend_from_slice(&[0, 0, 0, 13]);
        png.extend_from_slice(b"IHDR");
        png.extend_from_slice(&65535u32.to_be_bytes());
        png.extend_from_slice(&65535u32.to_be_bytes());
        assert_eq!(png_size(&png), Ok((65535, 65535)));
        assert!(png_size(&png[..20]).unwrap_err().contains("cut short"));
        assert!(png_size(b"GIF89a........").unwrap_err().contains("not a PNG file"));
        let jpeg = [0xff, 0xd8, 0xff, 0xe0, 0, 16, b'J', b'F', b'I', b'F', 0, 1];
        assert!(png_size(&jpeg).unwrap_err().ends_with("(it looks like a JPEG: convert it to PNG)"));
        assert!(png_size(b"#?RADIANCE\n").unwrap_err().ends_with("name it .hdr)"));
    }

    #[test]
    fn lookups_are_finite_everywhere() {
        let e = two_tone();
        for d in [DVec3::X, -DVec3::X, DVec3::Z, -DVec3::Z, DVec3::new(1e-300, 1.0, 0.0)] {
            assert!(e.lookup(d.normalize()).is_finite());
        }
    }
}
