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
