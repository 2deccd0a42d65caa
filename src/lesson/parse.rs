//! Reading a lesson file: front matter, steps, settings, narration, question and answer.
//! Every piece keeps its 1-based line number, so errors can name where they are.

use super::anchor::Anchor;
use super::{Lesson, LessonError, LessonStep, Lights, Spanned, StepSettings, Text};
use crate::diagram::PlaneChoice;
use crate::sampling::Sampler;
use std::path::Path;

/// Settings a step may give.
const KEYS: &[&str] = &[
    "scene",
    "pixel",
    "sample",
    "plane",
    "max_depth",
    "spp",
    "sampler",
    "width",
    "height",
    "lights",
    "show",
    "highlight",
    "predict",
    "accel",
];

/// Parses a whole lesson, or lists every problem found: each front-matter line and each
/// step is read even after an earlier one failed (a step that fails passes the settings
/// it inherited on unchanged). Never an empty list.
pub(super) fn parse_all(src: &str, file: &Path) -> Result<Lesson, Vec<LessonError>> {
    let err = |line: usize, what: String| LessonError::new(file, line, what);
    let mut errors: Vec<LessonError> = Vec::new();
    let lines: Vec<(usize, &str)> = src.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end())).collect();
    if lines.first().map(|(_, l)| *l) != Some("---") {
        return Err(vec![err(
            1,
            "a lesson starts with front matter: a `---` line, `title: …`, `scene: …`, `---`".into(),
        )]);
    }
    let close = lines
        .iter()
        .skip(1)
        .position(|(_, l)| *l == "---")
        .map(|p| p + 1)
        .ok_or_else(|| vec![err(1, "the front matter has no closing `---` line".into())])?;
    let (mut title, mut lecture, mut scene) = (None, None, None);
    let mut title_line = 1;
    let mut given = Given::default();
    for &(n, line) in &lines[1..close] {
        if line.trim().is_empty() {
            continue;
        }
        let Some((key, value)) = split_key(line) else {
            let (raw, value) = line.split_once(':').map_or((line, ""), |(k, v)| (k.trim(), v.trim()));
            let lower = raw.to_ascii_lowercase();
            match lower.as_str() {
                // Reported, and then taken as meant, so that no second error says it is missing.
                "title" | "lecture" | "scene" => {
                    errors.push(err(n, format!("`{raw}`: keys are lower-case: write `{lower}:`")));
                    let value = value.to_owned();
                    match lower.as_str() {
                        "title" => title = Some(value),
                        "lecture" => lecture = Some(value),
                        _ => scene = Some(Spanned { value, line: n }),
                    }
                }
                _ => errors
                    .push(err(n, format!("expected `key: value`, got `{}`", crate::limits::escaped(line)))),
            }
            continue;
        };
        if let Err(what) = given.once(key, n) {
            errors.push(err(n, what));
            continue;
        }
        let value = value.to_owned();
        match key {
            "title" => {
                title = Some(value);
                title_line = n;
            }
            "lecture" => lecture = Some(value),
            "scene" => scene = Some(Spanned { value, line: n }),
            _ => {
                errors.push(err(
                    n,
                    format!("unknown front matter key `{key}` (the keys are title, lecture, scene)"),
                ));
            }
        }
    }
    let given_title = title.is_some();
    let title = title.filter(|t| !t.is_empty()).unwrap_or_else(|| {
        errors.push(if given_title {
            err(title_line, "`title:` is empty: give the lesson's title".into())
        } else {
            err(1, "the front matter has no `title`".into())
        });
        String::new()
    });
    // Without a scene the steps are still read, for their own problems.
    let scene = scene.unwrap_or_else(|| {
        errors.push(err(1, "the front matter has no `scene` (the default scene of every step)".into()));
        Spanned { value: String::new(), line: 1 }
    });

    let body = &lines[close + 1..];
    // A heading that is almost a step heading would silently become narration.
    let mut fenced = false;
    for &(n, line) in body {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        }
        if let Some(why) = (!fenced).then(|| near_heading(line)).flatten() {
            errors.push(err(n, why));
        }
    }
    let first_heading = body.iter().position(|(_, l)| is_heading(l)).unwrap_or(body.len());
    let intro = text_of(&body[..first_heading]);
    let mut steps: Vec<LessonStep> = Vec::new();
    let mut inherited = StepSettings::defaults(scene);
    let mut rest = &body[first_heading..];
    let mut headings = 0;
    while let Some((&(heading_line, heading), after)) = rest.split_first() {
        let end = after.iter().position(|(_, l)| is_heading(l)).unwrap_or(after.len());
        if headings == crate::limits::MAX_LESSON_STEPS {
            // Each step is a slide of its own (a 1920x1080 image in the exported deck).
            let count = headings + rest.iter().filter(|(_, l)| is_heading(l)).count();
            errors.push(err(
                heading_line,
                format!(
                    "a lesson has at most {} steps, and this one has {count}; split it into several lessons",
                    crate::limits::MAX_LESSON_STEPS
                ),
            ));
            break;
        }
        match parse_step(file, heading_line, heading, &after[..end], &inherited, headings == 0) {
            Ok(step) => {
                inherited = step.settings.inherited();
                steps.push(step);
            }
            Err(mut problems) => errors.append(&mut problems),
        }
        headings += 1;
        rest = &after[end..];
    }
    if headings == 0 {
        errors.push(err(lines.len().max(1), "the lesson has no steps (each `## Heading` starts one)".into()));
    }
    if !errors.is_empty() {
        errors.sort_by_key(|e| e.line);
        return Err(errors);
    }
    Ok(Lesson { file: file.to_owned(), title, lecture, intro, steps })
}

