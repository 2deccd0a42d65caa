//! Lessons: parsing, anchors and placeholders against trees read directly, errors that
//! name file and line, every shipped lesson checking, and replay through the app's commands.

use rayscope::lesson::{Lesson, LessonError, ResolvedStep, lessons_in};
use rayscope::{Event, RayTree};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A one-step lesson: `settings` lines after the heading, then `narration`.
fn lesson(scene: &str, settings: &str, narration: &str) -> String {
    format!("---\ntitle: Test\nscene: {scene}\n---\n\n## Step\n{settings}\n\n{narration}\n")
}

fn resolve(scene: &str, settings: &str, narration: &str) -> Result<ResolvedStep, LessonError> {
    Lesson::from_str(&lesson(scene, settings, narration), "lessons/test.md")?.resolve_step(0, &root())
}

/// The lecture scene's centre pixel: glass entry with the light behind it (no shadow ray),
/// a reflected miss (ray 1), a refracted ray inside the glass (ray 2) whose shadow ray 3 is
/// blocked by the glass.
fn centre(show: &str) -> ResolvedStep {
    resolve("lecture-2d", &format!("pixel: 320, 200\nshow: {show}"), "").unwrap()
}

fn event(step: &ResolvedStep) -> &Event {
    step.event().unwrap_or_else(|| panic!("step {} shows no event", step.step))
}

#[test]
fn front_matter_steps_inheritance_questions_and_lines() {
    let src = "---\ntitle: A title\nlecture: Ray casting\nscene: lecture-2d\n---\n\nIntro {pixel}.\n\n\
               ## One\npixel: 320, 200\nmax_depth: 1\nplane: vertical\nshow: ray 0 hit\nhighlight: ray 0\n\n\
               Text {ray 0 t}.\n\n? Question {rays}?\n! Answer {events}.\n\n\
               ## Two\nsample: 0\n\nMore.\n";
    let l = Lesson::from_str(src, "x.md").unwrap();
    assert_eq!(l.title, "A title");
    assert_eq!(l.lecture.as_deref(), Some("Ray casting"));
    assert_eq!(l.intro, vec![(7, "Intro {pixel}.".to_owned())]);
    assert_eq!(l.steps.len(), 2);
    let (one, two) = (&l.steps[0], &l.steps[1]);
    assert_eq!((one.title.as_str(), one.line), ("One", 9));
    assert_eq!(one.settings.pixel.as_ref().map(|p| (p.value, p.line)), Some(((320, 200), 10)));
    assert_eq!(one.settings.show.line, 13);
    assert_eq!(one.narration, vec![(16, "Text {ray 0 t}.".to_owned())]);
    assert_eq!(one.question, Some(vec![(18, "Question {rays}?".to_owned())]));
    assert_eq!(one.answer, Some(vec![(19, "Answer {events}.".to_owned())]));
    // Inherited: scene, pixel, plane, overrides. Not inherited: show, highlight.
    assert_eq!(two.settings.pixel, one.settings.pixel);
    assert_eq!(two.settings.max_depth, one.settings.max_depth);
    assert_eq!(two.settings.plane, rayscope::diagram::PlaneChoice::Vertical);
    assert_eq!(two.settings.show.value, rayscope::lesson::Anchor::Last);
    assert_eq!(two.settings.highlight, None);
    assert_eq!(two.question, None);

    let r = l.resolve_step(0, &root()).unwrap();
    let tree = r.tree();
    let t = tree.rays[0].hit.as_ref().unwrap().t;
    assert_eq!(r.narration, format!("Text {t:.4}."));
    assert_eq!(r.intro.as_deref(), Some("Intro (320, 200)."));
    assert_eq!(r.question.as_deref(), Some(format!("Question {}?", tree.rays.len()).as_str()));
    assert_eq!(r.answer.as_deref(), Some(format!("Answer {}.", tree.events.len()).as_str()));
    assert_eq!(r.max_depth, 1);
    // Shadow rays of the depth-1 rays are at depth 2; nothing recurses deeper.
    assert!(tree.rays.iter().any(|ray| ray.depth == 1));
    assert!(tree.rays.iter().filter(|r| r.kind != rayscope::geometry::RayKind::Shadow).all(|r| r.depth <= 1));
    assert_eq!(l.resolve_step(1, &root()).unwrap().intro, None);
}

