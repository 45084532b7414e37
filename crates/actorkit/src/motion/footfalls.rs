//! Gaits of bodies with more than two legs, from one footfall planner: every leg steps on one
//! clock with its own phase (when it sets down, as a share of the stride) and the gait's duty
//! factor (the share of the stride it is down). Each stance plants the foot where the body will
//! be at its middle — the bind-pose stance carried along — so a planted foot never moves; a swing
//! carries it to the next foothold on an arc. Speeds and strides scale with the leg by dynamic
//! similarity: v = √(Fr·g·leg) and stride = 2.3·Fr^0.3 leg lengths (Alexander 1976).
//!
//! Footfall patterns (Alexander & Jayes 1983 for the quadruped's; Wilson 1966 for the insect's):
//! - quadruped walk: lateral sequence LH → LF → RH → RF, duty 0.65; trot: diagonal pairs, duty
//!   0.45; gallop (transverse): LH, RH, LF, RF with a flight phase, duty 0.3;
//! - six or eight legs: alternating tripod / tetrapod (L1 R2 L3 [R4] against R1 L2 R3 [L4]), duty
//!   0.55; wave: a ripple from the back leg forward on each side, the sides half a stride apart,
//!   duty 0.75;
//! - every plan: stand, mark time (the walking pattern in place) and jump.

use super::legged::{solve, Legged};
use super::locomotion::ACCEL;
use super::shape::{smooth, Options};
use crate::clip::{Clip, Feet, Key};
use crate::pose::Pose;
use crate::rig::anatomy::Side;
use crate::rig::BodyPlan;
use crate::{Error, Result};
use glam::Vec3;

const G: f32 = 9.81;

/// A stepping gait: its footfall pattern and numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pattern {
    pub name: &'static str,
    pub footfalls: Footfalls,
    /// Share of a stride each foot is down.
    pub duty: f32,
    /// Froude number v²/(g·leg) it cruises at (0 in place).
    pub froude: f32,
    /// Swing lift, in leg lengths.
    pub lift: f32,
    /// The Froude numbers it covers on a path (Alexander & Jayes 1983 for the quadruped's).
    pub froude_band: [f32; 2],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Footfalls {
    LateralWalk,
    Trot,
    Gallop,
    /// Alternating tripod (six legs) or tetrapod (eight).
    Alternating,
    Wave,
}

const WALK: Pattern = Pattern {
    name: "walk",
    footfalls: Footfalls::LateralWalk,
    duty: 0.65,
    froude: 0.25,
    lift: 0.12,
    froude_band: [0.01, 0.5],
};
const TROT: Pattern =
    Pattern { name: "trot", footfalls: Footfalls::Trot, duty: 0.45, froude: 1.0, lift: 0.16, froude_band: [0.4, 2.5] };
const GALLOP: Pattern = Pattern {
    name: "gallop",
    footfalls: Footfalls::Gallop,
    duty: 0.3,
    froude: 3.0,
    lift: 0.2,
    froude_band: [2.0, 9.0],
};
const TRIPOD: Pattern = Pattern {
    name: "tripod",
    footfalls: Footfalls::Alternating,
    duty: 0.55,
    froude: 0.1,
    lift: 0.25,
    froude_band: [0.005, 0.5],
};
const TETRAPOD: Pattern = Pattern { name: "tetrapod", ..TRIPOD };
const WAVE: Pattern = Pattern {
    name: "wave",
    footfalls: Footfalls::Wave,
    duty: 0.75,
    froude: 0.03,
    lift: 0.2,
    froude_band: [0.001, 0.15],
};

/// The stepping gaits a body plan offers; the first is its walk.
pub fn patterns(plan: BodyPlan) -> Vec<Pattern> {
    match plan {
        BodyPlan::Quadruped => vec![WALK, TROT, GALLOP],
        BodyPlan::Hexapod => vec![Pattern { name: "walk", ..TRIPOD }, TRIPOD, WAVE],
        BodyPlan::Octopod => vec![Pattern { name: "walk", ..TETRAPOD }, TETRAPOD, WAVE],
        BodyPlan::Multiped => vec![Pattern { name: "walk", ..WAVE }, WAVE],
        BodyPlan::Biped | BodyPlan::None => Vec::new(),
    }
}

