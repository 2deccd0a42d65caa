//! Every limit rayscope enforces, in one place, and the checks that enforce them.
//!
//! Scene validation, the command line and the app all call these functions, so a limit is
//! stated once and its error reads the same everywhere. Each check returns the value, or a
//! message that says what was expected and what was given ("must be between 1 and 16384
//! pixels, got 0"); the caller prefixes where the value came from (`--width`,
//! `camera.width`, …). The README's "Limits" section lists them all.

/// Largest image side, in pixels (render, trace, bench, the app).
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// Deepest recursion (`max_depth`).
pub const MAX_DEPTH: u32 = 64;
/// Most samples per pixel.
pub const MAX_SAMPLES: u32 = 16384;
/// Most worker threads (`--threads`).
pub const MAX_THREADS: usize = 1024;
/// Most timed runs per `bench` measurement.
pub const MAX_BENCH_RUNS: usize = 1000;
/// Smallest diagram side, in pixels (room for the legend and a caption).
pub const MIN_DIAGRAM_SIDE: u32 = 64;
/// Largest diagram side, in pixels.
pub const MAX_DIAGRAM_SIDE: u32 = 8192;
/// The widest slide `diagram --side-by-side` draws: the render, scaled to the diagram's
/// height, and the diagram beside it.
pub const MAX_SLIDE_WIDTH: u32 = 16384;
/// Longest object, material, light or scene name, in characters.
pub const MAX_NAME_CHARS: usize = 200;
/// Most problems (or warnings) listed for one scene; the rest are counted.
pub const MAX_DIAGNOSTICS: usize = 100;
/// Largest scene file read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 64 * 1024 * 1024;
/// Most cells of a uniform grid along one axis.
pub const MAX_GRID_RESOLUTION: u32 = crate::accel::grid::MAX_RESOLUTION;

/// Largest lesson file read, in bytes.
pub const MAX_LESSON_BYTES: u64 = 4 * 1024 * 1024;
/// Most steps in one lesson: each is a slide, and an exported deck holds them all.
pub const MAX_LESSON_STEPS: usize = 500;
/// Largest environment image file read, in bytes.
pub const MAX_ENVIRONMENT_BYTES: u64 = 256 * 1024 * 1024;
/// Largest OBJ file of a mesh read, in bytes.
pub const MAX_MESH_BYTES: u64 = 256 * 1024 * 1024;
/// Most triangles in one mesh (after its polygons are split into triangles).
pub const MAX_MESH_TRIANGLES: usize = 2_000_000;
/// Most mesh triangles in one scene, over all its meshes (each triangle is an object of
/// about 200 bytes, with its share of the bounding volume hierarchy).
pub const MAX_SCENE_MESH_TRIANGLES: usize = 4_000_000;
/// Largest magnitude of a mesh's `scale` factors (each must also be non-zero).
pub const MAX_MESH_SCALE: f64 = 1e9;
/// Most texels in an environment image (width × height), checked against the file's
/// header before anything is decoded: 8192 × 4096.
pub const MAX_ENVIRONMENT_TEXELS: u64 = 8192 * 4096;
/// Largest magnitude of a coordinate, a distance, a radius or a vector component.
pub const MAX_COORDINATE: f64 = 1e9;
/// Most point lights given a light buffer (the first ones in the file); the shadow rays of
/// the rest walk the hierarchy. Each buffer holds up to some entries per object, so a scene
/// of thousands of lights would otherwise hold thousands of copies of its objects' lists.
pub const MAX_LIGHT_BUFFERS: usize = 8;
/// Largest colour component, light intensity or environment intensity.
pub const MAX_RADIANCE: f64 = 1e6;
/// Largest material coefficient (ambient, diffuse, specular).
pub const MAX_COEFFICIENT: f64 = 1e3;
/// Largest Phong exponent (`shininess`).
pub const MAX_SHININESS: f64 = 1e6;
/// Largest index of refraction.
pub const MAX_IOR: f64 = 100.0;
/// Largest shutter time magnitude.
pub const MAX_TIME: f64 = 1e9;
/// The rays one pixel may trace for each of its samples when the scene does not set
/// `settings.ray_budget`: a Whitted tree of depth 5 with a few lights needs a few hundred.
pub const DEFAULT_RAYS_PER_SAMPLE: u64 = 4096;
/// Largest `settings.ray_budget`.
pub const MAX_RAY_BUDGET: u64 = 100_000_000;

