//! Bake: a clip (keys) → one pose per frame, with the root's travel taken from the planted feet
//! ([`super::root_travel`]). A planted foot is held where it is by the leg solver (foot
//! locking), so edits that change the legs never make a foot slide.

use super::humanoid::{
    cheapest_lift, clear_foot, lift_least, most_turn, set_foot, solve_leg_turned, tip_clear, Humanoid, SNAP_TURN,
};
use super::locomotion::{stance_height, swing_clearance};
use crate::clip::{Clip, Feet};
use crate::pose::{Body, Pose};
use glam::Vec3;

/// A clip as played: one pose per frame, and which feet are planted.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Baked {
    pub name: String,
    pub fps: f32,
    pub poses: Vec<Pose>,
    pub contact: Vec<Feet>,
}

impl Baked {
    pub fn frames(&self) -> usize {
        self.poses.len()
    }
}

/// Bakes a clip. `h` is needed for planted clips (gaits); without it the keys' root is used.
/// A planted clip's root travels with its feet (ground travel, then height), and the feet are
/// held where they come down.
pub fn bake(body: &Body, h: Option<&Humanoid>, clip: &Clip) -> Baked {
    let last = clip.last_frame() as usize;
    let mut poses: Vec<Pose> = (0..=last).map(|f| clip.sample(body, f as f32)).collect();
    let contact: Vec<Feet> = (0..=last).map(|f| clip.contact(f as f32)).collect();
    let name = clip.name.clone();
    let Some(h) = h.filter(|_| clip.planted) else {
        return Baked { name, fps: clip.fps, poses, contact };
    };
    let root = super::root_travel::planted_roots(h, &poses, &contact, clip.fps);
    for (p, r) in poses.iter_mut().zip(&root) {
        p.root = *r;
    }
    lock_feet(h, &mut poses, &contact, clip.fps);
    Baked { name, fps: clip.fps, poses, contact }
}

/// Holds feet still (see [`bake`]): a planted foot — by `contact` or within 2 cm of the ground —
/// stays where it came down while it stays down; a swinging foot that skims the ground is lifted.
pub fn lock_feet(h: &Humanoid, poses: &mut [Pose], contact: &[Feet], fps: f32) {
    let mut lock = FootLock::new(fps);
    for (pose, c) in poses.iter_mut().zip(contact) {
        lock.hold(h, pose, c.pair());
    }
}

/// Foot locking, frame by frame: a planted foot — or any foot that comes within 2 cm of the
/// ground, whatever the keys say (a blend's, an edit's) — is held where it came down while it
/// stays down. Each sole point (heel, toe) is anchored where it touched the ground and released
/// when it rises, and the leg solver moves the foot by the mean of the anchored points' drift: a
/// foot rolling heel → toe rolls, a foot whose pose changes under it stays put. Anchors, not the
/// previous frame, so small solver errors never add up. Only earlier frames matter, so live
/// control goes on from the last frame.
#[derive(Debug, Clone)]
pub struct FootLock {
    /// Frames held so far.
    frame: usize,
    anchor: [[Option<Vec3>; 2]; 2],
    /// The heel → toe direction a held foot keeps (set where it came down): the body turning
    /// above it (a corner) rolls the leg back instead of turning the foot.
    facing: [Option<Vec3>; 2],
    /// The frame a held foot let go because its anchor fell out of the leg's reach (the outer
    /// foot late in a tight turn): an early toe-off, not a drag. It may set down again a step
    /// later (after [`RESTEP_S`], `restep` frames).
    released: [Option<usize>; 2],
    restep: usize,
    /// What holding last did to a foot (sole shift, hip roll); when the foot lets go this fades
    /// out over the first frames of the swing, so the foot leaves its place smoothly.
    fix: [Option<(Vec3, f32)>; 2],
    carry: [Option<(Vec3, f32, usize)>; 2],
    /// A foot set down before its keys said (the other had to let go; see [`FootLock::hold`]).
    early: [bool; 2],
    /// The last frame's sole points as keyed.
    keyed: Option<[[Vec3; 2]; 2]>,
    /// How far the body has been moved off its keyed path (horizontally) to keep a lone planted
    /// foot within its leg's reach; it fades back as soon as the feet allow.
    body_shift: Vec3,
    /// What a foot held out of reach still missed of its anchors (see [`FootLock::correct`]).
    short: [Vec3; 2],
    /// The body keeps to a scheduled track (a scene's): it is not moved toward a lone foot.
    on_track: bool,
    /// The way ([`super::humanoid::bend_way`]) a foot let go was last lifted: the next frame's
    /// lift keeps it or a way beside it.
    lift_way: [Option<usize>; 2],
}

