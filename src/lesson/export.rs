//! `rayscope lesson LESSON --export DIR`: one 1920x1080 PNG per step and a self-contained
//! `index.html` deck (the slides embedded, the narration as text, keys to move), written
//! as one set so that a failed export leaves an earlier one whole.

use super::markdown::{escape_html, to_html};
use super::slide::{self, SlideError, SlideHeader};
use super::{Lesson, LessonError, ResolvedStep};
use crate::Image;
use crate::image::ImageError;
use crate::output::{MadeFolders, OutputError, StagedFiles};
use crate::render::try_render_with;
use crate::tracer::NoObserver;
use base64::Engine;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why an export failed; each names the step or file concerned.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A step does not resolve.
    #[error(transparent)]
    Lesson(#[from] LessonError),
    /// Rendering a step's scene failed.
    #[error("{}:{line}: step {step} `{title}`: {cause}", crate::limits::shown_path(file))]
    Render {
        /// The lesson file.
        file: PathBuf,
        /// The step's heading line.
        line: usize,
        /// 1-based step number.
        step: usize,
        /// Its title.
        title: String,
        /// What failed.
        cause: ImageError,
    },
    /// Drawing a step's slide failed.
    #[error("{}:{line}: step {step} `{title}`: {cause}", crate::limits::shown_path(file))]
    Slide {
        /// The lesson file.
        file: PathBuf,
        /// The step's heading line.
        line: usize,
        /// 1-based step number.
        step: usize,
        /// Its title.
        title: String,
        /// What failed.
        cause: SlideError,
    },
    /// The output folder cannot be made or is a file.
    #[error("cannot export to {}: {}", crate::limits::shown_path(path), crate::limits::io_words(cause))]
    Folder {
        /// The folder asked for.
        path: PathBuf,
        /// What the system said.
        cause: std::io::Error,
    },
    /// Writing the files failed (nothing of the new export is left).
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// What an export wrote.
#[derive(Debug, Clone)]
pub struct Exported {
    /// The slide images, in step order.
    pub slides: Vec<PathBuf>,
    /// The deck.
    pub index: PathBuf,
    /// A file under the name of the slide after the last that was left as it was (not a
    /// slide this rayscope wrote), if there is one.
    pub kept: Option<PathBuf>,
}

/// Renders shared between steps that show the same scene with the same settings.
struct Renders {
    /// The most the renders may hold, in bytes ([`MAX_SHARED_RENDER_BYTES`]).
    limit: u128,
    /// Each render with its key and size, the one used longest ago first.
    done: Vec<(String, Arc<Image>, u128)>,
    /// Bytes the renders in `done` hold.
    bytes: u128,
}

/// The most the shared renders may hold: past it the ones used longest ago are let go (a
/// later step that shows one renders it again), so that a lesson of many large steps needs
/// the memory of a few renders, not of all of them, and steps that come back to a render
/// still find it.
const MAX_SHARED_RENDER_BYTES: u128 = 512 << 20;

impl Renders {
    fn new(limit: u128) -> Renders {
        Renders { limit, done: Vec::new(), bytes: 0 }
    }

    fn get(&mut self, step: &ResolvedStep) -> Result<Arc<Image>, ImageError> {
        let key = format!(
            "{:?}|{}|{:?}|{}|{:?}|{:?}",
            step.scene_path, step.max_depth, step.size, step.samples_per_pixel, step.sampler, step.lights_on
        );
        if let Some(i) = self.done.iter().position(|(k, ..)| *k == key) {
            // Used again: now the newest.
            let entry = self.done.remove(i);
            let image = Arc::clone(&entry.1);
            self.done.push(entry);
            return Ok(image);
        }
        let bytes = Image::bytes_for(step.scene.camera.width, step.scene.camera.height);
        // Let go first, so that the old renders and the new one are never all held.
        while self.bytes + bytes > self.limit && !self.done.is_empty() {
            let (_, _, freed) = self.done.remove(0);
            self.bytes -= freed;
        }
        let image = Arc::new(try_render_with(&step.scene, || NoObserver, &|| {})?.image);
        self.done.push((key, Arc::clone(&image), bytes));
        self.bytes += bytes;
        Ok(image)
    }

    /// The keys held, the one used longest ago first.
    #[cfg(test)]
    fn keys(&self) -> Vec<&str> {
        self.done.iter().map(|(k, ..)| k.as_str()).collect()
    }
}

/// The file name of step `i` (0-based).
#[must_use]
pub fn slide_name(i: usize) -> String {
    format!("step-{:02}.png", i + 1)
}

/// What an export reports as it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress<'a> {
    /// Slide `done` of `total` is made.
    Slide {
        /// Slides made so far.
        done: usize,
        /// Slides in all.
        total: usize,
    },
    /// A step's image is about to be rendered and will take very long
    /// ([`ResolvedStep::long_render_warning`]): the warning, at the line that set its size
    /// or samples.
    LongRender(&'a LessonError),
}

/// The slides of `lesson` (scenes found under `root`), as PNG bytes, with their steps.
/// `progress` hears of each slide made, and first of a render that will take very long.
pub fn slides(
    lesson: &Lesson,
    root: &Path,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<(ResolvedStep, Vec<u8>)>, ExportError> {
    slides_with(lesson, root, &mut super::LoadedScenes::default(), progress)
}

/// [`slides`] with the scenes already loaded in `scenes`.
fn slides_with(
    lesson: &Lesson,
    root: &Path,
    scenes: &mut super::LoadedScenes,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<(ResolvedStep, Vec<u8>)>, ExportError> {
    // The threads the renders below use.
    let threads = rayon::current_num_threads();
    let mut warned: Vec<(usize, String)> = Vec::new();
    let mut renders = Renders::new(MAX_SHARED_RENDER_BYTES);
    let header = SlideHeader { lesson: &lesson.title, steps: lesson.len() };
    let mut out = Vec::with_capacity(lesson.len());
    // Every step is resolved (its pixel traced, its placeholders filled) before any is
    // rendered: a step that does not resolve is named before minutes of rendering.
    let steps = (0..lesson.len())
        .map(|i| lesson.resolve_step_with(i, root, scenes))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, step) in steps.into_iter().enumerate() {
        let at = |step: &ResolvedStep| {
            (lesson.file.clone(), lesson.steps[i].line, step.index + 1, step.title.clone())
        };
        // Once per setting: the steps that keep it share its render.
        if let Some(w) = step.long_render_warning(threads)
            && !warned.contains(&(step.render_line, w.clone()))
        {
            let what = format!("the image of step {}: {w}", step.index + 1);
            progress(Progress::LongRender(&LessonError::new(&lesson.file, step.render_line, what)));
            warned.push((step.render_line, w));
        }
        let image = renders.get(&step).map_err(|cause| {
            let (file, line, step, title) = at(&step);
            ExportError::Render { file, line, step, title, cause }
        })?;
        let pixmap = slide::draw(&step, header, &image).map_err(|cause| {
            let (file, line, step, title) = at(&step);
            ExportError::Slide { file, line, step, title, cause }
        })?;
        let png = crate::image::encode_pixmap_png(&pixmap).map_err(|e| {
            let (file, line, step, title) = at(&step);
            let cause = SlideError::Encode(e.to_string());
            ExportError::Slide { file, line, step, title, cause }
        })?;
        out.push((step, png));
        progress(Progress::Slide { done: i + 1, total: lesson.len() });
    }
    Ok(out)
}

/// Exports `lesson` to `dir` (made if missing): `step-NN.png` for each step and
/// `index.html`. Slides left from an earlier, longer export of the same folder are removed.
pub fn export(
    lesson: &Lesson,
    root: &Path,
    dir: &Path,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Exported, ExportError> {
    let folder_error =
        |cause: String| ExportError::Folder { path: dir.to_owned(), cause: std::io::Error::other(cause) };
    if dir.exists() && !dir.is_dir() {
        return Err(folder_error("it is a file, not a folder".into()));
    }
    if let Err(e) = std::fs::metadata(dir)
        && dir.symlink_metadata().is_ok()
    {
        // A link that cannot be followed: to nothing, in a loop, or through a folder that
        // cannot be searched.
        let target = crate::output::link_target(dir);
        return Err(folder_error(if e.kind() == std::io::ErrorKind::NotFound {
            format!(
                "it is a symbolic link to {target}, which does not exist; remove the link or \
                 export to another folder"
            )
        } else {
            format!("it is a symbolic link to {target}, which cannot be followed: {e}")
        }));
    }
    // An index.html that this program did not write is the user's: never replace it.
    let index = dir.join("index.html");
    if index.is_dir() {
        return Err(folder_error(
            "it holds a folder named index.html, where the deck goes; export to another folder".into(),
        ));
    }
    if index.exists() {
        // The mark is in the head: the first few kilobytes tell.
        let mut head = Vec::new();
        let read = std::fs::File::open(&index)
            .and_then(|f| std::io::Read::read_to_end(&mut std::io::Read::take(f, 4096), &mut head));
        let ours = read.is_ok() && head.windows(GENERATOR.len()).any(|w| w == GENERATOR.as_bytes());
        if !ours {
            return Err(folder_error(
                "it holds an index.html that rayscope did not write; export to an empty or new folder".into(),
            ));
        }
    }
    // The folder is made first, so that a path that cannot be one is named before any
    // work. If the export then fails or is interrupted, the folders it made are removed
    // again (each only while empty), and the user's folders are as they were.
    // A slide's name that holds what an export may not replace (an image of the user's
    // own) is named before any work, too.
    // So is an input of the export (an environment image that is an old slide, say) under a
    // slide's name or the deck's.
    let mut scenes = super::LoadedScenes::default();
    let inputs = lesson.input_files_with(root, &mut scenes);
    for i in 0..lesson.steps.len() {
        crate::output::refuse_inputs(&dir.join(slide_name(i)), &inputs)?;
    }
    crate::output::refuse_inputs(&index, &inputs)?;
    for i in 0..lesson.steps.len() {
        crate::output::check_replaceable_png(&dir.join(slide_name(i)))?;
    }
    let made = MadeFolders::make(dir).map_err(|cause| ExportError::Folder { path: dir.to_owned(), cause })?;
    // Everything is traced and drawn before the first byte is written.
    let slides = slides_with(lesson, root, &mut scenes, progress)?;
    let mut staged = StagedFiles::new();
    let mut paths = Vec::with_capacity(slides.len());
    for (i, (_, png)) in slides.iter().enumerate() {
        let path = dir.join(slide_name(i));
        staged.stage(&path, |w| w.write_all(png))?;
        paths.push(path);
    }
    let html = deck(lesson, &slides);
    staged.stage(&index, |w| w.write_all(html.as_bytes()))?;
    staged.commit()?;
    made.keep();
    // Slides left over from an earlier, longer export (PNG files only).
    let (_, kept) = crate::output::remove_stale_steps(|i| dir.join(slide_name(i)), slides.len(), &inputs);
    Ok(Exported { slides: paths, index, kept })
}

/// The deck: every slide embedded as a data URI, the narration, question and answer as
/// text, and a few lines of script for the keys. It refers to no other file.
#[must_use]
pub fn deck(lesson: &Lesson, slides: &[(ResolvedStep, Vec<u8>)]) -> String {
    let b64 = base64::engine::general_purpose::STANDARD;
    let title = escape_html(&lesson.title);
    let mut html = String::new();
    let _ = write!(
        html,
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n{GENERATOR}\n\
         <title>{title}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n\
         <header><span class=\"lesson\">{title}</span><span id=\"counter\"></span></header>\n<main>\n"
    );
    for (i, (step, png)) in slides.iter().enumerate() {
        let n = i + 1;
        let step_title = escape_html(&step.title);
        let _ = write!(
            html,
            "<section class=\"slide\" id=\"step-{n}\" data-step=\"{n}\">\n\
             <img alt=\"Step {n}: {step_title}\" src=\"data:image/png;base64,{}\">\n\
             <div class=\"notes\">\n<h2>{n}. {step_title}</h2>\n",
            b64.encode(png)
        );
        if let Some(intro) = &step.intro {
            html.push_str(&to_html(intro));
        }
        html.push_str(&to_html(&step.narration));
        if let Some(q) = &step.question {
            let _ = writeln!(html, "<div class=\"question\"><strong>Question:</strong> {}</div>", to_html(q));
        }
        if let Some(a) = &step.answer {
            let _ = writeln!(
                html,
                "<details class=\"answer\"><summary>Answer (press A)</summary>{}</details>",
                to_html(a)
            );
        }
        html.push_str("</div>\n</section>\n");
    }
    let _ = write!(
        html,
        "</main>\n<footer>&larr; &rarr; PageUp PageDown Space: move &middot; A: answer &middot; \
         N: notes &middot; B: blank &middot; F: full screen</footer>\n<script>\n{SCRIPT}</script>\n</body>\n</html>\n"
    );
    html
}

/// The mark of a deck this program wrote (an export replaces only such an index.html).
const GENERATOR: &str = "<meta name=\"generator\" content=\"rayscope lesson --export\">";

const STYLE: &str = r"html, body { margin: 0; height: 100%; background: #1d1f24; color: #f2f2f0;
  font: 20px/1.45 system-ui, sans-serif; }
header { display: flex; justify-content: space-between; padding: 6px 16px; font-size: 15px; color: #b8bcc6; }
main { height: calc(100% - 64px); }
.slide { display: none; height: 100%; }
.slide.current { display: flex; flex-direction: column; align-items: center; }
.slide img { flex: 1 1 auto; min-height: 0; max-width: 100%; object-fit: contain; background: #fcfcfa; }
.notes { display: none; max-width: 1100px; padding: 8px 24px; overflow: auto; max-height: 40%; }
body.notes .notes { display: block; }
body.notes .slide img { max-height: 58%; }
.question { color: #ffc980; }
.answer summary { cursor: pointer; color: #9ad0ff; }
footer { text-align: center; font-size: 13px; color: #8a8e98; padding: 4px; }
body.blank main, body.blank header, body.blank footer { visibility: hidden; }
body.blank { background: #000; }
code { font-family: ui-monospace, monospace; color: #ffb4c0; }
";

const SCRIPT: &str = r"(function () {
  var slides = Array.prototype.slice.call(document.querySelectorAll('.slide'));
  var counter = document.getElementById('counter');
  var at = 0;
  function show(i) {
    at = Math.max(0, Math.min(slides.length - 1, i));
    slides.forEach(function (s, k) { s.classList.toggle('current', k === at); });
    counter.textContent = 'step ' + (at + 1) + ' of ' + slides.length;
    if (location.hash !== '#' + (at + 1)) { history.replaceState(null, '', '#' + (at + 1)); }
  }
  document.addEventListener('keydown', function (e) {
    var k = e.key;
    if (k === 'ArrowRight' || k === 'ArrowDown' || k === 'PageDown' || k === ' ') { show(at + 1); }
    else if (k === 'ArrowLeft' || k === 'ArrowUp' || k === 'PageUp') { show(at - 1); }
    else if (k === 'Home') { show(0); }
    else if (k === 'End') { show(slides.length - 1); }
    else if (k === 'a' || k === 'A') {
      var d = slides[at].querySelector('details');
      if (d) { d.open = !d.open; document.body.classList.add('notes'); }
    }
    else if (k === 'n' || k === 'N') { document.body.classList.toggle('notes'); }
    else if (k === 'b' || k === 'B' || k === '.') { document.body.classList.toggle('blank'); }
    else if (k === 'f' || k === 'F' || k === 'F5') {
      if (document.fullscreenElement) { document.exitFullscreen(); }
      else if (document.documentElement.requestFullscreen) { document.documentElement.requestFullscreen(); }
    }
    else { return; }
    e.preventDefault();
  });
  var start = parseInt(location.hash.slice(1), 10);
  show(isNaN(start) ? 0 : start - 1);
})();
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_renders_let_go_of_the_one_used_longest_ago() {
        // Three steps, each its own render (sizes A, B, C); room for two of them.
        let src = "---\ntitle: t\nscene: default\n---\n\n\
                   ## a\npixel: 1, 1\nwidth: 16\nheight: 12\n\n## b\nwidth: 20\nheight: 15\n\n\
                   ## c\nwidth: 24\nheight: 18\n";
        let lesson = Lesson::from_str(src, "cache.md").unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let step = |i| lesson.resolve_step(i, root).unwrap();
        let (a, b, c) = (step(0), step(1), step(2));
        let size = |s: &ResolvedStep| Image::bytes_for(s.scene.camera.width, s.scene.camera.height);
        let mut renders = Renders::new(size(&b) + size(&c));
        let first_a = renders.get(&a).unwrap();
        renders.get(&b).unwrap();
        assert!(renders.keys()[1].contains("(20, 15)"), "{:?}", renders.keys());
        // A is used again, so B is now the oldest, and C makes room by letting B go.
        assert!(Arc::ptr_eq(&first_a, &renders.get(&a).unwrap()), "A is shared, not rendered again");
        renders.get(&c).unwrap();
        assert_eq!(renders.keys().len(), 2);
        assert!(Arc::ptr_eq(&first_a, &renders.get(&a).unwrap()), "A, used recently, is kept");
        assert!(renders.keys().iter().all(|k| !k.contains("(20, 15)")), "B went: {:?}", renders.keys());
        assert!(renders.bytes <= renders.limit);
        // A render larger than the limit is still made, alone.
        let mut tight = Renders::new(size(&a) - 1);
        tight.get(&a).unwrap();
        tight.get(&b).unwrap();
        assert_eq!(tight.keys().len(), 1);
    }
}
