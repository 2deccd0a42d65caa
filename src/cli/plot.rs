//! Charts with plotters, to PNG (through tiny-skia) or SVG: what `bench --clouds` and
//! `study` share.

use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A drawing area of any backend.
pub type Area<'a, DB> = DrawingArea<DB, Shift>;

/// Registers the chart font (the UI font rayscope already carries).
fn font() -> Result<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| anyhow::anyhow!("cannot load the chart font"))
}

/// A `w × h` chart drawn by `draw`, as PNG bytes.
pub fn png(w: u32, h: u32, draw: impl FnOnce(Area<'_, BitMapBackend<'_>>) -> Result<()>) -> Result<Vec<u8>> {
    font()?;
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area())?;
    let mut pixmap = rayscope::image::try_pixmap(w, h).context("cannot allocate the chart")?;
    for (dst, src) in pixmap.pixels_mut().iter_mut().zip(rgb.chunks_exact(3)) {
        if let Some(p) = tiny_skia::PremultipliedColorU8::from_rgba(src[0], src[1], src[2], 255) {
            *dst = p;
        }
    }
    rayscope::image::encode_pixmap_png(&pixmap).context("cannot encode the chart")
}

/// The same chart as SVG text.
pub fn svg(w: u32, h: u32, draw: impl FnOnce(Area<'_, SVGBackend<'_>>) -> Result<()>) -> Result<String> {
    font()?;
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area())?;
    Ok(svg)
}

/// A plotters error as an `anyhow` one.
pub fn fail(e: &dyn std::fmt::Debug) -> anyhow::Error {
    anyhow::anyhow!("cannot draw the chart: {e:?}")
}

/// Distinct series colours.
pub const COLORS: [RGBColor; 6] = [
    RGBColor(200, 40, 40),
    RGBColor(230, 140, 0),
    RGBColor(30, 100, 220),
    RGBColor(20, 150, 80),
    RGBColor(120, 40, 160),
    RGBColor(90, 90, 90),
];
