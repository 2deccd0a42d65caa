//! The `rayscope` command line.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    ignore_file_size_signal();
    remove_temporary_files_on_interrupt();
    match cli::run() {
        Ok(code) => code,
        // The reader of standard output went away (`| head`): that is not a failure.
        Err(err) if err.downcast_ref::<cli::io::StdoutClosed>().is_some() => ExitCode::SUCCESS,
        // Interrupted: the handler is ending the run with 130; a write it refused meanwhile
        // is not an error to report, nor a reason for another status.
        Err(_) if rayscope::output::was_interrupted() => ExitCode::from(130),
        Err(err) => {
            match err.downcast_ref::<rayscope::SceneError>() {
                // Several problems: one `error:` line each and their count, as `check` says
                // them.
                Some(rayscope::SceneError::Invalid(problems))
                    if problems.len() > 1 && err.chain().count() == 1 =>
                {
                    for problem in problems {
                        cli::io::err_line(format_args!("error: {problem}"));
                    }
                    cli::io::err_line(format_args!(
                        "{}",
                        rayscope::scene::problems_found(&problems[0].file, problems)
                    ));
                }
                _ => cli::io::err_line(format_args!("error: {err:#}")),
            }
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

/// Ctrl-C, `kill` and a closed terminal (SIGINT, SIGTERM, SIGHUP) end the run at once, as
/// before, but first remove the temporary files of outputs not yet in place (a long
/// `diagram --all-steps` stages thousands), so an interrupted run leaves the folder as it
/// found it. The handler runs on its own thread; it waits for a set of files being renamed
/// into place to finish. The exit status is 130, the shell's for an interrupted command.
fn remove_temporary_files_on_interrupt() {
    // A failure to install the handler (another one is installed) only loses the clean-up.
    let _ = ctrlc::set_handler(|| {
        rayscope::output::remove_temporary_files();
        std::process::exit(130);
    });
}
