//! High-dynamic-range environment maps: Radiance HDR and OpenEXR files give linear values
//! at known directions, within the size limits of PNG maps, and a broken file is an error
//! that names the file and the JSON path.
//!
//! The expected direction of each texel comes from the convention documented in
//! `src/environment/mod.rs`, not from the code under test: column `i` of `W` is centred on
//! longitude `((i + ½)/W − ½)·2π`, row `j` of `H` on polar angle `(j + ½)/H·π`, and the
//! direction of longitude `l` and polar angle `p` is `(sin p sin l, cos p, −sin p cos l)`.

use glam::DVec3;
use rayscope::{Color, Environment, Scene};
use std::f64::consts::PI;
use std::path::PathBuf;

const W: u32 = 8;
const H: u32 = 4;

fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("rayscope-envmap-{}-{name}", std::process::id()))
}

/// The test map's linear value at texel `(i, j)`: distinct per texel and channel, and
/// mostly far above 1.
fn texel(i: u32, j: u32) -> [f32; 3] {
    let base = (1u32 << j) as f32 * (i + 1) as f32;
    [base * 4.0, base, base / 8.0]
}

/// The direction through the centre of texel `(i, j)`, with the map turned by `rotation`
/// degrees (a map turned by `r` shows at longitude `l` what it holds at `l + r`).
fn direction(i: u32, j: u32, rotation: f64) -> DVec3 {
    let lon = ((f64::from(i) + 0.5) / f64::from(W) - 0.5) * 2.0 * PI - rotation.to_radians();
    let polar = (f64::from(j) + 0.5) / f64::from(H) * PI;
    DVec3::new(polar.sin() * lon.sin(), polar.cos(), -polar.sin() * lon.cos())
}

/// Radiance RGBE of one colour (Ward's encoding: mantissas of the largest component's
/// exponent).
fn rgbe(c: [f32; 3]) -> [u8; 4] {
    let v = c[0].max(c[1]).max(c[2]);
    let e = v.log2().floor() as i32 + 1; // v = m·2^e with m in [0.5, 1)
    let scale = 256.0 / 2f32.powi(e);
    [(c[0] * scale) as u8, (c[1] * scale) as u8, (c[2] * scale) as u8, (e + 128) as u8]
}

/// A flat (not run-length encoded) Radiance HDR file of the test map.
fn hdr_file() -> Vec<u8> {
    let mut bytes = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {H} +X {W}\n").into_bytes();
    for j in 0..H {
        for i in 0..W {
            bytes.extend_from_slice(&rgbe(texel(i, j)));
        }
    }
    bytes
}

