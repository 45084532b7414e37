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
use crate::rig::skin::Influence;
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
        while !self.data.len().is_multiple_of(4) {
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
    let mut doc = Doc::default();
    let actor = doc.actor(rig, "");
    let body = Body::new(rig);
    let mut scene_nodes = vec![actor.root];
    scene_nodes.extend(&actor.meshes);
    for clip in clips.iter().filter(|c| !c.poses.is_empty()) {
        let mut anim = Animation::default();
        doc.channels(&mut anim, &body, actor.root, clip);
        doc.animations.push(json!({"name": clip.name, "samplers": anim.samplers, "channels": anim.channels}));
    }
    doc.finish("actor", scene_nodes)
}

/// One actor of a scene: its rig and its motion on the scene's timeline.
pub struct SceneActor<'a> {
    pub name: &'a str,
    pub rig: &'a Rig,
    pub motion: &'a Baked,
}

/// Writes a whole scene as GLB bytes: every actor with its own skeleton (joint names prefixed by
/// the actor's, `A_chest`, so players bind each channel to one actor), the props' meshes (in
/// scene coordinates) as plain meshes, and one animation, `scene`, that moves all actors on the
/// common timeline.
pub fn write_scene_glb(actors: &[SceneActor], props: &[crate::model::PropMesh]) -> Vec<u8> {
    let mut doc = Doc::default();
    let mut scene_nodes = Vec::new();
    let mut anim = Animation::default();
    for a in actors {
        let placed = doc.actor(a.rig, &format!("{}_", a.name));
        scene_nodes.push(placed.root);
        scene_nodes.extend(&placed.meshes);
        if !a.motion.poses.is_empty() {
            doc.channels(&mut anim, &Body::new(a.rig), placed.root, a.motion);
        }
    }
    for (i, p) in props.iter().enumerate() {
        let c = p.color.unwrap_or(PALETTE[(i + 1) % PALETTE.len()]);
        let mesh = doc.mesh(&p.name, &p.positions, &p.triangles, c, None);
        doc.nodes.push(json!({"name": p.name, "mesh": mesh}));
        scene_nodes.push(doc.nodes.len() - 1);
    }
    if !anim.channels.is_empty() {
        doc.animations.push(json!({"name": "scene", "samplers": anim.samplers, "channels": anim.channels}));
    }
    doc.finish("scene", scene_nodes)
}

/// A glTF document being built: JSON arrays and the binary buffer.
#[derive(Default)]
struct Doc {
    bin: Bin,
    nodes: Vec<Value>,
    meshes: Vec<Value>,
    materials: Vec<Value>,
    skins: Vec<Value>,
    animations: Vec<Value>,
}

#[derive(Default)]
struct Animation {
    samplers: Vec<Value>,
    channels: Vec<Value>,
}

/// Where an actor landed in the node list.
struct Placed {
    /// The root joint's node; the joints follow in rig order.
    root: usize,
    /// The skinned mesh nodes (at the scene root, as the specification asks).
    meshes: Vec<usize>,
}

