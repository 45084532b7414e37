//! Captured motion onto a rig: a BVH's joints matched with the rig's by what their names say
//! (CMU/ASF, Mixamo, iClone `CC_Base_*`, Biovision, 3ds Max Biped), then every frame posed by
//! directions, not by the capture's local rotations — so rest poses need no reconciling (a
//! T-pose capture onto an A-pose rig): the pelvis turns as the capture's does, each leg reaches
//! where the capture's ankle is (scaled by leg length, the knee pointing where its knee points),
//! the feet, spine, neck and arms point as the capture's do. Contacts come from the capture's own
//! foot heights and speeds; the bake then holds planted feet where they land, so the capture's
//! skating is gone.

use super::bake::Baked;
use super::capture_contacts;
use super::capture_ground;
use super::capture_names::Segment;
use super::capture_shape::labels_of_motion;
use super::humanoid::{set_foot, solve_leg_turned, solve_leg_turned_from, Humanoid};
use super::measure::{measure, Report};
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
    let feet = [0, 1].map(|s| [found.limb[s][5], found.limb[s][6]].into_iter().flatten().collect());
    let ground = capture_contacts::ground(&feet, &m, frame.leg);
    let contact = capture_contacts::contacts(&feet, &m, (a, z), &ground, frame.leg);
    let mut clip = Clip::new("capture", m.fps);
    clip.interp = Interp::Linear;
    clip.planted = true;
    let start = frame.align * reference[found.pelvis];
    let root_at_start = frame.align * m.world[a][found.pelvis];
    let hips_at_rest = hips_middle(h, &h.body.rest_pose());
    let (stance, free_roll) = (stance_weights(&contact, m.fps), FREE_ROLL_SPEED / m.fps);
    let mut roll = [0.0; 2];
    let mut poses: Vec<Pose> = Vec::with_capacity(z + 1 - a);
    for f in a..=z {
        let w: Vec<Vec3> = m.world[f].iter().map(|p| frame.align * *p).collect();
        let rot: Vec<Quat> = m.rot[f].iter().map(|q| frame.align * *q).collect();
        let travel = frame.scale * (w[found.pelvis] - root_at_start);
        // Height above the capture's ground, which may slope: the rig's is level.
        let rise = ground.at(m.world[f][found.pelvis]) - ground.at(reference[found.pelvis]);
        let up = frame.scale * (w[found.pelvis].y - start.y - rise);
        let moved = if o.in_place { Vec3::new(0.0, up, 0.0) } else { Vec3::new(travel.x, up, travel.z) };
        let c = Captured { w: &w, rot: &rot, stance: stance[f - a], roll, free_roll };
        let (pose, rolled) = pose_of(h, &found, &frame, &c, hips_at_rest + moved);
        poses.push(pose);
        roll = rolled;
    }
    capture_ground::put_on_ground(h, &mut poses, &contact, m.fps);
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
    // the frames used; its cadence at a person's size: steps do not change with size, but the
    // 2 cm stance rule does not grow with a giant's legs, whose scaled capture's feet hover
    // higher (RobotExpressive's, 4.46 m tall, found no step in CMU 07_12).
    let legs = [0, 1].map(|s| (found.limb[s][3].unwrap(), found.limb[s][4].unwrap(), found.limb[s][5]));
    let capture = super::check::legs_trace(&m, legs).frames(a, z);
    let person = super::locomotion::REFERENCE_LEG / super::measure::leg_of(&capture).max(1e-6);
    let mut source = measure(&capture.clone().scaled(frame.scale));
    source.cadence_spm = measure(&capture.scaled(person)).cadence_spm;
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
    /// How much higher the left hip is than the right: the capture's (its units), the rig's at rest.
    hips_rise: f32,
    rig_hips_rise: f32,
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
        let hips_rise = lateral.y;
        let rig_hips_rise = h.body.bind[h.legs[0].hip].y - h.body.bind[h.legs[1].hip].y;
        Reference { align, rot, rig_rest, scale: rig_leg / leg.max(1e-6), leg, foot, hips_rise, rig_hips_rise }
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

/// One frame of the capture, turned to face +Z: its joints' world positions and rotations, how
/// far each foot is in its stance (1 down, 0 mid-swing), and the hips' rolls of the last frame.
struct Captured<'a> {
    w: &'a [Vec3],
    rot: &'a [Quat],
    stance: [f32; 2],
    roll: [f32; 2],
    /// How far (rad) a hip's roll turns from the last frame's at no cost.
    free_roll: f32,
}

