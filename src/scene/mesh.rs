//! Triangle meshes from Wavefront OBJ files: reading within limits, loading with `tobj`,
//! placing the vertices in the scene, and errors that name the file and the line.
//!
//! Only positions and faces are used: texture coordinates, normals, parameter-space
//! vertices, material libraries and `usemtl` lines are ignored (the mesh takes the
//! scene's material), and so are points (`p`), polylines (`l`) and faces of fewer than
//! three vertices. Faces of more than three vertices become triangle fans.
//!
//! `tobj` says what went wrong but not where, so when it refuses a file the lines are
//! looked at again here to find the first one with that problem.

use crate::geometry::Triangle;
use crate::limits::{self, MAX_MESH_BYTES, MAX_MESH_TRIANGLES, fmt_vector, shorten};
use glam::DVec3;
use std::path::Path;

/// Where each vertex of a mesh goes: scaled about the OBJ's origin, then turned about the
/// x axis, then the y axis, then the z axis, then translated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transform {
    /// Factors along x, y and z (each non-zero).
    pub scale: DVec3,
    /// Angles about x, y and z, in degrees.
    pub rotate: DVec3,
    /// Added last.
    pub translate: DVec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform { scale: DVec3::ONE, rotate: DVec3::ZERO, translate: DVec3::ZERO }
    }
}

/// `(sin, cos)` of an angle in degrees, exact at multiples of 90° (so that a quarter turn
/// maps whole-number coordinates to whole numbers).
fn sin_cos_degrees(degrees: f64) -> (f64, f64) {
    let d = degrees.rem_euclid(360.0);
    match d {
        0.0 => (0.0, 1.0),
        90.0 => (1.0, 0.0),
        180.0 => (0.0, -1.0),
        270.0 => (-1.0, 0.0),
        _ => d.to_radians().sin_cos(),
    }
}

impl Transform {
    /// The point `p` of the OBJ file in scene coordinates.
    #[must_use]
    pub fn apply(&self, p: DVec3) -> DVec3 {
        let mut p = p * self.scale;
        // A zero angle leaves the point exactly as it is (no 0 × ∞ = NaN from a bad vertex).
        if self.rotate.x != 0.0 {
            let (s, c) = sin_cos_degrees(self.rotate.x);
            p = DVec3::new(p.x, c * p.y - s * p.z, s * p.y + c * p.z);
        }
        if self.rotate.y != 0.0 {
            let (s, c) = sin_cos_degrees(self.rotate.y);
            p = DVec3::new(c * p.x + s * p.z, p.y, -s * p.x + c * p.z);
        }
        if self.rotate.z != 0.0 {
            let (s, c) = sin_cos_degrees(self.rotate.z);
            p = DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z);
        }
        p + self.translate
    }

    /// Whether the transform mirrors (an odd number of negative scale factors), which
    /// would turn every triangle's front face inwards unless its winding is reversed.
    #[must_use]
    pub fn mirrors(&self) -> bool {
        self.scale.x * self.scale.y * self.scale.z < 0.0
    }
}

/// An OBJ file read and counted, not yet loaded.
pub(crate) struct ObjSource {
    /// The file as messages name it.
    name: String,
    /// The text with every line that is not used blanked (line numbers stay the same).
    text: String,
    /// The triangles its faces make.
    pub triangles: usize,
    /// Its `v` lines.
    vertices: usize,
    /// Lines that start with a word that is no OBJ statement rayscope knows (a typo such
    /// as `vv`, or a free-form curve or surface): how many, and the first one's number and
    /// word. `tobj` would skip them without a word.
    pub unknown: Option<Unknown>,
    /// What `tobj` made of the text, or why it failed: parsed once, however many scene
    /// entries place the file.
    models: std::cell::OnceCell<Result<Vec<tobj::Model>, tobj::LoadError>>,
}

/// Lines of an OBJ file that were skipped because their first word is not an OBJ statement
/// rayscope reads or knowingly ignores.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Unknown {
    /// How many such lines.
    pub lines: usize,
    /// The first one's number (from 1).
    pub first_line: usize,
    /// Its first word.
    pub word: String,
}

