use actorkit::import::{import, Format};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::measure::{measure, track};
use actorkit::scene::animate::{animate, Gaits};
use actorkit::scene::format::{parse, Action};
use actorkit::scene::schedule::schedule;

#[test]
fn rough() {
    let m = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&m, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let g = Gaits::new(&h).unwrap();
    let ex = include_str!("../../../examples/reconstruction.json");
    let scenes: Vec<(&str, String)> = vec![
        ("example", ex.to_string()),
        ("turn on spot", r#"{"version": 1, "actors": [{"name": "T", "model": "m.3ds", "input": [
        {"step": 60, "command": "turn-left"}, {"step": 300, "command": "straight"}, {"step": 480, "command": "stop"}]}]}"#.into()),
        ("turn right", r#"{"version": 1, "actors": [{"name": "T", "model": "m.3ds", "input": [
        {"step": 60, "command": "turn-right"}, {"step": 420, "command": "straight"}, {"step": 480, "command": "stop"}]}]}"#.into()),
        ("live run stop", r#"{"version": 1, "actors": [{"name": "L", "model": "m.3ds", "input": [
        {"step": 0, "command": "run"}, {"step": 300, "command": "stop"}]}]}"#.into()),
        ("run to stop", r#"{"version": 1, "actors": [{"name": "R", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 12], "action": "run", "speed": 3.0}, {"at": [0, 12], "action": "stand", "frames": 60}]}]}"#.into()),
        ("run to mark", r#"{"version": 1, "actors": [{"name": "R", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 12], "action": "run", "speed": 3.0}, {"at": [0, 12], "action": "mark-time", "frames": 60}]}]}"#.into()),
        ("mark to fast walk", r#"{"version": 1, "actors": [{"name": "M", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 0], "action": "mark-time", "frames": 60}, {"at": [0, 8], "action": "walk", "speed": 1.6}]}]}"#.into()),
        ("walk stand walk", r#"{"version": 1, "actors": [{"name": "P", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 4], "action": "stand", "frames": 60},
        {"at": [0, 8], "action": "walk", "frames": 120}]}]}"#.into()),
        ("steady walk", r#"{"version": 1, "actors": [{"name": "W", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 20], "action": "walk", "speed": 1.2}]}]}"#.into()),
    ];
    let only = std::env::var("ONLY").ok();
    for (name, text) in scenes {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let sc = parse(&text).unwrap();
        for (i, a) in sc.actors.iter().enumerate() {
            let s = schedule(a, i, sc.fps, h.leg_length).unwrap();
            let b = animate(&h, &g, &s, 30.0, &[]);
            let r = measure(&track(&h, &b));
            let soles: Vec<[[glam::Vec3; 2]; 2]> = b.poses.iter().map(|p| h.soles(p)).collect();
            let mut up = Vec::new();
            for (f, so) in soles.iter().enumerate() {
                let st = s.state(f as f32 / 30.0);
                if matches!(st.action, Action::Run | Action::Jump) {
                    continue;
                }
                let l = [0, 1].map(|k| so[k][0].y.min(so[k][1].y) - h.ground);
                if l[0] > 0.01 && l[1] > 0.01 {
                    up.push((f, (l[0].min(l[1]) * 100.0).round() as i32));
                    println!("   {name} f{f} {:?} v {:.2} feet {:.3} {:.3}", st.action, st.speed, l[0], l[1]);
                }
            }
            if name.starts_with("run to") || name.starts_with("live run") {
                for f in (0..soles.len()).step_by(3) {
                    let st = s.state(f as f32 / 30.0);
                    let l = [0, 1].map(|k| soles[f][k][0].y.min(soles[f][k][1].y) - h.ground);
                    println!("   {name} f{f} {:?} v {:.2} low {:.3}", st.action, st.speed, l[0].min(l[1]));
                }
            }
            let mut acc = (0.0f32, 0usize);
            for f in 1..soles.len() - 1 {
                for k in 0..2 {
                    for e in 0..2 {
                        let a = (soles[f + 1][k][e] - 2.0 * soles[f][k][e] + soles[f - 1][k][e]).length() * 100.0;
                        if a > acc.0 {
                            acc = (a, f);
                        }
                    }
                }
            }
            println!("  stances {:?}", r.slip_cm);
            println!(
                "{name}/{}: slip {:.2}, both-up frames {} {:?}, max sole accel {:.1} cm/f² at {}",
                a.name,
                r.max_slip_cm,
                up.len(),
                &up[..up.len().min(12)],
                acc.0,
                acc.1
            );
        }
    }
}
