//! The project file: which model, how it was rigged, and the clips made for it (JSON, versioned).
//! The studio autosaves it, keeps it on its undo stack and exports it; opening it restores a session.
//!
//! Angles are in degrees as the rig report gives them (bend + `bend_zero`, so an ankle reads 90 at
//! neutral), keyed by joint name, so a file stays readable and survives a re-rig that keeps names.
//! See docs/project.md.

use crate::clip::{Clip, Feet, Interp, Key};
use crate::pose::{Body, Pose};
use crate::rig::anatomy::{Angles, Profile};
use crate::rig::RigOptions;
use crate::{Error, Result};
use glam::Vec3;
use serde_json::{json, Map, Value};

pub const VERSION: u64 = 1;

#[derive(Debug, Clone)]
pub struct Project {
    /// The model's file name (the studio finds the bytes by it; the bundled actor is "mannequin.3ds").
    pub model: String,
    pub rig: RigOptions,
    pub clips: Vec<Clip>,
}

fn r5(v: f32) -> f64 {
    (v as f64 * 1e5).round() / 1e5
}

fn bad(what: &str) -> Error {
    Error::Input(format!("project: {what}"))
}

/// One joint's angles as the report's degrees.
fn angles_to_json(body: &Body, j: usize, a: Angles) -> Value {
    json!([r5(a.bend.to_degrees() + body.limits[j].bend_zero), r5(a.askew.to_degrees()), r5(a.roll.to_degrees())])
}

fn angles_from_json(body: &Body, j: usize, v: &Value, at: &str) -> Result<Angles> {
    let n = |i: usize| v.get(i).and_then(Value::as_f64).filter(|x| x.is_finite()).map(|x| x as f32);
    match (v.as_array().map(Vec::len), n(0), n(1), n(2)) {
        (Some(3), Some(b), Some(a), Some(r)) => Ok(Angles {
            bend: (b - body.limits[j].bend_zero).to_radians(),
            askew: a.to_radians(),
            roll: r.to_radians(),
        }),
        _ => Err(bad(&format!("{at}: expected [bend, askew, roll] in degrees"))),
    }
}

fn vec3(v: &Value, at: &str) -> Result<Vec3> {
    let n = |i: usize| v.get(i).and_then(Value::as_f64).filter(|x| x.is_finite()).map(|x| x as f32);
    match (v.as_array().map(Vec::len), n(0), n(1), n(2)) {
        (Some(3), Some(x), Some(y), Some(z)) => Ok(Vec3::new(x, y, z)),
        _ => Err(bad(&format!("{at}: expected [x, y, z] in metres"))),
    }
}

/// A pose: `{"root": [x, y, z], "joints": {"name": [bend, askew, roll]}}`.
pub fn pose_to_json(body: &Body, pose: &Pose) -> Value {
    let mut joints = Map::new();
    for j in 0..body.len() {
        joints.insert(body.names[j].clone(), angles_to_json(body, j, pose.angles[j]));
    }
    json!({"root": [r5(pose.root.x), r5(pose.root.y), r5(pose.root.z)], "joints": joints})
}

/// Reads a pose; a joint the JSON leaves out keeps its rest angles, an unknown one is an error.
/// Nothing is clamped here: edits clamp and say what they clamped.
pub fn pose_from_json(body: &Body, v: &Value, at: &str) -> Result<Pose> {
    let mut pose = body.rest_pose();
    if let Some(r) = v.get("root") {
        pose.root = vec3(r, &format!("{at}.root"))?;
    }
    if let Some(js) = v.get("joints") {
        let js = js.as_object().ok_or_else(|| bad(&format!("{at}.joints: expected an object")))?;
        for (name, a) in js {
            let j = body.find(name).ok_or_else(|| bad(&format!("{at}.joints: no joint \"{name}\" in this rig")))?;
            pose.angles[j] = angles_from_json(body, j, a, &format!("{at}.joints.{name}"))?;
        }
    }
    Ok(pose)
}