impl Unknown {
    /// The warning, naming the mesh file as `file`.
    pub fn warning(&self, file: &str) -> String {
        let skipped = match self.lines {
            1 => "it was skipped".to_owned(),
            n => format!("it and {} more like it were skipped", n - 1),
        };
        format!(
            "line {} of {file} starts with `{}`, which is no OBJ statement rayscope reads; {skipped} \
             (rayscope reads `v` and `f`, and knowingly skips `vt`, `vn`, `vp`, `l`, `p`, `o`, `g`, `s`, \
             `mtllib` and `usemtl`)",
            self.first_line,
            crate::limits::escaped(&shorten(&self.word))
        )
    }
}

/// A mesh's triangles in scene coordinates.
#[derive(Debug)]
pub(crate) struct Mesh {
    /// Each kept triangle with its number among all the triangles of the file, in file
    /// order (the degenerate ones left out keep their numbers).
    pub triangles: Vec<(usize, Triangle)>,
    /// Triangles left out because they have no area once placed.
    pub degenerate: usize,
}

/// The lines `tobj` is given; the others are blanked.
fn used(first_word: Option<&str>) -> bool {
    !matches!(first_word, Some("vt" | "vn" | "vp" | "l" | "p" | "mtllib" | "usemtl"))
}

/// Whether `tobj` reads, or knowingly skips, lines starting with `first_word` (a comment or a
/// blank line included).
fn known(first_word: Option<&str>) -> bool {
    match first_word {
        None => true,
        Some(w) => {
            w.starts_with('#')
                || matches!(
                    w,
                    "v" | "vt" | "vn" | "vp" | "f" | "l" | "p" | "o" | "g" | "s" | "mtllib" | "usemtl"
                )
        }
    }
}

/// `raw` with OBJ's line continuations joined (a line ending in `\` goes on in the next),
/// each joined line followed by a blank line for every line joined to it, so that the
/// lines after it keep their numbers and the joined one has its first line's.
fn joined_continuations(raw: &str) -> std::borrow::Cow<'_, str> {
    if !raw.contains('\\') {
        return raw.into();
    }
    let mut out = String::with_capacity(raw.len() + 1);
    let mut owed = 0;
    for line in raw.split('\n') {
        if let Some(head) = line.trim_end().strip_suffix('\\') {
            out.push_str(head);
            out.push(' ');
            owed += 1;
        } else {
            out.push_str(line);
            out.push('\n');
            out.extend(std::iter::repeat_n('\n', owed));
            owed = 0;
        }
    }
    // A continuation at the very end: its lines end there.
    out.extend(std::iter::repeat_n('\n', owed));
    // `split` gave one piece more than the text has line ends.
    out.pop();
    out.into()
}

/// Counts the words of a line after its first.
fn arguments(line: &str) -> usize {
    line.split_whitespace().count().saturating_sub(1)
}

