//! Writing output files without losing what was there.
//!
//! Every file rayscope writes (render PNGs, diagram steps, GIFs, trace JSON, the app's
//! exports) goes through here: the bytes go to a temporary file in the same folder, which
//! is flushed to disk and then renamed over the target. A write that fails part way (a
//! full disk, a file-size limit) removes the temporary file and leaves the old one whole.
//! A [`StagedFiles`] set does the same for several files at once: nothing is renamed into
//! place until every file of the set has been written.
//!
//! An existing file is only replaced by one of its kind (an image by an image of its
//! format, text by text that starts the same way: see `kind.rs`), so a slip of `-o`
//! cannot turn a scene into a PNG, or a note into a table. A device or a
//! named pipe (`/dev/null`, a FIFO, `/dev/stdout`) is written in place, as a shell
//! redirection would; a folder or a symbolic link to anything else is refused. The
//! temporary files of a run are remembered, so that a run interrupted by a signal can
//! remove them ([`remove_temporary_files`]) and leave the folder as it found it; so are
//! the folders made for a run's outputs ([`MadeFolders`]), removed again while empty.

mod kind;
mod temporaries;

pub use kind::{GIF_COMMENT, check_replaceable, check_replaceable_by, check_replaceable_png, holds_gif};
pub use temporaries::{MadeFolders, remove_temporary_files, was_interrupted};

use std::fs::OpenOptions;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use kind::{Kind, check_replace};
use temporaries::{Temporaries, create_temp, create_temp_in, discard, put_in_place, temporaries};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating, writing or renaming the file failed. (The cause is part of the message,
    /// not a separate `source`, so that error chains do not print it twice.)
    #[error("cannot write {}: {}", crate::limits::shown_path(path), crate::limits::io_words(cause))]
    Write {
        /// The file asked for.
        path: PathBuf,
        /// What the system said.
        cause: io::Error,
    },
    /// The output is one of the run's inputs.
    #[error("refusing to write {}: it is the {what} this run reads", crate::limits::shown_path(path))]
    WouldOverwriteInput {
        /// The output asked for.
        path: PathBuf,
        /// What the input is ("scene file", "environment image").
        what: String,
    },
}

/// Where an output goes: a file, or standard output for the path `-`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Standard output.
    Stdout,
    /// A file, replaced whole.
    File(PathBuf),
}

impl Target {
    /// `-` is standard output, as command-line tools have it; anything else is a file.
    #[must_use]
    pub fn from_arg(path: &Path) -> Target {
        if path.as_os_str() == "-" { Target::Stdout } else { Target::File(path.to_owned()) }
    }

    /// How messages name it.
    #[must_use]
    pub fn display(&self) -> String {
        match self {
            Target::Stdout => "standard output".into(),
            Target::File(p) => crate::limits::shown_path(p),
        }
    }
}

/// A writer that remembers the first error its destination gave. Encoders (PNG, JSON)
/// wrap I/O errors in their own and lose the kind; the remembered one still says "broken
/// pipe" or "file too large".
struct Watched<W> {
    inner: W,
    failure: Option<io::Error>,
}

impl<W: Write> Watched<W> {
    fn new(inner: W) -> Self {
        Watched { inner, failure: None }
    }

    fn note<T>(&mut self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result
            && self.failure.is_none()
        {
            self.failure = Some(io::Error::new(e.kind(), e.to_string()));
        }
        result
    }

    /// The destination's own error, if it gave one, else `e`.
    fn cause(&mut self, e: io::Error) -> io::Error {
        self.failure.take().unwrap_or(e)
    }
}

impl<W: Write> Write for Watched<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let result = self.inner.write(buf);
        self.note(result)
    }

    fn flush(&mut self) -> io::Result<()> {
        let result = self.inner.flush();
        self.note(result)
    }
}

/// Where the symbolic link `path` points, as messages show it (`?` if it cannot be read).
pub(crate) fn link_target(path: &Path) -> String {
    std::fs::read_link(path).map_or_else(|_| "?".into(), |t| crate::limits::shown_path(&t))
}

/// The folder `path` is in (`.` for a bare name): where its temporary file is made.
pub(super) fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// What an output path names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Destination {
    /// A regular file, or nothing yet: replaced whole through a temporary file.
    File,
    /// A device, a named pipe or a socket (or a link to one): written in place.
    Special,
}

