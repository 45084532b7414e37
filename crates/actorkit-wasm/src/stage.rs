//! Scenes for the studio: a [`Stage`] holds the model files the user gave, the rigs made from them
//! (kept while paths are edited), the staged scene and every actor's body along its schedule.
//! The scene itself is the core's JSON (docs/scene.md); the studio edits it and sets it again.

use super::{err, matrices_of, part_matrices, Out, MANNEQUIN};
use actorkit::motion::bake::Baked;
use actorkit::motion::footfalls;
use actorkit::playback::{transforms_at, Skeleton};
use actorkit::pose::{Body, Pose};
use actorkit::scene::animate::Stepper;
use actorkit::scene::format::{self, Command};
use actorkit::scene::schedule::from_states;
use actorkit::scene::stage::{self, Cast, Mover};
use actorkit::scene::{live, props};
use actorkit::{import, Model};
use serde_json::json;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct Stage {
    pub(crate) files: Vec<(String, Vec<u8>)>,
    pub(crate) cast: Cast,
    staged: Option<stage::Staged>,
    /// Each actor's body, with the scene entry (its JSON) and rate it was made for: an edit
    /// re-animates only the actors it changed (a scene of many actors would otherwise hold the
    /// page on every drag), and bodies made on another thread can be handed in.
    pub(crate) bodies: Vec<(String, f32, Baked)>,
    /// Each cast member's body and its flat skeleton, for drawing.
    bodies_of: Vec<Body>,
    skeletons: Vec<Skeleton>,
    prop_meshes: Vec<props::PropMesh>,
    /// The body under live control so far, so each call only steps on from the last.
    live_body: Option<LiveBody>,
    /// The same for a many-legged body: its legs walked so far.
    live_legs: Option<LiveLegs>,
}

/// A many-legged body under live control: whose, from where, the commands so far, its walker.
struct LiveLegs {
    actor: usize,
    start: Vec<f32>,
    input: Vec<Command>,
    frame: usize,
    walker: footfalls::Walker,
}

/// How far past now (s) the controller's own prediction (the commands so far, held) places the
/// feet of a many-legged body under live control.
const LIVE_LOOK_AHEAD_S: f32 = 1.0;

/// A body under live control: whose, from where, the commands it has stepped through, and its
/// stepping state and last pose.
struct LiveBody {
    actor: usize,
    start: Vec<f32>,
    input: Vec<Command>,
    stepper: Stepper,
    pose: Pose,
}

impl Stage {
    fn staged(&self) -> Out<&stage::Staged> {
        self.staged.as_ref().ok_or_else(|| err("no scene set"))
    }

    /// A model a scene names: a file the user gave (by its name, or the last part of its path),
    /// else the bundled mannequin for "mannequin.3ds".
    pub(crate) fn load(files: &[(String, Vec<u8>)], name: &str) -> Result<Model, String> {
        let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
        let format = import::Format::from_file_name(base).ok_or_else(|| format!("{name}: unknown model format"))?;
        let companion = |rel: &str| -> Option<Vec<u8>> {
            let b = rel.rsplit(['/', '\\']).next().unwrap_or(rel);
            files.iter().find(|(n, _)| n.eq_ignore_ascii_case(b)).map(|(_, x)| x.clone())
        };
        let bytes = match files.iter().find(|(n, _)| n.eq_ignore_ascii_case(base)) {
            Some((_, b)) => b.clone(),
            None if base.eq_ignore_ascii_case(MANNEQUIN) => actorkit::mannequin::tds_bytes(),
            None => return Err(format!("{name} was not given: open it together with the scene")),
        };
        import::import(format, &bytes, &companion).map_err(|e| format!("{name}: {e}"))
    }

    /// A captured clip (BVH) a scene names, from the files given.
    fn load_capture(files: &[(String, Vec<u8>)], name: &str) -> Result<actorkit::import::bvh::Bvh, String> {
        let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
        let (_, bytes) = (files.iter().find(|(n, _)| n.eq_ignore_ascii_case(base)))
            .ok_or_else(|| format!("{name} was not given: open it together with the scene"))?;
        actorkit::import::bvh::read(bytes).map_err(|e| format!("{name}: {e}"))
    }

