//! Playback form of clips, for many actors at once: every frame's joint rotations stored
//! structure-of-arrays (x, y, z, w in four contiguous runs per frame), so sampling and blending
//! run as straight loops the compiler vectorises; forward kinematics over a flat parent-first
//! joint array. Edit clips in [`crate::clip`]; bake them here to play.
//!
//! This is how baked motions are played: the studio's actors between their frames
//! ([`transforms_at`]), the glb's animation channels ([`Track::of_baked`]) and the crowd benchmark.

use crate::motion::bake::Baked;
use crate::pose::{Body, Pose, Transform};
use glam::{Quat, Vec3};

/// One pose as local rotations (SoA) and the root's translation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Locals {
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub z: Vec<f32>,
    pub w: Vec<f32>,
    pub root: Vec3,
}

impl Locals {
    pub fn new(joints: usize) -> Locals {
        Locals {
            x: vec![0.0; joints],
            y: vec![0.0; joints],
            z: vec![0.0; joints],
            w: vec![1.0; joints],
            root: Vec3::ZERO,
        }
    }
    pub fn rotation(&self, j: usize) -> Quat {
        Quat::from_xyzw(self.x[j], self.y[j], self.z[j], self.w[j])
    }

    /// A pose's local rotations (what glTF and BVH store) and root.
    pub fn of_pose(body: &Body, pose: &Pose) -> Locals {
        let mut l = Locals::new(body.len());
        for j in 0..body.len() {
            let q = body.local(j, pose.angles[j]);
            (l.x[j], l.y[j], l.z[j], l.w[j]) = (q.x, q.y, q.z, q.w);
        }
        l.root = pose.root;
        l
    }
}

/// A flat parent-first skeleton: each joint's parent (itself for a root) and offset from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    pub parent: Vec<u32>,
    pub offset: Vec<Vec3>,
}

impl Skeleton {
    pub fn of(body: &Body) -> Skeleton {
        Skeleton {
            parent: (0..body.len()).map(|j| body.parent[j].unwrap_or(j) as u32).collect(),
            offset: body.offset.clone(),
        }
    }
}

/// A clip baked for playback: `frames × joints` rotations and one root position per frame.
#[derive(Debug, Clone)]
pub struct Track {
    pub joints: usize,
    pub fps: f32,
    /// Frame-major: frame f's joint j is at `f * joints + j`.
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    w: Vec<f32>,
    root: Vec<Vec3>,
}

impl Track {
    /// From per-frame local rotations (each frame `joints` long) and root positions.
    pub fn new(fps: f32, frames: &[Vec<Quat>], root: &[Vec3]) -> Track {
        let joints = frames.first().map(Vec::len).unwrap_or(0);
        let mut t =
            Track { joints, fps, x: Vec::new(), y: Vec::new(), z: Vec::new(), w: Vec::new(), root: root.to_vec() };
        for f in frames {
            for (j, q) in f.iter().enumerate() {
                // Keep each joint's consecutive frames in one hemisphere so nlerp goes the short
                // way (a first frame: the one nearest the identity).
                let base =
                    t.x.len()
                        .checked_sub(joints)
                        .map(|b| Quat::from_xyzw(t.x[b + j], t.y[b + j], t.z[b + j], t.w[b + j]))
                        .unwrap_or(Quat::IDENTITY);
                let q = if q.dot(base) < 0.0 { -*q } else { *q };
                t.x.push(q.x);
                t.y.push(q.y);
                t.z.push(q.z);
                t.w.push(q.w);
            }
        }
        t
    }

    /// A baked motion's local rotations and root travel, frame by frame.
    pub fn of_baked(body: &Body, clip: &Baked) -> Track {
        let frames: Vec<Vec<Quat>> =
            clip.poses.iter().map(|p| (0..body.len()).map(|j| body.local(j, p.angles[j])).collect()).collect();
        let root: Vec<Vec3> = clip.poses.iter().map(|p| p.root).collect();
        Track::new(clip.fps, &frames, &root)
    }

    pub fn frames(&self) -> usize {
        self.root.len()
    }

    /// The root's position at every frame.
    pub fn roots(&self) -> &[Vec3] {
        &self.root
    }

