//! The egui front end: panels that draw [`AppState`] and send [`Command`]s.
//!
//! Layout: a toolbar on top (scene, lessons, settings, export), the timeline at the bottom,
//! the ray tree on the left, the render and the cross-section in the middle, and an open
//! lesson's panel on the right. Presenter mode hides all but the render, the diagram and
//! the narration, in large type, full screen.

mod diagram_view;
mod lesson_panel;
mod render_view;
mod study_panel;
mod timeline;
mod toolbar;
mod tree_view;

use super::loader::{Finished, Loading, SceneLoader};
use super::scenes::{SceneSource, shipped_scenes};
use super::state::{AppState, Command};
use super::study::StudyCommand;
use super::watch::FileWatch;
use super::worker::RenderWorker;
use diagram_view::DiagramView;
use render_view::RenderView;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;
pub use tree_view::ray_title;

/// The lessons of `dir` with their titles (files that do not parse are listed by name, so
/// that opening one shows its error).
pub fn lessons_of(dir: &Path) -> Vec<(PathBuf, String)> {
    crate::lesson::lessons_in(dir)
        .into_iter()
        .map(|p| {
            let title = crate::lesson::Lesson::from_file(&p).map_or_else(
                |_| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
                |l| l.title,
            );
            (p, title)
        })
        .collect()
}

/// A call that repaints the UI from another thread, once the UI's context is known.
fn waker(repaint: &Arc<Mutex<Option<egui::Context>>>) -> impl Fn() + Send + 'static {
    let repaint = repaint.clone();
    move || {
        if let Some(ctx) = repaint.lock().ok().and_then(|c| c.clone()) {
            ctx.request_repaint();
        }
    }
}

/// What Export says when there is no pixel to draw.
const PICK_FIRST: &str = "pick a pixel first";

/// The whole debugger UI: one struct, so tests drive exactly what the window runs.
pub struct RayscopeUi {
    /// The state; change it only through [`RayscopeUi::dispatch`].
    pub state: AppState,
    /// The scenes offered in the scene list.
    pub scenes: Vec<SceneSource>,
    /// UI scale (for projectors); remembered between runs by the desktop app.
    pub ui_zoom: f32,
    /// The last message for the user (exports, reloads).
    pub status: Option<String>,
    /// Text of the "open file" box.
    pub open_path: String,
    /// Folder exports are written to.
    pub export_dir: String,
    /// How long a load of a scene may hold the window before it goes on in the background
    /// (the toolbar then shows it, and the last scene stays live). Small scenes load within
    /// it, so choosing one swaps the scene at once, without a frame of the old one.
    pub load_wait: std::time::Duration,
    /// The lessons offered in the lesson picker: file and title.
    pub lessons: Vec<(PathBuf, String)>,
    /// Whether the window was last asked to be full screen.
    fullscreen: bool,
    /// Presenter mode as last drawn (entering or leaving it changes full screen).
    was_presenting: bool,
    /// The lesson (file) and step whose text was last shown: a new one starts at its top,
    /// whatever scroll offset egui kept, from this run or a saved one.
    lesson_text_shown: Option<(PathBuf, usize)>,
    /// Whether the answer on screen has been scrolled into view: an answer revealed below
    /// the fold (long narration, large type) is brought up once, then the presenter scrolls.
    answer_in_view: bool,
    /// The theme to go back to when presenter mode ends.
    desk_visuals: Option<egui::Visuals>,
    render: RenderView,
    diagram: DiagramView,
    study_view: study_panel::StudyView,
    worker: RenderWorker,
    requested: Option<u64>,
    watch: Option<FileWatch>,
    loader: SceneLoader,
    /// Whether the load in progress was started by a change of the file on disk.
    load_from_watch: bool,
    repaint: Arc<Mutex<Option<egui::Context>>>,
    last_frame: Option<Instant>,
}

/// Below this width (in points) the middle of the workbench stacks the render above the
/// diagram instead of setting them side by side.
const NARROW_MIDDLE: f32 = 560.0;

