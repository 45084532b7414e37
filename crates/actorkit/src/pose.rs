//! Pose: anatomical angles → joint transforms (forward kinematics).
//!
//! A pose is the root's world position and one set of anatomical angles per joint (from neutral).
//! Joint nodes are at rest in the bind pose with identity rotation, so the local rotation a node
//! gets (what glTF and BVH store) is `L = W_p · Q(angles) · Q(rest)⁻¹ · W_p⁻¹`, with `W_p` the
//! parent's neutral→bind rotation: at the rest angles it is the identity.

use crate::rig::anatomy::{Angles, Frame, JointKind, Limits, Side};
use crate::rig::Rig;
use glam::{Quat, Vec3};

/// Root position (world) and per-joint anatomical angles (radians from neutral).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    pub root: Vec3,
    pub angles: Vec<Angles>,
}

/// A joint's world transform relative to the bind pose: a bind-space point `p` of the part this
/// joint moves lands at `pos + rot · (p − bind position)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub pos: Vec3,
    pub rot: Quat,
}

/// The per-joint data a [`Body`] is made from.
#[derive(Debug, Clone, Default)]
pub struct Parts {
    pub names: Vec<String>,
    pub kinds: Vec<JointKind>,
    pub sides: Vec<Side>,
    pub parent: Vec<Option<usize>>,
    pub bind: Vec<Vec3>,
    pub frames: Vec<Frame>,
    pub limits: Vec<Limits>,
    pub rest: Vec<Angles>,
    pub rest_world: Vec<Quat>,
}

/// What forward kinematics needs of each joint, precomputed from the rig.
#[derive(Debug, Clone)]
pub struct Body {
    pub names: Vec<String>,
    pub kinds: Vec<JointKind>,
    pub sides: Vec<Side>,
    pub parent: Vec<Option<usize>>,
    /// Bind position (world) and offset from the parent's bind position.
    pub bind: Vec<Vec3>,
    pub offset: Vec<Vec3>,
    pub frames: Vec<Frame>,
    pub limits: Vec<Limits>,
    pub rest: Vec<Angles>,
    /// `L = pre · Q(angles) · post`.
    pre: Vec<Quat>,
    post: Vec<Quat>,
    /// The neutral bone direction of each joint (what `rest` angles turn onto the bind bone).
    pub bone: Vec<Vec3>,
    /// Each joint's neutral → bind rotation.
    pub rest_world: Vec<Quat>,
}

impl Body {
    pub fn new(rig: &Rig) -> Body {
        let j = &rig.skeleton.joints;
        Body::from_parts(Parts {
            names: j.iter().map(|x| x.name.clone()).collect(),
            kinds: j.iter().map(|x| x.kind).collect(),
            sides: j.iter().map(|x| x.side).collect(),
            parent: j.iter().map(|x| x.parent).collect(),
            bind: j.iter().map(|x| x.position).collect(),
            frames: j.iter().map(|x| x.frame).collect(),
            limits: j.iter().map(|x| x.limits).collect(),
            rest: j.iter().map(|x| x.rest).collect(),
            rest_world: j.iter().map(|x| x.rest_world).collect(),
        })
    }

