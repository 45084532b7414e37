//! Edits: functions clip → clip that keep every joint inside its limits and say what they clamped.
//! Key set / delete / move, copy / paste / mirror pose, amplitude (×t per joint, kind or whole
//! clip), frequency (in-between frames), blends of several clips time-normalised on their foot
//! strikes, and generated transitions from any frame of one clip to the most similar pose of
//! another (paper §3).

use crate::clip::{Clip, Feet, Key};
use crate::pose::{Body, Pose};
use crate::rig::anatomy::{Angles, Axis, JointKind, Side};
use crate::{Error, Result};

/// One clamp an edit made: which key frame, joint and axis, and by how much (degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct Clamp {
    pub frame: u32,
    pub joint: String,
    pub axis: Axis,
    pub by_deg: f32,
}

fn clamp_pose(body: &Body, frame: u32, pose: &Pose, out: &mut Vec<Clamp>) -> Pose {
    let mut p = pose.clone();
    for j in 1..body.len() {
        let (a, moved) = body.limits[j].clamp(pose.angles[j]);
        for axis in moved {
            out.push(Clamp {
                frame,
                joint: body.names[j].clone(),
                axis,
                by_deg: (pose.angles[j].get(axis) - a.get(axis)).to_degrees(),
            });
        }
        p.angles[j] = a;
    }
    p
}

/// Sets (or replaces) the key at `frame`, clamped into the limits.
pub fn set_key(body: &Body, clip: &Clip, frame: u32, pose: &Pose, contact: Feet) -> (Clip, Vec<Clamp>) {
    let mut clamps = Vec::new();
    let pose = clamp_pose(body, frame, pose, &mut clamps);
    let mut c = clip.clone();
    match c.keys.binary_search_by_key(&frame, |k| k.frame) {
        Ok(i) => c.keys[i] = Key { frame, pose, contact },
        Err(i) => c.keys.insert(i, Key { frame, pose, contact }),
    }
    (c, clamps)
}

pub fn delete_key(clip: &Clip, frame: u32) -> Result<Clip> {
    let i = clip.key_at(frame).ok_or_else(|| Error::Input(format!("no key at frame {frame}")))?;
    let mut c = clip.clone();
    c.keys.remove(i);
    Ok(c)
}

/// Moves the key at `from` to `to` (replacing a key already there).
pub fn move_key(clip: &Clip, from: u32, to: u32) -> Result<Clip> {
    let i = clip.key_at(from).ok_or_else(|| Error::Input(format!("no key at frame {from}")))?;
    let mut c = clip.clone();
    let mut k = c.keys.remove(i);
    k.frame = to;
    if let Some(j) = c.key_at(to) {
        c.keys.remove(j);
    }
    let at = c.keys.partition_point(|x| x.frame < to);
    c.keys.insert(at, k);
    Ok(c)
}

/// The pose with left and right exchanged: each joint takes its counterpart's angles (the frames
/// are mirrored already, so the numbers carry over); centre joints and the root negate askew and
/// roll, and the root crosses to the other side of the mid-plane.
pub fn mirror_pose(body: &Body, pose: &Pose) -> Pose {
    let mut out = pose.clone();
    for j in 0..body.len() {
        let twin = match body.sides[j] {
            Side::Center => None,
            s => {
                let other = if s == Side::Left { Side::Right } else { Side::Left };
                (0..body.len()).find(|&k| {
                    body.kinds[k] == body.kinds[j]
                        && body.sides[k] == other
                        && mirror_name(&body.names[j]) == body.names[k]
                })
            }
        };
        out.angles[j] = match twin {
            Some(k) => pose.angles[k],
            None if body.sides[j] == Side::Center => {
                Angles { askew: -pose.angles[j].askew, roll: -pose.angles[j].roll, ..pose.angles[j] }
            }
            None => pose.angles[j],
        };
    }
    out.root.x = 2.0 * body.bind[0].x - pose.root.x;
    out
}