/// What `path` names. A folder is an error, and so is a symbolic link, unless it leads to a
/// device or pipe (`/dev/stdout` is one).
fn destination(path: &Path) -> io::Result<Destination> {
    let kind = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta.file_type(),
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Destination::File),
        Err(e) => return Err(e),
    };
    if kind.is_symlink() {
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            return Ok(Destination::Special);
        }
        // Neither replaced (the link is the user's) nor followed (what it points to may be
        // anything: a scene, a lesson, a note).
        let target = link_target(path);
        return Err(io::Error::other(format!(
            "it is a symbolic link (to {target}); outputs are not written through links: give the file's own path, or remove the link"
        )));
    }
    if kind.is_dir() {
        return Err(io::Error::other("it is a folder"));
    }
    Ok(if kind.is_file() { Destination::File } else { Destination::Special })
}

/// Whether `path` is written as a folder's (`steps/`: it ends in the path separator),
/// whether or not there is one.
#[must_use]
pub fn spelled_as_folder(path: &Path) -> bool {
    path.as_os_str().to_string_lossy().ends_with(std::path::MAIN_SEPARATOR)
}

/// Whether `path` can be an output at all (not a folder, not a symbolic link to a file), so
/// that a command can say so before any work.
pub fn check_destination(path: &Path) -> Result<(), OutputError> {
    let fail = |cause| OutputError::Write { path: path.to_owned(), cause };
    // The temporary file is made beside it (and a device has a folder too): it must be one.
    let dir = folder_of(path);
    if !dir.is_dir() {
        let what = if dir.exists() { "is not a folder" } else { "does not exist" };
        return Err(fail(io::Error::other(format!("its folder {} {what}", crate::limits::shown_path(dir)))));
    }
    destination(path).map(|_| ()).map_err(fail)
}

/// Writes `write` straight into a device or pipe.
fn write_special(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let file = OpenOptions::new().write(true).open(path)?;
    let mut out = Watched::new(BufWriter::new(file));
    write(&mut out).and_then(|()| out.flush()).map_err(|e| out.cause(e))
}

/// Writes a temporary file beside `path` with `write`, flushed and synced; removes it on
/// failure. Returns the temporary file's path.
fn write_temp(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<PathBuf> {
    let (temp, file) = create_temp(path)?;
    let mut out = Watched::new(BufWriter::new(file));
    let result = (|| {
        write(&mut out)?;
        out.flush()?;
        Ok(())
    })()
    .map_err(|e| out.cause(e))
    .and_then(|()| out.inner.get_ref().sync_all());
    match result {
        Ok(()) => Ok(temp),
        Err(e) => {
            discard(&mut temporaries(), &temp);
            Err(e)
        }
    }
}

/// Replaces `path` whole with what `write` writes, or leaves it as it was. (A device or
/// pipe is written in place; a folder, a link to a file, and a file of another kind are
/// refused: see the module's documentation.)
pub fn write_file(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), OutputError> {
    let err = |source| OutputError::Write { path: path.to_owned(), cause: source };
    if destination(path).map_err(err)? == Destination::Special {
        return write_special(path, write).map_err(err);
    }
    let temp = write_temp(path, write).map_err(err)?;
    let mut live = temporaries();
    check_replace(path, &temp).and_then(|()| put_in_place(&mut live, &temp, path)).map_err(|e| {
        discard(&mut live, &temp);
        err(e)
    })
}

/// Writes to `target`: a file replaced whole, or standard output.
pub fn write_target(
    target: &Target,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), OutputError> {
    match target {
        Target::File(path) => write_file(path, write),
        Target::Stdout => {
            let mut out = Watched::new(io::stdout().lock());
            write(&mut out).and_then(|()| out.flush()).map_err(|e| OutputError::Write {
                path: PathBuf::from("standard output"),
                cause: out.cause(e),
            })
        }
    }
}

/// Several files written as one: each goes to a temporary file, and only
/// [`StagedFiles::commit`] renames them into place. Dropped without a commit (an error, a
/// panic), it removes its temporary files, so the old files stay as they were.
#[derive(Debug, Default)]
pub struct StagedFiles {
    staged: Vec<(PathBuf, PathBuf)>,
}

impl StagedFiles {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        StagedFiles::default()
    }

    /// Writes the future `path` to a temporary file.
    pub fn stage(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        let fail = |source| OutputError::Write { path: path.to_owned(), cause: source };
        if destination(path).map_err(fail)? == Destination::Special {
            return Err(fail(io::Error::other("a device or pipe is in the way")));
        }
        let temp = write_temp(path, write).map_err(fail)?;
        self.staged.push((temp, path.to_owned()));
        Ok(())
    }

    /// How many files are staged.
    #[must_use]
    pub fn len(&self) -> usize {
        self.staged.len()
    }

    /// Whether no file is staged.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.staged.is_empty()
    }

    /// Puts every staged file in place, or none: a target that is not a file (a folder)
    /// fails the set before anything moves, the files being replaced are set aside first,
    /// and a rename that fails part way puts them back.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let staged = std::mem::take(&mut self.staged);
        let fail = |path: &Path, source| OutputError::Write { path: path.to_owned(), cause: source };
        // Held to the end: an interruption waits until the set is whole, one way or the other.
        let mut live = temporaries();
        let clean = |live: &mut Temporaries, staged: &[(PathBuf, PathBuf)]| {
            for (temp, _) in staged {
                discard(live, temp);
            }
        };
        if let Some((_, path)) = staged.iter().find(|(_, p)| p.exists() && !p.is_file()) {
            clean(&mut live, &staged);
            return Err(fail(path, io::Error::other("a folder or device is in the way")));
        }
        for (temp, path) in &staged {
            if let Err(source) = check_replace(path, temp) {
                clean(&mut live, &staged);
                return Err(fail(path, source));
            }
        }
        // Set the old files aside, so that a failure below can restore them.
        let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
        let restore = |live: &mut Temporaries, aside: &[(PathBuf, PathBuf)]| {
            for (backup, path) in aside {
                let _ = put_in_place(live, backup, path);
            }
        };
        for (_, path) in staged.iter().filter(|(_, p)| p.is_file()) {
            let moved = match create_temp_in(&mut live, path) {
                Ok((backup, _)) => match std::fs::rename(path, &backup) {
                    Ok(()) => {
                        aside.push((backup, path.clone()));
                        Ok(())
                    }
                    Err(e) => {
                        discard(&mut live, &backup);
                        Err(e)
                    }
                },
                Err(e) => Err(e),
            };
            if let Err(source) = moved {
                restore(&mut live, &aside);
                clean(&mut live, &staged);
                return Err(fail(path, source));
            }
        }
        for (i, (temp, path)) in staged.iter().enumerate() {
            if let Err(source) = put_in_place(&mut live, temp, path) {
                for (_, placed) in &staged[..i] {
                    let _ = std::fs::remove_file(placed);
                }
                restore(&mut live, &aside);
                clean(&mut live, &staged[i..]);
                return Err(fail(path, source));
            }
        }
        for (backup, _) in &aside {
            discard(&mut live, backup);
        }
        Ok(())
    }
}

