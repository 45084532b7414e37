//! `actorkit check`: the measurements of a motion file (BVH or glb) — foot slip per stance, peak
//! knee flexion, cadence, speed — and joint-limit violations when the anatomy is known (carried
//! in an actorkit glb, or given by a rig for a BVH). Legs are found by the rig report's names
//! (hip_l, knee_l, ankle_l, …).

use super::measure::{measure, Report, Trace};
use super::measure_legs::LegsReport;
use crate::error::{Error, Result};
use crate::import::motion::Motion;
use crate::pose::Body;
use glam::{Quat, Vec3};

/// What `check` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    pub report: Report,
    /// For a body with more than two legs: per foot slip, duty and phase (then `report` is empty).
    pub legs: Option<(Vec<String>, LegsReport)>,
    pub frames: usize,
    pub fps: f32,
    /// Frames × joints beyond a limit by more than 0.5°, when the anatomy is known.
    pub violations: Option<usize>,
}

/// A foot reaches the ground when its end is within this share of the figure's height of the
/// lowest end (arms hang above it).
const GROUND_SHARE: f32 = 0.1;

/// The legs of a body with more than two, by the rig's names: an upper joint (`hip_*`,
/// `shoulder_*`) whose child is its lower (`knee_*`, `elbow_*`, same side and number), the lower's
/// end reaching the ground in the first frame. Each: (upper, lower); fewer than three: none.
fn many_legs(m: &Motion) -> Vec<(usize, usize)> {
    let Some(first) = m.world.first() else { return Vec::new() };
    let end = |j: usize| {
        let p = m.sole[j].map(|s| s[0]).or(m.end[j]);
        p.map(|e| first[j] + m.rot[0][j] * (e - m.bind[j])).unwrap_or(first[j])
    };
    let mut legs = Vec::new();
    for (u, name) in m.names.iter().enumerate() {
        let lower = match name.split_once('_') {
            Some(("hip", tag)) => format!("knee_{tag}"),
            Some(("shoulder", tag)) => format!("elbow_{tag}"),
            _ => continue,
        };
        if let Some(l) = (0..m.names.len()).find(|&k| m.names[k] == lower && m.parent[k] == Some(u)) {
            legs.push((u, l));
        }
    }
    let low = legs.iter().map(|&(_, l)| end(l).y).fold(f32::INFINITY, f32::min);
    let top = first.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    legs.retain(|&(_, l)| end(l).y <= low + GROUND_SHARE * (top - low));
    if legs.len() < 3 {
        legs.clear();
    }
    legs
}

/// [`check`] of a many-legged body: each foot is its lower joint's sole point where the file
/// gives one (an actorkit glb), else its end, measured frame by frame.
fn check_many(m: &Motion, legs: &[(usize, usize)]) -> (Vec<String>, LegsReport) {
    let at = |f: usize, j: usize| {
        let p = m.sole[j].map(|s| s[0]).or(m.end[j]);
        p.map(|e| m.world[f][j] + m.rot[f][j] * (e - m.bind[j])).unwrap_or(m.world[f][j])
    };
    let feet: Vec<Vec<Vec3>> = (0..m.world.len()).map(|f| legs.iter().map(|&(_, l)| at(f, l)).collect()).collect();
    let roots: Vec<Vec3> = m.world.iter().map(|w| w[0]).collect();
    let leg = legs.iter().map(|&(u, l)| m.world[0][u].y - at(0, l).y).sum::<f32>() / legs.len() as f32;
    let names = legs.iter().map(|&(u, _)| m.names[u].clone()).collect();
    (names, super::measure_legs::measure_feet(&feet, &roots, m.fps, leg))
}

pub fn check(m: &Motion, body: Option<&Body>) -> Result<Checked> {
    let violations = violations(m, body);
    let legs = many_legs(m);
    if !legs.is_empty() {
        let many = Some(check_many(m, &legs));
        return Ok(Checked { report: Report::default(), legs: many, frames: m.world.len(), fps: m.fps, violations });
    }
    Ok(Checked { report: measure(&trace(m)?), legs: None, frames: m.world.len(), fps: m.fps, violations })
}

/// Gives a motion written from this rig (a BVH by actorkit: the rig's joint names, its bind pose
/// as the rest) the rig's heel and toe as sole points, which a BVH cannot carry: `check --rig`
/// then finds the strikes where the measurements at export did, at the heel, not at the ankle
/// and its end site. Returns how many feet got them.
pub fn soles_from_rig(m: &mut Motion, h: &super::humanoid::Humanoid) -> usize {
    let mut given = 0;
    for leg in &h.legs {
        let name = &h.body.names[leg.sole_joint];
        let Some(j) = m.names.iter().position(|n| n == name) else { continue };
        if m.sole[j].is_some() {
            continue;
        }
        let at = |p: Vec3| m.bind[j] + (p - h.body.bind[leg.sole_joint]);
        m.sole[j] = Some([at(leg.heel), at(leg.toe)]);
        given += 1;
    }
    given
}

