//! Numerical properties found by an independent check: triangles are watertight (no ray
//! slips between triangles that share an edge or a vertex), a Phong exponent of 0 adds no
//! highlight facing away, and nested transparent objects refract by Snell's law with the
//! indices of the media on both sides of each interface.

use glam::DVec3;
use proptest::prelude::*;
use rayscope::geometry::{Ray, Triangle};

// ---------------------------------------------------------------------------------------
// Watertight triangles
// ---------------------------------------------------------------------------------------

/// Two unit vectors completing the unit vector `a` to an orthonormal basis.
fn frame(a: DVec3) -> (DVec3, DVec3) {
    let helper = if a.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let u = a.cross(helper).normalize();
    (u, a.cross(u))
}

fn unit(z: f64, phi: f64) -> DVec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// A direction within `max_deg` degrees of `a` or of `-a`, from three uniform numbers.
fn near_axis(a: DVec3, max_deg: f64, q: [f64; 3]) -> DVec3 {
    let (u, v) = frame(a);
    let theta = max_deg.to_radians() * q[0];
    let phi = std::f64::consts::TAU * q[1];
    let side = if q[2] < 0.5 { 1.0 } else { -1.0 };
    (a * (side * theta.cos()) + (u * phi.cos() + v * phi.sin()) * theta.sin()).normalize()
}

/// How many of `rays` hit none of `triangles`.
fn misses(triangles: &[Triangle], rays: &[Ray]) -> usize {
    rays.iter().filter(|ray| triangles.iter().all(|t| t.intersect(ray).is_none())).count()
}

/// A ray from `origin` aimed exactly at `target`.
fn aimed(origin: DVec3, target: DVec3) -> Ray {
    Ray::new(origin, (target - origin).normalize())
}

/// A closed fan of `rim.len()` triangles around `centre`, counter-clockwise.
fn fan_triangles(centre: DVec3, rim: &[DVec3]) -> Vec<Triangle> {
    (0..rim.len()).map(|j| Triangle { vertices: [centre, rim[j], rim[(j + 1) % rim.len()]] }).collect()
}

/// One fan: its centre, its rim and the axis its triangles face along.
#[derive(Debug)]
struct Fan {
    centre: DVec3,
    rim: Vec<DVec3>,
    axis: DVec3,
    scale: f64,
}

prop_compose! {
    /// A closed fan of 3 to 12 triangles around a shared vertex, at a scale 10^e for e in
    /// [-3, 4] and placed up to 100 sizes from the origin. The rim is jittered in angle
    /// (each triangle still spans less than 180°), radius and height, so the fan is not
    /// flat, but every triangle faces within about 20° of the axis.
    fn any_fan()(k in 3usize..=12, e in -3.0f64..4.0, z in -1.0f64..1.0, phi in 0.0f64..std::f64::consts::TAU,
                 place in (-1.0f64..1.0, 0.0f64..std::f64::consts::TAU, 0.0f64..100.0),
                 jitter in prop::collection::vec((-0.2f64..0.2, 0.5f64..1.5, -0.12f64..0.12), 12)) -> Fan {
        let scale = 10f64.powf(e);
        let axis = unit(z, phi);
        let (u, v) = frame(axis);
        let centre = unit(place.0, place.1) * place.2 * scale;
        let rim = (0..k)
            .map(|j| {
                let (da, r, h) = jitter[j];
                let angle = std::f64::consts::TAU * (j as f64 + da) / k as f64;
                centre + (u * (r * angle.cos()) + v * (r * angle.sin()) + axis * h) * scale
            })
            .collect();
        Fan { centre, rim, axis, scale }
    }
}

/// The vertices of an `(m + 1) × (m + 1)` grid, row by row.
#[derive(Debug)]
struct Grid {
    m: usize,
    points: Vec<DVec3>,
    /// Per cell, whether its diagonal runs from its (0, 0) corner to its (1, 1) corner.
    diagonal: Vec<bool>,
    axis: DVec3,
    scale: f64,
}

impl Grid {
    fn at(&self, i: usize, j: usize) -> DVec3 {
        self.points[j * (self.m + 1) + i]
    }

