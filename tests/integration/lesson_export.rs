//! Lesson slides and decks: every shipped lesson exports, the deck refers to nothing
//! outside itself, one slide against its golden, exports that fail leave the old deck,
//! and predict steps resolve and score.

use super::common::compare_with_golden;
use rayscope::lesson::export::{Progress, export, slide_name, slides};
use rayscope::lesson::slide::{SLIDE_HEIGHT, SLIDE_WIDTH};
use rayscope::lesson::{Lesson, lessons_in};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-export-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// How many distinct colours a slide has: a blank or single-colour image has one or two.
fn distinct_colors(png: &[u8]) -> usize {
    let p = tiny_skia::Pixmap::decode_png(png).unwrap();
    assert_eq!((p.width(), p.height()), (SLIDE_WIDTH, SLIDE_HEIGHT));
    let mut seen: Vec<u32> = p
        .pixels()
        .iter()
        .step_by(97)
        .map(|c| u32::from_le_bytes([c.red(), c.green(), c.blue(), 0]))
        .collect();
    seen.sort_unstable();
    seen.dedup();
    seen.len()
}

#[test]
fn every_shipped_lesson_exports_one_full_slide_per_step() {
    let files = lessons_in(&root().join("lessons"));
    assert!(files.len() >= 12);
    for file in files {
        let lesson = Lesson::from_file(&file).unwrap();
        let mut calls = 0;
        let out = slides(&lesson, &root(), &mut |p| {
            calls += 1;
            assert_eq!(p, Progress::Slide { done: calls, total: lesson.len() }, "a slide each, no warning");
        })
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(out.len(), lesson.len());
        for (step, png) in &out {
            // A slide holds a render, a diagram and text: hundreds of colours, not a blank page.
            let n = distinct_colors(png);
            assert!(n > 200, "{} step {}: only {n} colours", file.display(), step.title);
        }
    }
}

