//! Gaits of the many-legged models in ../shared/assets, read back from the baked motion: which
//! feet are down at each frame (duty factor, footfall phase), slip, limits — as `animate` makes
//! them (rigged in metres).

mod common;
use actorkit::motion::{footfalls, gait, legged, measure, measure_legs};
use actorkit::rig::anatomy::Side;
use actorkit::rig::BodyPlan;
use common::*;

/// Bakes `name` on the body and measures it.
fn gait_of(g: &legged::Legged, name: &str) -> (measure_legs::LegsReport, usize) {
    let clip = footfalls::synthesize(g, name, &gait::Options::default()).unwrap();
    let b = legged::bake(g, &clip);
    (measure_legs::measure(g, &b.poses, b.fps), measure::violations(&g.body, &b.poses))
}

/// Phase difference of two feet, folded into [0, 0.5].
fn apart(r: &measure_legs::LegsReport, a: usize, b: usize) -> f32 {
    let d = (r.phase[a] - r.phase[b]).rem_euclid(1.0);
    d.min(1.0 - d)
}

fn leg(g: &legged::Legged, side: Side, row: usize) -> usize {
    g.legs.iter().position(|l| l.side == side && l.row == row).unwrap()
}

#[test]
fn the_ant_walks_on_alternating_tripods() {
    let Some(r) = rig_metric("3ds/ant.3ds") else { return };
    let g = legged::Legged::new(&r).unwrap();
    assert_eq!((g.plan, g.legs.len()), (BodyPlan::Hexapod, 6));
    assert_eq!(r.profile, "insect (six legs)");
    let (m, violations) = gait_of(&g, "walk");
    assert!(m.max_slip_cm <= 1.0, "slip {} cm", m.max_slip_cm);
    assert_eq!(violations, 0);
    assert!(m.duty.iter().all(|d| (d - 0.55).abs() <= 0.05), "duty {:?}", m.duty);
    // L1 R2 L3 set down together, R1 L2 R3 half a stride later.
    let (l1, r2, l3) = (leg(&g, Side::Left, 0), leg(&g, Side::Right, 1), leg(&g, Side::Left, 2));
    let (r1, l2, r3) = (leg(&g, Side::Right, 0), leg(&g, Side::Left, 1), leg(&g, Side::Right, 2));
    for (a, b) in [(l1, r2), (r2, l3), (r1, l2), (l2, r3)] {
        assert!(apart(&m, a, b) < 0.05, "{a} and {b} together: {:?}", m.phase);
    }
    assert!((apart(&m, l1, r1) - 0.5).abs() < 0.05, "{:?}", m.phase);
    assert!(m.speed_mps > 0.05, "{} m/s", m.speed_mps);
    // The wave: duty 0.75, each side's legs one after another.
    let (w, violations) = gait_of(&g, "wave");
    assert!(w.max_slip_cm <= 1.0 && violations == 0, "{} cm, {violations}", w.max_slip_cm);
    assert!(w.duty.iter().all(|d| (d - 0.75).abs() <= 0.05), "duty {:?}", w.duty);
}

#[test]
fn the_spider_walks_on_alternating_tetrapods() {
    let Some(r) = rig_metric("obj/spider.obj") else { return };
    let g = legged::Legged::new(&r).unwrap();
    assert_eq!((g.plan, g.legs.len()), (BodyPlan::Octopod, 8));
    let (m, violations) = gait_of(&g, "walk");
    assert!(m.max_slip_cm <= 1.0, "slip {} cm", m.max_slip_cm);
    assert_eq!(violations, 0);
    assert!(m.duty.iter().all(|d| (d - 0.55).abs() <= 0.05), "duty {:?}", m.duty);
    let (l1, r2, l3, r4) =
        (leg(&g, Side::Left, 0), leg(&g, Side::Right, 1), leg(&g, Side::Left, 2), leg(&g, Side::Right, 3));
    let r1 = leg(&g, Side::Right, 0);
    for (a, b) in [(l1, r2), (r2, l3), (l3, r4)] {
        assert!(apart(&m, a, b) < 0.05, "{:?}", m.phase);
    }
    assert!((apart(&m, l1, r1) - 0.5).abs() < 0.05, "{:?}", m.phase);
    for name in ["mark-time", "jump", "stand"] {
        let (m, violations) = gait_of(&g, name);
        assert!(m.max_slip_cm <= 1.0 && violations == 0, "{name}: {} cm, {violations}", m.max_slip_cm);
    }
}

#[test]
fn the_dog_walks_trots_and_gallops() {
    let Some(r) = rig_metric("corpus/kenney_cubepet_dog.glb") else { return };
    let g = legged::Legged::new(&r).unwrap();
    assert_eq!(r.profile, "quadruped (dog-like)");
    let (lf, rf, lh, rh) =
        (leg(&g, Side::Left, 0), leg(&g, Side::Right, 0), leg(&g, Side::Left, 1), leg(&g, Side::Right, 1));
    for (name, duty) in [("walk", 0.65), ("trot", 0.45), ("gallop", 0.3)] {
        let (m, violations) = gait_of(&g, name);
        assert!(m.max_slip_cm <= 1.0, "{name}: slip {} cm", m.max_slip_cm);
        assert_eq!(violations, 0, "{name}");
        assert!(m.duty.iter().all(|d| (d - duty).abs() <= 0.05), "{name}: duty {:?}", m.duty);
        match name {
            // Lateral sequence: LH, LF a quarter later, RH half, RF three quarters.
            "walk" => {
                let after = |a: usize, b: usize| (m.phase[b] - m.phase[a]).rem_euclid(1.0);
                assert!((after(lh, lf) - 0.25).abs() < 0.05, "{:?}", m.phase);
                assert!((after(lh, rh) - 0.5).abs() < 0.05, "{:?}", m.phase);
                assert!((after(lh, rf) - 0.75).abs() < 0.05, "{:?}", m.phase);
            }
            "trot" => {
                assert!(apart(&m, lf, rh) < 0.05 && apart(&m, rf, lh) < 0.05, "{:?}", m.phase);
                assert!((apart(&m, lf, rf) - 0.5).abs() < 0.05, "{:?}", m.phase);
            }
            _ => assert!(m.speed_mps > 2.0, "a gallop at {} m/s", m.speed_mps),
        }
    }
}

