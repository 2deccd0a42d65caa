//! Animated GIFs of diagram steps, for slides.

use std::io::{self, Write};
use tiny_skia::Pixmap;

/// Hundredths of a second each step stays on screen; the last step stays longer.
const STEP_DELAY: u16 = 90;
const LAST_DELAY: u16 = 400;

/// The most steps `--gif` animates: at 0.9 s a step, over a quarter of an hour.
pub const MAX_GIF_FRAMES: usize = 1000;

/// The frames of a GIF, each quantised and compressed as soon as it is added, so that
/// memory holds one full-size image at a time however many steps there are.
#[derive(Default)]
pub struct GifFrames {
    size: Option<(u16, u16)>,
    frames: Vec<gif::Frame<'static>>,
}

impl GifFrames {
    /// Adds `pixmap` (the same size as the frames before it) as the next frame.
    pub fn push(&mut self, pixmap: &Pixmap) -> io::Result<()> {
        let (Ok(w), Ok(h)) = (u16::try_from(pixmap.width()), u16::try_from(pixmap.height())) else {
            return Err(io::Error::other("a GIF is at most 65535 pixels on a side"));
        };
        if self.size.is_some_and(|size| size != (w, h)) {
            return Err(io::Error::other("the frames of a GIF must all be the same size"));
        }
        self.size = Some((w, h));
        // The quantiser and the compressor allocate out of reach and abort (or panic) where
        // memory runs out: room for the copy below, the indexed image and its code (which
        // may come out longer than the image) is tried first.
        let bytes = pixmap.data().len();
        let texels = bytes / 4;
        let oom =
            |e: rayscope::memory::OutOfMemory| io::Error::new(io::ErrorKind::OutOfMemory, e.to_string());
        let mut rgba =
            rayscope::memory::vec_with_capacity(bytes, rayscope::memory::Needed::GifFrame).map_err(oom)?;
        rayscope::memory::room_for(texels.saturating_mul(3), rayscope::memory::Needed::GifFrame)
            .map_err(oom)?;
        rgba.extend_from_slice(pixmap.data()); // opaque, so premultiplied = straight RGBA
        let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
        frame.delay = STEP_DELAY;
        frame.make_lzw_pre_encoded();
        self.frames.push(frame);
        Ok(())
    }

    /// Writes the frames as a looping GIF to `out`; the last one stays longer.
    pub fn write(&mut self, out: &mut dyn Write) -> io::Result<()> {
        let Some((w, h)) = self.size else { return Ok(()) };
        if let Some(last) = self.frames.last_mut() {
            last.delay = LAST_DELAY;
        }
        let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(io::Error::other)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(io::Error::other)?;
        // The mark that lets a later run replace this file (and nothing else of that name).
        encoder
            .write_raw_extension(gif::Extension::Comment.into(), &[rayscope::output::GIF_COMMENT])
            .map_err(io::Error::other)?;
        for frame in &self.frames {
            encoder.write_lzw_pre_encoded_frame(frame).map_err(io::Error::other)?;
        }
        // The trailer is written when the encoder is dropped; finish it here to see errors.
        encoder.into_inner().map(|_| ()).map_err(io::Error::other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, rgb: [u8; 3]) -> Pixmap {
        let mut p = Pixmap::new(w, h).unwrap();
        p.fill(tiny_skia::Color::from_rgba8(rgb[0], rgb[1], rgb[2], 255));
        p
    }

    #[test]
    fn frames_compressed_one_by_one_decode_as_the_steps_they_were() {
        let colours = [[200, 30, 30], [30, 200, 30], [30, 30, 200]];
        let mut frames = GifFrames::default();
        for c in colours {
            frames.push(&solid(40, 24, c)).unwrap();
        }
        assert!(frames.push(&solid(41, 24, [0, 0, 0])).is_err(), "a frame of another size");
        let mut bytes = Vec::new();
        frames.write(&mut bytes).unwrap();

        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes.as_slice()).unwrap();
        assert_eq!((decoder.width(), decoder.height()), (40, 24));
        let mut seen = Vec::new();
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            let px = &frame.buffer[..3];
            seen.push(([px[0], px[1], px[2]], frame.delay));
        }
        assert_eq!(seen.len(), 3);
        for (i, ((got, delay), want)) in seen.iter().zip(colours).enumerate() {
            let close = got.iter().zip(want).all(|(g, w)| g.abs_diff(w) <= 8);
            assert!(close, "frame {i}: {got:?}, drawn as {want:?}");
            assert_eq!(*delay, if i == 2 { LAST_DELAY } else { STEP_DELAY });
        }
    }
}
