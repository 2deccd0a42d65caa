//! Watching the open scene's files (the scene file, its meshes and its environment map), so
//! an edit on disk re-renders at once.

use notify::{EventKind, RecommendedWatcher, RecursiveMode, Watcher};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};

/// Watches a few files (through their folders, so editors that replace a file are seen too).
pub struct FileWatch {
    paths: Vec<PathBuf>,
    _watcher: RecommendedWatcher,
    events: Receiver<notify::Result<notify::Event>>,
}

/// `path` as the watcher reports it: canonical where it exists.
fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned())
}

impl FileWatch {
    /// Starts watching `paths`; `None` if the platform refuses them all. `wake` repaints the
    /// UI.
    pub fn new(paths: &[PathBuf], wake: impl Fn() + Send + 'static) -> Option<FileWatch> {
        let (tx, events) = channel();
        let mut watcher = notify::recommended_watcher(move |event| {
            let _ = tx.send(event);
            wake();
        })
        .ok()?;
        let mut folders: Vec<PathBuf> = Vec::new();
        for path in paths {
            let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let dir = canonical(dir);
            if !folders.contains(&dir) && watcher.watch(&dir, RecursiveMode::NonRecursive).is_ok() {
                folders.push(dir);
            }
        }
        if folders.is_empty() {
            return None;
        }
        Some(FileWatch { paths: Self::key(paths), _watcher: watcher, events })
    }

    /// The files watched, canonical and sorted (to compare with another set).
    pub fn key(paths: &[PathBuf]) -> Vec<PathBuf> {
        let mut key: Vec<PathBuf> = paths.iter().map(|p| canonical(p)).collect();
        key.sort();
        key.dedup();
        key
    }

    /// The files watched.
    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// Whether any of the files changed since the last call.
    pub fn changed(&self) -> bool {
        let mut changed = false;
        for event in self.events.try_iter().flatten() {
            let relevant = matches!(event.kind, EventKind::Modify(_) | EventKind::Create(_));
            let ours = event.paths.iter().any(|p| self.paths.binary_search(&canonical(p)).is_ok());
            changed |= relevant && ours;
        }
        changed
    }
}
