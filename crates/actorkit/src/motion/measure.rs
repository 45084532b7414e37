//! Measurements of a motion (`actorkit check`): per foot the horizontal slip during each stance,
//! peak knee flexion, cadence, speed, and joint-limit violations.
//!
//! Ground: the height the feet stand on — the lowest sole point of a frame, taken at its tenth
//! percentile over the motion, so one foot poking through the floor does not move the ground
//! (how deep a foot goes below it is measured too: sink). Stance: frames where the foot's lowest
//! sole point is within 2 cm of the ground. Slip: the horizontal path a sole point travels while it stays in
//! contact, the worst point of the stance — so a foot rolling heel to toe does not slip, a foot
//! sliding does. Knee flexion: the angle between thigh (hip → knee) and shank (knee → ankle).

use glam::Vec3;

/// World positions per frame of what the measurements need, for each leg (0 left, 1 right).
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub fps: f32,
    pub root: Vec<Vec3>,
    pub hip: [Vec<Vec3>; 2],
    pub knee: [Vec<Vec3>; 2],
    /// The shank's lower end (the ankle).
    pub ankle: [Vec<Vec3>; 2],
    /// Points on each sole per frame (heel and toe, or whatever the file gives).
    pub sole: [Vec<Vec<Vec3>>; 2],
}

impl Trace {
    /// Every position multiplied by `s` (another unit, another size).
    pub fn scaled(mut self, s: f32) -> Trace {
        let scale = |v: &mut Vec<Vec3>| v.iter_mut().for_each(|p| *p *= s);
        scale(&mut self.root);
        for k in 0..2 {
            scale(&mut self.hip[k]);
            scale(&mut self.knee[k]);
            scale(&mut self.ankle[k]);
            self.sole[k].iter_mut().for_each(scale);
        }
        self
    }

