//! The media a camera-side ray travels in: nested and overlapping transparent objects.
//!
//! Each primary, reflected and refracted ray carries the transparent objects it is inside,
//! [`Media`], a small fixed-size stack (no allocation per ray). Where transparent volumes
//! overlap (water filling a glass), the one whose material has the highest `priority` is
//! the medium the ray is in; among equal priorities the most recently entered one wins; with
//! no entry the ray is in vacuum, index 1. This is the nested-dielectrics method of Schmidt
//! and Budge ("Simple nested dielectrics in ray traced images", JGT 2002).
//!
//! Where a ray meets a transparent object ([`Media::cross`]):
//! - entering it (a front face) adds it, leaving it (a back face) removes it;
//! - `n1` is the index of the medium before, `n2` the index of the medium after;
//! - if the medium does not change — the object is entered or left inside a medium of
//!   higher priority, like the part of a glass wall that the water overlaps — the surface
//!   is a *false* interface: the ray goes on through it unbent, with nothing reflected.
//!
//! A primary ray starts in vacuum. A reflected ray stays in its parent's media, a
//! refracted one is in the media after the crossing; shadow rays carry none.
//!
//! Leaving an object that is not on the stack removes the most recent entry of the same
//! material instead, so a closed volume built of several objects of one material (a mesh of
//! triangles) is left where it was entered. If there is none either (the camera starts
//! inside the object, or it was not remembered, see [`MAX_NESTING`]), the ray is taken to
//! go from the object's index into the medium on the stack, as it would with an empty
//! stack: from the object's index to 1.

use crate::Scene;

/// The most transparent objects a ray remembers being inside at once. An object entered
/// with the stack full is not remembered: the ray refracts into it, but later surfaces see
/// the ray in the medium it was in before, and leaving it goes from its index back to that
/// medium. Depth limits keep real scenes far below this (each level of nesting needs its
/// own refracted ray).
pub const MAX_NESTING: usize = 8;

/// The transparent objects a ray is inside, in the order it entered them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Media {
    /// Object indices; only the first `len` are used.
    objects: [u32; MAX_NESTING],
    len: u8,
}

/// What happens where a ray meets a transparent object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Index of refraction of the medium the ray comes from.
    pub n1: f64,
    /// Index of refraction of the medium beyond the surface.
    pub n2: f64,
    /// The media a ray is inside once it has crossed the surface.
    pub after: Media,
    /// Whether the medium changes here. A false interface (`false`) has `n1 == n2`; the
    /// ray continues through it as if it were not there.
    pub interface: bool,
}

impl Default for Media {
    fn default() -> Self {
        Media::VACUUM
    }
}

impl Media {
    /// Inside nothing: the medium of every primary ray.
    pub const VACUUM: Media = Media { objects: [0; MAX_NESTING], len: 0 };