impl Drop for StagedFiles {
    fn drop(&mut self) {
        let mut live = temporaries();
        for (temp, _) in &self.staged {
            discard(&mut live, temp);
        }
    }
}

/// Removes the steps an earlier, longer run left after this run's last one: `step(first)`,
/// `step(first + 1)`, … while each is a PNG file that rayscope wrote (it carries
/// [`PNG_SOFTWARE`](crate::image::PNG_SOFTWARE)) and is not one of the run's `inputs`.
/// The first name that is missing, or holds anything else (a scene, a note, a link, a PNG
/// of the user's own, a step of an older rayscope that did not mark its PNGs), ends the
/// removal and is left as it is. Returns how many were removed, and the file that ended
/// the removal if one is there (so that the caller can say it was kept).
pub fn remove_stale_steps(
    step: impl Fn(usize) -> PathBuf,
    first: usize,
    inputs: &[(PathBuf, &str)],
) -> (usize, Option<PathBuf>) {
    let mut removed = 0;
    for n in first.. {
        let path = step(n);
        let is_png_file = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file())
            && matches!(Kind::of(&path), Ok(Kind::Png(kind::Made::Rayscope)));
        if !is_png_file || refuse_inputs(&path, inputs).is_err() || std::fs::remove_file(&path).is_err() {
            let there = std::fs::symlink_metadata(&path).is_ok();
            return (removed, there.then_some(path));
        }
        removed += 1;
    }
    (removed, None)
}

/// The note for a file [`remove_stale_steps`] left where a step of an earlier run could be.
#[must_use]
pub fn kept_step_note(path: &Path) -> String {
    format!(
        "note: {} was left as it was: it is not a step or slide this version of rayscope wrote \
         (a file of your own, or an older rayscope's); any that follow it were not removed either",
        crate::limits::shown_path(path)
    )
}

/// The canonical form of `path`, also for a file that does not exist yet (its folder's
/// canonical form joined with its name).
fn canonical(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    Some(folder_of(path).canonicalize().ok()?.join(name))
}

