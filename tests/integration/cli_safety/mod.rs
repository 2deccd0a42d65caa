//! The binary under hostile conditions: closed and full standard output, failed writes,
//! outputs that name an input, `-o -`, and arguments out of range. Nothing the user made is
//! lost and nothing panics.

use super::common::scene_path;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

mod memory;
mod outputs;
mod refusals;
mod streams;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rayscope"))
}

pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

/// The first line `command` writes to standard error, waiting a minute at most (a run that
/// should warn before hours of work would otherwise hang the test); the run is then stopped.
pub fn first_stderr_line(command: &mut Command) -> String {
    let mut child = command.stdout(Stdio::null()).stderr(Stdio::piped()).spawn().expect("the binary runs");
    let stderr = child.stderr.take().unwrap();
    let (send, line) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut first = String::new();
        let _ = std::io::BufRead::read_line(&mut std::io::BufReader::new(stderr), &mut first);
        let _ = send.send(first);
    });
    let first = line.recv_timeout(std::time::Duration::from_secs(60));
    child.kill().unwrap();
    child.wait().unwrap();
    first.expect("nothing on standard error within a minute")
}

pub fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-safety-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn shadows() -> String {
    scene_path("shadows").to_str().unwrap().to_owned()
}

/// `diagram shadows.json --pixel 10,10 --all-steps [--gif] -o OUT`.
pub fn all_steps(out: &Path, gif: bool) -> Output {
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
pub fn deep_scene(dir: &Path) -> PathBuf {
    mirrored_glass(dir, 64)
}

/// `deep.json` in `dir`: glass between two mirrors at `max_depth` without a cutoff (at depth
/// 10 the centre pixel (8, 8) has 1,152 events).
pub fn mirrored_glass(dir: &Path, max_depth: u32) -> PathBuf {
    let scene = dir.join("deep.json");
    std::fs::write(
        &scene,
        r#"{ "camera": { "position": [0, 0, 0], "look_at": [0, 0, -1], "width": 16, "height": 16 },
             "settings": { "max_depth": MAX_DEPTH, "cutoff": 0 },
             "lights": [ { "position": [0, 3, 0] } ],
             "objects": [
               { "type": "plane", "point": [0, 0, -4], "normal": [0, 0, 1], "material": { "reflective": 1 } },
               { "type": "plane", "point": [0, 0, 4], "normal": [0, 0, -1], "material": { "reflective": 1 } },
               { "type": "sphere", "center": [0, 0, -2], "radius": 1, "material": { "transparency": 1, "reflective": 1, "ior": 1.5 } }
             ] }"#
            .replace("MAX_DEPTH", &max_depth.to_string()),
    )
    .unwrap();
    scene
}

/// No panic message, no abort, and an exit code a shell script can read (0 or 1).
pub fn assert_clean(o: &Output, what: &str) {
    let t = text(o);
    assert!(!t.contains("panicked") && !t.contains("memory allocation"), "{what}: {t}");
    assert!(matches!(o.status.code(), Some(0 | 1)), "{what}: exit {:?}: {t}", o.status.code());
}

pub fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

/// A pseudo-terminal: the binary's standard output is then a terminal, as in a shell.
#[cfg(unix)]
pub fn terminal() -> (std::fs::File, std::fs::File) {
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

/// The width and height a PNG's header gives.
pub fn image_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}