/// The other side of an image whose side `a` is given, by the aspect ratio `a0 : b0` of
/// the scene (`b0` is the other side of the scene's image), rounded to the nearest pixel
/// and at least 1. `Err` with the side it would be, past [`MAX_IMAGE_SIDE`]: an error, not
/// a silently squashed image.
pub fn side_by_aspect(a: u32, b0: u32, a0: u32) -> Result<u32, u64> {
    let side = ((u64::from(a) * u64::from(b0) + u64::from(a0) / 2) / u64::from(a0).max(1)).max(1);
    u32::try_from(side).ok().filter(|&s| s <= MAX_IMAGE_SIDE).ok_or(side)
}

/// Camera rays past which a render is warned about before it starts: at the few million
/// rays a second a core traces, ten billion is most of an hour on two cores.
pub const LONG_RENDER_CAMERA_RAYS: u64 = 10_000_000_000;

/// A warning for a legal but very long render: `width × height × samples` camera rays, if
/// that is more than [`LONG_RENDER_CAMERA_RAYS`], with how long that takes at
/// 5 million rays a second on `threads` threads (a rough figure; shadow and reflected rays
/// only add to it). `None` for renders of ordinary size.
#[must_use]
pub fn long_render_warning(width: u32, height: u32, samples: u32, threads: usize) -> Option<String> {
    let rays = u64::from(width) * u64::from(height) * u64::from(samples);
    if rays <= LONG_RENDER_CAMERA_RAYS {
        return None;
    }
    let seconds = rays as f64 / (5e6 * threads.max(1) as f64);
    let time = if seconds < 2.0 * 3600.0 {
        format!("{:.0} minutes", seconds / 60.0)
    } else if seconds < 2.0 * 86400.0 {
        format!("{:.0} hours", seconds / 3600.0)
    } else {
        format!("{:.0} days", seconds / 86400.0)
    };
    Some(format!(
        "{width}x{height} pixels at {} make {rays:.3e} camera rays before any shadow or reflected \
         ray: at least {time} on {}; lower the size or the samples per pixel for a quicker look",
        counted(samples, "sample"),
        counted(threads.max(1) as u64, "thread"),
        rays = rays as f64
    ))
}

fn between<T: PartialOrd + std::fmt::Display>(value: T, min: T, max: T, unit: &str) -> Result<T, String> {
    if value < min || value > max {
        Err(format!("must be between {min} and {max}{unit}, got {value}"))
    } else {
        Ok(value)
    }
}

/// One side of a rendered image.
pub fn image_side(value: u32) -> Result<u32, String> {
    between(value, 1, MAX_IMAGE_SIDE, " pixels")
}

/// One side of a diagram.
pub fn diagram_side(value: u32) -> Result<u32, String> {
    between(value, MIN_DIAGRAM_SIDE, MAX_DIAGRAM_SIDE, " pixels")
}

/// The recursion depth limit.
pub fn max_depth(value: u32) -> Result<u32, String> {
    between(value, 0, MAX_DEPTH, "")
}

/// Samples per pixel.
pub fn samples(value: u32) -> Result<u32, String> {
    between(value, 1, MAX_SAMPLES, "")
}

/// Samples an adaptive pixel takes before its first error estimate: `[2, MAX_SAMPLES]` (one
/// sample has no spread to estimate).
pub fn min_samples(value: u32) -> Result<u32, String> {
    between(value, 2, MAX_SAMPLES, "")
}

/// Most shadow rays per area light, or glossy rays, from one hit.
pub const MAX_RAYS_PER_HIT: u32 = 256;

/// `light_samples` or `glossy_samples`: `[1, MAX_RAYS_PER_HIT]`.
pub fn rays_per_hit(value: u32) -> Result<u32, String> {
    between(value, 1, MAX_RAYS_PER_HIT, "")
}

/// Largest adaptive-sampling tolerance (a standard error in linear colour; far above any
/// pixel's).
pub const MAX_TOLERANCE: f64 = 1e3;

/// An adaptive-sampling tolerance: `(0, MAX_TOLERANCE]`.
pub fn tolerance(x: f64) -> Result<f64, String> {
    up_to(x, MAX_TOLERANCE, true, "")
}

/// Cells of a uniform grid along one axis.
pub fn grid_resolution(value: u32) -> Result<u32, String> {
    between(value, 1, MAX_GRID_RESOLUTION, "")
}

/// Worker threads.
pub fn threads(value: usize) -> Result<usize, String> {
    between(value, 1, MAX_THREADS, "")
}

/// Timed runs of a benchmark.
pub fn bench_runs(value: usize) -> Result<usize, String> {
    between(value, 1, MAX_BENCH_RUNS, "")
}

