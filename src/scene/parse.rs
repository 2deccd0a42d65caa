//! Reading a scene's JSON into a [`SceneSpec`]: the first of `check`'s two passes, types
//! and shapes (the second, of values, then runs on the parts that read: [`Unread`]).
//! serde stops at the first error; every other part of the wrong type is then found part by
//! part, and each message is put in the scene format's words (a number is
//! blamed for what the file wrote, an object's unknown field is offered its own type's
//! fields, a whole number is told its field's range).

use super::locate::{JsonPath, Segment, line_column, locate};
use super::{Diagnostic, SceneError, SceneSpec, arrays, build, spec};
use crate::limits::{self, shorten};

/// What [`parse`] found wrong: the problems, and, where the text is JSON, the rest of the
/// scene with the parts that do not read set aside ([`each_part`]), so that the checks of
/// values can run on it in the same pass. The paths are those of the parts set aside: their
/// values are not what the file says, and are not reported.
pub(super) struct Unread {
    pub error: SceneError,
    pub rest: Option<Box<SetAside>>,
}

/// A scene with the parts that did not read set aside ([`each_part`]).
pub(super) struct SetAside {
    /// The scene without them.
    pub spec: SceneSpec,
    /// Where they were.
    pub paths: Vec<JsonPath>,
}

impl From<SceneError> for Unread {
    fn from(error: SceneError) -> Unread {
        Unread { error, rest: None }
    }
}

/// Deserialises, keeping the JSON path and position of the first error.
pub(super) fn parse(src: &str, file: &str) -> Result<SceneSpec, Unread> {
    // serde would read an object's fields from an array by position; the format has none.
    if let Some(path) = arrays::first_array_for_object(src) {
        let (line, column) = line_column(src, locate(src, &path));
        return Err(Unread::from(SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line,
            column,
            path: path.to_string(),
            message: "expected an object ({ \"key\": value, … }), found an array".into(),
        }])));
    }
    let mut de = serde_json::Deserializer::from_str(src);
    let result: Result<SceneSpec, _> = serde_path_to_error::deserialize(&mut de);
    let spec = result.map_err(|e| {
        let path = convert_path(e.path());
        let inner = e.into_inner();
        let full = inner.to_string();
        let suffix = format!(" at line {} column {}", inner.line(), inner.column());
        let message = full.strip_suffix(&suffix).unwrap_or(&full).to_owned();
        // A wrong number of elements is found at the end of the array: point at its start.
        let counted = message.starts_with("expected ") && message.contains(", got ");
        let (line, column) = if inner.line() > 0 && !counted {
            (inner.line(), char_column(src, inner.line(), inner.column()))
        } else {
            line_column(src, locate(src, &path))
        };
        // The whole text as JSON, read once for the messages and the part-by-part pass. A
        // number beyond `f64` stops serde_json reading it: with such numbers masked, the
        // rest reads, and each of them is named where its part is probed. Not when the
        // first problem is a list too long for memory, nor when the JSON values would not
        // fit: `serde_json::Value` grows infallibly, so it would abort the process.
        let out_of_memory = message.starts_with(super::spec::LIST_OUT_OF_MEMORY);
        let checked = !out_of_memory && room_to_read_as_values(src);
        let mut whole = if checked {
            serde_json::from_str::<serde_json::Value>(src)
        } else {
            Err(serde::de::Error::custom("not read as values"))
        };
        let masked = match &whole {
            Err(e) if e.to_string().starts_with("number out of range") => masked_out_of_range(src),
            _ => None,
        };
        if let Some(text) = &masked {
            whole = serde_json::from_str(text);
        }
        let beyond = message == "number out of range";
        let message = match not_a_json_number(src, line, column) {
            Some(word) if message == "expected value" || message == "invalid number" => {
                format!("{word} is not a JSON number: write a finite number")
            }
            _ => syntax_words(&message, src, line, column, path.0.is_empty()).unwrap_or_else(|| {
                worded(&as_written(&message, src, line, column), &path, whole.as_ref().ok())
            }),
        };
        // serde stops past the end of such a number; the others found are shown at their
        // start, as every located value is.
        let (line, column) = if beyond { line_column(src, locate(src, &path)) } else { (line, column) };
        let first = Diagnostic { file: file.into(), line, column, path: path.to_string(), message };
        let (mut all, hidden, rest) = if checked {
            other_type_errors(src, file, &first, whole, masked.is_some())
        } else if out_of_memory {
            (Vec::new(), 0, None)
        } else {
            (vec![not_checked_for_memory(file)], 0, None)
        };
        all.push(first);
        all.sort_by_key(|d| (d.line, d.column));
        if hidden > 0 {
            all.push(Diagnostic::not_shown(file, hidden));
        }
        Unread { error: SceneError::Invalid(all), rest }
    })?;
    // Trailing garbage after the document is an error too.
    de.end().map_err(|e| {
        Unread::from(SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line: e.line(),
            column: char_column(src, e.line(), e.column()),
            path: "(root)".into(),
            message: "unexpected text after the end of the scene".into(),
        }]))
    })?;
    Ok(spec)
}