    /// Joint `j`'s local rotation at every frame (x, y, z, w), each next to the last's hemisphere.
    pub fn rotations(&self, j: usize) -> impl Iterator<Item = [f32; 4]> + '_ {
        (0..self.frames()).map(move |f| {
            let i = f * self.joints + j;
            [self.x[i], self.y[i], self.z[i], self.w[i]]
        })
    }

    /// Samples at time `s` seconds (clamped to the track) into `out`: nlerp of the two frames
    /// around it. Cost: one pass over 2 × joints × 4 floats.
    pub fn sample_into(&self, s: f32, out: &mut Locals) {
        let n = self.frames();
        let f = (s * self.fps).clamp(0.0, (n - 1) as f32);
        let a = (f as usize).min(n - 1);
        let b = (a + 1).min(n - 1);
        let t = f - a as f32;
        let (ia, ib) = (a * self.joints, b * self.joints);
        let j = self.joints;
        let (xa, xb) = (&self.x[ia..ia + j], &self.x[ib..ib + j]);
        let (ya, yb) = (&self.y[ia..ia + j], &self.y[ib..ib + j]);
        let (za, zb) = (&self.z[ia..ia + j], &self.z[ib..ib + j]);
        let (wa, wb) = (&self.w[ia..ia + j], &self.w[ib..ib + j]);
        for k in 0..j {
            let x = xa[k] + (xb[k] - xa[k]) * t;
            let y = ya[k] + (yb[k] - ya[k]) * t;
            let z = za[k] + (zb[k] - za[k]) * t;
            let w = wa[k] + (wb[k] - wa[k]) * t;
            let inv = 1.0 / (x * x + y * y + z * z + w * w).sqrt();
            out.x[k] = x * inv;
            out.y[k] = y * inv;
            out.z[k] = z * inv;
            out.w[k] = w * inv;
        }
        out.root = self.root[a].lerp(self.root[b], t);
    }
}

/// Blends `b` into `a` with weight `wb` (nlerp, taking the short way per joint).
pub fn blend_into(a: &Locals, b: &Locals, wb: f32, out: &mut Locals) {
    let wa = 1.0 - wb;
    for k in 0..a.x.len() {
        let d = a.x[k] * b.x[k] + a.y[k] * b.y[k] + a.z[k] * b.z[k] + a.w[k] * b.w[k];
        let s = if d < 0.0 { -wb } else { wb };
        let x = a.x[k] * wa + b.x[k] * s;
        let y = a.y[k] * wa + b.y[k] * s;
        let z = a.z[k] * wa + b.z[k] * s;
        let w = a.w[k] * wa + b.w[k] * s;
        let inv = 1.0 / (x * x + y * y + z * z + w * w).sqrt();
        out.x[k] = x * inv;
        out.y[k] = y * inv;
        out.z[k] = z * inv;
        out.w[k] = w * inv;
    }
    out.root = a.root * wa + b.root * wb;
}

/// Local → model transforms for a flat, parent-first skeleton (`parent[j] < j`; a root, its own
/// parent, stands at the root position).
pub fn model_into(s: &Skeleton, l: &Locals, pos: &mut [Vec3], rot: &mut [Quat]) {
    for j in 0..s.parent.len() {
        let p = s.parent[j] as usize;
        if p == j {
            (pos[j], rot[j]) = (l.root, l.rotation(j));
        } else {
            let r = rot[p];
            pos[j] = pos[p] + r * s.offset[j];
            rot[j] = r * l.rotation(j);
        }
    }
}