/// The per-pixel ray budget when the scene sets none: [`DEFAULT_RAYS_PER_SAMPLE`] for each
/// sample.
#[must_use]
pub fn default_ray_budget(samples_per_pixel: u32) -> u64 {
    (DEFAULT_RAYS_PER_SAMPLE * u64::from(samples_per_pixel.max(1))).min(MAX_RAY_BUDGET)
}

/// The per-pixel ray budget.
pub fn ray_budget(value: u64) -> Result<u64, String> {
    between(value, 1, MAX_RAY_BUDGET, " rays")
}

/// A name shown by the debugger: not empty, at most [`MAX_NAME_CHARS`] characters, no
/// control characters (names are printed to terminals, where an escape sequence would be
/// obeyed, and drawn in the app), and none of the [`is_hidden`] ones, which would let two
/// names that differ look the same.
pub fn name(value: &str) -> Result<&str, String> {
    let chars = value.chars().count();
    if chars > MAX_NAME_CHARS {
        return Err(format!("must be at most {MAX_NAME_CHARS} characters, got {chars}"));
    }
    if value.trim().is_empty() {
        return Err("must not be empty or only spaces (leave the name out instead)".into());
    }
    if let Some((i, c)) = value.chars().enumerate().find(|(_, c)| c.is_control()) {
        return Err(format!(
            "must not contain control characters; character {} is U+{:04X}",
            i + 1,
            u32::from(c)
        ));
    }
    let chars: Vec<char> = value.chars().collect();
    if let Some((i, &c)) =
        chars.iter().enumerate().find(|&(i, &c)| is_hidden(c) || is_idle_selector(&chars, i))
    {
        return Err(format!(
            "must not contain invisible or direction-changing characters; character {} is \
             U+{:04X}, which would make the name look like another one",
            i + 1,
            u32::from(c)
        ));
    }
    Ok(value)
}

/// Characters that print as nothing, break the line, or reorder the text around them:
/// the zero-width space, word joiner and byte-order mark, the soft hyphen, the invisible
/// operators and the deprecated format controls, the combining grapheme joiner, the
/// Mongolian vowel separator, the Hangul fillers, the line and paragraph separators, and
/// the bidirectional marks, embeddings, overrides and isolates; also the Khmer inherent
/// vowels, the Mongolian variation selectors, the variation selectors other than the text
/// and emoji ones (U+FE0E, U+FE0F: see [`name`]), the musical and shorthand format
/// controls, the tag characters and the rest of plane 14, and the blank braille pattern.
/// Two names that differ only by one of these look the same, and a message that echoes one
/// can show its text in another order than the file's. (The zero-width joiner and
/// non-joiner are allowed: emoji sequences and several scripts need them.)
#[must_use]
pub fn is_hidden(c: char) -> bool {
    matches!(
        c,
        '\u{00AD}' | '\u{034F}' | '\u{061C}' | '\u{115F}' | '\u{1160}'
            | '\u{17B4}' | '\u{17B5}'
            | '\u{180B}'..='\u{180F}'
            | '\u{200B}' | '\u{200E}' | '\u{200F}'
            | '\u{2028}'..='\u{202E}'
            | '\u{2060}'..='\u{2064}'
            | '\u{2066}'..='\u{206F}'
            | '\u{2800}' | '\u{3164}'
            | '\u{FE00}'..='\u{FE0D}'
            | '\u{FEFF}' | '\u{FFA0}' | '\u{FFF0}'..='\u{FFF8}'
            | '\u{1BCA0}'..='\u{1BCA3}'
            | '\u{1D173}'..='\u{1D17A}'
            | '\u{E0000}'..='\u{E0FFF}'
    )
}

/// Whether the text or emoji variation selector at `chars[i]` changes nothing visible: it
/// follows an ASCII character (or nothing) and does not make a keycap (`1`, U+FE0F,
/// U+20E3). After an emoji or another symbol it picks how that is drawn, and is allowed.
fn is_idle_selector(chars: &[char], i: usize) -> bool {
    matches!(chars[i], '\u{FE0E}' | '\u{FE0F}')
        && i.checked_sub(1).is_none_or(|p| chars[p].is_ascii())
        && chars.get(i + 1) != Some(&'\u{20E3}')
}

