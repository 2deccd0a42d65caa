//! One lesson step as a 1920x1080 slide: the render with the pixel ringed, the step's
//! diagram, and the narration and question set as text, ready for a projector.

use super::ResolvedStep;
use super::markdown::{self, Block, BlockKind, Style};
use crate::Image;
use crate::diagram::canvas::{Canvas, Face, Rgba};
use crate::diagram::{self, DiagramError, DiagramOptions};
use glam::DVec2;
use tiny_skia::Pixmap;

/// Slide width in pixels.
pub const SLIDE_WIDTH: u32 = 1920;
/// Slide height in pixels.
pub const SLIDE_HEIGHT: u32 = 1080;

const BACKGROUND: Rgba = [252, 252, 250, 255];
const INK: Rgba = [28, 30, 36, 255];
const MUTED: Rgba = [96, 100, 112, 255];
const EMPHASIS: Rgba = [40, 60, 150, 255];
const CODE: Rgba = [150, 40, 60, 255];
const QUESTION: Rgba = [150, 70, 0, 255];
const MARGIN: f32 = 48.0;
/// Where the header ends and the content starts.
const TOP: f32 = 136.0;
/// The left column (render above, text below).
const LEFT_WIDTH: f32 = 760.0;
const RENDER_HEIGHT: f32 = 470.0;
/// The diagram's box.
const DIAGRAM: (u32, u32, u32, u32) = (856, 136, 1016, 908);
/// Text sizes tried, largest first, until the narration and question fit.
const SIZES: [f32; 7] = [30.0, 28.0, 26.0, 24.0, 22.0, 20.0, 18.0];

/// The words of a slide besides the step itself.
#[derive(Debug, Clone, Copy)]
pub struct SlideHeader<'a> {
    /// The lesson's title.
    pub lesson: &'a str,
    /// Steps in the lesson.
    pub steps: usize,
}

/// Why a slide could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SlideError {
    /// The diagram of the step failed.
    #[error("the step's diagram: {0}")]
    Diagram(#[from] DiagramError),
    /// The pixels could not be allocated.
    #[error("cannot allocate a {SLIDE_WIDTH}x{SLIDE_HEIGHT} slide")]
    Allocation,
    /// The PNG encoder failed.
    #[error("cannot encode the slide as PNG: {0}")]
    Encode(String),
}

/// A piece of a laid-out line.
struct Piece {
    x: f32,
    text: String,
    style: Style,
}

/// A laid-out line: pieces, and where it sits below the top of the text.
struct Line {
    y: f32,
    pieces: Vec<Piece>,
}

fn face(style: Style) -> Face {
    if style.code { Face::Mono } else { Face::Sans }
}