    fn triangles(&self) -> Vec<Triangle> {
        let mut out = Vec::new();
        for j in 0..self.m {
            for i in 0..self.m {
                let (a, b, c, d) =
                    (self.at(i, j), self.at(i + 1, j), self.at(i + 1, j + 1), self.at(i, j + 1));
                if self.diagonal[j * self.m + i] {
                    out.push(Triangle { vertices: [a, b, c] });
                    out.push(Triangle { vertices: [a, c, d] });
                } else {
                    out.push(Triangle { vertices: [a, b, d] });
                    out.push(Triangle { vertices: [b, c, d] });
                }
            }
        }
        out
    }

    /// Every edge shared by two triangles: inner grid lines and cell diagonals.
    fn shared_edges(&self) -> Vec<(DVec3, DVec3)> {
        let mut out = Vec::new();
        for j in 0..=self.m {
            for i in 0..=self.m {
                if i < self.m && j > 0 && j < self.m {
                    out.push((self.at(i, j), self.at(i + 1, j)));
                }
                if j < self.m && i > 0 && i < self.m {
                    out.push((self.at(i, j), self.at(i, j + 1)));
                }
                if i < self.m && j < self.m {
                    if self.diagonal[j * self.m + i] {
                        out.push((self.at(i, j), self.at(i + 1, j + 1)));
                    } else {
                        out.push((self.at(i + 1, j), self.at(i, j + 1)));
                    }
                }
            }
        }
        out
    }
}

prop_compose! {
    /// A grid mesh of 2·m² triangles (m in 2..6) with jittered vertices (±0.15 of the
    /// spacing across, ±0.08 in height) and a random diagonal per cell, at a scale 10^e for
    /// e in [-3, 4], placed up to 100 sizes from the origin.
    fn any_grid()(m in 2usize..=6, e in -3.0f64..4.0, z in -1.0f64..1.0, phi in 0.0f64..std::f64::consts::TAU,
                  place in (-1.0f64..1.0, 0.0f64..std::f64::consts::TAU, 0.0f64..100.0),
                  jitter in prop::collection::vec((-0.15f64..0.15, -0.15f64..0.15, -0.08f64..0.08), 49),
                  diagonal in prop::collection::vec(any::<bool>(), 36)) -> Grid {
        let scale = 10f64.powf(e);
        let axis = unit(z, phi);
        let (u, v) = frame(axis);
        let corner = unit(place.0, place.1) * place.2 * scale;
        let points = (0..(m + 1) * (m + 1))
            .map(|n| {
                let (i, j) = ((n % (m + 1)) as f64, (n / (m + 1)) as f64);
                let (dx, dy, dz) = jitter[n];
                corner + (u * (i + dx) + v * (j + dy) + axis * dz) * scale
            })
            .collect();
        Grid { m, points, diagonal, axis, scale }
    }
}

