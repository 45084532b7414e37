//! The scene file (JSON, `version: 1`): actors with path points or recorded input, props,
//! cameras, labels, captured clips. Unknown fields are rejected; every error names the field
//! (serde's path). The JSON Schema is docs/scene.schema.json.

use serde::Deserialize;
use std::collections::BTreeMap;

pub const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub version: u32,
    #[serde(default = "default_fps")]
    pub fps: f32,
    #[serde(default)]
    pub ground: Option<Ground>,
    pub actors: Vec<Actor>,
    #[serde(default)]
    pub props: Vec<Prop>,
    #[serde(default)]
    pub cameras: Vec<Camera>,
    #[serde(default)]
    pub labels: Vec<Label>,
    /// Captured motions a path point may play (`"action": "clip:NAME"`): name → BVH file,
    /// relative to the scene file. Retargeted onto each actor that plays them.
    #[serde(default)]
    pub clips: BTreeMap<String, String>,
}

impl Scene {
    /// The clips' names in order: a clip's index in a schedule is its place here.
    pub fn clip_names(&self) -> Vec<String> {
        self.clips.keys().cloned().collect()
    }
}

fn default_fps() -> f32 {
    30.0
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ground {
    /// Width (x) and depth (z) in metres, centred on the origin.
    pub size: [f32; 2],
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actor {
    pub name: String,
    /// Model file, relative to the scene file.
    pub model: String,
    #[serde(default)]
    pub height: Option<f32>,
    /// Start heading in degrees (0 = facing +Z, counter-clockwise seen from above); by default
    /// the direction of the first segment.
    #[serde(default)]
    pub heading: Option<f32>,
    #[serde(default)]
    pub path: Option<Vec<PathPoint>>,
    /// A recorded command stream (from the studio's live control): replayed exactly.
    #[serde(default)]
    pub input: Option<Vec<Command>>,
    /// Where an actor with recorded input starts, on the ground [x, z] (default the origin).
    #[serde(default)]
    pub start: Option<[f32; 2]>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathPoint {
    /// Ground position [x, z] in metres.
    pub at: [f32; 2],
    /// How the actor gets here from the previous point (absent on the first point): a gait, or
    /// `clip:NAME`, one of the scene's `clips` played in place or along the segment.
    #[serde(default)]
    pub action: Option<Act>,
    /// Exactly one of: frames since the previous point, arrival time (seconds since the scene
    /// starts), or speed (m/s); a clip may give none (it takes as long as it lasts).
    #[serde(default)]
    pub frames: Option<i64>,
    #[serde(default)]
    pub arrive: Option<f32>,
    #[serde(default)]
    pub speed: Option<f32>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    Walk,
    Run,
    /// A many-legged body's gaits (a quadruped's trot and gallop; an insect's wave).
    Trot,
    Gallop,
    Wave,
    MarkTime,
    Stand,
    /// Jumping on the spot (a live `jump` command, or an in-place path entry).
    Jump,
}

/// A path point's action as written: a gait, or a captured clip by name.
#[derive(Debug, Clone, PartialEq)]
pub enum Act {
    Gait(Action),
    Clip(String),
}

impl Act {
    pub fn clip(&self) -> Option<&str> {
        match self {
            Act::Clip(name) => Some(name),
            Act::Gait(_) => None,
        }
    }
}

impl<'de> Deserialize<'de> for Act {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Act, D::Error> {
        use serde::de::{Error, IntoDeserializer};
        let s = String::deserialize(d)?;
        if let Some(name) = s.strip_prefix("clip:") {
            return Ok(Act::Clip(name.to_string()));
        }
        Action::deserialize(s.as_str().into_deserializer())
            .map(Act::Gait)
            .map_err(|e: serde::de::value::Error| D::Error::custom(format!("{e} (or clip:NAME)")))
    }
}

impl Action {
    pub fn as_str(self) -> &'static str {
        match self {
            Action::Walk => "walk",
            Action::Run => "run",
            Action::Trot => "trot",
            Action::Gallop => "gallop",
            Action::Wave => "wave",
            Action::MarkTime => "mark-time",
            Action::Stand => "stand",
            Action::Jump => "jump",
        }
    }
    /// The action a scene names (`walk`, `trot`, `mark-time`...).
    pub fn parse(s: &str) -> Option<Action> {
        serde_json::from_value(serde_json::Value::String(s.into())).ok()
    }
    pub fn in_place(self) -> bool {
        matches!(self, Action::MarkTime | Action::Stand | Action::Jump)
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Command {
    /// Simulation step (120 per second) at which the command takes effect.
    pub step: u64,
    pub command: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prop {
    pub name: String,
    /// A box of this size (x, y, z metres) — or a model `file`.
    #[serde(default)]
    pub r#box: Option<[f32; 3]>,
    #[serde(default)]
    pub file: Option<String>,
    #[serde(default)]
    pub position: [f32; 3],
    /// Rotation about Y, degrees.
    #[serde(default)]
    pub rotation: f32,
    #[serde(default = "one")]
    pub scale: f32,
}

fn one() -> f32 {
    1.0
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub name: String,
    #[serde(default)]
    pub position: Option<[f32; 3]>,
    #[serde(default)]
    pub look_at: Option<[f32; 3]>,
    /// Vertical field of view, degrees.
    #[serde(default = "fov")]
    pub fov: f32,
    /// An actor's eye view instead of a fixed camera.
    #[serde(default)]
    pub actor: Option<String>,
}

fn fov() -> f32 {
    50.0
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Label {
    pub text: String,
    pub at: [f32; 3],
}

/// Parses and validates a scene. Errors name the field (`actors[1].path[2].frames`) and, for
/// malformed JSON, the line and column.
pub fn parse(text: &str) -> crate::Result<Scene> {
    // The version first, so a newer file gets that message rather than a field complaint.
    let probe: serde_json::Value =
        serde_json::from_str(text).map_err(|e| crate::Error::Input(format!("scene: {e}")))?;
    match probe.get("version").and_then(|v| v.as_u64()) {
        Some(v) if v as u32 > VERSION => {
            return Err(crate::Error::Input(format!(
                "scene: version {v} is newer than this actorkit reads (version {VERSION})"
            )));
        }
        Some(_) => {}
        None => return Err(crate::Error::Input("scene: field \"version\" is missing or not a whole number".into())),
    }
    let de = &mut serde_json::Deserializer::from_str(text);
    let scene: Scene = serde_path_to_error::deserialize(de)
        .map_err(|e| crate::Error::Input(format!("scene: {}: {}", e.path(), e.inner())))?;
    validate(&scene)?;
    Ok(scene)
}

/// A field's error: `scene: FIELD: WHY`.
fn bad(field: String, why: &str) -> crate::Error {
    crate::Error::Input(format!("scene: {field}: {why}"))
}

/// The checks the types cannot make: the scene's rate, each actor, each clip and prop.
fn validate(s: &Scene) -> crate::Result<()> {
    if !(s.fps.is_finite() && s.fps > 0.0 && s.fps <= 1000.0) {
        return Err(bad("fps".into(), "must be a positive number of frames per second"));
    }
    if s.actors.is_empty() {
        return Err(bad("actors".into(), "a scene needs at least one actor"));
    }
    for (i, a) in s.actors.iter().enumerate() {
        validate_actor(s, i, a)?;
    }
    for (name, file) in &s.clips {
        if name.is_empty() || file.is_empty() {
            return Err(bad(format!("clips.{name}"), "a clip needs a name and a BVH file"));
        }
    }
    for (i, p) in s.props.iter().enumerate() {
        if p.r#box.is_some() == p.file.is_some() {
            return Err(bad(format!("props[{i}]"), "a prop is either a box or a file"));
        }
        if !(p.position.iter().all(|v| v.is_finite()) && p.rotation.is_finite() && p.scale.is_finite() && p.scale > 0.0)
        {
            return Err(bad(format!("props[{i}].position"), "position, rotation and scale must be finite (scale > 0)"));
        }
    }
    Ok(())
}

/// Actor `i`: its height and heading, a path or an input (not both), and each path point.
fn validate_actor(s: &Scene, i: usize, a: &Actor) -> crate::Result<()> {
    let f = |x: &str| format!("actors[{i}].{x}");
    if let Some(h) = a.height {
        if !(h.is_finite() && h > 0.0) {
            return Err(bad(f("height"), "must be a positive number of metres"));
        }
    }
    if a.heading.is_some_and(|h| !h.is_finite()) {
        return Err(bad(f("heading"), "must be a number of degrees"));
    }
    match (&a.path, &a.input) {
        (Some(_), Some(_)) => return Err(bad(f("path"), "an actor has either a path or an input, not both")),
        (None, None) => return Err(bad(f("path"), "an actor needs a path (or a recorded input)")),
        _ => {}
    }
    if a.start.is_some() && a.input.is_none() {
        return Err(bad(
            f("start"),
            "only an actor with recorded input has a start (a path starts at its first point)",
        ));
    }
    if a.start.is_some_and(|s| !s.iter().all(|v| v.is_finite())) {
        return Err(bad(f("start"), "coordinates must be finite numbers"));
    }
    if let Some(p) = &a.path {
        if p.len() < 2 {
            return Err(bad(f("path"), "a path needs at least two points (where it starts and where it goes)"));
        }
        for (k, pt) in p.iter().enumerate() {
            validate_point(s, |x: &str| format!("actors[{i}].path[{k}].{x}"), k == 0, pt)?;
        }
    }
    Ok(())
}

/// One path point: finite, and (past the first) an action with exactly one of frames, arrive
/// or speed — at most one for a clip, which may take its own length.
fn validate_point(s: &Scene, g: impl Fn(&str) -> String, first: bool, pt: &PathPoint) -> crate::Result<()> {
    if !pt.at.iter().all(|v| v.is_finite()) {
        return Err(bad(g("at"), "coordinates must be finite numbers"));
    }
    let given = [pt.frames.is_some(), pt.arrive.is_some(), pt.speed.is_some()].iter().filter(|x| **x).count();
    if first {
        if pt.action.is_some() || given > 0 {
            return Err(bad(g("action"), "the first point is where the actor starts: it takes only \"at\""));
        }
        return Ok(());
    }
    if pt.action.is_none() {
        return Err(bad(g("action"), "missing: walk, run, mark-time or stand"));
    }
    if let Some(name) = pt.action.as_ref().and_then(Act::clip) {
        if !s.clips.contains_key(name) {
            let known = s.clip_names().join(", ");
            let why = if known.is_empty() {
                format!("no clip \"{name}\": the scene's \"clips\" name none")
            } else {
                format!("no clip \"{name}\" among the scene's clips ({known})")
            };
            return Err(bad(g("action"), &why));
        }
        if given > 1 {
            return Err(bad(g("frames"), "give at most one of frames, arrive or speed (none: as long as the clip)"));
        }
    } else if given != 1 {
        return Err(bad(g("frames"), "give exactly one of frames, arrive or speed"));
    }
    if pt.frames.is_some_and(|n| n <= 0) {
        return Err(bad(g("frames"), "must be a positive number of frames"));
    }
    if pt.arrive.is_some_and(|t| !(t.is_finite() && t >= 0.0)) {
        return Err(bad(g("arrive"), "must be a time in seconds, ≥ 0"));
    }
    if pt.speed.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
        return Err(bad(g("speed"), "must be a positive number of m/s"));
    }
    Ok(())
}
