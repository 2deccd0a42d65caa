//! The study's chart: RMSE against time on log–log axes, each method's points and fitted
//! line (its slope against samples per pixel ± its standard error in the legend, with its
//! efficiency), guide lines for N^-1/2, N^-3/4 and N^-1, and the Pareto front.

use super::plot::{Area, COLORS, fail};
use anyhow::Result;
use plotters::prelude::*;
use rayscope::study::Row;
use rayscope::study::fit::Fit;

const SIZE: (u32, u32) = (1000, 680);

/// The chart as PNG bytes.
pub fn png(rows: &[Row], fits: &[Fit], title: &str) -> Result<Vec<u8>> {
    super::plot::png(SIZE.0, SIZE.1, |area| draw(area, rows, fits, title))
}

/// The chart as SVG text.
pub fn svg(rows: &[Row], fits: &[Fit], title: &str) -> Result<String> {
    super::plot::svg(SIZE.0, SIZE.1, |area| draw(area, rows, fits, title))
}

fn draw<DB: DrawingBackend>(root: Area<'_, DB>, rows: &[Row], fits: &[Fit], title: &str) -> Result<()> {
    let shown: Vec<&Row> = rows.iter().filter(|r| r.rmse > 0.0 && r.time_s > 0.0).collect();
    let (t_lo, t_hi, e_lo, e_hi) =
        shown.iter().fold((f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64), |(a, b, c, d), r| {
            (a.min(r.time_s), b.max(r.time_s), c.min(r.rmse), d.max(r.rmse))
        });
    let (t_lo, t_hi) = if t_lo.is_finite() { (t_lo / 2.0, t_hi * 2.0) } else { (1e-3, 1.0) };
    let (e_lo, e_hi) = if e_lo.is_finite() { (e_lo / 3.0, e_hi * 2.0) } else { (1e-4, 1.0) };
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d((t_lo..t_hi).log_scale(), (e_lo..e_hi).log_scale())
        .map_err(|e| fail(&e))?;
    c.configure_mesh()
        .x_desc("median render time (s)")
        .y_desc("RMSE against the reference")
        .draw()
        .map_err(|e| fail(&e))?;

    // Guide lines through the slowest method's first point: time grows like N, so error ∝
    // time^-k is N^-k.
    if let Some(anchor) = shown.iter().max_by(|a, b| a.rmse.total_cmp(&b.rmse)) {
        for (k, label) in [(0.5, "N^-1/2"), (0.75, "N^-3/4"), (1.0, "N^-1")] {
            let line = |t: f64| anchor.rmse * (t / anchor.time_s).powf(-k);
            let pts: Vec<(f64, f64)> = (0..=40)
                .map(|i| anchor.time_s * (t_hi / anchor.time_s).powf(f64::from(i) / 40.0))
                .map(|t| (t, line(t)))
                .filter(|p| p.1 >= e_lo)
                .collect();
            let grey = RGBColor(170, 170, 170);
            c.draw_series(LineSeries::new(pts.clone(), grey.stroke_width(1))).map_err(|e| fail(&e))?;
            // Labelled a little inside the right edge, where there is room for the text.
            if let Some(&(t, e)) = pts.get(pts.len().saturating_sub(1) * 4 / 5) {
                c.draw_series(std::iter::once(Text::new(
                    label,
                    (t, e),
                    ("sans-serif", 13).into_font().color(&grey),
                )))
                .map_err(|e| fail(&e))?;
            }
        }
    }

    // The Pareto front, as a faint band behind the points.
    let mut front: Vec<(f64, f64)> = shown.iter().filter(|r| r.pareto).map(|r| (r.time_s, r.rmse)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    if front.len() > 1 {
        c.draw_series(LineSeries::new(front, RGBColor(0, 0, 0).mix(0.18).stroke_width(8)))
            .map_err(|e| fail(&e))?
            .label("Pareto front")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(0, 0, 0).mix(0.18).stroke_width(8))
            });
    }

    for (i, fit) in fits.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let mut pts: Vec<(f64, f64)> =
            shown.iter().filter(|r| r.method == fit.method).map(|r| (r.time_s, r.rmse)).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let slope = match (fit.slope_spp, fit.slope_spp_error) {
            (Some(s), Some(e)) => format!("slope {s:.2} ± {e:.2}"),
            (Some(s), None) => format!("slope {s:.2}"),
            _ => "no slope".to_string(),
        };
        let efficiency = if fit.efficiency.is_finite() {
            format!("{:.2e}", fit.efficiency)
        } else {
            "unbounded (no error)".to_string()
        };
        let label = format!("{}: {slope}, efficiency {efficiency}", fit.method);
        c.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        c.draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled()))).map_err(|e| fail(&e))?;
        // The fitted line against time, dashed over the points' span.
        if let (Some(b), Some(first), Some(last)) = (fit.slope_time, pts.first(), pts.last()) {
            let n = pts.len() as f64;
            let (mx, my) = pts.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0.ln() / n, y + p.1.ln() / n));
            let at = |t: f64| (my + b * (t.ln() - mx)).exp();
            let dashes: Vec<(f64, f64)> = (0..=20)
                .map(|k| first.0 * (last.0 / first.0).powf(f64::from(k) / 20.0))
                .map(|t| (t, at(t)))
                .collect();
            for pair in dashes.chunks(2) {
                c.draw_series(LineSeries::new(pair.to_vec(), color.mix(0.6).stroke_width(1)))
                    .map_err(|e| fail(&e))?;
            }
        }
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// What a stability chart shows: the scale sweeps, or the grazing sweep.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum StabilityChart {
    /// Failure against the scene's scale (and the naive sphere's camera distance).
    Scale,
    /// Failure against the angle above a floor of triangles.
    Grazing,
}

