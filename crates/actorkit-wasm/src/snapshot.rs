//! Sessions and scene actors across threads: the studio's Web Worker imports and rigs (seconds
//! for a large model) and makes a scene actor's gaits; the page takes the finished rig as bytes
//! and only draws and edits. Clips cross one by one in the project file's form (docs/project.md).

use super::{err, parse, Out, Session, Stage};
use actorkit::import;
use actorkit::project;
use actorkit::rig::{Rig, RigOptions};
use actorkit::scene::animate::Gaits;
use actorkit::scene::format;
use actorkit::scene::stage::Mover;
use actorkit::Model;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// What a Session is made of besides its clips: the model as read, the options it was rigged
/// with and the rig. JSON (serde_json round-trips every f32 exactly), so nothing is rigged twice.
#[derive(Serialize, Deserialize)]
struct Snapshot {
    file: String,
    model: Model,
    opts: RigOptions,
    rig: Rig,
}

#[wasm_bindgen]
impl Session {
    /// [`Session::open`] that names each step as it starts (`reading`, then the rig's steps) by
    /// calling `progress(step)`: the worker posts them to the page.
    pub fn open_reporting(
        name: &str,
        bytes: &[u8],
        companion_names: Vec<String>,
        companion_lengths: Vec<u32>,
        companion_bytes: &[u8],
        progress: &js_sys::Function,
    ) -> Out<Session> {
        let mut say = |step: &str| {
            // A progress display that fails must not stop the work.
            let _ = progress.call1(&JsValue::NULL, &JsValue::from_str(step));
        };
        say("reading");
        let model = Session::read(name, bytes, &companion_names, &companion_lengths, companion_bytes)?;
        let opts = RigOptions::default();
        let rig =
            actorkit::rig::rig_reporting(model.clone(), &opts, &mut say).map_err(|e| err(format!("{name}: {e}")))?;
        Ok(Session::from_rig(name, model, opts, rig))
    }

    /// The model, rig options and rig as bytes for [`Session::restore`] (the clips stay here).
    pub fn snapshot(&self) -> Out<Vec<u8>> {
        let s = Snapshot {
            file: self.file.clone(),
            model: self.model.clone(),
            opts: self.opts.clone(),
            rig: self.rig.clone(),
        };
        serde_json::to_vec(&s).map_err(err)
    }

    /// A Session from [`Session::snapshot`] bytes, rigged already; no clips.
    pub fn restore(bytes: &[u8]) -> Out<Session> {
        let s: Snapshot = serde_json::from_slice(bytes).map_err(|e| err(format!("session snapshot: {e}")))?;
        Ok(Session::from_rig(&s.file, s.model, s.opts, s.rig))
    }

    /// Takes another rig of this model (re-rigged elsewhere, as snapshot bytes), carrying the
    /// clips over by joint name as [`Session::rerig`] does; returns the dropped ones' messages.
    pub fn adopt(&mut self, bytes: &[u8]) -> Out<String> {
        let next = Session::restore(bytes)?;
        Ok(serde_json::json!(self.replace_rig(next)).to_string())
    }

    /// Replaces the clips by a project file's, on this rig (its rig options are not applied).
    pub fn set_clips(&mut self, project_text: &str) -> Out<()> {
        let v = parse(project_text, "project")?;
        self.clips = project::clips(&self.body, &v).map_err(err)?;
        self.baked = vec![None; self.clips.len()];
        Ok(())
    }

    /// The rig options of a project file, as [`Session::rerig`] takes them (JSON); equal
    /// options give equal text, so the studio keys the rigs it has made by it.
    pub fn project_options(text: &str) -> Out<String> {
        let v = parse(text, "project")?;
        Ok(options_json(&project::header(&v).map_err(err)?.1))
    }

    /// This session's rig options, as [`Session::project_options`] gives them.
    pub fn options(&self) -> String {
        options_json(&self.opts)
    }

    /// Clip `i` in the project file's form.
    pub fn clip_json(&self, i: usize) -> Out<String> {
        Ok(project::clip_to_json(&self.body, self.clip(i)?).to_string())
    }

    /// Appends a clip given in the project file's form; returns its index.
    pub fn add_clip_json(&mut self, text: &str) -> Out<usize> {
        let c = project::clip_from_json(&self.body, &parse(text, "clip")?, "clip").map_err(err)?;
        self.clips.push(c);
        self.baked.push(None);
        Ok(self.clips.len() - 1)
    }
}