/// How many times its own size the text of a scene takes when read as JSON values and
/// checked part by part: the values are read, copied and read again part by part. Measured
/// peaks: 21 times for a 48 MB file of spheres written out with spaces, 42 times for a 4 MB
/// file of spheres written tightly (each object's map, keys and arrays are several hundred
/// bytes, whatever the few bytes of text they come from).
const VALUES_PER_BYTE: usize = 48;

/// Whether the memory to read `src` as JSON values and check it part by part can be had
/// now (see [`crate::memory::room_for`]).
fn room_to_read_as_values(src: &str) -> bool {
    let bytes = src.len().saturating_mul(VALUES_PER_BYTE);
    crate::memory::room_for(bytes, crate::memory::Needed::ReadList).is_ok()
}

/// The note that the parts after the first problem were not checked, for want of memory.
fn not_checked_for_memory(file: &str) -> Diagnostic {
    Diagnostic {
        file: file.into(),
        line: 1,
        column: 1,
        path: "(root)".into(),
        message: "only the first problem was looked for: there is not enough memory to read the \
                  file again as a whole and check it part by part, so there may be more"
            .into(),
    }
}

/// After the first error of type or shape, the others: each part of the scene
/// ([`each_part`]) deserialised on its own, so that `check` lists every part that is wrong
/// rather than stopping at the first; and the rest of the scene, those parts set aside, for
/// the checks of values (ranges, names). Nothing when the text is not valid JSON (there is
/// then no telling where one part ends).
///
/// As for the checks of values, only the first [`limits::MAX_DIAGNOSTICS`] are located
/// (locating scans the source); the second value is how many more there are. `masked`:
/// `whole` was read with the numbers beyond `f64` masked ([`masked_out_of_range`]); a part
/// holding one is named for it and set aside.
fn other_type_errors(
    src: &str,
    file: &str,
    first: &Diagnostic,
    whole: serde_json::Result<serde_json::Value>,
    masked: bool,
) -> (Vec<Diagnostic>, usize, Option<Box<SetAside>>) {
    use serde_json::Value;
    let whole = match whole {
        Ok(whole) => whole,
        // Too deep to read as a whole (serde_json stops at 128 levels, to keep its stack):
        // say so, rather than let the count look complete.
        Err(e) if e.to_string().starts_with("recursion limit exceeded") => {
            let note = Diagnostic {
                file: file.into(),
                line: e.line(),
                column: char_column(src, e.line(), e.column()),
                path: "(root)".into(),
                message: "arrays and objects nest more than 127 levels deep here, so the rest of the \
                          file was not checked part by part: there may be more problems once the ones \
                          above are fixed"
                    .into(),
            };
            let said = first.message.starts_with("recursion limit exceeded");
            return (if said { Vec::new() } else { vec![note] }, 0, None);
        }
        Err(_) => return (Vec::new(), 0, None),
    };
    let Value::Object(root) = whole.clone() else { return (Vec::new(), 0, None) };
    let mut out: Vec<Diagnostic> = Vec::new();
    let mut hidden = 0;
    // The probe held one element: its index in the file is `index`.
    let in_file = |mut path: JsonPath, index: Option<usize>| {
        if let (Some(i), Some(Segment::Index(_))) = (index, path.0.get(1)) {
            path.0[1] = Segment::Index(i);
        }
        path
    };
    let mut report = |path: JsonPath, message: &dyn Fn(&str) -> String| {
        let shown = path.to_string();
        if shown == first.path || out.iter().any(|d| d.path == shown) {
            return;
        }
        if out.len() + 1 >= limits::MAX_DIAGNOSTICS {
            hidden += 1;
            return;
        }
        let offset = locate(src, &path);
        let (line, column) = line_column(src, offset);
        let message = message(number_at(src, offset));
        out.push(Diagnostic {
            file: file.into(),
            line,
            column,
            path: shown,
            message: worded(&message, &path, Some(&whole)),
        });
    };
    // Masked values past the most that are listed: counted, never located, since each
    // `locate` reads the file from its start (a file of 100,000 `1e999`s took minutes).
    let mut unplaced = 0;
    let mut placed = 0;
    let probe = |value: Value, index: Option<usize>| {
        let mut masks = Vec::new();
        if masked {
            masked_paths(&value, JsonPath::default(), &mut masks);
        }
        // Spaces the file itself wrote (a name of spaces) are left to the other checks.
        let (mut beyond, mut counted) = (Vec::new(), 0);
        for path in masks.into_iter().map(|path| in_file(path, index)) {
            if placed >= limits::MAX_DIAGNOSTICS {
                counted += 1;
            } else if beyond_f64(number_at(src, locate(src, &path))) {
                placed += 1;
                beyond.push(path);
            }
        }
        unplaced += counted;
        if !beyond.is_empty() || counted > 0 {
            for path in beyond {
                report(path, &out_of_range);
            }
            return false;
        }
        let Err(e) = serde_path_to_error::deserialize::<_, SceneSpec>(value) else { return true };
        let message = e.inner().to_string();
        report(in_file(convert_path(e.path()), index), &|token| {
            number_as_written(&message, token).unwrap_or_else(|| message.clone())
        });
        false
    };
    let (rest, aside) = each_part(root, probe);
    let rest = serde_json::from_value::<SceneSpec>(Value::Object(rest))
        .ok()
        .map(|spec| Box::new(SetAside { spec, paths: aside }));
    (out, hidden + unplaced, rest)
}

