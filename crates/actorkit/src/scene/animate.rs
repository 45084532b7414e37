//! Bodies on the schedule: each actor's body moves with its ground track exactly (where the
//! schedule or recorded input puts it, heading included), stepping with the gait of its action:
//! the steady stride of the synthesised gait, paced by the distance travelled so a step covers
//! the ground it should, and handed over between gaits at the same phase (same foot, same part
//! of the stride); standing, the stand pose; marking time and jumping, their cycles by time. A
//! change of gait cross-fades over a third of a second, with a foot kept down through it where
//! one can be (stops take two steps: see [`Stepper`]). Planted feet are then held where they came
//! down by the leg solver (the bake's foot locking), so turning and changing speed do not slide.
//! A [`Stepper`] makes one frame after another, so live control steps on from the last frame.

use super::cycle::Cycle;
use super::format::Action;
use super::schedule::{ClipAt, Schedule};
use super::state::State;
use crate::motion::bake::{Baked, FootLock};
use crate::motion::gait::{self, Gait, Options};
use crate::motion::humanoid::{set_foot, solve_leg_turned, Humanoid};
use crate::motion::locomotion::{self, froude_scale, RUN_STRIDE_ABOVE};
use crate::pose::Pose;
use crate::Result;
use glam::{Quat, Vec3};

/// The gaits an actor's body uses on a schedule, made once per rig.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Gaits {
    /// Walks at a person's paces (see [`WALK_PACES`]): the speed each is for (m/s, this rig)
    /// and its stride; a segment walks at the one nearest its cruising speed.
    walks: Vec<(f32, Cycle)>,
    run: Cycle,
    mark: Cycle,
    jump: Cycle,
    stand: Pose,
}

impl Gaits {
    /// The cycle a gait steps with (none for standing).
    fn cycle(&self, u: Use) -> Option<&Cycle> {
        match u {
            Use::Walk(i) => self.walks.get(i as usize).map(|w| &w.1),
            Use::Run => Some(&self.run),
            Use::Mark => Some(&self.mark),
            Use::Jump => Some(&self.jump),
            Use::Stand | Use::Clip => None,
        }
    }

    pub fn new(h: &Humanoid) -> Result<Gaits> {
        let mut stand =
            gait::synthesize(h, Gait::Stand, &Options { seconds: 1.0, ..Default::default() })?.keys[0].pose.clone();
        stand.root = Vec3::new(stand.root.x - h.body.bind[0].x, stand.root.y, stand.root.z - h.body.bind[0].z);
        let scale = locomotion::froude_scale(h.leg_length);
        let mut walks = Vec::new();
        for v in WALK_PACES {
            // A pace whose steps the legs cannot make (its planted feet slip) is left out.
            let b = Cycle::clip(h, Gait::Walk, gait::Spec::walk_at(v))?;
            if crate::motion::measure::measure(&crate::motion::measure::track(h, &b)).max_slip_cm <= 1.0 {
                walks.push((v * scale, Cycle::from_baked(&b)));
            }
        }
        if walks.is_empty() {
            let c = Cycle::of(h, Gait::Walk)?;
            walks.push((c.speed(), c));
        }
        Ok(Gaits {
            walks,
            run: Cycle::of(h, Gait::Run)?,
            mark: Cycle::of(h, Gait::MarkTime)?,
            jump: Cycle::of(h, Gait::Jump)?,
            stand,
        })
    }
}

/// The walking paces a body has cycles for (m/s for the reference leg; scaled to each rig by the
/// Froude rule): slow, normal, brisk. Between them a segment takes the nearest.
pub const WALK_PACES: [f32; 3] = [0.8, 1.2, 1.5];

impl Gaits {
    /// The walk nearest `speed` (m/s).
    fn walk_for(&self, speed: f32) -> u8 {
        (0..self.walks.len())
            .min_by(|&a, &b| (self.walks[a].0 - speed).abs().total_cmp(&(self.walks[b].0 - speed).abs()))
            .unwrap_or(0) as u8
    }
}

/// Turns a pose (root relative to its ground point, facing +Z) to `heading` degrees and puts it
/// at ground point (x, z).
fn place(h: &Humanoid, pose: Pose, ground: glam::Vec2, heading: f32) -> Pose {
    let mut pose = turned(h, pose, heading);
    pose.root = Vec3::new(ground.x + pose.root.x, pose.root.y, ground.y + pose.root.z);
    pose
}