/// Hits farther along a ray than this are ignored. With every coordinate within
/// [`MAX_COORDINATE`] a real hit is far closer; only a surface nearly parallel to a ray
/// (a plane tilted by 1e-300) meets it farther, and a point so far out would overflow what
/// is computed from it. Each bounce moves at most this far, so no point of a ray tree,
/// even 64 bounces deep, is farther from the origin than about 10³².
pub const MAX_RAY_DISTANCE: f64 = 1e30;
/// Smallest length of a direction (`camera.up`, a plane's `normal`): a shorter vector
/// cannot be normalised reliably.
pub const MIN_DIRECTION_LENGTH: f64 = 1e-100;
/// The vertical field of view is less than this, in degrees (and more than 0).
pub const MAX_FOV_DEGREES: f64 = 180.0;
/// Smallest index of refraction (`1 / MAX_IOR`, so that every ratio of two indices stays
/// within `[1/10⁴, 10⁴]`).
pub const MIN_IOR: f64 = 1.0 / MAX_IOR;
/// Largest environment rotation magnitude, in degrees.
pub const MAX_ROTATION_DEGREES: f64 = 360.0;
/// Longest piece of user text (a name, a field) echoed in a message, in characters;
/// longer ones are shortened by [`shorten`].
pub const MAX_ECHO_CHARS: usize = 60;
/// Most names listed in one message (the known materials, say).
pub const MAX_LISTED_NAMES: usize = 12;

/// A number as messages print it: the shortest text that reads back as the same `f64`,
/// in exponent form when that is much shorter (`1e308`, `1.5e-12`, but `200` and `0.001`).
#[must_use]
pub fn fmt_number(x: f64) -> String {
    shorter(format!("{x}"), format!("{x:e}"), x.is_finite() && x != 0.0)
}

/// [`fmt_number`] for a stored `f32` (a texel of a map): the shortest text that reads back
/// as the same `f32` (`1.6947657e38`, not the 39 digits of its `f64` value).
#[must_use]
pub fn fmt_f32(x: f32) -> String {
    shorter(format!("{x}"), format!("{x:e}"), x.is_finite() && x != 0.0)
}

/// The plain form, or the exponent form when that is much shorter and the number is finite
/// and not zero.
fn shorter(plain: String, exponent: String, finite_non_zero: bool) -> String {
    if finite_non_zero && exponent.len() + 3 <= plain.len() { exponent } else { plain }
}

/// Three numbers as messages print them: `[x, y, z]`.
#[must_use]
pub fn fmt_vector(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", fmt_number(v[0]), fmt_number(v[1]), fmt_number(v[2]))
}

/// `text` with its control characters and [`is_hidden`] ones written as escapes
/// (`\u{1b}`, `\u{202e}`), and otherwise whole: for text that does not come from the
/// user's typing, such as a file name found on disk, before it is printed or shown.
#[must_use]
pub fn escaped(text: &str) -> std::borrow::Cow<'_, str> {
    let escape = |c: char| c.is_control() || is_hidden(c);
    if text.chars().any(escape) {
        text.chars().map(|c| if escape(c) { c.escape_unicode().to_string() } else { c.to_string() }).collect()
    } else {
        text.into()
    }
}

/// A path as messages show it: [`escaped`], since a file's name can hold anything but `/`
/// and NUL.
#[must_use]
pub fn shown_path(path: &std::path::Path) -> String {
    escaped(&path.display().to_string()).into_owned()
}

/// User text as messages echo it: itself if short, else its first [`MAX_ECHO_CHARS`]
/// characters, `…` and the full length. Control characters and [`is_hidden`] ones are
/// written as escapes (`\u{1b}`, `\u{202e}`), so that text from a file can neither send a
/// terminal an escape sequence nor reorder the message it is quoted in.
#[must_use]
pub fn shorten(text: &str) -> std::borrow::Cow<'_, str> {
    let cut = text.char_indices().nth(MAX_ECHO_CHARS).map(|(cut, _)| cut);
    let shown = escaped(&text[..cut.unwrap_or(text.len())]);
    match cut {
        None => shown,
        Some(_) => std::borrow::Cow::Owned(format!("{shown}… ({} characters)", text.chars().count())),
    }
}

/// Names as messages list them: shortened, comma-separated, at most [`MAX_LISTED_NAMES`]
/// of them and then how many more there are.
#[must_use]
pub fn fmt_names<'a>(names: impl ExactSizeIterator<Item = &'a str>) -> String {
    let total = names.len();
    let mut out: Vec<String> = names.take(MAX_LISTED_NAMES).map(|n| shorten(n).into_owned()).collect();
    if total > MAX_LISTED_NAMES {
        out.push(format!("and {} more", total - MAX_LISTED_NAMES));
    }
    out.join(", ")
}

fn finite(x: f64) -> Result<f64, String> {
    if x.is_finite() { Ok(x) } else { Err(format!("must be a finite number, got {}", fmt_number(x))) }
}

