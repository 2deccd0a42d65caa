//! The `rayscope` binary as a user runs it.

use super::common::{scene_path, shipped_names};
use std::process::{Command, Output};

fn rayscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rayscope")).args(args).output().expect("the binary runs")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Width and height of a PNG file, read from its header.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_shipped_scene_renders_to_a_png_of_the_asked_size() {
    let dir = temp_dir("render");
    for name in shipped_names() {
        let out = dir.join(format!("{name}.png"));
        let o = rayscope(&[
            "render",
            scene_path(&name).to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "40",
        ]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        assert_eq!(png_size(&out), (64, 40));
    }
}

#[test]
fn render_without_a_scene_uses_the_builtin_default() {
    let out = temp_dir("default").join("d.png");
    let o = rayscope(&["render", "-o", out.to_str().unwrap(), "--width", "32"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("rendered 'default' at 32x24"), "{}", text(&o));
}

#[test]
fn trace_json_has_the_documented_top_level_fields() {
    let scene = scene_path("mirror-glass");
    let o = rayscope(&["trace", scene.to_str().unwrap(), "--pixel", "320,240", "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["scene", "pixel", "color", "rays", "events", "ray_cap", "truncated"] {
        assert!(v.get(key).is_some(), "no `{key}`");
    }
    let ray = &v["rays"][0];
    for key in [
        "id",
        "parent",
        "kind",
        "depth",
        "origin",
        "direction",
        "hit",
        "weight",
        "local",
        "color",
        "stop",
        "fresnel",
    ] {
        assert!(ray.get(key).is_some(), "ray has no `{key}`");
    }
    assert_eq!(v["pixel"], serde_json::json!([320, 240]));
}

#[test]
fn trace_text_is_an_indented_tree() {
    let scene = scene_path("mirror-glass");
    let o = rayscope(&["trace", scene.to_str().unwrap(), "--pixel", "320,240"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with("pixel (320, 240) of 'mirror-glass'"), "{out}");
    assert!(out.contains("#0 primary  t="), "{out}");
    assert!(out.contains("├─ #1 shadow -> light 0"), "{out}");
    assert!(out.contains("fresnel: n1=1 n2=1.5"), "{out}");
    assert!(out.contains("refracted"), "{out}");
}

#[test]
fn bad_scenes_exit_non_zero_naming_the_file_line_and_path() {
    let dir = temp_dir("bad");
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\n  \"objects\": [\n    { \"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": -1 }\n  ]\n}\n",
    )
    .unwrap();
    for cmd in [&["check"][..], &["render"], &["trace", "--pixel", "1,1"]] {
        let mut args: Vec<&str> = vec![cmd[0], bad.to_str().unwrap()];
        args.extend_from_slice(&cmd[1..]);
        let o = rayscope(&args);
        assert!(!o.status.success(), "{cmd:?} accepted a bad scene");
        let t = text(&o);
        assert!(
            t.contains("bad.json: line 3, column 56: objects[0].radius: must be > 0, got -1"),
            "{cmd:?}: {t}"
        );
        assert!(!t.contains("panicked"), "{t}");
    }
}

#[test]
fn check_summarises_a_good_scene() {
    let o = rayscope(&["check", scene_path("shadows").to_str().unwrap()]);
    assert!(o.status.success());
    assert!(
        text(&o).contains("ok: 'shadows': 640x480 image, 2 lights, 4 objects (1 plane, 3 spheres)"),
        "{}",
        text(&o)
    );
}

