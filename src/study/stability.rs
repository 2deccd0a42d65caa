//! Where methods fail: the scene rendered at scales from 10⁻⁶ to 10⁶ with each ray-offset
//! method, against the robust offset at the same scale.
//!
//! At each scale every length in the scene (camera, lights, shapes) is multiplied by the
//! scale, so a correct tracer draws the same picture. Per method it counts the acne pixels
//! (those whose colour differs from the robust render at scale 1 by more than [`ACNE`]), among
//! them the light leaks (pixels brighter than they should be) and the missed hits (pixels that show the background where the robust render shows an object) and
//! the self-intersections: secondary rays whose first hit, or shadow rays whose blocker, is
//! the surface they left, closer than 10⁻⁶ of the scale.
//!
//! A second sweep ([`sweep_grazing`]) tilts a floor of two triangles toward grazing: the
//! camera and the light go down from 30° above it to 10⁻⁷°, so primary rays meet the floor
//! and shadow rays leave it at that angle. It sets each ray offset and Möller–Trumbore's
//! triangle test against the robust render at the same angle.

use crate::geometry::{Methods, Offset, Ray, RayKind, Shape, SphereRoots};
use crate::render::try_render_with;
use crate::tracer::{HitInfo, Observer};
use crate::{Image, LightArea, Scene};
use serde::Serialize;

/// A pixel is acne when a channel differs from the robust render by more than this.
pub const ACNE: f32 = 0.02;

/// The scales swept: every decade from 10⁻⁶ to 10⁶.
#[must_use]
pub fn scales() -> Vec<f64> {
    (-6..=6).map(|e| 10f64.powi(e)).collect()
}

/// The methods compared: the robust default and its naive counterparts.
#[must_use]
pub fn methods() -> Vec<(String, Methods)> {
    let offset = |o: Offset| Methods { offset: o, ..Methods::default() };
    vec![
        ("robust".into(), Methods::default()),
        ("none".into(), offset(Offset::None)),
        ("epsilon:1e-4".into(), offset(Offset::Epsilon(1e-4))),
        ("epsilon:1e-9".into(), offset(Offset::Epsilon(1e-9))),
        ("normal-epsilon:1e-4".into(), offset(Offset::NormalEpsilon(1e-4))),
    ]
}

/// `scene` seen from `k` times as far away through a lens `k` times longer: nearly the same
/// picture, but every object is now small and far from the rays' origin, which is where
/// the textbook sphere quadratic cancels.
#[must_use]
pub fn zoomed(scene: &Scene, k: f64) -> Scene {
    let mut out = scene.clone();
    let c = &mut out.camera;
    let target = c.position + c.forward * c.focus_distance;
    c.position = target - c.forward * (c.focus_distance * k);
    c.focus_distance *= k;
    c.fov_degrees = 2.0 * ((c.fov_degrees.to_radians() * 0.5).tan() / k).atan().to_degrees();
    out
}

/// `scene` with every length multiplied by `s`.
#[must_use]
pub fn scaled(scene: &Scene, s: f64) -> Scene {
    let mut out = scene.clone();
    let c = &mut out.camera;
    c.position *= s;
    c.aperture *= s;
    c.focus_distance *= s;
    for l in &mut out.lights {
        l.position *= s;
        l.area = match l.area {
            LightArea::Point => LightArea::Point,
            LightArea::Rect { u, v } => LightArea::Rect { u: u * s, v: v * s },
            LightArea::Sphere { radius } => LightArea::Sphere { radius: radius * s },
        };
    }
    for o in std::sync::Arc::make_mut(&mut out.objects).iter_mut() {
        match &mut o.shape {
            Shape::Sphere(sp) => {
                sp.center *= s;
                sp.radius *= s;
            }
            Shape::MovingSphere(m) => {
                m.start.center *= s;
                m.start.radius *= s;
                m.velocity *= s;
            }
            Shape::Plane(p) => p.point *= s,
            Shape::Triangle(t) => t.vertices.iter_mut().for_each(|v| *v *= s),
            Shape::Box(b) => {
                b.min *= s;
                b.max *= s;
            }
        }
    }
    out.rebuild_acceleration();
    out
}

/// One method at one scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// The method.
    pub method: String,
    /// What was swept: `scale` (every length times the scale), `distance` (the camera
    /// `scale` times as far, zoomed in to match) or `grazing` (`scale` is the angle above
    /// the floor, in degrees).
    pub sweep: &'static str,
    /// The scene's scale, or the camera distance factor.
    pub scale: f64,
    /// Pixels that differ from the robust render at scale 1 (the same picture, were every
    /// method exact).
    pub acne_pixels: usize,
    /// Their share of the image.
    pub acne_fraction: f64,
    /// Of them, the pixels that show the background where the robust render shows an
    /// object: hits the method lost (0 for a scene with an environment map).
    pub missed_pixels: usize,
    /// Of them, the pixels brighter than the robust render in every channel that differs:
    /// light that leaked through a surface (a shadow ray that started beyond its blocker).
    pub leak_pixels: usize,
    /// Secondary rays spawned.
    pub spawned: u64,
    /// Of them, the ones that hit the surface they left.
    pub self_intersections: u64,
    /// Self-intersections per 2¹⁶ spawned rays.
    pub self_intersections_per_65536: f64,
}

