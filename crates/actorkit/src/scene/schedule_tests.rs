//! Known answers for the schedule (`schedule.rs`).

use super::super::format::parse;
use super::*;

fn scene(path: &str) -> crate::Result<Schedule> {
    let s = parse(&format!(r#"{{"version": 1, "actors": [{{"name": "A", "model": "m.3ds", "path": {path}}}]}}"#))?;
    schedule(&s.actors[0], 0, s.fps, 0.9)
}

#[test]
fn frames_arrival_and_speed_give_the_times() {
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 4], "action": "mark-time", "frames": 30}, {"at": [0, 10], "action": "run", "speed": 3}, {"at": [0, 12], "action": "walk", "arrive": 8}]"#).unwrap();
    let t: Vec<(f32, f32)> = s.segments.iter().map(|x| (x.start, x.end)).collect();
    assert_eq!(t[0], (0.0, 4.0));
    assert_eq!(t[1], (4.0, 5.0));
    assert!((t[2].1 - 7.0).abs() < 1e-5, "6 m at 3 m/s: {t:?}");
    assert_eq!(t[3].1, 8.0);
    assert!((s.segments[0].speed - 1.0).abs() < 1e-5);
    // On schedule, at each point.
    assert!(s.state(4.0).pos.distance(Vec2::new(0.0, 4.0)) < 1e-4);
    assert!(s.state(4.5).pos.distance(Vec2::new(0.0, 4.0)) < 1e-4);
    assert_eq!(s.state(4.5).action, Action::MarkTime);
    assert!(s.state(7.0).pos.distance(Vec2::new(0.0, 10.0)) < 1e-4);
    assert!((s.state(2.0).heading_deg).abs() < 1e-3, "walking +Z is heading 0");
    assert_eq!(s.state(9.0).action, Action::Stand);
}

#[test]
fn corners_pass_their_points_on_time_and_turn_within_the_rate() {
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 5], "action": "walk", "frames": 150}, {"at": [5, 5], "action": "walk", "frames": 150}]"#).unwrap();
    let p = s.state(5.0).pos;
    assert!(p.distance(Vec2::new(0.0, 5.0)) < 0.02, "{p}");
    // Heading +Z → +X is a turn to the right: heading 0 → 90.
    assert!((s.state(9.9).heading_deg - 90.0).abs() < 1.0);
    let mut worst = 0f32;
    for i in 0..1000 {
        let (a, b) = (s.state(i as f32 * 0.01), s.state(i as f32 * 0.01 + 0.01));
        worst = worst.max((b.heading_deg - a.heading_deg).abs() / 0.01);
    }
    assert!(worst <= 121.0, "turns at {worst}°/s");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn impossible_schedules_name_the_entry_and_the_speeds() {
    let e = scene(r#"[{"at": [0, 0]}, {"at": [0, 10], "action": "walk", "frames": 30}]"#).unwrap_err().to_string();
    assert!(
        e.contains("actors[0].path[1]") && e.contains("10.00 m/s") && e.contains("walking goes 0.3–1.7 m/s"),
        "{e}"
    );
    let e = scene(r#"[{"at": [0, 0]}, {"at": [0, 2], "action": "mark-time", "frames": 30}]"#).unwrap_err().to_string();
    assert!(e.contains("stays in place"), "{e}");
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 10], "action": "run", "speed": 2.0}]"#).unwrap();
    assert!(s.segments[0].gait.starts_with("walk:") && s.warnings[0].contains("blends"), "{:?}", s.segments[0]);
}

