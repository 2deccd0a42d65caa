//! What an output may replace: never an input, a file rayscope did not write, or a file of
//! another kind; a failed write leaves the previous file whole.

use super::*;

#[test]
fn a_failed_write_leaves_the_previous_png_whole() {
    let dir = temp_dir("fsize");
    let out = dir.join("existing.png");
    assert!(run(&["render", &shadows(), "--width", "64", "-o", out.to_str().unwrap()]).status.success());
    let before = std::fs::read(&out).unwrap();
    // A 2000-byte file-size limit: the new, larger PNG cannot be written.
    let Ok(o) = Command::new("prlimit")
        .args(["--fsize=2000", "--", env!("CARGO_BIN_EXE_rayscope")])
        .args(["render", &shadows(), "--width", "640", "-o", out.to_str().unwrap()])
        .output()
    else {
        return; // no prlimit on this machine
    };
    assert_clean(&o, "render under a file-size limit");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("cannot write"), "{}", text(&o));
    assert_eq!(std::fs::read(&out).unwrap(), before, "the previous PNG was damaged");
    assert!(temp_files(&dir).is_empty(), "temporary files left: {:?}", temp_files(&dir));
}

#[test]
fn an_output_that_is_an_input_is_refused() {
    let dir = temp_dir("victim");
    let victim = dir.join("victim.json");
    std::fs::copy(scene_path("shadows"), &victim).unwrap();
    let original = std::fs::read(&victim).unwrap();
    let v = victim.to_str().unwrap();
    let dotted = format!("{}/./victim.json", dir.display());
    for args in [
        vec!["render", v, "--width", "16", "-o", v],
        vec!["render", v, "--width", "16", "-o", &dotted],
        vec!["trace", v, "--pixel", "1,1", "-o", v],
        vec!["diagram", v, "--pixel", "1,1", "-o", v],
    ] {
        let o = run(&args);
        assert_clean(&o, &args.join(" "));
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert!(text(&o).contains("it is the scene file this run reads"), "{}", text(&o));
        assert_eq!(std::fs::read(&victim).unwrap(), original, "{args:?} damaged the scene");
    }
    // A scene under a name of the step set (step 2 here), or of its GIF: refused as that
    // step before any is drawn, so no step of the set is left behind.
    let step = dir.join("d-002.png");
    let gif = dir.join("d.gif");
    for (scene, words) in
        [(&step, "--all-steps: step 2 of "), (&gif, "--gif: the animation would be written over an input")]
    {
        std::fs::copy(scene_path("shadows"), scene).unwrap();
        let o = bin()
            .args(["diagram", scene.to_str().unwrap(), "--pixel", "10,10", "--all-steps", "--gif", "-o"])
            .arg(dir.join("d.png"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(text(&o).contains(words), "{}", text(&o));
        assert!(text(&o).contains(": it is the scene file this run reads"), "{}", text(&o));
        assert_eq!(std::fs::read(scene).unwrap(), original);
        assert!(!dir.join("d-000.png").exists(), "a step was written");
        std::fs::remove_file(scene).unwrap();
    }
}

#[test]
fn the_environment_image_is_never_an_output() {
    let image = scene_path("environment").with_file_name("environment.png");
    let before = std::fs::read(&image).unwrap();
    let o = run(&[
        "render",
        scene_path("environment").to_str().unwrap(),
        "--width",
        "16",
        "-o",
        image.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it is the environment image this run reads"), "{}", text(&o));
    assert_eq!(std::fs::read(&image).unwrap(), before);
}

#[test]
fn trace_replaces_only_a_trace_or_an_empty_file() {
    let dir = temp_dir("trace-over");
    let trace = |out: &Path, format: &str| {
        bin()
            .args(["trace", &shadows(), "--pixel", "5,5", "--format", format, "-o"])
            .arg(out)
            .output()
            .unwrap()
    };
    // A note and another scene are the user's: refused before any work, left as they were.
    let note = dir.join("notes.txt");
    let scene = dir.join("other.json");
    std::fs::write(&note, "pixel 5,5 looks too dark\n").unwrap();
    std::fs::copy(scene_path("shadows"), &scene).unwrap();
    for (out, format) in [(&note, "text"), (&scene, "json")] {
        let before = std::fs::read(out).unwrap();
        let o = trace(out, format);
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(
            text(&o).contains("it is not a trace that rayscope wrote (text or JSON); remove it first"),
            "{}",
            text(&o)
        );
        assert_eq!(std::fs::read(out).unwrap(), before);
    }
    // A trace of either format replaces an earlier one of either, and an empty file.
    let out = dir.join("t.out");
    std::fs::write(&out, b"").unwrap();
    for format in ["text", "json", "text", "json"] {
        let o = trace(&out, format);
        assert!(o.status.success(), "{format}: {}", text(&o));
    }
    assert!(serde_json::from_slice::<serde_json::Value>(&std::fs::read(&out).unwrap()).is_ok());
}

#[test]
fn trace_writes_its_output_file_whole() {
    let dir = temp_dir("trace-o");
    let out = dir.join("t.json");
    let o = run(&["trace", &shadows(), "--pixel", "5,5", "--format", "json", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let value: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(value["pixel"], serde_json::json!([5, 5]));
    assert!(o.stdout.is_empty());
}

#[test]
fn all_steps_replace_the_previous_set_whole() {
    let dir = temp_dir("steps");
    let out = dir.join("d.png");
    let scene = scene_path("mirror-glass");
    let args = |pixel: &str| {
        vec![
            "diagram".to_owned(),
            scene.to_str().unwrap().to_owned(),
            "--pixel".into(),
            pixel.into(),
            "--size".into(),
            "160x100".into(),
            "--all-steps".into(),
            "--gif".into(),
            "-o".into(),
            out.to_str().unwrap().to_owned(),
        ]
    };
    let steps = |dir: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("d-") && n.ends_with(".png"))
            .collect();
        names.sort();
        names
    };
    // The glass sphere's centre pixel: a long tree. Then a background pixel: a short one.
    let long = bin().args(args("320,240")).output().unwrap();
    assert!(long.status.success(), "{}", text(&long));
    let long_count = steps(&dir).len();
    let short = bin().args(args("2,2")).output().unwrap();
    assert!(short.status.success(), "{}", text(&short));
    let short_count = steps(&dir).len();
    assert!(short_count < long_count, "{short_count} vs {long_count}");
    assert!(text(&short).contains(&format!("wrote {short_count} steps")), "{}", text(&short));
    let gif = std::fs::read(dir.join("d.gif")).unwrap();
    assert_eq!(gif.last(), Some(&0x3b), "the GIF has its trailer");
    // A run that fails part way (the last step cannot be written: its name is a folder)
    // leaves the previous set exactly as it was.
    let before: Vec<Vec<u8>> = steps(&dir).iter().map(|n| std::fs::read(dir.join(n)).unwrap()).collect();
    std::fs::create_dir(dir.join(format!("d-{:03}.png", long_count - 1))).unwrap();
    let failed = bin().args(args("320,240")).output().unwrap();
    assert_clean(&failed, "a failing --all-steps");
    assert_eq!(failed.status.code(), Some(1), "{}", text(&failed));
    let after: Vec<Vec<u8>> = steps(&dir)
        .iter()
        .filter(|n| dir.join(n).is_file())
        .map(|n| std::fs::read(dir.join(n)).unwrap())
        .collect();
    assert_eq!(before, after, "a failed run changed the previous set");
    assert!(temp_files(&dir).is_empty(), "{:?}", temp_files(&dir));
}

#[test]
fn study_and_bench_never_write_over_their_inputs() {
    let dir = temp_dir("study-inputs");
    // The scene is called study.json and lies in the output folder.
    let out = dir.join("results");
    std::fs::create_dir_all(&out).unwrap();
    let scene = out.join("study.json");
    std::fs::copy(scene_path("shadows"), &scene).unwrap();
    let before = std::fs::read(&scene).unwrap();
    let args = ["--spp", "1,2", "--runs", "1", "--reference-spp", "4", "--width", "16", "--height", "12"];
    let o = bin().arg("study").arg(&scene).args(args).arg("-o").arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it is the scene file this run reads"), "{}", text(&o));
    assert!(!text(&o).contains("reference:"), "refused before any work: {}", text(&o));
    assert_eq!(std::fs::read(&scene).unwrap(), before);
    // An output path that is a file, and a `cache` that is a file, are named.
    let file = dir.join("a-file");
    std::fs::write(&file, b"mine").unwrap();
    let o = bin().arg("study").arg(scene_path("shadows")).args(args).arg("-o").arg(&file).output().unwrap();
    assert!(text(&o).contains("it is a file; study writes its results into a folder"), "{}", text(&o));
    assert_eq!(std::fs::read(&file).unwrap(), b"mine");
    let o =
        bin().arg("study").arg(scene_path("shadows")).args(args).args(["-o", "/dev/full"]).output().unwrap();
    assert!(text(&o).contains("-o /dev/full: it is a device or pipe, not a folder"), "{}", text(&o));
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("cache"), b"mine").unwrap();
    let o = bin().arg("study").arg(scene_path("shadows")).args(args).arg("-o").arg(&other).output().unwrap();
    assert!(
        text(&o).contains("cache: study keeps a folder of that name there, and it is a file"),
        "{}",
        text(&o)
    );
    // A link at a name study writes is refused before any work; what it points to is kept.
    #[cfg(unix)]
    {
        let linked = dir.join("linked");
        std::fs::create_dir_all(&linked).unwrap();
        std::os::unix::fs::symlink("../a-file", linked.join("chart.png")).unwrap();
        let o =
            bin().arg("study").arg(scene_path("shadows")).args(args).arg("-o").arg(&linked).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(text(&o).contains("it is a symbolic link (to ../a-file)"), "{}", text(&o));
        assert!(!text(&o).contains("reference:"), "refused before any work: {}", text(&o));
        assert_eq!(std::fs::read(&file).unwrap(), b"mine");
    }
    // A reference noisier than what it measures is refused, and an equal one too; one only
    // a little larger is run with a note.
    let study = |args: &[&str], out: &str| {
        bin()
            .arg("study")
            .arg(scene_path("shadows"))
            .args(args)
            .arg("-o")
            .arg(dir.join(out))
            .output()
            .unwrap()
    };
    let o = study(&["--spp", "1,16", "--reference-spp", "4"], "r");
    assert!(text(&o).contains("--reference-spp 4: not more samples than --spp 16"), "{}", text(&o));
    let o = study(&["--spp", "1,4", "--reference-spp", "4"], "r");
    assert!(text(&o).contains("--reference-spp 4: not more samples than --spp 4"), "{}", text(&o));
    let o = study(
        &["--spp", "1,4", "--reference-spp", "8", "--width", "16", "--runs", "1", "--vary", "sampler=random"],
        "r8",
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("note: the reference has 8 samples per pixel, less than 4 times --spp 4"),
        "{}",
        text(&o)
    );
    // bench --chart: never a scene it reads, only .png or .svg, checked before it runs.
    let copy = dir.join("scene.json");
    std::fs::copy(scene_path("shadows"), &copy).unwrap();
    for (chart, expect) in [
        (copy.clone(), "the name must end in .png or .svg"),
        (dir.join("chart.txt"), "the name must end in .png or .svg"),
    ] {
        let o = bin()
            .arg("bench")
            .arg(&copy)
            .args([
                "--width", "16", "--height", "16", "--runs", "1", "--accel", "none", "--clouds", "100",
                "--chart",
            ])
            .arg(&chart)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(text(&o).contains(expect), "{}", text(&o));
        assert!(!text(&o).contains("Mrays/s"), "refused before the benchmark: {}", text(&o));
    }
    assert_eq!(std::fs::read(&copy).unwrap(), std::fs::read(scene_path("shadows")).unwrap());
    assert!(!dir.join("chart.txt").exists());
}

#[test]
fn a_png_never_replaces_a_file_that_is_not_one() {
    let dir = temp_dir("not-png");
    let notes = dir.join("notes.json");
    std::fs::write(&notes, b"{ \"mine\": true }").unwrap();
    for args in [
        vec!["render", &shadows(), "--width", "16", "--height", "12"],
        vec!["render", &shadows(), "--width", "16", "--height", "12", "--heatmap", "tests"],
        vec!["diagram", &shadows(), "--pixel", "10,10"],
    ] {
        let o = bin().args(&args).arg("-o").arg(&notes).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        assert!(
            text(&o).contains("it holds text or other data, and this output is a PNG image; remove it first"),
            "{}",
            text(&o)
        );
        assert_eq!(std::fs::read(&notes).unwrap(), b"{ \"mine\": true }");
    }
    // The same holds for outputs named by the run: a step of --all-steps, a trace over a PNG.
    let steps = dir.join("steps");
    std::fs::create_dir_all(&steps).unwrap();
    std::fs::write(steps.join("d-001.png"), b"mine").unwrap();
    let o = all_steps(&steps.join("d.png"), false);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it holds text or other data, and this output is a PNG image"), "{}", text(&o));
    assert_eq!(std::fs::read(steps.join("d-001.png")).unwrap(), b"mine");
    assert!(!steps.join("d-000.png").exists(), "the set lands whole or not at all");
    assert!(temp_files(&steps).is_empty());
    let png = dir.join("render.png");
    assert!(
        bin()
            .args(["render", &shadows(), "--width", "16", "--height", "12", "-o"])
            .arg(&png)
            .status()
            .unwrap()
            .success()
    );
    let o = bin().args(["trace", &shadows(), "--pixel", "10,10", "-o"]).arg(&png).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it is not a trace that rayscope wrote"), "{}", text(&o));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // A PNG from an earlier run, or an empty file, is replaced.
    let out = dir.join("out.png");
    let render = || {
        bin()
            .args(["render", &shadows(), "--width", "16", "--height", "12", "-o"])
            .arg(&out)
            .output()
            .unwrap()
    };
    for before in ["nothing", "an earlier PNG", "an empty file"] {
        if before == "an empty file" {
            std::fs::write(&out, b"").unwrap();
        }
        let o = render();
        assert_eq!(o.status.code(), Some(0), "over {before}: {}", text(&o));
    }
}

#[test]
fn all_steps_makes_the_folder_of_its_set_as_the_readme_line_expects() {
    // README: `diagram scenes/lecture-2d.json --pixel 320,200 --all-steps --gif -o steps/diagram.png`.
    let dir = temp_dir("all-steps-folder");
    let out = dir.join("steps").join("diagram.png");
    let o = all_steps(&out, true);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(dir.join("steps").join("diagram-000.png").is_file());
    assert!(dir.join("steps").join("diagram.gif").is_file());
    // A file where the folder should be is still named before any work.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, b"mine").unwrap();
    let o = all_steps(&blocked.join("d.png"), false);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("blocked is not a folder"), "{}", text(&o));
    assert_eq!(std::fs::read(&blocked).unwrap(), b"mine");
}

#[test]
fn steps_left_from_a_longer_run_go_but_files_of_another_kind_under_their_names_stay() {
    let dir = temp_dir("stale");
    let out = dir.join("d.png");
    assert_clean(&all_steps(&out, false), "first set");
    let count = std::fs::read_dir(&dir).unwrap().count();
    let step = |n: usize| dir.join(format!("d-{n:03}.png"));
    let png = std::fs::read(step(0)).unwrap();
    // A step of an earlier, longer run; after it, a note and a scene under step names.
    std::fs::write(step(count), &png).unwrap();
    std::fs::write(step(count + 1), b"my notes").unwrap();
    std::fs::copy(scene_path("shadows"), step(count + 2)).unwrap();
    std::fs::write(step(count + 3), &png).unwrap();
    let o = all_steps(&out, false);
    assert_clean(&o, "second set");
    assert!(!step(count).exists(), "the stale step stays: {}", text(&o));
    assert_eq!(std::fs::read(step(count + 1)).unwrap(), b"my notes", "a note was removed");
    assert!(step(count + 2).is_file(), "a scene was removed");
    assert!(step(count + 3).is_file(), "the removal went past a file it may not remove");
    // A PNG of the user's own (one rayscope did not write) under a step's name stays too.
    std::fs::remove_file(step(count + 1)).unwrap();
    let mut mine = Vec::new();
    let mut encoder = png::Encoder::new(&mut mine, 16, 12);
    encoder.set_color(png::ColorType::Rgb);
    encoder.write_header().unwrap().write_image_data(&[200; 16 * 12 * 3]).unwrap();
    std::fs::write(step(count), &png).unwrap();
    std::fs::write(step(count + 1), &mine).unwrap();
    let o = all_steps(&out, false);
    assert_clean(&o, "third set");
    assert!(
        text(&o).contains(&format!(
            "note: {} was left as it was: it is not a step or slide",
            step(count + 1).display()
        )),
        "{}",
        text(&o)
    );
    assert!(!step(count).exists(), "the stale step stays");
    assert_eq!(std::fs::read(step(count + 1)).unwrap(), mine, "a PNG rayscope did not write was removed");
    assert!(
        rayscope::image::is_rayscope_png(&step(0)) && !rayscope::image::is_rayscope_png(&step(count + 1))
    );
    // The scene being read is never removed, even as a PNG-named stale step.
    let scene = step(count);
    std::fs::copy(scene_path("shadows"), &scene).unwrap();
    let o = bin()
        .args(["diagram", scene.to_str().unwrap(), "--pixel", "10,10", "--all-steps", "-o"])
        .arg(dir.join("e.png"))
        .output()
        .unwrap();
    assert_clean(&o, "scene named like a step");
    assert!(scene.is_file(), "{}", text(&o));
    // The GIF of an earlier run with --gif is kept, with a note that it is not of this set.
    let gif = dir.join("d.gif");
    assert_clean(&all_steps(&out, true), "a set with its GIF");
    let animation = std::fs::read(&gif).unwrap();
    let o = all_steps(&out, false);
    assert_clean(&o, "a set without");
    assert!(text(&o).contains("d.gif is from an earlier run and does not show these steps"), "{}", text(&o));
    assert_eq!(std::fs::read(&gif).unwrap(), animation);
    // A file of another kind under that name is none of its business.
    std::fs::write(&gif, b"my notes").unwrap();
    let o = all_steps(&out, false);
    assert!(!text(&o).contains("is from an earlier run"), "{}", text(&o));
}

#[cfg(unix)]
#[test]
fn a_read_only_output_is_not_replaced_and_a_replaced_one_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = temp_dir("modes");
    let out = dir.join("r.png");
    let render = || run(&["render", &shadows(), "--width", "24", "-o", out.to_str().unwrap()]);
    assert_clean(&render(), "first render");
    let before = std::fs::read(&out).unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o444)).unwrap();
    let o = render();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("read-only") && text(&o).contains("r.png"), "{}", text(&o));
    assert_eq!(std::fs::read(&out).unwrap(), before);
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
    assert_clean(&render(), "private render");
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600, "the replaced file is {mode:o}");
    assert!(temp_files(&dir).is_empty());
}

