//! `rayscope bench --accel … --clouds MAX`: how each acceleration structure scales, on
//! generated clouds of 10, 100, … spheres at a fixed density, and a chart of time per ray
//! against object count (plotters, PNG or SVG).

use super::io::outln;
use anyhow::{Context, Result};
use rayscope::Scene;
use rayscope::accel::AccelKind;
use rayscope::render::render_with;
use rayscope::sampling::SampleRng;
use rayscope::tracer::NoObserver;
use std::path::Path;
use std::time::Instant;

/// `n` spheres of radius 0.1 spread uniformly through a cube holding one sphere per unit
/// volume (so the cube's side grows as ∛n), lit by one light and seen from outside.
pub fn cloud(n: usize, width: u32, height: u32) -> Result<Scene> {
    let side = (n as f64).cbrt().max(1.0);
    let mut objects = String::with_capacity(n * 90);
    for i in 0..n {
        let r = SampleRng::new(i as u64, 11);
        let c = [r.get(0) * side, r.get(1) * side, r.get(2) * side];
        if i > 0 {
            objects.push(',');
        }
        objects.push_str(&format!(
            r#"{{"type":"sphere","center":[{:.6},{:.6},{:.6}],"radius":0.1,"material":"m{}"}}"#,
            c[0],
            c[1],
            c[2],
            i % 4
        ));
    }
    let mid = side / 2.0;
    let json = format!(
        r#"{{"name":"cloud-{n}","camera":{{"position":[{mid},{mid},{}],"look_at":[{mid},{mid},{mid}],"fov":50,"width":{width},"height":{height}}},
        "settings":{{"max_depth":2}},
        "lights":[{{"position":[{},{},{}],"intensity":1}}],
        "materials":{{"m0":{{"color":[0.8,0.3,0.3]}},"m1":{{"color":[0.3,0.8,0.3]}},"m2":{{"color":[0.3,0.3,0.8]}},"m3":{{"color":[0.9,0.9,0.9],"reflective":0.5}}}},
        "objects":[{objects}]}}"#,
        side * 2.2,
        side * 1.5,
        side * 2.0,
        side * 2.0
    );
    Scene::from_json_str(&json, &format!("cloud-{n}.json")).context("the generated cloud scene")
}

/// One measurement: structure, object count, ns per ray on one thread, tests per ray.
pub struct Point {
    /// The structure.
    pub kind: AccelKind,
    /// Spheres in the cloud.
    pub objects: usize,
    /// Nanoseconds per ray, one thread (median of the runs).
    pub ns_per_ray: f64,
    /// Box and primitive tests per ray.
    pub tests_per_ray: f64,
    /// Build time in milliseconds.
    pub build_ms: f64,
}

/// Measures every structure of `kinds` on clouds of 10, 100, … up to `max` spheres. The
/// plain loop and the box list are left out from 10⁴ spheres on (10⁴ tests per ray).
pub fn measure(kinds: &[AccelKind], max: usize, runs: usize, pool: &rayon::ThreadPool) -> Result<Vec<Point>> {
    let (width, height) = (160, 120);
    let mut out = Vec::new();
    outln!("")?;
    outln!("| cloud | accel | build | tests/ray | ns/ray, 1 thread |")?;
    outln!("|---:|---|---:|---:|---:|")?;
    let mut n = 10;
    while n <= max {
        let base = cloud(n, width, height)?;
        let mut reference = None;
        for &kind in kinds.iter().filter(|k| **k != AccelKind::Auto) {
            if n >= 10_000 && matches!(kind, AccelKind::None | AccelKind::Boxes) {
                continue;
            }
            let started = Instant::now();
            let scene = base.clone().with_accel(kind);
            let build_ms = started.elapsed().as_secs_f64() * 1e3;
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..runs.max(1) {
                let start = Instant::now();
                let r = pool.install(|| render_with(&scene, || NoObserver, &|| {}));
                times.push(start.elapsed().as_secs_f64());
                last = Some(r);
            }
            let r = last.context("no run")?;
            match &reference {
                None => reference = Some(r.image.clone()),
                Some(image) => anyhow::ensure!(
                    *image == r.image,
                    "cloud-{n}: --accel {} gives another image (a bug: please report it)",
                    kind.name()
                ),
            }
            times.sort_by(f64::total_cmp);
            let t = times[times.len() / 2];
            let rays = r.stats.total() as f64;
            let map = rayscope::heatmap::CostMap::of(&scene);
            let tests: f64 = map.costs.iter().map(|c| f64::from(c.tests())).sum();
            let p = Point {
                kind,
                objects: n,
                ns_per_ray: t / rays.max(1.0) * 1e9,
                tests_per_ray: tests / rays.max(1.0),
                build_ms,
            };
            outln!(
                "| {n} | {} | {:.1} ms | {:.1} | {:.0} |",
                kind.name(),
                p.build_ms,
                p.tests_per_ray,
                p.ns_per_ray
            )?;
            out.push(p);
        }
        n *= 10;
    }
    Ok(out)
}

/// The chart: ns per ray against object count, log–log, one line per structure. The
/// format follows the extension (`.svg`, else PNG); the file is replaced whole.
pub fn chart(points: &[Point], path: &Path) -> Result<()> {
    let (w, h) = (900u32, 600u32);
    let bytes = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
        super::plot::svg(w, h, |area| plot(area, points))?.into_bytes()
    } else {
        super::plot::png(w, h, |area| plot(area, points))?
    };
    rayscope::output::write_file(path, |out| out.write_all(&bytes))?;
    Ok(())
}

/// A tick label of a log axis: whole numbers in full (`10000`, not `1e4` beside `1000`),
/// others as short as they read back.
fn tick(v: &f64) -> String {
    if *v >= 1.0 && v.fract() == 0.0 { format!("{v:.0}") } else { rayscope::limits::fmt_number(*v) }
}

fn plot<DB: plotters::prelude::DrawingBackend>(
    root: plotters::drawing::DrawingArea<DB, plotters::coord::Shift>,
    points: &[Point],
) -> Result<()> {
    use super::plot::{COLORS, fail};
    use plotters::prelude::*;
    let kinds: Vec<AccelKind> =
        AccelKind::ALL.into_iter().filter(|k| points.iter().any(|p| p.kind == *k)).collect();
    let (x_max, y_min, y_max) = points.iter().fold((10.0f64, f64::INFINITY, 1.0f64), |(x, lo, hi), p| {
        (x.max(p.objects as f64), lo.min(p.ns_per_ray), hi.max(p.ns_per_ray))
    });
    let y_min = if y_min.is_finite() { (y_min * 0.5).max(1.0) } else { 1.0 };
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut c = ChartBuilder::on(&root)
        // (No `j` in chart text: plotters' glyph placement ignores a glyph's left bearing,
        // which pushes a `j` into the space before it.)
        .caption("Time per ray against the number of spheres (sphere clouds, 1 thread)", ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d((5.0f64..x_max * 2.0).log_scale(), (y_min..y_max * 2.0).log_scale())
        .map_err(|e| fail(&e))?;
    c.configure_mesh()
        .x_desc("spheres")
        .y_desc("ns per ray")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .draw()
        .map_err(|e| fail(&e))?;
    for (i, kind) in kinds.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let series: Vec<(f64, f64)> =
            points.iter().filter(|p| p.kind == *kind).map(|p| (p.objects as f64, p.ns_per_ray)).collect();
        c.draw_series(LineSeries::new(series.clone(), color.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(kind.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        c.draw_series(series.iter().map(|p| Circle::new(*p, 3, color.filled()))).map_err(|e| fail(&e))?;
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
