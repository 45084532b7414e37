//! Measurements of a motion (`actorkit check`): per foot the horizontal slip during each stance,
//! peak knee flexion, cadence, speed, and joint-limit violations.
//!
//! Ground: what the feet stand on — a plane fitted to each frame's lowest sole point (a
//! capture's lab floor may tilt), set under their tenth percentile, so one foot poking through
//! the floor does not move it (how deep a foot goes below it is measured too: sink). Stance:
//! frames where the foot's lowest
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
    /// The knee's fastest change of flexion from one frame to the next (°/s): the shared CMU
    /// walks' knees turn at most 570–1150°/s (at 60 frames/s), a jerk shows far above that.
    pub knee_speed_dps: [f32; 2],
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
            "knee_speed_dps": {"left": round(self.knee_speed_dps[0]), "right": round(self.knee_speed_dps[1])},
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

/// The ground a motion stands on: a plane, for a lab's floor may tilt (the shared CMU walks
/// climb 7 cm over their 3–4 m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ground {
    height: f32,
    /// Rise per unit of x and of z, about `centre` (x, z).
    slope: [f32; 2],
    centre: [f32; 2],
}

impl Ground {
    /// The ground's height under `p`.
    pub(crate) fn at(&self, p: Vec3) -> f32 {
        self.height + self.slope[0] * (p.x - self.centre[0]) + self.slope[1] * (p.z - self.centre[1])
    }
}

/// The frames the ground is fitted to, by their height over the plane so far: from this share of
/// them up (feet poking through the floor are left out: a flicker at every toe-off is a tenth of
/// a walk's frames)...
const GROUND_FROM: f32 = 0.15;
/// ...to this share (a walk has a foot down in every frame, a run in most; a jump's flight and
/// the swings are left out).
const GROUND_TO: f32 = 0.55;
/// The share of frames whose lowest foot point the ground is then set under.
const GROUND_LEVEL: f32 = 0.1;
/// A slope is only read from feet spread further than this (in leg lengths): feet on the spot
/// say nothing of a tilt.
const GROUND_SPREAD: f32 = 0.25;
/// Fits, each to the frames the last one placed in the band (from a level floor under the
/// lowest, the band moves onto a tilted one).
const GROUND_FITS: usize = 4;
/// The steepest floor read (rise over run); anything steeper is the motion, not the floor.
const STEEPEST_GROUND: f32 = 0.05;

/// The ground under a motion from its lowest sole point in each frame.
pub(crate) fn ground_of(t: &Trace) -> Ground {
    let lows: Vec<Vec3> = (0..t.root.len())
        .filter_map(|f| {
            t.sole.iter().flat_map(|foot| foot.get(f)).flatten().copied().min_by(|a, b| a.y.total_cmp(&b.y))
        })
        .collect();
    fit_ground(&lows, leg_of(t))
}

/// A plane fitted to `lows` (each frame's lowest foot point) from [`GROUND_FROM`] to
/// [`GROUND_TO`] of them by height: least squares, the slope held toward level unless the points
/// spread over more than [`GROUND_SPREAD`] legs `leg` long, refitted to the points so placed
/// over the last fit.
pub(crate) fn fit_ground(lows: &[Vec3], leg: f32) -> Ground {
    let lows: Vec<Vec3> = lows.iter().copied().filter(|p| p.is_finite()).collect();
    let level = |h: f32| Ground { height: h, slope: [0.0; 2], centre: [0.0; 2] };
    if lows.is_empty() {
        return level(0.0);
    }
    let mut ground = level(lows.iter().map(|p| p.y).fold(f32::INFINITY, f32::min));
    let n = lows.len();
    let to = ((n as f32 * GROUND_TO).ceil() as usize).clamp(1, n);
    let from = ((n as f32 * GROUND_FROM) as usize).min(to - 1);
    let mut order: Vec<(f32, Vec3)> = Vec::with_capacity(n);
    for _ in 0..GROUND_FITS {
        order.clear();
        order.extend(lows.iter().map(|&p| (p.y - ground.at(p), p)));
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        ground = plane_through(order[from..to].iter().map(|x| x.1), GROUND_SPREAD * leg.max(1e-6));
    }
    // The plane raised or lowered to where the feet stand, not the mean of their lows.
    let mut over: Vec<f32> = lows.iter().map(|&p| p.y - ground.at(p)).collect();
    let level = ((n as f32 * GROUND_LEVEL) as usize).min(n - 1);
    ground.height += *over.select_nth_unstable_by(level, f32::total_cmp).1;
    ground
}

