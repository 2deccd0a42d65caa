//! The debugger's state and the commands that change it. No egui here: every behaviour of
//! the app can be driven and tested by sending commands.

use super::scenes::SceneSource;
use crate::diagram::{Framing, LegendMode, PlaneChoice};
use crate::lesson::{Lesson, ResolvedStep};
use crate::raytree::PixelTrace;
use crate::raytree::RayId;
use crate::render::trace_pixel;
use crate::{RayTree, Scene};
use std::path::PathBuf;

/// Settings the user changes live, applied on top of the scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveSettings {
    /// Recursion depth limit.
    pub max_depth: u32,
    /// Render width.
    pub width: u32,
    /// Render height.
    pub height: u32,
    /// Which of the file's lights are on.
    pub lights_on: Vec<bool>,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// The sampler (`None`: the scene's default).
    pub sampler: Option<crate::sampling::Sampler>,
    /// The acceleration structure.
    pub accel: crate::accel::AccelKind,
}

impl LiveSettings {
    fn of(scene: &Scene) -> LiveSettings {
        LiveSettings {
            max_depth: scene.settings.max_depth,
            width: scene.camera.width,
            height: scene.camera.height,
            lights_on: vec![true; scene.lights.len()],
            samples_per_pixel: scene.settings.samples_per_pixel,
            sampler: scene.settings.sampler,
            accel: scene.settings.accel,
        }
    }

    /// The settings after the scene file changed from `old` to `new` on disk: each setting
    /// the user changed in the app keeps the user's value; each one left as the file had it
    /// follows the file. (The size is one setting; the lights' switches are kept while the
    /// file has as many lights.)
    fn reloaded(&self, old: &Scene, new: &Scene) -> LiveSettings {
        let (was, now) = (LiveSettings::of(old), LiveSettings::of(new));
        fn pick<T: PartialEq + Clone>(user: &T, was: &T, now: &T) -> T {
            if user == was { now.clone() } else { user.clone() }
        }
        let (width, height) =
            pick(&(self.width, self.height), &(was.width, was.height), &(now.width, now.height));
        LiveSettings {
            max_depth: pick(&self.max_depth, &was.max_depth, &now.max_depth),
            width,
            height,
            lights_on: if self.lights_on.len() == now.lights_on.len() {
                self.lights_on.clone()
            } else {
                now.lights_on
            },
            samples_per_pixel: pick(&self.samples_per_pixel, &was.samples_per_pixel, &now.samples_per_pixel),
            sampler: pick(&self.sampler, &was.sampler, &now.sampler),
            accel: pick(&self.accel, &was.accel, &now.accel),
        }
    }
}

/// A picked pixel and its recorded trees.
#[derive(Debug, Clone, PartialEq)]
pub struct Pick {
    /// The pixel.
    pub pixel: (u32, u32),
    /// Its samples' ray trees, traced in the scene as it is now.
    pub trace: PixelTrace,
    /// The sample shown and stepped through.
    pub sample: usize,
}

impl Pick {
    /// The tree of the sample shown.
    #[must_use]
    pub fn tree(&self) -> &RayTree {
        &self.trace.samples[self.sample.min(self.trace.samples.len() - 1)]
    }
}

/// A scene read away from the state, and how to apply it.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedScene {
    /// Where it was read from.
    pub source: SceneSource,
    /// Whether the live settings start again from the scene's (a new scene) or are kept
    /// (a reload of the same one).
    pub reset_settings: bool,
    /// The scene, or why it could not be read.
    pub result: Result<Scene, String>,
}

