//! What the gaits of a body with more than two legs (quadrupeds, insects, spiders) need to know of
//! its rig: each leg's upper and lower joint (hip and knee; a quadruped's forelegs shoulder and
//! elbow), its foot — the lowest point the leg moves — and its hinge; a two-bone solver that puts a
//! foot on a target keeping the knee in the leg's plane; and the bake that holds planted feet.

use crate::clip::{Clip, Feet};
use crate::pose::{Body, Pose, Transform};
use crate::rig::anatomy::{JointKind, Side};
use crate::rig::{BodyPlan, Rig};
use crate::{Error, Result};
use glam::{Quat, Vec3};

#[derive(Debug, Clone)]
pub struct LegChain {
    pub upper: usize,
    pub lower: usize,
    /// The joint that moves the foot (the leg's last).
    pub foot_joint: usize,
    /// The foot in the bind pose: the middle of the leg's lowest points.
    pub foot: Vec3,
    pub side: Side,
    /// Place front to back on its side, from 0.
    pub row: usize,
    /// The knee's hinge in the bind pose (world): positive rotation about it folds the knee.
    pub hinge: Vec3,
}

/// A body with more than two legs as its gaits see it; legs in the rig's order.
#[derive(Debug, Clone)]
pub struct Legged {
    pub body: Body,
    pub plan: BodyPlan,
    pub legs: Vec<LegChain>,
    /// Height of the feet in the bind pose (the ground).
    pub ground: f32,
    /// Mean height of the upper joints above the ground: the scale of every gait.
    pub leg_length: f32,
}

impl Legged {
    /// Reads the legs of a rig with more than two; any other gets a clear error.
    pub fn new(rig: &Rig) -> Result<Legged> {
        let no_gait = |why: String| Error::Input(format!("no gait for this rig: {why}"));
        if matches!(rig.body_plan, BodyPlan::Biped | BodyPlan::None) {
            return Err(no_gait(format!(
                "its body plan is {}: these gaits are for three legs or more",
                rig.body_plan.as_str()
            )));
        }
        if rig.legs.len() > Feet::MAX {
            return Err(no_gait(format!("it has {} legs; the gaits plant at most {}", rig.legs.len(), Feet::MAX)));
        }
        let body = Body::new(rig);
        let joints = &rig.skeleton.joints;
        let mut legs = Vec::new();
        for leg in &rig.legs {
            let find = |kinds: [JointKind; 2]| leg.iter().copied().find(|&j| kinds.contains(&joints[j].kind));
            let name = &joints[leg[0]].name;
            let upper = find([JointKind::Hip, JointKind::Shoulder])
                .ok_or_else(|| no_gait(format!("leg \"{name}\" has no hip")))?;
            let lower = find([JointKind::Knee, JointKind::Elbow])
                .ok_or_else(|| no_gait(format!("leg \"{name}\" has no knee (one rigid piece)")))?;
            let foot_joint = *leg.last().expect("a leg has joints");
            let pts = rig.points_moved_by(foot_joint);
            let low = pts.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
            if !low.is_finite() {
                return Err(no_gait(format!("leg \"{name}\" has no foot geometry")));
            }
            let sole: Vec<Vec3> = pts.iter().copied().filter(|p| p.y <= low + 0.005 * rig.height).collect();
            let foot = crate::geom::mean(&sole);
            // The knee's bend axis (its frame lives in the hip's neutral frame): the knee folds
            // about it alone, so the leg's plane is normal to it.
            let hinge = (body.rest_world[upper] * body.frames[lower].bend).normalize();
            legs.push(LegChain { upper, lower, foot_joint, foot, side: body.sides[upper], row: 0, hinge });
        }
        // Rows front to back on each side.
        for k in 0..legs.len() {
            let z = body.bind[legs[k].upper].z;
            legs[k].row = legs.iter().filter(|o| o.side == legs[k].side && body.bind[o.upper].z > z).count();
        }
        let ground = legs.iter().map(|l| l.foot.y).fold(f32::INFINITY, f32::min);
        let leg_length = legs.iter().map(|l| body.bind[l.upper].y - ground).sum::<f32>() / legs.len() as f32;
        if !(leg_length > 0.0) {
            return Err(no_gait("its legs do not reach below their hips".into()));
        }
        Ok(Legged { body, plan: rig.body_plan, legs, ground, leg_length })
    }

