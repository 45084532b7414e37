//! A swinging foot's height (what `footsteps` asks between lift-off and landing): the knee
//! follows the swing's curve — up from its toe-off angle to the gait's peak, then down to its
//! heel-strike angle — and the ankle sits as far below the hip as that knee makes it, taken over
//! the line between the lift-off and landing heights (the footsteps' own where the two-bone
//! model fits the leg exactly) and kept within bounds; and the swinging foot placed there, hanging
//! from its ankle as people's does.

use super::humanoid::{clear_foot, set_foot, solve_leg, Humanoid, Leg};
use super::shape::{long_foot, min_jerk, pitch, smooth, Gait, Spec};
use crate::pose::Pose;
use glam::Vec3;

/// Where a foot is put: the leg solver's target (the ankle), the sole's direction (heel → toe)
/// and the share of the swing gone (0 on the ground).
pub(super) struct FootAim {
    pub target: Vec3,
    pub dir: Vec3,
    pub share: f32,
}

/// The swing foot's lift above its ground path, in leg lengths: at least this much at mid-swing
/// (tapering to the ends), at most this much anywhere.
const SWING_LIFT: [f32; 2] = [0.06, 0.6];
/// The share of the gait's peak knee flexion a swing from or to a standstill keeps.
pub(super) const SLOW_SWING: f32 = 0.6;
/// The knee's course through a swing (shares of the swing): from toe-off it flexes to its peak
/// at `crest` (walking three tenths into the swing, ≈ 70 % of the cycle as people's, which also
/// keeps the knee from flexing 30° a frame after toe-off; a fifth with a long foot, which the
/// knee must lift sooner to clear its toe; running two fifths), then straightens to its
/// heel-strike angle by `settle`; the foot is over its footstep by `arrive`.
pub(super) struct SwingShape {
    crest: f32,
    settle: f32,
    pub(super) arrive: f32,
}

impl SwingShape {
    /// The swing of gait `g` for a foot `long` (0 a person's … 1 half the leg or more:
    /// [`super::shape::long_foot`]).
    pub(super) fn of(g: Gait, long: f32) -> SwingShape {
        match g {
            Gait::Run => SwingShape { crest: 0.4, settle: 0.95, arrive: 0.95 },
            _ => SwingShape { crest: 0.3 - 0.1 * long, settle: 0.95, arrive: 0.8 },
        }
    }
    /// The knee (radians) at share w of a swing from `k0` through `peak` to `k1`.
    fn knee(&self, w: f32, k0: f32, peak: f32, k1: f32) -> f32 {
        if w < self.crest {
            k0 + (peak - k0) * smooth(w / self.crest)
        } else {
            peak + (k1 - peak) * smooth((w - self.crest) / (self.settle - self.crest))
        }
    }
}

/// The knee flexion (radians) that puts the ankle `d` from the hip, and the distance a flexion
/// gives (a thigh and a shank as straight bones).
fn knee_of(thigh: f32, shank: f32, d: f32) -> f32 {
    let inner = (thigh * thigh + shank * shank - d * d) / (2.0 * thigh * shank).max(1e-9);
    std::f32::consts::PI - crate::geom::acos(inner.clamp(-1.0, 1.0))
}

fn reach_of(thigh: f32, shank: f32, knee: f32) -> f32 {
    (thigh * thigh + shank * shank + 2.0 * thigh * shank * crate::geom::cos(knee)).max(0.0).sqrt()
}

/// One swing of one leg: its ankle at lift-off and landing, thigh and shank, the hip-to-ankle
/// distance at rest, the gait's peak knee bend from rest (radians), the knee's course, the leg's
/// length.
pub(super) struct Swing {
    pub ends: [Vec3; 2],
    pub bones: [f32; 2],
    pub rest: f32,
    pub peak: f32,
    pub shape: SwingShape,
    pub leg: f32,
}

