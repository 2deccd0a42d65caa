//! Lessons: `lessons/NN-topic.md` files that walk through a pixel's ray tree step by step
//! (the format is `docs/lesson-format.md`).
//!
//! A lesson is data: each step names a scene with overrides, a pixel and sample, a plane,
//! the event to show (an [`Anchor`], by meaning), a ray to highlight and narration whose
//! `{…}` placeholders are filled from the step's own trace. [`Lesson::resolve_step`]
//! traces a step into a [`ResolvedStep`]; with the `app` feature, `commands` turns it
//! into the debugger's existing commands. [`Lesson::check`] resolves every step, so a
//! lesson whose anchors or numbers no longer hold fails its check.

pub mod anchor;
#[cfg(feature = "app")]
mod commands;
pub mod export;
pub mod markdown;
mod parse;
pub mod placeholder;
pub mod predict;
pub mod slide;

pub use anchor::Anchor;
#[cfg(feature = "app")]
pub use commands::commands;

use crate::diagram::PlaneChoice;
use crate::raytree::{PixelTrace, RayId};
use crate::render::trace_pixel;
use crate::sampling::Sampler;
use crate::{Event, RayTree, Scene};
use std::path::{Path, PathBuf};

/// A value and the 1-based line of the lesson file that gave it.
#[derive(Debug, Clone, PartialEq)]
pub struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Its line.
    pub line: usize,
}

/// Lines of text with their 1-based line numbers.
pub type Text = Vec<(usize, String)>;

/// Which of a scene file's lights are on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Lights {
    /// `lights: on`: every light.
    All,
    /// `lights: off N, …`: all but these.
    Off(Vec<usize>),
    /// `lights: only N, …`: only these.
    Only(Vec<usize>),
}

/// A step's settings, with inheritance from the previous step already applied.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSettings {
    /// Scene name or path.
    pub scene: Spanned<String>,
    /// The pixel (required on the first step, then inherited).
    pub pixel: Option<Spanned<(u32, u32)>>,
    /// The sample shown.
    pub sample: Spanned<usize>,
    /// The cross-section plane.
    pub plane: PlaneChoice,
    /// Override of `settings.max_depth`.
    pub max_depth: Option<Spanned<u32>>,
    /// Override of samples per pixel.
    pub spp: Option<Spanned<u32>>,
    /// Override of the sampler.
    pub sampler: Option<Sampler>,
    /// Override of the acceleration structure.
    pub accel: Option<crate::accel::AccelKind>,
    /// Override of the image width.
    pub width: Option<Spanned<u32>>,
    /// Override of the image height.
    pub height: Option<Spanned<u32>>,
    /// Which lights are on.
    pub lights: Option<Spanned<Lights>>,
    /// The step of the event log shown (not inherited; default `last`).
    pub show: Spanned<Anchor>,
    /// The ray highlighted (not inherited).
    pub highlight: Option<Spanned<RayId>>,
    /// The ray the class predicts (not inherited).
    pub predict: Option<Spanned<Predict>>,
}

/// `predict: …`: which ray the class guesses before it is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Predict {
    /// The next ray spawned after the step shown.
    Next,
    /// Ray N (spawned after the step shown).
    Ray(RayId),
}

impl StepSettings {
    fn defaults(scene: Spanned<String>) -> StepSettings {
        let line = scene.line;
        StepSettings {
            scene,
            pixel: None,
            sample: Spanned { value: 0, line },
            plane: PlaneChoice::Incidence,
            max_depth: None,
            spp: None,
            sampler: None,
            accel: None,
            width: None,
            height: None,
            lights: None,
            show: Spanned { value: Anchor::Last, line },
            highlight: None,
            predict: None,
        }
    }

    /// What the next step starts from: everything but `show` and `highlight`.
    fn inherited(&self) -> StepSettings {
        StepSettings { highlight: None, predict: None, ..self.clone() }
    }
}

/// One `## Heading` of a lesson.
#[derive(Debug, Clone, PartialEq)]
pub struct LessonStep {
    /// The heading.
    pub title: String,
    /// The heading's line.
    pub line: usize,
    /// Its settings (inherited ones included).
    pub settings: StepSettings,
    /// Narration lines (Markdown, placeholders unfilled).
    pub narration: Text,
    /// The question (`? ` lines), if any.
    pub question: Option<Text>,
    /// Its answer (`! ` lines).
    pub answer: Option<Text>,
}