/// Every motion a body plan offers, by name.
pub fn motions(plan: BodyPlan) -> Vec<&'static str> {
    let mut out: Vec<&str> = patterns(plan).iter().map(|p| p.name).collect();
    if !out.is_empty() {
        out.extend(["mark-time", "jump", "stand"]);
    }
    out
}

/// The pattern a plan steps with for a motion name (`walk`, `trot`...), if it has one.
pub fn pattern(plan: BodyPlan, name: &str) -> Option<Pattern> {
    patterns(plan).into_iter().find(|p| p.name == name)
}

/// The speeds (m/s) a pattern covers on a path for legs `leg` long.
pub fn speed_band(p: &Pattern, leg: f32) -> [f32; 2] {
    p.froude_band.map(|fr| (fr * G * leg).sqrt())
}

/// When leg `k` sets down, as a share of the stride.
fn phase(g: &Legged, k: usize, f: Footfalls) -> f32 {
    let leg = &g.legs[k];
    let right = leg.side == Side::Right;
    let rows = g.legs.iter().filter(|l| l.side == leg.side).count().max(1);
    let hind = leg.row + 1 == rows;
    match f {
        Footfalls::LateralWalk => 0.5 * f32::from(u8::from(right)) + if hind { 0.0 } else { 0.25 },
        Footfalls::Trot => {
            if right != hind {
                0.5
            } else {
                0.0
            }
        }
        Footfalls::Gallop => (if hind { 0.0 } else { 0.5 }) + if right { 0.1 } else { 0.0 },
        Footfalls::Alternating => 0.5 * ((leg.row + usize::from(right)) % 2) as f32,
        Footfalls::Wave => ((rows - 1 - leg.row) as f32 / rows as f32 + if right { 0.5 } else { 0.0 }).fract(),
    }
}

/// How far (leg lengths, each way) a planted foot sweeps under its hip at most: a leg of two
/// segments reaches less than an animal's of three, so a longer stride is made up by cadence.
const SWEEP: f32 = 0.28;

/// The share of a swing at either end in which the foot only rises or sets down.
const LIFT_FIRST: f32 = 0.12;

/// A pattern's cruising speed (m/s) and stride (m) for legs `leg` long: Alexander's stride,
/// shortened to what the planted feet can sweep.
pub fn speed_and_stride(p: &Pattern, leg: f32) -> (f32, f32) {
    let stride = leg * 2.3 * libm::powf(p.froude.max(1e-6), 0.3);
    ((p.froude * G * leg).sqrt(), stride.min(2.0 * SWEEP * leg / p.duty))
}

/// The clip of motion `name` for a many-legged body; an unknown name is an error listing the
/// motions it offers.
pub fn synthesize(g: &Legged, name: &str, o: &Options) -> Result<Clip> {
    if !(o.fps.is_finite() && o.fps > 0.0 && o.seconds.is_finite() && o.seconds > 0.0) {
        return Err(Error::Input("a gait needs a positive frame rate and length".into()));
    }
    crate::clip::check_length(o.seconds, o.fps)?;
    let walk = patterns(g.plan).first().copied();
    let found = patterns(g.plan).into_iter().find(|p| p.name == name);
    let plan = match (name, found, walk) {
        (_, Some(p), _) => Plan::stepping(g, p, o, false),
        ("mark-time", _, Some(w)) => Plan::stepping(g, Pattern { name: "mark-time", ..w }, o, true),
        ("jump", _, Some(_)) => Plan::jump(g, o),
        ("stand", _, Some(_)) => Plan::stand(g, o),
        _ => {
            return Err(Error::Input(format!(
                "a {} cannot {name}: its motions are {}",
                g.plan.as_str(),
                motions(g.plan).join(", ")
            )))
        }
    };
    Ok(plan.clip(g, name, o))
}

