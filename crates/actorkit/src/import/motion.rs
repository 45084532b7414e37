//! Motion files read for measuring and retargeting: a BVH's frames through its hierarchy, or a
//! glb's animation sampled at its key times — each as a [`Motion`]: joint names and parents,
//! per-frame world positions and rotations, the bind pose, and the anatomy an actorkit glb
//! carries in its joints' extras.

use crate::error::{Error, Result};
use crate::import::bvh::Bvh;
use crate::pose::{Body, Parts};
use crate::rig::anatomy::{Angles, Frame, JointKind, Limits, Side};
use glam::{Mat4, Quat, Vec3};

/// A skeleton in motion, read from a file.
#[derive(Debug, Clone, Default)]
pub struct Motion {
    pub names: Vec<String>,
    pub parent: Vec<Option<usize>>,
    pub fps: f32,
    /// Per frame, per joint: world position and local rotation relative to the bind pose.
    pub world: Vec<Vec<Vec3>>,
    pub rot: Vec<Vec<Quat>>,
    pub local: Vec<Vec<Quat>>,
    pub bind: Vec<Vec3>,
    /// Per joint: an end point (in the bind pose) and sole points (bind, world) where the file says.
    pub end: Vec<Option<Vec3>>,
    pub sole: Vec<Option<[Vec3; 2]>>,
    /// The anatomy, when the file carries it.
    pub body: Option<Body>,
}

pub fn from_bvh(b: &Bvh) -> Motion {
    let n = b.joints.len();
    let mut m = Motion {
        names: b.joints.iter().map(|j| j.name.clone()).collect(),
        parent: b.joints.iter().map(|j| j.parent).collect(),
        fps: 1.0 / b.frame_time,
        ..Default::default()
    };
    for j in 0..n {
        let p = b.joints[j].parent.map(|p| m.bind[p]).unwrap_or(Vec3::ZERO);
        m.bind.push(p + b.joints[j].offset);
        m.end.push(b.joints[j].end.map(|e| m.bind[j] + e));
    }
    m.sole = vec![None; n];
    for (f, rots) in b.rotations.iter().enumerate() {
        let mut pos: Vec<Vec3> = Vec::with_capacity(n);
        let mut rot: Vec<Quat> = Vec::with_capacity(n);
        for j in 0..n {
            let (p, r) = match b.joints[j].parent {
                None => (b.root[f], rots[j]),
                Some(q) => (pos[q] + rot[q] * b.joints[j].offset, rot[q] * rots[j]),
            };
            pos.push(p);
            rot.push(r);
        }
        m.world.push(pos);
        m.rot.push(rot);
        m.local.push(rots.clone());
    }
    m
}

pub fn from_glb(bytes: &[u8]) -> Result<Motion> {
    from_glb_actor(bytes, None)
}

/// [`from_glb`] for one actor of a scene glb (`actorkit scene play --out`): its skin is named
/// `<actor>_skeleton` and its joints `<actor>_<joint>`. None takes the first skin.
pub fn from_glb_actor(bytes: &[u8], actor: Option<&str>) -> Result<Motion> {
    let g = ::gltf::Gltf::from_slice(bytes).map_err(|e| Error::format("glTF", e.to_string()))?;
    let doc = &g.document;
    let blob = g.blob.as_deref().ok_or_else(|| Error::format("glTF", "a motion glb needs its binary chunk"))?;
    let skin = pick_skin(doc, actor)?;
    // A scene glb prefixes every joint with its actor's name; measure by the plain names.
    let prefix = skin.name().and_then(|n| n.strip_suffix("skeleton")).unwrap_or("").to_string();
    let joints: Vec<::gltf::Node> = skin.joints().collect();
    let parent = skin_parents(&joints)?;
    let rest: Vec<(Vec3, Quat)> = joints
        .iter()
        .map(|j| {
            let (t, r, _) = j.transform().decomposed();
            (Vec3::from_array(t), Quat::from_array(r))
        })
        .collect();
    let anim = doc.animations().next().ok_or_else(|| Error::format("glTF", "the file has no animation"))?;
    let tracks = read_tracks(&anim, &joints, blob)?;
    let times = &tracks.times;
    let fps =
        if times.len() > 1 { (times.len() - 1) as f32 / (times[times.len() - 1] - times[0]).max(1e-6) } else { 30.0 };
    let mut m = Motion {
        names: joints
            .iter()
            .map(|j| {
                let n = j.name().unwrap_or("");
                n.strip_prefix(prefix.as_str()).unwrap_or(n).to_string()
            })
            .collect(),
        parent: parent.clone(),
        fps,
        ..Default::default()
    };
    let bind_w = bind_pose(&mut m, &joints, &rest);
    m.body = anatomy(&joints, &m.names, &parent, &m.bind);
    sample_frames(&mut m, &tracks, &rest, &bind_w);
    Ok(m)
}