/// Everything the user can do.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Trace a pixel with the recorder and show its tree.
    PickPixel(u32, u32),
    /// Show the state after this many events.
    StepTo(usize),
    /// One event further.
    StepForward,
    /// One event back.
    StepBack,
    /// Step 0.
    StepFirst,
    /// The last step.
    StepLast,
    /// Start or stop playing the steps.
    TogglePlay,
    /// Steps per second while playing.
    SetPlaySpeed(f32),
    /// Time passes (seconds), for playing.
    Tick(f32),
    /// Select a ray of the tree; the timeline jumps to it.
    SelectRay(RayId),
    /// Show and step through another sample of the picked pixel.
    SelectSample(usize),
    /// The cross-section plane.
    SetPlane(PlaneChoice),
    /// Load a scene (the last good one stays if it fails).
    LoadScene(SceneSource),
    /// Read the current scene's file again.
    ReloadScene,
    /// A scene read elsewhere (the UI reads files on a thread of their own, so that a large
    /// one never freezes the window): applied as [`Command::LoadScene`] or
    /// [`Command::ReloadScene`] would apply what they read.
    SceneLoaded(Box<LoadedScene>),
    /// Recursion depth limit.
    SetMaxDepth(u32),
    /// Render size.
    SetImageSize(u32, u32),
    /// Switch a light on or off.
    SetLight(usize, bool),
    /// Samples per pixel (lessons set it; clamped to the scene-file limit).
    SetSamples(u32),
    /// How the samples are placed in the pixel.
    SetSampler(crate::sampling::Sampler),
    /// Select a ray without moving the timeline (a lesson's `highlight`).
    HighlightRay(RayId),
    /// The acceleration structure (the image stays the same; each ray's cost changes).
    SetAccel(crate::accel::AccelKind),
    /// Draw the acceleration structure the selected ray walked through in the diagram.
    ShowStructure(bool),
    /// Show what each pixel's rays cost (a heatmap) instead of the render.
    ShowHeatmap(bool),
    /// What the diagram frames.
    SetFraming(Framing),
    /// How much legend the diagram draws.
    SetLegend(LegendMode),
    /// Open a lesson file at its first step (scenes resolve from the lesson's root).
    OpenLesson(PathBuf),
    /// Go to step N (0-based) of the open lesson.
    LessonGoTo(usize),
    /// The lesson's next step.
    LessonNext,
    /// The lesson's previous step.
    LessonPrevious,
    /// Close the lesson (the scene and pixel stay).
    CloseLesson,
    /// Show or hide the answer to the step's question.
    ToggleAnswer,
    /// Enter or leave presenter mode.
    SetPresenting(bool),
    /// Blank the screen (presenter mode), or bring it back.
    ToggleBlank,
    /// The class's guess of where the predicted ray goes: a point of the cross-section
    /// plane (world units in the plane's axes). The true ray is then drawn.
    Guess([f64; 2]),
    /// The Study panel: speed against accuracy on the scene as it is now.
    Study(super::study::StudyCommand),
}

/// An open lesson.
#[derive(Debug, Clone)]
pub struct LessonSession {
    /// The lesson.
    pub lesson: Lesson,
    /// Where its scene names resolve from.
    pub root: PathBuf,
    /// The current step (0-based).
    pub index: usize,
    /// The current step, resolved (narration with its numbers filled), if it resolves.
    pub resolved: Option<ResolvedStep>,
    /// Why the current step does not resolve.
    pub error: Option<String>,
    /// Whether the answer to the question is shown.
    pub answer_shown: bool,
}

impl LessonSession {
    /// Steps in the lesson.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lesson.len()
    }

    /// Whether the lesson has no steps (never, for a parsed lesson).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lesson.is_empty()
    }
}

/// A predict step: the ray the class guesses and, once guessed, how far off it was.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// The ray to predict.
    pub ray: RayId,
    /// The step at which it is drawn (after its hit or miss).
    pub reveal: usize,
    /// The guess, once made: the plane point and its score.
    pub guess: Option<([f64; 2], crate::lesson::predict::Score)>,
}

/// The debugger's state.
pub struct AppState {
    /// Where the scene came from.
    pub source: SceneSource,
    /// The scene as loaded.
    pub loaded: Scene,
    /// The scene as traced: `loaded` with the live settings applied.
    pub scene: Scene,
    /// The live settings.
    pub settings: LiveSettings,
    /// The last load error (the previous scene stays on screen).
    pub error: Option<String>,
    /// The picked pixel, if any.
    pub pick: Option<Pick>,
    /// Events shown.
    pub step: usize,
    /// The selected ray.
    pub selected: Option<RayId>,
    /// The cross-section plane.
    pub plane: PlaneChoice,
    /// Whether steps are playing.
    pub playing: bool,
    /// Steps per second.
    pub play_speed: f32,
    play_clock: f32,
    /// Bumped whenever the traced scene changes, so the render restarts.
    pub scene_version: u64,
    /// What the diagram frames (the current step, by default).
    pub framing: Framing,
    /// How much legend the diagram draws (compact, by default).
    pub legend: LegendMode,
    /// Whether the diagram draws the boxes or cells the selected ray visited.
    pub show_structure: bool,
    /// Whether the render view shows the cost heatmap instead of the render.
    pub show_heatmap: bool,
    /// The open lesson, if any.
    pub lesson: Option<LessonSession>,
    /// The current step's prediction, on a predict step.
    pub prediction: Option<Prediction>,
    /// Presenter mode: full screen, large type, details hidden.
    pub presenting: bool,
    /// The screen is blanked (presenter mode's B key).
    pub blank: bool,
    /// The Study panel: its fields, the study running or run, the picked configuration.
    pub study: super::study::StudyState,
}

