//! Integration tests: one binary, a module per subject.

mod cli;
mod common;
mod diagram;
mod pixels;
mod robustness;
mod scene_errors;
mod shading;
mod snapshots;
