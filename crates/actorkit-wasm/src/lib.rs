//! The core for the browser: one [`Session`] holds a model, its rig and the clips made for it; the
//! studio calls it for every stage (import, rig, clips, edits, gaits, bake, measurements, export)
//! and only draws. Structured data crosses as JSON strings (the rig report, poses and clips in the
//! project file's form, see docs/project.md); bulk data as typed arrays.

use actorkit::clip::{Clip, Interp, Key};
use actorkit::import::{self, Format};
use actorkit::motion::bake::{bake, Baked};
use actorkit::motion::edit::{self, Clamp};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::legged::{self, Legged};
use actorkit::pose::{Body, Pose};
use actorkit::project::{self, Project};
use actorkit::rig::BodyPlan;
use actorkit::rig::{anatomy::Profile, boundary, rig, Rig, RigOptions};
use actorkit::{glam, Model};
use serde_json::{json, Value};
use wasm_bindgen::prelude::*;

type Out<T> = Result<T, JsError>;

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn parse(text: &str, what: &str) -> Out<Value> {
    serde_json::from_str(text).map_err(|e| err(format!("{what}: {e}")))
}

fn clamps_json(c: &[Clamp]) -> Value {
    json!(c
        .iter()
        .map(|c| json!({"frame": c.frame, "joint": c.joint, "axis": c.axis.as_str(), "by_deg": c.by_deg}))
        .collect::<Vec<_>>())
}

mod motion;
mod snapshot;
mod stage;
pub use stage::Stage;

/// Per part, the column-major matrix that takes its bind-pose vertices to the pose.
/// 16 floats (column-major) per part, then 16 per joint: the rigid placement of each part and
/// each joint's skin matrix (bind → posed), which smooth-skinned parts blend by their weights.
pub(crate) fn part_matrices(rig: &Rig, body: &Body, pose: &Pose) -> Vec<f32> {
    matrices_of(rig, body, &body.fk(pose))
}

/// [`part_matrices`] from the joints' world transforms.
pub(crate) fn matrices_of(rig: &Rig, body: &Body, t: &[actorkit::pose::Transform]) -> Vec<f32> {
    let skin = |j: usize| {
        glam::Mat4::from_rotation_translation(t[j].rot, t[j].pos) * glam::Mat4::from_translation(-body.bind[j])
    };
    let mut out = Vec::with_capacity((rig.parts.len() + t.len()) * 16);
    for p in &rig.parts {
        out.extend_from_slice(&p.joint.map(skin).unwrap_or(glam::Mat4::IDENTITY).to_cols_array());
    }
    for j in 0..t.len() {
        out.extend_from_slice(&skin(j).to_cols_array());
    }
    out
}

/// An error for a frame past the longest motion the core makes.
fn within(frame: u32) -> Out<()> {
    if frame > actorkit::clip::MAX_FRAMES {
        return Err(err(format!("frame {frame} is past the longest motion ({} frames)", actorkit::clip::MAX_FRAMES)));
    }
    Ok(())
}

/// The locomotion numbers (speeds, rates, the live controller's step) as JSON: the studio takes
/// them from the core rather than keeping copies.
#[wasm_bindgen]
pub fn locomotion() -> String {
    actorkit::motion::locomotion::to_json().to_string()
}

/// The bundled default actor's file name (what a project file names when it uses it).
pub const MANNEQUIN: &str = "mannequin.3ds";

#[wasm_bindgen]
pub struct Session {
    file: String,
    model: Model,
    opts: RigOptions,
    rig: Rig,
    body: Body,
    human: Option<Humanoid>,
    /// A body with more than two legs, for its own gaits.
    legged: Option<Legged>,
    /// Why the gaits cannot move this rig ("" when they can), as `Humanoid::new` or
    /// `Legged::new` said it.
    no_gait: String,
    clips: Vec<Clip>,
    /// Each clip as played (planted clips bake their root travel from the feet), made on demand.
    baked: Vec<Option<Baked>>,
}

impl Session {
    fn from_model(file: &str, model: Model, opts: RigOptions) -> Out<Session> {
        let rig = rig(&model, &opts).map_err(|e| err(format!("{file}: {e}")))?;
        Ok(Session::from_rig(file, model, opts, rig))
    }