/// Offers each part of the scene document `root` that reads on its own (each light, each
/// material, each object, and every other top-level entry) to `reads`, as a document that
/// holds it alone (with the element's index for a light or object), and returns `root`
/// with the parts it says do not read set aside, and their paths. A light or object set
/// aside is replaced by a plain one, so that the others keep their indices; a material by
/// the default one; any other entry is left out.
fn each_part(
    root: serde_json::Map<String, serde_json::Value>,
    mut reads: impl FnMut(serde_json::Value, Option<usize>) -> bool,
) -> (serde_json::Map<String, serde_json::Value>, Vec<JsonPath>) {
    use serde_json::{Map, Value, json};
    let one = |key: &str, value: Value| Value::Object(Map::from_iter([(key.to_owned(), value)]));
    let mut aside = Vec::new();
    let mut rest = Map::new();
    for (key, value) in root {
        let at = JsonPath(vec![Segment::Key(key.clone())]);
        match (key.as_str(), value) {
            (list @ ("objects" | "lights"), Value::Array(items)) => {
                let plain = if list == "objects" {
                    json!({ "type": "sphere", "center": [0, 0, 0], "radius": 1 })
                } else {
                    json!({ "position": [0, 0, 0] })
                };
                let mut kept = Vec::with_capacity(items.len());
                for (i, item) in items.into_iter().enumerate() {
                    if reads(one(&key, Value::Array(vec![item.clone()])), Some(i)) {
                        kept.push(item);
                    } else {
                        aside.push(at.index(i));
                        kept.push(plain.clone());
                    }
                }
                rest.insert(key, Value::Array(kept));
            }
            ("materials", Value::Object(materials)) => {
                let mut kept = Map::new();
                for (name, material) in materials {
                    if reads(one(&key, one(&name, material.clone())), None) {
                        kept.insert(name, material);
                    } else {
                        aside.push(at.key(&name));
                        kept.insert(name, json!({}));
                    }
                }
                rest.insert(key, Value::Object(kept));
            }
            (_, value) => {
                if reads(one(&key, value.clone()), None) {
                    rest.insert(key, value);
                } else {
                    aside.push(at);
                }
            }
        }
    }
    (rest, aside)
}