/// The stability chart: the share of pixels each method gets wrong against the scene's
/// scale (log), or against the grazing angle, one line per method.
pub fn stability(
    points: &[rayscope::study::stability::Point],
    title: &str,
    kind: StabilityChart,
    svg: bool,
) -> Result<Vec<u8>> {
    let shown: Vec<_> = points
        .iter()
        .filter(|p| (p.sweep == "grazing") == (kind == StabilityChart::Grazing))
        .cloned()
        .collect();
    if svg {
        Ok(super::plot::svg(SIZE.0, SIZE.1, |root| draw_stability(root, &shown, title, kind))?.into_bytes())
    } else {
        super::plot::png(SIZE.0, SIZE.1, |root| draw_stability(root, &shown, title, kind))
    }
}

fn draw_stability<DB: DrawingBackend>(
    root: Area<'_, DB>,
    points: &[rayscope::study::stability::Point],
    title: &str,
    kind: StabilityChart,
) -> Result<()> {
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(
            if kind == StabilityChart::Grazing {
                (3e-8f64..100.0).log_scale()
            } else {
                (3e-7f64..3e8).log_scale()
            },
            -0.02f64..1.02,
        )
        .map_err(|e| fail(&e))?;
    let x_desc = match kind {
        StabilityChart::Scale => {
            "scene scale (every length multiplied by); for the naive sphere, camera distance ×k, zoomed in"
        }
        StabilityChart::Grazing => {
            "angle of the camera and the light above a floor of two triangles (degrees)"
        }
    };
    c.configure_mesh()
        .x_label_formatter(&|x| format!("1e{}", x.log10().round() + 0.0))
        .x_desc(x_desc)
        .y_desc("share of pixels wrong (acne, leaks, lost hits)")
        .draw()
        .map_err(|e| fail(&e))?;
    let mut methods: Vec<&str> = Vec::new();
    for p in points {
        if !methods.contains(&p.method.as_str()) {
            methods.push(&p.method);
        }
    }
    for (i, m) in methods.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let series: Vec<(f64, f64)> =
            points.iter().filter(|p| p.method == *m).map(|p| (p.scale, p.acne_fraction)).collect();
        c.draw_series(LineSeries::new(series.clone(), color.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(*m)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        c.draw_series(series.iter().map(|p| Circle::new(*p, 4, color.filled()))).map_err(|e| fail(&e))?;
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperMiddle)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
