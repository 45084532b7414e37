//! Rig step 6, the skeleton: joints in parent-before-child order with their bones, anatomical
//! frames, rest angles and limits; the parts' roles; and the warnings (rest poses outside the
//! limits, non-manifold parts, disagreements with the file's own hierarchy).

use super::anatomy::{Angles, Frame, JointKind, Profile, Side};
use super::parts::Geo;
use super::tree::Tree;
use super::tuning::TUNING;
use super::{FoundBy, Joint, PartInfo, Rig, Role, Skeleton};
use crate::geom::principal_axis;
use crate::model::Model;
use glam::{Quat, Vec3};

/// Everything step 6 reads: the model, its geometry and the named tree.
pub(super) struct Built {
    pub model: Model,
    pub geo: Vec<Geo>,
    pub scenery: Vec<bool>,
    pub tree: Tree,
    pub height: f32,
}

/// The finished [`Rig`]: bones, joints, parts, warnings.
pub(super) fn finish(b: Built, profile: Profile, facing: String) -> Rig {
    let mut warnings = b.tree.warnings.clone();
    let bones = bones(&b);
    let joints = joints(&b, &bones, &profile, &mut warnings);
    let parts = part_infos(&b);
    if parts.iter().filter(|p| p.role == Role::Body).count() == 1 {
        warnings.insert(0, "the model is a single part: the method needs a model made of separate chunks, so the skeleton is the root alone".into());
    }
    for (i, g) in b.geo.iter().enumerate() {
        if g.non_manifold > 0 {
            warnings.push(format!(
                "part \"{}\" has {} non-manifold edges (used by three or more faces)",
                b.model.parts[i].name, g.non_manifold
            ));
        }
    }
    warnings.extend(compare_with_file(&b.model, &joints, &parts));
    Rig {
        model: b.model,
        skeleton: Skeleton { joints },
        parts,
        height: b.height,
        facing,
        humanoid: b.tree.naming.humanoid,
        body_plan: b.tree.naming.plan,
        unit: super::units::guess(b.height, b.tree.naming.plan, b.tree.naming.humanoid),
        legs: b.tree.naming.legs.clone(),
        warnings,
        profile: profile.name,
    }
}

/// Per joint (tree order): position, parent joint, a leaf's end point and the bone's bind direction.
struct Bones {
    positions: Vec<Vec3>,
    parents: Vec<Option<usize>>,
    ends: Vec<Option<Vec3>>,
    dirs: Vec<Vec3>,
}

impl Bones {
    fn kids(&self, j: usize) -> Vec<usize> {
        (0..self.parents.len()).filter(|&k| self.parents[k] == Some(j)).collect()
    }
}

fn bones(b: &Built) -> Bones {
    let order = &b.tree.order;
    let joint_of_part = |p: usize| order.iter().position(|&x| x == p);
    let positions: Vec<Vec3> =
        order.iter().map(|&p| b.tree.link_at[p].map(|x| x.0).unwrap_or(b.geo[p].centre)).collect();
    let parents: Vec<Option<usize>> = order.iter().map(|&p| b.tree.parent[p].and_then(joint_of_part)).collect();
    let mut out = Bones { positions, parents, ends: Vec::with_capacity(order.len()), dirs: Vec::new() };
    for (j, &p) in order.iter().enumerate() {
        let ch = out.kids(j);
        let pos = out.positions[j];
        let (geo, points) = (&b.geo[p], &b.model.parts[p].positions);
        // A leaf's bone runs from its joint through its part's centre to the far end of the part
        // along that line (the top of the head, the tip of a hand).
        let end = if ch.is_empty() && j != 0 {
            let d = (geo.centre - pos).try_normalize().unwrap_or(Vec3::Y);
            let reach = points.iter().map(|v| (*v - pos).dot(d)).fold(0.0f32, f32::max);
            Some(pos + d * reach)
        } else {
            None
        };
        let distal = if !ch.is_empty() {
            crate::geom::mean(&ch.iter().map(|&k| out.positions[k]).collect::<Vec<_>>())
        } else {
            end.unwrap_or(geo.centre)
        };
        let mut dir = (distal - pos).try_normalize().unwrap_or(Vec3::Y);
        if b.tree.naming.kinds[j] == JointKind::Ankle {
            // A foot's bone is the line of its sole (its lowest quarter), not ankle to toe tip, so
            // a foot flat on the ground is neutral (90°).
            let sole: Vec<Vec3> =
                points.iter().copied().filter(|v| v.y <= geo.bounds.min.y + 0.25 * geo.bounds.size().y).collect();
            let a = sole_line(if sole.len() >= 2 { &sole } else { points });
            dir = if a.dot(dir) < 0.0 { -a } else { a };
        }
        out.ends.push(end);
        out.dirs.push(dir);
    }
    out
}

