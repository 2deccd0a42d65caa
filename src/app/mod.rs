//! The desktop debugger (egui/eframe), behind the default `app` feature.
//!
//! [`AppState`] holds everything the user sees and changes only through [`Command`]s, so
//! behaviour is tested without a window; [`RayscopeUi`] draws it with egui and turns clicks
//! and keys into commands; [`run`] opens the window.

mod scenes;
mod state;
pub mod study;
mod ui;
mod watch;
mod worker;

pub use scenes::{SceneSource, shipped_scenes};
pub use state::{AppState, Command, LessonSession, LiveSettings, Pick, Prediction};
pub use study::{StudyCommand, StudyState, StudyStatus};
pub use ui::{RayscopeUi, ray_title};
pub use worker::{PASSES, Pass, RenderWorker};

/// Why the window could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// Neither X11 nor Wayland is reachable.
    #[error(
        "no display found (neither DISPLAY nor WAYLAND_DISPLAY is set), so the debugger window cannot open.\n\
         Everything it shows is available from the command line:\n  \
         rayscope render [SCENE] -o out.png\n  \
         rayscope trace [SCENE] --pixel X,Y\n  \
         rayscope diagram [SCENE] --pixel X,Y -o diagram.png"
    )]
    NoDisplay,
    /// The windowing system refused.
    #[error(
        "cannot open the debugger window: {0}\n(rayscope render, trace and diagram work without a display)"
    )]
    Window(String),
}

/// The key under which the UI zoom is remembered between runs.
const UI_ZOOM_KEY: &str = "rayscope.ui_zoom";

struct DesktopApp {
    ui: RayscopeUi,
}

impl eframe::App for DesktopApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui.ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        storage.set_string(UI_ZOOM_KEY, self.ui.ui_zoom.to_string());
    }
}

/// What the window opens on.
#[derive(Debug, Clone)]
pub struct Start {
    /// The scene.
    pub source: SceneSource,
    /// A lesson to open at its first step.
    pub lesson: Option<std::path::PathBuf>,
    /// Open the lesson in presenter mode.
    pub present: bool,
}

/// Opens the debugger on `start`, listing the scenes in `scenes_dir`.
pub fn run(start: Start, scenes_dir: &std::path::Path) -> Result<(), AppError> {
    let has = |var: &str| std::env::var_os(var).is_some_and(|v| !v.is_empty());
    if !has("DISPLAY") && !has("WAYLAND_DISPLAY") {
        return Err(AppError::NoDisplay);
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("rayscope")
            .with_inner_size([1400.0, 860.0])
            .with_fullscreen(start.present),
        ..Default::default()
    };
    let scenes_dir = scenes_dir.to_owned();
    eframe::run_native(
        "rayscope",
        options,
        Box::new(move |cc| {
            let mut ui = RayscopeUi::new(start.source, &scenes_dir, Some(cc.egui_ctx.clone()));
            if let Some(lesson) = start.lesson {
                ui.dispatch(Command::OpenLesson(lesson));
                ui.dispatch(Command::SetPresenting(start.present));
            }
            if let Some(zoom) =
                cc.storage.and_then(|s| s.get_string(UI_ZOOM_KEY)).and_then(|z| z.parse().ok())
            {
                ui.ui_zoom = zoom;
            }
            Ok(Box::new(DesktopApp { ui }))
        }),
    )
    .map_err(|e| AppError::Window(e.to_string()))
}
