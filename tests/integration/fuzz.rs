//! A fuzz test inside `cargo test`: every shipped scene, mutated many ways (types swapped,
//! numbers set to 0, −0, ±1e308 and other edges, huge arrays, deep nesting, truncation,
//! invalid UTF-8, keys deleted and duplicated, very long names), goes through what `check`,
//! `render`, `trace` and `diagram` do. None may panic, print a non-finite number or run
//! away; a scene that is refused must say where.
//!
//! The mutations come from a fixed seed, so a failure reproduces; each failing input is
//! written to `target/fuzz-failures/`. `RAYSCOPE_FUZZ_CASES` sets the number of cases
//! (`scripts/fuzz.sh` runs a long session in release mode); `RAYSCOPE_FUZZ_SEED` the seed.

use super::common::shipped_names;
use rayscope::diagram::{DiagramOptions, draw};
use rayscope::raytree::PixelTrace;
use rayscope::render::{render_with, trace_pixel};
use rayscope::tracer::NoObserver;
use rayscope::{RayTree, Scene, SceneError};
use serde_json::Value;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// SplitMix64: small, fast, and the same everywhere.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Edge values for numbers.
const NUMBERS: &[&str] = &[
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "5e-324",
    "-5e-324",
    "1e-300",
    "1e9",
    "1000000001",
    "-1",
    "-1e9",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "1e20",
    "0.1",
    "65",
    "16384",
    "16385",
    "3e7",
    "1.7976931348623157e308",
    "2.2250738585072014e-308",
];

fn number(rng: &mut Rng) -> &'static str {
    NUMBERS[rng.below(NUMBERS.len())]
}

/// Every JSON pointer into `value`.
fn pointers(value: &Value, at: String, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                let p = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                out.push(p.clone());
                pointers(v, p, out);
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                let p = format!("{at}/{i}");
                out.push(p.clone());
                pointers(v, p, out);
            }
        }
        _ => {}
    }
}

/// A structural mutation of the parsed scene.
fn mutate_value(rng: &mut Rng, mut doc: Value) -> String {
    let mut all = Vec::new();
    pointers(&doc, String::new(), &mut all);
    if all.is_empty() {
        return doc.to_string();
    }
    // Usually one change, so that many mutants are still valid and reach the tracer.
    for _ in 0..=(rng.below(4) / 3) {
        let pointer = rng.pick(&all).clone();
        let choice = rng.below(12);
        let (parent, key) = pointer.rsplit_once('/').unwrap_or(("", ""));
        if choice == 0 {
            // Delete the key or element.
            match doc.pointer_mut(parent) {
                Some(Value::Object(map)) => {
                    map.remove(&key.replace("~1", "/").replace("~0", "~"));
                }
                Some(Value::Array(items)) if !items.is_empty() => {
                    let i = key.parse::<usize>().unwrap_or(0).min(items.len() - 1);
                    items.remove(i);
                }
                _ => {}
            }
            continue;
        }
        if choice == 1 {
            // Duplicate an array element many times (a huge array).
            if let Some(Value::Array(items)) = doc.pointer_mut(parent)
                && let Some(first) = items.first().cloned()
            {
                let n = *rng.pick(&[2, 50, 2_000, 20_000]);
                items.extend(std::iter::repeat_n(first, n));
            }
            continue;
        }
        let Some(slot) = doc.pointer_mut(&pointer) else { continue };
        *slot = match choice {
            2..=5 => serde_json::from_str::<Value>(number(rng)).unwrap_or(Value::Null),
            6 => Value::String(["x", "", "sphere", "glass", "phong", "-"][rng.below(6)].to_owned()),
            7 => Value::String("n".repeat(*rng.pick(&[201, 5_000, 200_000]))),
            8 => [Value::Null, Value::Bool(true), Value::Array(vec![]), Value::Object(Default::default())]
                [rng.below(4)]
            .clone(),
            9 => {
                let n = rng.below(5);
                Value::Array(
                    (0..n)
                        .map(|_| serde_json::from_str::<Value>(number(rng)).unwrap_or(Value::Null))
                        .collect(),
                )
            }
            10 => {
                // Deep nesting.
                let depth = *rng.pick(&[10, 200, 5_000]);
                let text = format!("{}1{}", "[".repeat(depth), "]".repeat(depth));
                return replace_text(&doc, &pointer, &text);
            }
            _ => {
                let mut extra = serde_json::Map::new();
                extra.insert("unknown_field".into(), Value::from(1));
                Value::Object(extra)
            }
        };
    }
    doc.to_string()
}

