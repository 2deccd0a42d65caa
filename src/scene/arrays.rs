//! Where the scene format has an object, an array is an error.
//!
//! serde reads a struct from a JSON array too, field by field in declaration order, so
//! `"camera": [[0, 0, 9], [0, 0, 0]]` or a whole scene written as `["name"]` would be
//! accepted, and the rule that unknown fields are errors would not apply. This check walks
//! the document beside the scene's JSON Schema (generated from the same serde types, see
//! [`crate::schema::scene`]) and reports the first array found where the schema allows only
//! an object.

use super::locate::JsonPath;
use serde_json::{Map, Value};
use std::sync::LazyLock;

/// The scene schema, generated once.
static SCHEMA: LazyLock<Value> = LazyLock::new(crate::schema::scene);

/// The path of the first array in `document` where the scene format has an object.
#[must_use]
pub fn first_array_for_object(document: &Value) -> Option<JsonPath> {
    let defs = SCHEMA.get("$defs").and_then(Value::as_object)?;
    walk(document, &SCHEMA, defs, &JsonPath::default())
}

/// `node` with its `$ref` followed (to a definition of `defs`).
fn resolve<'a>(node: &'a Value, defs: &'a Map<String, Value>) -> &'a Value {
    let mut node = node;
    for _ in 0..16 {
        match node.get("$ref").and_then(Value::as_str).and_then(|r| r.strip_prefix("#/$defs/")) {
            Some(name) => match defs.get(name) {
                Some(def) => node = def,
                None => break,
            },
            None => break,
        }
    }
    node
}

/// The JSON types `node` names with `type` (none: any).
fn types(node: &Value) -> Vec<&str> {
    match node.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(list)) => list.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    }
}

/// Whether `node` (resolved) could accept an array.
fn accepts_array(node: &Value, defs: &Map<String, Value>) -> bool {
    let node = resolve(node, defs);
    if let Some(alternatives) = alternatives(node) {
        return alternatives.iter().any(|a| accepts_array(a, defs));
    }
    let t = types(node);
    t.is_empty() || t.contains(&"array")
}

/// Whether `node` (resolved) is, or may be, an object.
fn expects_object(node: &Value, defs: &Map<String, Value>) -> bool {
    let node = resolve(node, defs);
    if let Some(alternatives) = alternatives(node) {
        return alternatives.iter().any(|a| expects_object(a, defs));
    }
    types(node).contains(&"object")
}

/// The alternatives of an `anyOf` or `oneOf`.
fn alternatives(node: &Value) -> Option<&Vec<Value>> {
    node.get("anyOf").or_else(|| node.get("oneOf")).and_then(Value::as_array)
}

fn walk(value: &Value, node: &Value, defs: &Map<String, Value>, path: &JsonPath) -> Option<JsonPath> {
    let node = resolve(node, defs);
    match value {
        Value::Array(items) => {
            if expects_object(node, defs) && !accepts_array(node, defs) {
                return Some(path.clone());
            }
            let item = array_items(node, defs)?;
            items.iter().enumerate().find_map(|(i, v)| walk(v, item, defs, &path.index(i)))
        }
        Value::Object(members) => {
            // Every alternative that is an object is walked: a member is checked against
            // each schema that describes it.
            let objects: Vec<&Value> = match alternatives(node) {
                Some(list) => {
                    list.iter().map(|a| resolve(a, defs)).filter(|a| expects_object(a, defs)).collect()
                }
                None => vec![node],
            };
            for schema in objects {
                let properties = schema.get("properties").and_then(Value::as_object);
                let additional = schema.get("additionalProperties").filter(|a| a.is_object());
                for (key, member) in members {
                    let sub = properties.and_then(|p| p.get(key)).or(additional);
                    if let Some(found) = sub.and_then(|s| walk(member, s, defs, &path.key(key))) {
                        return Some(found);
                    }
                }
            }
            None
        }
        _ => None,
    }
}

/// The schema of an array's elements, where `node` (or one of its alternatives) is an
/// array with one schema for all its items.
fn array_items<'a>(node: &'a Value, defs: &'a Map<String, Value>) -> Option<&'a Value> {
    let node = resolve(node, defs);
    if let Some(list) = alternatives(node) {
        return list.iter().find_map(|a| array_items(a, defs));
    }
    node.get("items").filter(|i| i.is_object())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn found(doc: Value) -> Option<String> {
        first_array_for_object(&doc).map(|p| p.to_string())
    }

    #[test]
    fn arrays_in_place_of_objects_are_found_where_they_are() {
        assert_eq!(found(json!([])), Some("(root)".into()));
        assert_eq!(found(json!(["a", "b"])), Some("(root)".into()));
        assert_eq!(found(json!({"camera": [[0, 0, 9], [0, 0, 0]]})), Some("camera".into()));
        assert_eq!(found(json!({"settings": []})), Some("settings".into()));
        assert_eq!(found(json!({"objects": [{"type": "sphere"}, [1, 2]]})), Some("objects[1]".into()));
        assert_eq!(found(json!({"lights": [[1, 2, 3]]})), Some("lights[0]".into()));
        assert_eq!(found(json!({"materials": {"red": [1, 0, 0]}})), Some("materials.red".into()));
        assert_eq!(
            found(json!({"objects": [{"type": "sphere", "material": [0.5]}]})),
            Some("objects[0].material".into())
        );
    }

    #[test]
    fn arrays_where_the_format_has_arrays_are_not_reported() {
        for file in ["scenes/rtiow-final.json", "scenes/bunny.json", "scenes/mirror-glass.json"] {
            let src = std::fs::read_to_string(file).unwrap();
            let doc: Value = serde_json::from_str(&src).unwrap();
            assert_eq!(first_array_for_object(&doc), None, "{file}");
        }
        let scaled = json!({"objects": [{"type": "mesh", "scale": [1, 2, 3]}, {"type": "mesh", "scale": 2}]});
        assert_eq!(found(scaled), None, "a mesh's scale may be a number or three");
        assert_eq!(found(json!({"objects": [{"type": "sphere", "material": "red"}]})), None);
    }
}