fn mirror_name(n: &str) -> String {
    if let Some(b) = n.strip_suffix("_l") {
        format!("{b}_r")
    } else if let Some(b) = n.strip_suffix("_r") {
        format!("{b}_l")
    } else {
        n.replace("_l_", "_r_").replace("_r_", "_l_")
    }
}

/// Which joints an amplitude factor applies to: a joint name, a joint kind (`knee`), a kind and
/// side (`knee_l` is also a name), or `all`.
pub fn select(body: &Body, what: &str) -> Result<Vec<usize>> {
    let w = what.trim().to_lowercase();
    let by_name: Vec<usize> = (1..body.len()).filter(|&j| body.names[j].to_lowercase() == w).collect();
    if !by_name.is_empty() {
        return Ok(by_name);
    }
    if w == "all" {
        return Ok((1..body.len()).collect());
    }
    let kinds = [
        JointKind::Neck,
        JointKind::Waist,
        JointKind::Shoulder,
        JointKind::Elbow,
        JointKind::Wrist,
        JointKind::Hip,
        JointKind::Knee,
        JointKind::Ankle,
        JointKind::Generic,
    ];
    if let Some(k) = kinds.iter().find(|k| k.as_str() == w) {
        return Ok((1..body.len()).filter(|&j| body.kinds[j] == *k).collect());
    }
    Err(Error::Input(format!(
        "no joint or joint kind \"{what}\" (try a joint name from the rig report, a kind such as knee, or all)"
    )))
}

/// Multiplies the rotations of the chosen joints by `t` (angles from neutral; an ankle's from its
/// 90°), clamped into the limits: t = 2 doubles a 15° forearm swing to 30°.
pub fn amplitude(body: &Body, clip: &Clip, joints: &[usize], t: f32) -> Result<(Clip, Vec<Clamp>)> {
    if !(t.is_finite() && t >= 0.0) {
        return Err(Error::Input(format!("amplitude must be a number ≥ 0, not {t}")));
    }
    let mut c = clip.clone();
    let mut clamps = Vec::new();
    for k in &mut c.keys {
        for &j in joints {
            let a = k.pose.angles[j];
            k.pose.angles[j] = Angles { bend: a.bend * t, askew: a.askew * t, roll: a.roll * t };
        }
        k.pose = clamp_pose(body, k.frame, &k.pose, &mut clamps);
    }
    Ok((c, clamps))
}

/// The usual number of frames between keys (the median gap).
pub fn key_spacing(clip: &Clip) -> f32 {
    let mut gaps: Vec<u32> = clip.keys.windows(2).map(|w| w[1].frame - w[0].frame).collect();
    gaps.sort_unstable();
    gaps.get(gaps.len() / 2).copied().unwrap_or(1) as f32
}

/// Frequency: stretches the clip so that keys usually have `n` in-between frames (fewer: faster).
pub fn set_inbetweens(clip: &Clip, n: u32) -> Clip {
    retime(clip, (n + 1) as f32 / key_spacing(clip))
}

/// Scales every key's frame by `factor` (two keys never share a frame).
pub fn retime(clip: &Clip, factor: f32) -> Clip {
    let mut c = clip.clone();
    let mut last: Option<u32> = None;
    for k in &mut c.keys {
        let mut f = (k.frame as f32 * factor).round().max(0.0) as u32;
        if let Some(l) = last {
            f = f.max(l + 1);
        }
        k.frame = f;
        last = Some(f);
    }
    c
}

/// Frames where foot `k`'s contact turns off (lift-offs), in order.
fn lifts(clip: &Clip, k: usize) -> Vec<f32> {
    let mut out = Vec::new();
    let mut prev = clip.contact(0.0)[k];
    for f in 1..=clip.last_frame() {
        let c = clip.contact(f as f32)[k];
        if prev && !c {
            out.push(f as f32);
        }
        prev = c;
    }
    out
}

/// Foot strikes of a clip: frames where a foot's contact turns on, in order, with the foot.
fn strikes(clip: &Clip) -> Vec<(f32, usize)> {
    let mut out = Vec::new();
    let last = clip.last_frame();
    let mut prev = clip.contact(0.0);
    for f in 1..=last {
        let c = clip.contact(f as f32);
        for k in 0..2 {
            if c[k] && !prev[k] {
                out.push((f as f32, k));
            }
        }
        prev = c;
    }
    out
}

