//! An actor's schedule along its path points (paper §4.2.2): every later point says how the
//! actor gets there — an action and one of frames since the previous point (the paper's rule),
//! arrival time, or speed, each rounded to a whole frame. The actor passes through every point on
//! its scheduled frame, at a
//! constant speed along the path between points; corners are rounded by a radius that keeps the
//! turn within the gait's rate: walking turns at most 120°/s, running 90°/s.

use super::format::{Action, Actor};
use super::path::Path;
pub use super::state::{heading_of, State};
use crate::motion::locomotion::{self, ACCEL, CRUISE_OVER_AVERAGE, LIVE_HZ, PATH_TURN_DEG_S};
use crate::rig::BodyPlan;
use crate::{Error, Result};
use glam::Vec2;

pub use super::segment::Segment;
/// Speeds the gaits cover for a leg of this length (m/s): `locomotion::WALK` and `RUN` scaled by
/// the Froude rule; between them a blend.
pub use locomotion::speed_ranges;

fn max_turn_rate(a: Action) -> f32 {
    match a {
        Action::Run => PATH_TURN_DEG_S[1].to_radians(),
        _ => PATH_TURN_DEG_S[0].to_radians(),
    }
}

/// The clips a schedule may play: their names (the scene's order) and, for those this actor
/// plays, how long each lasts on it (s).
#[derive(Debug, Clone, Copy, Default)]
pub struct ClipTimes<'a> {
    pub names: &'a [String],
    pub seconds: &'a [Option<f32>],
}

/// A clip playing at a moment: which, how far into it (s), and the segment it plays over
/// (from and to on the ground, and the heading the actor had when it began).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClipAt {
    pub clip: usize,
    pub time: f32,
    pub from: Vec2,
    pub to: Vec2,
    pub heading_deg: f32,
}

/// Cruising speed and acceleration for `len` metres in `dur` seconds with `ramps` (0–2) ramps
/// at [`ACCEL`], or steeper ones where that would cruise more than 15 % above the average (a
/// short sprint from standing starts harder than a stroll).
fn profile(len: f32, dur: f32, ramps: u32) -> (f32, f32) {
    if ramps == 0 || len <= 0.0 || dur <= 0.0 {
        return (len / dur.max(1e-9), 0.0);
    }
    let r = ramps as f32;
    // Cruising at k × the average needs a = r·k²·len / (2·dur²·(k − 1)).
    let k = CRUISE_OVER_AVERAGE;
    let a = ACCEL.max(r * k * k * len / (2.0 * dur * dur * (k - 1.0)));
    let v = (dur - (dur * dur - 2.0 * r * len / a).max(0.0).sqrt()) * a / r;
    (v, a)
}

#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub actor: String,
    pub path: Path,
    pub segments: Vec<Segment>,
    /// Heading at the start, degrees (0 = +Z, counter-clockwise seen from above).
    pub start_heading: f32,
    pub warnings: Vec<String>,
    /// For an actor driven by recorded input: its state at every 120 Hz step.
    pub live: Option<Vec<State>>,
}

impl Schedule {
    pub fn end(&self) -> f32 {
        if let Some(l) = &self.live {
            return (l.len().saturating_sub(1)) as f32 / LIVE_HZ;
        }
        self.segments.last().map(|s| s.end).unwrap_or(0.0)
    }

    /// The clip playing at time t, if one is.
    pub fn clip_at(&self, t: f32) -> Option<ClipAt> {
        let i = self.segments.iter().position(|s| s.clip.is_some() && s.start < t && t <= s.end)?;
        let seg = &self.segments[i];
        let heading_deg =
            if seg.action.in_place() { self.heading_before(i) } else { heading_of(self.path.at(seg.s0 + 1e-3).1) };
        Some(ClipAt {
            clip: seg.clip?,
            time: t - seg.start,
            from: self.path.at(seg.s0).0,
            to: self.path.at(seg.s1).0,
            heading_deg,
        })
    }

    /// The cruising speed of the segment moving at time t (m/s); None standing, playing a clip,
    /// or under live control.
    pub fn cruise_at(&self, t: f32) -> Option<f32> {
        let seg = self.segments.iter().find(|s| s.start < t && t <= s.end)?;
        (!seg.action.in_place() && seg.clip.is_none()).then_some(seg.peak)
    }

