//! 3D Studio (.3ds, .prj) reader: a lenient, bounded chunk walker.
//!
//! Every chunk is `u16 id, u32 length (header included)`. Unknown chunks are skipped by length;
//! a length under 6 or past the parent's end is an error, and every count read from the file is
//! checked against the bytes its chunk holds before anything is allocated.
//! Only meshes are kept: lights (0x4600) and cameras (0x4700) are skipped. Vertices in a 3DS file
//! are stored in world space, Z up; they are turned to Y up here.

use super::RawObject;
use crate::error::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;

const FMT: &str = "3DS";

pub(crate) const MAIN: u16 = 0x4D4D;
pub(crate) const PROJECT: u16 = 0xC23D;
pub(crate) const EDITOR: u16 = 0x3D3D;
pub(crate) const MASTER_SCALE: u16 = 0x0100;
pub(crate) const OBJECT: u16 = 0x4000;
pub(crate) const TRIMESH: u16 = 0x4100;
pub(crate) const POINTS: u16 = 0x4110;
pub(crate) const FACES: u16 = 0x4120;
pub(crate) const FACE_MATERIAL: u16 = 0x4130;
pub(crate) const UVS: u16 = 0x4140;
pub(crate) const LOCAL_AXES: u16 = 0x4160;
pub(crate) const LIGHT: u16 = 0x4600;
pub(crate) const CAMERA: u16 = 0x4700;
pub(crate) const MATERIAL: u16 = 0xAFFF;
pub(crate) const MAT_NAME: u16 = 0xA000;
pub(crate) const MAT_DIFFUSE: u16 = 0xA020;
pub(crate) const COLOR_F: u16 = 0x0010;
pub(crate) const COLOR_24: u16 = 0x0011;
pub(crate) const COLOR_LIN_24: u16 = 0x0012;
pub(crate) const COLOR_LIN_F: u16 = 0x0013;
pub(crate) const KEYFRAMER: u16 = 0xB000;
pub(crate) const NODE_FIRST: u16 = 0xB001;
pub(crate) const NODE_LAST: u16 = 0xB007;
pub(crate) const NODE_HEADER: u16 = 0xB010;
pub(crate) const NODE_INSTANCE: u16 = 0xB011;
pub(crate) const NODE_ID: u16 = 0xB030;

/// What the 3DS file holds, before tidying.
#[derive(Debug, Default)]
pub struct TdsFile {
    pub objects: Vec<RawObject>,
    pub master_scale: Option<f32>,
    pub skipped: Vec<String>,
}