/// serde's `unknown field` of an object lists the fields of every object type, as one Rust
/// type holds them all: this keeps those of the object's own `type` (with the fields every
/// object has), so that the list, and the "did you mean" chosen from it, fit the object.
/// Any other message, or an object whose type cannot be read, is left as it is.
fn for_object_type(message: &str, path: &JsonPath, root: Option<&serde_json::Value>) -> String {
    const EXPECTED: &str = ", expected one of ";
    let (Some(root), [Segment::Key(list), Segment::Index(i), Segment::Key(_)]) = (root, path.0.as_slice())
    else {
        return message.to_owned();
    };
    let (Some(at), true, "objects") =
        (message.find(EXPECTED), message.starts_with("unknown field `"), list.as_str())
    else {
        return message.to_owned();
    };
    let kind = root.get("objects").and_then(|o| o.get(*i)).and_then(|o| o.get("type")).cloned();
    let Some(kind) = kind.and_then(|k| serde_json::from_value::<spec::ShapeKind>(k).ok()) else {
        return message.to_owned();
    };
    let fields: Vec<String> =
        ["type", "name", "material"].iter().chain(build::fields_of(kind)).map(|f| format!("`{f}`")).collect();
    format!("{}{EXPECTED}{} (the fields of a {})", &message[..at], fields.join(", "), build::kind_name(kind))
}

/// The words of a type error at `path`: [`tidy`]'s, with the fields of an object's own type
/// for an unknown field, and a whole number's own range where serde knows only its type's.
fn worded(message: &str, path: &JsonPath, root: Option<&serde_json::Value>) -> String {
    with_field_range(tidy(&for_object_type(message, path, root)), path)
}

/// A whole number refused for its type's range (`-5` as a `u32`: "from 0 to 4294967295")
/// is told its field's range instead, as the value check would: "must be between 1 and
/// 16384 pixels". A negative one is said to be negative, not "an invalid value".
fn with_field_range(message: String, path: &JsonPath) -> String {
    let message = match message.strip_prefix("invalid value: integer `").and_then(|r| r.split_once('`')) {
        Some((n, rest)) if n.starts_with('-') => {
            format!("`{n}` is negative: {}", rest.strip_prefix(", ").unwrap_or(rest))
        }
        _ => message,
    };
    const TYPE_RANGE: &str = "expected a whole number from 0 to ";
    let (Some(at), Some(range)) = (message.find(TYPE_RANGE), build::whole_number_range(&path.to_string()))
    else {
        return message;
    };
    let digits = at + TYPE_RANGE.len();
    let end = message[digits..].find(|c: char| !c.is_ascii_digit()).map_or(message.len(), |e| digits + e);
    format!("{}expected a whole number, and this field {range}{}", &message[..at], &message[end..])
}

/// A serde message with what it echoes from the file made short: numbers between
/// backticks are printed by [`limits::fmt_number`] (serde would print `1e308` with 309
/// digits), and long quoted text is shortened by [`shorten`].
fn tidy(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(512));
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest.as_bytes()[open];
        let body = &rest[open + 1..];
        let close = match quote {
            b'`' => body.find('`'),
            _ => closing_quote(body),
        };
        let Some(close) = close else { break };
        let quoted = &body[..close];
        out.push_str(&rest[..=open]);
        match quoted.parse::<f64>() {
            Ok(x) if quote == b'`' && quoted.bytes().any(|b| b.is_ascii_digit()) => {
                out.push_str(&limits::fmt_number(x));
            }
            _ => out.push_str(&shorten(quoted)),
        }
        out.push(char::from(quote));
        rest = &body[close + 1..];
    }
    out.push_str(rest);
    plain_words(&out)
}

