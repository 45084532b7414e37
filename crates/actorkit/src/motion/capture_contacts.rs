//! Which of a capture's feet are down, frame by frame: a foot point (its ankle or toe joint)
//! near the capture's floor — a plane, which may tilt — and slow. Retargeting marks these
//! frames planted, and the bake holds the rig's feet there.

use super::measure::Ground;
use crate::clip::Feet;
use crate::import::motion::Motion;
use glam::Vec3;

/// Each foot's points (capture joints: ankle, toe where it has one), left then right.
pub(super) type FootJoints = [Vec<usize>; 2];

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

/// The capture's ground (its units): a lab's floor may tilt (the shared CMU walks climb 7 cm).
pub(super) fn ground(feet: &FootJoints, m: &Motion, leg: f32) -> Ground {
    let lows: Vec<Vec3> = (m.world.iter())
        .filter_map(|w| (0..2).flat_map(|s| foot_points(feet, s, w)).min_by(|a, b| a.y.total_cmp(&b.y)))
        .collect();
    super::measure::fit_ground(&lows, leg)
}

/// Foot `s`'s points in the capture.
fn foot_points(feet: &FootJoints, s: usize, w: &[Vec3]) -> Vec<Vec3> {
    feet[s].iter().map(|&j| w[j]).collect()
}

/// Per capture frame of `a..=z`, which feet are down: a foot point (ankle or toe) near the
/// capture's ground and slow (read within `a..=z`: a T-pose left out stands elsewhere); a
/// stance or a swing too short to be one taken for noise.
pub(super) fn contacts(feet: &FootJoints, m: &Motion, (a, z): (usize, usize), ground: &Ground, leg: f32) -> Vec<Feet> {
    let mut contact = down_by_frame(feet, m, (a, z), ground, leg);
    debounce(&mut contact, (CONTACT.shortest_s * m.fps).round().max(1.0) as usize);
    contact
}

fn down_by_frame(feet: &FootJoints, m: &Motion, (a, z): (usize, usize), ground: &Ground, leg: f32) -> Vec<Feet> {
    (a..=z)
        .map(|i| {
            let (i0, i1) = (i.saturating_sub(1).max(a), (i + 1).min(z));
            let dt = (i1 - i0).max(1) as f32 / m.fps;
            let down = [0, 1].map(|s| {
                let points = |g: usize| foot_points(feet, s, &m.world[g]);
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
