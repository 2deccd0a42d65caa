//! `rayscope study`: speed against accuracy. Renders a reference, then every configuration
//! of the varied axis at every sample count, and writes `study.csv`, `study.json`,
//! `chart.png`, `chart.svg` and an error image per configuration into the output folder.

use super::io::note;
use super::progress::RowProgress;
use anyhow::{Context, Result};
use rayscope::Scene;
use rayscope::output::{StagedFiles, write_file};
use rayscope::study::compare::{Comparison, against_uniform};
use rayscope::study::fit::{Fit, fits};
use rayscope::study::regions::Regions;
use rayscope::study::{Reference, Row, Vary, mark_pareto, measure, metrics, reference_key, render_reference};
use std::path::Path;
use std::process::ExitCode;

/// What `rayscope study` was asked.
pub struct Request<'a> {
    /// The scene, at the study's size.
    pub scene: &'a Scene,
    /// The axis and its values.
    pub vary: &'a Vary,
    /// Sample counts.
    pub spp: &'a [u32],
    /// Timed renders per configuration.
    pub runs: u32,
    /// Samples per pixel of the reference.
    pub reference_spp: u32,
    /// The output folder.
    pub out: &'a Path,
}

pub use rayscope::study::default_reference_spp;

/// Whether `study` writes the path `inside` its output folder: `study.csv`, `study.json`,
/// `chart.png`, `chart.svg`, the error images and the reference cache.
pub fn writes(inside: &Path) -> bool {
    let name = inside.to_string_lossy();
    matches!(&*name, "study.csv" | "study.json" | "chart.png" | "chart.svg")
        || (inside.components().count() == 1 && name.starts_with("error-") && name.ends_with("spp.png"))
        || inside.starts_with("cache")
}

/// Whether `study --stability` writes the path `inside` its output folder: its tables and
/// charts and the images in `images/`.
pub fn stability_writes(inside: &Path) -> bool {
    let name = inside.to_string_lossy();
    matches!(
        &*name,
        "stability.csv"
            | "stability.json"
            | "stability.png"
            | "stability.svg"
            | "grazing.png"
            | "grazing.svg"
    ) || inside.starts_with("images")
}

/// How `study`'s fixed outputs start, for [`check_outputs`] (a test holds them to the files
/// written).
pub const STUDY_STARTS: [(&str, &[u8]); 4] = [
    ("study.csv", b"method,sampler,"),
    ("study.json", b"{\n  \"adaptive_against_uniform\""),
    ("chart.png", b"\x89PNG\r\n\x1a\n"),
    ("chart.svg", b"<svg"),
];

/// How `study --stability`'s fixed outputs start.
pub const STABILITY_STARTS: [(&str, &[u8]); 6] = [
    ("stability.csv", b"method,sweep,"),
    ("stability.json", b"{\n  \"acne_threshold\""),
    ("stability.png", b"\x89PNG\r\n\x1a\n"),
    ("stability.svg", b"<svg"),
    ("grazing.png", b"\x89PNG\r\n\x1a\n"),
    ("grazing.svg", b"<svg"),
];

/// Refuses, before any work, a file in `out` under the name of one of the outputs `starts`
/// that the output could not replace (a note saved as `study.csv`), so that the run does
/// not end by refusing to write it.
fn check_outputs(out: &Path, starts: &[(&str, &[u8])]) -> Result<()> {
    for (name, start) in starts {
        rayscope::output::check_replaceable_by(&out.join(name), start)?;
    }
    Ok(())
}

/// The output folder and its `subfolder`, made before any work, so that a path that
/// cannot be a folder fails at once and names itself. The folders made are removed again
/// (each only while empty) if the run fails or is interrupted before it calls `keep()`:
/// once the subfolder holds a cached result, both stay.
pub fn make_folder(out: &Path, subfolder: &str) -> Result<rayscope::output::MadeFolders> {
    anyhow::ensure!(
        !out.exists() || out.is_dir(),
        "-o {}: it is {}; study writes its results into a folder (give a folder's path)",
        rayscope::limits::shown_path(out),
        if out.is_file() { "a file" } else { "a device or pipe, not a folder" }
    );
    let dir = out.join(subfolder);
    anyhow::ensure!(
        !dir.exists() || dir.is_dir(),
        "cannot use {}: study keeps a folder of that name there, and it is a file",
        rayscope::limits::shown_path(&dir)
    );
    rayscope::output::MadeFolders::make(&dir)
        .with_context(|| format!("cannot create the folder {}", rayscope::limits::shown_path(&dir)))
}