/// The document with the value at `pointer` replaced by raw `text` (which may not parse).
fn replace_text(doc: &Value, pointer: &str, text: &str) -> String {
    let mut copy = doc.clone();
    if let Some(slot) = copy.pointer_mut(pointer) {
        *slot = Value::String("\u{1}MARK\u{1}".into());
    }
    copy.to_string().replace("\"\\u0001MARK\\u0001\"", text)
}

/// A textual mutation: truncation, invalid UTF-8, a flipped byte, a duplicated key, a BOM.
fn mutate_bytes(rng: &mut Rng, text: &str) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    match rng.below(6) {
        0 => bytes.truncate(rng.below(bytes.len())),
        1 => {
            let at = rng.below(bytes.len());
            bytes.splice(at..at, [0xff, 0xfe, 0xc3]);
        }
        2 => {
            let at = rng.below(bytes.len());
            bytes[at] = bytes[at].wrapping_add(1 + rng.below(254) as u8);
        }
        3 => {
            // Duplicate a key: `"k": v,` becomes `"k": v, "k": v,` for the first key found.
            let s = String::from_utf8_lossy(&bytes).into_owned();
            if let Some(start) = s.find("\"materials\": {") {
                let inner = start + "\"materials\": {".len();
                if let Some(end) = s[inner..].find("},") {
                    let entry = &s[inner..inner + end + 1];
                    return format!("{}{entry},{}", &s[..inner], &s[inner..]).into_bytes();
                }
            }
            return s.replacen("\"name\":", "\"name\": \"dup\", \"name\":", 1).into_bytes();
        }
        4 => {
            bytes.splice(0..0, [0xef, 0xbb, 0xbf]);
        }
        _ => bytes.extend_from_slice(b" trailing"),
    }
    bytes
}

/// Every number in a tree is finite.
pub fn tree_is_finite(tree: &RayTree) -> Result<(), String> {
    let ok = |v: glam::DVec3| v.is_finite();
    if !ok(tree.color) {
        return Err(format!("tree colour {:?}", tree.color));
    }
    for r in &tree.rays {
        let mut fine = ok(r.origin) && ok(r.direction) && r.weight.is_finite() && ok(r.color);
        if let Some(h) = &r.hit {
            fine &= h.t.is_finite() && ok(h.point) && ok(h.normal);
        }
        if let Some(f) = &r.fresnel {
            fine &= [f.n1, f.n2, f.cos_i, f.reflectance, f.transmittance].iter().all(|x| x.is_finite())
                && f.cos_t.is_none_or(f64::is_finite);
        }
        fine &= r.local.is_none_or(ok) && r.light_point.is_none_or(ok);
        if !fine {
            return Err(format!("ray {} of the tree has a non-finite number: {r:?}", r.id));
        }
    }
    Ok(())
}

fn trace_is_finite(trace: &PixelTrace) -> Result<(), String> {
    if !trace.color.is_finite() {
        return Err(format!("pixel colour {:?}", trace.color));
    }
    trace.samples.iter().try_for_each(tree_is_finite)?;
    let text = trace.to_text(0);
    if text.contains("NaN") || text.contains("inf") {
        return Err("the text output prints a non-finite number".into());
    }
    Ok(())
}

