//! `rayscope lesson`: list lesson files and check that every step still resolves.

use super::io::{note, outln};
use anyhow::Result;
use rayscope::lesson::{Lesson, lessons_in};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The lesson files of `target`: the file itself, or the lessons of a folder.
fn files_of(target: &Path) -> Result<Vec<PathBuf>> {
    if target.is_dir() {
        Ok(lessons_in(target))
    } else if target.is_file() {
        Ok(vec![target.to_owned()])
    } else if let Some(why) = rayscope::scene::not_a_readable_file(target) {
        anyhow::bail!("{}: not a lesson file or folder: it is {why}", rayscope::limits::shown_path(target))
    } else {
        anyhow::bail!("{}: no such lesson file or folder", rayscope::limits::shown_path(target))
    }
}

/// `rayscope lesson --list [DIR]`: file, title and number of steps of each lesson.
pub fn list(target: &Path) -> Result<ExitCode> {
    let files = files_of(target)?;
    let mut failed = false;
    for file in &files {
        match Lesson::from_file(file) {
            Ok(lesson) => {
                let n = lesson.len();
                outln!(
                    "{}  {}  ({})",
                    rayscope::limits::shown_path(file),
                    lesson.title,
                    rayscope::limits::counted(n as u64, "step")
                )?;
            }
            Err(e) => {
                note!("error: {e}");
                failed = true;
            }
        }
    }
    if files.is_empty() {
        note!("{}: no lessons (files named NN-topic.md)", rayscope::limits::shown_path(target));
    }
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// `rayscope lesson --check [DIR|FILE]`: traces every step of every lesson.
pub fn check(target: &Path, root: Option<&Path>) -> Result<ExitCode> {
    let files = files_of(target)?;
    if files.is_empty() {
        // Checking nothing must not pass: a script that runs this in CI would never notice
        // a mistyped folder.
        note!(
            "error: {}: no lessons to check (files named NN-topic.md)",
            rayscope::limits::shown_path(target)
        );
        return Ok(ExitCode::FAILURE);
    }
    let (mut steps, mut problems, mut failing) = (0, 0, 0);
    // The threads a render would use, as `render` counts them for its warning.
    let threads = rayon::current_num_threads();
    for file in &files {
        let before = problems;
        match Lesson::from_file_all(file) {
            Ok(lesson) => {
                let root = root.map_or_else(|| lesson.default_root(), Path::to_owned);
                steps += lesson.len();
                // A scene that is missing fails every step that shows it, with the same
                // words: say it once, and count it once.
                let mut said: Vec<String> = Vec::new();
                let (errors, warnings) = lesson.check_with_warnings(&root, threads);
                for w in warnings {
                    note!("warning: {w}");
                }
                for e in errors {
                    let line = e.to_string();
                    if !said.contains(&line) {
                        note!("error: {line}");
                        said.push(line);
                        problems += 1;
                    }
                }
            }
            Err(all) => {
                for e in all {
                    note!("error: {e}");
                    problems += 1;
                }
            }
        }
        failing += usize::from(problems > before);
    }
    let plural = |n: usize, word: &str| rayscope::limits::counted(n as u64, word);
    if problems > 0 {
        let lessons = if failing == files.len() {
            plural(files.len(), "lesson")
        } else {
            format!("{failing} of {}", plural(files.len(), "lesson"))
        };
        note!("{} in {lessons}", plural(problems, "problem"));
        return Ok(ExitCode::FAILURE);
    }
    outln!("ok: {}, {}", plural(files.len(), "lesson"), plural(steps, "step"))?;
    Ok(ExitCode::SUCCESS)
}

/// The lesson file `name` stands for: the path itself, or in `lessons/` the file
/// `NAME.md`, `NAME` with `.md` added, or the one file whose topic or number is `NAME`
/// (`refraction`, `05` and `5` find `05-refraction.md`).
pub fn find(name: &Path) -> Result<PathBuf> {
    if name.is_file() {
        return Ok(name.to_owned());
    }
    if name.exists() && !name.is_dir() {
        anyhow::bail!(
            "{}: not a lesson file (it is a device, pipe or socket)",
            rayscope::limits::shown_path(name)
        );
    }
    if name.is_dir() && !lessons_in(name).is_empty() {
        anyhow::bail!(
            "{}: a folder of lessons, not one lesson; `rayscope lesson --list {0}` lists them and \
             `rayscope lesson --check {0}` checks them",
            rayscope::limits::shown_path(name)
        );
    }
    let dir = Path::new("lessons");
    let text = name.to_string_lossy();
    let wanted = text.trim_end_matches(".md");
    let matches: Vec<PathBuf> = lessons_in(dir)
        .into_iter()
        .filter(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let topic = stem.split_once('-').map_or(stem.as_str(), |(_, t)| t);
            let number = stem.split('-').next();
            // `5` finds `05-…` as `05` does.
            let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
            let same_number =
                |n: &str| digits(n) && digits(wanted) && n.parse::<u32>().ok() == wanted.parse::<u32>().ok();
            stem == wanted || topic == wanted || number == Some(wanted) || number.is_some_and(same_number)
        })
        .collect();
    match matches.as_slice() {
        [one] => Ok(one.clone()),
        [] if !dir.is_dir() => anyhow::bail!(
            "{}: no such lesson: it is not a file, and there is no {}/ folder here to look the \
             name up in (run from the folder that holds lessons/, or give the lesson's path)",
            rayscope::limits::shown_path(name),
            rayscope::limits::shown_path(dir)
        ),
        [] => anyhow::bail!(
            "{}: no such lesson (not a file, and no lesson in {}/ is named so; see `rayscope lesson --list`)",
            rayscope::limits::shown_path(name),
            rayscope::limits::shown_path(dir)
        ),
        many => anyhow::bail!(
            "{}: several lessons match: {}",
            rayscope::limits::shown_path(name),
            many.iter().map(|p| rayscope::limits::shown_path(p)).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// `rayscope lesson LESSON --export DIR`: the slides and the deck.
pub fn export(file: &Path, dir: &Path, root: Option<&Path>) -> Result<ExitCode> {
    if dir == Path::new("-") {
        // Elsewhere `-` is standard output, which cannot hold a folder of slides.
        anyhow::bail!(
            "--export -: a lesson exports to a folder (its slides and index.html), not to standard output; give a folder name"
        );
    }
    let lesson = Lesson::from_file(file)?;
    let root = root.map_or_else(|| lesson.default_root(), Path::to_owned);
    let started = std::time::Instant::now();
    use rayscope::lesson::export::Progress;
    let mut progress = |p: Progress<'_>| match p {
        Progress::Slide { done, total } => note!("slide {done} of {total}"),
        Progress::LongRender(w) => note!("warning: {w}"),
    };
    let exported = rayscope::lesson::export::export(&lesson, &root, dir, &mut progress)?;
    note!(
        "wrote {} ({}) and {} in {:.1} s",
        rayscope::limits::counted(exported.slides.len() as u64, "slide"),
        rayscope::limits::shown_path(&dir.join("step-NN.png")),
        rayscope::limits::shown_path(&exported.index),
        started.elapsed().as_secs_f64()
    );
    if let Some(kept) = &exported.kept {
        note!("{}", rayscope::output::kept_step_note(kept));
    }
    Ok(ExitCode::SUCCESS)
}

/// `rayscope lesson FILE`: every step resolved, as text (narration with its numbers filled).
pub fn show(file: &Path, root: Option<&Path>) -> Result<ExitCode> {
    let lesson = Lesson::from_file(file)?;
    let root = root.map_or_else(|| lesson.default_root(), Path::to_owned);
    outln!("# {}", lesson.title)?;
    let mut scenes = rayscope::lesson::LoadedScenes::default();
    for i in 0..lesson.len() {
        let step = lesson.resolve_step_with(i, &root, &mut scenes)?;
        if let Some(intro) = &step.intro {
            outln!("\n{intro}")?;
        }
        let tree = step.tree();
        outln!(
            "\n## {}\n[{}, pixel {},{}, sample {}, step {} of {}, {}; {}]",
            step.title,
            rayscope::limits::shown_path(&step.scene_path),
            step.pixel.0,
            step.pixel.1,
            step.sample,
            step.step,
            tree.events.len(),
            rayscope::limits::counted(tree.rays.len() as u64, "ray"),
            rayscope::diagram::caption(&step.scene, tree, step.step)
        )?;
        if let Some(h) = step.highlight {
            outln!("[highlight: ray {h}]")?;
        }
        if let Some((ray, reveal)) = step.predict {
            outln!("[predict: ray {ray}, drawn at step {reveal}]")?;
        }
        outln!("{}", step.narration)?;
        if let (Some(q), Some(a)) = (&step.question, &step.answer) {
            outln!("? {q}\n! {a}")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
