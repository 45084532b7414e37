//! Joint curves over a gait cycle, to compare a motion with another (a synthesised walk with a
//! captured one, a retargeted clip with its capture): the knee's flexion, the hip's (the thigh's
//! angle forward of the vertical in the plane of travel) and the ankle's dorsiflexion, per side,
//! averaged over every step (heel strike to the other foot's) at [`PHASES`] evenly spaced
//! phases of the cycle; then the RMS difference after the shift of phase that fits best.
//!
//! The ankle: the shank's lean forward of the vertical plus the foot's pitch (toe up), the foot
//! pitch counted from its mean over early stance ([`FLAT`]), where a walking or running foot is
//! flat on the ground: a rig's foot line (heel → toe), a capture's (ankle → toe joint) and a
//! DeepMimic foot's point along different lines, a constant apart.

use super::measure::Trace;
use glam::Vec3;

/// Samples per cycle (0 %, 2 %, …, 98 %).
pub const PHASES: usize = 50;

/// The phases (from heel strike) over which a foot is flat on the ground: 10–30 % of the cycle.
const FLAT: std::ops::Range<usize> = 5..15;

#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Degrees per phase, left then right.
    pub knee: [Vec<f32>; 2],
    pub hip: [Vec<f32>; 2],
    /// None where a foot has no line (one sole point).
    pub ankle: Option<[Vec<f32>; 2]>,
    /// Steps averaged (each half a cycle), and the cycle's mean length (s).
    pub cycles: usize,
    pub cycle_s: f32,
}

/// The knee's flexion (°) at frame `f` of leg `k`.
fn knee(t: &Trace, k: usize, f: usize) -> f32 {
    let (th, sh) = (t.knee[k][f] - t.hip[k][f], t.ankle[k][f] - t.knee[k][f]);
    crate::geom::acos(th.normalize_or_zero().dot(sh.normalize_or_zero()).clamp(-1.0, 1.0)).to_degrees()
}

/// The hip's flexion (°) at frame `f` of leg `k`: the thigh forward of straight down, in the
/// vertical plane along `ahead`.
fn hip(t: &Trace, k: usize, f: usize, ahead: Vec3) -> f32 {
    let th = t.knee[k][f] - t.hip[k][f];
    crate::geom::atan2(th.dot(ahead), -th.y).to_degrees()
}

/// The shank's lean (°) forward of the vertical at frame `f` of leg `k`, in the plane along `ahead`.
fn shank_lean(t: &Trace, k: usize, f: usize, ahead: Vec3) -> f32 {
    let s = t.knee[k][f] - t.ankle[k][f];
    crate::geom::atan2(s.dot(ahead), s.y).to_degrees()
}

/// The foot line's pitch (°, toe up) at frame `f` of leg `k`: its first sole point to its last.
fn foot_pitch(t: &Trace, k: usize, f: usize, ahead: Vec3) -> f32 {
    let sole = &t.sole[k][f];
    let d = sole[sole.len() - 1] - sole[0];
    crate::geom::atan2(d.y, d.dot(ahead)).to_degrees()
}