/// A pose turned `deg` degrees about the vertical through the ground's origin.
pub(crate) fn turned(h: &Humanoid, mut pose: Pose, deg: f32) -> Pose {
    let yaw = Quat::from_rotation_y(deg.to_radians());
    let f = &h.body.frames[0];
    let q = yaw * f.rotation(pose.angles[0]);
    pose.angles[0] = f.angles_of(f.roll, q);
    let off = yaw * Vec3::new(pose.root.x, 0.0, pose.root.z);
    pose.root = Vec3::new(off.x, pose.root.y, off.z);
    pose
}

/// Frame `time` s into a baked clip played over a segment (its pose placed in the scene, and its
/// contacts), as a pose for [`place`] at the actor's scheduled ground point and heading. Along a
/// segment the clip's travel is turned onto it and stretched to its length; in place it keeps its
/// own, turned to the heading the actor had.
fn clip_pose(h: &Humanoid, clip: &Baked, at: &ClipAt, ground: glam::Vec2, heading: f32) -> (Pose, [bool; 2]) {
    let last = clip.frames() - 1;
    let f = ((at.time * clip.fps).round() as usize).min(last);
    let mut pose = clip.poses[f].clone();
    let start = clip.poses[0].root.with_y(0.0);
    let travel = (clip.poses[last].root - clip.poses[0].root).with_y(0.0);
    let d = at.to - at.from;
    let way = Vec3::new(d.x, 0.0, d.y);
    let mut p = pose.root.with_y(0.0) - start;
    let turn = if way.length() > 0.01 && travel.length() > 0.01 {
        // Stretch along the clip's own travel so its end lands on the segment's.
        let d = travel.normalize();
        let along = p.dot(d);
        p += d * along * (way.length() / travel.length() - 1.0);
        (crate::geom::atan2(way.x, way.z) - crate::geom::atan2(d.x, d.z)).to_degrees()
    } else {
        at.heading_deg
    };
    pose.root = Vec3::new(p.x, pose.root.y, p.z);
    let mut pose = turned(h, pose, turn);
    let off = at.from - ground;
    pose.root += Vec3::new(off.x, 0.0, off.y);
    let c = clip.contact[f];
    (turned(h, pose, -heading), [c.has(0), c.has(1)])
}

/// Which of the gaits a frame uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Use {
    /// Walking at one of the body's paces.
    Walk(u8),
    Run,
    Mark,
    Jump,
    Stand,
    /// A captured clip the scene plays.
    Clip,
}

impl Use {
    /// Walking and running share a phase (0 = left heel strike), so one hands over to the other
    /// with the same foot in the same part of its stride. (Marking time keeps the feet side by
    /// side, so setting off from it starts afresh, as from standing.)
    fn travels(self) -> bool {
        matches!(self, Use::Walk(_) | Use::Run)
    }
}

/// Whether the heading changes at t by more than 5°/s (looked at over 0.1 s either side).
fn turning(sched: &Schedule, t: f32) -> bool {
    turn_rate(sched, t).abs() > 5.0
}

/// A run whose speed falls by more than this in 0.1 s is slowing (m/s).
const SLOWING_MPS: f32 = 0.01;

/// A slowing run hands over to walking at a footfall once under this many times the walk's top
/// speed (the next footfall would come below it, after a long flight).
const WALK_SOON: f32 = 1.25;

/// Whether gaits `a` and `b` have a foot down together at phase u.
fn shares_a_foot(g: &Gaits, a: Use, b: Use, u: f32) -> bool {
    let down = |x: Use| g.cycle(x).map_or([true, true], |c| c.at(u).1);
    let (p, q) = (down(a), down(b));
    (p[0] && q[0]) || (p[1] && q[1])
}

/// How fast the heading turns at t (degrees a second, positive to the left).
fn turn_rate(sched: &Schedule, t: f32) -> f32 {
    let (a, b) = (sched.state((t - 0.1).max(0.0)).heading_deg, sched.state(t + 0.1).heading_deg);
    ((b - a + 180.0).rem_euclid(360.0) - 180.0) / 0.2
}

