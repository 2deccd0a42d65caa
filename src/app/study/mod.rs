//! The Study panel's state: the form, a study running on a thread of its own, what it has
//! measured so far and the configuration picked on the chart. No egui here: the panel is
//! driven and tested through [`StudyCommand`]s, as the rest of the app is.
//!
//! The study is the one `rayscope study` runs ([`crate::study`]): a stratified reference,
//! then every value of the varied axis at every sample count, each timed and compared with
//! the reference; the chart plots each configuration's RMSE against its time.

pub mod chart;
mod job;

use crate::Scene;
use crate::study::fit::{Fit, fits};
use crate::study::{Axis, Measured, Reference, Row, Vary, mark_pareto, metrics, reference_key};
use job::{Job, Update};
use std::sync::mpsc::TryRecvError;

/// What the user typed into the panel's fields. Checked only when a study is run; the
/// fields hold text so that a half-typed list is never lost.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyForm {
    /// The axis and its values, as `--vary` takes them: `sampler=random,stratified,sobol`.
    pub vary: String,
    /// Sample counts, comma-separated.
    pub spp: String,
    /// Width of the study's renders.
    pub width: u32,
    /// Height of the study's renders.
    pub height: u32,
    /// Timed renders per configuration (the median time is kept).
    pub runs: u32,
    /// Samples per pixel of the reference; empty for the command line's default.
    pub reference_spp: String,
}

/// The default width of a study's renders: small, so that a study takes seconds.
pub const DEFAULT_WIDTH: u32 = 96;

impl StudyForm {
    /// The defaults for `scene`: three samplers at 1 to 64 spp, 96 pixels wide with the
    /// scene's aspect ratio, one run, the default reference.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> StudyForm {
        let (width, height) = size_for(scene);
        StudyForm {
            vary: "sampler=random,stratified,sobol".into(),
            spp: "1,4,16,64".into(),
            width,
            height,
            runs: 1,
            reference_spp: String::new(),
        }
    }

    /// The study the fields describe, or what is wrong with them, in words.
    pub fn plan(&self) -> Result<Plan, String> {
        let vary = Vary::parse(&self.vary).map_err(|e| format!("vary: {e}"))?;
        let spp = parse_spp(&self.spp)?;
        let side = |name: &str, v: u32| crate::limits::image_side(v).map_err(|e| format!("{name}: {e}"));
        let (width, height) = (side("width", self.width)?, side("height", self.height)?);
        let runs = crate::limits::bench_runs(self.runs as usize).map_err(|e| format!("runs: {e}"))? as u32;
        let text = self.reference_spp.trim();
        let reference_spp = if text.is_empty() || text == "auto" {
            default_reference_spp(&spp)
        } else {
            let n: u32 =
                text.parse().map_err(|_| format!("reference spp `{text}`: expected a whole number"))?;
            crate::limits::samples(n).map_err(|e| format!("reference spp: {e}"))?
        };
        Ok(Plan { vary, spp, width, height, runs, reference_spp })
    }
}

/// A study's size for `scene`: [`DEFAULT_WIDTH`] wide with the camera's aspect ratio.
fn size_for(scene: &Scene) -> (u32, u32) {
    let (w, h) = (scene.camera.width.max(1), scene.camera.height.max(1));
    let height = (f64::from(DEFAULT_WIDTH) * f64::from(h) / f64::from(w)).round();
    (DEFAULT_WIDTH, (height as u32).clamp(1, crate::limits::MAX_IMAGE_SIDE))
}

/// Parses `1,4,16`: at least one count, each a valid number of samples per pixel
/// (repeats are dropped, the order is kept).
pub fn parse_spp(text: &str) -> Result<Vec<u32>, String> {
    let mut counts = Vec::new();
    for word in text.split(',').map(str::trim).filter(|w| !w.is_empty()) {
        let n: u32 = word.parse().map_err(|_| format!("spp `{word}`: expected a whole number"))?;
        let n = crate::limits::samples(n).map_err(|e| format!("spp `{word}`: {e}"))?;
        if !counts.contains(&n) {
            counts.push(n);
        }
    }
    if counts.is_empty() {
        return Err("spp: give at least one sample count (e.g. 1,4,16,64)".into());
    }
    Ok(counts)
}

pub use crate::study::default_reference_spp;

/// A checked study: what the form asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The axis and its values.
    pub vary: Vary,
    /// Sample counts.
    pub spp: Vec<u32>,
    /// Width of every render.
    pub width: u32,
    /// Height of every render.
    pub height: u32,
    /// Timed renders per configuration.
    pub runs: u32,
    /// Samples per pixel of the reference.
    pub reference_spp: u32,
}

impl Plan {
    /// Configurations measured: every value at every sample count.
    #[must_use]
    pub fn configurations(&self) -> usize {
        self.vary.values.len() * self.spp.len()
    }