/// The keys of one block (the front matter, a step's settings) seen so far, with their
/// lines: a key given twice is an error, not the last one silently winning.
#[derive(Default)]
struct Given(Vec<(String, usize)>);

impl Given {
    /// Whether `key` was given (well formed or not).
    fn has(&self, key: &str) -> bool {
        self.0.iter().any(|(k, _)| k == key)
    }

    fn once(&mut self, key: &str, line: usize) -> Result<(), String> {
        if let Some((_, first)) = self.0.iter().find(|(k, _)| k == key) {
            return Err(format!("`{key}` is given twice (first at line {first})"));
        }
        self.0.push((key.to_owned(), line));
        Ok(())
    }
}

fn is_heading(line: &str) -> bool {
    line.starts_with("## ")
}

/// Why `line` looks like a step heading that is not one (`##Step`, `  ## Step`, `# Step`),
/// or `None`. `### ` and deeper headings are narration.
fn near_heading(line: &str) -> Option<String> {
    let trimmed = line.trim_start();
    let shown = crate::limits::escaped(trimmed.trim_end());
    if line.trim_end() == "##" {
        return Some("`##` is a step heading without a title: write `## ` and the step's title".into());
    }
    if trimmed.starts_with("## ") && trimmed.len() < line.len() {
        return Some(format!("`{shown}` is indented: a step heading starts the line with `## `"));
    }
    if line.starts_with("##")
        && !line.starts_with("###")
        && !line.starts_with("## ")
        && line.trim_end() != "##"
    {
        let title = line[2..].trim();
        return Some(format!("`{shown}` looks like a step heading: write `## {title}` (a space after `##`)"));
    }
    if line.starts_with("# ") {
        return Some(format!(
            "`{shown}` is a level-1 heading: steps start with `## ` (the lesson's title is `title:` in the front matter)"
        ));
    }
    None
}