/// Ray origins 0.5 to 50 sizes from their target, within 50° of either side of the axis.
fn origins() -> impl Strategy<Value = Vec<([f64; 3], f64)>> {
    prop::collection::vec(
        ((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(|(a, b, c)| [a, b, c]), 0.5f64..50.0),
        64,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn rays_through_the_shared_vertex_and_edges_of_a_fan_always_hit(
        fan in any_fan(), from in origins(), lambdas in prop::collection::vec(0.001f64..0.999, 12),
        inside in prop::collection::vec((0.01f64..0.98, 0.01f64..0.98), 12),
    ) {
        let triangles = fan_triangles(fan.centre, &fan.rim);
        let k = fan.rim.len();
        let mut targets = vec![fan.centre, fan.centre, fan.centre, fan.centre];
        for j in 0..k {
            targets.push(fan.centre + (fan.rim[j] - fan.centre) * lambdas[j]);
            let (a, b) = if inside[j].0 + inside[j].1 < 1.0 { inside[j] } else { (1.0 - inside[j].0, 1.0 - inside[j].1) };
            targets.push(fan.centre + (fan.rim[j] - fan.centre) * a + (fan.rim[(j + 1) % k] - fan.centre) * b);
        }
        // A closed fan covers the neighbourhood of its centre, seen along a ray, exactly when
        // every triangle faces the ray the same way (their projections then wind once around
        // it). A jittered triangle spanning nearly 180° can tilt far from the axis, and seen
        // obliquely the fan folds over its centre, which a ray may then pass beside: those
        // rays are not a watertightness case and are left out.
        let faces_all = |r: &Ray| {
            let signs: Vec<f64> = triangles.iter().filter_map(|t| t.normal()).map(|n| n.dot(r.direction).signum()).collect();
            signs.windows(2).all(|w| w[0] == w[1])
        };
        let rays: Vec<Ray> = targets
            .iter()
            .zip(&from)
            .map(|(&target, &(q, d))| aimed(target + near_axis(fan.axis, 50.0, q) * (d * fan.scale), target))
            .filter(|r| faces_all(r))
            .collect();
        prop_assume!(!rays.is_empty());
        prop_assert_eq!(misses(&triangles, &rays), 0, "of {} rays", rays.len());
    }

    #[test]
    fn rays_through_the_shared_vertices_and_edges_of_a_mesh_always_hit(
        grid in any_grid(), from in origins(), lambdas in prop::collection::vec(0.001f64..0.999, 64),
        inside in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0), 8),
    ) {
        let triangles = grid.triangles();
        let mut targets = Vec::new();
        for j in 1..grid.m {
            for i in 1..grid.m {
                targets.push(grid.at(i, j));
            }
        }
        for (n, (a, b)) in grid.shared_edges().into_iter().enumerate() {
            targets.push(a + (b - a) * lambdas[n % lambdas.len()]);
        }
        for &(x, y) in &inside {
            // A point inside the mesh: bilinear in a cell, away from the outer boundary.
            let (fx, fy) = (0.1 + 0.8 * x, 0.1 + 0.8 * y);
            let (ci, cj) = (((fx * grid.m as f64) as usize).min(grid.m - 1), ((fy * grid.m as f64) as usize).min(grid.m - 1));
            let (s, t) = (fx * grid.m as f64 - ci as f64, fy * grid.m as f64 - cj as f64);
            let p = grid.at(ci, cj) * ((1.0 - s) * (1.0 - t)) + grid.at(ci + 1, cj) * (s * (1.0 - t))
                + grid.at(ci + 1, cj + 1) * (s * t) + grid.at(ci, cj + 1) * ((1.0 - s) * t);
            targets.push(p);
        }
        let rays: Vec<Ray> = targets
            .iter()
            .enumerate()
            .map(|(n, &target)| {
                let (q, d) = from[n % from.len()];
                // Reuse origins with a rotated azimuth so each target has its own.
                let q = [q[0], (q[1] + n as f64 * 0.618_033_988_75).fract(), q[2]];
                aimed(target + near_axis(grid.axis, 50.0, q) * (d * grid.scale), target)
            })
            .collect();
        prop_assert_eq!(misses(&triangles, &rays), 0, "of {} rays", rays.len());
    }
}

/// The fan of the issue: seven triangles around a vertex at awkward coordinates, rim at
/// irregular angles and heights.
fn seven_fan() -> (DVec3, Vec<DVec3>) {
    let centre = DVec3::new(0.3127, 0.7331, -0.2197);
    let rim = [
        (0.0, 1.0, 0.02),
        (0.9, 0.7, -0.05),
        (1.7, 1.3, 0.04),
        (2.6, 0.9, 0.0),
        (3.5, 1.1, -0.03),
        (4.4, 0.8, 0.05),
        (5.4, 1.2, -0.01),
    ]
    .iter()
    .map(|&(a, r, h): &(f64, f64, f64)| centre + DVec3::new(r * a.cos(), h, r * a.sin()))
    .collect();
    (centre, rim)
}

/// Rays from one eye through an `n × n` grid of points spaced `step` apart around the
/// fan's shared vertex (a tiny field of view centred on it): how many miss the fan.
fn fan_misses_in_a_tiny_field_of_view(n: i32, step: f64) -> usize {
    let (centre, rim) = seven_fan();
    let triangles = fan_triangles(centre, &rim);
    let eye = centre + DVec3::new(0.37, 2.9, 0.61);
    let rays: Vec<Ray> = (0..n * n)
        .map(|k| {
            let (i, j) = (f64::from(k % n - n / 2), f64::from(k / n - n / 2));
            aimed(eye, centre + DVec3::new(i * step, 0.0, j * step))
        })
        .collect();
    misses(&triangles, &rays)
}