    /// The configuration measured `index`-th: its method's name and sample count.
    #[must_use]
    pub fn configuration(&self, index: usize) -> Option<(String, u32)> {
        let value = self.vary.values.get(index / self.spp.len().max(1))?;
        Some((value.label(), *self.spp.get(index % self.spp.len().max(1))?))
    }
}

/// Where a study is.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyStatus {
    /// Nothing has been run.
    Idle,
    /// Rendering.
    Running,
    /// Cancel was asked; the render under way finishes first.
    Cancelling,
    /// Every configuration is measured.
    Finished,
    /// Stopped by the user; what was measured stays.
    Cancelled,
    /// Stopped by an error (also in [`StudyState::error`]).
    Failed(String),
}

/// How far a running study is.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Rows rendered over rows to render, reference included: 0 to 1.
    pub fraction: f32,
    /// Whether the reference is done.
    pub reference_done: bool,
    /// Configurations measured.
    pub done: usize,
    /// Configurations to measure.
    pub total: usize,
    /// What is being rendered, in words.
    pub doing: String,
}

/// One pixel of a measured configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelError {
    /// The error [`metrics::error_map`] gives it: `|x − r|` averaged over the channels.
    pub error: f64,
    /// The configuration's colour there.
    pub render: glam::Vec3,
    /// The reference's colour there.
    pub reference: glam::Vec3,
}

/// What a study has measured, growing as configurations finish.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// The scene's name.
    pub scene: String,
    /// What was varied.
    pub axis: Axis,
    /// The study as planned.
    pub plan: Plan,
    /// The reference, once rendered.
    pub reference: Option<Reference>,
    /// Each configuration's numbers and render, in the order they were measured.
    pub measured: Vec<Measured>,
    /// The rows of `measured`, with the Pareto front marked over all of them.
    pub rows: Vec<Row>,
    /// Each method's fitted slopes.
    pub fits: Vec<Fit>,
    /// Each configuration's error per pixel ([`metrics::error_map`]).
    pub errors: Vec<Vec<f64>>,
    /// The top of the error images' colour scale: the 99th percentile over all of them,
    /// so that the images can be compared with one another.
    pub error_scale: f64,
}

impl StudyResults {
    fn new(scene: &Scene, plan: Plan) -> StudyResults {
        StudyResults {
            scene: scene.name.clone(),
            axis: plan.vary.axis,
            plan,
            reference: None,
            measured: Vec::new(),
            rows: Vec::new(),
            fits: Vec::new(),
            errors: Vec::new(),
            error_scale: 1e-6,
        }
    }

    fn add(&mut self, m: Measured) {
        if let Some(reference) = &self.reference {
            self.errors.push(metrics::error_map(&m.image, &reference.image));
        }
        self.measured.push(m);
        self.rows = self.measured.iter().map(|m| m.row.clone()).collect();
        mark_pareto(&mut self.rows);
        self.fits = fits(&self.rows);
        self.error_scale = crate::study::metrics::error_scale(&self.errors);
    }

    /// Pixel `(x, y)` of configuration `index`: its error and both colours.
    #[must_use]
    pub fn pixel(&self, index: usize, x: u32, y: u32) -> Option<PixelError> {
        let m = self.measured.get(index)?;
        let reference = self.reference.as_ref()?;
        if x >= m.image.width || y >= m.image.height {
            return None;
        }
        let i = y as usize * m.image.width as usize + x as usize;
        Some(PixelError {
            error: *self.errors.get(index)?.get(i)?,
            render: *m.image.pixels.get(i)?,
            reference: *reference.image.pixels.get(i)?,
        })
    }

    /// Each row's point on the chart ([`chart::point`]), `None` where it has no place on
    /// log–log axes.
    #[must_use]
    pub fn chart_points(&self) -> Vec<Option<[f64; 2]>> {
        self.rows.iter().map(chart::point).collect()
    }
}

/// Everything the Study panel can do.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyCommand {
    /// Show or hide the panel (a running study goes on either way).
    Show(bool),
    /// Check the form and start the study on the scene as it is now.
    Run,
    /// Stop after the render under way.
    Cancel,
    /// Take what the study thread has finished (each frame).
    Poll,
    /// Pick a configuration (an index into [`StudyResults::rows`]), or none.
    Select(Option<usize>),
}

/// The panel's state.
pub struct StudyState {
    /// Whether the panel is shown.
    pub open: bool,
    /// The fields; edited directly by the panel, checked on [`StudyCommand::Run`].
    pub form: StudyForm,
    /// What went wrong last (a field, or the study itself), in words.
    pub error: Option<String>,
    /// Where the study is.
    pub status: StudyStatus,
    /// The latest study's measurements (kept when it is cancelled or fails).
    pub results: Option<StudyResults>,
    /// The picked configuration (an index into the rows).
    pub selected: Option<usize>,
    /// Bumped whenever the results or the selection change, so views redraw.
    pub version: u64,
    job: Option<Job>,
    /// The last reference, by [`reference_key`]: running again on the same scene, size and
    /// reference count reuses it.
    cached_reference: Option<(u64, Reference)>,
}

