//! Captured motion onto a rig: a BVH's joints matched with the rig's by what their names say
//! (CMU/ASF, Mixamo, iClone `CC_Base_*`, Biovision, 3ds Max Biped), then every frame posed by
//! directions, not by the capture's local rotations — so rest poses need no reconciling (a
//! T-pose capture onto an A-pose rig): the pelvis turns as the capture's does, each leg reaches
//! where the capture's ankle is (scaled by leg length, the knee pointing where its knee points),
//! the feet, spine, neck and arms point as the capture's do. Contacts come from the capture's own
//! foot heights and speeds; the bake then holds planted feet where they land, so the capture's
//! skating is gone.

use super::bake::Baked;
use super::capture_names::Segment;
use super::capture_shape::labels_of_motion;
use super::humanoid::{cheapest_lift, set_foot, solve_leg_turned, solve_leg_turned_from, Humanoid};
use super::measure::{measure, Ground, Report};
use crate::clip::{Clip, Feet, Interp, Key};
use crate::import::bvh::Bvh;
use crate::import::motion::{from_bvh, Motion};
use crate::pose::Pose;
use crate::{Error, Result};
use glam::{Quat, Vec3};

/// How a capture's joints were matched: rig joint ↔ capture joint, and what was left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mapping {
    pub pairs: Vec<(String, String)>,
    pub left_out: Vec<String>,
}

/// The capture's joints that start each segment, per side (the first one down the hierarchy).
struct Found {
    limb: [[Option<usize>; 7]; 2], // UpperArm, Forearm, Hand, Thigh, Shin, Foot, Toe
    pelvis: usize,
    chest: Option<usize>,
    neck: Option<usize>,
    head: Option<usize>,
}

const LIMB: [Segment; 7] =
    [Segment::UpperArm, Segment::Forearm, Segment::Hand, Segment::Thigh, Segment::Shin, Segment::Foot, Segment::Toe];

fn find(b: &Bvh, m: &Motion, h: &Humanoid, map: &[(String, String)]) -> Result<Found> {
    let mut f = Found { limb: [[None; 7]; 2], pelvis: 0, chest: None, neck: None, head: None };
    for (j, label) in labels_of_motion(m).into_iter().enumerate() {
        match label {
            Some((seg, Some(side))) => {
                let k = LIMB.iter().position(|s| *s == seg).expect("limb segments are listed");
                f.limb[side][k].get_or_insert(j);
            }
            Some((Segment::Spine, None)) => f.chest = Some(j), // the last spine joint: the chest
            Some((Segment::Neck, None)) => {
                f.neck.get_or_insert(j);
            }
            Some((Segment::Head, None)) => {
                f.head.get_or_insert(j);
            }
            _ => {}
        }
    }
    for (rig, capture) in map {
        overrule(&mut f, b, h, rig, capture)?;
    }
    let legs = [3, 4, 5].iter().all(|&k| f.limb[0][k].is_some() && f.limb[1][k].is_some());
    if !legs {
        return Err(Error::Input(
            "the capture's legs were not recognised by their names (thigh / upleg / femur, calf / leg / tibia, foot) nor by its shape (two chains reaching the ground)"
                .into(),
        ));
    }
    Ok(f)
}

/// A pair the user gave (`--map`): rig joint `rig` follows capture joint `capture`.
fn overrule(f: &mut Found, b: &Bvh, h: &Humanoid, rig: &str, capture: &str) -> Result<()> {
    let c = b.joints.iter().position(|j| j.name == capture);
    let c = c.ok_or_else(|| Error::Input(format!("map: the capture has no joint \"{capture}\"")))?;
    let j = h.body.names.iter().position(|n| n == rig);
    let j = j.ok_or_else(|| Error::Input(format!("map: the rig has no joint \"{rig}\"")))?;
    for s in 0..2 {
        let l = &h.legs[s];
        let arm = h.arms[s].as_ref();
        let roles = [
            (Some(l.hip), 3),
            (Some(l.knee), 4),
            (l.ankle, 5),
            (arm.map(|a| a.shoulder), 0),
            (arm.and_then(|a| a.elbow), 1),
            (arm.and_then(|a| a.wrist), 2),
        ];
        if let Some(&(_, k)) = roles.iter().find(|(r, _)| *r == Some(j)) {
            f.limb[s][k] = Some(c);
            return Ok(());
        }
    }
    if h.neck == Some(j) {
        f.head = Some(c);
    } else if j == 0 || h.spine.contains(&j) {
        f.chest = Some(c);
    } else {
        return Err(Error::Input(format!(
            "map: \"{rig}\" is not a joint the retarget poses (legs, arms, spine, neck)"
        )));
    }
    Ok(())
}