/// Marking time while the body turns, each swinging foot turns ahead of the body as it comes
/// down, to the heading the body will have halfway through its stance: a planted foot then turns
/// from half a stance's turn one way to half the other under the body (as people step round),
/// not a whole stance's turn one way, past what its hip turns (it would let go early: a hop).
fn turn_ahead(h: &Humanoid, cy: &Cycle, pose: &mut Pose, phase: f32, c: [bool; 2], rate_deg: f32) {
    for k in 0..2 {
        // Through the swing, and on the frames it lands (the foot locking takes the foot's
        // direction from them and holds it through the stance).
        let w = match (c[k], cy.swing_at(phase, k)) {
            (false, Some(w)) => smoothstep(w),
            (true, _) if cy.swing_at(phase - LANDED_FRAMES / cy.contact.len() as f32, k).is_some() => 1.0,
            _ => continue,
        };
        let ahead = (rate_deg * cy.stance_seconds(k) * 0.5).to_radians();
        let hip = h.legs[k].hip;
        pose.angles[hip].roll -= ahead * w * h.body.sides[hip].sign();
    }
    *pose = h.body.clamp(pose).0;
}

/// The frames of a stance on which a foot counts as landing (see [`turn_ahead`]).
const LANDED_FRAMES: f32 = 2.0;

fn smoothstep(w: f32) -> f32 {
    let w = w.clamp(0.0, 1.0);
    w * w * (3.0 - 2.0 * w)
}

/// Where foot `k` is in a pose, set down on the ground: its ankle (or heel) and its sole points
/// (heel, toe), lowered or raised so the lower sole point is on the ground.
fn foot_at(h: &Humanoid, pose: &Pose, k: usize) -> [Vec3; 3] {
    let sole = h.soles(pose)[k];
    let end = h.legs[k].ankle.map(|a| h.body.fk(pose)[a].pos).unwrap_or(sole[0]);
    let down = Vec3::Y * (h.ground - sole[0].y.min(sole[1].y));
    [end + down, sole[0] + down, sole[1] + down]
}

/// Puts foot `k` back where it was (`at`, from [`foot_at`]) with the leg solver, lowering the
/// hips first if the leg cannot reach that far from where they are.
fn stand_on(h: &Humanoid, pose: &mut Pose, k: usize, at: [Vec3; 3]) {
    let leg = &h.legs[k];
    let d = at[0] - h.body.fk(pose)[leg.hip].pos;
    let reach = 0.995 * (leg.thigh + leg.shank);
    let across = Vec3::new(d.x, 0.0, d.z).length();
    if across < reach {
        pose.root.y -= (-d.y - (reach * reach - across * across).sqrt()).clamp(0.0, 0.1 * h.leg_length);
    }
    let roll = pose.angles[leg.hip].roll;
    solve_leg_turned(h, pose, leg, at[0], roll);
    set_foot(h, pose, leg, (at[2] - at[1]).normalize_or_zero());
    *pose = h.body.clamp(pose).0;
}

/// The body's animation along a schedule at `fps`, playing `clips` (the scene's, retargeted onto
/// this body) where the schedule says.
pub fn animate(h: &Humanoid, g: &Gaits, sched: &Schedule, fps: f32, clips: &[Option<Baked>]) -> Baked {
    let n = (sched.end() * fps).ceil() as usize + 1;
    let (mut poses, mut contact) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut stepper = Stepper::new(h, fps);
    stepper.clips = clips.to_vec();
    for _ in 0..n {
        let (pose, c) = stepper.next(h, g, sched);
        poses.push(pose);
        contact.push(crate::clip::Feet::from(c));
    }
    Baked { name: sched.actor.clone(), fps, poses, contact }
}

/// A body stepping along a schedule, one frame after another: its gait, where in its stride it
/// is, what the last change of gait is doing with the feet, and the foot locking. Each frame
/// needs only the ones before it, so live control goes on from where the last frame left off.
#[derive(Debug, Clone)]
pub struct Stepper {
    fps: f32,
    /// The next frame.
    frame: usize,
    /// Frames a change of gait fades over (a third of a second).
    fade: f32,
    run_above: f32,
    /// Live control's walking speed, for the pace it walks at.
    live_walk: f32,
    /// The last frame's gait and pose (before placing), and its pose as placed.
    prev: Option<(Use, Pose)>,
    last_placed: Option<Pose>,
    since_change: f32,
    /// Contacts of the last frame before a change, and which feet a change's fade holds down.
    last_c: [bool; 2],
    /// The last frame's planted feet.
    held: [bool; 2],
    keep: [bool; 2],
    /// Stopping: the foot that stays while the other steps, and where it is ([`foot_at`]).
    stay: Option<(usize, [Vec3; 3])>,
    /// Then the foot that stayed, stepping to its place.
    stepping: Option<usize>,
    /// Handing over between walking and running: the gait left, its phase and distance then.
    handover: Option<(Use, f32, f32)>,
    /// Where (m), when (s) and at which phase the current gait began; the phase now.
    d0: f32,
    t0: f32,
    u0: f32,
    phase: f32,
    lock: FootLock,
    /// The scene's clips retargeted onto this body (see [`animate`]).
    clips: Vec<Option<Baked>>,
}