pub fn clip_to_json(body: &Body, clip: &Clip) -> Value {
    // One boolean per foot: a biped's [left, right], else as many as the clip plants.
    let feet = crate::motion::edit::feet_used(clip);
    let keys: Vec<Value> = clip
        .keys
        .iter()
        .map(|k| {
            let mut o = pose_to_json(body, &k.pose);
            o["frame"] = json!(k.frame);
            o["contact"] = json!(k.contact.to_vec(feet));
            o
        })
        .collect();
    json!({
        "name": clip.name,
        "fps": clip.fps,
        "interp": clip.interp.as_str(),
        "planted": clip.planted,
        "keys": keys,
    })
}

/// `[true, false, ...]` → the feet planted.
fn feet_from_json(v: &Value) -> Option<Feet> {
    let list = v.as_array().filter(|l| l.len() <= Feet::MAX)?;
    list.iter().enumerate().try_fold(Feet::NONE, |f, (k, d)| Some(f.with(k, d.as_bool()?)))
}

pub fn clip_from_json(body: &Body, v: &Value, at: &str) -> Result<Clip> {
    let name = v.get("name").and_then(Value::as_str).unwrap_or("clip");
    let fps = v.get("fps").and_then(Value::as_f64).unwrap_or(30.0) as f32;
    if !(1.0..=1000.0).contains(&fps) {
        return Err(bad(&format!("{at}.fps: {fps} is not a frame rate (1 to 1000)")));
    }
    let mut clip = Clip::new(name, fps);
    if let Some(i) = v.get("interp") {
        let s = i.as_str().unwrap_or("");
        clip.interp =
            Interp::parse(s).ok_or_else(|| bad(&format!("{at}.interp: \"{s}\" is not linear, slerp or cubic")))?;
    }
    clip.planted = v.get("planted").and_then(Value::as_bool).unwrap_or(false);
    let keys = v.get("keys").and_then(Value::as_array).ok_or_else(|| bad(&format!("{at}.keys: expected an array")))?;
    for (i, k) in keys.iter().enumerate() {
        let kat = format!("{at}.keys[{i}]");
        let frame =
            k.get("frame").and_then(Value::as_u64).filter(|f| *f <= crate::clip::MAX_FRAMES as u64).ok_or_else(
                || bad(&format!("{kat}.frame: expected a frame number up to {}", crate::clip::MAX_FRAMES)),
            )? as u32;
        let contact = match k.get("contact") {
            None => Feet::NONE,
            Some(c) => feet_from_json(c).ok_or_else(|| {
                bad(&format!(
                    "{kat}.contact: expected one boolean per foot ([left, right] for a biped), at most {}",
                    Feet::MAX
                ))
            })?,
        };
        let pose = pose_from_json(body, k, &kat)?;
        if clip.keys.last().is_some_and(|last| last.frame >= frame) {
            return Err(bad(&format!("{kat}.frame: keys must be in increasing frame order")));
        }
        clip.keys.push(Key { frame, pose, contact });
    }
    Ok(clip)
}

pub fn to_json(body: &Body, p: &Project) -> Value {
    let mut rig = Map::new();
    if let Some(r) = &p.rig.root {
        rig.insert("root".into(), json!(r));
    }
    if let Some(h) = p.rig.height {
        rig.insert("height".into(), json!(h));
    }
    if let Some(prof) = &p.rig.profile {
        rig.insert("limits".into(), serde_json::to_value(prof).unwrap_or(Value::Null));
    }
    if p.rig.metric {
        rig.insert("metric".into(), json!(true));
    }
    json!({
        "version": VERSION,
        "model": p.model,
        "rig": rig,
        "clips": p.clips.iter().map(|c| clip_to_json(body, c)).collect::<Vec<_>>(),
    })
}