impl FootLock {
    /// A lock for a motion at `fps` frames a second.
    pub fn new(fps: f32) -> FootLock {
        let restep = if fps.is_finite() && fps > 0.0 { (RESTEP_S * fps).round().max(1.0) as usize } else { 1 };
        FootLock {
            frame: 0,
            anchor: [[None; 2]; 2],
            facing: [None; 2],
            released: [None; 2],
            restep,
            fix: [None; 2],
            carry: [None; 2],
            early: [false; 2],
            keyed: None,
            body_shift: Vec3::ZERO,
            short: [Vec3::ZERO; 2],
            on_track: false,
            lift_way: [None; 2],
        }
    }

    /// A lock for a body that keeps to a scheduled track: a lone foot out of reach lets go.
    pub fn on_track(fps: f32) -> FootLock {
        FootLock { on_track: true, ..FootLock::new(fps) }
    }

    /// Holds the feet of the next frame's pose, planted as `contact` says.
    pub fn hold(&mut self, h: &Humanoid, pose: &mut Pose, contact: [bool; 2]) {
        let (low, landing) = self.landing(h, pose);
        // A foot set down early stays down while its keys keep it at the ground.
        self.early = [0, 1].map(|k| self.early[k] && !contact[k] && low[k]);
        let contact = [0, 1].map(|k| contact[k] || self.early[k]);
        let unshifted = pose.clone();
        let before = self.clone();
        let mut held = self.hold_shifted(h, pose, &unshifted, contact);
        // A lone planted foot out of reach: the body moves toward it (the capture's pelvis,
        // say, further over a foot than the rig's hip reaches) instead of the foot letting go.
        // (A foot with a sole to stand on: a peg of a foot, heel and toe in one point, turns
        // on the spot and is let go as before.)
        let soled = |k: usize| h.legs[k].heel.distance(h.legs[k].toe) > SOLE_FOR_SHIFT * h.leg_length;
        let lone = |k: usize| held[k] == Held::OutOfReach && held[1 - k] == Held::Up && !landing[1 - k] && soled(k);
        let within =
            |k: usize| !self.on_track && (self.body_shift + self.short[k]).length() <= MOST_BODY_SHIFT * h.leg_length;
        if let Some(k) = (0..2).find(|&k| lone(k) && within(k)) {
            // By what the foot misses, again while that gets it nearer: the hip at a limit
            // takes up only part of each move.
            let mut lock = self.clone();
            for _ in 0..SHIFT_TRIES {
                let mut next = lock.clone();
                next.body_shift += lock.short[k];
                if next.body_shift.length() > MOST_BODY_SHIFT * h.leg_length {
                    break;
                }
                let mut moved = shifted(&unshifted, next.body_shift);
                let again = next.hold_feet(h, &mut moved, contact);
                if again[k] == Held::Down {
                    (*pose, *self, held) = (moved, next, again);
                    break;
                }
                if next.short[k].length() >= lock.short[k].length() {
                    break;
                }
                lock = next;
            }
        }
        // A foot out of reach (or turned as far as its hip turns) lets go. If the other is in
        // the air but about to land, it lands now, so that one foot stays on the ground (no hop).
        if let Some(k) = (0..2).find(|&k| held[k] == Held::OutOfReach && held[1 - k] == Held::Up && landing[1 - k]) {
            *self = before;
            // (A foot let go earlier, its keys still down, is set down again too.)
            (self.early[1 - k], self.released[1 - k]) = (true, None);
            let contact = [contact[0] || k == 1, contact[1] || k == 0];
            held = self.hold_shifted(h, pose, &unshifted, contact);
        }
        for k in 0..2 {
            if held[k] == Held::OutOfReach {
                self.released[k] = Some(self.frame);
                self.lift_way[k] = lift_least(h, pose, k, h.ground, swing_clearance(h.leg_length), None);
            }
        }
        self.frame += 1;
    }

