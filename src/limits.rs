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
/// Largest diagram side, in pixels.
pub const MAX_DIAGRAM_SIDE: u32 = 8192;
/// Longest object, material, light or scene name, in characters.
pub const MAX_NAME_CHARS: usize = 200;
/// Largest scene file read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 64 * 1024 * 1024;
/// Largest environment image file read, in bytes.
pub const MAX_ENVIRONMENT_BYTES: u64 = 256 * 1024 * 1024;
/// Most texels in an environment image (width × height), checked against the file's
/// header before anything is decoded: 8192 × 4096.
pub const MAX_ENVIRONMENT_TEXELS: u64 = 8192 * 4096;
/// Largest magnitude of a coordinate, a distance, a radius or a vector component.
pub const MAX_COORDINATE: f64 = 1e9;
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
/// The rays one pixel may trace, over all its samples, when the scene does not say
/// (`settings.ray_budget`).
pub const DEFAULT_RAY_BUDGET: u64 = 200_000;
/// Largest `settings.ray_budget`.
pub const MAX_RAY_BUDGET: u64 = 100_000_000;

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
    between(value, 16, MAX_DIAGRAM_SIDE, " pixels")
}

/// The recursion depth limit.
pub fn max_depth(value: u32) -> Result<u32, String> {
    between(value, 0, MAX_DEPTH, "")
}

/// Samples per pixel.
pub fn samples(value: u32) -> Result<u32, String> {
    between(value, 1, MAX_SAMPLES, "")
}

/// Worker threads.
pub fn threads(value: usize) -> Result<usize, String> {
    between(value, 1, MAX_THREADS, "")
}

/// Timed runs of a benchmark.
pub fn bench_runs(value: usize) -> Result<usize, String> {
    between(value, 1, MAX_BENCH_RUNS, "")
}

/// The per-pixel ray budget.
pub fn ray_budget(value: u64) -> Result<u64, String> {
    between(value, 1, MAX_RAY_BUDGET, " rays")
}

/// A name shown by the debugger.
pub fn name(value: &str) -> Result<&str, String> {
    let chars = value.chars().count();
    if chars > MAX_NAME_CHARS {
        Err(format!("must be at most {MAX_NAME_CHARS} characters, got {chars}"))
    } else {
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_accepts_its_range_and_names_it_otherwise() {
        assert_eq!(image_side(1), Ok(1));
        assert_eq!(image_side(MAX_IMAGE_SIDE), Ok(MAX_IMAGE_SIDE));
        assert_eq!(image_side(0).unwrap_err(), "must be between 1 and 16384 pixels, got 0");
        assert!(image_side(MAX_IMAGE_SIDE + 1).is_err());
        assert!(samples(0).is_err() && samples(MAX_SAMPLES + 1).is_err() && samples(4).is_ok());
        assert!(threads(0).is_err() && threads(100_000).is_err() && threads(2).is_ok());
        assert!(max_depth(MAX_DEPTH).is_ok() && max_depth(MAX_DEPTH + 1).is_err());
        assert!(ray_budget(0).is_err() && ray_budget(DEFAULT_RAY_BUDGET).is_ok());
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
}