/// A parsed lesson file.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// The file it was read from (as given: errors name it so).
    pub file: PathBuf,
    /// `title` of the front matter.
    pub title: String,
    /// `lecture` of the front matter.
    pub lecture: Option<String>,
    /// Text before the first step (placeholders filled from the first step).
    pub intro: Text,
    /// The steps.
    pub steps: Vec<LessonStep>,
}

/// A problem with a lesson, naming its file and line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}:{line}: {what}", crate::limits::shown_path(file))]
pub struct LessonError {
    /// The lesson file.
    pub file: PathBuf,
    /// The 1-based line.
    pub line: usize,
    /// What is wrong.
    pub what: String,
}

impl LessonError {
    fn new(file: &Path, line: usize, what: String) -> LessonError {
        LessonError { file: file.to_owned(), line, what }
    }
}

/// A lesson step traced: everything the debugger needs to show it.
#[derive(Debug, Clone)]
pub struct ResolvedStep {
    /// Index of the step in the lesson.
    pub index: usize,
    /// Its heading.
    pub title: String,
    /// The scene file.
    pub scene_path: PathBuf,
    /// The scene with the overrides applied, as traced.
    pub scene: Scene,
    /// The recursion depth limit used.
    pub max_depth: u32,
    /// Image size used.
    pub size: (u32, u32),
    /// Samples per pixel used.
    pub samples_per_pixel: u32,
    /// The line that set the size or samples of the step's render (`spp:`, else `width:`
    /// or `height:`, else the step's heading), where a warning about them points.
    pub render_line: usize,
    /// The sampler override, if any.
    pub sampler: Option<Sampler>,
    /// The acceleration structure override, if any.
    pub accel: Option<crate::accel::AccelKind>,
    /// Which of the scene file's lights are on.
    pub lights_on: Vec<bool>,
    /// The pixel.
    pub pixel: (u32, u32),
    /// Its trace.
    pub trace: PixelTrace,
    /// The sample shown.
    pub sample: usize,
    /// The step of the sample's event log shown (events `0..step` have happened).
    pub step: usize,
    /// The ray highlighted, if the lesson names one.
    pub highlight: Option<RayId>,
    /// The ray the class is asked to predict, and the step at which it is known (the one
    /// after its hit or miss), for a predict step.
    pub predict: Option<(RayId, usize)>,
    /// The cross-section plane.
    pub plane: PlaneChoice,
    /// The lesson's intro, filled (first step only).
    pub intro: Option<String>,
    /// The narration, filled.
    pub narration: String,
    /// The question, filled.
    pub question: Option<String>,
    /// The answer, filled.
    pub answer: Option<String>,
}

impl ResolvedStep {
    /// A warning if the step's image, at its size and samples per pixel, would take very
    /// long on `threads` threads (past 10¹⁰ camera rays), as `render` warns
    /// ([`limits::long_render_warning`](crate::limits::long_render_warning)).
    #[must_use]
    pub fn long_render_warning(&self, threads: usize) -> Option<String> {
        let (w, h) = self.size;
        crate::limits::long_render_warning(w, h, self.samples_per_pixel, threads)
    }

    /// The tree of the sample shown.
    #[must_use]
    pub fn tree(&self) -> &RayTree {
        &self.trace.samples[self.sample]
    }

    /// The last event shown (`None` at step 0).
    #[must_use]
    pub fn event(&self) -> Option<&Event> {
        self.step.checked_sub(1).and_then(|i| self.tree().events.get(i))
    }
}

/// The lesson files of `dir`: every `*.md` whose name starts with a digit, sorted by name.
/// An entry so named that is not a regular file (a folder, a link that loops) is listed
/// too, so that reading it names the problem rather than skipping it.
#[must_use]
pub fn lessons_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension().is_some_and(|x| x == "md")
                        && p.file_name()
                            .and_then(|n| n.to_str())
                            .is_some_and(|n| n.starts_with(|c: char| c.is_ascii_digit()))
                })
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

impl Lesson {
    /// Parses a lesson; `file` is the name errors use. The error is the first problem (see
    /// [`Lesson::from_str_all`] for every one).
    pub fn from_str(src: &str, file: impl AsRef<Path>) -> Result<Lesson, LessonError> {
        Lesson::from_str_all(src, file).map_err(|mut all| all.swap_remove(0))
    }