/// Blends clips with weights summing to 1 (a% run + b% walk). Cycles are time-normalised on
/// their foot strikes (the n-th strike of every clip happens together, on the weighted mean of
/// their frames), so feet land together instead of fighting.
pub fn blend(body: &Body, parts: &[(&Clip, f32)]) -> Result<Clip> {
    if parts.is_empty() {
        return Err(Error::Input("a blend needs at least one clip".into()));
    }
    let total: f32 = parts.iter().map(|p| p.1).sum();
    if parts.iter().any(|p| !(p.1.is_finite() && p.1 >= 0.0)) || (total - 1.0).abs() > 1e-3 {
        return Err(Error::Input(format!("blend weights must be ≥ 0 and add up to 100 %, not {:.1} %", total * 100.0)));
    }
    let tl = Timeline::of(parts);
    let down = stances(parts, &tl);
    let fps = parts[0].0.fps;
    let mut out =
        Clip::new(&parts.iter().map(|p| format!("{}:{:.0}", p.0.name, p.1 * 100.0)).collect::<Vec<_>>().join("+"), fps);
    out.planted = parts.iter().any(|p| p.0.planted);
    out.interp = parts[0].0.interp;
    let last = tl.out_anchor.last().copied().unwrap_or(0.0).round() as u32;
    for f in 0..=last {
        out.keys.push(blended_key(body, parts, &tl, &down, f as f32));
    }
    Ok(out)
}

/// The clips' foot strikes aligned: the n-th matched strike of every clip happens together, on
/// the weighted mean of their frames; between anchors (frame 0, the strikes, the ends) time runs
/// piecewise linearly.
struct Timeline {
    /// How many strikes match (the common prefix with the same foot order), and the first
    /// clip's strike sequence (frame, foot).
    n: usize,
    lists: Vec<Vec<(f32, usize)>>,
    /// Each clip's anchor frames, and the blend's.
    anchors: Vec<Vec<f32>>,
    out_anchor: Vec<f32>,
}

impl Timeline {
    fn of(parts: &[(&Clip, f32)]) -> Timeline {
        let lists: Vec<Vec<(f32, usize)>> = parts.iter().map(|p| strikes(p.0)).collect();
        let mut n = lists.iter().map(Vec::len).min().unwrap_or(0);
        for i in 0..n {
            if lists.iter().any(|l| l[i].1 != lists[0][i].1) {
                n = i;
                break;
            }
        }
        // After the last matched strike every clip runs on for as long as the shortest does, so
        // a long walk's further steps are not squeezed against a short capture's last frames.
        let last_strike = |l: &[(f32, usize)]| if n > 0 { l[n - 1].0 } else { 0.0 };
        let tail = (parts.iter().zip(&lists))
            .map(|(p, l)| p.0.last_frame() as f32 - last_strike(l))
            .fold(f32::INFINITY, f32::min);
        let anchors: Vec<Vec<f32>> = (parts.iter().zip(&lists))
            .map(|(p, l)| {
                let mut a = vec![0.0];
                a.extend(l[..n].iter().map(|s| s.0));
                a.push((last_strike(l) + tail).min(p.0.last_frame() as f32));
                a
            })
            .collect();
        let out_anchor: Vec<f32> =
            (0..anchors[0].len()).map(|i| parts.iter().zip(&anchors).map(|(p, a)| p.1 * a[i]).sum::<f32>()).collect();
        Timeline { n, lists, anchors, out_anchor }
    }

    /// Where clip `i`'s frame `f` lands in the blend's timeline.
    fn to_out(&self, i: usize, f: f32) -> f32 {
        let (a, out_anchor) = (&self.anchors[i], &self.out_anchor);
        let seg = a.windows(2).position(|w| f <= w[1]).unwrap_or(a.len().saturating_sub(2));
        let s = if a[seg + 1] > a[seg] { (f - a[seg]) / (a[seg + 1] - a[seg]) } else { 0.0 };
        out_anchor[seg] + s * (out_anchor[seg + 1] - out_anchor[seg])
    }
}

