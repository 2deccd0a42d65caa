//! The 2D cross-section view: a pixel's ray tree drawn step by step, like a lecturer's
//! whiteboard drawing of eye, screen, circles and rays.
//!
//! `(scene, ray tree, plane, step, style, size) -> Pixmap`, drawn with tiny-skia and labelled
//! with an embedded font; no GUI crate. Step `k` shows the state after the first `k` events
//! of the tree's log (step 0: the scene and the eye only; the last step, `events.len()`:
//! the whole tree with returned colours), with the `k`-th event highlighted and described.

mod canvas;
mod caption;
mod draw;
mod frame;
mod legend;
pub mod plane;
pub mod section;
mod slide;

pub use caption::caption;
pub use plane::{CrossSection, PlaneChoice};

use crate::raytree::RayTree;
use crate::{Image, Scene};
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
}

impl Default for DiagramOptions {
    fn default() -> Self {
        DiagramOptions {
            plane: PlaneChoice::Incidence,
            step: usize::MAX,
            width: 1280,
            height: 800,
            whole_scene: false,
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
    /// The size is zero or too large.
    #[error("diagram size {0}x{1}: each side must be between 64 and 8192 pixels")]
    BadSize(u32, u32),
}

/// Number of steps of a tree: one per event, plus step 0 (before any event).
#[must_use]
pub fn step_count(tree: &RayTree) -> usize {
    tree.events.len() + 1
}

/// Draws step `options.step` (clamped to the last step if `usize::MAX`).
pub fn draw(scene: &Scene, tree: &RayTree, options: &DiagramOptions) -> Result<Pixmap, DiagramError> {
    let last = tree.events.len();
    let step = if options.step == usize::MAX { last } else { options.step };
    if step > last {
        return Err(DiagramError::NoSuchStep { step, last });
    }
    let (w, h) = (options.width, options.height);
    if !(64..=8192).contains(&w) || !(64..=8192).contains(&h) {
        return Err(DiagramError::BadSize(w, h));
    }
    let plane = CrossSection::choose(scene, tree, options.plane);
    draw::draw(scene, tree, &plane, step, w, h, options.whole_scene).ok_or(DiagramError::BadSize(w, h))
}

/// The lecture's slide layout: the render with the pixel marked, beside the diagram.
pub fn side_by_side(
    scene: &Scene,
    tree: &RayTree,
    image: &Image,
    options: &DiagramOptions,
) -> Result<Pixmap, DiagramError> {
    let diagram = draw(scene, tree, options)?;
    slide::beside(image, tree.pixel, &diagram).ok_or(DiagramError::BadSize(options.width, options.height))
}
