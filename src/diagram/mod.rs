//! The 2D cross-section view: a pixel's ray tree drawn step by step, like a lecturer's
//! whiteboard drawing of eye, screen, circles and rays.
//!
//! `(scene, ray tree, plane, step, style, size) -> Pixmap`, drawn with tiny-skia and labelled
//! with an embedded font; no GUI crate. Step `k` shows the state after the first `k` events
//! of the tree's log (step 0: the scene and the eye only; the last step, `events.len()`:
//! the whole tree with returned colours), with the `k`-th event highlighted and described.

mod behind;
pub(crate) mod canvas;
mod caption;
mod clip;
mod draw;
mod eye;
mod frame;
mod insets;
mod layer;
mod legend;
mod lights;
mod objects;
pub mod plane;
mod rays;
pub mod section;
pub(crate) mod slide;
mod structure;

pub use caption::caption;
pub use draw::kind_color;
pub use plane::{CrossSection, PlaneChoice};

use crate::raytree::{PixelTrace, RayId, RayTree};
use crate::{Image, Scene};
use glam::DVec2;
use tiny_skia::Pixmap;

/// What to draw and how big.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagramOptions {
    /// The cross-section plane.
    pub plane: PlaneChoice,
    /// Events shown: 0 to `tree.events.len()`.
    pub step: usize,
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// Frame the whole scene instead of what the rays meet.
    pub whole_scene: bool,
    /// A ray to highlight (the app's selection).
    pub selected: Option<RayId>,
    /// Magnification about the centre of the view (1: the automatic framing).
    pub zoom: f64,
    /// Shift of the view, in output pixels.
    pub pan: [f64; 2],
    /// What the automatic framing fits: the whole tree, or what the current step is about.
    pub framing: Framing,
    /// The plane rectangle to fit instead (`[min x, min y, max x, max y]`, as
    /// [`Drawing::content`] gives it): the app passes a blend of two steps' rectangles to
    /// move smoothly from one to the next.
    pub view: Option<[f64; 4]>,
    /// How much legend to draw.
    pub legend: LegendMode,
    /// Magnification of the text (1: sized for a screen; slides and projectors want more).
    pub text_scale: f64,
    /// Draw the acceleration structure as the selected ray met it: the boxes or grid cells
    /// its query visited, cut by the plane, in visiting order.
    pub structure: bool,
}

/// The height in pixels of a diagram's labels at [`DiagramOptions::text_scale`] 1, for an
/// image `height` pixels high: a 50th of it, from 11 to 18 pixels.
#[must_use]
pub fn label_size(height: u32) -> f64 {
    (f64::from(height) / 50.0).clamp(11.0, 18.0)
}

/// What the diagram's automatic framing fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Framing {
    /// Every ray of the tree (and the eye), the same at every step.
    #[default]
    Tree,
    /// What the current step is about: the ray of its event, where it came from, what it
    /// met and the rays it has spawned so far. Step 0 frames the tree.
    Step,
}

/// How much of the legend is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendMode {
    /// Every ray colour, the plane and the objects it misses.
    #[default]
    Full,
    /// One row: the ray kinds drawn so far and the step.
    Compact,
    /// None.
    Hidden,
}

impl Default for DiagramOptions {
    fn default() -> Self {
        DiagramOptions {
            plane: PlaneChoice::Incidence,
            step: usize::MAX,
            width: 1280,
            height: 800,
            whole_scene: false,
            selected: None,
            zoom: 1.0,
            pan: [0.0, 0.0],
            framing: Framing::Tree,
            view: None,
            legend: LegendMode::Full,
            text_scale: 1.0,
            structure: false,
        }
    }
}