#[derive(Clone, Copy)]
struct Chunk {
    id: u16,
    start: usize,
    data: usize,
    end: usize,
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn u16(&self, at: usize, end: usize, what: &str) -> Result<u16> {
        let b = self.slice(at, 2, end, what)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }
    fn u32(&self, at: usize, end: usize, what: &str) -> Result<u32> {
        let b = self.slice(at, 4, end, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f32(&self, at: usize, end: usize, what: &str) -> Result<f32> {
        Ok(f32::from_bits(self.u32(at, end, what)?))
    }
    fn slice(&self, at: usize, len: usize, end: usize, what: &str) -> Result<&'a [u8]> {
        if at.checked_add(len).is_none_or(|e| e > end) {
            return Err(Error::format(FMT, format!("{what} is cut off")).at(at as u64));
        }
        Ok(&self.bytes[at..at + len])
    }
    /// A NUL-terminated name that must end inside the chunk.
    fn cstr(&self, at: usize, end: usize, what: &str) -> Result<(String, usize)> {
        let tail = &self.bytes[at.min(end)..end];
        match tail.iter().position(|&b| b == 0) {
            Some(n) => Ok((tail[..n].iter().map(|&b| b as char).collect(), at + n + 1)),
            None => Err(Error::format(FMT, format!("{what} has no terminating NUL inside its chunk")).at(at as u64)),
        }
    }
    fn header(&self, at: usize, parent_end: usize) -> Result<Chunk> {
        let id = self.u16(at, parent_end, "a chunk header")?;
        let len = self.u32(at + 2, parent_end, "a chunk header")? as usize;
        if len < 6 {
            return Err(
                Error::format(FMT, format!("chunk 0x{id:04X} has length {len}, under the 6-byte header")).at(at as u64)
            );
        }
        let end = at.checked_add(len).unwrap_or(usize::MAX);
        if end > parent_end {
            let whose = if parent_end == self.bytes.len() { "the file ends" } else { "its parent chunk ends" };
            return Err(Error::format(
                FMT,
                format!("chunk 0x{id:04X} claims {len} bytes, past where {whose} (byte {parent_end})"),
            )
            .at(at as u64));
        }
        Ok(Chunk { id, start: at, data: at + 6, end })
    }
    /// The u16 element count that starts chunk `c`, checked against the bytes the chunk holds
    /// (`size` bytes per element) before anything is allocated for it.
    fn count(&self, c: Chunk, size: usize, what: &str) -> Result<usize> {
        let n = self.u16(c.data, c.end, &format!("the {what} count"))? as usize;
        let need = 2 + n * size;
        if c.data + need > c.end {
            let msg = format!("{what} count {n} needs {need} bytes but chunk 0x{:04X} holds {}", c.id, c.end - c.data);
            return Err(Error::format(FMT, msg).at(c.start as u64));
        }
        Ok(n)
    }
    /// The sub-chunks laid between `from` and `end`.
    fn children(&self, from: usize, end: usize) -> Result<Vec<Chunk>> {
        let mut out = Vec::new();
        let mut at = from;
        while at < end {
            if end - at < 6 {
                return Err(Error::format(FMT, format!("{} stray bytes where a chunk header should be", end - at))
                    .at(at as u64));
            }
            let c = self.header(at, end)?;
            out.push(c);
            at = c.end;
        }
        Ok(out)
    }
}

/// Reads a 3DS / 3D Studio project file into raw objects (Y up).
pub fn read(bytes: &[u8]) -> Result<TdsFile> {
    let r = Reader { bytes };
    if bytes.len() < 6 {
        return Err(Error::format(FMT, format!("the file is {} bytes long, too short for a 3DS header", bytes.len())));
    }
    let id = r.u16(0, bytes.len(), "the header")?;
    if id != MAIN && id != PROJECT {
        return Err(Error::format(
            FMT,
            format!(
                "not a 3DS file: it starts with chunk id 0x{id:04X}, not 0x4D4D (3DS) or 0xC23D (3D Studio project)"
            ),
        )
        .at(0));
    }
    let root = r.header(0, bytes.len())?;
    let mut file = TdsFile::default();
    let mut materials: HashMap<String, [f32; 3]> = HashMap::new();
    let mut nodes: Vec<Node> = Vec::new();
    for c in r.children(root.data, root.end)? {
        match c.id {
            EDITOR => read_editor(&r, c, &mut file, &mut materials)?,
            KEYFRAMER => read_keyframer(&r, c, &mut nodes)?,
            _ => {}
        }
    }
    for o in &mut file.objects {
        if let Some(m) = &o.material {
            o.color = materials.get(m).copied();
        }
    }
    apply_hierarchy(&mut file.objects, &nodes);
    Ok(file)
}

fn read_editor(r: &Reader, ed: Chunk, file: &mut TdsFile, materials: &mut HashMap<String, [f32; 3]>) -> Result<()> {
    for c in r.children(ed.data, ed.end)? {
        match c.id {
            MASTER_SCALE => file.master_scale = Some(r.f32(c.data, c.end, "MASTER_SCALE")?),
            MATERIAL => {
                if let Some((name, color)) = read_material(r, c)? {
                    materials.insert(name, color);
                }
            }
            OBJECT => {
                let (name, after) = r.cstr(c.data, c.end, "an object name")?;
                let name_trim = name.trim().to_string();
                let mut mesh = None;
                let mut kind = None;
                for s in r.children(after, c.end).map_err(|e| e.in_part(&name_trim))? {
                    match s.id {
                        TRIMESH => mesh = Some(read_trimesh(r, s, &name_trim).map_err(|e| e.in_part(&name_trim))?),
                        LIGHT => kind = Some("light"),
                        CAMERA => kind = Some("camera"),
                        _ => {}
                    }
                }
                match (mesh, kind) {
                    (Some(mut m), None) => {
                        m.name = name_trim;
                        file.objects.push(m);
                    }
                    (_, Some(k)) => file.skipped.push(format!("{k} \"{name_trim}\"")),
                    (None, None) => file.skipped.push(format!("empty object \"{name_trim}\"")),
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn read_material(r: &Reader, m: Chunk) -> Result<Option<(String, [f32; 3])>> {
    let mut name = None;
    let mut color = None;
    for c in r.children(m.data, m.end)? {
        match c.id {
            MAT_NAME => name = Some(r.cstr(c.data, c.end, "a material name")?.0),
            MAT_DIFFUSE => {
                for k in r.children(c.data, c.end)? {
                    let rgb = match k.id {
                        COLOR_F | COLOR_LIN_F => [
                            r.f32(k.data, k.end, "a colour")?,
                            r.f32(k.data + 4, k.end, "a colour")?,
                            r.f32(k.data + 8, k.end, "a colour")?,
                        ],
                        COLOR_24 | COLOR_LIN_24 => {
                            let b = r.slice(k.data, 3, k.end, "a colour")?;
                            [b[0] as f32 / 255.0, b[1] as f32 / 255.0, b[2] as f32 / 255.0]
                        }
                        _ => continue,
                    };
                    if rgb.iter().all(|v| v.is_finite()) {
                        color = Some(rgb.map(|v| v.clamp(0.0, 1.0)));
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    Ok(name.zip(color))
}

fn read_trimesh(r: &Reader, mesh: Chunk, name: &str) -> Result<RawObject> {
    let mut obj = RawObject { name: name.to_string(), ..Default::default() };
    let mut face_materials: Vec<(String, usize)> = Vec::new();
    for c in r.children(mesh.data, mesh.end)? {
        match c.id {
            POINTS => {
                let n = r.count(c, 12, "vertex")?;
                obj.positions.reserve(n);
                for i in 0..n {
                    let at = c.data + 2 + i * 12;
                    let x = r.f32(at, c.end, "a vertex")?;
                    let y = r.f32(at + 4, c.end, "a vertex")?;
                    let z = r.f32(at + 8, c.end, "a vertex")?;
                    // Z up → Y up, keeping the frame right-handed: (x, y, z) → (x, z, −y).
                    obj.positions.push(Vec3::new(x, z, -y));
                }
            }
            FACES => {
                let n = r.count(c, 8, "face")?;
                let need = 2 + n * 8;
                obj.triangles.reserve(n);
                for i in 0..n {
                    let at = c.data + 2 + i * 8;
                    let a = r.u16(at, c.end, "a face")? as u32;
                    let b = r.u16(at + 2, c.end, "a face")? as u32;
                    let cc = r.u16(at + 4, c.end, "a face")? as u32;
                    obj.triangles.push([a, b, cc]);
                }
                for s in r.children(c.data + need, c.end)? {
                    if s.id == FACE_MATERIAL {
                        let (mat, after) = r.cstr(s.data, s.end, "a face material name")?;
                        let count = r.u16(after, s.end, "a face material count")? as usize;
                        face_materials.push((mat, count));
                    }
                }
            }
            UVS => {
                r.count(c, 8, "UV")?;
            }
            LOCAL_AXES => {
                if c.end - c.data < 48 {
                    return Err(
                        Error::format(FMT, "local axes chunk 0x4160 is shorter than 48 bytes").at(c.start as u64)
                    );
                }
            }
            _ => {}
        }
    }
    // The material covering most faces gives the part its colour.
    obj.material = face_materials.into_iter().max_by_key(|(_, n)| *n).map(|(m, _)| m);
    let nv = obj.positions.len();
    if let Some((i, t)) = obj.triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&v| v as usize >= nv)) {
        let bad = t.iter().find(|&&v| v as usize >= nv).copied().unwrap_or(0);
        return Err(Error::format(FMT, format!("face {i} uses vertex {bad} but the object has {nv} vertices"))
            .at(mesh.start as u64));
    }
    Ok(obj)
}

/// One keyframer node: its id (0xB030, or its order), name and parent id.
struct Node {
    id: u16,
    name: String,
    parent: u16,
}

fn read_keyframer(r: &Reader, kf: Chunk, nodes: &mut Vec<Node>) -> Result<()> {
    for c in r.children(kf.data, kf.end)? {
        if !(NODE_FIRST..=NODE_LAST).contains(&c.id) {
            continue;
        }
        let mut node = Node { id: nodes.len() as u16, name: String::new(), parent: 0xFFFF };
        let mut instance = None;
        for s in r.children(c.data, c.end)? {
            match s.id {
                NODE_ID => node.id = r.u16(s.data, s.end, "a node id")?,
                NODE_HEADER => {
                    let (name, after) = r.cstr(s.data, s.end, "a node name")?;
                    node.name = name.trim().to_string();
                    node.parent = r.u16(after + 4, s.end, "a node's parent id")?;
                }
                NODE_INSTANCE => instance = Some(r.cstr(s.data, s.end, "a node instance name")?.0),
                _ => {}
            }
        }
        if node.name == "$$$DUMMY" {
            node.name = instance.unwrap_or_default().trim().to_string();
        }
        nodes.push(node);
    }
    Ok(())
}

/// Sets each object's parent hint to the nearest keyframer ancestor that is itself a mesh object.
fn apply_hierarchy(objects: &mut [RawObject], nodes: &[Node]) {
    let by_id: HashMap<u16, usize> = nodes.iter().enumerate().map(|(i, n)| (n.id, i)).collect();
    let is_mesh = |name: &str| objects.iter().any(|o| o.name == name);
    let mut hints: HashMap<String, String> = HashMap::new();
    for n in nodes {
        if !is_mesh(&n.name) {
            continue;
        }
        let mut cur = n.parent;
        let mut steps = 0;
        while let Some(&pi) = by_id.get(&cur) {
            steps += 1;
            if steps > nodes.len() {
                break; // a cycle in the file's parent ids
            }
            let p = &nodes[pi];
            if is_mesh(&p.name) && p.name != n.name {
                hints.insert(n.name.clone(), p.name.clone());
                break;
            }
            cur = p.parent;
        }
    }
    for o in objects {
        o.parent_hint = hints.get(&o.name).cloned();
    }
}
