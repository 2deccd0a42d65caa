//! A resolved lesson step as the debugger's own commands: replaying them on an
//! [`AppState`](crate::app::AppState) shows exactly the step.

use super::ResolvedStep;
use crate::app::{Command, SceneSource};

/// The commands that bring the debugger to `step`: load its scene, apply its overrides,
/// pick its pixel and sample, set the plane, move the timeline and highlight its ray.
#[must_use]
pub fn commands(step: &ResolvedStep) -> Vec<Command> {
    let mut out = vec![
        Command::LoadScene(SceneSource::File(step.scene_path.clone())),
        Command::SetMaxDepth(step.max_depth),
        Command::SetImageSize(step.size.0, step.size.1),
        Command::SetSamples(step.samples_per_pixel),
    ];
    if let Some(s) = step.sampler {
        out.push(Command::SetSampler(s));
    }
    if let Some(a) = step.accel {
        out.push(Command::SetAccel(a));
    }
    out.extend(
        step.lights_on.iter().enumerate().filter(|(_, on)| !**on).map(|(i, _)| Command::SetLight(i, false)),
    );
    out.extend([
        Command::PickPixel(step.pixel.0, step.pixel.1),
        Command::SelectSample(step.sample),
        Command::SetPlane(step.plane),
        Command::StepTo(step.step),
    ]);
    if let Some(id) = step.highlight {
        out.push(Command::HighlightRay(id));
    }
    out
}
