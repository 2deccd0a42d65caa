//! The recording of a whole pixel: one ray tree per sample, and their average.

use super::RayTree;
use crate::Color;
use crate::sampling::Sampler;
use schemars::JsonSchema;
use serde::Serialize;
use serde_json::Value;

/// How a text trace made with methods other than the robust defaults starts (the line
/// before the pixel's).
pub const TEACHING_METHODS: &str = "methods (for teaching, not the robust defaults):";

/// What `trace_pixel` returns: every sample's tree; `color` is their average, exactly the
/// rendered pixel.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PixelTrace {
    /// Scene name.
    pub scene: String,
    /// The pixel `[x, y]`.
    pub pixel: [u32; 2],
    /// The pixel's linear colour: exactly what the renderer writes for it.
    #[schemars(with = "[f64; 3]")]
    pub color: Color,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// How the samples were placed.
    pub sampler: Sampler,
    /// The numerical methods, when the scene chose naive ones (left out for the robust
    /// defaults).
    #[serde(skip_serializing_if = "crate::geometry::Methods::is_default")]
    pub methods: crate::geometry::Methods,
    /// The most rays the pixel may trace (`settings.ray_budget`).
    pub ray_budget: u64,
    /// Whether the pixel needed more rays than its budget: then the rays still open when it
    /// ran out (the primary ray of the last sample among them) end with
    /// [`Stop::RayBudget`](crate::tracer::Stop::RayBudget), their colours are what they had
    /// gathered, and no later sample was started.
    pub budget_exhausted: bool,
    /// Rays traced for the pixel, of every kind, over all samples (recorded or not).
    pub traced_rays: u64,
    /// With adaptive sampling (`settings.tolerance`): how many samples the pixel took, why
    /// it stopped and its estimated error then. Left out without a tolerance, when every
    /// pixel takes `samples_per_pixel` samples.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampling: Option<crate::sampling::adaptive::PixelSampling>,
    /// One tree per sample, in sample order.
    pub samples: Vec<RayTree>,
}

impl PixelTrace {
    /// The tree of sample `k` (sample 0 is the one drawn by default).
    #[must_use]
    pub fn sample(&self, k: usize) -> Option<&RayTree> {
        self.samples.get(k)
    }

    /// The tree of the first sample: the whole story of a one-sample (Whitted) pixel.
    ///
    /// # Panics
    /// Never: a pixel always has at least one sample.
    #[must_use]
    pub fn tree(&self) -> &RayTree {
        &self.samples[0]
    }

    /// Takes the first sample's tree.
    #[must_use]
    pub fn into_tree(mut self) -> RayTree {
        self.samples.swap_remove(0)
    }

    /// Whether any sample hit the cap on recorded rays.
    #[must_use]
    pub fn truncated(&self) -> bool {
        self.samples.iter().any(|s| s.truncated)
    }

    /// The JSON of `rayscope trace`: the pixel, every sample (each with its values, rays and
    /// events), and at the top level the `rays` and `events` of sample `shown`, whether
    /// recording was `truncated`, and whether the pixel's `ray_budget` ran out
    /// (`budget_exhausted`, with its `traced_rays`).
    #[must_use]
    pub fn to_json(&self, shown: usize) -> Value {
        let value = match self.samples.get(shown) {
            Some(tree) => serde_json::to_value(super::json::TraceJson {
                trace: self,
                sample: shown,
                truncated: self.truncated(),
                ray_cap: tree.ray_cap,
                unrecorded_rays: self.samples.iter().map(|s| s.unrecorded_rays).sum::<u64>(),
                rays: &tree.rays,
                events: &tree.events,
            }),
            None => serde_json::to_value(self),
        };
        value.unwrap_or(Value::Null)
    }

    /// [`PixelTrace::to_json`] of sample 0 with floats rounded for snapshots.
    #[must_use]
    pub fn snapshot(&self) -> Value {
        let mut value = self.to_json(0);
        super::snapshot::round_floats(&mut value, super::snapshot::SNAPSHOT_DIGITS);
        value
    }

    /// A summary of every sample, then the indented tree of sample `shown`.
    #[must_use]
    pub fn to_text(&self, shown: usize) -> String {
        let mut out = String::new();
        if self.samples.len() > 1 {
            let c = self.color;
            out.push_str(&format!(
                "pixel ({}, {}) of '{}': color ({:.4}, {:.4}, {:.4}), the average of {} {} samples\n",
                self.pixel[0],
                self.pixel[1],
                self.scene,
                c.x,
                c.y,
                c.z,
                self.samples.len(),
                self.sampler.name()
            ));
            for s in &self.samples {
                let v = &s.sample.camera;
                let lens = v.lens.map_or(String::new(), |l| format!("  lens ({:.3}, {:.3})", l[0], l[1]));
                let time = v.time.map_or(String::new(), |t| format!("  time {t:.3}"));
                let lights = if s.sample.light_points.is_empty() {
                    String::new()
                } else {
                    format!("  {}", crate::limits::counted(s.sample.light_points.len() as u64, "light point"))
                };
                out.push_str(&format!(
                    "  sample {:>3} at ({:.3}, {:.3}){lens}{time}{lights}: color ({:.4}, {:.4}, {:.4}), {}\n",
                    v.index,
                    v.position[0],
                    v.position[1],
                    s.color.x,
                    s.color.y,
                    s.color.z,
                    crate::limits::counted(s.rays.len() as u64, "ray")
                ));
            }
            out.push('\n');
        }
        if !self.methods.is_default() {
            let m = &self.methods;
            out.push_str(&format!(
                "{TEACHING_METHODS} offset {}, sphere {}, triangle {}\n",
                m.offset.name(),
                m.sphere.name(),
                m.triangle.name()
            ));
        }
        if let Some(a) = &self.sampling {
            let why = a.why_stopped();
            out.push_str(&format!(
                "adaptive sampling: {} of at most {} samples (at least {}); stopped because {why}\n",
                a.samples, a.limit, a.min_samples
            ));
        }
        if let Some(tree) = self.samples.get(shown) {
            if self.samples.len() > 1 {
                out.push_str(&tree.to_text_headed(&format!("sample {shown} of ")));
            } else {
                out.push_str(&tree.to_text());
            }
        }
        if self.budget_exhausted {
            out.push_str(&format!(
                "(the pixel's ray budget ran out: it traced {} rays, settings.ray_budget = {}; \
                 rays marked [ray_budget] were cut short and return what they had gathered)\n",
                self.traced_rays, self.ray_budget
            ));
        }
        out
    }