/// A biped's legs in motion as the measurements take them: by actorkit's joint names (hip_l,
/// knee_l, ankle_l, …), else by what a capture's names say (thigh, calf, foot: CMU, Mixamo,
/// iClone, Biovision, 3ds Max Biped); in metres (a capture in centimetres or inches is scaled by
/// what its legs' length says), a prepended rest frame left out.
pub fn trace(m: &Motion) -> Result<Trace> {
    Ok(without_a_jump_in(in_metres(trace_as_read(m)?)))
}

/// [`trace`] in the file's units, every frame.
pub fn trace_as_read(m: &Motion) -> Result<Trace> {
    let find = |n: &str| m.names.iter().position(|x| x == n);
    let ours = |s: &str| -> Option<(usize, usize, Option<usize>)> {
        Some((find(&format!("hip_{s}"))?, find(&format!("knee_{s}"))?, find(&format!("ankle_{s}"))))
    };
    let legs = match (ours("l"), ours("r")) {
        (Some(l), Some(r)) => [l, r],
        _ => captured_legs(m).ok_or_else(|| {
            Error::Input(
                "no legs to measure: joints hip_l and knee_l are missing, and no thigh / calf / foot by name".into(),
            )
        })?,
    };
    Ok(legs_trace(m, legs))
}

/// The legs `(hip, knee, ankle)` of a motion as the measurements take them, in the file's
/// units: each leg's joints, and its sole (the file's sole points, else the foot and its end or
/// its toe joint).
pub fn legs_trace(m: &Motion, legs: [(usize, usize, Option<usize>); 2]) -> Trace {
    let mut track = Trace { fps: m.fps, ..Default::default() };
    track.root = m.world.iter().map(|w| w[0]).collect();
    for (k, &(hip, knee, ankle)) in legs.iter().enumerate() {
        let foot = ankle.unwrap_or(knee);
        for f in 0..m.world.len() {
            let w = &m.world[f];
            track.hip[k].push(w[hip]);
            track.knee[k].push(w[knee]);
            let at = |p: Vec3, j: usize| w[j] + m.rot[f][j] * (p - m.bind[j]);
            track.ankle[k]
                .push(ankle.map(|a| w[a]).unwrap_or_else(|| m.end[knee].map(|e| at(e, knee)).unwrap_or(w[knee])));
            let sole = match (m.sole[foot], m.end[foot]) {
                (Some([h, t]), _) => vec![at(h, foot), at(t, foot)],
                (None, Some(e)) => vec![w[foot], at(e, foot)],
                (None, None) => vec![w[foot]],
            };
            track.sole[k].push(sole);
        }
    }
    let toes = legs.map(|(_, _, a)| a.and_then(|a| (0..m.names.len()).find(|&j| m.parent[j] == Some(a))));
    for (k, toe) in toes.iter().enumerate() {
        // A capture's foot: the ankle and its toe joint (it has no sole points of its own).
        if let (Some(t), None) = (toe, m.sole[legs[k].2.unwrap_or(0)]) {
            if m.end[legs[k].2.unwrap_or(0)].is_none() {
                for (f, sole) in track.sole[k].iter_mut().enumerate() {
                    sole.push(m.world[f][*t]);
                }
            }
        }
    }
    track
}

/// A first frame the body leaves at once (a rest pose a converter put before the motion, as in
/// the CMU conversions: its root half a leg away from the next frame's) is not part of the motion.
fn without_a_jump_in(t: Trace) -> Trace {
    let leg = super::measure::leg_of(&t);
    if leg > 0.0 && t.root.len() > 2 && t.root[0].distance(t.root[1]) > 0.5 * leg {
        let last = t.root.len() - 1;
        return t.frames(1, last);
    }
    t
}

/// A capture's legs by what its joint names say, else by its shape: (thigh, calf, foot) per side.
fn captured_legs(m: &Motion) -> Option<[(usize, usize, Option<usize>); 2]> {
    use super::capture_names::Segment;
    let l = super::capture_shape::labels_of_motion(m);
    let first = |seg: Segment, side: usize| (0..l.len()).find(|&j| l[j] == Some((seg, Some(side))));
    let leg = |s: usize| Some((first(Segment::Thigh, s)?, first(Segment::Shin, s)?, first(Segment::Foot, s)));
    Some([leg(0)?, leg(1)?])
}

/// The trace in metres: legs (hip to ankle) longer than any person's are read in the unit that
/// makes them a person's (centimetres, millimetres, inches).
fn in_metres(t: Trace) -> Trace {
    let leg = super::measure::leg_of(&t);
    if leg <= 2.0 {
        return t;
    }
    match crate::rig::units::UNITS.iter().find(|u| (0.2..=2.0).contains(&(leg * u.metres))) {
        Some(unit) => t.scaled(unit.metres),
        None => t,
    }
}

/// Frames × joints beyond a limit by more than 0.5°, the joints matched by name (a file may list
/// them in another order); None without the anatomy.
fn violations(m: &Motion, body: Option<&Body>) -> Option<usize> {
    let find = |n: &str| m.names.iter().position(|x| x == n);
    body.or(m.body.as_ref()).map(|b| {
        let tol = 0.5f32.to_radians();
        let pairs: Vec<(usize, usize)> = (1..b.len()).filter_map(|j| find(&b.names[j]).map(|k| (j, k))).collect();
        m.local
            .iter()
            .map(|l| pairs.iter().filter(|&&(j, k)| b.limits[j].excess(b.angles_of_local(j, l[k])) > tol).count())
            .sum()
    })
}

