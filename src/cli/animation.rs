//! Animated GIFs of diagram steps, for slides.

use anyhow::{Context, Result};
use std::fs::File;
use std::path::Path;
use tiny_skia::Pixmap;

/// Hundredths of a second each step stays on screen; the last step stays longer.
const STEP_DELAY: u16 = 90;
const LAST_DELAY: u16 = 400;

/// Writes `frames` (all the same size) as a looping GIF at `path`.
pub fn write_gif(path: &Path, frames: &[Pixmap]) -> Result<()> {
    let Some(first) = frames.first() else { return Ok(()) };
    let (w, h) = (u16::try_from(first.width()), u16::try_from(first.height()));
    let (Ok(w), Ok(h)) = (w, h) else { anyhow::bail!("a GIF is at most 65535 pixels on a side") };
    let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut encoder = gif::Encoder::new(file, w, h, &[]).context("cannot start the GIF")?;
    encoder.set_repeat(gif::Repeat::Infinite).context("cannot write the GIF")?;
    for (i, pixmap) in frames.iter().enumerate() {
        let mut rgba = pixmap.data().to_vec(); // opaque, so premultiplied = straight RGBA
        let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
        frame.delay = if i + 1 == frames.len() { LAST_DELAY } else { STEP_DELAY };
        encoder.write_frame(&frame).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}