impl RayscopeUi {
    /// The UI on `source`, offering the scenes of `scenes_dir`. `ctx` (if known) is woken
    /// when a render pass or a file change arrives.
    pub fn new(source: SceneSource, scenes_dir: &Path, ctx: Option<egui::Context>) -> RayscopeUi {
        let repaint = Arc::new(Mutex::new(ctx));
        let wake = waker(&repaint);
        let state = AppState::new(source);
        let mut ui = RayscopeUi {
            scenes: shipped_scenes(scenes_dir),
            ui_zoom: 1.0,
            status: None,
            open_path: String::new(),
            export_dir: ".".into(),
            load_wait: std::time::Duration::from_millis(200),
            lessons: scenes_dir.parent().map(|root| lessons_of(&root.join("lessons"))).unwrap_or_default(),
            fullscreen: false,
            was_presenting: false,
            lesson_text_shown: None,
            answer_in_view: false,
            desk_visuals: None,
            render: RenderView::default(),
            diagram: DiagramView::default(),
            study_view: study_panel::StudyView::default(),
            worker: RenderWorker::start(wake),
            requested: None,
            watch: None,
            loader: SceneLoader::default(),
            load_from_watch: false,
            repaint,
            last_frame: None,
            state,
        };
        ui.rewatch();
        ui
    }

    /// The UI opening on `source` read in the background, as the desktop app starts: a
    /// scene that reads within [`RayscopeUi::load_wait`] is there before the first frame,
    /// as with [`RayscopeUi::new`]; a slower one (a large mesh) arrives while the window
    /// already shows the built-in scene and the bar says what is loading. A scene that
    /// cannot be read leaves the built-in one with its error shown, as `new` does.
    pub fn opening(source: SceneSource, scenes_dir: &Path, ctx: Option<egui::Context>) -> RayscopeUi {
        let mut ui = RayscopeUi::new(SceneSource::Builtin, scenes_dir, ctx);
        if source != SceneSource::Builtin {
            ui.dispatch(Command::LoadScene(source));
        }
        ui
    }

    /// Applies a command, then what follows from it outside the state (file watching).
    /// Loads and reloads read the file on a thread of their own ([`RayscopeUi::load_wait`]);
    /// the scene they read arrives as [`Command::SceneLoaded`].
    pub fn dispatch(&mut self, command: Command) {
        match command {
            Command::LoadScene(source) => {
                // The bar's note was about the scene before; a path typed for another scene
                // than the one now chosen would read as the scene shown.
                self.status = None;
                if source.path() != Some(Path::new(self.open_path.trim())) {
                    self.open_path.clear();
                }
                self.start_load(source, true, false);
                return;
            }
            Command::ReloadScene => {
                self.reload(false);
                return;
            }
            _ => {}
        }
        if matches!(command, Command::PickPixel(..)) && self.status.as_deref() == Some(PICK_FIRST) {
            self.status = None;
        }
        let loaded = matches!(command, Command::SceneLoaded(_));
        let source = self.state.source.clone();
        self.state.apply(command);
        if loaded {
            self.rewatch();
        } else if self.state.source != source {
            // A lesson's step loaded its own scene: newer than any load still going on.
            self.loader.cancel();
        }
        // A path typed for another scene than the one now shown would read as that scene's.
        if self.state.source != source && self.state.source.path() != Some(Path::new(self.open_path.trim())) {
            self.open_path.clear();
        }
    }

    /// Reads the current scene again, or, while another is being read, that one (it is
    /// the scene the user asked for last).
    fn reload(&mut self, from_watch: bool) {
        let (source, reset) = match self.loader.pending() {
            Some((source, reset)) => (source.clone(), reset),
            None => (self.state.source.clone(), false),
        };
        self.start_load(source, reset, from_watch);
    }

    /// Starts reading `source` and waits up to [`RayscopeUi::load_wait`] for it.
    fn start_load(&mut self, source: SceneSource, reset_settings: bool, from_watch: bool) {
        self.loader.start(source, reset_settings, waker(&self.repaint));
        self.load_from_watch = from_watch;
        if !self.load_wait.is_zero()
            && let Some(done) = self.loader.wait(self.load_wait)
        {
            self.finish_load(done);
        }
    }

