//! Bodies along scene schedules: exact ground track, planted feet, joints in limits.

use actorkit::import::{import, Format};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::measure::{measure, track, violations};
use actorkit::scene::animate::{animate, Gaits};
use actorkit::scene::format::parse;
use actorkit::scene::schedule::{schedule, Schedule};

/// The bundled mannequin and its gaits.
fn mannequin() -> (Humanoid, Gaits) {
    let m = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&m, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let g = Gaits::new(&h).unwrap();
    (h, g)
}

/// How high each foot's lowest sole point is above the ground (m).
fn feet_up(h: &Humanoid, pose: &actorkit::pose::Pose) -> [f32; 2] {
    let so = h.soles(pose);
    [0, 1].map(|k| so[k][0].y.min(so[k][1].y) - h.ground)
}

/// The schedule and body motion at 30 fps of a scene's only actor.
fn one_actor(h: &Humanoid, g: &Gaits, scene: &str) -> (Schedule, actorkit::motion::bake::Baked) {
    let sc = parse(scene).unwrap();
    let s = schedule(&sc.actors[0], 0, sc.fps, h.leg_length).unwrap();
    let b = animate(h, g, &s, 30.0, &[]);
    (s, b)
}

#[test]
fn the_example_scene_walks_runs_and_marks_time_without_sliding() {
    let (h, g) = mannequin();
    let sc = parse(include_str!("../../../examples/reconstruction.json")).unwrap();
    for (i, a) in sc.actors.iter().enumerate() {
        let s = schedule(a, i, sc.fps, h.leg_length).unwrap();
        let b = animate(&h, &g, &s, 30.0, &[]);
        let r = measure(&track(&h, &b));
        println!(
            "{}: slip {:.2} cm {:?}, knee {:?}, {} violations",
            a.name,
            r.max_slip_cm,
            r.slip_cm,
            r.knee_peak_deg,
            violations(&h.body, &b.poses)
        );
        assert_eq!(violations(&h.body, &b.poses), 0, "{}", a.name);
        // On the straight, through corners, starts, stops and changes of gait no foot slips 1 cm
        // (today: A 0.25 cm, B 0.21 cm).
        assert!(r.max_slip_cm < 1.0, "{}: slip {} cm: {:?}", a.name, r.max_slip_cm, r.slip_cm);
        // The body follows the ground track: the root over the scheduled point at every frame.
        for f in (0..b.frames()).step_by(7) {
            let st = s.state(f as f32 / 30.0);
            let p = b.poses[f].root;
            assert!(((p.x - st.pos.x).powi(2) + (p.z - st.pos.y).powi(2)).sqrt() < 0.12, "{} frame {f}", a.name);
        }
    }
}

#[test]
fn a_body_under_recorded_live_input_walks_turns_and_runs_in_limits() {
    let (h, g) = mannequin();
    let (s, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "L", "model": "m.3ds", "input": [
        {"step": 0, "command": "walk"}, {"step": 240, "command": "turn-left"}, {"step": 360, "command": "straight"},
        {"step": 480, "command": "run"}, {"step": 720, "command": "stop"}]}]}"#,
    );
    let r = measure(&track(&h, &b));
    println!("live: slip {:.2} cm {:?}, {} stances", r.max_slip_cm, r.slip_cm, r.stances);
    assert_eq!(violations(&h.body, &b.poses), 0);
    assert!(r.stances >= 10, "{} stances", r.stances);
    // A 90° turn in one second at 1.2 m/s is tight (radius 0.76 m): late in one stance the outer
    // foot's toe falls out of the leg's reach and lets go early instead of dragging (today's worst
    // stance 0.39 cm).
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
    for f in (0..b.frames()).step_by(5) {
        let st = s.state(f as f32 / 30.0);
        let p = b.poses[f].root;
        assert!(((p.x - st.pos.x).powi(2) + (p.z - st.pos.y).powi(2)).sqrt() < 0.12, "frame {f}");
    }
    // The stop hands the run over to a walk at a footfall. Handed over a frame early (in the
    // run's flight, the walk's other foot down), the hips dropped 33 cm for a frame to put a
    // foot 0.6 m up on the ground. (A run lands 4.7 cm lower a frame later.)
    let drop = b.poses.windows(2).map(|w| (w[1].root.y - w[0].root.y).abs()).fold(0.0, f32::max);
    println!("live: the hips' largest move between frames {:.1} cm", drop * 100.0);
    assert!(drop < 0.05, "the hips move {drop} m in a frame");
}

