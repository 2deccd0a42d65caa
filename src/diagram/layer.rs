//! Layers: parts of the diagram drawn on their own over a shared context. A new overlay
//! is one file implementing [`Layer`]; `draw.rs` calls the layers in order.

use super::DiagramOptions;
use super::canvas::Canvas;
use super::frame::Frame;
use super::plane::CrossSection;
use crate::{RayTree, Scene};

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
    /// What was asked for.
    pub options: &'a DiagramOptions,
    /// The label size.
    pub font: f32,
}

/// A part of the diagram drawn on its own.
pub(super) trait Layer {
    /// Draws the layer.
    fn draw(&self, ctx: &mut Context<'_>);
}
