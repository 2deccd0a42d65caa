//! The binary under hostile conditions: closed and full standard output, failed writes,
//! outputs that name an input, `-o -`, and arguments out of range. Nothing the user made is
//! lost and nothing panics.

use super::common::scene_path;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rayscope"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-safety-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn shadows() -> String {
    scene_path("shadows").to_str().unwrap().to_owned()
}

/// `diagram shadows.json --pixel 10,10 --all-steps [--gif] -o OUT`.
fn all_steps(out: &Path, gif: bool) -> Output {
    let gif: &[&str] = if gif { &["--gif"] } else { &[] };
    bin()
        .args(["diagram", &shadows(), "--pixel", "10,10", "--all-steps"])
        .args(gif)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap()
}

/// `deep.json` in `dir`: glass between two mirrors at depth 64 without a cutoff, whose
/// centre pixel (8, 8) has a tree of thousands of steps.
fn deep_scene(dir: &Path) -> PathBuf {
    let scene = dir.join("deep.json");
    std::fs::write(
        &scene,
        r#"{ "camera": { "position": [0, 0, 0], "look_at": [0, 0, -1], "width": 16, "height": 16 },
             "settings": { "max_depth": 64, "cutoff": 0 },
             "lights": [ { "position": [0, 3, 0] } ],
             "objects": [
               { "type": "plane", "point": [0, 0, -4], "normal": [0, 0, 1], "material": { "reflective": 1 } },
               { "type": "plane", "point": [0, 0, 4], "normal": [0, 0, -1], "material": { "reflective": 1 } },
               { "type": "sphere", "center": [0, 0, -2], "radius": 1, "material": { "transparency": 1, "reflective": 1, "ior": 1.5 } }
             ] }"#,
    )
    .unwrap();
    scene
}

/// No panic message, no abort, and an exit code a shell script can read (0 or 1).
fn assert_clean(o: &Output, what: &str) {
    let t = text(o);
    assert!(!t.contains("panicked") && !t.contains("memory allocation"), "{what}: {t}");
    assert!(matches!(o.status.code(), Some(0 | 1)), "{what}: exit {:?}: {t}", o.status.code());
}

fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