impl Point {
    /// The point of `method` whose render `image` should have been `truth`.
    #[allow(clippy::too_many_arguments)]
    fn of(
        method: &str,
        sweep: &'static str,
        scale: f64,
        image: &Image,
        truth: &Image,
        background: Option<glam::Vec3>,
        spawned: u64,
        self_hits: u64,
    ) -> Point {
        let wrong = image
            .pixels
            .iter()
            .zip(&truth.pixels)
            .filter(|(a, b)| (**a - **b).abs().max_element() > ACNE)
            .count();
        let leaks = image
            .pixels
            .iter()
            .zip(&truth.pixels)
            .filter(|(a, b)| {
                let d = **a - **b;
                d.max_element() > ACNE && d.min_element() >= -ACNE
            })
            .count();
        let missed = background.map_or(0, |bg| {
            image.pixels.iter().zip(&truth.pixels).filter(|(a, b)| **a == bg && **b != bg).count()
        });
        Point {
            method: method.to_string(),
            sweep,
            scale,
            acne_pixels: wrong,
            acne_fraction: wrong as f64 / image.pixels.len().max(1) as f64,
            missed_pixels: missed,
            leak_pixels: leaks,
            spawned,
            self_intersections: self_hits,
            self_intersections_per_65536: if spawned > 0 {
                self_hits as f64 * 65536.0 / spawned as f64
            } else {
                0.0
            },
        }
    }
}

/// Counts secondary rays and those that hit the surface they left, nearer than `near`.
struct SelfHits {
    near: f64,
    /// The object each open camera-side ray hit (`None` until it hits, or for a miss).
    stack: Vec<Option<usize>>,
    spawned: u64,
    self_hits: u64,
}

impl Observer for SelfHits {
    fn ray_started(&mut self, kind: RayKind, _depth: u32, _ray: &Ray, _weight: f64, _light: Option<usize>) {
        if kind != RayKind::Primary {
            self.spawned += 1;
        }
        self.stack.push(None);
    }
    fn ray_hit(&mut self, hit: &HitInfo) {
        let n = self.stack.len();
        // A camera-side ray's hit on the surface its parent hit.
        if n >= 2 && self.stack[n - 2] == Some(hit.object) && hit.t < self.near {
            self.self_hits += 1;
        }
        if let Some(top) = self.stack.last_mut() {
            *top = Some(hit.object);
        }
    }
    fn shadow_tested(&mut self, _light: usize, blocker: Option<(usize, f64)>) {
        let n = self.stack.len();
        if let Some((object, t)) = blocker
            && n >= 2
            && self.stack[n - 2] == Some(object)
            && t < self.near
        {
            self.self_hits += 1;
        }
    }
    fn ray_finished(&mut self, _color: crate::Color, _stop: Option<crate::tracer::Stop>) {
        self.stack.pop();
    }
}

/// Renders `scene` (already scaled by `scale`) with `methods`, counting self-intersections.
fn render_counting(
    scene: &Scene,
    methods: Methods,
    scale: f64,
) -> Result<(Image, u64, u64), super::StudyError> {
    let mut s = scene.clone();
    s.settings.methods = methods;
    let counts = std::sync::Mutex::new((0u64, 0u64));
    let near = 1e-6 * scale;
    // One observer per row; their counts are added up as rows finish.
    struct Row<'a> {
        inner: SelfHits,
        total: &'a std::sync::Mutex<(u64, u64)>,
    }
    impl Observer for Row<'_> {
        fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
            self.inner.ray_started(kind, depth, ray, weight, light);
        }
        fn ray_hit(&mut self, hit: &HitInfo) {
            self.inner.ray_hit(hit);
        }
        fn shadow_tested(&mut self, light: usize, blocker: Option<(usize, f64)>) {
            self.inner.shadow_tested(light, blocker);
        }
        fn ray_finished(&mut self, color: crate::Color, stop: Option<crate::tracer::Stop>) {
            self.inner.ray_finished(color, stop);
        }
    }
    impl Drop for Row<'_> {
        fn drop(&mut self) {
            if let Ok(mut t) = self.total.lock() {
                t.0 += self.inner.spawned;
                t.1 += self.inner.self_hits;
            }
        }
    }
    let image = try_render_with(
        &s,
        || Row { inner: SelfHits { near, stack: Vec::new(), spawned: 0, self_hits: 0 }, total: &counts },
        &|| {},
    )?
    .image;
    let (spawned, self_hits) = counts.into_inner().unwrap_or((0, 0));
    Ok((image, spawned, self_hits))
}

/// A sweep's results, and the images at each scale (robust first) for a gallery.
pub struct Sweep {
    /// Every (method, scale) point.
    pub points: Vec<Point>,
    /// Per scale, each method's image (in [`methods`] order).
    pub images: Vec<(f64, Vec<(String, Image)>)>,
}