/// Where the body and every foot are at each frame, and which feet are down.
struct Plan {
    frames: Vec<Frame>,
    down: Vec<Feet>,
}

/// How far (degrees) a tail, neck or other chain off the body swings each way with the stride.
const SWAY_DEG: f32 = 4.0;

impl Plan {
    /// Stepping in a straight line: the body speeds up at [`ACCEL`], cruises, and slows to a stop
    /// a stride before the end (in place for mark time); then each foot sets down where it stands.
    fn stepping(g: &Legged, p: Pattern, o: &Options, in_place: bool) -> Plan {
        let (v, stride) = speed_and_stride(&p, g.leg_length);
        let period = if in_place { speed_and_stride(&WALK, g.leg_length).1 / v.max(1e-6) } else { stride / v };
        let n = (o.seconds * o.fps).round() as usize + 1;
        let stop = (o.seconds - period).max(0.0);
        // Setting off and stopping take a stride at least (a small animal's ACCEL is instant).
        let accel = ACCEL.min(v / period);
        let speed = |t: f32| if in_place { 0.0 } else { v.min(accel * t).min(accel * (stop - t)).max(0.0) };
        let mut course = Course::new(o.fps, n);
        let start = glam::Vec2::new(g.body.bind[0].x, g.body.bind[0].z);
        let dt = course.dt();
        let mut travel = 0.0;
        for j in 0..course.samples() {
            let t = j as f32 * dt;
            if j > 0 {
                travel += speed(t - 0.5 * dt) * dt;
            }
            course.push(start + glam::Vec2::Y * travel, 0.0, t / period, p, true, in_place);
        }
        course.plan(g)
    }

    fn stand(g: &Legged, o: &Options) -> Plan {
        let n = (o.seconds * o.fps).round() as usize + 1;
        let on_ground = |s: &Vec3| {
            let p = g.body.bind[0] + *s;
            Vec3::new(p.x, g.ground, p.z)
        };
        let feet: Vec<Vec3> = g.stance().iter().map(on_ground).collect();
        let still = Frame { body: Vec3::ZERO, heading: 0.0, feet, sway: 0.0 };
        Plan { frames: vec![still; n], down: vec![Feet::all(g.legs.len()); n] }
    }

    /// A standing jump: crouch, spring up, a flight as high as a fifth of the leg, land, recover.
    fn jump(g: &Legged, o: &Options) -> Plan {
        let mut plan = Plan::stand(g, o);
        let leg = g.leg_length;
        let rise = 0.2 * leg;
        let flight = 2.0 * (2.0 * rise / G).sqrt();
        let crouch = 0.15 * leg;
        let (t_crouch, t_push, t_land, t_recover) = (0.35, 0.12, 0.15, 0.35);
        let start = ((o.seconds - (t_crouch + t_push + flight + t_land + t_recover)) * 0.5).max(0.0);
        for (f, frame) in plan.frames.iter_mut().enumerate() {
            let t = f as f32 / o.fps - start;
            let mut y = 0.0;
            let mut air = false;
            let mut lift = 0.0;
            if t <= 0.0 {
            } else if t < t_crouch {
                y = -crouch * smooth(t / t_crouch);
            } else if t < t_crouch + t_push {
                y = -crouch * (1.0 - smooth((t - t_crouch) / t_push));
            } else if t < t_crouch + t_push + flight {
                let s = t - t_crouch - t_push;
                let v0 = G * flight * 0.5;
                y = v0 * s - 0.5 * G * s * s;
                air = true;
                lift = y;
            } else if t < t_crouch + t_push + flight + t_land {
                y = -crouch * smooth((t - t_crouch - t_push - flight) / t_land);
            } else {
                let s = (t - t_crouch - t_push - flight - t_land) / t_recover;
                y = -crouch * (1.0 - smooth(s));
            }
            frame.body.y = y;
            if air {
                plan.down[f] = Feet::NONE;
                for p in frame.feet.iter_mut() {
                    p.y += lift;
                }
            }
        }
        plan
    }

