//! The temporary files and folders a run makes for its outputs, remembered so that an
//! interrupted run can remove them ([`remove_temporary_files`]) and leave the folder as it
//! found it.

use std::fs::{File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{LazyLock, Mutex, MutexGuard};

use super::folder_of;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary files this process has made and not yet renamed or removed.
#[derive(Debug, Default)]
pub(super) struct Temporaries {
    paths: std::collections::HashSet<PathBuf>,
    /// Folders made for outputs that are not yet known to be kept ([`MadeFolders`]).
    folders: Vec<PathBuf>,
    /// Set once [`remove_temporary_files`] has run: no new temporary file may be made.
    closed: bool,
    /// Folders already cleared of temporary files that ended runs left ([`remove_stale`]).
    swept: std::collections::HashSet<PathBuf>,
}

static TEMPORARIES: LazyLock<Mutex<Temporaries>> = LazyLock::new(Mutex::default);

/// The registry, also after a panic elsewhere poisoned its lock (it holds only paths).
pub(super) fn temporaries() -> MutexGuard<'static, Temporaries> {
    TEMPORARIES.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Removes every temporary file this process has made and not yet put in place, and
/// makes any later attempt to write a file fail. For a signal handler that ends the run:
/// it waits for a [`StagedFiles::commit`] in progress to finish, so the user's old files
/// are either all replaced or all as they were.
pub fn remove_temporary_files() {
    let mut live = temporaries();
    live.closed = true;
    for path in live.paths.drain() {
        let _ = std::fs::remove_file(&path);
    }
    // Deepest first; a folder that holds anything is left (`remove_dir` removes only an
    // empty one).
    for folder in live.folders.drain(..).rev() {
        let _ = std::fs::remove_dir(&folder);
    }
}

/// The folders made for a run's outputs: `folder` and any missing folder above it. Unless
/// [`MadeFolders::keep`] is called, they are removed again when this is dropped (the run
/// failed) or when the run is interrupted ([`remove_temporary_files`]), each only if it is
/// still empty, so that a failed run leaves the folders as it found them.
#[derive(Debug)]
#[must_use = "the folders are removed again when this is dropped; call keep() once the outputs are written"]
pub struct MadeFolders {
    made: Vec<PathBuf>,
}

impl MadeFolders {
    /// Makes `folder` and the missing folders above it. A folder made meanwhile by someone
    /// else is not counted as made.
    pub fn make(folder: &Path) -> io::Result<MadeFolders> {
        let missing: Vec<&Path> = folder
            .ancestors()
            .take_while(|p| !p.as_os_str().is_empty() && p.symlink_metadata().is_err())
            .collect();
        let mut made = MadeFolders { made: Vec::new() };
        for dir in missing.iter().rev() {
            let mut live = temporaries();
            if live.closed {
                return Err(interrupted());
            }
            match std::fs::create_dir(dir) {
                Ok(()) => {
                    live.folders.push(dir.to_path_buf());
                    made.made.push(dir.to_path_buf());
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && dir.is_dir() => {}
                Err(e) => return Err(e),
            }
        }
        Ok(made)
    }

    /// The folders were used: keep them.
    pub fn keep(mut self) {
        let mut live = temporaries();
        live.folders.retain(|f| !self.made.contains(f));
        self.made.clear();
    }
}

impl Drop for MadeFolders {
    fn drop(&mut self) {
        let mut live = temporaries();
        for folder in self.made.iter().rev() {
            let _ = std::fs::remove_dir(folder);
        }
        live.folders.retain(|f| !self.made.contains(f));
    }
}

/// Whether [`remove_temporary_files`] has run: the run was interrupted, and an error it
/// meets since (a write refused) is that, not a failure of its own.
#[must_use]
pub fn was_interrupted() -> bool {
    temporaries().closed
}

/// The error of a write attempted after [`remove_temporary_files`] has run.
fn interrupted() -> io::Error {
    io::Error::new(io::ErrorKind::Interrupted, "the run was interrupted")
}

/// A temporary file beside `path`: `.NAME.rayscope-PID-N.tmp`, created new and remembered
/// in `live`.
pub(super) fn create_temp_in(live: &mut Temporaries, path: &Path) -> io::Result<(PathBuf, File)> {
    if live.closed {
        return Err(interrupted());
    }
    let dir = folder_of(path);
    if live.swept.insert(dir.to_path_buf()) {
        remove_stale(dir);
    }
    let name = path.file_name().map_or("output".into(), |n| n.to_string_lossy().into_owned());
    // A file name may be 255 bytes long; the temporary one adds about 30, so a long name is
    // cut (at a character boundary) rather than make a legal output name fail.
    let name = cut_to(&name, TEMP_NAME_KEEP);
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{name}.rayscope-{}-{n}.tmp", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => {
                live.paths.insert(temp.clone());
                return Ok((temp, file));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
}

/// Removes from `dir` the temporary files (`.NAME.rayscope-PID-N.tmp`) of runs of rayscope
/// that no longer exist: a run the system ended at once (for want of memory, say) had no
/// chance to remove its own. A file whose process still runs, or may (where the system does
/// not list its processes in `/proc`, nothing is removed), is left, and so is one changed in
/// the last [`STALE_AFTER`] (a run in another container sees other process numbers).
fn remove_stale(dir: &Path) {
    let procs = Path::new("/proc");
    if !procs.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let ours = std::process::id().to_string();
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(tail) =
            file.to_str().filter(|f| f.starts_with('.')).and_then(|f| f.rsplit_once(".rayscope-"))
        else {
            continue;
        };
        let Some((pid, n)) = tail.1.strip_suffix(".tmp").and_then(|t| t.split_once('-')) else { continue };
        let numbers = pid.parse::<u32>().is_ok() && n.parse::<u64>().is_ok();
        if !numbers || pid == ours || procs.join(pid).exists() {
            continue;
        }
        let old = entry.metadata().is_ok_and(|m| {
            m.is_file()
                && m.modified().ok().and_then(|t| t.elapsed().ok()).is_some_and(|age| age >= STALE_AFTER)
        });
        if old {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// How long a temporary file of a run that no longer exists is left before it is removed.
const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(600);

/// How many bytes of an output's file name its temporary file's name keeps.
const TEMP_NAME_KEEP: usize = 160;

/// `name` cut to at most `max` bytes, at a character boundary.
fn cut_to(name: &str, max: usize) -> &str {
    let mut end = name.len().min(max);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    &name[..end]
}

/// [`create_temp_in`] the registry.
pub(super) fn create_temp(path: &Path) -> io::Result<(PathBuf, File)> {
    create_temp_in(&mut temporaries(), path)
}

/// Removes a temporary file and forgets it.
pub(super) fn discard(live: &mut Temporaries, temp: &Path) {
    let _ = std::fs::remove_file(temp);
    live.paths.remove(temp);
}

/// Renames a temporary file into place and forgets it.
pub(super) fn put_in_place(live: &mut Temporaries, temp: &Path, path: &Path) -> io::Result<()> {
    let result = std::fs::rename(temp, path);
    if result.is_ok() {
        live.paths.remove(temp);
    }
    result
}