    /// Shows a scene that has been read, with a note in the bar when it was a reload of a
    /// changed file or took long enough to be waited for.
    fn finish_load(&mut self, done: Finished) {
        let Finished { scene, took } = done;
        let label = scene.source.label();
        let ok = scene.result.is_ok();
        self.dispatch(Command::SceneLoaded(Box::new(scene)));
        if self.load_from_watch {
            self.status = Some(if ok {
                format!("reloaded {label}")
            } else {
                "the scene file changed but has errors: keeping the last good scene".into()
            });
        } else if ok && took >= std::time::Duration::from_secs(1) {
            self.status = Some(format!("loaded {label} in {:.1} s", took.as_secs_f64()));
        }
    }

    /// The scene being read in the background, if any.
    pub fn loading(&self) -> Option<Loading> {
        self.loader.loading()
    }

    /// Stops waiting for the scene being read (the scene on screen stays).
    pub fn cancel_load(&mut self) {
        if self.loader.cancel() {
            self.status = Some("stopped loading: the scene on screen stays".into());
        }
    }

    /// Watches the files of the scene on screen: its file and its inputs (meshes, an
    /// environment map), so that saving any of them reloads it.
    fn rewatch(&mut self) {
        let files: Vec<PathBuf> = match self.state.source.path() {
            Some(path) => std::iter::once(path.to_owned()).chain(self.state.loaded.input_files()).collect(),
            None => Vec::new(),
        };
        if self.watch.as_ref().map(|w| w.paths().to_vec()) == Some(FileWatch::key(&files)) {
            return;
        }
        self.watch = if files.is_empty() { None } else { FileWatch::new(&files, waker(&self.repaint)) };
    }

    /// How many times the cross-section has been drawn (each redraw counts once).
    pub fn diagram_draws(&self) -> u64 {
        self.diagram.draws
    }

    /// Whether the heatmap of the current scene is ready to show.
    pub fn heatmap_ready(&self) -> bool {
        self.render.heatmap_ready(self.state.scene_version)
    }

    /// Where the Study chart drew configuration `row` (an index into the study's rows) in
    /// the last frame, if it did: for tests and tools that click the chart as a user would.
    pub fn study_point_on_screen(&self, row: usize) -> Option<egui::Pos2> {
        self.study_view.points_on_screen.get(row).copied().flatten()
    }

    /// Whether the render of the current scene has reached full resolution.
    pub fn render_complete(&self) -> bool {
        self.render.is_complete(self.state.scene_version)
    }

