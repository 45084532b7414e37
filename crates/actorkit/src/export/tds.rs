//! 3D Studio writer: a minimal .3ds (Y up → Z up), as the bundled default actor is made.

use crate::error::{Error, Result};
use crate::import::tds::{
    COLOR_24, EDITOR, FACES, FACE_MATERIAL, LOCAL_AXES, MAIN, MASTER_SCALE, MATERIAL, MAT_DIFFUSE, MAT_NAME, OBJECT,
    POINTS, TRIMESH,
};
use crate::import::RawObject;

/// Writes objects as a minimal 3DS file (Y up → Z up): used for the generated default actor.
/// Each object gets its own material so viewers show the chunks apart.
pub fn write(objects: &[RawObject]) -> Result<Vec<u8>> {
    fn chunk(id: u16, body: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(body.len() + 6);
        out.extend_from_slice(&id.to_le_bytes());
        out.extend_from_slice(&((body.len() + 6) as u32).to_le_bytes());
        out.extend_from_slice(body);
        out
    }
    fn cstr(s: &str) -> Vec<u8> {
        let mut v = s.as_bytes().to_vec();
        v.push(0);
        v
    }
    let mut editor = Vec::new();
    editor.extend(chunk(0x3D3E, &3u32.to_le_bytes()));
    for o in objects {
        if o.positions.len() > u16::MAX as usize || o.triangles.len() > u16::MAX as usize {
            return Err(Error::Input(format!(
                "object \"{}\" is too large for 3DS (65535 vertices/faces at most)",
                o.name
            )));
        }
        if let Some(c) = o.color {
            let mut col = Vec::new();
            col.extend(chunk(COLOR_24, &c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)));
            let mut mat = chunk(MAT_NAME, &cstr(&format!("{}-mat", o.name)));
            mat.extend(chunk(MAT_DIFFUSE, &col));
            editor.extend(chunk(MATERIAL, &mat));
        }
    }
    editor.extend(chunk(MASTER_SCALE, &1.0f32.to_le_bytes()));
    for o in objects {
        let mut pts = (o.positions.len() as u16).to_le_bytes().to_vec();
        for p in &o.positions {
            for v in [p.x, -p.z, p.y] {
                pts.extend_from_slice(&v.to_le_bytes());
            }
        }
        let mut faces = (o.triangles.len() as u16).to_le_bytes().to_vec();
        for t in &o.triangles {
            for &i in t {
                faces.extend_from_slice(&(i as u16).to_le_bytes());
            }
            faces.extend_from_slice(&7u16.to_le_bytes()); // all three edges visible
        }
        if o.color.is_some() {
            let mut group = cstr(&format!("{}-mat", o.name));
            group.extend_from_slice(&(o.triangles.len() as u16).to_le_bytes());
            for i in 0..o.triangles.len() {
                group.extend_from_slice(&(i as u16).to_le_bytes());
            }
            faces.extend(chunk(FACE_MATERIAL, &group));
        }
        let mut axes = Vec::new();
        for v in [1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0] {
            axes.extend_from_slice(&v.to_le_bytes());
        }
        let mut mesh = chunk(POINTS, &pts);
        mesh.extend(chunk(LOCAL_AXES, &axes));
        mesh.extend(chunk(FACES, &faces));
        let mut obj = cstr(&o.name);
        obj.extend(chunk(TRIMESH, &mesh));
        editor.extend(chunk(OBJECT, &obj));
    }
    let mut main = chunk(0x0002, &3u32.to_le_bytes());
    main.extend(chunk(EDITOR, &editor));
    Ok(chunk(MAIN, &main))
}