    /// Stages a scene with the files given: its models, props and captured clips.
    pub(crate) fn stage_scene(&mut self, sc: format::Scene) -> actorkit::Result<stage::Staged> {
        let files = &self.files;
        let loaders = stage::Loaders {
            model: &mut |name| Stage::load(files, name),
            capture: &mut |name| Stage::load_capture(files, name),
        };
        stage::stage_with(sc, &mut self.cast, loaders)
    }

    /// Every actor's body along its schedule: made again only where its scene entry changed.
    fn bodies_for(&mut self, st: &stage::Staged, fps: f32, keys: &[String]) -> Out<Vec<(String, f32, Baked)>> {
        actorkit::clip::check_length(st.end(), fps).map_err(|e| err(format!("scene: too long to animate: {e}")))?;
        let mut made: Vec<(String, f32, Baked)> = Vec::with_capacity(st.schedules.len());
        let mut kept = std::mem::take(&mut self.bodies);
        for (i, a) in keys.iter().enumerate() {
            // A body made before is moved over (a second actor with the same entry copies it).
            let body = match kept.iter().position(|(b, f, _)| b == a && *f == fps) {
                Some(k) => kept.swap_remove(k).2,
                None => match made.iter().find(|(b, _, _)| b == a) {
                    Some(m) => m.2.clone(),
                    None => match self.cast.animate(st.members[i], &st.schedules[i], fps, &st.played[i]) {
                        Ok(b) => b,
                        Err(e) => {
                            // The bodies made so far stay for the next staging.
                            self.bodies = kept.into_iter().chain(made).collect();
                            return Err(err(format!("scene: actors[{i}].model: {e}")));
                        }
                    },
                },
            };
            made.push((a.clone(), fps, body));
        }
        Ok(made)
    }

    fn member_of(&self, actor: usize) -> Out<usize> {
        self.staged()?.members.get(actor).copied().ok_or_else(|| err(format!("no actor {actor}")))
    }
}

#[wasm_bindgen]
impl Stage {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Stage {
        Stage {
            files: Vec::new(),
            cast: Cast::default(),
            staged: None,
            bodies: Vec::new(),
            bodies_of: Vec::new(),
            skeletons: Vec::new(),
            prop_meshes: Vec::new(),
            live_body: None,
            live_legs: None,
        }
    }

    /// A model (or companion) file scenes may name.
    pub fn add_file(&mut self, name: &str, bytes: &[u8]) {
        self.files.retain(|(n, _)| !n.eq_ignore_ascii_case(name));
        self.files.push((name.into(), bytes.to_vec()));
        // A new file may replace a model already rigged under that name.
        self.cast.members.retain(|m| !m.model.eq_ignore_ascii_case(name));
        self.bodies.clear();
    }

    /// Sets the scene (its JSON text): validates, rigs what is new, schedules every actor, makes
    /// the bodies. Returns the schedules as `actorkit scene check --json` prints them.
    pub fn set_scene(&mut self, text: &str) -> Out<String> {
        let sc = format::parse(text).map_err(err)?;
        let st = self.stage_scene(sc).map_err(err)?;
        let fps = st.scene.fps;
        self.bodies = self.bodies_for(&st, fps, &actor_keys(text))?;
        self.bodies_of = self.cast.members.iter().map(|m| m.body().clone()).collect();
        self.skeletons = self.bodies_of.iter().map(Skeleton::of).collect();
        self.prop_meshes =
            st.scene.props.iter().zip(&st.props).flat_map(|(p, m)| props::meshes(p, m.as_ref())).collect();
        let out = st.schedule_json().to_string();
        self.staged = Some(st);
        Ok(out)
    }

    #[wasm_bindgen(getter)]
    pub fn end(&self) -> f32 {
        self.staged.as_ref().map(|s| s.end()).unwrap_or(0.0)
    }

    /// Where an actor is at time t: `{x, y, z, heading_deg, speed_mps, action}`.
    pub fn state(&self, actor: usize, t: f32) -> Out<String> {
        let s = self.staged()?.schedules.get(actor).ok_or_else(|| err(format!("no actor {actor}")))?.state(t);
        Ok(json!({"x": s.pos.x, "y": 0.0, "z": s.pos.y, "heading_deg": s.heading_deg, "speed_mps": s.speed, "action": s.action.as_str()}).to_string())
    }

    /// An actor's eye height (m).
    pub fn eye_height(&self, actor: usize) -> Out<f32> {
        Ok(stage::EYE * self.staged()?.height(&self.cast, actor))
    }

    // --- drawing ----------------------------------------------------------------------------