    /// Keys, one per frame: the body placed, each foot solved onto its place.
    fn clip(&self, g: &Legged, name: &str, o: &Options) -> Clip {
        let mut clip = Clip::new(name, o.fps);
        clip.planted = true;
        let swaying = swaying_chains(g);
        for (f, (frame, &down)) in self.frames.iter().zip(&self.down).enumerate() {
            clip.keys.push(Key { frame: f as u32, pose: frame.pose(g, &swaying), contact: down });
        }
        clip
    }
}

/// One frame of a plan.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The root's offset from its bind position, and its heading (rad, about +Y).
    pub body: Vec3,
    pub heading: f32,
    pub feet: Vec<Vec3>,
    /// The sway of the tail, neck and other chains off the body, −1…1 (0 standing still).
    pub sway: f32,
}

impl Frame {
    /// The pose: the body placed and turned, the chains off it swayed, each foot solved onto its
    /// place, clamped into the limits.
    pub fn pose(&self, g: &Legged, swaying: &[usize]) -> Pose {
        let b = &g.body;
        let rest = b.rest_pose();
        let mut pose = Pose { root: rest.root + self.body, angles: rest.angles.clone() };
        pose.angles[0] = b.angles_of_local(0, glam::Quat::from_rotation_y(self.heading));
        for &j in swaying {
            pose.angles[j].askew += (SWAY_DEG * self.sway).to_radians();
        }
        for (k, &target) in self.feet.iter().enumerate() {
            for _ in 0..2 {
                solve(g, &mut pose, k, target);
            }
        }
        b.clamp(&pose).0
    }
}

/// The chains off the body that sway with the stride: the root's children that are not legs.
pub fn swaying_chains(g: &Legged) -> Vec<usize> {
    let b = &g.body;
    let in_leg = |j: usize| {
        let mut x = Some(j);
        while let Some(i) = x {
            if g.legs.iter().any(|l| l.upper == i) {
                return true;
            }
            x = b.parent[i];
        }
        false
    };
    (1..b.len()).filter(|&j| b.parent[j] == Some(0) && !in_leg(j)).collect()
}

/// Where a many-legged body goes and how its legs step, sampled [`SUB`] times a frame: the
/// root's ground position and heading, the stepping clock (strides so far), the footfall pattern
/// in force, whether feet may lift (not while standing) and whether they step in place.
#[derive(Debug, Clone, Default)]
pub struct Course {
    pub fps: f32,
    pub frames: usize,
    pub pos: Vec<glam::Vec2>,
    pub heading: Vec<f32>,
    pub clock: Vec<f32>,
    pub pattern: Vec<Pattern>,
    pub stepping: Vec<bool>,
    pub in_place: Vec<bool>,
}

/// How far ahead (s) a leg's next set-down is looked for: time spent stays bounded by the
/// course's length whatever its clock does.
const LOOK_AHEAD_S: f32 = 5.0;

/// Samples of a [`Course`] per frame: footholds are placed where the body will be, finer than a frame.
pub const SUB: usize = 8;

/// What one leg is doing while the course is walked.
#[derive(Debug, Clone, Copy)]
enum Step {
    /// Down at `at` since stride `stride` of its clock.
    Stance { at: Vec3, stride: f32 },
    /// From `from` to `to`, between two times (s), landing for stride `stride`.
    Swing { from: Vec3, to: Vec3, lift_off: f32, land: f32, stride: f32 },
}

impl Course {
    pub fn new(fps: f32, frames: usize) -> Course {
        Course { fps, frames, ..Default::default() }
    }
    pub fn samples(&self) -> usize {
        (self.frames.max(1) - 1) * SUB + 1
    }
    pub fn dt(&self) -> f32 {
        1.0 / (self.fps * SUB as f32)
    }
    pub fn push(&mut self, pos: glam::Vec2, heading: f32, clock: f32, p: Pattern, stepping: bool, in_place: bool) {
        self.pos.push(pos);
        self.heading.push(heading);
        self.clock.push(clock);
        self.pattern.push(p);
        self.stepping.push(stepping);
        self.in_place.push(in_place);
    }

