//! The imported surface model: named parts (chunks), each a triangle mesh in world space
//! (metres, Y up, +Z front, +X left), plus whatever hierarchy the file itself suggested.

use glam::Vec3;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Unique within the model: the file's object name, with `.N` when one object was split into pieces.
    pub name: String,
    /// The file's object / group / node name this part came from (trimmed).
    pub object: String,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Base colour (linear RGB) from the file's material, if any.
    pub color: Option<[f32; 3]>,
    /// The object the file's own hierarchy puts above this one (3DS keyframer, glTF node tree).
    pub parent_hint: Option<String>,
    /// The file's own node that moves this part and its world origin (glTF bones), for comparison.
    pub anchor_hint: Option<(String, Vec3)>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Model {
    pub parts: Vec<Part>,
    /// Things the importer noticed and skipped (lights, cameras, degenerate faces...).
    pub notes: Vec<String>,
}

impl Model {
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.triangles.len()).sum()
    }

    /// Multiplies every position by `s` (about the origin), hints included.
    pub fn scale(&mut self, s: f32) {
        for p in &mut self.parts {
            for v in &mut p.positions {
                *v *= s;
            }
            if let Some((_, o)) = &mut p.anchor_hint {
                *o *= s;
            }
        }
    }
}

/// A point turned by `quarters` quarter turns counter-clockwise about +Y, exactly (as [`Model::turn_y`]).
pub fn turned_y(v: Vec3, quarters: i32) -> Vec3 {
    match quarters.rem_euclid(4) {
        1 => Vec3::new(v.z, v.y, -v.x),
        2 => Vec3::new(-v.x, v.y, -v.z),
        3 => Vec3::new(-v.z, v.y, v.x),
        _ => v,
    }
}

impl Model {
    /// Turns the model by `quarters` quarter turns counter-clockwise about +Y (seen from above),
    /// with exact signs so that coordinates stay bit-identical under four turns.
    pub fn turn_y(&mut self, quarters: i32) {
        let f = |v: Vec3| turned_y(v, quarters);
        for p in &mut self.parts {
            for v in &mut p.positions {
                *v = f(*v);
            }
            if let Some((_, o)) = &mut p.anchor_hint {
                *o = f(*o);
            }
        }
    }
}

/// One mesh of a placed prop, in scene coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct PropMesh {
    pub name: String,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub color: Option<[f32; 3]>,
}
