//! A scene with everything its files give, ready to play: each actor's rig, legs and schedule, each
//! prop's model; then the bodies, the report, the sight lines and the glb. The CLI and the studio
//! both stage scenes here; the caller only turns a file name into a model.
//!
//! Rigs and gaits are the slow part (a third of a second per rig), so a [`Cast`] keeps them by
//! (model, height) across re-stagings: editing a path re-schedules without re-rigging.

use super::animate::{animate, Gaits};
use super::format::Scene;
use super::schedule::{schedule_with_clips, ClipTimes, Schedule};
use super::sight::{blocks, look, Figure, Sight};
use crate::import::bvh::Bvh;
use crate::motion::bake::Baked;
use crate::motion::humanoid::Humanoid;
use crate::motion::legged::Legged;
use crate::pose::Body;
use crate::rig::{rig_owned, BodyPlan, Rig, RigOptions};
use crate::{Error, Model, Result};
use glam::Vec3;
use serde_json::{json, Value};

/// Eyes at 0.934 of the actor's height (GB 10000-88: eye height 1568 of 1678 mm).
pub const EYE: f32 = 0.934;

/// One rigged model at one height and how it moves.
pub struct Member {
    pub model: String,
    pub height: Option<f32>,
    pub rig: Rig,
    pub mover: Mover,
}

/// A biped's legs (its gaits made once they are needed), or a body with more legs.
pub enum Mover {
    Biped { human: Box<Humanoid>, gaits: Option<Box<Gaits>> },
    Legged(Box<Legged>),
}

impl Member {
    pub fn body(&self) -> &Body {
        match &self.mover {
            Mover::Biped { human, .. } => &human.body,
            Mover::Legged(g) => &g.body,
        }
    }
    pub fn leg_length(&self) -> f32 {
        match &self.mover {
            Mover::Biped { human, .. } => human.leg_length,
            Mover::Legged(g) => g.leg_length,
        }
    }
}

/// Rigged models by (file, height), kept across stagings.
#[derive(Default)]
pub struct Cast {
    pub members: Vec<Member>,
}

impl Cast {
    fn find(&self, model: &str, height: Option<f32>) -> Option<usize> {
        self.members.iter().position(|m| m.model == model && m.height == height)
    }

    /// The (model, height) pairs a scene's actors need that the cast has not rigged yet, once each.
    pub fn missing(&self, scene: &Scene) -> Vec<(String, Option<f32>)> {
        let mut out: Vec<(String, Option<f32>)> = Vec::new();
        for a in &scene.actors {
            let want = (a.model.clone(), a.height);
            if self.find(&a.model, a.height).is_none() && !out.contains(&want) {
                out.push(want);
            }
        }
        out
    }

    /// Rigs a member ahead of staging, a biped's gaits made too: all of its slow work, so that
    /// another thread can do it and hand the result over ([`Cast::adopt`]).
    pub fn prepare(
        &mut self,
        model: &str,
        height: Option<f32>,
        load: &mut dyn FnMut(&str) -> std::result::Result<Model, String>,
    ) -> std::result::Result<usize, String> {
        let i = self.member(model, height, load)?;
        if matches!(self.members[i].mover, Mover::Biped { .. }) {
            self.gaits(i).map_err(|e| e.to_string())?;
        }
        Ok(i)
    }

    /// Takes a member rigged elsewhere (its rig, and a biped's gaits when made).
    pub fn adopt(
        &mut self,
        model: &str,
        height: Option<f32>,
        rig: Rig,
        gaits: Option<Gaits>,
    ) -> std::result::Result<usize, String> {
        self.members.retain(|m| !(m.model == model && m.height == height));
        let mut mover = Cast::mover(&rig)?;
        if let Mover::Biped { gaits: g, .. } = &mut mover {
            *g = gaits.map(Box::new);
        }
        self.members.push(Member { model: model.into(), height, rig, mover });
        Ok(self.members.len() - 1)
    }