    /// A session over a finished rig: its body and, where the gaits can move it, its legs.
    fn from_rig(file: &str, model: Model, opts: RigOptions, rig: Rig) -> Session {
        let body = Body::new(&rig);
        let many_legs = !matches!(rig.body_plan, BodyPlan::Biped | BodyPlan::None);
        let (human, legged, no_gait) = match (many_legs, Humanoid::new(&rig), Legged::new(&rig)) {
            (false, Ok(h), _) => (Some(h), None, String::new()),
            (false, Err(e), _) => (None, None, e.to_string()),
            (true, _, Ok(g)) => (None, Some(g), String::new()),
            (true, _, Err(e)) => (None, None, e.to_string()),
        };
        let (clips, baked) = (Vec::new(), Vec::new());
        Session { file: file.into(), model, opts, rig, body, human, legged, no_gait, clips, baked }
    }

    fn clip(&self, i: usize) -> Out<&Clip> {
        self.clips.get(i).ok_or_else(|| err(format!("no clip {i}")))
    }

    /// Replaces clip `i` (the bake is redone when next needed).
    fn put(&mut self, i: usize, c: Clip) {
        self.clips[i] = c;
        self.baked[i] = None;
    }

    fn baked(&mut self, i: usize) -> Out<&Baked> {
        self.clip(i)?;
        if self.baked[i].is_none() || self.clips[i].keys.is_empty() {
            let c = &self.clips[i];
            self.baked[i] = Some(if c.keys.is_empty() {
                Baked {
                    name: c.name.clone(),
                    fps: c.fps,
                    poses: vec![self.body.rest_pose()],
                    contact: vec![actorkit::clip::Feet::NONE],
                }
            } else if let Some(g) = &self.legged {
                legged::bake(g, c)
            } else {
                bake(&self.body, self.human.as_ref(), c)
            });
        }
        Ok(self.baked[i].as_ref().expect("baked above"))
    }

    fn pose(&self, pose_json: &str) -> Out<Pose> {
        project::pose_from_json(&self.body, &parse(pose_json, "pose")?, "pose").map_err(err)
    }

    fn matrices(&self, pose: &Pose) -> Vec<f32> {
        part_matrices(&self.rig, &self.body, pose)
    }

    fn rerig_with(&mut self, opts: RigOptions) -> Out<Vec<String>> {
        let next = Session::from_model(&self.file, self.model.clone(), opts)?;
        Ok(self.replace_rig(next))
    }

    /// Becomes `next` (another rig of this model), carrying the clips over by joint name; one
    /// that names joints the new rig lacks is dropped (its message returned).
    fn replace_rig(&mut self, mut next: Session) -> Vec<String> {
        let mut dropped = Vec::new();
        for c in &self.clips {
            match project::clip_from_json(&next.body, &project::clip_to_json(&self.body, c), "clip") {
                Ok(c) => next.clips.push(c),
                Err(e) => dropped.push(format!("clip \"{}\" dropped: {e}", c.name)),
            }
        }
        next.baked = vec![None; next.clips.len()];
        *self = next;
        dropped
    }
}