    /// A body from its per-joint data (parents before children), as a file may carry it.
    pub fn from_parts(p: Parts) -> Body {
        let n = p.names.len();
        let parent_rest = |i: usize| p.parent[i].map(|q| p.rest_world[q]).unwrap_or(Quat::IDENTITY);
        Body {
            offset: (0..n).map(|i| p.parent[i].map(|q| p.bind[i] - p.bind[q]).unwrap_or(p.bind[i])).collect(),
            pre: (0..n).map(parent_rest).collect(),
            post: (0..n).map(|i| (parent_rest(i) * p.frames[i].rotation(p.rest[i])).inverse()).collect(),
            bone: (0..n).map(|i| p.frames[i].bone(p.kinds[i], p.sides[i])).collect(),
            names: p.names,
            kinds: p.kinds,
            sides: p.sides,
            parent: p.parent,
            bind: p.bind,
            frames: p.frames,
            limits: p.limits,
            rest: p.rest,
            rest_world: p.rest_world,
        }
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The bind pose.
    pub fn rest_pose(&self) -> Pose {
        Pose { root: self.bind[0], angles: self.rest.clone() }
    }

    /// A node's local rotation for the given angles (identity at the rest angles).
    pub fn local(&self, j: usize, a: Angles) -> Quat {
        (self.pre[j] * self.frames[j].rotation(a) * self.post[j]).normalize()
    }

    /// The angles that give a node the local rotation `l` (inverse of [`Body::local`]).
    pub fn angles_of_local(&self, j: usize, l: Quat) -> Angles {
        let q = self.pre[j].inverse() * l * self.post[j].inverse();
        self.frames[j].angles_of(self.frames[j].roll, q.normalize())
    }

    /// World transforms of every joint (parents come first in the arrays).
    pub fn fk(&self, pose: &Pose) -> Vec<Transform> {
        let mut out: Vec<Transform> = Vec::with_capacity(self.len());
        for j in 0..self.len() {
            let l = self.local(j, pose.angles[j]);
            let t = match self.parent[j] {
                None => Transform { pos: pose.root, rot: l },
                Some(p) => {
                    let up = out[p];
                    Transform { pos: up.pos + up.rot * self.offset[j], rot: up.rot * l }
                }
            };
            out.push(t);
        }
        out
    }

    /// The world transform of joint `j` alone: its chain from the root, computed as [`Body::fk`]
    /// computes it (the same numbers), without the rest of the skeleton — the leg solvers ask
    /// for one joint many times per frame.
    pub fn world(&self, pose: &Pose, j: usize) -> Transform {
        let mut chain = [0usize; 32];
        let (mut n, mut at) = (0, Some(j));
        while let Some(k) = at {
            if n == chain.len() {
                return self.fk(pose)[j]; // deeper than any body: the whole skeleton
            }
            chain[n] = k;
            n += 1;
            at = self.parent[k];
        }
        let mut t = Transform { pos: pose.root, rot: self.local(chain[n - 1], pose.angles[chain[n - 1]]) };
        for &k in chain[..n - 1].iter().rev() {
            let l = self.local(k, pose.angles[k]);
            t = Transform { pos: t.pos + t.rot * self.offset[k], rot: t.rot * l };
        }
        t
    }

    /// [`Body::world`] of joint `j` from `above`'s world transform, already known (`above` an
    /// ancestor of `j`, else the whole chain): the same numbers, the chain above left out — a
    /// leg solver moving only the leg asks for its joints many times.
    pub fn world_from(&self, pose: &Pose, j: usize, (above, at): (usize, Transform)) -> Transform {
        let mut chain = [0usize; 32];
        let (mut n, mut k) = (0, j);
        while k != above {
            match self.parent[k] {
                Some(p) if n < chain.len() => {
                    chain[n] = k;
                    n += 1;
                    k = p;
                }
                _ => return self.world(pose, j),
            }
        }
        let mut t = at;
        for &k in chain[..n].iter().rev() {
            let l = self.local(k, pose.angles[k]);
            t = Transform { pos: t.pos + t.rot * self.offset[k], rot: t.rot * l };
        }
        t
    }

    /// The rotation that maps joint `j`'s neutral axes to world in a posed skeleton.
    pub fn neutral(&self, t: &[Transform], j: usize) -> Quat {
        t[j].rot * self.rest_world[j]
    }

    /// Where a bind-space point moved by joint `j` lands.
    pub fn place(&self, t: &[Transform], j: usize, bind_point: Vec3) -> Vec3 {
        t[j].pos + t[j].rot * (bind_point - self.bind[j])
    }

    /// Clamps every joint's angles into its limits; returns the clamped pose and what moved.
    pub fn clamp(&self, pose: &Pose) -> (Pose, Vec<(usize, crate::rig::anatomy::Axis)>) {
        let mut out = pose.clone();
        let mut moved = Vec::new();
        for j in 1..self.len() {
            let (a, axes) = self.limits[j].clamp(pose.angles[j]);
            out.angles[j] = a;
            moved.extend(axes.into_iter().map(|x| (j, x)));
        }
        (out, moved)
    }
}

/// A part's vertices posed: linear blend skinning of the bind positions by `transforms` (one per
/// joint, from `Body::fk`, with the joints' bind positions `bind`).
pub fn deform(rig: &Rig, part: usize, transforms: &[Transform], bind: &[Vec3]) -> Vec<Vec3> {
    let positions = &rig.model.parts[part].positions;
    let place = |j: usize, v: Vec3| transforms[j].pos + transforms[j].rot * (v - bind[j]);
    match crate::rig::skin::part_weights(rig, part) {
        Some(w) => positions
            .iter()
            .zip(&w)
            .map(|(&v, inf)| (0..4).map(|i| place(inf.joints[i] as usize, v) * inf.weights[i]).sum())
            .collect(),
        None => match rig.parts[part].joint {
            Some(j) => positions.iter().map(|&v| place(j, v)).collect(),
            None => positions.clone(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::{import, Format};

    fn mannequin() -> Rig {
        let m = import(Format::Tds, &crate::mannequin::tds_bytes(), &|_| None).unwrap();
        crate::rig::rig(&m, &Default::default()).unwrap()
    }

    #[test]
    fn the_rest_pose_is_the_bind_pose() {
        let rig = mannequin();
        let b = Body::new(&rig);
        let t = b.fk(&b.rest_pose());
        for j in 0..b.len() {
            assert!(t[j].pos.distance(b.bind[j]) < 1e-5, "{}", b.names[j]);
            assert!(t[j].rot.angle_between(Quat::IDENTITY) < 1e-4, "{}", b.names[j]);
        }
    }

    #[test]
    fn arms_down_is_zero_askew_and_a_bent_knee_moves_the_foot_back() {
        let rig = mannequin();
        let b = Body::new(&rig);
        let mut pose = b.rest_pose();
        let (sh, el, kn, an) = (
            b.find("shoulder_l").unwrap(),
            b.find("elbow_l").unwrap(),
            b.find("knee_l").unwrap(),
            b.find("ankle_l").unwrap(),
        );
        pose.angles[sh] = Angles::default();
        let t = b.fk(&pose);
        // Arm hanging: the elbow is straight below the shoulder, 0.313 m down.
        assert!(t[el].pos.distance(b.bind[sh] - Vec3::Y * 0.313) < 1e-4, "{}", t[el].pos);
        pose.angles[kn].bend = 90f32.to_radians();
        let t = b.fk(&pose);
        let knee = t[kn].pos;
        assert!(
            (t[an].pos - knee).normalize().distance(-Vec3::Z) < 1e-3,
            "the shank points back: {}",
            t[an].pos - knee
        );
        // Angles survive a trip through local rotations.
        let a = Angles { bend: 0.4, askew: 0.2, roll: -0.3 };
        let back = b.angles_of_local(sh, b.local(sh, a));
        assert!(
            (back.bend - a.bend).abs() < 1e-4
                && (back.askew - a.askew).abs() < 1e-4
                && (back.roll - a.roll).abs() < 1e-4,
            "{back:?}"
        );
    }
}
