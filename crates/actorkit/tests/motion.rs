//! Key-frame motion on the default mannequin: gait targets, edits, limits, slip, exports.

mod common;
use actorkit::clip::{Feet, Interp};
use actorkit::import::{import, Format};
use actorkit::motion::bake::{bake, Baked};
use actorkit::motion::edit;
use actorkit::motion::gait::{self, Gait, Options};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::measure::{measure, track, violations, Report};
use actorkit::motion::spec::{make, Request};
use actorkit::rig::anatomy::Axis;
use actorkit::Rig;
use common::fastest_turn;

fn rig() -> Rig {
    let m = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    actorkit::rig::rig(&m, &Default::default()).unwrap()
}

fn opts() -> Options {
    Options { seconds: 6.0, ..Default::default() }
}

fn run(h: &Humanoid, spec: &str, tweak: impl Fn(&mut Request)) -> (Baked, Report, usize) {
    let mut r =
        Request { spec: spec.into(), options: opts(), interp: Interp::Linear, amplitude: vec![], inbetweens: None };
    tweak(&mut r);
    let made = make(h, &r).unwrap();
    let b = bake(&h.body, Some(h), &made.clip);
    let rep = measure(&track(h, &b));
    let v = violations(&h.body, &b.poses);
    (b, rep, v)
}

#[test]
fn walk_meets_its_targets() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let (_, r, v) = run(&h, "walk", |_| {});
    println!("walk: {r:?}");
    assert_eq!(v, 0);
    assert!(r.max_slip_cm <= 1.0, "slip {}", r.max_slip_cm);
    for k in r.knee_peak_deg {
        assert!((55.0..=78.0).contains(&k), "knee peak {k}");
    }
    assert!((100.0..=120.0).contains(&r.cadence_spm), "cadence {}", r.cadence_spm);
    assert!((1.1..=1.6).contains(&r.speed_mps), "speed {}", r.speed_mps);
    assert!(r.stances >= 8);
}

#[test]
fn run_meets_its_targets() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let (b, r, v) = run(&h, "run", |_| {});
    println!("run: {r:?}");
    assert_eq!(v, 0);
    assert!(r.max_slip_cm <= 1.0, "slip {}", r.max_slip_cm);
    for k in r.knee_peak_deg {
        assert!((90.0..=120.0).contains(&k), "knee peak {k}");
    }
    assert!((150.0..=180.0).contains(&r.cadence_spm), "cadence {}", r.cadence_spm);
    // A jogger's cruise (issue #13: 3–4 m/s for a 1.7 m adult; today 3.2), with a flight phase
    // in every stride: about a third of the cruise's frames have neither foot down.
    let (a, z) = (b.frames() / 3, 2 * b.frames() / 3);
    let cruise_speed = b.poses[z].root.distance(b.poses[a].root) * b.fps / (z - a) as f32;
    assert!((3.0..=4.0).contains(&cruise_speed), "cruising at {cruise_speed} m/s");
    assert!((2.5..=4.0).contains(&r.speed_mps), "speed {} (the ramps' steps included)", r.speed_mps);
    let cruise = &b.contact[a..z];
    let flying = cruise.iter().filter(|c| !c[0] && !c[1]).count() as f32 / cruise.len() as f32;
    assert!((0.2..0.5).contains(&flying), "{:.0} % of the cruise in flight", flying * 100.0);
}

#[test]
fn every_motion_and_edit_keeps_feet_still_and_joints_in_limits() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    for (spec, tweak) in common::motion_cases() {
        let (_, r, v) = run(&h, spec, tweak);
        println!("{spec}: slip {:.2} cm, {} violations", r.max_slip_cm, v);
        assert_eq!(v, 0, "{spec}");
        assert!(r.max_slip_cm <= 1.0, "{spec}: slip {} cm ({:?})", r.max_slip_cm, r.slip_cm);
        if spec == "jump" {
            // Both feet land together: landings, not steps (no cadence).
            assert_eq!(r.cadence_spm, 0.0, "jump cadence");
        }
    }
}

#[test]
fn amplitude_doubles_a_swing_and_clamps_at_the_limit() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let clip = gait::synthesize(&h, Gait::Walk, &opts()).unwrap();
    let elbow = h.body.find("elbow_l").unwrap();
    let (doubled, clamps) = edit::amplitude(&h.body, &clip, &[elbow], 2.0).unwrap();
    for (a, b) in clip.keys.iter().zip(&doubled.keys) {
        let (x, y) = (a.pose.angles[elbow].bend.to_degrees(), b.pose.angles[elbow].bend.to_degrees());
        assert!((y - (2.0 * x).min(145.0)).abs() < 1e-3, "{x}° → {y}°");
    }
    assert!(clamps.is_empty());
    let knee = h.body.find("knee_l").unwrap();
    let (big, clamps) = edit::amplitude(&h.body, &clip, &[knee], 3.0).unwrap();
    assert!(!clamps.is_empty() && clamps.iter().all(|c| c.joint == "knee_l" && c.axis == Axis::Bend));
    assert!(big.keys.iter().all(|k| k.pose.angles[knee].bend.to_degrees() <= 135.0 + 1e-3));
}

