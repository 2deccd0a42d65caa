//! A progress bar for renders that take more than a moment; silent off a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Counts rendered rows; the bar appears only after [`SHOW_AFTER`] and only on a terminal.
pub struct RowProgress {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
    terminal: bool,
}

/// How long a render runs before its progress bar is drawn.
const SHOW_AFTER: Duration = Duration::from_millis(400);

impl RowProgress {
    /// Progress over `rows` rows.
    pub fn new(rows: u32) -> Self {
        Self::counting(rows, "rendering", "rows")
    }

    /// Progress over `total` things: `{verb} [====>   ] 12/40 {unit}`.
    pub fn counting(total: u32, verb: &str, unit: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(u64::from(total)), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} {verb} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} (eta {{eta}})"
            ))
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        RowProgress {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
            terminal: std::io::stderr().is_terminal(),
        }
    }

    /// One more row is done.
    pub fn row_done(&self) {
        if self.terminal
            && !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() > SHOW_AFTER
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.inc(1);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