/// The cycle curves of a biped's motion, from its steps: each step, from one foot's strike to
/// the other's, is the first half of the striking leg's cycle and the second half of the other
/// leg's. A phase no step covered for one leg is the other leg's (a gait is nearly symmetric:
/// a short capture of three steps still gives whole curves). None without a step.
pub fn of(t: &Trace) -> Option<Curves> {
    let frames = t.root.len();
    let d = t.root[frames - 1] - t.root[0];
    let ahead = Vec3::new(d.x, 0.0, d.z).normalize_or(Vec3::Z);
    let ground = super::measure::ground_of(t);
    let mut all: Vec<(usize, usize)> =
        (0..2).flat_map(|k| super::measure::strikes(t, &ground, k).into_iter().map(move |f| (f, k))).collect();
    all.sort();
    let steps: Vec<(usize, usize, usize)> =
        all.windows(2).filter(|w| w[0].1 != w[1].1 && w[1].0 > w[0].0).map(|w| (w[0].0, w[1].0, w[0].1)).collect();
    if steps.is_empty() {
        return None;
    }
    const HALF: usize = PHASES / 2;
    // Sums and counts per leg and phase.
    let footed = (0..2).all(|k| t.sole[k].iter().all(|s| s.len() >= 2));
    let mut sum = [[[0.0f32; PHASES]; 2]; 4]; // [knee|hip|shank lean|foot pitch][leg][phase]
    let mut n = [[0usize; PHASES]; 2];
    for &(a, b, lead) in &steps {
        for i in 0..HALF {
            let x = a as f32 + (b - a) as f32 * i as f32 / HALF as f32;
            let (f0, w) = (x.floor() as usize, x - x.floor());
            let f1 = (f0 + 1).min(frames - 1);
            let at = |g: &dyn Fn(usize) -> f32| g(f0) * (1.0 - w) + g(f1) * w;
            for k in 0..2 {
                let phase = if k == lead { i } else { i + HALF };
                sum[0][k][phase] += at(&|f| knee(t, k, f));
                sum[1][k][phase] += at(&|f| hip(t, k, f, ahead));
                if footed {
                    sum[2][k][phase] += at(&|f| shank_lean(t, k, f, ahead));
                    sum[3][k][phase] += at(&|f| foot_pitch(t, k, f, ahead));
                }
                n[k][phase] += 1;
            }
        }
    }
    let curve = |j: usize, k: usize| -> Vec<f32> {
        (0..PHASES)
            .map(|p| match (n[k][p], n[1 - k][p]) {
                (0, 0) => 0.0,
                (0, m) => sum[j][1 - k][p] / m as f32,
                (c, _) => sum[j][k][p] / c as f32,
            })
            .collect()
    };
    let ankle = |k: usize| -> Vec<f32> {
        let (lean, pitch) = (curve(2, k), curve(3, k));
        let flat = pitch[FLAT].iter().sum::<f32>() / FLAT.len() as f32;
        lean.iter().zip(&pitch).map(|(l, p)| l + p - flat).collect()
    };
    Some(Curves {
        knee: [curve(0, 0), curve(0, 1)],
        hip: [curve(1, 0), curve(1, 1)],
        ankle: footed.then(|| [ankle(0), ankle(1)]),
        cycles: steps.len(),
        cycle_s: 2.0 * steps.iter().map(|(a, b, _)| (b - a) as f32).sum::<f32>() / steps.len() as f32 / t.fps,
    })
}

/// How far two motions' curves are apart: RMS (°) per joint and side after the phase shift
/// (in phases, of `b`) that fits best.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub knee_rms: [f32; 2],
    pub hip_rms: [f32; 2],
    /// None where either motion's feet have no line.
    pub ankle_rms: Option<[f32; 2]>,
    pub shift: usize,
}