fn options_json(o: &RigOptions) -> String {
    let limits = o.profile.as_ref().map(|p| serde_json::to_value(p).unwrap_or_default());
    serde_json::json!({"root": o.root, "height": o.height, "limits": limits, "metric": o.metric}).to_string()
}

impl Session {
    /// Reads a model file with the files it refers to (names, lengths, their bytes in a row).
    pub(crate) fn read(
        name: &str,
        bytes: &[u8],
        companion_names: &[String],
        companion_lengths: &[u32],
        companion_bytes: &[u8],
    ) -> Out<Model> {
        let format = import::Format::from_file_name(name)
            .ok_or_else(|| err(format!("{name}: unknown model format (expected .3ds, .prj, .obj, .gltf or .glb)")))?;
        let mut files = Vec::new();
        let mut at = 0usize;
        for (n, len) in companion_names.iter().zip(companion_lengths) {
            let end = at.checked_add(*len as usize).filter(|e| *e <= companion_bytes.len());
            let end = end.ok_or_else(|| err(format!("{n}: companion length past the data given")))?;
            files.push((n.clone(), &companion_bytes[at..end]));
            at = end;
        }
        let companion = |rel: &str| -> Option<Vec<u8>> {
            let base = rel.rsplit(['/', '\\']).next().unwrap_or(rel);
            files.iter().find(|(n, _)| n == rel || n.eq_ignore_ascii_case(base)).map(|(_, b)| b.to_vec())
        };
        import::import(format, bytes, &companion).map_err(|e| err(format!("{name}: {e}")))
    }
}

/// A scene's cast member made elsewhere: its model and height (the cast's key), its rig and a
/// biped's gaits.
#[derive(Serialize, Deserialize)]
struct Member {
    model: String,
    height: Option<f32>,
    rig: Rig,
    gaits: Option<Gaits>,
}

#[wasm_bindgen]
impl Stage {
    /// The actors' models a scene (JSON text) needs that are not rigged yet, as
    /// `[[model, height or null]]`: the studio has the worker make them first.
    pub fn missing(&self, text: &str) -> Out<String> {
        let sc = format::parse(text).map_err(err)?;
        Ok(serde_json::json!(self.cast.missing(&sc)).to_string())
    }

    /// Rigs a model for scenes at a height (a biped's gaits too) and gives it as bytes for
    /// [`Stage::add_member`] on another thread's Stage.
    pub fn member_snapshot(&mut self, model: &str, height: Option<f32>) -> Out<Vec<u8>> {
        let files = &self.files;
        let i = self.cast.prepare(model, height, &mut |name| Stage::load(files, name)).map_err(err)?;
        let m = &self.cast.members[i];
        let gaits = match &m.mover {
            Mover::Biped { gaits, .. } => gaits.as_deref().cloned(),
            Mover::Legged(_) => None,
        };
        let out = Member { model: m.model.clone(), height: m.height, rig: m.rig.clone(), gaits };
        serde_json::to_vec(&out).map_err(err)
    }

    /// How many actor-frames staging this scene would animate (the actors whose bodies are not
    /// made yet): the studio has the worker make them when they are many. 0 when the scene
    /// cannot be staged yet (its models not rigged, or an error staging says).
    pub fn unmade(&mut self, text: &str) -> u32 {
        let Ok(sc) = format::parse(text) else { return 0 };
        if !self.cast.missing(&sc).is_empty() {
            return 0;
        }
        let fps = sc.fps;
        let Ok(st) = self.stage_scene(sc) else {
            return 0;
        };
        let keys = super::stage::actor_keys(text);
        let made = |k: &String| self.bodies.iter().any(|(b, f, _)| b == k && *f == fps);
        (st.schedules.iter().zip(&keys))
            .filter(|(_, k)| !made(k))
            .map(|(s, _)| (s.end() * fps).ceil().min(actorkit::clip::MAX_FRAMES as f32) as u32 + 1)
            .sum()
    }

    /// The bodies made so far, as bytes for [`Stage::add_bodies`] on another thread's Stage.
    pub fn bodies_snapshot(&self) -> Vec<u8> {
        bodies::write(&self.bodies)
    }

    /// Takes bodies made elsewhere: the scenes they were made for stage without animating them.
    pub fn add_bodies(&mut self, bytes: &[u8]) -> Out<()> {
        let more =
            bodies::read(bytes).ok_or_else(|| err("scene bodies: the bytes end early or hold more than they say"))?;
        for b in more {
            self.bodies.retain(|(k, f, _)| !(k == &b.0 && *f == b.1));
            self.bodies.push(b);
        }
        Ok(())
    }

