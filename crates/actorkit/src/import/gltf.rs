//! glTF 2.0 / GLB reader: every triangle primitive of every mesh node in the scene becomes an object,
//! with its node's world transform applied. A skinned primitive is posed by its skin at the file's
//! rest pose (what a viewer shows). The node tree is kept only as a hint: each object's anchor (the
//! bone that moves it) and the object that the tree puts above it.

use super::{meshopt, Companion, RawObject};
use crate::error::{Error, Result};
use glam::{Mat4, Vec3, Vec4};
use std::collections::{HashMap, HashSet};

const FMT: &str = "glTF";

/// Extensions a file may require that change nothing the rig reads (materials, texture
/// coordinates, lights).
const HARMLESS_EXTENSIONS: [&str; 4] =
    ["KHR_materials_unlit", "KHR_texture_transform", "KHR_lights_punctual", "KHR_materials_emissive_strength"];

/// Extensions read here, not by the glTF crate: meshopt-compressed views (`meshopt.rs`) and
/// integer positions (`positions`).
const READ_HERE: [&str; 2] = [meshopt::NAME, "KHR_mesh_quantization"];

/// The file's JSON: the first chunk of a GLB (bounds-checked), or the whole text.
fn json_chunk(bytes: &[u8]) -> Option<&[u8]> {
    if !bytes.starts_with(b"glTF") {
        return Some(bytes);
    }
    let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    bytes.get(20..20usize.checked_add(len)?)
}

/// The GLB header's own length must cover the header and fit the file (the glTF reader
/// subtracts without checking).
fn check_glb_header(bytes: &[u8]) -> Result<()> {
    let length = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    match length {
        None => Err(Error::format(FMT, format!("the GLB header needs 12 bytes; the file has {}", bytes.len())).at(0)),
        Some(n) if n < 12 => Err(Error::format(
            FMT,
            format!("the GLB header gives a length of {n} bytes, shorter than the header itself"),
        )
        .at(8)),
        Some(n) if n > bytes.len() => {
            Err(Error::format(FMT, format!("the GLB header gives a length of {n} bytes; the file has {}", bytes.len()))
                .at(8))
        }
        Some(_) => Ok(()),
    }
}

/// One clear error for a file that requires an extension actorkit cannot read (a Draco-compressed
/// mesh: no Draco decoder builds for both native and wasm32 without C++ and JavaScript), instead of
/// one error per accessor it leaves without data. Meshopt compression is decoded (`meshopt.rs`).
fn needs_no_unknown_extension(doc: Option<&serde_json::Value>) -> Result<()> {
    let Some(v) = doc else {
        return Ok(()); // the glTF reader says what is wrong with it
    };
    let required = v.get("extensionsRequired").and_then(|e| e.as_array()).cloned().unwrap_or_default();
    let unknown: Vec<&str> = required
        .iter()
        .filter_map(|e| e.as_str())
        .filter(|e| !HARMLESS_EXTENSIONS.contains(e) && !READ_HERE.contains(e))
        .collect();
    if unknown.is_empty() {
        return Ok(());
    }
    Err(Error::format(
        FMT,
        format!(
            "the file requires {} {}, which actorkit cannot read; write it again without it (e.g. `npx @gltf-transform/cli copy IN OUT` decompresses Draco)",
            if unknown.len() == 1 { "extension" } else { "extensions" },
            unknown.join(", ")
        ),
    ))
}

/// The file as the glTF crate reads it, with the required extensions read here ([`READ_HERE`])
/// taken off the list first (the crate refuses any it does not know).
fn parse(bytes: &[u8]) -> Result<::gltf::Gltf> {
    let bad = |e: ::gltf::Error| Error::format(FMT, first_lines(&e.to_string()));
    let g = ::gltf::Gltf::from_slice_without_validation(bytes).map_err(bad)?;
    let mut root = g.document.into_json();
    root.extensions_required.retain(|e| !READ_HERE.contains(&e.as_str()));
    positions_exist(&root)?;
    Ok(::gltf::Gltf { document: ::gltf::Document::from_json(root).map_err(bad)?, blob: g.blob })
}