impl ObjSource {
    /// Reads the OBJ file at `path`: a regular file of at most [`MAX_MESH_BYTES`] whose
    /// faces make at most [`MAX_MESH_TRIANGLES`] triangles (counted before anything is
    /// parsed). Bytes that are not UTF-8 are replaced (they can only matter in names and
    /// comments: a number with one does not parse, and its line is named).
    pub fn read(path: &Path) -> Result<ObjSource, String> {
        let name = shorten(&path.to_string_lossy()).into_owned();
        let bytes = crate::scene::read_regular_file(path, MAX_MESH_BYTES)
            .map_err(|e| format!("cannot read OBJ file {name}: {}", crate::limits::io_words(&e)))?;
        // UTF-16 text (a byte-order mark, or a zero byte after the first character) reads
        // as nothing but unknown lines: say what it is instead.
        if let Some(why) = crate::scene::utf16_start(&bytes) {
            return Err(format!("cannot load OBJ file {name}: {why}; save it as UTF-8 or ASCII text"));
        }
        let raw = String::from_utf8_lossy(&bytes);
        // A byte-order mark is no part of the first line (tobj would skip that line).
        let raw = raw.strip_prefix('\u{feff}').unwrap_or(&raw);
        // Lines that end in CR alone (old Mac text, even mixed with CRLF or LF lines) are
        // lines too.
        let raw: std::borrow::Cow<'_, str> = if raw.contains('\r') {
            raw.replace("\r\n", "\n").replace('\r', "\n").into()
        } else {
            raw.into()
        };
        let raw = joined_continuations(&raw);
        let mut text = String::new();
        // Every line is kept with a newline after it, the last one too.
        text.try_reserve_exact(raw.len() + 1).map_err(|_| {
            let e = crate::memory::OutOfMemory { what: crate::memory::Needed::MeshText, bytes: raw.len() };
            format!("cannot load OBJ file {name}: {e}")
        })?;
        let (mut triangles, mut vertices) = (0usize, 0usize);
        let mut unknown: Option<Unknown> = None;
        for (i, line) in raw.split('\n').enumerate() {
            let first = line.split_whitespace().next();
            // A comment after a statement's numbers (`f 1 2 3 # a triangle`): tobj would
            // read `#` as a number. Names (`o`, `g`, `usemtl`) are left whole.
            let line = match line.find('#') {
                Some(at) if matches!(first, Some("v" | "vt" | "vn" | "vp" | "f" | "l" | "p" | "s")) => {
                    &line[..at]
                }
                _ => line,
            };
            if !known(first) {
                match &mut unknown {
                    Some(u) => u.lines += 1,
                    None => {
                        let word = first.unwrap_or_default().to_owned();
                        unknown = Some(Unknown { lines: 1, first_line: i + 1, word });
                    }
                }
            }
            // `v x y z w`: five words (six or seven are `v x y z r g b`, a colour). tobj
            // divides the position by its weight and would blame the vertex it makes of
            // them: the line and its weight are named instead.
            if first == Some("v") && line.split_whitespace().count() == 5 {
                let mut numbers = line.split_whitespace().skip(1).map(|w| w.parse::<f64>().ok());
                let [x, y, z, w]: [Option<f64>; 4] = std::array::from_fn(|_| numbers.next().flatten());
                if let Some(w) = w.filter(|w| !w.is_finite()) {
                    return Err(format!(
                        "cannot load OBJ file {name}: line {}: a vertex has the weight w = {}, got `{}` \
                         (w must be a finite number other than 0, or left out)",
                        i + 1,
                        crate::limits::fmt_number(w),
                        line.trim()
                    ));
                }
                // A finite weight near 0 moves the vertex out of range (w = 0 is tobj's error).
                if let (Some(x), Some(y), Some(z), Some(w)) = (x, y, z, w)
                    && w != 0.0
                {
                    let placed = [x / w, y / w, z / w];
                    if let Some(problem) = placed.into_iter().find_map(|c| crate::limits::coordinate(c).err())
                    {
                        return Err(format!(
                            "cannot load OBJ file {name}: line {}: `{}` is divided by its weight w = {}, \
                             which puts it at {}: a coordinate {problem}",
                            i + 1,
                            shorten(line.trim()),
                            crate::limits::fmt_number(w),
                            crate::limits::fmt_vector(placed)
                        ));
                    }
                }
            }
            if used(first) {
                vertices += usize::from(first == Some("v"));
                text.push_str(line);
                if first == Some("f") {
                    triangles += arguments(line).saturating_sub(2);
                    if triangles > MAX_MESH_TRIANGLES {
                        return Err(format!(
                            "cannot load OBJ file {name}: line {}: the faces so far make more than \
                             {MAX_MESH_TRIANGLES} triangles, the limit for one mesh",
                            i + 1
                        ));
                    }
                }
            }
            text.push('\n');
        }
        Ok(ObjSource { name, text, triangles, vertices, unknown, models: std::cell::OnceCell::new() })
    }

    /// Loads the faces and places them with `transform`. Zero-area triangles are counted
    /// and left out; a vertex that lands outside the coordinate limits is an error.
    pub fn load(&self, transform: &Transform) -> Result<Mesh, String> {
        let fail = |line: Option<usize>, problem: String| match line {
            Some(n) => format!("cannot load OBJ file {}: line {n}: {problem}", self.name),
            None => format!("cannot load OBJ file {}: {problem}", self.name),
        };
        if self.triangles == 0 {
            return Err(fail(None, "it has no faces (no `f` line with three or more vertices)".into()));
        }
        let options = tobj::LoadOptions {
            single_index: false,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        // tobj's arrays grow as `Vec`s do, which abort when memory runs out: room for them
        // (positions as `f64` in its list and in the model, faces of up to four corners,
        // and room to double) is tried first, and given back.
        if self.models.get().is_none() {
            let bytes = self.vertices.saturating_mul(96).saturating_add(self.triangles.saturating_mul(128));
            crate::memory::vec_with_capacity::<u8>(bytes, crate::memory::Needed::MeshParse)
                .map_err(|e| fail(None, e.to_string()))?;
        }
        let models = self
            .models
            .get_or_init(|| {
                let mut reader = std::io::Cursor::new(self.text.as_bytes());
                tobj::load_obj_buf(&mut reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
                    .map(|(models, _)| models)
            })
            .as_ref()
            .map_err(|e| {
                let (line, problem) = self.explain(e);
                fail(line, problem)
            })?;
        let mut triangles =
            crate::memory::vec_with_capacity(self.triangles, crate::memory::Needed::Triangles)
                .map_err(|e| fail(None, e.to_string()))?;
        let mut degenerate = 0;
        let mut number = 0;
        for model in models {
            let positions = &model.mesh.positions;
            let vertex = |i: u32| -> Option<DVec3> {
                let i = usize::try_from(i).ok()?.checked_mul(3)?;
                Some(DVec3::new(*positions.get(i)?, *positions.get(i + 1)?, *positions.get(i + 2)?))
            };
            for face in model.mesh.indices.chunks_exact(3) {
                let mut corners = [DVec3::ZERO; 3];
                for (corner, &index) in corners.iter_mut().zip(face) {
                    let p = vertex(index)
                        .ok_or_else(|| fail(None, "tobj returned a face index out of range".into()))?;
                    let placed = transform.apply(p);
                    if let Some(problem) = (0..3).find_map(|axis| limits::coordinate(placed[axis]).err()) {
                        let at = if placed.to_array().map(f64::to_bits) == p.to_array().map(f64::to_bits) {
                            format!("the vertex {}", fmt_vector(p.to_array()))
                        } else {
                            format!(
                                "the vertex {}, placed at {} by the transform,",
                                fmt_vector(p.to_array()),
                                fmt_vector(placed.to_array())
                            )
                        };
                        let problem = format!("{at} is out of range: a coordinate {problem}");
                        return Err(fail(self.vertex_line(p), problem));
                    }
                    *corner = placed;
                }
                if transform.mirrors() {
                    corners.swap(1, 2);
                }
                let triangle = Triangle { vertices: corners };
                if triangle.normal().is_some() {
                    triangles.push((number, triangle));
                } else {
                    degenerate += 1;
                }
                number += 1;
            }
        }
        if triangles.is_empty() {
            let which = if number == 1 {
                "its one triangle has".to_owned()
            } else {
                format!("all {number} of its triangles have")
            };
            return Err(fail(None, format!("{which} zero area once placed")));
        }
        Ok(Mesh { triangles, degenerate })
    }

    /// The lines of the text, numbered from 1, with their words after the first.
    fn lines_starting(&self, keyword: &'static str) -> impl Iterator<Item = (usize, &str, Vec<&str>)> {
        self.text.split('\n').enumerate().filter_map(move |(i, line)| {
            let mut words = line.split_whitespace();
            (words.next() == Some(keyword)).then(|| (i + 1, line, words.collect()))
        })
    }

    /// The first `v` line whose position is `p` exactly (as `tobj` reads it).
    fn vertex_line(&self, p: DVec3) -> Option<usize> {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        self.lines_starting("v").find_map(|(n, _, words)| {
            let mut xyz = [0.0; 3];
            for (x, w) in xyz.iter_mut().zip(&words) {
                *x = w.parse().ok()?;
            }
            if let [_, _, _, w] = words[..] {
                let w: f64 = w.parse().ok()?;
                xyz = xyz.map(|x| x / w);
            }
            (0..3).all(|i| same(xyz[i], p[i])).then_some(n)
        })
    }

    /// What a `tobj` error means, and the first line that has that problem if one is found.
    fn explain(&self, e: &tobj::LoadError) -> (Option<usize>, String) {
        use tobj::LoadError as E;
        let echo = |line: &str| format!("`{}`", shorten(line.trim()));
        let find = |keyword: &'static str, bad: &dyn Fn(&[&str]) -> bool| {
            self.lines_starting(keyword).find(|(_, _, words)| bad(words)).map(|(n, line, _)| (n, echo(line)))
        };
        let number = |w: &&str| w.parse::<f64>().is_err();
        let (found, what) = match e {
            E::PositionParseError => (
                find("v", &|w| w.len() < 3 || w[..3].iter().any(number) || (w.len() == 4 && number(&w[3]))),
                "a vertex must be `v x y z` with three numbers (and an optional weight w)",
            ),
            E::ScalingByZeroError => (
                find("v", &|w| w.len() == 4 && w[3].parse::<f64>() == Ok(0.0)),
                "a vertex has the weight w = 0",
            ),
            E::ColorParseError => (
                find("v", &|w| w.len() == 5 || w.len() > 6),
                "a vertex must be `v x y z`, `v x y z w` or `v x y z r g b`",
            ),
            // Indices written right but too long for any number: vertices past the end.
            E::FaceParseError
                if self
                    .lines_starting("f")
                    .any(|(_, _, w)| w.iter().any(|t| face_digits(t) && !face_vertex(t))) =>
            {
                return self.out_of_bounds();
            }
            E::FaceParseError => (
                find("f", &|w| w.iter().any(|token| !face_vertex(token))),
                "a face must be `f a b c ...` with whole-number vertex indices (`v`, `v/vt`, `v/vt/vn` or `v//vn`)",
            ),
            E::InvalidPolygon => (find("f", &|w| w.is_empty()), "a face has no vertices"),
            E::FaceVertexOutOfBounds => return self.out_of_bounds(),
            E::FaceColorOutOfBounds => {
                (None, "some vertices have colours (`v x y z r g b`) and others do not: give all or none")
            }
            other => return (None, format!("tobj cannot read it: {other}")),
        };
        match found {
            Some((n, line)) => (Some(n), format!("{what}, got {line}")),
            None => (None, what.to_owned()),
        }
    }

    /// The first face that refers to a vertex the file does not have.
    fn out_of_bounds(&self) -> (Option<usize>, String) {
        let total = self.lines_starting("v").count();
        let mut defined = 0usize;
        for (i, line) in self.text.split('\n').enumerate() {
            let mut words = line.split_whitespace();
            match words.next() {
                Some("v") => defined += 1,
                Some("f") => {
                    let words: Vec<&str> = words.collect();
                    if words.len() < 3 {
                        continue;
                    }
                    for token in words {
                        let index = token.split('/').next().and_then(|v| v.parse::<i64>().ok());
                        let bad = match index {
                            Some(k) if k > 0 => usize::try_from(k).map_or(true, |k| k > total),
                            Some(k) if k < 0 => {
                                usize::try_from(k.unsigned_abs()).map_or(true, |k| k > defined)
                            }
                            _ => true,
                        };
                        if bad {
                            let problem = match index {
                                Some(k) if k < 0 => format!(
                                    "a face refers to vertex {k}, counted back from the {defined} vertices \
                                     defined before it"
                                ),
                                Some(0) => "a face refers to vertex 0 (vertices are numbered from 1)".into(),
                                // Digits too many for any index: a vertex far past the end.
                                None if token
                                    .split('/')
                                    .next()
                                    .map(|v| v.trim_start_matches('-'))
                                    .is_some_and(|v| {
                                        !v.is_empty() && v.bytes().all(|b| b.is_ascii_digit())
                                    }) =>
                                {
                                    format!(
                                        "a face refers to vertex {}, but the file has {total} vertices",
                                        shorten(token.split('/').next().unwrap_or(token))
                                    )
                                }
                                None => format!(
                                    "a face corner `{}` does not start with a vertex number (corners are \
                                     v, v/vt, v//vn or v/vt/vn)",
                                    shorten(token)
                                ),
                                _ => format!(
                                    "a face refers to vertex {}, but the file has {total} vertices",
                                    shorten(token)
                                ),
                            };
                            return (Some(i + 1), format!("{problem}: `{}`", shorten(line.trim())));
                        }
                    }
                }
                _ => {}
            }
        }
        (None, format!("a face refers to a vertex the file does not have (it has {total} vertices)"))
    }
}