/// An OpenEXR file (32-bit float RGB) of `value(i, j)` at every texel.
fn exr_file(value: impl Fn(u32, u32) -> [f32; 3]) -> Vec<u8> {
    let raw: Vec<f32> =
        (0..H).flat_map(|j| (0..W).map(move |i| (i, j))).flat_map(|(i, j)| value(i, j)).collect();
    let image = image::Rgb32FImage::from_raw(W, H, raw).unwrap();
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::OpenExr).unwrap();
    bytes.into_inner()
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let path = temp_path(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn close(a: Color, b: [f32; 3], relative: f64, what: &str) {
    let b = Color::new(f64::from(b[0]), f64::from(b[1]), f64::from(b[2]));
    assert!((a - b).abs().max_element() <= relative * b.max_element(), "{what}: got {a}, expected {b}");
}

#[test]
fn a_radiance_hdr_map_gives_its_linear_values_at_known_directions() {
    let path = write("map.hdr", &hdr_file());
    let env = Environment::load(&path, 1.0, 0.0).unwrap();
    let turned = Environment::load(&path, 2.0, 90.0).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!((env.width, env.height), (W, H));
    for j in 0..H {
        for i in 0..W {
            // RGBE keeps 8 bits of mantissa: within 1%.
            close(env.lookup(direction(i, j, 0.0)), texel(i, j), 0.01, &format!("texel ({i}, {j})"));
            let t = texel(i, j).map(|c| 2.0 * c);
            close(turned.lookup(direction(i, j, 90.0)), t, 0.01, &format!("turned texel ({i}, {j})"));
        }
    }
    assert!(env.lookup(direction(7, 3, 0.0)).x > 200.0, "values far above 1 are kept");
}

#[test]
fn an_openexr_map_gives_its_linear_values_at_known_directions() {
    let path = write("map.exr", &exr_file(texel));
    let env = Environment::load(&path, 0.5, 0.0).unwrap();
    std::fs::remove_file(&path).unwrap();
    for j in 0..H {
        for i in 0..W {
            let t = texel(i, j).map(|c| 0.5 * c);
            close(env.lookup(direction(i, j, 0.0)), t, 1e-9, &format!("texel ({i}, {j})"));
        }
    }
    // Halfway between two texel centres in longitude: their mean (bilinear).
    let (a, b) = (texel(2, 1), texel(3, 1));
    let lon = (3.0 / f64::from(W) - 0.5) * 2.0 * PI;
    let polar = 1.5 / f64::from(H) * PI;
    let d = DVec3::new(polar.sin() * lon.sin(), polar.cos(), -polar.sin() * lon.cos());
    close(env.lookup(d), [0.25 * (a[0] + b[0]), 0.25 * (a[1] + b[1]), 0.25 * (a[2] + b[2])], 1e-9, "between");
}

#[test]
fn the_shipped_sky_has_a_sun_far_brighter_than_a_png_can_hold() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/sky.hdr");
    let sky = Environment::load(&path, 1.0, 0.0).unwrap();
    // scripts/make-hdr-sky.py: the sun at longitude 150°, elevation 30°, radiance 600.
    let (lon, polar) = (150f64.to_radians(), 60f64.to_radians());
    let sun = DVec3::new(polar.sin() * lon.sin(), polar.cos(), -polar.sin() * lon.cos());
    assert!(sky.lookup(sun).min_element() > 400.0, "the sun: {}", sky.lookup(sun));
    let zenith = sky.lookup(DVec3::Y);
    assert!(zenith.z > zenith.x && zenith.max_element() < 1.0, "the zenith: {zenith}");
    let ground = sky.lookup(-DVec3::Y);
    assert!(ground.max_element() < 0.2, "the ground: {ground}");
}