#[test]
fn no_ray_of_a_tiny_field_of_view_slips_through_a_seven_triangle_fan() {
    let far = fan_misses_in_a_tiny_field_of_view(81, 1e-15);
    let close = fan_misses_in_a_tiny_field_of_view(201, 1e-17);
    assert_eq!((far, close), (0, 0), "misses of 81² and 201² rays around the shared vertex");
}

#[test]
fn no_ray_slips_between_two_triangles_sharing_an_edge() {
    // A long thin quad split along its diagonal, seen from far off axis; rays aimed at
    // points of the diagonal, each computed in floating point and so just off it.
    let (a, b, c, d) = (
        DVec3::new(-3.1, 0.2, 1.7),
        DVec3::new(4.3, 0.1, 1.9),
        DVec3::new(4.4, 0.6, -2.3),
        DVec3::new(-3.0, 0.4, -2.2),
    );
    let triangles = [Triangle { vertices: [a, b, c] }, Triangle { vertices: [a, c, d] }];
    let eye = DVec3::new(1.3, 9.7, 0.4);
    let rays: Vec<Ray> = (1..10_000).map(|k| aimed(eye, a + (c - a) * (f64::from(k) / 10_000.0))).collect();
    assert_eq!(misses(&triangles, &rays), 0);
}

// ---------------------------------------------------------------------------------------
// Phong with shininess 0
// ---------------------------------------------------------------------------------------

/// A floor (specular only, Phong exponent 0) seen from (0, 1, 5), lit from `light`.
fn shininess_zero_floor(light: [f64; 3]) -> rayscope::Color {
    let s = super::common::scene(&format!(
        r#"{{ "camera": {{ "position": [0, 1, 5], "look_at": [0, 0, 0], "width": 1, "height": 1 }},
             "lights": [ {{ "position": {light:?} }} ],
             "objects": [ {{ "type": "plane", "normal": [0, 1, 0],
                            "material": {{ "ambient": 0, "diffuse": 0, "specular": 1, "shininess": 0 }} }} ] }}"#
    ));
    rayscope::trace_pixel(&s, 0, 0).unwrap().color
}

#[test]
fn shininess_zero_adds_no_highlight_when_the_reflection_points_away_from_the_eye() {
    // Light above the camera's side: N·L > 0 but the mirrored light direction R points
    // away from the eye (R·V = −24/26), so there is no specular term at all.
    assert_eq!(shininess_zero_floor([0.0, 2.0, 10.0]), DVec3::ZERO);
    // Light across the floor: R·V > 0, and (R·V)⁰ = 1 gives the full specular coefficient.
    assert_eq!(shininess_zero_floor([0.0, 2.0, -10.0]), DVec3::ONE);
}

// ---------------------------------------------------------------------------------------
// Nested transparent objects
// ---------------------------------------------------------------------------------------

use rayscope::geometry::RayKind;
use rayscope::{RayRecord, RayTree};

/// The chain of camera-side rays from the primary ray, following the refracted child of
/// each (these scenes have no reflected rays unless a split is total).
fn refracted_chain(tree: &RayTree) -> Vec<&RayRecord> {
    let mut chain = vec![&tree.rays[0]];
    while let Some(next) = tree.children(chain[chain.len() - 1].id).find(|c| c.kind == RayKind::Refracted) {
        chain.push(next);
    }
    chain
}

/// For a ray and its refracted child: the recorded `(n1, n2)` and
/// `n1 sin θi − n2 sin θt` from the two directions and the normal.
fn snell(parent: &RayRecord, child: &RayRecord) -> ((f64, f64), f64) {
    let f = parent.fresnel.expect("a split where the ray refracts");
    let n = parent.hit.as_ref().expect("a hit").normal;
    let (sin_i, sin_t) = (parent.direction.cross(n).length(), child.direction.cross(n).length());
    ((f.n1, f.n2), f.n1 * sin_i - f.n2 * sin_t)
}