    /// [`Lesson::from_str`] listing every problem found, in line order (never an empty list).
    pub fn from_str_all(src: &str, file: impl AsRef<Path>) -> Result<Lesson, Vec<LessonError>> {
        // A lesson is printed to terminals and echoed in messages: a control character
        // (other than tab and the line ends) would be obeyed there, not shown.
        let control = src.lines().enumerate().find_map(|(i, line)| {
            // `lines` strips `\r\n`; a lone `\r` can still end the last line.
            let line = line.strip_suffix('\r').unwrap_or(line);
            line.chars().enumerate().find(|&(_, c)| c.is_control() && c != '\t').map(|(col, c)| (i, col, c))
        });
        if let Some((i, col, c)) = control {
            return Err(vec![LessonError::new(
                file.as_ref(),
                i + 1,
                format!(
                    "control character U+{:04X} at column {} (a terminal would obey it; remove it)",
                    u32::from(c),
                    col + 1
                ),
            )]);
        }
        parse::parse_all(src, file.as_ref())
    }

    /// Reads and parses a lesson file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Lesson, LessonError> {
        Lesson::from_file_all(path).map_err(|mut all| all.swap_remove(0))
    }

    /// [`Lesson::from_file`] listing every problem found (never an empty list).
    pub fn from_file_all(path: impl AsRef<Path>) -> Result<Lesson, Vec<LessonError>> {
        let path = path.as_ref();
        // A regular file of bounded size, so that a FIFO or a device cannot hang the run.
        let bytes = crate::scene::read_regular_file(path, crate::limits::MAX_LESSON_BYTES).map_err(|e| {
            vec![LessonError::new(
                path,
                1,
                format!("cannot read the lesson: {}", crate::limits::io_words(&e)),
            )]
        })?;
        let src = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let before = &e.as_bytes()[..at];
            let line = before.iter().filter(|b| **b == b'\n').count() + 1;
            // The column in characters, as an editor counts it (the bytes before are UTF-8).
            let start = before.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
            let column = std::str::from_utf8(&before[start..]).map_or(0, |s| s.chars().count()) + 1;
            let byte = e.as_bytes()[at];
            vec![LessonError::new(
                path,
                line,
                format!(
                    "the lesson is not UTF-8 text: byte 0x{byte:02X} at column {column} is not valid UTF-8"
                ),
            )]
        })?;
        let src = src.strip_prefix('\u{feff}').unwrap_or(&src);
        Lesson::from_str_all(src, path)
    }

    /// The folder scenes resolve from when none is given: the parent of the lesson's folder
    /// (for `lessons/01-x.md`, the repository root).
    #[must_use]
    pub fn default_root(&self) -> PathBuf {
        match self.file.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => {
                dir.parent().map_or_else(|| dir.join(".."), Path::to_owned)
            }
            _ => PathBuf::from(".."),
        }
    }

    /// Number of steps.
    #[must_use]
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the lesson has no steps (never, for a parsed lesson).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// Traces step `i` (scenes found under `root`) and resolves its anchor and placeholders.
    pub fn resolve_step(&self, i: usize, root: &Path) -> Result<ResolvedStep, LessonError> {
        self.resolve_step_with(i, root, &mut LoadedScenes::default())
    }

    /// [`Lesson::resolve_step`] with the scenes already loaded by earlier steps in `scenes`,
    /// so that a run over every step loads each scene once (a large mesh took seconds a
    /// step to load again).
    pub fn resolve_step_with(
        &self,
        i: usize,
        root: &Path,
        scenes: &mut LoadedScenes,
    ) -> Result<ResolvedStep, LessonError> {
        self.resolve(i, root, scenes).map_err(|mut errors| errors.swap_remove(0))
    }

    /// The files an export of the lesson reads, which none of its outputs may replace: the
    /// lesson file, the steps' scene files and the files those scenes name (environment
    /// images, meshes). A step whose scene does not load adds its file only; the export
    /// names its problem when it gets there.
    #[must_use]
    pub fn input_files(&self, root: &Path) -> Vec<(PathBuf, &'static str)> {
        self.input_files_with(root, &mut LoadedScenes::default())
    }

    /// [`Lesson::input_files`], loading the scenes into `scenes`, where the export's steps
    /// then find them (a large mesh is read once per export, not twice).
    #[must_use]
    pub fn input_files_with(&self, root: &Path, loaded: &mut LoadedScenes) -> Vec<(PathBuf, &'static str)> {
        let mut files = vec![(self.file.clone(), "lesson file")];
        let mut scenes: Vec<PathBuf> = Vec::new();
        for step in &self.steps {
            if let Ok(path) = self.scene_path(&step.settings.scene, root)
                && !scenes.contains(&path)
            {
                if let Ok(scene) = loaded.get(&path) {
                    files.extend(scene.labelled_input_files());
                }
                files.push((path.clone(), "scene file of a step"));
                scenes.push(path);
            }
        }
        files
    }

    /// Every problem of the lesson: each step traced, every anchor and placeholder resolved.
    #[must_use]
    pub fn check(&self, root: &Path) -> Vec<LessonError> {
        self.check_with_warnings(root, 1).0
    }

    /// [`Lesson::check`], and warnings that do not stop the lesson: a step whose image
    /// (the debugger's render, the exported slide's) would take very long on `threads`
    /// threads ([`ResolvedStep::long_render_warning`]), once per line that set it.
    #[must_use]
    pub fn check_with_warnings(&self, root: &Path, threads: usize) -> (Vec<LessonError>, Vec<LessonError>) {
        let mut all = Vec::new();
        // Settings carry on to later steps: one warning per line, naming its steps.
        let mut long: Vec<(usize, Vec<usize>, String)> = Vec::new();
        let mut scenes = LoadedScenes::default();
        for i in 0..self.steps.len() {
            match self.resolve(i, root, &mut scenes) {
                Ok(step) => {
                    if let Some(w) = step.long_render_warning(threads) {
                        match long.iter_mut().find(|(line, _, said)| *line == step.render_line && *said == w)
                        {
                            Some((_, steps, _)) => steps.push(i + 1),
                            None => long.push((step.render_line, vec![i + 1], w)),
                        }
                    }
                }
                Err(mut errors) => {
                    // A step's problems in line order (those that let it be traced come first).
                    errors.sort_by_key(|e| e.line);
                    all.extend(errors);
                }
            }
        }
        let warnings = long
            .into_iter()
            .map(|(line, steps, w)| {
                let which = match steps.as_slice() {
                    [one] => format!("step {one}"),
                    [first, .., last] if steps.len() == last - first + 1 => {
                        format!("steps {first} to {last}")
                    }
                    many => {
                        format!("steps {}", many.iter().map(usize::to_string).collect::<Vec<_>>().join(", "))
                    }
                };
                LessonError::new(&self.file, line, format!("the image of {which}: {w}"))
            })
            .collect();
        (all, warnings)
    }

    fn err(&self, line: usize, what: String) -> Vec<LessonError> {
        vec![LessonError::new(&self.file, line, what)]
    }

    /// Where a step's scene is: `scenes/NAME.json`, `lessons/scenes/NAME.json`, or a path
    /// ending in `.json` relative to `root`.
    fn scene_path(&self, name: &Spanned<String>, root: &Path) -> Result<PathBuf, Vec<LessonError>> {
        let n = &name.value;
        if n.trim().is_empty() {
            return Err(self.err(
                name.line,
                "`scene:` is empty: name the scene (a file of scenes/, such as `default`)".into(),
            ));
        }
        let mut candidates = if n.ends_with(".json") {
            vec![root.join(n)]
        } else {
            vec![
                root.join("scenes").join(format!("{n}.json")),
                root.join("lessons/scenes").join(format!("{n}.json")),
            ]
        };
        // An absolute name is the same path under both folders: look for it once.
        candidates.dedup();
        candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
            // Something under the name that cannot be read is named as what it is.
            if let Some((p, why)) =
                candidates.iter().find_map(|p| crate::scene::not_a_readable_file(p).map(|w| (p, w)))
            {
                return self
                    .err(name.line, format!("scene `{n}`: {} is {why}", crate::limits::shown_path(p)));
            }
            let tried: Vec<String> = candidates.iter().map(|p| crate::limits::shown_path(p)).collect();
            self.err(name.line, format!("scene `{n}`: no such file (looked for {})", tried.join(" and ")))
        })
    }

    fn resolve(
        &self,
        i: usize,
        root: &Path,
        scenes: &mut LoadedScenes,
    ) -> Result<ResolvedStep, Vec<LessonError>> {
        let Some(step) = self.steps.get(i) else {
            return Err(self.err(1, format!("no step {i}: the lesson has {} steps", self.steps.len())));
        };
        let s = &step.settings;
        let scene_path = self.scene_path(&s.scene, root)?;
        let loaded = scenes
            .get(&scene_path)
            .map_err(|e| self.err(s.scene.line, format!("scene `{}`: {e}", s.scene.value)))?;
        let (w0, h0) = (loaded.camera.width, loaded.camera.height);
        // Problems that do not stop the step being traced are gathered, so that one check
        // lists them with the ones found later.
        let mut errors = Vec::new();
        // The other side by the scene's aspect ratio, as `render --width` finds it; past the
        // limit an error at the setting's line (the step is traced at the limit).
        let mut scaled = |a: &Spanned<u32>, b0: u32, a0: u32, (given, other): (&str, &str)| {
            crate::limits::side_by_aspect(a.value, b0, a0).unwrap_or_else(|side| {
                errors.push(LessonError::new(
                    &self.file,
                    a.line,
                    format!(
                        "{given}: {}: the scene's aspect ratio ({w0}x{h0}) makes the {other} {side}, more \
                         than the limit of {}; give `{other}` too, or a smaller {given}",
                        a.value,
                        crate::limits::MAX_IMAGE_SIDE
                    ),
                ));
                crate::limits::MAX_IMAGE_SIDE
            })
        };
        let size = match (&s.width, &s.height) {
            (Some(w), Some(h)) => (w.value, h.value),
            (Some(w), None) => (w.value, scaled(w, h0, w0, ("width", "height"))),
            (None, Some(h)) => (scaled(h, w0, h0, ("height", "width")), h.value),
            (None, None) => (w0, h0),
        };
        let mut lights_on = vec![true; loaded.lights.len()];
        if let Some(l) = &s.lights {
            let (list, on) = match &l.value {
                Lights::All => (&Vec::new(), true),
                Lights::Off(list) => (list, false),
                Lights::Only(list) => (list, true),
            };
            if matches!(l.value, Lights::Only(_)) {
                lights_on.fill(false);
            }
            for &n in list {
                let Some(slot) = lights_on.get_mut(n) else {
                    let count = loaded.lights.len();
                    // The step is still traced with the lights that exist.
                    errors.push(LessonError::new(
                        &self.file,
                        l.line,
                        format!(
                            "lights: no light {n}: the scene has {count} (0 to {})",
                            count.saturating_sub(1)
                        ),
                    ));
                    continue;
                };
                *slot = on;
            }
        }
        // Exactly what the debugger does with its live settings (`AppState::rebuild`).
        let mut scene = loaded.clone().with_image_size(size.0, size.1);
        scene.settings.max_depth = s.max_depth.as_ref().map_or(loaded.settings.max_depth, |d| d.value);
        if let Some(n) = &s.spp {
            scene.settings.samples_per_pixel = n.value;
        }
        if let Some(sampler) = s.sampler {
            scene.settings.sampler = Some(sampler);
        }
        if let Some(kind) = s.accel {
            scene = match scene.try_with_accel(kind) {
                Ok(scene) => scene,
                Err(e) => {
                    errors.push(LessonError::new(&self.file, step.line, e.to_string()));
                    return Err(errors);
                }
            };
        }
        let scene = scene.with_lights_on(&lights_on);
        // Without a pixel, its trace or the sample asked for, the rest cannot be resolved.
        let Some(pixel) = &s.pixel else {
            errors.push(LessonError::new(&self.file, step.line, "no `pixel: X, Y` given".into()));
            return Err(errors);
        };
        let (x, y) = pixel.value;
        let trace = match trace_pixel(&scene, x, y) {
            Ok(trace) => trace,
            Err(e) => {
                errors.push(LessonError::new(&self.file, pixel.line, format!("pixel {x}, {y}: {e}")));
                return Err(errors);
            }
        };
        let sample = s.sample.value;
        let Some(tree) = trace.sample(sample) else {
            let why = format!("sample {sample}: {}", crate::limits::sample_range(trace.samples.len()));
            errors.push(LessonError::new(&self.file, s.sample.line, why));
            return Err(errors);
        };
        let shown = s.show.value.resolve(tree).unwrap_or_else(|why| {
            errors.push(LessonError::new(
                &self.file,
                s.show.line,
                format!("anchor `{}`: {why}", s.show.value),
            ));
            tree.events.len()
        });
        let highlight = s.highlight.as_ref().and_then(|h| {
            if h.value < tree.rays.len() {
                Some(h.value)
            } else {
                errors.push(LessonError::new(
                    &self.file,
                    h.line,
                    format!(
                        "highlight `ray {}`: the tree has {}",
                        h.value,
                        crate::limits::counted(tree.rays.len() as u64, "ray")
                    ),
                ));
                None
            }
        });
        let predict = s.predict.as_ref().and_then(|p| {
            let spawn_of = |id: RayId| {
                tree.events.iter().position(|e| matches!(e, Event::Spawn { .. }) && e.ray() == id)
            };
            let id = match p.value {
                Predict::Ray(id) => Some(id),
                Predict::Next => tree.events[shown.min(tree.events.len())..]
                    .iter()
                    .find(|e| matches!(e, Event::Spawn { .. }))
                    .map(Event::ray),
            };
            let why = match id {
                None => Err("there is no ray spawned after the step shown".to_owned()),
                Some(id) if id >= tree.rays.len() => {
                    Err(format!("the tree has {}", crate::limits::counted(tree.rays.len() as u64, "ray")))
                }
                Some(id) if spawn_of(id).is_none_or(|k| k < shown) => Err(format!(
                    "ray {id} is already drawn at the step shown (step {shown}): show an earlier step"
                )),
                Some(id) => {
                    let known = tree
                        .events
                        .iter()
                        .position(|e| e.ray() == id && matches!(e, Event::Hit { .. } | Event::Miss { .. }))
                        .map_or(tree.events.len(), |k| k + 1);
                    Ok((id, known))
                }
            };
            why.map_err(|why| errors.push(LessonError::new(&self.file, p.line, format!("predict: {why}"))))
                .ok()
        });
        let source = placeholder::Source { scene: &scene, trace: &trace, tree };
        let mut fill = |text: &Text| -> String {
            let lines: Vec<String> = text
                .iter()
                .map(|(n, line)| {
                    placeholder::fill(line, &source).unwrap_or_else(|whys| {
                        errors.extend(whys.into_iter().map(|why| LessonError::new(&self.file, *n, why)));
                        line.clone()
                    })
                })
                .collect();
            lines.join("\n")
        };
        let intro = (i == 0 && !self.intro.is_empty()).then(|| fill(&self.intro));
        let narration = fill(&step.narration);
        let question = step.question.as_ref().map(&mut fill);
        let answer = step.answer.as_ref().map(&mut fill);
        if !errors.is_empty() {
            return Err(errors);
        }
        let samples_per_pixel = scene.settings.samples_per_pixel;
        let render_line =
            [&s.spp, &s.width, &s.height].into_iter().flatten().map(|v| v.line).next().unwrap_or(step.line);
        Ok(ResolvedStep {
            index: i,
            title: step.title.clone(),
            scene_path,
            max_depth: scene.settings.max_depth,
            size,
            samples_per_pixel,
            render_line,
            sampler: s.sampler,
            accel: s.accel,
            lights_on,
            pixel: (x, y),
            sample,
            step: shown,
            highlight,
            predict,
            plane: s.plane,
            intro,
            narration,
            question,
            answer,
            trace,
            scene,
        })
    }
}

/// The scenes a run over a lesson's steps has loaded, by path, each loaded once (or its
/// error kept), as [`Lesson::resolve_step_with`] uses them. Hold one for one run: a scene
/// file changed on disk meanwhile is not read again.
#[derive(Default)]
pub struct LoadedScenes {
    loaded: Vec<(PathBuf, Result<Scene, String>)>,
}

impl LoadedScenes {
    /// The scene at `path`, loaded the first time it is asked for.
    fn get(&mut self, path: &Path) -> Result<&Scene, String> {
        let i = match self.loaded.iter().position(|(p, _)| p == path) {
            Some(i) => i,
            None => {
                self.loaded.push((path.to_owned(), Scene::from_json_file(path).map_err(|e| e.to_string())));
                self.loaded.len() - 1
            }
        };
        self.loaded[i].1.as_ref().map_err(Clone::clone)
    }
}
