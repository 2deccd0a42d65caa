//! Snapshots of the ray trees of chosen pixels of each shipped scene (floats rounded to 6
//! significant digits). A change in the tracer's behaviour shows up as a reviewed diff.

use super::common::shipped;
use rayscope::trace_pixel;

fn snap(scene: &str, x: u32, y: u32) -> serde_json::Value {
    let s = shipped(scene, 160, 120);
    trace_pixel(&s, x, y).unwrap().into_tree().snapshot()
}

#[test]
fn mirror_glass_centre_through_the_glass() {
    insta::assert_json_snapshot!(snap("mirror-glass", 80, 60));
}

#[test]
fn mirror_glass_mirror_sphere() {
    insta::assert_json_snapshot!(snap("mirror-glass", 38, 52));
}

#[test]
fn shadows_in_the_penumbra_of_one_light() {
    insta::assert_json_snapshot!(snap("shadows", 30, 65));
}

#[test]
fn lecture_2d_centre() {
    insta::assert_json_snapshot!(snap("lecture-2d", 80, 60));
}

#[test]
fn default_scene_glass_ball() {
    insta::assert_json_snapshot!(snap("default", 110, 62));
}

#[test]
fn mirror_glass_block_with_total_internal_reflection() {
    let value = snap("mirror-glass", 130, 75);
    let tir =
        value["rays"].as_array().unwrap().iter().any(|r| r["fresnel"]["total_internal_reflection"] == true);
    assert!(tir, "this pixel was chosen for its total internal reflection");
    insta::assert_json_snapshot!(value);
}

/// A sampled pixel of a distributed-effects scene, with two samples so the snapshot stays
/// readable: both samples' values (position, lens point, time, light points) and trees.
fn sampled(scene: &str, x: u32, y: u32) -> serde_json::Value {
    let mut s = shipped(scene, 160, 120);
    s.settings.samples_per_pixel = 2;
    let trace = trace_pixel(&s, x, y).unwrap();
    assert_eq!(trace.samples.len(), 2);
    trace.snapshot()
}

#[test]
fn soft_shadows_penumbra_samples() {
    insta::assert_json_snapshot!(sampled("soft-shadows", 50, 70));
}

#[test]
fn depth_of_field_out_of_focus_samples() {
    insta::assert_json_snapshot!(sampled("depth-of-field", 20, 80));
}

#[test]
fn glossy_phong_lobe_samples() {
    insta::assert_json_snapshot!(sampled("glossy", 125, 55));
}

#[test]
fn motion_blur_moving_sphere_samples() {
    insta::assert_json_snapshot!(sampled("motion-blur", 48, 62));
}

#[test]
fn environment_mirror_samples() {
    insta::assert_json_snapshot!(sampled("environment", 45, 55));
}

#[test]
fn aa_edges_needle_samples() {
    insta::assert_json_snapshot!(sampled("aa-edges", 87, 50));
}