/// serde_json's column, which counts bytes (to just past the last byte it read, 1-based), as
/// a column in characters, as messages give it: a character serde stopped inside counts as
/// read. At least 1.
fn char_column(src: &str, line: usize, byte_column: usize) -> usize {
    let Some(text) = src.lines().nth(line.saturating_sub(1)) else { return byte_column.max(1) };
    let mut end = byte_column.min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    text[..end].chars().count().max(1)
}

/// `src` with each number too large for `f64` (`1e400`: serde_json stops reading the whole
/// text there) written as a string of spaces of the same length, so that the rest reads and
/// every byte offset, line and column stays as it was; `None` if there is none.
fn masked_out_of_range(src: &str) -> Option<String> {
    let bytes = src.as_bytes();
    let mut out = bytes.to_vec();
    let (mut i, mut any) = (0, false);
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            b'-' | b'0'..=b'9' => {
                let token = number_at(src, i);
                // The shortest such number (`2e308`) has five characters: room for the quotes.
                if token.len() >= 5 && beyond_f64(token) {
                    let end = i + token.len() - 1;
                    out[i] = b'"';
                    out[i + 1..end].fill(b' ');
                    out[end] = b'"';
                    any = true;
                }
                i += token.len().max(1);
            }
            _ => i += 1,
        }
    }
    // ASCII replaced by ASCII: still UTF-8.
    any.then(|| String::from_utf8(out).ok()).flatten()
}

/// The paths in `value` of the numbers [`masked_out_of_range`] wrote as spaces.
fn masked_paths(value: &serde_json::Value, at: JsonPath, out: &mut Vec<JsonPath>) {
    use serde_json::Value;
    match value {
        Value::String(s) if s.len() >= 3 && s.bytes().all(|b| b == b' ') => out.push(at),
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                masked_paths(v, at.index(i), out);
            }
        }
        Value::Object(members) => {
            for (k, v) in members {
                masked_paths(v, at.key(k), out);
            }
        }
        _ => {}
    }
}

/// Whether `c` can be part of a JSON number.
fn number_char(c: char) -> bool {
    c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')
}

/// The number the file has at byte `offset` of `src` (where a value was located), as written.
pub(super) fn number_at(src: &str, offset: usize) -> &str {
    let rest = src.get(offset..).unwrap_or("");
    &rest[..rest.find(|c: char| !number_char(c)).unwrap_or(rest.len())]
}

/// serde's words for a number, put by the number's text `token` (see [`as_written`]); `None`
/// when they need no change.
fn number_as_written(message: &str, token: &str) -> Option<String> {
    const FLOAT: &str = "invalid type: floating point `";
    if let Some(at) = message.find(FLOAT)
        && token.bytes().any(|b| b.is_ascii_digit())
    {
        let tail = &message[at + FLOAT.len()..];
        let tail = &tail[tail.find('`').map_or(tail.len(), |i| i + 1)..];
        let words = if token.contains(['.', 'e', 'E']) && token != "-0" {
            // Not between backticks: the message's numbers there are printed short, as 640.
            format!(
                "invalid type: the number {} has a fraction or exponent (write the whole number \
                 without one)",
                shorten(token)
            )
        } else if token.trim_start_matches('-').trim_start_matches('0').is_empty() {
            "invalid type: negative zero `-0`".to_owned()
        } else {
            format!("invalid type: whole number out of range, {}", shorten(token))
        };
        return Some(format!("{}{words}{tail}", &message[..at]));
    }
    if message == "number out of range" && token.bytes().any(|b| b.is_ascii_digit()) {
        return Some(out_of_range(token));
    }
    None
}