impl Doc {
    /// Adds an actor's joints, end nodes, skin and skinned meshes; joint names get `prefix`.
    fn actor(&mut self, rig: &Rig, prefix: &str) -> Placed {
        let joints = &rig.skeleton.joints;
        let base = self.nodes.len();
        // Sole points where the gaits put them: a biped's heel and toe, a many-legged body's foot.
        let mut soles: Vec<(usize, [Vec3; 2])> = match crate::motion::humanoid::Humanoid::new(rig) {
            Ok(h) => h.legs.iter().map(|l| (l.sole_joint, [l.heel, l.toe])).collect(),
            Err(_) => Vec::new(),
        };
        if let Ok(g) = crate::motion::legged::Legged::new(rig) {
            soles.extend(g.legs.iter().map(|l| (l.foot_joint, [l.foot, l.foot])));
        }
        for (i, j) in joints.iter().enumerate() {
            let t = match j.parent {
                Some(p) => j.position - joints[p].position,
                None => j.position,
            };
            let mut node = json!({"name": format!("{prefix}{}", j.name), "translation": [t.x, t.y, t.z]});
            let v3 = |v: Vec3| json!([r5(v.x), r5(v.y), r5(v.z)]);
            let mut anatomy = json!({
                "kind": j.kind.as_str(),
                "side": match j.side { crate::rig::anatomy::Side::Left => "left", crate::rig::anatomy::Side::Right => "right", _ => "center" },
                "limits": j.limits,
                "rest": [j.rest.bend, j.rest.askew, j.rest.roll],
                "rest_world": j.rest_world.to_array(),
                "frame": {"bend": v3(j.frame.bend), "askew": v3(j.frame.askew), "roll": v3(j.frame.roll), "bend_first": j.frame.bend_first},
            });
            if let Some((_, [heel, toe])) = soles.iter().find(|s| s.0 == i) {
                anatomy["sole"] = json!([v3(*heel), v3(*toe)]);
            }
            node["extras"] = json!({"actorkit": anatomy});
            self.nodes.push(node);
        }
        // Children lists, and an end node for every leaf (the far end of its part).
        for i in 0..joints.len() {
            let mut kids: Vec<usize> =
                (0..joints.len()).filter(|&k| joints[k].parent == Some(i)).map(|k| base + k).collect();
            if let (true, Some(e)) = (kids.is_empty(), joints[i].end) {
                let d = e - joints[i].position;
                self.nodes
                    .push(json!({"name": format!("{prefix}{}_end", joints[i].name), "translation": [d.x, d.y, d.z]}));
                kids.push(self.nodes.len() - 1);
            }
            if !kids.is_empty() {
                self.nodes[base + i]["children"] = json!(kids);
            }
        }
        let ibm = f32_bytes(joints.iter().flat_map(|j| glam::Mat4::from_translation(-j.position).to_cols_array()));
        let ibm_view = self.bin.view(&ibm, None);
        let ibm_acc = self.bin.accessor(ibm_view, 5126, joints.len(), "MAT4", json!({}));
        let skin = self.skins.len();
        self.skins.push(json!({"name": format!("{prefix}skeleton"), "joints": (base..base + joints.len()).collect::<Vec<_>>(), "inverseBindMatrices": ibm_acc, "skeleton": base}));

        let mut meshes = Vec::new();
        for (pi, (part, info)) in rig.model.parts.iter().zip(&rig.parts).enumerate() {
            if info.role == Role::Scenery {
                continue;
            }
            let Some(joint) = info.joint else { continue };
            let c = part.color.unwrap_or(PALETTE[pi % PALETTE.len()]);
            // Rigid on its joint, or smooth weights across the inferred joints of a cut limb.
            let weights = crate::rig::skin::part_weights(rig, pi)
                .unwrap_or_else(|| vec![Influence::rigid(joint); part.positions.len()]);
            let mesh = self.mesh(&part.name, &part.positions, &part.triangles, c, Some((&weights, joints.len() > 256)));
            self.nodes.push(json!({"name": format!("{prefix}{}", part.name), "mesh": mesh, "skin": skin}));
            meshes.push(self.nodes.len() - 1);
        }
        Placed { root: base, meshes }
    }