/// The humanoid3d character's legs (metres, its own frame: Y up, facing +X, right +Z): each hip
/// from the root, thigh and shank, and the foot's heel and toe below and about the ankle.
const DEEPMIMIC_HIP: f32 = 0.0849;
const DEEPMIMIC_THIGH: f32 = 0.4215;
const DEEPMIMIC_SHANK: f32 = 0.4099;
const DEEPMIMIC_SOLE: [Vec3; 2] = [Vec3::new(-0.0435, -0.05, 0.0), Vec3::new(0.1335, -0.05, 0.0)];
/// A looping clip (one cycle) is measured over this many seconds of it repeated.
const DEEPMIMIC_LOOP_S: f32 = 6.0;

/// A DeepMimic clip's legs as the measurements take them; a looping clip repeated, each cycle
/// moved on by the travel of one.
pub fn deepmimic_trace(d: &crate::import::deepmimic::DeepMimic) -> Trace {
    let n = d.frames.len();
    let cycle = d.frames[n - 1].root - d.frames[0].root;
    let (once, repeats) = if d.looped {
        (n - 1, ((DEEPMIMIC_LOOP_S / (d.dt * (n - 1) as f32)).ceil() as usize).clamp(1, 64))
    } else {
        (n, 1)
    };
    let mut t = Trace { fps: 1.0 / d.dt, ..Default::default() };
    for r in 0..repeats {
        for f in &d.frames[..once] {
            let root = f.root + Vec3::new(cycle.x, 0.0, cycle.z) * r as f32;
            t.root.push(root);
            for k in 0..2 {
                let side = if k == 1 { 1.0 } else { -1.0 };
                let hip = root + f.root_rot * Vec3::new(0.0, 0.0, side * DEEPMIMIC_HIP);
                let thigh = f.root_rot * f.hip[k];
                let knee = hip + thigh * Vec3::new(0.0, -DEEPMIMIC_THIGH, 0.0);
                let shank = thigh * Quat::from_rotation_z(f.knee[k]);
                let ankle = knee + shank * Vec3::new(0.0, -DEEPMIMIC_SHANK, 0.0);
                let foot = shank * f.ankle[k];
                t.hip[k].push(hip);
                t.knee[k].push(knee);
                t.ankle[k].push(ankle);
                t.sole[k].push(DEEPMIMIC_SOLE.iter().map(|&p| ankle + foot * p).collect());
            }
        }
    }
    t
}

#[cfg(test)]
mod deepmimic_tests {
    use super::*;
    use crate::import::deepmimic::{DeepMimic, Frame};

    /// Standing straight, then the right knee bent 90°, walking 1 m per loop along +X.
    #[test]
    fn a_clip_s_legs_are_its_character_s_and_a_loop_repeats_moving_on() {
        let stand = Frame {
            root: Vec3::new(0.0, 0.9, 0.0),
            root_rot: Quat::IDENTITY,
            hip: [Quat::IDENTITY; 2],
            knee: [0.0; 2],
            ankle: [Quat::IDENTITY; 2],
        };
        let bent = Frame { knee: [0.0, -std::f32::consts::FRAC_PI_2], root: Vec3::new(1.0, 0.9, 0.0), ..stand };
        let t = deepmimic_trace(&DeepMimic { looped: true, dt: 0.5, frames: vec![stand, bent] });
        // One cycle of one frame, 0.5 s, repeated to 6 s: 12 frames, each 1 m on.
        assert_eq!(t.root.len(), 12);
        assert!((t.root[11].x - 11.0).abs() < 1e-5);
        assert_eq!(t.fps, 2.0);
        // Straight legs: the ankle a thigh and a shank below the hip, the right hip at +Z.
        assert!((t.hip[1][0].z - DEEPMIMIC_HIP).abs() < 1e-6 && (t.hip[0][0].z + DEEPMIMIC_HIP).abs() < 1e-6);
        let drop = t.hip[0][0].y - t.ankle[0][0].y;
        assert!((drop - DEEPMIMIC_THIGH - DEEPMIMIC_SHANK).abs() < 1e-5, "{drop}");
        // The heel behind the ankle, the toe ahead, both 5 cm below it.
        let [heel, toe] = [t.sole[0][0][0], t.sole[0][0][1]];
        assert!(heel.x < t.ankle[0][0].x && toe.x > t.ankle[0][0].x && (heel.y - t.ankle[0][0].y + 0.05).abs() < 1e-6);
        // Unlooped, the bent knee puts the right shank backward (-X), level with the knee.
        let t = deepmimic_trace(&DeepMimic { looped: false, dt: 0.5, frames: vec![stand, bent] });
        let shank = t.ankle[1][1] - t.knee[1][1];
        assert!((shank - Vec3::new(-DEEPMIMIC_SHANK, 0.0, 0.0)).length() < 1e-5, "{shank}");
    }
}
