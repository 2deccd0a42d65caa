//! Standard output and error closed, full, a terminal or `-`; links, pipes, interrupts, and
//! names with control characters: the run ends cleanly and says what happened.

use super::*;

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