/// Why a diagram could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DiagramError {
    /// The requested step is past the end of the log.
    #[error("step {step} does not exist: this tree has steps 0 to {last}")]
    NoSuchStep {
        /// Requested.
        step: usize,
        /// The last step.
        last: usize,
    },
    /// The requested sample does not exist.
    #[error("sample {sample} does not exist: {}", crate::limits::sample_range(*count))]
    NoSuchSample {
        /// Requested.
        sample: usize,
        /// Samples of the pixel.
        count: usize,
    },
    /// The size is zero or too large.
    #[error(
        "diagram size {0}x{1}: each side must be between {min} and {max} pixels",
        min = crate::limits::MIN_DIAGRAM_SIDE,
        max = crate::limits::MAX_DIAGRAM_SIDE
    )]
    BadSize(u32, u32),
    /// The memory for the drawing could not be had (the size itself is within the limits).
    #[error(
        "cannot allocate the {0}x{1} drawing: not enough memory (give a lower --size, or a smaller render)"
    )]
    Allocation(u32, u32),
    /// The render scaled to the diagram's height, and the diagram beside it, make a slide too
    /// wide to draw.
    #[error(
        "--side-by-side: the {render_width}x{render_height} render, scaled to the diagram's height of \
         {height}, and the diagram beside it make a slide {width} pixels wide, more than the limit of \
         {max}; give a lower --size, or render a less wide image (--width, --height)",
        max = crate::limits::MAX_SLIDE_WIDTH
    )]
    SlideTooWide {
        /// The slide's width.
        width: u64,
        /// The diagram's height.
        height: u32,
        /// The render's width.
        render_width: u32,
        /// The render's height.
        render_height: u32,
    },
}

/// The width of the slide [`side_by_side`] draws for a `render` (width, height) and a
/// `diagram` of that size, or the error if it is over [`MAX_SLIDE_WIDTH`]
/// (crate::limits::MAX_SLIDE_WIDTH). Cheap: check it before rendering.
pub fn slide_width(render: (u32, u32), diagram: (u32, u32)) -> Result<u32, DiagramError> {
    let scaled = (f64::from(render.0) * f64::from(diagram.1) / f64::from(render.1.max(1))).round() as u64;
    let width = scaled + u64::from(diagram.0);
    u32::try_from(width).ok().filter(|&w| w <= crate::limits::MAX_SLIDE_WIDTH).ok_or(
        DiagramError::SlideTooWide {
            width,
            height: diagram.1,
            render_width: render.0,
            render_height: render.1,
        },
    )
}

/// Number of steps of a tree: one per event, plus step 0 (before any event).
#[must_use]
pub fn step_count(tree: &RayTree) -> usize {
    tree.events.len() + 1
}

/// Where a ray was drawn, in output pixels (for picking rays with the mouse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnRay {
    /// The ray.
    pub id: RayId,
    /// Its start.
    pub start: DVec2,
    /// Its end as drawn (the hit, the light, the edge of the view, or the tip of its arrow).
    pub end: DVec2,
}

