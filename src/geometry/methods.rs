//! The numerical methods a scene can choose, for teaching: the robust ones are the
//! defaults, and each has a naive counterpart that fails somewhere, so that the debugger
//! can show where and why.
//!
//! - Ray offsets ([`Offset`]): how a secondary ray leaves its surface. `robust` (the
//!   default) is the error-bounded offset along the normal of [`spawn_ray`]; `none` starts
//!   the ray on the computed hit point (shadow acne); `epsilon:<e>` moves it `e` along the
//!   ray and `normal-epsilon:<e>` `e` along the normal, fixed distances that are too small
//!   for large scenes and too large for small ones.
//! - Sphere roots ([`SphereRoots`]): `stable` (the default, see
//!   [`Sphere::intersect`](super::Sphere::intersect)) or `naive`, the textbook
//!   `(−b ± √(b² − 4ac)) / 2a`, which cancels for small spheres far away.
//! - Triangle tests ([`TriangleTest`]): `watertight` (the default) or `moller-trumbore`,
//!   which lets rays through shared edges and misses at grazing angles.

use super::ray::{Ray, SurfacePoint, spawn_ray, spawn_ray_to};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// How a secondary ray's origin is moved off its surface (`settings.offset`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "String", into = "String")]
pub enum Offset {
    /// The error-bounded offset along the normal ([`spawn_ray`]).
    #[default]
    Robust,
    /// No offset: the ray starts on the computed hit point.
    None,
    /// A fixed distance along the new ray.
    Epsilon(f64),
    /// A fixed distance along the normal, to the side the new ray leaves by.
    NormalEpsilon(f64),
}

impl Offset {
    /// Parses `robust`, `none`, `epsilon:<e>` or `normal-epsilon:<e>` (`e` in `(0, 1]`).
    pub fn parse(text: &str) -> Result<Offset, String> {
        let distance = |v: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|e| *e > 0.0 && *e <= 1.0)
                .ok_or_else(|| format!("`{text}`: the distance must be a number in (0, 1], such as 1e-4"))
        };
        match text.split_once(':') {
            None if text == "robust" => Ok(Offset::Robust),
            None if text == "none" => Ok(Offset::None),
            Some(("epsilon", v)) => distance(v).map(Offset::Epsilon),
            Some(("normal-epsilon", v)) => distance(v).map(Offset::NormalEpsilon),
            _ => Err(format!("`{text}`: expected robust, none, epsilon:<e> or normal-epsilon:<e>")),
        }
    }

    /// The name as written in scene files.
    #[must_use]
    pub fn name(&self) -> String {
        match self {
            Offset::Robust => "robust".into(),
            Offset::None => "none".into(),
            Offset::Epsilon(e) => format!("epsilon:{}", crate::limits::fmt_number(*e)),
            Offset::NormalEpsilon(e) => format!("normal-epsilon:{}", crate::limits::fmt_number(*e)),
        }
    }

    /// Where a ray leaving `surface` along `w` starts.
    #[inline]
    fn origin(&self, surface: &SurfacePoint, w: DVec3) -> DVec3 {
        match *self {
            Offset::Robust => super::ray::offset_origin(surface, w),
            Offset::None => surface.point,
            Offset::Epsilon(e) => surface.point + w.normalize_or_zero() * e,
            Offset::NormalEpsilon(e) => {
                let n = if w.dot(surface.normal) < 0.0 { -surface.normal } else { surface.normal };
                surface.point + n * e
            }
        }
    }

    /// A ray leaving `surface` along the unit vector `direction`.
    #[inline]
    #[must_use]
    pub fn spawn(&self, surface: &SurfacePoint, direction: DVec3) -> Ray {
        match self {
            Offset::Robust => spawn_ray(surface, direction),
            other => Ray::new(other.origin(surface, direction), direction),
        }
    }

    /// A shadow ray from `surface` to `target`, ending there.
    #[inline]
    #[must_use]
    pub fn spawn_to(&self, surface: &SurfacePoint, target: DVec3) -> Ray {
        match self {
            Offset::Robust => spawn_ray_to(surface, target),
            other => {
                super::ray::shadow_ray(other.origin(surface, target - surface.point), target, surface.normal)
            }
        }
    }
}

