//! Arguments and configurations that cannot work are refused by name before any work, and
//! what does nothing in a scene gets a note.

use super::*;

#[test]
fn out_of_range_arguments_are_named_before_any_work() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["bench", "--width", "0", "--height", "10", "--runs", "1"],
            "--width 0: must be between 1 and 16384",
        ),
        (
            &["bench", "--width", "10", "--height", "0", "--runs", "1"],
            "--height 0: must be between 1 and 16384",
        ),
        (&["bench", "--width", "100000", "--height", "100000", "--runs", "1"], "--width 100000"),
        (&["bench", "--runs", "0"], "--runs 0"),
        (&["render", "--threads", "100000", "-o", "/dev/null"], "--threads 100000: must be between 1 and"),
        (&["render", "--threads", "0", "-o", "/dev/null"], "--threads 0"),
        (&["render", "--width", "0", "-o", "/dev/null"], "--width 0"),
        (
            &["render", "--height", "16384", "-o", "/dev/null"],
            "--height 16384: the scene's aspect ratio (640x480) makes the width 21845, more than the limit of 16384; give --width too",
        ),
        (&["render", "--spp", "0", "-o", "/dev/null"], "--spp 0"),
        (&["render", "--max-depth", "65", "-o", "/dev/null"], "--max-depth 65: must be between 0 and 64"),
        (&["trace", "--pixel", "5000,1"], "--pixel 5000,1: pixel (5000, 1) is outside the 640x480 image"),
        (&["diagram", "--pixel", "1,1", "--size", "100000x10", "-o", "/dev/null"], "--size 100000"),
    ];
    for (args, expected) in cases {
        let start = std::time::Instant::now();
        let o = run(args);
        assert_clean(&o, &args.join(" "));
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(expected), "{args:?}: {}", text(&o));
        // Refused at once, not after starting 100,000 threads or allocating gigabytes.
        assert!(start.elapsed().as_secs() < 20, "{args:?} took {:?}", start.elapsed());
    }
}