impl Swing {
    /// The ankle's height at share `w` of the swing, the hip at lift-off, now and at landing,
    /// the ankle at `at` (its ground position) over a ground path at height `ground`.
    pub fn ankle_height(&self, w: f32, hips: [Vec3; 3], at: Vec3, ground: f32) -> f32 {
        let [thigh, shank] = self.bones;
        let [a0, a1] = self.ends;
        let (k0, k1) = (knee_of(thigh, shank, a0.distance(hips[0])), knee_of(thigh, shank, a1.distance(hips[2])));
        let peak = (knee_of(thigh, shank, self.rest) + self.peak).max(k0).max(k1);
        let below_hip = |w: f32, hip: Vec3, at: Vec3| {
            let reach = reach_of(thigh, shank, self.shape.knee(w, k0, peak, k1));
            let flat = Vec3::new(at.x - hip.x, 0.0, at.z - hip.z).length();
            hip.y - (reach * reach - flat * flat).max(0.0).sqrt()
        };
        let (y0, y1) = (below_hip(0.0, hips[0], a0), below_hip(1.0, hips[2], a1));
        let lift = below_hip(w, hips[1], at) - (y0 + (y1 - y0) * min_jerk(w));
        let floor =
            SWING_LIFT[0] * self.leg * crate::geom::sin(std::f32::consts::PI * crate::geom::powf(w, 0.6)).max(0.0);
        ground + lift.clamp(floor, SWING_LIFT[1] * self.leg)
    }
}

/// A swinging foot's sole direction. Just after toe-off and just before heel strike, the pitch
/// planned on the ground (rolling from toe-off to heel strike); in between, the ankle's angle to
/// the shank from the gait's [`Spec::swing_ankle`], as people's foot hangs: plantarflexed after
/// push-off, then back to neutral by mid-swing. `hang` (0…1) scales how far it turns so.
fn swing_sole(h: &Humanoid, spec: &Spec, pose: &Pose, leg: &Leg, foot: &FootAim, hang: f32) -> Vec3 {
    let (Some(ankle), Some(rows)) = (leg.ankle, spec.swing_ankle) else { return foot.dir };
    let w = foot.share;
    let weight = hang * smooth(w / SWING_ANKLE_IN) * (1.0 - smooth((w - (1.0 - SWING_ANKLE_OUT)) / SWING_ANKLE_OUT));
    if weight <= 0.0 {
        return foot.dir;
    }
    let shank = h.body.world(pose, leg.knee).pos - h.body.world(pose, ankle).pos;
    let lean = crate::geom::atan2(shank.z, shank.y);
    let planned = crate::geom::atan2(foot.dir.y, foot.dir.z);
    let p = planned + weight * (swing_ankle(&rows, w).to_radians() - lean - planned);
    pitch(p) * (leg.toe - leg.heel).normalize_or_zero()
}

/// The shares of the swing over which the foot turns from its planned pitch to the gait's
/// swinging ankle ([`Spec::swing_ankle`]) and back before the heel strikes. Turning in over
/// 0.12 of the swing fitted the captured walk's ankle best (6.2° RMS against 8.8°) but turned
/// it 33° in a frame, where the capture's turns at most about 10° (at 30 frames/s).
const SWING_ANKLE_IN: f32 = 0.3;
const SWING_ANKLE_OUT: f32 = 0.25;

/// The gait's swinging ankle (°) at share `w` of the swing.
fn swing_ankle(rows: &[(f32, f32)], w: f32) -> f32 {
    let i = rows.partition_point(|r| r.0 <= w).clamp(1, rows.len() - 1);
    let ((w0, a0), (w1, a1)) = (rows[i - 1], rows[i]);
    a0 + (a1 - a0) * smooth((w - w0) / (w1 - w0))
}

