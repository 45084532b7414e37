//! glTF 2.0 binary (GLB) of a rigged actor in its bind pose: one TRS node per joint (named as in
//! the rig report, identity rotation, translation from the parent joint), one skin with inverse
//! bind matrices, and one mesh per body or accessory part whose vertices all weigh 1.0 on the joint
//! that moves the part (rigid chunks, as in the paper). Faces are flat shaded: each triangle has
//! its own three vertices and normal. Skinned mesh nodes sit at the scene root without a transform,
//! as the specification asks. Each leaf joint gets an `<name>_end` child node at the far end of its
//! part, and every joint node carries its anatomy in `extras.actorkit` (kind, side, limits, rest,
//! frame; the ankles their heel and toe), so `actorkit check` can measure a file alone.
//! Animations: one per baked clip, linear, sampled per frame: rotation of every joint (unit
//! quaternions, consecutive keys in one hemisphere) and the root's translation.

use crate::motion::bake::Baked;
use crate::pose::Body;
use crate::rig::{Rig, Role};
use glam::Vec3;
use serde_json::{json, Value};

/// A palette for parts that have no colour of their own, so chunks are told apart.
const PALETTE: [[f32; 3]; 6] = [
    [0.62, 0.64, 0.70],
    [0.80, 0.55, 0.40],
    [0.35, 0.55, 0.75],
    [0.55, 0.70, 0.45],
    [0.75, 0.70, 0.45],
    [0.60, 0.45, 0.70],
];

#[derive(Default)]
struct Bin {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    /// Appends bytes as a new buffer view (4-byte aligned) and returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while self.data.len() % 4 != 0 {
            self.data.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.data.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.data.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }
    fn accessor(&mut self, view: usize, component: u32, count: usize, kind: &str, extra: Value) -> usize {
        let mut a = json!({"bufferView": view, "componentType": component, "count": count, "type": kind});
        if let Value::Object(m) = extra {
            for (k, v) in m {
                a[k] = v;
            }
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }
}