/// The least-squares plane y = h + s·(x, z) through `points`, its slope damped as if every
/// point had a neighbour `spread` away level with it.
fn plane_through(points: impl Iterator<Item = Vec3> + Clone, spread: f32) -> Ground {
    let n = points.clone().count().max(1) as f32;
    let mean = points.clone().fold(Vec3::ZERO, |a, p| a + p) / n;
    let (mut xx, mut xz, mut zz, mut xy, mut zy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let d = p - mean;
        (xx, xz, zz, xy, zy) = (xx + d.x * d.x, xz + d.x * d.z, zz + d.z * d.z, xy + d.x * d.y, zy + d.z * d.y);
    }
    let damp = n * spread * spread;
    let (a, b, c) = (xx + damp, xz, zz + damp);
    let det = a * c - b * b;
    let slope = if det > 0.0 { [(c * xy - b * zy) / det, (a * zy - b * xy) / det] } else { [0.0; 2] };
    let steep = (slope[0] * slope[0] + slope[1] * slope[1]).sqrt();
    let k = if steep > STEEPEST_GROUND { STEEPEST_GROUND / steep } else { 1.0 };
    Ground { height: mean.y, slope: [slope[0] * k, slope[1] * k], centre: [mean.x, mean.z] }
}

/// How high the lowest of `sole`'s points is over the ground (m; negative below it).
fn above(ground: &Ground, sole: &[Vec3]) -> f32 {
    sole.iter().map(|p| p.y - ground.at(*p)).fold(f32::INFINITY, f32::min)
}

/// A stance or a swing shorter than this (s) is a touch or a bounce, not a step.
const SHORTEST_PHASE_S: f32 = 0.1;

/// Strikes of foot `k`: the frames where its lowest sole point comes down to the ground (within
/// the stance height) and stays down, after a swing. A bounce (the foot up for less than
/// [`SHORTEST_PHASE_S`] within a stance: a long foot rolling about its ankle from heel to flat
/// lifts its heel) is part of the stance, and then a touch (down as briefly, within a swing) is
/// part of the swing.
pub(crate) fn strikes(t: &Trace, ground: &Ground, k: usize) -> Vec<usize> {
    let frames = t.root.len();
    let near = super::locomotion::stance_height(leg_of(t));
    let mut down: Vec<bool> = (0..frames).map(|f| above(ground, &t.sole[k][f]) <= near).collect();
    let n = ((SHORTEST_PHASE_S * t.fps).round() as usize).max(1);
    fill_short(&mut down, false, n);
    fill_short(&mut down, true, n);
    let held = |from: usize, to: usize, v: bool| (from..to.min(frames)).all(|f| down[f] == v);
    (n..frames.saturating_sub(n))
        .filter(|&f| down[f] && !down[f - 1] && held(f, f + n, true) && held(f - n, f, false))
        .collect()
}

/// Turns each run of `v` shorter than `n` frames with the other value on both sides into the
/// other value.
fn fill_short(flags: &mut [bool], v: bool, n: usize) {
    let mut f = 0;
    while f < flags.len() {
        let start = f;
        while f < flags.len() && flags[f] == flags[start] {
            f += 1;
        }
        if flags[start] == v && start > 0 && f < flags.len() && f - start < n {
            flags[start..f].fill(!v);
        }
    }
}