    pub fn part_count(&self, actor: usize) -> Out<usize> {
        Ok(self.cast.members[self.member_of(actor)?].rig.model.parts.len())
    }
    pub fn part_positions(&self, actor: usize, part: usize) -> Out<Vec<f32>> {
        let m = &self.cast.members[self.member_of(actor)?].rig.model;
        Ok(m.parts.get(part).map(|p| p.positions.iter().flat_map(|v| v.to_array()).collect()).unwrap_or_default())
    }
    pub fn part_triangles(&self, actor: usize, part: usize) -> Out<Vec<u32>> {
        let m = &self.cast.members[self.member_of(actor)?].rig.model;
        Ok(m.parts.get(part).map(|p| p.triangles.iter().flatten().copied().collect()).unwrap_or_default())
    }
    pub fn part_color(&self, actor: usize, part: usize) -> Out<Vec<f32>> {
        let m = &self.cast.members[self.member_of(actor)?].rig.model;
        Ok(m.parts.get(part).and_then(|p| p.color).map(|c| c.to_vec()).unwrap_or_default())
    }

    /// An actor's part matrices at time t: its body between the two scene frames around t, as
    /// the exported glb plays it.
    pub fn matrices(&self, actor: usize, t: f32) -> Out<Vec<f32>> {
        let m = self.member_of(actor)?;
        let b = &self.bodies.get(actor).ok_or_else(|| err(format!("no actor {actor}")))?.2;
        let joints = transforms_at(&self.bodies_of[m], &self.skeletons[m], b, t);
        Ok(matrices_of(&self.cast.members[m].rig, &self.bodies_of[m], &joints))
    }

    #[wasm_bindgen(getter)]
    pub fn prop_count(&self) -> usize {
        self.prop_meshes.len()
    }
    pub fn prop_name(&self, i: usize) -> String {
        self.prop_meshes.get(i).map(|p| p.name.clone()).unwrap_or_default()
    }
    pub fn prop_positions(&self, i: usize) -> Vec<f32> {
        self.prop_meshes.get(i).map(|p| p.positions.iter().flat_map(|v| v.to_array()).collect()).unwrap_or_default()
    }
    pub fn prop_triangles(&self, i: usize) -> Vec<u32> {
        self.prop_meshes.get(i).map(|p| p.triangles.iter().flatten().copied().collect()).unwrap_or_default()
    }

    // --- reports and exports ----------------------------------------------------------------

    /// The time–position CSV, byte for byte what `actorkit scene play --report` writes.
    pub fn report(&self, step: f32) -> Out<String> {
        if !(step.is_finite() && step >= 0.001) {
            return Err(err(format!("report step {step}: at least 0.001 seconds")));
        }
        Ok(self.staged()?.report(step))
    }

    /// Line of sight from an actor's eyes to an actor (by name) or a point `x,y,z` at time t:
    /// `{visible, distance_m, blocked_by, from: [x,y,z], to: [x,y,z]}`.
    pub fn sight(&self, from: usize, target: &str, t: f32) -> Out<String> {
        let st = self.staged()?;
        let (to, point) = st.target(target).map_err(err)?;
        let s = st.sight(&self.cast, from, to, point, t);
        let eye = |i: usize| {
            let p = st.schedules[i].state(t).pos;
            [p.x, stage::EYE * st.height(&self.cast, i), p.y]
        };
        let end = match to {
            Some(i) => eye(i),
            None => point.to_array(),
        };
        Ok(json!({"visible": s.visible, "distance_m": s.distance, "blocked_by": s.blocked_by, "from": eye(from), "to": end})
            .to_string())
    }

    /// Sight lines `ACTOR:TARGET` every `step` s, the CSV `scene play --los` writes.
    pub fn sight_csv(&self, pairs: Vec<String>, step: f32) -> Out<String> {
        if !(step.is_finite() && step >= 0.001) {
            return Err(err(format!("sight step {step}: at least 0.001 seconds")));
        }
        self.staged()?.sight_csv(&self.cast, &pairs, step).map_err(err)
    }

    /// The whole scene as glb (what `actorkit scene play --out` writes).
    pub fn glb(&mut self) -> Out<Vec<u8>> {
        let st = self.staged.as_ref().ok_or_else(|| err("no scene set"))?;
        st.glb(&mut self.cast, st.scene.fps).map_err(err)
    }

