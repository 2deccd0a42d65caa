//! The egui front end: panels that draw [`AppState`] and send [`Command`]s.
//!
//! Layout: a toolbar on top (scene, settings, export), the timeline at the bottom, the ray
//! tree on the left, the render and the cross-section in the middle. A lessons panel can
//! take the right side later without moving the others.

mod diagram_view;
mod render_view;
mod timeline;
mod toolbar;
mod tree_view;

use super::scenes::{SceneSource, shipped_scenes};
use super::state::{AppState, Command};
use super::watch::FileWatch;
use super::worker::RenderWorker;
use diagram_view::DiagramView;
use render_view::RenderView;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;
pub use tree_view::ray_title;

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
    render: RenderView,
    diagram: DiagramView,
    worker: RenderWorker,
    requested: Option<u64>,
    watch: Option<FileWatch>,
    repaint: Arc<Mutex<Option<egui::Context>>>,
    last_frame: Option<Instant>,
}

impl RayscopeUi {
    /// The UI on `source`, offering the scenes of `scenes_dir`. `ctx` (if known) is woken
    /// when a render pass or a file change arrives.
    pub fn new(source: SceneSource, scenes_dir: &Path, ctx: Option<egui::Context>) -> RayscopeUi {
        let repaint = Arc::new(Mutex::new(ctx));
        let wake = {
            let repaint = repaint.clone();
            move || {
                if let Some(ctx) = repaint.lock().ok().and_then(|c| c.clone()) {
                    ctx.request_repaint();
                }
            }
        };
        let state = AppState::new(source);
        let mut ui = RayscopeUi {
            scenes: shipped_scenes(scenes_dir),
            ui_zoom: 1.0,
            status: None,
            open_path: String::new(),
            export_dir: ".".into(),
            render: RenderView::default(),
            diagram: DiagramView::default(),
            worker: RenderWorker::start(wake),
            requested: None,
            watch: None,
            repaint,
            last_frame: None,
            state,
        };
        ui.rewatch();
        ui
    }

    /// Applies a command, then what follows from it outside the state (file watching).
    pub fn dispatch(&mut self, command: Command) {
        let reload = matches!(command, Command::LoadScene(_));
        self.state.apply(command);
        if reload {
            self.rewatch();
        }
    }

    fn rewatch(&mut self) {
        let path = self.state.source.path().map(Path::to_owned);
        if self.watch.as_ref().map(|w| w.path().to_owned())
            == path.as_ref().and_then(|p| std::fs::canonicalize(p).ok())
        {
            return;
        }
        let repaint = self.repaint.clone();
        self.watch = path.and_then(|p| {
            FileWatch::new(&p, move || {
                if let Some(ctx) = repaint.lock().ok().and_then(|c| c.clone()) {
                    ctx.request_repaint();
                }
            })
        });
    }

    /// How many times the cross-section has been drawn (each redraw counts once).
    pub fn diagram_draws(&self) -> u64 {
        self.diagram.draws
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

        egui::Panel::top("toolbar").show(ui, |ui| toolbar::show(self, ui));
        egui::Panel::bottom("timeline").show(ui, |ui| timeline::show(self, ui));
        egui::Panel::left("ray-tree").resizable(true).default_size(330.0).show(ui, |ui| {
            if let Some(command) = tree_view::show(&self.state, ui) {
                self.dispatch(command);
            }
        });
        let mut commands = Vec::new();
        egui::CentralPanel::default().show(ui, |ui| {
            ui.columns(2, |cols| {
                commands.extend(self.render.show(&self.state, &mut cols[0]));
                commands.extend(self.diagram.show(&self.state, &mut cols[1]));
            });
        });
        for command in commands {
            self.dispatch(command);
        }
        if self.state.playing {
            ctx.request_repaint();
        } else if !self.render_complete() {
            // The render thread wakes the UI after each pass; this is only a safety net.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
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
        if self.watch.as_ref().is_some_and(FileWatch::changed) {
            self.dispatch(Command::ReloadScene);
            self.status = Some(match &self.state.error {
                Some(_) => "the scene file changed but has errors: keeping the last good scene".into(),
                None => format!("reloaded {}", self.state.source.label()),
            });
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
        let pressed: Vec<Key> = ctx.input(|i| {
            [Key::ArrowRight, Key::ArrowLeft, Key::Home, Key::End, Key::Space]
                .into_iter()
                .filter(|k| i.key_pressed(*k))
                .collect()
        });
        for key in pressed {
            self.dispatch(match key {
                Key::ArrowRight => Command::StepForward,
                Key::ArrowLeft => Command::StepBack,
                Key::Home => Command::StepFirst,
                Key::End => Command::StepLast,
                _ => Command::TogglePlay,
            });
        }
    }

    /// Saves the full-resolution render as a PNG in the export folder.
    fn export_render(&mut self) {
        let path = PathBuf::from(&self.export_dir).join(format!("{}-render.png", self.state.scene.name));
        let rendered =
            crate::render::try_render_with(&self.state.scene, || crate::tracer::NoObserver, &|| {});
        self.status = Some(match rendered.and_then(|r| r.image.save_png(&path)) {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => e.to_string(),
        });
    }

    /// Saves the current step, or every step, of the diagram as PNGs. The files are staged
    /// and land together, so a failure part way leaves what the folder held before.
    fn export_diagram(&mut self, all: bool) {
        let Some(pick) = &self.state.pick else {
            self.status = Some("pick a pixel first".into());
            return;
        };
        let stem = format!("{}-{}-{}", self.state.scene.name, pick.pixel.0, pick.pixel.1);
        let steps: Vec<usize> =
            if all { (0..=pick.tree().events.len()).collect() } else { vec![self.state.step] };
        let dir = PathBuf::from(&self.export_dir);
        let mut staged = crate::output::StagedFiles::new();
        for step in &steps {
            let options =
                crate::diagram::DiagramOptions { plane: self.state.plane, step: *step, ..Default::default() };
            let path = dir.join(format!("{stem}-{step:03}.png"));
            let written = crate::diagram::draw(&self.state.scene, pick.tree(), &options)
                .map_err(|e| e.to_string())
                .and_then(|pixmap| {
                    let png =
                        pixmap.encode_png().map_err(|e| format!("cannot encode {}: {e}", path.display()))?;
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
                "saved {written} diagram step{} to {}",
                if written == 1 { "" } else { "s" },
                dir.display()
            ),
            Err(e) => e.to_string(),
        });
    }
}
