//! Wavefront OBJ reader: `v`, `f` (polygons fanned into triangles, `v/vt/vn` and negative indices),
//! `o` and `g` start parts, `usemtl` + the .mtl's `Kd` give colours. Errors name the line and byte.

use super::{Companion, RawObject};
use crate::error::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;

const FMT: &str = "OBJ";

/// An OBJ file's objects (`o`/`g`), each with the vertices its faces use and its main
/// material's colour (from the `mtllib` companions).
pub fn read(bytes: &[u8], companion: Companion) -> Result<Vec<RawObject>> {
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        return Err(Error::format(FMT, "not an OBJ text file: it holds a NUL byte").at(at as u64));
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => std::borrow::Cow::Borrowed(t),
        // Old exporters write Latin-1 names; read them byte for byte.
        Err(_) => std::borrow::Cow::Owned(bytes.iter().map(|&b| b as char).collect::<String>()),
    };
    let mut r = Reader::default();
    let mut offset = 0usize;
    for (lineno, raw) in text.split_inclusive('\n').enumerate() {
        let at = offset;
        offset += raw.len();
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(tag) = words.next() else { continue };
        let here = |msg: String| Error::format(FMT, format!("line {}: {msg}", lineno + 1)).at(at as u64);
        match tag {
            "v" => r.vertex(words).map_err(here)?,
            "o" | "g" => {
                let name = words.collect::<Vec<_>>().join(" ");
                r.current = Some(r.open(if name.is_empty() { "default" } else { &name }));
            }
            "usemtl" => r.material = words.next().map(str::to_string),
            "mtllib" => {
                for lib in words {
                    if let Some(mtl) = companion(lib) {
                        read_mtl(&String::from_utf8_lossy(&mtl), &mut r.colors);
                    }
                }
            }
            "f" => r.face(words).map_err(here)?,
            _ => {}
        }
    }
    Ok(r.finish())
}

/// What has been read so far: every vertex (OBJ indices are global), the objects and their
/// faces, the material in use and the materials' colours.
#[derive(Default)]
struct Reader {
    positions: Vec<Vec3>,
    objects: Vec<RawObject>,
    index_of: HashMap<String, usize>,
    faces: Vec<Vec<[u32; 3]>>,
    /// Per object: how many triangles each material covers.
    face_material: Vec<HashMap<String, usize>>,
    current: Option<usize>,
    material: Option<String>,
    colors: HashMap<String, [f32; 3]>,
}

impl Reader {
    fn vertex<'a>(&mut self, mut words: impl Iterator<Item = &'a str>) -> std::result::Result<(), String> {
        let mut c = [0f32; 3];
        for slot in &mut c {
            let w = words.next().ok_or_else(|| "a vertex needs three coordinates".to_string())?;
            *slot = w.parse::<f32>().map_err(|_| format!("\"{w}\" is not a number"))?;
        }
        self.positions.push(Vec3::from_array(c));
        Ok(())
    }

    /// A polygon, fanned into triangles of the current object (a face before any `o` opens
    /// "default").
    fn face<'a>(&mut self, words: impl Iterator<Item = &'a str>) -> std::result::Result<(), String> {
        let k = match self.current {
            Some(k) => k,
            None => {
                let k = self.open("default");
                self.current = Some(k);
                k
            }
        };
        let mut poly: Vec<u32> = Vec::new();
        for w in words {
            let first = w.split('/').next().unwrap_or("");
            let i: i64 = first.parse().map_err(|_| format!("\"{w}\" is not a vertex reference"))?;
            let n = self.positions.len() as i64;
            let idx = if i > 0 { i - 1 } else { n + i };
            if i == 0 || idx < 0 || idx >= n {
                return Err(format!("face refers to vertex {i} but only {n} vertices are defined so far"));
            }
            poly.push(idx as u32);
        }
        if poly.len() < 3 {
            return Err(format!("a face needs 3 vertices, this one has {}", poly.len()));
        }
        for j in 1..poly.len() - 1 {
            self.faces[k].push([poly[0], poly[j], poly[j + 1]]);
        }
        if let Some(m) = &self.material {
            *self.face_material[k].entry(m.clone()).or_insert(0) += poly.len() - 2;
        }
        Ok(())
    }

    /// The object of that name, opened the first time it is named.
    fn open(&mut self, name: &str) -> usize {
        *self.index_of.entry(name.to_string()).or_insert_with(|| {
            self.objects.push(RawObject { name: name.to_string(), ..Default::default() });
            self.faces.push(Vec::new());
            self.face_material.push(HashMap::new());
            self.objects.len() - 1
        })
    }

    /// Each object keeps only the vertices its faces use, and its main material's colour.
    fn finish(mut self) -> Vec<RawObject> {
        for (k, o) in self.objects.iter_mut().enumerate() {
            let mut local: HashMap<u32, u32> = HashMap::new();
            for t in &self.faces[k] {
                let tri = t.map(|v| {
                    let next = local.len() as u32;
                    *local.entry(v).or_insert_with(|| {
                        o.positions.push(self.positions[v as usize]);
                        next
                    })
                });
                o.triangles.push(tri);
            }
            o.material = self.face_material[k].iter().max_by_key(|(_, n)| **n).map(|(m, _)| m.clone());
            o.color = o.material.as_ref().and_then(|m| self.colors.get(m).copied());
        }
        self.objects.retain(|o| !o.triangles.is_empty());
        self.objects
    }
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
