//! Animated GIFs of diagram steps, for slides.

use std::io::{self, Write};
use tiny_skia::Pixmap;

/// Hundredths of a second each step stays on screen; the last step stays longer.
const STEP_DELAY: u16 = 90;
const LAST_DELAY: u16 = 400;

/// Writes `frames` (all the same size) as a looping GIF to `out`.
pub fn write_gif(out: &mut dyn Write, frames: &[Pixmap]) -> io::Result<()> {
    let Some(first) = frames.first() else { return Ok(()) };
    let (w, h) = (u16::try_from(first.width()), u16::try_from(first.height()));
    let (Ok(w), Ok(h)) = (w, h) else {
        return Err(io::Error::other("a GIF is at most 65535 pixels on a side"));
    };
    let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(io::Error::other)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(io::Error::other)?;
    for (i, pixmap) in frames.iter().enumerate() {
        let mut rgba = pixmap.data().to_vec(); // opaque, so premultiplied = straight RGBA
        let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
        frame.delay = if i + 1 == frames.len() { LAST_DELAY } else { STEP_DELAY };
        encoder.write_frame(&frame).map_err(io::Error::other)?;
    }
    // The trailer is written when the encoder is dropped; finish it here to see errors.
    encoder.into_inner().map(|_| ()).map_err(io::Error::other)
}