pub fn compare(a: &Curves, b: &Curves) -> Comparison {
    let rms = |x: &[f32], y: &[f32], s: usize| -> f32 {
        let sq: f32 = (0..PHASES).map(|i| (x[i] - y[(i + s) % PHASES]).powi(2)).sum();
        (sq / PHASES as f32).sqrt()
    };
    let total =
        |s: usize| -> f32 { (0..2).map(|k| rms(&a.knee[k], &b.knee[k], s) + rms(&a.hip[k], &b.hip[k], s)).sum() };
    let shift = (0..PHASES).min_by(|&x, &y| total(x).total_cmp(&total(y))).unwrap_or(0);
    Comparison {
        knee_rms: [0, 1].map(|k| rms(&a.knee[k], &b.knee[k], shift)),
        hip_rms: [0, 1].map(|k| rms(&a.hip[k], &b.hip[k], shift)),
        ankle_rms: a.ankle.as_ref().zip(b.ankle.as_ref()).map(|(x, y)| [0, 1].map(|k| rms(&x[k], &y[k], shift))),
        shift,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A leg swinging as a sine over 1 s cycles: hip ±20°, knee 0…60°, the foot down in the first half.
    fn swinging(phase: f32, footed: bool) -> Trace {
        let fps = 60.0;
        let mut t = Trace { fps, ..Default::default() };
        for f in 0..=240 {
            let u = f as f32 / fps + phase;
            t.root.push(Vec3::new(0.0, 0.9, 1.2 * f as f32 / fps));
            for k in 0..2 {
                let u = u + 0.5 * k as f32;
                let hip_a = (20.0 * (std::f32::consts::TAU * u).sin()).to_radians();
                let knee_a = (30.0 - 30.0 * (std::f32::consts::TAU * u).cos()).to_radians();
                let hip = t.root[f as usize];
                let knee = hip + Vec3::new(0.0, -hip_a.cos(), hip_a.sin()) * 0.45;
                let shank = hip_a - knee_a;
                let ankle = knee + Vec3::new(0.0, -shank.cos(), shank.sin()) * 0.45;
                let down = (u.rem_euclid(1.0)) < 0.5;
                t.hip[k].push(hip);
                t.knee[k].push(knee);
                t.ankle[k].push(ankle);
                let lift = Vec3::new(0.0, if down { 0.0 } else { 0.1 }, 0.0);
                if footed {
                    // A foot pitching 15° sin(τu) toe up, its heel under the ankle.
                    let p = (15.0 * (std::f32::consts::TAU * u).sin()).to_radians();
                    let heel = Vec3::new(0.0, 0.0, ankle.z) + lift;
                    t.sole[k].push(vec![heel, heel + Vec3::new(0.0, p.sin(), p.cos()) * 0.2]);
                } else {
                    t.sole[k].push(vec![Vec3::new(0.0, 0.0, ankle.z) + lift]);
                }
            }
        }
        t
    }

    #[test]
    fn a_known_swing_reads_its_curves_and_matches_itself_shifted() {
        let c = of(&swinging(0.0, false)).unwrap();
        assert!(c.cycles >= 6, "{} steps", c.cycles);
        assert!((c.cycle_s - 1.0).abs() < 0.02, "{}", c.cycle_s);
        let peak = c.knee[0].iter().copied().fold(0.0, f32::max);
        assert!((peak - 60.0).abs() < 1.0, "knee peak {peak}");
        let hip_peak = c.hip[0].iter().copied().fold(f32::MIN, f32::max);
        assert!((hip_peak - 20.0).abs() < 1.0, "hip peak {hip_peak}");
        // The same motion a quarter cycle later: the same curves once the phase is aligned.
        let later = of(&swinging(0.25, false)).unwrap();
        let cmp = compare(&c, &later);
        assert!(cmp.knee_rms.iter().chain(&cmp.hip_rms).all(|r| *r < 1.0), "{cmp:?}");
        assert!(c.ankle.is_none() && cmp.ankle_rms.is_none(), "one sole point: no foot line");
    }

    #[test]
    fn the_ankle_is_the_shank_lean_plus_the_foot_pitch_from_flat() {
        // The shank leans knee − hip angles forward (30 − 30 cos τu − 20 sin τu degrees), the
        // foot pitches 15 sin τu toe up: the ankle is their sum less the pitch's mean over 10–30 %.
        let c = of(&swinging(0.0, true)).unwrap();
        let ankle = c.ankle.as_ref().unwrap();
        let tau = std::f32::consts::TAU;
        let pitch = |u: f32| 15.0 * (tau * u).sin();
        let flat = (5..15).map(|i| pitch(i as f32 / 50.0)).sum::<f32>() / 10.0;
        for i in 0..PHASES {
            let u = i as f32 / PHASES as f32;
            let want = 30.0 - 30.0 * (tau * u).cos() - 20.0 * (tau * u).sin() + pitch(u) - flat;
            assert!((ankle[0][i] - want).abs() < 1.0, "phase {i}: {} against {want}", ankle[0][i]);
        }
        let later = of(&swinging(0.25, true)).unwrap();
        let cmp = compare(&c, &later);
        assert!(cmp.ankle_rms.unwrap().iter().all(|r| *r < 1.0), "{cmp:?}");
    }
}
