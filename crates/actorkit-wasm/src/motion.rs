//! The Session's motions: made as `actorkit animate` makes them, measured, exported.

use super::{clamps_json, err, parse, Out, Session};
use actorkit::clip::Interp;
use actorkit::export::{bvh, gltf};
use actorkit::motion::bake::Baked;
use actorkit::motion::{gait, measure, measure_legs, retarget, spec};
use serde_json::{json, Value};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Session {
    /// Makes a motion as `actorkit animate --motion` does: `{"spec": "walk" | "walk,run" |
    /// "walk:60+run:40", "seconds", "fps", "interp", "amplitude": [[name, t]], "inbetweens"}`;
    /// `@NAME` in the spec is this session's clip of that name (`@capture:50+walk:50`).
    /// Appends it as a new clip; returns `{index, transitions, clamps}`.
    pub fn generate(&mut self, request_json: &str) -> Out<String> {
        let v = parse(request_json, "motion request")?;
        if self.human.is_none() && self.legged.is_none() {
            return Err(err(self.no_gait.clone()));
        }
        let num = |k: &str, d: f64| v.get(k).and_then(Value::as_f64).unwrap_or(d) as f32;
        let interp = v.get("interp").and_then(Value::as_str).unwrap_or("linear");
        let req = spec::Request {
            spec: v.get("spec").and_then(Value::as_str).unwrap_or("walk").into(),
            options: gait::Options { fps: num("fps", 30.0), seconds: num("seconds", 6.0), key_every: 2 },
            interp: Interp::parse(interp).ok_or_else(|| err(format!("\"{interp}\": use linear, slerp or cubic")))?,
            amplitude: v
                .get("amplitude")
                .and_then(Value::as_array)
                .map(|a| {
                    a.iter()
                        .filter_map(|p| Some((p.get(0)?.as_str()?.to_string(), p.get(1)?.as_f64()? as f32)))
                        .collect()
                })
                .unwrap_or_default(),
            inbetweens: v.get("inbetweens").and_then(Value::as_u64).map(|n| n.min(1000) as u32),
        };
        if !(req.options.seconds > 0.0 && req.options.seconds <= 600.0) {
            return Err(err(format!("{} s: a motion lasts more than 0 and at most 600 s", req.options.seconds)));
        }
        let made = match (&self.human, &self.legged) {
            (Some(h), _) => spec::make_using(h, &req, &self.clips),
            (_, Some(g)) => spec::make_legged(g, &req, &self.clips),
            _ => unreachable!("checked above"),
        }
        .map_err(err)?;
        self.clips.push(made.clip);
        self.baked.push(None);
        Ok(json!({
            "index": self.clips.len() - 1,
            "transitions": made.transitions.iter().map(|t| json!({"at": t.at, "target": t.target, "frames": t.frames})).collect::<Vec<_>>(),
            "clamps": clamps_json(&made.clamps),
        })
        .to_string())
    }

    /// Measurements of the clip as played (foot slip, knee peak, cadence, speed, limit violations);
    /// `null` fields where the rig has no legs to measure.
    pub fn measure(&mut self, i: usize) -> Out<String> {
        let body = self.body.clone();
        let (human, many) = (self.human.clone(), self.legged.clone());
        let b = self.baked(i)?;
        let violations = measure::violations(&body, &b.poses);
        Ok(match (&human, &many) {
            (Some(h), _) => measure::measure(&measure::track(h, b)).to_json(Some(violations)),
            (_, Some(g)) => {
                let names: Vec<String> = g.legs.iter().map(|l| g.body.names[l.upper].clone()).collect();
                measure_legs::measure(g, &b.poses, b.fps).to_json(&names, violations)
            }
            _ => json!({"limit_violations": violations}),
        }
        .to_string())
    }

    /// The rigged actor with every clip as an animation (glb).
    pub fn export_glb(&mut self) -> Out<Vec<u8>> {
        for i in 0..self.clips.len() {
            self.baked(i)?;
        }
        let clips: Vec<Baked> = self
            .baked
            .iter()
            .zip(&self.clips)
            .filter(|(_, c)| !c.keys.is_empty())
            .filter_map(|(b, _)| b.clone())
            .collect();
        Ok(if clips.is_empty() { gltf::write_glb(&self.rig) } else { gltf::write_glb_animated(&self.rig, &clips) })
    }

    /// Retargets a motion capture (BVH bytes) onto this rig as a new clip (a key every frame,
    /// feet marked down where the capture's are); returns `{index, frames, skipped_t_pose,
    /// matched: [[rig, capture]], left_out, clamps, capture}` (`capture`: the capture's own
    /// measurements at the actor's size).
    /// `map_json`: `{"rig joint": "capture joint"}` pairs that overrule the matching by name
    /// (`{}` for none).
    pub fn retarget(&mut self, name: &str, bytes: &[u8], map_json: &str) -> Out<String> {
        let h = self.human.as_ref().ok_or_else(|| err("a capture goes onto a biped rig (legs, arms and a head)"))?;
        let b = actorkit::import::bvh::read(bytes).map_err(|e| err(format!("{name}: {e}")))?;
        let map = parse(map_json, "capture mapping")?;
        let map: Vec<(String, String)> = (map.as_object().into_iter().flatten())
            .map(|(k, v)| {
                Ok((
                    k.clone(),
                    v.as_str().ok_or_else(|| err(format!("mapping \"{k}\": a capture joint's name")))?.to_string(),
                ))
            })
            .collect::<Out<_>>()?;
        let o = retarget::Options { map, ..Default::default() };
        let r = retarget::retarget(h, &b, &o).map_err(|e| err(format!("{name}: {e}")))?;
        let mut clip = r.clip.clone();
        clip.name = name.rsplit(['/', '\\']).next().unwrap_or(name).trim_end_matches(".bvh").to_string();
        self.clips.push(clip);
        self.baked.push(None);
        Ok(json!({
            "index": self.clips.len() - 1,
            "frames": [r.frames.0, r.frames.1],
            "skipped_t_pose": r.skipped_t_pose,
            "matched": r.mapping.pairs,
            "left_out": r.mapping.left_out,
            "clamps": r.clamps,
            "capture": r.source.to_json(None),
        })
        .to_string())
    }

    /// One clip as BVH.
    pub fn export_bvh(&mut self, i: usize) -> Out<String> {
        let rig = self.rig.clone();
        Ok(bvh::write(&rig, self.baked(i)?))
    }
}
