use rayscope::Scene;
use std::path::PathBuf;

/// Path of a shipped scene.
pub fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.json"))
}

/// A shipped scene at another image size.
pub fn shipped(name: &str, width: u32, height: u32) -> Scene {
    Scene::from_json_file(scene_path(name)).unwrap().with_image_size(width, height)
}

/// Every shipped scene's name.
pub fn shipped_names() -> Vec<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "json").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    names
}

/// A scene from JSON text, panicking with the error list if it is invalid.
pub fn scene(json: &str) -> Scene {
    Scene::from_json_str(json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

/// Exact comparison with `tests/integration/goldens/NAME.png` (`UPDATE_GOLDENS=1` rewrites
/// it); a mismatch leaves the new drawing beside the golden as NAME.new.png.
pub fn compare_with_golden(name: &str, pixmap: &tiny_skia::Pixmap) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/integration/goldens")
        .join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDENS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        pixmap.save_png(&path).unwrap();
    }
    let expected = tiny_skia::Pixmap::load_png(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (UPDATE_GOLDENS=1 writes it)", path.display()));
    if expected.data() != pixmap.data() {
        let new = path.with_extension("new.png");
        pixmap.save_png(&new).unwrap();
        panic!("{name} differs from its golden; the new drawing is at {}", new.display());
    }
}