impl DrawnRay {
    /// Distance from `p` to the drawn segment, in pixels.
    #[must_use]
    pub fn distance_to(&self, p: DVec2) -> f64 {
        let d = self.end - self.start;
        let t = if d.length_squared() > 0.0 {
            ((p - self.start).dot(d) / d.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (self.start + d * t - p).length()
    }
}

/// A drawn step and where its rays are.
pub struct Drawing {
    /// The image.
    pub pixmap: Pixmap,
    /// The rays drawn, in drawing order.
    pub rays: Vec<DrawnRay>,
    /// The plane rectangle the framing fitted (`[min x, min y, max x, max y]`, before the
    /// margin, zoom and pan): what [`DiagramOptions::view`] takes back.
    pub content: [f64; 4],
    /// Pixels per world unit as drawn.
    pub scale: f64,
    frame: frame::Frame,
}

impl Drawing {
    /// The plane point (world units, in the cross-section's own axes) under output pixel `p`.
    #[must_use]
    pub fn to_plane(&self, p: DVec2) -> DVec2 {
        let f = &self.frame;
        DVec2::new(f.min.x + (p.x - f.area.0) / f.scale, f.max.y - (p.y - f.area.1) / f.scale)
    }

    /// The output pixel of plane point `p`.
    #[must_use]
    pub fn to_pixel(&self, p: DVec2) -> DVec2 {
        self.frame.pixel_of(p)
    }

    /// The drawn ray nearest to `p` within `tolerance` pixels.
    #[must_use]
    pub fn ray_at(&self, p: DVec2, tolerance: f64) -> Option<RayId> {
        ray_at(&self.rays, p, tolerance)
    }
}

/// Of the drawn `rays`, the one nearest to `p` within `tolerance` pixels (what a click on
/// the diagram selects).
#[must_use]
pub fn ray_at(rays: &[DrawnRay], p: DVec2, tolerance: f64) -> Option<RayId> {
    rays.iter()
        .map(|r| (r.distance_to(p), r.id))
        .filter(|(d, _)| *d <= tolerance)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// Draws step `options.step` (the last step if `usize::MAX`).
pub fn draw(scene: &Scene, tree: &RayTree, options: &DiagramOptions) -> Result<Pixmap, DiagramError> {
    draw_with_layout(scene, tree, options).map(|d| d.pixmap)
}

/// [`draw`], also returning where each ray was drawn.
pub fn draw_with_layout(
    scene: &Scene,
    tree: &RayTree,
    options: &DiagramOptions,
) -> Result<Drawing, DiagramError> {
    let options = checked(tree, options)?;
    let plane = CrossSection::choose(scene, tree, options.plane);
    draw::draw(scene, tree, None, &plane, &options)
        .ok_or(DiagramError::Allocation(options.width, options.height))
}

/// The options with the step resolved (`usize::MAX`: the last), or what is wrong with them.
fn checked(tree: &RayTree, options: &DiagramOptions) -> Result<DiagramOptions, DiagramError> {
    let last = tree.events.len();
    let step = if options.step == usize::MAX { last } else { options.step };
    if step > last {
        return Err(DiagramError::NoSuchStep { step, last });
    }
    let (w, h) = (options.width, options.height);
    if crate::limits::diagram_side(w).is_err() || crate::limits::diagram_side(h).is_err() {
        return Err(DiagramError::BadSize(w, h));
    }
    Ok(DiagramOptions { step, ..options.clone() })
}

/// Draws sample `sample` of a traced pixel like [`draw_with_layout`], and, when the pixel
/// has several samples, what they share: the sample positions inside the pixel (regular,
/// random and stratified look different at a glance), the lens points, the other samples'
/// primary rays, and the spread of the shadow rays to area lights.
pub fn draw_pixel(
    scene: &Scene,
    trace: &PixelTrace,
    sample: usize,
    options: &DiagramOptions,
) -> Result<Drawing, DiagramError> {
    let count = trace.samples.len();
    let tree = trace.sample(sample).ok_or(DiagramError::NoSuchSample { sample, count })?;
    let options = checked(tree, options)?;
    let plane = CrossSection::choose(scene, tree, options.plane);
    draw::draw(scene, tree, Some(trace), &plane, &options)
        .ok_or(DiagramError::Allocation(options.width, options.height))
}

/// The plane rectangle the automatic framing of `options` fits for sample `sample`
/// (`[min x, min y, max x, max y]`), without drawing: what [`DiagramOptions::view`] blends
/// between when the app moves smoothly from one step to the next.
pub fn content(
    scene: &Scene,
    trace: &PixelTrace,
    sample: usize,
    options: &DiagramOptions,
) -> Result<[f64; 4], DiagramError> {
    let count = trace.samples.len();
    let tree = trace.sample(sample).ok_or(DiagramError::NoSuchSample { sample, count })?;
    let options = checked(tree, options)?;
    let plane = CrossSection::choose(scene, tree, options.plane);
    let sections = draw::sections_of(scene, tree, &plane);
    let progress = draw::Progress::after(tree, options.step);
    Ok(draw::bounds(&draw::framing_points(scene, tree, &plane, &options, &progress, &sections)))
}

/// The lecture's slide layout: the render with the pixel marked, beside the diagram.
pub fn side_by_side(
    scene: &Scene,
    trace: &PixelTrace,
    sample: usize,
    image: &Image,
    options: &DiagramOptions,
) -> Result<Pixmap, DiagramError> {
    let width = slide_width((image.width, image.height), (options.width, options.height))?;
    let diagram = draw_pixel(scene, trace, sample, options)?.pixmap;
    slide::beside(image, trace.pixel, &diagram).ok_or(DiagramError::Allocation(width, options.height))
}
