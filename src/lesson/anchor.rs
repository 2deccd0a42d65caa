//! Anchors: which step of a tree's event log a lesson step shows, named by meaning.
//!
//! Step `k` is the state after the first `k` events (`0..=events.len()`, as in
//! [`crate::diagram::step_count`]). An anchor that names an event resolves to the step
//! right after it, so the event is the last one shown: `events[step - 1]`.

use crate::geometry::RayKind;
use crate::raytree::RayId;
use crate::{Event, RayTree};
use std::fmt;
use std::str::FromStr;

/// A step of the event log, by meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Step 0: before any event.
    Start,
    /// The last step: the whole tree.
    Last,
    /// `ray N spawn`.
    Spawn(RayId),
    /// `ray N hit`: a hit (for a shadow ray, its test finding a blocker).
    Hit(RayId),
    /// `ray N miss`: a miss (for a shadow ray, its test reaching the light).
    Miss(RayId),
    /// `ray N return`.
    Return(RayId),
    /// `first primary|shadow|reflected|refracted`: that ray's spawn.
    FirstKind(RayKind),
    /// `first hit`.
    FirstHit,
    /// `first miss`.
    FirstMiss,
    /// `first blocked`: the first shadow test that is blocked.
    FirstBlocked,
    /// `first refraction`: the first Fresnel split with transmission.
    FirstRefraction,
    /// `first total internal reflection`.
    FirstTir,
    /// `first light behind`: the first light behind the surface a ray hit (it gets no
    /// shadow ray).
    FirstLightBehind,
    /// `after the shadow rays of ray N`: the step after the last shadow test of ray N's hit
    /// (or its last light behind the surface).
    AfterShadows(RayId),
}

impl FromStr for Anchor {
    type Err = String;

    fn from_str(s: &str) -> Result<Anchor, String> {
        let words: Vec<&str> = s.split_whitespace().collect();
        let ray =
            |n: &str| n.parse::<RayId>().map_err(|_| format!("anchor `{s}`: `{n}` is not a ray number"));
        Ok(match words.as_slice() {
            ["start"] => Anchor::Start,
            ["last"] => Anchor::Last,
            ["ray", n, "spawn"] => Anchor::Spawn(ray(n)?),
            ["ray", n, "hit"] => Anchor::Hit(ray(n)?),
            ["ray", n, "miss"] => Anchor::Miss(ray(n)?),
            ["ray", n, "return"] => Anchor::Return(ray(n)?),
            ["first", "primary"] => Anchor::FirstKind(RayKind::Primary),
            ["first", "shadow"] => Anchor::FirstKind(RayKind::Shadow),
            ["first", "reflected"] => Anchor::FirstKind(RayKind::Reflected),
            ["first", "refracted"] => Anchor::FirstKind(RayKind::Refracted),
            ["first", "hit"] => Anchor::FirstHit,
            ["first", "miss"] => Anchor::FirstMiss,
            ["first", "blocked"] => Anchor::FirstBlocked,
            ["first", "refraction"] => Anchor::FirstRefraction,
            ["first", "total", "internal", "reflection"] => Anchor::FirstTir,
            ["first", "light", "behind"] => Anchor::FirstLightBehind,
            ["after", "the", "shadow", "rays", "of", "ray", n] => Anchor::AfterShadows(ray(n)?),
            _ => {
                return Err(format!(
                    "unknown anchor `{s}` (anchors: start, last, ray N spawn|hit|miss|return, \
                     first primary|shadow|reflected|refracted|hit|miss|blocked|refraction, \
                     first total internal reflection, first light behind, after the shadow rays \
                     of ray N)"
                ));
            }
        })
    }
}

impl fmt::Display for Anchor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Anchor::Start => write!(f, "start"),
            Anchor::Last => write!(f, "last"),
            Anchor::Spawn(n) => write!(f, "ray {n} spawn"),
            Anchor::Hit(n) => write!(f, "ray {n} hit"),
            Anchor::Miss(n) => write!(f, "ray {n} miss"),
            Anchor::Return(n) => write!(f, "ray {n} return"),
            Anchor::FirstKind(k) => write!(f, "first {}", k.name()),
            Anchor::FirstHit => write!(f, "first hit"),
            Anchor::FirstMiss => write!(f, "first miss"),
            Anchor::FirstBlocked => write!(f, "first blocked"),
            Anchor::FirstRefraction => write!(f, "first refraction"),
            Anchor::FirstTir => write!(f, "first total internal reflection"),
            Anchor::FirstLightBehind => write!(f, "first light behind"),
            Anchor::AfterShadows(n) => write!(f, "after the shadow rays of ray {n}"),
        }
    }
}