/// Each foot is down from its strike to the weighted mean of the clips' lift-offs, so a blend of
/// a walk (long stance) and a run (flight) gets one consistent stance length.
fn stances(parts: &[(&Clip, f32)], tl: &Timeline) -> [Vec<(f32, f32)>; 2] {
    let (anchors, lists, out_anchor) = (&tl.anchors, &tl.lists, &tl.out_anchor);
    let to_out = |i: usize, f: f32| tl.to_out(i, f);
    let mut down: [Vec<(f32, f32)>; 2] = [Vec::new(), Vec::new()];
    for k in 0..2 {
        let per_clip: Vec<Vec<f32>> =
            (0..parts.len()).map(|i| lifts(parts[i].0, k).into_iter().map(|f| to_out(i, f)).collect()).collect();
        let m = per_clip.iter().map(Vec::len).min().unwrap_or(0);
        let lift: Vec<f32> = (0..m).map(|j| parts.iter().zip(&per_clip).map(|(p, l)| p.1 * l[j]).sum()).collect();
        let mut start = if parts[0].0.contact(0.0)[k] { Some(0.0) } else { None };
        let strikes_k: Vec<f32> =
            (1..anchors[0].len() - 1).filter(|&i| lists[0][i - 1].1 == k).map(|i| out_anchor[i]).collect();
        let (mut si, mut li) = (0, 0);
        loop {
            match start {
                Some(s0) => {
                    let end = lift.iter().skip(li).copied().find(|&l| l > s0).unwrap_or(f32::INFINITY);
                    li = lift.iter().position(|&l| l > s0).map(|p| p + 1).unwrap_or(lift.len());
                    down[k].push((s0, end));
                    start = None;
                    if !end.is_finite() {
                        break;
                    }
                }
                None => match strikes_k.get(si) {
                    Some(&s1) => {
                        si += 1;
                        start = Some(s1);
                    }
                    None => break,
                },
            }
            let _ = li;
        }
    }
    down
}

/// The blend's key at frame f: every clip sampled at its aligned time, angles and root mixed by
/// weight (fading to the heaviest clip alone past the last matched strike, where the stop steps
/// differ), clamped; contacts from the stance intervals (the heaviest clip's in the tail).
fn blended_key(body: &Body, parts: &[(&Clip, f32)], tl: &Timeline, down: &[Vec<(f32, f32)>; 2], f: f32) -> Key {
    let (anchors, out_anchor, n) = (&tl.anchors, &tl.out_anchor, tl.n);
    let fps = parts[0].0.fps;
    let f = f as f32;
    let seg = out_anchor.windows(2).position(|w| f <= w[1]).unwrap_or(out_anchor.len().saturating_sub(2));
    let (o0, o1) = (out_anchor[seg], out_anchor[seg + 1]);
    let s = if o1 > o0 { (f - o0) / (o1 - o0) } else { 0.0 };
    let mut angles = vec![Angles::default(); body.len()];
    let mut root = glam::Vec3::ZERO;
    // A many-legged body's feet are down where the weighted clips mostly have them down.
    let feet = parts.iter().map(|p| feet_used(p.0)).max().unwrap_or(2);
    let mut vote = vec![0.0f32; feet];
    // Past the last matched strike the clips' stop steps differ: fade to the heaviest clip
    // alone over half a second so the ending is one clip's, whole.
    let heaviest = parts.iter().enumerate().max_by(|x, y| x.1 .1.total_cmp(&y.1 .1)).map(|x| x.0).unwrap_or(0);
    let fade = if n == 0 { 0.0 } else { ((f - out_anchor[n]) / (0.5 * fps)).clamp(0.0, 1.0) };
    for (i, (p, a)) in parts.iter().zip(anchors).enumerate() {
        let w = p.1 * (1.0 - fade) + if i == heaviest { fade } else { 0.0 };
        let t = a[seg] + s * (a[seg + 1] - a[seg]);
        let pose = p.0.sample(body, t);
        let c = p.0.contact(t);
        for j in 0..body.len() {
            for axis in Axis::ALL {
                let v = angles[j].get(axis) + w * pose.angles[j].get(axis);
                angles[j].set(axis, v);
            }
        }
        root += pose.root * w;
        for (k, v) in vote.iter_mut().enumerate() {
            if c[k] {
                *v += w;
            }
        }
    }
    let pose = body.clamp(&Pose { root, angles }).0;
    // Past the last matched strike (the stop steps, which differ) the heaviest clip decides.
    let tail = n == 0 || f > out_anchor[n];
    let heavy = parts.iter().enumerate().max_by(|x, y| x.1 .1.total_cmp(&y.1 .1)).map(|x| x.0).unwrap_or(0);
    let heavy_contact = {
        let a = &anchors[heavy];
        parts[heavy].0.contact(a[seg] + s * (a[seg + 1] - a[seg]))
    };
    let planted = |k: usize| {
        if tail {
            heavy_contact[k]
        } else if feet > 2 || down[k].is_empty() {
            vote[k] >= 0.5
        } else {
            down[k].iter().any(|&(a, b)| f >= a - 0.5 && f < b - 0.5)
        }
    };
    let contact = (0..feet).fold(Feet::NONE, |c, k| c.with(k, planted(k)));
    Key { frame: f as u32, pose, contact }
}