/// What to take of the capture.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Frames `a..=b` of the capture (by default all, a leading T-pose left out).
    pub frames: Option<(usize, usize)>,
    /// Keep the actor on the spot (no root travel).
    pub in_place: bool,
    /// Pairs (rig joint, capture joint) that overrule the matching by name.
    pub map: Vec<(String, String)>,
}

pub struct Retargeted {
    /// Keys where they are needed to give every frame back within [`KEEP_WITHIN_DEG`].
    pub clip: Clip,
    /// How many keys it had with one on every frame.
    pub every_frame: usize,
    pub mapping: Mapping,
    /// Angle values the rig's limits clamped, over all frames.
    pub clamps: usize,
    /// The capture's frames used, and whether frame 0 was a T-pose left out.
    pub frames: (usize, usize),
    pub skipped_t_pose: bool,
    /// The capture itself measured at the rig's size (its skating, knee, cadence, speed).
    pub source: Report,
}

/// The reduced keys give every frame back within this many degrees per angle ...
pub const KEEP_WITHIN_DEG: f32 = 0.5;
/// ... and the root within this fraction of the leg length.
const KEEP_WITHIN_LEG: f32 = 0.005;

/// Tuned numbers of contact detection (fractions of the capture's leg length, seconds).
struct ContactRule {
    /// A foot point this close above the capture's ground is down ...
    height: f32,
    /// ... when it moves slower than this (leg lengths per second);
    speed: f32,
    /// a stance or a swing shorter than this is noise (a flicker at heel strike).
    shortest_s: f32,
}
const CONTACT: ContactRule = ContactRule { height: 0.06, speed: 0.9, shortest_s: 0.05 };

/// Retargets a capture onto a humanoid rig (a clip with a key every frame, feet marked down
/// where the capture's are; bake it to plant them).
pub fn retarget(h: &Humanoid, b: &Bvh, o: &Options) -> Result<Retargeted> {
    if b.rotations.is_empty() {
        return Err(Error::Input("the capture has no frames".into()));
    }
    let m = from_bvh(b);
    let found = find(b, &m, h, &o.map)?;
    let skipped_t_pose = o.frames.is_none() && m.world.len() > 2 && is_t_pose(&found, &m.world[0]);
    let (a, z) = o.frames.unwrap_or((usize::from(skipped_t_pose), m.world.len() - 1));
    if a > z || z >= m.world.len() {
        return Err(Error::Input(format!("frames {a}..{z}: the capture has frames 0..{}", m.world.len() - 1)));
    }
    if z - a >= crate::clip::MAX_FRAMES as usize {
        return Err(Error::Input(format!(
            "{} frames: a clip holds at most {} (use --frames)",
            z - a + 1,
            crate::clip::MAX_FRAMES
        )));
    }
    if !(m.fps.is_finite() && m.fps > 0.0) {
        return Err(Error::Input(format!("frame time {}: not a positive number of seconds", b.frame_time)));
    }
    let reference = &m.world[0];
    let mut frame = Reference::new(&found, reference, &m.rot[0], h);
    frame.foot = [0, 1].map(|s| flat_foot(&found, reference, &m.world[a..=z], frame.align, s));
    let ground = capture_ground(&found, &m, frame.leg);
    let mut contact = contacts(&found, &m, (a, z), &ground, frame.leg);
    debounce(&mut contact, (CONTACT.shortest_s * m.fps).round().max(1.0) as usize);
    let mut clip = Clip::new("capture", m.fps);
    clip.interp = Interp::Linear;
    clip.planted = true;
    let start = frame.align * reference[found.pelvis];
    let root_at_start = frame.align * m.world[a][found.pelvis];
    let mut poses: Vec<Pose> = (a..=z)
        .map(|f| {
            let w: Vec<Vec3> = m.world[f].iter().map(|p| frame.align * *p).collect();
            let rot: Vec<Quat> = m.rot[f].iter().map(|q| frame.align * *q).collect();
            let mut pose = pose_of(h, &found, &frame, &w, &rot);
            let travel = frame.scale * (w[found.pelvis] - root_at_start);
            // Height above the capture's ground, which may slope: the rig's is level.
            let rise = ground.at(m.world[f][found.pelvis]) - ground.at(reference[found.pelvis]);
            let up = frame.scale * (w[found.pelvis].y - start.y - rise);
            pose.root =
                h.body.bind[0] + if o.in_place { Vec3::new(0.0, up, 0.0) } else { Vec3::new(travel.x, up, travel.z) };
            pose
        })
        .collect();
    stand_on_ground(h, &mut poses, &contact);
    for pose in &mut poses {
        for s in 0..2 {
            keep_sole_above_ground(h, pose, s);
        }
    }
    let mut clamps = 0;
    for (k, pose) in poses.iter_mut().enumerate() {
        let (clamped, moved) = h.body.clamp(pose);
        clamps += moved.len();
        clip.keys.push(Key { frame: k as u32, pose: clamped, contact: contact[k] });
    }
    let every_frame = clip.keys.len();
    let clip = super::edit::reduce_keys(&clip, KEEP_WITHIN_DEG.to_radians(), KEEP_WITHIN_LEG * h.leg_length);
    let mapping = mapping(h, b, &found);
    // The capture's legs (as matched) measured as `check` reads them, at the rig's size, over
    // the frames used.
    let legs = [0, 1].map(|s| (found.limb[s][3].unwrap(), found.limb[s][4].unwrap(), found.limb[s][5]));
    let source = measure(&super::check::legs_trace(&m, legs).frames(a, z).scaled(frame.scale));
    Ok(Retargeted { clip, every_frame, mapping, clamps, frames: (a, z), skipped_t_pose, source })
}