fn float_between(x: f64, min: f64, max: f64, unit: &str) -> Result<f64, String> {
    if finite(x)? < min || x > max {
        Err(format!(
            "must be between {} and {}{unit}, got {}",
            fmt_number(min),
            fmt_number(max),
            fmt_number(x)
        ))
    } else {
        Ok(x)
    }
}

/// `x` in `(0, max]` (`positive`) or `[0, max]`, worded as "must be > 0" or "must be ≥ 0"
/// below and "must be at most …" above; `what` is prefixed ("colour components ").
fn up_to(x: f64, max: f64, positive: bool, what: &str) -> Result<f64, String> {
    let x = finite(x)?;
    if positive && x <= 0.0 {
        Err(format!("{what}must be > 0, got {}", fmt_number(x)))
    } else if x < 0.0 {
        Err(format!("{what}must be ≥ 0, got {}", fmt_number(x)))
    } else if x > max {
        Err(format!("{what}must be at most {}, got {}", fmt_number(max), fmt_number(x)))
    } else {
        Ok(x)
    }
}

/// A coordinate or a vector component: `[-MAX_COORDINATE, MAX_COORDINATE]`.
pub fn coordinate(x: f64) -> Result<f64, String> {
    float_between(x, -MAX_COORDINATE, MAX_COORDINATE, "")
}

/// A radius or a distance that must be positive: `(0, MAX_COORDINATE]`.
pub fn positive_length(x: f64) -> Result<f64, String> {
    up_to(x, MAX_COORDINATE, true, "")
}

/// A length that may be zero (the aperture): `[0, MAX_COORDINATE]`.
pub fn length(x: f64) -> Result<f64, String> {
    up_to(x, MAX_COORDINATE, false, "")
}

/// A colour component (background, light and material colours): `[0, MAX_RADIANCE]`.
pub fn colour_component(x: f64) -> Result<f64, String> {
    up_to(x, MAX_RADIANCE, false, "colour components ")
}

/// A light's or the environment's intensity: `[0, MAX_RADIANCE]`.
pub fn intensity(x: f64) -> Result<f64, String> {
    up_to(x, MAX_RADIANCE, false, "")
}

/// A material's ambient, diffuse or specular coefficient: `[0, MAX_COEFFICIENT]`.
pub fn coefficient(x: f64) -> Result<f64, String> {
    up_to(x, MAX_COEFFICIENT, false, "")
}

/// The Phong exponent: `[0, MAX_SHININESS]`.
pub fn shininess(x: f64) -> Result<f64, String> {
    up_to(x, MAX_SHININESS, false, "")
}

/// A weight or fraction (reflective, transparency, roughness, cutoff): `[0, 1]`.
pub fn fraction(x: f64) -> Result<f64, String> {
    float_between(x, 0.0, 1.0, "")
}

/// An index of refraction: `[MIN_IOR, MAX_IOR]`.
pub fn ior(x: f64) -> Result<f64, String> {
    float_between(x, MIN_IOR, MAX_IOR, "")
}

/// A shutter time: `[-MAX_TIME, MAX_TIME]`.
pub fn time(x: f64) -> Result<f64, String> {
    float_between(x, -MAX_TIME, MAX_TIME, "")
}

/// The vertical field of view: `(0, MAX_FOV_DEGREES)`, both ends excluded (its tangent
/// stays finite).
pub fn fov(x: f64) -> Result<f64, String> {
    if finite(x)? <= 0.0 || x >= MAX_FOV_DEGREES {
        Err(format!(
            "must be more than 0 and less than {} degrees, got {}",
            fmt_number(MAX_FOV_DEGREES),
            fmt_number(x)
        ))
    } else {
        Ok(x)
    }
}

/// The environment's rotation: `[-MAX_ROTATION_DEGREES, MAX_ROTATION_DEGREES]`.
pub fn rotation(x: f64) -> Result<f64, String> {
    float_between(x, -MAX_ROTATION_DEGREES, MAX_ROTATION_DEGREES, " degrees")
}

/// The size of a file about to be read, against the limit `max` for its kind.
pub fn file_size(bytes: u64, max: u64) -> Result<u64, String> {
    if bytes > max {
        let mib = if max >= 1 << 20 { format!(" ({} MiB)", max >> 20) } else { String::new() };
        Err(format!("too large: {bytes} bytes, the limit is {max} bytes{mib}"))
    } else {
        Ok(bytes)
    }
}