impl Stepper {
    pub fn new(h: &Humanoid, fps: f32) -> Stepper {
        Stepper {
            fps,
            frame: 0,
            fade: (fps / 3.0).max(1.0),
            run_above: RUN_STRIDE_ABOVE * froude_scale(h.leg_length),
            live_walk: locomotion::LIVE_SPEEDS[0] * froude_scale(h.leg_length),
            prev: None,
            last_placed: None,
            since_change: f32::INFINITY,
            last_c: [true, true],
            held: [true, true],
            keep: [false, false],
            stay: None,
            stepping: None,
            handover: None,
            d0: 0.0,
            t0: 0.0,
            u0: 0.0,
            phase: 0.0,
            lock: FootLock::on_track(fps),
            clips: Vec::new(),
        }
    }

    /// The phase running would be at, `travelled` metres along (the current gait being a run).
    fn run_phase(&self, g: &Gaits, travelled: f32) -> f32 {
        self.phase_at(g.run.stride, travelled)
    }

    /// The current travelling gait's phase `travelled` metres along, for its `stride`.
    fn phase_at(&self, stride: f32, travelled: f32) -> f32 {
        self.u0 + (travelled - self.d0) / stride.max(1e-6)
    }

    /// Frames made so far.
    pub fn frames(&self) -> usize {
        self.frame
    }

    /// The next frame: the pose, placed and with its feet held, and which feet are planted. The
    /// phases: choose the gait, note a change of gait, the gait's (or clip's) pose at its phase,
    /// the fade from the last gait, the pose placed on the ground, the feet held.
    pub fn next(&mut self, h: &Humanoid, g: &Gaits, sched: &Schedule) -> (Pose, [bool; 2]) {
        let t = self.frame as f32 / self.fps;
        let st = sched.state(t);
        let played = (sched.clip_at(t).and_then(|at| Some((at, self.clips.get(at.clip)?.as_ref()?))))
            .map(|(at, clip)| clip_pose(h, clip, &at, st.pos, st.heading_deg));
        let was = self.prev.as_ref().map(|p| p.0);
        let now = self.choose(g, sched, t, &st, was, played.is_some());
        let cycle = g.cycle(now);
        if was != Some(now) {
            self.change(sched, t, &st, was, now, cycle, g);
        }
        let (local, c) = self.keyed(g, now, cycle, &st, t, played);
        if self.since_change == 0.0 {
            self.begin_change(h, was, now, &local);
        } else if let (Some((k, _)), true) = (self.stay, self.since_change >= self.fade) {
            // The other foot is down beside it: now this one steps to its place (or, into a
            // gait, takes up its part in it).
            (self.since_change, self.stay, self.stepping, self.keep) = (0.0, None, Some(k), [k == 1, k == 0]);
        }
        let fading = self.prev.is_some() && self.since_change < self.fade;
        let (mut local, c) = if fading { self.faded(g, now, st.travelled, local, c) } else { (local, c) };
        self.since_change += 1.0;
        if self.since_change > self.fade {
            self.last_c = c;
        }
        let mut placed = self.placed(h, &mut local, c, &st, fading);
        if let (Use::Mark, Some(cy)) = (now, cycle) {
            turn_ahead(h, cy, &mut placed, self.phase, c, turn_rate(sched, t));
        }
        self.prev = Some((now, local));
        self.last_placed = Some(placed.clone());
        self.lock.hold(h, &mut placed, c);
        self.frame += 1;
        self.held = c;
        (placed, c)
    }