    /// How a rig moves: a biped's legs, or a body with more.
    fn mover(rig: &Rig) -> std::result::Result<Mover, String> {
        Ok(if matches!(rig.body_plan, BodyPlan::Biped | BodyPlan::None) {
            Mover::Biped { human: Box::new(Humanoid::new(rig).map_err(|e| e.to_string())?), gaits: None }
        } else {
            Mover::Legged(Box::new(Legged::new(rig).map_err(|e| e.to_string())?))
        })
    }

    /// The member for a model file at a height, rigged now if it is new.
    fn member(
        &mut self,
        model: &str,
        height: Option<f32>,
        load: &mut dyn FnMut(&str) -> std::result::Result<Model, String>,
    ) -> std::result::Result<usize, String> {
        if let Some(i) = self.find(model, height) {
            return Ok(i);
        }
        let m = load(model)?;
        // Scenes are in metres: a model in another unit is read in it and rigged in metres.
        let rig =
            rig_owned(m, &RigOptions { height, metric: true, ..Default::default() }).map_err(|e| e.to_string())?;
        let mover = Cast::mover(&rig)?;
        self.members.push(Member { model: model.into(), height, rig, mover });
        Ok(self.members.len() - 1)
    }

    /// Member `i`'s body along a schedule at `fps` (a biped's gaits made the first time),
    /// playing `clips` (the scene's, retargeted onto it) where the schedule says.
    pub fn animate(&mut self, i: usize, sched: &Schedule, fps: f32, clips: &[Option<Baked>]) -> Result<Baked> {
        if let Mover::Legged(g) = &self.members[i].mover {
            return Ok(super::legged::animate(g, sched, fps));
        }
        let (human, gaits) = self.gaits(i)?;
        Ok(animate(human, gaits, sched, fps, clips))
    }

    /// A biped member's body and its gaits (made the first time they are needed); a
    /// many-legged one is an error (live control drives bipeds only).
    pub fn gaits(&mut self, i: usize) -> Result<(&Humanoid, &Gaits)> {
        match &mut self.members[i].mover {
            Mover::Legged(_) => {
                Err(Error::Input("live control drives bipeds only; give this many-legged actor path points".into()))
            }
            Mover::Biped { human, gaits } => {
                if gaits.is_none() {
                    *gaits = Some(Box::new(Gaits::new(human)?));
                }
                Ok((human, gaits.as_deref().expect("made above")))
            }
        }
    }
}

/// A scene staged: its actors scheduled along their paths (or recorded input), each one's cast
/// member, the props' meshes and the clips each plays.
pub struct Staged {
    pub scene: Scene,
    pub schedules: Vec<Schedule>,
    /// Each actor's member of the cast.
    pub members: Vec<usize>,
    pub props: Vec<Option<Model>>,
    /// Each actor's clips (the scene's, in `Scene::clip_names` order) retargeted onto it and
    /// baked, for those it plays.
    pub played: Vec<Vec<Option<Baked>>>,
}

/// Turns a file name from the scene into its contents, or says why it cannot: a model, a
/// captured motion (BVH).
pub struct Loaders<'a> {
    pub model: &'a mut dyn FnMut(&str) -> std::result::Result<Model, String>,
    pub capture: &'a mut dyn FnMut(&str) -> std::result::Result<Bvh, String>,
}

/// Stages a scene: rigs each actor's model (through the cast), retargets the clips it plays onto
/// it and schedules it; loads each prop's model.
pub fn stage(
    scene: Scene,
    cast: &mut Cast,
    load: &mut dyn FnMut(&str) -> std::result::Result<Model, String>,
) -> Result<Staged> {
    let mut no_captures = |f: &str| Err(format!("{f}: captured clips are not read here"));
    stage_with(scene, cast, Loaders { model: load, capture: &mut no_captures })
}