    /// Takes a member made by [`Stage::member_snapshot`]; scenes naming it stage without rigging.
    pub fn add_member(&mut self, bytes: &[u8]) -> Out<()> {
        let m: Member = serde_json::from_slice(bytes).map_err(|e| err(format!("cast member: {e}")))?;
        self.cast.adopt(&m.model, m.height, m.rig, m.gaits).map_err(err)?;
        self.bodies.clear();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    const SCENE: &str = include_str!("../../../examples/reconstruction.json");

    #[test]
    fn a_restored_session_is_the_same_rig_and_takes_clips_made_elsewhere() {
        let mut made = Session::new().unwrap();
        let mut page = Session::restore(&made.snapshot().unwrap()).unwrap();
        assert_eq!(page.report(), made.report());
        let rest = made.rest_pose();
        assert_eq!(page.pose_matrices(&rest).unwrap(), made.pose_matrices(&rest).unwrap());
        // A walk made on one side, handed over as JSON (the project's degrees), plays the same on
        // the other to within float rounding.
        let v: Value = serde_json::from_str(&made.generate(r#"{"spec": "walk", "seconds": 3}"#).unwrap()).unwrap();
        let i = v["index"].as_u64().unwrap() as usize;
        assert_eq!(i, 0);
        assert_eq!(page.add_clip_json(&made.clip_json(i).unwrap()).unwrap(), 0);
        let (a, b) = (page.play_matrices(0, 45.0).unwrap(), made.play_matrices(0, 45.0).unwrap());
        assert_eq!(a.len(), b.len());
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max);
        assert!(worst < 1e-5, "the handed-over walk differs by {worst}");
        // An export from a third session given the project's clips holds the same animation.
        let mut writer = Session::restore(&page.snapshot().unwrap()).unwrap();
        writer.set_clips(&page.project()).unwrap();
        let (w, p) = (writer.export_glb().unwrap(), page.export_glb().unwrap());
        assert_eq!(w.len(), p.len(), "the glb written elsewhere has another size");
        assert_eq!(writer.play_matrices(0, 60.0).unwrap().len(), page.play_matrices(0, 60.0).unwrap().len());
    }

    #[test]
    fn adopting_a_rig_made_elsewhere_carries_the_clips_as_a_rerig_does() {
        let mut here = Session::new().unwrap();
        here.add_clip("mine", 30.0).unwrap();
        let mut there = Session::restore(&here.snapshot().unwrap()).unwrap();
        there.rerig(r#"{"height": 1.5}"#).unwrap();
        assert_ne!(there.options(), here.options());
        let dropped: Value = serde_json::from_str(&here.adopt(&there.snapshot().unwrap()).unwrap()).unwrap();
        assert_eq!(dropped, serde_json::json!([]));
        assert_eq!(here.options(), there.options());
        assert_eq!(here.report(), there.report());
        let clips: Value = serde_json::from_str(&here.clips()).unwrap();
        assert_eq!(clips[0]["name"], "mine");
        // The project's options read back as the session's own.
        assert_eq!(Session::project_options(&here.project()).unwrap(), here.options());
    }

    #[test]
    fn bodies_made_on_one_stage_stage_on_another_without_animating() {
        let mut worker = Stage::new();
        worker.set_scene(SCENE).unwrap();
        let bodies = worker.bodies_snapshot();
        let mut page = Stage::new();
        page.add_member(&worker.member_snapshot("mannequin.3ds", None).unwrap()).unwrap();
        let frames = page.unmade(SCENE);
        assert!(frames > 600, "the example's two actors: {frames} actor-frames to animate");
        page.add_bodies(&bodies).unwrap();
        assert_eq!(page.unmade(SCENE), 0);
        page.set_scene(SCENE).unwrap();
        for actor in 0..2 {
            assert_eq!(page.matrices(actor, 5.0).unwrap(), worker.matrices(actor, 5.0).unwrap());
        }
    }

    #[test]
    fn a_cast_member_made_on_one_stage_stages_on_another_without_rigging() {
        let mut worker = Stage::new();
        let bytes = worker.member_snapshot("mannequin.3ds", None).unwrap();
        let mut page = Stage::new();
        assert_eq!(page.missing(SCENE).unwrap(), r#"[["mannequin.3ds",null]]"#);
        page.add_member(&bytes).unwrap();
        assert_eq!(page.missing(SCENE).unwrap(), "[]");
        page.set_scene(SCENE).unwrap();
        let mut fresh = Stage::new();
        fresh.set_scene(SCENE).unwrap();
        assert_eq!(page.report(0.05).unwrap(), fresh.report(0.05).unwrap());
        assert_eq!(page.matrices(1, 4.0).unwrap(), fresh.matrices(1, 4.0).unwrap());
    }
}

/// Bodies as bytes: JSON would be 4× larger and take 50 ms to read for eight actors walking 40 s.
/// Little-endian: a count; per body its key, rate and name, frames and joints, then per frame the
/// root and every joint's three angles (f32) and the feet (u32).
mod bodies {
    use actorkit::clip::Feet;
    use actorkit::glam::Vec3;
    use actorkit::motion::bake::Baked;
    use actorkit::pose::Pose;
    use actorkit::rig::anatomy::Angles;

    type Made = (String, f32, Baked);

    pub fn write(bodies: &[Made]) -> Vec<u8> {
        let mut out = Vec::new();
        let u32s = |out: &mut Vec<u8>, v: u32| out.extend_from_slice(&v.to_le_bytes());
        let f32s = |out: &mut Vec<u8>, v: f32| out.extend_from_slice(&v.to_le_bytes());
        u32s(&mut out, bodies.len() as u32);
        for (key, fps, b) in bodies {
            for text in [key, &b.name] {
                u32s(&mut out, text.len() as u32);
                out.extend_from_slice(text.as_bytes());
            }
            f32s(&mut out, *fps);
            f32s(&mut out, b.fps);
            let joints = b.poses.first().map_or(0, |p| p.angles.len());
            u32s(&mut out, b.poses.len() as u32);
            u32s(&mut out, joints as u32);
            for p in &b.poses {
                p.root.to_array().into_iter().for_each(|v| f32s(&mut out, v));
                for a in p.angles.iter().chain(std::iter::repeat(&Angles::default())).take(joints) {
                    [a.bend, a.askew, a.roll].into_iter().for_each(|v| f32s(&mut out, v));
                }
            }
            for f in 0..b.poses.len() {
                u32s(&mut out, b.contact.get(f).map_or(0, |c| c.0));
            }
        }
        out
    }

    /// Reads the bytes front to back; every read checks what is left.
    struct Reader<'a> {
        bytes: &'a [u8],
        at: usize,
    }

    impl<'a> Reader<'a> {
        fn take(&mut self, n: usize) -> Option<&'a [u8]> {
            let s = self.bytes.get(self.at..self.at.checked_add(n)?)?;
            self.at += n;
            Some(s)
        }
        fn u32(&mut self) -> Option<u32> {
            Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
        }
        fn text(&mut self) -> Option<String> {
            let n = self.u32()? as usize;
            String::from_utf8(self.take(n)?.to_vec()).ok()
        }
    }

    fn f32s(data: &[u8]) -> impl Iterator<Item = f32> + '_ {
        data.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
    }

    /// None when the bytes end early or say more than they hold (nothing is sized beyond them).
    pub fn read(bytes: &[u8]) -> Option<Vec<Made>> {
        let mut r = Reader { bytes, at: 0 };
        let count = r.u32()? as usize;
        let mut out = Vec::with_capacity(count.min(bytes.len() / 24));
        for _ in 0..count {
            let (key, name) = (r.text()?, r.text()?);
            let (fps, rate) = (f32::from_bits(r.u32()?), f32::from_bits(r.u32()?));
            let (frames, joints) = (r.u32()? as usize, r.u32()? as usize);
            let floats = frames.checked_mul(joints.checked_mul(3)?.checked_add(3)?)?;
            let mut vals = f32s(r.take(floats.checked_mul(4)?)?);
            let mut poses = Vec::with_capacity(frames);
            for _ in 0..frames {
                let root = Vec3::new(vals.next()?, vals.next()?, vals.next()?);
                let angles = (0..joints)
                    .map(|_| Some(Angles { bend: vals.next()?, askew: vals.next()?, roll: vals.next()? }))
                    .collect::<Option<Vec<_>>>()?;
                poses.push(Pose { root, angles });
            }
            let contact = r
                .take(frames.checked_mul(4)?)?
                .chunks_exact(4)
                .map(|c| Feet(u32::from_le_bytes([c[0], c[1], c[2], c[3]])))
                .collect();
            out.push((key, fps, Baked { name, fps: rate, poses, contact }));
        }
        Some(out)
    }
}
