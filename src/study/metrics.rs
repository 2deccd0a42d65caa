//! Errors of an image against a reference.

use crate::Image;

/// Mean squared error over every channel of the pixels in `mask` (every pixel if `None`).
#[must_use]
pub fn mse(image: &Image, reference: &Image, mask: Option<&[bool]>) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for (i, (a, b)) in image.pixels.iter().zip(&reference.pixels).enumerate() {
        if mask.is_some_and(|m| !m.get(i).copied().unwrap_or(false)) {
            continue;
        }
        let d = *a - *b;
        sum += f64::from(d.x).powi(2) + f64::from(d.y).powi(2) + f64::from(d.z).powi(2);
        n += 3;
    }
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// The RMSE over the pixels in `mask`, or `None` if it holds none.
#[must_use]
pub fn rmse_in(image: &Image, reference: &Image, mask: &[bool]) -> Option<f64> {
    mask.iter().any(|&m| m).then(|| mse(image, reference, Some(mask)).sqrt())
}

/// Relative MSE: the mean over channels of `(x − r)² / (r² + 0.01)`, which weighs errors in
/// dark pixels as the eye does rather than by their absolute size.
#[must_use]
pub fn rel_mse(image: &Image, reference: &Image) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for (a, b) in image.pixels.iter().zip(&reference.pixels) {
        for k in 0..3 {
            let (x, r) = (f64::from(a[k]), f64::from(b[k]));
            sum += (x - r).powi(2) / (r * r + 0.01);
            n += 1;
        }
    }
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// Each pixel's error, `|x − r|` averaged over the channels.
#[must_use]
pub fn error_map(image: &Image, reference: &Image) -> Vec<f64> {
    image
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(a, b)| {
            let d = (*a - *b).abs();
            f64::from(d.x + d.y + d.z) / 3.0
        })
        .collect()
}

/// The top of a set of error images' shared colour scale: the 99th percentile of their
/// finite values, so a few extreme pixels do not leave the rest dark (at least 1e-6).
#[must_use]
pub fn error_scale(maps: &[Vec<f64>]) -> f64 {
    let mut v: Vec<f64> = maps.iter().flatten().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 1e-6;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * 0.99).round() as usize].max(1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn image(values: &[f32]) -> Image {
        Image {
            width: values.len() as u32,
            height: 1,
            pixels: values.iter().map(|&v| Vec3::splat(v)).collect(),
        }
    }

    #[test]
    fn errors_by_hand() {
        let (a, r) = (image(&[0.5, 1.0, 0.0, 0.25]), image(&[0.5, 0.5, 0.0, 0.75]));
        // Squared errors per pixel (each channel the same): 0, 0.25, 0, 0.25.
        assert!((mse(&a, &r, None) - 0.125).abs() < 1e-12);
        assert!((rmse_in(&a, &r, &[false, true, false, false]).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(rmse_in(&a, &r, &[false; 4]), None);
        let rel = (0.25 / (0.25 + 0.01) + 0.25 / (0.5625 + 0.01)) / 4.0;
        assert!((rel_mse(&a, &r) - rel).abs() < 1e-12);
        assert_eq!(error_map(&a, &r), vec![0.0, 0.5, 0.0, 0.5]);
    }

    #[test]
    fn the_error_scale_is_the_99th_percentile_of_every_map() {
        let maps = vec![(0..=50).map(f64::from).collect::<Vec<_>>(), (51..=100).map(f64::from).collect()];
        assert_eq!(error_scale(&maps), 99.0);
        assert_eq!(error_scale(&[vec![f64::NAN, 0.0]]), 1e-6, "never 0, NaN left out");
        assert_eq!(error_scale(&[]), 1e-6);
    }
}