    /// Whether `input` holds what `rayscope trace` writes, as text or as JSON: the one kind
    /// of file `trace -o` replaces (besides an empty one), so that a slip of `-o` cannot
    /// turn a note or a scene into a trace.
    ///
    /// Text: the first line is `pixel (X, Y) of '…`. JSON: an object with the trace's
    /// `scene`, `pixel`, `samples` and `events`. Only the first line is held in memory; a
    /// JSON file is read as a stream, its values skipped, so a large file costs no memory.
    #[must_use]
    pub fn is_written_trace(input: impl std::io::Read) -> bool {
        use std::io::Read as _;
        /// The fields a JSON trace always has; the rest are skipped unread.
        #[derive(serde::Deserialize)]
        struct Probe {
            #[allow(dead_code)]
            scene: String,
            #[allow(dead_code)]
            pixel: [u32; 2],
            #[allow(dead_code)]
            samples: serde::de::IgnoredAny,
            #[allow(dead_code)]
            events: serde::de::IgnoredAny,
        }
        const HEAD: &[u8] = b"pixel (";
        let mut input = std::io::BufReader::new(input);
        let mut head = Vec::new();
        if (&mut input).take(HEAD.len() as u64).read_to_end(&mut head).is_err() {
            return false;
        }
        // A trace with methods other than the defaults says so on a line before the pixel's.
        if head == TEACHING_METHODS.as_bytes()[..HEAD.len()] {
            let mut line = Vec::new();
            if std::io::BufRead::read_until(&mut (&mut input).take(4096), b'\n', &mut line).is_err()
                || ![&head[..], &line[..]].concat().starts_with(TEACHING_METHODS.as_bytes())
            {
                return false;
            }
            head.clear();
            if (&mut input).take(HEAD.len() as u64).read_to_end(&mut head).is_err() {
                return false;
            }
        }
        if head == HEAD {
            // The rest of a text trace's first line: `X, Y) of '…` (no line is that long).
            let mut line = Vec::new();
            if std::io::BufRead::read_until(&mut (&mut input).take(4096), b'\n', &mut line).is_err() {
                return false;
            }
            let text = String::from_utf8_lossy(&line);
            let coordinates = text.split_once(") of '").map(|(xy, _)| xy);
            return coordinates
                .and_then(|xy| xy.split_once(", "))
                .is_some_and(|(x, y)| x.parse::<u32>().is_ok() && y.parse::<u32>().is_ok());
        }
        serde_json::from_reader::<_, Probe>(std::io::Cursor::new(head).chain(input)).is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::PixelTrace;
    use crate::Scene;

    #[test]
    fn a_written_trace_is_known_in_both_formats_and_nothing_else_is() {
        let scene = Scene::builtin_default();
        let trace = crate::render::trace_pixel(&scene, 3, 4).expect("the pixel is in the image");
        let json = serde_json::to_vec_pretty(&trace.to_json(0)).unwrap();
        assert!(PixelTrace::is_written_trace(&json[..]));
        assert!(PixelTrace::is_written_trace(trace.to_text(0).as_bytes()));
        // With teaching methods the text starts with a line naming them.
        let mut naive = scene.clone();
        naive.settings.methods.sphere = crate::geometry::SphereRoots::Naive;
        let text = crate::render::trace_pixel(&naive, 3, 4).unwrap().to_text(0);
        assert!(text.starts_with(super::TEACHING_METHODS), "{text}");
        assert!(PixelTrace::is_written_trace(text.as_bytes()));
        for other in [
            "methods (for teaching, not the robust defaults): mine\nmy notes\n",
            "methods (for teaching\npixel (3, 4) of 'a'\n",
            "my notes about pixel (3, 4)\n",
            "pixel (3, 4) is the odd one\n",
            "pixel (x, 4) of 'mine'\n",
            crate::scene::DEFAULT_SCENE_JSON,
            r#"{"scene": "mine", "pixel": [3, 4]}"#,
            "",
        ] {
            assert!(!PixelTrace::is_written_trace(other.as_bytes()), "{other:?}");
        }
        assert!(!PixelTrace::is_written_trace(&b"\x89PNG\r\n\x1a\n"[..]));
        // A long file of something else is not read to its end to say so.
        assert!(!PixelTrace::is_written_trace(std::io::repeat(b'x')));
    }
}