#[test]
fn a_reader_that_closes_the_pipe_ends_the_run_quietly_with_success() {
    let mut child = bin()
        .args(["trace", &shadows(), "--pixel", "10,10", "--format", "json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then the pipe closes
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(o.stderr.is_empty(), "{}", text(&o));
}

#[test]
fn a_png_to_a_closed_pipe_ends_quietly_too() {
    let mut child = bin()
        .args(["render", &shadows(), "--width", "320", "-o", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 8];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(&first, b"\x89PNG\r\n\x1a\n");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(!text(&o).contains("error"), "{}", text(&o));
}

#[test]
fn a_full_standard_output_is_a_clean_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else { return };
    let o = bin().args(["check", &shadows()]).stdout(full).output().unwrap();
    assert_clean(&o, "check > /dev/full");
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("cannot write to standard output"), "{}", text(&o));
}

#[test]
fn a_full_standard_error_does_not_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else { return };
    let out = temp_dir("stderr").join("r.png");
    let o = bin()
        .args(["render", &shadows(), "--width", "16", "-o", out.to_str().unwrap()])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let o = bin().args(["check", "/nonexistent/scene.json"]).stderr(Stdio::null()).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
}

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
fn dash_means_standard_output() {
    let dir = temp_dir("dash");
    let o =
        bin().current_dir(&dir).args(["render", &shadows(), "--width", "32", "-o", "-"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(&o.stdout[..8], b"\x89PNG\r\n\x1a\n");
    let o =
        bin().current_dir(&dir).args(["diagram", &shadows(), "--pixel", "5,5", "-o", "-"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(&o.stdout[..8], b"\x89PNG\r\n\x1a\n");
    let o = bin()
        .current_dir(&dir)
        .args(["trace", &shadows(), "--pixel", "5,5", "--format", "json", "-o", "-"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(serde_json::from_slice::<serde_json::Value>(&o.stdout).is_ok());
    assert!(!dir.join("-").exists(), "a file named - was created");
    let o = bin()
        .current_dir(&dir)
        .args(["diagram", &shadows(), "--pixel", "5,5", "--all-steps", "-o", "-"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("--all-steps writes one file per step"), "{}", text(&o));
}

/// A pseudo-terminal: the binary's standard output is then a terminal, as in a shell.
#[cfg(unix)]
fn terminal() -> (std::fs::File, std::fs::File) {
    use std::os::fd::FromRawFd;
    let (mut leader, mut follower) = (0, 0);
    // SAFETY: openpty writes the two descriptors it opens; the names and modes may be null.
    let status = unsafe {
        libc::openpty(&mut leader, &mut follower, std::ptr::null_mut(), std::ptr::null(), std::ptr::null())
    };
    assert_eq!(status, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors were just opened, and each is owned by one File only.
    unsafe { (std::fs::File::from_raw_fd(leader), std::fs::File::from_raw_fd(follower)) }
}

#[cfg(unix)]
#[test]
fn an_image_is_not_written_to_a_terminal() {
    for args in [
        vec!["render", &shadows(), "--width", "16", "--height", "12", "-o", "-"],
        vec!["render", &shadows(), "--width", "16", "--height", "12", "--heatmap", "tests", "-o", "-"],
        vec!["diagram", &shadows(), "--pixel", "5,5", "-o", "-"],
    ] {
        let (leader, follower) = terminal();
        let o = bin().args(&args).stdout(follower).stderr(Stdio::piped()).output().unwrap();
        drop(leader);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("-o -: refusing to write a PNG image to the terminal; redirect it"), "{err}");
    }
    // A trace is text: it goes to the terminal as before.
    let (mut leader, follower) = terminal();
    let o = bin().args(["trace", &shadows(), "--pixel", "5,5"]).stdout(follower).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let mut shown = vec![0; 64];
    let n = leader.read(&mut shown).unwrap();
    assert!(String::from_utf8_lossy(&shown[..n]).starts_with("pixel (5, 5) of"), "{:?}", &shown[..n]);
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

#[cfg(unix)]
#[test]
fn a_link_is_refused_and_a_pipe_is_written_in_place() {
    let dir = temp_dir("special");
    let args = ["render", &shadows(), "--width", "16", "--height", "12", "-o"];
    // A symbolic link is neither replaced nor followed: what it points to may be anything.
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, b"mine").unwrap();
    for (name, to) in [("link.png", "notes.txt"), ("dangling.png", "made.png")] {
        let link = dir.join(name);
        std::os::unix::fs::symlink(to, &link).unwrap();
        let o = bin().args(args).arg(&link).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(text(&o).contains(&format!("it is a symbolic link (to {to})")), "{}", text(&o));
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
    }
    assert_eq!(std::fs::read(&notes).unwrap(), b"mine");
    assert!(!dir.join("made.png").exists());
    // A named pipe is written into (a reader gets the PNG), not replaced by a file; so is a
    // link to one (as /dev/stdout is).
    let fifo = dir.join("pipe.png");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success());
    let to_pipe = dir.join("to-pipe.png");
    std::os::unix::fs::symlink("pipe.png", &to_pipe).unwrap();
    for out in [&fifo, &to_pipe] {
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        let o = bin().args(args).arg(out).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let got = reader.join().unwrap();
        assert!(got.starts_with(b"\x89PNG"), "the reader got {} bytes", got.len());
    }
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "the pipe was replaced");
    // A folder is refused before any work, naming the flag.
    let o = bin().args(args).arg(&dir).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("it is a folder; give the name of a file"), "{}", text(&o));
    assert!(temp_files(&dir).is_empty(), "{:?}", temp_files(&dir));
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_removes_its_temporary_files() {
    // Every step of a deep tree is staged before any is put in place: thousands of files.
    let dir = temp_dir("interrupt");
    let scene = deep_scene(&dir);
    // The run makes the folder of its set (two levels), and removes it when interrupted.
    let steps = dir.join("new").join("steps");
    let mut child = bin()
        .args(["diagram", scene.to_str().unwrap(), "--pixel", "8,8", "--size", "64x64", "--all-steps"])
        .arg("-o")
        .arg(steps.join("d.png"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until temporary files exist, then interrupt as Ctrl-C would.
    let start = std::time::Instant::now();
    while !steps.is_dir() || temp_files(&steps).len() < 20 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
        assert!(start.elapsed().as_secs() < 120, "no temporary files appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(!dir.join("new").exists(), "the folders the run made are left: nothing was put in place");
    assert!(dir.join("deep.json").is_file());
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

#[cfg(unix)]
#[test]
fn a_scene_file_whose_name_holds_an_escape_sequence_is_shown_escaped() {
    let dir = temp_dir("escape-name");
    let scene = dir.join("evil\u{1b}[2J\u{202e}.json");
    std::fs::write(&scene, r#"{"camera":{"width":3,"height":3}}"#).unwrap();
    let broken = dir.join("bad\u{1b}[31m.json");
    std::fs::write(&broken, r#"{"camera":{"width":"x"}}"#).unwrap();
    for (args, code) in [
        (vec!["trace", scene.to_str().unwrap(), "--pixel", "0,0"], 0),
        (vec!["check", scene.to_str().unwrap()], 0),
        (vec!["check", broken.to_str().unwrap()], 1),
    ] {
        let o = run(&args);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {t}");
        assert!(!t.contains('\u{1b}') && !t.contains('\u{202e}'), "{args:?} printed it raw: {t:?}");
        assert!(t.contains("\\u{1b}["), "{args:?}: {t}");
    }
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

/// The width and height a PNG's header gives.
fn image_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

#[test]
fn output_paths_and_lesson_names_are_printed_with_control_characters_escaped() {
    let dir = temp_dir("escaped-names");
    // A folder that does not exist: the error names it.
    let missing = dir.join("no\u{1b}[2Jdir").join("x.png");
    let o = run(&["render", &shadows(), "--width", "16", "-o", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    // A file that is written: the note names it.
    let written = dir.join("a\u{1b}[31mb\u{202e}.png");
    let o2 = run(&["render", &shadows(), "--width", "16", "-o", written.to_str().unwrap()]);
    assert!(o2.status.success(), "{}", text(&o2));
    assert!(written.is_file());
    // A lesson that does not exist.
    let o3 = run(&["lesson", "nonexist\u{1b}[2J"]);
    assert_eq!(o3.status.code(), Some(1), "{}", text(&o3));
    for (o, raw) in [(&o, "no\u{1b}[2Jdir"), (&o2, "a\u{1b}[31mb"), (&o3, "nonexist\u{1b}")] {
        let t = text(o);
        assert!(!t.contains('\u{1b}') && !t.contains('\u{202e}'), "raw control characters: {t:?}");
        assert!(t.contains("\\u{1b}"), "{raw:?} not shown escaped: {t}");
    }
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