impl AppState {
    /// The state for a scene; on a load error, the built-in scene with the error shown.
    pub fn new(source: SceneSource) -> AppState {
        let (source, loaded, error) = match source.load() {
            Ok(scene) => (source, scene, None),
            Err(e) => (SceneSource::Builtin, Scene::builtin_default(), Some(e)),
        };
        let settings = LiveSettings::of(&loaded);
        AppState {
            source,
            scene: loaded.clone(),
            settings,
            error,
            pick: None,
            step: 0,
            selected: None,
            plane: PlaneChoice::Incidence,
            playing: false,
            play_speed: 4.0,
            play_clock: 0.0,
            scene_version: 0,
            framing: Framing::Step,
            legend: LegendMode::Compact,
            show_structure: false,
            show_heatmap: false,
            lesson: None,
            prediction: None,
            presenting: false,
            blank: false,
            study: super::study::StudyState::new(&loaded),
            loaded,
        }
    }

    /// The last step of the picked tree (0 without a pick).
    pub fn last_step(&self) -> usize {
        self.pick.as_ref().map_or(0, |p| p.tree().events.len())
    }

    /// What the current step says, in words.
    pub fn caption(&self) -> String {
        match &self.pick {
            Some(p) => crate::diagram::caption(&self.scene, p.tree(), self.step),
            None => "Click a pixel of the render to trace it.".into(),
        }
    }

