//! What every humanoid gait is made of: the gaits and their numbers ([`Gait`], [`Spec`],
//! [`Options`]), the easing curves, a foot's pitch and targets, and the upper body. The gait
//! library (`gait.rs`), the stepping gaits (`footsteps.rs`) and the swing (`swing.rs`) share them.

use super::humanoid::{Humanoid, Leg};
use crate::pose::Pose;
use crate::rig::anatomy::Angles;
use glam::{Quat, Vec3};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gait {
    Walk,
    Run,
    MarkTime,
    Jump,
    Stand,
}

impl Gait {
    pub fn parse(s: &str) -> Option<Gait> {
        match s {
            "walk" => Some(Gait::Walk),
            "run" => Some(Gait::Run),
            "mark-time" => Some(Gait::MarkTime),
            "jump" => Some(Gait::Jump),
            "stand" => Some(Gait::Stand),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Gait::Walk => "walk",
            Gait::Run => "run",
            Gait::MarkTime => "mark-time",
            Gait::Jump => "jump",
            Gait::Stand => "stand",
        }
    }
}

/// Numbers of a stepping gait, for a leg 0.9 m long (scaled to the rig by leg length; cadence by
/// the square root, as pendulums and Froude number say).
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// Steps per minute.
    pub cadence: f32,
    /// Step length, in leg lengths.
    pub step: f32,
    /// Share of a stride each foot is on the ground (over 0.5: double support; under: flight).
    pub duty: f32,
    /// Peak knee flexion in swing, degrees.
    pub knee_peak: f32,
    /// Extra knee flexion at mid-stance (shock absorption), degrees.
    pub knee_stance: f32,
    /// Forward lean of the trunk, degrees.
    pub lean: f32,
    /// Arm swing (shoulder bend, each way) and elbow flexion, degrees.
    pub arm_swing: f32,
    pub elbow: f32,
    /// Heel-strike (toe up) and toe-off (toe down) foot pitch, degrees.
    pub heel_strike: f32,
    pub toe_off: f32,
    /// The swinging ankle's dorsiflexion (°, toe up from square to the shank) against the
    /// share of the swing, read smoothly between rows (see `swing::swing_sole`): captured
    /// gaits' (DeepMimic's, CMU's) after push-off. None: the foot keeps its planned pitch (a
    /// foot marking time lifts and lands flat).
    pub swing_ankle: Option<[(f32, f32); 4]>,
}

/// A walking foot hangs plantarflexed after push-off and is back to neutral by mid-swing (the
/// captured walks'). Turned in from the planned pitch over the first 0.3 of the swing, it reaches
/// about −5° there rather than −18°.
const WALK_SWING_ANKLE: [(f32, f32); 4] = [(0.0, -18.0), (0.15, -18.0), (0.4, -2.0), (1.0, -2.0)];

impl Spec {
    pub fn of(g: Gait) -> Spec {
        match g {
            Gait::Run => Spec {
                cadence: 158.0,
                step: 1.5,
                duty: 0.32,
                knee_peak: 112.0,
                knee_stance: 30.0,
                lean: 8.0,
                arm_swing: 32.0,
                elbow: 80.0,
                heel_strike: 5.0,
                toe_off: 25.0,
                // Plantarflexed after push-off, then dorsiflexed for a forefoot-flat landing.
                swing_ankle: Some([(0.0, -18.0), (0.25, -18.0), (0.6, 12.0), (1.0, 12.0)]),
            },
            Gait::MarkTime => Spec {
                cadence: 110.0,
                step: 0.0,
                duty: 0.62,
                knee_peak: 60.0,
                knee_stance: 5.0,
                lean: 0.0,
                arm_swing: 12.0,
                elbow: 20.0,
                heel_strike: 0.0,
                toe_off: 10.0,
                swing_ankle: None,
            },
            _ => Spec {
                cadence: 116.0,
                step: 0.68,
                duty: 0.58,
                knee_peak: 76.0,
                knee_stance: 10.0,
                lean: 0.0,
                arm_swing: 18.0,
                elbow: 18.0,
                heel_strike: 10.0,
                toe_off: 25.0,
                swing_ankle: Some(WALK_SWING_ANKLE),
            },
        }
    }
}