#[test]
fn parse_errors_name_the_line() {
    let cases: &[(&str, usize, &str)] = &[
        ("---\ntitle: T\n---\n## S\npixel: 1, 1\n", 1, "no `scene`"),
        ("---\nlecture: L\ntitle:\nscene: x\n---\n## S\npixel: 1, 1\n", 3, "`title:` is empty"),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n\n##\n",
            8,
            "`##` is a step heading without a title",
        ),
        ("---\ntitle: T\nscene: x\ncolour: red\n---\n## S\npixel: 1, 1\n", 4, "unknown front matter key"),
        ("---\ntitle: T\nscene: x\n---\n## S\nshow: last\n", 5, "first step needs a `pixel"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nshow: ray nine hit\n", 7, "not a ray number"),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nshow: second hit\n",
            7,
            "unknown anchor `second hit`",
        ),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_deep: 2\n", 7, "unknown setting `max_deep`"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_depth: 99\n", 7, "max_depth"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n\n? Why?\n", 8, "no answer"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n\n! Because.\n", 8, "needs a question"),
        ("---\ntitle: T\nscene: x\n---\nno steps\n", 5, "no steps"),
        (
            "---\ntitle: T\nscene: x\ntitle: U\n---\n## S\npixel: 1, 1\n",
            4,
            "`title` is given twice (first at line 2)",
        ),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_depth: 2\npixel: 2, 2\n",
            8,
            "`pixel` is given twice (first at line 6)",
        ),
        ("---\ntitle: T\nscene: x\n---\n##S\npixel: 1, 1\n", 5, "write `## S` (a space after `##`)"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n  ## T\n", 7, "is indented"),
        ("---\ntitle: T\nscene: x\n---\n# S\npixel: 1, 1\n", 5, "is a level-1 heading"),
        (
            "---\ntitle: T\nscene: x\n---\n## S\nPixel: 1, 1\n",
            6,
            "`Pixel`: setting keys are lower-case: write `pixel:`",
        ),
        ("---\nTitle: T\nscene: x\n---\n## S\npixel: 1, 1\n", 2, "keys are lower-case: write `title:`"),
        // Settings written nearly right would be narration: each is an error at its line.
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax-depth: 0\n",
            7,
            "looks like the setting `max_depth`",
        ),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax depth: 0\n",
            7,
            "looks like the setting `max_depth`",
        ),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_dépth: 0\n",
            7,
            "looks like the setting `max_depth`",
        ),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nshów: start\n",
            7,
            "looks like the setting `show`",
        ),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_depth=0\n", 7, "with a colon, not `=`"),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_depth：0\n", 7, "with a colon, not `：`"),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nmax_depth 0\n",
            7,
            "needs a colon: write `max_depth: 0`",
        ),
        ("---\ntitle: T\nscene: x\n---\n## S\npixél: 1, 1\n", 6, "looks like the setting `pixel`"),
        (
            "---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nwidth: 99999999999999999999\n",
            7,
            "`99999999999999999999` is out of range (far too large)",
        ),
        ("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\nwidth: -4\n", 7, "`-4` is not a whole number ≥ 0"),
    ];
    for (src, line, what) in cases {
        let e = Lesson::from_str(src, "lessons/bad.md").unwrap_err();
        assert_eq!(e.line, *line, "{src:?}: {e}");
        assert!(e.to_string().starts_with(&format!("lessons/bad.md:{line}: ")), "{e}");
        assert!(e.what.contains(what), "{src:?}: {e}");
    }
}

#[test]
fn narration_right_after_the_settings_is_not_taken_for_a_mistyped_setting() {
    let lines = [
        "Hello world: this is narration.",
        "Spp matters here.",
        "The pixel shows it.",
        "Note: look left.",
        // Words a setting's name is two edits from, with values that setting would refuse.
        "Tip: press the arrow keys.",
        "Step: one more.",
        "Example: a ray through the glass.",
        "Samples: many of them.",
        "Now: the ray turns.",
        "Shadow: none here.",
        "Light: the sun.",
        "Pixel (320, 240): the centre ray.",
        // Markdown around a setting's name.
        "`max_depth: 0` switches the recursion off.",
        "- pixel: the one we explain",
        "**Tip:** look left.",
        "spp = 1 gives noise.",
    ];
    for line in lines {
        // Right after a setting, and as the first line of a step without settings.
        for (src, at) in [
            (format!("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n{line}\n"), 7),
            (format!("---\ntitle: T\nscene: x\n---\n## S\npixel: 1, 1\n\n## U\n\n{line}\n"), 10),
        ] {
            let lesson = Lesson::from_str(&src, "lessons/ok.md").unwrap_or_else(|e| panic!("{line}: {e}"));
            let step = lesson.steps.last().unwrap();
            assert_eq!(step.narration, [(at, line.to_owned())], "{line}");
        }
    }
}