/// Runs the study.
pub fn run(req: &Request<'_>) -> Result<ExitCode> {
    // Every configuration is checked before the reference is rendered: a study that could
    // only fail at its fourth configuration is refused at once.
    for value in &req.vary.values {
        for &spp in req.spp {
            rayscope::study::configured(req.scene, *value, spp)?;
        }
    }
    let made = make_folder(req.out, "cache")?;
    check_outputs(req.out, &STUDY_STARTS)?;
    let reference = cached_reference(req)?;
    let regions = Regions::find(req.scene, &reference.image);
    let total = req.vary.values.len() * req.spp.len();
    let mut measured = Vec::new();
    for value in &req.vary.values {
        for &spp in req.spp {
            let bar = RowProgress::new(req.scene.camera.height * req.runs.max(1));
            let m = measure(req.scene, *value, spp, req.runs, &reference, &regions, &|| bar.row_done())?;
            bar.finish();
            note!(
                "[{}/{total}] {} at {spp} spp: {:.3} s, RMSE {:.5}",
                measured.len() + 1,
                m.row.method,
                m.row.time_s,
                m.row.rmse
            );
            measured.push(m);
        }
    }
    let mut rows: Vec<Row> = measured.iter().map(|m| m.row.clone()).collect();
    mark_pareto(&mut rows);
    let fitted = fits(&rows);
    let compared = against_uniform(&rows);

    // Everything is drawn first, then written together.
    let mut files = StagedFiles::new();
    let csv = csv(&rows);
    files.stage(&req.out.join("study.csv"), |w| w.write_all(csv.as_bytes()))?;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "scene": req.scene.name,
        "width": req.scene.camera.width,
        "height": req.scene.camera.height,
        "axis": req.vary.axis.name(),
        "methods": req.vary.values.iter().map(|v| v.label()).collect::<Vec<_>>(),
        "spp": req.spp,
        "runs": req.runs,
        "reference": { "spp": reference.spp, "sampler": reference.sampler.name() },
        "regions": regions.named().map(|(n, m)| (n, m.iter().filter(|&&x| x).count())).collect::<std::collections::BTreeMap<_, _>>(),
        "rows": rows,
        "fits": fitted,
        "adaptive_against_uniform": compared,
    }))?;
    files.stage(&req.out.join("study.json"), |w| w.write_all(json.as_bytes()))?;
    let title = format!("{}: error against time, varying {}", req.scene.name, req.vary.axis.name());
    let png = super::study_chart::png(&rows, &fitted, &title)?;
    files.stage(&req.out.join("chart.png"), |w| w.write_all(&png))?;
    let svg = super::study_chart::svg(&rows, &fitted, &title)?;
    files.stage(&req.out.join("chart.svg"), |w| w.write_all(svg.as_bytes()))?;
    // One error image per configuration, all on the scale of the largest error shown.
    let maps: Vec<Vec<f64>> =
        measured.iter().map(|m| metrics::error_map(&m.image, &reference.image)).collect();
    let scale = metrics::error_scale(&maps);
    let mut written = Vec::new();
    for (m, map) in measured.iter().zip(&maps) {
        let pixmap = rayscope::heatmap::draw_values(
            req.scene.camera.width,
            req.scene.camera.height,
            map,
            scale,
            "|error|",
            [format!("{scale:.3}+"), format!("{:.3}", scale / 2.0)],
            &[format!("{} spp", m.row.spp), format!("RMSE {:.4}", m.row.rmse)],
        )
        .context("cannot allocate an error image")?;
        let png = rayscope::image::encode_pixmap_png(&pixmap).context("cannot encode an error image")?;
        let name = format!("error-{}-{}spp.png", file_word(&m.row.method), m.row.spp);
        files.stage(&req.out.join(&name), |w| w.write_all(&png))?;
        written.push(name);
    }
    files.commit()?;
    made.keep();
    print_summary(&fitted);
    print_comparisons(&compared);
    note!(
        "wrote study.csv, study.json, chart.png, chart.svg and {} error images to {}",
        measured.len(),
        rayscope::limits::shown_path(req.out)
    );
    let stale = stale_error_images(req.out, &written);
    if !stale.is_empty() {
        note!(
            "note: {} also holds {} of an earlier study that this one does not describe ({}); \
             they are left as they were",
            rayscope::limits::shown_path(req.out),
            rayscope::limits::counted(stale.len() as u64, "error image"),
            rayscope::limits::fmt_names(stale.iter().map(String::as_str))
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The error images in `out` (named as `study` names them) other than `written`, sorted,
/// with the characters a name may hide written as escapes.
fn stale_error_images(out: &Path, written: &[String]) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(out) else { return Vec::new() };
    let mut stale: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|name| writes(Path::new(name)) && name.starts_with("error-") && !written.contains(name))
        .map(|name| rayscope::limits::escaped(&name).into_owned())
        .collect();
    stale.sort();
    stale
}

