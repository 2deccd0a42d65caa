//! Reflection, refraction (Snell's law) and Schlick's Fresnel approximation.

use glam::DVec3;
use serde::Serialize;

/// Mirror reflection of the incoming direction `u` about the unit normal `n`:
/// `R = u − 2(u·N)N`. Works for either orientation of `n`.
#[must_use]
pub fn reflect(u: DVec3, n: DVec3) -> DVec3 {
    u - 2.0 * u.dot(n) * n
}

/// Refraction of the unit direction `u` entering a surface with unit normal `n` that faces
/// the incoming ray (`u·n ≤ 0`), from index `n1` into index `n2`, by Snell's law
/// `n1 sin θi = n2 sin θt`. Returns the unit transmitted direction and `cos θt`, or
/// `None` under total internal reflection.
#[must_use]
pub fn refract(u: DVec3, n: DVec3, n1: f64, n2: f64) -> Option<(DVec3, f64)> {
    let eta = n1 / n2;
    let cos_i = (-u.dot(n)).clamp(0.0, 1.0);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let t = eta * u + (eta * cos_i - cos_t) * n;
    Some((t.normalize_or(u), cos_t))
}

/// Schlick's approximation of the Fresnel reflectance:
/// `R = R0 + (1 − R0)(1 − cos θ)⁵` with `R0 = ((n1 − n2)/(n1 + n2))²`, where `θ` is the
/// incident angle when `n1 ≤ n2` and the transmitted angle when `n1 > n2`. Under total
/// internal reflection (`cos_t` is `None`) `R = 1`. Between equal indices `R = 0` at every
/// angle, as the exact Fresnel equations give: nothing there reflects light, though the
/// formula alone would give `(1 − cos θ)⁵` (two touching glasses of one index would show a
/// seam at grazing angles).
#[must_use]
pub fn schlick(n1: f64, n2: f64, cos_i: f64, cos_t: Option<f64>) -> f64 {
    let Some(cos_t) = cos_t else { return 1.0 };
    if n1 == n2 {
        return 0.0;
    }
    let r0 = ((n1 - n2) / (n1 + n2)).powi(2);
    let cos = if n1 <= n2 { cos_i } else { cos_t };
    let x = (1.0 - cos.clamp(0.0, 1.0)).powi(5);
    r0 + (1.0 - r0) * x
}

/// Two unit vectors that, with `w`, form an orthonormal basis (Duff et al., 2017).
#[must_use]
pub fn basis(w: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(w.z);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    (DVec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x), DVec3::new(b, sign + w.y * w.y * a, -w.y))
}

/// A glossy reflected direction around the mirror direction `r` for a surface with unit
/// normal `n` (facing the reflected side), from two uniform numbers `u`. Directions that
/// would go below the surface fall back to `r`.
#[must_use]
pub fn glossy(r: DVec3, n: DVec3, roughness: f64, lobe: crate::material::GlossyLobe, u: [f64; 2]) -> DVec3 {
    let (t1, t2) = basis(r);
    let d = match lobe {
        crate::material::GlossyLobe::Square => {
            (r + t1 * ((u[0] - 0.5) * roughness) + t2 * ((u[1] - 0.5) * roughness)).normalize_or(r)
        }
        crate::material::GlossyLobe::Phong => {
            let rough = roughness.clamp(1e-4, 1.0);
            let exponent = 2.0 / (rough * rough) - 2.0;
            let cos = u[0].powf(1.0 / (exponent + 1.0));
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let phi = std::f64::consts::TAU * u[1];
            (t1 * (sin * phi.cos()) + t2 * (sin * phi.sin()) + r * cos).normalize_or(r)
        }
    };
    if d.dot(n) > 0.0 { d } else { r }
}

