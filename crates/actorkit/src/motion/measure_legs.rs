//! Measurements of a many-legged motion, foot by foot: the slip of each stance, the duty factor
//! and the footfall phase of each foot over the steady middle of the motion, speed and sink.
//!
//! As for a biped (`measure`): a foot is down while it is within the stance height of the ground
//! (the lowest foot of the motion's first frame); its slip is the horizontal path it travels while
//! down. Steady: the middle half of the frames (setting off and stopping left out). Phase: when a
//! foot sets down, as a share of the stride, after the first leg does (averaged over the strides).

use super::legged::Legged;
use super::locomotion::stance_height;
use crate::pose::Pose;
use glam::Vec3;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct LegsReport {
    /// Per foot: the worst slip of its stances (cm) and how many stances it had.
    pub slip_cm: Vec<f32>,
    pub stances: Vec<usize>,
    pub max_slip_cm: f32,
    /// Per foot over the steady middle: share of the time down, and phase of setting down.
    pub duty: Vec<f32>,
    pub phase: Vec<f32>,
    /// Strides per second of the first leg over the steady middle (0 without two set-downs).
    pub stride_hz: f32,
    pub speed_mps: f32,
    /// Deepest a foot goes below the ground (cm).
    pub sink_cm: f32,
}

impl LegsReport {
    pub fn to_json(&self, names: &[String], violations: usize) -> serde_json::Value {
        let round = |v: f32| (v as f64 * 100.0).round() / 100.0;
        let feet: Vec<serde_json::Value> = (0..self.slip_cm.len())
            .map(|k| {
                serde_json::json!({
                    "leg": names.get(k),
                    "stances": self.stances[k],
                    "worst_slip_cm": round(self.slip_cm[k]),
                    "duty": round(self.duty[k]),
                    "phase": round(self.phase[k]),
                })
            })
            .collect();
        serde_json::json!({
            "feet": feet,
            "max_slip_cm": round(self.max_slip_cm),
            "stride_hz": round(self.stride_hz),
            "speed_mps": round(self.speed_mps),
            "sink_cm": round(self.sink_cm),
            "limit_violations": violations,
        })
    }
}

/// Measures baked poses of a many-legged body at `fps`.
pub fn measure(g: &Legged, poses: &[Pose], fps: f32) -> LegsReport {
    let feet: Vec<Vec<Vec3>> = poses.iter().map(|p| g.feet(p)).collect();
    let roots: Vec<Vec3> = poses.iter().map(|p| p.root).collect();
    measure_feet(&feet, &roots, fps, g.leg_length)
}

/// [`measure`] from foot and root positions per frame.
pub fn measure_feet(feet: &[Vec<Vec3>], roots: &[Vec3], fps: f32, leg: f32) -> LegsReport {
    let (frames, n) = (feet.len(), feet.first().map_or(0, |f| f.len()));
    let mut r = LegsReport::default();
    if frames == 0 || n == 0 {
        return r;
    }
    let ground = feet[0].iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let band = stance_height(leg);
    let deepest = feet.iter().flatten().map(|p| p.y).fold(f32::INFINITY, f32::min);
    r.sink_cm = ((ground - deepest) * 100.0).max(0.0);
    let down = |f: usize, k: usize| feet[f][k].y <= ground + band;
    let (a, b) = (frames / 4, (3 * frames / 4).max(frames / 4 + 1).min(frames));
    let mut set_downs: Vec<Vec<usize>> = vec![Vec::new(); n];
    for k in 0..n {
        let (mut worst, mut path, mut count) = (0.0f32, 0.0f32, 0usize);
        for f in 0..frames {
            if !down(f, k) {
                path = 0.0;
                continue;
            }
            if f == 0 || !down(f - 1, k) {
                count += 1;
                path = 0.0;
                if f > 0 && (a..b).contains(&f) {
                    set_downs[k].push(f);
                }
            } else {
                let d = feet[f][k] - feet[f - 1][k];
                path += Vec3::new(d.x, 0.0, d.z).length();
            }
            worst = worst.max(path);
        }
        r.slip_cm.push(worst * 100.0);
        r.stances.push(count);
        r.duty.push((a..b).filter(|&f| down(f, k)).count() as f32 / (b - a) as f32);
    }
    r.max_slip_cm = r.slip_cm.iter().copied().fold(0.0, f32::max);
    // Stride period from the first leg's set-downs; every foot's phase after the first leg's.
    let first = &set_downs[0];
    let period =
        if first.len() >= 2 { (first[first.len() - 1] - first[0]) as f32 / (first.len() - 1) as f32 } else { 0.0 };
    r.stride_hz = if period > 0.0 { fps / period } else { 0.0 };
    // The circular mean over every set-down in the window: one frame is a large share of a short
    // stride, and averaging takes that rounding out.
    let tau = std::f32::consts::TAU;
    r.phase = (0..n)
        .map(|k| match first.first() {
            Some(&f0) if period > 0.0 && !set_downs[k].is_empty() => {
                let (c, s) = set_downs[k].iter().fold((0.0, 0.0), |(c, s), &fk| {
                    let a = tau * (fk as f32 - f0 as f32) / period;
                    (c + crate::geom::cos(a), s + crate::geom::sin(a))
                });
                (crate::geom::atan2(s, c) / tau).rem_euclid(1.0)
            }
            _ => 0.0,
        })
        .collect();
    if b > a + 1 {
        let d = roots[b - 1] - roots[a];
        r.speed_mps = Vec3::new(d.x, 0.0, d.z).length() * fps / (b - 1 - a) as f32;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trotting_pair_reads_its_duty_phase_and_slip() {
        // Two feet, 40-frame strides: foot 0 down for frames 0..18 of each stride, foot 1 half a
        // stride later; foot 1 slides 1 mm a frame while down; the root moves 1 cm a frame.
        let frames = 200;
        let mut feet = Vec::new();
        for f in 0..frames {
            let down0 = f % 40 < 18;
            let down1 = (f + 20) % 40 < 18;
            let y = |d: bool| if d { 0.0 } else { 0.05 };
            feet.push(vec![Vec3::new(0.0, y(down0), 0.0), Vec3::new(0.3, y(down1), f as f32 * 0.001)]);
        }
        let roots: Vec<Vec3> = (0..frames).map(|f| Vec3::new(0.0, 0.5, f as f32 * 0.01)).collect();
        let r = measure_feet(&feet, &roots, 30.0, 0.5);
        assert!((r.duty[0] - 0.45).abs() < 0.02 && (r.duty[1] - 0.45).abs() < 0.02, "{:?}", r.duty);
        assert!((r.phase[1] - 0.5).abs() < 0.01, "{:?}", r.phase);
        assert!((r.stride_hz - 0.75).abs() < 1e-3, "{}", r.stride_hz);
        assert!(r.slip_cm[0] < 1e-4 && (r.slip_cm[1] - 1.7).abs() < 1e-3, "{:?}", r.slip_cm);
        assert!((r.speed_mps - 0.3).abs() < 1e-3, "{}", r.speed_mps);
    }
}