    /// [`FootLock::hold_feet`] with the body moved off its keyed path as before (`keyed`), or
    /// a little less where the feet stay within reach that way: the move fades out.
    fn hold_shifted(&mut self, h: &Humanoid, pose: &mut Pose, keyed: &Pose, contact: [bool; 2]) -> [Held; 2] {
        let shift = self.body_shift;
        if shift != Vec3::ZERO {
            let fade = (BODY_SHIFT_FADE * h.leg_length).min(shift.length());
            let less = shift - shift.normalize_or_zero() * fade;
            let (mut p, mut lock) = (shifted(keyed, less), self.clone());
            lock.body_shift = less;
            let held = lock.hold_feet(h, &mut p, contact);
            if !held.contains(&Held::OutOfReach) {
                (*pose, *self) = (p, lock);
                return held;
            }
        }
        pose.clone_from(keyed);
        pose.root += shift;
        self.hold_feet(h, pose, contact)
    }

    /// Which feet the pose keys just over the ground, and which of those are landing: no longer
    /// travelling (on the spot they come down on; a foot still on its way would be set down short
    /// of it). Remembers the keyed soles for the next frame.
    fn landing(&mut self, h: &Humanoid, keyed: &Pose) -> ([bool; 2], [bool; 2]) {
        let soles = h.soles(keyed);
        let last = self.keyed.replace(soles);
        let low = soles.map(|s| s[0].y.min(s[1].y) <= h.ground + swing_clearance(h.leg_length) * LANDING_CLEARANCE);
        let still = [0, 1].map(|k| {
            let moved = |l: [[Vec3; 2]; 2]| (soles[k][0] + soles[k][1] - l[k][0] - l[k][1]).with_y(0.0).length() * 0.5;
            last.is_some_and(|l| moved(l) <= LANDING_DRIFT * h.leg_length)
        });
        (low, [low[0] && still[0], low[1] && still[1]])
    }

    /// Both feet held or let swing as `contact` says; a foot set down early is first put on the
    /// ground.
    fn hold_feet(&mut self, h: &Humanoid, pose: &mut Pose, contact: [bool; 2]) -> [Held; 2] {
        for k in (0..2).filter(|&k| self.early[k]) {
            set_down(h, pose, k);
        }
        [0, 1].map(|k| self.hold_foot(h, pose, k, contact[k]))
    }

    /// Holds foot `k` where it came down, or lets it swing (lifted clear if it skims the ground).
    fn hold_foot(&mut self, h: &Humanoid, pose: &mut Pose, k: usize, contact: bool) -> Held {
        let f = self.frame;
        if !contact || self.released[k].is_some_and(|at| f >= at + self.restep) {
            self.released[k] = None;
        }
        let now = h.soles(pose)[k];
        if !(contact && self.released[k].is_none()) {
            self.swing(h, pose, k, now);
            return Held::Up;
        }
        self.carry[k] = None;
        let was_held = self.anchor(h, k, now);
        if was_held == [false, false] {
            return Held::Down;
        }
        let held = self.correct(h, pose, k, now, was_held);
        // A point that came down while the other held is anchored where the hold put it: the
        // keys' foot may be turned off the held direction, and the point's place moved by the
        // other's drift alone would be off by that turn (a heel 1 cm to the side, pulling the
        // foot half way there while both hold).
        let after = h.soles(pose)[k];
        for i in (0..2).filter(|&i| !was_held[i]) {
            if let Some(a) = self.anchor[k][i].as_mut() {
                *a = after[i];
            }
        }
        held
    }

