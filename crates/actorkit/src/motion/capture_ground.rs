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
    let roots = super::root_travel::planted_roots(h, poses, contact, fps);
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
            lift_swing(h, &mut poses[span.clone()], s, &targets[span], fps);
        }
    }
}

/// What a frame of a swing left unlifted though its sole skims the ground counts, against the
/// squared changes (rad², see [`bend_clear`]) of the lifts.
const UNCLEARED: f32 = 100.0;

/// A swing's lift changes smoothly: between neighbouring frames a change of the lift counts
/// (`SMOOTH_LIFT_S` · fps)² times its square, as a lift held for that long does.
const SMOOTH_LIFT_S: f32 = 0.07;

/// A frame's ways of lifting are looked for up to this many times the least change so far,
/// plus `WAY_SLACK` (rad).
const WAY_OVER_LEAST: f32 = 1.5;
const WAY_SLACK: f32 = 0.05;

/// How much a lift bends hip, knee and ankle (rad).
type Lift = [f32; 3];

/// One swing of foot `s` (`poses`), each frame's lowest sole point brought up to its target by
/// [`bend_clear`]. Its ways differ as the swing goes on: just after push-off only bending the
/// knee clears a long foot's toe (a whole-limb boot longer than the leg), later straightening
/// it does, and one way for the whole swing would fold the knee 45° past the capture's and
/// snap it back in a frame. So each frame takes the way whose changes, squared and summed over
/// the swing with the changes between neighbouring frames (see [`SMOOTH_LIFT_S`]), are least.
fn lift_swing(h: &Humanoid, poses: &mut [Pose], s: usize, targets: &[f32], fps: f32) {
    let needs: Vec<bool> = poses.iter().zip(targets).map(|(p, &t)| h.lowest_sole(p, s) < t).collect();
    if !needs.contains(&true) {
        return;
    }
    // Each frame's options: no lift (costly where the sole skims), or each way's least lift.
    let options: Vec<Vec<(f32, Lift)>> = (poses.iter().zip(targets).zip(&needs))
        .map(|((pose, &target), &need)| {
            let mut o = vec![(if need { UNCLEARED } else { 0.0 }, [0.0; 3])];
            if need {
                // A way changing the leg far more than the least so far is not looked for: the
                // smoothness it might buy costs less than it does.
                let mut least = f32::INFINITY;
                for i in 0..BEND_WAYS {
                    let most = WAY_OVER_LEAST * least + WAY_SLACK;
                    if let Some((r, p)) = bend_clear(h, pose, s, target, bend_way(i), TIP_ANYWHERE, most) {
                        least = least.min(r);
                        o.push((r * r, lift_of(h, s, pose, &p)));
                    }
                }
            }
            o
        })
        .collect();
    let chosen = smoothest(&options, (SMOOTH_LIFT_S * fps).powi(2));
    for ((pose, &i), o) in poses.iter_mut().zip(&chosen).zip(&options) {
        *pose = lifted(h, s, pose, o[i].1);
    }
}

/// The option per frame whose costs, plus `weight` times the squared change of the lift
/// between neighbouring frames, sum least (Viterbi); each frame has one option at least.
fn smoothest(options: &[Vec<(f32, Lift)>], weight: f32) -> Vec<usize> {
    if options.is_empty() {
        return Vec::new();
    }
    let change = |a: &Lift, b: &Lift| a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f32>();
    // Per frame and option: the least total up to it, and the option before it on that path.
    let least = |totals: &mut dyn Iterator<Item = (f32, usize)>| totals.min_by(|a, b| a.0.total_cmp(&b.0));
    let mut paths: Vec<Vec<(f32, usize)>> = vec![options[0].iter().map(|o| (o.0, 0)).collect()];
    for f in 1..options.len() {
        let last = &paths[f - 1];
        let here = (options[f].iter())
            .map(|(cost, lift)| {
                let mut from = (last.iter().zip(&options[f - 1]).enumerate())
                    .map(|(k, (path, before))| (path.0 + weight * change(&before.1, lift), k));
                let (total, k) = least(&mut from).unwrap_or((f32::INFINITY, 0));
                (total + cost, k)
            })
            .collect();
        paths.push(here);
    }
    let end = paths.last().and_then(|p| least(&mut p.iter().enumerate().map(|(i, t)| (t.0, i)))).map_or(0, |e| e.1);
    let mut chosen = vec![end; options.len()];
    for f in (1..options.len()).rev() {
        chosen[f - 1] = paths[f][chosen[f]].1;
    }
    chosen
}

/// How much `lifted` bends leg `s`'s hip, knee and ankle past `pose`.
fn lift_of(h: &Humanoid, s: usize, pose: &Pose, lifted: &Pose) -> Lift {
    let l = &h.legs[s];
    let bend = |j: Option<usize>| j.map_or(0.0, |j| lifted.angles[j].bend - pose.angles[j].bend);
    [bend(Some(l.hip)), bend(Some(l.knee)), bend(l.ankle)]
}

/// `pose` with leg `s` bent by `lift`, within the limits.
fn lifted(h: &Humanoid, s: usize, pose: &Pose, lift: Lift) -> Pose {
    let l = &h.legs[s];
    let mut p = pose.clone();
    for (j, by) in [Some(l.hip), Some(l.knee), l.ankle].into_iter().zip(lift) {
        if let Some(j) = j {
            p.angles[j].bend += by;
        }
    }
    h.body.clamp(&p).0
}

#[cfg(test)]
mod tests {
    use super::smoothest;

    #[test]
    fn the_smoothest_path_keeps_one_way_where_the_cheapest_frame_by_frame_jumps() {
        // Three frames, each with a knee lift of 0.5 rad; the middle one may also take a hip
        // lift of 0.4 rad, cheaper alone (0.16 against 0.25) but 0.41 rad² away from both
        // neighbours. Weighted by 1, the knee throughout costs 0.75, the jump 0.66 + 0.82.
        let knee = (0.25, [0.0, 0.5, 0.0]);
        let hip = (0.16, [0.4, 0.0, 0.0]);
        let options = vec![vec![knee], vec![hip, knee], vec![knee]];
        assert_eq!(smoothest(&options, 1.0), vec![0, 1, 0]);
        // Without the weight, each frame its cheapest.
        assert_eq!(smoothest(&options, 0.0), vec![0, 0, 0]);
        assert!(smoothest(&[], 1.0).is_empty());
    }
}
