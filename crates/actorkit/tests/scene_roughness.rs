//! Roughness of scene bodies (issue #13, item 4), measured over the example scene and the
//! everyday situations docs/scene.md names: frames with both feet more than 1 cm up outside runs
//! and jumps (the target is none), and each sole point's largest second difference (cm/frame²),
//! held within 3× a steady walk's (the target, met). Printed as a table (steady walk first); each
//! row's figures are held to at most what they are today, so a change that roughens a transition
//! fails here.

use actorkit::import::{import, Format};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::measure::{measure, track};
use actorkit::scene::animate::{animate, Gaits};
use actorkit::scene::format::{parse, Action};
use actorkit::scene::schedule::schedule;

/// (situation, scene, most frames with both feet up, most sole acceleration in cm/frame²). The
/// accelerations halved (53.9 → 25.8 on example B, 23.9 → 14.8 on the steady walk) once a
/// swinging foot set off along a smoothstep rather than a min-jerk path.
fn situations() -> Vec<(&'static str, String, usize, f32)> {
    let live =
        |input: &str| format!(r#"{{"version": 1, "actors": [{{"name": "T", "model": "m.3ds", "input": [{input}]}}]}}"#);
    let path = |points: &str| {
        format!(r#"{{"version": 1, "actors": [{{"name": "P", "model": "m.3ds", "path": [{points}]}}]}}"#)
    };
    vec![
        ("example A", one_of(include_str!("../../../examples/reconstruction.json"), 0), 13, 16.0),
        ("example B", one_of(include_str!("../../../examples/reconstruction.json"), 1), 18, 28.0),
        (
            "turn left on the spot",
            live(
                r#"{"step": 60, "command": "turn-left"}, {"step": 300, "command": "straight"}, {"step": 480, "command": "stop"}"#,
            ),
            0,
            8.0,
        ),
        ("live run, then stop", live(r#"{"step": 0, "command": "run"}, {"step": 300, "command": "stop"}"#), 1, 25.0),
        (
            "run to a stop",
            path(
                r#"{"at": [0, 0]}, {"at": [0, 12], "action": "run", "speed": 3.0}, {"at": [0, 12], "action": "stand", "frames": 60}"#,
            ),
            0,
            26.0,
        ),
        (
            "mark time to a fast walk",
            path(
                r#"{"at": [0, 0]}, {"at": [0, 0], "action": "mark-time", "frames": 60}, {"at": [0, 8], "action": "walk", "speed": 1.6}"#,
            ),
            3,
            27.0,
        ),
        (
            "walk, stand, walk",
            path(
                r#"{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 4], "action": "stand", "frames": 60}, {"at": [0, 8], "action": "walk", "frames": 120}"#,
            ),
            0,
            15.0,
        ),
        ("steady walk", path(r#"{"at": [0, 0]}, {"at": [0, 20], "action": "walk", "speed": 1.2}"#), 0, 16.0),
    ]
}

/// A scene with only actor `i` of `text`.
fn one_of(text: &str, i: usize) -> String {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    let a = v["actors"][i].take();
    v["actors"] = serde_json::json!([a]);
    v.to_string()
}

#[test]
fn scene_bodies_stay_within_todays_roughness() {
    let m = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let h = Humanoid::new(&actorkit::rig::rig(&m, &Default::default()).unwrap()).unwrap();
    let g = Gaits::new(&h).unwrap();
    println!("{:<26} {:>7} {:>10} {:>12}", "situation", "slip cm", "both up", "sole cm/f²");
    let mut steady = None;
    for (name, text, most_up, most_accel) in situations().into_iter().rev() {
        let sc = parse(&text).unwrap();
        let s = schedule(&sc.actors[0], 0, sc.fps, h.leg_length).unwrap();
        let b = animate(&h, &g, &s, 30.0, &[]);
        let soles: Vec<_> = b.poses.iter().map(|p| h.soles(p)).collect();
        let up = (0..soles.len())
            .filter(|&f| !matches!(s.state(f as f32 / 30.0).action, Action::Run | Action::Jump))
            .filter(|&f| soles[f].iter().all(|foot| foot[0].y.min(foot[1].y) - h.ground > 0.01))
            .count();
        let accel = (1..soles.len() - 1)
            .flat_map(|f| (0..4).map(move |i| (f, i / 2, i % 2)))
            .map(|(f, k, e)| (soles[f + 1][k][e] - 2.0 * soles[f][k][e] + soles[f - 1][k][e]).length() * 100.0)
            .fold(0.0f32, f32::max);
        let slip = measure(&track(&h, &b)).max_slip_cm;
        println!("{name:<26} {slip:>7.2} {up:>10} {accel:>12.1}");
        assert!(slip < 1.0, "{name}: slip {slip} cm");
        assert!(up <= most_up, "{name}: {up} frames with both feet up (at most {most_up})");
        assert!(
            accel <= most_accel,
            "{name}: a sole point's second difference {accel} cm/frame² (at most {most_accel})"
        );
        // Every change of action within 3× a steady walk's (issue #13's target).
        let walk = *steady.get_or_insert(accel);
        assert!(
            accel <= 3.0 * walk,
            "{name}: a sole point's second difference {accel} cm/frame², over 3× a steady walk's {walk}"
        );
    }
}