/// The reference, from the cache in the output folder when the scene, size, sample count
/// and sampler are the same as last time.
fn cached_reference(req: &Request<'_>) -> Result<Reference> {
    let sampler = rayscope::sampling::Sampler::Stratified;
    let key = reference_key(req.scene, req.reference_spp, sampler);
    let path = req.out.join("cache").join(format!("reference-{key:016x}.bin"));
    let (w, h) = (req.scene.camera.width, req.scene.camera.height);
    if let Ok(bytes) = std::fs::read(&path)
        && let Some(image) = decode(&bytes, w, h)
    {
        note!("reference: {} spp, from {}", req.reference_spp, rayscope::limits::shown_path(&path));
        return Ok(Reference { image, spp: req.reference_spp, sampler });
    }
    note!("reference: rendering {} spp ({}) at {w}x{h}", req.reference_spp, sampler.name());
    let bar = RowProgress::new(h);
    let reference = render_reference(req.scene, req.reference_spp, &|| bar.row_done())?;
    bar.finish();
    // Whatever is under the cache's own name in its own folder is an earlier cache that did
    // not read back (another format, damaged): it is replaced whatever it holds.
    if path.is_file() {
        let _ = std::fs::remove_file(&path);
    }
    write_file(&path, |out| out.write_all(&encode(&reference.image)))?;
    Ok(reference)
}

/// The cache format: "RSREF2", width and height (u32, little-endian), the RGB `f32`s, and
/// a 64-bit checksum of everything before it, so that a file changed or damaged since it
/// was written is rendered again rather than trusted.
fn encode(image: &rayscope::Image) -> Vec<u8> {
    let mut out = b"RSREF2".to_vec();
    out.extend(image.width.to_le_bytes());
    out.extend(image.height.to_le_bytes());
    for p in &image.pixels {
        for v in [p.x, p.y, p.z] {
            out.extend(v.to_le_bytes());
        }
    }
    let sum = checksum(&out);
    out.extend(sum.to_le_bytes());
    out
}

/// A 64-bit checksum of `bytes` (eight at a time through the sampler's bit mixer).
fn checksum(bytes: &[u8]) -> u64 {
    let mut sum = rayscope::sampling::mix64(bytes.len() as u64);
    for chunk in bytes.chunks(8) {
        let mut word = [0u8; 8];
        word[..chunk.len()].copy_from_slice(chunk);
        sum = rayscope::sampling::mix64(sum ^ u64::from_le_bytes(word));
    }
    sum
}

/// Reads the cache format back, or `None` if it is not a `w × h` reference whose checksum
/// holds and whose values are all finite.
fn decode(bytes: &[u8], w: u32, h: u32) -> Option<rayscope::Image> {
    let (content, sum) = bytes.split_at_checked(bytes.len().checked_sub(8)?)?;
    if checksum(content) != u64::from_le_bytes(sum.try_into().ok()?) {
        return None;
    }
    let body = content.strip_prefix(b"RSREF2")?;
    let (size, data) = body.split_at_checked(8)?;
    let (bw, bh) =
        (u32::from_le_bytes(size[..4].try_into().ok()?), u32::from_le_bytes(size[4..].try_into().ok()?));
    if (bw, bh) != (w, h) || data.len() != (w as usize) * (h as usize) * 12 {
        return None;
    }
    let floats: Vec<f32> =
        data.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    if !floats.iter().all(|v| v.is_finite()) {
        return None;
    }
    let pixels = floats.chunks_exact(3).map(|c| glam::Vec3::new(c[0], c[1], c[2])).collect();
    Some(rayscope::Image { width: w, height: h, pixels })
}

