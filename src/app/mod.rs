//! The desktop debugger (egui/eframe), behind the default `app` feature.
//!
//! [`AppState`] holds everything the user sees and changes only through [`Command`]s, so
//! behaviour is tested without a window; [`RayscopeUi`] draws it with egui and turns clicks
//! and keys into commands; [`run`] opens the window.

mod loader;
mod scenes;
mod state;
pub mod study;
mod ui;
mod watch;
mod worker;

pub use loader::Loading;
pub use scenes::{SceneSource, shipped_scenes};
pub use state::{AppState, Command, LessonSession, LiveSettings, LoadedScene, Pick, Prediction};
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
         rayscope diagram [SCENE] --pixel X,Y -o diagram.png\n  \
         rayscope lesson LESSON                 (a lesson's steps, resolved, as text)\n  \
         rayscope lesson LESSON --export DIR    (its slides and a deck, DIR/index.html)"
    )]
    NoDisplay,
    /// The windowing system refused.
    #[error(
        "cannot open the debugger window {0}\n(rayscope render, trace and diagram work without a display)"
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
            // A large scene is read while the window is already up.
            let mut ui = RayscopeUi::opening(start.source, &scenes_dir, Some(cc.egui_ctx.clone()));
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
    .map_err(|e| {
        // Name the display that was tried: the windowing library's own words name only
        // its source file.
        let display = ["WAYLAND_DISPLAY", "DISPLAY"]
            .iter()
            .filter_map(|var| std::env::var(var).ok().filter(|v| !v.is_empty()).map(|v| format!("{var}={v}")))
            .collect::<Vec<_>>()
            .join(", ");
        AppError::Window(format!("on {display}: {}", without_source_location(&e.to_string())))
    })
}

/// A windowing error without the library's source location (`os error at
/// /…/winit-0.30.13/src/platform_impl/linux/mod.rs:788: Failed to open …` becomes
/// `os error: Failed to open …`), which says nothing to a user.
fn without_source_location(message: &str) -> String {
    let Some(at) = message.find(" at /") else { return message.to_owned() };
    let rest = &message[at..];
    let Some(rs) = rest.find(".rs:") else { return message.to_owned() };
    let after = &rest[rs + 4..];
    let digits = after.chars().take_while(char::is_ascii_digit).count();
    match after[digits..].strip_prefix(": ") {
        Some(tail) if digits > 0 => format!("{}: {tail}", &message[..at]),
        _ => message.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn windowing_errors_lose_the_library_source_location() {
        let raw = "winit EventLoopError: os error at /root/.cargo/registry/src/x/winit-0.30.13/src/platform_impl/linux/mod.rs:788: Failed to open connection to X server";
        assert_eq!(
            super::without_source_location(raw),
            "winit EventLoopError: os error: Failed to open connection to X server"
        );
        assert_eq!(super::without_source_location("no location here"), "no location here");
        assert_eq!(super::without_source_location("at /a.rs:x: y"), "at /a.rs:x: y");
    }
}
