//! Scenes too large for the memory at hand: the run ends with an error that names the file
//! and what did not fit, never with an abort.

use super::*;

/// A scene of two meshes, each a 200×200 grid of quads (80,000 triangles).
fn two_grids(dir: &Path) -> PathBuf {
    let n = 200;
    let mut obj = String::new();
    for j in 0..=n {
        for i in 0..=n {
            obj.push_str(&format!(
                "v {} {} {}\n",
                f64::from(i) / f64::from(n),
                f64::from((i * 7 + j * 13) % 17) / 1700.0,
                f64::from(j) / f64::from(n)
            ));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i + 1;
            obj.push_str(&format!("f {a} {} {} {}\n", a + 1, a + n + 2, a + n + 1));
        }
    }
    std::fs::write(dir.join("grid.obj"), obj).unwrap();
    let scene = dir.join("grids.json");
    std::fs::write(
        &scene,
        r#"{ "camera": { "position": [0.5, 2, 3], "look_at": [0.5, 0, 0.5], "fov": 40, "width": 32, "height": 24 },
  "lights": [ { "position": [2, 5, 3] } ],
  "materials": { "m": { "color": [0.8, 0.8, 0.8] } },
  "objects": [
    { "type": "mesh", "file": "grid.obj", "material": "m" },
    { "type": "mesh", "file": "grid.obj", "translate": [0, 0.5, 0], "material": "m" } ] }"#,
    )
    .unwrap();
    scene
}

/// Under address-space limits from too little to start up to enough, `check`, `render`
/// (with its own structure and with `--accel grid`) and `trace` each either succeed or
/// fail with exit 1 and a message that says memory ran out; never an abort; and with
/// `--accel` only that structure is built. Without the
/// fallible builds the mesh's objects, the hierarchy's lists and the OBJ reader's arrays
/// abort here (`memory allocation of N bytes failed`, exit 134).
#[test]
fn a_scene_too_large_for_memory_is_an_error_not_an_abort() {
    if Command::new("prlimit").arg("--version").output().is_err() {
        return; // no prlimit on this machine
    }
    let dir = temp_dir("memory");
    let scene = two_grids(&dir);
    let scene = scene.to_str().unwrap();
    let png = dir.join("out.png");
    let png = png.to_str().unwrap();
    assert!(
        run(&["check", scene]).status.success(),
        "the scene itself is valid: {}",
        text(&run(&["check", scene]))
    );
    let runs: [&[&str]; 4] = [
        &["check", scene],
        &["render", scene, "-o", png],
        &["render", scene, "--accel", "grid", "-o", png],
        &["trace", scene, "--pixel", "16,12", "--format", "json", "-o", "/dev/null"],
    ];
    let (mut refused, mut passed) = (0, 0);
    for megabytes in (30..=160).step_by(10) {
        for args in runs {
            let o = Command::new("prlimit")
                .arg(format!("--as={}", megabytes * 1_000_000))
                .arg("--")
                .arg(env!("CARGO_BIN_EXE_rayscope"))
                .args(args)
                .output()
                .unwrap();
            let what = format!("{} under {megabytes} MB", args.join(" "));
            let t = text(&o);
            if t.contains("error while loading shared libraries") {
                continue; // too little for the system to start the program at all
            }
            assert_clean(&o, &what);
            if o.status.success() {
                passed += 1;
                continue;
            }
            assert!(t.contains("not enough memory") || t.contains("cannot allocate"), "{what}: {t}");
            assert!(!t.contains("panicked") && !t.contains("memory allocation of"), "{what}: {t}");
            // Only the structure asked for is built: `--accel grid` never fails on the
            // `wide` hierarchy the scene would have chosen itself.
            if args.contains(&"--accel") {
                assert!(!t.contains("`wide`"), "{what}: {t}");
            }
            // The message names the scene or the mesh it comes from.
            assert!(t.contains("grids.json") || t.contains("grid.obj") || t.contains("image"), "{what}: {t}");
            refused += 1;
        }
    }
    assert!(refused >= 4, "no limit was too small: the test limits need lowering ({passed} passed)");
    assert!(passed >= 4, "no limit was large enough: the test limits need raising ({refused} refused)");
    let _ = std::fs::remove_dir_all(&dir);
}