#[test]
fn every_problem_of_a_lesson_file_is_listed_not_only_the_first() {
    let src = "---\ntitle: T\nscene: x\nsceen: y\n---\n## One\npixel: 1, 1\nmax_depth: 65\nspp: 0\n\n## Two\naccel: kd\n\n##Three\n";
    let all = Lesson::from_str_all(src, "lessons/bad.md").unwrap_err();
    let lines: Vec<usize> = all.iter().map(|e| e.line).collect();
    assert_eq!(lines, [4, 8, 9, 12, 14], "{all:?}");
    assert!(all[0].what.contains("unknown front matter key `sceen`"), "{}", all[0]);
    assert!(all[3].what.contains("accel: `kd`"), "{}", all[3]);
    // The single-error form is the first of them.
    assert_eq!(Lesson::from_str(src, "lessons/bad.md").unwrap_err(), all[0]);
    // A step that fails does not make the next one the "first" that needs a pixel.
    let src = "---\ntitle: T\nscene: x\n---\n## One\npixel: 1, 1\nspp: 0\n\n## Two\nshow: last\n";
    let all = Lesson::from_str_all(src, "lessons/bad.md").unwrap_err();
    assert_eq!(all.len(), 1, "{all:?}");
    // Checking the steps goes on past a problem that still lets the step be traced (a
    // light that is not there), so one run lists what the trace then shows.
    let src = "---\ntitle: T\nscene: lecture-2d\n---\n## One\npixel: 320, 200\nlights: off 42\n\n\
               The {pixel colour} and {ray 40 t}.\n\n## Two\nlights: all\npixel: 1, 1\nsample: 7\n";
    let lesson = Lesson::from_str(src, "lessons/bad.md").unwrap();
    let all = lesson.check(&root());
    let lines: Vec<(usize, &str)> = all.iter().map(|e| (e.line, e.what.as_str())).collect();
    assert_eq!(lines.len(), 4, "{lines:?}");
    assert!(lines[0].0 == 7 && lines[0].1.contains("no light 42"), "{lines:?}");
    assert!(lines[1].0 == 9 && lines[1].1.contains("did you mean `{pixel color}`"), "{lines:?}");
    assert!(lines[2].0 == 9 && lines[2].1.contains("{ray 40 t}"), "{lines:?}");
    assert!(lines[3].0 == 14 && lines[3].1.contains("sample 7"), "{lines:?}");
}

#[test]
fn a_lesson_of_more_steps_than_a_deck_holds_is_refused_at_the_first_step_too_many() {
    let steps = |n: usize| {
        let mut src = "---\ntitle: T\nscene: scenes/shadows.json\n---\n## Step 1\npixel: 1, 1\n".to_owned();
        for i in 2..=n {
            src.push_str(&format!("## Step {i}\n"));
        }
        src
    };
    let max = rayscope::limits::MAX_LESSON_STEPS;
    assert_eq!(Lesson::from_str(&steps(max), "lessons/long.md").unwrap().steps.len(), max);
    let all = Lesson::from_str_all(&steps(150_000), "lessons/long.md").unwrap_err();
    assert_eq!(all.len(), 1, "{:?}", &all[..3.min(all.len())]);
    // The front matter is 4 lines and step 1 two: step k's heading is on line 5 + k.
    assert_eq!(all[0].line, 6 + max, "{}", all[0]);
    assert!(
        all[0].what.contains(&format!(
            "a lesson has at most {max} steps, and this one has 150000; split it into several lessons"
        )),
        "{}",
        all[0]
    );
}

#[test]
fn anchors_land_on_the_event_they_name() {
    let last = centre("last");
    let tree: &RayTree = last.tree();
    assert_eq!(last.step, tree.events.len());
    assert_eq!(centre("start").step, 0);
    assert!(centre("start").event().is_none());

    assert!(matches!(event(&centre("ray 2 spawn")), Event::Spawn { ray: 2, .. }));
    assert!(matches!(event(&centre("ray 2 hit")), Event::Hit { ray: 2, .. }));
    assert!(matches!(event(&centre("ray 1 miss")), Event::Miss { ray: 1 }));
    // Shadow ray 3 is blocked by the glass: its hit is the blocker found.
    assert!(matches!(event(&centre("ray 3 hit")), Event::Hit { ray: 3, object: 0, .. }));
    assert!(matches!(event(&centre("ray 2 return")), Event::Return { ray: 2, .. }));
    assert_eq!(centre("ray 0 return").step, tree.events.len());

    assert!(matches!(event(&centre("first primary")), Event::Spawn { ray: 0, parent: None, .. }));
    for (anchor, kind) in [
        ("first shadow", rayscope::geometry::RayKind::Shadow),
        ("first reflected", rayscope::geometry::RayKind::Reflected),
        ("first refracted", rayscope::geometry::RayKind::Refracted),
    ] {
        let s = centre(anchor);
        let first = tree.events.iter().position(|e| matches!(e, Event::Spawn { kind: k, .. } if *k == kind));
        assert_eq!(Some(s.step - 1), first, "{anchor}");
    }
    let hit = centre("first hit");
    assert!(matches!(event(&hit), Event::Hit { ray: 0, .. }));
    let miss = centre("first miss");
    assert!(matches!(event(&miss), Event::Miss { .. }));
    assert!(!tree.events[..miss.step - 1].iter().any(|e| matches!(e, Event::Miss { .. })));
    assert!(matches!(event(&centre("first blocked")), Event::ShadowTest { blocked_by: Some(_), .. }));
    match event(&centre("first refraction")) {
        Event::FresnelSplit { transmittance, total_internal_reflection, .. } => {
            assert!(*transmittance > 0.0 && !total_internal_reflection);
        }
        e => panic!("first refraction shows {e:?}"),
    }

    // After the shadow rays of ray 2: the last shadow test of one of ray 2's children.
    let after = centre("after the shadow rays of ray 2");
    let child_of_2 =
        |e: &Event| matches!(e, Event::ShadowTest { ray, .. } if tree.rays[*ray].parent == Some(2));
    assert!(child_of_2(event(&after)));
    assert!(!tree.events[after.step..].iter().any(child_of_2));
    // The light is behind the glass where the primary ray enters: no shadow ray, an event.
    let is_behind_0 =
        |e: &Event| matches!(e, Event::LightBehind { ray: 0, light: 0, n_dot_l } if *n_dot_l <= 0.0);
    assert!(is_behind_0(event(&centre("after the shadow rays of ray 0"))));
    assert!(is_behind_0(event(&centre("first light behind"))));
    assert!(!tree.rays.iter().any(|r| r.parent == Some(0) && r.kind == rayscope::geometry::RayKind::Shadow));

    let tir = resolve("mirror-glass", "pixel: 540, 290\nshow: first total internal reflection", "").unwrap();
    assert!(matches!(event(&tir), Event::FresnelSplit { total_internal_reflection: true, .. }));
}

