//! Finding the line and column of a JSON path in the source text, so that errors found
//! after parsing (a negative radius, a missing material) still point into the file.

use crate::limits::shorten;
use std::fmt;

/// One step of a JSON path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// An object member.
    Key(String),
    /// An array element.
    Index(usize),
}

/// A path from the document root, displayed as `objects[2].radius`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct JsonPath(pub Vec<Segment>);

impl JsonPath {
    /// The path extended by a key.
    #[must_use]
    pub fn key(&self, key: &str) -> JsonPath {
        let mut p = self.clone();
        p.0.push(Segment::Key(key.to_owned()));
        p
    }

    /// The path extended by an index.
    #[must_use]
    pub fn index(&self, index: usize) -> JsonPath {
        let mut p = self.clone();
        p.0.push(Segment::Index(index));
        p
    }
}

/// Paths print their keys shortened (see [`shorten`]), so a huge key cannot make a huge
/// message.
impl fmt::Display for JsonPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(root)");
        }
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                // An empty key (`"": 1`) is shown quoted, so that the path is never blank.
                Segment::Key(k) if k.is_empty() => write!(f, "{}\"\"", if i == 0 { "" } else { "." })?,
                Segment::Key(k) if i == 0 => write!(f, "{}", shorten(k))?,
                Segment::Key(k) => write!(f, ".{}", shorten(k))?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// 1-based line and column (in characters) of byte offset `offset` of `src`.
#[must_use]
pub fn line_column(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The byte offset of the value at `path` (or of the deepest part of it that exists).
#[must_use]
pub fn locate(src: &str, path: &JsonPath) -> usize {
    let mut cursor = Cursor { s: src.as_bytes(), i: 0 };
    cursor.ws();
    let mut found = cursor.i;
    for seg in &path.0 {
        match cursor.enter(seg) {
            Some(at) => found = at,
            None => break,
        }
    }
    found
}

/// The byte offset of the key `key` in the object at `path`, if there is one.
#[must_use]
pub fn locate_key(src: &str, path: &JsonPath, key: &str) -> Option<usize> {
    let mut cursor = Cursor { s: src.as_bytes(), i: locate(src, path) };
    cursor.key_offset(key)
}

/// The members of the object at `path`, in source order, each with the byte offset of its
/// key (duplicates included: serde keeps only the last of them). Empty if the value at
/// `path` is not an object.
#[must_use]
pub fn object_keys(src: &str, path: &JsonPath) -> Vec<(String, usize)> {
    let mut cursor = Cursor { s: src.as_bytes(), i: 0 };
    cursor.ws();
    let mut keys = Vec::new();
    if path.0.iter().any(|seg| cursor.enter(seg).is_none()) || cursor.peek() != Some(b'{') {
        return keys;
    }
    cursor.i += 1;
    loop {
        cursor.ws();
        let start = cursor.i;
        let Some(name) = cursor.string() else { break };
        keys.push((name, start));
        cursor.ws();
        if cursor.peek() != Some(b':') {
            break;
        }
        cursor.i += 1;
        cursor.ws();
        if cursor.skip_value().is_none() {
            break;
        }
        cursor.ws();
        if cursor.peek() != Some(b',') {
            break;
        }
        cursor.i += 1;
    }
    keys
}

/// A minimal JSON walker: enough to step into members and elements and skip values.
/// It works on well-formed input (the parser has accepted the text before it is used).
struct Cursor<'a> {
    s: &'a [u8],
    i: usize,
}