    /// The objects the ray is inside, outermost (first entered) first.
    #[must_use]
    pub fn objects(&self) -> impl DoubleEndedIterator<Item = usize> + ExactSizeIterator + '_ {
        self.objects[..usize::from(self.len)].iter().map(|&o| o as usize)
    }

    /// The position on the stack of the current medium: the highest priority, and of
    /// those the last entered.
    fn current(&self, scene: &Scene) -> Option<usize> {
        let mut best: Option<(usize, u32)> = None;
        for (i, o) in self.objects().enumerate() {
            let p = priority(scene, o);
            if best.is_none_or(|(_, q)| p >= q) {
                best = Some((i, p));
            }
        }
        best.map(|(i, _)| i)
    }

    /// The object whose medium the ray is in (`None`: vacuum).
    #[must_use]
    pub fn current_object(&self, scene: &Scene) -> Option<usize> {
        self.current(scene).map(|i| self.objects[i] as usize)
    }

    /// The index of refraction of the medium the ray is in (1 in vacuum).
    #[must_use]
    pub fn ior(&self, scene: &Scene) -> f64 {
        self.current_object(scene).map_or(1.0, |o| ior(scene, o))
    }

    fn remove(&mut self, position: usize) {
        let len = usize::from(self.len);
        self.objects.copy_within(position + 1..len, position);
        self.len -= 1;
    }

    /// The ray meets transparent `object`, entering it (a front face) or leaving it.
    #[must_use]
    pub fn cross(&self, scene: &Scene, object: usize, entering: bool) -> Crossing {
        let before = self.current(scene);
        let n1 = before.map_or(1.0, |i| ior(scene, self.objects[i] as usize));
        // Whether `object` outranks the current medium (ties go to the newcomer).
        let outranks =
            || before.is_none_or(|i| priority(scene, object) >= priority(scene, self.objects[i] as usize));
        let false_interface = |after| Crossing { n1, n2: n1, after, interface: false };
        if entering {
            let mut after = *self;
            let known = self.objects().any(|o| o == object);
            let room = usize::from(self.len) < MAX_NESTING;
            if let Ok(o) = u32::try_from(object)
                && room
                && !known
            {
                after.objects[usize::from(after.len)] = o;
                after.len += 1;
            }
            return if outranks() {
                Crossing { n1, n2: ior(scene, object), after, interface: true }
            } else {
                false_interface(after)
            };
        }
        let material = scene.objects[object].material;
        let position = self
            .objects()
            .rposition(|o| o == object)
            .or_else(|| self.objects().rposition(|o| scene.objects[o].material == material));
        match position {
            Some(i) => {
                let mut after = *self;
                after.remove(i);
                if before == Some(i) {
                    Crossing { n1, n2: after.ior(scene), after, interface: true }
                } else {
                    false_interface(after)
                }
            }
            // Leaving an object the ray was not known to be in: from its index into the
            // medium on the stack.
            None if outranks() => Crossing { n1: ior(scene, object), n2: n1, after: *self, interface: true },
            None => false_interface(*self),
        }
    }
}

fn priority(scene: &Scene, object: usize) -> u32 {
    scene.materials[scene.objects[object].material].priority
}

