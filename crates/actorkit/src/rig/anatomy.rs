//! Joint kinds, anatomical frames, rest angles and limits.
//!
//! Every joint turns about three axes fixed in its parent's *neutral* frame (standing, arms hanging,
//! feet forward): bend (front/back), askew (left/right) and roll (about the bone). A joint's
//! rotation from neutral is the bend and askew swings (in an order per kind, see
//! [`Frame::bend_first`]) then roll about the bone. The bind pose of a model is some set of
//! these angles — the rest angles (a T-pose shoulder is ≈ 90° askew) — so the limit table means the
//! same thing on any model.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    Root,
    Neck,
    Waist,
    Shoulder,
    Elbow,
    Wrist,
    Hip,
    Knee,
    Ankle,
    Generic,
}

impl JointKind {
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Root => "root",
            JointKind::Neck => "neck",
            JointKind::Waist => "waist",
            JointKind::Shoulder => "shoulder",
            JointKind::Elbow => "elbow",
            JointKind::Wrist => "wrist",
            JointKind::Hip => "hip",
            JointKind::Knee => "knee",
            JointKind::Ankle => "ankle",
            JointKind::Generic => "generic",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Left,
    Right,
    Center,
}

impl Side {
    /// +1 for left and center, −1 for right: mirrors the askew and roll axes.
    pub fn sign(self) -> f32 {
        if self == Side::Right {
            -1.0
        } else {
            1.0
        }
    }
}

/// Limits of one joint kind in degrees; `None` = locked axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bend: Option<[f32; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub askew: Option<[f32; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll: Option<[f32; 2]>,
    /// The bend value that means "neutral" (90 for the ankle's absolute angle, else 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub bend_zero: f32,
}

fn is_zero(v: &f32) -> bool {
    *v == 0.0
}

/// Which of a joint's three axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    Bend,
    Askew,
    Roll,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::Bend, Axis::Askew, Axis::Roll];
    pub fn as_str(self) -> &'static str {
        match self {
            Axis::Bend => "bend",
            Axis::Askew => "askew",
            Axis::Roll => "roll",
        }
    }
}

impl Limits {
    /// The range of an axis in radians relative to neutral; a locked axis is [0, 0].
    pub fn range(&self, axis: Axis) -> [f32; 2] {
        let (r, zero) = match axis {
            Axis::Bend => (self.bend, self.bend_zero),
            Axis::Askew => (self.askew, 0.0),
            Axis::Roll => (self.roll, 0.0),
        };
        match r {
            Some([lo, hi]) => [(lo - zero).to_radians(), (hi - zero).to_radians()],
            None => [0.0, 0.0],
        }
    }

    /// Clamps angles into the limits; returns the clamped angles and the axes that moved.
    pub fn clamp(&self, a: Angles) -> (Angles, Vec<Axis>) {
        let mut out = a;
        let mut moved = Vec::new();
        for axis in Axis::ALL {
            let [lo, hi] = self.range(axis);
            let v = out.get(axis);
            let c = v.clamp(lo, hi);
            if (c - v).abs() > 1e-6 {
                moved.push(axis);
            }
            out.set(axis, c);
        }
        (out, moved)
    }

    /// How far (radians) the angles lie outside the limits, at the worst axis (0 inside).
    pub fn excess(&self, a: Angles) -> f32 {
        Axis::ALL
            .iter()
            .map(|&axis| {
                let [lo, hi] = self.range(axis);
                let v = a.get(axis);
                (lo - v).max(v - hi).max(0.0)
            })
            .fold(0.0, f32::max)
    }
}

impl Angles {
    pub fn get(&self, axis: Axis) -> f32 {
        match axis {
            Axis::Bend => self.bend,
            Axis::Askew => self.askew,
            Axis::Roll => self.roll,
        }
    }
    pub fn set(&mut self, axis: Axis, v: f32) {
        match axis {
            Axis::Bend => self.bend = v,
            Axis::Askew => self.askew = v,
            Axis::Roll => self.roll = v,
        }
    }
    /// Per-axis linear interpolation (the paper's Eq. 2).
    pub fn lerp(self, b: Angles, t: f32) -> Angles {
        Angles {
            bend: self.bend + (b.bend - self.bend) * t,
            askew: self.askew + (b.askew - self.askew) * t,
            roll: self.roll + (b.roll - self.roll) * t,
        }
    }
}

