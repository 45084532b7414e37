//! Clips: key frames of anatomical angles, sampled at any (fractional) frame.
//!
//! A key holds the root's position and every joint's angles. Between keys a and b the pose at
//! frame i is, per axis, `P(i) = P(a) + (P(b) − P(a))·(i − a)/(b − a)` (linear, the paper's Eq. 2),
//! or the quaternion slerp of the two joint rotations, or a monotone cubic (Fritsch–Carlson) through
//! all keys, which never overshoots the keys it passes and so never leaves the limits they keep.
//! Every sample is clamped into the joint limits all the same.

use crate::pose::{Body, Pose};
use crate::rig::anatomy::{Angles, Axis};
use glam::Vec3;

/// The longest motion any stage makes or reads (frames): an hour at 30 frames/s. Lengths come
/// from users and files, and every frame costs a pose, so they are checked against it first.
pub const MAX_FRAMES: u32 = 108_000;

/// An error unless `seconds` at `fps` stays within [`MAX_FRAMES`].
pub fn check_length(seconds: f32, fps: f32) -> crate::Result<()> {
    let frames = seconds as f64 * fps as f64;
    if frames.is_finite() && frames <= MAX_FRAMES as f64 {
        return Ok(());
    }
    Err(crate::Error::Input(format!(
        "{seconds} s at {fps} frames/s is {frames:.0} frames; the most is {MAX_FRAMES} (an hour at 30 frames/s)"
    )))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interp {
    #[default]
    Linear,
    Slerp,
    Cubic,
}

impl Interp {
    pub fn parse(s: &str) -> Option<Interp> {
        match s {
            "linear" => Some(Interp::Linear),
            "slerp" => Some(Interp::Slerp),
            "cubic" => Some(Interp::Cubic),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Interp::Linear => "linear",
            Interp::Slerp => "slerp",
            Interp::Cubic => "cubic",
        }
    }
}

/// Which feet are planted: one bit per foot — a biped's 0 = left, 1 = right; a many-legged
/// body's in the order of its legs. At most [`Feet::MAX`] feet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize, serde::Deserialize)]
pub struct Feet(pub u32);

impl Feet {
    pub const MAX: usize = 32;
    pub const NONE: Feet = Feet(0);
    /// All of the first `n` feet.
    pub fn all(n: usize) -> Feet {
        Feet(if n >= Feet::MAX { u32::MAX } else { (1u32 << n) - 1 })
    }
    pub fn has(self, k: usize) -> bool {
        k < Feet::MAX && self.0 & (1 << k) != 0
    }
    pub fn with(self, k: usize, down: bool) -> Feet {
        if k >= Feet::MAX {
            return self;
        }
        Feet(if down { self.0 | 1 << k } else { self.0 & !(1 << k) })
    }
    pub fn and(self, other: Feet) -> Feet {
        Feet(self.0 & other.0)
    }
    pub fn count(self) -> usize {
        self.0.count_ones() as usize
    }
    /// A biped's two feet.
    pub fn pair(self) -> [bool; 2] {
        [self.has(0), self.has(1)]
    }
    /// The first `n` feet as booleans.
    pub fn to_vec(self, n: usize) -> Vec<bool> {
        (0..n).map(|k| self.has(k)).collect()
    }
}

impl<const N: usize> From<[bool; N]> for Feet {
    fn from(down: [bool; N]) -> Feet {
        down.iter().enumerate().fold(Feet::NONE, |f, (k, &d)| f.with(k, d))
    }
}

impl std::ops::Index<usize> for Feet {
    type Output = bool;
    fn index(&self, k: usize) -> &bool {
        if self.has(k) {
            &true
        } else {
            &false
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    pub frame: u32,
    pub pose: Pose,
    /// Which feet are planted at this key. Generated gaits set it; a frame between two keys is
    /// planted when both keys say so.
    pub contact: Feet,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    pub name: String,
    pub fps: f32,
    pub interp: Interp,
    /// Sorted by frame, no two on one frame.
    pub keys: Vec<Key>,
    /// Whether the root's travel comes from the planted feet (gaits) rather than the keys.
    pub planted: bool,
}

impl Clip {
    pub fn new(name: &str, fps: f32) -> Clip {
        Clip { name: name.into(), fps, interp: Interp::Linear, keys: Vec::new(), planted: false }
    }

    /// Frames the clip spans: 0 ..= last key.
    pub fn last_frame(&self) -> u32 {
        self.keys.last().map(|k| k.frame).unwrap_or(0)
    }

    pub fn duration(&self) -> f32 {
        self.last_frame() as f32 / self.fps
    }

    /// Index of the key at `frame`, if any.
    pub fn key_at(&self, frame: u32) -> Option<usize> {
        self.keys.binary_search_by_key(&frame, |k| k.frame).ok()
    }

    /// The keys around `f`: (a, b, t) with t ∈ [0, 1] the fraction of the way from a to b.
    fn segment(&self, f: f32) -> (usize, usize, f32) {
        let n = self.keys.len();
        if n == 1 || f <= self.keys[0].frame as f32 {
            return (0, 0, 0.0);
        }
        if f >= self.keys[n - 1].frame as f32 {
            return (n - 1, n - 1, 0.0);
        }
        let b = self.keys.partition_point(|k| (k.frame as f32) <= f);
        let a = b - 1;
        let (fa, fb) = (self.keys[a].frame as f32, self.keys[b].frame as f32);
        (a, b, (f - fa) / (fb - fa))
    }

    /// Whether each foot is planted at frame `f` (both surrounding keys planted).
    pub fn contact(&self, f: f32) -> Feet {
        if self.keys.is_empty() {
            return Feet::NONE;
        }
        let (a, b, _) = self.segment(f);
        self.keys[a].contact.and(self.keys[b].contact)
    }

    /// Which feet are planted at whole frame `f`: as its key says where it has one, else as
    /// [`Clip::contact`].
    pub fn contact_at(&self, f: u32) -> Feet {
        self.key_at(f).map(|k| self.keys[k].contact).unwrap_or_else(|| self.contact(f as f32))
    }

    /// The pose at frame `f` (fractional frames allowed), clamped into the limits.
    pub fn sample(&self, body: &Body, f: f32) -> Pose {
        assert!(!self.keys.is_empty(), "a clip to sample has keys");
        let (a, b, t) = self.segment(f);
        let (ka, kb) = (&self.keys[a], &self.keys[b]);
        let mut pose = match self.interp {
            Interp::Linear => Pose {
                root: ka.pose.root.lerp(kb.pose.root, t),
                angles: ka.pose.angles.iter().zip(&kb.pose.angles).map(|(x, y)| x.lerp(*y, t)).collect(),
            },
            Interp::Slerp => Pose {
                root: ka.pose.root.lerp(kb.pose.root, t),
                angles: (0..body.len())
                    .map(|j| {
                        let fr = &body.frames[j];
                        let q = fr.rotation(ka.pose.angles[j]).slerp(fr.rotation(kb.pose.angles[j]), t);
                        // Near a swing's singular pose, keep the linear angles rather than flip.
                        let s = fr.angles_of(fr.roll, q);
                        let lin = ka.pose.angles[j].lerp(kb.pose.angles[j], t);
                        if (s.bend - lin.bend).abs() + (s.askew - lin.askew).abs() > 1.0 {
                            lin
                        } else {
                            s
                        }
                    })
                    .collect(),
            },
            Interp::Cubic => self.cubic(a, b, t),
        };
        if a == b {
            pose = ka.pose.clone();
        }
        body.clamp(&pose).0
    }

    /// Monotone cubic Hermite (Fritsch–Carlson) through the keys, per axis and per root coordinate.
    fn cubic(&self, a: usize, b: usize, t: f32) -> Pose {
        let frames: Vec<f32> = self.keys.iter().map(|k| k.frame as f32).collect();
        let h = frames[b] - frames[a];
        let eval = |value: &dyn Fn(usize) -> f32| -> f32 {
            let slope = |i: usize| (value(i + 1) - value(i)) / (frames[i + 1] - frames[i]);
            let tangent = |i: usize| -> f32 {
                let n = frames.len();
                if i == 0 || i == n - 1 {
                    return 0.0; // ease in and out of the first and last key
                }
                let (d0, d1) = (slope(i - 1), slope(i));
                if d0 * d1 <= 0.0 {
                    0.0
                } else {
                    // Weighted harmonic mean: monotone and never overshoots.
                    let (h0, h1) = (frames[i] - frames[i - 1], frames[i + 1] - frames[i]);
                    let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                    (w1 + w2) / (w1 / d0 + w2 / d1)
                }
            };
            let (p0, p1, m0, m1) = (value(a), value(b), tangent(a) * h, tangent(b) * h);
            let (t2, t3) = (t * t, t * t * t);
            (2.0 * t3 - 3.0 * t2 + 1.0) * p0 + (t3 - 2.0 * t2 + t) * m0 + (-2.0 * t3 + 3.0 * t2) * p1 + (t3 - t2) * m1
        };
        let joints = self.keys[0].pose.angles.len();
        let angles = (0..joints)
            .map(|j| {
                let mut out = Angles::default();
                for axis in Axis::ALL {
                    out.set(axis, eval(&|i| self.keys[i].pose.angles[j].get(axis)));
                }
                out
            })
            .collect();
        let root = Vec3::new(
            eval(&|i| self.keys[i].pose.root.x),
            eval(&|i| self.keys[i].pose.root.y),
            eval(&|i| self.keys[i].pose.root.z),
        );
        Pose { root, angles }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn feet_hold_any_number_of_feet_and_index_like_an_array() {
        let f = Feet::from([true, false, true]);
        assert_eq!((f[0], f[1], f[2], f[3]), (true, false, true, false));
        assert_eq!((f.count(), f.to_vec(4)), (2, vec![true, false, true, false]));
        assert_eq!(f.and(Feet::all(2)), Feet::from([true, false]));
        assert_eq!(Feet::all(32).count(), 32);
        assert_eq!(Feet::NONE.with(40, true), Feet::NONE, "past the last foot: nothing");
    }

    use super::*;
    use crate::import::{import, Format};

    fn body() -> Body {
        let m = import(Format::Tds, &crate::mannequin::tds_bytes(), &|_| None).unwrap();
        Body::new(&crate::rig::rig(&m, &Default::default()).unwrap())
    }

    fn two_keys(b: &Body) -> Clip {
        let mut c = Clip::new("t", 30.0);
        let knee = b.find("knee_l").unwrap();
        let mut p0 = b.rest_pose();
        p0.angles[knee].bend = 10f32.to_radians();
        let mut p1 = p0.clone();
        p1.angles[knee].bend = 70f32.to_radians();
        p1.root += Vec3::new(0.0, 0.0, 1.2);
        c.keys.push(Key { frame: 10, pose: p0, contact: Feet::NONE });
        c.keys.push(Key { frame: 40, pose: p1, contact: Feet::NONE });
        c
    }

    #[test]
    fn linear_is_equation_two() {
        let b = body();
        let c = two_keys(&b);
        let knee = b.find("knee_l").unwrap();
        // Frame 20 is a third of the way from 10 to 40: 10 + 60/3 = 30°, root 0.4 m further.
        let p = c.sample(&b, 20.0);
        assert!((p.angles[knee].bend.to_degrees() - 30.0).abs() < 1e-4);
        assert!((p.root.z - c.keys[0].pose.root.z - 0.4).abs() < 1e-5);
        // Before the first key and after the last, the pose holds.
        assert_eq!(c.sample(&b, 0.0), b.clamp(&c.keys[0].pose).0);
        assert_eq!(c.sample(&b, 99.0), b.clamp(&c.keys[1].pose).0);
        let p = c.sample(&b, 32.5);
        assert!((p.angles[knee].bend.to_degrees() - 55.0).abs() < 1e-4);
    }

    #[test]
    fn slerp_of_one_axis_matches_linear_and_cubic_does_not_overshoot() {
        let b = body();
        let mut c = two_keys(&b);
        let knee = b.find("knee_l").unwrap();
        c.interp = Interp::Slerp;
        assert!((c.sample(&b, 20.0).angles[knee].bend.to_degrees() - 30.0).abs() < 1e-3);
        c.interp = Interp::Cubic;
        let mut third = c.keys[1].clone();
        third.frame = 50;
        third.pose.angles[knee].bend = 130f32.to_radians();
        c.keys.push(third);
        let mut prev = 0.0;
        for f in 10..=50 {
            let v = c.sample(&b, f as f32).angles[knee].bend.to_degrees();
            assert!(v >= prev - 1e-4, "monotone keys give a monotone curve: {v} after {prev} at {f}");
            assert!((10.0 - 1e-3..=130.0 + 1e-3).contains(&v));
            prev = v;
        }
        assert!((c.sample(&b, 40.0).angles[knee].bend.to_degrees() - 70.0).abs() < 1e-3, "passes through keys");
    }

    #[test]
    fn samples_stay_inside_the_limits() {
        let b = body();
        let mut c = two_keys(&b);
        let knee = b.find("knee_l").unwrap();
        c.keys[1].pose.angles[knee].bend = 200f32.to_radians(); // an out-of-range key
        for interp in [Interp::Linear, Interp::Slerp, Interp::Cubic] {
            c.interp = interp;
            for f in 0..50 {
                let p = c.sample(&b, f as f32);
                assert!(p.angles[knee].bend.to_degrees() <= 135.0 + 1e-3, "{interp:?} at {f}");
            }
        }
    }
}