/// Whether `token` is a vertex of a face as `tobj` reads it: up to three `/`-separated
/// parts, each empty or a whole number.
/// Whether `token` is written as a face corner (digits, an optional minus, slashes),
/// whatever the size of its numbers.
fn face_digits(token: &str) -> bool {
    let parts: Vec<&str> = token.split('/').collect();
    parts.len() <= 3
        && parts.iter().all(|p| {
            let digits = p.strip_prefix('-').unwrap_or(p);
            p.is_empty() || (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
        })
}

fn face_vertex(token: &str) -> bool {
    let parts: Vec<&str> = token.split('/').collect();
    parts.len() <= 3 && parts.iter().all(|p| p.is_empty() || p.parse::<isize>().is_ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turns_are_exact_and_the_order_is_scale_rotate_translate() {
        let t = Transform {
            scale: DVec3::new(2.0, 1.0, 1.0),
            rotate: DVec3::new(0.0, 0.0, 90.0),
            translate: DVec3::new(0.0, 0.0, 5.0),
        };
        // (1, 0, 0) -> scale (2, 0, 0) -> about z by 90° (0, 2, 0) -> translate (0, 2, 5).
        assert_eq!(t.apply(DVec3::X), DVec3::new(0.0, 2.0, 5.0));
        let x_then_y = Transform { rotate: DVec3::new(90.0, 90.0, 0.0), ..Transform::default() };
        // (0, 1, 0) -> about x: (0, 0, 1) -> about y: (1, 0, 0).
        assert_eq!(x_then_y.apply(DVec3::Y), DVec3::X);
        assert_eq!(sin_cos_degrees(-90.0), (-1.0, 0.0));
        assert!(!t.mirrors() && Transform { scale: DVec3::new(1.0, -1.0, 1.0), ..t }.mirrors());
    }

    #[test]
    fn lines_tobj_would_skip_without_a_word_are_counted() {
        let dir = std::env::temp_dir().join(format!("rayscope-obj-unknown-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        let file = dir.join("typo.obj");
        let text = "# a comment\nv 0 0 0\nvv 1 0 0\nv 1 0 0\nv 0 1 0\n\no part\ng group\ns off\n\
                    vt 0 0\nvn 0 0 1\ncurv 0 1 1 2\nf 1 2 3\n";
        std::fs::write(&file, text).expect("written");
        let source = ObjSource::read(&file).expect("read");
        std::fs::remove_dir_all(&dir).ok();
        let unknown = source.unknown.expect("two unknown lines");
        assert_eq!(unknown, Unknown { lines: 2, first_line: 3, word: "vv".into() });
        let warning = unknown.warning("typo.obj");
        assert!(warning.starts_with("line 3 of typo.obj starts with `vv`"), "{warning}");
        assert!(warning.contains("; it and 1 more like it were skipped"), "{warning}");
        let one = Unknown { lines: 1, first_line: 7, word: "\u{feff}v".into() }.warning("bom.obj");
        assert!(one.contains("; it was skipped") && !one.contains('\u{feff}'), "{one}");
        assert!(known(Some("#no space")) && known(None) && known(Some("usemtl")));
        assert!(!known(Some("V")) && !known(Some("cstype")));
    }

    #[test]
    fn face_vertices_are_read_as_tobj_reads_them() {
        for ok in ["1", "-1", "1/2", "1//3", "1/2/3"] {
            assert!(face_vertex(ok), "{ok}");
        }
        for bad in ["1.5", "a", "1/2/3/4", "1/x"] {
            assert!(!face_vertex(bad), "{bad}");
        }
    }
}