/// A limit table keyed by joint kind, loaded from JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    pub name: String,
    pub source: String,
    pub kinds: BTreeMap<JointKind, Limits>,
}

const HUMAN: &str = include_str!("../../data/limits-gb10000.json");
const QUADRUPED: &str = include_str!("../../data/limits-quadruped.json");
const INSECT: &str = include_str!("../../data/limits-insect.json");
const SPIDER: &str = include_str!("../../data/limits-spider.json");
const BIRD: &str = include_str!("../../data/limits-bird.json");

impl Profile {
    /// The human table of GB 10000-88 (via the paper).
    pub fn human() -> Profile {
        Profile::from_json(HUMAN).expect("the bundled limit table is valid")
    }
    /// The bundled table for a body plan: human for humanoids (and bodies without legs), bird
    /// for other bipeds, dog-like for quadrupeds, insect for six legs (and other counts), spider
    /// for eight.
    pub fn for_plan(plan: crate::rig::BodyPlan, humanoid: bool) -> Profile {
        use crate::rig::BodyPlan::*;
        let text = match plan {
            Biped if !humanoid => BIRD,
            Biped | None => HUMAN,
            Quadruped => QUADRUPED,
            Hexapod | Multiped => INSECT,
            Octopod => SPIDER,
        };
        Profile::from_json(text).expect("the bundled limit tables are valid")
    }
    pub fn from_json(text: &str) -> crate::Result<Profile> {
        let p: Profile = serde_json::from_str(text).map_err(|e| crate::Error::Input(format!("limit profile: {e}")))?;
        for (k, l) in &p.kinds {
            for (axis, r) in [("bend", l.bend), ("askew", l.askew), ("roll", l.roll)] {
                if let Some([lo, hi]) = r {
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(crate::Error::Input(format!(
                            "limit profile: {}.{axis} must be [min, max] with min ≤ max",
                            k.as_str()
                        )));
                    }
                }
            }
        }
        Ok(p)
    }
    /// Limits for a kind; kinds the profile lacks fall back to its `generic` entry, then to free.
    pub fn limits(&self, kind: JointKind) -> Limits {
        let free = Limits {
            bend: Some([-180.0, 180.0]),
            askew: Some([-180.0, 180.0]),
            roll: Some([-180.0, 180.0]),
            bend_zero: 0.0,
        };
        self.kinds.get(&kind).or_else(|| self.kinds.get(&JointKind::Generic)).copied().unwrap_or(free)
    }
}

/// A joint's three axes in its parent's neutral frame (unit, mutually perpendicular).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    pub bend: Vec3,
    pub askew: Vec3,
    /// The bone's neutral direction; roll turns about it.
    pub roll: Vec3,
    /// Order of the two swings: `true` = R(bend)·R(askew) (hinges, and joints whose askew is
    /// small: a 90° elbow is no singularity), `false` = R(askew)·R(bend) (ball joints: a T-pose
    /// arm at 90° askew is none either).
    pub bend_first: bool,
}

/// Anatomical angles in radians, relative to neutral (no `bend_zero` offset).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Angles {
    pub bend: f32,
    pub askew: f32,
    pub roll: f32,
}

