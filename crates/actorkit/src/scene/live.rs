//! The live locomotion controller on the ground: a command stream (what the studio's keys send,
//! or a scene's recorded `input`) drives a small state machine at a fixed 120 Hz step, so a
//! replay gives the same numbers at any display rate. Each step's displacement is projected by
//! the heading δ (paper §4.2.1): D_x = d·sin δ, D_z = d·cos δ.
//!
//! Commands: `walk`, `run`, `stop`, `mark-time`, `jump`, `turn-left`, `turn-right`, `straight`
//! (stop turning), `speed-up`, `slow-down`. Speed changes at no more than 3 m/s² (start and stop
//! steps); turning runs at 90°/s walking, 60°/s running, 90°/s on the spot (stepping round).

use super::format::{Action, Command};
use super::state::State;
use crate::motion::locomotion::{self, ACCEL, LIVE_JUMP_S, LIVE_PACE, LIVE_PACE_STEP, LIVE_TURN_DEG_S};
use crate::{Error, Result};
use glam::Vec2;

pub const STEP_HZ: f32 = locomotion::LIVE_HZ;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cmd {
    Walk,
    Run,
    Stop,
    MarkTime,
    Jump,
    Left,
    Right,
    Straight,
    Faster,
    Slower,
}

fn parse(c: &str) -> Option<Cmd> {
    Some(match c {
        "walk" => Cmd::Walk,
        "run" => Cmd::Run,
        "stop" => Cmd::Stop,
        "mark-time" => Cmd::MarkTime,
        "jump" => Cmd::Jump,
        "turn-left" => Cmd::Left,
        "turn-right" => Cmd::Right,
        "straight" => Cmd::Straight,
        "speed-up" => Cmd::Faster,
        "slow-down" => Cmd::Slower,
        _ => return None,
    })
}

/// The speeds the controller walks and runs at (m/s) for legs `leg_length` long, at normal pace
/// (speed-up / slow-down scale them by up to 1.4 / down to 0.5).
pub fn speeds(leg_length: f32) -> [f32; 2] {
    locomotion::LIVE_SPEEDS.map(|v| v * locomotion::froude_scale(leg_length))
}

/// Runs a command stream for an actor whose legs are `leg_length` long, starting at `start`
/// facing `heading` degrees, until `seconds` or one second after the last command. Returns the
/// state at every step.
pub fn run(
    input: &[Command],
    start: Vec2,
    heading: f32,
    leg_length: f32,
    index: usize,
    seconds: Option<f32>,
) -> Result<Vec<State>> {
    let mut cmds = Vec::with_capacity(input.len());
    for (k, c) in input.iter().enumerate() {
        let cmd = parse(c.command.trim()).ok_or_else(|| Error::Input(format!("scene: actors[{index}].input[{k}].command: unknown command \"{}\" (walk, run, stop, mark-time, jump, turn-left, turn-right, straight, speed-up, slow-down)", c.command)))?;
        if c.step as f64 > crate::clip::MAX_FRAMES as f64 / 30.0 * STEP_HZ as f64 {
            return Err(Error::Input(format!(
                "scene: actors[{index}].input[{k}].step: {} is past an hour of steps at {STEP_HZ} Hz",
                c.step
            )));
        }
        if k > 0 && c.step < input[k - 1].step {
            return Err(Error::Input(format!(
                "scene: actors[{index}].input[{k}].step: steps must not go back in time"
            )));
        }
        cmds.push((c.step, cmd));
    }
    let [walk, run] = speeds(leg_length);
    let last = cmds.last().map(|c| c.0).unwrap_or(0);
    let most = (crate::clip::MAX_FRAMES as f32 / 30.0 * STEP_HZ) as u64 + STEP_HZ as u64;
    let steps = seconds.map(|s| (s * STEP_HZ).round() as u64).unwrap_or(last + STEP_HZ as u64).min(most);
    let dt = 1.0 / STEP_HZ;
    let (mut pos, mut heading, mut speed, mut travelled) = (start, heading, 0.0f32, 0.0f32);
    let (mut mode, mut turn, mut pace) = (Action::Stand, 0.0f32, 1.0f32);
    let mut jump_left = 0u64;
    let mut next = 0;
    let mut out = Vec::with_capacity(steps as usize + 1);
    for step in 0..=steps {
        while next < cmds.len() && cmds[next].0 == step {
            match cmds[next].1 {
                Cmd::Walk => mode = Action::Walk,
                Cmd::Run => mode = Action::Run,
                Cmd::Stop => mode = Action::Stand,
                Cmd::MarkTime => mode = Action::MarkTime,
                Cmd::Jump => jump_left = (LIVE_JUMP_S * STEP_HZ) as u64,
                Cmd::Left => turn = 1.0,
                Cmd::Right => turn = -1.0,
                Cmd::Straight => turn = 0.0,
                Cmd::Faster => pace = (pace * LIVE_PACE_STEP).min(LIVE_PACE[1]),
                Cmd::Slower => pace = (pace / LIVE_PACE_STEP).max(LIVE_PACE[0]),
            }
            next += 1;
        }
        let target = match mode {
            _ if jump_left > 0 => 0.0,
            Action::Walk => walk * pace,
            Action::Run => run * pace,
            _ => 0.0,
        };
        let dv = (target - speed).clamp(-ACCEL * dt, ACCEL * dt);
        speed += dv;
        // Counter-clockwise seen from above is a left turn: heading grows.
        let rate = match mode {
            Action::Run if speed > 0.1 => LIVE_TURN_DEG_S[1],
            _ => LIVE_TURN_DEG_S[0],
        };
        heading += turn * rate * dt;
        let action = if jump_left > 0 && speed < 0.01 {
            Action::Jump
        } else if jump_left > 0 {
            Action::Stand
        } else if speed > 0.01 && mode.in_place() {
            Action::Walk
        } else {
            mode
        };
        out.push(State { pos, heading_deg: heading, speed, action, travelled });
        let d = speed * dt;
        travelled += d;
        let h = heading.to_radians();
        pos += Vec2::new(d * crate::geom::sin(h), d * crate::geom::cos(h));
        jump_left = jump_left.saturating_sub(1);
    }
    Ok(out)
}