/// The model and rig options of a project file, read before the model is rigged.
pub fn header(v: &Value) -> Result<(String, RigOptions)> {
    match v.get("version").and_then(Value::as_u64) {
        Some(VERSION) => {}
        Some(n) => return Err(bad(&format!("version {n} is not supported (this build reads version {VERSION})"))),
        None => return Err(bad("no \"version\": is this an actorkit project file?")),
    }
    if let Some(o) = v.as_object() {
        if let Some(k) = o.keys().find(|k| !["version", "model", "rig", "clips"].contains(&k.as_str())) {
            return Err(bad(&format!("unknown field \"{k}\"")));
        }
    }
    let model = v.get("model").and_then(Value::as_str).ok_or_else(|| bad("\"model\": expected a file name"))?;
    let mut opts = RigOptions::default();
    if let Some(r) = v.get("rig") {
        opts.root = r.get("root").and_then(Value::as_str).map(String::from);
        opts.height = r.get("height").and_then(Value::as_f64).map(|h| h as f32);
        opts.metric = r.get("metric").and_then(Value::as_bool).unwrap_or(false);
        if let Some(l) = r.get("limits") {
            opts.profile = Some(Profile::from_json(&l.to_string())?);
        }
    }
    Ok((model.into(), opts))
}

/// The clips of a project file, for the body its header rigged.
pub fn clips(body: &Body, v: &Value) -> Result<Vec<Clip>> {
    let cs = v.get("clips").and_then(Value::as_array).ok_or_else(|| bad("\"clips\": expected an array"))?;
    cs.iter().enumerate().map(|(i, c)| clip_from_json(body, c, &format!("clips[{i}]"))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::{rig_owned, RigOptions};

    fn body() -> Body {
        let m = crate::import::import(crate::import::Format::Tds, &crate::mannequin::tds_bytes(), &|_| None).unwrap();
        Body::new(&rig_owned(m, &RigOptions::default()).unwrap())
    }

    #[test]
    fn ankle_reads_ninety_at_neutral_and_round_trips() {
        let b = body();
        let ankle = b.names.iter().position(|n| n.contains("ankle") || n.contains("foot")).unwrap();
        let mut p = b.rest_pose();
        p.angles[ankle] = Angles { bend: 0.0, askew: 0.0, roll: 0.0 };
        let v = pose_to_json(&b, &p);
        assert_eq!(v["joints"][&b.names[ankle]][0].as_f64().unwrap(), 90.0);
        let back = pose_from_json(&b, &v, "pose").unwrap();
        assert!((back.angles[ankle].bend).abs() < 1e-6);
    }

    #[test]
    fn project_round_trip_keeps_keys() {
        let b = body();
        let mut c = Clip::new("mine", 30.0);
        let mut p = b.rest_pose();
        p.angles[1].bend = 0.3;
        c.keys.push(Key { frame: 0, pose: b.rest_pose(), contact: [true, false].into() });
        c.keys.push(Key { frame: 12, pose: p, contact: Feet::NONE });
        let proj = Project { model: "mannequin.3ds".into(), rig: RigOptions::default(), clips: vec![c.clone()] };
        let v = to_json(&b, &proj);
        let (model, _) = header(&v).unwrap();
        assert_eq!(model, "mannequin.3ds");
        let back = clips(&b, &v).unwrap();
        assert_eq!(back[0].keys.len(), 2);
        assert_eq!(back[0].keys[1].frame, 12);
        assert!((back[0].keys[1].pose.angles[1].bend - 0.3).abs() < 1e-5);
        assert_eq!(back[0].keys[0].contact, Feet::from([true, false]));
    }

    #[test]
    fn bad_files_say_where() {
        let b = body();
        let e = header(&json!({"version": 2, "model": "x"})).unwrap_err().to_string();
        assert!(e.contains("version 2"), "{e}");
        let e = header(&json!({"version": 1, "model": "x", "extra": 1})).unwrap_err().to_string();
        assert!(e.contains("unknown field \"extra\""), "{e}");
        let v = json!({"clips": [{"keys": [{"frame": 0, "joints": {"nope": [0, 0, 0]}}]}]});
        let e = clips(&b, &v).unwrap_err().to_string();
        assert!(e.contains("clips[0].keys[0].joints") && e.contains("nope"), "{e}");
        let v = json!({"clips": [{"keys": [{"frame": 5}, {"frame": 5}]}]});
        assert!(clips(&b, &v).unwrap_err().to_string().contains("increasing"));
    }
}