/// A sole whose footprint is this close to square has no line of its own.
const SQUARE_SOLE: f32 = 1.25;

/// The line of a sole: its principal axis, or — a square footprint (a cube pet's), whose axis
/// rounding picks, often a diagonal — the way the rig faces (+Z), kept at the axis's slope.
fn sole_line(sole: &[Vec3]) -> Vec3 {
    let a = principal_axis(sole);
    let b = crate::geom::Aabb::of(sole.iter().copied());
    let (w, l) = (b.size().x, b.size().z);
    if w.min(l) > 0.0 && w.max(l) < SQUARE_SOLE * w.min(l) {
        let flat = Vec3::new(a.x, 0.0, a.z).length();
        return Vec3::new(0.0, a.y, flat.copysign(a.z)).normalize_or(Vec3::Z);
    }
    a
}

/// The joints: anatomical frame and rest angles per kind, a ball joint above a hinge rolled into
/// the hinge's plane, limits from the profile; warns of rest angles outside the limits.
fn joints(b: &Built, bones: &Bones, profile: &Profile, warnings: &mut Vec<String>) -> Vec<Joint> {
    let naming = &b.tree.naming;
    let order = &b.tree.order;
    let mut joints: Vec<Joint> = Vec::with_capacity(order.len());
    let mut world: Vec<Quat> = Vec::with_capacity(order.len());
    let hinges = leg_hinges(b, bones);
    for (j, &p) in order.iter().enumerate() {
        let kind = naming.kinds[j];
        let side = naming.sides[j];
        let limits = profile.limits(kind);
        let up = bones.parents[j].map(|q| world[q]).unwrap_or(Quat::IDENTITY);
        let local = up.inverse() * bones.dirs[j];
        let (frame, mut rest) = if j == 0 {
            (Frame::neutral(JointKind::Root, Side::Center, Vec3::Y), Angles::default())
        } else if let Some(hinge) = hinges[j].filter(|_| kind != JointKind::Generic) {
            (standing_frame(kind, side, local, up.inverse() * hinge), Angles::default())
        } else if matches!(kind, JointKind::Generic | JointKind::Root) {
            (Frame::neutral(kind, side, local), Angles::default())
        } else if !naming.humanoid && matches!(kind, JointKind::Neck | JointKind::Waist) {
            // An animal's neck or spine (a bird's S-curve, a beak on the head) is neutral as
            // modelled: the animal profiles measure from the model's own pose.
            (Frame::neutral(kind, side, local).as_modelled(kind, side, local), Angles::default())
        } else {
            let f = Frame::neutral(kind, side, local);
            let r = f.angles_to(f.bone(kind, side), local);
            (f, r)
        };
        if matches!(kind, JointKind::Shoulder | JointKind::Hip) && hinges[j].is_none() {
            if let Some(r) = roll_for_hinge(b, bones, j, up * frame.rotation(rest), frame.roll) {
                rest.roll = r;
            }
        }
        let w = up * frame.rotation(rest);
        world.push(w);
        let name = naming.names[j].clone();
        if j != 0 {
            warnings.extend(rest_outside_limits(&name, rest, &limits));
        }
        joints.push(Joint {
            name,
            kind,
            side,
            parent: bones.parents[j],
            part: p,
            position: bones.positions[j],
            found_by: if j == 0 { FoundBy::Centre } else { b.tree.link_at[p].map(|x| x.1).unwrap_or(FoundBy::Contact) },
            end: bones.ends[j],
            frame,
            limits,
            rest,
            rest_world: w,
        });
    }
    joints
}