/// The capture's reference pose (its first frame) seen from the rig: the yaw that turns it to
/// face +Z, its pelvis frame, the scale from its legs to the rig's, its feet's rest directions.
struct Reference {
    align: Quat,
    /// The capture's world rotations in its reference frame (turned to face +Z).
    rot: Vec<Quat>,
    /// The rig's joints' world rotations in its rest pose.
    rig_rest: Vec<Quat>,
    scale: f32,
    /// The capture's leg length (its units).
    leg: f32,
    foot: [Vec3; 2],
}

impl Reference {
    fn new(f: &Found, w: &[Vec3], rot: &[Quat], h: &Humanoid) -> Reference {
        let lateral = w[f.limb[0][3].unwrap()] - w[f.limb[1][3].unwrap()];
        let forward = Vec3::new(lateral.x, 0.0, lateral.z).cross(Vec3::Y).normalize_or_zero();
        let align = Quat::from_rotation_arc(forward, Vec3::Z);
        let wa: Vec<Vec3> = w.iter().map(|p| align * *p).collect();
        let leg = (0..2).map(|s| leg_length(f, &wa, s)).sum::<f32>() / 2.0;
        let rig_leg = h.legs.iter().map(|l| l.thigh + l.shank).sum::<f32>() / 2.0;
        let foot = [0, 1].map(|s| foot_dir(f, &wa, s));
        let rot = rot.iter().map(|q| align * *q).collect();
        let rig_rest = h.body.fk(&h.body.rest_pose()).iter().map(|t| t.rot).collect();
        Reference { align, rot, rig_rest, scale: rig_leg / leg.max(1e-6), leg, foot }
    }
}

fn leg_length(f: &Found, w: &[Vec3], s: usize) -> f32 {
    let [hip, knee, ankle] = [3, 4, 5].map(|k| w[f.limb[s][k].unwrap()]);
    hip.distance(knee) + knee.distance(ankle)
}

/// Ankle → toe (or the foot's own line where the capture has no toe joint).
fn foot_dir(f: &Found, w: &[Vec3], s: usize) -> Vec3 {
    let ankle = w[f.limb[s][5].unwrap()];
    let toe = f.limb[s][6].map(|t| w[t]).unwrap_or(ankle + Vec3::Z);
    (toe - ankle).normalize_or(Vec3::Z)
}

