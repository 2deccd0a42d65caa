//! Scene input within limits: only regular files of bounded size are read, environment
//! images are checked against their header before decoding, every number has a range that
//! keeps everything derived from it finite, and every number reads back exactly.

use proptest::prelude::*;
use rayscope::geometry::Shape;
use rayscope::limits::{
    MAX_COEFFICIENT, MAX_COORDINATE, MAX_IOR, MAX_RADIANCE, MAX_RAY_DISTANCE, MAX_ROTATION_DEGREES,
    MAX_SCENE_BYTES, MAX_SHININESS, MAX_TIME, MIN_IOR,
};
use rayscope::material::GlossyLobe;
use rayscope::scene::spec::{
    CameraSpec, EnvironmentSpec, LightKind, LightSpec, MaterialRef, MaterialSpec, ObjectSpec, SceneSpec,
    SettingsSpec,
};
use rayscope::{RayTree, Scene, SceneError};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("rayscope-limits-{}-{name}", std::process::id()))
}

/// The shipped environment image, by absolute path.
fn sky() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/environment.png").to_owned()
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A structurally valid PNG (signature, IHDR, one tiny IDAT, IEND) whose header claims
/// `width × height` RGBA texels: 65 bytes.
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        png.extend_from_slice(&u32::try_from(data.len()).unwrap().to_be_bytes());
        let body: Vec<u8> = kind.iter().chain(data).copied().collect();
        png.extend_from_slice(&body);
        png.extend_from_slice(&crc32(&body).to_be_bytes());
    };
    let mut ihdr = width.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    png
}

/// The errors of a scene whose environment image is `image`, and how long they took.
fn environment_errors(image: &Path) -> (Vec<String>, Duration) {
    let src = format!(r#"{{ "environment": {{ "image": {:?} }} }}"#, image.to_str().unwrap());
    let start = Instant::now();
    let result = Scene::from_json_str(&src, "env.json");
    let took = start.elapsed();
    match result {
        Ok(_) => panic!("accepted {}", image.display()),
        Err(e) => (e.diagnostics().iter().map(ToString::to_string).collect(), took),
    }
}

/// Runs `f` on another thread; fails if it does not finish within ten seconds.
fn within_ten_seconds<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(f()));
    rx.recv_timeout(Duration::from_secs(10)).unwrap_or_else(|_| panic!("{what} did not return"))
}

#[test]
fn an_environment_header_claiming_a_huge_image_is_refused_before_decoding() {
    for (side, texels) in [(65535u32, "4294836225"), (16384, "268435456")] {
        let path = temp_path(&format!("bomb-{side}.png"));
        let png = png_claiming(side, side);
        assert!(png.len() < 100);
        std::fs::write(&path, &png).unwrap();
        let (e, took) = environment_errors(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(e.len(), 1, "{e:?}");
        assert!(e[0].contains("environment.image: cannot read PNG "), "{}", e[0]);
        assert!(
            e[0].ends_with(&format!(
                "the image is {side} × {side} = {texels} texels, more than the limit of 33554432 texels in all (as many as 8192 × 4096; either side may be longer)"
            )),
            "{}",
            e[0]
        );
        assert!(took < Duration::from_secs(2), "took {took:?}");
    }
}

#[test]
fn an_environment_that_is_not_a_png_or_not_a_file_is_named() {
    let path = temp_path("not-a.png");
    std::fs::write(&path, b"GIF89a, not a PNG at all").unwrap();
    let (e, _) = environment_errors(&path);
    std::fs::remove_file(&path).unwrap();
    assert!(e[0].contains("not a PNG file (it does not start with the PNG signature)"), "{}", e[0]);
    let (e, _) = environment_errors(&std::env::temp_dir());
    assert!(e[0].ends_with("not a regular file (a directory)"), "{}", e[0]);
}

#[cfg(unix)]
#[test]
fn dev_zero_and_fifos_are_refused_at_once() {
    let (e, took) =
        within_ten_seconds("/dev/zero as an image", || environment_errors(Path::new("/dev/zero")));
    assert!(e[0].ends_with("cannot read PNG /dev/zero: not a regular file (a character device)"), "{}", e[0]);
    assert!(took < Duration::from_secs(2));
    let e = within_ten_seconds("/dev/zero as a scene", || Scene::from_json_file("/dev/zero").unwrap_err());
    assert!(matches!(e, SceneError::Io { .. }));
    assert_eq!(e.to_string(), "cannot read scene file /dev/zero: not a regular file (a character device)");

    let fifo = temp_path("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo is not available: the FIFO case is not tested");
        return;
    }
    let path = fifo.clone();
    let e = within_ten_seconds("a FIFO as a scene", move || {
        Scene::from_json_file(&path).unwrap_err().to_string()
    });
    assert!(e.ends_with("not a regular file (a FIFO (named pipe))"), "{e}");
    let path = fifo.clone();
    let (e, _) = within_ten_seconds("a FIFO as an image", move || environment_errors(&path));
    assert!(e[0].ends_with("not a regular file (a FIFO (named pipe))"), "{}", e[0]);
    std::fs::remove_file(&fifo).unwrap();
}