impl Anchor {
    /// The step this anchor names in `tree`, or why it names none.
    pub fn resolve(self, tree: &RayTree) -> Result<usize, String> {
        let events = &tree.events;
        let after = |pred: &dyn Fn(&Event) -> bool| events.iter().position(pred).map(|i| i + 1);
        let ray_exists = |n: RayId| {
            if n < tree.rays.len() {
                Ok(())
            } else {
                Err(format!("the tree has {}", crate::limits::counted(tree.rays.len() as u64, "ray")))
            }
        };
        let found = match self {
            Anchor::Start => Some(0),
            Anchor::Last => Some(events.len()),
            Anchor::Spawn(n) => {
                ray_exists(n)?;
                after(&|e| matches!(e, Event::Spawn { ray, .. } if *ray == n))
            }
            Anchor::Hit(n) | Anchor::Miss(n) => {
                ray_exists(n)?;
                let outcome = events.iter().position(|e| {
                    e.ray() == n
                        && matches!(e, Event::Hit { .. } | Event::Miss { .. } | Event::ShadowTest { .. })
                });
                let Some(i) = outcome else {
                    return Err(format!("ray {n} has no hit or miss in the event log"));
                };
                let hit =
                    matches!(events[i], Event::Hit { .. } | Event::ShadowTest { blocked_by: Some(_), .. });
                match (self, hit) {
                    (Anchor::Hit(_), false) => return Err(format!("ray {n} misses; write `ray {n} miss`")),
                    (Anchor::Miss(_), true) => return Err(format!("ray {n} hits; write `ray {n} hit`")),
                    _ => Some(i + 1),
                }
            }
            Anchor::Return(n) => {
                ray_exists(n)?;
                after(&|e| matches!(e, Event::Return { ray, .. } if *ray == n))
            }
            Anchor::FirstKind(k) => after(&|e| matches!(e, Event::Spawn { kind, .. } if *kind == k)),
            Anchor::FirstHit => after(&|e| matches!(e, Event::Hit { .. })),
            Anchor::FirstMiss => after(&|e| matches!(e, Event::Miss { .. })),
            Anchor::FirstBlocked => after(&|e| matches!(e, Event::ShadowTest { blocked_by: Some(_), .. })),
            Anchor::FirstRefraction => after(
                &|e| matches!(e, Event::FresnelSplit { transmittance, total_internal_reflection: false, .. } if *transmittance > 0.0),
            ),
            Anchor::FirstTir => {
                after(&|e| matches!(e, Event::FresnelSplit { total_internal_reflection: true, .. }))
            }
            Anchor::FirstLightBehind => after(&|e| matches!(e, Event::LightBehind { .. })),
            Anchor::AfterShadows(n) => {
                ray_exists(n)?;
                events
                    .iter()
                    .rposition(|e| match *e {
                        Event::ShadowTest { ray, .. } => tree.rays.get(ray).and_then(|r| r.parent) == Some(n),
                        // A light behind the surface is decided without a ray.
                        Event::LightBehind { ray, .. } => ray == n,
                        _ => false,
                    })
                    .map(|i| i + 1)
            }
        };
        found.ok_or_else(|| match self {
            Anchor::AfterShadows(n) => format!("ray {n} has no shadow rays and no light behind its surface"),
            Anchor::Spawn(n) | Anchor::Return(n) => format!("ray {n} has no such event"),
            _ => format!("no event matches (the log has {} events)", events.len()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::Anchor;

    #[test]
    fn every_anchor_reads_back_from_its_text() {
        for text in [
            "start",
            "last",
            "ray 3 spawn",
            "ray 3 hit",
            "ray 0 miss",
            "ray 12 return",
            "first primary",
            "first shadow",
            "first reflected",
            "first refracted",
            "first hit",
            "first miss",
            "first blocked",
            "first refraction",
            "first total internal reflection",
            "first light behind",
            "after the shadow rays of ray 0",
        ] {
            let anchor: Anchor = text.parse().unwrap();
            assert_eq!(anchor.to_string(), text);
        }
        assert!("ray -1 hit".parse::<Anchor>().is_err());
        assert!("first glossy".parse::<Anchor>().unwrap_err().contains("unknown anchor `first glossy`"));
    }
}
