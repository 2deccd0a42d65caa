//! What a file holds, as far as replacing it goes: an existing file is only replaced by one
//! of its kind (an image by an image of its format, text by text that starts the same way).

use std::fs::File;
use std::io;
use std::path::Path;

use super::OutputError;

/// What a file holds, as far as replacing it goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Kind {
    Empty,
    /// A PNG image, and whether rayscope wrote it.
    Png(Made),
    /// A GIF, and whether rayscope wrote it.
    Gif(Made),
    /// Text (a trace, a table, SVG) or anything else, in the format its start shows.
    Text(TextFormat),
}

/// Who wrote an image: only one rayscope wrote (it carries rayscope's mark: the PNG text
/// chunk [`PNG_SOFTWARE`](crate::image::PNG_SOFTWARE), the GIF comment [`GIF_COMMENT`]) is
/// replaced by another, so that a picture of the user's own is never lost to a slip of `-o`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Made {
    Rayscope,
    Elsewhere,
}

/// The comment every GIF rayscope writes carries, as its mark.
pub const GIF_COMMENT: &[u8] = b"rayscope";

/// The format of a text file, from its start: enough to tell a note from a table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum TextFormat {
    /// An SVG image (`<svg` or `<?xml` first).
    Svg,
    /// A trace rayscope wrote, text (`pixel (` first, or the line naming teaching methods)
    /// or JSON (first key `budget_exhausted`): the two formats of one output.
    Trace,
    /// A JSON object, by its first key (rayscope writes keys in order, so each of its JSON
    /// outputs starts with its own), or `[` for an array.
    Json(String),
    /// Anything else, by its first line up to the second comma: a CSV table by the names of
    /// its first two columns.
    Line(String),
    /// Not text (a zero byte, or not UTF-8: binary data, or text in another encoding), by the
    /// letters and digits it starts with (a format's magic, such as the study cache's
    /// `RSREF2`).
    Binary(String),
    /// Some text, its format not known yet: an output named before it is written.
    Any,
}

/// The bytes of rayscope's GIF mark: a comment extension holding [`GIF_COMMENT`].
fn gif_mark() -> Vec<u8> {
    [&[0x21, 0xfe, GIF_COMMENT.len() as u8][..], GIF_COMMENT].concat()
}

/// Whether an image's first bytes hold rayscope's `mark` (each writer puts it right after
/// the header, well within [`HEAD_BYTES`]).
fn made(head: &[u8], mark: &[u8]) -> Made {
    if head.windows(mark.len()).any(|w| w == mark) { Made::Rayscope } else { Made::Elsewhere }
}

/// How many bytes of a file its kind is read from.
const HEAD_BYTES: u64 = crate::image::PNG_MARK_WITHIN as u64;

impl Kind {
    /// The kind of the file at `path`, from its first bytes.
    pub(super) fn of(path: &Path) -> io::Result<Kind> {
        let mut head = Vec::with_capacity(HEAD_BYTES as usize);
        io::Read::read_to_end(&mut io::Read::take(File::open(path)?, HEAD_BYTES), &mut head)?;
        Ok(Kind::from_head(&head))
    }

    /// The kind of a file that starts with `head`.
    pub(super) fn from_head(head: &[u8]) -> Kind {
        match head {
            [] => Kind::Empty,
            [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n', ..] => {
                Kind::Png(if crate::image::png_head_has_mark(head) {
                    Made::Rayscope
                } else {
                    Made::Elsewhere
                })
            }
            [b'G', b'I', b'F', b'8', ..] => Kind::Gif(made(head, &gif_mark())),
            _ => Kind::Text(TextFormat::of(head)),
        }
    }

