//! Watching the open scene file, so an edit on disk re-renders at once.

use notify::{EventKind, RecommendedWatcher, RecursiveMode, Watcher};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};

/// Watches one file (through its folder, so editors that replace the file are seen too).
pub struct FileWatch {
    path: PathBuf,
    _watcher: RecommendedWatcher,
    events: Receiver<notify::Result<notify::Event>>,
}

impl FileWatch {
    /// Starts watching `path`; `None` if the platform refuses. `wake` repaints the UI.
    pub fn new(path: &Path, wake: impl Fn() + Send + 'static) -> Option<FileWatch> {
        let (tx, events) = channel();
        let mut watcher = notify::recommended_watcher(move |event| {
            let _ = tx.send(event);
            wake();
        })
        .ok()?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        watcher.watch(dir, RecursiveMode::NonRecursive).ok()?;
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
        Some(FileWatch { path, _watcher: watcher, events })
    }

    /// The file watched.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether the file changed since the last call.
    pub fn changed(&self) -> bool {
        let mut changed = false;
        for event in self.events.try_iter().flatten() {
            let relevant = matches!(event.kind, EventKind::Modify(_) | EventKind::Create(_));
            let ours = event
                .paths
                .iter()
                .any(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()) == self.path);
            changed |= relevant && ours;
        }
        changed
    }
}