    /// An actor's path on the ground as drawn: points (x, z) every 5 cm along the straight lines
    /// and the rounded corners; empty for an actor driven by recorded input.
    pub fn path_line(&self, actor: usize) -> Out<Vec<f32>> {
        let s = self.staged()?.schedules.get(actor).ok_or_else(|| err(format!("no actor {actor}")))?;
        if s.live.is_some() {
            return Ok(Vec::new());
        }
        let n = ((s.path.length / 0.05).ceil() as usize).clamp(1, 200_000);
        Ok((0..=n).flat_map(|k| s.path.at(s.path.length * k as f32 / n as f32).0.to_array()).collect())
    }

    /// Where live control of an actor begins: its recorded input's start, else its path's first
    /// point ([x, z]); a recording keeps it as the actor's `start`.
    pub fn live_start(&self, actor: usize) -> Out<Vec<f32>> {
        let a = self.staged()?.scene.actors.get(actor).ok_or_else(|| err(format!("no actor {actor}")))?;
        Ok(a.start.or_else(|| a.path.as_ref().and_then(|p| p.first()).map(|p| p.at)).unwrap_or([0.0, 0.0]).to_vec())
    }

    /// Walk and run speed of an actor's live controller (m/s).
    pub fn live_speeds(&self, actor: usize) -> Out<Vec<f32>> {
        let m = self.member_of(actor)?;
        Ok(live::speeds(self.cast.members[m].leg_length()).to_vec())
    }

    /// The speeds a path segment can have for an actor, by action: a biped's `{walk: [lo, hi],
    /// run: [lo, hi]}`, a many-legged body's gaits (`{walk, trot, gallop}`) (m/s).
    pub fn speed_ranges(&self, actor: usize) -> Out<String> {
        use actorkit::motion::footfalls;
        let m = &self.cast.members[self.member_of(actor)?];
        Ok(match &m.mover {
            Mover::Legged(g) => {
                let bands: serde_json::Map<String, serde_json::Value> = footfalls::patterns(g.plan)
                    .iter()
                    .map(|p| (p.name.to_string(), json!(footfalls::speed_band(p, g.leg_length))))
                    .collect();
                serde_json::Value::Object(bands).to_string()
            }
            Mover::Biped { .. } => {
                let (w, r) = actorkit::scene::schedule::speed_ranges(m.leg_length());
                json!({"walk": w, "run": r}).to_string()
            }
        })
    }

    /// The actions a path point of this actor may take: a biped's walk, run, mark-time, stand; a
    /// many-legged body's gaits, then mark-time and stand (JSON list).
    pub fn actions(&self, actor: usize) -> Out<String> {
        let m = &self.cast.members[self.member_of(actor)?];
        let mut out: Vec<&str> = match &m.mover {
            Mover::Legged(g) => actorkit::motion::footfalls::patterns(g.plan).iter().map(|p| p.name).collect(),
            Mover::Biped { .. } => vec!["walk", "run"],
        };
        // A scene's actions are the format's: an insect's tripod is its walk.
        out.retain(|a| actorkit::scene::format::Action::parse(a).is_some());
        out.extend(["mark-time", "stand"]);
        Ok(json!(out).to_string())
    }

    // --- live control -----------------------------------------------------------------------