/// One factor of a mesh's `scale`: non-zero, magnitude at most [`MAX_MESH_SCALE`].
pub fn mesh_scale(x: f64) -> Result<f64, String> {
    if finite(x)? == 0.0 {
        Err("must be non-zero, got 0".into())
    } else if x.abs() > MAX_MESH_SCALE {
        Err(format!(
            "must be between {} and {}, got {}",
            fmt_number(-MAX_MESH_SCALE),
            fmt_number(MAX_MESH_SCALE),
            fmt_number(x)
        ))
    } else {
        Ok(x)
    }
}

/// The triangles of one mesh: at most [`MAX_MESH_TRIANGLES`].
pub fn mesh_triangles(count: usize) -> Result<usize, String> {
    if count > MAX_MESH_TRIANGLES {
        Err(format!("it has {count} triangles, more than the limit of {MAX_MESH_TRIANGLES} for one mesh"))
    } else {
        Ok(count)
    }
}

/// An environment image's size, from its header: at most [`MAX_ENVIRONMENT_TEXELS`].
pub fn environment_texels(width: u32, height: u32) -> Result<u64, String> {
    let texels = u64::from(width) * u64::from(height);
    if width == 0 || height == 0 {
        Err(format!("the image is {width} × {height} texels: it has no texels"))
    } else if texels > MAX_ENVIRONMENT_TEXELS {
        Err(format!(
            "the image is {width} × {height} = {texels} texels, more than the limit of \
             {MAX_ENVIRONMENT_TEXELS} texels in all (as many as 8192 × 4096; either side may be longer)"
        ))
    } else {
        Ok(texels)
    }
}

/// The one of `candidates` that `word` is likeliest a typo of, with its edit distance (case
/// ignored, a swap of neighbours one edit): at most two edits, and fewer than `word` has
/// letters (`x` is no typo of `y`). Distance 0 is the same word in another case.
#[must_use]
pub fn likely_typo<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<(usize, &'a str)> {
    let lower = word.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(&lower, &c.to_lowercase()), c))
        .min_by_key(|(d, _)| *d)
        .filter(|(d, _)| *d <= 2 && *d < word.chars().count())
}

