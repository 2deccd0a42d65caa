//! Integration tests: one binary, a module per subject.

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
