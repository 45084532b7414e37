//! One steady stride of a gait, as scene bodies step with it: its poses (the root relative to
//! the stride's even progress) and contacts, sampled by phase (strides), with where each foot's
//! stance and swing are.

use crate::motion::bake::{bake, Baked};
use crate::motion::gait::{self, Gait, Options};
use crate::motion::humanoid::Humanoid;
use crate::pose::Pose;
use crate::Result;
use glam::Vec3;

/// One steady stride of a gait: poses with the root relative to the stride's even progress.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Cycle {
    pub(super) poses: Vec<Pose>,
    pub(super) contact: Vec<[bool; 2]>,
    /// Ground covered by one stride (m).
    pub(super) stride: f32,
    pub(super) fps: f32,
    /// Phase of the left foot's mid-stance (the stride starts at its strike).
    pub(super) mid_stance: f32,
}

impl Cycle {
    pub(super) fn of(h: &Humanoid, g: Gait) -> Result<Cycle> {
        Ok(Cycle::from_baked(&Cycle::clip(h, g, gait::Spec::of(g))?))
    }

    /// The 6 s clip a cycle is taken from: a gait made with `spec`, baked.
    pub(super) fn clip(h: &Humanoid, g: Gait, spec: gait::Spec) -> Result<Baked> {
        let clip = gait::synthesize_with(h, g, spec, &Options { seconds: 6.0, ..Default::default() })?;
        Ok(bake(&h.body, Some(h), &clip))
    }

    /// The steady stride of a baked gait.
    pub(super) fn from_baked(b: &Baked) -> Cycle {
        // Left heel strikes; the stride between the two in the middle.
        let strikes: Vec<usize> = (1..b.frames()).filter(|&f| b.contact[f][0] && !b.contact[f - 1][0]).collect();
        let mid = strikes.len() / 2;
        let (a, z) = match (strikes.get(mid.saturating_sub(1)), strikes.get(mid)) {
            (Some(&a), Some(&z)) if z > a + 2 => (a, z),
            _ => (0, b.frames() - 1),
        };
        let (ra, rz) = (b.poses[a].root, b.poses[z].root);
        let travel = Vec3::new(rz.x - ra.x, 0.0, rz.z - ra.z);
        let poses = (a..z)
            .map(|f| {
                let mut p = b.poses[f].clone();
                let even = ra + travel * ((f - a) as f32 / (z - a) as f32);
                p.root = Vec3::new(p.root.x - even.x, p.root.y, p.root.z - even.z);
                p
            })
            .collect();
        let contact: Vec<[bool; 2]> = b.contact[a..z].iter().map(|c| c.pair()).collect();
        let down = contact.iter().take_while(|c| c[0]).count();
        let mid_stance = down as f32 * 0.5 / contact.len().max(1) as f32;
        Cycle { poses, contact, stride: travel.length(), fps: b.fps, mid_stance }
    }

    /// The speed of walking with this cycle as it was made (m/s).
    pub(super) fn speed(&self) -> f32 {
        self.stride * self.fps / self.poses.len().max(1) as f32
    }

    /// How far through its swing foot `k` is at phase u (0 at lift-off, 1 landing); None while
    /// it is down.
    pub(super) fn swing_at(&self, u: f32, k: usize) -> Option<f32> {
        let n = self.contact.len();
        let i = ((u.rem_euclid(1.0) * n as f32) as usize).min(n - 1);
        if self.contact[i][k] {
            return None;
        }
        let up = |d: usize| !self.contact[d % n][k];
        let back = (1..n).take_while(|&d| up(i + n - d)).count();
        let ahead = (1..n).take_while(|&d| up(i + d)).count();
        Some((back as f32 + 0.5) / (back + ahead + 1) as f32)
    }

    /// Where foot `k`'s stance begins in the stride and how long it lasts (both in strides).
    pub(super) fn stance(&self, k: usize) -> (f32, f32) {
        let n = self.contact.len();
        let start = (0..n).find(|&i| self.contact[i][k] && !self.contact[(i + n - 1) % n][k]).unwrap_or(0);
        let len = self.contact.iter().filter(|c| c[k]).count();
        (start as f32 / n as f32, len as f32 / n as f32)
    }

    /// The phase of this cycle nearest `u` at which foot `k` is as far through its stance as it
    /// is at `u` in `other` (walking and running share phase 0, but a run's stance is half as
    /// long: at the same phase a foot late in a run's stance is early in a walk's).
    pub(super) fn matched(&self, other: &Cycle, u: f32) -> f32 {
        let Some(k) = (0..2).find(|&k| other.at(u).1[k]) else { return u };
        let ((a, la), (b, lb)) = (other.stance(k), self.stance(k));
        let through = (u - a).rem_euclid(1.0) / la.max(1e-6);
        let v = b + through.min(1.0) * lb;
        // The same stride as u, or the one either side, whichever is nearest.
        let base = u.floor();
        [base - 1.0, base, base + 1.0]
            .map(|s| s + v)
            .into_iter()
            .min_by(|x, y| (x - u).abs().total_cmp(&(y - u).abs()))
            .unwrap_or(u)
    }

    /// How long foot `k` is down in one stride (s).
    pub(super) fn stance_seconds(&self, k: usize) -> f32 {
        self.contact.iter().filter(|c| c[k]).count() as f32 / self.fps
    }

    /// The pose at phase u (strides; linear between frames) and its contacts.
    pub(super) fn at(&self, u: f32) -> (Pose, [bool; 2]) {
        let n = self.poses.len();
        let x = u.rem_euclid(1.0) * n as f32;
        let i = (x as usize).min(n - 1);
        let j = (i + 1) % n;
        let s = x - i as f32;
        let (a, b) = (&self.poses[i], &self.poses[j]);
        let pose = Pose {
            root: a.root.lerp(b.root, s),
            angles: a.angles.iter().zip(&b.angles).map(|(x, y)| x.lerp(*y, s)).collect(),
        };
        (pose, self.contact[i])
    }
}