    /// Leg `k`'s stride count at sample `j`: the clock less the leg's phase in the pattern then.
    fn stride(&self, g: &Legged, k: usize, j: usize) -> f32 {
        self.clock[j] - phase(g, k, self.pattern[j].footfalls)
    }

    /// Where leg `k` stands with the root at sample `j`: its standing place turned with the body, on the ground.
    fn place(&self, g: &Legged, k: usize, j: usize) -> Vec3 {
        let s = g.stance_of(k);
        let turned = glam::Quat::from_rotation_y(self.heading[j]) * Vec3::new(s.x, 0.0, s.z);
        Vec3::new(self.pos[j].x + turned.x, g.ground, self.pos[j].y + turned.z)
    }

    /// The first sample from `j` on where leg `k`'s stride count reaches `u`: looked for at most
    /// [`LOOK_AHEAD_S`] ahead (a clock standing still never gets there), else that far.
    fn when(&self, g: &Legged, k: usize, j: usize, u: f32) -> usize {
        let end = (j + (LOOK_AHEAD_S * self.fps) as usize * SUB).min(self.samples() - 1);
        (j..=end).find(|&i| self.stride(g, k, i) >= u).unwrap_or(end)
    }

    /// Walks the course: each leg stands until its clock says lift, swings to where the body will
    /// be at the middle of its next stance, and sets down; the body rides as low as its legs need.
    fn plan(&self, g: &Legged) -> Plan {
        let drop = drop_for(g, &self.pattern);
        let mut walker = Walker::new(g, self, drop);
        let (frames, down) = (0..self.frames).map(|f| walker.frame(g, self, f)).unzip();
        Plan { frames, down }
    }

    /// Leg `k`'s step at sample `j`, from what it was doing (`swinging` legs are off the ground).
    fn advance(&self, g: &Legged, k: usize, j: usize, step: Step, swinging: usize) -> Step {
        let (t, dt) = (j as f32 * self.dt(), self.dt());
        let u = self.stride(g, k, j);
        let p = self.pattern[j];
        match step {
            Step::Stance { at, stride } => {
                // Due by the clock, or left behind (setting off, turning on the spot): a foot
                // further than a sweep from its place lifts now — never more than half the feet
                // at once, so the body stays carried.
                let behind = at.distance(self.place(g, k, j)) > SWEEP * g.leg_length && 2 * swinging < g.legs.len();
                let by_clock = u.floor() > stride || u - stride >= p.duty;
                if self.stepping[j] && (by_clock || behind) && u.floor() <= stride + 1.0 {
                    // Land when the clock turns to the next stride (or, stepping early, after a
                    // swing's time; a swing never lasts longer: a change of gait shifts the
                    // phases), where the body will be halfway through that stance.
                    let short = self.when(g, k, j, u + 1.0 - p.duty);
                    let land = if by_clock { self.when(g, k, j, stride + 1.0).min(short) } else { short };
                    let u_land = self.stride(g, k, land);
                    let next = u_land.floor() + if u_land.fract() >= p.duty { 1.0 } else { 0.0 };
                    let mid = self.when(g, k, land, u_land + 0.5 * p.duty);
                    let to = if self.in_place[j] { at } else { self.place(g, k, mid) };
                    if self.in_place[j] || to.distance(at) > 1e-4 * g.leg_length {
                        return Step::Swing { from: at, to, lift_off: t, land: land as f32 * dt, stride: next };
                    }
                    return Step::Stance { at, stride: next };
                }
                if u.floor() > stride + 1.0 {
                    return Step::Stance { at, stride: u.floor() };
                }
                step
            }
            Step::Swing { to, land, stride, .. } if t >= land => Step::Stance { at: to, stride },
            swing => swing,
        }
    }