#[test]
fn a_missing_scene_names_its_cause_once() {
    let o = run(&["check", "nope.json"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(t.matches("no such file or folder").count(), 1, "{t}");
    // `-` is not standard input here: the message says so rather than only "no such file".
    for command in ["check", "render"] {
        let o = bin().args([command, "-"]).current_dir(std::env::temp_dir()).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(
            text(&o).contains("a scene is not read from standard input: give the scene file's path"),
            "{}",
            text(&o)
        );
    }
}

#[test]
fn an_image_too_large_for_memory_is_a_clean_error_in_every_command() {
    let shadows = shadows();
    let cases: [&[&str]; 3] = [
        &["bench", &shadows, "--width", "16384", "--height", "16384", "--runs", "1"],
        &["render", &shadows, "--width", "16384", "--height", "16384", "-o", "/dev/null"],
        &[
            "diagram",
            &shadows,
            "--pixel",
            "1,1",
            "--side-by-side",
            "--width",
            "16384",
            "--height",
            "16384",
            "-o",
            "/dev/null",
        ],
    ];
    for args in cases {
        let Ok(o) = Command::new("prlimit")
            .args(["--as=2000000000", "--", env!("CARGO_BIN_EXE_rayscope")])
            .args(args)
            .output()
        else {
            return; // no prlimit on this machine
        };
        assert_clean(&o, &args.join(" "));
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        assert!(
            text(&o).contains("cannot allocate 3.2 GB for a 16384x16384 image"),
            "{args:?}: {}",
            text(&o)
        );
    }
}

#[test]
fn diagram_steps_rays_and_sizes_out_of_range_are_named_whole() {
    for (args, expect) in [
        (["--structure", "999"], "--structure 999: the tree has"),
        (
            ["--step", "18446744073709551615"],
            "--step 18446744073709551615: step 18446744073709551615 does not exist: this tree has steps 0 to",
        ),
        (["--size", "64x40"], "--size 64x40: the height must be between 64 and"),
    ] {
        let o =
            bin().args(["diagram", &shadows(), "--pixel", "10,10", "-o", "-"]).args(args).output().unwrap();
        assert!(text(&o).contains(expect), "{}", text(&o));
        assert_eq!(o.status.code(), Some(1));
        assert!(o.stdout.is_empty(), "nothing drawn");
    }
}

#[test]
fn an_output_path_that_cannot_be_written_is_named_before_any_work() {
    let dir = temp_dir("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, b"mine").unwrap();
    let render = ["render", &shadows(), "--width", "16", "--height", "12", "-o"];
    for (out, expect) in
        [(dir.join("missing").join("x.png"), "does not exist"), (file.join("x.png"), "is not a folder")]
    {
        let o = bin().args(render).arg(&out).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(text(&o).contains(expect), "{}", text(&o));
        assert!(!text(&o).contains("rendered"), "refused before the render: {}", text(&o));
    }
    // --all-steps: a folder where the GIF goes is found before any step is drawn.
    std::fs::create_dir_all(dir.join("d.gif")).unwrap();
    let o = all_steps(&dir.join("d.png"), true);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("d.gif: it is a folder"), "{}", text(&o));
    assert!(!dir.join("d-000.png").exists());
    // study: a folder where study.csv goes.
    let out = dir.join("study");
    std::fs::create_dir_all(out.join("study.csv")).unwrap();
    let o = bin()
        .arg("study")
        .arg(scene_path("shadows"))
        .args(["--spp", "1", "--runs", "1", "--width", "16", "--height", "12", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("study.csv: it is a folder"), "{}", text(&o));
    assert!(!text(&o).contains("reference:"), "refused before any work: {}", text(&o));
}

#[test]
fn a_gif_of_more_steps_than_it_can_animate_is_refused_before_any_work() {
    let dir = temp_dir("gif-cap");
    let scene = deep_scene(&dir);
    let steps = dir.join("steps");
    let o = bin()
        .args(["diagram", scene.to_str().unwrap(), "--pixel", "8,8", "--all-steps", "--gif", "-o"])
        .arg(steps.join("d.png"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("--gif") && text(&o).contains("at most 1000"), "{}", text(&o));
    assert!(!steps.exists(), "the refused run left its folder");
}

#[test]
fn bench_and_study_refuse_what_they_would_refuse_at_the_end_before_any_work() {
    let dir = temp_dir("bench-study-early");
    // A scene whose environment image lies beside it: --chart may not name the image.
    std::fs::copy(scene_path("environment"), dir.join("environment.json")).unwrap();
    let image = scene_path("environment").with_extension("png");
    std::fs::copy(&image, dir.join("environment.png")).unwrap();
    let before = std::fs::read(dir.join("environment.png")).unwrap();
    let bench = |chart: &str| {
        bin()
            .current_dir(&dir)
            .args(["bench", "environment.json", "--accel", "bvh", "--clouds", "10", "--runs", "1"])
            .args(["--width", "8", "--height", "8", "--chart", chart])
            .output()
            .unwrap()
    };
    let o = bench("environment.png");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it is the environment image this run reads"), "{}", text(&o));
    assert_eq!(std::fs::read(dir.join("environment.png")).unwrap(), before);
    // A note under the chart's name is named before the benchmark, not after it.
    std::fs::write(dir.join("notes.png"), b"my notes").unwrap();
    let o = bench("notes.png");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it holds text or other data"), "{}", text(&o));
    assert!(!text(&o).contains("| rtiow") && !text(&o).contains("Mrays/s"), "ran first: {}", text(&o));
    assert_eq!(std::fs::read(dir.join("notes.png")).unwrap(), b"my notes");

    // Flags that would be ignored are refused.
    let o = run(&["bench", &shadows(), "--accel", "bvh", "--spp", "4", "--runs", "1"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("--spp: bench --accel measures each scene at its own"), "{}", text(&o));
    let o = run(&["study", &shadows(), "--stability", "--spp", "4", "-o", dir.join("s").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("'--stability' cannot be used with '--spp"), "{}", text(&o));

    // Study: `-o -` is no folder, and a note under a chart's name is refused at once.
    let o = bin().current_dir(&dir).args(["study", &shadows(), "-o", "-"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("-o -: study writes a folder"), "{}", text(&o));
    assert!(!dir.join("-").exists());
    let user = dir.join("user");
    std::fs::create_dir_all(&user).unwrap();
    std::fs::write(user.join("chart.png"), b"my chart notes").unwrap();
    let o = bin()
        .arg("study")
        .arg(scene_path("shadows"))
        .args([
            "--spp",
            "1,2",
            "--runs",
            "1",
            "--reference-spp",
            "4",
            "--width",
            "16",
            "--height",
            "12",
            "-o",
        ])
        .arg(&user)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("chart.png") && text(&o).contains("it holds text"), "{}", text(&o));
    assert!(!text(&o).contains("reference:"), "refused before any work: {}", text(&o));
    assert_eq!(std::fs::read(user.join("chart.png")).unwrap(), b"my chart notes");
}

#[test]
fn a_study_configuration_that_cannot_run_is_refused_before_the_reference_is_rendered() {
    let dir = temp_dir("study-refused");
    let scene =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons/scenes/soft-shadows-adaptive.json");
    let out = dir.join("s");
    let start = std::time::Instant::now();
    let o = run(&[
        "study",
        scene.to_str().unwrap(),
        "--vary",
        "sampler=sobol,regular",
        "--spp",
        "1,64",
        "--width",
        "48",
        "--runs",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("regular: adaptive sampling (a tolerance) needs the random"), "{}", text(&o));
    assert!(!text(&o).contains("reference: rendering"), "it rendered first: {}", text(&o));
    assert!(!out.exists(), "a folder was made");
    assert!(start.elapsed() < std::time::Duration::from_secs(10));
}

#[test]
fn a_lesson_folder_an_empty_vary_item_and_an_export_under_a_file_are_named() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = bin().current_dir(root).args(["lesson", "lessons"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o).contains("lessons: a folder of lessons, not one lesson; `rayscope lesson --list lessons`"),
        "{}",
        text(&o)
    );
    let dir = temp_dir("vary-empty");
    let o =
        run(&["study", &shadows(), "--vary", "sampler=random,,sobol", "-o", dir.join("s").to_str().unwrap()]);
    assert!(text(&o).contains("item 2 of `random,,sobol` is empty"), "{}", text(&o));
    assert!(!dir.join("s").exists());
    let file = dir.join("notes.txt");
    std::fs::write(&file, "mine").unwrap();
    let under = file.join("sub");
    let o = bin()
        .current_dir(root)
        .args(["lesson", "refraction", "--export", under.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).ends_with("a part of its path is not a folder\n"), "{}", text(&o));
    assert_eq!(std::fs::read(&file).unwrap(), b"mine");
}

#[test]
fn a_side_by_side_slide_too_wide_to_draw_is_refused_before_any_work() {
    let dir = temp_dir("slide-width");
    let out = dir.join("slide.png");
    // 16384x1 at the diagram's 800 pixels would be over 13 million pixels wide.
    let o = run(&[
        "diagram",
        &shadows(),
        "--pixel",
        "0,0",
        "--width",
        "16384",
        "--height",
        "1",
        "--side-by-side",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("--side-by-side") && t.contains("13108480 pixels wide") && t.contains("16384"), "{t}");
    assert!(!out.exists());
    // A slide within the limit is drawn, as wide as the scaled render and the diagram.
    let o = run(&[
        "diagram",
        &shadows(),
        "--pixel",
        "0,0",
        "--width",
        "64",
        "--height",
        "32",
        "--size",
        "320x200",
        "--side-by-side",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let png = image_size(&out);
    assert_eq!(png, (400 + 320, 200));
}

#[test]
fn a_flag_that_does_nothing_in_its_scene_gets_a_note() {
    let dir = temp_dir("idle-flags");
    let out = dir.join("r.png");
    let o = out.to_str().unwrap();
    let render = |extra: &[&str], scene: &str| {
        bin().args(["render", scene, "--width", "16", "-o", o]).args(extra).output().unwrap()
    };
    let soft = scene_path("soft-shadows").to_str().unwrap().to_owned();
    let glossy = scene_path("glossy").to_str().unwrap().to_owned();
    for (extra, scene, note) in [
        (&["--light-samples", "16"][..], &shadows(), Some("--light-samples 16 does nothing")),
        (&["--glossy-samples", "4"][..], &shadows(), Some("--glossy-samples 4 does nothing")),
        (&["--tolerance", "0.01"][..], &shadows(), Some("--tolerance 0.01 does nothing")),
        (&["--light-samples", "4"][..], &soft, None),
        (&["--glossy-samples", "4"][..], &glossy, None),
        (&["--tolerance", "0.01", "--spp", "4", "--sampler", "stratified"][..], &shadows(), None),
    ] {
        let r = render(extra, scene);
        assert!(r.status.success(), "{extra:?}: {}", text(&r));
        match note {
            Some(words) => assert!(text(&r).contains(words), "{extra:?}: {}", text(&r)),
            None => assert!(!text(&r).contains("does nothing"), "{extra:?}: {}", text(&r)),
        }
    }
}

#[test]
fn a_render_of_days_is_warned_about_before_it_starts() {
    // 4096x4096 at 1024 samples: 1.7e10 camera rays. The warning comes first; the run is
    // then stopped.
    let first = first_stderr_line(
        bin()
            .args(["render", &shadows(), "--width", "4096", "--height", "4096", "--spp", "1024", "-o"])
            .arg(temp_dir("long-render").join("long.png")),
    );
    assert!(
        first.starts_with("warning: 4096x4096 pixels at 1024 samples make 1.718e10 camera rays"),
        "{first}"
    );
    assert!(first.contains("lower the size or the samples per pixel"), "{first}");
}

#[test]
fn an_output_spelled_as_a_folder_that_does_not_exist_is_named_as_such() {
    let dir = temp_dir("new-folder");
    let out = format!("{}/", dir.join("new").display());
    for args in [
        vec!["render", &shadows(), "--width", "16", "-o", &out],
        vec!["trace", &shadows(), "--pixel", "1,1", "-o", &out],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("it names a folder (it ends in /), and there is none"), "{}", text(&o));
        assert!(!text(&o).contains("does not end in .png"), "{}", text(&o));
    }
    assert!(!dir.join("new").exists());
}

#[test]
fn two_framings_at_once_are_refused_by_name() {
    let dir = temp_dir("two-framings");
    let out = dir.join("d.png");
    let o = run(&[
        "diagram",
        &shadows(),
        "--pixel",
        "10,10",
        "--whole-scene",
        "--frame",
        "step",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("--whole-scene and --frame step ask for two framings"), "{}", text(&o));
    assert!(!out.exists());
    // Each alone is fine, and so is --whole-scene with the tree's framing.
    let o = run(&["diagram", &shadows(), "--pixel", "10,10", "--whole-scene", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn a_lesson_export_warns_of_a_slide_that_would_take_hours_before_rendering_it() {
    // Step 1 is 4096 pixels square at 1024 samples (1.7e10 camera rays): the warning,
    // at its `spp:` line, comes before its render starts; the run is then stopped.
    let dir = temp_dir("long-slide");
    let lesson = dir.join("01-long.md");
    std::fs::write(
        &lesson,
        format!(
            "---\ntitle: Long\nscene: {}\n---\n\n## Big\npixel: 1, 1\nwidth: 4096\nheight: 4096\nspp: 1024\n\nText.\n",
            shadows()
        ),
    )
    .unwrap();
    let first = first_stderr_line(bin().arg("lesson").arg(&lesson).arg("--export").arg(dir.join("deck")));
    assert!(first.starts_with("warning: "), "{first}");
    assert!(
        first.contains(
            "01-long.md:10: the image of step 1: 4096x4096 pixels at 1024 samples make 1.718e10 camera rays"
        ),
        "{first}"
    );
}