    /// Swinging: let go of the ground, fade out the last hold, and lift a foot that skims the
    /// ground (a gait made smaller) clear of it rather than drag it.
    fn swing(&mut self, h: &Humanoid, pose: &mut Pose, k: usize, now: [Vec3; 2]) {
        let ground = h.ground;
        let low = now[0].y.min(now[1].y) <= ground + stance_height(h.leg_length);
        self.anchor[k] = [None; 2];
        self.facing[k] = None;
        if let Some(done) = self.fix[k].take() {
            self.carry[k] = Some((done.0, done.1, CARRY));
        }
        let keyed = self.carry[k].is_some().then(|| pose.clone());
        if let Some((shift, roll, left)) = self.carry[k] {
            let w = left as f32 / (CARRY + 1) as f32;
            let r = pose.angles[h.legs[k].hip].roll + roll * w;
            move_foot_turned(h, pose, k, now, shift * w, r);
            self.carry[k] = (left > 1).then_some((shift, roll, left - 1));
        }
        if low || self.carry[k].is_some() {
            // A foot let go while its keys still hold it down (late in its stance, out of
            // reach) and snapped by lifting it as a swing is lifted by the least change of the
            // leg instead: lifted as a swing, a long foot hanging from an ankle at its limit
            // took RobotExpressive's knee from 8° to 60° in a frame, the capture's at 9°.
            let was = pose.clone();
            lift_swinging(h, pose, k, ground);
            if most_turn(h, k, &was, pose) < SNAP_TURN {
                return;
            }
            if self.released[k].is_some() {
                let mut least = was;
                let way = lift_least(h, &mut least, k, ground, swing_clearance(h.leg_length), self.lift_way[k]);
                (*pose, self.lift_way[k]) = (least, way);
            } else if let Some(mut own) = keyed {
                // The fading hold put the foot back where lifting it snaps the leg (the
                // platformer character's knee from 30° to 116° in a frame, its keys' already
                // clear): the keys' own swing instead, the hold dropped.
                lift_swinging(h, &mut own, k, ground);
                if most_turn(h, k, &was, &own) < most_turn(h, k, &was, pose) {
                    (*pose, self.carry[k]) = (own, None);
                }
            }
        }
    }

    /// A planted foot's heel and toe anchors: those down now hold (or, off the ground, its
    /// lowest); returns which were held already. The foot's direction is set once it is flat.
    fn anchor(&mut self, h: &Humanoid, k: usize, now: [Vec3; 2]) -> [bool; 2] {
        let anchor = &mut self.anchor[k];
        let lowest_i = if now[0].y <= now[1].y { 0 } else { 1 };
        // A point held stays held until it rises half as high again: a heel hovering at the
        // threshold would be let go and caught frame after frame, the foot shifting each time
        // by what that point's hold had corrected.
        let near = |i: usize| stance_height(h.leg_length) * if anchor[i].is_some() { RELEASE_OVER } else { 1.0 };
        let down = [0, 1].map(|i| now[i].y <= h.ground + near(i) || i == lowest_i);
        // A point that comes down while the other holds is anchored where the hold puts it,
        // not where the keys do (a long foot hands over from heel to toe without a jump).
        let still = [0, 1].map(|i| down[i] && anchor[i].is_some());
        let (drift, _) = foot_error(*anchor, still, None, now);
        let mut was_held = [false; 2];
        for i in 0..2 {
            if !down[i] {
                anchor[i] = None;
            } else if anchor[i].is_some() {
                was_held[i] = true;
            } else {
                anchor[i] = Some(now[i] + drift);
            }
        }
        if self.facing[k].is_none() && anchor[0].is_some() && anchor[1].is_some() {
            self.facing[k] = anchor[1].zip(anchor[0]).map(|(t, h)| t - h);
        }
        was_held
    }