/// Glass sphere of radius 1 (index 1.5) holding a water sphere of radius 0.6 (1.33,
/// priority 1), both centred at the origin, transparent and not reflective, no lights; a
/// one-pixel camera whose ray runs along −z at height `h`.
fn water_in_glass_balls(h: f64) -> rayscope::Scene {
    super::common::scene(&format!(
        r#"{{ "camera": {{ "position": [0, {h}, 10], "look_at": [0, {h}, 0], "width": 1, "height": 1 }},
             "settings": {{ "max_depth": 8 }},
             "lights": [],
             "materials": {{ "glass": {{ "transparency": 1, "reflective": 0, "ior": 1.5 }},
                             "water": {{ "transparency": 1, "reflective": 0, "ior": 1.33, "priority": 1 }} }},
             "objects": [ {{ "type": "sphere", "name": "glass", "center": [0, 0, 0], "radius": 1, "material": "glass" }},
                          {{ "type": "sphere", "name": "water", "center": [0, 0, 0], "radius": 0.6, "material": "water" }} ] }}"#
    ))
}

#[test]
fn air_glass_water_glass_air_obeys_snell_at_every_interface_and_exits_where_it_should() {
    for h in [0.1, 0.35, 0.5, 0.55] {
        let tree = rayscope::trace_pixel(&water_in_glass_balls(h), 0, 0).unwrap().into_tree();
        let chain = refracted_chain(&tree);
        let names: Vec<_> =
            chain[..4].iter().map(|r| r.hit.as_ref().unwrap().object.name.clone().unwrap()).collect();
        assert_eq!(names, ["glass", "water", "water", "glass"], "h = {h}");
        assert_eq!(chain.len(), 5, "h = {h}: four refractions, then the ray leaves");
        let mut pairs = Vec::new();
        for w in chain.windows(2) {
            let (pair, residual) = snell(w[0], w[1]);
            assert!(residual.abs() < 1e-12, "h = {h}: n1 sin θi − n2 sin θt = {residual} at {pair:?}");
            pairs.push(pair);
        }
        assert_eq!(pairs, [(1.0, 1.5), (1.5, 1.33), (1.33, 1.5), (1.5, 1.0)], "h = {h}");

        // The exit direction, from the angles alone: in concentric spheres n·r·sin θ is
        // the same at every interface, and each refraction turns the ray by θi − θt.
        let (r_glass, r_water) = (1.0f64, 0.6f64);
        let (t1, t2) = ((h / r_glass).asin(), (h / (1.5 * r_glass)).asin());
        let (t3, t4) = ((h / (1.5 * r_water)).asin(), (h / (1.33 * r_water)).asin());
        let turn = 2.0 * (t1 - t2) + 2.0 * (t3 - t4);
        let expected = DVec3::new(0.0, -turn.sin(), -turn.cos());
        let exit = chain[4];
        assert!(
            (exit.direction - expected).length() < 1e-12,
            "h = {h}: {:?} vs {expected:?}",
            exit.direction
        );
        // And it leaves along a line at distance h from the centre, like it came in.
        assert!((exit.origin.cross(exit.direction).length() - h).abs() < 1e-9, "h = {h}");
    }
}

/// Two overlapping transparent spheres of radius 1 on the x axis: "glass" (1.5) centred
/// at x = −0.5 and "water" (1.33) at x = 0.5, with the given priorities; a one-pixel
/// camera looking along the axis from `from_x` at height 0.2.
fn overlapping(glass_priority: u32, water_priority: u32, from_x: f64) -> rayscope::Scene {
    super::common::scene(&format!(
        r#"{{ "camera": {{ "position": [{from_x}, 0.2, 0], "look_at": [0, 0.2, 0], "up": [0, 0, 1], "width": 1, "height": 1 }},
             "settings": {{ "max_depth": 8 }},
             "lights": [ {{ "position": [0, 5, 5] }} ],
             "materials": {{ "glass": {{ "transparency": 1, "reflective": 0, "ior": 1.5, "priority": {glass_priority} }},
                             "water": {{ "transparency": 1, "reflective": 0, "ior": 1.33, "priority": {water_priority} }} }},
             "objects": [ {{ "type": "sphere", "name": "glass", "center": [-0.5, 0, 0], "radius": 1, "material": "glass" }},
                          {{ "type": "sphere", "name": "water", "center": [0.5, 0, 0], "radius": 1, "material": "water" }} ] }}"#
    ))
}