    /// Whether a file holding `old` may be replaced by an output of kind `new`: when it is
    /// empty or of the same kind and format; else the error that says so.
    pub(super) fn may_replace(old: &Kind, new: &Kind) -> io::Result<()> {
        let same = match (old, new) {
            (Kind::Empty, _) => true,
            (Kind::Text(_), Kind::Text(TextFormat::Any)) => true,
            _ => old == new,
        };
        if same {
            return Ok(());
        }
        if matches!((old, new), (Kind::Png(_), Kind::Png(_)) | (Kind::Gif(_), Kind::Gif(_))) {
            return Err(io::Error::other(format!(
                "refusing to replace it: it holds {} (a picture of your own, or one from a rayscope \
                 older than its mark); remove it first or choose another name",
                old.words(new)
            )));
        }
        Err(io::Error::other(format!(
            "refusing to replace it: it holds {}, and this output is {}; remove it first or choose another name",
            old.words(new),
            new.words(old)
        )))
    }

    /// What it is, in words, beside `other`: text formats are named only against text.
    fn words(&self, other: &Kind) -> String {
        match (self, other) {
            (Kind::Empty, _) => "nothing".into(),
            (Kind::Png(Made::Elsewhere), Kind::Png(_)) => "a PNG image without rayscope's mark".into(),
            (Kind::Png(_), _) => "a PNG image".into(),
            (Kind::Gif(Made::Elsewhere), Kind::Gif(_)) => "a GIF without rayscope's mark".into(),
            (Kind::Gif(_), _) => "a GIF".into(),
            (Kind::Text(f), Kind::Text(_)) => f.words(),
            (Kind::Text(_), _) => "text or other data".into(),
        }
    }
}

impl TextFormat {
    /// The format of text that starts with `head`.
    fn of(head: &[u8]) -> TextFormat {
        // A cut at the end of the head may split a character: only the part before it counts.
        let valid = match std::str::from_utf8(head) {
            Ok(_) => head.len(),
            Err(e) if e.error_len().is_none() => e.valid_up_to(),
            Err(_) => 0,
        };
        if valid == 0 && !head.is_empty() || head[..valid].contains(&0) {
            let magic = head.iter().take(8).take_while(|b| b.is_ascii_alphanumeric());
            return TextFormat::Binary(magic.map(|&b| char::from(b)).collect());
        }
        let text = String::from_utf8_lossy(&head[..valid]);
        let text = text.trim_start_matches('\u{feff}').trim_start();
        if text.starts_with("<svg") || text.starts_with("<?xml") {
            return TextFormat::Svg;
        }
        if text.starts_with("pixel (") || text.starts_with(crate::raytree::pixel::TEACHING_METHODS) {
            return TextFormat::Trace;
        }
        if let Some(rest) = text.strip_prefix('{') {
            let key = rest.trim_start().strip_prefix('"').and_then(|k| k.split('"').next()).unwrap_or("");
            if key == "budget_exhausted" {
                return TextFormat::Trace;
            }
            return TextFormat::Json(key.to_owned());
        }
        if text.starts_with('[') {
            return TextFormat::Json("[".into());
        }
        // Up to the second comma: a table by its first two columns' names.
        let line = text.split(['\n', '\r']).next().unwrap_or("");
        let fields: Vec<&str> = line.splitn(3, ',').take(2).collect();
        TextFormat::Line(fields.join(",").chars().take(60).collect())
    }

    fn words(&self) -> String {
        match self {
            TextFormat::Svg => "an SVG image".into(),
            TextFormat::Trace => "a trace".into(),
            TextFormat::Json(key) if key == "[" => "a JSON array".into(),
            TextFormat::Json(key) => format!("JSON whose first key is \"{key}\""),
            TextFormat::Line(line) if line.is_empty() => "text whose first line is empty".into(),
            TextFormat::Line(line) => format!("text that begins \"{}\"", line.escape_debug()),
            TextFormat::Binary(magic) if magic.is_empty() => "data that is not UTF-8 text".into(),
            TextFormat::Binary(magic) => format!("data that is not UTF-8 text, beginning \"{magic}\""),
            TextFormat::Any => "text".into(),
        }
    }
}

