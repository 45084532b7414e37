//! What the gaits need to know of a humanoid rig: its legs (hip, knee, ankle, the sole points that
//! touch the ground), arms, spine; and a two-bone leg solver in anatomical angles.

use crate::pose::{Body, Pose, Transform};
use crate::rig::anatomy::{Angles, JointKind, Side};
use crate::rig::Rig;
use crate::{Error, Result};
use glam::{Quat, Vec3};

#[derive(Debug, Clone)]
pub struct Leg {
    pub hip: usize,
    pub knee: usize,
    pub ankle: Option<usize>,
    /// The joint that moves the sole (the ankle, or the knee for a leg without a foot).
    pub sole_joint: usize,
    /// Bind positions of the back and front of the sole (heel and toe).
    pub heel: Vec3,
    pub toe: Vec3,
    /// Bind lengths hip → knee and knee → the solver's end point (the ankle, or the heel).
    pub thigh: f32,
    pub shank: f32,
}

impl Leg {
    /// The solver's end point in bind space: the ankle joint, or the heel of a footless leg.
    pub fn end_bind(&self, body: &Body) -> Vec3 {
        self.ankle.map(|a| body.bind[a]).unwrap_or(self.heel)
    }
}

#[derive(Debug, Clone)]
pub struct Arm {
    pub shoulder: usize,
    pub elbow: Option<usize>,
    pub wrist: Option<usize>,
}

/// A humanoid rig as the gaits see it. Index 0 is left, 1 right.
#[derive(Debug, Clone)]
pub struct Humanoid {
    pub body: Body,
    pub legs: [Leg; 2],
    pub arms: [Option<Arm>; 2],
    pub spine: Vec<usize>,
    pub neck: Option<usize>,
    /// Height of the soles in the bind pose (the ground).
    pub ground: f32,
    /// Hip height above the ground in the bind pose: the scale of every gait.
    pub leg_length: f32,
}

/// A knee or ankle resting this far (degrees) outside its limits folds another way.
const FOLDS_ANOTHER_WAY_DEG: f32 = 20.0;

fn find(body: &Body, kind: JointKind, side: Side) -> Option<usize> {
    (0..body.len()).find(|&j| body.kinds[j] == kind && body.sides[j] == side)
}

impl Humanoid {
    /// Sole points (heel, toe) of each foot, world, for a pose.
    pub fn soles(&self, pose: &Pose) -> [[Vec3; 2]; 2] {
        [0, 1].map(|k| self.sole(pose, k))
    }

    /// Sole points (heel, toe) of foot `k`, world, for a pose.
    pub fn sole(&self, pose: &Pose, k: usize) -> [Vec3; 2] {
        let leg = &self.legs[k];
        let t = self.body.world(pose, leg.sole_joint);
        let place = |p: Vec3| t.pos + t.rot * (p - self.body.bind[leg.sole_joint]);
        [place(leg.heel), place(leg.toe)]
    }

    /// The height of foot `k`'s lower sole point, for a pose.
    pub fn lowest_sole(&self, pose: &Pose, k: usize) -> f32 {
        let [heel, toe] = self.sole(pose, k);
        heel.y.min(toe.y)
    }

