//! The gait library: walk (start step, cycle, stop step — paper §3.1), run (with a flight
//! phase), mark time (stepping in place), standing jump and stand, synthesised for any humanoid
//! rig from a footstep plan and scaled to its leg length.
//!
//! Each key pose comes from the feet: a stance foot stays where it landed and rolls heel →
//! flat → toe; a swing foot travels to the next footstep, lifted so the knee reaches the gait's
//! peak flexion; the hips ride as high as the planted legs reach; a two-bone solver turns the foot
//! targets into hip and knee angles. Arms counter-swing. The root's travel is then re-derived from
//! the planted feet when the clip is baked, so edits keep the feet still.

use super::humanoid::{clear_foot, set_foot, solve_leg, Humanoid, Leg};
use crate::clip::{Clip, Interp, Key};
use crate::pose::Pose;
use crate::rig::anatomy::Angles;
use crate::{Error, Result};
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
}

impl Spec {
    pub fn of(g: Gait) -> Spec {
        match g {
            Gait::Run => Spec {
                cadence: 166.0,
                step: 1.28,
                duty: 0.36,
                knee_peak: 100.0,
                knee_stance: 30.0,
                lean: 8.0,
                arm_swing: 32.0,
                elbow: 80.0,
                heel_strike: 5.0,
                toe_off: 25.0,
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
            },
            _ => Spec {
                cadence: 116.0,
                step: 0.68,
                duty: 0.58,
                knee_peak: 64.0,
                knee_stance: 12.0,
                lean: 0.0,
                arm_swing: 18.0,
                elbow: 18.0,
                heel_strike: 10.0,
                toe_off: 25.0,
            },
        }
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

/// One foot's time on the ground: it lands at `land` (heel at `at`, world xz) and lifts at `lift`.
#[derive(Debug, Clone, Copy)]
struct Stance {
    land: f32,
    lift: f32,
    at: Vec3,
}

fn smooth(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

fn min_jerk(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

/// Foot pitch (toe up positive) about the lateral axis.
fn pitch(p: f32) -> Quat {
    Quat::from_rotation_x(-p)
}

/// Heel-strike and toe-off pitch (radians), capped so that rolling over a long foot (a robot's)
/// lifts the ankle no more than a tenth of the leg.
fn rockers(spec: &Spec, foot_len: f32, leg: f32) -> (f32, f32) {
    let cap = crate::geom::asin((0.1 * leg / foot_len.max(1e-6)).min(1.0));
    (spec.heel_strike.to_radians().min(cap), spec.toe_off.to_radians().min(cap))
}

/// The clip of a gait on a humanoid rig.
pub fn synthesize(h: &Humanoid, gait: Gait, o: &Options) -> Result<Clip> {
    if !(o.fps.is_finite() && o.fps > 0.0 && o.seconds.is_finite() && o.seconds > 0.0 && o.key_every >= 1) {
        return Err(Error::Input("a gait needs a positive frame rate, length and key spacing".into()));
    }
    crate::clip::check_length(o.seconds, o.fps)?;
    match gait {
        Gait::Stand => Ok(stand(h, o)),
        Gait::Jump => jump(h, o),
        _ => stepping(h, gait, o),
    }
}

/// Arms hanging a little away from the body, elbows soft: the upper body of every gait.
fn upper_body(h: &Humanoid, pose: &mut Pose, swing: [f32; 2], elbow: f32, lean: f32) {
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

fn stand(h: &Humanoid, o: &Options) -> Clip {
    let mut pose = h.body.rest_pose();
    upper_body(h, &mut pose, [0.0, 0.0], 12.0, 0.0);
    let feet: [Vec3; 2] = [0, 1].map(|k| foot_targets(h, &h.legs[k], h.legs[k].heel, 0.0, true).0);
    pose.root.y -= 0.004 * h.leg_length; // knees just off locked
    for k in 0..2 {
        let leg = h.legs[k].clone();
        solve_leg(h, &mut pose, &leg, feet[k]);
        set_foot(h, &mut pose, &leg, Vec3::Z);
    }
    let last = (o.seconds * o.fps).round().max(1.0) as u32;
    let mut c = Clip::new("stand", o.fps);
    c.planted = true;
    for f in [0, last] {
        c.keys.push(Key { frame: f, pose: pose.clone(), contact: [true, true] });
    }
    c
}

/// The solver target (ankle, or heel) and sole direction for a foot whose pivot point is at
/// `pivot` (the heel when `heel_pivot`, else the toe) with the given pitch.
fn foot_targets(h: &Humanoid, leg: &Leg, pivot: Vec3, p: f32, heel_pivot: bool) -> (Vec3, Vec3) {
    let end = leg.end_bind(&h.body);
    let base = if heel_pivot { leg.heel } else { leg.toe };
    let r = pitch(p);
    (pivot + r * (end - base), r * (leg.toe - leg.heel).normalize_or_zero())
}

/// Puts a planted foot on its pivot at pitch `p`; where the ankle cannot turn that far, the foot
/// takes the pitch the ankle allows and the leg follows, so the pivot stays on the ground.
fn place_foot(h: &Humanoid, pose: &mut Pose, leg: &Leg, pivot: Vec3, p: f32, heel_pivot: bool) {
    let mut p = p;
    for _ in 0..5 {
        let (target, dir) = foot_targets(h, leg, pivot, p, heel_pivot);
        solve_leg(h, pose, leg, target);
        set_foot(h, pose, leg, dir);
        let Some(ankle) = leg.ankle else { return };
        let (clamped, moved) = h.body.limits[ankle].clamp(pose.angles[ankle]);
        if moved.is_empty() {
            return;
        }
        pose.angles[ankle] = clamped;
        let t = h.body.fk(pose);
        let sole = t[leg.sole_joint].rot * (leg.toe - leg.heel);
        let achieved = crate::geom::atan2(sole.y, Vec3::new(sole.x, 0.0, sole.z).length());
        if (achieved - p).abs() < 0.2f32.to_radians() {
            return;
        }
        p = achieved;
    }
}

/// Puts a swinging foot at its ankle target with its sole direction. Where the ankle cannot turn
/// the foot that far (at its limit early in a swing) a long foot's toe tips into the ground:
/// the foot is then raised just clear of it (see [`clear_foot`]), as the foot locking would.
fn swing_foot(h: &Humanoid, pose: &mut Pose, leg: &Leg, k: usize, (ankle, dir): (Vec3, Vec3)) {
    solve_leg(h, pose, leg, ankle);
    set_foot(h, pose, leg, dir);
    let sole = h.soles(&h.body.clamp(pose).0)[k];
    if sole[1].y < sole[0].y {
        clear_foot(h, pose, k, h.ground, super::locomotion::swing_clearance(h.leg_length));
    }
}

fn stepping(h: &Humanoid, gait: Gait, o: &Options) -> Result<Clip> {
    let spec = Spec::of(gait);
    let l = h.leg_length;
    let cadence = spec.cadence * (0.9 / l).sqrt();
    // A stride is a whole (even) number of frames.
    let stride = (2.0 * 60.0 / cadence * o.fps).round().max(4.0) / o.fps;
    let step_len = spec.step * l;
    let speed = step_len * 2.0 / stride;
    let (stance_t, swing_t) = (spec.duty * stride, (1.0 - spec.duty) * stride);
    let end = o.seconds;
    let moving = gait != Gait::MarkTime;
    // Timeline: stand still, first step, cycles, last step, stand still.
    let t0 = 0.3;
    // Speed up and slow down no faster than a person can (about 3 m/s²), and over a step at least.
    let ramp = (stride * 0.5).max(speed / 3.0);
    let t_dec = (end - 0.45 - ramp - swing_t).max(t0 + ramp);
    if end < t0 + stride + 0.5 {
        return Err(Error::Input(format!("a {} needs at least {:.1} s", gait.as_str(), t0 + stride + 0.5)));
    }
    let vel = |t: f32| if moving { speed * smooth((t - t0) / ramp) * (1.0 - smooth((t - t_dec) / ramp)) } else { 0.0 };
    // Root travel: integrate the speed finely.
    let n = (end * o.fps).round() as u32;
    let dt = 1.0 / (o.fps * 8.0);
    let travel = |t: f32| -> f32 {
        let steps = (t / dt).floor() as u32;
        (0..steps).map(|i| vel((i as f32 + 0.5) * dt) * dt).sum::<f32>() + vel(t) * (t - steps as f32 * dt)
    };
    let root0 = h.body.bind[0];
    let hip_mid = |t: f32| root0.z + travel(t);
    // Footsteps: the right foot leads; each foot lands under the hip at its mid-stance.
    let mut stances: [Vec<Stance>; 2] = [Vec::new(), Vec::new()];
    for k in 0..2 {
        let leg = &h.legs[k];
        stances[k].push(Stance { land: f32::NEG_INFINITY, lift: 0.0, at: leg.heel });
        let first_lift = t0 + if k == 1 { 0.0 } else { stride * 0.5 };
        let mut lift = first_lift;
        stances[k][0].lift = lift;
        loop {
            let land = lift + swing_t;
            let last = lift + stride >= t_dec + ramp;
            let next_lift = if last { f32::INFINITY } else { land + stance_t };
            let mid = if last { (land + end).min(land + stance_t * 0.5) } else { land + stance_t * 0.5 };
            let ankle_to_heel = leg.end_bind(&h.body).z - leg.heel.z;
            let z = if moving { hip_mid(mid) - ankle_to_heel - (root0.z - h.body.bind[leg.hip].z) } else { leg.heel.z };
            stances[k].push(Stance { land, lift: next_lift, at: Vec3::new(leg.heel.x, leg.heel.y, z) });
            if last {
                break;
            }
            lift = next_lift;
        }
    }
    // Foot state at time t: solver target, sole direction, planted?, lift above the ground, and
    // for a planted foot the point it pivots on, its pitch and whether the pivot is the heel.
    let foot = |k: usize, t: f32, lift_h: f32| -> (Vec3, Vec3, bool, f32, Option<(Vec3, f32, bool)>) {
        let leg = &h.legs[k];
        let st = &stances[k];
        let i = st.iter().rposition(|s| s.land <= t).unwrap_or(0);
        let s = st[i];
        if t < s.lift {
            // On the ground: heel rocker, flat, toe rocker.
            // The first stance (standing before the first step) rolls onto its toe over the
            // last stance-length before it lifts, like any other: a flat foot lifting at once
            // would tip a long foot's toe down and drag it.
            let u = match (s.land.is_finite(), s.lift.is_finite()) {
                (true, true) => (t - s.land) / (s.lift - s.land),
                (false, true) => (1.0 - (s.lift - t) / stance_t).max(0.0),
                _ => 0.5,
            };
            let foot_len = leg.toe.z - leg.heel.z;
            let (hs, to) = rockers(&spec, foot_len, l);
            let first = !s.land.is_finite();
            let (p, heel_pivot) = if u < 0.12 && !first {
                (hs * (1.0 - smooth(u / 0.12)), true)
            } else if u > 0.55 && s.lift.is_finite() {
                (-to * smooth((u - 0.55) / 0.45), false)
            } else {
                (0.0, true)
            };
            let pivot = if heel_pivot { s.at } else { s.at + Vec3::Z * foot_len };
            let (a, d) = foot_targets(h, leg, pivot, p, heel_pivot);
            return (a, d, true, 0.0, Some((pivot, p, heel_pivot)));
        }
        // In the air: from toe-off to the next heel strike.
        let next = st[i + 1];
        let w = (t - s.lift) / (next.land - s.lift);
        let foot_len = leg.toe.z - leg.heel.z;
        let (hs, to) = rockers(&spec, foot_len, l);
        let (a0, _) = foot_targets(h, leg, s.at + Vec3::Z * foot_len, -to, false);
        let (a1, _) = foot_targets(h, leg, next.at, hs, true);
        // The foot rises before it travels and travels before it comes down, so it neither scuffs
        // nor skids within the last centimetres.
        let delay = if gait == Gait::Run { 0.1 } else { 0.2 };
        let m = min_jerk((w - delay) / (0.8 - delay));
        let bump = crate::geom::sin(std::f32::consts::PI * crate::geom::powf(w, 0.6)).max(0.0);
        let mut a = a0.lerp(a1, m);
        a.y = a0.y + (a1.y - a0.y) * min_jerk(w) + lift_h * bump;
        let p = -to + (hs + to) * smooth(w);
        (a, pitch(p) * (leg.toe - leg.heel).normalize_or_zero(), false, lift_h * bump, None)
    };

    let hip_offsets: [Vec3; 2] = [0, 1].map(|k| h.body.bind[h.legs[k].hip] - root0);
    let build = |lift_h: f32| -> (Clip, f32) {
        let mut clip = Clip::new(gait.as_str(), o.fps);
        clip.interp = Interp::Linear;
        clip.planted = true;
        let mut peak = 0f32;
        let mut frames: Vec<u32> = (0..=n).step_by(o.key_every as usize).collect();
        frames.push(n);
        // A key at every landing and lift-off (and the frames that bracket them), so contacts
        // change on keys whatever the key spacing.
        for st in &stances {
            for s in st {
                for t in [s.land, s.lift] {
                    if t.is_finite() {
                        let f = (t * o.fps).round() as i64;
                        for g in [f - 1, f, f + 1] {
                            if (0..=n as i64).contains(&g) {
                                frames.push(g as u32);
                            }
                        }
                    }
                }
            }
        }
        frames.sort_unstable();
        frames.dedup();
        // Hip height: as high as the planted legs reach, smoothed, less the stance knee dip.
        let reach_y = |t: f32| -> f32 {
            let root_z = root0.z + travel(t);
            let mut y = root0.y - 0.004 * l;
            for k in 0..2 {
                let (a, _, planted, _, _) = foot(k, t, lift_h);
                if planted {
                    let hip = Vec3::new(root0.x, 0.0, root_z) + hip_offsets[k];
                    let r = 0.993 * (h.legs[k].thigh + h.legs[k].shank);
                    let dxz = Vec3::new(a.x - hip.x, 0.0, a.z - hip.z).length().min(r);
                    y = y.min(a.y + (r * r - dxz * dxz).sqrt() - hip_offsets[k].y);
                }
            }
            y
        };
        // Root height per key: as high as the planted legs reach, less the stance knee dip; through
        // a flight, the ballistic arc the bake will give it (so swing feet stay where planned).
        let amount_at = |t: f32| {
            if moving {
                vel(t) / speed
            } else if t > t0 && t < t_dec + ramp {
                1.0
            } else {
                0.0
            }
        };
        let mut heights: Vec<(f32, bool)> = frames
            .iter()
            .map(|&f| {
                let t = f as f32 / o.fps;
                let window = stride * 0.15;
                let y = (0..9)
                    .map(|i| reach_y((t + window * (i as f32 / 4.0 - 1.0)).max(0.0)))
                    .fold(f32::INFINITY, f32::min);
                let mut dip = 0.0f32;
                let mut any = false;
                for k in 0..2 {
                    let planted = foot(k, t, lift_h).2;
                    any |= planted;
                    let st = &stances[k];
                    let i = st.iter().rposition(|s| s.land <= t).unwrap_or(0);
                    let s = st[i];
                    if planted && s.land.is_finite() && s.lift.is_finite() {
                        let u = (t - s.land) / (s.lift - s.land);
                        let knee = spec.knee_stance.to_radians() * crate::geom::sin(std::f32::consts::PI * u).max(0.0);
                        dip = dip.max(h.legs[k].thigh * (1.0 - crate::geom::cos(knee)) * 0.8);
                    }
                }
                let mut y = y - dip * amount_at(t).max(0.3);
                // Lower the hips until every planted leg reaches its foot within its limits
                // (a trailing leg cannot extend the hip past 15°).
                let fits = |y: f32| -> bool {
                    let mut pose = h.body.rest_pose();
                    pose.root = Vec3::new(root0.x, y, root0.z + travel(t));
                    upper_body(h, &mut pose, [0.0, 0.0], 0.0, spec.lean * amount_at(t));
                    (0..2).all(|k| {
                        let (a, _, planted, _, _) = foot(k, t, lift_h);
                        if !planted {
                            return true;
                        }
                        let leg = h.legs[k].clone();
                        solve_leg(h, &mut pose, &leg, a);
                        let excess = h.body.limits[leg.hip].excess(pose.angles[leg.hip]);
                        let reach = h.body.fk(&pose)[leg.ankle.unwrap_or(leg.knee)].pos;
                        excess < 1e-3 && (leg.ankle.is_none() || reach.distance(a) < 0.002 * l)
                    })
                };
                if !fits(y) {
                    let (mut lo, mut hi) = (y - 0.35 * l, y);
                    for _ in 0..14 {
                        let mid = 0.5 * (lo + hi);
                        if fits(mid) {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    y = lo;
                }
                (y, any)
            })
            .collect();
        let mut i = 0;
        while i < heights.len() {
            if heights[i].1 || i == 0 {
                i += 1;
                continue;
            }
            let a = i - 1;
            let mut b = i;
            while b < heights.len() && !heights[b].1 {
                b += 1;
            }
            if b < heights.len() {
                let (ya, yb) = (heights[a].0, heights[b].0);
                let span = (frames[b] - frames[a]) as f32 / o.fps;
                for j in i..b {
                    let s = (frames[j] - frames[a]) as f32 / (frames[b] - frames[a]) as f32;
                    heights[j].0 = ya + (yb - ya) * s + 0.5 * 9.81 * span * span * s * (1.0 - s);
                }
            }
            i = b;
        }
        for (n_key, &f) in frames.iter().enumerate() {
            let t = f as f32 / o.fps;
            let y = heights[n_key].0;
            let dip = 0.0;
            let mut contact = [false; 2];
            let mut targets = [(Vec3::ZERO, Vec3::Z); 2];
            let mut lifts = [0.0; 2];
            let mut pivots = [None; 2];
            for k in 0..2 {
                let (a, d, planted, lifted, pivot) = foot(k, t, lift_h);
                contact[k] = planted;
                targets[k] = (a, d);
                lifts[k] = lifted;
                pivots[k] = pivot;
            }
            let amount = amount_at(t);
            let mut pose = h.body.rest_pose();
            pose.root = Vec3::new(root0.x, y - dip, root0.z + travel(t));
            // Arms swing against the legs: an arm goes back as its own foot goes ahead.
            let ahead = |k: usize| {
                if moving {
                    ((targets[k].0.z - pose.root.z) / (0.5 * step_len).max(1e-6)).clamp(-1.0, 1.0)
                } else {
                    ((lifts[1 - k] - lifts[k]) / lift_h.max(1e-6)).clamp(-1.0, 1.0)
                }
            };
            let swing = [-spec.arm_swing * ahead(0) * amount, -spec.arm_swing * ahead(1) * amount];
            upper_body(h, &mut pose, swing, spec.elbow * amount.max(0.25), spec.lean * amount);
            for k in 0..2 {
                let leg = h.legs[k].clone();
                match pivots[k] {
                    Some((pivot, p, heel_pivot)) => place_foot(h, &mut pose, &leg, pivot, p, heel_pivot),
                    None => swing_foot(h, &mut pose, &leg, k, targets[k]),
                }
                if !contact[k] {
                    peak = peak.max(pose.angles[leg.knee].bend.to_degrees());
                }
            }
            let pose = h.body.clamp(&pose).0;
            clip.keys.push(Key { frame: f, pose, contact });
        }
        (clip, peak)
    };
    // Lift the swing foot just enough for the gait's peak knee flexion (bisection).
    // (never lower than a clearance that keeps the toes off the ground).
    let (mut lo, mut hi) = (0.08 * l, 0.6 * l);
    for _ in 0..18 {
        let mid = 0.5 * (lo + hi);
        if build(mid).1 < spec.knee_peak {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(build(0.5 * (lo + hi)).0)
}

fn jump(h: &Humanoid, o: &Options) -> Result<Clip> {
    let l = h.leg_length;
    let g = 9.81f32;
    let rise = 0.22 * l;
    let flight = 2.0 * (2.0 * rise / g).sqrt();
    // Stand, crouch, take off, fly, land, absorb, recover, stand.
    let times = [0.0, 0.45, 0.75, 0.75 + flight * 0.5, 0.75 + flight, 0.75 + flight + 0.25, 0.75 + flight + 0.7];
    let end = o.seconds.max(times[6] + 0.2);
    let root0 = h.body.bind[0];
    let stand_y = root0.y - 0.004 * l;
    let heights = [
        stand_y,
        stand_y - 0.28 * l,
        stand_y + 0.03 * l,
        stand_y + 0.03 * l + rise,
        stand_y + 0.03 * l,
        stand_y - 0.22 * l,
        stand_y,
    ];
    let arms = [0.0, -45.0, 150.0, 120.0, 60.0, -20.0, 0.0];
    let feet_pitch = [0.0, 0.0, -20.0, -25.0, -15.0, 0.0, 0.0];
    let mut clip = Clip::new("jump", o.fps);
    clip.planted = true;
    let n = (end * o.fps).round() as u32;
    let mut frames: Vec<u32> = (0..=n).step_by(o.key_every as usize).collect();
    if *frames.last().unwrap() != n {
        frames.push(n);
    }
    for &f in &frames {
        let t = f as f32 / o.fps;
        let i = times.iter().rposition(|&x| x <= t).unwrap_or(0).min(times.len() - 2);
        let u = smooth((t - times[i]) / (times[i + 1] - times[i]));
        let lerp = |v: &[f32; 7]| v[i] + (v[i + 1] - v[i]) * u;
        let in_air = t > times[2] && t < times[4];
        let y = if in_air {
            // Ballistic between take-off and landing.
            let s = (t - times[2]) / flight;
            heights[2] + 4.0 * rise * s * (1.0 - s)
        } else {
            lerp(&heights)
        };
        let mut pose = h.body.rest_pose();
        pose.root = Vec3::new(root0.x, y, root0.z);
        let a = lerp(&arms);
        upper_body(h, &mut pose, [a, a], 20.0, 0.0);
        let p = lerp(&feet_pitch).to_radians();
        for k in 0..2 {
            let leg = h.legs[k].clone();
            let (mut target, dir) = foot_targets(h, &leg, leg.toe, p, false);
            if in_air {
                // Tuck: the feet come up under the body.
                let s = (t - times[2]) / flight;
                target.y += 0.25 * l * crate::geom::sin(std::f32::consts::PI * s) + (y - heights[2]);
            }
            solve_leg(h, &mut pose, &leg, target);
            set_foot(h, &mut pose, &leg, dir);
        }
        let pose = h.body.clamp(&pose).0;
        clip.keys.push(Key { frame: f, pose, contact: [!in_air, !in_air] });
    }
    Ok(clip)
}
