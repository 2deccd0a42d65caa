//! Rays, shapes and their intersections.

mod aabb;
mod aabox;
pub mod methods;
mod plane;
mod ray;
mod shape;
mod sphere;
mod triangle;

pub use aabb::Aabb;
pub use aabox::AaBox;
pub use methods::{Methods, Offset, SphereRoots, TriangleTest};
pub use plane::Plane;
pub use ray::{
    Ray, RayKind, SHADOW_EPSILON, SurfacePoint, gamma, offset_origin, shadow_ray, spawn_ray, spawn_ray_to,
    target_distance,
};
pub use shape::Shape;
pub use sphere::{MovingSphere, Sphere};
pub use triangle::Triangle;
