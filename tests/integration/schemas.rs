//! The JSON Schemas: the committed ones are the generated ones, every shipped scene follows
//! the scene schema, and real trace output follows the trace schema.

use rayscope::Scene;
use rayscope::render::trace_pixel;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Compares `docs/NAME.schema.json` with `generated`; `UPDATE_SCHEMAS=1` rewrites it.
fn committed_equals_generated(name: &str, generated: &Value) {
    let path = root().join("docs").join(format!("{name}.schema.json"));
    if std::env::var_os("UPDATE_SCHEMAS").is_some() {
        std::fs::write(&path, rayscope::schema::pretty(generated)).unwrap();
    }
    let how = format!(
        "regenerate it with `cargo run -- schema {name} > docs/{name}.schema.json` \
         or `UPDATE_SCHEMAS=1 cargo test --test integration schemas::`"
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}; {how}", path.display()));
    let committed: Value = serde_json::from_str(&text).unwrap();
    assert!(committed == *generated, "{} is stale: {how}", path.display());
}

/// The compiled schema, to validate instances with.
fn validator(schema: Value) -> (boon::Schemas, boon::SchemaIndex) {
    let mut schemas = boon::Schemas::new();
    let mut compiler = boon::Compiler::new();
    compiler.add_resource("urn:rayscope:schema", schema).unwrap();
    let index = compiler.compile("urn:rayscope:schema", &mut schemas).unwrap_or_else(|e| panic!("{e:#}"));
    (schemas, index)
}

fn scene_files() -> Vec<PathBuf> {
    let mut files = rayscope::scene::scene_files(&root().join("scenes"));
    files.extend(rayscope::scene::scene_files(&root().join("lessons/scenes")));
    assert!(files.len() > 10, "the shipped scenes are found");
    files
}

fn json_of(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_committed_scene_schema_is_the_generated_one() {
    committed_equals_generated("scene", &rayscope::schema::scene());
}

#[test]
fn the_committed_trace_schema_is_the_generated_one() {
    committed_equals_generated("trace", &rayscope::schema::trace());
}

#[test]
fn every_shipped_scene_follows_the_scene_schema() {
    let (schemas, index) = validator(rayscope::schema::scene());
    for file in scene_files() {
        if let Err(e) = schemas.validate(&json_of(&file), index) {
            panic!("{}: {e}", file.display());
        }
    }
}

#[test]
fn the_scene_schema_refuses_what_the_loader_refuses() {
    let (schemas, index) = validator(rayscope::schema::scene());
    let refused = [
        r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radiuss": 1 } ] }"#,
        r#"{ "objects": [ { "type": "cone" } ] }"#,
        r#"{ "camera": { "position": [0, 0] } }"#,
        r#"{ "settings": { "sampler": "halton" } }"#,
        r#"{ "lights": [ { "color": [1, 1, 1] } ] }"#,
        r#"{ "unknown": 1 }"#,
    ];
    for src in refused {
        let value: Value = serde_json::from_str(src).unwrap();
        assert!(schemas.validate(&value, index).is_err(), "the schema accepts {src}");
        assert!(Scene::from_json_str(src, "t.json").is_err(), "the loader accepts {src}");
    }
    let accepted = r#"{ "$schema": "../docs/scene.schema.json",
        "objects": [ { "type": "mesh", "file": "m.obj", "scale": 2 },
                     { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": { "ior": 1.3 } } ] }"#;
    schemas.validate(&serde_json::from_str(accepted).unwrap(), index).unwrap();
}

#[test]
fn every_description_of_the_scene_schema_comes_from_a_doc_comment() {
    // Every property of every object in the scene schema has a description.
    fn walk(value: &Value, at: &str, missing: &mut Vec<String>) {
        match value {
            Value::Object(map) => {
                if let Some(Value::Object(props)) = map.get("properties") {
                    for (name, p) in props {
                        if p.get("description").is_none() {
                            missing.push(format!("{at}.{name}"));
                        }
                    }
                }
                for (k, v) in map {
                    walk(v, &format!("{at}/{k}"), missing);
                }
            }
            Value::Array(items) => items.iter().for_each(|v| walk(v, at, missing)),
            _ => {}
        }
    }
    let mut missing = Vec::new();
    walk(&rayscope::schema::scene(), "", &mut missing);
    assert!(missing.is_empty(), "fields without a doc comment: {missing:?}");
}

#[test]
fn a_scene_may_name_its_schema() {
    let scene = Scene::from_json_str(
        r#"{ "$schema": "../docs/scene.schema.json", "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
        "t.json",
    )
    .unwrap();
    assert_eq!(scene.objects.len(), 1);
}

#[test]
fn traces_of_every_shipped_scene_follow_the_trace_schema() {
    let (schemas, index) = validator(rayscope::schema::trace());
    let mut optional = (false, false);
    for file in scene_files() {
        let scene = Scene::from_json_file(&file).unwrap().with_image_size(32, 24);
        for (x, y) in [(0, 0), (16, 12), (8, 18), (31, 23)] {
            let trace = trace_pixel(&scene, x, y).unwrap();
            let last = trace.samples.len() - 1;
            for shown in [0, last] {
                let json = trace.to_json(shown);
                optional.0 |= json.get("sampling").is_some();
                optional.1 |= json.get("methods").is_some();
                if let Err(e) = schemas.validate(&json, index) {
                    panic!(
                        "{} pixel ({x}, {y}) sample {shown}: {e} (a field added to the trace needs its \
                         schema: a derive in src/raytree, or src/schema/hand_written.rs)",
                        file.display()
                    );
                }
            }
        }
    }
    assert_eq!(optional, (true, true), "some trace shows adaptive `sampling` and naive `methods`");
}

#[test]
fn a_trace_with_a_field_the_schema_does_not_know_is_refused() {
    let (schemas, index) = validator(rayscope::schema::trace());
    let scene = Scene::builtin_default().with_image_size(32, 24);
    let mut json = trace_pixel(&scene, 16, 12).unwrap().to_json(0);
    schemas.validate(&json, index).unwrap();
    json["rays"][0]["new_field"] = Value::from(1);
    assert!(schemas.validate(&json, index).is_err());
}
