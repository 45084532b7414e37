//! Which gait makes each segment's speed: a biped walks or runs (a blend between the two
//! ranges), a many-legged body takes one of its own gaits within its Froude band; a speed or an
//! action the body cannot do is an error naming what it can.

use super::format::Action;
use super::segment::Segment;
use crate::motion::locomotion::speed_ranges;
use crate::rig::BodyPlan;
use crate::{Error, Result};

/// Names a field of the scene file: path entry `k`, then `.field`.
pub(super) type Field<'a> = dyn Fn(usize, &str) -> String + 'a;

/// A many-legged body's segments: each action one of its gaits, at a speed that gait covers.
pub(super) fn legged_gaits_for_speeds(segments: &mut [Segment], plan: BodyPlan, leg: f32, at: &Field) -> Result<()> {
    use crate::motion::footfalls;
    let possible = footfalls::patterns(plan)
        .iter()
        .map(|p| {
            let [lo, hi] = footfalls::speed_band(p, leg);
            format!("{} {lo:.2}–{hi:.2} m/s", p.name)
        })
        .collect::<Vec<_>>()
        .join(", ");
    for s in segments {
        let here = at(s.entry, ".action");
        if s.action.in_place() {
            continue;
        }
        let Some(p) = footfalls::pattern(plan, s.action.as_str()) else {
            return Err(Error::Input(format!(
                "{here}: a {} cannot {}: its motions are {}",
                plan.as_str(),
                s.action.as_str(),
                footfalls::motions(plan).join(", ")
            )));
        };
        let [lo, hi] = footfalls::speed_band(&p, leg);
        if s.speed < lo || s.speed > hi {
            return Err(Error::Input(format!(
                "{here}: a {} at {:.2} m/s is outside its speeds; for this actor: {possible}",
                p.name, s.speed
            )));
        }
        s.gait = p.name.to_string();
    }
    Ok(())
}

pub(super) fn gaits_for_speeds(segments: &mut [Segment], leg_length: f32, at: &Field) -> Result<Vec<String>> {
    let (walk, run) = speed_ranges(leg_length);
    let (lo_w, hi_w, lo_r, hi_r) = (walk[0], walk[1], run[0], run[1]);
    let possible = format!("walking goes {lo_w:.1}–{hi_w:.1} m/s and running {lo_r:.1}–{hi_r:.1} m/s for this actor");
    let mut warnings = Vec::new();
    for s in segments {
        if s.clip.is_some() {
            // A captured clip moves at its own pace, stretched to the segment.
            s.gait = "clip".into();
            continue;
        }
        let here = at(s.entry, "");
        let fail = |why: String| Err(Error::Input(format!("{here}: {why}; {possible}")));
        match s.action {
            Action::Trot | Action::Gallop | Action::Wave => {
                return Err(Error::Input(format!(
                    "{here}: a biped cannot {}: use walk or run (or mark-time, stand)",
                    s.action.as_str()
                )));
            }
            Action::Walk | Action::Run if s.speed > hi_r => {
                return fail(format!("{:.2} m/s is faster than this actor can run", s.speed));
            }
            Action::Walk if s.speed > lo_r => {
                return Err(Error::Input(format!(
                    "{here}: a walk at {:.2} m/s is not possible; {possible} (use run)",
                    s.speed
                )));
            }
            Action::Run if s.speed < hi_w => {
                return Err(Error::Input(format!(
                    "{here}: a run at {:.2} m/s is too slow; {possible} (use walk)",
                    s.speed
                )));
            }
            Action::Walk if s.speed < lo_w => {
                return Err(Error::Input(format!(
                    "{here}: a walk at {:.2} m/s is too slow; {possible} (mark time or stand to wait)",
                    s.speed
                )));
            }
            Action::Walk | Action::Run if s.speed > hi_w && s.speed < lo_r => {
                let run_share = ((s.speed - hi_w) / (lo_r - hi_w) * 100.0).round();
                s.gait = format!("walk:{}+run:{}", 100.0 - run_share, run_share);
                warnings.push(format!(
                    "{here}: {:.2} m/s lies between walking and running: blends walk {}% + run {}%",
                    s.speed,
                    100.0 - run_share,
                    run_share
                ));
            }
            _ => {}
        }
    }
    Ok(warnings)
}