#[test]
fn the_deck_is_self_contained_and_holds_every_step_with_its_numbers() {
    let dir = temp_dir("deck");
    let lesson = Lesson::from_file(root().join("lessons/05-refraction.md")).unwrap();
    let done = export(&lesson, &root(), &dir, &mut |_| {}).unwrap();
    assert_eq!(done.slides.len(), lesson.len());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    // Every image is embedded; nothing else is referred to.
    assert_eq!(html.matches("<img ").count(), lesson.len());
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), lesson.len());
    for attr in ["src=\"http", "href=", "src=\"//", "@import", "url("] {
        assert!(!html.contains(attr), "index.html has {attr}");
    }
    assert!(!html.contains("<link"), "index.html links a file");
    // The numbers are the tracer's, filled in, in the text as on the slides.
    for i in 0..lesson.len() {
        let step = lesson.resolve_step(i, &root()).unwrap();
        let first_line = step.narration.lines().next().unwrap();
        let words: String = first_line.chars().take(40).collect();
        let escaped = words.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        assert!(html.contains(&escaped), "step {i}: `{words}` is not in the deck");
        assert!(dir.join(slide_name(i)).is_file());
    }
    assert!(!html.contains("{ray"), "an unfilled placeholder is left");
    let theta = lesson.resolve_step(0, &root()).unwrap();
    let t = theta.tree().rays[0].fresnel.unwrap().cos_i.acos().to_degrees();
    assert!(html.contains(&format!("θi = {t:.1}°")), "θi of ray 0 ({t:.1}°) is not in the deck");
    // The keys a presenter clicker sends move the deck.
    for key in ["PageDown", "PageUp", "ArrowRight", "ArrowLeft", "' '"] {
        assert!(html.contains(key), "the deck script does not handle {key}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_shorter_export_removes_the_old_extra_slides_and_a_failed_one_keeps_the_old_deck() {
    let dir = temp_dir("stale");
    let long = Lesson::from_file(root().join("lessons/05-refraction.md")).unwrap();
    export(&long, &root(), &dir, &mut |_| {}).unwrap();
    assert!(dir.join(slide_name(long.len() - 1)).is_file());
    let short = Lesson::from_str(
        "---\ntitle: Short\nscene: lecture-2d\n---\n\n## Only\npixel: 320, 200\n\nOne step.\n",
        root().join("lessons/short.md"),
    )
    .unwrap();
    // A PNG of the user's own under the name of the old deck's last slide is not its to remove.
    let last = dir.join(slide_name(long.len() - 1));
    let mut mine = Vec::new();
    let mut encoder = png::Encoder::new(&mut mine, 16, 12);
    encoder.set_color(png::ColorType::Rgb);
    encoder.write_header().unwrap().write_image_data(&[90; 16 * 12 * 3]).unwrap();
    std::fs::write(&last, &mine).unwrap();
    let exported = export(&short, &root(), &dir, &mut |_| {}).unwrap();
    assert!(dir.join(slide_name(0)).is_file());
    assert!(!dir.join(slide_name(1)).exists(), "a slide of the longer export is left");
    assert_eq!(std::fs::read(&last).unwrap(), mine, "a PNG rayscope did not write was removed");
    assert_eq!(exported.kept.as_deref(), Some(last.as_path()), "the file kept is named");
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(index.contains("<title>Short</title>"));

    // A lesson whose second step does not resolve: nothing is written, the deck stays.
    let broken = Lesson::from_str(
        "---\ntitle: Broken\nscene: lecture-2d\n---\n\n## One\npixel: 320, 200\n\nFine.\n\n\
         ## Two\n\nThe {ray 99 t}.\n",
        root().join("lessons/broken.md"),
    )
    .unwrap();
    let e = export(&broken, &root(), &dir, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("broken.md:13"), "{e}");
    assert_eq!(std::fs::read_to_string(dir.join("index.html")).unwrap(), index);

    // A folder holding someone else's index.html is refused, the file untouched.
    let theirs = temp_dir("theirs");
    std::fs::create_dir_all(&theirs).unwrap();
    std::fs::write(theirs.join("index.html"), "<html>my course page</html>").unwrap();
    let e = export(&short, &root(), &theirs, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("index.html that rayscope did not write"), "{e}");
    assert_eq!(std::fs::read_to_string(theirs.join("index.html")).unwrap(), "<html>my course page</html>");
    assert!(!theirs.join(slide_name(0)).exists());
    std::fs::remove_dir_all(&theirs).unwrap();

    // A file where the folder should be is named.
    let file = dir.join("index.html");
    let e = export(&short, &root(), &file, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("index.html") && e.contains("not a folder"), "{e}");

    // A step that does not resolve is named before any slide is rendered, and the new
    // folders (two levels here) are removed again; the folder that was there stays.
    let fresh = dir.join("new").join("fresh");
    let mut drawn = 0;
    let e = export(&broken, &root(), &fresh, &mut |_| drawn += 1).unwrap_err().to_string();
    assert!(e.contains("broken.md:13"), "{e}");
    assert_eq!(drawn, 0, "a slide was rendered before the step that does not resolve was named");
    assert!(!dir.join("new").exists(), "the failed export left the folders it made");
    assert!(dir.is_dir());
    // A new folder is made before any work.
    let mut seen = false;
    export(&short, &root(), &fresh, &mut |_| seen = fresh.is_dir()).unwrap();
    assert!(seen, "the folder was not there while the first slide was drawn");
    // A folder under a file is named before any slide is drawn.
    let mut drawn = 0;
    let e = export(&short, &root(), &file.join("slides"), &mut |_| drawn += 1).unwrap_err();
    assert!(e.to_string().contains("cannot export to"), "{e}");
    assert_eq!(drawn, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_input_of_the_export_under_a_slides_name_is_neither_replaced_nor_removed() {
    // A scene whose environment image is an old slide of the deck folder it exports to.
    let root = temp_dir("inputs");
    let deck = root.join("deck");
    std::fs::create_dir_all(&deck).unwrap();
    let mut sky = rayscope::Image::new(8, 4);
    sky.pixels.iter_mut().for_each(|p| *p = glam::Vec3::new(0.2, 0.4, 0.9));
    let lesson = |image: &str| {
        std::fs::write(
            root.join("env.json"),
            format!(
                r#"{{ "camera": {{ "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 32, "height": 24 }},
                     "environment": {{ "image": "{image}" }},
                     "objects": [ {{ "type": "sphere", "center": [0, 0, 0], "radius": 1 }} ] }}"#
            ),
        )
        .unwrap();
        Lesson::from_str(
            "---\ntitle: Sky\nscene: env.json\n---\n\n## Only\npixel: 16, 12\n\nThe sky.\n",
            root.join("sky.md"),
        )
        .unwrap()
    };
    for name in ["step-01.png", "step-02.png"] {
        sky.save_png(deck.join(name)).unwrap();
    }
    let before = std::fs::read(deck.join("step-01.png")).unwrap();
    // Under the one slide's name: refused before any work, the image as it was.
    let mut drawn = 0;
    let e = export(&lesson("deck/step-01.png"), &root, &deck, &mut |_| drawn += 1).unwrap_err().to_string();
    assert!(e.contains("step-01.png") && e.contains("environment image"), "{e}");
    assert_eq!(drawn, 0);
    assert_eq!(std::fs::read(deck.join("step-01.png")).unwrap(), before);
    assert!(!deck.join("index.html").exists());
    // Under the name of a stale slide after the last: exported, and the image kept and named.
    let exported = export(&lesson("deck/step-02.png"), &root, &deck, &mut |_| {}).unwrap();
    assert!(deck.join("step-02.png").is_file(), "the environment image was removed as a stale slide");
    assert_eq!(exported.kept.as_deref(), Some(deck.join("step-02.png").as_path()));
    assert_ne!(std::fs::read(deck.join("step-01.png")).unwrap(), before, "the slide was written");
    std::fs::remove_dir_all(&root).unwrap();
}

#[cfg(unix)]
#[test]
fn a_dangling_link_in_place_of_the_folder_is_named() {
    let dir = temp_dir("dangling");
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("slides");
    std::os::unix::fs::symlink(dir.join("gone"), &link).unwrap();
    let short = Lesson::from_str(
        "---\ntitle: Short\nscene: lecture-2d\n---\n\n## Only\npixel: 320, 200\n\nOne step.\n",
        root().join("lessons/short.md"),
    )
    .unwrap();
    let mut drawn = 0;
    let e = export(&short, &root(), &link, &mut |_| drawn += 1).unwrap_err().to_string();
    assert!(e.contains("symbolic link to") && e.contains("gone, which does not exist"), "{e}");
    assert_eq!(drawn, 0, "slides were drawn before the link was named");
    assert!(link.symlink_metadata().is_ok_and(|m| m.file_type().is_symlink()), "the link was touched");
    // A link in a loop is named as one that cannot be followed, not as missing.
    let looped = dir.join("loop");
    std::os::unix::fs::symlink(&looped, &looped).unwrap();
    let e = export(&short, &root(), &looped, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("cannot be followed"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_first_slide_of_the_ray_casting_lesson_matches_its_golden() {
    let lesson = Lesson::from_file(root().join("lessons/01-ray-casting.md")).unwrap();
    let step = lesson.resolve_step(0, &root()).unwrap();
    let image = rayscope::render::render(&step.scene);
    let header = rayscope::lesson::slide::SlideHeader { lesson: &lesson.title, steps: lesson.len() };
    let slide = rayscope::lesson::slide::draw(&step, header, &image).unwrap();
    compare_with_golden("slide-01-ray-casting-1", &slide);
}

#[test]
fn a_lesson_path_that_is_not_a_text_file_is_an_error_not_a_hang() {
    let e = Lesson::from_file("/dev/zero").unwrap_err();
    assert!(e.to_string().starts_with("/dev/zero:1: cannot read the lesson: not a regular file"), "{e}");
    let dir = temp_dir("binary");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("01-binary.md");
    std::fs::write(&path, b"---\ntitle: T\n\xff\xfe\n").unwrap();
    let e = Lesson::from_file(&path).unwrap_err();
    assert_eq!(
        (e.line, e.what.as_str()),
        (3, "the lesson is not UTF-8 text: byte 0xFF at column 1 is not valid UTF-8")
    );
    // The column counts characters, as an editor does: `é` is one.
    std::fs::write(&path, [&b"---\ntitle: T\nscene: \xc3\xa9"[..], b"\xff\n"].concat()).unwrap();
    let e = Lesson::from_file(&path).unwrap_err();
    assert_eq!(
        (e.line, e.what.as_str()),
        (3, "the lesson is not UTF-8 text: byte 0xFF at column 9 is not valid UTF-8")
    );
    // An escape sequence in a lesson is refused where it is, before any of it is echoed.
    std::fs::write(&path, "---\ntitle: T\nscene: \u{1b}[2Jlecture-2d\n---\n").unwrap();
    let e = Lesson::from_file(&path).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.what.starts_with("control character U+001B at column 8"), "{e}");
    // Tabs and Windows line ends are text.
    std::fs::write(
        &path,
        "---\r\ntitle: T\r\nscene: lecture-2d\r\n---\r\n\r\n## A\r\npixel: 1, 1\r\n\r\n\tHi.\r\n",
    )
    .unwrap();
    assert!(Lesson::from_file(&path).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn predict_step(settings: &str) -> Result<rayscope::lesson::ResolvedStep, rayscope::lesson::LessonError> {
    let src =
        format!("---\ntitle: P\nscene: lecture-2d\n---\n\n## Guess\npixel: 320, 200\n{settings}\n\nWhere?\n");
    Lesson::from_str(&src, Path::new("lessons/p.md"))?.resolve_step(0, &root())
}

#[test]
fn predict_steps_name_a_ray_not_yet_drawn() {
    // Before ray 3 is spawned: ray 3 is predicted and known after its hit.
    let s = predict_step("show: ray 2 spawn\npredict: ray 3").unwrap();
    let tree = s.tree();
    let (ray, known) = s.predict.unwrap();
    assert_eq!(ray, 3);
    let hit = tree.events.iter().position(|e| {
        e.ray() == 3 && matches!(e, rayscope::Event::Hit { .. } | rayscope::Event::Miss { .. })
    });
    assert_eq!(Some(known - 1), hit);
    assert!(
        s.step
            <= tree
                .events
                .iter()
                .position(|e| matches!(e, rayscope::Event::Spawn { .. }) && e.ray() == 3)
                .unwrap()
    );
    // `next`: the first ray spawned after the step shown.
    let next = predict_step("show: ray 0 hit\npredict: next").unwrap();
    let after = &next.tree().events[next.step..];
    let first = after.iter().find(|e| matches!(e, rayscope::Event::Spawn { .. })).unwrap().ray();
    assert_eq!(next.predict.map(|p| p.0), Some(first));
    // A ray already drawn, or none left, is an error on the predict line.
    let e = predict_step("show: last\npredict: ray 1").unwrap_err();
    assert_eq!(e.line, 9, "{e}");
    assert!(e.what.contains("already drawn"), "{e}");
    let e = predict_step("show: last\npredict: next").unwrap_err();
    assert!(e.what.contains("no ray spawned after"), "{e}");
    let e = predict_step("predict: ray three").unwrap_err();
    assert!(e.what.contains("not a whole number"), "{e}");
}