/// How light splits where a ray meets a dielectric: what the tree records as `fresnel`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Fresnel {
    /// Index of refraction on the incoming side.
    pub n1: f64,
    /// Index of refraction on the far side.
    pub n2: f64,
    /// Cosine of the angle of incidence.
    pub cos_i: f64,
    /// Cosine of the angle of transmission (`None` under total internal reflection).
    pub cos_t: Option<f64>,
    /// Reflected fraction R.
    pub reflectance: f64,
    /// Transmitted fraction T = 1 − R.
    pub transmittance: f64,
    /// Whether `n1 sin θi > n2`, so that no light is transmitted.
    pub total_internal_reflection: bool,
}

impl Fresnel {
    /// The split of the unit direction `u` at a surface with unit normal `n` facing it.
    /// Also returns the refracted direction, if any.
    #[must_use]
    pub fn at(u: DVec3, n: DVec3, n1: f64, n2: f64) -> (Fresnel, Option<DVec3>) {
        let cos_i = (-u.dot(n)).clamp(0.0, 1.0);
        let refracted = refract(u, n, n1, n2);
        let cos_t = refracted.map(|(_, c)| c);
        let reflectance = schlick(n1, n2, cos_i, cos_t);
        let fresnel = Fresnel {
            n1,
            n2,
            cos_i,
            cos_t,
            reflectance,
            transmittance: 1.0 - reflectance,
            total_internal_reflection: refracted.is_none(),
        };
        (fresnel, refracted.map(|(d, _)| d))
    }