#[test]
fn anchors_that_match_nothing_are_errors_with_file_and_line() {
    let settings = |show: &str| format!("pixel: 320, 200\nshow: {show}");
    for (show, what) in [
        ("ray 99 hit", "the tree has 12 rays"),
        ("ray 1 hit", "ray 1 misses; write `ray 1 miss`"),
        ("ray 2 miss", "ray 2 hits; write `ray 2 hit`"),
        ("first total internal reflection", "no event matches (the log has 52 events)"),
        ("after the shadow rays of ray 1", "ray 1 has no shadow rays and no light behind its surface"),
    ] {
        let e = resolve("lecture-2d", &settings(show), "").unwrap_err();
        assert_eq!(e.to_string(), format!("lessons/test.md:8: anchor `{show}`: {what}"));
    }
}

#[test]
fn placeholders_match_the_tree() {
    let narration = "{ray 0 t}|{ray 2 fresnel R}|{ray 2 fresnel T}|{pixel color}|{rays}|{ray 0 theta_i}|\
                     {ray 0 object}|{ray 2 kind}|{ray 2 depth}|{ray 2 weight}|{ray 0 point}|{ray 1 stop}|\
                     {samples}|{{literal}}";
    let s = resolve("lecture-2d", "pixel: 320, 200", narration).unwrap();
    let tree = s.tree();
    let (r0, r3) = (&tree.rays[0], &tree.rays[2]);
    let h0 = r0.hit.as_ref().unwrap();
    let f3 = r3.fresnel.unwrap();
    let f0 = r0.fresnel.unwrap();
    let c = s.trace.color;
    let p = h0.point;
    let expected = [
        format!("{:.4}", h0.t),
        format!("{:.4}", f3.reflectance),
        format!("{:.4}", f3.transmittance),
        format!("({:.4}, {:.4}, {:.4})", c.x, c.y, c.z),
        tree.rays.len().to_string(),
        format!("{:.1}°", f0.cos_i.acos().to_degrees()),
        "glass".to_owned(),
        "refracted".to_owned(),
        "1".to_owned(),
        format!("{:.4}", r3.weight),
        format!("({:.4}, {:.4}, {:.4})", p.x, p.y, p.z),
        "miss".to_owned(),
        "1".to_owned(),
        "{literal}".to_owned(),
    ];
    assert_eq!(s.narration, expected.join("|"));
    // The numbers the shipped lesson states are these: 4 decimals.
    assert_eq!(expected[1], "0.0400");
}

#[test]
fn the_time_and_lens_point_of_a_sample_are_placeholders_where_the_camera_has_them() {
    let s = resolve("motion-blur", "pixel: 100, 160\nsample: 9", "{sample time}").unwrap();
    let time = s.tree().sample.camera.time.expect("a moving scene has sample times");
    assert_eq!(s.narration, format!("{time:.4}"));
    let s = resolve("depth-of-field", "pixel: 240, 165\nsample: 1", "{sample lens}").unwrap();
    let [u, v] = s.tree().sample.camera.lens.expect("an aperture gives lens points");
    assert_eq!(s.narration, format!("({u:.4}, {v:.4})"));
    // A pinhole camera, and an instant shutter, have neither: an error that says what is needed.
    for (placeholder, needs) in [("{sample time}", "moving spheres"), ("{sample lens}", "an aperture")] {
        let l = Lesson::from_str(&lesson("lecture-2d", "pixel: 320, 200", placeholder), "lessons/test.md")
            .unwrap();
        let errors: Vec<String> = l.check(&root()).iter().map(ToString::to_string).collect();
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(errors[0].contains(needs), "{}", errors[0]);
    }
}