/// Whether `token`, a number as written, is beyond the range of `f64` (`1e400`).
fn beyond_f64(token: &str) -> bool {
    token.parse::<f64>().is_ok_and(f64::is_infinite)
}

/// The words for a number beyond the range of `f64`, as written (`token`).
fn out_of_range(token: &str) -> String {
    format!("the number {} is out of range: numbers must be within ±1.7976931348623157e308", shorten(token))
}

/// serde's words for a number, or for what stands where a value should, put by what the
/// file has at 1-based `line` and `column` (where serde stopped, just after it):
/// - a whole number written `640.0` or `6.4e2` is "written with a fraction or exponent",
///   and one with too many digits is "out of range": serde reads both as floating point and
///   prints them alike;
/// - a number beyond the range of `f64` (`1e400`) is named;
/// - a comment (`//`, `/*`) is said to be one: JSON has none.
fn as_written(message: &str, src: &str, line: usize, column: usize) -> String {
    let Some(text) = src.lines().nth(line.saturating_sub(1)) else { return message.to_owned() };
    // serde's column is that of the last character it read (1-based).
    let end = text.char_indices().nth(column).map_or(text.len(), |(i, _)| i);
    let before = &text[..end];
    let start =
        before.char_indices().rev().find(|&(_, c)| !number_char(c)).map_or(0, |(i, c)| i + c.len_utf8());
    if let Some(words) = number_as_written(message, &before[start..]) {
        return words;
    }
    // From the last character serde read.
    let last = before.char_indices().next_back().map_or(0, |(i, _)| i);
    let after = text[last..].trim_start_matches([' ', '\t', '\r', '\n']);
    let syntax = message == "expected value"
        || message.starts_with("key must be a string")
        || message.starts_with("expected `,` or");
    if syntax && let Some(c) = after.chars().next().filter(|c| !c.is_ascii()) {
        return format!("{message}: found {}", not_json_character(c));
    }
    if syntax && (after.starts_with("//") || after.starts_with("/*") || before.trim_end().ends_with('/')) {
        return format!("{message}: this looks like a comment, and JSON has no comments (remove it)");
    }
    // serde_json's words for a value of the wrong kind where it reads a name of a closed set
    // (an object's `type`, `accel`, `sampler`): there is a value, just not a string.
    if message == "expected value" {
        let found = match after.chars().next() {
            Some('0'..='9' | '-') => "a number",
            Some('t' | 'f') => "true or false",
            Some('n') => "null",
            Some('[') => "an array",
            Some('{') => "an object",
            _ => return message.to_owned(),
        };
        return format!("expected one of this field's names, as a string in quotes, found {found}");
    }
    message.to_owned()
}

/// A character that is not ASCII where JSON's syntax allows only ASCII (outside strings), in
/// words that say what to write instead for the ones a word processor or a copy from the web
/// brings in.
fn not_json_character(c: char) -> String {
    let code = format!("`{c}` (U+{:04X})", u32::from(c));
    match c {
        '\u{2018}'..='\u{201f}' | '\u{2032}' | '\u{2033}' | '\u{ab}' | '\u{bb}' => {
            format!("the typographic quote {code}: JSON strings need straight double quotes, \"")
        }
        '\u{2212}' | '\u{2010}' | '\u{2011}' | '\u{2012}' | '\u{2013}' | '\u{2014}' | '\u{fe63}'
        | '\u{ff0d}' => {
            format!("the dash {code}, which is not a minus sign in JSON: write the ASCII hyphen-minus, -")
        }
        '\u{ff10}'..='\u{ff19}' => format!("the full-width digit {code}: write the ASCII digit"),
        '\u{feff}' => format!("a byte order mark {code} (a file may start with one, but only one)"),
        '\u{a0}' | '\u{2000}'..='\u{200b}' | '\u{3000}' => {
            format!("the space {code}, which JSON does not count as white space: write an ordinary space")
        }
        _ => format!("the character {code}, which JSON allows only inside a string"),
    }
}

