//! Wavefront OBJ reader: `v`, `f` (polygons fanned into triangles, `v/vt/vn` and negative indices),
//! `o` and `g` start parts, `usemtl` + the .mtl's `Kd` give colours. Errors name the line and byte.

use super::{Companion, RawObject};
use crate::error::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;

const FMT: &str = "OBJ";

pub fn read(bytes: &[u8], companion: Companion) -> Result<Vec<RawObject>> {
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        return Err(Error::format(FMT, "not an OBJ text file: it holds a NUL byte").at(at as u64));
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => std::borrow::Cow::Borrowed(t),
        // Old exporters write Latin-1 names; read them byte for byte.
        Err(_) => std::borrow::Cow::Owned(bytes.iter().map(|&b| b as char).collect::<String>()),
    };
    let mut positions: Vec<Vec3> = Vec::new();
    let mut objects: Vec<RawObject> = Vec::new();
    let mut index_of: HashMap<String, usize> = HashMap::new();
    let mut faces: Vec<Vec<[u32; 3]>> = Vec::new();
    let mut current: Option<usize> = None;
    let mut material: Option<String> = None;
    let mut colors: HashMap<String, [f32; 3]> = HashMap::new();
    let mut face_material: Vec<HashMap<String, usize>> = Vec::new();
    let mut offset = 0usize;
    for (lineno, raw) in text.split_inclusive('\n').enumerate() {
        let at = offset;
        offset += raw.len();
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(tag) = words.next() else { continue };
        let here = |msg: String| Error::format(FMT, format!("line {}: {msg}", lineno + 1)).at(at as u64);
        match tag {
            "v" => {
                let mut c = [0f32; 3];
                for slot in &mut c {
                    let w = words.next().ok_or_else(|| here("a vertex needs three coordinates".into()))?;
                    *slot = w.parse::<f32>().map_err(|_| here(format!("\"{w}\" is not a number")))?;
                }
                positions.push(Vec3::from_array(c));
            }
            "o" | "g" => {
                let name = words.collect::<Vec<_>>().join(" ");
                let name = if name.is_empty() { "default".to_string() } else { name };
                current = Some(open(&name, &mut objects, &mut faces, &mut face_material, &mut index_of));
            }
            "usemtl" => material = words.next().map(str::to_string),
            "mtllib" => {
                for lib in words {
                    if let Some(mtl) = companion(lib) {
                        read_mtl(&String::from_utf8_lossy(&mtl), &mut colors);
                    }
                }
            }
            "f" => {
                let k = match current {
                    Some(k) => k,
                    None => {
                        let k = open("default", &mut objects, &mut faces, &mut face_material, &mut index_of);
                        current = Some(k);
                        k
                    }
                };
                let mut poly: Vec<u32> = Vec::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| here(format!("\"{w}\" is not a vertex reference")))?;
                    let n = positions.len() as i64;
                    let idx = if i > 0 { i - 1 } else { n + i };
                    if i == 0 || idx < 0 || idx >= n {
                        return Err(here(format!(
                            "face refers to vertex {i} but only {n} vertices are defined so far"
                        )));
                    }
                    poly.push(idx as u32);
                }
                if poly.len() < 3 {
                    return Err(here(format!("a face needs 3 vertices, this one has {}", poly.len())));
                }
                for j in 1..poly.len() - 1 {
                    faces[k].push([poly[0], poly[j], poly[j + 1]]);
                }
                if let Some(m) = &material {
                    *face_material[k].entry(m.clone()).or_insert(0) += poly.len() - 2;
                }
            }
            _ => {}
        }
    }
    // Each part keeps only the vertices its faces use (OBJ indices are global).
    for (k, o) in objects.iter_mut().enumerate() {
        let mut local: HashMap<u32, u32> = HashMap::new();
        for t in &faces[k] {
            let tri = t.map(|v| {
                let next = local.len() as u32;
                *local.entry(v).or_insert_with(|| {
                    o.positions.push(positions[v as usize]);
                    next
                })
            });
            o.triangles.push(tri);
        }
        o.material = face_material[k].iter().max_by_key(|(_, n)| **n).map(|(m, _)| m.clone());
        o.color = o.material.as_ref().and_then(|m| colors.get(m).copied());
    }
    objects.retain(|o| !o.triangles.is_empty());
    Ok(objects)
}

fn open(
    name: &str,
    objects: &mut Vec<RawObject>,
    faces: &mut Vec<Vec<[u32; 3]>>,
    face_material: &mut Vec<HashMap<String, usize>>,
    index_of: &mut HashMap<String, usize>,
) -> usize {
    *index_of.entry(name.to_string()).or_insert_with(|| {
        objects.push(RawObject { name: name.to_string(), ..Default::default() });
        faces.push(Vec::new());
        face_material.push(HashMap::new());
        objects.len() - 1
    })
}

fn read_mtl(text: &str, colors: &mut HashMap<String, [f32; 3]>) {
    let mut current = None;
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("newmtl") => current = w.next().map(str::to_string),
            Some("Kd") => {
                let c: Vec<f32> = w.filter_map(|x| x.parse().ok()).collect();
                if let (Some(m), [r, g, b, ..]) = (&current, c.as_slice()) {
                    if [r, g, b].iter().all(|v| v.is_finite()) {
                        colors.insert(m.clone(), [*r, *g, *b].map(|v| v.clamp(0.0, 1.0)));
                    }
                }
            }
            _ => {}
        }
    }
}