    /// Frames `from..=to` only.
    pub fn frames(mut self, from: usize, to: usize) -> Trace {
        fn keep<T>(v: &mut Vec<T>, from: usize, to: usize) {
            v.truncate(to.saturating_add(1));
            v.drain(..from.min(v.len()));
        }
        keep(&mut self.root, from, to);
        for k in 0..2 {
            keep(&mut self.hip[k], from, to);
            keep(&mut self.knee[k], from, to);
            keep(&mut self.ankle[k], from, to);
            keep(&mut self.sole[k], from, to);
        }
        self
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Worst slip of each stance, per foot, in cm.
    pub slip_cm: [Vec<f32>; 2],
    pub max_slip_cm: f32,
    pub knee_peak_deg: [f32; 2],
    pub cadence_spm: f32,
    pub speed_mps: f32,
    pub stances: usize,
    /// How far the deepest sole point goes below the ground (cm; 0 when none does).
    pub sink_cm: f32,
}

impl Report {
    /// The measurements as `actorkit animate --json` and the studio show them (cm, degrees, m/s).
    pub fn to_json(&self, violations: Option<usize>) -> serde_json::Value {
        let round = |v: f32| (v as f64 * 100.0).round() / 100.0;
        let slips = |k: usize| self.slip_cm[k].iter().map(|v| round(*v)).collect::<Vec<_>>();
        serde_json::json!({
            "slip_cm": {"left": slips(0), "right": slips(1), "max": round(self.max_slip_cm)},
            "knee_peak_deg": {"left": round(self.knee_peak_deg[0]), "right": round(self.knee_peak_deg[1])},
            "cadence_spm": round(self.cadence_spm),
            "speed_mps": round(self.speed_mps),
            "stances": self.stances,
            "sink_cm": round(self.sink_cm),
            "limit_violations": violations,
        })
    }
}

/// The legs' length from the first frame (hip → knee → ankle → the lowest sole point), which
/// scales the stance threshold; 0 when the track has no legs.
pub(crate) fn leg_of(t: &Trace) -> f32 {
    let (Some(h), Some(k), Some(a), Some(s)) =
        (t.hip[0].first(), t.knee[0].first(), t.ankle[0].first(), t.sole[0].first())
    else {
        return 0.0;
    };
    let low = s.iter().map(|p| p.y).fold(a.y, f32::min);
    h.distance(*k) + k.distance(*a) + (a.y - low)
}

/// The ground under a motion: the tenth percentile of each frame's lowest sole point.
pub(crate) fn ground_of(t: &Trace) -> f32 {
    let frames = t.root.len();
    let mut lows: Vec<f32> = (0..frames)
        .map(|f| t.sole.iter().flat_map(|foot| foot.get(f)).flatten().map(|p| p.y).fold(f32::INFINITY, f32::min))
        .filter(|y| y.is_finite())
        .collect();
    if lows.is_empty() {
        return 0.0;
    }
    lows.sort_by(f32::total_cmp);
    lows[lows.len() / 10]
}

pub fn measure(t: &Trace) -> Report {
    let frames = t.root.len();
    let mut r = Report::default();
    let ground = ground_of(t);
    let contact = super::locomotion::stance_height(leg_of(t));
    let deepest = t.sole.iter().flatten().flatten().map(|p| p.y).fold(f32::INFINITY, f32::min);
    r.sink_cm = ((ground - deepest) * 100.0).max(0.0);
    let mut strikes: Vec<(usize, usize)> = Vec::new(); // (frame, foot)
    for k in 0..2 {
        let low = |f: usize| t.sole[k][f].iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        let mut f = 0;
        while f < frames {
            if low(f) > ground + contact {
                f += 1;
                continue;
            }
            let start = f;
            while f < frames && low(f) <= ground + contact {
                f += 1;
            }
            // [start, f) is one stance.
            let n = t.sole[k][start].len();
            let mut worst = 0f32;
            for i in 0..n {
                let mut path = 0.0;
                for g in start + 1..f {
                    let (a, b) = (t.sole[k][g - 1][i], t.sole[k][g][i]);
                    if a.y <= ground + contact && b.y <= ground + contact {
                        path += Vec3::new(b.x - a.x, 0.0, b.z - a.z).length();
                    }
                }
                worst = worst.max(path);
            }
            r.slip_cm[k].push(worst * 100.0);
            if start > 0 {
                strikes.push((start, k));
            }
        }
        for f in 0..frames {
            let (th, sh) = (t.knee[k][f] - t.hip[k][f], t.ankle[k][f] - t.knee[k][f]);
            let a = crate::geom::acos(th.normalize_or_zero().dot(sh.normalize_or_zero()).clamp(-1.0, 1.0)).to_degrees();
            r.knee_peak_deg[k] = r.knee_peak_deg[k].max(a);
        }
    }
    r.stances = r.slip_cm[0].len() + r.slip_cm[1].len();
    r.max_slip_cm = r.slip_cm.iter().flatten().copied().fold(0.0, f32::max);
    strikes.sort();
    // Cadence and speed over the steps between the first and the last strike, leaving out the
    // start and stop steps when there are enough.
    let steps: Vec<(usize, usize)> =
        // (Both feet landing on one frame — a jump — is a landing, not a step.)
        strikes.windows(2).filter(|w| w[0].1 != w[1].1 && w[1].0 > w[0].0).map(|w| (w[0].0, w[1].0)).collect();
    let core: &[(usize, usize)] = if steps.len() >= 5 { &steps[1..steps.len() - 1] } else { &steps };
    if let (Some(first), Some(last)) = (core.first(), core.last()) {
        let span = ((last.1 - first.0) as f32 / t.fps).max(1e-6);
        r.cadence_spm = 60.0 * core.len() as f32 / span;
        let d = t.root[last.1] - t.root[first.0];
        r.speed_mps = Vec3::new(d.x, 0.0, d.z).length() / span;
    } else if frames > 1 {
        let d = t.root[frames - 1] - t.root[0];
        r.speed_mps = Vec3::new(d.x, 0.0, d.z).length() / ((frames - 1) as f32 / t.fps);
    }
    r
}

/// The track of a baked motion on a humanoid.
pub fn track(h: &super::humanoid::Humanoid, baked: &super::bake::Baked) -> Trace {
    let mut t = Trace { fps: baked.fps, ..Default::default() };
    for p in &baked.poses {
        let x = h.body.fk(p);
        t.root.push(x[0].pos);
        for k in 0..2 {
            let leg = &h.legs[k];
            t.hip[k].push(x[leg.hip].pos);
            t.knee[k].push(x[leg.knee].pos);
            t.ankle[k].push(leg.ankle.map(|a| x[a].pos).unwrap_or_else(|| h.body.place(&x, leg.sole_joint, leg.heel)));
            t.sole[k].push(vec![h.body.place(&x, leg.sole_joint, leg.heel), h.body.place(&x, leg.sole_joint, leg.toe)]);
        }
    }
    t
}

/// Frames × joints beyond a limit by more than 0.5°.
pub fn violations(body: &crate::pose::Body, poses: &[crate::pose::Pose]) -> usize {
    let tol = 0.5f32.to_radians();
    poses.iter().map(|p| (1..body.len()).filter(|&j| body.limits[j].excess(p.angles[j]) > tol).count()).sum()
}