#[test]
fn placeholder_errors_name_file_line_and_placeholder() {
    let src = lesson(
        "lecture-2d",
        "pixel: 320, 100",
        "Fine.\n{ray 0 t} and {ray 0 fresnel R}\n{ray 7 kind} {bogus}",
    );
    let l = Lesson::from_str(&src, "lessons/test.md").unwrap();
    let errors: Vec<String> = l.check(&root()).iter().map(ToString::to_string).collect();
    assert_eq!(
        errors,
        [
            "lessons/test.md:10: placeholder `{ray 0 t}`: ray 0 hits nothing",
            "lessons/test.md:10: placeholder `{ray 0 fresnel R}`: ray 0 has no Fresnel split",
            "lessons/test.md:11: placeholder `{ray 7 kind}`: the tree has 1 ray",
            "lessons/test.md:11: placeholder `{bogus}`: unknown placeholder",
        ]
    );
}

#[test]
fn scene_pixel_sample_lights_and_highlight_errors() {
    let e = resolve("", "pixel: 1, 1", "").unwrap_err();
    assert_eq!(
        (e.line, e.what.as_str()),
        (3, "`scene:` is empty: name the scene (a file of scenes/, such as `default`)")
    );
    let e = resolve("no-such-scene", "pixel: 1, 1", "").unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.what.contains("scene `no-such-scene`: no such file"), "{e}");

    let e = resolve("lecture-2d", "scene: nope\npixel: 1, 1", "").unwrap_err();
    assert_eq!(e.line, 7, "{e}");

    let e = resolve("lecture-2d", "pixel: 320, 200\nwidth: 64", "").unwrap_err();
    assert_eq!(e.line, 7, "{e}");
    assert!(e.to_string().starts_with("lessons/test.md:7: pixel 320, 200:"), "{e}");

    let e = resolve("lecture-2d", "pixel: 1, 1\nsample: 3", "").unwrap_err();
    assert_eq!((e.line, e.what.contains("sample 3")), (8, true), "{e}");

    let e = resolve("lecture-2d", "pixel: 1, 1\nlights: off 4", "").unwrap_err();
    assert_eq!((e.line, e.what.contains("no light 4")), (8, true), "{e}");

    let e = resolve("lecture-2d", "pixel: 320, 200\nhighlight: ray 40", "").unwrap_err();
    assert_eq!(e.to_string(), "lessons/test.md:8: highlight `ray 40`: the tree has 12 rays");
    let e = resolve("lecture-2d", "pixel: 320, 100\nhighlight: ray 9", "").unwrap_err();
    assert_eq!(e.to_string(), "lessons/test.md:8: highlight `ray 9`: the tree has 1 ray");
}

#[test]
fn overrides_change_the_trace() {
    let s = resolve("default", "pixel: 142, 200\nlights: off 1\nwidth: 320\nspp: 4\nsampler: regular", "")
        .unwrap();
    assert_eq!(s.size, (320, 240));
    assert_eq!(s.lights_on, [true, false]);
    assert_eq!(s.scene.lights.len(), 1);
    assert_eq!(s.trace.samples.len(), 4);
    assert_eq!(s.trace.sampler, rayscope::sampling::Sampler::Regular);
    let only = resolve("default", "pixel: 142, 200\nlights: only 1", "").unwrap();
    assert_eq!(only.lights_on, [false, true]);
}

fn shipped_lessons() -> Vec<PathBuf> {
    lessons_in(&root().join("lessons"))
}

#[test]
fn every_lesson_in_lessons_checks() {
    let files = shipped_lessons();
    assert!(files.len() >= 2, "lessons/ holds the example lessons");
    let mut problems = Vec::new();
    for file in &files {
        match Lesson::from_file(file) {
            Ok(l) => problems.extend(l.check(&root()).iter().map(ToString::to_string)),
            Err(e) => problems.push(e.to_string()),
        }
    }
    assert!(problems.is_empty(), "lessons that do not check:\n{}", problems.join("\n"));
}

#[test]
fn lessons_in_takes_numbered_markdown_only() {
    let files = shipped_lessons();
    assert!(files.windows(2).all(|w| w[0] < w[1]));
    assert!(files.iter().all(|f| {
        let name = f.file_name().unwrap().to_string_lossy();
        name.ends_with(".md") && name.starts_with(|c: char| c.is_ascii_digit())
    }));
    assert!(lessons_in(Path::new("/no/such/folder")).is_empty());
}

#[cfg(feature = "app")]
mod replay {
    use super::*;
    use rayscope::app::{AppState, SceneSource};