/// The CSV: one row per configuration.
fn csv(rows: &[Row]) -> String {
    let regions: Vec<&str> =
        rows.first().map(|r| r.region_rmse.iter().map(|(n, _)| n.as_str()).collect()).unwrap_or_default();
    let mut out =
        String::from("method,sampler,spp,samples,runs,time_s,time_min_s,time_max_s,rays,rmse,rel_mse");
    for r in &regions {
        out.push_str(&format!(",rmse_{r}"));
    }
    out.push_str(",efficiency,pareto\n");
    for r in rows {
        out.push_str(&format!(
            "{},{},{},{:.3},{},{:.6},{:.6},{:.6},{},{:.8},{:.8}",
            csv_field(&r.method),
            r.sampler,
            r.spp,
            r.samples,
            r.runs,
            r.time_s,
            r.time_min_s,
            r.time_max_s,
            r.rays,
            r.rmse,
            r.rel_mse
        ));
        for (_, v) in &r.region_rmse {
            match v {
                Some(v) => out.push_str(&format!(",{v:.8}")),
                None => out.push(','),
            }
        }
        // No error measured: an efficiency without bound, left empty (as JSON has it null).
        let efficiency =
            if r.efficiency.is_finite() { format!("{:.6}", r.efficiency) } else { String::new() };
        out.push_str(&format!(",{efficiency},{}\n", r.pareto));
    }
    out
}

/// A CSV field, quoted if it needs to be.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// A method name as a file-name word.
fn file_word(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' { c } else { '-' }).collect()
}

/// Prints each method's slope and efficiency.
fn print_summary(fitted: &[Fit]) {
    for f in fitted {
        let slope = match (f.slope_spp, f.slope_spp_error) {
            (Some(s), Some(e)) => format!("RMSE ∝ spp^{s:.2} ± {e:.2}"),
            (Some(s), None) => format!("RMSE ∝ spp^{s:.2}"),
            _ => "no slope (it needs two sample counts or more with an error above zero)".to_string(),
        };
        let efficiency = if f.efficiency.is_finite() {
            format!("{:.3e}", f.efficiency)
        } else {
            "unbounded (no error measured)".to_string()
        };
        note!("{}: {slope}, efficiency {efficiency}", f.method);
    }
}

/// A saved fraction of samples in words: "71% fewer", or "13% more" when adaptive
/// sampling took more than uniform sampling needs for the same error.
fn saved_words(saved: f64) -> String {
    let percent = (100.0 * saved).round();
    if percent == 0.0 {
        "about as many samples as uniform".to_string()
    } else if percent > 0.0 {
        format!("{percent:.0}% fewer samples than uniform")
    } else {
        format!("{:.0}% more samples than uniform", -percent)
    }
}

/// Prints what adaptive sampling saved against uniform sampling.
fn print_comparisons(compared: &[Comparison]) {
    for c in compared {
        let saved = c
            .samples_saved_at_equal_error
            .map_or_else(|| "outside the uniform points".to_string(), saved_words);
        let at_time = c
            .uniform_rmse_at_equal_time
            .map_or(String::new(), |u| format!("; uniform in the same time: RMSE {u:.5}"));
        note!(
            "{} (limit {} spp): {:.1} samples per pixel, RMSE {:.5}: at equal error {saved}{at_time}",
            c.method,
            c.spp,
            c.samples,
            c.rmse
        );
    }
}