#[test]
fn an_output_name_as_long_as_the_file_system_allows_is_written() {
    let dir = temp_dir("long-name");
    let out = dir.join(format!("{}.png", "é".repeat(125))); // 254 bytes
    let o = run(&["render", &shadows(), "--width", "24", "-o", out.to_str().unwrap()]);
    assert_clean(&o, "long name");
    assert!(out.is_file(), "{}", text(&o));
    assert!(temp_files(&dir).is_empty());
}

#[test]
fn a_png_written_under_another_extension_is_pointed_out() {
    let dir = temp_dir("extension");
    let note = "does not end in .png";
    let o = run(&["render", &shadows(), "--width", "16", "-o", dir.join("r.txt").to_str().unwrap()]);
    assert_clean(&o, "r.txt");
    assert!(text(&o).contains(note), "{}", text(&o));
    for name in ["r.png", "R.PNG"] {
        let o = run(&["render", &shadows(), "--width", "16", "-o", dir.join(name).to_str().unwrap()]);
        assert!(!text(&o).contains(note), "{name}: {}", text(&o));
    }
    let o = run(&["render", &shadows(), "--width", "16", "-o", "/dev/null"]);
    assert!(!text(&o).contains(note), "/dev/null: {}", text(&o));
}

#[cfg(feature = "cli")]
#[test]
fn tables_and_charts_do_not_replace_notes_under_their_names() {
    let dir = temp_dir("notes-as-tables");
    let stability = |out: &Path| {
        run(&[
            "study",
            &shadows(),
            "--stability",
            "--width",
            "32",
            "--height",
            "24",
            "-o",
            out.to_str().unwrap(),
        ])
    };
    // A study's own files are replaced by the next run's.
    let out = dir.join("stability");
    for _ in 0..2 {
        let o = stability(&out);
        assert!(o.status.success(), "{}", text(&o));
    }
    // A note under one of their names is kept, and the run refuses before any work.
    for name in ["stability.csv", "stability.json", "stability.svg"] {
        let note = out.join(name);
        let before = std::fs::read(&note).unwrap();
        std::fs::write(&note, b"my data, all of it\n").unwrap();
        let o = stability(&out);
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(
            text(&o).contains("refusing to replace it: it holds text that begins \"my data, all of it\""),
            "{}",
            text(&o)
        );
        assert!(!text(&o).contains("at scale"), "the sweep ran before the refusal: {}", text(&o));
        assert_eq!(std::fs::read(&note).unwrap(), b"my data, all of it\n");
        std::fs::write(&note, before).unwrap();
    }
    let study_out = dir.join("study");
    std::fs::create_dir_all(&study_out).unwrap();
    std::fs::write(study_out.join("study.json"), b"{\"mine\": true}").unwrap();
    let o = bin()
        .args(["study", &shadows(), "--vary", "sampler=random", "--spp", "1"])
        .args(["--width", "8", "--height", "6", "--runs", "1", "-o"])
        .arg(&study_out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("it holds JSON whose first key is \"mine\""), "{}", text(&o));
    assert!(!text(&o).contains("reference: rendering"), "rendered first: {}", text(&o));
    assert_eq!(std::fs::read(study_out.join("study.json")).unwrap(), b"{\"mine\": true}");
    // A bench chart named .svg does not replace a note either.
    std::fs::write(dir.join("t.svg"), b"text").unwrap();
    let o = bin()
        .args(["bench", &shadows(), "--accel", "bvh", "--clouds", "10", "--runs", "1"])
        .args(["--width", "8", "--height", "8", "--chart"])
        .arg(dir.join("t.svg"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("it holds text that begins \"text\", and this output is an SVG image"),
        "{}",
        text(&o)
    );
    assert_eq!(std::fs::read(dir.join("t.svg")).unwrap(), b"text");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_image_rayscope_did_not_write_is_never_replaced_and_one_it_wrote_is() {
    let dir = temp_dir("foreign-images");
    // A PNG of the user's own: the shipped environment map, which no rayscope wrote.
    let photo = dir.join("photo.png");
    std::fs::copy(scene_path("environment").with_extension("png"), &photo).unwrap();
    let before = std::fs::read(&photo).unwrap();
    let p = photo.to_str().unwrap();
    for args in [
        vec!["render", &shadows(), "--width", "16", "-o", p],
        vec!["render", &shadows(), "--width", "16", "--heatmap", "tests", "-o", p],
        vec!["diagram", &shadows(), "--pixel", "1,1", "-o", p],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("a PNG image without rayscope's mark"), "{}", text(&o));
        assert_eq!(std::fs::read(&photo).unwrap(), before, "{args:?}");
    }
    // A slide of an export, and a GIF beside the steps.
    let deck = dir.join("deck");
    std::fs::create_dir_all(&deck).unwrap();
    std::fs::copy(&photo, deck.join("step-01.png")).unwrap();
    let o = run(&["lesson", "01", "--export", deck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    // Refused before any slide is drawn: no progress was printed.
    assert!(
        text(&o)
            .contains("step-01.png: refusing to replace it: it holds a PNG image without rayscope's mark"),
        "{}",
        text(&o)
    );
    assert!(!text(&o).contains("slide 1 of"), "{}", text(&o));
    assert_eq!(std::fs::read(deck.join("step-01.png")).unwrap(), before);
    // A step of --all-steps likewise, before any step is drawn.
    let step_dir = dir.join("named-steps");
    std::fs::create_dir_all(&step_dir).unwrap();
    std::fs::copy(&photo, step_dir.join("d-002.png")).unwrap();
    let o = all_steps(&step_dir.join("d.png"), false);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("d-002.png: refusing to replace it"), "{}", text(&o));
    assert!(!step_dir.join("d-000.png").exists(), "a step was written before the refusal");
    let steps = dir.join("steps");
    std::fs::create_dir_all(&steps).unwrap();
    std::fs::write(steps.join("d.gif"), b"GIF89a\x01\x00\x01\x00\x00\x00\x00;").unwrap();
    let o = all_steps(&steps.join("d.png"), true);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("a GIF without rayscope's mark"), "{}", text(&o));
    // What rayscope wrote carries its mark, and is replaced by the next run.
    let own = dir.join("own.png");
    for width in ["16", "24"] {
        let o = run(&["render", &shadows(), "--width", width, "-o", own.to_str().unwrap()]);
        assert!(o.status.success(), "{}", text(&o));
    }
    assert_eq!(image_size(&own).0, 24);
    std::fs::remove_file(steps.join("d.gif")).unwrap();
    for _ in 0..2 {
        let o = all_steps(&steps.join("d.png"), true);
        assert!(o.status.success(), "{}", text(&o));
    }
}

#[test]
fn a_trace_under_an_image_name_or_the_other_formats_name_is_pointed_out() {
    let dir = temp_dir("trace-names");
    let cases = [
        ("t.png", true, true),
        ("t.json", false, true),
        ("t.txt", true, true),
        ("u.json", true, false),
        ("u.txt", false, false),
    ];
    for (name, json, noted) in cases {
        let out = dir.join(name);
        let format: &[&str] = if json { &["--format", "json"] } else { &[] };
        let o = bin()
            .args(["trace", &shadows(), "--pixel", "1,1", "-o", out.to_str().unwrap()])
            .args(format)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(
            text(&o).contains("whatever its name suggests"),
            noted,
            "{name} json={json}: {}",
            text(&o)
        );
    }
}

#[test]
fn a_folder_under_a_later_name_of_a_set_and_a_device_as_its_pattern_are_refused_before_any_work() {
    let dir = temp_dir("set-folders");
    // A folder where step 3 of --all-steps would go: named before any step is drawn.
    std::fs::create_dir_all(dir.join("d-003.png")).unwrap();
    let o = all_steps(&dir.join("d.png"), false);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("d-003.png: it is a folder"), "{}", text(&o));
    assert!(!dir.join("d-000.png").exists(), "a step was written before the refusal");
    // The same for a slide of an export, and for the deck's index.html.
    let deck = dir.join("deck");
    std::fs::create_dir_all(deck.join("step-02.png")).unwrap();
    let o = run(&["lesson", "01", "--export", deck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("step-02.png: it is a folder"), "{}", text(&o));
    assert!(!text(&o).contains("slide 1 of") && !deck.join("step-01.png").exists(), "{}", text(&o));
    let deck = dir.join("deck2");
    std::fs::create_dir_all(deck.join("index.html")).unwrap();
    let o = run(&["lesson", "01", "--export", deck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("a folder named index.html"), "{}", text(&o));
    // A device can take one image, not a set named after it.
    let o = all_steps(Path::new("/dev/null"), false);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("/dev/null is not a file but a device or pipe"), "{}", text(&o));
    assert!(!Path::new("/dev/null-000.png").exists());
}

#[test]
fn a_set_of_more_than_a_thousand_steps_is_named_to_sort_in_step_order() {
    // Glass between two mirrors at depth 10: pixel (8, 8) has more than 1,000 steps.
    let dir = temp_dir("many-steps");
    let scene = mirrored_glass(&dir, 10);
    let out = dir.join("s");
    let o = bin()
        .args(["diagram", scene.to_str().unwrap(), "--pixel", "8,8", "--size", "64x64", "--all-steps", "-o"])
        .arg(out.join("d.png"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let count = names.len();
    assert!(count > 1000, "{count} steps");
    let expected: Vec<String> = (0..count).map(|i| format!("d-{i:04}.png")).collect();
    assert_eq!(names, expected, "sorted by name is sorted by step");
    assert!(
        text(&o).contains(&format!("wrote {count} steps to")) && text(&o).contains("d-NNNN.png"),
        "{}",
        text(&o)
    );
}