/// Puts a swinging foot at its ankle target with its sole direction. Where the ankle cannot turn
/// the foot that far (at its limit early in a swing) a long foot's toe tips into the ground:
/// the foot is then raised just clear of it (see [`clear_foot`]), as the foot locking would.
pub(super) fn swing_foot(h: &Humanoid, spec: &Spec, pose: &mut Pose, leg: &Leg, k: usize, foot: &FootAim) {
    solve_leg(h, pose, leg, foot.target);
    // A person's foot hangs from its ankle and the knee lifts it clear; a foot as long as half
    // the leg or longer (a robot's, a boot) would sweep the ground that way, and keeps its
    // planned pitch.
    let hang = 1.0 - long_foot(leg.toe.z - leg.heel.z, h.leg_length);
    set_foot(h, pose, leg, swing_sole(h, spec, pose, leg, foot, hang));
    let sole = h.soles(&h.body.clamp(pose).0)[k];
    if sole[1].y < sole[0].y {
        clear_foot(h, pose, k, h.ground, super::locomotion::swing_clearance(h.leg_length));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_knee_and_the_reach_it_gives_are_inverse() {
        let (t, s) = (0.45, 0.4);
        assert!((reach_of(t, s, 0.0) - 0.85).abs() < 1e-6, "straight: thigh + shank");
        let right = std::f32::consts::FRAC_PI_2;
        assert!((reach_of(t, s, right) - (t * t + s * s).sqrt()).abs() < 1e-6, "90°: the hypotenuse");
        for deg in [5.0f32, 30.0, 76.0, 120.0] {
            let k = deg.to_radians();
            assert!((knee_of(t, s, reach_of(t, s, k)) - k).abs() < 1e-3, "{deg}°");
        }
        assert!(knee_of(t, s, 2.0).abs() < 1e-5, "out of reach: straight");
    }

    /// A leg of 0.45 + 0.40 m swinging 1.2 m forward under a hip at 0.83 m: it starts and ends on
    /// its footsteps' heights, rises between (at least 6 % of the leg where the lift's floor
    /// crests, a third into the swing) and never more than the knee's peak allows.
    #[test]
    fn a_swing_starts_and_ends_on_its_footsteps_and_lifts_between() {
        let (t, s) = (0.45f32, 0.4f32);
        let hip = |z: f32| Vec3::new(0.0, 0.83, z);
        let ankle = |z: f32, hip_z: f32| {
            // On the ground (0.08 m up) with the knee at 10°: as far from the hip as that gives.
            let d = reach_of(t, s, 10f32.to_radians());
            let flat = ((d * d) - (0.83f32 - 0.08).powi(2)).max(0.0).sqrt();
            Vec3::new(0.0, 0.08, hip_z + flat * z.signum())
        };
        let (a0, a1) = (ankle(-1.0, 0.0), ankle(1.0, 0.6));
        let swing = Swing {
            ends: [a0, a1],
            bones: [t, s],
            rest: t + s,
            peak: 70f32.to_radians(),
            shape: SwingShape::of(Gait::Walk, 0.0),
            leg: 0.9,
        };
        let hips = |w: f32| [hip(0.0), hip(0.6 * w), hip(0.6)];
        let at = |w: f32| a0.lerp(a1, min_jerk(w));
        let height = |w: f32| swing.ankle_height(w, hips(w), at(w), 0.08);
        assert!(
            (height(0.0) - 0.08).abs() < 1e-4 && (height(1.0) - 0.08).abs() < 1e-4,
            "{} {}",
            height(0.0),
            height(1.0)
        );
        let crest = height(0.5f32.powf(1.0 / 0.6));
        assert!(crest - 0.08 >= 0.06 * 0.9 - 1e-4, "lift {crest}");
        assert!(height(0.5) > 0.08 + 0.03, "mid-swing {}", height(0.5));
        // The knee's peak (70°) early in the swing lifts the ankle well clear, not to the hip.
        let top = (0..=20).map(|i| height(i as f32 / 20.0)).fold(0.0, f32::max);
        assert!((0.15..0.45).contains(&top), "highest {top}");
    }
}
