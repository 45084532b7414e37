//! The root's travel in a planted clip, taken from its feet.
//!
//! Between two frames, the foot that has been planted longest pivots on its lowest sole point
//! (heel, then toe: rolling, not sliding) and the root moves so that point stays put — the
//! paper's "root moves with the stance foot". With no foot down (a run's flight) the root keeps
//! the keys' travel and follows a ballistic arc.

use super::humanoid::Humanoid;
use crate::clip::Feet;
use crate::pose::Pose;
use glam::Vec3;

const G: f32 = 9.81;

/// `of` each pose with its root moved to the origin: where the feet are relative to the root.
pub(super) fn at_origin<T>(poses: &[Pose], of: impl Fn(&Pose) -> T) -> Vec<T> {
    (poses.iter())
        .map(|p| {
            let mut q = p.clone();
            q.root = Vec3::ZERO;
            of(&q)
        })
        .collect()
}

/// Where the bake puts the root of a planted clip's poses: ground travel, then height.
pub(super) fn planted_roots(h: &Humanoid, poses: &[Pose], contact: &[Feet], fps: f32) -> Vec<Vec3> {
    // Sole points with the root at the origin: where the feet are relative to the root.
    let rel = at_origin(poses, |q| h.soles(q));
    let mut root = ground_travel(poses, contact, &rel, fps);
    root_heights(h.ground, poses, contact, &rel, fps, &mut root);
    root
}

/// The root's travel over the ground: each frame it moves as the planted foot (the one down
/// longer, when both are) moves back relative to it, and settles toward where the foot down
/// for the shorter time alone would put it (over [`ROOT_SETTLE_S`]); with no foot down, as the
/// keys say. Keys whose feet drift apart in double support (a capture's skating) so leave the
/// difference with the foot about to lift, not with the one whose stance is starting (which
/// would carry it, bent or stretched, through that stance).
fn ground_travel(poses: &[Pose], contact: &[Feet], rel: &[[[Vec3; 2]; 2]], fps: f32) -> Vec<Vec3> {
    let last = poses.len() - 1;
    let settle = 1.0 - crate::geom::exp(-1.0 / (fps * ROOT_SETTLE_S).max(1e-3));
    let mut planted_for = [0usize; 2];
    let mut root = vec![poses[0].root; last + 1];
    // Where each foot down alone would put the root (its own chain since it came down).
    let mut alone: [Option<Vec3>; 2] = [None; 2];
    for f in 1..=last {
        let mut moved = [Vec3::ZERO; 2];
        for k in 0..2 {
            planted_for[k] = if contact[f - 1][k] { planted_for[k] + 1 } else { 0 };
            // The sole point lowest now is the one the foot rolls on.
            let i = if rel[f][k][0].y <= rel[f][k][1].y { 0 } else { 1 };
            let d = rel[f - 1][k][i] - rel[f][k][i];
            moved[k] = Vec3::new(d.x, 0.0, d.z);
            let down = contact[f - 1][k] && contact[f][k];
            alone[k] = down.then(|| alone[k].unwrap_or(root[f - 1]) + moved[k]);
        }
        root[f] = match alone {
            [Some(a), Some(b)] => {
                let (longer, newer) = if planted_for[0] >= planted_for[1] { (0, b) } else { (1, a) };
                (root[f - 1] + moved[longer]).lerp(newer, settle)
            }
            [Some(a), None] | [None, Some(a)] => {
                let k = usize::from(alone[0].is_none());
                (root[f - 1] + moved[k]).lerp(a, settle)
            }
            // No foot down: travel as the keys say (a gait's planned flight).
            [None, None] => {
                let d = poses[f].root - poses[f - 1].root;
                root[f - 1] + Vec3::new(d.x, 0.0, d.z)
            }
        };
    }
    root
}

/// How long (s) the root takes to settle (to 1/e) over the foot down for the shorter time,
/// from where the foot down longer carried it.
const ROOT_SETTLE_S: f32 = 0.1;

/// The root's height: the lowest planted sole point on the ground; ballistic through flights
/// between two landings; as the keys say before the first or after the last.
fn root_heights(ground: f32, poses: &[Pose], contact: &[Feet], rel: &[[[Vec3; 2]; 2]], fps: f32, root: &mut [Vec3]) {
    let last = poses.len() - 1;
    let planted_y = |f: usize| -> Option<f32> {
        (0..2)
            .filter(|&k| contact[f][k])
            .map(|k| rel[f][k][0].y.min(rel[f][k][1].y))
            .reduce(f32::min)
            .map(|low| ground - low)
    };
    let mut f = 0;
    while f <= last {
        if let Some(y) = planted_y(f) {
            root[f].y = y;
            f += 1;
            continue;
        }
        let a = f.checked_sub(1);
        let mut b = f;
        while b <= last && planted_y(b).is_none() {
            b += 1;
        }
        match (a, (b <= last).then_some(b)) {
            (Some(a), Some(b)) => {
                let (ya, yb) = (root[a].y, planted_y(b).unwrap_or(root[a].y));
                let span = (b - a) as f32 / fps;
                for (i, r) in root.iter_mut().enumerate().take(b).skip(f) {
                    let s = (i - a) as f32 / (b - a) as f32;
                    r.y = ya + (yb - ya) * s + 0.5 * G * span * span * s * (1.0 - s);
                }
            }
            _ => {
                for (i, r) in root.iter_mut().enumerate().take(b).skip(f) {
                    r.y = poses[i].root.y;
                }
            }
        }
        f = b;
    }
}