/// The state at time t from per-step states (linear between steps).
pub fn state_at(states: &[State], t: f32) -> State {
    super::state::state_at(states, STEP_HZ, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(step: u64, c: &str) -> Command {
        Command { step, command: c.into() }
    }

    #[test]
    fn walking_forward_turning_and_replaying() {
        let input = [cmd(0, "walk"), cmd(600, "stop")];
        let s = run(&input, Vec2::ZERO, 0.0, 0.9, 0, Some(8.0)).unwrap();
        let end = s.last().unwrap();
        // Up to 1.2 m/s in 0.4 s (0.24 m), 4.6 s at speed (5.52 m), down in 0.4 s (0.24 m).
        assert!((end.pos.y - 6.0).abs() < 0.01 && end.pos.x.abs() < 1e-4, "{:?}", end.pos);
        assert_eq!(end.speed, 0.0);
        let again = run(&input, Vec2::ZERO, 0.0, 0.9, 0, Some(8.0)).unwrap();
        assert_eq!(s, again, "replays exactly");
        // A left turn while standing turns on the spot: 90°/s for 1 s.
        let spin = run(&[cmd(0, "turn-left"), cmd(120, "straight")], Vec2::ZERO, 0.0, 0.9, 0, Some(2.0)).unwrap();
        let e = spin.last().unwrap();
        assert!((e.heading_deg - 90.0).abs() < 1.0 && e.pos.length() < 1e-6, "{e:?}");
        // Walking with a left turn curves toward +X (heading grows counter-clockwise).
        let curve =
            run(&[cmd(0, "walk"), cmd(240, "turn-left"), cmd(360, "straight")], Vec2::ZERO, 0.0, 0.9, 0, Some(5.0))
                .unwrap();
        assert!(curve.last().unwrap().pos.x > 1.0);
        // A jump from standing: 1.2 s of `jump` on the spot, then standing again.
        let hop = run(&[cmd(0, "jump")], Vec2::ZERO, 0.0, 0.9, 0, Some(2.0)).unwrap();
        assert_eq!(hop.iter().filter(|s| s.action == Action::Jump).count(), 144);
        assert!(hop.iter().all(|s| s.pos == Vec2::ZERO));
        assert_eq!(hop[150].action, Action::Stand);
        assert!(run(&[cmd(0, "fly")], Vec2::ZERO, 0.0, 0.9, 2, None)
            .unwrap_err()
            .to_string()
            .contains("actors[2].input[0].command"));
    }
}