impl StudyState {
    /// The panel, closed, with the defaults for `scene`.
    #[must_use]
    pub fn new(scene: &Scene) -> StudyState {
        StudyState {
            open: false,
            form: StudyForm::for_scene(scene),
            error: None,
            status: StudyStatus::Idle,
            results: None,
            selected: None,
            version: 0,
            job: None,
            cached_reference: None,
        }
    }

    /// Whether a study thread is still working (running or finishing a cancelled render).
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// The study's size follows a newly loaded scene's aspect ratio (its width stays).
    pub fn fit_aspect(&mut self, scene: &Scene) {
        let (w, h) = (scene.camera.width.max(1), scene.camera.height.max(1));
        let width = self.form.width.max(1);
        let height = (f64::from(width) * f64::from(h) / f64::from(w)).round() as u32;
        self.form.height = height.clamp(1, crate::limits::MAX_IMAGE_SIDE);
    }

    /// How far the running study is (`None` when none runs).
    #[must_use]
    pub fn progress(&self) -> Option<Progress> {
        let job = self.job.as_ref()?;
        let results = self.results.as_ref()?;
        let plan = &results.plan;
        let (done, total) = (results.measured.len(), plan.configurations());
        let reference_done = results.reference.is_some();
        let doing = if !reference_done {
            format!("reference: {} stratified spp", plan.reference_spp)
        } else if let Some((method, spp)) = plan.configuration(done) {
            format!("configuration {} of {total}: {method} at {spp} spp", done + 1)
        } else {
            "finishing".into()
        };
        Some(Progress { fraction: job.fraction(), reference_done, done, total, doing })
    }

    /// Applies one command to the study of `scene` (the scene as the app traces it).
    pub fn apply(&mut self, command: StudyCommand, scene: &Scene) {
        match command {
            StudyCommand::Show(on) => self.open = on,
            StudyCommand::Run => self.run(scene),
            StudyCommand::Cancel => {
                if let Some(job) = &self.job {
                    job.cancel();
                    self.status = StudyStatus::Cancelling;
                }
            }
            StudyCommand::Poll => self.poll(),
            StudyCommand::Select(index) => {
                let valid = index.filter(|i| self.results.as_ref().is_some_and(|r| *i < r.rows.len()));
                if valid != self.selected {
                    self.selected = valid;
                    self.version += 1;
                }
            }
        }
    }

    fn run(&mut self, scene: &Scene) {
        if self.job.is_some() {
            self.error = Some("a study is still running: cancel it or wait for it to finish".into());
            return;
        }
        let plan = match self.form.plan() {
            Ok(plan) => plan,
            Err(e) => {
                self.error = Some(e);
                return;
            }
        };
        let scene = scene.clone().with_image_size(plan.width, plan.height);
        let key = reference_key(&scene, plan.reference_spp, crate::sampling::Sampler::Stratified);
        let cached = self.cached_reference.as_ref().filter(|(k, _)| *k == key).map(|(_, r)| r.clone());
        self.error = None;
        self.selected = None;
        self.results = Some(StudyResults::new(&scene, plan.clone()));
        self.status = StudyStatus::Running;
        self.version += 1;
        match Job::start(scene, plan, cached, key) {
            Ok(job) => self.job = Some(job),
            Err(e) => self.fail(format!("cannot start the study thread: {e}")),
        }
    }

    fn fail(&mut self, message: String) {
        self.job = None;
        self.status = StudyStatus::Failed(message.clone());
        self.error = Some(message);
        self.version += 1;
    }

    /// Takes every update the thread has sent.
    fn poll(&mut self) {
        loop {
            let Some(job) = &self.job else { return };
            let update = match job.updates.try_recv() {
                Ok(update) => update,
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    Update::Failed("the study thread stopped without finishing".into())
                }
            };
            match update {
                Update::Reference(reference) => {
                    let key = job.reference_key;
                    self.cached_reference = Some((key, reference.clone()));
                    if let Some(r) = &mut self.results {
                        r.reference = Some(reference);
                    }
                }
                Update::Measured(m) => {
                    if let Some(r) = &mut self.results {
                        r.add(*m);
                    }
                }
                Update::Finished => {
                    self.job = None;
                    self.status = StudyStatus::Finished;
                }
                Update::Cancelled => {
                    self.job = None;
                    self.status = StudyStatus::Cancelled;
                }
                Update::Failed(message) => self.fail(message),
            }
            self.version += 1;
        }
    }
}