    /// Draws one frame.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if let Ok(mut slot) = self.repaint.lock() {
            slot.get_or_insert_with(|| ctx.clone());
        }
        if (ctx.zoom_factor() - self.ui_zoom).abs() > 1e-3 {
            ctx.set_zoom_factor(self.ui_zoom);
        }
        self.background_work(&ctx);
        self.keyboard(&ctx);

        if self.state.presenting != self.was_presenting {
            self.was_presenting = self.state.presenting;
            self.set_fullscreen(&ctx, self.state.presenting);
            // A projector wants dark ink on a light ground; the desk keeps its own theme.
            if self.state.presenting {
                self.desk_visuals = Some(ctx.global_style().visuals.clone());
                ctx.set_visuals(egui::Visuals::light());
            } else if let Some(v) = self.desk_visuals.take() {
                ctx.set_visuals(v);
            }
            ctx.request_repaint();
        }
        if self.state.presenting {
            self.presenter(ui);
        } else {
            self.workbench(ui);
        }
        if self.state.playing {
            ctx.request_repaint();
        } else if !self.render_complete() {
            // The render thread wakes the UI after each pass; this is only a safety net.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    fn set_fullscreen(&mut self, ctx: &egui::Context, on: bool) {
        if self.fullscreen != on {
            self.fullscreen = on;
            ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(on));
        }
    }

    /// The everyday layout: toolbar, tree, render and diagram, timeline, lesson panel.
    fn workbench(&mut self, ui: &mut egui::Ui) {
        // The side panels share the window with the render and the diagram: in a small
        // window (a laptop at 800x600, a projector at low resolution) each is kept to a
        // share of its width, so that the middle never shrinks to nothing.
        let window = ui.available_width();
        let sides = usize::from(self.state.study.open) + usize::from(self.state.lesson.is_some());
        let tree_max = window * if sides > 0 { 0.28 } else { 0.4 };
        let lesson_max = window * if sides > 1 { 0.25 } else { 0.34 };
        let study_max = window * if sides > 1 { 0.3 } else { 0.42 };
        let panel = |p: egui::Panel, default: f32, max: f32| {
            p.resizable(true).default_size(default.min(max)).max_size(max.max(120.0))
        };
        egui::Panel::top("toolbar").show(ui, |ui| toolbar::show(self, ui));
        egui::Panel::bottom("timeline").show(ui, |ui| timeline::show(self, ui));
        if self.state.study.open {
            panel(egui::Panel::right("study"), 600.0, study_max).show(ui, |ui| study_panel::show(self, ui));
        }
        panel(egui::Panel::left("ray-tree"), 330.0, tree_max).show(ui, |ui| {
            if let Some(command) = tree_view::show(&self.state, ui) {
                self.dispatch(command);
            }
        });
        if self.state.lesson.is_some() {
            panel(egui::Panel::right("lesson"), 320.0, lesson_max).show(ui, |ui| {
                lesson_panel::show(self, ui, 16.0);
            });
        }
        let mut commands = Vec::new();
        egui::CentralPanel::default().show(ui, |ui| {
            let avail = ui.available_size();
            let cam = &self.state.scene.camera;
            let aspect = cam.width as f32 / cam.height.max(1) as f32;
            let top_down = egui::Layout::top_down(egui::Align::Min);
            let narrow = avail.x < NARROW_MIDDLE;
            let render_size = if narrow {
                // Too narrow for two columns: the render above (at most 40% of the height),
                // the diagram below it, across the whole width.
                egui::vec2(avail.x, (avail.x / aspect + 24.0).min(avail.y * 0.4).max(80.0))
            } else {
                // The render takes the width its aspect ratio needs at the full height (at
                // most 58% of the width), the diagram the rest: no empty band under a wide
                // render. Beside a lesson or a study, whose side panel narrows the middle,
                // the render keeps at most 45%, so that the diagram the narration talks
                // about stays wider.
                let share = if sides > 0 { 0.45 } else { 0.58 };
                egui::vec2((avail.x * share).min((avail.y - 56.0).max(60.0) * aspect).max(120.0), avail.y)
            };
            let mut views = |ui: &mut egui::Ui| {
                ui.allocate_ui_with_layout(render_size, top_down, |ui| {
                    commands.extend(self.render.show(&self.state, ui, false));
                });
                ui.allocate_ui_with_layout(ui.available_size(), top_down, |ui| {
                    commands.extend(self.diagram.show(&self.state, ui, false));
                });
            };
            if narrow {
                views(ui);
            } else {
                ui.horizontal_top(views);
            }
        });
        for command in commands {
            self.dispatch(command);
        }
    }

    /// Presenter mode: the render and the narration on the left, the diagram as large as
    /// the window allows on the right, nothing else; B blanks the screen.
    fn presenter(&mut self, ui: &mut egui::Ui) {
        if self.state.blank {
            egui::CentralPanel::default().frame(egui::Frame::new().fill(egui::Color32::BLACK)).show(
                ui,
                |ui| {
                    ui.allocate_space(ui.available_size());
                },
            );
            return;
        }
        let width = ui.available_width();
        let height = ui.available_height();
        let mut commands = Vec::new();
        egui::Panel::left("presenter-left").exact_size(width * 0.4).resizable(false).show(ui, |ui| {
            ui.allocate_ui(egui::vec2(ui.available_width(), height * 0.42), |ui| {
                commands.extend(self.render.show(&self.state, ui, true));
            });
            if let Some(path) = self.selected_path() {
                ui.label(path);
            }
            ui.separator();
            lesson_panel::show(self, ui, 22.0);
            if self.state.lesson.is_none() {
                ui.label(egui::RichText::new(self.state.caption()).size(22.0));
            }
        });
        egui::CentralPanel::default().show(ui, |ui| {
            commands.extend(self.diagram.show(&self.state, ui, true));
        });
        for command in commands {
            self.dispatch(command);
        }
    }

    /// The selected ray's path from the primary ray, coloured by kind, in large type: the
    /// tree's emphasis of the highlighted ray when the tree itself is hidden.
    fn selected_path(&self) -> Option<egui::text::LayoutJob> {
        let pick = self.state.pick.as_ref()?;
        let tree = pick.tree();
        let mut id = self.state.selected?;
        let mut chain = Vec::new();
        while let Some(r) = tree.rays.get(id) {
            chain.push(r);
            match r.parent {
                Some(p) if chain.len() < 64 => id = p,
                _ => break,
            }
        }
        let mut job = egui::text::LayoutJob::default();
        for (i, r) in chain.iter().rev().enumerate() {
            let [cr, cg, cb, _] = crate::diagram::kind_color(r.kind);
            let last = i + 1 == chain.len();
            let format = egui::TextFormat {
                font_id: egui::FontId::proportional(if last { 22.0 } else { 18.0 }),
                color: egui::Color32::from_rgb(cr, cg, cb),
                background: if last {
                    egui::Color32::from_rgb(255, 240, 170)
                } else {
                    egui::Color32::TRANSPARENT
                },
                ..Default::default()
            };
            if i > 0 {
                job.append(
                    "  >  ",
                    0.0,
                    egui::TextFormat { font_id: egui::FontId::proportional(18.0), ..Default::default() },
                );
            }
            job.append(&format!("ray {} {}", r.id, r.kind.name()), 0.0, format);
        }
        Some(job)
    }

    /// Render passes, file changes and the play clock.
    fn background_work(&mut self, ctx: &egui::Context) {
        let version = self.state.scene_version;
        if self.requested != Some(version) {
            self.worker.request(version, Arc::new(self.state.scene.clone()));
            self.requested = Some(version);
        }
        for pass in self.worker.finished() {
            if pass.version == version {
                self.render.accept(ctx, pass);
            }
        }
        if self.state.study.is_running() {
            self.dispatch(Command::Study(StudyCommand::Poll));
            // The study thread does not wake the UI: the progress bar is polled.
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        if let Some(done) = self.loader.poll() {
            self.finish_load(done);
        }
        if self.watch.as_ref().is_some_and(FileWatch::changed) {
            // A change to the scene on screen matters unless another one is on its way.
            if self.loader.pending().is_none_or(|(source, _)| *source == self.state.source) {
                self.reload(true);
            }
        }
        if self.loader.loading().is_some() {
            // The loading thread wakes the UI when done; this keeps the bar's clock going.
            ctx.request_repaint_after(std::time::Duration::from_millis(250));
        }
        let now = Instant::now();
        if let Some(last) = self.last_frame.replace(now) {
            self.dispatch(Command::Tick((now - last).as_secs_f32().min(0.25)));
        }
    }

    fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        use egui::Key;
        let keys = [
            Key::ArrowRight,
            Key::ArrowLeft,
            Key::ArrowDown,
            Key::ArrowUp,
            Key::PageDown,
            Key::PageUp,
            Key::Home,
            Key::End,
            Key::Space,
            Key::A,
            Key::B,
            Key::Period,
            Key::F,
            Key::F5,
            Key::Escape,
        ];
        // Every press in the order it came, so two presses in one frame (a clicker's quick
        // double step) are two steps.
        let pressed: Vec<Key> = ctx.input(|i| {
            i.events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Key { key, pressed: true, .. } if keys.contains(key) => Some(*key),
                    _ => None,
                })
                .collect()
        });
        for key in pressed {
            if let Some(command) = self.key_command(key) {
                self.dispatch(command);
            } else if key == Key::F {
                let on = !self.fullscreen;
                self.set_fullscreen(ctx, on);
            }
        }
    }

    /// What a key does. With a lesson open, the keys presenter clickers send (PageDown,
    /// PageUp, the arrows, Space) move through the lesson's steps; without one, the arrows
    /// move through the event log. `None` for F, which toggles full screen outside the state.
    pub fn key_command(&self, key: egui::Key) -> Option<Command> {
        use egui::Key;
        let lesson = self.state.lesson.is_some();
        let presenting = self.state.presenting;
        Some(match key {
            Key::PageDown | Key::ArrowRight | Key::ArrowDown | Key::Space if lesson => Command::LessonNext,
            Key::PageUp | Key::ArrowLeft | Key::ArrowUp if lesson => Command::LessonPrevious,
            Key::Home if lesson => Command::LessonGoTo(0),
            Key::End if lesson => Command::LessonGoTo(self.state.lesson.as_ref().map_or(0, |l| l.len() - 1)),
            Key::A if lesson => Command::ToggleAnswer,
            Key::B | Key::Period if presenting => Command::ToggleBlank,
            Key::F5 if !presenting => Command::SetPresenting(true),
            Key::Escape if presenting => Command::SetPresenting(false),
            Key::ArrowRight if !lesson => Command::StepForward,
            Key::ArrowLeft if !lesson => Command::StepBack,
            Key::Home => Command::StepFirst,
            Key::End => Command::StepLast,
            Key::Space => Command::TogglePlay,
            _ => return None,
        })
    }

    /// Saves the full-resolution render as a PNG in the export folder.
    fn export_render(&mut self) {
        let dir = PathBuf::from(&self.export_dir);
        if let Err(message) = export_folder(&dir) {
            self.status = Some(message);
            return;
        }
        let path = dir.join(format!("{}-render.png", self.state.scene.name));
        // The render on screen once it is whole (the same image: one code path renders
        // both); before that, rendered here, in full.
        let saved = match self.render.full_image(self.state.scene_version) {
            Some(image) => image.save_png(&path),
            None => crate::render::try_render_with(&self.state.scene, || crate::tracer::NoObserver, &|| {})
                .and_then(|r| r.image.save_png(&path)),
        };
        self.status = Some(match saved {
            Ok(()) => format!("saved {}", crate::limits::shown_path(&path)),
            Err(e) => e.to_string(),
        });
    }

    /// Saves the current step, or every step, of the diagram as PNGs. The files are staged
    /// and land together, so a failure part way leaves what the folder held before.
    fn export_diagram(&mut self, all: bool) {
        let Some(pick) = &self.state.pick else {
            self.status = Some(PICK_FIRST.into());
            return;
        };
        let stem = format!("{}-{}-{}", self.state.scene.name, pick.pixel.0, pick.pixel.1);
        let steps: Vec<usize> =
            if all { (0..=pick.tree().events.len()).collect() } else { vec![self.state.step] };
        let dir = PathBuf::from(&self.export_dir);
        if let Err(message) = export_folder(&dir) {
            self.status = Some(message);
            return;
        }
        let mut staged = crate::output::StagedFiles::new();
        for step in &steps {
            // Drawn as on screen (plane, framing, legend, boxes, selection), at the
            // diagram's own size.
            let options = crate::diagram::DiagramOptions {
                plane: self.state.plane,
                step: *step,
                selected: self.state.selected,
                framing: self.state.framing,
                legend: self.state.legend,
                structure: self.state.show_structure,
                ..Default::default()
            };
            let path = dir.join(format!("{stem}-{step:03}.png"));
            let written = crate::diagram::draw(&self.state.scene, pick.tree(), &options)
                .map_err(|e| e.to_string())
                .and_then(|pixmap| {
                    let png = crate::image::encode_pixmap_png(&pixmap)
                        .map_err(|e| format!("cannot encode {}: {e}", crate::limits::shown_path(&path)))?;
                    staged.stage(&path, |w| w.write_all(&png)).map_err(|e| e.to_string())
                });
            if let Err(message) = written {
                self.status = Some(message);
                return;
            }
        }
        let written = staged.len();
        self.status = Some(match staged.commit() {
            Ok(()) => format!(
                "saved {} to {}",
                crate::limits::counted(written as u64, "diagram step"),
                crate::limits::shown_path(&dir)
            ),
            Err(e) => e.to_string(),
        });
    }
}

/// Makes the export folder `dir` if it is not there yet (as `lesson --export` does); the
/// error names it.
fn export_folder(dir: &Path) -> Result<(), String> {
    if dir.as_os_str().is_empty() || dir.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        format!(
            "cannot make the export folder {}: {}",
            crate::limits::shown_path(dir),
            crate::limits::io_words(&e)
        )
    })
}