/// Foot `s`'s direction at rest: its heading in the reference frame, its pitch where it is flattest
/// on the ground (the frame where ankle and toe are lowest together): a capture's first frame may
/// catch a foot mid-step (CMU 07_02's right foot: 20° toe up, against 11° toe down standing),
/// which would tip every frame's foot by as much.
fn flat_foot(f: &Found, reference: &[Vec3], frames: &[Vec<Vec3>], align: Quat, s: usize) -> Vec3 {
    let aligned = |w: &[Vec3]| -> Vec<Vec3> { w.iter().map(|p| align * *p).collect() };
    let low = |w: &[Vec3]| w[f.limb[s][5].unwrap()].y + f.limb[s][6].map_or(0.0, |t| w[t].y);
    let flattest = (frames.iter()).min_by(|a, b| low(a).total_cmp(&low(b))).map(|w| foot_dir(f, &aligned(w), s));
    let first = foot_dir(f, &aligned(reference), s);
    let Some(flat) = flattest else { return first };
    let ahead = Vec3::new(first.x, 0.0, first.z).normalize_or(Vec3::Z);
    let level = Vec3::new(flat.x, 0.0, flat.z).length();
    (ahead * level + Vec3::Y * flat.y).normalize_or(first)
}

/// A T-pose: arms out level with the shoulders, far apart.
fn is_t_pose(f: &Found, w: &[Vec3]) -> bool {
    let (Some(l), Some(r)) = (f.limb[0][2], f.limb[1][2]) else { return false };
    let (Some(sl), Some(sr)) = (f.limb[0][0], f.limb[1][0]) else { return false };
    let span = w[l].distance(w[r]);
    let level = (w[l].y - w[sl].y).abs().max((w[r].y - w[sr].y).abs());
    span > 2.5 * w[sl].distance(w[sr]) && level < 0.25 * w[sl].distance(w[l])
}

/// The rig's pose for one frame of the capture (`w`, `rot`: its joints' world positions and
/// rotations, turned to face +Z). Where a thigh goes further than the rig's hip allows (GB
/// 10000-88 allows 15° of extension and of adduction, less than many people walk with), the
/// pelvis turns by what is missing, as people's pelvis and lower back do — tipped forward for
/// a trailing thigh, dropped on one side for a stance leg under the body: the thighs keep
/// their lines and the feet their places, the chest its turn.
fn pose_of(h: &Humanoid, f: &Found, r: &Reference, w: &[Vec3], rot: &[Quat]) -> Pose {
    let plain = pose_turned(h, f, r, w, rot, Quat::IDENTITY);
    let (tilt, lean) = hips_beyond(h, &plain);
    if tilt <= 0.0 && lean <= 0.0 {
        return plain;
    }
    let (l, rr) = (w[f.limb[0][3].unwrap()], w[f.limb[1][3].unwrap()]);
    let left = Vec3::new(l.x - rr.x, 0.0, l.z - rr.z).normalize_or(Vec3::X);
    let forward = left.cross(Vec3::Y);
    let tip = Quat::from_axis_angle(left, tilt.min(MOST_PELVIS_TURN));
    let leans: &[f32] = if lean > 0.0 { &[1.0, -1.0] } else { &[0.0] };
    let mut best = (hips_excess(h, &plain), plain);
    for &side in leans {
        let turn = Quat::from_axis_angle(forward, side * lean.min(MOST_PELVIS_TURN)) * tip;
        let pose = pose_turned(h, f, r, w, rot, turn);
        let e = hips_excess(h, &pose);
        if e < best.0 {
            best = (e, pose);
        }
    }
    best.1
}

/// The most (rad) the pelvis is turned for the thighs.
const MOST_PELVIS_TURN: f32 = 0.35;
/// The pelvis turns to leave the hips this far (rad) inside their limits, room for the bake.
const HIP_ROOM: f32 = 0.035;

/// How far (rad) the hips go past their limits, less [`HIP_ROOM`]: extension (the worse
/// hip's), and adduction or abduction.
fn hips_beyond(h: &Humanoid, pose: &Pose) -> (f32, f32) {
    use crate::rig::anatomy::Axis;
    let (mut tilt, mut lean) = (0.0f32, 0.0f32);
    for leg in &h.legs {
        let (limits, a) = (&h.body.limits[leg.hip], pose.angles[leg.hip]);
        tilt = tilt.max(limits.range(Axis::Bend)[0] + HIP_ROOM - a.bend);
        let [lo, hi] = limits.range(Axis::Askew);
        lean = lean.max(lo + HIP_ROOM - a.askew).max(a.askew - (hi - HIP_ROOM));
    }
    (tilt.max(0.0), lean.max(0.0))
}