impl Frame {
    /// The neutral frame of a humanoid joint kind; for `Root` and `Generic`, a frame built around
    /// `bind_dir` (the bone as modelled), so that the bind pose is neutral.
    /// Signs: positive bend is flexion (arm/thigh forward, shank back, head forward, toes down);
    /// positive askew moves a limb away from the midline, and tilts head or trunk to the left.
    pub fn neutral(kind: JointKind, side: Side, bind_dir: Vec3) -> Frame {
        let s = side.sign();
        let (bend, askew, roll) = match kind {
            JointKind::Neck => (Vec3::X, -Vec3::Z, Vec3::Y),
            JointKind::Waist => (-Vec3::X, -Vec3::Z, -Vec3::Y),
            JointKind::Shoulder | JointKind::Elbow | JointKind::Wrist | JointKind::Hip => {
                (-Vec3::X, Vec3::Z * s, -Vec3::Y * s)
            }
            JointKind::Knee => (Vec3::X, Vec3::Z * s, -Vec3::Y * s),
            JointKind::Ankle => (Vec3::X, Vec3::Y * s, Vec3::Z * s),
            JointKind::Root | JointKind::Generic => {
                let d = bind_dir.try_normalize().unwrap_or(Vec3::Y);
                let seed = if d.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
                let b = (seed - d * seed.dot(d)).normalize();
                (b, d.cross(b), d)
            }
        };
        let bend_first = matches!(kind, JointKind::Elbow | JointKind::Knee | JointKind::Wrist | JointKind::Ankle);
        Frame { bend, askew, roll, bend_first }
    }

    /// This frame turned (by the shortest arc) so that its neutral bone is `bind_dir`: the
    /// bone as modelled is neutral, the axes keep their senses.
    pub fn as_modelled(self, kind: JointKind, side: Side, bind_dir: Vec3) -> Frame {
        let Some(d) = bind_dir.try_normalize() else { return self };
        let q = Quat::from_rotation_arc(self.bone(kind, side), d);
        Frame { bend: q * self.bend, askew: q * self.askew, roll: q * self.roll, bend_first: self.bend_first }
    }

    /// The bone's neutral direction (roll axis without the mirror sign).
    pub fn bone(&self, kind: JointKind, side: Side) -> Vec3 {
        match kind {
            JointKind::Root | JointKind::Generic | JointKind::Neck | JointKind::Waist => self.roll,
            _ => self.roll * side.sign(),
        }
    }

    /// Rotation from neutral for the given angles: the two swings in the frame's order, then
    /// roll about the bone. A T-pose arm swept back 25° reads as 25° of extension at 90° askew.
    pub fn rotation(&self, a: Angles) -> Quat {
        let (b, s) = (Quat::from_axis_angle(self.bend, a.bend), Quat::from_axis_angle(self.askew, a.askew));
        let swing = if self.bend_first { b * s } else { s * b };
        swing * Quat::from_axis_angle(self.roll, a.roll)
    }

    /// The bend and askew (roll 0) that turn the neutral bone `n` onto direction `v` (both in the
    /// parent's neutral frame). The outer swing's axis keeps the inner swing's component: for
    /// R(bend)·R(askew), σ = (askew × n)·bend, sin askew = σ (v·bend), bend = atan2(v·(bend × n), v·n);
    /// for R(askew)·R(bend) the same with the axes exchanged.
    pub fn angles_to(&self, n: Vec3, v: Vec3) -> Angles {
        let v = v.try_normalize().unwrap_or(n);
        let (outer, inner) = if self.bend_first { (self.bend, self.askew) } else { (self.askew, self.bend) };
        let sigma = inner.cross(n).dot(outer).signum();
        let a_inner = crate::geom::asin((sigma * v.dot(outer)).clamp(-1.0, 1.0));
        // At ±90° of the inner swing the bone lies along the outer axis and any outer angle gives
        // the same direction: call it 0 rather than let rounding pick one.
        let a_outer =
            if crate::geom::cos(a_inner) < 1e-4 { 0.0 } else { crate::geom::atan2(v.dot(outer.cross(n)), v.dot(n)) };
        let (bend, askew) = if self.bend_first { (a_outer, a_inner) } else { (a_inner, a_outer) };
        Angles { bend, askew, roll: 0.0 }
    }