#[wasm_bindgen]
impl Session {
    /// The bundled default actor.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Out<Session> {
        let m = import::import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).map_err(err)?;
        Session::from_model(MANNEQUIN, m, RigOptions::default())
    }

    /// Imports a model file (3DS, PRJ, OBJ, glTF, GLB) with the files it refers to (an OBJ's .mtl,
    /// a .gltf's buffers), given as names, lengths and their bytes one after another.
    pub fn open(
        name: &str,
        bytes: &[u8],
        companion_names: Vec<String>,
        companion_lengths: Vec<u32>,
        companion_bytes: &[u8],
    ) -> Out<Session> {
        let model = Session::read(name, bytes, &companion_names, &companion_lengths, companion_bytes)?;
        Session::from_model(name, model, RigOptions::default())
    }

    #[wasm_bindgen(getter)]
    pub fn file(&self) -> String {
        self.file.clone()
    }

    /// The rig report (the JSON `actorkit rig --json` prints).
    pub fn report(&self) -> String {
        actorkit::rig::report::report(&self.rig).to_string()
    }

    #[wasm_bindgen(getter)]
    pub fn joint_count(&self) -> usize {
        self.body.len()
    }

    #[wasm_bindgen(getter)]
    pub fn humanoid(&self) -> bool {
        self.human.is_some()
    }

    /// Whether the gaits can move this rig (a biped's or a many-legged body's).
    #[wasm_bindgen(getter)]
    pub fn can_move(&self) -> bool {
        self.human.is_some() || self.legged.is_some()
    }

    /// The motions this rig offers, as JSON: a biped's walk, run, jump, mark-time, stand; a
    /// many-legged body's gaits (`walk, trot, gallop, ...`); none when nothing moves it.
    pub fn motions(&self) -> String {
        let names: Vec<&str> = match (&self.human, &self.legged) {
            (Some(_), _) => vec!["walk", "run", "jump", "mark-time", "stand"],
            (_, Some(g)) => actorkit::motion::footfalls::motions(g.plan),
            _ => Vec::new(),
        };
        json!(names).to_string()
    }

    /// Why the gaits cannot move this rig ("" when they can): the core's reason, as the CLI says it.
    pub fn gait_note(&self) -> String {
        self.no_gait.clone()
    }

    /// A part's skin weights: per vertex 4 joint indices then 4 weights (8 floats), or nothing
    /// for a rigid part (it follows its part matrix).
    pub fn part_weights(&self, i: usize) -> Vec<f32> {
        actorkit::rig::skin::part_weights(&self.rig, i)
            .map(|w| w.iter().flat_map(|x| x.joints.map(|j| j as f32).into_iter().chain(x.weights)).collect())
            .unwrap_or_default()
    }

    /// Re-rigs: `{"root": part name?, "height": metres?, "limits": profile JSON?, "metric": bool?}`
    /// (`metric`: read the model in its guessed unit and rig it in metres). Returns the
    /// clips dropped because their joints are gone, as a JSON list of messages.
    pub fn rerig(&mut self, options_json: &str) -> Out<String> {
        let v = parse(options_json, "rig options")?;
        let mut o = RigOptions {
            root: v.get("root").and_then(Value::as_str).filter(|s| !s.is_empty()).map(String::from),
            height: v.get("height").and_then(Value::as_f64).map(|h| h as f32),
            profile: None,
            metric: v.get("metric").and_then(Value::as_bool).unwrap_or(false),
        };
        if let Some(l) = v.get("limits").filter(|l| !l.is_null()) {
            o.profile = Some(Profile::from_json(&l.to_string()).map_err(err)?);
        }
        Ok(json!(self.rerig_with(o)?).to_string())
    }

    /// The session as a project file (model name, rig options, clips).
    pub fn project(&self) -> String {
        let p = Project { model: self.file.clone(), rig: self.opts.clone(), clips: self.clips.clone() };
        project::to_json(&self.body, &p).to_string()
    }

    /// Restores a project file's rig options and clips onto this session's model.
    pub fn load_project(&mut self, text: &str) -> Out<()> {
        let v = parse(text, "project")?;
        let (_, opts) = project::header(&v).map_err(err)?;
        let mut next = Session::from_model(&self.file, self.model.clone(), opts)?;
        next.clips = project::clips(&next.body, &v).map_err(err)?;
        next.baked = vec![None; next.clips.len()];
        *self = next;
        Ok(())
    }

    /// Which model a project file names (to find its bytes before loading it).
    pub fn project_model(text: &str) -> Out<String> {
        let v = parse(text, "project")?;
        Ok(project::header(&v).map_err(err)?.0)
    }

    // --- geometry for drawing ---------------------------------------------------------------

    #[wasm_bindgen(getter)]
    pub fn part_count(&self) -> usize {
        self.rig.model.parts.len()
    }

    /// A part's vertices in the bind pose (x, y, z per vertex).
    pub fn part_positions(&self, i: usize) -> Vec<f32> {
        self.rig.model.parts.get(i).map(|p| p.positions.iter().flat_map(|v| v.to_array()).collect()).unwrap_or_default()
    }

    pub fn part_triangles(&self, i: usize) -> Vec<u32> {
        self.rig.model.parts.get(i).map(|p| p.triangles.iter().flatten().copied().collect()).unwrap_or_default()
    }

    /// A part's base colour (linear RGB), empty when the file gives none.
    pub fn part_color(&self, i: usize) -> Vec<f32> {
        self.rig.model.parts.get(i).and_then(|p| p.color).map(|c| c.to_vec()).unwrap_or_default()
    }

    /// The index of the joint that moves a part, or -1 (scenery).
    pub fn part_joint(&self, i: usize) -> i32 {
        self.rig.parts.get(i).and_then(|p| p.joint).map(|j| j as i32).unwrap_or(-1)
    }

    /// Every part's open boundary loops as line segments (x, y, z, x, y, z per edge), bind pose,
    /// with the part index of each segment in `loop_parts`.
    pub fn loop_segments(&self) -> Vec<f32> {
        self.loops().0
    }

    pub fn loop_parts(&self) -> Vec<u32> {
        self.loops().1
    }

    // --- poses ------------------------------------------------------------------------------

    /// The rest (bind) pose as JSON, inside the limits (a modelled T-pose can sit a hair outside).
    pub fn rest_pose(&self) -> String {
        project::pose_to_json(&self.body, &self.rest()).to_string()
    }

    /// The pose clamped into the joint limits: `{"pose": …, "clamps": [{joint, axis, by_deg}]}`.
    pub fn clamp_pose(&self, pose_json: &str) -> Out<String> {
        let p = self.pose(pose_json)?;
        let (c, moved) = self.body.clamp(&p);
        let clamps: Vec<Value> = moved
            .iter()
            .map(|(j, axis)| {
                let by = (p.angles[*j].get(*axis) - c.angles[*j].get(*axis)).to_degrees();
                json!({"joint": self.body.names[*j], "axis": axis.as_str(), "by_deg": by})
            })
            .collect();
        Ok(json!({"pose": project::pose_to_json(&self.body, &c), "clamps": clamps}).to_string())
    }

    pub fn mirror_pose(&self, pose_json: &str) -> Out<String> {
        let p = self.pose(pose_json)?;
        Ok(project::pose_to_json(&self.body, &edit::mirror_pose(&self.body, &p)).to_string())
    }

    /// Part matrices (16 floats each, column-major) for a pose given as JSON.
    pub fn pose_matrices(&self, pose_json: &str) -> Out<Vec<f32>> {
        Ok(self.matrices(&self.pose(pose_json)?))
    }

    // --- clips ------------------------------------------------------------------------------

    /// Every clip in brief: `[{name, fps, interp, planted, last_frame, keys: [frames]}]`.
    pub fn clips(&self) -> String {
        json!(self
            .clips
            .iter()
            .map(|c| json!({
                "name": c.name, "fps": c.fps, "interp": c.interp.as_str(), "planted": c.planted,
                "last_frame": c.last_frame(), "keys": c.keys.iter().map(|k| k.frame).collect::<Vec<_>>(),
            }))
            .collect::<Vec<_>>())
        .to_string()
    }

    /// A new clip with one key: the rest pose at frame 0. Returns its index.
    pub fn add_clip(&mut self, name: &str, fps: f32) -> Out<usize> {
        if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
            return Err(err(format!("{fps} is not a frame rate (1 to 1000)")));
        }
        let mut c = Clip::new(name, fps);
        c.keys.push(Key { frame: 0, pose: self.rest(), contact: actorkit::clip::Feet::NONE });
        self.clips.push(c);
        self.baked.push(None);
        Ok(self.clips.len() - 1)
    }

    pub fn remove_clip(&mut self, i: usize) -> Out<()> {
        self.clip(i)?;
        self.clips.remove(i);
        self.baked.remove(i);
        Ok(())
    }

    pub fn set_interp(&mut self, i: usize, interp: &str) -> Out<()> {
        let mut c = self.clip(i)?.clone();
        c.interp = Interp::parse(interp).ok_or_else(|| err(format!("\"{interp}\": use linear, slerp or cubic")))?;
        self.put(i, c);
        Ok(())
    }

    pub fn set_fps(&mut self, i: usize, fps: f32) -> Out<()> {
        if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
            return Err(err(format!("{fps} is not a frame rate (1 to 1000)")));
        }
        let mut c = self.clip(i)?.clone();
        c.fps = fps;
        self.put(i, c);
        Ok(())
    }

    /// The clip's pose at a (fractional) frame, as its keys give it (what the sliders show).
    pub fn pose_at(&self, i: usize, frame: f32) -> Out<String> {
        let c = self.clip(i)?;
        let p = if c.keys.is_empty() { self.body.rest_pose() } else { c.sample(&self.body, frame) };
        Ok(project::pose_to_json(&self.body, &p).to_string())
    }

    /// Part matrices of the clip as played at a frame: a planted clip shows its baked frame (root
    /// travel from the feet, feet locked), any other clip its sample.
    pub fn play_matrices(&mut self, i: usize, frame: f32) -> Out<Vec<f32>> {
        if self.clip(i)?.planted {
            let skeleton = actorkit::playback::Skeleton::of(&self.body);
            self.baked(i)?;
            let b = self.baked[i].as_ref().expect("baked above");
            let t = actorkit::playback::transforms_at(&self.body, &skeleton, b, frame / b.fps);
            return Ok(matrices_of(&self.rig, &self.body, &t));
        }
        let c = self.clip(i)?;
        let pose = if c.keys.is_empty() { self.body.rest_pose() } else { c.sample(&self.body, frame) };
        Ok(self.matrices(&pose))
    }

    /// Sets (or replaces) the key at `frame`; returns the clamps it made (JSON).
    pub fn set_key(&mut self, i: usize, frame: u32, pose_json: &str) -> Out<String> {
        within(frame)?;
        let p = self.pose(pose_json)?;
        let c = self.clip(i)?;
        let contact = c.key_at(frame).map(|k| c.keys[k].contact).unwrap_or_else(|| c.contact(frame as f32));
        let (c, clamps) = edit::set_key(&self.body, c, frame, &p, contact);
        self.put(i, c);
        Ok(clamps_json(&clamps).to_string())
    }

    pub fn delete_key(&mut self, i: usize, frame: u32) -> Out<()> {
        let c = edit::delete_key(self.clip(i)?, frame).map_err(err)?;
        self.put(i, c);
        Ok(())
    }

    pub fn move_key(&mut self, i: usize, from: u32, to: u32) -> Out<()> {
        within(to)?;
        let c = edit::move_key(self.clip(i)?, from, to).map_err(err)?;
        self.put(i, c);
        Ok(())
    }

    /// Multiplies the rotations of a joint, a joint kind or `all` by t; returns the clamps (JSON).
    pub fn amplitude(&mut self, i: usize, what: &str, t: f32) -> Out<String> {
        let joints = edit::select(&self.body, what).map_err(err)?;
        let (c, clamps) = edit::amplitude(&self.body, self.clip(i)?, &joints, t).map_err(err)?;
        self.put(i, c);
        Ok(clamps_json(&clamps).to_string())
    }

    /// Frequency: `n` in-between frames between consecutive keys.
    pub fn set_inbetweens(&mut self, i: usize, n: u32) -> Out<()> {
        let c = edit::set_inbetweens(self.clip(i)?, n.min(actorkit::clip::MAX_FRAMES));
        within(c.last_frame())?;
        self.put(i, c);
        Ok(())
    }

    /// In-between frames between consecutive keys now (the clip's frequency).
    pub fn inbetweens(&self, i: usize) -> Out<f32> {
        Ok(edit::key_spacing(self.clip(i)?) - 1.0)
    }
}