/// `rayscope study --stability`: the scale sweep of [`rayscope::study::stability`], written
/// as `stability.csv`, `stability.json`, `stability.png`, `stability.svg`, the grazing-angle
/// sweep as `grazing.png` and `grazing.svg`, and the images at 10⁻⁵, 1 and 10⁵ in `images/`
/// (for the failure gallery).
pub fn stability(scene: &Scene, out: &Path) -> Result<ExitCode> {
    use super::study_chart::StabilityChart;
    use rayscope::study::stability::{grazing_angles, methods, scales, sweep, sweep_grazing};
    let made = make_folder(out, "images")?;
    check_outputs(out, &STABILITY_STARTS)?;
    let total = scales().len() * methods().len() + 9 + grazing_angles().len() * (methods().len() + 1);
    let count = std::sync::atomic::AtomicUsize::new(0);
    let mut result = sweep(scene, &|method, scale| {
        let n = count.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        note!("[{n}/{total}] {method} at scale {scale:e}");
    })?;
    result.points.extend(sweep_grazing(&|method, angle| {
        let n = count.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        note!("[{n}/{total}] {method} at {}° above the floor", rayscope::limits::fmt_number(angle));
    })?);
    let mut files = StagedFiles::new();
    let mut csv = String::from(
        "method,sweep,scale,acne_pixels,acne_fraction,missed_pixels,leak_pixels,spawned,self_intersections,self_intersections_per_65536\n",
    );
    for p in &result.points {
        csv.push_str(&format!(
            "{},{},{:e},{},{:.6},{},{},{},{},{:.3}\n",
            csv_field(&p.method),
            p.sweep,
            p.scale,
            p.acne_pixels,
            p.acne_fraction,
            p.missed_pixels,
            p.leak_pixels,
            p.spawned,
            p.self_intersections,
            p.self_intersections_per_65536
        ));
    }
    files.stage(&out.join("stability.csv"), |w| w.write_all(csv.as_bytes()))?;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "scene": scene.name,
        "width": scene.camera.width,
        "height": scene.camera.height,
        "acne_threshold": rayscope::study::stability::ACNE,
        "points": result.points,
    }))?;
    files.stage(&out.join("stability.json"), |w| w.write_all(json.as_bytes()))?;
    let title = format!("{}: where the ray-offset methods fail", scene.name);
    let png = super::study_chart::stability(&result.points, &title, StabilityChart::Scale, false)?;
    files.stage(&out.join("stability.png"), |w| w.write_all(&png))?;
    let svg = super::study_chart::stability(&result.points, &title, StabilityChart::Scale, true)?;
    files.stage(&out.join("stability.svg"), |w| w.write_all(&svg))?;
    let title = "toward grazing: ray offsets and triangle tests on a tilted floor";
    let png = super::study_chart::stability(&result.points, title, StabilityChart::Grazing, false)?;
    files.stage(&out.join("grazing.png"), |w| w.write_all(&png))?;
    let svg = super::study_chart::stability(&result.points, title, StabilityChart::Grazing, true)?;
    files.stage(&out.join("grazing.svg"), |w| w.write_all(&svg))?;
    for (scale, row) in &result.images {
        if ![1e-5, 1.0, 1e5].iter().any(|s| (scale / s - 1.0).abs() < 1e-9) {
            continue;
        }
        for (method, image) in row {
            let pixmap = image.to_pixmap().context("cannot allocate an image")?;
            let png = rayscope::image::encode_pixmap_png(&pixmap).context("cannot encode an image")?;
            let name = format!("{}-{scale:e}.png", file_word(method));
            files.stage(&out.join("images").join(name), |w| w.write_all(&png))?;
        }
    }
    files.commit()?;
    made.keep();
    let names =
        methods().into_iter().map(|m| m.0).chain(["naive sphere".to_string(), "moller-trumbore".to_string()]);
    for m in names {
        for sweep in ["scale", "distance", "grazing"] {
            let worst = result
                .points
                .iter()
                .filter(|p| p.method == m && p.sweep == sweep)
                .max_by(|a, b| a.acne_fraction.total_cmp(&b.acne_fraction));
            if let Some(w) = worst {
                note!(
                    "{m}: worst at {} {:e}, {:.1}% of pixels wrong ({} lost hits, {} light leaks)",
                    w.sweep,
                    w.scale,
                    100.0 * w.acne_fraction,
                    w.missed_pixels,
                    w.leak_pixels
                );
            }
        }
    }
    note!(
        "wrote stability.csv, stability.json, stability.png/svg, grazing.png/svg and images/ to {}",
        rayscope::limits::shown_path(out)
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_saving_is_told_as_fewer_or_more_samples_never_as_negative_fewer() {
        assert_eq!(super::saved_words(0.71), "71% fewer samples than uniform");
        assert_eq!(super::saved_words(-0.13), "13% more samples than uniform");
        assert_eq!(super::saved_words(-2.22e-16), "about as many samples as uniform");
        assert_eq!(super::saved_words(0.004), "about as many samples as uniform");
    }

    use super::*;

    #[test]
    fn the_reference_cache_round_trips_and_refuses_other_sizes() {
        let image = rayscope::Image {
            width: 2,
            height: 1,
            pixels: vec![glam::Vec3::new(0.1, 0.2, 0.3), glam::Vec3::new(1.5, 0.0, 7.25)],
        };
        let bytes = encode(&image);
        assert_eq!(decode(&bytes, 2, 1).unwrap().pixels, image.pixels);
        assert!(decode(&bytes, 1, 2).is_none());
        assert!(decode(&bytes[..bytes.len() - 1], 2, 1).is_none());
        assert!(decode(b"garbage", 2, 1).is_none());
    }

    #[test]
    fn reference_counts_grow_with_the_study() {
        assert_eq!(default_reference_spp(&[1, 4, 16]), 1024);
        assert_eq!(default_reference_spp(&[1, 256]), 4096);
        assert_eq!(default_reference_spp(&[16384]), rayscope::limits::MAX_SAMPLES);
    }
}