/// `NaN` or `Infinity` (as JavaScript writes them) at 1-based `line` and `column` of
/// `src`: JSON has no such numbers, and serde only says it expected a value there.
fn not_a_json_number(src: &str, line: usize, column: usize) -> Option<&'static str> {
    let text = src.lines().nth(line.checked_sub(1)?)?;
    // serde points at the word, or just after a sign before it.
    let at: String = text.chars().skip(column.saturating_sub(2)).take(10).collect();
    let at = at.trim_start_matches([' ', ':', ',', '[', '-', '+']);
    ["NaN", "Infinity", "nan", "inf"]
        .into_iter()
        .find(|w| at.starts_with(w))
        .map(|w| if w.starts_with('N') || w.starts_with('n') { "NaN" } else { "Infinity" })
}

/// serde_json's terse words for text that is not JSON (`expected value`, `expected ident`,
/// `key must be a string`, `invalid number`), said with what is there and how JSON writes
/// it: a bare word, single quotes, `.5`, `01`. `None` where none of these is the case.
fn syntax_words(message: &str, src: &str, line: usize, column: usize, root: bool) -> Option<String> {
    let text: Vec<char> = src.lines().nth(line.checked_sub(1)?)?.chars().collect();
    let at = |c: usize| c.checked_sub(1).and_then(|i| text.get(i)).copied();
    // The word around the character serde stopped at (it may have read into it).
    let word = |c: usize| {
        // ASCII only: other characters have their own message (`as_written`).
        let is_word = |ch: char| ch.is_ascii_alphanumeric() || ch == '_';
        let mut start = c.checked_sub(1)?;
        if !text.get(start).copied().is_some_and(is_word) {
            // serde may stop just past the word (`nul}`).
            start = start.checked_sub(1).filter(|&s| is_word(text[s]))?;
        }
        while start > 0 && is_word(text[start - 1]) {
            start -= 1;
        }
        // A bare word starts with a letter (a number is another message).
        if !text[start].is_ascii_alphabetic() {
            return None;
        }
        let end = text[start..].iter().position(|&ch| !is_word(ch)).map_or(text.len(), |e| start + e);
        let found: String = text[start..end].iter().collect();
        // JSON's own words, where serde wanted something else, have their own message.
        if ["true", "false", "null"].contains(&found.as_str()) {
            return None;
        }
        Some(shorten(&found).into_owned())
    };
    const QUOTES: &str = "JSON writes text in double quotes (\"like this\"), not single ones";
    match message {
        "expected value" | "expected ident" => match at(column) {
            Some('.') => Some("a JSON number starts with a digit: write 0.5, not .5".into()),
            Some('\'') => Some(QUOTES.into()),
            _ => word(column).map(|w| {
                let whole = if root {
                    ", and a scene file is one JSON object, { \"camera\": { … }, \"objects\": [ … ] }"
                } else {
                    " (the values that are words are true, false and null)"
                };
                format!("`{w}` is not a JSON value: text is written in double quotes (\"{w}\"){whole}")
            }),
        },
        "key must be a string" => match at(column) {
            Some('\'') => Some(format!("a key must be in double quotes: {QUOTES}")),
            _ => word(column).map(|w| format!("a key must be in double quotes: write \"{w}\"")),
        },
        "invalid number"
            if at(column.saturating_sub(1)) == Some('0')
                && at(column).is_some_and(|c| c.is_ascii_digit()) =>
        {
            Some("a JSON number has no leading zeros: write 1, not 01".into())
        }
        _ => None,
    }
}