#[test]
fn random_edits_never_leave_the_limits() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let mut clip = gait::synthesize(&h, Gait::Walk, &Options { seconds: 3.0, ..Default::default() }).unwrap();
    let mut seed = 0x2545F4914F6CDD1Du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f32 / (1u64 << 53) as f32
    };
    for i in 0..200 {
        let j = 1 + (rnd() * (h.body.len() - 1) as f32) as usize % (h.body.len() - 1);
        match i % 4 {
            0 => {
                let f = (rnd() * clip.last_frame() as f32) as u32;
                let mut p = clip.sample(&h.body, f as f32);
                p.angles[j].bend = (rnd() - 0.5) * 12.0;
                p.angles[j].askew = (rnd() - 0.5) * 12.0;
                p.angles[j].roll = (rnd() - 0.5) * 12.0;
                clip = edit::set_key(&h.body, &clip, f, &p, Feet::NONE).0;
            }
            1 => clip = edit::amplitude(&h.body, &clip, &[j], rnd() * 4.0).unwrap().0,
            2 => {
                let m = edit::mirror_pose(&h.body, &clip.sample(&h.body, 3.0));
                clip = edit::set_key(&h.body, &clip, 3, &m, Feet::all(2)).0;
            }
            _ => clip.interp = [Interp::Linear, Interp::Slerp, Interp::Cubic][(rnd() * 3.0) as usize % 3],
        }
        let b = bake(&h.body, Some(&h), &clip);
        assert_eq!(violations(&h.body, &b.poses), 0, "after edit {i}");
    }
}

#[test]
fn in_betweens_set_the_frequency() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let clip = gait::synthesize(&h, Gait::MarkTime, &opts()).unwrap();
    let spacing = edit::key_spacing(&clip);
    let slow = edit::set_inbetweens(&clip, (2.0 * spacing) as u32 - 1);
    assert!(
        (slow.last_frame() as f32 / clip.last_frame() as f32 - 2.0).abs() < 0.1,
        "doubling the in-betweens doubles the length"
    );
    let fast = edit::set_inbetweens(&clip, 0);
    assert!(fast.last_frame() < clip.last_frame());
}

#[test]
fn a_transition_is_five_to_ten_frames_and_no_faster_than_its_clips() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let walk = gait::synthesize(&h, Gait::Walk, &opts()).unwrap();
    let runc = gait::synthesize(&h, Gait::Run, &opts()).unwrap();
    let last = runc.last_frame();
    // Leave the walk on a frame with one foot down, so "the same foot down" has one meaning.
    let at = (100..walk.last_frame()).find(|&f| walk.contact(f as f32)[0] != walk.contact(f as f32)[1]).unwrap();
    let (c, t) = edit::transition_within(&h.body, &walk, at, &runc, last / 4..=last * 3 / 4).unwrap();
    assert!((5..=10).contains(&t.frames), "{t:?}");
    assert_eq!(walk.contact(at as f32), runc.contact(t.target as f32), "same stance foot");
    let b = &h.body;
    let inside = fastest_turn(b, &c, t.at..t.at + t.frames + 1);
    let own = fastest_turn(b, &walk, 0..walk.last_frame()).max(fastest_turn(b, &runc, 0..runc.last_frame()));
    assert!(inside <= own + 1e-4, "transition turns {inside} rad/frame, the clips at most {own}");
}

#[test]
fn a_spider_gets_no_gait() {
    let Ok(bytes) = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/assets/obj/spider.obj")) else {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("spider.obj missing under CI");
        }
        eprintln!("SKIP: spider.obj missing");
        return;
    };
    let m = import(Format::Obj, &bytes, &|_| None).unwrap();
    let r = actorkit::rig::rig(&m, &Default::default()).unwrap();
    let e = Humanoid::new(&r).unwrap_err().to_string();
    assert!(e.starts_with("no gait for this rig"), "{e}");
}

