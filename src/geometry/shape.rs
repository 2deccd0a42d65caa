//! The closed set of shapes a scene can hold.

use super::{AaBox, MovingSphere, Plane, Ray, Sphere, SurfacePoint, Triangle};

/// A shape: one of the four primitives of the course.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// See [`Sphere`].
    Sphere(Sphere),
    /// See [`Plane`].
    Plane(Plane),
    /// See [`Triangle`].
    Triangle(Triangle),
    /// See [`AaBox`].
    Box(AaBox),
    /// See [`MovingSphere`]: a separate variant, so static spheres pay nothing for motion.
    MovingSphere(MovingSphere),
}

impl Shape {
    /// The nearest hit parameter in `(0, ray.t_max)`, if any.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        match self {
            Shape::Sphere(s) => s.intersect(ray),
            Shape::Plane(p) => p.intersect(ray),
            Shape::Triangle(t) => t.intersect(ray),
            Shape::Box(b) => b.intersect(ray),
            Shape::MovingSphere(m) => m.at(ray.time).intersect(ray),
        }
    }

    /// [`Shape::intersect`] with the scene's choice of sphere and triangle tests (the
    /// naive ones are for teaching; see [`super::methods`]).
    #[must_use]
    pub fn intersect_with(&self, ray: &Ray, methods: &super::Methods) -> Option<f64> {
        use super::{SphereRoots, TriangleTest};
        match (self, methods.sphere, methods.triangle) {
            (Shape::Sphere(s), SphereRoots::Naive, _) => s.intersect_naive(ray),
            (Shape::MovingSphere(m), SphereRoots::Naive, _) => m.at(ray.time).intersect_naive(ray),
            (Shape::Triangle(t), _, TriangleTest::MollerTrumbore) => t.intersect_moller_trumbore(ray),
            _ => self.intersect(ray),
        }
    }

    /// The surface point (refined position, normal, error bound) at parameter `t`.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        match self {
            Shape::Sphere(s) => s.surface(ray, t),
            Shape::Plane(p) => p.surface(ray, t),
            Shape::Triangle(tr) => tr.surface(ray, t),
            Shape::Box(b) => b.surface(ray, t),
            Shape::MovingSphere(m) => m.at(ray.time).surface(ray, t),
        }
    }

    /// The shape's bounding box over the time interval `time` (a moving sphere's whole
    /// sweep), padded so that the slab test never culls a ray the shape test would hit;
    /// `None` for an infinite plane.
    #[must_use]
    pub fn bounds(&self, time: [f64; 2]) -> Option<super::Aabb> {
        super::Aabb::of(self, time)
    }

    /// The shape's type name as written in scene files.
    #[must_use]
    pub fn type_name(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Plane(_) => "plane",
            Shape::Triangle(_) => "triangle",
            Shape::Box(_) => "box",
            Shape::MovingSphere(_) => "sphere",
        }
    }
}