#[test]
fn a_scene_file_over_the_size_limit_is_refused_without_reading_it() {
    let path = temp_path("huge.json");
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(MAX_SCENE_BYTES + 1).unwrap(); // sparse: nothing is written
    let start = Instant::now();
    let e = Scene::from_json_file(&path).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    assert!(start.elapsed() < Duration::from_secs(2));
    assert!(
        e.to_string().ends_with("too large: 67108865 bytes, the limit is 67108864 bytes (64 MiB)"),
        "{e}"
    );
    let e = Scene::from_json_file(std::env::temp_dir()).unwrap_err();
    assert!(e.to_string().ends_with("not a regular file (a directory)"), "{e}");
}

#[cfg(all(unix, feature = "cli"))]
#[test]
fn rayscope_check_dev_zero_answers_at_once() {
    let out = within_ten_seconds("rayscope check /dev/zero", || {
        std::process::Command::new(env!("CARGO_BIN_EXE_rayscope"))
            .args(["check", "/dev/zero"])
            .output()
            .unwrap()
    });
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot read scene file /dev/zero: not a regular file (a character device)"),
        "{err}"
    );
    assert_eq!(err.matches("character device").count(), 1, "{err}");
}

#[test]
fn a_plane_nearly_parallel_to_a_ray_is_not_hit_absurdly_far_away() {
    // The single pixel looks exactly along −z; the plane is tilted from it by 1e-300, so
    // they meet 1e300 away, and everything computed from such a hit would overflow.
    let scene = super::common::scene(
        r#"{ "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 1, "height": 1 },
             "background": [0.25, 0.5, 0.75], "lights": [ { "position": [0, 5, 5] } ],
             "objects": [ { "type": "plane", "point": [0, -1, 0], "normal": [0, 1, 1e-300],
                            "material": { "reflective": 1 } } ] }"#,
    );
    let tree = rayscope::trace_pixel(&scene, 0, 0).unwrap().into_tree();
    assert_eq!(tree.rays[0].direction, glam::DVec3::NEG_Z);
    assert!(tree.rays[0].hit.is_none(), "{:?}", tree.rays[0].hit);
    assert_eq!(tree.color, glam::DVec3::new(0.25, 0.5, 0.75));
}

// ---------------------------------------------------------------------------------------
// Random scenes within and at the edges of the documented ranges.

/// Numbers in `[0, max]`, favouring the edges: zero, tiny, the limit, near it, and ordinary.
fn up_to(max: f64) -> BoxedStrategy<f64> {
    prop_oneof![
        3 => (0.0..=1.0f64).prop_map(move |f| f * max.min(10.0)),
        1 => Just(0.0),
        1 => Just(max),
        1 => (0.5..=1.0f64).prop_map(move |f| f * max),
        1 => (-300.0..0.0f64).prop_map(move |e| 10f64.powf(e) * max.min(1.0)),
        1 => (0.0..=1.0f64).prop_map(move |f| max.powf(f)),
    ]
    .boxed()
}

fn signed(max: f64) -> BoxedStrategy<f64> {
    (up_to(max), any::<bool>()).prop_map(|(x, negative)| if negative { -x } else { x }).boxed()
}

fn positive(max: f64) -> BoxedStrategy<f64> {
    up_to(max).prop_map(|x| if x > 0.0 { x } else { 1e-300 }).boxed()
}