/// Both hips' excess over their limits (rad).
fn hips_excess(h: &Humanoid, pose: &Pose) -> f32 {
    h.legs.iter().map(|l| h.body.limits[l.hip].excess(pose.angles[l.hip])).sum()
}

/// [`pose_of`] with the capture's pelvis turned by `turn` (world).
fn pose_turned(h: &Humanoid, f: &Found, r: &Reference, w: &[Vec3], rot: &[Quat], turn: Quat) -> Pose {
    let turned: Vec<Quat>;
    let rot = if turn != Quat::IDENTITY {
        let mut all = rot.to_vec();
        all[f.pelvis] = turn * rot[f.pelvis];
        turned = all;
        &turned[..]
    } else {
        rot
    };
    let b = &h.body;
    let mut pose = b.rest_pose();
    // The trunk turns as the capture's has turned since its reference frame: the rig's joints
    // below its root with the capture's pelvis, the root and those above with its chest, the
    // neck with its head.
    let hips = 0.5 * (b.bind[h.legs[0].hip] + b.bind[h.legs[1].hip]);
    let chest = f.chest.or(f.neck).unwrap_or(f.pelvis);
    let trunk = std::iter::once(0).chain(h.spine.iter().copied());
    for j in trunk {
        let low = j != 0 && b.bind[j].y < b.bind[0].y || j == 0 && b.bind[0].y < hips.y + 0.1 * h.leg_length;
        turn_as(h, r, &mut pose, j, if low { f.pelvis } else { chest }, rot);
    }
    if let (Some(neck), Some(c)) = (h.neck, f.head.or(f.neck)) {
        turn_as(h, r, &mut pose, neck, c, rot);
    }
    for s in 0..2 {
        leg(h, f, r, w, &mut pose, s);
        if let Some(arm) = &h.arms[s] {
            let [sh, el, wr] = [0, 1, 2].map(|k| f.limb[s][k].map(|j| w[j]));
            if let (Some(sh), Some(el)) = (sh, el) {
                point(h, &mut pose, arm.shoulder, el - sh);
                if let (Some(elbow), Some(wr)) = (arm.elbow, wr) {
                    point(h, &mut pose, elbow, wr - el);
                }
            }
        }
    }
    pose
}

/// Turns rig joint `j` (its parent posed) by the world rotation capture joint `c` made since
/// the reference frame.
fn turn_as(h: &Humanoid, r: &Reference, pose: &mut Pose, j: usize, c: usize, rot: &[Quat]) {
    let b = &h.body;
    let want = rot[c] * r.rot[c].inverse() * r.rig_rest[j];
    let above = b.parent[j].map(|p| b.world(pose, p).rot).unwrap_or(Quat::IDENTITY);
    pose.angles[j] = b.angles_of_local(j, (above.inverse() * want).normalize());
}

/// Swings joint `j` so that its bone points along `dir` (world), from its posed parent.
fn point(h: &Humanoid, pose: &mut Pose, j: usize, dir: Vec3) {
    let b = &h.body;
    let Some(p) = b.parent[j] else { return };
    let up = b.world(pose, p).rot * b.rest_world[p];
    pose.angles[j] = b.frames[j].angles_to(b.bone[j], up.inverse() * dir);
}

/// Leg `s`: the ankle where the capture's is (from the hip, scaled), the knee turned toward the
/// capture's knee, the sole turned from its rest as the capture's foot has turned from its own.
fn leg(h: &Humanoid, f: &Found, r: &Reference, w: &[Vec3], pose: &mut Pose, s: usize) {
    let leg = h.legs[s].clone();
    let [hip, knee, ankle] = [3, 4, 5].map(|k| w[f.limb[s][k].unwrap()]);
    let rig_hip = h.body.world(pose, leg.hip).pos;
    let target = rig_hip + r.scale * (ankle - hip);
    let knee_at = rig_hip + r.scale * (knee - hip);
    let rest_sole = Vec3::new(leg.toe.x - leg.heel.x, 0.0, leg.toe.z - leg.heel.z).normalize_or(Vec3::Z);
    let turned = Quat::from_rotation_arc(r.foot[s], foot_dir(f, w, s)) * rest_sole;
    let heading = |v: Vec3| Vec3::new(v.x, 0.0, v.z).normalize_or_zero();
    // The hip's roll that puts the knee nearest the capture's and the foot pointing as its foot
    // does (coarse, then fine): a straight knee is as near whatever the roll, and the foot then
    // tells which way the leg faces. Only the leg moves: the chain above it is read once.
    let parent = h.body.parent[leg.hip].expect("a hip has a parent");
    let above = (parent, h.body.world(pose, parent));
    let miss = |roll: f32, p: &mut Pose| {
        solve_leg_turned_from(h, p, &leg, target, roll, above);
        set_foot(h, p, &leg, turned);
        let foot = h.body.world_from(p, leg.sole_joint, above);
        let place = |q: Vec3| foot.pos + foot.rot * (q - h.body.bind[leg.sole_joint]);
        let facing = heading(place(leg.toe) - place(leg.heel)).distance(heading(turned));
        h.body.world_from(p, leg.knee, above).pos.distance(knee_at) + FOOT_HEADING_WEIGHT * leg.shank * facing
    };
    let mut best = (f32::INFINITY, 0.0);
    for step in [12.0f32, 3.0, 0.75, 0.19, 0.05] {
        let around = best.1;
        for i in -4..=4 {
            let roll = around + (i as f32 * step).to_radians();
            let mut p = pose.clone();
            let d = miss(roll, &mut p);
            if d < best.0 {
                best = (d, roll);
            }
        }
    }
    solve_leg_turned(h, pose, &leg, target, best.1);
    set_foot(h, pose, &leg, turned);
}