#[test]
fn jumping_on_a_path_point_leaves_the_ground_and_lands_in_place() {
    let (h, g) = mannequin();
    let (s, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "J", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 0], "action": "stand", "frames": 30}, {"at": [0, 0], "action": "jump", "frames": 90},
        {"at": [0, 2], "action": "walk", "speed": 1.0}]}]}"#,
    );
    assert_eq!(s.state(2.0).action, actorkit::scene::format::Action::Jump);
    assert_eq!(violations(&h.body, &b.poses), 0);
    let stand = b.poses[15].root.y;
    let top = b.poses[30..120].iter().map(|p| p.root.y).fold(f32::MIN, f32::max);
    // Both feet off the ground at the top of a jump.
    let airborne = (30..120).any(|f| {
        let so = h.soles(&b.poses[f]);
        so.iter().flatten().all(|p| p.y > h.ground + 0.03)
    });
    println!("jump: chest {stand:.3} → {top:.3} m, airborne {airborne}");
    assert!(top - stand > 0.05 && airborne, "chest {stand} → {top}");
    let r = measure(&track(&h, &b));
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
}

#[test]
fn walking_into_a_run_and_back_hands_over_without_sliding() {
    let (h, g) = mannequin();
    let (_, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "S", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 6], "action": "walk", "speed": 1.2}, {"at": [0, 20], "action": "run", "speed": 3.2},
        {"at": [0, 26], "action": "walk", "speed": 1.2}]}]}"#,
    );
    let r = measure(&track(&h, &b));
    println!("walk-run-walk: slip {:.2} cm, {} stances", r.max_slip_cm, r.stances);
    assert_eq!(violations(&h.body, &b.poses), 0);
    assert!(r.stances >= 20, "{} stances", r.stances);
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
}

#[test]
fn turning_on_the_spot_steps_round() {
    let (h, g) = mannequin();
    // Standing, a left turn for 2 s (180° at 90°/s), then standing still.
    let (_, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "T", "model": "m.3ds", "input": [
        {"step": 60, "command": "turn-left"}, {"step": 300, "command": "straight"}, {"step": 480, "command": "stop"}]}]}"#,
    );
    assert_eq!(violations(&h.body, &b.poses), 0);
    let r = measure(&track(&h, &b));
    println!("turn on the spot: slip {:.2} cm, {} stances", r.max_slip_cm, r.stances);
    // Steps while turning (several stances per foot), no sliding, and both feet down at the end.
    assert!(r.stances >= 6, "{} stances", r.stances);
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
    // Setting off from standing (the fade into stepping, frames ~13–23) keeps a foot on the
    // ground, and so does every step round: no hop (a foot that lets go because its hip turns
    // no further has the other, just landing, set down first; the inner foot steps first, and
    // each foot lands turned ahead by half its stance's turn).
    for (f, p) in b.poses.iter().enumerate() {
        let up = feet_up(&h, p);
        assert!(up[0].min(up[1]) < 0.01, "frame {f}: both feet in the air ({:.3}, {:.3} m)", up[0], up[1]);
    }
    let last = h.soles(b.poses.last().unwrap());
    assert!(last.iter().flatten().all(|p| (p.y - h.ground).abs() < 0.005), "{last:?}");
    // The feet end turned with the body: heel → toe along the final heading (180°, facing −Z).
    for foot in last {
        let d = foot[1] - foot[0];
        assert!(d.z < 0.0 && d.x.abs() < 0.3 * d.z.abs(), "{d}");
    }
    // Turning right for 6 s (540°): one frame with both feet 2 cm up (a held foot lifting as its
    // hip rolls it round), against 15 before feet landed turned ahead.
    let (_, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "T", "model": "m.3ds", "input": [
        {"step": 60, "command": "turn-right"}, {"step": 420, "command": "straight"}, {"step": 480, "command": "stop"}]}]}"#,
    );
    let r = measure(&track(&h, &b));
    let up: Vec<usize> = (0..b.frames()).filter(|&f| feet_up(&h, &b.poses[f]).iter().all(|&y| y > 0.01)).collect();
    println!("turn right on the spot: slip {:.2} cm, both feet up at {up:?}", r.max_slip_cm);
    assert!(up.len() <= 1 && r.max_slip_cm < 1.0, "both feet up at {up:?}; slip {} cm", r.max_slip_cm);
    assert_eq!(violations(&h.body, &b.poses), 0);
}

