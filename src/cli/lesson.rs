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
    } else {
        anyhow::bail!("{}: no such lesson file or folder", target.display())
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
                outln!("{}  {}  ({n} step{})", file.display(), lesson.title, if n == 1 { "" } else { "s" })?;
            }
            Err(e) => {
                note!("error: {e}");
                failed = true;
            }
        }
    }
    if files.is_empty() {
        note!("{}: no lessons (files named NN-topic.md)", target.display());
    }
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// `rayscope lesson --check [DIR|FILE]`: traces every step of every lesson.
pub fn check(target: &Path, root: Option<&Path>) -> Result<ExitCode> {
    let files = files_of(target)?;
    let (mut steps, mut problems) = (0, 0);
    for file in &files {
        match Lesson::from_file(file) {
            Ok(lesson) => {
                let root = root.map_or_else(|| lesson.default_root(), Path::to_owned);
                steps += lesson.len();
                for e in lesson.check(&root) {
                    note!("{e}");
                    problems += 1;
                }
            }
            Err(e) => {
                note!("{e}");
                problems += 1;
            }
        }
    }
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    if problems > 0 {
        note!("{} in {}", plural(problems, "problem"), plural(files.len(), "lesson"));
        return Ok(ExitCode::FAILURE);
    }
    outln!("ok: {}, {}", plural(files.len(), "lesson"), plural(steps, "step"))?;
    Ok(ExitCode::SUCCESS)
}

/// `rayscope lesson FILE`: every step resolved, as text (narration with its numbers filled).
pub fn show(file: &Path, root: Option<&Path>) -> Result<ExitCode> {
    let lesson = Lesson::from_file(file)?;
    let root = root.map_or_else(|| lesson.default_root(), Path::to_owned);
    outln!("# {}", lesson.title)?;
    for i in 0..lesson.len() {
        let step = lesson.resolve_step(i, &root)?;
        if let Some(intro) = &step.intro {
            outln!("\n{intro}")?;
        }
        let tree = step.tree();
        outln!(
            "\n## {}\n[{}, pixel {},{}, sample {}, step {} of {}, {} rays; {}]",
            step.title,
            step.scene_path.display(),
            step.pixel.0,
            step.pixel.1,
            step.sample,
            step.step,
            tree.events.len(),
            tree.rays.len(),
            rayscope::diagram::caption(&step.scene, tree, step.step)
        )?;
        if let Some(h) = step.highlight {
            outln!("[highlight: ray {h}]")?;
        }
        outln!("{}", step.narration)?;
        if let (Some(q), Some(a)) = (&step.question, &step.answer) {
            outln!("? {q}\n! {a}")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
