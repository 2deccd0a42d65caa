//! Where the cross-section plane cuts each object.

use super::plane::CrossSection;
use crate::geometry::Shape;
use glam::{DVec2, DVec3};

/// An object's cut, in plane coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// A sphere cut at distance `d < R` from its centre: a circle of radius `√(R² − d²)`.
    Circle {
        /// Centre (the projected sphere centre).
        center: DVec2,
        /// Radius.
        radius: f64,
    },
    /// An infinite plane cut: a line through `point` along `direction`.
    Line {
        /// A point of the line.
        point: DVec2,
        /// Unit direction.
        direction: DVec2,
    },
    /// A triangle cut: a segment.
    Segment(DVec2, DVec2),
    /// A box cut: a convex polygon.
    Polygon(Vec<DVec2>),
    /// The plane misses the object; `distance` is how far it is.
    Missed {
        /// Distance from the plane to the nearest point of the object (approximate for boxes).
        distance: f64,
    },
}

/// The cut of `shape` by `plane`, with moving objects where they are at `time`.
#[must_use]
pub fn section(shape: &Shape, plane: &CrossSection, time: f64) -> Section {
    match shape {
        Shape::MovingSphere(m) => section(&Shape::Sphere(m.at(time)), plane, time),
        Shape::Sphere(s) => {
            let d = plane.distance(s.center);
            if d.abs() < s.radius {
                Section::Circle {
                    center: plane.project(s.center),
                    radius: (s.radius * s.radius - d * d).sqrt(),
                }
            } else {
                Section::Missed { distance: d.abs() - s.radius }
            }
        }
        Shape::Plane(p) => {
            let dir3 = p.normal.cross(plane.normal);
            let Some(dir3) = dir3.try_normalize() else {
                return Section::Missed { distance: plane.distance(p.point).abs() };
            };
            // The point of the object plane nearest the section origin, moved into the section.
            let in_plane = dir3.cross(plane.normal); // lies in the section, across the line
            let denom = in_plane.dot(p.normal);
            let t = (p.point - plane.origin).dot(p.normal) / denom;
            let point = plane.origin + in_plane * t;
            let direction = DVec2::new(dir3.dot(plane.u), dir3.dot(plane.v)).normalize_or(DVec2::X);
            Section::Line { point: plane.project(point), direction }
        }
        Shape::Triangle(t) => {
            let pts = cut_edges(plane, &[(0, 1), (1, 2), (2, 0)], &t.vertices);
            match pts.as_slice() {
                [a, b, ..] => Section::Segment(*a, *b),
                [a] => Section::Segment(*a, *a),
                [] => Section::Missed { distance: min_distance(plane, &t.vertices) },
            }
        }
        Shape::Box(b) => {
            let c: Vec<DVec3> = (0..8)
                .map(|i| {
                    DVec3::new(
                        if i & 1 == 0 { b.min.x } else { b.max.x },
                        if i & 2 == 0 { b.min.y } else { b.max.y },
                        if i & 4 == 0 { b.min.z } else { b.max.z },
                    )
                })
                .collect();
            let edges: Vec<(usize, usize)> = (0..8)
                .flat_map(|i| {
                    [1, 2, 4].into_iter().filter(move |bit| i & bit == 0).map(move |bit| (i, i | bit))
                })
                .collect();
            let mut pts = cut_edges(plane, &edges, &c);
            if pts.len() < 3 {
                return Section::Missed { distance: min_distance(plane, &c) };
            }
            let centroid = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
            pts.sort_by(|a, b| (*a - centroid).to_angle().total_cmp(&(*b - centroid).to_angle()));
            pts.dedup_by(|a, b| (*a - *b).length() < 1e-12);
            Section::Polygon(pts)
        }
    }
}

fn cut_edges(plane: &CrossSection, edges: &[(usize, usize)], v: &[DVec3]) -> Vec<DVec2> {
    let mut out = Vec::new();
    for &(i, j) in edges {
        let (di, dj) = (plane.distance(v[i]), plane.distance(v[j]));
        if (di <= 0.0 && dj > 0.0) || (di > 0.0 && dj <= 0.0) {
            let t = di / (di - dj);
            out.push(plane.project(v[i] + (v[j] - v[i]) * t));
        } else if di == 0.0 && dj == 0.0 {
            out.push(plane.project(v[i]));
            out.push(plane.project(v[j]));
        }
    }
    out
}

fn min_distance(plane: &CrossSection, v: &[DVec3]) -> f64 {
    v.iter().map(|p| plane.distance(*p).abs()).fold(f64::INFINITY, f64::min)
}