/// Per frame and foot, 1 where the capture's foot is down, falling to 0 over [`STANCE_EASE_S`]
/// either side of its stances.
fn stance_weights(contact: &[Feet], fps: f32) -> Vec<[f32; 2]> {
    let ease = (STANCE_EASE_S * fps).max(1.0);
    let mut weights = vec![[0.0f32; 2]; contact.len()];
    for s in 0..2 {
        let down: Vec<usize> = (0..contact.len()).filter(|&j| contact[j].has(s)).collect();
        for (k, w) in weights.iter_mut().enumerate() {
            let i = down.partition_point(|&j| j < k);
            let near = [i.checked_sub(1), Some(i)].into_iter().flatten().filter_map(|i| down.get(i));
            let d = near.map(|&j| j.abs_diff(k)).min();
            w[s] = d.map_or(0.0, |d| (1.0 - d as f32 / ease).max(0.0));
        }
    }
    weights
}

/// How long (s) a leg takes to go over from following the capture's ankle (stance) to its
/// thigh and shank (swing).
const STANCE_EASE_S: f32 = 0.25;

/// The rig's pose for one frame of the capture, and its hips' rolls. Where a thigh goes
/// further than the rig's hip allows (GB 10000-88 allows 15° of extension and of adduction,
/// less than many people walk with), the pelvis turns by what is missing, as people's pelvis
/// and lower back do — tipped forward for a trailing thigh, dropped on one side for a stance
/// leg under the body: the thighs keep their lines and the feet their places, the chest its
/// turn.
///
/// The capture's pelvis moves the rig's hips (their middle goes to `hips_at`), not its root:
/// a rig's root may be its chest (RobotExpressive's, 0.8 m above its hips), which the trunk's
/// lean would swing the hips about.
fn pose_of(h: &Humanoid, f: &Found, r: &Reference, c: &Captured, hips_at: Vec3) -> (Pose, [f32; 2]) {
    let w = c.w;
    let (l, rr) = (w[f.limb[0][3].unwrap()], w[f.limb[1][3].unwrap()]);
    let left = Vec3::new(l.x - rr.x, 0.0, l.z - rr.z).normalize_or(Vec3::X);
    let forward = left.cross(Vec3::Y);
    let level = level_hips(h, f, r, c.rot, l.y - rr.y, forward);
    let mut plain = pose_turned(h, f, r, c, level);
    plain.0.root += hips_at - hips_middle(h, &plain.0);
    let (tilt, lean) = hips_beyond(h, &plain.0);
    if tilt <= 0.0 && lean <= 0.0 {
        return plain;
    }
    let tip = Quat::from_axis_angle(left, tilt.min(MOST_PELVIS_TURN));
    let leans: &[f32] = if lean > 0.0 { &[1.0, -1.0] } else { &[0.0] };
    // The pelvis turns about the hip over the lower foot: that foot stays where the capture's
    // is (a pelvis dropped about the root would lower it by the hip's width — 6 cm on
    // RobotExpressive's wide hips), the other side's hip goes down or up.
    let stance = usize::from(w[f.limb[1][5].unwrap()].y < w[f.limb[0][5].unwrap()].y);
    let pivot = |p: &Pose| h.body.world(p, h.legs[stance].hip).pos;
    let at = pivot(&plain.0);
    let mut best = (hips_excess(h, &plain.0), plain);
    for &side in leans {
        let turn = Quat::from_axis_angle(forward, side * lean.min(MOST_PELVIS_TURN)) * tip * level;
        let mut turned = pose_turned(h, f, r, c, turn);
        turned.0.root += at - pivot(&turned.0);
        let e = hips_excess(h, &turned.0);
        if e < best.0 {
            best = (e, turned);
        }
    }
    best.1
}

/// The turn of the capture's pelvis about `forward` that raises the rig's left hip over its
/// right by what the capture's has risen since its reference frame (`rise`, left over right),
/// scaled: a pelvis dropping 5° drops a hip 3 cm on a person, but 6 on RobotExpressive, whose
/// hips are 1.3 m apart (4 at the capture's scale) — and the foot under it with it, into the
/// floor.
fn level_hips(h: &Humanoid, f: &Found, r: &Reference, rot: &[Quat], rise: f32, forward: Vec3) -> Quat {
    let trunk = trunk_turned(h, f, r, rot, Quat::IDENTITY);
    let [a, b] = [0, 1].map(|s| h.body.world(&trunk, h.legs[s].hip).pos);
    let width = a.distance(b).max(1e-6);
    let slope = |y: f32| crate::geom::asin((y / width).clamp(-1.0, 1.0));
    let want = r.rig_hips_rise + r.scale * (rise - r.hips_rise);
    Quat::from_axis_angle(forward, slope(want) - slope(a.y - b.y))
}