/// serde's words for what it expected, in the scene format's terms: `struct CameraSpec`
/// is "an object", `u32` a whole number in its range.
fn plain_words(message: &str) -> String {
    let mut out = message.to_owned();
    if let Some(at) = out.find("expected struct ") {
        let end = out[at + 16..]
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .map_or(out.len(), |e| at + 16 + e);
        out.replace_range(at..end, "expected an object");
    }
    for (from, to) in [
        ("expected u32", "expected a whole number from 0 to 4294967295"),
        ("expected u64", "expected a whole number from 0 to 18446744073709551615"),
        ("expected usize", "expected a whole number from 0 to 18446744073709551615"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected an array"),
        ("invalid type: sequence", "invalid type: array"),
        ("invalid type: map", "invalid type: object"),
    ] {
        out = out.replace(from, to);
    }
    // The end of the file, met inside something still open.
    for (from, to) in [
        ("EOF while parsing an object", "the file ends before this object is closed (a `}` is missing)"),
        ("EOF while parsing a list", "the file ends before this array is closed (a `]` is missing)"),
        ("EOF while parsing a string", "the file ends inside a string (its closing `\"` is missing)"),
        ("EOF while parsing a value", "the file ends where a value should be"),
    ] {
        out = out.replace(from, to);
    }
    // Escapes in strings. serde says "leading" of a lone trailing half too.
    const UNPAIRED: &str = "a `\\u` escape here is one half of a UTF-16 surrogate pair (`\\ud800` to \
                            `\\udfff`) without the other; write the character itself, or both halves \
                            (`\\ud83d\\ude00` is one character)";
    if out == "lone leading surrogate in hex escape" || out == "unexpected end of hex escape" {
        out = UNPAIRED.to_owned();
    } else if out == "invalid escape" {
        out = "invalid escape: after a `\\` in a string only `\"`, `\\`, `/`, `b`, `f`, `n`, `r`, `t`, \
               or `u` and four hex digits may follow"
            .to_owned();
    }
    out = with_suggestion(&out.replace("unknown variant `", "unknown value `"));
    // serde_json reads a whole number too large for 64 bits as a float: say which it is.
    const FLOAT: &str = "invalid type: floating point `";
    if let Some(at) = out.find(FLOAT) {
        let value = &out[at + FLOAT.len()..];
        let value = &value[..value.find('`').unwrap_or(value.len())];
        let words = if value == "-0" {
            "invalid type: negative zero `"
        } else if value.contains(['.', 'e', 'E']) {
            "invalid type: number with a fraction or exponent `"
        } else {
            "invalid type: whole number out of range (shown rounded) `"
        };
        out.replace_range(at..at + FLOAT.len(), words);
    }
    out
}

/// `unknown field `radiuss`, expected one of `type`, …, `radius`, …` with `(did you mean
/// `radius`?)` after the unknown name when one of the expected ones is a likely typo of it.
fn with_suggestion(message: &str) -> String {
    for lead in ["unknown field `", "unknown value `"] {
        let Some(at) = message.find(lead) else { continue };
        let after = &message[at + lead.len()..];
        let Some(end) = after.find('`') else { continue };
        let (unknown, rest) = (&after[..end], &after[end + 1..]);
        let candidates = rest.split('`').skip(1).step_by(2);
        if let Some((d, c)) = limits::likely_typo(unknown, candidates) {
            let hint = if d == 0 { format!(" (write it `{c}`)") } else { format!(" (did you mean `{c}`?)") };
            return format!("{}{lead}{unknown}`{hint}{rest}", &message[..at]);
        }
    }
    message.to_owned()
}

/// The byte offset of the `"` that closes a Debug-escaped string whose body is `s`.
fn closing_quote(s: &str) -> Option<usize> {
    let mut escaped = false;
    for (i, c) in s.char_indices() {
        match c {
            _ if escaped => escaped = false,
            '\\' => escaped = true,
            '"' => return Some(i),
            _ => {}
        }
    }
    None
}

fn convert_path(path: &serde_path_to_error::Path) -> JsonPath {
    use serde_path_to_error::Segment as S;
    JsonPath(
        path.iter()
            .filter_map(|s| match s {
                S::Seq { index } => Some(Segment::Index(*index)),
                S::Map { key } => Some(Segment::Key(key.clone())),
                S::Enum { variant } => Some(Segment::Key(variant.clone())),
                S::Unknown => None,
            })
            .collect(),
    )
}