/// What the commands do with one input: whether the scene was accepted (and rendered),
/// or an `Err` for a broken promise.
fn exercise(bytes: &[u8]) -> Result<bool, String> {
    let scene = match std::str::from_utf8(bytes) {
        Ok(text) => Scene::from_json_str(text.strip_prefix('\u{feff}').unwrap_or(text), "fuzz.json"),
        Err(_) => return Ok(false), // the file reader refuses invalid UTF-8 (tested in scene_errors)
    };
    let scene = match scene {
        Ok(scene) => scene,
        Err(SceneError::Invalid(diagnostics)) => {
            if diagnostics.is_empty() {
                return Err("refused without a problem".into());
            }
            for d in &diagnostics {
                if d.line == 0 || d.path.is_empty() || d.message.is_empty() || d.to_string().len() > 2_000 {
                    return Err(format!("a diagnostic that does not say where or is too long: {d}"));
                }
            }
            return Ok(false);
        }
        Err(e) => return Err(format!("unexpected error kind: {e}")),
    };
    // Small images and bounded samples keep a case quick; the budget bounds the rest.
    let (w, h) = (scene.camera.width, scene.camera.height);
    let small = (w.min(24), (u64::from(h) * u64::from(w.min(24)) / u64::from(w)).clamp(1, 18) as u32);
    let mut scene = scene.with_image_size(small.0, small.1);
    scene.settings.samples_per_pixel = scene.settings.samples_per_pixel.min(4);
    scene.settings.ray_budget = Some(scene.settings.ray_budget().min(20_000));
    let rendered = render_with(&scene, || NoObserver, &|| {});
    if let Some((i, c)) = (0..rendered.image.width * rendered.image.height)
        .map(|i| (i, rendered.image.get(i % rendered.image.width, i / rendered.image.width)))
        .find(|(_, c)| !c.is_some_and(|c| c.is_finite()))
    {
        return Err(format!("rendered pixel {i} is {c:?}"));
    }
    for (x, y) in [(small.0 / 2, small.1 / 2), (0, 0), (small.0 - 1, small.1 - 1)] {
        let trace = trace_pixel(&scene, x, y).map_err(|e| e.to_string())?;
        trace_is_finite(&trace)?;
        serde_json::to_string(&trace.to_json(0)).map_err(|e| e.to_string())?;
        let tree = trace.tree();
        for step in [0, tree.events.len() / 2, usize::MAX] {
            let options = DiagramOptions { width: 320, height: 200, step, ..DiagramOptions::default() };
            draw(&scene, tree, &options).map_err(|e| format!("diagram: {e}"))?;
        }
    }
    Ok(true)
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The mutated inputs of a run: `cases` of them from `seed`, over every shipped scene.
pub fn mutants(seed: u64, cases: u64) -> impl Iterator<Item = (String, Vec<u8>)> {
    let sources: Vec<(String, String)> = shipped_names()
        .into_iter()
        .map(|n| {
            let text = std::fs::read_to_string(super::common::scene_path(&n)).unwrap();
            (n, text)
        })
        .collect();
    let mut rng = Rng::new(seed);
    (0..cases).map(move |case| {
        let (name, text) = &sources[rng.below(sources.len())];
        let bytes = if rng.below(3) == 0 {
            mutate_bytes(&mut rng, text)
        } else {
            mutate_value(&mut rng, serde_json::from_str(text).unwrap()).into_bytes()
        };
        (format!("{name}-case{case}"), bytes)
    })
}

#[test]
fn mutated_scenes_never_panic_never_print_non_finite_numbers_and_stay_bounded() {
    let seed = env_number("RAYSCOPE_FUZZ_SEED", 0x5eed_2026);
    let cases = env_number("RAYSCOPE_FUZZ_CASES", 5000);
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target").join("fuzz-failures");
    let mut failures = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    let mut accepted = 0u64;
    let previous_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {})); // panics are collected below, not printed
    let start = Instant::now();
    // RAYSCOPE_FUZZ_ONLY=N runs case N alone (to reproduce one), and saves its input.
    let only = std::env::var("RAYSCOPE_FUZZ_ONLY").ok().and_then(|v| v.parse::<usize>().ok());
    for (case, (name, bytes)) in mutants(seed, cases).enumerate() {
        if only.is_some_and(|n| n != case) {
            continue;
        }
        if only.is_some() {
            let _ = std::fs::create_dir_all(&out);
            let _ = std::fs::write(out.join(format!("{name}.json")), &bytes);
        }
        let case_start = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| exercise(&bytes))).unwrap_or_else(|p| {
            let message = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(format!("panicked: {message}"))
        });
        let took = case_start.elapsed();
        if took > slowest.0 {
            slowest = (took, name.clone());
        }
        accepted += u64::from(result == Ok(true));
        if let Err(why) = result {
            let _ = std::fs::create_dir_all(&out);
            let _ = std::fs::write(out.join(format!("{name}.json")), &bytes);
            failures.push(format!("{name}: {why}"));
        }
    }
    std::panic::set_hook(previous_hook);
    eprintln!(
        "fuzz: {cases} cases ({accepted} accepted and rendered) in {:.1} s, slowest {} ({:.2} s)",
        start.elapsed().as_secs_f64(),
        slowest.1,
        slowest.0.as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {cases} mutated scenes broke a promise (inputs in {}):\n{}",
        failures.len(),
        out.display(),
        failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n")
    );
    // Bounded work: no single case may run away (a generous bound for a loaded machine).
    assert!(slowest.0 < Duration::from_secs(60), "{} took {:?}", slowest.1, slowest.0);
}