    /// Which gait this frame: the schedule's action, a slowing run handed over to a walk at a
    /// footfall (a foot down in both at this phase), not in a flight (a slowing run's flights
    /// grow long, and the fade would carry one into the walk as both feet in the air): at the
    /// last footfall before walking speed, else the first after.
    fn choose(&self, g: &Gaits, sched: &Schedule, t: f32, st: &State, was: Option<Use>, playing: bool) -> Use {
        let now = match st.action {
            _ if playing => Use::Clip,
            // A segment walks at the pace of its cruise; live control at its walking speed.
            Action::Walk if st.speed <= self.run_above => {
                Use::Walk(g.walk_for(sched.cruise_at(t).unwrap_or(self.live_walk)))
            }
            // (A biped's schedule has no many-legged gaits; were one given, it would run.)
            Action::Walk | Action::Run | Action::Trot | Action::Gallop | Action::Wave => Use::Run,
            Action::MarkTime => Use::Mark,
            Action::Jump => Use::Jump,
            // Turning on the spot steps round: marking time, the planted feet held and turned.
            Action::Stand if turning(sched, t) => Use::Mark,
            Action::Stand => Use::Stand,
        };
        let slowing = st.action == Action::Walk && sched.state(t + 0.1).speed < st.speed - SLOWING_MPS;
        let walk_soon = slowing && st.speed <= self.run_above * WALK_SOON;
        let walk = match now {
            Use::Walk(_) => Some(now),
            Use::Run if walk_soon => Some(Use::Walk(g.walk_for(st.speed))),
            _ => None,
        };
        match (was, walk) {
            (Some(Use::Run), Some(w)) if shares_a_foot(g, Use::Run, w, self.run_phase(g, st.travelled)) => w,
            (Some(Use::Run), Some(_)) => Use::Run,
            (Some(Use::Walk(_)), Some(w)) => w,
            _ => now,
        }
    }

    /// A change of gait: the fade starts, and the new gait's phase is set.
    #[allow(clippy::too_many_arguments)]
    fn change(
        &mut self,
        sched: &Schedule,
        t: f32,
        st: &State,
        was: Option<Use>,
        now: Use,
        cycle: Option<&Cycle>,
        g: &Gaits,
    ) {
        if was.is_some() {
            self.since_change = 0.0;
        }
        // The gait left at this frame's travel (`phase` is the last frame's: a run handed over
        // at a footfall would hand over a frame early, in its flight).
        let was_phase = match (was, was.and_then(|w| g.cycle(w))) {
            (Some(w), Some(old)) if w.travels() => self.phase_at(old.stride, st.travelled),
            _ => self.phase,
        };
        // Walking into running or back, the gait left goes on (at the same phase) through
        // the fade, so a foot is held where both have it down.
        self.handover = was.filter(|w| w.travels() && now.travels()).map(|w| (w, was_phase, st.travelled));
        (self.d0, self.t0) = (st.travelled, t);
        // Setting off (or landing) the body is over its left foot: the left mid-stance.
        self.u0 = match (was, cycle) {
            (Some(w), Some(c)) if w.travels() && now.travels() => {
                g.cycle(w).map_or(was_phase, |old| c.matched(old, was_phase))
            }
            (_, Some(c)) if now != Use::Mark => c.mid_stance,
            // Stepping round, the foot on the inside of the turn steps first: the outer
            // one, turning out under the body, has the more room to turn (a hip turns
            // further out than in).
            _ if turn_rate(sched, t) > 0.0 => 0.5,
            _ => 0.0,
        };
    }

    /// The gait's pose at its phase (walking and running are paced by the ground covered,
    /// marking time and jumping by time), or the clip's.
    #[allow(clippy::too_many_arguments)]
    fn keyed(
        &mut self,
        g: &Gaits,
        now: Use,
        cycle: Option<&Cycle>,
        st: &State,
        t: f32,
        played: Option<(Pose, [bool; 2])>,
    ) -> (Pose, [bool; 2]) {
        match (now, cycle) {
            (Use::Walk(_) | Use::Run, Some(cy)) => {
                self.phase = self.phase_at(cy.stride, st.travelled);
                cy.at(self.phase)
            }
            (_, Some(cy)) => {
                self.phase = self.u0 + (t - self.t0) * cy.fps / cy.poses.len() as f32;
                cy.at(self.phase)
            }
            (Use::Clip, _) => played.unwrap_or_else(|| (g.stand.clone(), [true, true])),
            _ => (g.stand.clone(), [true, true]),
        }
    }