impl Cursor<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.i += 1;
        }
    }

    /// Moves to the value of `seg` inside the value at the cursor; returns its offset.
    fn enter(&mut self, seg: &Segment) -> Option<usize> {
        match seg {
            Segment::Key(key) => {
                self.key_offset(key)?;
                self.string()?;
                self.ws();
                (self.peek() == Some(b':')).then(|| self.i += 1)?;
                self.ws();
                Some(self.i)
            }
            Segment::Index(n) => {
                (self.peek() == Some(b'[')).then(|| self.i += 1)?;
                for _ in 0..*n {
                    self.ws();
                    self.skip_value()?;
                    self.ws();
                    (self.peek() == Some(b',')).then(|| self.i += 1)?;
                }
                self.ws();
                (self.peek() != Some(b']')).then_some(self.i)
            }
        }
    }

    /// With the cursor on an object, moves to the key `key` and returns its offset.
    fn key_offset(&mut self, key: &str) -> Option<usize> {
        (self.peek() == Some(b'{')).then(|| self.i += 1)?;
        loop {
            self.ws();
            let start = self.i;
            let name = self.string()?;
            if name == key {
                self.i = start;
                return Some(start);
            }
            self.ws();
            (self.peek() == Some(b':')).then(|| self.i += 1)?;
            self.ws();
            self.skip_value()?;
            self.ws();
            (self.peek() == Some(b',')).then(|| self.i += 1)?;
        }
    }

    /// Reads a string literal and returns its value (escapes decoded).
    fn string(&mut self) -> Option<String> {
        (self.peek() == Some(b'"')).then(|| self.i += 1)?;
        let start = self.i;
        let mut escaped = false;
        while let Some(c) = self.peek() {
            match c {
                b'\\' => {
                    escaped = true;
                    self.i += 2;
                }
                b'"' => {
                    let raw = &self.s[start..self.i];
                    self.i += 1;
                    return Some(if escaped {
                        serde_json::from_slice(&self.s[start - 1..self.i])
                            .unwrap_or_else(|_| String::from_utf8_lossy(raw).into_owned())
                    } else {
                        String::from_utf8_lossy(raw).into_owned()
                    });
                }
                _ => self.i += 1,
            }
        }
        None
    }

    fn skip_value(&mut self) -> Option<()> {
        match self.peek()? {
            b'"' => self.string().map(|_| ()),
            open @ (b'{' | b'[') => {
                let close = if open == b'{' { b'}' } else { b']' };
                self.i += 1;
                loop {
                    self.ws();
                    match self.peek()? {
                        c if c == close => {
                            self.i += 1;
                            return Some(());
                        }
                        b',' | b':' => self.i += 1,
                        _ => self.skip_value()?,
                    }
                }
            }
            _ => {
                while !matches!(self.peek(), None | Some(b',' | b'}' | b']' | b' ' | b'\n' | b'\r' | b'\t')) {
                    self.i += 1;
                }
                Some(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str =
        "{\n  \"a\": 1,\n  \"objects\": [\n    {\"r\": [1, {\"x\": 2}]},\n    { \"radius\": -1 }\n  ]\n}";

    fn path(segs: &[Segment]) -> JsonPath {
        JsonPath(segs.to_vec())
    }

    #[test]
    fn finds_a_value_inside_an_array_of_objects() {
        let p = path(&[Segment::Key("objects".into()), Segment::Index(1), Segment::Key("radius".into())]);
        assert_eq!(p.to_string(), "objects[1].radius");
        assert_eq!(line_column(SRC, locate(SRC, &p)), (5, 17));
    }

    #[test]
    fn a_missing_part_falls_back_to_the_deepest_existing_value() {
        let p = path(&[Segment::Key("objects".into()), Segment::Index(1), Segment::Key("zz".into())]);
        assert_eq!(line_column(SRC, locate(SRC, &p)), (5, 5));
    }

    #[test]
    fn lists_every_key_of_an_object_with_duplicates_and_escapes() {
        let src = "{ \"materials\": { \"a\": {}, \"b\": [1, 2], \"\\u0061\": 3 } }";
        let keys = object_keys(src, &path(&[Segment::Key("materials".into())]));
        let names: Vec<&str> = keys.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(names, ["a", "b", "a"]);
        assert_eq!(&src[keys[2].1..keys[2].1 + 8], "\"\\u0061\"");
        assert!(object_keys(src, &path(&[Segment::Key("zz".into())])).is_empty());
        assert!(
            object_keys(src, &path(&[Segment::Key("materials".into()), Segment::Key("b".into())])).is_empty()
        );
    }

    #[test]
    fn long_keys_are_shortened_in_paths() {
        let p = path(&[Segment::Key("materials".into()), Segment::Key("x".repeat(1000))]);
        assert!(p.to_string().ends_with("… (1000 characters)"), "{p}");
    }

    #[test]
    fn empty_keys_are_shown_quoted() {
        assert_eq!(path(&[Segment::Key(String::new())]).to_string(), "\"\"");
        let p = path(&[Segment::Key("materials".into()), Segment::Key(String::new())]);
        assert_eq!(p.to_string(), "materials.\"\"");
    }

    #[test]
    fn finds_a_key() {
        let p = path(&[Segment::Key("objects".into()), Segment::Index(1)]);
        let at = locate_key(SRC, &p, "radius").unwrap();
        assert_eq!(line_column(SRC, at), (5, 7));
    }
}
