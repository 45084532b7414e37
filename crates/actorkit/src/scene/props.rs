//! Props placed in the scene: a box, or a model file's parts, moved by the prop's scale, rotation
//! about Y and position (a box's centre; a model's origin). The same placed meshes go to the GLB
//! and, as their bounding box in the prop's own frame, to the line-of-sight test.

use super::format::Prop;
use crate::geom::box_mesh;
use crate::Model;
use glam::{Quat, Vec3};

pub use crate::model::PropMesh;

/// The prop's model-to-scene transform of a point.
fn place(p: &Prop, v: Vec3) -> Vec3 {
    Quat::from_rotation_y(p.rotation.to_radians()) * (v * p.scale) + Vec3::from_array(p.position)
}

/// The prop's meshes in the scene: its box, or every part of its model (`model` is the prop's
/// imported file; None for a box).
pub fn meshes(p: &Prop, model: Option<&Model>) -> Vec<PropMesh> {
    if let Some(b) = p.r#box {
        let half = Vec3::from_array(b) * 0.5;
        let (pos, tris) = box_mesh(-half, half);
        return vec![PropMesh {
            name: p.name.clone(),
            positions: pos.into_iter().map(|v| place(p, v)).collect(),
            triangles: tris,
            color: None,
        }];
    }
    let Some(m) = model else { return Vec::new() };
    m.parts
        .iter()
        .filter(|part| !part.triangles.is_empty())
        .map(|part| PropMesh {
            name: if m.parts.len() == 1 { p.name.clone() } else { format!("{}_{}", p.name, part.name) },
            positions: part.positions.iter().map(|&v| place(p, v)).collect(),
            triangles: part.triangles.clone(),
            color: part.color,
        })
        .collect()
}

/// The prop's extent in its own frame (before rotation, after scale): centre offset and half
/// sizes, for the sight test's boxes. A box is itself; a model, the bounds of all its vertices.
pub fn extent(p: &Prop, model: Option<&Model>) -> Option<(Vec3, Vec3)> {
    if let Some(b) = p.r#box {
        return Some((Vec3::ZERO, Vec3::from_array(b) * 0.5 * p.scale));
    }
    let m = model?;
    let mut pts = m.parts.iter().flat_map(|part| part.positions.iter().copied()).peekable();
    pts.peek()?;
    let (lo, hi) =
        pts.fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(l, h), v| (l.min(v), h.max(v)));
    Some(((lo + hi) * 0.5 * p.scale, (hi - lo) * 0.5 * p.scale))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Part;

    fn prop(json: &str) -> Prop {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn a_box_is_centred_turned_and_moved() {
        let p = prop(r#"{"name": "b", "box": [2, 1, 4], "position": [10, 0.5, 0], "rotation": 90}"#);
        let m = meshes(&p, None);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].triangles.len(), 12);
        // Turned 90° about Y the 4 m depth lies along X: x spans 8..12, z spans -1..1.
        let (lo, hi) =
            m[0].positions.iter().fold((Vec3::splat(99.0), Vec3::splat(-99.0)), |(l, h), v| (l.min(*v), h.max(*v)));
        assert!(
            lo.abs_diff_eq(Vec3::new(8.0, 0.0, -1.0), 1e-5) && hi.abs_diff_eq(Vec3::new(12.0, 1.0, 1.0), 1e-5),
            "{lo} {hi}"
        );
        assert_eq!(extent(&p, None), Some((Vec3::ZERO, Vec3::new(1.0, 0.5, 2.0))));
    }

    #[test]
    fn a_model_prop_is_scaled_about_its_origin() {
        let p = prop(r#"{"name": "crate", "file": "crate.obj", "position": [1, 0, 2], "scale": 2}"#);
        let part = Part {
            name: "lid".into(),
            positions: vec![Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.5)],
            triangles: vec![[0, 1, 2]],
            ..Default::default()
        };
        let m = Model { parts: vec![part], notes: vec![] };
        let placed = meshes(&p, Some(&m));
        assert_eq!(placed[0].name, "crate");
        assert_eq!(
            placed[0].positions,
            vec![Vec3::new(1.0, 0.0, 2.0), Vec3::new(3.0, 0.0, 2.0), Vec3::new(1.0, 2.0, 3.0)]
        );
        assert_eq!(extent(&p, Some(&m)), Some((Vec3::new(1.0, 1.0, 0.5), Vec3::new(1.0, 1.0, 0.5))));
    }
}
