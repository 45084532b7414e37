//! Where an actor is at a moment: what a schedule answers and the live controller produces.

use super::format::Action;
use glam::Vec2;

/// Where an actor is at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub pos: Vec2,
    pub heading_deg: f32,
    pub speed: f32,
    pub action: Action,
    /// Distance travelled along the ground since the start (m): what paces the steps.
    pub travelled: f32,
}

/// Heading of a ground direction (x, z): 0 = +Z, counter-clockwise seen from above.
pub fn heading_of(d: Vec2) -> f32 {
    crate::geom::atan2(d.x, d.y).to_degrees()
}

/// The state at time t from states `hz` apart (linear between them); `states` is not empty.
pub fn state_at(states: &[State], hz: f32, t: f32) -> State {
    let x = (t * hz).max(0.0);
    let i = (x.floor() as usize).min(states.len() - 1);
    let j = (i + 1).min(states.len() - 1);
    let u = (x - i as f32).clamp(0.0, 1.0);
    let (a, b) = (states[i], states[j]);
    State {
        pos: a.pos.lerp(b.pos, u),
        heading_deg: a.heading_deg + (b.heading_deg - a.heading_deg) * u,
        speed: a.speed + (b.speed - a.speed) * u,
        action: if u < 0.5 { a.action } else { b.action },
        travelled: a.travelled + (b.travelled - a.travelled) * u,
    }
}
