//! Scene errors that say where: file, line:column and JSON path.

use std::fmt;
use std::path::PathBuf;

/// One problem found in a scene, located in its source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file (or `<built-in>`, `<string>`).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// JSON path such as `objects[2].radius`.
    pub path: String,
    /// What is wrong: what was expected and what was found.
    pub message: String,
}

/// The end of the message of [`Diagnostic::not_shown`].
const NOT_SHOWN: &str = " more like these, not shown";

impl Diagnostic {
    /// The last diagnostic of a list cut short: `hidden` more problems were found. It is
    /// shown without a place (`scene.json: and 12 more like these, not shown`); its line and
    /// column are 1 only so that it sorts and serialises like the rest.
    #[must_use]
    pub fn not_shown(file: &str, hidden: usize) -> Diagnostic {
        Diagnostic {
            file: file.into(),
            line: 1,
            column: 1,
            path: "(root)".into(),
            message: format!("and {hidden}{NOT_SHOWN}"),
        }
    }
}

/// How many problems `d` stands for if it is a [`Diagnostic::not_shown`].
fn not_shown_count(d: &Diagnostic) -> Option<usize> {
    d.message.strip_prefix("and ")?.strip_suffix(NOT_SHOWN)?.parse::<usize>().ok()
}

/// Takes a last [`Diagnostic::not_shown`] off `diagnostics`, returning how many problems it
/// stood for (0 if there was none).
pub(crate) fn take_not_shown(diagnostics: &mut Vec<Diagnostic>) -> usize {
    let hidden = diagnostics.last().and_then(not_shown_count);
    if hidden.is_some() {
        diagnostics.pop();
    }
    hidden.unwrap_or(0)
}

/// How many problems `diagnostics` stand for: the last one may be a
/// [`Diagnostic::not_shown`] (a scene with thousands of bad objects).
#[must_use]
pub fn problem_count(diagnostics: &[Diagnostic]) -> usize {
    let hidden = diagnostics.last().and_then(not_shown_count);
    match hidden {
        Some(n) => diagnostics.len() - 1 + n,
        None => diagnostics.len(),
    }
}

/// The line after a list of problems: `scene.json: 3 problems found`, with the count of
/// [`problem_count`] (`file` as it should be shown).
#[must_use]
pub fn problems_found(file: &str, diagnostics: &[Diagnostic]) -> String {
    format!("{file}: {} found", crate::limits::counted(problem_count(diagnostics) as u64, "problem"))
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The count of problems not shown belongs to no place in the file.
        if not_shown_count(self).is_some() {
            return write!(f, "{}: {}", self.file, self.message);
        }
        write!(
            f,
            "{}: line {}, column {}: {}: {}",
            self.file, self.line, self.column, self.path, self.message
        )
    }
}

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read: it is missing, not a regular file (a directory, a
    /// device, a FIFO), or larger than [`MAX_SCENE_BYTES`](crate::limits::MAX_SCENE_BYTES).
    ///
    /// The message includes the cause, which is therefore not also given as the error's
    /// `source()` (a report that prints the chain would say it twice).
    #[error("cannot read scene file {}: {}", crate::limits::shown_path(path), crate::limits::io_words(cause))]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        cause: std::io::Error,
    },
    /// The text is not a valid scene; every problem found is listed.
    #[error("{}", list(.0))]
    Invalid(Vec<Diagnostic>),
    /// The scene is valid, but its acceleration structure does not fit in memory.
    #[error("{file}: {error}")]
    OutOfMemory {
        /// The scene file.
        file: String,
        /// The structure, and the request that failed.
        error: crate::accel::BuildError,
    },
}

fn list(diagnostics: &[Diagnostic]) -> String {
    let mut out = String::new();
    for (i, d) in diagnostics.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&d.to_string());
    }
    out
}

impl SceneError {
    /// The located problems (empty for I/O errors).
    #[must_use]
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            SceneError::Io { .. } | SceneError::OutOfMemory { .. } => &[],
            SceneError::Invalid(d) => d,
        }
    }
}