/// The skin of `actor` (`<actor>_skeleton`, as a scene glb names them), or the first skin.
fn pick_skin<'a>(doc: &'a ::gltf::Document, actor: Option<&str>) -> Result<::gltf::Skin<'a>> {
    let skin = match actor {
        None => doc.skins().next(),
        Some(a) => doc.skins().find(|s| s.name().and_then(|n| n.strip_suffix("_skeleton")) == Some(a)),
    };
    skin.ok_or_else(|| match actor {
        None => Error::format("glTF", "the file has no skin (no skeleton to measure)"),
        Some(a) => Error::format("glTF", format!("no actor \"{a}\" (no skin named {a}_skeleton)")),
    })
}

/// Each joint's parent among the skin's joints; the joints must come parents first.
fn skin_parents(joints: &[::gltf::Node]) -> Result<Vec<Option<usize>>> {
    let index_of = |node: usize| joints.iter().position(|j| j.index() == node);
    let n = joints.len();
    let mut parent = vec![None; n];
    for (k, j) in joints.iter().enumerate() {
        for c in j.children() {
            if let Some(ci) = index_of(c.index()) {
                parent[ci] = Some(k);
            }
        }
    }
    if (0..n).any(|k| parent[k].is_some_and(|p| p >= k)) {
        return Err(Error::format("glTF", "skin joints are not listed parents first"));
    }
    Ok(parent)
}

/// The animation's keys per joint: its times (the longest input), translations and rotations.
struct Tracks {
    times: Vec<f32>,
    translation: Vec<Option<(Vec<f32>, Vec<Vec3>)>>,
    rotation: Vec<Option<(Vec<f32>, Vec<Quat>)>>,
}

fn read_tracks(anim: &::gltf::Animation, joints: &[::gltf::Node], blob: &[u8]) -> Result<Tracks> {
    let index_of = |node: usize| joints.iter().position(|j| j.index() == node);
    let n = joints.len();
    let get = |b: ::gltf::Buffer| if matches!(b.source(), ::gltf::buffer::Source::Bin) { Some(blob) } else { None };
    let mut times: Vec<f32> = Vec::new();
    let mut tracks_t: Vec<Option<(Vec<f32>, Vec<Vec3>)>> = vec![None; n];
    let mut tracks_r: Vec<Option<(Vec<f32>, Vec<Quat>)>> = vec![None; n];
    for ch in anim.channels() {
        let Some(k) = index_of(ch.target().node().index()) else { continue };
        let r = ch.reader(get);
        let input: Vec<f32> =
            r.read_inputs().ok_or_else(|| Error::format("glTF", "an animation sampler has no input"))?.collect();
        if input.len() > times.len() {
            times = input.clone();
        }
        match r.read_outputs() {
            Some(::gltf::animation::util::ReadOutputs::Translations(t)) => {
                tracks_t[k] = Some((input, t.map(Vec3::from_array).collect()))
            }
            Some(::gltf::animation::util::ReadOutputs::Rotations(q)) => {
                tracks_r[k] = Some((input, q.into_f32().map(Quat::from_array).collect()))
            }
            _ => {}
        }
    }
    Ok(Tracks { times, translation: tracks_t, rotation: tracks_r })
}

/// The bind pose from the nodes' own transforms: joint positions, leaf ends and the soles the
/// extras carry. Returns each joint's bind world matrix.
fn bind_pose(m: &mut Motion, joints: &[::gltf::Node], rest: &[(Vec3, Quat)]) -> Vec<Mat4> {
    let (n, parent) = (joints.len(), m.parent.clone());
    let mut bind_w: Vec<Mat4> = Vec::with_capacity(n);
    for k in 0..n {
        let local = Mat4::from_rotation_translation(rest[k].1, rest[k].0);
        bind_w.push(match parent[k] {
            Some(p) => bind_w[p] * local,
            None => local,
        });
    }
    m.bind = bind_w.iter().map(|w| w.w_axis.truncate()).collect();
    for (k, j) in joints.iter().enumerate() {
        let end = j
            .children()
            .find(|c| c.name().is_some_and(|nm| nm.ends_with("_end")))
            .map(|c| bind_w[k].transform_point3(Vec3::from_array(c.transform().decomposed().0)));
        m.end.push(end);
        let sole =
            j.extras().as_ref().and_then(|e| serde_json::from_str::<serde_json::Value>(e.get()).ok()).and_then(|v| {
                let s = v.get("actorkit")?.get("sole")?.as_array()?.clone();
                let p = |i: usize| -> Option<Vec3> {
                    let a = s.get(i)?.as_array()?;
                    Some(Vec3::new(a.first()?.as_f64()? as f32, a.get(1)?.as_f64()? as f32, a.get(2)?.as_f64()? as f32))
                };
                Some([p(0)?, p(1)?])
            });
        m.sole.push(sole);
    }
    bind_w
}