    /// Moves and turns the foot back onto its anchors. Turning the foot about its ankle moves
    /// heel and toe as well, so correct again from where they end up; two or three passes leave
    /// well under a millimetre. A pass that makes it worse (the anchor out of the leg's reach)
    /// is undone.
    fn correct(&mut self, h: &Humanoid, pose: &mut Pose, k: usize, start: [Vec3; 2], was_held: [bool; 2]) -> Held {
        let (anchor, dir) = (self.anchor[k], self.facing[k]);
        let leg = &h.legs[k];
        let start_roll = pose.angles[leg.hip].roll;
        let mut now = start;
        let (mut shift, mut turn) = foot_error(anchor, was_held, dir, now);
        for pass in 0..4 {
            if shift.length() < 2e-4 && turn.abs() < 1e-3 {
                break;
            }
            let before = pose.clone();
            let roll = pose.angles[leg.hip].roll - turn * h.body.sides[leg.hip].sign();
            move_foot_turned(h, pose, k, now, shift, roll);
            let after = h.soles(pose)[k];
            let (s2, t2) = foot_error(anchor, was_held, dir, after);
            if pass > 0 && s2.length() + 0.1 * t2.abs() > shift.length() + 0.1 * turn.abs() {
                *pose = before;
                break;
            }
            (now, shift, turn) = (after, s2, t2);
        }
        let moved = (now[0] + now[1] - start[0] - start[1]) * 0.5;
        self.fix[k] = Some((Vec3::new(moved.x, 0.0, moved.z), pose.angles[leg.hip].roll - start_roll));
        self.short[k] = shift;
        if shift.length() > UNREACHABLE || turn.abs() > UNTURNABLE {
            // Out of reach: it lets go now (see `hold`), lifting clear rather than dragging
            // where it stands.
            return Held::OutOfReach;
        }
        Held::Down
    }
}

/// What holding did with a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Held {
    /// Swinging (lifted clear if it skimmed the ground).
    Up,
    /// Held where it came down.
    Down,
    /// Held as near its anchor as the leg reaches, but not there: it lets go.
    OutOfReach,
}

/// The furthest (leg lengths) the body moves off its keyed path toward a lone foot out of
/// reach; further, the foot lets go (a scene's body keeps to its track).
const MOST_BODY_SHIFT: f32 = 0.05;

/// How many moves toward a lone foot out of reach are tried in a frame.
const SHIFT_TRIES: usize = 3;

/// A sole at least this long (in leg lengths) holds the body's move toward it.
const SOLE_FOR_SHIFT: f32 = 0.1;

/// How fast (leg lengths a frame) the body's move toward a lone foot out of reach fades.
const BODY_SHIFT_FADE: f32 = 0.002;

/// `pose` with its root moved by `by`.
fn shifted(pose: &Pose, by: Vec3) -> Pose {
    let mut p = pose.clone();
    p.root += by;
    p
}

/// A held sole point lets go above this many stance heights.
const RELEASE_OVER: f32 = 1.5;

/// How far (rad) a held foot may stay turned from its direction (the hip's roll at its limit)
/// before it lets go.
const UNTURNABLE: f32 = 0.015;

/// How long (s) after letting go a foot still meant to be down (a long stand after the stop
/// that left it out of reach) sets down again where the pose puts it: a small step. Longer than
/// what is left of a stance let go late (a capture's, at 60 frames/s: a quarter of a second),
/// which would else step twice.
const RESTEP_S: f32 = 0.27;

/// Frames over which a released foot's last hold fades out.
const CARRY: usize = 5;