/// The hinge of every joint on the leg of a body with more than two legs (world; None elsewhere):
/// the normal of the plane its upper and lower bones span, the way that folds the lower bone
/// further; a straight leg, and any quadruped's, folds with its knee up and forward (a
/// quadruped's foreleg: back).
/// Their limits are measured from the standing pose as modelled (see [`standing_frame`]).
fn leg_hinges(b: &Built, bones: &Bones) -> Vec<Option<Vec3>> {
    let naming = &b.tree.naming;
    let mut out = vec![None; bones.dirs.len()];
    if matches!(naming.plan, super::BodyPlan::Biped | super::BodyPlan::None) {
        return out;
    }
    for leg in &naming.legs {
        let find = |kinds: [JointKind; 2]| leg.iter().copied().find(|&j| kinds.contains(&naming.kinds[j]));
        let Some(u) = find([JointKind::Hip, JointKind::Shoulder]) else { continue };
        let a = bones.dirs[u];
        let lower = find([JointKind::Knee, JointKind::Elbow]).map(|w| bones.dirs[w]).unwrap_or(a);
        // A quadruped's legs fold fore and aft whatever small bend the model shows; an insect's or
        // a spider's in the plane their bend makes.
        let bent = a.cross(lower);
        let sprawled = naming.plan != super::BodyPlan::Quadruped;
        let hinge = if sprawled && bent.length() > crate::geom::sin(TUNING.leg_bent_deg.to_radians()) {
            bent.normalize()
        } else {
            let back = if naming.kinds[u] == JointKind::Shoulder { -1.0 } else { 1.0 };
            let want = Vec3::Y + Vec3::Z * back;
            let pole = (want - a * want.dot(a)).try_normalize().unwrap_or(Vec3::Z);
            pole.cross(a).normalize()
        };
        for &j in leg {
            out[j] = Some(hinge);
        }
    }
    out
}

/// The frame of a leg joint of a many-legged body, neutral in the standing pose as modelled: bend
/// about the leg's `hinge` (the way that folds the knee), askew out of the leg's plane, roll
/// about the bone (`bone`, in the parent's neutral frame).
fn standing_frame(kind: JointKind, side: Side, bone: Vec3, hinge: Vec3) -> Frame {
    let d = bone.try_normalize().unwrap_or(Vec3::NEG_Y);
    let bend = (hinge - d * hinge.dot(d)).try_normalize().unwrap_or_else(|| d.any_orthonormal_vector());
    // `Frame::bone` mirrors a limb's roll axis by its side; undo that so the bone is `d`.
    let roll = d * side.sign();
    Frame { bend, askew: roll.cross(bend), roll, bend_first: matches!(kind, JointKind::Knee | JointKind::Elbow) }
}

/// A hinge (elbow, knee) bends in one plane only, so the bone above it must be rolled to put a
/// bent hinge in that plane: the roll is the bind pose's, not the hinge's. Generic pieces between
/// them (a sleeve, a collar) are looked through. `world` is joint `j`'s world rotation before it.
fn roll_for_hinge(b: &Built, bones: &Bones, j: usize, world: Quat, roll_axis: Vec3) -> Option<f32> {
    let kinds = &b.tree.naming.kinds;
    let sides = &b.tree.naming.sides;
    let mut k = j;
    while let [c] = bones.kids(k)[..] {
        k = c;
        if kinds[k] != JointKind::Generic {
            break;
        }
    }
    if !matches!(kinds[k], JointKind::Elbow | JointKind::Knee) {
        return None;
    }
    let v = world.inverse() * bones.dirs[k];
    let hinge = Frame::neutral(kinds[k], sides[k], v);
    let n = hinge.bone(kinds[k], sides[k]);
    hinge_roll(roll_axis, hinge.bend.cross(n), v)
}

/// A warning per axis whose rest angle lies outside its limits (a locked axis: away from zero).
fn rest_outside_limits(name: &str, rest: Angles, limits: &super::anatomy::Limits) -> Vec<String> {
    let tol = TUNING.rest_warning_deg;
    [
        ("bend", limits.bend, rest.bend.to_degrees() + limits.bend_zero, limits.bend_zero),
        ("askew", limits.askew, rest.askew.to_degrees(), 0.0),
        ("roll", limits.roll, rest.roll.to_degrees(), 0.0),
    ]
    .into_iter()
    .filter(|&(_, range, value, zero)| match range {
        Some([lo, hi]) => value < lo - tol || value > hi + tol,
        None => (value - zero).abs() > tol,
    })
    .map(|(axis, range, value, zero)| {
        let allowed = match range {
            Some([lo, hi]) => format!("{lo:.0}…{hi:.0}°"),
            None => format!("locked at {zero:.0}°"),
        };
        format!(
            "joint \"{name}\": the model's rest pose has {axis} {value:.1}°, outside its limits ({allowed}): poses and motions hold it within them; a limit table that allows the model's own pose (--limits, or Limits in the studio) keeps it"
        )
    })
    .collect()
}