    /// Live control of one actor: its recorded commands `[{step, command}]` (120 steps/s) run from
    /// `start` ([x, z]) facing `heading`, up to `seconds`. Returns the state at the end and the part
    /// matrices of its body then: `{x, y, z, heading_deg, speed_mps, action, matrices: [...]}`.
    pub fn live(&mut self, actor: usize, input_json: &str, seconds: f32) -> Out<String> {
        let m = self.member_of(actor)?;
        let st = self.staged()?;
        let a = &st.scene.actors[actor];
        let input: Vec<Command> = serde_json::from_str(input_json).map_err(|e| err(format!("live input: {e}")))?;
        let leg = self.cast.members[m].leg_length();
        let start = self.live_start(actor)?;
        if let Mover::Legged(_) = &self.cast.members[m].mover {
            return self.live_legged(actor, m, &input, start, seconds);
        }
        let states = live::run(
            &input,
            glam_vec2(start[0], start[1]),
            a.heading.unwrap_or(0.0),
            leg,
            actor,
            Some(seconds.max(0.0)),
        )
        .map_err(err)?;
        let s = states.last().copied().ok_or_else(|| err("no live state"))?;
        // The body: the same schedule a recorded input gives, stepped on up to now — from the
        // last call's body if all that came since are commands at or after its last frame (what
        // they change is later), else afresh.
        let fps = st.scene.fps;
        // The controller ran once, above; the schedule reads its states.
        let sched = from_states(&a.name, glam_vec2(start[0], start[1]), a.heading.unwrap_or(0.0), states);
        let frames = (sched.end() * fps).ceil() as usize + 1;
        let goes_on = self.live_body.as_ref().is_some_and(|b| {
            let last = b.stepper.frames().saturating_sub(1) as f32 / fps;
            b.actor == actor
                && b.start == start
                && b.stepper.frames() <= frames
                && input.starts_with(&b.input)
                && input[b.input.len()..].iter().all(|c| c.step as f32 / live::STEP_HZ >= last)
        });
        let (human, gaits) = self.cast.gaits(m).map_err(err)?;
        if !goes_on {
            let stepper = Stepper::new(human, fps);
            self.live_body = Some(LiveBody {
                actor,
                start: start.clone(),
                input: Vec::new(),
                stepper,
                pose: human.body.rest_pose(),
            });
        }
        let body = self.live_body.as_mut().expect("set above");
        while body.stepper.frames() < frames {
            body.pose = body.stepper.next(human, gaits, &sched).0;
        }
        body.input = input;
        let mats = part_matrices(&self.cast.members[m].rig, &self.bodies_of[m], &body.pose);
        Ok(json!({
            "x": s.pos.x, "y": 0.0, "z": s.pos.y, "heading_deg": s.heading_deg, "speed_mps": s.speed,
            "action": s.action.as_str(), "matrices": mats,
        })
        .to_string())
    }
}

impl Stage {
    /// [`Stage::live`] for a many-legged body: the controller runs once, a second past now (its
    /// prediction, the commands held) so the feet land where the body is going; the legs walk on
    /// from the last call when all that came since are commands at or after it.
    fn live_legged(&mut self, actor: usize, m: usize, input: &[Command], start: Vec<f32>, seconds: f32) -> Out<String> {
        let st = self.staged()?;
        let (a, fps) = (&st.scene.actors[actor], st.scene.fps);
        let Mover::Legged(g) = &self.cast.members[m].mover else { return Err(err("not many-legged")) };
        let heading = a.heading.unwrap_or(0.0);
        let ahead = live::run(
            input,
            glam_vec2(start[0], start[1]),
            heading,
            g.leg_length,
            actor,
            Some(seconds.max(0.0) + LIVE_LOOK_AHEAD_S),
        )
        .map_err(err)?;
        // The state now: the controller's run is the same up to here whatever comes after.
        let now_step = ((seconds.max(0.0) * live::STEP_HZ).round() as usize).min(ahead.len().saturating_sub(1));
        let s = *ahead.get(now_step).ok_or_else(|| err("no live state"))?;
        let sched = from_states(&a.name, glam_vec2(start[0], start[1]), heading, ahead);
        let course = actorkit::scene::legged::course(g, &sched, fps);
        let frame = (seconds.max(0.0) * fps).round() as usize;
        let goes_on = self.live_legs.as_ref().is_some_and(|l| {
            let last = l.frame as f32 / fps;
            l.actor == actor
                && l.start == start
                && l.frame <= frame
                && input.starts_with(&l.input)
                && input[l.input.len()..].iter().all(|c| c.step as f32 / live::STEP_HZ >= last)
        });
        if !goes_on {
            let drop = footfalls::drop_for(g, &footfalls::patterns(g.plan));
            let walker = footfalls::Walker::new(g, &course, drop);
            self.live_legs = Some(LiveLegs { actor, start, input: Vec::new(), frame: 0, walker });
        }
        let legs = self.live_legs.as_mut().expect("set above");
        let (now, _) = legs.walker.frame(g, &course, frame);
        legs.frame = frame;
        legs.input = input.to_vec();
        let pose = now.pose(g, &footfalls::swaying_chains(g));
        let mats = part_matrices(&self.cast.members[m].rig, &self.bodies_of[m], &pose);
        Ok(json!({
            "x": s.pos.x, "y": 0.0, "z": s.pos.y, "heading_deg": s.heading_deg, "speed_mps": s.speed,
            "action": s.action.as_str(), "matrices": mats,
        })
        .to_string())
    }
}