/// [`stage`] with a loader for the scene's captured clips too.
pub fn stage_with(scene: Scene, cast: &mut Cast, load: Loaders) -> Result<Staged> {
    let names = scene.clip_names();
    let captures = (names.iter())
        .map(|n| (load.capture)(&scene.clips[n]).map_err(|e| Error::Input(format!("scene: clips.{n}: {e}"))))
        .collect::<Result<Vec<Bvh>>>()?;
    let mut schedules = Vec::new();
    let mut members = Vec::new();
    let mut played = Vec::new();
    for (i, a) in scene.actors.iter().enumerate() {
        let at = |e: String| Error::Input(format!("scene: actors[{i}].model: {e}"));
        let m = cast.member(&a.model, a.height, load.model).map_err(at)?;
        let member = &cast.members[m];
        let clips =
            retargeted(member, a, &names, &captures).map_err(|e| Error::Input(format!("scene: actors[{i}]: {e}")))?;
        let seconds: Vec<Option<f32>> =
            clips.iter().map(|c| c.as_ref().map(|b| b.frames().saturating_sub(1) as f32 / b.fps)).collect();
        let times = ClipTimes { names: &names, seconds: &seconds };
        schedules.push(schedule_with_clips(a, i, scene.fps, member.leg_length(), member.rig.body_plan, times)?);
        members.push(m);
        played.push(clips);
    }
    let mut props = Vec::new();
    for (i, p) in scene.props.iter().enumerate() {
        props.push(match &p.file {
            None => None,
            Some(f) => Some((load.model)(f).map_err(|e| Error::Input(format!("scene: props[{i}].file: {e}")))?),
        });
    }
    Ok(Staged { scene, schedules, members, props, played })
}

/// The scene's clips an actor plays, retargeted onto its rig and baked (None for the others).
fn retargeted(
    member: &Member,
    actor: &super::format::Actor,
    names: &[String],
    captures: &[Bvh],
) -> Result<Vec<Option<Baked>>> {
    use crate::motion::retarget;
    let plays = |n: &str| actor.path.iter().flatten().any(|p| p.action.as_ref().and_then(|a| a.clip()) == Some(n));
    (names.iter().zip(captures))
        .map(|(n, b)| {
            let Mover::Biped { human, .. } = &member.mover else { return Ok(None) };
            if !plays(n) {
                return Ok(None);
            }
            let r = retarget::retarget(human, b, &Default::default())
                .map_err(|e| Error::Input(format!("clip \"{n}\": {e}")))?;
            Ok(Some(retarget::bake(human, &r)))
        })
        .collect()
}

impl Staged {
    /// When the last actor finishes (s).
    pub fn end(&self) -> f32 {
        self.schedules.iter().map(|s| s.end()).fold(0.0, f32::max)
    }

    pub fn height(&self, cast: &Cast, actor: usize) -> f32 {
        cast.members[self.members[actor]].rig.height
    }

    /// Every actor's body along its schedule at `fps`.
    pub fn bodies(&self, cast: &mut Cast, fps: f32) -> Result<Vec<Baked>> {
        crate::clip::check_length(self.end(), fps)
            .map_err(|e| Error::Input(format!("scene: too long to animate: {e}")))?;
        let mut out = Vec::with_capacity(self.schedules.len());
        for (i, s) in self.schedules.iter().enumerate() {
            out.push(
                cast.animate(self.members[i], s, fps, &self.played[i])
                    .map_err(|e| Error::Input(format!("scene: actors[{i}].model: {e}")))?,
            );
        }
        Ok(out)
    }

    /// The whole scene as glb: each actor's body animated, every prop.
    pub fn glb(&self, cast: &mut Cast, fps: f32) -> Result<Vec<u8>> {
        use crate::export::gltf::{write_scene_glb, SceneActor};
        let motions = self.bodies(cast, fps)?;
        let actors: Vec<SceneActor> = self
            .scene
            .actors
            .iter()
            .zip(&self.members)
            .zip(&motions)
            .map(|((a, &m), motion)| SceneActor { name: &a.name, rig: &cast.members[m].rig, motion })
            .collect();
        let meshes: Vec<_> =
            self.scene.props.iter().zip(&self.props).flat_map(|(p, m)| super::props::meshes(p, m.as_ref())).collect();
        Ok(write_scene_glb(&actors, &meshes))
    }

    /// The time–position report (CSV, `docs/scene.md`).
    pub fn report(&self, step: f32) -> String {
        super::report::csv(&self.schedules, step)
    }