/// Whether the file at `path` is a GIF (an animation an earlier `--all-steps --gif` wrote).
#[must_use]
pub fn holds_gif(path: &Path) -> bool {
    matches!(Kind::of(path), Ok(Kind::Gif(_)))
}

/// Refuses to replace the existing file `path` with the written `temp` unless it is empty
/// or of the same kind: an image only by an image of its format, text only by text that
/// starts the same way (an SVG by an SVG, a trace by a trace, a JSON document by one with
/// the same first key, other text by text with the same first line up to its second comma,
/// which for a CSV table is its first two columns' names). So a render cannot land on a scene,
/// a trace on a PNG, nor a table or a chart on a note.
///
/// A read-only file is not replaced either (a shell redirect could not write it), and the
/// file that replaces one keeps its permissions: a private image stays private.
pub(super) fn check_replace(path: &Path, temp: &Path) -> io::Result<()> {
    if !path.is_file() {
        return Ok(());
    }
    let permissions = std::fs::metadata(path)?.permissions();
    if permissions.readonly() {
        return Err(io::Error::other(
            "refusing to replace it: it is read-only; make it writable or choose another name",
        ));
    }
    Kind::may_replace(&Kind::of(path)?, &Kind::of(temp)?)?;
    std::fs::set_permissions(temp, plain(permissions))
}

/// `permissions` without the set-user, set-group and sticky bits, which an image or a
/// trace has no use for.
fn plain(permissions: std::fs::Permissions) -> std::fs::Permissions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::Permissions::from_mode(permissions.mode() & 0o777)
    }
    #[cfg(not(unix))]
    {
        permissions
    }
}

/// Refuses, before any work, an existing file at `path` that the output the name stands
/// for could not replace (see [`check_replace`]): the output's kind is taken from the
/// extension, `.png` a PNG image, `.gif` a GIF, `.svg` an SVG image, anything else text of
/// a format not known yet. So a run that would end by refusing to write over a note says
/// so at its start (a text output over text of another format is refused when written).
pub fn check_replaceable(path: &Path) -> Result<(), OutputError> {
    if !path.is_file() {
        return Ok(());
    }
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let new = match ext.as_deref() {
        Some("png") => Kind::Png(Made::Rayscope),
        Some("gif") => Kind::Gif(Made::Rayscope),
        Some("svg") => Kind::Text(TextFormat::Svg),
        _ => Kind::Text(TextFormat::Any),
    };
    check_as(path, &new)
}

/// [`check_replaceable`] for a PNG image, whatever the name's extension.
pub fn check_replaceable_png(path: &Path) -> Result<(), OutputError> {
    check_as(path, &Kind::Png(Made::Rayscope))
}

/// Refuses an existing file at `path` that an output of kind `new` may not replace.
fn check_as(path: &Path, new: &Kind) -> Result<(), OutputError> {
    // What can never be written (a folder, a link) is named before any work too.
    if path.symlink_metadata().is_ok() {
        super::destination(path).map_err(|cause| OutputError::Write { path: path.to_owned(), cause })?;
    }
    if !path.is_file() {
        return Ok(());
    }
    Kind::of(path)
        .and_then(|old| Kind::may_replace(&old, new))
        .map_err(|cause| OutputError::Write { path: path.to_owned(), cause })
}

/// [`check_replaceable`] for an output known to start with `start` (a table's header, a
/// JSON document's first key): refuses, before any work, an existing file that the output
/// will not be allowed to replace.
pub fn check_replaceable_by(path: &Path, start: &[u8]) -> Result<(), OutputError> {
    if !path.is_file() {
        return Ok(());
    }
    // An image rayscope writes carries its mark, whatever `start` shows of it.
    let new = match Kind::from_head(start) {
        Kind::Png(_) => Kind::Png(Made::Rayscope),
        Kind::Gif(_) => Kind::Gif(Made::Rayscope),
        other => other,
    };
    check_as(path, &new)
}
