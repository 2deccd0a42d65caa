//! Integration tests: one binary, a module per subject.

mod accel;
mod adaptive;
#[cfg(feature = "app")]
mod app;
#[cfg(feature = "app")]
mod app_loading;
#[cfg(feature = "cli")]
mod cli;
#[cfg(feature = "cli")]
mod cli_safety;
mod common;
mod diagram;
mod diagram_limits;
mod distributed;
mod environment_maps;
mod fuzz;
mod lesson_export;
mod lessons;
mod mesh;
mod numbers;
mod pixels;
mod robustness;
mod scene_errors;
mod scene_limits;
mod scene_warnings;
mod schemas;
mod shading;
mod snapshots;
mod study;
#[cfg(feature = "app")]
mod study_panel;