    fn figures<'a>(&'a self, cast: &Cast) -> Vec<Figure<'a>> {
        (0..self.schedules.len())
            .map(|i| {
                let h = self.height(cast, i);
                Figure { schedule: &self.schedules[i], height: h, eye: EYE * h }
            })
            .collect()
    }

    /// A sight target: an actor's name, else a point `x,y,z`.
    pub fn target(&self, s: &str) -> Result<(Option<usize>, Vec3)> {
        if let Some(i) = self.schedules.iter().position(|x| x.actor == s) {
            return Ok((Some(i), Vec3::ZERO));
        }
        let v: Vec<f32> = s
            .split(',')
            .map(|x| x.trim().parse::<f32>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| Error::Input(format!("\"{s}\" is neither an actor nor x,y,z")))?;
        if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
            return Err(Error::Input(format!("\"{s}\": a point is x,y,z")));
        }
        Ok((None, Vec3::new(v[0], v[1], v[2])))
    }

    /// Line of sight from an actor's eyes to a target at time t.
    pub fn sight(&self, cast: &Cast, from: usize, to: Option<usize>, point: Vec3, t: f32) -> Sight {
        look(&self.figures(cast), &blocks(&self.scene, &self.props), from, to, point, t)
    }

    /// Sight lines `ACTOR:TARGET` every `step` seconds as CSV (t,from,to,visible,distance_m,blocked_by).
    pub fn sight_csv(&self, cast: &Cast, pairs: &[String], step: f32) -> Result<String> {
        let figures = self.figures(cast);
        let blocks = blocks(&self.scene, &self.props);
        let mut wanted = Vec::new();
        for p in pairs {
            let bad = |e: String| Error::Input(format!("line of sight \"{p}\": {e}"));
            let (a, b) = p.split_once(':').ok_or_else(|| bad("write ACTOR:TARGET".into()))?;
            let from =
                self.schedules.iter().position(|s| s.actor == a).ok_or_else(|| bad(format!("no actor \"{a}\"")))?;
            let (to, point) = self.target(b).map_err(|e| bad(e.to_string()))?;
            wanted.push((a, b, from, to, point));
        }
        let mut out = String::from("t,from,to,visible,distance_m,blocked_by\n");
        for k in 0..=((self.end() / step).ceil() as u64) {
            let t = (k as f64 * step as f64) as f32;
            for (a, b, from, to, point) in &wanted {
                let s = look(&figures, &blocks, *from, *to, *point, t);
                out.push_str(&format!(
                    "{t:.3},{a},{b},{},{:.3},{}\n",
                    s.visible,
                    s.distance,
                    s.blocked_by.unwrap_or_default()
                ));
            }
        }
        Ok(out)
    }

    /// Each actor's schedule as `actorkit scene check --json` prints it.
    pub fn schedule_json(&self) -> Value {
        let round = |v: f32| (v as f64 * 1000.0).round() / 1000.0;
        let sc = &self.scene;
        let clips = sc.clip_names();
        json!({
            "fps": sc.fps,
            "actors": self.schedules.iter().zip(&sc.actors).map(|(s, a)| {
                let Some(path) = a.path.as_ref() else {
                    let end = s.state(s.end());
                    return json!({
                        "name": s.actor,
                        "input": a.input.as_ref().map(Vec::len).unwrap_or(0),
                        "ends": {"at": [round(end.pos.x), round(end.pos.y)], "heading_deg": round(end.heading_deg), "time": round(s.end())},
                    });
                };
                json!({
                    "name": s.actor,
                    "start": {"at": path[0].at, "heading_deg": round(s.start_heading)},
                    "points": s.segments.iter().map(|g| json!({
                        "entry": g.entry,
                        "at": path[g.entry].at,
                        "action": match g.clip {
                            Some(c) => format!("clip:{}", clips[c]),
                            None => g.action.as_str().into(),
                        },
                        "frame": round(g.end * sc.fps),
                        "time": round(g.end),
                        "speed_mps": round(g.speed),
                        "gait": g.gait,
                    })).collect::<Vec<_>>(),
                    "warnings": s.warnings,
                })
            }).collect::<Vec<_>>(),
        })
    }
}
