//! Where the scene format has an object, an array is an error.
//!
//! serde reads a struct from a JSON array too, field by field in declaration order, so
//! `"camera": [[0, 0, 9], [0, 0, 0]]` or a whole scene written as `["name"]` would be
//! accepted, and the rule that unknown fields are errors would not apply. This check reads
//! the document beside the scene's JSON Schema (generated from the same serde types, see
//! [`crate::schema::scene`]) and reports the first array found where the schema allows only
//! an object. It streams the text (nothing of the document is kept but the keys on the way
//! to the current value) and stops at the first such array.

use super::locate::{JsonPath, Segment};
use serde::de::{DeserializeSeed, Error as _, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::borrow::Cow;
use std::cell::RefCell;
use std::fmt;
use std::sync::LazyLock;

/// The scene schema, generated once.
static SCHEMA: LazyLock<Value> = LazyLock::new(crate::schema::scene);

/// The path of the first array in the JSON text `src` where the scene format has an
/// object; `None` if there is none (or the text is not JSON: the parser's own error says
/// where).
#[must_use]
pub fn first_array_for_object(src: &str) -> Option<JsonPath> {
    let defs = SCHEMA.get("$defs").and_then(Value::as_object)?;
    let found = RefCell::new(None);
    let root = Chain { parent: None, step: Step::Root };
    let mut de = serde_json::Deserializer::from_str(src);
    // The first find ends the read with an error of its own; the path is in `found`.
    let _ = Check { node: &SCHEMA, defs, chain: &root, found: &found }.deserialize(&mut de);
    found.into_inner()
}

/// One step of the path to the value being read.
enum Step<'a> {
    Root,
    Key(&'a str),
    Index(usize),
}

/// The path to the value being read, as a chain of steps up to the root (nothing is
/// allocated for it unless an array is found).
struct Chain<'a> {
    parent: Option<&'a Chain<'a>>,
    step: Step<'a>,
}

impl Chain<'_> {
    fn path(&self) -> JsonPath {
        let mut segments = Vec::new();
        let mut at = Some(self);
        while let Some(link) = at {
            match link.step {
                Step::Root => {}
                Step::Key(k) => segments.push(Segment::Key(k.to_owned())),
                Step::Index(i) => segments.push(Segment::Index(i)),
            }
            at = link.parent;
        }
        segments.reverse();
        JsonPath(segments)
    }
}

/// An object's key, borrowed from the text unless it has escapes.
struct Key;

impl<'de> DeserializeSeed<'de> for Key {
    type Value = Cow<'de, str>;

    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for Key {
    type Value = Cow<'de, str>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a key")
    }

    fn visit_borrowed_str<E>(self, v: &'de str) -> Result<Self::Value, E> {
        Ok(Cow::Borrowed(v))
    }

    fn visit_str<E>(self, v: &str) -> Result<Self::Value, E> {
        Ok(Cow::Owned(v.to_owned()))
    }
}

/// Reads one value against the schema `node`.
struct Check<'a> {
    node: &'a Value,
    defs: &'a Map<String, Value>,
    chain: &'a Chain<'a>,
    found: &'a RefCell<Option<JsonPath>>,
}

impl<'de> DeserializeSeed<'de> for Check<'_> {
    type Value = ();

    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Check<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }

    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }

    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }

    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }

    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }

    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_none<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let node = resolve(self.node, self.defs);
        if expects_object(node, self.defs) && !accepts_array(node, self.defs) {
            *self.found.borrow_mut() = Some(self.chain.path());
            return Err(A::Error::custom("an array where the format has an object"));
        }
        let Some(item) = array_items(node, self.defs).filter(|i| !is_leaf(i, self.defs)) else {
            while seq.next_element::<IgnoredAny>()?.is_some() {}
            return Ok(());
        };
        for i in 0.. {
            let chain = Chain { parent: Some(self.chain), step: Step::Index(i) };
            let check = Check { node: item, defs: self.defs, chain: &chain, found: self.found };
            if seq.next_element_seed(check)?.is_none() {
                break;
            }
        }
        Ok(())
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let node = resolve(self.node, self.defs);
        while let Some(key) = map.next_key_seed(Key)? {
            // Of alternatives, the ones that are objects (a material is a name or an object).
            let sub = match alternatives(node) {
                Some(list) => list
                    .iter()
                    .map(|a| resolve(a, self.defs))
                    .filter(|a| expects_object(a, self.defs))
                    .find_map(|a| describe(a, &key)),
                None => describe(node, &key),
            };
            match sub.filter(|sub| !is_leaf(sub, self.defs)) {
                Some(sub) => {
                    let chain = Chain { parent: Some(self.chain), step: Step::Key(&key) };
                    map.next_value_seed(Check {
                        node: sub,
                        defs: self.defs,
                        chain: &chain,
                        found: self.found,
                    })?;
                }
                None => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(())
    }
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

/// Whether `node` names the JSON type `t` with `type`; `None` if it names none (any type).
fn has_type(node: &Value, t: &str) -> Option<bool> {
    match node.get("type") {
        Some(Value::String(name)) => Some(name == t),
        Some(Value::Array(list)) => Some(list.iter().any(|n| n.as_str() == Some(t))),
        _ => None,
    }
}

/// Whether a value of schema `node` can hold no object or array at any depth (a number, a
/// string, a list of numbers): it is then skipped without being read.
fn is_leaf(node: &Value, defs: &Map<String, Value>) -> bool {
    let node = resolve(node, defs);
    if alternatives(node).is_some() {
        return false;
    }
    match (has_type(node, "object"), has_type(node, "array")) {
        (Some(false), Some(false)) => true,
        (Some(false), Some(true)) => node.get("items").is_some_and(|i| i.is_object() && is_leaf(i, defs)),
        _ => false,
    }
}

/// Whether `node` (resolved) could accept an array.
fn accepts_array(node: &Value, defs: &Map<String, Value>) -> bool {
    let node = resolve(node, defs);
    if let Some(alternatives) = alternatives(node) {
        return alternatives.iter().any(|a| accepts_array(a, defs));
    }
    has_type(node, "array").unwrap_or(true)
}

/// Whether `node` (resolved) is, or may be, an object.
fn expects_object(node: &Value, defs: &Map<String, Value>) -> bool {
    let node = resolve(node, defs);
    if let Some(alternatives) = alternatives(node) {
        return alternatives.iter().any(|a| expects_object(a, defs));
    }
    has_type(node, "object").unwrap_or(false)
}

/// The schema of member `key` of an object described by `schema`.
fn describe<'a>(schema: &'a Value, key: &str) -> Option<&'a Value> {
    let property = schema.get("properties").and_then(|p| p.get(key));
    property.or_else(|| schema.get("additionalProperties").filter(|a| a.is_object()))
}

/// The alternatives of an `anyOf` or `oneOf`.
fn alternatives(node: &Value) -> Option<&Vec<Value>> {
    node.get("anyOf").or_else(|| node.get("oneOf")).and_then(Value::as_array)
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
        first_array_for_object(&doc.to_string()).map(|p| p.to_string())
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
            assert_eq!(first_array_for_object(&src), None, "{file}");
        }
        let scaled = json!({"objects": [{"type": "mesh", "scale": [1, 2, 3]}, {"type": "mesh", "scale": 2}]});
        assert_eq!(found(scaled), None, "a mesh's scale may be a number or three");
        assert_eq!(found(json!({"objects": [{"type": "sphere", "material": "red"}]})), None);
    }
}