/// A baked motion's joint transforms at `seconds` (clamped to it): the two frames around that
/// time nlerped, as a glTF player interpolates the exported channels (LINEAR), so the studio
/// shows between frames what the glb shows.
pub fn transforms_at(body: &Body, skeleton: &Skeleton, clip: &Baked, seconds: f32) -> Vec<Transform> {
    let Some(last) = clip.poses.len().checked_sub(1) else { return Vec::new() };
    let f = if seconds.is_finite() { (seconds * clip.fps).clamp(0.0, last as f32) } else { 0.0 };
    let a = (f as usize).min(last);
    let b = (a + 1).min(last);
    let mut mix = Locals::new(body.len());
    blend_into(&Locals::of_pose(body, &clip.poses[a]), &Locals::of_pose(body, &clip.poses[b]), f - a as f32, &mut mix);
    let (mut pos, mut rot) = (vec![Vec3::ZERO; body.len()], vec![Quat::IDENTITY; body.len()]);
    model_into(skeleton, &mix, &mut pos, &mut rot);
    pos.into_iter().zip(rot).map(|(pos, rot)| Transform { pos, rot }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_blending_and_fk_known_answers() {
        // Two joints: a root and a child 1 m up; the child turns 0 → 90° about Z over 2 frames.
        let q0 = vec![Quat::IDENTITY, Quat::IDENTITY];
        let q1 = vec![Quat::IDENTITY, Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)];
        let t = Track::new(1.0, &[q0, q1], &[Vec3::ZERO, Vec3::X]);
        let mut l = Locals::new(2);
        t.sample_into(0.5, &mut l);
        let angle = l.rotation(1).to_axis_angle().1.to_degrees();
        assert!((angle - 45.0).abs() < 1e-3, "nlerp halfway of 0→90° is 45°: {angle}");
        assert!((l.root - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6);
        let mut other = Locals::new(2);
        t.sample_into(0.0, &mut other);
        let mut b = Locals::new(2);
        blend_into(&l, &other, 1.0, &mut b);
        assert!(b.rotation(1).angle_between(Quat::IDENTITY) < 1e-5);
        let (mut pos, mut rot) = (vec![Vec3::ZERO; 2], vec![Quat::IDENTITY; 2]);
        let mut child_tip = Locals::new(2);
        t.sample_into(1.0, &mut child_tip);
        let two = Skeleton { parent: vec![0, 0], offset: vec![Vec3::ZERO, Vec3::Y] };
        model_into(&two, &child_tip, &mut pos, &mut rot);
        assert!((pos[1] - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6);
        assert!((rot[1] * Vec3::Y - -Vec3::X).length() < 1e-5, "the child's own +Y now points −X");
    }

    #[test]
    fn a_baked_motion_plays_its_frames_and_the_nlerp_between_them() {
        // The mannequin's knee bends 0 → 60° from frame 0 to frame 1 while the root moves 10 cm.
        let m = crate::import::import(crate::import::Format::Tds, &crate::mannequin::tds_bytes(), &|_| None).unwrap();
        let body = Body::new(&crate::rig::rig(&m, &Default::default()).unwrap());
        let knee = body.find("knee_l").unwrap();
        let rest = body.rest_pose();
        let mut bent = rest.clone();
        bent.angles[knee].bend = 60f32.to_radians();
        bent.root.z += 0.1;
        let clip = Baked { name: "bend".into(), fps: 30.0, poses: vec![rest.clone(), bent.clone()], contact: vec![] };
        let s = Skeleton::of(&body);
        for (seconds, pose) in [(0.0, &rest), (1.0 / 30.0, &bent), (5.0, &bent), (-1.0, &rest)] {
            let (got, want) = (transforms_at(&body, &s, &clip, seconds), body.fk(pose));
            for j in 0..body.len() {
                assert!(got[j].pos.distance(want[j].pos) < 1e-5, "{} at {seconds} s", body.names[j]);
                assert!(got[j].rot.angle_between(want[j].rot) < 1e-3, "{} at {seconds} s", body.names[j]);
            }
        }
        // Halfway the knee has turned 30° (nlerp halfway between two turns about one axis is
        // exact) and the root has moved 5 cm.
        let half = transforms_at(&body, &s, &clip, 0.5 / 30.0);
        let turn = body.fk(&rest)[knee].rot.angle_between(half[knee].rot).to_degrees();
        assert!((turn - 30.0).abs() < 0.01, "halfway the knee has turned {turn}°, not 30°");
        let root = body.parent.iter().position(Option::is_none).unwrap();
        assert!((half[root].pos.z - (rest.root.z + 0.05)).abs() < 1e-5);
        assert_eq!(Track::of_baked(&body, &clip).rotations(knee).count(), 2);
    }
}
