//! Standard output and standard error that never panic.
//!
//! `println!` panics when standard output is closed or full (`rayscope trace … | head`,
//! `> /dev/full`). Here a closed pipe becomes [`StdoutClosed`], which `main` turns into a
//! quiet success as other command-line tools do, and any other failure (a full disk) is a
//! clean error. Messages to standard error are best effort: if it cannot be written there
//! is nowhere left to report that, so the failure is ignored rather than turned into a
//! panic.

use std::fmt;
use std::io::{self, Write};

/// The reader of standard output went away: stop quietly, with success.
#[derive(Debug, thiserror::Error)]
#[error("standard output was closed")]
pub struct StdoutClosed;

/// The error for a failed write to standard output.
pub fn stdout_error(e: io::Error) -> anyhow::Error {
    if e.kind() == io::ErrorKind::BrokenPipe {
        StdoutClosed.into()
    } else {
        anyhow::Error::new(e).context("cannot write to standard output")
    }
}

/// Writes `bytes` to standard output and flushes.
pub fn write_stdout(bytes: &[u8]) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(bytes).and_then(|()| out.flush()).map_err(stdout_error)
}

/// Writes formatted text and a newline to standard output.
pub fn out_line(args: fmt::Arguments<'_>) -> anyhow::Result<()> {
    let mut text = args.to_string();
    text.push('\n');
    write_stdout(text.as_bytes())
}

/// Writes formatted text and a newline to standard error, ignoring failure.
pub fn err_line(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = writeln!(err, "{args}");
}

/// `println!` that returns an error instead of panicking: `outln!("…", x)?`.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::io::out_line(format_args!($($arg)*))
    };
}

/// `eprintln!` that never panics.
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::cli::io::err_line(format_args!($($arg)*))
    };
}

pub(crate) use {note, outln};
