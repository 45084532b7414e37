//! A many-legged body along its schedule: the schedule's states become a footfall [`Course`] — the
//! root's ground position and heading, the gait in force and a stepping clock that runs with the
//! speed (a stride's length per stride) — which the footfall planner walks and the legged bake
//! holds to the ground.

use super::format::Action;
use super::schedule::Schedule;
use crate::motion::bake::Baked;
use crate::motion::footfalls::{self, Course, SUB};
use crate::motion::legged::{self, Legged};

/// The gait a state asks for: by name (`trot`), else — live control's walk and run — the one whose
/// speeds hold the speed, or lie nearest it.
pub fn gait_for(g: &Legged, action: Action, speed: f32) -> Option<footfalls::Pattern> {
    if let Some(p) = footfalls::pattern(g.plan, action.as_str()) {
        if action != Action::Walk || speed <= footfalls::speed_band(&p, g.leg_length)[1] {
            return Some(p);
        }
    }
    let off = |p: &footfalls::Pattern| {
        let [lo, hi] = footfalls::speed_band(p, g.leg_length);
        (lo - speed).max(speed - hi).max(0.0)
    };
    footfalls::patterns(g.plan).into_iter().min_by(|a, b| off(a).total_cmp(&off(b)))
}

/// How far ahead (s) a standing body looks for a turn to step round.
const TURN_LOOK: f32 = 0.2;

/// The body's animation along a schedule at `fps`.
pub fn animate(g: &Legged, sched: &Schedule, fps: f32) -> Baked {
    let clip = footfalls::along(g, &course(g, sched, fps), &sched.actor);
    legged::bake(g, &clip)
}

/// The schedule as a footfall course at `fps`, to its end.
pub fn course(g: &Legged, sched: &Schedule, fps: f32) -> Course {
    let frames = (sched.end() * fps).ceil() as usize + 1;
    let mut course = Course::new(fps, frames);
    let patterns = footfalls::patterns(g.plan);
    let walk = patterns[0];
    let walk_period = {
        let (v, stride) = footfalls::speed_and_stride(&walk, g.leg_length);
        stride / v
    };
    let dt = course.dt();
    let mut clock = 0.0;
    for j in 0..course.samples() {
        let t = j as f32 * dt;
        let st = sched.state(t);
        let p = gait_for(g, st.action, st.speed).unwrap_or(walk);
        // Turning on the spot steps round; standing still holds every foot down.
        let turn = sched.state(t + TURN_LOOK).heading_deg - st.heading_deg;
        let turning = ((turn + 180.0).rem_euclid(360.0) - 180.0).abs() > 1.0;
        let (stepping, in_place) = match st.action {
            Action::Stand | Action::Jump => (turning, !turning),
            Action::MarkTime => (true, !turning),
            _ => (true, false),
        };
        // A stride's length per stride: the clock runs with the speed; in place or turning on
        // the spot, at the walk's.
        let rate = if in_place || st.action.in_place() {
            1.0 / walk_period
        } else {
            st.speed / footfalls::speed_and_stride(&p, g.leg_length).1.max(1e-6)
        };
        if j > 0 {
            clock += rate * dt;
        }
        let pos = glam::Vec2::new(st.pos.x, st.pos.y);
        course.push(pos, st.heading_deg.to_radians(), clock, p, stepping, in_place);
    }
    debug_assert_eq!(course.samples(), (frames - 1) * SUB + 1);
    course
}
