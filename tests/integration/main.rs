//! Integration tests: one binary, a module per subject.

mod accel;
#[cfg(feature = "app")]
mod app;
mod cli;
mod common;
mod diagram;
mod distributed;
mod pixels;
mod robustness;
mod scene_errors;
mod shading;
mod snapshots;
