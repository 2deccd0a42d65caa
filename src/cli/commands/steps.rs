//! `diagram --all-steps`: one PNG per step of the event log (and with `--gif` an
//! animation), written as one set beside or inside the file `-o` names.

use super::Inputs;
use super::png_bytes;
use crate::cli::io::note;
use anyhow::{Context, Result, bail};
use rayscope::diagram::{self, DiagramOptions};
use rayscope::output::{StagedFiles, refuse_inputs};
use rayscope::raytree::RayTree;
use std::path::Path;
use std::process::ExitCode;

/// More steps than this get a note before `--all-steps` starts on them.
const LONG_STEP_SET: usize = 2000;

/// Draws every step of `tree` with `draw_one` and writes them as `OUT-000.png`, … (and
/// `OUT.gif` with `gif`): all of them or, on any failure, none, an earlier set left whole.
pub(super) fn write_all(
    inputs: &Inputs,
    gif: bool,
    tree: &RayTree,
    output: &Path,
    mut options: DiagramOptions,
    draw_one: &dyn Fn(&DiagramOptions) -> Result<tiny_skia::Pixmap>,
) -> Result<ExitCode> {
    // `-o steps/` or `-o steps` (a folder): the steps go inside it, as diagram-NNN.png.
    let names_folder = output.is_dir() || rayscope::output::spelled_as_folder(output);
    // A device or pipe can take one image, not a set named after it (`/dev/null-000.png`).
    if !names_folder && output.exists() && !output.is_file() {
        bail!(
            "--all-steps: {} is not a file but a device or pipe, and the steps are files named \
             after -o; give a name such as steps.png, or a folder",
            rayscope::limits::shown_path(output)
        );
    }
    let png = output.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !names_folder && !png && output.extension().is_some() {
        note!(
            "note: {} does not end in .png; the steps are named after it, as {}-NNN.png",
            rayscope::limits::shown_path(output),
            output.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned())
        );
    }
    let (dir, stem) = if names_folder {
        (output.to_owned(), "diagram".to_owned())
    } else {
        (
            output.parent().unwrap_or(Path::new("")).to_owned(),
            output.file_stem().map_or("diagram".into(), |s| s.to_string_lossy().into_owned()),
        )
    };
    let count = diagram::step_count(tree);
    // Three digits, or as many as the last step needs, so that the names sort in step order.
    let digits = count.saturating_sub(1).to_string().len().max(3);
    let step_path = |step: usize| dir.join(format!("{stem}-{step:0digits$}.png"));
    let gif_path = dir.join(format!("{stem}.gif"));
    // The folder of the set is made (as `lesson --export` and `study` make theirs), and the
    // names the set will take are checked, before any step is drawn.
    let made = rayscope::output::MadeFolders::make(&dir)
        .with_context(|| format!("cannot create the folder {}", rayscope::limits::shown_path(&dir)))?;
    rayscope::output::check_destination(&step_path(0))?;
    if gif {
        rayscope::output::check_destination(&gif_path)?;
    }
    if gif && count > crate::cli::animation::MAX_GIF_FRAMES {
        bail!(
            "--gif: this tree has {count} steps, and a GIF animates at most {} (at 0.9 s a step); \
             lower --max-depth, or leave out --gif to write the steps as PNG files only",
            crate::cli::animation::MAX_GIF_FRAMES
        );
    }
    // An input under one of the set's names is refused before any step is drawn, named as
    // the step (or GIF) that would replace it.
    for step in 0..count {
        refuse_inputs(&step_path(step), &inputs.files)
            .with_context(|| format!("--all-steps: step {step} of {count} would be written over an input"))?;
    }
    if gif {
        refuse_inputs(&gif_path, &inputs.files)
            .context("--gif: the animation would be written over an input")?;
    }
    // So is a file there that the set could not replace (an image of the user's own).
    for step in 0..count {
        rayscope::output::check_replaceable_png(&step_path(step))?;
    }
    if gif {
        rayscope::output::check_replaceable(&gif_path)?;
    }
    if count > LONG_STEP_SET {
        note!(
            "{count} steps: this writes {count} files and takes a while; --step N draws one, and \
             --max-depth lowers the count"
        );
    }
    // Every file is staged first: a run that fails part way leaves the previous set.
    let mut staged = StagedFiles::new();
    let mut frames = crate::cli::animation::GifFrames::default();
    let progress = crate::cli::progress::RowProgress::counting(
        u32::try_from(count).unwrap_or(u32::MAX),
        "drawing",
        "steps",
    );
    for step in 0..count {
        progress.row_done();
        options.step = step;
        let pixmap = draw_one(&options)?;
        let path = step_path(step);
        staged.stage(&path, |w| w.write_all(&png_bytes(&pixmap)?))?;
        if gif {
            frames.push(&pixmap).with_context(|| {
                format!("cannot make the GIF {}", rayscope::limits::shown_path(&gif_path))
            })?;
        }
    }
    if gif {
        staged.stage(&gif_path, |w| frames.write(w))?;
    }
    progress.finish();
    staged.commit()?;
    made.keep();
    // Steps left over from an earlier, longer run are not part of this set.
    if let (_, Some(kept)) = rayscope::output::remove_stale_steps(step_path, count, &inputs.files) {
        note!("{}", rayscope::output::kept_step_note(&kept));
    }
    note!(
        "wrote {count} steps to {}",
        rayscope::limits::shown_path(&dir.join(format!("{stem}-{}.png", "N".repeat(digits))))
    );
    if gif {
        note!("wrote {}", rayscope::limits::shown_path(&gif_path));
    } else if rayscope::output::holds_gif(&gif_path) {
        // Left as it is (it may be the only copy of an earlier tree), but it is not of this set.
        note!(
            "note: {} is from an earlier run and does not show these steps; add --gif to redraw it, or remove it",
            rayscope::limits::shown_path(&gif_path)
        );
    }
    Ok(ExitCode::SUCCESS)
}