/// The same inputs through the real binary, under a 3 GB address-space limit where
/// `prlimit` exists: an allocation that aborts (which no in-process test can catch) or a
/// run that never ends fails here.
#[cfg(feature = "cli")]
#[test]
fn mutated_scenes_through_the_binary_never_abort() {
    use std::process::{Command, Stdio};
    let cases = env_number("RAYSCOPE_FUZZ_BINARY_CASES", 40);
    let dir = std::env::temp_dir().join(format!("rayscope-fuzz-bin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let limited = Command::new("prlimit").arg("--version").output().is_ok();
    let mut failures = Vec::new();
    for (name, bytes) in mutants(env_number("RAYSCOPE_FUZZ_SEED", 0x5eed_2026) ^ 1, cases) {
        let scene = dir.join(format!("{name}.json"));
        std::fs::write(&scene, &bytes).unwrap();
        let png = dir.join("out.png");
        let runs: [&[&str]; 3] = [
            &["check"],
            &["render", "--width", "16", "--spp", "2", "-o", png.to_str().unwrap()],
            &["trace", "--pixel", "0,0", "--width", "16", "--format", "json"],
        ];
        for args in runs {
            let mut command = if limited {
                let mut c = Command::new("prlimit");
                c.args(["--as=3000000000", "--", env!("CARGO_BIN_EXE_rayscope")]);
                c
            } else {
                Command::new(env!("CARGO_BIN_EXE_rayscope"))
            };
            let (first, rest) = args.split_first().unwrap();
            command.arg(first).arg(&scene).args(rest).stdout(Stdio::null()).stderr(Stdio::piped());
            let output = command.output().unwrap();
            let stderr = String::from_utf8_lossy(&output.stderr);
            let code = output.status.code();
            if code.is_none_or(|c| c > 1)
                || stderr.contains("panicked")
                || stderr.contains("memory allocation")
            {
                failures
                    .push(format!("{name} {args:?}: exit {code:?}: {}", stderr.lines().next().unwrap_or("")));
                let _ = std::fs::copy(&scene, std::env::temp_dir().join(format!("{name}.json")));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