/// The fewest keys of a linear clip that give every frame back within `tol_rad` per angle and
/// `tol_m` for the root (a capture keyed on every frame, made editable): greedily, each kept key
/// reaches as far as the frames between stay within tolerance; a key stays wherever the feet
/// change, so every frame's contact is as before.
pub fn reduce_keys(clip: &Clip, tol_rad: f32, tol_m: f32) -> Clip {
    let keys = &clip.keys;
    if keys.len() < 3 || clip.interp != crate::clip::Interp::Linear {
        return clip.clone();
    }
    let close = |a: &Key, b: &Key, m: &Key| -> bool {
        let t = (m.frame - a.frame) as f32 / (b.frame - a.frame) as f32;
        let root = a.pose.root.lerp(b.pose.root, t).distance(m.pose.root) <= tol_m;
        root && (a.pose.angles.iter().zip(&b.pose.angles).zip(&m.pose.angles)).all(|((x, y), z)| {
            let v = x.lerp(*y, t);
            (v.bend - z.bend).abs() <= tol_rad
                && (v.askew - z.askew).abs() <= tol_rad
                && (v.roll - z.roll).abs() <= tol_rad
        })
    };
    // A key where the feet change, and on both sides of the change.
    let fixed = |i: usize| {
        i == 0
            || i + 1 == keys.len()
            || keys[i].contact != keys[i - 1].contact
            || keys[i].contact != keys[i + 1].contact
    };
    let mut out = vec![keys[0].clone()];
    let mut a = 0;
    while a + 1 < keys.len() {
        let mut b = a + 1;
        while b + 1 < keys.len() && !fixed(b) && (a + 1..=b).all(|m| close(&keys[a], &keys[b + 1], &keys[m])) {
            b += 1;
        }
        out.push(keys[b].clone());
        a = b;
    }
    Clip { keys: out, ..clip.clone() }
}

/// How many feet a clip's keys plant (at least a biped's two).
pub fn feet_used(clip: &Clip) -> usize {
    clip.keys.iter().map(|k| Feet::MAX - k.contact.0.leading_zeros() as usize).max().unwrap_or(0).max(2)
}

/// The most a joint turns in one frame anywhere in a clip, per joint (radians).
fn max_rates(body: &Body, clip: &Clip) -> Vec<f32> {
    let mut r = vec![0f32; body.len()];
    let mut prev = clip.sample(body, 0.0);
    for f in 1..=clip.last_frame() {
        let p = clip.sample(body, f as f32);
        for j in 0..body.len() {
            let d = Axis::ALL.iter().map(|&a| (p.angles[j].get(a) - prev.angles[j].get(a)).abs()).fold(0.0, f32::max);
            r[j] = r[j].max(d);
        }
        prev = p;
    }
    r
}