    /// Replaying a step's commands on a fresh debugger state shows exactly that step.
    fn assert_replays(s: &ResolvedStep) {
        let mut state = AppState::new(SceneSource::Builtin);
        for c in rayscope::lesson::commands(s) {
            state.apply(c);
        }
        assert_eq!(state.error, None);
        let pick = state.pick.as_ref().expect("a pixel is picked");
        assert_eq!(pick.pixel, s.pixel, "{}", s.title);
        assert_eq!(pick.sample, s.sample, "{}", s.title);
        assert_eq!(pick.trace, s.trace, "{}", s.title);
        assert_eq!(state.step, s.step, "{}", s.title);
        assert_eq!(state.plane, s.plane, "{}", s.title);
        let expected = s.highlight.or_else(|| s.event().map(Event::ray));
        assert_eq!(state.selected, expected, "{}", s.title);
    }

    #[test]
    fn example_lessons_replay_through_app_commands() {
        for name in ["01-ray-casting.md", "02-ray-sphere.md"] {
            let l = Lesson::from_file(root().join("lessons").join(name)).unwrap();
            for i in 0..l.len() {
                assert_replays(&l.resolve_step(i, &root()).unwrap());
            }
        }
    }

    #[test]
    fn overrides_replay_through_app_commands() {
        let settings = "pixel: 100, 80\nlights: off 0\nwidth: 200\nspp: 4\nsampler: stratified\nsample: 2\n\
                        plane: horizontal\nmax_depth: 2\nshow: first hit\nhighlight: ray 0";
        let s = resolve("default", settings, "").unwrap();
        assert_eq!(s.step, 2);
        assert_replays(&s);
    }
}

#[cfg(feature = "cli")]
mod cli {
    use super::root;
    use std::process::Command;

    #[test]
    fn list_and_check() {
        let run = |args: &[&str]| {
            Command::new(env!("CARGO_BIN_EXE_rayscope")).args(args).current_dir(root()).output().unwrap()
        };
        let o = run(&["lesson", "--list"]);
        assert!(o.status.success());
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.contains("lessons/01-ray-casting.md  Ray casting — one ray through each pixel  (5 steps)"),
            "{out}"
        );

        let o = run(&["lesson", "--check", "lessons/02-ray-sphere.md"]);
        assert_eq!(String::from_utf8_lossy(&o.stdout), "ok: 1 lesson, 4 steps\n");

