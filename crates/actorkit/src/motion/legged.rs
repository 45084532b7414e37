//! What the gaits of a body with more than two legs (quadrupeds, insects, spiders) need to know of
//! its rig: each leg's upper and lower joint (hip and knee; a quadruped's forelegs shoulder and
//! elbow), its foot — the lowest point the leg moves — and its hinge; a two-bone solver that puts a
//! foot on a target keeping the knee in the leg's plane; and the bake that holds planted feet.

use crate::clip::{Clip, Feet};
use crate::pose::{Body, Pose, Transform};
use crate::rig::anatomy::{JointKind, Side};
use crate::rig::{BodyPlan, Rig};
use crate::{Error, Result};
use glam::{Mat3, Quat, Vec3};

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
        self.legs.iter().map(|l| l.foot - self.body.bind[0]).collect()
    }
}

/// Puts leg `k`'s foot on `target` (world): the leg turns into the plane through the hip and the
/// target nearest its present one and folds its knee the way it folds; joints below the knee
/// keep their angles. Out of reach, the leg straightens toward the target.
pub fn solve(g: &Legged, pose: &mut Pose, k: usize, target: Vec3) {
    let (b, leg) = (&g.body, &g.legs[k]);
    let t = b.fk(pose);
    let (hip, knee) = (t[leg.upper].pos, t[leg.lower].pos);
    let foot = b.place(&t, leg.foot_joint, leg.foot);
    // The thigh in the hip's rest-relative frame, the shank (knee → foot) in the knee's.
    let thigh = t[leg.upper].rot.inverse() * (knee - hip);
    let shank = t[leg.lower].rot.inverse() * (foot - knee);
    let (l1, l2) = (thigh.length(), shank.length());
    if l1 < 1e-9 || l2 < 1e-9 {
        return;
    }
    let hinge_now = t[leg.upper].rot * leg.hinge;
    let reach = target - hip;
    let Some(d) = reach.try_normalize() else { return };
    let hinge = (hinge_now - d * hinge_now.dot(d)).try_normalize().unwrap_or(hinge_now);
    let dist = reach.length().clamp((l1 - l2).abs() + 1e-6, (l1 + l2) * 0.9999);
    let cos_a = ((l1 * l1 + dist * dist - l2 * l2) / (2.0 * l1 * dist)).clamp(-1.0, 1.0);
    let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
    // The knee goes the way folding moves it: along the line to the target crossed with the hinge.
    let pole = d.cross(hinge);
    let new_knee = hip + (d * cos_a + pole * sin_a) * l1;
    let hip_rot = turn_onto(thigh, leg.hinge, new_knee - hip, hinge);
    let end = hip + d * dist;
    let knee_rot = turn_onto(shank, leg.hinge, end - new_knee, hinge);
    set_world_rotation(b, pose, &t, leg.upper, hip_rot);
    let t = b.fk(pose);
    set_world_rotation(b, pose, &t, leg.lower, knee_rot);
}

/// The rotation that carries direction `a` onto `a2` and, about it, `h` onto `h2`.
fn turn_onto(a: Vec3, h: Vec3, a2: Vec3, h2: Vec3) -> Quat {
    let frame = |a: Vec3, h: Vec3| {
        let x = a.normalize_or_zero();
        let y = (h - x * h.dot(x)).try_normalize().unwrap_or_else(|| x.any_orthonormal_vector());
        Mat3::from_cols(x, y, x.cross(y))
    };
    Quat::from_mat3(&(frame(a2, h2) * frame(a, h).transpose())).normalize()
}

/// Sets joint `j`'s angles so that its world rotation (relative to the bind pose) is `world`.
fn set_world_rotation(b: &Body, pose: &mut Pose, t: &[Transform], j: usize, world: Quat) {
    let up = b.parent[j].map(|p| t[p].rot).unwrap_or(Quat::IDENTITY);
    pose.angles[j] = b.angles_of_local(j, (up.inverse() * world).normalize());
}

/// How far (m, per metre of leg) a held foot may drift before the bake puts it back.
const HOLD_TOLERANCE: f32 = 1e-4;

/// Bakes a clip of a many-legged body: one pose per frame, clamped; with `clip.planted`, the root's
/// travel comes from the planted feet (it moves so that their mean stays put) and each planted foot
/// is held where it came down, so edits (amplitude, in-betweens, blends) never make a foot slide.
pub fn bake(g: &Legged, clip: &Clip) -> super::bake::Baked {
    let b = &g.body;
    let last = clip.last_frame() as usize;
    let mut poses: Vec<Pose> = (0..=last).map(|f| clip.sample(b, f as f32)).collect();
    let contact: Vec<Feet> = (0..=last).map(|f| clip.contact(f as f32)).collect();
    let name = clip.name.clone();
    if !clip.planted {
        return super::bake::Baked { name, fps: clip.fps, poses, contact };
    }
    // Root travel: the mean horizontal drift of the feet planted in both frames, undone.
    let rel = super::bake::at_origin(&poses, |q| g.feet(q));
    let mut root = vec![poses[0].root; last + 1];
    for f in 1..=last {
        let both: Vec<usize> = (0..g.legs.len()).filter(|&k| contact[f - 1][k] && contact[f][k]).collect();
        let d = if both.is_empty() {
            poses[f].root - poses[f - 1].root
        } else {
            both.iter().map(|&k| rel[f - 1][k] - rel[f][k]).sum::<Vec3>() / both.len() as f32
        };
        root[f] = root[f - 1] + Vec3::new(d.x, 0.0, d.z);
        root[f].y = poses[f].root.y;
    }
    for (p, r) in poses.iter_mut().zip(&root) {
        p.root = *r;
    }
    // Foot locking: a planted foot stays where it came down.
    let mut anchor: Vec<Option<Vec3>> = vec![None; g.legs.len()];
    let tol = HOLD_TOLERANCE * g.leg_length;
    for (pose, c) in poses.iter_mut().zip(&contact) {
        let feet = g.feet(pose);
        for k in 0..g.legs.len() {
            if !c[k] {
                anchor[k] = None;
                continue;
            }
            let at = *anchor[k].get_or_insert(feet[k]);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_onto_carries_both_directions() {
        let q = turn_onto(Vec3::X, Vec3::Z, Vec3::Y, -Vec3::X);
        assert!((q * Vec3::X).distance(Vec3::Y) < 1e-6);
        assert!((q * Vec3::Z).distance(-Vec3::X) < 1e-6);
    }
}