    /// The heading the actor had when it stopped moving before segment i.
    fn heading_before(&self, i: usize) -> f32 {
        (0..i)
            .rev()
            .find(|&k| !self.segments[k].action.in_place())
            .map(|k| heading_of(self.path.at((self.segments[k].s1 - 1e-3).max(self.segments[k].s0)).1))
            .unwrap_or(self.start_heading)
    }

    pub fn state(&self, t: f32) -> State {
        if let Some(l) = &self.live {
            return super::state::state_at(l, LIVE_HZ, t);
        }
        let first = &self.segments[0];
        let hold = |s: &Segment, heading: f32| State {
            pos: self.path.at(s.s1).0,
            heading_deg: heading,
            speed: 0.0,
            action: Action::Stand,
            travelled: s.s1,
        };
        if t <= first.start {
            return State {
                pos: self.path.at(0.0).0,
                heading_deg: self.start_heading,
                speed: 0.0,
                action: Action::Stand,
                travelled: 0.0,
            };
        }
        let i = self.segments.partition_point(|s| s.end < t).min(self.segments.len() - 1);
        let seg = &self.segments[i];
        let heading_before = |i: usize| self.heading_before(i);
        if t > seg.end {
            return hold(seg, heading_before(self.segments.len()));
        }
        if seg.action.in_place() {
            // Stopped at a corner, the actor turns on the spot to face the way on, at the end of
            // the hold (eased, 60°/s on average and 90°/s at most), so it sets off facing the next line.
            let before = heading_before(i);
            let after = self.segments[i + 1..]
                .iter()
                .find(|s| !s.action.in_place())
                .map(|s| heading_of(self.path.at(s.s0 + 1e-3).1))
                .unwrap_or(before);
            let turn = (after - before + 180.0).rem_euclid(360.0) - 180.0;
            let time = (turn.abs() / 60.0).min(seg.end - seg.start);
            let u = if time > 0.0 { ((t - (seg.end - time)) / time).clamp(0.0, 1.0) } else { 0.0 };
            return State {
                pos: self.path.at(seg.s0).0,
                heading_deg: before + turn * u * u * (3.0 - 2.0 * u),
                speed: 0.0,
                action: seg.action,
                travelled: seg.s0,
            };
        }
        let (dist, speed) = seg.progress(t - seg.start);
        let along = seg.s0 + dist;
        let p = self.path.at(along).0;
        // The heading just before the end: at a sharp corner (a hold) the end point's own
        // direction is already the next line's.
        let d = self.path.at(along.min(seg.s1 - 1e-4).max(seg.s0)).1;
        State { pos: p, heading_deg: heading_of(d), speed, action: seg.action, travelled: along }
    }
}

/// How long a segment takes and why, before the path's corners are known: as the point says, else
/// (a clip) as long as the clip lasts.
fn duration(
    pt: &super::format::PathPoint,
    length: f32,
    prev_time: f32,
    fps: f32,
    clip_seconds: Option<f32>,
) -> std::result::Result<f32, String> {
    if let Some(n) = pt.frames {
        return Ok(n as f32 / fps);
    }
    if let Some(a) = pt.arrive {
        if a <= prev_time {
            return Err(format!("arrive {a} s is not after the previous point ({prev_time:.3} s)"));
        }
        return Ok(a - prev_time);
    }
    if let (None, Some(c)) = (pt.speed, clip_seconds) {
        return Ok(c);
    }
    let v = pt.speed.unwrap_or(1.0);
    Ok(length / v)
}

/// Schedules a biped (scene entry `index`) whose legs are `leg_length` long.
pub fn schedule(actor: &Actor, index: usize, fps: f32, leg_length: f32) -> Result<Schedule> {
    schedule_for(actor, index, fps, leg_length, BodyPlan::Biped)
}