    /// Reads the legs, arms and spine of a humanoid rig; any other rig gets a clear error.
    pub fn new(rig: &Rig) -> Result<Humanoid> {
        let body = Body::new(rig);
        let no_gait = |why: &str| Error::Input(format!("no gait for this rig: {why}"));
        if rig.body_plan != crate::rig::BodyPlan::Biped {
            return Err(no_gait(&format!(
                "its body plan is {} ({} legs); the gaits are for bipeds: two legs that reach the ground",
                rig.body_plan.as_str(),
                rig.legs.len()
            )));
        }
        let mut legs = Vec::new();
        for side in [Side::Left, Side::Right] {
            let hip = find(&body, JointKind::Hip, side).ok_or_else(|| no_gait("a leg has no hip"))?;
            let knee = find(&body, JointKind::Knee, side).ok_or_else(|| no_gait("a leg is one chunk (no knee)"))?;
            // A knee or ankle that rests far outside the human range folds another way (a
            // bird's): the human gaits would bend it through itself.
            for j in [Some(knee), find(&body, JointKind::Ankle, side)].into_iter().flatten() {
                let jt = &rig.skeleton.joints[j];
                let rest = jt.rest.bend.to_degrees() + jt.limits.bend_zero;
                if let Some([lo, hi]) = jt.limits.bend {
                    if rest < lo - FOLDS_ANOTHER_WAY_DEG || rest > hi + FOLDS_ANOTHER_WAY_DEG {
                        return Err(no_gait(&format!(
                            "\"{}\" rests at a bend of {rest:.0}°, outside the {} profile's {lo:.0}…{hi:.0}°: the leg folds another way (a bird's?) and needs a limit profile of its own",
                            jt.name, rig.profile
                        )));
                    }
                }
            }
            let ankle = find(&body, JointKind::Ankle, side);
            let sole_joint = ankle.unwrap_or(knee);
            // The sole: the lowest points of the parts the sole joint moves (accessories included).
            let pts = rig.points_moved_by(sole_joint);
            if pts.is_empty() {
                return Err(no_gait("a foot has no geometry"));
            }
            let low = pts.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
            let sole: Vec<Vec3> = pts.iter().copied().filter(|p| p.y <= low + 0.01 * rig.height).collect();
            let heel = sole.iter().copied().min_by(|a, b| a.z.total_cmp(&b.z)).unwrap();
            let toe = sole.iter().copied().max_by(|a, b| a.z.total_cmp(&b.z)).unwrap();
            // Heel and toe at sole height, under the middle of the foot.
            let x = (heel.x + toe.x) * 0.5;
            let (heel, toe) = (Vec3::new(x, low, heel.z), Vec3::new(x, low, toe.z));
            let end = ankle.map(|a| body.bind[a]).unwrap_or(heel);
            legs.push(Leg {
                hip,
                knee,
                ankle,
                sole_joint,
                heel,
                toe,
                thigh: body.bind[knee].distance(body.bind[hip]),
                shank: end.distance(body.bind[knee]),
            });
        }
        let arms = [Side::Left, Side::Right].map(|side| {
            find(&body, JointKind::Shoulder, side).map(|shoulder| Arm {
                shoulder,
                elbow: find(&body, JointKind::Elbow, side),
                wrist: find(&body, JointKind::Wrist, side),
            })
        });
        let spine = (0..body.len()).filter(|&j| body.kinds[j] == JointKind::Waist).collect();
        let neck = find(&body, JointKind::Neck, Side::Center);
        let ground = legs[0].heel.y.min(legs[1].heel.y);
        let leg_length = (body.bind[legs[0].hip].y + body.bind[legs[1].hip].y) * 0.5 - ground;
        let legs: [Leg; 2] = [legs[0].clone(), legs[1].clone()];
        Ok(Humanoid { body, legs, arms, spine, neck, ground, leg_length })
    }
}

/// Turns a leg so that its end point (ankle, or heel) reaches `target`, keeping the knee in the
/// leg's plane and pointing forward. Sets hip bend/askew (roll 0) and knee bend; the pose's root
/// and upper body must already be set. If the target is out of reach the leg straightens toward it.
pub fn solve_leg(h: &Humanoid, pose: &mut Pose, leg: &Leg, target: Vec3) {
    solve_leg_turned(h, pose, leg, target, 0.0);
}

/// [`solve_leg`] with the leg turned `roll` radians about the thigh (hip roll), which turns the
/// foot's toes in or out.
pub fn solve_leg_turned(h: &Humanoid, pose: &mut Pose, leg: &Leg, target: Vec3, roll: f32) {
    // The joints above the hip do not move here: their chain is read once.
    let parent = h.body.parent[leg.hip].expect("a hip has a parent");
    let above = (parent, h.body.world(pose, parent));
    solve_leg_turned_from(h, pose, leg, target, roll, above);
}

