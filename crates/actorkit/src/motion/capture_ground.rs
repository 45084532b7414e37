//! The retargeted poses on the rig's ground: the clip stood on it, planted soles kept above it,
//! swinging feet lifted clear of it — heights as the bake will put the body, which stands the
//! planted foot on the ground.

use super::humanoid::{bend_clear, bend_way, cheapest_lift, tip_clear, Humanoid, BEND_WAYS, TIP_ANYWHERE};
use super::locomotion::swing_clearance;
use crate::clip::Feet;
use crate::pose::Pose;

/// Puts a retargeted clip's poses (`contact`: the capture's feet down, frame by frame) on the
/// ground.
pub(super) fn put_on_ground(h: &Humanoid, poses: &mut [Pose], contact: &[Feet], fps: f32) {
    stand_on_ground(h, poses, contact);
    for (pose, c) in poses.iter_mut().zip(contact) {
        for s in (0..2).filter(|&s| c[s]) {
            keep_sole_above_ground(h, pose, s, false, 0.0);
        }
    }
    // As the bake reads them: a foot planted at one key and not at the next swings from the first.
    let played: Vec<Feet> =
        (0..contact.len()).map(|f| contact[f].and(contact[(f + 1).min(contact.len() - 1)])).collect();
    clear_swings(h, poses, &played, fps);
}

/// Moves every pose up or down by one height so that the rig's planted feet stand on its ground
/// (the median over the frames with one foot down): the capture's joints are not its soles (a
/// toe joint sits above the floor), and its first frame, the reference of heights, may have the
/// knees bent.
fn stand_on_ground(h: &Humanoid, poses: &mut [Pose], contact: &[Feet]) {
    let mut heights: Vec<f32> = (poses.iter().zip(contact))
        .filter_map(|(p, c)| {
            let k = match c.pair() {
                [true, false] => 0,
                [false, true] => 1,
                _ => return None,
            };
            Some(h.lowest_sole(p, k) - h.ground)
        })
        .collect();
    if heights.is_empty() {
        return;
    }
    let mid = heights.len() / 2;
    let up = *heights.select_nth_unstable_by(mid, f32::total_cmp).1;
    for p in poses {
        p.root.y -= up;
    }
}

/// Tips foot `s` by the least angle that keeps its heel and toe above the ground, else lifts it
/// by the least bend of the hip or the knee (see [`tip_clear`]). A person's toes bend as the
/// heel rises, and the rig's foot is one rigid piece reaching past the capture's toe joint:
/// turned as the capture's is at push-off, its toe would dig into the floor. A swinging foot's
/// low toe is tipped up clear of the floor as the bake would lift it (people clear their toes
/// at the ankle in early swing; the bake would bend the knee), so the knee stays the capture's.
/// `sink`: how far the bake will lower the body at this frame (heights are kept above that).
fn keep_sole_above_ground(h: &Humanoid, pose: &mut Pose, s: usize, swinging: bool, sink: f32) {
    if h.legs[s].ankle.is_none() {
        return;
    }
    let [heel, toe] = h.sole(pose, s);
    let toe_low = toe.y < heel.y;
    let height = h.ground + sink + if swinging && toe_low { swing_clearance(h.leg_length) } else { 0.0 };
    let (tipped, clear) = tip_clear(h, pose, s, height, TIP_ANYWHERE);
    *pose = if clear { tipped } else { cheapest_lift(h, &tipped, s, height).unwrap_or(tipped) };
}

/// Lifts each swinging foot whose sole would skim the ground, heights as the bake will put the
/// body (it stands the planted foot on the ground): first tipped at the ankle, then, where that
/// is not enough, by bending hip and knee together, one way for the whole swing (see
/// [`lift_swing`]). A rig whose long foot hangs below its ankle's reach (RobotExpressive's, an
/// orc's boot) steps higher, as people with a dropped foot do, instead of the bake snapping the
/// knee up in a frame.
fn clear_swings(h: &Humanoid, poses: &mut [Pose], contact: &[Feet], fps: f32) {
    let roots = super::bake::planted_roots(h, poses, contact, fps);
    let clear = h.ground + swing_clearance(h.leg_length);
    let sink: Vec<f32> = poses.iter().zip(&roots).map(|(p, r)| p.root.y - r.y).collect();
    for ((pose, c), &down) in poses.iter_mut().zip(contact).zip(&sink) {
        for s in (0..2).filter(|&s| !c[s]) {
            keep_sole_above_ground(h, pose, s, true, down);
        }
    }
    let targets: Vec<f32> = sink.iter().map(|down| clear + down).collect();
    let frames: Vec<usize> = (0..poses.len()).collect();
    for s in 0..2 {
        // Each run of frames with the foot up is one swing.
        for run in frames.chunk_by(|&a, &b| contact[a][s] == contact[b][s]).filter(|r| !contact[r[0]][s]) {
            let span = run[0]..run[run.len() - 1] + 1;
            lift_swing(h, &mut poses[span.clone()], s, &targets[span]);
        }
    }
}

/// What a frame of a swing that one way of bending cannot clear counts, against the sum of the
/// squared bends and tips (rad², see [`bend_clear`]) of those it can.
const UNCLEARED: f32 = 100.0;

/// One swing of foot `s` (`poses`), each frame's lowest sole point brought up to its target by
/// [`bend_clear`], all frames one way: the way whose changes, squared and summed, are least. A
/// frame no way clears is left to the bake.
fn lift_swing(h: &Humanoid, poses: &mut [Pose], s: usize, targets: &[f32]) {
    let needy: Vec<usize> = (0..poses.len()).filter(|&f| h.lowest_sole(&poses[f], s) < targets[f]).collect();
    if needy.is_empty() {
        return;
    }
    // Each way's lifts and their cost, given up once past the best way's so far.
    let mut best: Option<(f32, Vec<Option<(f32, Pose)>>)> = None;
    for i in 0..BEND_WAYS {
        let (mut cost, mut lifts) = (0.0, Vec::with_capacity(needy.len()));
        for &f in &needy {
            let lift = bend_clear(h, &poses[f], s, targets[f], bend_way(i), TIP_ANYWHERE, f32::INFINITY);
            cost += lift.as_ref().map_or(UNCLEARED, |(r, _)| r * r);
            lifts.push(lift);
            if best.as_ref().is_some_and(|b| cost >= b.0) {
                break;
            }
        }
        if best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, lifts));
        }
    }
    for (&f, lift) in needy.iter().zip(best.map(|b| b.1).unwrap_or_default()) {
        if let Some((_, p)) = lift {
            poses[f] = p;
        }
    }
}