/// Schedules an actor of body plan `plan`: a biped walks and runs, a many-legged body takes its
/// own gaits (`footfalls::patterns`), each within its speeds.
pub fn schedule_for(actor: &Actor, index: usize, fps: f32, leg_length: f32, plan: BodyPlan) -> Result<Schedule> {
    schedule_with_clips(actor, index, fps, leg_length, plan, ClipTimes::default())
}

/// [`schedule_for`] with the scene's clips: a `clip:NAME` segment lasts as long as the clip
/// does on this actor unless the point says otherwise.
pub fn schedule_with_clips(
    actor: &Actor,
    index: usize,
    fps: f32,
    leg_length: f32,
    plan: BodyPlan,
    clips: ClipTimes,
) -> Result<Schedule> {
    let Some(path) = actor.path.as_ref() else {
        // Live input: walking and running speeds; a many-legged body takes the gait the speed
        // calls for as it goes.
        return recorded(actor, index, leg_length);
    };
    let at = Place { index };
    let pts: Vec<Vec2> = path.iter().map(|p| Vec2::new(p.at[0], p.at[1])).collect();
    let (actions, played) = entry_actions(path, &pts, &at, clips.names)?;
    if plan != BodyPlan::Biped && played.iter().any(Option::is_some) {
        let k = played.iter().position(Option::is_some).unwrap_or(0) + 1;
        return Err(Error::Input(format!(
            "{}: captured clips are retargeted onto bipeds; this actor is a {}",
            at.field(k, ".action"),
            plan.as_str()
        )));
    }
    let timing = Timing { actions: &actions, clips: &played, seconds: clips.seconds };
    let corners = Corners::of(&pts, &actions);
    let build = |radius: &[f32]| Path::new(&corners.verts, radius);
    // Two passes: time the segments on sharp corners, round each corner for the speeds found,
    // and time them again on the rounded path.
    let mut geo = build(&vec![0f32; corners.verts.len()]);
    let first = time_segments(path, &timing, &geo, &corners, fps, &at)?;
    geo = build(&corners.radii(&first, leg_length));
    let mut segments = time_segments(path, &timing, &geo, &corners, fps, &at)?;
    let mut warnings = if plan == BodyPlan::Biped {
        super::speeds::gaits_for_speeds(&mut segments, leg_length, &|k, f| at.field(k, f))?
    } else {
        super::speeds::legged_gaits_for_speeds(&mut segments, plan, leg_length, &|k, f| at.field(k, f))?;
        Vec::new()
    };
    warnings.extend(corner_warnings(&segments, &geo, &corners, index));
    let start_heading = actor.heading.unwrap_or_else(|| heading_of(geo.at(0.0).1));
    let end = segments.last().map(|s| s.end).unwrap_or(0.0);
    let most = crate::clip::MAX_FRAMES as f32 / 30.0;
    if end > most {
        return Err(Error::Input(format!(
            "scene: actors[{index}].path: the schedule lasts {end:.0} s; the most is {most:.0} s (an hour)"
        )));
    }
    Ok(Schedule { actor: actor.name.clone(), path: geo, segments, start_heading, warnings, live: None })
}

/// Where in the scene file an error is: `scene: actors[i].path[k]…`.
struct Place {
    index: usize,
}

impl Place {
    fn field(&self, k: usize, f: &str) -> String {
        format!("scene: actors[{}].path[{k}]{f}", self.index)
    }
}

/// Recorded input: the live controller replays it from its start once; the schedule reads its states.
fn recorded(actor: &Actor, index: usize, leg_length: f32) -> Result<Schedule> {
    let input = actor.input.as_deref().unwrap_or(&[]);
    let heading = actor.heading.unwrap_or(0.0);
    let start = actor.start.map(Vec2::from).unwrap_or(Vec2::ZERO);
    let states = super::live::run(input, start, heading, leg_length, index, None)?;
    Ok(from_states(&actor.name, start, heading, states))
}

/// The schedule of an actor driven by live control, from the controller's states at every
/// `live::STEP_HZ` step (what the studio's live mode has already run).
pub fn from_states(actor: &str, start: Vec2, heading: f32, states: Vec<State>) -> Schedule {
    Schedule {
        actor: actor.into(),
        path: Path::new(&[start], &[0.0]),
        segments: vec![],
        start_heading: heading,
        warnings: vec![],
        live: Some(states),
    }
}