#[test]
fn setting_off_from_standing_into_a_run_keeps_a_foot_on_the_ground() {
    let (h, g) = mannequin();
    // From rest straight into a run (3 m/s over 9 m): the foot it pushes off from stays down
    // while the run fades in, instead of both feet lifting clear for the fade.
    let (s, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "R", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 9], "action": "run", "speed": 3.0}]}]}"#,
    );
    assert_eq!(violations(&h.body, &b.poses), 0);
    for (f, p) in b.poses.iter().enumerate().take(8) {
        let up = feet_up(&h, p);
        let low = up[0].min(up[1]);
        assert!(low < 0.005, "frame {f}: lowest sole {low:.3} m above the ground");
    }
    let r = measure(&track(&h, &b));
    println!("run from rest: slip {:.2} cm over {} stances", r.max_slip_cm, r.stances);
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
    assert!((s.state(s.end()).pos.y - 9.0).abs() < 1e-3);
}

#[test]
fn stopping_into_a_stand_steps_twice_with_a_foot_always_down() {
    let (h, g) = mannequin();
    // Walk 4 m in 4 s, stand 2 s, then walk on: the stop is two steps (the foot nearer its place
    // stays while the other steps beside it, then it steps too), never both feet in the air.
    let (_, b) = one_actor(
        &h,
        &g,
        r#"{"version": 1, "actors": [{"name": "P", "model": "m.3ds", "path": [{"at": [0, 0]},
        {"at": [0, 4], "action": "walk", "frames": 120}, {"at": [0, 4], "action": "stand", "frames": 60},
        {"at": [0, 8], "action": "walk", "frames": 120}]}]}"#,
    );
    assert_eq!(violations(&h.body, &b.poses), 0);
    let low = |f: usize| feet_up(&h, &b.poses[f]);
    for f in 120..180 {
        let l = low(f);
        assert!(l[0].min(l[1]) < 0.01, "frame {f}: both feet up ({:.3}, {:.3} m)", l[0], l[1]);
    }
    // Standing, both feet on the ground well before it sets off again.
    for f in 150..180 {
        let l = low(f);
        assert!(l[0].abs() < 0.005 && l[1].abs() < 0.005, "frame {f}: {l:?}");
    }
    let r = measure(&track(&h, &b));
    println!("stop and go: slip {:.2} cm over {} stances", r.max_slip_cm, r.stances);
    assert!(r.max_slip_cm < 1.0, "slip {} cm: {:?}", r.max_slip_cm, r.slip_cm);
}

#[test]
fn a_faster_walk_takes_both_quicker_and_longer_steps() {
    let (h, g) = mannequin();
    // 12 m at 0.8, 1.2 and 1.5 m/s: as people's, cadence and step length both grow with speed
    // (≈ 92, 107 and 117 steps/min), not the cadence alone.
    let mut last = (0.0f32, 0.0f32);
    for v in [0.8f32, 1.2, 1.5] {
        let (_, b) = one_actor(
            &h,
            &g,
            &format!(
                r#"{{"version": 1, "actors": [{{"name": "W", "model": "m.3ds", "path": [{{"at": [0, 0]}},
                {{"at": [0, 12], "action": "walk", "speed": {v}}}]}}]}}"#
            ),
        );
        assert_eq!(violations(&h.body, &b.poses), 0, "{v} m/s");
        let r = measure(&track(&h, &b));
        let step = r.speed_mps * 60.0 / r.cadence_spm;
        println!("walk at {v} m/s: {:.0} steps/min, steps of {step:.2} m, slip {:.2} cm", r.cadence_spm, r.max_slip_cm);
        assert!(r.max_slip_cm < 1.0, "{v} m/s: slip {} cm", r.max_slip_cm);
        let want = 100.0 * v.powf(0.38);
        assert!(
            (r.cadence_spm - want).abs() < 0.08 * want,
            "{v} m/s: {} steps/min, a person's ≈ {want:.0}",
            r.cadence_spm
        );
        assert!(r.cadence_spm > last.0 && step > last.1, "{v} m/s: {} steps/min, {step} m", r.cadence_spm);
        last = (r.cadence_spm, step);
    }
}