fn point() -> BoxedStrategy<[f64; 3]> {
    prop::array::uniform3(signed(MAX_COORDINATE)).boxed()
}

fn colour() -> BoxedStrategy<[f64; 3]> {
    prop::array::uniform3(up_to(MAX_RADIANCE)).boxed()
}

fn camera() -> impl Strategy<Value = CameraSpec> {
    let frame = prop_oneof![
        Just(([0.0, 1.0, 5.0], [0.0, 0.5, 0.0], [0.0, 1.0, 0.0])),
        (point(), point(), prop_oneof![Just([0.0, 1.0, 0.0]), point()]),
    ];
    let fov = prop_oneof![Just(5e-324), Just(180f64.next_down()), 0.001..180.0, 20.0..90.0];
    let lens =
        (prop_oneof![3 => Just(0.0), 1 => up_to(MAX_COORDINATE)], prop::option::of(positive(MAX_COORDINATE)));
    let shutter = (signed(MAX_TIME), signed(MAX_TIME)).prop_map(|(a, b)| [a.min(b), a.max(b)]);
    (frame, fov, lens, prop_oneof![Just([0.0, 0.0]), shutter]).prop_map(
        |((position, look_at, up), fov, (aperture, focus_distance), shutter)| CameraSpec {
            position,
            look_at,
            up,
            fov,
            width: 8,
            height: 6,
            aperture,
            focus_distance,
            shutter,
        },
    )
}

fn material() -> impl Strategy<Value = MaterialSpec> {
    use prop::option::of;
    let coefficients = (of(up_to(MAX_COEFFICIENT)), of(up_to(MAX_COEFFICIENT)), of(up_to(MAX_COEFFICIENT)));
    let weights = (of(up_to(1.0)), of(up_to(1.0)), of(up_to(1.0)));
    let ior = prop_oneof![Just(MIN_IOR), Just(MAX_IOR), MIN_IOR..MAX_IOR, 1.0..2.0];
    let glossy = of(prop_oneof![Just(GlossyLobe::Square), Just(GlossyLobe::Phong)]);
    (of(colour()), coefficients, of(up_to(MAX_SHININESS)), weights, of(ior), glossy, of(0..3u32)).prop_map(
        |(
            color,
            (ambient, diffuse, specular),
            shininess,
            (reflective, transparency, roughness),
            ior,
            glossy,
            priority,
        )| {
            MaterialSpec {
                color,
                ambient,
                diffuse,
                specular,
                shininess,
                reflective,
                transparency,
                ior,
                roughness,
                glossy,
                priority,
            }
        },
    )
}

fn object() -> impl Strategy<Value = ObjectSpec> {
    let shape = prop_oneof![
        (point(), positive(MAX_COORDINATE)).prop_map(|(c, r)| ObjectSpec::sphere(c, r)),
        (point(), positive(MAX_COORDINATE), point())
            .prop_map(|(c, r, end)| ObjectSpec { center_end: Some(end), ..ObjectSpec::sphere(c, r) }),
        (point(), prop_oneof![Just([0.0, 1.0, 0.0]), point()]).prop_map(|(p, n)| ObjectSpec::plane(p, n)),
        prop::array::uniform3(point()).prop_map(ObjectSpec::triangle),
        (point(), prop::array::uniform3(positive(2.0 * MAX_COORDINATE))).prop_map(|(min, size)| {
            let max = [0, 1, 2].map(|i| (min[i] + size[i]).min(MAX_COORDINATE));
            ObjectSpec::aabox(min, max)
        }),
    ];
    (shape, prop::option::weighted(0.8, material()))
        .prop_map(|(o, m)| ObjectSpec { material: m.map(MaterialRef::Inline), ..o })
}

fn light() -> impl Strategy<Value = LightSpec> {
    (0..3u8, point(), colour(), up_to(MAX_RADIANCE), point(), point(), positive(MAX_COORDINATE)).prop_map(
        |(kind, position, color, intensity, u, v, radius)| {
            let kind = [LightKind::Point, LightKind::Rect, LightKind::Sphere][usize::from(kind)];
            LightSpec {
                kind,
                name: None,
                position,
                color,
                intensity,
                u: (kind == LightKind::Rect).then_some(u),
                v: (kind == LightKind::Rect).then_some(v),
                radius: (kind == LightKind::Sphere).then_some(radius),
            }
        },
    )
}

