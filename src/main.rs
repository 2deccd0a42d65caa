//! The `rayscope` command line.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    ignore_file_size_signal();
    match cli::run() {
        Ok(code) => code,
        // The reader of standard output went away (`| head`): that is not a failure.
        Err(err) if err.downcast_ref::<cli::io::StdoutClosed>().is_some() => ExitCode::SUCCESS,
        Err(err) => {
            cli::io::err_line(format_args!("error: {err:#}"));
            ExitCode::FAILURE
        }
    }
}

/// A write past the file-size limit (`ulimit -f`) raises SIGXFSZ, which by default kills
/// the process before it can clean up. Ignored, the write fails with an error instead, the
/// temporary file is removed and the error is reported.
fn ignore_file_size_signal() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN installs no handler code and is
    // done once, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}