/// Each part's role and the joint that moves it.
fn part_infos(b: &Built) -> Vec<PartInfo> {
    let order = &b.tree.order;
    let joint_of_part = |p: usize| order.iter().position(|&x| x == p);
    (0..b.model.parts.len())
        .map(|i| {
            let role = if b.scenery[i] {
                Role::Scenery
            } else if b.tree.host[i].is_some() {
                Role::Accessory
            } else {
                Role::Body
            };
            let joint = match role {
                Role::Scenery => None,
                Role::Accessory => b.tree.host[i].and_then(joint_of_part),
                Role::Body => joint_of_part(i),
            };
            PartInfo {
                name: b.model.parts[i].name.clone(),
                object: b.model.parts[i].object.clone(),
                triangles: b.model.parts[i].triangles.len(),
                open_loops: b.geo[i].loops.len(),
                role,
                joint,
                centre: b.geo[i].centre,
            }
        })
        .collect()
}

/// Compares with the file's own hierarchy, object by object: a split object's pieces (and the
/// objects one bone moves) hang from one another, so the comparison starts at the first joint
/// above that the file moves by another node. Two parts agree when they are the same object or
/// the file moves them by the same node.
fn compare_with_file(model: &Model, joints: &[Joint], parts: &[PartInfo]) -> Vec<String> {
    let n = model.parts.len();
    let same_node = |a: usize, b: usize| {
        let (pa, pb) = (&model.parts[a], &model.parts[b]);
        pa.object == pb.object || matches!((&pa.anchor_hint, &pb.anchor_hint), (Some(x), Some(y)) if x.0 == y.0)
    };
    let mut warnings = Vec::new();
    let mut compared = std::collections::HashSet::new();
    for jt in joints.iter().skip(1) {
        let part = &model.parts[jt.part];
        let Some(h) = part.parent_hint.as_deref() else { continue };
        let Some(hp) = (0..n).find(|&i| model.parts[i].object == h || model.parts[i].name == h) else { continue };
        if !compared.insert(part.object.clone()) {
            continue;
        }
        let mut up = jt.parent;
        while let Some(q) = up {
            if !same_node(joints[q].part, jt.part) {
                break;
            }
            up = joints[q].parent;
        }
        let Some(q) = up else { continue };
        let ours = joints[q].part;
        let host = parts[hp].joint.map(|k| joints[k].part);
        if !same_node(ours, hp) && host.is_none_or(|hj| !same_node(ours, hj)) {
            warnings.push(format!(
                "the file puts \"{}\" under \"{}\"; the geometry puts it under \"{}\"",
                part.object, h, model.parts[ours].object
            ));
        }
    }
    warnings
}

/// The roll about `axis` that brings a bent child bone `v` into its hinge's plane of flexion
/// (towards `flex`, the way positive bend moves it). None when the child is almost straight,
/// where the plane is not defined by the pose.
pub(super) fn hinge_roll(axis: Vec3, flex: Vec3, v: Vec3) -> Option<f32> {
    let v = v.try_normalize()?;
    let p = v - axis * v.dot(axis);
    if p.length() < crate::geom::sin(TUNING.hinge_roll_min_deg.to_radians()) {
        return None;
    }
    let t = (flex - axis * flex.dot(axis)).try_normalize()?;
    Some(crate::geom::atan2(t.cross(p).dot(axis), t.dot(p)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_t_pose_arm_with_a_hanging_forearm_is_rolled_into_the_elbows_plane() {
        // Left upper arm along +X (askew 90°), forearm hanging down.
        let shoulder = Frame::neutral(JointKind::Shoulder, Side::Left, Vec3::X);
        let mut rest = shoulder.angles_to(shoulder.bone(JointKind::Shoulder, Side::Left), Vec3::X);
        let v = shoulder.rotation(rest).inverse() * Vec3::NEG_Y;
        let elbow = Frame::neutral(JointKind::Elbow, Side::Left, v);
        let n = elbow.bone(JointKind::Elbow, Side::Left);
        rest.roll = hinge_roll(shoulder.roll, elbow.bend.cross(n), v).expect("bent 90°");
        // Forearm down from a T-pose is 90° of internal rotation (positive roll).
        assert!((rest.roll.to_degrees() - 90.0).abs() < 1e-3, "{}", rest.roll.to_degrees());
        let local = shoulder.rotation(rest).inverse() * Vec3::NEG_Y;
        let a = elbow.angles_to(n, local);
        assert!((a.bend.to_degrees() - 90.0).abs() < 1e-3 && a.askew.abs() < 1e-4, "{a:?}");
        // A straight arm says nothing about roll.
        assert!(hinge_roll(shoulder.roll, elbow.bend.cross(n), n).is_none());
    }
}