/// A swinging foot keyed this many swing clearances over the ground or less is landing: it may
/// be set down early (see [`FootLock::hold`]).
const LANDING_CLEARANCE: f32 = 1.2;

/// How far a landing foot may still travel in a frame (in leg lengths) to be set down early.
const LANDING_DRIFT: f32 = 0.01;

/// How far (m) a held foot may stay from its anchor before it counts as out of reach.
const UNREACHABLE: f32 = 0.0015;

/// Lifts swinging foot `k` clear of the stance threshold: a toe pointing down tipped back at
/// the ankle, at most to neutral, where that is enough ([`tip_clear`]: people's ankle comes back
/// to neutral in early swing), else by the least bend of the hip or the knee where that is
/// enough (a captured foot skimming the floor at the end of its swing keeps the capture's knee:
/// the thigh swings a few degrees higher), else as [`clear_foot`] does. (Weighing that against
/// bending hip and knee together, as a foot let go is lifted, took a scene's bodies 15 times as
/// long: [`lift_least`].)
fn lift_swinging(h: &Humanoid, pose: &mut Pose, k: usize, ground: f32) {
    let height = ground + swing_clearance(h.leg_length);
    let [heel, toe] = h.sole(pose, k);
    if let Some(a) = h.legs[k].ankle.filter(|&a| toe.y < heel.y && pose.angles[a].bend > 0.0) {
        let (tipped, clear) = tip_clear(h, pose, k, height, [0.0, pose.angles[a].bend]);
        *pose = tipped;
        if clear {
            return;
        }
    }
    match cheapest_lift(h, pose, k, height) {
        Some(p) => *pose = p,
        None => clear_foot(h, pose, k, ground, swing_clearance(h.leg_length)),
    }
}

/// How far a held foot is from its anchors: the mean horizontal drift of the held sole points,
/// and the yaw (rad) by which the hip must roll the leg back so the foot keeps `facing`.
fn foot_error(anchor: [Option<Vec3>; 2], held: [bool; 2], facing: Option<Vec3>, now: [Vec3; 2]) -> (Vec3, f32) {
    let mut drift = Vec3::ZERO;
    let mut n = 0;
    for i in 0..2 {
        if let (true, Some(at)) = (held[i], anchor[i]) {
            drift += at - now[i];
            n += 1;
        }
    }
    let d = drift / n.max(1) as f32;
    let yaw = |v: Vec3| crate::geom::atan2(v.x, v.z);
    let turn = facing.map_or(0.0, |want| {
        let e = yaw(want) - yaw(now[1] - now[0]);
        (e + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI
    });
    (Vec3::new(d.x, 0.0, d.z), turn)
}

/// Sets foot `k` on the ground where it is: the leg solver brings its lowest point to it.
fn set_down(h: &Humanoid, pose: &mut Pose, k: usize) {
    let sole = h.soles(pose)[k];
    let rise = h.ground - sole[0].y.min(sole[1].y);
    if rise.abs() > 1e-4 {
        move_foot_turned(h, pose, k, sole, Vec3::Y * rise, pose.angles[h.legs[k].hip].roll);
    }
}

/// Moves foot `k` (whose sole points are `sole`) by `shift` with the leg solver, with the hip
/// rolled to `roll`, keeping the sole's direction, and clamps the pose back into the limits.
fn move_foot_turned(h: &Humanoid, pose: &mut Pose, k: usize, sole: [Vec3; 2], shift: Vec3, roll: f32) {
    let leg = h.legs[k].clone();
    let t = h.body.fk(pose);
    let end = leg.ankle.map(|a| t[a].pos).unwrap_or(sole[0]);
    solve_leg_turned(h, pose, &leg, end + shift, roll);
    set_foot(h, pose, &leg, (sole[1] - sole[0]).normalize_or_zero());
    *pose = h.body.clamp(pose).0;
}

#[cfg(test)]
#[path = "bake_tests.rs"]
mod tests;