        let dir = std::env::temp_dir().join(format!("rayscope-lesson-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("01-bad.md");
        std::fs::write(
            &bad,
            "---\ntitle: Bad\nscene: lecture-2d\n---\n## S\npixel: 320, 200\nshow: ray 99 hit\n",
        )
        .unwrap();
        let o = run(&["lesson", "--check", dir.to_str().unwrap(), "--root", root().to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("error: ") && err.contains("01-bad.md:7: anchor `ray 99 hit`: the tree has 12 rays"),
            "{err}"
        );
        assert!(err.contains("1 problem in 1 lesson"), "{err}");
        // A missing scene shown by three steps is one problem, said once.
        std::fs::write(
            &bad,
            "---\ntitle: Bad\nscene: nowhere\n---\n## A\npixel: 1, 1\n## B\npixel: 2, 2\n## C\npixel: 3, 3\n",
        )
        .unwrap();
        let o = run(&["lesson", "--check", dir.to_str().unwrap(), "--root", root().to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.matches("scene `nowhere`").count(), 1, "{err}");
        assert!(err.contains("1 problem in 1 lesson"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn lessons_and_scenes_that_are_not_regular_files_are_named_as_what_they_are() {
        let dir = std::env::temp_dir().join(format!("rayscope-odd-lessons-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("lessons")).unwrap();
        std::fs::create_dir_all(dir.join("scenes")).unwrap();
        assert!(Command::new("mkfifo").arg(dir.join("scenes/fifo.json")).status().unwrap().success());
        std::fs::write(
            dir.join("lessons/01-fifo.md"),
            "---\ntitle: T\nscene: fifo\n---\n\n## One\npixel: 1, 1\n\nx\n",
        )
        .unwrap();
        std::os::unix::fs::symlink("02-loop.md", dir.join("lessons/02-loop.md")).unwrap();
        std::fs::create_dir_all(dir.join("lessons/03-folder.md")).unwrap();
        let check = |target: &str| {
            Command::new(env!("CARGO_BIN_EXE_rayscope"))
                .args(["lesson", "--check", target])
                .current_dir(&dir)
                .output()
                .unwrap()
        };
        let o = check("lessons");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.contains(
                "lessons/01-fifo.md:3: scene `fifo`: scenes/fifo.json is not a regular file (a FIFO"
            ),
            "{err}"
        );
        assert!(
            err.contains("lessons/02-loop.md:1: cannot read the lesson:"),
            "a looping link is skipped: {err}"
        );
        assert!(
            err.contains("lessons/03-folder.md:1: cannot read the lesson: not a regular file (a directory)"),
            "{err}"
        );
        assert!(err.contains("3 problems in 3 lessons"), "{err}");
        let o = check("lessons/02-loop.md");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("not a lesson file or folder: it is a symbolic link that cannot be followed"),
            "{err}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn checking_a_folder_without_lessons_fails_and_dash_is_no_export_folder() {
        let run = |args: &[&str]| {
            Command::new(env!("CARGO_BIN_EXE_rayscope")).args(args).current_dir(root()).output().unwrap()
        };
        let dir = std::env::temp_dir().join(format!("rayscope-no-lessons-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("notes.md"), "not a lesson name").unwrap();
        let o = run(&["lesson", "--check", dir.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("no lessons to check"), "{err}");
        assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));
        std::fs::remove_dir_all(&dir).unwrap();

        let o = run(&["lesson", "01-ray-casting", "--export", "-"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("--export -: a lesson exports to a folder"), "{err}");
        assert!(!root().join("-").exists(), "a folder named - was made");

        // --list and --check are two different runs: asking for both is an error, not one
        // of them silently.
        for args in
            [&["lesson", "--list", "--check"][..], &["lesson", "--list", "lessons", "--check", "lessons"]]
        {
            let o = run(args);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains("'--list [<DIR>]' cannot be used with '--check"), "{err}");
            assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));
        }
        // A lesson's number finds it with or without its leading zero; other spellings do not.
        for name in ["5", "05", "refraction"] {
            let o = run(&["lesson", name]);
            let out = String::from_utf8_lossy(&o.stdout);
            assert!(o.status.success() && out.starts_with("# Refraction"), "{name}: {out}");
        }
        for name in ["+5", "0", "99"] {
            let o = run(&["lesson", name]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{name}: {err}");
            assert!(err.contains("no such lesson"), "{name}: {err}");
        }
        // --export beside --list or --check is an error too: it would list or check, and export nothing.
        let deck = std::env::temp_dir().join(format!("rayscope-no-deck-{}", std::process::id()));
        let d = deck.to_str().unwrap();
        for args in
            [&["lesson", "--export", d, "--list"][..], &["lesson", "--check", "lessons", "--export", d]]
        {
            let o = run(args);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains("cannot be used with") && err.contains("'--export <DIR>'"), "{err}");
            assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));
            assert!(!deck.exists());
        }
    }
}

#[cfg(feature = "cli")]
mod cli_export {
    use super::root;
    use std::process::Command;

    fn run(args: &[&str]) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_rayscope")).args(args).current_dir(root()).output().unwrap()
    }

    #[test]
    fn export_by_name_writes_slides_and_deck() {
        let dir = std::env::temp_dir().join(format!("rayscope-cli-export-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let o = run(&["lesson", "ray-sphere", "--export", dir.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("wrote 4 slides"), "{err}");
        for i in 1..=4 {
            let png = std::fs::read(dir.join(format!("step-{i:02}.png"))).unwrap();
            assert_eq!(&png[16..24], &[0, 0, 7, 128, 0, 0, 4, 56], "1920x1080");
        }
        assert!(dir.join("index.html").is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn unknown_and_ambiguous_lesson_names_are_errors() {
        let o = run(&["lesson", "no-such-topic", "--export", "/tmp/x"]);
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("no-such-topic: no such lesson"), "{err}");
        let o = run(&["app", "--present", "no-such-topic"]);
        assert_eq!(o.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&o.stderr).contains("no such lesson"));
        // Run from a folder without lessons/, the message says that is why.
        let empty = std::env::temp_dir().join(format!("rayscope-no-lessons-{}", std::process::id()));
        std::fs::create_dir_all(&empty).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
            .args(["lesson", "ray-sphere"])
            .current_dir(&empty)
            .output()
            .unwrap();
        std::fs::remove_dir(&empty).unwrap();
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("there is no lessons/ folder here"), "{err}");
        let o = run(&["app", "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(help.contains("--present <LESSON>") && help.contains("--lesson <LESSON>"), "{help}");
    }
}

#[test]
fn the_acceleration_lesson_shows_each_structure_cost_on_one_hit() {
    let l = Lesson::from_file(root().join("lessons/15-acceleration.md")).unwrap();
    let steps: Vec<ResolvedStep> = (0..4).map(|i| l.resolve_step(i, &root()).unwrap()).collect();
    let primary = |s: &ResolvedStep| s.tree().rays[0].clone();
    // One hit, whatever the structure.
    for s in &steps[1..] {
        assert_eq!(primary(s).hit, primary(&steps[0]).hit, "{}", s.title);
    }
    let n = steps[0].scene.objects.len() as u32;
    assert_eq!(primary(&steps[0]).cost.primitives_tested, n);
    assert_eq!(primary(&steps[1]).cost.boxes_tested, n);
    assert!(primary(&steps[2]).cost.tests() < n / 4, "{:?}", primary(&steps[2]).cost);
    assert!(primary(&steps[3]).cost.cells_visited > 0);
    assert!(
        steps[0].narration.contains(&format!("all {n} objects: its cost is {n} primitives")),
        "{}",
        steps[0].narration
    );
}

#[test]
fn a_size_whose_other_side_passes_the_limit_is_an_error_at_its_line_as_render_width_is() {
    // A scene 1 pixel wide and 16384 high: `width: 2` would make it 32768 high.
    let root = std::env::temp_dir().join(format!("rayscope-lesson-aspect-{}", std::process::id()));
    std::fs::create_dir_all(root.join("scenes")).unwrap();
    std::fs::write(root.join("scenes").join("tall.json"), r#"{ "camera": { "width": 1, "height": 16384 } }"#)
        .unwrap();
    let src = lesson("tall", "pixel: 0, 0\nwidth: 2", "");
    let e = Lesson::from_str(&src, "lessons/test.md").unwrap().resolve_step(0, &root).unwrap_err();
    assert_eq!(
        e.to_string(),
        "lessons/test.md:8: width: 2: the scene's aspect ratio (1x16384) makes the height 32768, more than \
         the limit of 16384; give `height` too, or a smaller width"
    );
    // Within the limit the other side follows the aspect ratio, as before.
    let src = lesson("tall", "pixel: 0, 0\nheight: 8000", "");
    let step = Lesson::from_str(&src, "lessons/test.md").unwrap().resolve_step(0, &root).unwrap();
    assert_eq!(step.size, (1, 8000));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_run_over_the_steps_loads_each_scene_once() {
    let root = std::env::temp_dir().join(format!("rayscope-lesson-once-{}", std::process::id()));
    std::fs::create_dir_all(root.join("scenes")).unwrap();
    let scene = root.join("scenes").join("once.json");
    std::fs::write(&scene, r#"{ "camera": { "width": 8, "height": 6 } }"#).unwrap();
    let src = "---\ntitle: T\nscene: once\n---\n\n## a\npixel: 1, 1\n\n## b\npixel: 2, 2\n";
    let lesson = Lesson::from_str(src, "lessons/once.md").unwrap();
    let mut scenes = rayscope::lesson::LoadedScenes::default();
    lesson.resolve_step_with(0, &root, &mut scenes).unwrap();
    // Changed on disk, the scene is still the one the run loaded.
    std::fs::write(&scene, r#"{ "camera": { "width": 4, "height": 3 } }"#).unwrap();
    let step = lesson.resolve_step_with(1, &root, &mut scenes).unwrap();
    assert_eq!((step.pixel, step.size), ((2, 2), (8, 6)));
    assert_eq!(lesson.resolve_step(1, &root).unwrap().size, (4, 3), "a fresh run reads the file again");
    // The export's list of its inputs loads the scenes its steps then use.
    let mut scenes = rayscope::lesson::LoadedScenes::default();
    let inputs = lesson.input_files_with(&root, &mut scenes);
    assert!(inputs.iter().any(|(p, what)| p == &scene && *what == "scene file of a step"), "{inputs:?}");
    std::fs::write(&scene, r#"{ "camera": { "width": 2, "height": 1 } }"#).unwrap();
    assert_eq!(lesson.resolve_step_with(0, &root, &mut scenes).unwrap().size, (4, 3));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_step_whose_image_would_take_hours_is_warned_about_once_at_its_setting() {
    // Settings carry on: steps 1 and 2 are 16384 pixels square at 64 samples (1.7e10
    // camera rays), step 3 is small again.
    let src = "---\ntitle: T\nscene: lecture-2d\n---\n## Big\npixel: 1, 1\nwidth: 16384\nheight: 16384\n\
               spp: 64\n\nText.\n\n## Still big\npixel: 2, 2\n\n## Small\nwidth: 64\nheight: 48\npixel: 3, 3\n";
    let big = Lesson::from_str(src, "lessons/big.md").unwrap();
    let (errors, warnings) = big.check_with_warnings(&root(), 2);
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    assert_eq!(w.line, 9, "at the `spp:` line: {w}");
    assert!(w.what.starts_with("the image of steps 1 to 2: 16384x16384 pixels at 64 samples"), "{w}");
    assert!(
        w.what.contains("1.718e10 camera rays") && w.what.contains("at least 29 minutes on 2 threads"),
        "{w}"
    );
    // An ordinary lesson has none, and `check` gives the errors alone.
    let plain = Lesson::from_str(&lesson("lecture-2d", "pixel: 1, 1", ""), "lessons/p.md").unwrap();
    assert_eq!(plain.check_with_warnings(&root(), 2), (Vec::new(), Vec::new()));
    assert!(big.check(&root()).is_empty());
}