    /// The angles of a rotation from neutral (inverse of [`Frame::rotation`]): the swing that
    /// carries the neutral bone `n` where `q` carries it, then the twist left about the bone.
    pub fn angles_of(&self, n: Vec3, q: Quat) -> Angles {
        let mut a = self.angles_to(n, q * n);
        let swing = self.rotation(a);
        let twist = swing.inverse() * q;
        let axis = self.roll.normalize_or_zero();
        a.roll = 2.0 * crate::geom::atan2(glam::Vec3::new(twist.x, twist.y, twist.z).dot(axis), twist.w);
        if a.roll > std::f32::consts::PI {
            a.roll -= std::f32::consts::TAU;
        } else if a.roll < -std::f32::consts::PI {
            a.roll += std::f32::consts::TAU;
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-4
    }

    #[test]
    fn a_t_pose_shoulder_is_ninety_degrees_askew() {
        for (side, dir) in [(Side::Left, Vec3::X), (Side::Right, -Vec3::X)] {
            let f = Frame::neutral(JointKind::Shoulder, side, dir);
            let a = f.angles_to(f.bone(JointKind::Shoulder, side), dir);
            assert!(close(a.askew.to_degrees(), 90.0), "{side:?} {a:?}");
            assert!(close(a.bend.to_degrees(), 0.0));
            // And the rotation of those angles really takes the neutral bone onto the T-pose arm.
            let r = f.rotation(a) * f.bone(JointKind::Shoulder, side);
            assert!(r.distance(dir) < 1e-5, "{r}");
        }
    }

    #[test]
    fn flexion_signs_follow_the_body() {
        // Arm raised forward (+Z) is positive shoulder bend; shank kicked back (−Z) is positive knee bend.
        let f = Frame::neutral(JointKind::Shoulder, Side::Left, Vec3::NEG_Y);
        assert!(close(f.angles_to(-Vec3::Y, Vec3::Z).bend.to_degrees(), 90.0));
        let k = Frame::neutral(JointKind::Knee, Side::Right, Vec3::NEG_Y);
        assert!(close(k.angles_to(-Vec3::Y, -Vec3::Z).bend.to_degrees(), 90.0));
        let n = Frame::neutral(JointKind::Neck, Side::Center, Vec3::Y);
        let r = n.rotation(Angles { bend: 0.3, ..Default::default() }) * Vec3::Y;
        assert!(r.z > 0.0, "head bends forward: {r}");
        // Toes down is positive ankle bend.
        let a = Frame::neutral(JointKind::Ankle, Side::Left, Vec3::Z);
        let r = a.rotation(Angles { bend: 0.3, ..Default::default() }) * Vec3::Z;
        assert!(r.y < 0.0, "{r}");
    }

    #[test]
    fn each_body_plan_gets_its_bundled_table() {
        use crate::rig::BodyPlan;
        let name = |plan, humanoid| Profile::for_plan(plan, humanoid).name;
        assert_eq!(name(BodyPlan::Biped, true), "human (GB 10000-88)");
        assert_eq!(name(BodyPlan::Biped, false), "bird (two legs, wings)");
        assert_eq!(name(BodyPlan::Quadruped, false), "quadruped (dog-like)");
        assert_eq!(name(BodyPlan::Hexapod, false), "insect (six legs)");
        assert_eq!(name(BodyPlan::Octopod, false), "spider (eight legs)");
        assert_eq!(name(BodyPlan::Multiped, false), "insect (six legs)");
        // A bird's knee folds the leg up against the body; a dog's stifle bends 90° past standing.
        assert_eq!(Profile::for_plan(BodyPlan::Biped, false).limits(JointKind::Knee).bend, Some([0.0, 170.0]));
        assert_eq!(Profile::for_plan(BodyPlan::Quadruped, false).limits(JointKind::Knee).bend, Some([-25.0, 90.0]));
    }

    #[test]
    fn the_human_table_is_the_papers() {
        let p = Profile::human();
        assert_eq!(p.limits(JointKind::Knee).bend, Some([0.0, 135.0]));
        assert_eq!(p.limits(JointKind::Knee).askew, None);
        assert_eq!(p.limits(JointKind::Ankle).bend_zero, 90.0);
        assert_eq!(p.limits(JointKind::Shoulder).askew, Some([-45.0, 180.0]));
        assert_eq!(p.limits(JointKind::Wrist).roll, Some([-20.0, 30.0]));
        assert!(Profile::from_json(r#"{"name":"x","source":"y","kinds":{"knee":{"bend":[10,0]}}}"#).is_err());
        assert!(Profile::from_json(r#"{"name":"x","source":"y","kinds":{},"extra":1}"#).is_err());
    }
}