/// Refuses an output that is one of the run's inputs (compared as canonical paths, so
/// `./a/../scene.json` and a symbolic link to it are caught too). `inputs` pairs each
/// input file with what it is.
pub fn refuse_inputs(output: &Path, inputs: &[(PathBuf, &str)]) -> Result<(), OutputError> {
    let Some(out) = canonical(output) else { return Ok(()) };
    for (input, what) in inputs {
        if canonical(input).is_some_and(|i| i == out) {
            return Err(OutputError::WouldOverwriteInput {
                path: output.to_owned(),
                what: (*what).to_owned(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("rayscope-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn made_folders_are_removed_unless_kept_and_only_while_empty() {
        let dir = temp_dir("made");
        let deep = dir.join("a").join("b").join("c");
        drop(MadeFolders::make(&deep).unwrap());
        assert!(!dir.join("a").exists(), "a failed run left the folders it made");
        assert!(dir.is_dir(), "a folder that was there is removed");
        MadeFolders::make(&deep).unwrap().keep();
        assert!(deep.is_dir());
        // Folders that already exist are not counted as made; one holding a file stays.
        let again = MadeFolders::make(&deep.join("d")).unwrap();
        std::fs::write(deep.join("d").join("mine.txt"), b"x").unwrap();
        drop(again);
        assert!(deep.join("d").join("mine.txt").is_file());
        // A file where a folder should be is an error, and the file is left as it was.
        std::fs::write(dir.join("file"), b"x").unwrap();
        assert!(MadeFolders::make(&dir.join("file").join("x")).is_err());
        assert_eq!(std::fs::read(dir.join("file")).unwrap(), b"x");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn temporary_files_that_ended_runs_left_are_removed_and_others_kept() {
        let dir = temp_dir("stale");
        // Left by runs that no longer exist (process numbers above any system's limit).
        let stale = [".out.png.rayscope-4294967295-3.tmp", ".study.csv.rayscope-4294967294-0.tmp"];
        // Not rayscope's, or a run that still exists (process 1 always does), or this one.
        let own = format!(".out.png.rayscope-{}-999.tmp", std::process::id());
        let kept =
            [".out.png.rayscope-1-0.tmp", ".notes.tmp", "out.png.rayscope-4294967295-1.tmp", own.as_str()];
        let an_hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        for name in stale.iter().chain(&kept) {
            std::fs::File::create(dir.join(name)).unwrap().set_modified(an_hour_ago).unwrap();
        }
        // One of a run that no longer exists, but written a moment ago: perhaps by a run in
        // another container, whose processes this one cannot see.
        let recent = ".out.png.rayscope-4294967293-0.tmp";
        std::fs::write(dir.join(recent), b"x").unwrap();
        write_file(&dir.join("out.png"), |w: &mut dyn Write| w.write_all(b"png")).unwrap();
        for name in stale {
            assert!(!dir.join(name).exists(), "{name} was left");
        }
        for name in kept.iter().chain(&[recent]) {
            assert!(dir.join(name).exists(), "{name} was removed");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_whole() {
        let dir = temp_dir("fail");
        let path = dir.join("out.png");
        std::fs::write(&path, b"old contents").unwrap();
        let result = write_file(&path, |w: &mut dyn Write| {
            w.write_all(b"half of the new")?;
            Err(io::Error::other("disk full"))
        });
        assert!(matches!(result, Err(OutputError::Write { .. })));
        assert_eq!(std::fs::read(&path).unwrap(), b"old contents");
        assert!(leftovers(&dir).is_empty());
    }

    #[test]
    fn a_successful_write_replaces_the_file() {
        let dir = temp_dir("ok");
        let path = dir.join("out.json");
        std::fs::write(&path, b"{\"rows\": 1}").unwrap();
        write_file(&path, |w: &mut dyn Write| w.write_all(b"{\"rows\": 2}")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"{\"rows\": 2}");
        assert!(leftovers(&dir).is_empty());
    }

    #[test]
    fn text_is_replaced_only_by_text_that_starts_the_same_way() {
        let dir = temp_dir("formats");
        let path = dir.join("out.txt");
        let replaces = |old: &[u8], new: &[u8]| {
            std::fs::write(&path, old).unwrap();
            let result = write_file(&path, |w: &mut dyn Write| w.write_all(new));
            let now = std::fs::read(&path).unwrap();
            assert!(leftovers(&dir).is_empty());
            match result {
                Ok(()) => {
                    assert_eq!(now, new);
                    Ok(())
                }
                Err(e) => {
                    assert_eq!(now, old, "a refused write leaves the file as it was");
                    Err(e.to_string())
                }
            }
        };
        // A table over a table with the same first column, a chart over a chart, a trace
        // over a trace in either format, JSON over JSON with the same first key.
        assert!(replaces(b"method,spp\nrandom,1\n", b"method,spp,rmse\nsobol,4,0.1\n").is_ok());
        assert!(replaces(b"<svg width=\"10\">", b"<?xml version=\"1.0\"?>\n<svg>").is_ok());
        assert!(replaces(b"pixel (1, 2) of 'a': color", b"{\n  \"budget_exhausted\": false").is_ok());
        assert!(replaces(b"{\"budget_exhausted\": true}", b"pixel (3, 4) of 'b'").is_ok());
        let teaching = b"methods (for teaching, not the robust defaults): offset none\npixel (1, 1) of 'c'";
        assert!(replaces(b"{\"budget_exhausted\": true}", teaching).is_ok());
        assert!(replaces(b"{ \"axis\": \"spp\" }", b"{\n  \"axis\": \"sampler\"\n}").is_ok());
        assert!(replaces(b"RSREF2\x01\0\0\0\xff", b"RSREF2\x02\0\0\0\xfe").is_ok());
        let e = replaces(b"notes", b"RSREF2\x02\0\0\0\xfe").unwrap_err();
        assert!(e.contains("and this output is data that is not UTF-8 text, beginning \"RSREF2\""), "{e}");
        // A note is not replaced by a table or a chart, nor one JSON document by another.
        let e = replaces(b"my data, all of it\n", b"method,spp\n").unwrap_err();
        assert!(
            e.contains(
                "it holds text that begins \"my data, all of it\", and this output is text that begins \"method,spp\""
            ),
            "{e}"
        );
        // A table of one's own whose first column has the same name is not the same table.
        assert!(replaces(b"method,mine\na,1\n", b"method,spp\nrandom,1\n").is_err());
        let e = replaces(b"notes", b"<svg width=\"10\">").unwrap_err();
        assert!(e.contains("it holds text that begins \"notes\", and this output is an SVG image"), "{e}");
        let e = replaces(b"{\"camera\": {}}", b"{\"axis\": 1}").unwrap_err();
        assert!(e.contains("JSON whose first key is \"camera\""), "{e}");
        let e = replaces(b"<svg/>", b"pixel (0, 0)").unwrap_err();
        assert!(e.contains("it holds an SVG image, and this output is a trace"), "{e}");
        // Before the run, only the image formats and SVG are known from the name.
        std::fs::write(&path, b"notes").unwrap();
        assert!(check_replaceable(&path).is_ok());
        std::fs::write(dir.join("chart.svg"), b"notes").unwrap();
        assert!(check_replaceable(&dir.join("chart.svg")).is_err());
    }

    #[test]
    fn a_staged_set_lands_whole_or_not_at_all() {
        let dir = temp_dir("set");
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        std::fs::write(&a, b"a,x\nold").unwrap();
        let mut set = StagedFiles::new();
        set.stage(&a, |w: &mut dyn Write| w.write_all(b"a,x\nnew")).unwrap();
        assert!(set.stage(&b, |_: &mut dyn Write| Err(io::Error::other("full"))).is_err());
        drop(set);
        assert_eq!(std::fs::read(&a).unwrap(), b"a,x\nold");
        assert!(!b.exists() && leftovers(&dir).is_empty());

        let mut set = StagedFiles::new();
        set.stage(&a, |w: &mut dyn Write| w.write_all(b"a,x\nnew")).unwrap();
        set.stage(&b, |w: &mut dyn Write| w.write_all(b"b,x\nnew")).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"a,x\nold", "nothing lands before the commit");
        set.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"a,x\nnew");
        assert_eq!(std::fs::read(&b).unwrap(), b"b,x\nnew");
    }

    #[test]
    fn an_input_is_never_an_output() {
        let dir = temp_dir("inputs");
        let scene = dir.join("scene.json");
        std::fs::write(&scene, b"{}").unwrap();
        let inputs = [(scene.clone(), "scene file")];
        let same = dir.join(".").join("scene.json");
        let err = refuse_inputs(&same, &inputs).unwrap_err();
        assert!(err.to_string().contains("it is the scene file this run reads"), "{err}");
        assert!(refuse_inputs(&dir.join("render.png"), &inputs).is_ok());
        assert!(refuse_inputs(&dir.join("missing-dir").join("x.png"), &inputs).is_ok());
    }

    #[test]
    fn dash_is_standard_output() {
        assert_eq!(Target::from_arg(Path::new("-")), Target::Stdout);
        assert_eq!(Target::from_arg(Path::new("./-")), Target::File(PathBuf::from("./-")));
    }
}