/// [`solve_leg_turned`] with the hip's parent and its world transform known (`above`).
pub fn solve_leg_turned_from(
    h: &Humanoid,
    pose: &mut Pose,
    leg: &Leg,
    target: Vec3,
    roll: f32,
    above: (usize, Transform),
) {
    // The analytic solve treats thigh and shank as straight bones; chunks between them (a shin
    // guard) or a turned hip can put the end point off that line, so correct the aim a few times.
    let mut aim = target;
    for _ in 0..8 {
        solve_leg_once(h, pose, leg, aim, above);
        pose.angles[leg.hip].roll = roll;
        let got = match leg.ankle {
            Some(a) => h.body.world_from(pose, a, above).pos,
            None => {
                let t = h.body.world_from(pose, leg.sole_joint, above);
                t.pos + t.rot * (leg.heel - h.body.bind[leg.sole_joint])
            }
        };
        let miss = target - got;
        if miss.length() < 1e-4 * h.leg_length {
            break;
        }
        aim += miss;
    }
}

/// One analytic solve; `above` is the hip's parent and its world transform.
fn solve_leg_once(h: &Humanoid, pose: &mut Pose, leg: &Leg, target: Vec3, above: (usize, Transform)) {
    let b = &h.body;
    // The hip's parent frame decides the leg's plane: its lateral axis is the knee's hinge.
    pose.angles[leg.hip] = Angles::default();
    pose.angles[leg.knee] = Angles::default();
    let (parent, at) = above;
    let up = at.rot * b.rest_world[parent];
    let (lateral, forward) = (up * Vec3::X, up * Vec3::Z);
    let hip = b.world_from(pose, leg.hip, above).pos;
    // Swing the leg's plane sideways about the forward axis until it holds the target (askew).
    let down = lateral.cross(forward);
    let raw = target - hip;
    let side = crate::geom::atan2(raw.dot(lateral), raw.dot(down).max(1e-6));
    let tilt = Quat::from_axis_angle(forward, side);
    let lateral = tilt * lateral;
    let mut d = raw;
    d -= lateral * d.dot(lateral); // the leg's plane
    let (l1, l2) = (leg.thigh, leg.shank);
    let dist = d.length().clamp((l1 - l2).abs() + 1e-4, (l1 + l2) * 0.9999);
    let dir = d.try_normalize().unwrap_or(-Vec3::Y);
    let cos_knee = ((l1 * l1 + l2 * l2 - dist * dist) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let flex = std::f32::consts::PI - crate::geom::acos(cos_knee);
    let cos_hip = ((l1 * l1 + dist * dist - l2 * l2) / (2.0 * l1 * dist)).clamp(-1.0, 1.0);
    let alpha = crate::geom::acos(cos_hip);
    // The thigh leans from the hip→target line toward the front, so the knee bends backward.
    let a = Quat::from_axis_angle(lateral, alpha) * dir;
    let bq = Quat::from_axis_angle(lateral, -alpha) * dir;
    let thigh = if a.dot(forward) >= bq.dot(forward) { a } else { bq };
    let local = up.inverse() * thigh;
    let hip_angles = b.frames[leg.hip].angles_to(b.bone[leg.hip], local);
    pose.angles[leg.hip] = Angles { roll: 0.0, ..hip_angles };
    pose.angles[leg.knee] = Angles { bend: flex, askew: 0.0, roll: 0.0 };
}

/// Sets the ankle so that the sole points along `sole_dir` (world). No-op for a leg without ankle.
pub fn set_foot(h: &Humanoid, pose: &mut Pose, leg: &Leg, sole_dir: Vec3) {
    let Some(ankle) = leg.ankle else { return };
    let b = &h.body;
    let parent = b.parent[ankle].expect("an ankle has a parent");
    let up = b.world(pose, parent).rot * b.rest_world[parent];
    let local = up.inverse() * sole_dir;
    // The sole's own line (heel → toe) in the ankle's neutral frame: a foot's modelled axis need
    // not be its sole.
    let sole = (b.rest_world[ankle].inverse() * (leg.toe - leg.heel)).normalize_or_zero();
    let a = b.frames[ankle].angles_to(sole, local);
    pose.angles[ankle] = Angles { bend: a.bend, askew: 0.0, roll: 0.0 };
}

/// Foot `k` tipped at the ankle, within its limits, by the least angle that brings its lowest
/// sole point up to `height` — toe up where the toe is lowest, down where the heel is — else as
/// far as tipping raises it; and whether it got there. People clear a low toe in swing by
/// lifting it at the ankle, before the knee or the hip bends any further; a rigid foot reaching
/// past the capture's toe joint needs it at push-off too.
///
/// `bends`: where the ankle's bend may end (within its limits as well).
pub fn tip_clear(h: &Humanoid, pose: &Pose, k: usize, height: f32, bends: [f32; 2]) -> (Pose, bool) {
    let lowest = |p: &Pose| h.lowest_sole(p, k);
    let start = lowest(pose);
    let Some(ankle) = h.legs[k].ankle.filter(|_| start < height) else { return (pose.clone(), start >= height) };
    let mut best = (start, None);
    // One way raises the lowest point, the other lowers it at once; a step that gains nothing
    // has passed the flat sole or met the ankle's limit.
    let tipped = |by: f32| {
        let mut p = pose.clone();
        p.angles[ankle].bend = (p.angles[ankle].bend + by).clamp(bends[0], bends[1]);
        h.body.clamp(&p).0
    };
    for sign in [1.0, -1.0] {
        let mut last = start;
        for i in 1..=(MOST_TIP / TIP_STEP).ceil() as usize {
            let p = tipped(sign * i as f32 * TIP_STEP);
            let y = lowest(&p);
            if y >= height {
                // The least tip between this step and the last (bisection): a step's worth
                // more would turn with any small change in the ground.
                let (mut lo, mut hi, mut best) = ((i - 1) as f32 * TIP_STEP, i as f32 * TIP_STEP, p);
                for _ in 0..6 {
                    let mid = 0.5 * (lo + hi);
                    let q = tipped(sign * mid);
                    if lowest(&q) >= height {
                        (hi, best) = (mid, q);
                    } else {
                        lo = mid;
                    }
                }
                return (best, true);
            }
            if y <= last + 1e-6 {
                break;
            }
            last = y;
            if y > best.0 {
                best = (y, Some(p));
            }
        }
    }
    (best.1.unwrap_or_else(|| pose.clone()), false)
}

/// Any bend of the ankle within its limits (for [`tip_clear`]).
pub const TIP_ANYWHERE: [f32; 2] = [f32::NEG_INFINITY, f32::INFINITY];

/// How many ways of bending hip and knee together [`bend_clear`] is offered (round the circle).
pub const BEND_WAYS: usize = 16;

/// The `i`th of the [`BEND_WAYS`] (rad): hip bend by its cosine, knee bend by its sine.
pub fn bend_way(i: usize) -> f32 {
    i as f32 * std::f32::consts::TAU / BEND_WAYS as f32
}

/// The most (rad) [`bend_clear`] bends, the step it looks in, and how many times it then
/// halves the step about the best.
const MOST_BEND_CLEAR: f32 = 1.0;
const BEND_CLEAR_STEP: f32 = 0.05;
const BEND_CLEAR_REFINE: usize = 4;

/// Foot `k` raised until its lowest sole point is at `height` by bending hip and knee together
/// by `r` — the hip by r·cos `way`, the knee by r·sin `way` (either may straighten) — and then
/// tipping the ankle within `bends` the least that reaches ([`tip_clear`]): the `r` that changes
/// the leg least (the root of the bend and the tip squared and summed, rad; `r` = 0 too, the
/// ankle alone: RobotExpressive's heel, lowest just before it lands, clears by tipping the toe
/// a few degrees down where a bend took the knee 21° past the capture's), with that change;
/// none if no bend up to [`MOST_BEND_CLEAR`] clears for a change under `most` (rad). A long
/// foot hanging from an ankle at its limit (RobotExpressive's, a whole-limb boot) is not lifted
/// by the knee alone: bending it tips the toe further down, and the hip must swing the shank
/// upright. The caller keeps one way over a swing, so the leg does not snap from one way to
/// another between frames.
pub fn bend_clear(
    h: &Humanoid,
    pose: &Pose,
    k: usize,
    height: f32,
    way: f32,
    bends: [f32; 2],
    most: f32,
) -> Option<(f32, Pose)> {
    let leg = &h.legs[k];
    let ankle_at = |p: &Pose| leg.ankle.map_or(0.0, |a| p.angles[a].bend);
    let bent = |r: f32| {
        let mut p = pose.clone();
        p.angles[leg.hip].bend += r * crate::geom::cos(way);
        p.angles[leg.knee].bend += r * crate::geom::sin(way);
        let (p, clear) = tip_clear(h, &h.body.clamp(&p).0, k, height, bends);
        let tip = ankle_at(&p) - ankle_at(pose);
        (p, clear, r * r + tip * tip)
    };
    // The least cost over steps of the bend, then about the best step, halving.
    let mut best: Option<(f32, f32, Pose)> = None;
    let consider = |r: f32, best: &mut Option<(f32, f32, Pose)>| {
        let (p, clear, cost) = bent(r);
        if clear && cost < most * most && best.as_ref().is_none_or(|b| cost < b.0) {
            *best = Some((cost, r, p));
        }
    };
    let steps = (MOST_BEND_CLEAR.min(most) / BEND_CLEAR_STEP).ceil() as usize;
    for i in 0..=steps {
        let r = i as f32 * BEND_CLEAR_STEP;
        // A bend costs its square at the least: past the best cost, no bend does better.
        if best.as_ref().is_some_and(|b| r * r >= b.0) {
            break;
        }
        consider(r, &mut best);
    }
    let mut step = BEND_CLEAR_STEP;
    for _ in 0..BEND_CLEAR_REFINE {
        step *= 0.5;
        let Some(r) = best.as_ref().map(|b| b.1) else { break };
        for r in [r - step, r + step] {
            consider(r, &mut best);
        }
    }
    best.map(|(cost, _, p)| (cost.sqrt(), p))
}

/// Lifts foot `k` (one the bake let go) to `clear` over `ground`, whichever changes the leg
/// less (see [`leg_change`]): as [`clear_foot`] does (straight up, or up and forward), or the
/// hip and the knee bent together (the best of the [`BEND_WAYS`]) and the ankle tipped, as
/// [`bend_clear`] finds. A foot let go on the spot goes straight up; one let go in late stance,
/// a long foot hanging from an ankle at its limit, swings on (on RobotExpressive, straight up
/// took the knee from 22° to 87° in a frame, the capture's at 21°).
///
/// `keep`: the way the last frame's lift took; then only it and the two beside it are tried
/// (the leg does not snap from one way to another between frames, and the search costs a
/// fifth). Returns the way taken (none straight up).
pub fn lift_least(
    h: &Humanoid,
    pose: &mut Pose,
    k: usize,
    ground: f32,
    clear: f32,
    keep: Option<usize>,
) -> Option<usize> {
    let height = ground + clear;
    if h.lowest_sole(pose, k) >= height {
        return None;
    }
    let mut up = pose.clone();
    clear_foot(h, &mut up, k, ground, clear);
    // Straight up turns no joint much: no bend does better by enough to look for (and a gait's
    // small lifts stay cheap).
    if most_turn(h, k, pose, &up) < SNAP_TURN {
        *pose = up;
        return None;
    }
    // A bend changing the leg more than straight up does is not looked for (its joints' turn
    // alone, times the leg's length, would be more), nor one changing it more than a better way.
    let mut most = leg_change(h, k, pose, &up) / h.leg_length;
    let mut bent = None;
    let ways: Vec<usize> = match keep.filter(|&i| i < BEND_WAYS) {
        Some(i) => vec![i, (i + 1) % BEND_WAYS, (i + BEND_WAYS - 1) % BEND_WAYS],
        None => (0..BEND_WAYS).collect(),
    };
    for i in ways {
        if let Some((c, p)) = bend_clear(h, pose, k, height, bend_way(i), TIP_ANYWHERE, most) {
            (most, bent) = (c, Some((i, p)));
        }
    }
    match bent {
        Some((i, bent)) if leg_change(h, k, pose, &bent) < leg_change(h, k, pose, &up) => {
            *pose = bent;
            Some(i)
        }
        _ => {
            *pose = up;
            None
        }
    }
}

/// How far each of leg `k`'s joints (hip, knee, ankle) turns from `was` to `now`, per axis
/// (rad: bend, askew, roll).
fn leg_turns<'a>(h: &Humanoid, k: usize, was: &'a Pose, now: &'a Pose) -> impl Iterator<Item = [f32; 3]> + 'a {
    let l = &h.legs[k];
    [Some(l.hip), Some(l.knee), l.ankle].into_iter().flatten().map(move |j| {
        let (a, b) = (now.angles[j], was.angles[j]);
        [a.bend - b.bend, a.askew - b.askew, a.roll - b.roll]
    })
}

/// The most any of leg `k`'s joints turns from `was` to `now`, about any axis (rad).
pub(super) fn most_turn(h: &Humanoid, k: usize, was: &Pose, now: &Pose) -> f32 {
    leg_turns(h, k, was, now).flatten().map(f32::abs).fold(0.0, f32::max)
}

/// How much leg `k` changes from `was` to `now`: how far its heel and toe move, plus its
/// joints' turn (rad, their angles' root sum of squares) times the leg's length — a knee
/// snapping up and a foot flung forward both count.
fn leg_change(h: &Humanoid, k: usize, was: &Pose, now: &Pose) -> f32 {
    let moved: f32 = h.sole(now, k).iter().zip(h.sole(was, k)).map(|(a, b)| a.distance(b)).sum();
    let turn: f32 = leg_turns(h, k, was, now).flatten().map(|d| d * d).sum();
    moved + h.leg_length * turn.sqrt()
}

/// A lift straight up that turns no joint of the leg further than this (rad) is taken as it is
/// by [`lift_least`]; one that snaps a joint further is weighed against bending hip and knee
/// (the search is what costs: with it a scene's bodies take 1.6 times as long as without).
pub(super) const SNAP_TURN: f32 = 0.2;

/// The most (rad) [`tip_clear`] tips a foot, and its step.
const MOST_TIP: f32 = 1.0;
const TIP_STEP: f32 = 0.0175;

/// The most (rad) [`cheapest_lift`] bends the hip or the knee.
const CHEAP_LIFT: f32 = 0.2;

/// Foot `k` lifted until its lowest sole point is at `height` by the least extra bend of one
/// joint, the sole kept as it points; none if that does not clear within [`CHEAP_LIFT`]. A leg
/// reaching forward clears its heel with a few degrees at the hip, where lifting its ankle
/// straight up bends the nearly straight knee by many; a leg behind clears its toe at the knee.
pub fn cheapest_lift(h: &Humanoid, pose: &Pose, k: usize, height: f32) -> Option<Pose> {
    let leg = &h.legs[k];
    let sole = h.sole(pose, k);
    let dir = (sole[1] - sole[0]).normalize_or_zero();
    let bent = |j: usize, by: f32| {
        let mut p = pose.clone();
        p.angles[j].bend += by;
        set_foot(h, &mut p, leg, dir);
        h.body.clamp(&p).0
    };
    let clears = |p: &Pose| h.lowest_sole(p, k) >= height;
    let least = |j: usize| -> Option<(f32, Pose)> {
        let most = bent(j, CHEAP_LIFT);
        if !clears(&most) {
            return None;
        }
        let (mut lo, mut hi, mut best) = (0.0, CHEAP_LIFT, most);
        for _ in 0..10 {
            let mid = 0.5 * (lo + hi);
            let p = bent(j, mid);
            if clears(&p) {
                (hi, best) = (mid, p);
            } else {
                lo = mid;
            }
        }
        Some((hi, best))
    };
    // A foot under the hip (stepping on the spot) is lifted straight up, as [`clear_foot`] does.
    let hip = h.body.world(pose, leg.hip).pos;
    let ahead = |p: Vec3| Vec3::new(dir.x, 0.0, dir.z).normalize_or_zero().dot(p - hip) / h.leg_length;
    if ahead(sole[0]) > AWAY_FROM_HIP {
        least(leg.hip).map(|x| x.1)
    } else if ahead(sole[1]) < -AWAY_FROM_HIP {
        least(leg.knee).map(|x| x.1)
    } else {
        None
    }
}

/// A heel this far ahead of its hip (in leg lengths) is a leg reaching forward, a toe as far
/// behind one a leg pushing off.
const AWAY_FROM_HIP: f32 = 0.15;

/// Raises foot `k` until its lowest sole point is `clear` above `ground`, keeping the hip's
/// roll and, where the ankle allows, the sole's direction. Straight up, or, where that only
/// tips the toe further down — the ankle at its limit, the knee bending, the shank tilting back:
/// a long foot's (a robot's) — up and forward, the shank more upright. Just enough (bisection),
/// at most a third of the leg; if neither way clears, straight up by the gap, repeatedly.
pub fn clear_foot(h: &Humanoid, pose: &mut Pose, k: usize, ground: f32, clear: f32) {
    let leg = h.legs[k].clone();
    let lowest = |p: &Pose| h.lowest_sole(p, k);
    let gap = ground + clear - lowest(pose);
    if gap <= 0.0 {
        return;
    }
    let sole = h.sole(pose, k);
    let dir = (sole[1] - sole[0]).normalize_or_zero();
    let roll = pose.angles[leg.hip].roll;
    // `from` with its ankle (or heel), at `end`, moved by `by`.
    let moved_from = |from: &Pose, end: Vec3, by: Vec3| {
        let mut p = from.clone();
        solve_leg_turned(h, &mut p, &leg, end + by, roll);
        set_foot(h, &mut p, &leg, dir);
        h.body.clamp(&p).0
    };
    let end = leg.ankle.map(|a| h.body.world(pose, a).pos).unwrap_or(sole[0]);
    let moved = |way: Vec3, m: f32| moved_from(pose, end, way * m);
    let reach = h.leg_length / 3.0;
    let forward = Vec3::new(dir.x, 0.0, dir.z).normalize_or_zero();
    // The least move along `way` that clears (bisection, to a 256th of the reach: about a mm).
    let least = |way: Vec3| -> Option<f32> {
        if lowest(&moved(way, reach)) < ground + clear {
            return None;
        }
        let (mut lo, mut hi) = (0.0, reach);
        for _ in 0..8 {
            let mid = 0.5 * (lo + hi);
            if lowest(&moved(way, mid)) >= ground + clear {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    };
    // Usually lifting by what is missing, once or twice more, is enough (each lift tips the toe
    // back a little) and cheap; if not, straight up unless that needs half as much again as the
    // gap (the toe tipping down).
    let mut m = gap;
    for _ in 0..3 {
        let lifted = moved(Vec3::Y, m);
        let short = ground + clear - lowest(&lifted);
        if short <= 0.0 {
            *pose = lifted;
            return;
        }
        if short > 0.5 * gap || m > 1.5 * gap {
            break;
        }
        m += short;
    }
    let up = least(Vec3::Y);
    let best = match up {
        Some(m) if m <= 1.5 * gap => Some((Vec3::Y, m)),
        _ => {
            let way = (Vec3::Y + forward).normalize_or_zero();
            least(way).map(|m| (way, m)).or(up.map(|m| (Vec3::Y, m)))
        }
    };
    if let Some((way, m)) = best {
        *pose = moved(way, m);
        return;
    }
    // Neither clears within reach: lift by the gap again and again (each lift tips the toe back
    // a little), keeping the highest.
    for _ in 0..8 {
        let gap = ground + clear - lowest(pose);
        if gap <= 0.0 {
            break;
        }
        let end = leg.ankle.map(|a| h.body.world(pose, a).pos).unwrap_or_else(|| h.sole(pose, k)[0]);
        let up = moved_from(pose, end, Vec3::Y * gap);
        if lowest(&up) <= lowest(pose) {
            break;
        }
        *pose = up;
    }
}