fn scene() -> impl Strategy<Value = SceneSpec> {
    let environment = prop::option::of(
        (up_to(MAX_RADIANCE), signed(MAX_ROTATION_DEGREES))
            .prop_map(|(intensity, rotation)| EnvironmentSpec { image: sky(), intensity, rotation }),
    );
    let settings = (0..=5u32, 1..=2u32, prop_oneof![Just(0.0), Just(1e-3), up_to(1.0)]).prop_map(
        |(max_depth, samples_per_pixel, cutoff)| SettingsSpec {
            max_depth,
            samples_per_pixel,
            cutoff,
            ..SettingsSpec::default()
        },
    );
    (
        camera(),
        prop::option::of(colour()),
        settings,
        environment,
        prop::collection::vec(light(), 1..4),
        prop::collection::vec(object(), 1..6),
    )
        .prop_map(|(camera, background, settings, environment, lights, objects)| SceneSpec {
            camera,
            background,
            settings,
            environment,
            lights,
            objects,
            ..SceneSpec::default()
        })
}

fn finite3(what: &str, v: glam::DVec3) -> Result<(), TestCaseError> {
    prop_assert!(v.is_finite(), "{} is not finite: {:?}", what, v);
    Ok(())
}

/// How far from the origin any point of a ray tree may be: the scene's extent (a moving
/// sphere at the end of the longest shutter), plus one [`MAX_RAY_DISTANCE`] per bounce.
const REACH: f64 = 3.0 * MAX_COORDINATE * MAX_TIME + 70.0 * MAX_RAY_DISTANCE;

fn bounded(what: &str, p: glam::DVec3) -> Result<(), TestCaseError> {
    finite3(what, p)?;
    prop_assert!(p.abs().max_element() <= REACH, "{} is too far out: {:?}", what, p);
    Ok(())
}

fn finite(what: &str, x: f64) -> Result<(), TestCaseError> {
    prop_assert!(x.is_finite(), "{} is not finite: {}", what, x);
    Ok(())
}

/// Every number in the tree is finite.
fn check_tree(tree: &RayTree) -> Result<(), TestCaseError> {
    finite3("the sample colour", tree.color)?;
    for r in &tree.rays {
        let id = r.id;
        bounded(&format!("ray {id} origin"), r.origin)?;
        finite3(&format!("ray {id} direction"), r.direction)?;
        finite(&format!("ray {id} weight"), r.weight)?;
        finite3(&format!("ray {id} colour"), r.color)?;
        if let Some(local) = r.local {
            finite3(&format!("ray {id} local colour"), local)?;
        }
        if let Some(p) = r.light_point {
            finite3(&format!("ray {id} light point"), p)?;
        }
        if let Some(hit) = &r.hit {
            prop_assert!(hit.t > 0.0 && hit.t <= MAX_RAY_DISTANCE, "ray {} t = {}", id, hit.t);
            bounded(&format!("ray {id} hit point"), hit.point)?;
            finite3(&format!("ray {id} normal"), hit.normal)?;
        }
        if let Some(f) = &r.fresnel {
            for (name, x) in
                [("n1", f.n1), ("n2", f.n2), ("cos_i", f.cos_i), ("R", f.reflectance), ("T", f.transmittance)]
            {
                finite(&format!("ray {id} fresnel {name}"), x)?;
            }
            if let Some(c) = f.cos_t {
                finite(&format!("ray {id} fresnel cos_t"), c)?;
            }
        }
    }
    for e in &tree.events {
        match *e {
            rayscope::Event::Hit { t, .. } => finite("an event's t", t)?,
            rayscope::Event::FresnelSplit { reflectance, transmittance, .. } => {
                finite("an event's R", reflectance)?;
                finite("an event's T", transmittance)?;
            }
            rayscope::Event::LocalShade { color, .. } | rayscope::Event::Return { color, .. } => {
                finite3("an event's colour", color)?;
            }
            _ => {}
        }
    }
    Ok(())
}