/// Where a transition went: leaving `from` at `at`, entering `to` at `target`, over `frames`.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    pub at: u32,
    pub target: u32,
    pub frames: u32,
}

/// Leaves clip `a` at frame `at` and enters clip `b` at its most similar pose with the same foot
/// planted, inserting 5–10 frames by Eq. 2 between the two poses — as many as it takes for no joint
/// to turn faster per frame than the faster of the two clips does on its own.
pub fn transition(body: &Body, a: &Clip, at: u32, b: &Clip) -> Result<(Clip, Transition)> {
    transition_within(body, a, at, b, 0..=b.last_frame())
}

/// [`transition`] with the target searched only within `window` frames of `b` (a cycle's middle,
/// say, rather than its start step).
pub fn transition_within(
    body: &Body,
    a: &Clip,
    at: u32,
    b: &Clip,
    window: std::ops::RangeInclusive<u32>,
) -> Result<(Clip, Transition)> {
    if at > a.last_frame() {
        return Err(Error::Input(format!("frame {at} is past the end of \"{}\" ({})", a.name, a.last_frame())));
    }
    let from = a.sample(body, at as f32);
    let stance = a.contact(at as f32);
    let (ra, rb) = (max_rates(body, a), max_rates(body, b));
    let rate: Vec<f32> = ra.iter().zip(&rb).map(|(x, y)| x.max(*y).max(1e-4)).collect();
    // Frames needed to reach each candidate pose within the rates; the fewest wins, then the
    // most similar; the same planted foot is required when the source has one foot down.
    let need = |p: &Pose| -> (f32, f32) {
        let mut worst = 0f32;
        let mut total = 0f32;
        for j in 1..body.len() {
            for axis in Axis::ALL {
                let d = (p.angles[j].get(axis) - from.angles[j].get(axis)).abs();
                worst = worst.max(d / rate[j]);
                total += d;
            }
        }
        (worst, total)
    };
    let mut best: Option<(u32, f32, f32)> = None;
    for f in window {
        let c = b.contact(f as f32);
        // One foot down: the same one. More feet (a many-legged body): at least one in common.
        if stance.count() == 1 && c != stance || stance.count() > 2 && c.and(stance) == Feet::NONE {
            continue;
        }
        let (w, t) = need(&b.sample(body, f as f32));
        if best.is_none_or(|x| (w.max(5.0), t) < (x.1.max(5.0), x.2)) {
            best = Some((f, w, t));
        }
    }
    let (target, worst, _) =
        best.ok_or_else(|| Error::Input(format!("\"{}\" has no pose with the same foot down", b.name)))?;
    let frames = (worst.ceil() as u32).clamp(5, 10);
    let to = b.sample(body, target as f32);
    let to_contact = b.contact(target as f32);
    let mut out = Clip::new(&format!("{}>{}", a.name, b.name), a.fps);
    out.planted = a.planted || b.planted;
    out.interp = a.interp;
    for k in a.keys.iter().filter(|k| k.frame < at) {
        out.keys.push(k.clone());
    }
    // The inserted frames: Eq. 2 from the pose at `at` to the target pose.
    for i in 0..=frames {
        let s = i as f32 / (frames + 1) as f32;
        let pose = Pose {
            root: from.root.lerp(to.root, s),
            angles: from.angles.iter().zip(&to.angles).map(|(x, y)| x.lerp(*y, s)).collect(),
        };
        let contact = stance.and(to_contact);
        out.keys.push(Key { frame: at + i, pose, contact: if i == 0 { stance } else { contact } });
    }
    let shift = at + frames + 1;
    for k in b.keys.iter().filter(|k| k.frame >= target) {
        let mut k = k.clone();
        k.frame = k.frame - target + shift;
        out.keys.push(k);
    }
    if b.key_at(target).is_none() {
        out.keys.push(Key { frame: shift, pose: to, contact: to_contact });
        out.keys.sort_by_key(|k| k.frame);
    }
    out.keys.dedup_by_key(|k| k.frame);
    Ok((out, Transition { at, target, frames }))
}