/// `bytes` in the largest decimal unit that keeps it at least 1, with one decimal
/// ("3.2 GB").
#[must_use]
pub fn fmt_bytes(bytes: u128) -> String {
    const UNITS: [&str; 8] = ["bytes", "kB", "MB", "GB", "TB", "PB", "EB", "ZB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 { format!("{bytes} bytes") } else { format!("{value:.1} {}", UNITS[unit]) }
}

/// `n` and the noun, plural unless `n` is 1: `1 ray`, `2 rays`, `3 boxes`.
#[must_use]
pub fn counted(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    format!("{n} {}", noun_for(n, noun))
}

/// The noun alone, plural unless `n` is 1: `ray`, `rays`, `boxes` (for a list after it).
#[must_use]
pub fn noun_for(n: impl Into<u64>, noun: &str) -> String {
    match n.into() {
        1 => noun.to_string(),
        _ if noun.ends_with('x') || noun.ends_with('s') => format!("{noun}es"),
        _ => format!("{noun}s"),
    }
}

/// Which samples a pixel of `count` samples has, for an error about one it lacks.
#[must_use]
pub fn sample_range(count: usize) -> String {
    match count {
        0 => "this pixel has no samples".into(),
        1 => "this pixel has only sample 0 (1 sample per pixel)".into(),
        n => format!("this pixel has samples 0 to {} ({n} per pixel)", n - 1),
    }
}

/// What the system said about a file, in words: `no such file` rather than `No such file
/// or directory (os error 2)`. Errors made by rayscope itself keep their message.
#[must_use]
pub fn io_words(e: &std::io::Error) -> String {
    use std::io::ErrorKind;
    match e.kind() {
        ErrorKind::NotFound => return "no such file or folder".into(),
        ErrorKind::PermissionDenied => return "permission denied".into(),
        ErrorKind::IsADirectory => return "it is a folder".into(),
        ErrorKind::NotADirectory => return "a part of its path is not a folder".into(),
        ErrorKind::StorageFull => return "the disk is full".into(),
        ErrorKind::ReadOnlyFilesystem => return "the file system is read-only".into(),
        _ => {}
    }
    let text = e.to_string();
    let text = match (e.raw_os_error(), text.rfind(" (os error ")) {
        (Some(_), Some(at)) => &text[..at],
        _ => &text,
    };
    let mut chars = text.chars();
    match chars.next() {
        // The system's sentence-case message, lower-cased to follow a colon.
        Some(first) if e.raw_os_error().is_some() => first.to_lowercase().chain(chars).collect(),
        _ => text.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn system_errors_are_put_in_words() {
        use std::io::{Error, ErrorKind};
        assert_eq!(io_words(&Error::from_raw_os_error(2)), "no such file or folder");
        assert_eq!(io_words(&Error::from(ErrorKind::PermissionDenied)), "permission denied");
        // EIO: the system's words, without the error number, lower-cased.
        assert_eq!(io_words(&Error::from_raw_os_error(5)), "input/output error");
        assert_eq!(
            io_words(&Error::other("not a regular file (a directory)")),
            "not a regular file (a directory)"
        );
    }

    #[test]
    fn counts_and_sample_ranges_read_as_english() {
        assert_eq!(counted(1u32, "ray"), "1 ray");
        assert_eq!(counted(0u32, "ray"), "0 rays");
        assert_eq!(counted(14u64, "event"), "14 events");
        assert_eq!(counted(2u32, "box"), "2 boxes");
        assert_eq!(counted(1u32, "box"), "1 box");
        assert_eq!(noun_for(3u32, "area light"), "area lights");
        assert_eq!(noun_for(1u32, "area light"), "area light");
        assert_eq!(sample_range(1), "this pixel has only sample 0 (1 sample per pixel)");
        assert_eq!(sample_range(4), "this pixel has samples 0 to 3 (4 per pixel)");
    }

    use super::*;

    #[test]
    fn only_renders_of_more_than_ten_billion_camera_rays_are_warned_about() {
        // 4K at 256 samples: 2.1e9 camera rays, a long but ordinary render.
        assert_eq!(long_render_warning(3840, 2160, 256, 2), None);
        let w = long_render_warning(16384, 16384, 16384, 2).expect("4.4e12 camera rays");
        assert!(w.contains("4.398e12 camera rays") && w.contains("5 days on 2 threads"), "{w}");
        let w = long_render_warning(10_000, 10_000, 101, 1).expect("just past the limit");
        assert!(w.contains("34 minutes on 1 thread"), "{w}");
    }

    #[test]
    fn each_check_accepts_its_range_and_names_it_otherwise() {
        assert_eq!(image_side(1), Ok(1));
        assert_eq!(image_side(MAX_IMAGE_SIDE), Ok(MAX_IMAGE_SIDE));
        assert_eq!(image_side(0).unwrap_err(), "must be between 1 and 16384 pixels, got 0");
        assert!(image_side(MAX_IMAGE_SIDE + 1).is_err());
        assert!(samples(0).is_err() && samples(MAX_SAMPLES + 1).is_err() && samples(4).is_ok());
        assert!(threads(0).is_err() && threads(100_000).is_err() && threads(2).is_ok());
        assert!(max_depth(MAX_DEPTH).is_ok() && max_depth(MAX_DEPTH + 1).is_err());
        assert!(ray_budget(0).is_err() && ray_budget(default_ray_budget(MAX_SAMPLES)).is_ok());
        assert!(diagram_side(8).is_err() && diagram_side(1280).is_ok());
    }

    #[test]
    fn names_are_counted_in_characters() {
        assert!(name(&"é".repeat(MAX_NAME_CHARS)).is_ok());
        assert_eq!(
            name(&"x".repeat(MAX_NAME_CHARS + 1)).unwrap_err(),
            "must be at most 200 characters, got 201"
        );
    }

    #[test]
    fn names_that_would_look_like_others_are_refused_and_echoed_escaped() {
        // A zero-width space makes "gla​ss" print as "glass"; U+202E reverses what follows.
        let err = name("gla\u{200B}ss").unwrap_err();
        assert!(err.contains("character 4 is U+200B"), "{err}");
        assert!(name("evil\u{202E}txt").unwrap_err().contains("U+202E"));
        for hidden in ['\u{FEFF}', '\u{00AD}', '\u{202A}', '\u{2069}', '\u{061C}', '\u{2028}', '\u{3164}'] {
            assert!(name(&format!("gla{hidden}ss")).is_err(), "U+{:04X}", u32::from(hidden));
        }
        // Default-ignorable and blank characters a name may not hide either.
        for hidden in [
            '\u{E0041}',
            '\u{E0100}',
            '\u{FE00}',
            '\u{17B4}',
            '\u{180B}',
            '\u{1D173}',
            '\u{2800}',
            '\u{1BCA0}',
        ] {
            assert!(name(&format!("ball{hidden}")).is_err(), "U+{:04X}", u32::from(hidden));
            assert!(shorten(&format!("ball{hidden}")).contains("\\u{"), "U+{:04X}", u32::from(hidden));
        }
        // The emoji selector changes nothing after a letter, but picks how an emoji or a
        // keycap is drawn.
        assert!(name("ball\u{FE0F}").unwrap_err().contains("character 5 is U+FE0F"));
        assert!(name("\u{FE0F}ball").is_err());
        assert!(name("\u{2764}\u{FE0F} ball").is_ok());
        assert!(name("1\u{FE0F}\u{20E3} ball").is_ok());
        // Joiners are part of emoji and of several scripts.
        assert!(name("👩\u{200D}🔬 lab").is_ok());
        assert!(name("نامه\u{200C}ای").is_ok());
        assert_eq!(shorten("a\u{202E}b"), "a\\u{202e}b");
        assert_eq!(shorten("a\u{1b}[31mb"), "a\\u{1b}[31mb");
    }

    #[test]
    fn texel_values_in_messages_are_short_and_exact() {
        let huge = f32::from_bits(0x7eff_0000);
        assert_eq!(fmt_f32(huge), "1.6947657e38");
        assert_eq!(fmt_f32(huge).parse::<f32>(), Ok(huge));
        assert_eq!(fmt_f32(2.5), "2.5");
        assert_eq!(fmt_f32(f32::NAN), "NaN");
        assert_eq!(fmt_f32(1e-7), "1e-7");
    }

    #[test]
    fn numbers_print_short_and_exact() {
        assert_eq!(fmt_number(1e308), "1e308");
        assert_eq!(fmt_number(1.5e-12), "1.5e-12");
        assert_eq!(fmt_number(-1.0), "-1");
        assert_eq!(fmt_number(200.0), "200");
        assert_eq!(fmt_number(1000.0), "1000");
        assert_eq!(fmt_number(0.001), "0.001");
        assert_eq!(fmt_number(1e9), "1e9");
        assert_eq!(fmt_number(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(fmt_number(f64::NAN), "NaN");
        assert_eq!(fmt_vector([0.0, 2.0, -1e-300]), "[0, 2, -1e-300]");
        for x in [1e308, 1.5e-12, 123_456_789.125, 5e-324, -0.0] {
            assert_eq!(fmt_number(x).parse::<f64>().map(f64::to_bits), Ok(x.to_bits()));
        }
    }

    #[test]
    fn long_text_is_shortened_with_its_length() {
        assert_eq!(shorten("glass"), "glass");
        let long = "é".repeat(1_000_000);
        let short = shorten(&long);
        assert!(short.chars().count() < MAX_ECHO_CHARS + 30, "{short}");
        assert!(short.ends_with("… (1000000 characters)"), "{short}");
        let names: Vec<String> = (0..20).map(|i| format!("m{i}")).collect();
        assert!(fmt_names(names.iter().map(String::as_str)).ends_with("m11, and 8 more"));
    }

    #[test]
    fn magnitudes_are_bounded_with_messages_that_say_how() {
        assert_eq!(coordinate(1e200).unwrap_err(), "must be between -1e9 and 1e9, got 1e200");
        assert_eq!(positive_length(-1.0).unwrap_err(), "must be > 0, got -1");
        assert_eq!(intensity(1e308).unwrap_err(), "must be at most 1e6, got 1e308");
        assert_eq!(colour_component(-0.5).unwrap_err(), "colour components must be ≥ 0, got -0.5");
        assert_eq!(fov(f64::INFINITY).unwrap_err(), "must be a finite number, got inf");
        assert_eq!(fov(180.0).unwrap_err(), "must be more than 0 and less than 180 degrees, got 180");
        assert!(fov(0.0).is_err() && fov(5e-324).is_ok() && fov(180f64.next_down()).is_ok());
        assert_eq!(ior(0.0).unwrap_err(), "must be between 0.01 and 100, got 0");
        assert!(fraction(1.0).is_ok() && fraction(1.5).is_err() && time(-MAX_TIME).is_ok());
        assert!(environment_texels(65535, 65535).unwrap_err().contains("4294836225 texels"));
        assert!(environment_texels(8192, 4096).is_ok() && environment_texels(0, 4).is_err());
        assert!(file_size(MAX_SCENE_BYTES + 1, MAX_SCENE_BYTES).unwrap_err().contains("64 MiB"));
        assert_eq!(mesh_scale(0.0).unwrap_err(), "must be non-zero, got 0");
        assert_eq!(mesh_scale(-2e9).unwrap_err(), "must be between -1e9 and 1e9, got -2e9");
        assert!(mesh_scale(-0.5).is_ok() && mesh_scale(f64::NAN).is_err());
        assert!(mesh_triangles(MAX_MESH_TRIANGLES).is_ok());
        assert!(mesh_triangles(MAX_MESH_TRIANGLES + 1).unwrap_err().contains("2000000"));
    }
}
