//! A progress bar for renders that take more than a moment; silent off a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Counts rendered rows. On a terminal the bar appears [`SHOW_AFTER`] into the work,
/// whether or not a row is done by then (a render of many samples may take minutes over
/// its first row), and its spinner and clock keep moving while rows are slow.
pub struct RowProgress {
    bar: ProgressBar,
    /// Where the bar is: the timer thread and [`RowProgress::finish`] agree through it, so
    /// a bar is never shown once finished.
    state: Arc<Mutex<Bar>>,
}

/// A progress bar's life.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Bar {
    /// Not drawn yet.
    Hidden,
    /// Drawn, and ticking.
    Shown,
    /// The work is over: never drawn again.
    Finished,
}

/// How long a render runs before its progress bar is drawn.
const SHOW_AFTER: Duration = Duration::from_millis(400);

/// How often a shown bar redraws itself between rows.
const TICK: Duration = Duration::from_millis(250);

impl RowProgress {
    /// Progress over `rows` rows.
    pub fn new(rows: u32) -> Self {
        Self::counting(rows, "rendering", "rows")
    }

    /// Progress over `total` things: `{verb} [====>   ] 12/40 {unit}`.
    pub fn counting(total: u32, verb: &str, unit: &str) -> Self {
        Self::drawn_to(total, verb, unit, std::io::stderr().is_terminal().then(ProgressDrawTarget::stderr))
    }

    /// [`RowProgress::counting`], drawn to `target` once shown (never, for `None`).
    fn drawn_to(total: u32, verb: &str, unit: &str, target: Option<ProgressDrawTarget>) -> Self {
        let bar = ProgressBar::with_draw_target(Some(u64::from(total)), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} {verb} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} (eta {{eta}})"
            ))
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        let state = Arc::new(Mutex::new(Bar::Hidden));
        if let Some(target) = target {
            let (bar, state) = (bar.clone(), Arc::clone(&state));
            // Detached: it sleeps once, then shows the bar unless the work is over. A system
            // that cannot start it (a process or memory limit) just shows no bar.
            let _ = std::thread::Builder::new().name("rayscope-progress".into()).spawn(move || {
                std::thread::sleep(SHOW_AFTER);
                let Ok(mut state) = state.lock() else { return };
                if *state == Bar::Hidden {
                    bar.set_draw_target(target);
                    bar.enable_steady_tick(TICK);
                    *state = Bar::Shown;
                }
            });
        }
        RowProgress { bar, state }
    }

    /// One more row is done.
    pub fn row_done(&self) {
        self.bar.inc(1);
    }

    /// Whether the bar is drawn now.
    #[cfg(test)]
    fn shown(&self) -> bool {
        self.state.lock().is_ok_and(|s| *s == Bar::Shown)
    }

    /// Removes the bar (and keeps it from appearing later).
    pub fn finish(&self) {
        if let Ok(mut state) = self.state.lock() {
            *state = Bar::Finished;
        }
        self.bar.finish_and_clear();
    }
}

impl Drop for RowProgress {
    /// A render that fails clears its bar before the error is printed.
    fn drop(&mut self) {
        self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_shows_before_the_first_row_is_done() {
        let p = RowProgress::drawn_to(10, "rendering", "rows", Some(ProgressDrawTarget::hidden()));
        assert!(!p.shown(), "not at once");
        std::thread::sleep(SHOW_AFTER * 3);
        assert!(p.shown(), "shown with no row done");
        p.finish();
        assert!(!p.shown());
    }

    #[test]
    fn a_finished_bar_never_shows_and_none_shows_off_a_terminal() {
        let quick = RowProgress::drawn_to(10, "rendering", "rows", Some(ProgressDrawTarget::hidden()));
        quick.finish();
        let off = RowProgress::drawn_to(10, "rendering", "rows", None);
        std::thread::sleep(SHOW_AFTER * 3);
        assert!(!quick.shown() && !off.shown());
    }
}