fn ior(scene: &Scene, object: usize) -> f64 {
    scene.materials[scene.objects[object].material].ior
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spheres 0..n on the x axis, each with the given (ior, priority), all transparent,
    /// plus an opaque floor.
    fn scene(materials: &[(f64, u32)]) -> Scene {
        let mats: Vec<String> = materials
            .iter()
            .enumerate()
            .map(|(i, (ior, p))| format!(r#""m{i}": {{ "transparency": 1, "ior": {ior}, "priority": {p} }}"#))
            .collect();
        let objects: Vec<String> = (0..materials.len())
            .map(|i| {
                format!(r#"{{ "type": "sphere", "center": [{i}, 0, 0], "radius": 1, "material": "m{i}" }}"#)
            })
            .collect();
        let json = format!(
            r#"{{ "camera": {{ "position": [0, 0, 9], "look_at": [0, 0, 0], "width": 1, "height": 1 }},
                 "lights": [], "materials": {{ {} }}, "objects": [ {} ] }}"#,
            mats.join(", "),
            objects.join(", ")
        );
        Scene::from_json_str(&json, "media.json").unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn entering_and_leaving_one_object_goes_between_vacuum_and_its_index() {
        let s = scene(&[(1.5, 0)]);
        let enter = Media::VACUUM.cross(&s, 0, true);
        assert_eq!((enter.n1, enter.n2, enter.interface), (1.0, 1.5, true));
        assert_eq!(enter.after.objects().collect::<Vec<_>>(), [0]);
        let leave = enter.after.cross(&s, 0, false);
        assert_eq!((leave.n1, leave.n2, leave.interface), (1.5, 1.0, true));
        assert_eq!(leave.after, Media::VACUUM);
    }

    #[test]
    fn a_nested_object_of_higher_priority_is_the_medium_inside_it() {
        let s = scene(&[(1.5, 0), (1.33, 1)]);
        let glass = Media::VACUUM.cross(&s, 0, true).after;
        let water = glass.cross(&s, 1, true);
        assert_eq!((water.n1, water.n2, water.interface), (1.5, 1.33, true));
        assert_eq!(water.after.current_object(&s), Some(1));
        // Leaving the glass while in the water changes nothing: a false interface.
        let wall = water.after.cross(&s, 0, false);
        assert_eq!((wall.n1, wall.n2, wall.interface), (1.33, 1.33, false));
        assert_eq!(wall.after.objects().collect::<Vec<_>>(), [1]);
        // Leaving the water back into the glass.
        let out = water.after.cross(&s, 1, false);
        assert_eq!((out.n1, out.n2, out.interface), (1.33, 1.5, true));
    }

    #[test]
    fn entering_a_lower_priority_object_is_a_false_interface() {
        let s = scene(&[(1.5, 0), (1.33, 1)]);
        let water = Media::VACUUM.cross(&s, 1, true).after;
        let glass = water.cross(&s, 0, true);
        assert_eq!((glass.n1, glass.n2, glass.interface), (1.33, 1.33, false));
        assert_eq!(glass.after.objects().collect::<Vec<_>>(), [1, 0]);
        // Leaving the water now goes into the glass it entered on the way.
        let out = glass.after.cross(&s, 1, false);
        assert_eq!((out.n1, out.n2, out.interface), (1.33, 1.5, true));
    }

    #[test]
    fn among_equal_priorities_the_last_entered_is_the_medium() {
        let s = scene(&[(1.5, 0), (1.7, 0)]);
        let both = Media::VACUUM.cross(&s, 0, true).after.cross(&s, 1, true);
        assert_eq!((both.n1, both.n2), (1.5, 1.7));
        assert_eq!(both.after.ior(&s), 1.7);
    }

    #[test]
    fn leaving_an_object_the_ray_was_not_in_goes_from_its_index_to_the_medium() {
        let s = scene(&[(1.5, 0), (1.33, 0)]);
        let c = Media::VACUUM.cross(&s, 0, false);
        assert_eq!((c.n1, c.n2, c.interface), (1.5, 1.0, true));
        assert_eq!(c.after, Media::VACUUM);
    }

    #[test]
    fn leaving_another_object_of_the_same_material_closes_the_volume() {
        let json = r#"{ "camera": { "position": [0, 0, 9], "look_at": [0, 0, 0], "width": 1, "height": 1 },
            "lights": [], "materials": { "glass": { "transparency": 1, "ior": 1.5 } },
            "objects": [ { "type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "glass" },
                         { "type": "triangle", "vertices": [[0, 0, 1], [0, 1, 1], [1, 0, 1]], "material": "glass" } ] }"#;
        let s = Scene::from_json_str(json, "mesh.json").unwrap_or_else(|e| panic!("{e}"));
        let inside = Media::VACUUM.cross(&s, 0, true).after;
        let out = inside.cross(&s, 1, false);
        assert_eq!((out.n1, out.n2, out.interface), (1.5, 1.0, true));
        assert_eq!(out.after, Media::VACUUM);
    }

    #[test]
    fn past_the_nesting_limit_objects_are_not_remembered() {
        let s = scene(&[(1.1, 0); MAX_NESTING + 1]);
        let mut m = Media::VACUUM;
        for o in 0..MAX_NESTING {
            m = m.cross(&s, o, true).after;
        }
        let extra = m.cross(&s, MAX_NESTING, true);
        assert_eq!(extra.after, m, "the ninth is not stored");
        assert!(extra.interface);
        assert_eq!(extra.after.objects().count(), MAX_NESTING);
    }

    #[test]
    fn entering_an_object_twice_keeps_one_entry() {
        let s = scene(&[(1.5, 0)]);
        let once = Media::VACUUM.cross(&s, 0, true).after;
        assert_eq!(once.cross(&s, 0, true).after, once);
    }
}
