//! Import: file bytes → [`Model`]. One reader per format, then one shared tidy step that checks
//! coordinates, welds duplicate positions, drops degenerate faces and splits every object into its
//! connected pieces (one 3DS object may hold both feet).

pub mod bvh;
pub mod deepmimic;
pub mod gltf;
pub mod meshopt;
pub mod motion;
pub mod obj;
pub mod tds;

use crate::error::{Error, Result};
use crate::model::{Model, Part};
use glam::Vec3;
use std::collections::HashMap;

/// An object as a reader found it, before tidying.
#[derive(Debug, Clone, Default)]
pub struct RawObject {
    pub name: String,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub material: Option<String>,
    pub color: Option<[f32; 3]>,
    pub parent_hint: Option<String>,
    pub anchor_hint: Option<(String, Vec3)>,
}

/// The formats we read, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Tds,
    Obj,
    Gltf,
}

impl Format {
    pub fn from_file_name(name: &str) -> Option<Format> {
        let ext = name.rsplit('.').next()?.to_ascii_lowercase();
        match ext.as_str() {
            "3ds" | "prj" => Some(Format::Tds),
            "obj" => Some(Format::Obj),
            "glb" | "gltf" => Some(Format::Gltf),
            _ => None,
        }
    }
}

/// Files a model refers to (an OBJ's .mtl, a .gltf's .bin), looked up by the name the model uses.
pub type Companion<'a> = &'a dyn Fn(&str) -> Option<Vec<u8>>;

/// Reads a model from bytes; `companion` supplies referenced files (return `None` when absent).
pub fn import(format: Format, bytes: &[u8], companion: Companion) -> Result<Model> {
    let (objects, mut notes) = match format {
        Format::Tds => {
            let f = tds::read(bytes)?;
            let mut notes: Vec<String> = f.skipped.iter().map(|s| format!("skipped {s}")).collect();
            if let Some(s) = f.master_scale {
                if s != 1.0 {
                    notes.push(format!("MASTER_SCALE is {s}; coordinates kept as stored"));
                }
            }
            (f.objects, notes)
        }
        Format::Obj => (obj::read(bytes, companion)?, Vec::new()),
        Format::Gltf => gltf::read(bytes, companion)?,
    };
    let fmt = match format {
        Format::Tds => "3DS",
        Format::Obj => "OBJ",
        Format::Gltf => "glTF",
    };
    let model = tidy(fmt, objects, &mut notes)?;
    Ok(Model { parts: model, notes })
}

/// Checks, welds, cleans and splits raw objects into parts.
pub fn tidy(fmt: &'static str, objects: Vec<RawObject>, notes: &mut Vec<String>) -> Result<Vec<Part>> {
    let mut parts = Vec::new();
    for o in objects {
        if let Some(i) = o.positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::format(
                fmt,
                format!("vertex {i} has a coordinate that is not a finite number ({:?})", o.positions[i]),
            )
            .in_part(&o.name));
        }
        let (positions, triangles, dropped) = weld(&o.positions, &o.triangles);
        if dropped > 0 {
            notes.push(format!("\"{}\": dropped {dropped} degenerate faces", o.name));
        }
        if triangles.is_empty() {
            notes.push(format!("\"{}\" has no faces; skipped", o.name));
            continue;
        }
        let pieces = split_components(&positions, &triangles);
        let many = pieces.len() > 1;
        for (k, (pos, tris)) in pieces.into_iter().enumerate() {
            let name = if many { format!("{}.{}", o.name, k + 1) } else { o.name.clone() };
            parts.push(Part {
                name,
                object: o.name.clone(),
                positions: pos,
                triangles: tris,
                color: o.color,
                parent_hint: o.parent_hint.clone(),
                anchor_hint: o.anchor_hint.clone(),
            });
        }
    }
    if parts.is_empty() {
        return Err(Error::format(fmt, "the model holds no triangles"));
    }
    make_names_unique(&mut parts);
    Ok(parts)
}

fn make_names_unique(parts: &mut [Part]) {
    let mut seen: HashMap<String, usize> = HashMap::new();
    for p in parts.iter_mut() {
        let n = seen.entry(p.name.clone()).or_insert(0);
        *n += 1;
        if *n > 1 {
            p.name = format!("{}~{}", p.name, n);
        }
    }
}

/// Merges vertices with bit-identical positions (3DS splits them at UV seams) and drops faces that
/// collapse. Returns compacted positions, triangles and the number of faces dropped.
pub fn weld(positions: &[Vec3], triangles: &[[u32; 3]]) -> (Vec<Vec3>, Vec<[u32; 3]>, usize) {
    let key = |p: Vec3| (p + Vec3::ZERO).to_array().map(|v| if v == 0.0 { 0u32 } else { v.to_bits() });
    let mut map: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let mut remap = Vec::with_capacity(positions.len());
    let mut out = Vec::new();
    for &p in positions {
        let next = out.len() as u32;
        let id = *map.entry(key(p)).or_insert(next);
        if id == next {
            out.push(p);
        }
        remap.push(id);
    }
    let mut tris = Vec::with_capacity(triangles.len());
    let mut dropped = 0;
    for t in triangles {
        let [a, b, c] = t.map(|i| remap[i as usize]);
        if a == b || b == c || a == c {
            dropped += 1;
        } else {
            tris.push([a, b, c]);
        }
    }
    (out, tris, dropped)
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

/// Splits a mesh into its edge-or-vertex-connected pieces, each with compacted vertex indices,
/// in the order of their first triangle.
pub fn split_components(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<(Vec<Vec3>, Vec<[u32; 3]>)> {
    let mut parent: Vec<u32> = (0..positions.len() as u32).collect();
    for t in triangles {
        let a = find(&mut parent, t[0]);
        for &v in &t[1..] {
            let b = find(&mut parent, v);
            if a != b {
                parent[b as usize] = a;
            }
        }
    }
    let mut piece_of_root: HashMap<u32, usize> = HashMap::new();
    let mut pieces: Vec<(Vec<Vec3>, Vec<[u32; 3]>)> = Vec::new();
    let mut local: Vec<u32> = vec![u32::MAX; positions.len()];
    for t in triangles {
        let r = find(&mut parent, t[0]);
        let k = *piece_of_root.entry(r).or_insert_with(|| {
            pieces.push((Vec::new(), Vec::new()));
            pieces.len() - 1
        });
        let piece = &mut pieces[k];
        let tri = t.map(|v| {
            if local[v as usize] == u32::MAX {
                local[v as usize] = piece.0.len() as u32;
                piece.0.push(positions[v as usize]);
            }
            local[v as usize]
        });
        piece.1.push(tri);
    }
    pieces
}
