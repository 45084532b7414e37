//! One stretch of a path-point schedule: the entry it arrives at, its action, times and arc
//! lengths, the gait its speed takes, and its speed profile (ramps from and to rest).

use super::format::Action;

/// A path segment as scheduled.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Index of the path entry this segment arrives at.
    pub entry: usize,
    pub action: Action,
    pub start: f32,
    pub end: f32,
    /// Arc length at the start and end.
    pub s0: f32,
    pub s1: f32,
    /// Average speed (length over time).
    pub speed: f32,
    /// The gait that makes this speed: walk, run, or a blend.
    pub gait: String,
    /// Whether the segment sets off from rest and comes to rest (start and stop steps).
    pub ramp: [bool; 2],
    /// Cruising speed and the acceleration of the ramps (the average when there are none).
    pub peak: f32,
    pub accel: f32,
    /// The scene clip played over this segment (its index in `Scene::clip_names`); the action
    /// is then a walk (along the segment) or a stand (in place), for the path's geometry.
    pub clip: Option<usize>,
}

impl Segment {
    /// Distance from the segment's start and speed, `tau` seconds into it: speed ramps up from rest
    /// and down to rest at `accel` where the segment starts or ends standing, cruising between,
    /// so the actor still covers the segment in its time.
    pub fn progress(&self, tau: f32) -> (f32, f32) {
        let (len, dur) = (self.s1 - self.s0, self.end - self.start);
        let tau = tau.clamp(0.0, dur);
        let (v, a) = (self.peak, self.accel);
        if a <= 0.0 || v <= 0.0 {
            return (len * tau / dur.max(1e-9), self.speed);
        }
        let up = if self.ramp[0] { v / a } else { 0.0 };
        let down = if self.ramp[1] { v / a } else { 0.0 };
        if tau < up {
            (0.5 * a * tau * tau, a * tau)
        } else if tau > dur - down {
            let r = dur - tau;
            (len - 0.5 * a * r * r, a * r)
        } else {
            (0.5 * v * up + v * (tau - up), v)
        }
    }
}