#[test]
fn recorded_input_starts_where_it_says() {
    let s = parse(
        r#"{"version": 1, "actors": [{"name": "A", "model": "m.3ds", "start": [2, 3], "heading": 90,
        "input": [{"step": 0, "command": "walk"}, {"step": 240, "command": "stop"}]}]}"#,
    )
    .unwrap();
    let sc = schedule(&s.actors[0], 0, s.fps, 0.9).unwrap();
    assert_eq!(sc.state(0.0).pos, Vec2::new(2.0, 3.0));
    // Heading 90° walks towards +X: two seconds at 1.2 m/s (ramps cancel) then the stop step.
    let end = sc.state(sc.end()).pos;
    assert!((end.x - 2.0 - 2.4).abs() < 0.02 && (end.y - 3.0).abs() < 1e-3, "{end}");
    let bad = parse(
        r#"{"version": 1, "actors": [{"name": "A", "model": "m.3ds", "start": [0, 0],
        "path": [{"at": [0, 0]}, {"at": [0, 1], "action": "walk", "speed": 1}]}]}"#,
    );
    assert!(bad.unwrap_err().to_string().contains("actors[0].start"));
}

#[test]
fn setting_off_and_stopping_ramp_at_three_metres_per_second_squared() {
    // 4 m in 4 s from rest to rest: 4 = v·4 − v²/3 → v = 1.1436 m/s, ramps of v/3 = 0.381 s.
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}]"#).unwrap();
    let v = (4.0 - (16.0f32 - 16.0 / 3.0).sqrt()) * 1.5;
    assert!((s.segments[0].peak - v).abs() < 1e-4, "{}", s.segments[0].peak);
    assert!((s.segments[0].speed - 1.0).abs() < 1e-5, "the average stays 1 m/s");
    assert_eq!(s.state(0.0).speed, 0.0);
    assert!((s.state(0.2).speed - 0.6).abs() < 1e-4);
    assert!((s.state(2.0).speed - v).abs() < 1e-4);
    assert!((s.state(4.0 - 0.1).speed - 0.3).abs() < 1e-3);
    assert!((s.state(4.0).pos.y - 4.0).abs() < 1e-4, "arrives on its frame");
    assert!((s.state(0.2).pos.y - 0.5 * 3.0 * 0.04).abs() < 1e-5);
    // Walking on into a second segment, the first does not stop at the joint.
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 8], "action": "walk", "frames": 120}]"#).unwrap();
    assert_eq!(s.segments[0].ramp, [true, false]);
    assert_eq!(s.segments[1].ramp, [false, true]);
    assert!((s.state(4.0).speed - s.segments[0].peak).abs() < 1e-4);
}

#[test]
fn a_short_sprint_from_rest_starts_harder_instead_of_cruising_far_above_its_average() {
    // 6 m in 1.5 s from rest to rest (4 m/s on average): at 3 m/s² it would have to cruise
    // at 6.4 m/s; instead it cruises at 1.15 × 4 = 4.6 m/s and accelerates at
    // 2·1.15²·6 / (2·1.5²·0.15) = 23.5 m/s².
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 6], "action": "run", "frames": 45}]"#).unwrap();
    let seg = &s.segments[0];
    assert!((seg.peak - 4.6).abs() < 1e-3, "{}", seg.peak);
    assert!((seg.accel - 2.0 * 1.15 * 1.15 * 6.0 / (2.0 * 2.25 * 0.15)).abs() < 1e-2, "{}", seg.accel);
    assert!((s.state(1.5).pos.y - 6.0).abs() < 1e-4, "arrives on its frame");
}

#[test]
fn arriving_at_a_hold_the_actor_still_faces_the_way_it_came() {
    // North, hold, then east: at the very frame it arrives it faces north (0°), not east.
    let s = scene(r#"[{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 4], "action": "stand", "frames": 60}, {"at": [4, 4], "action": "walk", "frames": 120}]"#).unwrap();
    assert!(s.state(4.0).heading_deg.abs() < 1e-3, "{}", s.state(4.0).heading_deg);
    assert!((s.state(4.0).pos.y - 4.0).abs() < 1e-4);
    assert!((s.state(6.5).heading_deg - 90.0).abs() < 1e-3, "{}", s.state(6.5).heading_deg);
}