pub fn measure(t: &Trace) -> Report {
    let frames = t.root.len();
    let mut r = Report::default();
    let ground = ground_of(t);
    let contact = super::locomotion::stance_height(leg_of(t));
    r.sink_cm = t.sole.iter().flatten().map(|s| -above(&ground, s) * 100.0).fold(0.0, f32::max);
    let mut strikes: Vec<(usize, usize)> = Vec::new(); // (frame, foot)
    for k in 0..2 {
        let low = |f: usize| above(&ground, &t.sole[k][f]);
        let mut f = 0;
        while f < frames {
            if low(f) > contact {
                f += 1;
                continue;
            }
            let start = f;
            while f < frames && low(f) <= contact {
                f += 1;
            }
            // [start, f) is one stance.
            let n = t.sole[k][start].len();
            let mut worst = 0f32;
            for i in 0..n {
                let mut path = 0.0;
                for g in start + 1..f {
                    let (a, b) = (t.sole[k][g - 1][i], t.sole[k][g][i]);
                    if a.y - ground.at(a) <= contact && b.y - ground.at(b) <= contact {
                        path += Vec3::new(b.x - a.x, 0.0, b.z - a.z).length();
                    }
                }
                worst = worst.max(path);
            }
            r.slip_cm[k].push(worst * 100.0);
        }
        strikes.extend(self::strikes(t, &ground, k).into_iter().map(|f| (f, k)));
        let mut last = None;
        for f in 0..frames {
            let (th, sh) = (t.knee[k][f] - t.hip[k][f], t.ankle[k][f] - t.knee[k][f]);
            let a = crate::geom::acos(th.normalize_or_zero().dot(sh.normalize_or_zero()).clamp(-1.0, 1.0)).to_degrees();
            r.knee_peak_deg[k] = r.knee_peak_deg[k].max(a);
            if let Some(b) = last.replace(a) {
                r.knee_speed_dps[k] = r.knee_speed_dps[k].max((a - b).abs() * t.fps);
            }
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

/// Whether any of `joints` sits within 0.5° of one of its limits in `pose`: there the limits,
/// not the motion, decided the angle (a retargeted frame a clamp was needed for).
pub fn at_a_limit(body: &crate::pose::Body, pose: &crate::pose::Pose, joints: &[usize]) -> bool {
    use crate::rig::anatomy::Axis;
    let tol = 0.5f32.to_radians();
    joints.iter().any(|&j| {
        Axis::ALL.iter().any(|&axis| {
            let ([lo, hi], v) = (body.limits[j].range(axis), pose.angles[j].get(axis));
            hi > lo && (v - lo < tol || hi - v < tol)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_knee_s_fastest_turn_is_its_largest_change_in_a_frame() {
        // A knee bending 2° a frame at 30 fps (60°/s), with one jump of 10° more at frame 15.
        let mut t = Trace { fps: 30.0, ..Default::default() };
        for f in 0..31 {
            let a = (2.0 * f as f32 + if f >= 15 { 10.0 } else { 0.0 }).to_radians();
            let (hip, knee) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.5, 0.0));
            let ankle = knee + 0.5 * Vec3::new(0.0, -a.cos(), -a.sin());
            t.root.push(hip);
            for k in 0..2 {
                t.hip[k].push(hip);
                t.knee[k].push(knee);
                t.ankle[k].push(ankle);
                t.sole[k].push(vec![ankle]);
            }
        }
        let r = measure(&t);
        assert!((r.knee_speed_dps[0] - 360.0).abs() < 1.0, "{:?}", r.knee_speed_dps);
        assert!((r.knee_peak_deg[0] - 70.0).abs() < 0.1, "{:?}", r.knee_peak_deg);
    }

    #[test]
    fn a_heel_lifting_off_within_a_stance_is_one_step_and_a_toe_scuff_in_a_swing_none() {
        // Foot 0 at 60 frames/s: up 30 frames, down from 30, lifted 3 cm over frames 33–36 (a
        // long foot rolling about its ankle from heel to flat), down to 70, up to 100, down
        // again from 100; a 2-frame scuff of the ground at 85.
        let mut t = Trace { fps: 60.0, ..Default::default() };
        let up = |f: usize| f < 30 || (33..37).contains(&f) || ((70..100).contains(&f) && !(85..87).contains(&f));
        for f in 0..140 {
            let y = if (33..37).contains(&f) {
                0.03
            } else if up(f) {
                0.1
            } else {
                0.0
            };
            let hip = Vec3::new(0.0, 0.9, f as f32 * 0.01);
            t.root.push(hip);
            for k in 0..2 {
                let sole = Vec3::new(0.0, if k == 0 { y } else { 0.0 }, hip.z);
                t.hip[k].push(hip);
                t.knee[k].push(hip - Vec3::Y * 0.45);
                t.ankle[k].push(sole + Vec3::Y * 0.07);
                t.sole[k].push(vec![sole]);
            }
        }
        let g = ground_of(&t);
        assert_eq!(strikes(&t, &g, 0), vec![30, 100]);
    }

    #[test]
    fn a_tilted_floor_is_read_under_the_feet_past_flights_and_dips() {
        // A walk 4 m along +z on a floor rising 2 cm a metre: most frames a foot on it, every
        // fifth in the air 10 cm up, every tenth 3 cm through it.
        let lows: Vec<Vec3> = (0..200)
            .map(|i| {
                let z = i as f32 * 0.02;
                let off = if i % 10 == 3 {
                    -0.03
                } else if i % 5 == 0 {
                    0.1
                } else {
                    0.0
                };
                Vec3::new(0.1, 0.02 * z + off, z)
            })
            .collect();
        let g = fit_ground(&lows, 0.9);
        // The slope within a tenth (1.79 cm a metre: held toward level over the band of frames
        // fitted, which spans part of the walk only).
        assert!((g.slope[1] - 0.02).abs() < 2.5e-3 && g.slope[0].abs() < 1e-3, "{g:?}");
        // Under the tenth percentile: the dips (a tenth of the frames) are below it, the feet on
        // it within 1 cm over the 4 m (8 mm at the far end, from the slope held low), half the
        // stance height.
        for z in [0.0, 2.0, 4.0] {
            let at = g.at(Vec3::new(0.1, 0.0, z));
            assert!((at - 0.02 * z).abs() < 0.01, "at z {z}: {at}");
        }
        // Feet on the spot say nothing of a tilt.
        let still: Vec<Vec3> =
            (0..100).map(|i| Vec3::new(0.0, 0.001 * (i % 7) as f32, 0.01 * (i % 3) as f32)).collect();
        let g = fit_ground(&still, 0.9);
        assert!(g.slope[0].abs() < 0.01 && g.slope[1].abs() < 0.01, "{g:?}");
    }
}