/// How much a foot pointing off the capture's counts against the knee's miss, per shank length
/// and unit of heading difference (about a radian): a tenth.
const FOOT_HEADING_WEIGHT: f32 = 0.1;

/// The capture's ground (its units): a lab's floor may tilt (the shared CMU walks climb 7 cm).
fn capture_ground(f: &Found, m: &Motion, leg: f32) -> Ground {
    let lows: Vec<Vec3> = (m.world.iter())
        .filter_map(|w| (0..2).flat_map(|s| foot_points(f, s, w)).min_by(|a, b| a.y.total_cmp(&b.y)))
        .collect();
    super::measure::fit_ground(&lows, leg)
}

/// Foot `s`'s points in the capture: its ankle and toe.
fn foot_points(f: &Found, s: usize, w: &[Vec3]) -> Vec<Vec3> {
    [f.limb[s][5], f.limb[s][6]].iter().flatten().map(|&j| w[j]).collect()
}

/// Moves every pose up or down by one height so that the rig's planted feet stand on its ground
/// (the median over the frames with one foot down): the capture's joints are not its soles (a
/// toe joint sits above the floor), and its first frame, the reference of heights, may have the
/// knees bent.
fn stand_on_ground(h: &Humanoid, poses: &mut [Pose], contact: &[Feet]) {
    let mut heights: Vec<f32> = (poses.iter().zip(contact))
        .filter_map(|(p, c)| {
            let k = match c.pair() {
                [true, false] => 0,
                [false, true] => 1,
                _ => return None,
            };
            let sole = h.soles(p)[k];
            Some(sole[0].y.min(sole[1].y) - h.ground)
        })
        .collect();
    if heights.is_empty() {
        return;
    }
    let mid = heights.len() / 2;
    let up = *heights.select_nth_unstable_by(mid, f32::total_cmp).1;
    for p in poses {
        p.root.y -= up;
    }
}

/// The steepest a sole is tipped (rad) to keep it above the ground.
const MOST_TIP: f32 = 1.0;

/// Tips foot `s` by the least angle that keeps its heel and toe above the ground. A person's toes
/// bend as the heel rises, and the rig's foot is one rigid piece reaching past the capture's toe
/// joint: turned as the capture's is at push-off, its toe would dig into the floor.
fn keep_sole_above_ground(h: &Humanoid, pose: &mut Pose, s: usize) {
    let leg = h.legs[s].clone();
    if leg.ankle.is_none() {
        return;
    }
    let sole = h.soles(pose)[s];
    let (heel, toe) = (sole[0], sole[1]);
    if heel.y.min(toe.y) >= h.ground {
        return;
    }
    let dir = (toe - heel).normalize_or_zero();
    let side = dir.cross(Vec3::Y).normalize_or_zero();
    if side == Vec3::ZERO {
        return;
    }
    // Toe down: tip it up (about the sole's side axis); heel down: the other way.
    let sign = if toe.y < heel.y { 1.0 } else { -1.0 };
    let lowest_at = |angle: f32| -> (f32, Pose) {
        let mut p = pose.clone();
        set_foot(h, &mut p, &leg, Quat::from_axis_angle(side, sign * angle) * dir);
        // As it will be played: an ankle past its limit is clamped back.
        let p = h.body.clamp(&p).0;
        let sole = h.soles(&p)[s];
        (sole[0].y.min(sole[1].y), p)
    };
    // The first tip, degree by degree, that lifts both clear; where none does (the ankle
    // itself too low: a long foot at push-off), the least bend of the hip or the knee that does.
    let steps = (MOST_TIP / TIP_STEP).ceil() as usize;
    if let Some(p) = (1..=steps).map(|i| lowest_at(i as f32 * TIP_STEP)).find(|(y, _)| *y >= h.ground) {
        *pose = p.1;
    } else if let Some(p) = cheapest_lift(h, pose, s, h.ground) {
        *pose = p;
    }
}