    /// Every foot's position (world) in a pose.
    pub fn feet(&self, pose: &Pose) -> Vec<Vec3> {
        let t = self.body.fk(pose);
        self.legs.iter().map(|l| self.body.place(&t, l.foot_joint, l.foot)).collect()
    }

    /// Bind-pose feet relative to the root's bind position: where each stands.
    pub fn stance(&self) -> Vec<Vec3> {
        (0..self.legs.len()).map(|k| self.stance_of(k)).collect()
    }

    /// Where leg `k`'s foot stands relative to the root's bind position.
    pub fn stance_of(&self, k: usize) -> Vec3 {
        self.legs[k].foot - self.body.bind[0]
    }
}

/// Puts leg `k`'s foot on `target` (world): first the knee turns about its own axis until the
/// foot is as far from the hip as the target (the nearer of the two ways), then the whole leg
/// swings about the hip by the shortest arc onto the target, so the leg's plane moves no more
/// than it must. Joints below the knee keep their angles. Out of reach, the leg folds or
/// straightens as far as it goes and points at the target.
pub fn solve(g: &Legged, pose: &mut Pose, k: usize, target: Vec3) {
    let (b, leg) = (&g.body, &g.legs[k]);
    let t = b.fk(pose);
    let (hip, knee) = (t[leg.upper].pos, t[leg.lower].pos);
    let foot = b.place(&t, leg.foot_joint, leg.foot);
    let axis = (t[leg.upper].rot * leg.hinge).normalize();
    let (thigh, shank) = (knee - hip, foot - knee);
    // |thigh + R(axis, Δ)·shank| = |target − hip|: a·cos Δ + b·sin Δ = c.
    let along = axis * shank.dot(axis);
    let (across, turned) = (shank - along, axis.cross(shank - along));
    let want = (target - hip).length();
    let c = 0.5 * (want * want - thigh.length_squared() - shank.length_squared()) - thigh.dot(along);
    let (a, s) = (thigh.dot(across), thigh.dot(turned));
    let r = (a * a + s * s).sqrt();
    let delta = if r > 1e-12 {
        let phi = crate::geom::atan2(s, a);
        let spread = crate::geom::acos((c / r).clamp(-1.0, 1.0));
        let wrap = |x: f32| (x + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
        // Of the two ways, the one the knee's limits allow (a straight knee folds forward, not
        // through itself), then the nearer.
        let [lo, hi] = b.limits[leg.lower].range(crate::rig::anatomy::Axis::Bend);
        let now = pose.angles[leg.lower].bend;
        let cost = |d: f32| {
            let v = now + d;
            ((lo - v).max(v - hi).max(0.0), d.abs())
        };
        let (d1, d2) = (wrap(phi + spread), wrap(phi - spread));
        if cost(d1).partial_cmp(&cost(d2)) != Some(std::cmp::Ordering::Greater) {
            d1
        } else {
            d2
        }
    } else {
        0.0
    };
    let bend = Quat::from_axis_angle(axis, delta);
    set_world_rotation(b, pose, &t, leg.lower, bend * t[leg.lower].rot);
    let reached = hip + thigh + bend * shank;
    let swing = Quat::from_rotation_arc(
        (reached - hip).normalize_or(Vec3::NEG_Y),
        (target - hip).normalize_or((reached - hip).normalize_or(Vec3::NEG_Y)),
    );
    // The knee's local rotation is kept; the hip turns the leg as a whole.
    set_world_rotation(b, pose, &t, leg.upper, swing * t[leg.upper].rot);
}

/// Sets joint `j`'s angles so that its world rotation (relative to the bind pose) is `world`.
fn set_world_rotation(b: &Body, pose: &mut Pose, t: &[Transform], j: usize, world: Quat) {
    let up = b.parent[j].map(|p| t[p].rot).unwrap_or(Quat::IDENTITY);
    pose.angles[j] = b.angles_of_local(j, (up.inverse() * world).normalize());
}

/// A step of the keys' root longer than this (legs, in one frame) is a splice, not travel.
const SPLICE: f32 = 0.25;

/// How far (m, per metre of leg) a held foot may drift before the bake puts it back.
const HOLD_TOLERANCE: f32 = 1e-4;

/// Bakes a clip of a many-legged body: one pose per frame, clamped; with `clip.planted`, the root's
/// travel comes from the planted feet (it moves so that their mean stays put) and each planted foot
/// is held where it came down, so edits (amplitude, in-betweens, blends) never make a foot slide.
pub fn bake(g: &Legged, clip: &Clip) -> super::bake::Baked {
    let b = &g.body;
    let last = clip.last_frame() as usize;
    let mut poses: Vec<Pose> = (0..=last).map(|f| clip.sample(b, f as f32)).collect();
    let contact: Vec<Feet> = (0..=last).map(|f| clip.contact_at(f as u32)).collect();
    let name = clip.name.clone();
    if !clip.planted {
        return super::bake::Baked { name, fps: clip.fps, poses, contact };
    }
    // Root travel: the mean horizontal drift of the feet planted in both frames, undone.
    let rel = super::root_travel::at_origin(&poses, |q| g.feet(q));
    let mut root = vec![poses[0].root; last + 1];
    for f in 1..=last {
        let both: Vec<usize> = (0..g.legs.len()).filter(|&k| contact[f - 1][k] && contact[f][k]).collect();
        // No foot down (a gallop's flight): the keys' travel — unless the keys jump (two clips
        // spliced by a transition), where the body coasts on.
        let keys = poses[f].root - poses[f - 1].root;
        let d = match (both.is_empty(), f) {
            (false, _) => both.iter().map(|&k| rel[f - 1][k] - rel[f][k]).sum::<Vec3>() / both.len() as f32,
            (true, 1) => keys,
            (true, _) => {
                let coast = root[f - 1] - root[f - 2];
                if keys.length() > 3.0 * coast.length() + SPLICE * g.leg_length {
                    coast
                } else {
                    keys
                }
            }
        };
        root[f] = root[f - 1] + Vec3::new(d.x, 0.0, d.z);
        root[f].y = poses[f].root.y;
    }
    for (p, r) in poses.iter_mut().zip(&root) {
        p.root = *r;
    }
    // Foot locking: a planted foot stays on the ground where it came down; a swinging one is
    // kept clear of it (an edit that shrinks the steps would drag it).
    let mut anchor: Vec<Option<Vec3>> = vec![None; g.legs.len()];
    let tol = HOLD_TOLERANCE * g.leg_length;
    let clear = g.ground + super::locomotion::swing_clearance(g.leg_length);
    for (pose, c) in poses.iter_mut().zip(&contact) {
        let feet = g.feet(pose);
        for k in 0..g.legs.len() {
            if !c[k] {
                anchor[k] = None;
                if feet[k].y < clear {
                    solve(g, pose, k, Vec3::new(feet[k].x, clear, feet[k].z));
                    *pose = b.clamp(pose).0;
                }
                continue;
            }
            let at = *anchor[k].get_or_insert(Vec3::new(feet[k].x, g.ground, feet[k].z));
            if feet[k].distance(at) > tol {
                for _ in 0..3 {
                    solve(g, pose, k, at);
                    *pose = b.clamp(pose).0;
                    if g.feet(pose)[k].distance(at) <= tol {
                        break;
                    }
                }
            }
        }
    }
    super::bake::Baked { name, fps: clip.fps, poses, contact }
}