/// Sweeps `scene` over [`scales`] with every one of [`methods`]; `done` is called after each
/// render.
pub fn sweep(scene: &Scene, done: &dyn Fn(&str, f64)) -> Result<Sweep, super::StudyError> {
    let mut points = Vec::new();
    let mut images = Vec::new();
    // The picture every scale should give: the robust render at scale 1.
    let (truth, _, _) = render_counting(scene, Methods::default(), 1.0)?;
    let background = background_of(scene);
    for scale in scales() {
        let at = scaled(scene, scale);
        let mut row = Vec::new();
        for (name, methods) in methods() {
            let (image, spawned, self_hits) = render_counting(&at, methods, scale)?;
            points.push(Point::of(&name, "scale", scale, &image, &truth, background, spawned, self_hits));
            done(&name, scale);
            row.push((name, image));
        }
        images.push((scale, row));
    }
    // The sphere roots: the camera moved back and zoomed in, against the stable roots at
    // the same distance.
    let naive = Methods { sphere: SphereRoots::Naive, ..Methods::default() };
    for k in (0..=8).map(|e| 10f64.powi(e)) {
        let at = zoomed(scene, k);
        let (stable, _, _) = render_counting(&at, Methods::default(), 1.0)?;
        let (image, spawned, self_hits) = render_counting(&at, naive, 1.0)?;
        points.push(Point::of(
            "naive sphere",
            "distance",
            k,
            &image,
            &stable,
            background,
            spawned,
            self_hits,
        ));
        done("naive sphere (camera distance)", k);
    }
    Ok(Sweep { points, images })
}

/// The colour a pixel that sees nothing has, as the image stores it (`None` with an
/// environment map, whose misses vary).
fn background_of(scene: &Scene) -> Option<glam::Vec3> {
    scene.environment.is_none().then(|| crate::image::as_stored(scene.background).as_vec3())
}

/// The angles of [`sweep_grazing`], in degrees above the floor.
#[must_use]
pub fn grazing_angles() -> Vec<f64> {
    vec![30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
}

/// A 2 × 2 floor of two triangles seen, and lit, from `angle` degrees above it. The
/// camera looks at the floor's centre (across the triangles' shared diagonal) through a
/// field of view narrowed so that the floor fills the image; the light is on the far side,
/// where the floor mirrors it into the camera. The floor is purely specular (shininess 1),
/// so a lit pixel is about 1 however flat the light falls (a diffuse floor would fade as
/// sin(angle)) and a shadowed one 0. The background is blue, so a lost hit shows.
#[must_use]
pub fn grazing_scene(angle: f64) -> Scene {
    let (s, c) = angle.to_radians().sin_cos();
    let fov = 2.0 * (0.5 * s / 3.0).atan().to_degrees();
    let json = format!(
        r#"{{ "name": "grazing {angle}°",
            "camera": {{ "position": [0, {cy}, {cz}], "look_at": [0, 0, 0], "fov": {fov}, "width": 32, "height": 32 }},
            "background": [0, 0, 1],
            "settings": {{ "max_depth": 0 }},
            "lights": [ {{ "position": [0, {ly}, {lz}] }} ],
            "materials": {{ "floor": {{ "color": [1, 1, 1], "ambient": 0, "diffuse": 0, "specular": 1, "shininess": 1 }} }},
            "objects": [
              {{ "type": "triangle", "vertices": [[-1, 0, -1], [1, 0, -1], [1, 0, 1]], "material": "floor" }},
              {{ "type": "triangle", "vertices": [[-1, 0, -1], [1, 0, 1], [-1, 0, 1]], "material": "floor" }} ] }}"#,
        cy = 3.0 * s,
        cz = -3.0 * c,
        ly = 10.0 * s,
        lz = 10.0 * c,
    );
    Scene::from_json_str(&json, "grazing.json").expect("the grazing scene is valid")
}

/// Sweeps [`grazing_scene`] over [`grazing_angles`] with every one of [`methods`] and with
/// Möller–Trumbore's triangle test, each against the robust render at the same angle.
pub fn sweep_grazing(done: &dyn Fn(&str, f64)) -> Result<Vec<Point>, super::StudyError> {
    let mut all = methods();
    all.push((
        "moller-trumbore".into(),
        Methods { triangle: crate::geometry::TriangleTest::MollerTrumbore, ..Methods::default() },
    ));
    let mut points = Vec::new();
    for angle in grazing_angles() {
        let scene = grazing_scene(angle);
        let background = background_of(&scene);
        let (truth, _, _) = render_counting(&scene, Methods::default(), 1.0)?;
        for (name, methods) in &all {
            let (image, spawned, self_hits) = render_counting(&scene, *methods, 1.0)?;
            points.push(Point::of(name, "grazing", angle, &image, &truth, background, spawned, self_hits));
            done(name, angle);
        }
    }
    Ok(points)
}
