//! Layers: parts of the diagram drawn on their own over a shared context. A new overlay
//! is one file implementing [`Layer`] and an entry in [`LAYERS`]; `draw.rs` builds the
//! frame, the legend and one [`Context`], then draws the layers in order, each over the
//! ones before:
//!
//! 1. [`Objects`]: each object's cut by the plane, and its name;
//! 2. [`Structure`], when [`DiagramOptions::structure`] asks for it: the boxes or cells of
//!    the acceleration structure the selected ray's query visited;
//! 3. [`Eye`]: the eye, the image plane and the pixel;
//! 4. [`Lights`]: the lights, with their areas and how far off the plane they are;
//! 5. [`OtherSamples`]: the rays of the pixel's other samples, faint;
//! 6. [`Behind`]: a dotted, crossed-out line from a hit to each light behind its surface
//!    (no shadow ray is cast to it), once the step has reached that decision;
//! 7. [`Rays`]: the rays, in spawn order, as far as the step has revealed them, with their
//!    labels; it records where each went in [`Context::drawn`].
//!
//! The legend, the sample insets, the scale bar, the labels and the caption come after,
//! in `draw.rs`: they are placed around what the layers drew.

use super::behind::Behind;
use super::canvas::Canvas;
use super::draw::Progress;
use super::eye::Eye;
use super::frame::Frame;
use super::insets::OtherSamples;
use super::lights::Lights;
use super::objects::Objects;
use super::plane::CrossSection;
use super::rays::Rays;
use super::section::Section;
use super::structure::Structure;
use super::{DiagramOptions, DrawnRay};
use crate::raytree::PixelTrace;
use crate::{RayTree, Scene};
use glam::{DVec2, DVec3};

/// What a layer draws with.
pub(super) struct Context<'a> {
    /// The drawing surface.
    pub canvas: &'a mut Canvas,
    /// Plane coordinates to pixels.
    pub frame: &'a Frame,
    /// The cross-section plane.
    pub plane: &'a CrossSection,
    /// The scene as traced.
    pub scene: &'a Scene,
    /// The tree drawn.
    pub tree: &'a RayTree,
    /// The whole pixel the tree is a sample of, when drawn as one ([`super::draw_pixel`]).
    pub pixel: Option<&'a PixelTrace>,
    /// What was asked for.
    pub options: &'a DiagramOptions,
    /// What the step has revealed about each ray.
    pub progress: &'a Progress,
    /// Each object's cut by the plane, in the scene's order.
    pub sections: &'a [Section],
    /// Distances from the plane up to this are taken as lying in it (world units).
    pub tolerance: f64,
    /// The label size.
    pub font: f32,
    /// Where each ray was drawn, in drawing order (filled by [`Rays`]).
    pub drawn: Vec<DrawnRay>,
}

impl Context<'_> {
    /// The output pixel of 3D point `p`, projected onto the plane.
    pub fn px(&self, p: DVec3) -> DVec2 {
        self.frame.pixel_of(self.plane.project(p))
    }
}

/// A part of the diagram drawn on its own.
pub(super) trait Layer {
    /// Draws the layer.
    fn draw(&self, ctx: &mut Context<'_>);
}

/// The layers, bottom to top.
pub(super) const LAYERS: [&dyn Layer; 7] =
    [&Objects, &Structure, &Eye, &Lights, &OtherSamples, &Behind, &Rays];