    /// The pose blended from the last gait's over the fade, with the feet the fade keeps down.
    fn faded(&self, g: &Gaits, now: Use, travelled: f32, local: Pose, c: [bool; 2]) -> (Pose, [bool; 2]) {
        let Some((_, last)) = &self.prev else { return (local, c) };
        let w = (self.since_change + 1.0) / (self.fade + 1.0);
        let pose = Pose {
            root: last.root.lerp(local.root, w),
            angles: last.angles.iter().zip(&local.angles).map(|(x, y)| x.lerp(*y, w)).collect(),
        };
        (pose, self.fade_contacts(g, now, travelled, c))
    }

    /// The pose placed where the schedule has the body, within the limits; through a fade the
    /// foot kept down stays on the ground.
    fn placed(&self, h: &Humanoid, local: &mut Pose, c: [bool; 2], st: &State, fading: bool) -> Pose {
        let mut placed = h.body.clamp(&place(h, local.clone(), st.pos, st.heading_deg)).0;
        if fading && self.stay.is_none() && c.contains(&true) {
            // Blending angles alone would push the kept foot into the floor or lift it off, so
            // the hips ride down or up with it instead.
            let so = h.soles(&placed);
            let low = (0..2).filter(|&k| c[k]).map(|k| so[k][0].y.min(so[k][1].y)).fold(f32::INFINITY, f32::min);
            placed.root.y += h.ground - low;
        }
        if let (true, Some((k, at))) = (fading, self.stay) {
            stand_on(h, &mut placed, k, at);
            // The fade goes on from the pose as held.
            let leg = &h.legs[k];
            for j in [Some(leg.hip), Some(leg.knee), leg.ankle].into_iter().flatten() {
                local.angles[j] = placed.angles[j];
            }
            local.root.y = placed.root.y;
        }
        placed
    }

    /// What a change of gait does with the feet through its fade. Setting off from standing, a
    /// foot down before and in the new gait stays held. Stopping (a walk or run into a stand or
    /// marking time) and any change out of marking time take two steps: the foot nearer its
    /// place in the new pose stays, the hips low enough for its leg to reach it, while the other
    /// steps; then it steps to its place in a stand, or takes up its part in the gait. Between
    /// walking and running, a foot is held where both gaits have it down. Otherwise (into or out
    /// of a jump) no foot is held and the foot locking lifts any that skims the ground.
    fn begin_change(&mut self, h: &Humanoid, was: Option<Use>, now: Use, local: &Pose) {
        // Into or out of a clip too, a foot down in both stays held through the fade.
        let sets_off = (was == Some(Use::Stand) && now != Use::Stand) || now == Use::Clip || was == Some(Use::Clip);
        let stops = match was {
            Some(w) if w.travels() => matches!(now, Use::Stand | Use::Mark),
            Some(Use::Mark) => true,
            _ => false,
        };
        (self.stay, self.stepping) = (None, None);
        self.keep = if sets_off {
            self.last_c
        } else if let (true, Some((_, last)), Some(at)) = (stops, &self.prev, &self.last_placed) {
            // (Out of a run's flight, with no foot down, either may land and stay.)
            let (a, b) = (h.soles(last), h.soles(local));
            let may = |k: usize| self.last_c[k] || !self.last_c.contains(&true);
            let off = |k: usize| if may(k) { (a[k][0] - b[k][0]).with_y(0.0).length() } else { f32::INFINITY };
            let k = if off(0) <= off(1) { 0 } else { 1 };
            self.stay = Some((k, foot_at(h, at, k)));
            [k == 0, k == 1]
        } else {
            [false, false]
        };
    }

    /// Which feet are planted during a fade, `c` being the new gait's contacts.
    fn fade_contacts(&self, g: &Gaits, now: Use, travelled: f32, c: [bool; 2]) -> [bool; 2] {
        if let Some((old, u, d)) = self.handover {
            // Into walking, the walk's feet (it has one down at every moment); into running, a
            // foot down in both is held, and stays held while the run keeps it down.
            if matches!(now, Use::Walk(_)) {
                return c;
            }
            let old = g.cycle(old).expect("walking or running");
            let was_down = old.at(u + (travelled - d) / old.stride.max(1e-6)).1;
            return [0, 1].map(|k| c[k] && (was_down[k] || self.held[k]));
        }
        match (self.stepping, now) {
            // The foot that stepped first stands and the other steps to its place; into
            // marking time or a gait, each takes up its part.
            (Some(_), Use::Stand) => self.keep,
            (Some(_), _) => c,
            _ => [0, 1].map(|k| (c[k] || self.stay.is_some()) && self.keep[k]),
        }
    }
}