/// How a person's walk changes with speed (for the reference leg): cadence ≈ `CADENCE_AT_1`·v^`EXPONENT`
/// steps/min at v m/s — about 100 at 1.0 m/s, 114 at 1.4 and 125 at 1.8 — the step length
/// making up the rest, so both grow with speed as they do in people.
pub const WALK_CADENCE_AT_1: f32 = 100.0;
pub const WALK_CADENCE_EXPONENT: f32 = 0.38;

impl Spec {
    /// A walk at `speed` m/s for the reference leg (0.9 m; scaled to a rig like every spec).
    pub fn walk_at(speed: f32) -> Spec {
        let v = speed.max(0.1);
        let cadence = WALK_CADENCE_AT_1 * crate::geom::powf(v, WALK_CADENCE_EXPONENT);
        let step = v * 60.0 / cadence / super::locomotion::REFERENCE_LEG;
        Spec { cadence, step, ..Spec::of(Gait::Walk) }
    }
}

/// Options of a synthesis.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub fps: f32,
    /// Total length in seconds (start and stop steps included for walk and run).
    pub seconds: f32,
    /// Frames between two key poses (the in-betweens plus one).
    pub key_every: u32,
}

impl Default for Options {
    fn default() -> Self {
        Options { fps: 30.0, seconds: 4.0, key_every: 2 }
    }
}

pub(super) fn smooth(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

pub(super) fn min_jerk(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

/// How far a foot is from a person's (0) to a long one (1), by its length in leg lengths.
pub(super) fn long_foot(foot_len: f32, leg: f32) -> f32 {
    ((foot_len / leg.max(1e-6) - LONG_FOOT[0]) / (LONG_FOOT[1] - LONG_FOOT[0])).clamp(0.0, 1.0)
}

/// Feet from this long to this long (in leg lengths) go from a person's placement to mid-stance,
/// and from hanging from the ankle in swing to keeping their planned pitch.
const LONG_FOOT: [f32; 2] = [0.3, 0.6];

/// Foot pitch (toe up positive) about the lateral axis.
pub(super) fn pitch(p: f32) -> Quat {
    Quat::from_rotation_x(-p)
}

/// Arms hanging a little away from the body, elbows soft: the upper body of every gait.
pub(super) fn upper_body(h: &Humanoid, pose: &mut Pose, swing: [f32; 2], elbow: f32, lean: f32) {
    pose.angles[0] = Angles { bend: lean.to_radians(), ..Default::default() };
    for s in &h.spine {
        pose.angles[*s] = Angles::default();
    }
    if let Some(n) = h.neck {
        pose.angles[n] = Angles { bend: -lean.to_radians() * 0.7, ..Default::default() };
    }
    for (k, arm) in h.arms.iter().enumerate() {
        let Some(arm) = arm else { continue };
        pose.angles[arm.shoulder] = Angles { bend: swing[k].to_radians(), askew: 7f32.to_radians(), roll: 0.0 };
        if let Some(e) = arm.elbow {
            pose.angles[e] = Angles { bend: (elbow + 0.5 * swing[k].max(0.0)).to_radians(), ..Default::default() };
        }
        if let Some(w) = arm.wrist {
            pose.angles[w] = Angles::default();
        }
    }
}

/// The solver target (ankle, or heel) and sole direction for a foot whose pivot point is at
/// `pivot` (the heel when `heel_pivot`, else the toe) with the given pitch.
pub(super) fn foot_targets(h: &Humanoid, leg: &Leg, pivot: Vec3, p: f32, heel_pivot: bool) -> (Vec3, Vec3) {
    let end = leg.end_bind(&h.body);
    let base = if heel_pivot { leg.heel } else { leg.toe };
    let r = pitch(p);
    (pivot + r * (end - base), r * (leg.toe - leg.heel).normalize_or_zero())
}