/// `key: value` with a lower-case key of letters and underscores.
fn split_key(line: &str) -> Option<(&str, &str)> {
    let (key, value) = line.split_once(':')?;
    let key = key.trim();
    (!key.is_empty() && key.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        .then_some((key, value.trim()))
}

/// A line where a step's settings end that looks like a setting written wrongly, so that it
/// would silently become narration: the setting it looks like, and the error. Either a key
/// before `:` (or `=`, or a full-width colon) that is a setting's name in another case, with
/// `-` or a space for `_`, with a letter that is not ASCII, or a likely typo of one
/// (`max-depth: 0`, `Pixel: 1, 1`, `max_dépth: 0`, `max_depth=0`); or a setting's exact
/// name followed by a value without the colon (`max_depth 0`, `pixel 320, 240`). In each
/// case the value must be one that setting accepts (`settings` are the step's so far, tried
/// on a copy): narration such as `Tip: press the arrow keys` or `Now: the ray turns` is
/// narration, and so is a key marked up as Markdown (`**Tip:**`, `- pixel:`).
fn mistyped_setting(line: &str, settings: &StepSettings, n: usize) -> Option<(&'static str, String)> {
    let accepts = |key: &str, value: &str| apply_setting(&mut settings.clone(), key, value.trim(), n).is_ok();
    let normal = |key: &str| -> String {
        key.trim()
            .chars()
            .filter_map(|c| match c {
                '-' | ' ' | '_' => Some('_'),
                c if c.is_ascii_alphabetic() => Some(c.to_ascii_lowercase()),
                _ => None,
            })
            .collect()
    };
    let keys = KEYS.iter().copied();
    if let Some(at) = line.find([':', '：', '=']) {
        let written = line[..at].trim();
        let plain = written.chars().all(|c| c.is_alphabetic() || matches!(c, '-' | '_' | ' '));
        if !plain
            || written.is_empty()
            || written.chars().count() > 24
            || written.split_whitespace().count() > 3
        {
            return None;
        }
        let (distance, meant) = crate::limits::likely_typo(&normal(written), keys)?;
        let sep = line[at..].chars().next().unwrap_or(':');
        if !accepts(meant, &line[at + sep.len_utf8()..]) {
            return None;
        }
        let why = if distance == 0 && sep == ':' && written.chars().any(|c| c.is_ascii_uppercase()) {
            "setting keys are lower-case".to_owned()
        } else if distance == 0 && sep != ':' {
            format!("a setting is written `key: value`, with a colon, not `{sep}`")
        } else {
            format!("it looks like the setting `{meant}`")
        };
        return Some((meant, format!("`{}`: {why}: write `{meant}:`", crate::limits::escaped(written))));
    }
    let (first, rest) = line.trim().split_once(char::is_whitespace)?;
    let meant = KEYS.iter().copied().find(|k| *k == first)?;
    let rest = rest.trim();
    let value_like = !rest.contains(' ') || rest.chars().all(|c| c.is_ascii_digit() || ", .-".contains(c));
    (value_like && accepts(meant, rest))
        .then(|| (meant, format!("`{first} {rest}`: a setting needs a colon: write `{meant}: {rest}`")))
}

/// The lines as narration text, without leading and trailing blank lines.
fn text_of(lines: &[(usize, &str)]) -> Text {
    let start = lines.iter().position(|(_, l)| !l.trim().is_empty()).unwrap_or(lines.len());
    let end = lines.iter().rposition(|(_, l)| !l.trim().is_empty()).map_or(start, |p| p + 1);
    lines[start..end].iter().map(|&(n, l)| (n, l.to_owned())).collect()
}

fn parse_step(
    file: &Path,
    heading_line: usize,
    heading: &str,
    lines: &[(usize, &str)],
    inherited: &StepSettings,
    first: bool,
) -> Result<LessonStep, Vec<LessonError>> {
    let err = |line: usize, what: String| LessonError::new(file, line, what);
    let mut errors = Vec::new();
    let title = heading.trim_start_matches("## ").trim().to_owned();
    if title.is_empty() {
        errors.push(err(heading_line, "a step heading needs a title".into()));
    }
    let mut settings = inherited.clone();
    settings.show = Spanned { value: Anchor::Last, line: heading_line };
    let skip = lines.iter().position(|(_, l)| !l.trim().is_empty()).unwrap_or(lines.len());
    let mut i = skip;
    let mut given = Given::default();
    while let Some(&(n, line)) = lines.get(i) {
        let Some((key, value)) = split_key(line) else {
            // `Pixel: 1, 1` or `max-depth: 0` would silently be narration.
            if let Some((meant, what)) = mistyped_setting(line, &settings, n) {
                errors.push(err(n, what));
                // Given, if misspelt: no second error that the step lacks it.
                let _ = given.once(meant, n);
            }
            break;
        };
        i += 1;
        if !KEYS.contains(&key) {
            errors.push(err(
                n,
                format!(
                    "unknown setting `{key}` (the settings are {}; leave a blank line before the narration)",
                    KEYS.join(", ")
                ),
            ));
            continue;
        }
        if let Err(what) = given.once(key, n) {
            errors.push(err(n, what));
            continue;
        }
        if let Err(what) = apply_setting(&mut settings, key, value, n) {
            errors.push(err(n, format!("{key}: {what}")));
        }
    }
    if first && settings.pixel.is_none() && !given.has("pixel") {
        errors.push(err(heading_line, "the first step needs a `pixel: X, Y`".into()));
    }
    let (mut narration, mut question, mut answer) = (Vec::new(), Vec::new(), Vec::new());
    for &(n, line) in &lines[i..] {
        if let Some(q) = line.strip_prefix("? ") {
            question.push((n, q.trim().to_owned()));
        } else if let Some(a) = line.strip_prefix("! ") {
            if question.is_empty() {
                errors.push(err(n, "an answer (`! …`) needs a question (`? …`) before it".into()));
                continue;
            }
            answer.push((n, a.trim().to_owned()));
        } else {
            narration.push((n, line));
        }
    }
    if let (Some(&(n, _)), true) = (question.first(), answer.is_empty()) {
        errors.push(err(n, "the question has no answer (a `! …` line)".into()));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(LessonStep {
        title,
        line: heading_line,
        settings,
        narration: text_of(&narration),
        question: (!question.is_empty()).then_some(question),
        answer: (!answer.is_empty()).then_some(answer),
    })
}

fn number<T: std::str::FromStr>(value: &str) -> Result<T, String> {
    let digits = value.trim();
    digits.parse::<T>().map_err(|_| {
        if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
            format!("`{value}` is out of range (far too large)")
        } else {
            format!("`{value}` is not a whole number ≥ 0")
        }
    })
}

fn indices(list: &str) -> Result<Vec<usize>, String> {
    list.split(',').map(number::<usize>).collect()
}

fn at<T>(line: usize, value: T) -> Spanned<T> {
    Spanned { value, line }
}

fn apply_setting(s: &mut StepSettings, key: &str, value: &str, line: usize) -> Result<(), String> {
    match key {
        "scene" => {
            if value.is_empty() {
                return Err("expected a scene name (`lecture-2d`) or a path ending in .json".into());
            }
            s.scene = at(line, value.to_owned());
        }
        "pixel" => {
            let (x, y) = value.split_once(',').ok_or_else(|| format!("expected `X, Y`, got `{value}`"))?;
            s.pixel = Some(at(line, (number(x)?, number(y)?)));
        }
        "sample" => s.sample = at(line, number(value)?),
        "plane" => {
            s.plane = match value {
                "incidence" => PlaneChoice::Incidence,
                "horizontal" => PlaneChoice::Horizontal,
                "vertical" => PlaneChoice::Vertical,
                _ => return Err(format!("`{value}`: expected incidence, horizontal or vertical")),
            };
        }
        "max_depth" => s.max_depth = Some(at(line, crate::limits::max_depth(number(value)?)?)),
        "spp" => s.spp = Some(at(line, crate::limits::samples(number(value)?)?)),
        "width" => s.width = Some(at(line, crate::limits::image_side(number(value)?)?)),
        "height" => s.height = Some(at(line, crate::limits::image_side(number(value)?)?)),
        "sampler" => {
            s.sampler = Some(
                Sampler::from_name(value)
                    .ok_or_else(|| format!("`{value}`: expected regular, random, stratified or sobol"))?,
            );
        }
        "lights" => {
            let (word, list) = value.split_once(' ').unwrap_or((value, ""));
            let lights = match (word, list.trim()) {
                ("on" | "all", "") => Lights::All,
                ("off", l) if !l.is_empty() => Lights::Off(indices(l)?),
                ("only" | "on", l) if !l.is_empty() => Lights::Only(indices(l)?),
                _ => return Err(format!("`{value}`: expected `on`, `off N[, N…]` or `only N[, N…]`")),
            };
            s.lights = Some(at(line, lights));
        }
        "show" => s.show = at(line, value.parse::<Anchor>()?),
        "highlight" => {
            let n = value.strip_prefix("ray ").ok_or_else(|| format!("expected `ray N`, got `{value}`"))?;
            s.highlight = Some(at(line, number(n)?));
        }
        "accel" => {
            s.accel = Some(match value {
                "none" => crate::accel::AccelKind::None,
                "boxes" => crate::accel::AccelKind::Boxes,
                "bvh" => crate::accel::AccelKind::Bvh,
                "grid" => crate::accel::AccelKind::Grid,
                "wide" => crate::accel::AccelKind::Wide,
                "auto" => crate::accel::AccelKind::Auto,
                _ => return Err(format!("`{value}`: expected none, boxes, bvh, grid, wide or auto")),
            });
        }
        "predict" => {
            let target = match value {
                "next" => super::Predict::Next,
                _ => super::Predict::Ray(number(
                    value
                        .strip_prefix("ray ")
                        .ok_or_else(|| format!("expected `next` or `ray N`, got `{value}`"))?,
                )?),
            };
            s.predict = Some(at(line, target));
        }
        _ => return Err("unknown setting".into()),
    }
    Ok(())
}
