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