    /// Applies one command. The only place the state changes.
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::PickPixel(x, y) => self.pick_pixel(x, y),
            Command::StepTo(k) => self.step_to(k),
            Command::StepForward => self.step_to(self.step.saturating_add(1)),
            Command::StepBack => self.step_to(self.step.saturating_sub(1)),
            Command::StepFirst => self.step_to(0),
            Command::StepLast => self.step_to(self.last_step()),
            Command::TogglePlay => {
                self.playing = !self.playing && self.pick.is_some();
                if self.playing && self.step >= self.last_step() {
                    self.step_to(0);
                }
                self.play_clock = 0.0;
            }
            Command::SetPlaySpeed(s) => self.play_speed = s.clamp(0.25, 60.0),
            Command::Tick(dt) => self.tick(dt),
            Command::SelectRay(id) => self.select(id),
            Command::SelectSample(k) => {
                if let Some(pick) = &mut self.pick
                    && k < pick.trace.samples.len()
                {
                    pick.sample = k;
                    self.step = pick.tree().events.len();
                    self.selected = Some(0);
                    self.playing = false;
                }
            }
            Command::SetPlane(p) => self.plane = p,
            Command::LoadScene(source) => self.load(source, true),
            Command::ReloadScene => self.load(self.source.clone(), false),
            Command::SceneLoaded(loaded) => {
                let LoadedScene { source, reset_settings, result } = *loaded;
                self.loaded_from(source, reset_settings, result);
            }
            Command::SetMaxDepth(d) => {
                // The same limit as scene files and the command line; the slider clamps to it.
                self.settings.max_depth = crate::limits::max_depth(d).unwrap_or(crate::limits::MAX_DEPTH);
                self.rebuild();
            }
            Command::SetImageSize(w, h) => {
                let side = |v: u32| {
                    crate::limits::image_side(v).unwrap_or(v.clamp(1, crate::limits::MAX_IMAGE_SIDE))
                };
                self.settings.width = side(w);
                self.settings.height = side(h);
                self.rebuild();
            }
            Command::SetSamples(n) => {
                self.settings.samples_per_pixel =
                    crate::limits::samples(n).unwrap_or(n.clamp(1, crate::limits::MAX_SAMPLES));
                self.rebuild();
            }
            Command::SetSampler(s) => {
                self.settings.sampler = Some(s);
                self.rebuild();
            }
            Command::HighlightRay(id) => {
                if self.pick.as_ref().is_some_and(|p| id < p.tree().rays.len()) {
                    self.selected = Some(id);
                    self.playing = false;
                }
            }
            Command::SetLight(i, on) => {
                if let Some(l) = self.settings.lights_on.get_mut(i) {
                    *l = on;
                    self.rebuild();
                }
            }
            Command::SetAccel(kind) => {
                self.settings.accel = kind;
                self.rebuild();
            }
            Command::ShowStructure(on) => self.show_structure = on,
            Command::ShowHeatmap(on) => self.show_heatmap = on,
            Command::SetFraming(f) => self.framing = f,
            Command::SetLegend(l) => self.legend = l,
            Command::OpenLesson(path) => self.open_lesson(&path),
            Command::LessonGoTo(i) => self.lesson_go_to(i),
            Command::LessonNext => {
                if let Some(i) = self.lesson.as_ref().map(|l| l.index + 1).filter(|i| *i < self.lesson_len())
                {
                    self.lesson_go_to(i);
                }
            }
            Command::LessonPrevious => {
                if let Some(i) = self.lesson.as_ref().and_then(|l| l.index.checked_sub(1)) {
                    self.lesson_go_to(i);
                }
            }
            Command::CloseLesson => {
                // The lesson's scene stays on screen, as its file has it: the step's own size,
                // samples, depth, lights and structure were the lesson's, not the user's.
                if self.lesson.take().is_some() {
                    let settings = LiveSettings::of(&self.loaded);
                    if settings != self.settings {
                        self.settings = settings;
                        self.rebuild();
                    }
                }
                self.prediction = None;
                self.presenting = false;
                self.blank = false;
            }
            Command::ToggleAnswer => {
                if let Some(l) = &mut self.lesson {
                    l.answer_shown = !l.answer_shown;
                }
            }
            Command::SetPresenting(on) => {
                self.presenting = on;
                self.blank &= on;
            }
            Command::ToggleBlank => self.blank = !self.blank && self.presenting,
            Command::Guess(at) => self.guess(at),
            Command::Study(c) => self.study.apply(c, &self.scene),
        }
    }

    fn lesson_len(&self) -> usize {
        self.lesson.as_ref().map_or(0, LessonSession::len)
    }

    fn open_lesson(&mut self, path: &std::path::Path) {
        match Lesson::from_file(path) {
            Ok(lesson) => {
                let root = lesson.default_root();
                self.lesson = Some(LessonSession {
                    lesson,
                    root,
                    index: 0,
                    resolved: None,
                    error: None,
                    answer_shown: false,
                });
                self.error = None;
                self.lesson_go_to(0);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Shows step `i` of the lesson by replaying its commands (the same list
    /// [`crate::lesson::commands`] gives tests), then sets up its prediction.
    fn lesson_go_to(&mut self, i: usize) {
        let Some(session) = &mut self.lesson else { return };
        if i >= session.len() {
            return;
        }
        session.index = i;
        session.answer_shown = false;
        let resolved = session.lesson.resolve_step(i, &session.root);
        self.prediction = None;
        match resolved {
            Ok(step) => {
                session.error = None;
                let commands = crate::lesson::commands(&step);
                let predict = step.predict;
                session.resolved = Some(step);
                // The commands pass through intermediate scenes; the render restarts only
                // if the scene they end on differs from the one on screen.
                let (before, version) = (self.scene.clone(), self.scene_version);
                for c in commands {
                    self.apply(c);
                }
                self.scene_version = if self.scene == before { version } else { version + 1 };
                if let Some((ray, reveal)) = predict {
                    self.prediction = Some(Prediction { ray, reveal, guess: None });
                }
            }
            Err(e) => {
                session.resolved = None;
                session.error = Some(e.to_string());
            }
        }
    }

    /// Scores a guess at the predicted ray and reveals it.
    fn guess(&mut self, at: [f64; 2]) {
        let (Some(pick), Some(p)) = (&self.pick, &mut self.prediction) else { return };
        if p.guess.is_some() {
            return;
        }
        let tree = pick.tree();
        let Some(ray) = tree.rays.get(p.ray) else { return };
        let plane = crate::diagram::CrossSection::choose(&self.scene, tree, self.plane);
        let score = crate::lesson::predict::score(&plane, ray, glam::DVec2::from_array(at));
        p.guess = Some((at, score));
        let (reveal, id) = (p.reveal, p.ray);
        self.step_to(reveal);
        self.selected = Some(id);
    }

    fn pick_pixel(&mut self, x: u32, y: u32) {
        let Ok(trace) = trace_pixel(&self.scene, x, y) else { return };
        let pick = Pick { pixel: (x, y), trace, sample: 0 };
        self.step = pick.tree().events.len();
        self.selected = Some(0);
        self.playing = false;
        self.pick = Some(pick);
    }

    /// Moves the timeline; the ray being worked on at that step becomes the selection.
    fn step_to(&mut self, k: usize) {
        let Some(pick) = &self.pick else { return };
        self.step = k.min(pick.tree().events.len());
        self.selected = self.step.checked_sub(1).map(|i| pick.tree().events[i].ray());
    }

    /// Selects a ray and jumps to the step where its hit (or miss) is known.
    fn select(&mut self, id: RayId) {
        let Some(pick) = &self.pick else { return };
        if id >= pick.tree().rays.len() {
            return;
        }
        let resolved =
            pick.tree().events.iter().position(|e| {
                e.ray() == id && matches!(e, crate::Event::Hit { .. } | crate::Event::Miss { .. })
            });
        if let Some(i) = resolved {
            self.step = i + 1;
        }
        self.selected = Some(id);
        self.playing = false;
    }

    fn tick(&mut self, dt: f32) {
        if !self.playing {
            return;
        }
        self.play_clock += dt * self.play_speed;
        while self.play_clock >= 1.0 {
            self.play_clock -= 1.0;
            if self.step >= self.last_step() {
                self.playing = false;
                return;
            }
            self.step_to(self.step + 1);
        }
    }

    /// Loads `source`; on failure keeps the current scene and shows the error.
    fn load(&mut self, source: SceneSource, reset_settings: bool) {
        let result = source.load();
        self.loaded_from(source, reset_settings, result);
    }

    /// Shows the scene read from `source`; on failure keeps the current one and shows why.
    fn loaded_from(&mut self, source: SceneSource, reset_settings: bool, result: Result<Scene, String>) {
        match result {
            Ok(scene) => {
                // A reload keeps what the user changed in the app and follows the file in
                // the rest; another scene starts from its own settings.
                self.settings = if reset_settings {
                    LiveSettings::of(&scene)
                } else {
                    self.settings.reloaded(&self.loaded, &scene)
                };
                self.source = source;
                self.loaded = scene;
                self.error = None;
                if reset_settings {
                    self.study.fit_aspect(&self.loaded);
                }
                self.rebuild();
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Re-applies the live settings and re-traces the picked pixel.
    fn rebuild(&mut self) {
        let (w, h) = (self.settings.width, self.settings.height);
        let mut scene = self.loaded.clone().with_image_size(w, h);
        if scene.settings.accel != self.settings.accel {
            scene = match scene.try_with_accel(self.settings.accel) {
                Ok(scene) => scene,
                // Too large for memory: the loaded scene keeps its own structure (the image
                // is the same), and the toolbar shows that one.
                Err(e) => {
                    let own = self.loaded.settings.accel;
                    self.error = Some(format!("{e}; kept `{}`", own.name()));
                    self.settings.accel = own;
                    self.loaded.clone().with_image_size(w, h)
                }
            };
        }
        scene.settings.max_depth = self.settings.max_depth;
        scene.settings.samples_per_pixel = self.settings.samples_per_pixel;
        scene.settings.sampler = self.settings.sampler;
        self.scene = scene.with_lights_on(&self.settings.lights_on);
        self.scene_version += 1;
        match self.pick.as_ref().map(|p| p.pixel) {
            Some((x, y)) if x < self.scene.camera.width && y < self.scene.camera.height => {
                let (step, selected) = (self.step, self.selected);
                let at_end = step >= self.last_step();
                let shape = |p: &Pick| (p.tree().rays.len(), p.tree().events.len());
                let old_shape = self.pick.as_ref().map(shape);
                self.pick_pixel(x, y);
                // Keep the user's place in the timeline where the new tree allows it: the end
                // stays the end; another step keeps its number, with the ray of its event.
                // A ray chosen by hand stays chosen only in a tree of the same shape (another
                // structure, a colour): in another tree its number names another ray.
                if !at_end && step < self.last_step() {
                    self.step_to(step);
                    if old_shape == self.pick.as_ref().map(shape) {
                        self.selected = selected;
                    }
                }
            }
            // The pixel is outside the new image: nothing is picked, so nothing is stepped.
            Some(_) => {
                self.pick = None;
                self.step = 0;
                self.selected = None;
                self.playing = false;
            }
            None => {}
        }
    }
}