/// Lays `blocks` out in `width` pixels at `size`; returns the lines and the height used.
fn layout(c: &Canvas, blocks: &[Block], size: f32, width: f32) -> (Vec<Line>, f32) {
    let line_height = (size * 1.32).round();
    let gap = (size * 0.55).round();
    let mut lines = Vec::new();
    let mut y = 0.0;
    for (i, block) in blocks.iter().enumerate() {
        if i > 0 {
            y += gap;
        }
        let (indent, marker) = match block.kind {
            BlockKind::Item { number: 0, depth } => (size * 1.2 * depth as f32, Some("•".to_owned())),
            BlockKind::Item { number, depth } => (size * 1.6 * depth as f32, Some(format!("{number}."))),
            _ => (0.0, None),
        };
        let mut line = Line { y, pieces: Vec::new() };
        if let Some(m) = marker {
            let (mw, _) = c.measure(&m, size);
            line.pieces.push(Piece { x: indent - mw - size * 0.4, text: m, style: Style::default() });
        }
        let mut x = indent;
        let new_line = |lines: &mut Vec<Line>, line: &mut Line, y: &mut f32, x: &mut f32| {
            *y += line_height;
            lines.push(std::mem::replace(line, Line { y: *y, pieces: Vec::new() }));
            *x = indent;
        };
        let code_block = block.kind == BlockKind::Code;
        let mut word: Vec<(String, Style)> = Vec::new();
        // Puts a word on the line, or on a new line if it does not fit (a word wider than
        // the whole width is cut short).
        let place =
            |lines: &mut Vec<Line>, line: &mut Line, y: &mut f32, x: &mut f32, word: Vec<(String, Style)>| {
                if word.is_empty() {
                    return;
                }
                let width_of = |w: &[(String, Style)]| -> f32 {
                    let n = w.len();
                    w.iter()
                        .enumerate()
                        .map(|(i, (t, st))| {
                            let t = if i + 1 == n { t.trim_end() } else { t.as_str() };
                            c.measure_in(face(*st), t, size).0
                        })
                        .sum()
                };
                let w = width_of(&word);
                if *x > indent && *x + w > width {
                    new_line(lines, line, y, x);
                }
                for (i, (text, style)) in word.into_iter().enumerate() {
                    let f = face(style);
                    let text = if i == 0 && *x <= indent { text.trim_start().to_owned() } else { text };
                    let text =
                        if w > width - indent { c.fit_in(f, &text, size, width - indent) } else { text };
                    let (advance, _) = c.measure_in(f, &text, size);
                    line.pieces.push(Piece { x: *x, text, style });
                    *x += advance;
                }
            };
        for (r, run) in block.runs.iter().enumerate() {
            if code_block {
                if r > 0 {
                    new_line(&mut lines, &mut line, &mut y, &mut x);
                }
                let text = c.fit_in(Face::Mono, &run.text, size, width - indent);
                line.pieces.push(Piece { x, text, style: run.style });
                continue;
            }
            // Pieces split after each space; a word is the pieces up to a space, so that
            // `(` and the code that follows it stay together.
            for piece in run.text.split_inclusive(' ') {
                word.push((piece.to_owned(), run.style));
                if piece.ends_with(' ') {
                    place(&mut lines, &mut line, &mut y, &mut x, std::mem::take(&mut word));
                }
            }
        }
        place(&mut lines, &mut line, &mut y, &mut x, std::mem::take(&mut word));
        y += line_height;
        lines.push(line);
    }
    (lines, y)
}

fn draw_lines(c: &mut Canvas, lines: &[Line], origin: (f32, f32), size: f32, base: Rgba) {
    for line in lines {
        for p in &line.pieces {
            let color = match p.style {
                s if s.code => CODE,
                s if s.emphasis && !s.strong => EMPHASIS,
                _ => base,
            };
            let (x, y) = (origin.0 + p.x, origin.1 + line.y);
            c.text_in(face(p.style), x, y, &p.text, size, color);
            if p.style.strong {
                // A faux bold: the face has no bold cut.
                c.text_in(face(p.style), x + (size / 30.0).max(0.6), y, &p.text, size, color);
            }
        }
    }
}

