//! Importers on files we make here: glTF as JSON with an external buffer and with a data URI,
//! OBJ with a material library, and the tidy step's weld and split.

use actorkit::import::{import, tidy, Format, RawObject};
use glam::Vec3;

/// Splits a GLB into its JSON and binary chunks.
fn glb_parts(glb: &[u8]) -> (serde_json::Value, Vec<u8>) {
    let jlen = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let json: serde_json::Value = serde_json::from_slice(&glb[20..20 + jlen]).unwrap();
    let bin = glb[20 + jlen + 8..].to_vec();
    (json, bin)
}

fn mannequin_glb() -> Vec<u8> {
    let model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    actorkit::export::gltf::write_glb(&rig)
}

#[test]
fn gltf_json_with_an_external_buffer_reads_like_the_glb() {
    let glb = mannequin_glb();
    let from_glb = import(Format::Gltf, &glb, &|_| None).unwrap();
    let (mut json, bin) = glb_parts(&glb);
    json["buffers"][0]["uri"] = "mannequin.bin".into();
    let text = serde_json::to_vec(&json).unwrap();
    let from_json = import(Format::Gltf, &text, &|name| (name == "mannequin.bin").then(|| bin.clone())).unwrap();
    assert_eq!(from_glb.parts.len(), 16);
    assert_eq!(from_json.parts, from_glb.parts);
    // Without the buffer file: a clear error, not a panic.
    let e = import(Format::Gltf, &text, &|_| None).unwrap_err().to_string();
    assert!(e.contains("\"mannequin.bin\", which could not be read"), "{e}");
}