/// The action of every entry after the first (index k − 1 for entry k), checked: in-place
/// entries repeat the point and take no speed; moving ones must go somewhere.
/// A clip plays along a segment that goes somewhere (as a walk, for the path) or in place (as a
/// stand); the second list is each entry's clip.
fn entry_actions(
    path: &[super::format::PathPoint],
    pts: &[Vec2],
    at: &Place,
    clip_names: &[String],
) -> Result<(Vec<Action>, Vec<Option<usize>>)> {
    use super::format::Act;
    let mut actions = Vec::with_capacity(path.len().saturating_sub(1));
    let mut clips = Vec::with_capacity(actions.capacity());
    for k in 1..path.len() {
        let act = path[k].action.as_ref().ok_or_else(|| {
            Error::Input(format!("{}: every point after the first needs an action", at.field(k, ".action")))
        })?;
        let moved = pts[k].distance(pts[k - 1]);
        if let Act::Clip(name) = act {
            let c = clip_names.iter().position(|n| n == name).ok_or_else(|| {
                Error::Input(format!("{}: no clip \"{name}\" in the scene's clips", at.field(k, ".action")))
            })?;
            if moved < 0.01 && path[k].speed.is_some() {
                return Err(Error::Input(format!(
                    "{}: clip:{name} plays in place here: give frames or arrive, not speed",
                    at.field(k, ".speed")
                )));
            }
            actions.push(if moved < 0.01 { Action::Stand } else { Action::Walk });
            clips.push(Some(c));
            continue;
        }
        let Act::Gait(action) = *act else { unreachable!("a clip is handled above") };
        if action.in_place() && moved > 0.01 {
            return Err(Error::Input(format!(
                "{}: {} stays in place, so \"at\" must repeat the previous point ({:.2} m away)",
                at.field(k, ".at"),
                action.as_str(),
                moved
            )));
        }
        if action.in_place() && path[k].speed.is_some() {
            return Err(Error::Input(format!(
                "{}: {} stays in place: give frames or arrive, not speed",
                at.field(k, ".speed"),
                action.as_str()
            )));
        }
        if !action.in_place() && moved < 0.01 {
            return Err(Error::Input(format!(
                "{}: a {} needs somewhere to go; use mark-time or stand to stay",
                at.field(k, ".at"),
                action.as_str()
            )));
        }
        actions.push(action);
        clips.push(None);
    }
    Ok((actions, clips))
}

/// What times the segments: each entry's action and clip, and the clips' lengths.
struct Timing<'a> {
    actions: &'a [Action],
    clips: &'a [Option<usize>],
    seconds: &'a [Option<f32>],
}

/// The geometric path's corners: its distinct points, the vertex each entry ends at, and the
/// actions into and out of each vertex (their turn rates decide its radius).
struct Corners {
    verts: Vec<Vec2>,
    vertex_of_entry: Vec<usize>,
    actions_at: Vec<Vec<Action>>,
}

impl Corners {
    fn of(pts: &[Vec2], actions: &[Action]) -> Corners {
        let mut c = Corners { verts: vec![pts[0]], vertex_of_entry: vec![0; pts.len()], actions_at: vec![vec![]] };
        for k in 1..pts.len() {
            let a = actions[k - 1];
            if !a.in_place() {
                c.actions_at.last_mut().unwrap().push(a);
                c.verts.push(pts[k]);
                c.actions_at.push(vec![a]);
            }
            c.vertex_of_entry[k] = c.verts.len() - 1;
        }
        c
    }