#[test]
fn bvh_round_trip_keeps_the_angles() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let clip = gait::synthesize(&h, Gait::Walk, &Options { seconds: 2.0, ..Default::default() }).unwrap();
    let b = bake(&h.body, Some(&h), &clip);
    let text = actorkit::export::bvh::write(&rig, &b);
    let parsed = actorkit::import::bvh::read(text.as_bytes()).unwrap();
    assert_eq!(parsed.rotations.len(), b.frames());
    let names: Vec<&str> = parsed.joints.iter().map(|j| j.name.as_str()).collect();
    let mut worst = 0f32;
    for (f, pose) in b.poses.iter().enumerate() {
        for (k, name) in names.iter().enumerate() {
            let j = h.body.find(name).unwrap();
            let back = h.body.angles_of_local(j, parsed.rotations[f][k]);
            for a in Axis::ALL {
                // Locked axes may carry rounding noise of the rest pose; compare what moves.
                worst = worst.max((back.get(a) - pose.angles[j].get(a)).abs().to_degrees());
            }
        }
        assert!((parsed.root[f] - pose.root).length() < 1e-5);
    }
    assert!(worst < 1e-3, "worst angle error {worst}°");
}

#[test]
fn check_reads_back_what_animate_measured() {
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let (b, r, _) = run(&h, "walk", |_| {});
    let glb = actorkit::export::gltf::write_glb_animated(&rig, std::slice::from_ref(&b));
    let m = actorkit::import::motion::from_glb(&glb).unwrap();
    let c = actorkit::motion::check::check(&m, None).unwrap();
    assert_eq!(c.violations, Some(0), "the glb carries its anatomy");
    assert!((c.report.speed_mps - r.speed_mps).abs() < 0.02, "{} vs {}", c.report.speed_mps, r.speed_mps);
    assert!((c.report.cadence_spm - r.cadence_spm).abs() < 1.0);
    assert!((c.report.knee_peak_deg[0] - r.knee_peak_deg[0]).abs() < 0.5);
    assert!(c.report.max_slip_cm <= 1.0);
    let bvh = actorkit::import::bvh::read(actorkit::export::bvh::write(&rig, &b).as_bytes()).unwrap();
    let cb = actorkit::motion::check::check(&actorkit::import::motion::from_bvh(&bvh), Some(&h.body)).unwrap();
    assert_eq!(cb.violations, Some(0));
    assert!((cb.report.knee_peak_deg[1] - r.knee_peak_deg[1]).abs() < 0.5);
}

#[test]
fn a_walk_read_back_from_its_glb_stays_in_limits() {
    // The glb's rotations, read back as the rig's anatomical angles, are the walk's: none past a
    // limit by more than 0.5°.
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    let (b, _, _) = run(&h, "walk", |_| {});
    let glb = actorkit::export::gltf::write_glb_animated(&rig, std::slice::from_ref(&b));
    let m = actorkit::import::motion::from_glb(&glb).unwrap();
    let gb = m.body.as_ref().unwrap();
    let mut beyond = Vec::new();
    for f in 0..m.local.len() {
        for j in 1..gb.len() {
            let y = gb.angles_of_local(j, m.local[f][j]);
            if gb.limits[j].excess(y) > 0.5f32.to_radians() {
                beyond.push((f, gb.names[j].clone(), y, b.poses[f].angles[j]));
            }
        }
    }
    assert_eq!(m.local.len(), b.frames());
    assert!(beyond.is_empty(), "{} beyond a limit, first {:?}", beyond.len(), beyond.first());
}

/// Knee flexion of a DeepMimic mocap cycle (degrees, both legs): frames are
/// [dt, root xyz, root wxyz, chest, neck, R hip, R knee, R ankle, R shoulder, R elbow, L hip, L knee, …].
fn mocap_knees(text: &str) -> Vec<f32> {
    let v: serde_json::Value = serde_json::from_str(text).expect("DeepMimic JSON");
    v["Frames"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| [f[20].as_f64().unwrap(), f[34].as_f64().unwrap()])
        .map(|k| (k as f32).to_degrees().abs())
        .collect()
}

#[test]
fn synthesised_gaits_compare_with_motion_capture() {
    let Some(walk_ref) = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/assets/motion/deepmimic_walk.txt"
    ))
    .ok() else {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("deepmimic_walk.txt missing under CI");
        }
        eprintln!("SKIP: shared/assets/motion missing");
        return;
    };
    let run_ref = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/assets/motion/deepmimic_run.txt"
    ))
    .expect("run reference beside the walk");
    let rig = rig();
    let h = Humanoid::new(&rig).unwrap();
    for (spec, text, (lo, hi)) in [("walk", walk_ref, (55.0, 78.0)), ("run", run_ref, (90.0, 120.0))] {
        let knees = mocap_knees(&text);
        let peak_ref = knees.iter().copied().fold(0.0, f32::max);
        let (_, r, _) = run(&h, spec, |_| {});
        let peak = r.knee_peak_deg[0].max(r.knee_peak_deg[1]);
        println!("{spec}: knee peak {peak:.1}° (motion capture {peak_ref:.1}°)");
        assert!((peak - peak_ref).abs() < 15.0, "{spec}: {peak} vs mocap {peak_ref}");
        assert!((lo..=hi).contains(&peak));
    }
}
