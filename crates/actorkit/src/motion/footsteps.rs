//! Walk, run and marking time from a footstep plan (what `gait::synthesize` runs for them), in
//! phases: the timing (cadence, stride, speed, ramps at the start and stop), each foot's stances,
//! the foot state at any time (a planted foot rolling heel → flat → toe, a swinging foot rising,
//! travelling and coming down), the hips' height per key (as high as the planted legs reach
//! within their limits, ballistic through a flight), the key poses, and a bisection on the swing
//! foot's lift for the gait's peak knee flexion.

use super::humanoid::{set_foot, solve_leg, Humanoid, Leg};
use super::shape::{foot_targets, long_foot, min_jerk, pitch, smooth, upper_body, Gait, Options, Spec};
use super::swing::{swing_foot, FootAim, Swing, SwingShape, SLOW_SWING};
use crate::clip::{Clip, Interp, Key};
use crate::pose::Pose;
use crate::{Error, Result};
use glam::Vec3;

/// One foot's time on the ground: it lands at `land` (heel at `at`, world xz) and lifts at `lift`.
#[derive(Debug, Clone, Copy)]
struct Stance {
    land: f32,
    lift: f32,
    at: Vec3,
}

/// A foot at a moment.
struct FootState {
    aim: FootAim,
    planted: bool,
    /// How far a swinging foot is lifted above its ground path.
    lifted: f32,
    /// A planted foot's pivot, its pitch, and whether the pivot is the heel.
    pivot: Option<(Vec3, f32, bool)>,
}

/// The footstep plan of one gait for one rig: timing and stances.
struct Plan<'a> {
    h: &'a Humanoid,
    gait: Gait,
    spec: Spec,
    o: Options,
    /// Leg length, step length, cruising speed.
    l: f32,
    step_len: f32,
    speed: f32,
    stance_t: f32,
    /// Standing still until `t0`, speeding up over `ramp`, slowing down from `t_dec`.
    t0: f32,
    ramp: f32,
    t_dec: f32,
    moving: bool,
    /// The last frame.
    n: u32,
    root0: Vec3,
    hip_offsets: [Vec3; 2],
    stances: [Vec<Stance>; 2],
    /// Root travel at each step of `travel_dt` (the speed's running sum, made once: the build
    /// asks for it at every sample of every trial lift).
    travelled: Vec<f32>,
    /// The highest the hips may ride, every `reach_dt`: as high as the planted legs reach,
    /// the valley between two steps rounded (see [`HIP_BEND`]).
    hip_top: Vec<f32>,
}

/// The sharpest the hips' path may bend upward (m/s², an upward acceleration): where the
/// planted legs' reach has a kink (the valley of double support) the hips pass below it on a
/// parabola of this curvature, as a person's centre of mass does (up to ≈ 0.5 g at a brisk walk),
/// and ride as high as the legs reach everywhere else — up over the stance leg.
const HIP_BEND: f32 = 0.5 * 9.81;

/// Samples of the legs' reach per frame, and how far (s) either side the rounding looks.
const REACH_PER_FRAME: f32 = 2.0;
/// The share of a stance after which the heel rises (the foot rolls onto its toe).
const TOE_ROLL_FROM: f32 = 0.7;
const HIP_BEND_WINDOW_S: f32 = 0.3;
/// Marking time, an arm swings fully when one foot is this far (in leg lengths) above the other.
const ARM_FULL_LIFT: f32 = 0.15;

pub(super) fn stepping(h: &Humanoid, gait: Gait, spec: Spec, o: &Options) -> Result<Clip> {
    Ok(Plan::new(h, gait, spec, o)?.build())
}