/// Every primitive's POSITION names an accessor that exists: the glTF crate's validation
/// (gltf-json 1.4.1) looks that accessor up before checking the index, and panics on one past
/// the end (found by fuzzing).
fn positions_exist(root: &::gltf::json::Root) -> Result<()> {
    use ::gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let position = prim.attributes.get(&Checked::Valid(::gltf::json::mesh::Semantic::Positions));
            if let Some(i) = position.filter(|i| i.value() >= root.accessors.len()) {
                return Err(Error::format(
                    FMT,
                    format!(
                        "meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist ({} accessors)",
                        i.value(),
                        root.accessors.len()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The first few lines of a long message, and how many more there were.
fn first_lines(message: &str) -> String {
    let lines: Vec<&str> = message.lines().collect();
    if lines.len() <= 3 {
        return message.to_string();
    }
    format!("{} (and {} more)", lines[..3].join("; "), lines.len() - 3)
}

pub fn read(bytes: &[u8], companion: Companion) -> Result<(Vec<RawObject>, Vec<String>)> {
    let looks_binary = bytes.starts_with(b"glTF");
    let looks_json = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    if !looks_binary && !looks_json {
        return Err(Error::format(FMT, "not a glTF file: it neither starts with \"glTF\" (GLB) nor is JSON").at(0));
    }
    if looks_binary {
        check_glb_header(bytes)?;
    }
    let json = json_chunk(bytes).and_then(|j| serde_json::from_slice::<serde_json::Value>(j).ok());
    needs_no_unknown_extension(json.as_ref())?;
    let compressed = match &json {
        Some(d) => meshopt::views(d).map_err(|e| Error::format(FMT, e))?,
        None => Vec::new(),
    };
    let g = parse(bytes)?;
    let doc = &g.document;
    let fallback = json.as_ref().map(|d| meshopt::fallback_buffers(d, &compressed)).unwrap_or_default();
    let mut buffers = load_buffers(&g, companion, &fallback)?;
    if let Some(d) = &json {
        meshopt::decode_into(d, &compressed, &mut buffers, bytes.len()).map_err(|e| Error::format(FMT, e))?;
    }
    check_views_and_accessors(doc, &buffers)?;
    let nodes = scene_nodes(doc)?;
    let mut notes = Vec::new();
    let (mut objects, anchors) = mesh_objects(doc, &buffers, &nodes, &mut notes)?;
    parent_hints(&mut objects, &anchors, &nodes.parent);
    Ok((objects, notes))
}

/// Every buffer's bytes: the GLB chunk, a base64 data URI, or a companion file; each at least as
/// long as the file says.
fn load_buffers(g: &::gltf::Gltf, companion: Companion, fallback: &[usize]) -> Result<Vec<Vec<u8>>> {
    let doc = &g.document;
    let mut buffers: Vec<Vec<u8>> = Vec::new();
    for b in doc.buffers() {
        if fallback.contains(&b.index()) {
            buffers.push(Vec::new()); // made from the decoded views
            continue;
        }
        let data = match b.source() {
            ::gltf::buffer::Source::Bin => g
                .blob
                .clone()
                .ok_or_else(|| Error::format(FMT, "buffer 0 refers to a GLB binary chunk that is missing"))?,
            ::gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let b64 = rest.split_once(";base64,").map(|(_, d)| d).ok_or_else(|| {
                        Error::format(FMT, format!("buffer {} has a data URI that is not base64", b.index()))
                    })?;
                    decode_base64(b64)
                        .ok_or_else(|| Error::format(FMT, format!("buffer {} has malformed base64 data", b.index())))?
                } else {
                    companion(uri).ok_or_else(|| {
                        Error::format(FMT, format!("buffer {} refers to \"{uri}\", which could not be read", b.index()))
                    })?
                }
            }
        };
        if data.len() < b.length() {
            return Err(Error::format(
                FMT,
                format!("buffer {} should hold {} bytes but has {}", b.index(), b.length(), data.len()),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Every buffer view inside its buffer and every accessor inside its view, before any is read.
fn check_views_and_accessors(doc: &::gltf::Document, buffers: &[Vec<u8>]) -> Result<()> {
    for v in doc.views() {
        let end = v.offset().checked_add(v.length());
        if end.is_none_or(|e| e > buffers[v.buffer().index()].len()) {
            return Err(Error::format(FMT, format!("buffer view {} reaches past the end of its buffer", v.index())));
        }
    }
    for a in doc.accessors() {
        if let Some(v) = a.view() {
            let elem = a.size();
            let stride = v.stride().unwrap_or(elem);
            let need = a.count().checked_sub(1).map(|n| n.saturating_mul(stride).saturating_add(elem)).unwrap_or(0);
            if a.offset().saturating_add(need) > v.length() {
                return Err(Error::format(
                    FMT,
                    format!("accessor {} needs more bytes than its buffer view {} holds", a.index(), v.index()),
                ));
            }
        }
    }
    Ok(())
}

/// World matrices and parents of the nodes the scene reaches.
struct Nodes {
    world: Vec<Option<Mat4>>,
    parent: Vec<Option<usize>>,
}

/// Walks the scene's node tree (a cycle is an error, not a hang).
fn scene_nodes(doc: &::gltf::Document) -> Result<Nodes> {
    let n = doc.nodes().len();
    let mut world: Vec<Option<Mat4>> = vec![None; n];
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| Error::format(FMT, "the file has no scene"))?;
    let mut stack: Vec<(::gltf::Node, Mat4)> = scene.nodes().map(|nd| (nd, Mat4::IDENTITY)).collect();
    let mut visits = 0;
    while let Some((node, up)) = stack.pop() {
        visits += 1;
        if visits > n || world[node.index()].is_some() {
            return Err(Error::format(
                FMT,
                format!("node {} is reached twice: the node tree has a cycle", node.index()),
            ));
        }
        let m = up * Mat4::from_cols_array_2d(&node.transform().matrix());
        world[node.index()] = Some(m);
        for c in node.children() {
            parent[c.index()] = Some(node.index());
            stack.push((c, m));
        }
    }
    Ok(Nodes { world, parent })
}

/// One object per triangle primitive of every mesh node the scene reaches, posed (skinned
/// primitives by their skin at the file's rest pose), with the node that moves it (its anchor).
fn mesh_objects(
    doc: &::gltf::Document,
    buffers: &[Vec<u8>],
    nodes: &Nodes,
    notes: &mut Vec<String>,
) -> Result<(Vec<RawObject>, Vec<usize>)> {
    let (world, parent) = (&nodes.world, &nodes.parent);
    let joints: HashSet<usize> = doc.skins().flat_map(|s| s.joints().map(|j| j.index()).collect::<Vec<_>>()).collect();
    let node_name = |i: usize| {
        doc.nodes().nth(i).and_then(|nd| nd.name().map(str::to_string)).unwrap_or_else(|| format!("node{i}"))
    };
    let origin = |i: usize| world[i].map(|m| m.w_axis.truncate()).unwrap_or(Vec3::ZERO);

    let mut objects = Vec::new();
    let mut anchors: Vec<usize> = Vec::new();
    for node in doc.nodes() {
        let (Some(mesh), Some(m)) = (node.mesh(), world[node.index()]) else {
            continue;
        };
        let base = node.name().or(mesh.name()).map(str::to_string).unwrap_or_else(|| format!("mesh{}", mesh.index()));
        let prims: Vec<_> = mesh.primitives().collect();
        for (k, prim) in prims.iter().enumerate() {
            let name = if prims.len() > 1 { format!("{base}.p{k}") } else { base.clone() };
            if prim.mode() != ::gltf::mesh::Mode::Triangles {
                notes.push(format!("skipped \"{name}\": primitive mode {:?} is not triangles", prim.mode()));
                continue;
            }
            readable_types(prim).map_err(|e| e.in_part(&name))?;
            let reader = prim.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
            let Some(local) = positions(prim, buffers) else {
                notes.push(format!("skipped \"{name}\": no POSITION"));
                continue;
            };
            let triangles = triangles_of(reader.read_indices(), local.len()).map_err(|e| e.in_part(&name))?;
            let skin = node.skin();
            let (positions, anchor) = match (skin, reader.read_joints(0), reader.read_weights(0)) {
                (Some(skin), Some(js), Some(ws)) => {
                    skinned(&skin, buffers, world, &local, js, ws, node.index(), &name)?
                }
                _ => (
                    local.iter().map(|p| m.transform_point3(*p)).collect(),
                    rigid_anchor(parent, &joints, node.index()),
                ),
            };
            let c = prim.material().pbr_metallic_roughness().base_color_factor();
            objects.push(RawObject {
                name,
                positions,
                triangles,
                material: prim.material().name().map(str::to_string),
                color: Some([c[0], c[1], c[2]]),
                parent_hint: None,
                anchor_hint: Some((node_name(anchor), origin(anchor))),
            });
            anchors.push(anchor);
        }
    }
    Ok((objects, anchors))
}

/// A primitive's triangles: its indices in threes (or, without indices, its vertices), each
/// checked against the vertex count.
fn triangles_of(indices: Option<::gltf::mesh::util::ReadIndices<'_>>, vertices: usize) -> Result<Vec<[u32; 3]>> {
    let triangles: Vec<[u32; 3]> = match indices {
        Some(ix) => {
            let ix: Vec<u32> = ix.into_u32().collect();
            ix.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
        }
        None => (0..vertices as u32 / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
    };
    if let Some(bad) = triangles.iter().flatten().find(|&&i| i as usize >= vertices) {
        return Err(Error::format(FMT, format!("an index {bad} is out of range for {vertices} vertices")));
    }
    Ok(triangles)
}

/// The node that moves an unskinned mesh node: its nearest ancestor that is a skin's joint
/// (when the file has skins), else its parent, else itself.
fn rigid_anchor(parent: &[Option<usize>], joints: &HashSet<usize>, node: usize) -> usize {
    let mut anchor = parent[node];
    if !joints.is_empty() {
        while let Some(a) = anchor {
            if joints.contains(&a) {
                break;
            }
            anchor = parent[a];
        }
    }
    anchor.or(parent[node]).unwrap_or(node)
}

/// A primitive's positions as floats: stored as floats, or (`KHR_mesh_quantization`, as gltfpack
/// writes by default) as 8- or 16-bit integers, plain or normalized, which the node's transform
/// then scales back.
fn positions(prim: &::gltf::Primitive, buffers: &[Vec<u8>]) -> Option<Vec<Vec3>> {
    use ::gltf::accessor::{util::Iter, DataType as D};
    let a = prim.get(&::gltf::Semantic::Positions)?;
    let data = |b: ::gltf::Buffer| buffers.get(b.index()).map(|d| d.as_slice());
    let normalized = a.normalized();
    let scale = |max: f32| move |v: f32| if normalized { (v / max).max(-1.0) } else { v };
    fn read<T: ::gltf::accessor::Item + Copy + Into<f32>>(it: Iter<[T; 3]>, f: impl Fn(f32) -> f32) -> Vec<Vec3> {
        it.map(|p| Vec3::new(f(p[0].into()), f(p[1].into()), f(p[2].into()))).collect()
    }
    Some(match a.data_type() {
        D::F32 => Iter::<[f32; 3]>::new(a, data)?.map(Vec3::from_array).collect(),
        D::I8 => read(Iter::<[i8; 3]>::new(a, data)?, scale(127.0)),
        D::U8 => read(Iter::<[u8; 3]>::new(a, data)?, scale(255.0)),
        D::I16 => read(Iter::<[i16; 3]>::new(a, data)?, scale(32767.0)),
        D::U16 => read(Iter::<[u16; 3]>::new(a, data)?, scale(65535.0)),
        D::U32 => return None,
    })
}

/// The accessor types the glTF reader can read for what we read (it panics on others): indices
/// unsigned integer scalars, positions float vectors of 3, joints unsigned vectors of 4, weights
/// float or normalised unsigned vectors of 4.
fn readable_types(prim: &::gltf::Primitive) -> Result<()> {
    use ::gltf::accessor::{DataType as D, Dimensions as N};
    use ::gltf::Semantic;
    let bad = |what: &str, a: &::gltf::Accessor| {
        Err(Error::format(
            FMT,
            format!(
                "accessor {} ({what}) is {:?} {:?}, which glTF does not allow there",
                a.index(),
                a.data_type(),
                a.dimensions()
            ),
        ))
    };
    if let Some(a) = prim.indices() {
        if !matches!(a.data_type(), D::U8 | D::U16 | D::U32) || a.dimensions() != N::Scalar {
            return bad("indices", &a);
        }
    }
    for (semantic, a) in prim.attributes() {
        let ok = match semantic {
            // Floats, or integers as KHR_mesh_quantization allows (see `positions`).
            Semantic::Positions => a.dimensions() == N::Vec3 && a.data_type() != D::U32,
            Semantic::Joints(_) => matches!(a.data_type(), D::U8 | D::U16) && a.dimensions() == N::Vec4,
            Semantic::Weights(_) => matches!(a.data_type(), D::F32 | D::U8 | D::U16) && a.dimensions() == N::Vec4,
            _ => true,
        };
        if !ok {
            return bad(&format!("{semantic:?}"), &a);
        }
    }
    Ok(())
}

/// A skinned primitive's vertices at the file's rest pose, and the joint that weighs most on it.
#[allow(clippy::too_many_arguments)]
fn skinned(
    skin: &::gltf::Skin,
    buffers: &[Vec<u8>],
    world: &[Option<Mat4>],
    local: &[Vec3],
    js: ::gltf::mesh::util::ReadJoints,
    ws: ::gltf::mesh::util::ReadWeights,
    node: usize,
    name: &str,
) -> Result<(Vec<Vec3>, usize)> {
    let jnodes: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let ibm: Vec<Mat4> =
        match skin.reader(|b| buffers.get(b.index()).map(|d| d.as_slice())).read_inverse_bind_matrices() {
            Some(it) => it.map(|c| Mat4::from_cols_array_2d(&c)).collect(),
            None => vec![Mat4::IDENTITY; jnodes.len()],
        };
    let skinning: Vec<Mat4> = jnodes
        .iter()
        .zip(ibm.iter().chain(std::iter::repeat(&Mat4::IDENTITY)))
        .map(|(&j, b)| world[j].unwrap_or(Mat4::IDENTITY) * *b)
        .collect();
    let js: Vec<[u16; 4]> = js.into_u16().collect();
    let ws: Vec<[f32; 4]> = ws.into_f32().collect();
    let mut weight_of = vec![0f32; jnodes.len()];
    let mut out = Vec::with_capacity(local.len());
    for (i, p) in local.iter().enumerate() {
        let (j, w) = (js.get(i).copied().unwrap_or([0; 4]), ws.get(i).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]));
        let mut acc = Vec4::ZERO;
        for c in 0..4 {
            let Some(mat) = skinning.get(j[c] as usize) else {
                return Err(Error::format(
                    FMT,
                    format!("vertex {i} names joint {} but the skin has {}", j[c], jnodes.len()),
                )
                .in_part(name));
            };
            acc += *mat * p.extend(1.0) * w[c];
            weight_of[j[c] as usize] += w[c];
        }
        out.push(acc.truncate());
    }
    let best = weight_of.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| jnodes[i]).unwrap_or(node);
    Ok((out, best))
}

/// Parent hint: the object anchored at the nearest strict ancestor of each object's anchor.
fn parent_hints(objects: &mut [RawObject], anchors: &[usize], parent: &[Option<usize>]) {
    let n = parent.len();
    let mut by_anchor: HashMap<usize, usize> = HashMap::new();
    for (i, &a) in anchors.iter().enumerate() {
        by_anchor.entry(a).or_insert(i);
    }
    for i in 0..objects.len() {
        let mut cur = parent[anchors[i]];
        let mut steps = 0;
        while let Some(c) = cur {
            steps += 1;
            if steps > n {
                break;
            }
            if let Some(&j) = by_anchor.get(&c) {
                if j != i {
                    objects[i].parent_hint = Some(objects[j].name.clone());
                    break;
                }
            }
            cur = parent[c];
        }
    }
}

/// Standard base64 (RFC 4648) with optional padding; `None` on any other byte.
fn decode_base64(s: &str) -> Option<Vec<u8>> {
    let val = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32)
    };
    let bytes: Vec<u8> = s.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    let trimmed = bytes.strip_suffix(b"==").or_else(|| bytes.strip_suffix(b"=")).unwrap_or(&bytes);
    let mut out = Vec::with_capacity(trimmed.len() * 3 / 4);
    for chunk in trimmed.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            acc |= val(c)? << (18 - 6 * i);
        }
        let n = match chunk.len() {
            4 => 3,
            3 => 2,
            2 => 1,
            _ => return None,
        };
        for i in 0..n {
            out.push((acc >> (16 - 8 * i)) as u8);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_known_answers() {
        assert_eq!(super::decode_base64("TWFu").unwrap(), b"Man");
        assert_eq!(super::decode_base64("TWE=").unwrap(), b"Ma");
        assert_eq!(super::decode_base64("TQ==").unwrap(), b"M");
        assert!(super::decode_base64("T$==").is_none());
    }
}