impl Default for Stage {
    fn default() -> Stage {
        Stage::new()
    }
}

/// Each actor's entry of a scene (JSON text) as canonical JSON: what its body was made for.
pub(crate) fn actor_keys(text: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(text).unwrap_or_default();
    v["actors"].as_array().map(|a| a.iter().map(|x| x.to_string()).collect()).unwrap_or_default()
}

fn glam_vec2(x: f32, y: f32) -> actorkit::glam::Vec2 {
    actorkit::glam::Vec2::new(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    const SCENE: &str = include_str!("../../../examples/reconstruction.json");

    #[test]
    fn example_scene_report_is_the_cli_s() {
        let mut s = Stage::new();
        let sched: Value = serde_json::from_str(&s.set_scene(SCENE).unwrap()).unwrap();
        assert_eq!(sched["actors"].as_array().unwrap().len(), 2);
        let csv = s.report(0.05).unwrap();
        assert!(csv.starts_with("t,actor,x,y,z,heading_deg,speed_mps,action\n"));
        let joints = s.cast.members[0].rig.skeleton.joints.len();
        assert_eq!(s.matrices(0, 1.0).unwrap().len(), (s.part_count(0).unwrap() + joints) * 16);
        let v: Value = serde_json::from_str(&s.sight(0, "B", 3.0).unwrap()).unwrap();
        assert!(v["distance_m"].as_f64().unwrap() > 0.0);
    }

    #[test]
    fn an_edit_makes_again_only_the_bodies_it_changed_and_they_are_as_made_afresh() {
        let mut s = Stage::new();
        s.set_scene(SCENE).unwrap();
        let a_before = s.bodies[0].2.poses.clone();
        let mut v: Value = serde_json::from_str(SCENE).unwrap();
        v["actors"][1]["path"][1]["speed"] = json!(2.8);
        let edited = v.to_string();
        s.set_scene(&edited).unwrap();
        assert_eq!(s.bodies[0].2.poses, a_before, "actor A was not edited: its body is kept");
        let mut fresh = Stage::new();
        fresh.set_scene(&edited).unwrap();
        for actor in 0..2 {
            assert_eq!(s.matrices(actor, 3.0).unwrap(), fresh.matrices(actor, 3.0).unwrap(), "actor {actor}");
        }
    }

    #[test]
    fn live_control_steps_on_from_the_last_call_to_the_same_body_as_afresh() {
        // Commands arrive as the user presses keys; each display frame asks for the body now.
        let cmds = [(0, "walk"), (150, "turn-left"), (260, "straight"), (300, "run"), (420, "stop")];
        let input = |upto: f32| {
            let c: Vec<Value> = cmds
                .iter()
                .filter(|(step, _)| (*step as f32) <= upto * 120.0)
                .map(|(step, c)| json!({"step": step, "command": c}))
                .collect();
            Value::Array(c).to_string()
        };
        let mut live = Stage::new();
        live.set_scene(SCENE).unwrap();
        let mut last = String::new();
        for i in 1..=150 {
            let t = i as f32 / 30.0;
            last = live.live(0, &input(t), t).unwrap();
        }
        let mut fresh = Stage::new();
        fresh.set_scene(SCENE).unwrap();
        let once = fresh.live(0, &input(5.0), 5.0).unwrap();
        let (a, b): (Value, Value) = (serde_json::from_str(&last).unwrap(), serde_json::from_str(&once).unwrap());
        assert_eq!(a["x"], b["x"]);
        assert_eq!(a["z"], b["z"]);
        let (ma, mb) = (a["matrices"].as_array().unwrap(), b["matrices"].as_array().unwrap());
        assert_eq!(ma.len(), mb.len());
        let worst =
            ma.iter().zip(mb).map(|(x, y)| (x.as_f64().unwrap() - y.as_f64().unwrap()).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-5, "the body stepped on differs from afresh by {worst}");
        // Another actor, or an input that is not the last one carried on, starts afresh.
        let other = live.live(1, &input(1.0), 1.0).unwrap();
        let mut fresh_other = Stage::new();
        fresh_other.set_scene(SCENE).unwrap();
        assert_eq!(other, fresh_other.live(1, &input(1.0), 1.0).unwrap(), "another actor starts afresh");
        let o: Value = serde_json::from_str(&other).unwrap();
        assert!(o["speed_mps"].as_f64().unwrap() > 1.0, "walking 1 s after the walk command: {o}");
    }
}