impl<'a> Plan<'a> {
    /// Timing, then footsteps: the right foot leads; each foot lands under the hip at its
    /// mid-stance.
    fn new(h: &'a Humanoid, gait: Gait, spec: Spec, o: &Options) -> Result<Plan<'a>> {
        let l = h.leg_length;
        let cadence = spec.cadence * (0.9 / l).sqrt();
        // A stride is a whole (even) number of frames.
        let stride = (2.0 * 60.0 / cadence * o.fps).round().max(4.0) / o.fps;
        let step_len = spec.step * l;
        let speed = step_len * 2.0 / stride;
        let (stance_t, swing_t) = (spec.duty * stride, (1.0 - spec.duty) * stride);
        let end = o.seconds;
        // Timeline: stand still, first step, cycles, last step, stand still.
        let t0 = 0.3;
        // Speed up and slow down no faster than a person can (about 3 m/s²), and over a step at least.
        let ramp = (stride * 0.5).max(speed / 3.0);
        let t_dec = (end - 0.45 - ramp - swing_t).max(t0 + ramp);
        if end < t0 + stride + 0.5 {
            return Err(Error::Input(format!("a {} needs at least {:.1} s", gait.as_str(), t0 + stride + 0.5)));
        }
        let root0 = h.body.bind[0];
        let mut plan = Plan {
            h,
            gait,
            spec,
            o: *o,
            l,
            step_len,
            speed,
            stance_t,
            t0,
            ramp,
            t_dec,
            moving: gait != Gait::MarkTime,
            n: (end * o.fps).round() as u32,
            root0,
            hip_offsets: [0, 1].map(|k| h.body.bind[h.legs[k].hip] - root0),
            stances: [Vec::new(), Vec::new()],
            travelled: Vec::new(),
            hip_top: Vec::new(),
        };
        plan.travelled = plan.running_travel(end + 1.0);
        for k in 0..2 {
            let leg = &h.legs[k];
            let mut st = vec![Stance { land: f32::NEG_INFINITY, lift: 0.0, at: leg.heel }];
            let mut lift = t0 + if k == 1 { 0.0 } else { stride * 0.5 };
            st[0].lift = lift;
            loop {
                let land = lift + swing_t;
                let last = lift + stride >= t_dec + ramp;
                let next_lift = if last { f32::INFINITY } else { land + stance_t };
                let under = stance_t * under_hip_at(spec.duty, leg.toe.z - leg.heel.z, l);
                let mid = if last { (land + end).min(land + under) } else { land + under };
                let ankle_to_heel = leg.end_bind(&h.body).z - leg.heel.z;
                let z = if plan.moving {
                    plan.hip_mid(mid) - ankle_to_heel - (root0.z - h.body.bind[leg.hip].z)
                } else {
                    leg.heel.z
                };
                st.push(Stance { land, lift: next_lift, at: Vec3::new(leg.heel.x, leg.heel.y, z) });
                if last {
                    break;
                }
                lift = next_lift;
            }
            plan.stances[k] = st;
        }
        plan.hip_top = plan.hip_tops(end);
        Ok(plan)
    }

    /// Speed at time t: ramping up from rest after `t0`, down to rest from `t_dec`.
    fn vel(&self, t: f32) -> f32 {
        if self.moving {
            self.speed * smooth((t - self.t0) / self.ramp) * (1.0 - smooth((t - self.t_dec) / self.ramp))
        } else {
            0.0
        }
    }

    /// The integration step of the root travel.
    fn travel_dt(&self) -> f32 {
        1.0 / (self.o.fps * 8.0)
    }

    /// The speed's running sum at every integration step up to `until`.
    fn running_travel(&self, until: f32) -> Vec<f32> {
        let dt = self.travel_dt();
        let steps = (until / dt).floor().max(0.0) as usize;
        let mut sum = 0.0f32;
        let mut out = Vec::with_capacity(steps + 1);
        out.push(0.0);
        for i in 0..steps {
            sum += self.vel((i as f32 + 0.5) * dt) * dt;
            out.push(sum);
        }
        out
    }

    /// Root travel: the speed integrated finely.
    fn travel(&self, t: f32) -> f32 {
        let dt = self.travel_dt();
        let steps = (t / dt).floor().max(0.0) as usize;
        let before = match self.travelled.get(steps) {
            Some(&d) => d,
            None => (0..steps).map(|i| self.vel((i as f32 + 0.5) * dt) * dt).sum::<f32>(),
        };
        before + self.vel(t) * (t - steps as f32 * dt)
    }

    fn hip_mid(&self, t: f32) -> f32 {
        self.root0.z + self.travel(t)
    }

    /// How much of the gait is under way at t (0 standing, 1 cruising): scales lean, dip, arms.
    fn amount_at(&self, t: f32) -> f32 {
        if self.moving {
            self.vel(t) / self.speed
        } else if t > self.t0 && t < self.t_dec + self.ramp {
            1.0
        } else {
            0.0
        }
    }

    /// Foot `k` at time t, the root's heights (once planned) placing a swinging foot.
    fn foot(&self, k: usize, t: f32, ys: Option<&Heights>) -> FootState {
        let (h, spec, l) = (self.h, &self.spec, self.l);
        let leg = &h.legs[k];
        let st = &self.stances[k];
        let i = st.iter().rposition(|s| s.land <= t).unwrap_or(0);
        let s = st[i];
        if t < s.lift {
            // On the ground: heel rocker, flat, toe rocker.
            // The first stance (standing before the first step) rolls onto its toe over the
            // last stance-length before it lifts, like any other: a flat foot lifting at once
            // would tip a long foot's toe down and drag it.
            let u = match (s.land.is_finite(), s.lift.is_finite()) {
                (true, true) => (t - s.land) / (s.lift - s.land),
                (false, true) => (1.0 - (s.lift - t) / self.stance_t).max(0.0),
                _ => 0.5,
            };
            let foot_len = leg.toe.z - leg.heel.z;
            let (hs, to) = rockers(spec, foot_len, l);
            let first = !s.land.is_finite();
            let (p, heel_pivot) = if u < 0.12 && !first {
                (hs * (1.0 - smooth(u / 0.12)), true)
            } else if u > TOE_ROLL_FROM && s.lift.is_finite() {
                (-to * smooth((u - TOE_ROLL_FROM) / (1.0 - TOE_ROLL_FROM)), false)
            } else {
                (0.0, true)
            };
            let pivot = if heel_pivot { s.at } else { s.at + Vec3::Z * foot_len };
            let (a, d) = foot_targets(h, leg, pivot, p, heel_pivot);
            let aim = FootAim { target: a, dir: d, share: 0.0 };
            return FootState { aim, planted: true, lifted: 0.0, pivot: Some((pivot, p, heel_pivot)) };
        }
        // In the air: from toe-off to the next heel strike. The foot travels ahead (coming to
        // rest over its footstep before it lands, so it does not skid in; at once from toe-off,
        // on a smoothstep: on a min-jerk path it lagged behind the hips, where only the knee
        // could lift it, and the run's heel whipped up 0.7 m) while the knee follows
        // the swing's curve: the ankle is as far from the hip as that knee makes it.
        let next = st[i + 1];
        let w = (t - s.lift) / (next.land - s.lift);
        let foot_len = leg.toe.z - leg.heel.z;
        let (hs, to) = rockers(spec, foot_len, l);
        let (a0, _) = foot_targets(h, leg, s.at + Vec3::Z * foot_len, -to, false);
        let (a1, _) = foot_targets(h, leg, next.at, hs, true);
        let shape = SwingShape::of(self.gait, long_foot(foot_len, l));
        let mut a = a0.lerp(a1, smooth(w / shape.arrive));
        let ground = a0.y + (a1.y - a0.y) * min_jerk(w);
        let p = -to + (hs + to) * smooth(w);
        let dir = pitch(p) * (leg.toe - leg.heel).normalize_or_zero();
        // Before the heights are planned (which only ask which feet are down): the ground path.
        let Some(ys) = ys else {
            a.y = ground;
            return FootState { aim: FootAim { target: a, dir, share: w }, planted: false, lifted: 0.0, pivot: None };
        };
        let hip_at = |t: f32| Vec3::new(self.root0.x, ys.at(t), self.root0.z + self.travel(t)) + self.hip_offsets[k];
        // The gait's peak is the rig's knee bend from its rest (an inferred knee may sit off the
        // hip–ankle line, so the rest leg already reads bent); slower steps (the first and the
        // last) swing the knee less, as slower walks do.
        let pace = self.amount_at(0.5 * (s.lift + next.land));
        let swing = Swing {
            ends: [a0, a1],
            bones: [leg.thigh, leg.shank],
            rest: h.body.bind[leg.hip].distance(leg.end_bind(&h.body)),
            peak: spec.knee_peak.to_radians() * (SLOW_SWING + (1.0 - SLOW_SWING) * pace),
            shape,
            leg: l,
        };
        a.y = swing.ankle_height(w, [hip_at(s.lift), hip_at(t), hip_at(next.land)], a, ground);
        FootState { aim: FootAim { target: a, dir, share: w }, planted: false, lifted: a.y - ground, pivot: None }
    }

    /// Key frames: every `key_every` frames, the last one, and every landing and lift-off (and
    /// the frames that bracket them), so contacts change on keys whatever the key spacing.
    fn key_frames(&self) -> Vec<u32> {
        let n = self.n;
        let mut frames: Vec<u32> = (0..=n).step_by(self.o.key_every as usize).collect();
        frames.push(n);
        for st in &self.stances {
            for s in st {
                for t in [s.land, s.lift] {
                    if t.is_finite() {
                        let f = (t * self.o.fps).round() as i64;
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
        frames
    }

    /// The spacing of [`Plan::hip_top`].
    fn reach_dt(&self) -> f32 {
        1.0 / (self.o.fps * REACH_PER_FRAME)
    }

    /// The legs' reach sampled to `end`, rounded from below by upward parabolas of curvature
    /// [`HIP_BEND`] (an erosion: each sample is the lowest of the reach nearby plus a/2·s²).
    fn hip_tops(&self, end: f32) -> Vec<f32> {
        let dt = self.reach_dt();
        let reach: Vec<f32> = (0..=(end / dt).ceil() as usize).map(|i| self.reach_y(i as f32 * dt)).collect();
        let w = (HIP_BEND_WINDOW_S / dt).round() as usize;
        let bend = |d: usize| 0.5 * HIP_BEND * (d as f32 * dt).powi(2);
        (0..reach.len())
            .map(|i| {
                let (a, b) = (i.saturating_sub(w), (i + w).min(reach.len() - 1));
                (a..=b).map(|j| reach[j] + bend(i.abs_diff(j))).fold(f32::INFINITY, f32::min)
            })
            .collect()
    }

    /// [`Plan::hip_top`] at time t.
    fn hip_top_at(&self, t: f32) -> f32 {
        let x = (t / self.reach_dt()).max(0.0);
        let i = (x.floor() as usize).min(self.hip_top.len() - 1);
        let j = (i + 1).min(self.hip_top.len() - 1);
        let w = (x - i as f32).clamp(0.0, 1.0);
        self.hip_top[i] * (1.0 - w) + self.hip_top[j] * w
    }

    /// Hip height: as high as the planted legs reach at t.
    fn reach_y(&self, t: f32) -> f32 {
        let (h, root0) = (self.h, self.root0);
        let root_z = root0.z + self.travel(t);
        let mut y = root0.y - 0.004 * self.l;
        for k in 0..2 {
            let FootState { aim, planted, .. } = self.foot(k, t, None);
            let a = aim.target;
            if planted {
                let hip = Vec3::new(root0.x, 0.0, root_z) + self.hip_offsets[k];
                let r = 0.993 * (h.legs[k].thigh + h.legs[k].shank);
                let dxz = Vec3::new(a.x - hip.x, 0.0, a.z - hip.z).length().min(r);
                y = y.min(a.y + (r * r - dxz * dxz).sqrt() - self.hip_offsets[k].y);
            }
        }
        y
    }

    /// The root's height at key time t and whether a foot is down then: as high as the planted
    /// legs reach (smoothed over a window), less the stance knee dip, lowered until every
    /// planted leg reaches its foot within its limits (a trailing leg cannot extend the hip past
    /// 15°).
    fn hip_height(&self, t: f32) -> (f32, bool) {
        let (h, spec, root0, l) = (self.h, &self.spec, self.root0, self.l);
        let y = self.hip_top_at(t);
        let mut dip = 0.0f32;
        let mut any = false;
        for k in 0..2 {
            let planted = self.foot(k, t, None).planted;
            any |= planted;
            let st = &self.stances[k];
            let i = st.iter().rposition(|s| s.land <= t).unwrap_or(0);
            let s = st[i];
            if planted && s.land.is_finite() && s.lift.is_finite() {
                let u = (t - s.land) / (s.lift - s.land);
                let knee = spec.knee_stance.to_radians() * loading(u);
                dip = dip.max(h.legs[k].thigh * (1.0 - crate::geom::cos(knee)) * 0.8);
            }
        }
        let mut y = y - dip * self.amount_at(t).max(0.3);
        let fits = |y: f32| -> bool {
            let mut pose = h.body.rest_pose();
            pose.root = Vec3::new(root0.x, y, root0.z + self.travel(t));
            upper_body(h, &mut pose, [0.0, 0.0], 0.0, spec.lean * self.amount_at(t));
            (0..2).all(|k| {
                let FootState { aim, planted, .. } = self.foot(k, t, None);
                let a = aim.target;
                if !planted {
                    return true;
                }
                let leg = h.legs[k].clone();
                solve_leg(h, &mut pose, &leg, a);
                let excess = h.body.limits[leg.hip].excess(pose.angles[leg.hip]);
                let reach = h.body.world(&pose, leg.ankle.unwrap_or(leg.knee)).pos;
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
    }

    /// Through a flight (no foot down between keys), the ballistic arc the bake will give the
    /// root, so swing feet stay where planned.
    fn flights(&self, frames: &[u32], heights: &mut [(f32, bool)]) {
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
                let span = (frames[b] - frames[a]) as f32 / self.o.fps;
                for j in i..b {
                    let s = (frames[j] - frames[a]) as f32 / (frames[b] - frames[a]) as f32;
                    heights[j].0 = ya + (yb - ya) * s + 0.5 * 9.81 * span * span * s * (1.0 - s);
                }
            }
            i = b;
        }
    }

    /// The key pose at time t with the root at its planned height: arms swinging against the
    /// legs, each foot planted on its pivot or swung to its target. Returns it clamped and its
    /// contacts.
    fn key_pose(&self, t: f32, ys: &Heights) -> (Pose, [bool; 2]) {
        let (h, spec, root0) = (self.h, &self.spec, self.root0);
        let feet = [0, 1].map(|k| self.foot(k, t, Some(ys)));
        let contact = feet.each_ref().map(|f| f.planted);
        let lifts = feet.each_ref().map(|f| f.lifted);
        let amount = self.amount_at(t);
        let mut pose = h.body.rest_pose();
        pose.root = Vec3::new(root0.x, ys.at(t), root0.z + self.travel(t));
        // Arms swing against the legs: an arm goes back as its own foot goes ahead.
        let ahead = |k: usize| {
            if self.moving {
                ((feet[k].aim.target.z - pose.root.z) / (0.5 * self.step_len).max(1e-6)).clamp(-1.0, 1.0)
            } else {
                ((lifts[1 - k] - lifts[k]) / (ARM_FULL_LIFT * self.l)).clamp(-1.0, 1.0)
            }
        };
        let swing = [-spec.arm_swing * ahead(0) * amount, -spec.arm_swing * ahead(1) * amount];
        upper_body(h, &mut pose, swing, spec.elbow * amount.max(0.25), spec.lean * amount);
        for k in 0..2 {
            let leg = h.legs[k].clone();
            match feet[k].pivot {
                Some((pivot, p, heel_pivot)) => place_foot(h, &mut pose, &leg, pivot, p, heel_pivot),
                None => swing_foot(h, spec, &mut pose, &leg, k, &feet[k].aim),
            }
        }
        (h.body.clamp(&pose).0, contact)
    }

    /// The clip: the root's height at every key, then the key poses.
    fn build(&self) -> Clip {
        let mut clip = Clip::new(self.gait.as_str(), self.o.fps);
        clip.interp = Interp::Linear;
        clip.planted = true;
        let frames = self.key_frames();
        let mut heights: Vec<(f32, bool)> = frames.iter().map(|&f| self.hip_height(f as f32 / self.o.fps)).collect();
        self.flights(&frames, &mut heights);
        let ys = Heights { fps: self.o.fps, y: heights.iter().map(|h| h.0).collect(), frames };
        for &f in &ys.frames {
            let (pose, contact) = self.key_pose(f as f32 / self.o.fps, &ys);
            clip.keys.push(Key { frame: f, pose, contact: contact.into() });
        }
        clip
    }
}

/// The stance knee's give over a stance (0…1 at share u): people's knee flexes as the leg takes
/// the weight (a peak at ≈ 15 % of the cycle, a quarter of the stance) and is straight again by
/// mid-stance.
fn loading(u: f32) -> f32 {
    const LOADING_PEAK: f32 = 0.25;
    crate::geom::sin(std::f32::consts::PI * (u / (2.0 * LOADING_PEAK)).min(1.0)).max(0.0)
}

/// The root's planned height at the key frames, read at any time between them.
struct Heights {
    fps: f32,
    frames: Vec<u32>,
    y: Vec<f32>,
}

impl Heights {
    fn at(&self, t: f32) -> f32 {
        let f = t * self.fps;
        let j = self.frames.partition_point(|&k| (k as f32) < f);
        if j == 0 {
            return self.y[0];
        }
        if j >= self.frames.len() {
            return self.y[self.y.len() - 1];
        }
        let (fa, fb) = (self.frames[j - 1] as f32, self.frames[j] as f32);
        let u = ((f - fa) / (fb - fa).max(1e-6)).clamp(0.0, 1.0);
        self.y[j - 1] + (self.y[j] - self.y[j - 1]) * u
    }
}

/// The share of a stance at which the ankle passes under the hip. Where both feet are down at a
/// heel strike (a walk), it is where the leading and the trailing ankle are as far ahead as
/// behind the hip then (a quarter stride from each), so both legs reach the same height and the
/// hips glide from one stance to the next; people's shank is upright at about this point (≈ 28 %
/// of the cycle). Without double support (a run): see [`RUN_UNDER_HIP`]. For a foot half as
/// long as the leg or longer (a robot's, a toy's: rolling over it moves the contact more than
/// the ankle does), mid-stance.
fn under_hip_at(duty: f32, foot_len: f32, leg: f32) -> f32 {
    let person = if duty < 0.5 { RUN_UNDER_HIP } else { 0.25 / duty };
    person + (0.5 - person) * long_foot(foot_len, leg)
}

/// A runner's foot lands close ahead of the hips and pushes off far behind them: the ankle is
/// under the hip at this share of the stance.
const RUN_UNDER_HIP: f32 = 0.3;

/// Heel-strike and toe-off pitch (radians), capped so that rolling over a long foot (a robot's)
/// lifts the ankle no more than a tenth of the leg.
fn rockers(spec: &Spec, foot_len: f32, leg: f32) -> (f32, f32) {
    let cap = crate::geom::asin((0.1 * leg / foot_len.max(1e-6)).min(1.0));
    (spec.heel_strike.to_radians().min(cap), spec.toe_off.to_radians().min(cap))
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
        let sole = h.body.world(pose, leg.sole_joint).rot * (leg.toe - leg.heel);
        let achieved = crate::geom::atan2(sole.y, Vec3::new(sole.x, 0.0, sole.z).length());
        if (achieved - p).abs() < 0.2f32.to_radians() {
            return;
        }
        p = achieved;
    }
}