    /// A surface between a medium and itself, index `n` on both sides, met by the unit
    /// direction `u` at a surface with unit normal `n_hat` facing it: nothing is reflected
    /// and the light goes on unbent (`cos θt = cos θi`). What the tree records where a ray
    /// passes through a false interface of nested transparent objects.
    #[must_use]
    pub fn unchanged_medium(u: DVec3, n_hat: DVec3, n: f64) -> Fresnel {
        let cos_i = (-u.dot(n_hat)).clamp(0.0, 1.0);
        Fresnel {
            n1: n,
            n2: n,
            cos_i,
            cos_t: Some(cos_i),
            reflectance: 0.0,
            transmittance: 1.0,
            total_internal_reflection: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn between_equal_indices_nothing_is_reflected_at_any_angle() {
        for cos in [1.0, 0.5, 0.0179, 0.0] {
            assert_eq!(schlick(1.5, 1.5, cos, Some(cos)), 0.0, "cos θ = {cos}");
        }
    }

    #[test]
    fn reflection_keeps_the_angle() {
        let u = DVec3::new(1.0, -1.0, 0.0).normalize();
        let r = reflect(u, DVec3::Y);
        assert!((r - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-15);
    }

    #[test]
    fn refraction_obeys_snells_law() {
        for deg in [0.0f64, 10.0, 30.0, 45.0, 60.0, 80.0, 89.0] {
            let th = deg.to_radians();
            let u = DVec3::new(th.sin(), -th.cos(), 0.0);
            let (t, cos_t) = refract(u, DVec3::Y, 1.0, 1.5).unwrap();
            let sin_t = t.x; // the tangential part
            assert!((1.0 * th.sin() - 1.5 * sin_t).abs() < 1e-12, "at {deg}°");
            assert!((cos_t - (-t.y)).abs() < 1e-12);
            assert!((t.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn beyond_the_critical_angle_light_is_totally_reflected() {
        let critical = (1.0f64 / 1.5).asin();
        let th = critical + 0.01;
        let u = DVec3::new(th.sin(), -th.cos(), 0.0);
        assert!(refract(u, DVec3::Y, 1.5, 1.0).is_none());
        let (f, dir) = Fresnel::at(u, DVec3::Y, 1.5, 1.0);
        assert!(f.total_internal_reflection && dir.is_none());
        assert_eq!(f.reflectance, 1.0);
        assert_eq!(f.transmittance, 0.0);
        let below = critical - 0.01;
        assert!(refract(DVec3::new(below.sin(), -below.cos(), 0.0), DVec3::Y, 1.5, 1.0).is_some());
    }

    #[test]
    fn schlick_at_normal_incidence_on_glass_is_four_percent() {
        assert!((schlick(1.0, 1.5, 1.0, Some(1.0)) - 0.04).abs() < 1e-12);
        assert!((schlick(1.5, 1.0, 1.0, Some(1.0)) - 0.04).abs() < 1e-12);
    }

    #[test]
    fn schlick_uses_the_transmitted_angle_leaving_a_denser_medium() {
        let th = 0.5f64;
        let u = DVec3::new(th.sin(), -th.cos(), 0.0);
        let (f, _) = Fresnel::at(u, DVec3::Y, 1.5, 1.0);
        let expected = 0.04 + 0.96 * (1.0 - f.cos_t.unwrap()).powi(5);
        assert!((f.reflectance - expected).abs() < 1e-12);
    }

    #[test]
    fn reflectance_and_transmittance_sum_to_one_and_grow_to_grazing() {
        let mut last = 0.0;
        for deg in [0.0f64, 20.0, 40.0, 60.0, 80.0, 89.9] {
            let th = deg.to_radians();
            let (f, _) = Fresnel::at(DVec3::new(th.sin(), -th.cos(), 0.0), DVec3::Y, 1.0, 1.5);
            assert!((f.reflectance + f.transmittance - 1.0).abs() < 1e-15);
            assert!(f.reflectance >= last);
            last = f.reflectance;
        }
        assert!(last > 0.9);
    }

    #[test]
    fn glossy_directions_spread_with_roughness_and_stay_above_the_surface() {
        use crate::material::GlossyLobe;
        let r = DVec3::new(1.0, 1.0, 0.0).normalize();
        for lobe in [GlossyLobe::Square, GlossyLobe::Phong] {
            let spread = |rough: f64| {
                (0..400)
                    .map(|i| {
                        let u = [f64::from(i % 20) / 20.0 + 0.025, f64::from(i / 20) / 20.0 + 0.025];
                        let d = glossy(r, DVec3::Y, rough, lobe, u);
                        assert!(d.dot(DVec3::Y) > 0.0 && (d.length() - 1.0).abs() < 1e-12);
                        d.angle_between(r)
                    })
                    .sum::<f64>()
                    / 400.0
            };
            let (small, large) = (spread(0.05), spread(0.5));
            assert!(small < large && small > 0.0, "{lobe:?}: {small} vs {large}");
        }
    }

    #[test]
    fn the_basis_is_orthonormal() {
        for w in [DVec3::Z, -DVec3::Z, DVec3::new(0.3, -0.4, 0.866).normalize(), DVec3::X] {
            let (a, b) = basis(w);
            assert!(a.dot(b).abs() < 1e-12 && a.dot(w).abs() < 1e-12 && b.dot(w).abs() < 1e-12);
            assert!((a.length() - 1.0).abs() < 1e-12 && (b.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn an_unchanged_medium_transmits_everything_unbent() {
        let u = DVec3::new(0.6, -0.8, 0.0);
        let f = Fresnel::unchanged_medium(u, DVec3::Y, 1.33);
        assert_eq!((f.n1, f.n2, f.reflectance, f.transmittance), (1.33, 1.33, 0.0, 1.0));
        assert!((f.cos_i - 0.8).abs() < 1e-15 && f.cos_t == Some(f.cos_i));
        assert!(!f.total_internal_reflection);
    }

    #[test]
    fn grazing_and_degenerate_inputs_give_no_nan() {
        let (f, d) = Fresnel::at(DVec3::X, DVec3::Y, 1.0, 1.5);
        assert!(f.reflectance.is_finite() && d.unwrap().is_finite());
        let (f, _) = Fresnel::at(DVec3::X, DVec3::Y, 1.5, 1.0);
        assert!(f.total_internal_reflection);
    }
}