#[test]
fn gltf_with_a_data_uri() {
    let glb = mannequin_glb();
    let (mut json, bin) = glb_parts(&glb);
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut b64 = String::new();
    for c in bin.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            b64.push(if k <= c.len() { A[(n >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
        }
    }
    json["buffers"][0]["uri"] = format!("data:application/octet-stream;base64,{b64}").into();
    let m = import(Format::Gltf, &serde_json::to_vec(&json).unwrap(), &|_| None).unwrap();
    assert_eq!(m.parts.len(), 16);
    let r = actorkit::rig::rig(&m, &Default::default()).unwrap();
    assert_eq!(r.skeleton.joints.len(), 16);
}

#[test]
fn obj_groups_faces_and_materials() {
    let obj = b"mtllib box.mtl\no first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl red\nf 1 2 3 4\ng second part\nv 5 0 0\nv 6 0 0\nv 6 1 0\nf -3 -2 -1\n";
    let mtl = b"newmtl red\nKd 1 0 0\n";
    let m = import(Format::Obj, obj, &|n| (n == "box.mtl").then(|| mtl.to_vec())).unwrap();
    assert_eq!(m.parts.len(), 2);
    assert_eq!(m.parts[0].name, "first");
    assert_eq!(m.parts[0].triangles.len(), 2, "a quad is fanned into two triangles");
    assert_eq!(m.parts[0].color, Some([1.0, 0.0, 0.0]));
    assert_eq!(m.parts[1].name, "second part");
    assert_eq!(
        m.parts[1].positions,
        vec![Vec3::new(5.0, 0.0, 0.0), Vec3::new(6.0, 0.0, 0.0), Vec3::new(6.0, 1.0, 0.0)]
    );
}

#[test]
fn tidy_welds_seams_and_splits_pieces() {
    // Two separate triangles in one object, the first with a duplicated (seam) vertex.
    let o = RawObject {
        name: "feet".into(),
        positions: vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::X,
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(6.0, 0.0, 0.0),
            Vec3::new(5.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [1, 3, 2], [4, 5, 6]],
        ..Default::default()
    };
    let mut notes = Vec::new();
    let parts = tidy("test", vec![o], &mut notes).unwrap();
    assert_eq!(parts.len(), 2);
    assert_eq!((parts[0].name.as_str(), parts[1].name.as_str()), ("feet.1", "feet.2"));
    assert_eq!(parts[0].object, "feet");
    assert_eq!(parts[0].positions.len(), 3, "the seam vertex is welded");
    assert_eq!(parts[0].triangles.len(), 1, "the face that collapsed is dropped");
    assert!(notes.iter().any(|n| n.contains("dropped 1 degenerate")), "{notes:?}");
}

#[test]
fn the_3ds_keyframer_gives_parent_hints() {
    let Some(bytes) = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/assets/3ds/knight.3ds")).ok()
    else {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("knight.3ds missing under CI");
        }
        eprintln!("SKIP: knight.3ds missing");
        return;
    };
    let m = import(Format::Tds, &bytes, &|_| None).unwrap();
    let hint = |n: &str| m.parts.iter().find(|p| p.name == n).unwrap().parent_hint.clone();
    assert_eq!(hint("lower arm").as_deref(), Some("upper arm"), "names keep no trailing spaces");
    assert_eq!(hint("Mohawk").as_deref(), Some("glasses01"));
    assert_eq!(hint("upper leg"), None);
    assert!(m.notes.iter().any(|n| n.contains("light \"Light01\"")), "{:?}", m.notes);
}

#[test]
fn a_gltf_that_requires_an_unreadable_extension_gets_one_line_naming_it() {
    let glb = mannequin_glb();
    let (mut json, bin) = glb_parts(&glb);
    json["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    json["extensionsUsed"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    // The Draco way: accessors without buffer views.
    for a in json["accessors"].as_array_mut().unwrap() {
        a.as_object_mut().unwrap().remove("bufferView");
    }
    json["buffers"][0]["uri"] = "mannequin.bin".into();
    let text = serde_json::to_vec(&json).unwrap();
    let e = import(Format::Gltf, &text, &|_| Some(bin.clone())).unwrap_err().to_string();
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("requires extension KHR_draco_mesh_compression, which actorkit cannot read"), "{e}");
}

#[test]
fn a_glb_whose_header_length_is_shorter_than_the_header_is_refused_not_a_panic() {
    // Found by fuzzing: the glTF reader subtracted the header size from a length of 3.
    let mut glb = mannequin_glb();
    glb[8..12].copy_from_slice(&3u32.to_le_bytes());
    let e = import(Format::Gltf, &glb, &|_| None).unwrap_err().to_string();
    assert!(e.contains("length of 3 bytes, shorter than the header itself") && e.contains("byte offset 8"), "{e}");
    let e = import(Format::Gltf, b"glTF\x02\x00", &|_| None).unwrap_err().to_string();
    assert!(e.contains("needs 12 bytes"), "{e}");
}

#[test]
fn a_gltf_with_float_indices_is_refused_not_a_panic() {
    // Found by fuzzing: the glTF reader reaches `unreachable!()` on indices of a signed type.
    let glb = mannequin_glb();
    let (mut json, bin) = glb_parts(&glb);
    let prim = &json["meshes"][0]["primitives"][0];
    let ix = prim["indices"].as_u64().unwrap() as usize;
    json["accessors"][ix]["componentType"] = 5122.into(); // SHORT: the size of the file's UNSIGNED_SHORT
    json["buffers"][0]["uri"] = "mannequin.bin".into();
    let text = serde_json::to_vec(&json).unwrap();
    let e = import(Format::Gltf, &text, &|_| Some(bin.clone())).unwrap_err().to_string();
    assert!(e.contains("(indices) is I16 Scalar, which glTF does not allow there"), "{e}");
}

#[test]
fn a_gltf_whose_position_names_no_accessor_is_refused_not_a_panic() {
    // Found by fuzzing: the glTF crate's validation looked up a primitive's POSITION accessor
    // before checking it exists, and panicked on one past the end.
    let glb = mannequin_glb();
    let (mut json, bin) = glb_parts(&glb);
    let count = json["accessors"].as_array().unwrap().len();
    json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = count.into();
    json["buffers"][0]["uri"] = "mannequin.bin".into();
    let text = serde_json::to_vec(&json).unwrap();
    let e = import(Format::Gltf, &text, &|_| Some(bin.clone())).unwrap_err().to_string();
    let want = format!("meshes[0].primitives[0].attributes.POSITION: accessor {count} does not exist");
    assert!(e.contains(&want), "{e}");
}
