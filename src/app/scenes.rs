//! Where scenes come from: the embedded default and files (the shipped `scenes/`, or any).

use crate::Scene;
use crate::scene::DEFAULT_SCENE_JSON;
use std::path::{Path, PathBuf};

/// A scene's source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SceneSource {
    /// The default scene embedded in the binary.
    Builtin,
    /// A JSON file.
    File(PathBuf),
}

impl SceneSource {
    /// What the scene list shows.
    pub fn label(&self) -> String {
        match self {
            SceneSource::Builtin => "default (built-in)".into(),
            SceneSource::File(p) => {
                p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into())
            }
        }
    }

    /// The file to watch for changes, if any.
    pub fn path(&self) -> Option<&Path> {
        match self {
            SceneSource::Builtin => None,
            SceneSource::File(p) => Some(p),
        }
    }

    /// Reads and validates the scene; the error names file, line and JSON path. A fault of
    /// rayscope's own while reading (a panic) is an error too, so that a file saved half
    /// written never closes the window and the last good scene stays.
    pub fn load(&self) -> Result<Scene, String> {
        match self {
            SceneSource::Builtin => {
                Scene::from_json_str(DEFAULT_SCENE_JSON, "<built-in default>").map_err(|e| e.to_string())
            }
            SceneSource::File(p) => match std::panic::catch_unwind(|| Scene::from_json_file(p)) {
                Ok(read) => read.map_err(|e| e.to_string()),
                Err(_) => Err(format!(
                    "{}: rayscope failed while reading this file (a fault of rayscope's own; please \
                     report it with the file)",
                    crate::limits::shown_path(p)
                )),
            },
        }
    }
}

/// The built-in scene and every `*.json` in `dir`, sorted by name.
pub fn shipped_scenes(dir: &Path) -> Vec<SceneSource> {
    std::iter::once(SceneSource::Builtin)
        .chain(crate::scene::scene_files(dir).into_iter().map(SceneSource::File))
        .collect()
}
