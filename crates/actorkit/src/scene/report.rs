//! The time–position report: one CSV row per actor per report step, with exactly the columns
//! `t,actor,x,y,z,heading_deg,speed_mps,action` (seconds, metres on the ground, heading 0 =
//! facing +Z, counter-clockwise seen from above). Times are step × an integer, and every value is
//! a pure function of the time, so the same scene gives the same bytes at any frame rate.

use super::schedule::Schedule;
use std::fmt::Write;

pub const HEADER: &str = "t,actor,x,y,z,heading_deg,speed_mps,action";

/// A name safe in a CSV field (quoted when it holds a comma, quote or line break).
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Heading in (−180, 180], with −0 written as 0.
fn heading(h: f32) -> f32 {
    let mut h = h % 360.0;
    if h <= -180.0 {
        h += 360.0;
    } else if h > 180.0 {
        h -= 360.0;
    }
    if h == 0.0 {
        0.0
    } else {
        h
    }
}

pub fn csv(schedules: &[Schedule], step: f32) -> String {
    let end = schedules.iter().map(Schedule::end).fold(0.0, f32::max);
    let n = (end / step).ceil() as u64;
    let mut out = String::from(HEADER);
    out.push('\n');
    for k in 0..=n {
        let t = (k as f64 * step as f64) as f32;
        for s in schedules {
            let st = s.state(t);
            let z0 = |v: f32| if v == 0.0 { 0.0 } else { v };
            let _ = writeln!(
                out,
                "{:.3},{},{:.4},{:.4},{:.4},{:.2},{:.3},{}",
                t,
                field(&s.actor),
                z0(st.pos.x),
                0.0,
                z0(st.pos.y),
                heading(st.heading_deg),
                st.speed,
                st.action.as_str()
            );
        }
    }
    out
}