/// The slide of `step`: header, render, diagram (the step's own plane, event and
/// highlighted ray) and narration with the question below it.
pub fn draw(step: &ResolvedStep, header: SlideHeader<'_>, image: &Image) -> Result<Pixmap, SlideError> {
    let mut c = Canvas::new(SLIDE_WIDTH, SLIDE_HEIGHT, BACKGROUND).ok_or(SlideError::Allocation)?;
    // Header: the lesson, the step's title, where in the lesson we are.
    let width = SLIDE_WIDTH as f32 - 2.0 * MARGIN;
    let counter = format!("step {} of {}", step.index + 1, header.steps);
    let (cw, _) = c.measure(&counter, 26.0);
    let lesson = c.fit(header.lesson, 26.0, width - cw - 40.0);
    c.text(MARGIN, 30.0, &lesson, 26.0, MUTED);
    c.text(SLIDE_WIDTH as f32 - MARGIN - cw, 30.0, &counter, 26.0, MUTED);
    let title = c.fit(&step.title, 44.0, width);
    c.text_in(Face::Sans, MARGIN, 64.0, &title, 44.0, INK);
    c.text_in(Face::Sans, MARGIN + 1.0, 64.0, &title, 44.0, INK);
    c.rect(MARGIN, TOP - 18.0, width, 2.0, [210, 212, 218, 255]);

    // The render, as large as its box allows, the pixel ringed.
    let (iw, ih) = (image.width.max(1), image.height.max(1));
    let scale = f64::from(LEFT_WIDTH / iw as f32).min(f64::from(RENDER_HEIGHT / ih as f32));
    let rh = (f64::from(ih) * scale) as f32;
    c.rect(MARGIN - 1.0, TOP - 1.0, (f64::from(iw) * scale) as f32 + 2.0, rh + 2.0, [200, 200, 206, 255]);
    diagram::slide::place_image(
        &mut c,
        image,
        step.trace.pixel,
        DVec2::new(f64::from(MARGIN), f64::from(TOP)),
        scale,
    )
    .ok_or(SlideError::Allocation)?;

    // The diagram of exactly this step.
    let (dx, dy, dw, dh) = DIAGRAM;
    let options = DiagramOptions {
        plane: step.plane,
        step: step.step,
        width: dw,
        height: dh,
        selected: step.highlight,
        // As the app shows a step: framed on what it is about, with the compact legend.
        framing: diagram::Framing::Step,
        legend: diagram::LegendMode::Compact,
        text_scale: 1.3,
        ..DiagramOptions::default()
    };
    let drawn = diagram::draw_pixel(&step.scene, &step.trace, step.sample, &options)?;
    c.rect(dx as f32 - 1.0, dy as f32 - 1.0, dw as f32 + 2.0, dh as f32 + 2.0, [200, 200, 206, 255]);
    c.pixmap.draw_pixmap(
        dx as i32,
        dy as i32,
        drawn.pixmap.as_ref(),
        &tiny_skia::PixmapPaint::default(),
        tiny_skia::Transform::identity(),
        None,
    );

    // Narration and question, at the largest size at which both fit.
    let top = TOP + rh + 30.0;
    let room = SLIDE_HEIGHT as f32 - 36.0 - top;
    let mut narration = markdown::blocks(&step.narration);
    if let Some(intro) = &step.intro {
        let mut all = markdown::blocks(intro);
        all.append(&mut narration);
        narration = all;
    }
    let mut question = step.question.as_deref().map(markdown::blocks).unwrap_or_default();
    if let Some(first) = question.first_mut() {
        let style = Style { strong: true, ..Style::default() };
        first.runs.insert(0, markdown::Run { text: "Question: ".into(), style });
    }
    let fit = |size: f32| {
        let (n, nh) = layout(&c, &narration, size, LEFT_WIDTH);
        let (q, qh) = layout(&c, &question, size, LEFT_WIDTH - 32.0);
        let total = if question.is_empty() { nh } else { nh + size * 1.1 + qh + 24.0 };
        (n, nh, q, qh, total)
    };
    let size = SIZES.iter().copied().find(|&s| fit(s).4 <= room).unwrap_or(SIZES[SIZES.len() - 1]);
    let (n, nh, q, qh, _) = fit(size);
    let visible = |lines: Vec<Line>, limit: f32| -> Vec<Line> {
        let line_height = (size * 1.32).round();
        lines.into_iter().filter(|l| l.y + line_height <= limit).collect()
    };
    let n = visible(n, room);
    draw_lines(&mut c, &n, (MARGIN, top), size, INK);
    if !question.is_empty() {
        let qy = top + nh + size * 1.1;
        let height = (qh + 20.0).min(SLIDE_HEIGHT as f32 - 24.0 - qy);
        if height > size {
            c.rect(MARGIN, qy - 10.0, LEFT_WIDTH, height, [253, 243, 226, 255]);
            c.rect(MARGIN, qy - 10.0, 5.0, height, QUESTION);
            let q = visible(q, height - 10.0);
            draw_lines(&mut c, &q, (MARGIN + 20.0, qy), size, QUESTION);
        }
    }
    Ok(c.pixmap)
}