/// The step (rad) a sole is tipped by, looking for the least tip that keeps it clear.
const TIP_STEP: f32 = 0.0175;

/// Per capture frame of `a..=z`, which feet are down: a foot point (ankle or toe) near the
/// capture's ground and slow (read within `a..=z`: a T-pose left out stands elsewhere).
fn contacts(f: &Found, m: &Motion, (a, z): (usize, usize), ground: &Ground, leg: f32) -> Vec<Feet> {
    (a..=z)
        .map(|i| {
            let (i0, i1) = (i.saturating_sub(1).max(a), (i + 1).min(z));
            let dt = (i1 - i0).max(1) as f32 / m.fps;
            let down = [0, 1].map(|s| {
                let points = |g: usize| foot_points(f, s, &m.world[g]);
                let (now, a, b) = (points(i), points(i0), points(i1));
                now.iter().zip(a.iter().zip(&b)).any(|(p, (pa, pb))| {
                    let v = Vec3::new(pb.x - pa.x, 0.0, pb.z - pa.z).length() / dt;
                    p.y - ground.at(*p) < CONTACT.height * leg && v < CONTACT.speed * leg
                })
            });
            Feet::from(down)
        })
        .collect()
}

/// Per foot, stances and swings shorter than `n` frames taken for noise: gaps filled, blips dropped.
fn debounce(contact: &mut [Feet], n: usize) {
    for s in 0..2 {
        for want in [true, false] {
            // Runs of !want shorter than n between two runs of want become want.
            let mut i = 0;
            while i < contact.len() {
                if contact[i][s] == want {
                    i += 1;
                    continue;
                }
                let start = i;
                while i < contact.len() && contact[i][s] != want {
                    i += 1;
                }
                if start > 0 && i < contact.len() && i - start < n {
                    for c in &mut contact[start..i] {
                        *c = c.with(s, want);
                    }
                }
            }
        }
    }
}

fn mapping(h: &Humanoid, b: &Bvh, f: &Found) -> Mapping {
    let name = |j: usize| b.joints[j].name.clone();
    let rig = |j: usize| h.body.names[j].clone();
    let mut pairs = vec![(rig(0), name(f.pelvis))];
    if let (Some(&w), Some(c)) = (h.spine.first(), f.chest.or(f.neck)) {
        pairs.push((rig(w), name(c)));
    }
    if let (Some(n), Some(c)) = (h.neck, f.neck) {
        pairs.push((rig(n), name(c)));
    }
    for s in 0..2 {
        let l = &h.legs[s];
        pairs.push((rig(l.hip), name(f.limb[s][3].unwrap())));
        pairs.push((rig(l.knee), name(f.limb[s][4].unwrap())));
        if let Some(a) = l.ankle {
            pairs.push((rig(a), name(f.limb[s][5].unwrap())));
        }
        if let Some(arm) = &h.arms[s] {
            if let Some(c) = f.limb[s][0] {
                pairs.push((rig(arm.shoulder), name(c)));
            }
            if let (Some(e), Some(c)) = (arm.elbow, f.limb[s][1]) {
                pairs.push((rig(e), name(c)));
            }
        }
    }
    let used: Vec<&String> = pairs.iter().map(|(_, c)| c).collect();
    let left_out = b.joints.iter().map(|j| j.name.clone()).filter(|n| !used.contains(&n)).collect();
    Mapping { pairs, left_out }
}

/// The retargeted clip as played: the bake holds each planted foot where it lands.
pub fn bake(h: &Humanoid, r: &Retargeted) -> Baked {
    super::bake::bake(&h.body, Some(h), &r.clip)
}