impl TryFrom<String> for Offset {
    type Error = String;
    fn try_from(s: String) -> Result<Offset, String> {
        Offset::parse(&s)
    }
}

impl From<Offset> for String {
    fn from(o: Offset) -> String {
        o.name()
    }
}

/// How the sphere quadratic is solved (`settings.sphere`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SphereRoots {
    /// The stable form (the default).
    #[default]
    Stable,
    /// The textbook formula.
    Naive,
}

impl SphereRoots {
    /// The name scene files and the command line use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SphereRoots::Stable => "stable",
            SphereRoots::Naive => "naive",
        }
    }
}

/// Which ray–triangle test is used (`settings.triangle`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TriangleTest {
    /// Woop, Benthin and Wald's watertight test (the default).
    #[default]
    Watertight,
    /// Möller and Trumbore's test, with its determinant epsilon.
    MollerTrumbore,
}

impl TriangleTest {
    /// The name scene files and the command line use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            TriangleTest::Watertight => "watertight",
            TriangleTest::MollerTrumbore => "moller-trumbore",
        }
    }
}

/// The methods a scene uses.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct Methods {
    /// Ray offsets.
    pub offset: Offset,
    /// Sphere roots.
    pub sphere: SphereRoots,
    /// Triangle test.
    pub triangle: TriangleTest,
}

impl Methods {
    /// Whether every method is the robust default.
    #[must_use]
    pub fn is_default(&self) -> bool {
        *self == Methods::default()
    }

    /// Whether the intersection tests are the defaults (the offset may not be).
    #[must_use]
    pub fn default_tests(&self) -> bool {
        self.sphere == SphereRoots::Stable && self.triangle == TriangleTest::Watertight
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn offset_names_print_their_epsilon_short() {
        use super::Offset;
        assert_eq!(Offset::Epsilon(1e-300).name(), "epsilon:1e-300");
        assert_eq!(Offset::NormalEpsilon(0.0001).name(), "normal-epsilon:0.0001");
    }

    #[test]
    fn method_names_are_the_ones_scene_files_use() {
        use super::{SphereRoots, TriangleTest};
        for m in [SphereRoots::Stable, SphereRoots::Naive] {
            assert_eq!(serde_json::to_value(m).unwrap(), m.name());
        }
        for m in [TriangleTest::Watertight, TriangleTest::MollerTrumbore] {
            assert_eq!(serde_json::to_value(m).unwrap(), m.name());
        }
    }

    use super::*;

    #[test]
    fn offsets_parse_and_print_back() {
        for text in ["robust", "none", "epsilon:0.0001", "normal-epsilon:0.5"] {
            assert_eq!(Offset::parse(text).unwrap().name(), text);
        }
        assert!(Offset::parse("epsilon:0").unwrap_err().contains("(0, 1]"));
        assert!(Offset::parse("epsilon:x").unwrap_err().contains("(0, 1]"));
        assert!(Offset::parse("far").unwrap_err().contains("expected robust, none"));
    }

    #[test]
    fn each_offset_moves_the_origin_as_it_says() {
        let s = SurfacePoint { point: DVec3::new(1.0, 0.0, 0.0), normal: DVec3::Y, error: 1e-12 };
        let w = DVec3::new(0.6, 0.8, 0.0);
        assert_eq!(Offset::None.spawn(&s, w).origin, s.point);
        let e = Offset::Epsilon(0.5).spawn(&s, w).origin;
        assert!((e - DVec3::new(1.3, 0.4, 0.0)).length() < 1e-15);
        let n = Offset::NormalEpsilon(0.5).spawn(&s, -w).origin;
        assert!((n - DVec3::new(1.0, -0.5, 0.0)).length() < 1e-15, "to the side the ray leaves by");
        assert_eq!(Offset::Robust.spawn(&s, w), spawn_ray(&s, w));
        let to = Offset::Epsilon(0.5).spawn_to(&s, DVec3::new(1.0, 4.0, 0.0));
        assert!(
            (to.t_max - 3.5 * (1.0 - super::super::SHADOW_EPSILON)).abs() < 1e-12,
            "stops short of the light"
        );
    }
}