/// A valid scene with every kind of field, for the out-of-range cases.
fn base_scene() -> SceneSpec {
    let glass = MaterialSpec {
        ior: Some(1.5),
        shininess: Some(40.0),
        specular: Some(0.5),
        reflective: Some(0.5),
        ..MaterialSpec::default()
    };
    SceneSpec {
        background: Some([0.1, 0.2, 0.3]),
        environment: Some(EnvironmentSpec { image: sky(), intensity: 1.0, rotation: 0.0 }),
        lights: vec![LightSpec {
            kind: LightKind::Point,
            name: None,
            position: [0.0, 5.0, 5.0],
            color: [1.0; 3],
            intensity: 1.0,
            u: None,
            v: None,
            radius: None,
        }],
        objects: vec![
            ObjectSpec { material: Some(MaterialRef::Inline(glass)), ..ObjectSpec::sphere([0.0; 3], 1.0) },
            ObjectSpec::plane([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
            ObjectSpec::triangle([[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
            ObjectSpec::aabox([-1.0; 3], [1.0; 3]),
        ],
        ..SceneSpec::default()
    }
}

/// A field of [`base_scene`], its path, and its range `[min, max]` (`positive`: `min`
/// excluded).
struct Field {
    path: &'static str,
    min: f64,
    max: f64,
    positive: bool,
    set: fn(&mut SceneSpec, f64),
}

fn inline(s: &mut SceneSpec) -> &mut MaterialSpec {
    match &mut s.objects[0].material {
        Some(MaterialRef::Inline(m)) => m,
        _ => unreachable!("the base scene's sphere has an inline material"),
    }
}

const C: f64 = MAX_COORDINATE;

fn fields() -> Vec<Field> {
    let f = |path, min, max, positive, set| Field { path, min, max, positive, set };
    vec![
        f("camera.position[0]", -C, C, false, |s, x| s.camera.position[0] = x),
        f("camera.look_at[2]", -C, C, false, |s, x| s.camera.look_at[2] = x),
        f("camera.up[1]", -C, C, false, |s, x| s.camera.up[1] = x),
        f("camera.fov", 0.0, 180f64.next_down(), true, |s, x| s.camera.fov = x),
        f("camera.aperture", 0.0, C, false, |s, x| s.camera.aperture = x),
        f("camera.focus_distance", 0.0, C, true, |s, x| s.camera.focus_distance = Some(x)),
        f("camera.shutter[0]", -MAX_TIME, MAX_TIME, false, |s, x| s.camera.shutter = [x, MAX_TIME]),
        f("background[1]", 0.0, MAX_RADIANCE, false, |s, x| s.background = Some([0.0, x, 0.0])),
        f("settings.cutoff", 0.0, 1.0, false, |s, x| s.settings.cutoff = x),
        f("environment.intensity", 0.0, MAX_RADIANCE, false, |s, x| {
            s.environment.as_mut().unwrap().intensity = x;
        }),
        f("environment.rotation", -MAX_ROTATION_DEGREES, MAX_ROTATION_DEGREES, false, |s, x| {
            s.environment.as_mut().unwrap().rotation = x;
        }),
        f("lights[0].position[1]", -C, C, false, |s, x| s.lights[0].position[1] = x),
        f("lights[0].color[2]", 0.0, MAX_RADIANCE, false, |s, x| s.lights[0].color[2] = x),
        f("lights[0].intensity", 0.0, MAX_RADIANCE, false, |s, x| s.lights[0].intensity = x),
        f("lights[0].radius", 0.0, C, true, |s, x| {
            s.lights[0].kind = LightKind::Sphere;
            s.lights[0].radius = Some(x);
        }),
        f("lights[0].u[0]", -C, C, false, |s, x| {
            s.lights[0].kind = LightKind::Rect;
            s.lights[0].u = Some([x, 0.0, 1.0]);
            s.lights[0].v = Some([0.0, 1.0, 0.0]);
        }),
        f("objects[0].center[0]", -C, C, false, |s, x| s.objects[0].center = Some([x, 0.0, 0.0])),
        f("objects[0].radius", 0.0, C, true, |s, x| s.objects[0].radius = Some(x)),
        f("objects[0].center_end[2]", -C, C, false, |s, x| s.objects[0].center_end = Some([0.0, 0.0, x])),
        f("objects[0].material.color[0]", 0.0, MAX_RADIANCE, false, |s, x| {
            inline(s).color = Some([x, 0.0, 0.0])
        }),
        f("objects[0].material.ambient", 0.0, MAX_COEFFICIENT, false, |s, x| inline(s).ambient = Some(x)),
        f("objects[0].material.diffuse", 0.0, MAX_COEFFICIENT, false, |s, x| inline(s).diffuse = Some(x)),
        f("objects[0].material.specular", 0.0, MAX_COEFFICIENT, false, |s, x| inline(s).specular = Some(x)),
        f("objects[0].material.shininess", 0.0, MAX_SHININESS, false, |s, x| inline(s).shininess = Some(x)),
        f("objects[0].material.reflective", 0.0, 1.0, false, |s, x| inline(s).reflective = Some(x)),
        f("objects[0].material.transparency", 0.0, 1.0, false, |s, x| inline(s).transparency = Some(x)),
        f("objects[0].material.roughness", 0.0, 1.0, false, |s, x| inline(s).roughness = Some(x)),
        f("objects[0].material.ior", MIN_IOR, MAX_IOR, false, |s, x| inline(s).ior = Some(x)),
        f("objects[1].point[1]", -C, C, false, |s, x| s.objects[1].point = Some([0.0, x, 0.0])),
        f("objects[1].normal[2]", -C, C, false, |s, x| s.objects[1].normal = Some([0.0, 1.0, x])),
        f("objects[2].vertices[1][0]", -C, C, false, |s, x| {
            s.objects[2].vertices.as_mut().unwrap()[1][0] = x
        }),
        f("objects[3].min[1]", -C, C, false, |s, x| s.objects[3].min.as_mut().unwrap()[1] = x),
        f("objects[3].max[1]", -C, C, false, |s, x| s.objects[3].max.as_mut().unwrap()[1] = x),
    ]
}

/// A value outside `[min, max]` (or `(min, max]`), chosen by `pick`.
fn outside(field: &Field, pick: usize) -> f64 {
    let below = if field.positive { field.min } else { field.min.next_down() };
    [
        field.max.next_up(),
        field.max * 2.0 + 1.0,
        1e308,
        f64::INFINITY,
        f64::NAN,
        below,
        below - 1.0,
        -1e308,
        f64::NEG_INFINITY,
    ][pick % 9]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn nothing_derived_from_an_accepted_scene_is_infinite_or_nan(spec in scene()) {
        let Ok(scene) = Scene::from_spec(&spec) else { return Ok(()) };
        let image = rayscope::render(&scene);
        for (i, c) in image.pixels.iter().enumerate() {
            prop_assert!(c.is_finite(), "pixel {} is {:?}", i, c);
        }
        for (x, y) in (0..8).flat_map(|x| (0..6).map(move |y| (x, y))) {
            let trace = rayscope::trace_pixel(&scene, x, y).unwrap();
            finite3("the pixel colour", trace.color)?;
            for tree in &trace.samples {
                check_tree(tree)?;
            }
        }
    }

    #[test]
    fn a_value_out_of_range_is_rejected_at_its_path(which in 0..33usize, pick in 0..9usize) {
        let fields = fields();
        let field = &fields[which % fields.len()];
        let mut spec = base_scene();
        let valid = 0.5f64.clamp(field.min, field.max);
        (field.set)(&mut spec, valid);
        prop_assert!(Scene::from_spec(&spec).is_ok(), "{} = {} is refused", field.path, valid);
        let x = outside(field, pick);
        (field.set)(&mut spec, x);
        let e = Scene::from_spec(&spec).err();
        let d = e.as_ref().map(SceneError::diagnostics).unwrap_or_default();
        prop_assert!(!d.is_empty(), "{} = {} was accepted", field.path, x);
        prop_assert!(d.iter().any(|d| d.path == field.path), "{} = {}: {:?}", field.path, x, d);
        prop_assert!(d.len() == 1, "{} = {}: one problem, one error: {:?}", field.path, x, d);
    }

    #[test]
    fn every_number_reads_back_bit_for_bit(
        center in prop::array::uniform3(bits_within(MAX_COORDINATE)),
        radius in bits_within(MAX_COORDINATE).prop_map(f64::abs).prop_filter("> 0", |r| *r > 0.0),
        intensity in bits_within(MAX_RADIANCE).prop_map(f64::abs),
        ior in MIN_IOR..=MAX_IOR,
        exponent_form in any::<bool>(),
    ) {
        let show = |x: f64| if exponent_form { format!("{x:.16e}") } else { format!("{x:?}") };
        let src = format!(
            r#"{{ "lights": [ {{ "position": [0, 5, 0], "intensity": {} }} ],
                 "objects": [ {{ "type": "sphere", "center": [{}, {}, {}], "radius": {},
                                 "material": {{ "ior": {} }} }} ] }}"#,
            show(intensity), show(center[0]), show(center[1]), show(center[2]), show(radius), show(ior)
        );
        let scene = Scene::from_json_str(&src, "exact.json").unwrap_or_else(|e| panic!("{e}\n{src}"));
        let Shape::Sphere(sphere) = scene.objects[0].shape else { panic!("not a sphere") };
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&sphere.center.to_array()), bits(&center));
        prop_assert_eq!(sphere.radius.to_bits(), radius.to_bits());
        prop_assert_eq!(scene.lights[0].intensity.to_bits(), intensity.to_bits());
        prop_assert_eq!(scene.materials[scene.objects[0].material].ior.to_bits(), ior.to_bits());
    }
}

/// Any `f64` (every mantissa, every exponent, subnormals, both signs) of magnitude at most
/// `max`.
fn bits_within(max: f64) -> impl Strategy<Value = f64> {
    let top = (max.to_bits() >> 52) & 0x7ff;
    (any::<bool>(), 0..=top, any::<u64>()).prop_map(move |(negative, exponent, mantissa)| {
        let x = f64::from_bits((exponent << 52) | (mantissa & ((1 << 52) - 1)));
        let x = x.min(max);
        if negative { -x } else { x }
    })
}

#[test]
fn twenty_thousand_bad_objects_give_a_quick_capped_list_of_problems() {
    let objects = vec![r#"{"type": "sphere", "center": [0, 0, 0], "radius": -1}"#; 20_000].join(",");
    let src = format!(r#"{{"objects": [{objects}]}}"#);
    let err = rayscope::Scene::from_json_str(&src, "many.json").unwrap_err();
    let diagnostics = err.diagnostics();
    assert_eq!(diagnostics.len(), rayscope::limits::MAX_DIAGNOSTICS + 1);
    assert_eq!(diagnostics[0].path, "objects[0].radius");
    let last = diagnostics.last().unwrap();
    assert_eq!(
        last.message,
        format!("and {} more like these, not shown", 20_000 - rayscope::limits::MAX_DIAGNOSTICS)
    );
}

#[test]
fn numbers_beyond_f64_past_the_listed_ones_are_counted_not_placed() {
    // 20,000 of them in one list and one in each of 3,000 objects: each listed one is
    // placed at its token, and the rest counted in the last line (placing each read the
    // file from its start, minutes for a file of this kind).
    let numbers = vec!["1e999"; 20_000].join(",");
    let objects = vec![r#"{"type": "sphere", "center": [0, 0, -1e999], "radius": 1}"#; 3_000].join(",");
    let src = format!(r#"{{"background": [{numbers}], "objects": [{objects}]}}"#);
    let err = rayscope::Scene::from_json_str(&src, "huge.json").unwrap_err();
    let diagnostics = err.diagnostics();
    assert_eq!(diagnostics.len(), rayscope::limits::MAX_DIAGNOSTICS + 1);
    assert_eq!(diagnostics[0].path, "background[0]");
    assert_eq!((diagnostics[0].line, diagnostics[0].column), (1, 17));
    assert_eq!(diagnostics[5].path, "background[5]");
    assert!(
        diagnostics[0].message.contains("the number 1e999 is out of range"),
        "{}",
        diagnostics[0].message
    );
    let last = diagnostics.last().unwrap();
    assert_eq!(
        last.message,
        format!("and {} more like these, not shown", 23_000 - rayscope::limits::MAX_DIAGNOSTICS)
    );
}