impl Session {
    fn rest(&self) -> Pose {
        self.body.clamp(&self.body.rest_pose()).0
    }

    fn loops(&self) -> (Vec<f32>, Vec<u32>) {
        let (mut seg, mut part) = (Vec::new(), Vec::new());
        for (i, p) in self.rig.model.parts.iter().enumerate() {
            let counts = boundary::count_edges(p.positions.len(), &p.triangles);
            for l in boundary::loops(&p.positions, &counts.boundary) {
                let n = l.vertices.len();
                for k in 0..n {
                    let (a, b) = (l.vertices[k] as usize, l.vertices[(k + 1) % n] as usize);
                    seg.extend(p.positions[a].to_array());
                    seg.extend(p.positions[b].to_array());
                    part.push(i as u32);
                }
            }
        }
        (seg, part)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mannequin_session_keys_and_midpoint() {
        let mut s = Session::new().unwrap();
        let v: Value = serde_json::from_str(&s.report()).unwrap();
        assert_eq!(v["joints"].as_array().unwrap().len(), s.joint_count());
        let c = s.add_clip("mine", 30.0).unwrap();
        let knee = s.body.names.iter().position(|n| n.starts_with("knee")).unwrap();
        let name = s.body.names[knee].clone();
        let mut p: Value = serde_json::from_str(&s.rest_pose()).unwrap();
        p["joints"][&name] = json!([40.0, 0.0, 0.0]);
        assert_eq!(s.set_key(c, 10, &p.to_string()).unwrap(), "[]");
        p["joints"][&name] = json!([200.0, 0.0, 0.0]);
        let clamps: Value = serde_json::from_str(&s.set_key(c, 20, &p.to_string()).unwrap()).unwrap();
        assert_eq!(clamps[0]["axis"], "bend");
        let mid: Value = serde_json::from_str(&s.pose_at(c, 15.0).unwrap()).unwrap();
        // Eq. 2 halfway between 40° and the limit 135°.
        assert!((mid["joints"][&name][0].as_f64().unwrap() - 87.5).abs() < 1e-3, "{}", mid["joints"][&name]);
        let proj = s.project();
        let mut t = Session::new().unwrap();
        t.load_project(&proj).unwrap();
        assert_eq!(t.clips(), s.clips());
        assert_eq!(s.play_matrices(c, 15.0).unwrap().len(), (s.part_count() + s.rig.skeleton.joints.len()) * 16);
    }

    #[test]
    fn loops_come_in_pairs_of_points() {
        let s = Session::new().unwrap();
        let seg = s.loop_segments();
        assert_eq!(seg.len(), s.loop_parts().len() * 6);
        assert!(!seg.is_empty());
    }
}