/// Every key time's world positions, rotations from the bind pose and local rotations from rest.
fn sample_frames(m: &mut Motion, tracks: &Tracks, rest: &[(Vec3, Quat)], bind_w: &[Mat4]) {
    let (n, parent) = (rest.len(), m.parent.clone());
    let (times, tracks_t, tracks_r) = (&tracks.times, &tracks.translation, &tracks.rotation);
    let sample_at = |ts: &[f32], t: f32| -> (usize, usize, f32) {
        let b = ts.partition_point(|&x| x <= t).min(ts.len() - 1);
        let a = b.saturating_sub(1);
        let s = if ts[b] > ts[a] { ((t - ts[a]) / (ts[b] - ts[a])).clamp(0.0, 1.0) } else { 0.0 };
        (a, b, s)
    };
    for &t in times {
        let mut world: Vec<Mat4> = Vec::with_capacity(n);
        let mut locals = Vec::with_capacity(n);
        for k in 0..n {
            let tr = tracks_t[k]
                .as_ref()
                .map(|(ts, v)| {
                    let (a, b, s) = sample_at(ts, t);
                    v[a].lerp(v[b], s)
                })
                .unwrap_or(rest[k].0);
            let rot = tracks_r[k]
                .as_ref()
                .map(|(ts, v)| {
                    let (a, b, s) = sample_at(ts, t);
                    v[a].slerp(v[b], s)
                })
                .unwrap_or(rest[k].1);
            locals.push(rest[k].1.inverse() * rot);
            let local = Mat4::from_rotation_translation(rot, tr);
            world.push(match parent[k] {
                Some(p) => world[p] * local,
                None => local,
            });
        }
        m.world.push(world.iter().map(|w| w.w_axis.truncate()).collect());
        m.rot.push((0..n).map(|k| Quat::from_mat4(&(world[k] * bind_w[k].inverse())).normalize()).collect());
        m.local.push(locals);
    }
}

/// The anatomy an actorkit glb carries in its joints' extras.
fn anatomy(joints: &[::gltf::Node], names: &[String], parent: &[Option<usize>], bind: &[Vec3]) -> Option<Body> {
    let mut p = Parts { names: names.to_vec(), parent: parent.to_vec(), bind: bind.to_vec(), ..Default::default() };
    for j in joints {
        let v: serde_json::Value = serde_json::from_str(j.extras().as_ref()?.get()).ok()?;
        let a = v.get("actorkit")?;
        let kind: JointKind = serde_json::from_value(a.get("kind")?.clone()).ok()?;
        let side = match a.get("side")?.as_str()? {
            "left" => Side::Left,
            "right" => Side::Right,
            _ => Side::Center,
        };
        let limits: Limits = serde_json::from_value(a.get("limits")?.clone()).ok()?;
        let r: Vec<f32> = serde_json::from_value(a.get("rest")?.clone()).ok()?;
        let q: [f32; 4] = serde_json::from_value(a.get("rest_world")?.clone()).ok()?;
        let fr = a.get("frame")?;
        let v3 = |k: &str| -> Option<Vec3> {
            let x: [f32; 3] = serde_json::from_value(fr.get(k)?.clone()).ok()?;
            Some(Vec3::from_array(x))
        };
        p.kinds.push(kind);
        p.sides.push(side);
        p.limits.push(limits);
        p.rest.push(Angles { bend: *r.first()?, askew: *r.get(1)?, roll: *r.get(2)? });
        p.rest_world.push(Quat::from_array(q));
        p.frames.push(Frame {
            bend: v3("bend")?,
            askew: v3("askew")?,
            roll: v3("roll")?,
            bend_first: fr.get("bend_first")?.as_bool()?,
        });
    }
    Some(Body::from_parts(p))
}