    /// Every foot at sample `j` and which are down: a stance foot where it stands, a swinging
    /// one on its arc — up first and down last, so it leaves and meets the ground vertically.
    fn feet_at(&self, g: &Legged, steps: &[Step], j: usize) -> (Vec<Vec3>, Feet) {
        let t = j as f32 * self.dt();
        let mut down = Feet::NONE;
        let feet = steps
            .iter()
            .enumerate()
            .map(|(k, step)| match *step {
                Step::Stance { at, .. } => {
                    down = down.with(k, true);
                    at
                }
                Step::Swing { from, to, lift_off, land, .. } => {
                    let s = ((t - lift_off) / (land - lift_off).max(1e-6)).clamp(0.0, 1.0);
                    let mut q = from.lerp(to, smooth((s - LIFT_FIRST) / (1.0 - 2.0 * LIFT_FIRST)));
                    q.y += self.pattern[j].lift * g.leg_length * crate::geom::sin(std::f32::consts::PI * s);
                    q
                }
            })
            .collect();
        (feet, down)
    }
}

/// How low the body must ride for the widest stance sweep among `patterns`.
pub fn drop_for(g: &Legged, patterns: &[Pattern]) -> f32 {
    patterns.iter().map(|p| body_drop(g, p.duty * speed_and_stride(p, g.leg_length).1 * 0.5)).fold(0.0, f32::max)
}

/// A course walked frame by frame — in one go for a clip, or as it grows under live control
/// (the course then reaches a little past now, the controller's own prediction).
#[derive(Debug, Clone)]
pub struct Walker {
    steps: Vec<Step>,
    /// The next sample to walk.
    sample: usize,
    drop: f32,
}

impl Walker {
    pub fn new(g: &Legged, course: &Course, drop: f32) -> Walker {
        let steps = (0..g.legs.len())
            .map(|k| Step::Stance { at: course.place(g, k, 0), stride: course.stride(g, k, 0).floor() })
            .collect();
        Walker { steps, sample: 0, drop }
    }

    /// Walks on to frame `f` (at or after the last one asked) and says where the body and feet
    /// are then, and which feet are down.
    pub fn frame(&mut self, g: &Legged, course: &Course, f: usize) -> (Frame, Feet) {
        let j_end = (f * SUB).min(course.samples() - 1);
        while self.sample <= j_end {
            let j = self.sample;
            for k in 0..self.steps.len() {
                let swinging = self.steps.iter().filter(|s| matches!(s, Step::Swing { .. })).count();
                self.steps[k] = course.advance(g, k, j, self.steps[k], swinging);
            }
            self.sample += 1;
        }
        let j = j_end;
        let (feet, down) = course.feet_at(g, &self.steps, j);
        let root = Vec3::new(course.pos[j].x, g.body.bind[0].y - self.drop, course.pos[j].y);
        let moving = if course.stepping[j] { 1.0 } else { 0.0 };
        let sway = moving * crate::geom::sin(std::f32::consts::TAU * course.clock[j]);
        (Frame { body: root - g.body.bind[0], heading: course.heading[j], feet, sway }, down)
    }
}

/// The clip of a course (a scene's path, say): `name` for the clip, keys every frame.
pub fn along(g: &Legged, course: &Course, name: &str) -> Clip {
    let o = Options { fps: course.fps, ..Options::default() };
    course.plan(g).clip(g, name, &o)
}

/// How far the body must sit lower than it stands so that every leg still reaches a foot
/// `reach` ahead or behind its standing place (a straight leg reaches no further as it is).
fn body_drop(g: &Legged, reach: f32) -> f32 {
    let b = &g.body;
    g.legs
        .iter()
        .map(|l| {
            let hip = b.bind[l.upper];
            let length = 0.97 * (hip.distance(b.bind[l.lower]) + b.bind[l.lower].distance(l.foot));
            let flat = Vec3::new(l.foot.x - hip.x, 0.0, (l.foot.z - hip.z).abs() + reach).length();
            let height = hip.y - g.ground;
            let can = (length * length - flat * flat).max(0.0).sqrt();
            (height - can).max(0.0)
        })
        .fold(0.0, f32::max)
}