fn f32_bytes(v: impl IntoIterator<Item = f32>) -> Vec<u8> {
    v.into_iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Writes the rig as GLB bytes, bind pose only.
pub fn write_glb(rig: &Rig) -> Vec<u8> {
    write_glb_animated(rig, &[])
}

fn r5(v: f32) -> f64 {
    (v as f64 * 1e5).round() / 1e5
}

/// Writes the rig and one animation per baked clip as GLB bytes.
pub fn write_glb_animated(rig: &Rig, clips: &[Baked]) -> Vec<u8> {
    let joints = &rig.skeleton.joints;
    let body = Body::new(rig);
    let soles = crate::motion::body::Humanoid::new(rig).ok().map(|h| h.legs.clone());
    let mut bin = Bin::default();
    let mut nodes: Vec<Value> = Vec::new();
    for (i, j) in joints.iter().enumerate() {
        let t = match j.parent {
            Some(p) => j.position - joints[p].position,
            None => j.position,
        };
        let mut node = json!({"name": j.name, "translation": [t.x, t.y, t.z]});
        let v3 = |v: Vec3| json!([r5(v.x), r5(v.y), r5(v.z)]);
        let mut anatomy = json!({
            "kind": j.kind.as_str(),
            "side": match j.side { crate::rig::anatomy::Side::Left => "left", crate::rig::anatomy::Side::Right => "right", _ => "center" },
            "limits": j.limits,
            "rest": [j.rest.bend, j.rest.askew, j.rest.roll],
            "rest_world": j.rest_world.to_array(),
            "frame": {"bend": v3(j.frame.bend), "askew": v3(j.frame.askew), "roll": v3(j.frame.roll), "bend_first": j.frame.bend_first},
        });
        if let Some(legs) = &soles {
            if let Some(leg) = legs.iter().find(|l| l.sole_joint == i) {
                anatomy["sole"] = json!([v3(leg.heel), v3(leg.toe)]);
            }
        }
        node["extras"] = json!({"actorkit": anatomy});
        nodes.push(node);
    }
    // Children lists, and an end node for every leaf (the far end of its part).
    for i in 0..joints.len() {
        let mut kids: Vec<usize> = (0..joints.len()).filter(|&k| joints[k].parent == Some(i)).collect();
        if let (true, Some(e)) = (kids.is_empty(), joints[i].end) {
            let d = e - joints[i].position;
            nodes.push(json!({"name": format!("{}_end", joints[i].name), "translation": [d.x, d.y, d.z]}));
            kids.push(nodes.len() - 1);
        }
        if !kids.is_empty() {
            nodes[i]["children"] = json!(kids);
        }
    }
    let ibm = f32_bytes(joints.iter().flat_map(|j| glam::Mat4::from_translation(-j.position).to_cols_array()));
    let ibm_view = bin.view(&ibm, None);
    let ibm_acc = bin.accessor(ibm_view, 5126, joints.len(), "MAT4", json!({}));

    let wide_joints = joints.len() > 256;
    let mut meshes = Vec::new();
    let mut materials = Vec::new();
    let mut scene_nodes = vec![0usize];
    for (pi, (part, info)) in rig.model.parts.iter().zip(&rig.parts).enumerate() {
        if info.role == Role::Scenery {
            continue;
        }
        let Some(joint) = info.joint else { continue };
        let mut pos = Vec::with_capacity(part.triangles.len() * 3);
        let mut nrm = Vec::with_capacity(part.triangles.len() * 3);
        for t in &part.triangles {
            let [a, b, c] = t.map(|i| part.positions[i as usize]);
            let n = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y);
            pos.extend([a, b, c]);
            nrm.extend([n, n, n]);
        }
        let count = pos.len();
        let (lo, hi) = pos
            .iter()
            .fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(l, h), p| (l.min(*p), h.max(*p)));
        let pv = bin.view(&f32_bytes(pos.iter().flat_map(|p| p.to_array())), Some(34962));
        let pa = bin.accessor(pv, 5126, count, "VEC3", json!({"min": lo.to_array(), "max": hi.to_array()}));
        let nv = bin.view(&f32_bytes(nrm.iter().flat_map(|p| p.to_array())), Some(34962));
        let na = bin.accessor(nv, 5126, count, "VEC3", json!({}));
        let (jbytes, jtype): (Vec<u8>, u32) = if wide_joints {
            ((0..count).flat_map(|_| [joint as u16, 0, 0, 0].map(u16::to_le_bytes).concat()).collect(), 5123)
        } else {
            ((0..count).flat_map(|_| [joint as u8, 0, 0, 0]).collect(), 5121)
        };
        let jv = bin.view(&jbytes, Some(34962));
        let ja = bin.accessor(jv, jtype, count, "VEC4", json!({}));
        let wv = bin.view(&f32_bytes((0..count).flat_map(|_| [1.0, 0.0, 0.0, 0.0])), Some(34962));
        let wa = bin.accessor(wv, 5126, count, "VEC4", json!({}));
        let (ibytes, itype): (Vec<u8>, u32) = if count <= 65536 {
            ((0..count as u32).flat_map(|i| (i as u16).to_le_bytes()).collect(), 5123)
        } else {
            ((0..count as u32).flat_map(|i| i.to_le_bytes()).collect(), 5125)
        };
        let iv = bin.view(&ibytes, Some(34963));
        let ia = bin.accessor(iv, itype, count, "SCALAR", json!({}));
        let c = part.color.unwrap_or(PALETTE[pi % PALETTE.len()]);
        materials.push(json!({"name": format!("{}-material", part.name), "pbrMetallicRoughness": {"baseColorFactor": [c[0], c[1], c[2], 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}}));
        meshes.push(json!({"name": part.name, "primitives": [{"attributes": {"POSITION": pa, "NORMAL": na, "JOINTS_0": ja, "WEIGHTS_0": wa}, "indices": ia, "material": materials.len() - 1}]}));
        nodes.push(json!({"name": part.name, "mesh": meshes.len() - 1, "skin": 0}));
        scene_nodes.push(nodes.len() - 1);
    }
    let mut animations = Vec::new();
    for clip in clips {
        let n = clip.poses.len();
        if n == 0 {
            continue;
        }
        let times: Vec<f32> = (0..n).map(|f| f as f32 / clip.fps).collect();
        let tv = bin.view(&f32_bytes(times.iter().copied()), None);
        let ta = bin.accessor(tv, 5126, n, "SCALAR", json!({"min": [times[0]], "max": [times[n - 1]]}));
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        let roots: Vec<f32> = clip.poses.iter().flat_map(|p| p.root.to_array()).collect();
        let rv = bin.view(&f32_bytes(roots), None);
        let ra = bin.accessor(rv, 5126, n, "VEC3", json!({}));
        samplers.push(json!({"input": ta, "output": ra, "interpolation": "LINEAR"}));
        channels.push(json!({"sampler": 0, "target": {"node": 0, "path": "translation"}}));
        for j in 0..joints.len() {
            let mut prev = glam::Quat::IDENTITY;
            let mut q = Vec::with_capacity(n * 4);
            for p in &clip.poses {
                let mut l = body.local(j, p.angles[j]);
                if l.dot(prev) < 0.0 {
                    l = -l; // stay in one hemisphere so players interpolate the short way
                }
                prev = l;
                q.extend(l.normalize().to_array());
            }
            let qv = bin.view(&f32_bytes(q), None);
            let qa = bin.accessor(qv, 5126, n, "VEC4", json!({}));
            samplers.push(json!({"input": ta, "output": qa, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": j, "path": "rotation"}}));
        }
        animations.push(json!({"name": clip.name, "samplers": samplers, "channels": channels}));
    }
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": concat!("actorkit ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": "actor", "nodes": scene_nodes}],
        "nodes": nodes,
        "skins": [{"name": "skeleton", "joints": (0..joints.len()).collect::<Vec<_>>(), "inverseBindMatrices": ibm_acc, "skeleton": 0}],
        "meshes": meshes,
        "materials": materials,
    });
    if !animations.is_empty() {
        doc["animations"] = json!(animations);
    }
    doc["accessors"] = json!(bin.accessors);
    doc["bufferViews"] = json!(bin.views);
    doc["buffers"] = json!([{"byteLength": bin.data.len()}]);
    glb(&doc, bin.data)
}

/// Packs a glTF JSON document and its binary buffer as GLB (JSON padded with spaces, BIN with zeros).
pub fn glb(doc: &Value, mut data: Vec<u8>) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).expect("a JSON value serialises");
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while data.len() % 4 != 0 {
        data.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + data.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&data);
    out
}