#[test]
fn check_counts_the_materials_a_scene_made_without_names() {
    let dir = temp_dir("check-materials");
    let file = dir.join("inline.json");
    std::fs::write(
        &file,
        r#"{ "materials": { "red": { "color": [1, 0, 0] } },
             "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red" },
                          { "type": "sphere", "center": [2, 0, 0], "radius": 1, "material": { "reflective": 0.5 } },
                          { "type": "sphere", "center": [4, 0, 0], "radius": 1 } ] }"#,
    )
    .unwrap();
    let o = rayscope(&["check", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    // One named in the file, one inline, one default for the sphere that names none.
    assert!(
        text(&o).contains("3 materials (2 inline or the default) (1 reflective, 0 transparent)"),
        "{}",
        text(&o)
    );
}

#[test]
fn check_says_what_rayscope_decided_and_why() {
    let o = rayscope(&["check", scene_path("default").to_str().unwrap()]);
    let t = text(&o);
    assert!(t.contains("structure: none (auto: 5 bounded objects is under 12"), "{t}");
    assert!(t.contains("path:     Whitted (one sample per pixel"), "{t}");
    assert!(t.contains("methods:  robust"), "{t}");
    assert!(!t.contains("sampled:"), "a Whitted scene samples nothing: {t}");
    let o = rayscope(&["check", scene_path("rtiow-final").to_str().unwrap()]);
    let t = text(&o);
    assert!(t.contains("structure: wide (auto: 486 bounded objects"), "{t}");
    assert!(t.contains("sampled:  pixel position (anti-aliasing); lens point (depth of field"), "{t}");
    assert!(t.contains("glossy directions (63 rough reflective materials)"), "{t}");
    assert!(t.contains("samples:  uniform, 4 per pixel"), "{t}");
    // The buffers `wide` builds, with their sizes in bytes.
    for (topic, what) in [("camera rays:", "camera buffer ("), ("shadow rays:", "light buffer for 'sun' (")] {
        let line =
            t.lines().find(|l| l.trim_start().starts_with(topic)).unwrap_or_else(|| panic!("{topic} {t}"));
        assert!(line.contains(what) && line.contains(" cells, ") && line.ends_with(" kB)"), "{line}");
    }
    let o = rayscope(&["check", scene_path("soft-shadows").to_str().unwrap()]);
    assert!(text(&o).contains("points on area light 'panel' (soft shadows)"), "{}", text(&o));
    // One regular sample: the summary agrees with the warning that the lens does nothing.
    let dir = temp_dir("one-sample");
    let scene = |settings: &str| {
        let path = dir.join(format!("lens{}.json", settings.len()));
        std::fs::write(
            &path,
            format!(
                r#"{{"camera": {{"position": [0, 0, 5], "look_at": [0, 0, 0], "aperture": 0.5, "width": 8, "height": 6}},
                    "settings": {{{settings}}}, "lights": [{{"position": [5, 5, 5]}}],
                    "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1}}]}}"#
            ),
        )
        .unwrap();
        path
    };
    let o = rayscope(&["check", scene("").to_str().unwrap()]);
    let t = text(&o);
    assert!(t.contains("path:     sampled, 1 regular sample per pixel (a single regular sample"), "{t}");
    assert!(t.contains("no blur or soft shadow either") && !t.contains("expect noise"), "{t}");
    let o = rayscope(&["check", scene(r#""sampler": "random""#).to_str().unwrap()]);
    assert!(text(&o).contains("takes one sample of them: expect noise"), "{}", text(&o));
}

#[test]
fn adaptive_sampling_from_the_command_line() {
    let dir = temp_dir("adaptive");
    let heat = dir.join("samples.png");
    let shadows = scene_path("shadows");
    let args = ["render", shadows.to_str().unwrap(), "--width", "48", "--height", "36", "--spp", "64"];
    let o = rayscope(
        &[&args[..], &["--tolerance", "0.01", "--heatmap", "samples", "-o", heat.to_str().unwrap()]].concat(),
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("samples per pixel — mean") && text(&o).contains("max 64"), "{}", text(&o));
    let png = png_size(&heat);
    assert_eq!(png.1, 120, "the map, with room for its colour bar");
    let out = dir.join("a.png");
    let heat_max = text(&o).split("max ").nth(1).and_then(|t| t.split(' ').next()).map(str::to_owned);
    let o = rayscope(&[&args[..], &["--tolerance", "0.01", "-o", out.to_str().unwrap()]].concat());
    let t = text(&o);
    assert!(t.contains("adaptive sampling (tolerance 0.01, "), "{t}");
    // The range is what the pixels took (the heatmap's maximum), not the settings' bounds.
    let taken = t.split(" taken:").next().and_then(|t| t.rsplit(" to ").next()).map(str::to_owned);
    assert!(heat_max.is_some(), "the heatmap names its maximum");
    assert_eq!(taken, heat_max, "{t}");
    let o = rayscope(&[
        "trace",
        shadows.to_str().unwrap(),
        "--pixel",
        "0,0",
        "--spp",
        "64",
        "--tolerance",
        "0.01",
    ]);
    assert!(
        text(&o).contains("adaptive sampling: 16 of at most 64 samples (at least 16); stopped because"),
        "{}",
        text(&o)
    );
    // Errors name the argument and the reason.
    let o = rayscope(&[&args[..], &["--tolerance=-2", "-o", out.to_str().unwrap()]].concat());
    assert!(!o.status.success() && text(&o).contains("must be > 0"), "{}", text(&o));
    // Written apart from its flag, a negative value is still read as the flag's value.
    let o = rayscope(&[&args[..], &["--tolerance", "-2", "-o", out.to_str().unwrap()]].concat());
    assert!(!o.status.success() && text(&o).contains("must be > 0, got -2"), "{}", text(&o));
    let o = rayscope(
        &[&args[..], &["--sampler", "regular", "--tolerance", "0.01", "-o", out.to_str().unwrap()]].concat(),
    );
    let why = "the regular grid's batches would repeat the same points";
    assert!(!o.status.success() && text(&o).contains(why), "{}", text(&o));
    assert!(text(&o).contains("--sampler regular with --tolerance 0.01:"), "{}", text(&o));
    // A tolerance from the scene file is named with the file it is in.
    let scene = dir.join("tolerant.json");
    let json = std::fs::read_to_string(&shadows).unwrap().replacen(
        '{',
        "{ \"settings\": { \"tolerance\": 0.02, \"samples_per_pixel\": 16 },",
        1,
    );
    std::fs::write(&scene, json).unwrap();
    let o = rayscope(&[
        "render",
        scene.to_str().unwrap(),
        "--width",
        "16",
        "--sampler",
        "regular",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && text(&o).contains(why), "{}", text(&o));
    assert!(text(&o).contains("--sampler regular with settings.tolerance 0.02 in "), "{}", text(&o));
    assert!(text(&o).contains("tolerant.json"), "{}", text(&o));
}

#[test]
fn bad_arguments_are_explained() {
    let o = rayscope(&["trace", "--pixel", "10"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("expected X,Y"), "{}", text(&o));
    let o = rayscope(&["trace", "--pixel", "5,5,5"]);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("expected two numbers, X,Y (for example 320,240), got 3 in `5,5,5`"),
        "{}",
        text(&o)
    );
    let o = rayscope(&["diagram", "--pixel", "5,5", "--size", "64x64x64"]);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("expected two sizes, WxH (for example 1280x800), got `64x64x64`"),
        "{}",
        text(&o)
    );
    let o = rayscope(&["trace", "--pixel", "5000,1"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("pixel (5000, 1) is outside the 640x480 image"), "{}", text(&o));
    let o = rayscope(&["render", "no-such.json"]);
    assert!(text(&o).contains("cannot read scene file no-such.json"), "{}", text(&o));
    let o = rayscope(&["render", "--width", "0"]);
    assert!(!o.status.success() && text(&o).contains("between 1 and 16384"), "{}", text(&o));
}

#[test]
fn an_unwritable_output_is_an_error_not_a_panic() {
    let o = rayscope(&["render", "--width", "8", "-o", "/no/such/dir/out.png"]);
    assert!(!o.status.success());
    let t = text(&o);
    assert!(t.contains("cannot write /no/such/dir/out.png") && !t.contains("panicked"), "{t}");
}

#[test]
fn without_a_display_the_app_says_so_and_points_to_the_subcommands() {
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("the binary runs");
    assert!(!o.status.success());
    let t = text(&o);
    assert!(t.contains("no display found"), "{t}");
    assert!(
        t.contains("rayscope render") && t.contains("rayscope trace") && t.contains("rayscope diagram"),
        "{t}"
    );
    assert!(!t.contains("panicked"), "{t}");
    assert!(!t.contains("does not load"), "the built-in scene always loads: {t}");
}

#[test]
fn without_a_display_a_broken_scene_given_to_the_app_is_named_too() {
    let dir = temp_dir("app-broken");
    let scene = dir.join("typo.json");
    std::fs::write(&scene, "{\"camera\": {\"fov\": 40,}}").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .args(["app", scene.to_str().unwrap()])
        .output()
        .expect("the binary runs");
    assert!(!o.status.success());
    let t = text(&o);
    assert!(t.contains("no display found") && t.contains("The scene does not load either"), "{t}");
    assert!(t.contains("typo.json: line 1, column"), "the error names the file and place: {t}");
    // A good scene gets only the display message.
    let good = scene_path("lecture-2d");
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .args(["app", good.to_str().unwrap()])
        .output()
        .expect("the binary runs");
    assert!(!o.status.success() && !text(&o).contains("does not load"), "{}", text(&o));
}

#[test]
fn render_lists_several_scene_problems_as_check_does_in_the_files_order() {
    let dir = temp_dir("several");
    let scene = dir.join("two.json");
    std::fs::write(
        &scene,
        r#"{"camera": {"width": 0, "fov": 500}, "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}]}"#,
    )
    .unwrap();
    let out = dir.join("x.png");
    let o = rayscope(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let t = text(&o);
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(lines.len(), 4, "{t}");
    assert!(lines[..3].iter().all(|l| l.starts_with("error: ")), "{t}");
    // The order of the file: width (column 22) before fov (column 34).
    assert!(lines[0].contains("camera.width") && lines[1].contains("camera.fov"), "{t}");
    assert!(lines[2].contains("objects[0].radius"), "{t}");
    assert!(lines[3].ends_with("two.json: 3 problems found"), "{t}");
    assert!(!out.exists());
}

#[test]
fn a_sample_past_where_adaptive_sampling_stopped_says_why_there_are_fewer() {
    let scene =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons/scenes/soft-shadows-adaptive.json");
    let o = rayscope(&["trace", scene.to_str().unwrap(), "--pixel", "10,10", "--sample", "30"]);
    assert_eq!(o.status.code(), Some(1));
    let t = text(&o);
    assert!(t.contains("--sample 30: this pixel has samples 0 to "), "{t}");
    assert!(t.contains("adaptive sampling stopped it after") && t.contains("of up to 256"), "{t}");
}

#[test]
fn a_number_flag_names_what_is_wrong_with_its_value() {
    let cases: [(&[&str], &str); 7] = [
        (&["render", "--width", "-5"], "`-5` is negative: expected a whole number"),
        (&["render", "--width", "abc"], "`abc` is not a number"),
        (&["render", "--spp", "1.5"], "`1.5` has a fraction"),
        (&["render", "--width", "99999999999"], "is too large"),
        (&["trace", "--pixel", "-1,5"], "`-1` is negative"),
        (&["trace", "--pixel", "3,4", "--sample", "-2"], "`-2` is negative"),
        (&["diagram", "--pixel", "3,4", "--size", "800x-3"], "`-3` is negative"),
    ];
    for (args, expected) in cases {
        let o = rayscope(args);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {t}");
        assert!(t.contains(expected), "{args:?}: {t}");
        // Not Rust's parse wording, nor clap's advice to write `-- -5`.
        assert!(!t.contains("invalid digit") && !t.contains("use '--"), "{args:?}: {t}");
    }
}

#[test]
fn a_structure_list_with_an_empty_or_unknown_item_names_it() {
    let scene = scene_path("lecture-2d");
    let o = rayscope(&["bench", scene.to_str().unwrap(), "--accel", "bvh,", "--runs", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("item 2 of 2 is empty"), "{}", text(&o));
    let o = rayscope(&["bench", scene.to_str().unwrap(), "--accel", "bvh,bhv", "--runs", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("'bhv' is not a structure (one of: all, none, boxes, bvh"), "{}", text(&o));
}

#[test]
fn bench_without_a_scenes_folder_says_it_benchmarks_the_built_in_scene() {
    let dir = temp_dir("bench-no-scenes");
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args(["bench", "--width", "8", "--height", "8", "--runs", "1"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("note: no Whitted scenes (1 sample per pixel) in scenes/ here"), "{err}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("| default |"), "{}", text(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn diagram_all_steps_into_a_folder_writes_inside_it() {
    let dir = temp_dir("steps-folder");
    let scene = scene_path("lecture-2d");
    let existing = dir.join("existing");
    std::fs::create_dir_all(&existing).unwrap();
    let new_folder = format!("{}/", dir.join("new").display());
    for out in [existing.to_str().unwrap(), new_folder.as_str()] {
        let o = rayscope(&[
            "diagram",
            scene.to_str().unwrap(),
            "--pixel",
            "320,200",
            "--size",
            "160x100",
            "--all-steps",
            "-o",
            out,
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let inside = std::path::Path::new(out.trim_end_matches('/')).join("diagram-000.png");
        assert!(inside.is_file(), "{out}: {}", text(&o));
    }
    // Nothing landed beside the folders.
    let beside: Vec<_> =
        std::fs::read_dir(&dir).unwrap().filter_map(Result::ok).filter(|e| e.path().is_file()).collect();
    assert!(beside.is_empty(), "{beside:?}");
}

#[test]
fn diagram_all_steps_writes_one_png_per_step_and_a_gif() {
    let dir = temp_dir("steps");
    let out = dir.join("d.png");
    let scene = scene_path("lecture-2d");
    let o = rayscope(&[
        "diagram",
        scene.to_str().unwrap(),
        "--pixel",
        "320,200",
        "--all-steps",
        "--gif",
        "--size",
        "320x200",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let tree = rayscope::trace_pixel(&rayscope::Scene::from_json_file(&scene).unwrap(), 320, 200)
        .unwrap()
        .into_tree();
    let pngs = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().unwrap() == "png")
        .count();
    assert_eq!(pngs, tree.events.len() + 1);
    assert!(dir.join("d-000.png").exists() && dir.join(format!("d-{:03}.png", tree.events.len())).exists());
    let gif = std::fs::read(dir.join("d.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
}

#[test]
fn diagram_side_by_side_puts_the_render_left_of_the_diagram() {
    let dir = temp_dir("sbs");
    let out = dir.join("s.png");
    let o = rayscope(&[
        "diagram",
        scene_path("mirror-glass").to_str().unwrap(),
        "--pixel",
        "160,120",
        "--width",
        "320",
        "--side-by-side",
        "--size",
        "640x480",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // The 320x240 render scaled to the diagram's height of 480 is 640 wide.
    assert_eq!(png_size(&out), (640 + 640, 480));
}

#[test]
fn diagram_side_by_side_warns_before_a_very_long_render_as_render_does() {
    use std::io::BufRead;
    let dir = temp_dir("sbs-long");
    let file = dir.join("long.json");
    // 16384 x 1000 pixels at 1000 samples: 1.6e10 camera rays, hours on two cores.
    std::fs::write(
        &file,
        r#"{ "camera": { "width": 16384, "height": 1000 }, "settings": { "samples_per_pixel": 1000 },
             "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args(["diagram", file.to_str().unwrap(), "--pixel", "8192,500", "--side-by-side"])
        .args(["-o", dir.join("s.png").to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The first line of standard error, read while the render runs (it is never waited for).
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufReader::new(stderr).read_line(&mut line);
        let _ = tx.send(line);
    });
    let first = rx.recv_timeout(std::time::Duration::from_secs(120));
    let _ = child.kill();
    let _ = child.wait();
    let first = first.expect("nothing was said within two minutes of starting the render");
    assert!(
        first.starts_with("warning: 16384x1000 pixels at 1000 samples make 1.638e10 camera rays"),
        "{first}"
    );
}

#[test]
fn diagram_refuses_a_step_past_the_end_and_a_bad_size() {
    let scene = scene_path("lecture-2d");
    let o = rayscope(&[
        "diagram",
        scene.to_str().unwrap(),
        "--pixel",
        "320,200",
        "--step",
        "9999",
        "-o",
        std::env::temp_dir().join(format!("rayscope-cli-{}-step.png", std::process::id())).to_str().unwrap(),
    ]);
    assert!(!o.status.success() && text(&o).contains("step 9999 does not exist"), "{}", text(&o));
    let o = rayscope(&["diagram", scene.to_str().unwrap(), "--pixel", "320,200", "--size", "10x10"]);
    assert!(!o.status.success() && text(&o).contains("between 64 and 8192"), "{}", text(&o));
    let o = rayscope(&["diagram", scene.to_str().unwrap(), "--pixel", "320,200", "--gif"]);
    assert!(!o.status.success() && text(&o).contains("--all-steps"), "{}", text(&o));
}

#[test]
fn bench_accel_with_clouds_draws_a_chart() {
    let dir = std::env::temp_dir().join(format!("rayscope-chart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let chart = dir.join("chart.svg");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args([
            "bench",
            "--accel",
            "none,wide",
            "--width",
            "16",
            "--height",
            "9",
            "--runs",
            "1",
            "--clouds",
            "100",
        ])
        .arg("--chart")
        .arg(&chart)
        .arg(super::common::scene_path("shadows"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    for row in ["| 10 | none |", "| 10 | wide |", "| 100 | none |", "| 100 | wide |"] {
        assert!(out.contains(row), "no row {row}: {out}");
    }
    let svg = std::fs::read_to_string(&chart).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("ns per ray") && svg.contains("wide"),
        "{}",
        &svg[..200.min(svg.len())]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `bench --accel` away from the repository, with its default scenes not there: an error
/// with a hint, before any of the table is printed.
#[test]
fn bench_accel_without_its_scenes_fails_before_its_table() {
    let dir = temp_dir("bench-elsewhere");
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args(["bench", "--accel", "bvh", "--width", "16", "--height", "12", "--runs", "1"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(o.stdout.is_empty(), "no table heading: {}", String::from_utf8_lossy(&o.stdout));
    let t = text(&o);
    assert!(
        t.contains("scenes/rtiow-final.json") && t.contains("run it from the folder that holds scenes/"),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Threads the system refuses (a limit of one process for an unprivileged user): `render
/// --threads 2` says so once, in words, and exits 1. Needs root (to drop to `nobody`),
/// `setpriv` and `prlimit`; elsewhere there is nothing to check.
#[test]
fn refused_threads_are_named_once() {
    let root = Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.starts_with(b"0\n"));
    let tools = ["setpriv", "prlimit"].iter().all(|t| Command::new(t).arg("--version").output().is_ok());
    if !root || !tools {
        return;
    }
    let dir = temp_dir("threads");
    let scene = dir.join("scene.json");
    std::fs::copy(scene_path("default"), &scene).unwrap();
    let mut permissions = std::fs::metadata(&dir).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut permissions, 0o777);
    std::fs::set_permissions(&dir, permissions).unwrap();
    let out = dir.join("out.png");
    let o = Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups", "prlimit", "--nproc=1"])
        .arg(env!("CARGO_BIN_EXE_rayscope"))
        .args(["render", scene.to_str().unwrap(), "--threads", "2", "--width", "8", "--height", "6", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("cannot start 2 worker threads: resource temporarily unavailable"), "{t}");
    assert_eq!(t.matches("temporarily unavailable").count(), 1, "the cause once: {t}");
    assert!(!t.contains("os error"), "{t}");
    let _ = std::fs::remove_dir_all(&dir);
}