/// The surfaces a ray crosses, as (object, front face, n1, n2), after checking Snell's
/// law at each, and that each false interface (n1 = n2) is passed straight through: same
/// direction and weight, no local colour, no shadow rays.
fn crossings(scene: &rayscope::Scene) -> Vec<(String, bool, f64, f64)> {
    let trace = rayscope::trace_pixel(scene, 0, 0).unwrap();
    let tree = trace.tree();
    let chain = refracted_chain(tree);
    let mut out = Vec::new();
    for w in chain.windows(2) {
        let ((n1, n2), residual) = snell(w[0], w[1]);
        assert!(residual.abs() < 1e-12, "Snell: {residual}");
        let hit = w[0].hit.as_ref().unwrap();
        if n1 == n2 {
            assert_eq!(w[1].direction, w[0].direction, "a false interface does not bend the ray");
            assert_eq!(w[1].weight, w[0].weight);
            assert_eq!(w[0].local, Some(DVec3::ZERO));
            assert_eq!(w[0].fresnel.unwrap().reflectance, 0.0);
            assert!(tree.children(w[0].id).all(|c| c.kind == RayKind::Refracted), "nothing else is spawned");
        }
        out.push((hit.object.name.clone().unwrap(), hit.front_face, n1, n2));
    }
    assert_eq!(
        rayscope::image::as_stored(trace.color),
        rayscope::render(scene).get(0, 0).unwrap(),
        "the tree explains the pixel"
    );
    out
}

#[test]
fn where_two_transparent_spheres_overlap_the_higher_priority_is_the_medium() {
    let s = |name: &str, front, n1, n2| (name.to_string(), front, n1, n2);
    // Water wins the overlap: the glass surface inside it is a false interface.
    assert_eq!(
        crossings(&overlapping(0, 1, -10.0)),
        [
            s("glass", true, 1.0, 1.5),
            s("water", true, 1.5, 1.33),
            s("glass", false, 1.33, 1.33),
            s("water", false, 1.33, 1.0)
        ]
    );
    assert_eq!(
        crossings(&overlapping(0, 1, 10.0)),
        [
            s("water", true, 1.0, 1.33),
            s("glass", true, 1.33, 1.33),
            s("water", false, 1.33, 1.5),
            s("glass", false, 1.5, 1.0)
        ]
    );
    // Glass wins it: now the water surface inside the glass is the false one.
    assert_eq!(
        crossings(&overlapping(2, 1, -10.0)),
        [
            s("glass", true, 1.0, 1.5),
            s("water", true, 1.5, 1.5),
            s("glass", false, 1.5, 1.33),
            s("water", false, 1.33, 1.0)
        ]
    );
}

#[test]
fn the_shipped_water_in_glass_scene_refracts_between_the_media_it_shows() {
    let scene = super::common::shipped("water-in-glass", 64, 48);
    let water = scene.objects.iter().position(|o| o.name.is("water")).expect("an object named water");
    let mut glass_to_water = 0;
    for y in 0..48 {
        for x in 0..64 {
            let tree = rayscope::trace_pixel(&scene, x, y).unwrap().into_tree();
            for r in tree.rays.iter().filter(|r| r.kind == RayKind::Refracted) {
                let parent = &tree.rays[r.parent.unwrap()];
                let (pair, residual) = snell(parent, r);
                assert!(residual.abs() < 1e-12, "({x}, {y}) ray {}: {residual}", r.id);
                if parent.hit.as_ref().unwrap().object.index == water {
                    // The water is inside the glass: its surface is never against air.
                    assert!(pair == (1.5, 1.33) || pair == (1.33, 1.5), "({x}, {y}) ray {}: {pair:?}", r.id);
                    glass_to_water += 1;
                }
            }
        }
    }
    assert!(glass_to_water > 50, "only {glass_to_water} refractions at the water");
}
