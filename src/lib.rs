//! # rayscope
//!
//! A Whitted ray tracer that can explain every pixel it renders. Load a scene, render it,
//! and trace any pixel into a [`RayTree`]: every primary, shadow, reflected and refracted
//! ray with its hit, Fresnel split, local and returned colour, and the ordered event log
//! of the recursion.
//!
//! ```
//! use rayscope::{Scene, render, trace_pixel};
//!
//! let scene = Scene::from_json_str(r#"{
//!     "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 32, "height": 24 },
//!     "lights": [ { "position": [5, 5, 5] } ],
//!     "materials": { "mirror": { "reflective": 0.8 } },
//!     "objects": [
//!         { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mirror", "name": "ball" },
//!         { "type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0] }
//!     ]
//! }"#, "example.json")?;
//!
//! let image = render(&scene);
//! let trace = trace_pixel(&scene, 16, 12)?;
//! // The trace explains the pixel: the image stores its colour rounded to f32.
//! assert_eq!(rayscope::image::as_stored(trace.color), image.get(16, 12).unwrap());
//! let tree = trace.tree(); // the ray tree of its (only) sample
//! assert_eq!(tree.rays[0].hit.as_ref().unwrap().object.name.as_deref(), Some("ball"));
//!
//! // In your own tests: insta::assert_json_snapshot!(trace.snapshot());
//! let snapshot = trace.snapshot(); // floats rounded to 6 significant digits
//! assert_eq!(snapshot["rays"][0]["kind"], "primary");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod accel;
#[cfg(feature = "app")]
pub mod app;
pub mod camera;
pub mod diagram;
pub mod environment;
pub mod geometry;
pub mod heatmap;
pub mod image;
pub mod lesson;
pub mod light;
pub mod limits;
pub mod material;
pub mod memory;
pub mod optics;
pub mod output;
pub mod raytree;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod schema;
pub mod study;
pub mod tracer;

/// A linear RGB colour.
pub type Color = glam::DVec3;

pub use camera::Camera;
pub use environment::Environment;
pub use image::Image;
pub use light::{Light, LightArea};
pub use material::Material;
pub use raytree::{Event, RayRecord, RayTree};
pub use render::{render, trace_pixel};
pub use scene::{Scene, SceneError};