/// The errors of a scene whose environment image is the file `name` holding `bytes`.
fn errors_of(name: &str, bytes: &[u8]) -> Vec<String> {
    let path = write(name, bytes);
    let src = format!(r#"{{ "environment": {{ "image": {:?} }} }}"#, path.to_str().unwrap());
    let result = Scene::from_json_str(&src, "env.json");
    std::fs::remove_file(&path).unwrap();
    match result {
        Ok(_) => panic!("accepted {name}"),
        Err(e) => e.diagnostics().iter().map(ToString::to_string).collect(),
    }
}

#[test]
fn truncated_and_corrupt_maps_are_errors_naming_the_file_and_the_path() {
    let hdr = hdr_file();
    let exr = exr_file(texel);
    let cases: Vec<(&str, &str, Vec<u8>)> = vec![
        ("cut.hdr", "Radiance HDR", hdr[..hdr.len() - 20].to_vec()),
        ("header-only.hdr", "Radiance HDR", hdr[..40].to_vec()),
        ("empty.hdr", "Radiance HDR", Vec::new()),
        ("cut.exr", "OpenEXR", exr[..exr.len() / 2].to_vec()),
        ("header-only.exr", "OpenEXR", exr[..64.min(exr.len())].to_vec()),
        ("garbage.exr", "OpenEXR", b"v/1\x01 and then nonsense".to_vec()),
        ("png-bytes.exr", "OpenEXR", include_bytes!("../../scenes/environment.png")[..200].to_vec()),
    ];
    for (name, what, bytes) in cases {
        let e = errors_of(name, &bytes);
        assert_eq!(e.len(), 1, "{name}: {e:?}");
        assert!(e[0].contains(&format!("environment.image: cannot read {what} ")), "{name}: {}", e[0]);
        assert!(e[0].contains(name), "{name}: {}", e[0]);
        // In words, without the decoder's framing.
        assert!(!e[0].contains("Format error") && !e[0].contains("invalid:"), "{name}: {}", e[0]);
    }
    let e = errors_of("png-bytes.exr", &include_bytes!("../../scenes/environment.png")[..200]);
    assert!(e[0].ends_with("png-bytes.exr: it is not in OpenEXR format: it does not start with the bytes 76 2f 31 01 (is the extension right?)"), "{}", e[0]);
    let e = errors_of("text.hdr", b"P3 4 4 255");
    assert!(e[0].ends_with("text.hdr: it is not in Radiance HDR format: it does not start with #?RADIANCE (is the extension right?)"), "{}", e[0]);
    let e = errors_of("cut.exr", &exr[..exr.len() / 2]);
    assert!(e[0].contains("cut.exr: the file is cut short"), "{}", e[0]);
    for name in ["empty.exr", "empty.hdr", "empty.png"] {
        let e = errors_of(name, &[]);
        assert!(e[0].ends_with(&format!("{name}: the file is empty")), "{}", e[0]);
    }
}

#[test]
fn headers_and_chunks_the_decoders_cannot_read_are_put_in_words() {
    let header =
        |size: &str| [&b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"[..], size.as_bytes(), &[0x80; 64]].concat();
    let e = errors_of("negative.hdr", &header("-Y -5 +X 10\n"));
    assert!(e[0].ends_with("is not a whole number above 0"), "{}", e[0]);
    let e = errors_of("sideways.hdr", &header("+X 2 -Y 2\n"));
    assert!(
        e[0].contains("gives the orientation `+X -Y`, which cannot be read: only `-Y H +X W`"),
        "{}",
        e[0]
    );
    // A PNG whose image-data chunk is misnamed: no decoder internals (`ChunkType { … }`).
    let chunk = |kind: &[u8], data: &[u8]| {
        let mut c = (data.len() as u32).to_be_bytes().to_vec();
        c.extend_from_slice(kind);
        c.extend_from_slice(data);
        c.extend_from_slice(&crc32(&[kind, data].concat()).to_be_bytes());
        c
    };
    let ihdr = [0, 0, 0, 2, 0, 0, 0, 2, 8, 2, 0, 0, 0];
    let png =
        [&b"\x89PNG\r\n\x1a\n"[..], &chunk(b"IHDR", &ihdr), &chunk(b"IDA\0", &[0; 8]), &chunk(b"IEND", &[])]
            .concat();
    let e = errors_of("misnamed.png", &png);
    assert!(e[0].contains("misnamed.png: it is damaged: unrecognized critical chunk"), "{}", e[0]);
    assert!(!e[0].contains("ChunkType"), "{}", e[0]);
}

/// The CRC-32 of PNG chunks (ISO 3309), bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

#[test]
fn a_header_claiming_a_huge_map_is_refused_before_decoding() {
    let bomb = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 30000 +X 30000\n".to_vec();
    let start = std::time::Instant::now();
    let e = errors_of("bomb.hdr", &bomb);
    assert!(start.elapsed() < std::time::Duration::from_secs(2));
    assert!(
        e[0].ends_with(
            "the image is 30000 × 30000 = 900000000 texels, more than the limit of 33554432 texels in all (as many as 8192 × 4096; either side may be longer)"
        ),
        "{}",
        e[0]
    );
}

#[test]
fn texels_that_are_not_finite_are_refused_and_negative_ones_read_as_zero() {
    let nan = exr_file(|i, j| if (i, j) == (3, 2) { [f32::NAN, 0.0, 0.0] } else { [1.0; 3] });
    let e = errors_of("nan.exr", &nan);
    assert!(
        e[0].ends_with("texel (3, 2) is (NaN, 0, 0): components must be finite and at most 1e6"),
        "{}",
        e[0]
    );
    let path = write("negative.exr", &exr_file(|_, _| [-1.0, 2.0, 0.5]));
    let env = Environment::load(&path, 1.0, 0.0).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(env.lookup(DVec3::Y), Color::new(0.0, 2.0, 0.5));
}

#[test]
fn the_hdr_scene_renders_with_its_sun_in_the_mirror() {
    let scene = Scene::from_json_file(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/hdr-sky.json"))
        .unwrap()
        .with_image_size(48, 27);
    let source = scene.environment.as_ref().and_then(|e| e.source.clone()).unwrap();
    assert!(source.ends_with("sky.hdr"));
    let image = rayscope::render(&scene);
    assert!(image.pixels.iter().all(|c| c.is_finite()));
    let brightest = image.pixels.iter().map(|c| c.max_element()).fold(0.0, f32::max);
    assert!(brightest > 1.0, "the sun's reflection is brighter than white: {brightest}");
}

#[test]
fn the_exr_and_the_hdr_sky_are_the_same_sky() {
    // scripts/make-hdr-sky.py writes the same radiance to both files: 32-bit floats in the
    // EXR, 8-bit mantissas with a shared exponent (under 1% off) in the HDR.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let load = |file: &str| Environment::load(&root.join(file), 1.0, 0.0).unwrap();
    let (hdr, exr) = (load("sky.hdr"), load("sky.exr"));
    for k in 0..400 {
        // Directions spread over the sphere (a Fibonacci lattice), the sun included below.
        let y = 1.0 - (f64::from(k) + 0.5) / 200.0;
        let r = (1.0 - y * y).sqrt();
        let phi = f64::from(k) * PI * (3.0 - 5f64.sqrt());
        let d = DVec3::new(r * phi.cos(), y, r * phi.sin());
        let (a, b) = (hdr.lookup(d), exr.lookup(d));
        assert!((a - b).abs().max_element() <= 0.01 * b.max_element() + 1e-6, "{d}: hdr {a} exr {b}");
    }
    let sun = DVec3::new(0.433, 0.5, 0.75).normalize();
    assert!(exr.lookup(sun).max_element() > 500.0);
}

#[test]
fn the_direction_map_shows_every_miss_its_own_direction() {
    // maps/directions.exr holds 4 (0.5 + 0.5 d) at each texel's direction d, and the scene
    // sees it at intensity 1/4: a ray that misses returns 0.5 + 0.5 d, up to the bilinear
    // blend of 32 × 16 texels.
    let scene =
        Scene::from_json_file(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/directions.json"))
            .unwrap()
            .with_image_size(32, 24);
    for (x, y) in [(0, 0), (31, 0), (0, 23), (31, 23), (16, 1), (2, 12)] {
        let trace = rayscope::trace_pixel(&scene, x, y).unwrap();
        let ray = &trace.tree().rays[0];
        assert!(ray.hit.is_none(), "({x}, {y}) misses the ball");
        let expected = Color::splat(0.5) + 0.5 * ray.direction;
        assert!(
            (trace.color - expected).abs().max_element() < 0.02,
            "({x}, {y}): {} vs {expected}",
            trace.color
        );
    }
}

/// A PNG map whose rows are longer than the PNG decoder's default memory limit (64 MiB)
/// but within rayscope's texel limit loads ("either side may be longer"), and its texels
/// are the sRGB values written, decoded.
#[test]
fn a_png_map_with_rows_past_the_decoders_default_limit_loads() {
    // 24,000,000 × 1 texels of 8-bit RGB: a row of 72 MB, past what the decoder allows by
    // default (64 MiB for its buffers).
    let (w, h) = (24_000_000u32, 1u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    for (k, px) in rgb.chunks_exact_mut(3).enumerate() {
        px.copy_from_slice(&[if (k as u32) < w / 2 { 255 } else { 0 }, 128, 0]);
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_compression(png::Compression::Fast);
    encoder.write_header().unwrap().write_image_data(&rgb).unwrap();
    drop(rgb);
    let path = write("wide.png", &bytes);
    let env = Environment::load(&path, 1.0, 0.0).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_file(&path).unwrap();
    assert_eq!((env.width, env.height), (w, h));
    // sRGB 128 (of 255) is 0.2158605 linear; 255 is 1.
    let mid = ((128.0 / 255.0 + 0.055) / 1.055f64).powf(2.4);
    let first = env.texels[0];
    assert!((first.x - 1.0).abs() < 1e-6 && (first.y - mid).abs() < 1e-6 && first.z == 0.0, "{first:?}");
    let last = env.texels[(w * h - 1) as usize];
    assert!(last.x == 0.0 && (last.y - mid).abs() < 1e-6, "{last:?}");
}