    /// Each corner's radius: the one that keeps the turn within the gait's rate at the speeds of
    /// `segments`; 0 where the actor stops there (it turns on the spot).
    fn radii(&self, segments: &[Segment], leg_length: f32) -> Vec<f32> {
        let mut radius = vec![0f32; self.verts.len()];
        let verts = &self.verts;
        for (v, acts) in self.actions_at.iter().enumerate() {
            if v == 0 || v + 1 >= verts.len() {
                continue;
            }
            let peak_into = |w: usize| {
                segments
                    .iter()
                    .filter(|s| !s.action.in_place() && self.vertex_of_entry[s.entry] == w)
                    .map(|s| s.peak)
                    .fold(0.0, f32::max)
            };
            let (v_in, v_out) = (peak_into(v), peak_into(v + 1));
            if segments.iter().any(|s| s.action.in_place() && self.vertex_of_entry[s.entry] == v) {
                continue;
            }
            let rate = acts.iter().map(|&a| max_turn_rate(a)).fold(f32::INFINITY, f32::min);
            let (d1, d2) =
                ((verts[v] - verts[v - 1]).normalize_or_zero(), (verts[v + 1] - verts[v]).normalize_or_zero());
            let phi = crate::geom::atan2(d1.perp_dot(d2), d1.dot(d2));
            // Turning at `rate` while moving at v needs curvature v / rate at most.
            radius[v] = super::path::corner_for(phi, 0.9 * rate / v_in.max(v_out).max(1e-3)).max(0.1 * leg_length);
        }
        radius
    }
}

/// The segments along `geo`: each entry's duration rounded so its point is reached on a whole
/// frame, its speed, and its start and stop ramps (from rest: the start or a hold before it;
/// to rest: a hold after it or the end).
fn time_segments(
    path: &[super::format::PathPoint],
    timing: &Timing,
    geo: &Path,
    corners: &Corners,
    fps: f32,
    at: &Place,
) -> Result<Vec<Segment>> {
    let actions = timing.actions;
    let mut segments = Vec::with_capacity(actions.len());
    let mut t = 0.0f32;
    for k in 1..path.len() {
        let action = actions[k - 1];
        let clip = timing.clips[k - 1];
        let clip_seconds = clip.and_then(|c| timing.seconds.get(c).copied().flatten());
        let (s0, s1) = (geo.vertex_at[corners.vertex_of_entry[k - 1]], geo.vertex_at[corners.vertex_of_entry[k]]);
        let len = s1 - s0;
        let dt = duration(&path[k], len, t, fps, clip_seconds)
            .map_err(|e| Error::Input(format!("{}: {e}", at.field(k, ""))))?;
        let dt = ((t + dt) * fps).round().max((t * fps).round() + 1.0) / fps - t;
        let speed = if action.in_place() { 0.0 } else { len / dt };
        let rest = |j: usize| j == 0 || j >= path.len() || actions[j - 1].in_place();
        let ramp = if action.in_place() { [false, false] } else { [rest(k - 1), rest(k + 1)] };
        let (peak, accel) =
            if action.in_place() { (0.0, 0.0) } else { profile(len, dt, ramp.iter().filter(|r| **r).count() as u32) };
        segments.push(Segment {
            entry: k,
            action,
            start: t,
            end: t + dt,
            s0,
            s1,
            speed,
            gait: action.as_str().into(),
            ramp,
            peak,
            accel,
            clip,
        });
        t += dt;
    }
    Ok(segments)
}

/// Checks each segment's speed against what its gait can make for this leg length (an error
/// naming the speeds possible), and names the blend of a speed between walking and running.
/// Corners the gait cannot turn smoothly (the radius was capped by short segments): each corner's
/// curvature at the faster of the speeds into and out of it.
fn corner_warnings(segments: &[Segment], geo: &Path, corners: &Corners, index: usize) -> Vec<String> {
    let verts = &corners.verts;
    let mut warnings = Vec::new();
    for v in 1..verts.len().saturating_sub(1) {
        let speed = segments
            .iter()
            .filter(|s| {
                let w = corners.vertex_of_entry[s.entry];
                !s.action.in_place() && (w == v || w == v + 1)
            })
            .map(|s| s.peak)
            .fold(0.0, f32::max);
        let rate = geo.corner_curvature[v] * speed;
        if rate > max_turn_rate(Action::Walk) * 1.001 {
            warnings.push(format!(
                "scene: actors[{index}]: the corner at ({:.2}, {:.2}) is tighter than the gait can turn smoothly ({:.0}°/s)",
                verts[v].x,
                verts[v].y,
                rate.to_degrees()
            ));
        }
    }
    warnings
}

#[cfg(test)]
#[path = "schedule_tests.rs"]
mod tests;