#[test]
fn edits_keep_the_feet_planted() {
    // Amplitude 0.5 and 2, in-betweens, a sequence with generated transitions and a blend.
    let Some(r) = rig_metric("corpus/kenney_cubepet_dog.glb") else { return };
    let g = legged::Legged::new(&r).unwrap();
    for (spec, amplitude, inbetweens) in [
        ("walk", vec![("all".to_string(), 0.5)], None),
        ("trot", vec![("all".to_string(), 2.0)], None),
        ("walk", Vec::new(), Some(3)),
        ("walk,trot,gallop", Vec::new(), None),
        ("walk:50+trot:50", Vec::new(), None),
    ] {
        let req = actorkit::motion::spec::Request {
            spec: spec.into(),
            options: gait::Options::default(),
            interp: actorkit::clip::Interp::Linear,
            amplitude,
            inbetweens,
        };
        let made = actorkit::motion::spec::make_legged(&g, &req, &[]).unwrap();
        let b = legged::bake(&g, &made.clip);
        let m = measure_legs::measure(&g, &b.poses, b.fps);
        assert!(m.max_slip_cm <= 1.0, "{spec}: slip {} cm", m.max_slip_cm);
        assert!(m.sink_cm <= 0.1, "{spec}: sinks {} cm", m.sink_cm);
        assert_eq!(measure::violations(&g.body, &b.poses), 0, "{spec}");
        if spec.contains(',') {
            assert_eq!(made.transitions.len(), 2);
        }
    }
}

#[test]
fn a_motion_a_body_cannot_do_is_an_error_listing_the_ones_it_can() {
    let Some(r) = rig_metric("3ds/ant.3ds") else { return };
    let g = legged::Legged::new(&r).unwrap();
    let e = footfalls::synthesize(&g, "gallop", &gait::Options::default()).unwrap_err().to_string();
    assert!(e.contains("a hexapod cannot gallop") && e.contains("walk, tripod, wave, mark-time, jump, stand"), "{e}");
}

#[test]
fn speeds_scale_with_the_leg_by_froude_number() {
    // Same Froude number: v²/(g·leg) equal, so a leg four times as long goes twice as fast.
    let p = footfalls::patterns(BodyPlan::Quadruped)[1];
    let (v1, s1) = footfalls::speed_and_stride(&p, 0.25);
    let (v2, s2) = footfalls::speed_and_stride(&p, 1.0);
    assert!((v2 / v1 - 2.0).abs() < 1e-5 && (s2 / s1 - 4.0).abs() < 1e-5);
    assert!((v2 * v2 / (9.81 * 1.0) - p.froude).abs() < 1e-5);
}

#[test]
fn check_reads_each_gait_back_from_the_glb_foot_by_foot() {
    // One glb per gait: `check` finds the legs by name, the feet by the sole points the file
    // carries, and reads the footfalls the plan made.
    let Some(r) = rig_metric("corpus/kenney_cubepet_dog.glb") else { return };
    let g = legged::Legged::new(&r).unwrap();
    for (name, duty) in [("walk", 0.65), ("trot", 0.45), ("gallop", 0.3)] {
        let clip = footfalls::synthesize(&g, name, &gait::Options::default()).unwrap();
        let b = legged::bake(&g, &clip);
        let glb = actorkit::export::gltf::write_glb_animated(&r, std::slice::from_ref(&b));
        let m = actorkit::import::motion::from_glb(&glb).unwrap();
        let c = actorkit::motion::check::check(&m, None).unwrap();
        let (legs, rep) = c.legs.expect("four legs found");
        assert_eq!(legs.len(), 4, "{name}: {legs:?}");
        assert!(rep.max_slip_cm <= 1.0 && rep.sink_cm <= 0.1, "{name}: {} cm, sink {}", rep.max_slip_cm, rep.sink_cm);
        assert!(rep.duty.iter().all(|d| (d - duty).abs() <= 0.05), "{name}: {:?}", rep.duty);
        assert_eq!(c.violations, Some(0), "{name}");
    }
}

#[test]
fn the_head_and_tail_sway_with_the_stride_and_rest_standing() {
    let Some(r) = rig_metric("corpus/kenney_cubepet_dog.glb") else { return };
    let g = legged::Legged::new(&r).unwrap();
    let b = &g.body;
    let in_leg = |j: usize| g.legs.iter().any(|l| l.upper == j);
    let chains: Vec<usize> = (1..b.len()).filter(|&j| b.parent[j] == Some(0) && !in_leg(j)).collect();
    assert!(!chains.is_empty());
    let swing = |name: &str| {
        let clip = footfalls::synthesize(&g, name, &gait::Options::default()).unwrap();
        let baked = legged::bake(&g, &clip);
        baked
            .poses
            .iter()
            .flat_map(|p| chains.iter().map(move |&j| p.angles[j].askew.abs()))
            .fold(0.0f32, f32::max)
            .to_degrees()
    };
    assert!((swing("trot") - 4.0).abs() < 0.1, "trot sways {}°", swing("trot"));
    assert!(swing("stand") < 1e-3, "standing still sways {}°", swing("stand"));
}