/// The middle of the rig's hips.
fn hips_middle(h: &Humanoid, pose: &Pose) -> Vec3 {
    0.5 * (h.body.world(pose, h.legs[0].hip).pos + h.body.world(pose, h.legs[1].hip).pos)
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
fn pose_turned(h: &Humanoid, f: &Found, r: &Reference, c: &Captured, turn: Quat) -> (Pose, [f32; 2]) {
    let (w, mut pose, mut rolls) = (c.w, trunk_turned(h, f, r, c.rot, turn), [0.0; 2]);
    for s in 0..2 {
        rolls[s] = leg(h, f, r, c, &mut pose, s);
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
    (pose, rolls)
}

/// The rig's rest pose with its trunk turned as the capture's, its pelvis turned by `turn`
/// (world).
fn trunk_turned(h: &Humanoid, f: &Found, r: &Reference, rot: &[Quat], turn: Quat) -> Pose {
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

/// Leg `s`: the knee and ankle where the capture's are from the hip — in stance scaled, so
/// that the foot stays where the capture's does; in swing along the capture's thigh and shank
/// at the rig's lengths, so that hip and knee turn as the capture's (a rig whose thigh is
/// shorter than the capture's for its leg would else swing it further); blended by
/// `c.stance` — the knee turned toward the capture's knee, the sole turned from its rest as
/// the capture's foot has turned from its own. Returns the hip's roll about the leg's line.
fn leg(h: &Humanoid, f: &Found, r: &Reference, c: &Captured, pose: &mut Pose, s: usize) -> f32 {
    let (leg, w) = (h.legs[s].clone(), c.w);
    let [hip, knee, ankle] = [3, 4, 5].map(|k| w[f.limb[s][k].unwrap()]);
    let rig_hip = h.body.world(pose, leg.hip).pos;
    let knee_along = rig_hip + leg.thigh * (knee - hip).normalize_or(Vec3::NEG_Y);
    let ankle_along = knee_along + leg.shank * (ankle - knee).normalize_or(Vec3::NEG_Y);
    let knee_at = knee_along.lerp(rig_hip + r.scale * (knee - hip), c.stance[s]);
    let target = ankle_along.lerp(rig_hip + r.scale * (ankle - hip), c.stance[s]);
    let rest_sole = Vec3::new(leg.toe.x - leg.heel.x, 0.0, leg.toe.z - leg.heel.z).normalize_or(Vec3::Z);
    let turned = Quat::from_rotation_arc(r.foot[s], foot_dir(f, w, s)) * rest_sole;
    let heading = |v: Vec3| Vec3::new(v.x, 0.0, v.z).normalize_or_zero();
    // The hip's roll that puts the knee nearest the capture's and the foot pointing as its foot
    // does (coarse, then fine; turning it from the last frame's faster than a hip turns costs):
    // a straight knee is as near whatever the roll, and the foot then tells which way the leg
    // faces. Only the leg moves: the chain above it is read once.
    let parent = h.body.parent[leg.hip].expect("a hip has a parent");
    let above = (parent, h.body.world(pose, parent));
    let miss = |roll: f32, p: &mut Pose| {
        solve_leg_turned_from(h, p, &leg, target, roll, above);
        set_foot(h, p, &leg, turned);
        let foot = h.body.world_from(p, leg.sole_joint, above);
        let place = |q: Vec3| foot.pos + foot.rot * (q - h.body.bind[leg.sole_joint]);
        let facing = heading(place(leg.toe) - place(leg.heel)).distance(heading(turned));
        let knee_miss = h.body.world_from(p, leg.knee, above).pos.distance(knee_at);
        knee_miss
            + FOOT_HEADING_WEIGHT * leg.shank * facing
            + ROLL_WEIGHT * leg.shank * ((roll - c.roll[s]).abs() - c.free_roll).max(0.0)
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
    best.1
}

/// How much a foot pointing off the capture's counts against the knee's miss, per shank length
/// and unit of heading difference (about a radian): a tenth.
const FOOT_HEADING_WEIGHT: f32 = 0.1;

/// And how much turning the hip's roll from the last frame's by more than [`FREE_ROLL_SPEED`]
/// allows counts (per shank length and radian): a hip at its limit may put the knee nearly as
/// near the capture's at rolls 100° apart (the knight's, frame by frame: its foot then jumps
/// 13 cm sideways under it), and a straight leg on a peg of a foot whatever its roll.
const ROLL_WEIGHT: f32 = 0.2;
/// How fast (rad/s) a hip's roll turns freely: about 10° a frame at 60 frames/s; a walker's
/// turns by some 20° over a step.
const FREE_ROLL_SPEED: f32 = 10.0;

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
