//! Lights behind a surface: where the event log says a hit faces away from a light (so no
//! shadow ray is cast), a faint dotted line from the hit towards the light, crossed out
//! near the hit, as a lecturer would mark a shadow ray that is not needed.

use super::layer::{Context, Layer};
use crate::raytree::Event;

/// The grey of a line that is not a ray (the legend's swatch too).
pub(super) const NOT_CAST: [u8; 4] = [120, 120, 130, 170];
/// The dots of that line (the legend draws its swatch alike).
pub(super) const NOT_CAST_DASH: &[f32] = &[2.0, 5.0];

/// Draws each light-behind decision the step has reached.
pub(super) struct Behind;

impl Layer for Behind {
    fn draw(&self, ctx: &mut Context<'_>) {
        let shown = ctx.options.step.min(ctx.tree.events.len());
        let decisions: Vec<(usize, usize)> =
            ctx.tree.events[..shown].iter().filter_map(Event::light_behind).map(|(r, l, _)| (r, l)).collect();
        let last = decisions.len().saturating_sub(1);
        for (i, (ray, light)) in decisions.into_iter().enumerate() {
            let (Some(hit), Some(light)) =
                (ctx.tree.rays.get(ray).and_then(|r| r.hit.as_ref()), ctx.scene.lights.get(light))
            else {
                continue;
            };
            let (from, to) = (ctx.px(hit.point), ctx.px(light.position));
            let length = from.distance(to);
            if !(length.is_finite() && length > 1.0) {
                continue;
            }
            ctx.canvas.line(from, to, NOT_CAST, 1.2, Some(NOT_CAST_DASH));
            // A small cross a little way along: this ray is not cast.
            let along = (to - from) / length;
            let mark = from + along * length.min(36.0);
            let across = glam::DVec2::new(-along.y, along.x);
            for (a, b) in [(along + across, -along - across), (along - across, across - along)] {
                ctx.canvas.line(mark + a * 5.0, mark + b * 5.0, NOT_CAST, 1.6, None);
            }
            // Only the latest is labelled: a deep tree has many, and the legend names them.
            if i == last {
                ctx.canvas.queue_label(mark, "light behind: no shadow ray", ctx.font * 0.85, NOT_CAST, 2);
            }
        }
    }
}