    /// Adds a flat-shaded mesh (each triangle its own vertices and normal) and its material;
    /// `skin` = (each vertex's influences, wide joint indices).
    fn mesh(
        &mut self,
        name: &str,
        positions: &[Vec3],
        triangles: &[[u32; 3]],
        c: [f32; 3],
        skin: Option<(&[Influence], bool)>,
    ) -> usize {
        let bin = &mut self.bin;
        let mut pos = Vec::with_capacity(triangles.len() * 3);
        let mut nrm = Vec::with_capacity(triangles.len() * 3);
        for t in triangles {
            let [a, b, c] = t.map(|i| positions[i as usize]);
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
        let mut attributes = json!({"POSITION": pa, "NORMAL": na});
        if let Some((influences, wide)) = skin {
            // Per triangle corner, as the positions are.
            let corners: Vec<&Influence> = triangles.iter().flat_map(|t| t.map(|i| &influences[i as usize])).collect();
            let (jbytes, jtype): (Vec<u8>, u32) = if wide {
                (corners.iter().flat_map(|c| c.joints.map(u16::to_le_bytes).concat()).collect(), 5123)
            } else {
                (corners.iter().flat_map(|c| c.joints.map(|j| j as u8)).collect(), 5121)
            };
            let jv = bin.view(&jbytes, Some(34962));
            attributes["JOINTS_0"] = json!(bin.accessor(jv, jtype, count, "VEC4", json!({})));
            let wv = bin.view(&f32_bytes(corners.iter().flat_map(|c| c.weights)), Some(34962));
            attributes["WEIGHTS_0"] = json!(bin.accessor(wv, 5126, count, "VEC4", json!({})));
        }
        let (ibytes, itype): (Vec<u8>, u32) = if count <= 65536 {
            ((0..count as u32).flat_map(|i| (i as u16).to_le_bytes()).collect(), 5123)
        } else {
            ((0..count as u32).flat_map(|i| i.to_le_bytes()).collect(), 5125)
        };
        let iv = bin.view(&ibytes, Some(34963));
        let ia = bin.accessor(iv, itype, count, "SCALAR", json!({}));
        self.materials.push(json!({"name": format!("{name}-material"), "pbrMetallicRoughness": {"baseColorFactor": [c[0], c[1], c[2], 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}}));
        self.meshes.push(json!({"name": name, "primitives": [{"attributes": attributes, "indices": ia, "material": self.materials.len() - 1}]}));
        self.meshes.len() - 1
    }

    /// Adds a clip's channels (the root's translation, every joint's rotation, sampled per frame)
    /// for the actor whose root joint is node `root`.
    fn channels(&mut self, anim: &mut Animation, body: &Body, root: usize, clip: &Baked) {
        let bin = &mut self.bin;
        let track = crate::playback::Track::of_baked(body, clip);
        let n = track.frames();
        let times: Vec<f32> = (0..n).map(|f| f as f32 / clip.fps).collect();
        let tv = bin.view(&f32_bytes(times.iter().copied()), None);
        let ta = bin.accessor(tv, 5126, n, "SCALAR", json!({"min": [times[0]], "max": [times[n - 1]]}));
        let rv = bin.view(&f32_bytes(track.roots().iter().flat_map(|p| p.to_array())), None);
        let ra = bin.accessor(rv, 5126, n, "VEC3", json!({}));
        anim.samplers.push(json!({"input": ta, "output": ra, "interpolation": "LINEAR"}));
        anim.channels
            .push(json!({"sampler": anim.samplers.len() - 1, "target": {"node": root, "path": "translation"}}));
        for j in 0..body.len() {
            // The track keeps each joint's frames in one hemisphere, so players take the short way.
            let qv = bin.view(&f32_bytes(track.rotations(j).flatten()), None);
            let qa = bin.accessor(qv, 5126, n, "VEC4", json!({}));
            anim.samplers.push(json!({"input": ta, "output": qa, "interpolation": "LINEAR"}));
            anim.channels
                .push(json!({"sampler": anim.samplers.len() - 1, "target": {"node": root + j, "path": "rotation"}}));
        }
    }

    fn finish(self, scene: &str, scene_nodes: Vec<usize>) -> Vec<u8> {
        let mut doc = json!({
            "asset": {"version": "2.0", "generator": concat!("actorkit ", env!("CARGO_PKG_VERSION"))},
            "scene": 0,
            "scenes": [{"name": scene, "nodes": scene_nodes}],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": self.materials,
        });
        if !self.skins.is_empty() {
            doc["skins"] = json!(self.skins);
        }
        if !self.animations.is_empty() {
            doc["animations"] = json!(self.animations);
        }
        doc["accessors"] = json!(self.bin.accessors);
        doc["bufferViews"] = json!(self.bin.views);
        doc["buffers"] = json!([{"byteLength": self.bin.data.len()}]);
        glb(&doc, self.bin.data)
    }
}

/// Packs a glTF JSON document and its binary buffer as GLB (JSON padded with spaces, BIN with zeros).
pub fn glb(doc: &Value, mut data: Vec<u8>) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).expect("a JSON value serialises");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !data.len().is_multiple_of(4) {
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
