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

/// Whether `prlimit` is here to set an address-space limit (the tests below need it).
fn have_prlimit() -> bool {
    Command::new("prlimit").arg("--version").output().is_ok()
}

/// rayscope run with `args` under an address-space limit of `megabytes`; `None` where the
/// limit is too small for the system to start the program at all. Either way, never an
/// abort or a panic.
fn under_limit(megabytes: u64, args: &[&str]) -> Option<std::process::Output> {
    let o = Command::new("prlimit")
        .arg(format!("--as={}", megabytes * 1_000_000))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_rayscope"))
        .args(args)
        .output()
        .unwrap();
    if text(&o).contains("error while loading shared libraries") {
        return None;
    }
    assert_clean(&o, &format!("{} under {megabytes} MB", args.join(" ")));
    Some(o)
}

/// Under address-space limits from too little to start up to enough, `check`, `render`
/// (with its own structure and with `--accel grid`) and `trace` each either succeed or
/// fail with exit 1 and a message that says memory ran out; never an abort; and with
/// `--accel` only that structure is built. Without the
/// fallible builds the mesh's objects, the hierarchy's lists and the OBJ reader's arrays
/// abort here (`memory allocation of N bytes failed`, exit 134).
#[test]
fn a_scene_too_large_for_memory_is_an_error_not_an_abort() {
    if !have_prlimit() {
        return;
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
            let Some(o) = under_limit(megabytes, args) else { continue };
            let what = format!("{} under {megabytes} MB", args.join(" "));
            let t = text(&o);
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

/// A Radiance HDR map of 2048×1024 texels (flat RGBE scanlines) beside a scene that uses it:
/// 8 MB of file, 50 MB of texels once read.
fn sky_map(dir: &Path) -> PathBuf {
    let (w, h) = (2048, 1024);
    let mut hdr = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {h} +X {w}\n").into_bytes();
    for y in 0..h {
        for x in 0..w {
            hdr.extend_from_slice(&[(x % 200) as u8 + 20, (y % 200) as u8 + 20, 90, 128]);
        }
    }
    std::fs::write(dir.join("sky.hdr"), hdr).unwrap();
    let scene = dir.join("sky.json");
    std::fs::write(
        &scene,
        r#"{ "camera": { "position": [0, 1, 4], "look_at": [0, 1, 0], "fov": 50, "width": 32, "height": 24 },
  "environment": { "image": "sky.hdr" },
  "lights": [ { "position": [2, 5, 3] } ],
  "materials": { "m": { "color": [0.9, 0.9, 0.9], "reflective": 0.9, "diffuse": 0.1 } },
  "objects": [ { "type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "m" } ] }"#,
    )
    .unwrap();
    scene
}

/// An environment map too large for the memory at hand is an error at `environment.image`
/// that names the file, never an abort: the HDR and EXR decoders allocate out of reach, so
/// room for them is tried first. (Without that, `check` aborted between about 60 and
/// 110 MB here: `memory allocation of 25165824 bytes failed`.)
#[test]
fn an_environment_map_too_large_for_memory_is_an_error_not_an_abort() {
    if !have_prlimit() {
        return;
    }
    let dir = temp_dir("memory-map");
    let scene = sky_map(&dir);
    let scene = scene.to_str().unwrap();
    assert!(
        run(&["check", scene]).status.success(),
        "the scene itself is valid: {}",
        text(&run(&["check", scene]))
    );
    let (mut refused, mut passed) = (0, 0);
    for megabytes in (30..=200).step_by(10) {
        let Some(o) = under_limit(megabytes, &["check", scene]) else { continue };
        let t = text(&o);
        let what = format!("check under {megabytes} MB");
        if o.status.success() {
            passed += 1;
        } else {
            assert!(t.contains("environment.image: cannot read Radiance HDR"), "{what}: {t}");
            assert!(t.contains("sky.hdr") && t.contains("not enough memory"), "{what}: {t}");
            refused += 1;
        }
    }
    assert!(refused >= 2 && passed >= 2, "{refused} refused, {passed} passed: the limits need moving");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `diagram --all-steps --gif` under limits from too little to enough: the GIF's quantiser
/// and compressor allocate out of reach (the compressor panicked with `OOM`), so room for
/// each frame is tried first; a frame that does not fit is an error naming the GIF.
#[test]
fn a_gif_too_large_for_memory_is_an_error_not_a_panic() {
    if !have_prlimit() {
        return;
    }
    let dir = temp_dir("memory-gif");
    let gif = dir.join("steps.gif");
    let (scene, gif_path) = (shadows(), gif.to_str().unwrap().to_owned());
    let args = ["diagram", &scene, "--pixel", "10,10", "--all-steps", "--gif", "-o", &gif_path];
    let (mut refused, mut passed) = (0, 0);
    for megabytes in (40..=100).step_by(10) {
        let Some(o) = under_limit(megabytes, &args) else { continue };
        let t = text(&o);
        let what = format!("diagram --all-steps --gif under {megabytes} MB");
        if o.status.success() {
            passed += 1;
        } else {
            assert!(t.contains("not enough memory") || t.contains("cannot allocate"), "{what}: {t}");
            refused += 1;
        }
        assert!(temp_files(&dir).is_empty(), "{what}: temporary files left: {:?}", temp_files(&dir));
    }
    assert!(refused >= 1 && passed >= 1, "{refused} refused, {passed} passed: the limits need moving");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scene file of `n` small spheres written on one line each; with `bad`, the last one's
/// radius is text.
fn many_spheres(dir: &Path, n: usize, bad: bool) -> PathBuf {
    let mut objects = Vec::with_capacity(n);
    for i in 0..n {
        let radius = if bad && i + 1 == n { "\"x\"".to_owned() } else { "0.1".to_owned() };
        objects.push(format!(
            r#"{{"type":"sphere","center":[{},{},{}],"radius":{radius},"material":"m"}}"#,
            i % 100,
            (i / 100) % 100,
            i / 10_000
        ));
    }
    let scene = dir.join(if bad { "bad-spheres.json" } else { "spheres.json" });
    std::fs::write(
        &scene,
        format!(
            r#"{{ "camera": {{ "position": [50, 50, -80], "look_at": [50, 50, 0], "fov": 60, "width": 16, "height": 12 }},
  "lights": [ {{ "position": [50, 200, -50] }} ],
  "materials": {{ "m": {{ "color": [0.8, 0.8, 0.8] }} }},
  "objects": [
{}
] }}"#,
            objects.join(",\n")
        ),
    )
    .unwrap();
    scene
}

/// The scene file itself too large to read in the memory at hand: `check` of 60,000 spheres
/// (a 4 MB file; serde reads each object into several hundred bytes, and its `Vec` grows
/// without a way to fail) either succeeds or says that the list did not fit; and when the
/// file has an error, the first error is always listed, with a note when there was no
/// memory to look for the others. Without the fallible list and the room check before the
/// part-by-part pass, both files abort here.
#[test]
fn a_scene_file_too_large_to_read_is_an_error_not_an_abort() {
    if !have_prlimit() {
        return;
    }
    let dir = temp_dir("memory-json");
    let good = many_spheres(&dir, 60_000, false);
    let bad = many_spheres(&dir, 60_000, true);
    let (good, bad) = (good.to_str().unwrap(), bad.to_str().unwrap());
    assert!(run(&["check", good]).status.success(), "{}", text(&run(&["check", good])));
    let (mut refused, mut passed, mut first_only, mut all_checked) = (0, 0, 0, 0);
    for megabytes in (40..=400).step_by(20) {
        if let Some(o) = under_limit(megabytes, &["check", good]) {
            let t = text(&o);
            if o.status.success() {
                passed += 1;
            } else {
                assert!(t.contains("not enough memory"), "check of the valid file under {megabytes} MB: {t}");
                assert!(t.contains("spheres.json"), "the message names the file: {t}");
                refused += 1;
            }
        }
        if let Some(o) = under_limit(megabytes, &["check", bad]) {
            let t = text(&o);
            assert!(!o.status.success(), "the file with an error never passes: {t}");
            if t.contains("cannot read the list") {
                continue;
            }
            assert!(
                t.contains("objects[59999].radius: invalid type: string \"x\", expected a number"),
                "under {megabytes} MB the first error is listed: {t}"
            );
            if t.contains("only the first problem was looked for") {
                first_only += 1;
            } else {
                all_checked += 1;
            }
        }
    }
    assert!(refused >= 2 && passed >= 2, "the limits need moving: {refused} refused, {passed} passed");
    assert!(
        first_only >= 1 && all_checked >= 1,
        "the limits need moving: {first_only} with the note, {all_checked} without"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `trace --format json` of a pixel that records the most rays (10,000, in four glass
/// spheres at depth 64 with no cutoff: 35 MB of JSON) fits in 120 MB: the document is
/// written a ray and an event at a time. Built whole as one JSON value first, it took
/// 196 MB and aborted under limits up to 400 MB.
#[test]
fn a_long_json_trace_is_written_in_little_memory() {
    if !have_prlimit() {
        return;
    }
    let dir = temp_dir("memory-trace");
    let scene = dir.join("deep.json");
    std::fs::write(
        &scene,
        r#"{ "camera": { "position": [0, 4, 9], "look_at": [0, 0.6, 0], "fov": 40, "width": 64, "height": 36 },
  "lights": [ { "position": [-5, 7, 3] }, { "position": [5, 7, 3] } ],
  "materials": {
    "ground": { "color": [0.9, 0.9, 0.9], "ambient": 0.15, "diffuse": 0.85 },
    "glass": { "color": [0.95, 0.95, 0.95], "diffuse": 0.8, "specular": 0.4, "shininess": 50,
               "reflective": 1, "transparency": 1, "ior": 1.5 } },
  "objects": [
    { "type": "plane", "normal": [0, 1, 0], "material": "ground" },
    { "type": "sphere", "center": [-1.6, 1, 0], "radius": 1, "material": "glass" },
    { "type": "sphere", "center": [0.6, 0.7, -1.2], "radius": 0.7, "material": "glass" },
    { "type": "sphere", "center": [1.8, 0.45, 1.0], "radius": 0.45, "material": "glass" } ],
  "settings": { "max_depth": 64, "cutoff": 0, "ray_budget": 100000000 } }"#,
    )
    .unwrap();
    let out = dir.join("trace.json");
    let (scene, json) = (scene.to_str().unwrap(), out.to_str().unwrap());
    let args = ["trace", scene, "--pixel", "36,15", "--format", "json", "-o", json];
    let o = under_limit(120, &args).expect("120 MB is enough to start");
    assert!(o.status.success(), "{}", text(&o));
    let written: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(written["truncated"], true, "the pixel records the most rays it may");
    assert_eq!(written["rays"].as_array().map(Vec::len), Some(10_000));
    let _ = std::fs::remove_dir_all(&dir);
}
