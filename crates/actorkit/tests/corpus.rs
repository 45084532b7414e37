//! Every model in ../shared/assets: its body plan, its legs, knees and elbows on every human-like
//! model, and a walk wherever the gaits apply (`make corpus` prints the same as a table).

mod common;
use actorkit::motion::{bake, gait, humanoid::Humanoid, measure};
use actorkit::rig::{BodyPlan, FoundBy};
use common::*;

/// (file, body plan, legs, humanoid). `3ds/spider.3ds` is left out: assimp wrote the OBJ's Y-up
/// coordinates into a Z-up format, so the spider lies on its side and no plan is right for it.
const PLANS: [(&str, BodyPlan, usize, bool); 14] = [
    ("corpus/kenney_platformer_character.glb", BodyPlan::Biped, 2, true),
    ("corpus/kenney_graveyard_skeleton.glb", BodyPlan::Biped, 2, true),
    ("corpus/kenney_minidungeon_orc.obj", BodyPlan::Biped, 2, true),
    ("corpus/kenney_cubepet_dog.glb", BodyPlan::Quadruped, 4, false),
    ("corpus/kenney_cubepet_elephant.glb", BodyPlan::Quadruped, 4, false),
    ("corpus/kenney_cubepet_parrot.glb", BodyPlan::Biped, 2, false),
    ("corpus/cow_viewpoint.obj", BodyPlan::Quadruped, 4, false),
    ("corpus/flamingo_vtk.3ds", BodyPlan::Biped, 2, false),
    ("3ds/ant.3ds", BodyPlan::Hexapod, 6, false),
    ("3ds/knight.3ds", BodyPlan::Biped, 2, true),
    ("3ds/robot_arm.3ds", BodyPlan::None, 0, false),
    ("obj/spider.obj", BodyPlan::Octopod, 8, false),
    ("gltf/RobotExpressive.glb", BodyPlan::Biped, 2, true),
    ("3ds/knight.prj", BodyPlan::Biped, 2, true),
];

#[test]
fn every_model_has_its_body_plan_and_legs_down_to_the_ground() {
    for (file, plan, legs, humanoid) in PLANS {
        let Some(r) = rig_asset(file) else { return };
        assert_eq!((r.body_plan, r.legs.len(), r.humanoid), (plan, legs, humanoid), "{file}");
        // Each leg runs from the body down: what its last joint moves reaches below its first
        // (a spider's knee arches above its hip, its foot does not).
        for leg in &r.legs {
            let y = |j: usize| r.skeleton.joints[j].position.y;
            assert!(leg.windows(2).all(|w| r.skeleton.joints[w[1]].parent == Some(w[0])), "{file}: {leg:?} is a chain");
            let last = *leg.last().unwrap();
            let low = (0..r.parts.len())
                .filter(|&i| r.parts[i].joint == Some(last))
                .flat_map(|i| r.model.parts[i].positions.iter().map(|p| p.y))
                .fold(f32::INFINITY, f32::min);
            assert!(low < y(leg[0]), "{file}: leg {leg:?} ends lowest");
        }
    }
}

#[test]
fn whole_limb_humanoids_get_knees_and_elbows_and_walk() {
    for file in [
        "corpus/kenney_platformer_character.glb",
        "corpus/kenney_graveyard_skeleton.glb",
        "corpus/kenney_minidungeon_orc.obj",
    ] {
        let Some(r) = rig_asset(file) else { return };
        for name in ["knee_l", "knee_r", "ankle_l", "ankle_r", "elbow_l", "elbow_r", "wrist_l", "wrist_r"] {
            let j = r.skeleton.find(name).unwrap_or_else(|| panic!("{file}: no {name}"));
            assert_eq!(r.skeleton.joints[j].found_by, FoundBy::Inferred, "{file}: {name}");
        }
        let h = Humanoid::new(&r).unwrap_or_else(|e| panic!("{file}: {e}"));
        let clip = gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()).unwrap();
        let b = bake::bake(&h.body, Some(&h), &clip);
        let m = measure::measure(&measure::track(&h, &b));
        assert!(m.max_slip_cm <= 1.0, "{file}: slip {} cm", m.max_slip_cm);
        assert!(m.stances >= 6 && m.speed_mps > 0.2, "{file}: {} stances at {} m/s", m.stances, m.speed_mps);
        // The knee's fastest turn: today 2527–3979°/s, where the CMU walks' peak at 570–1150 and
        // the default actor's at 800. These feet are longer than a third of the leg (the orc's
        // longer than the leg) and the ankle is at its limit when the toe roll begins: placing
        // the foot on its toe then bends the knee 32° → 110° in a frame (docs/motion.md).
        let fastest = m.knee_speed_dps[0].max(m.knee_speed_dps[1]);
        assert!(fastest < 4500.0, "{file}: the knee turns {fastest}°/s");
        assert_eq!(measure::violations(&h.body, &b.poses), 0, "{file}");
    }
}

#[test]
fn a_bird_is_a_biped_whose_wings_are_not_arms() {
    let Some(r) = rig_asset("corpus/kenney_cubepet_parrot.glb") else { return };
    assert!(!r.humanoid && r.body_plan == BodyPlan::Biped);
    assert!(r.skeleton.joints.iter().any(|j| j.name.starts_with("wing_l")), "wings named as wings");
    assert!(r.skeleton.find("shoulder_l").is_none() && r.skeleton.find("elbow_l").is_none());
    // Its legs walk with the biped gait; both feet step (its square cube feet face forward, not
    // along a diagonal).
    walks_on_both_feet(&r);
}

/// The biped walk on a bird: feet held (≤ 1 cm), none sinking, in limits, each foot stepping at
/// least four times.
fn walks_on_both_feet(r: &actorkit::rig::Rig) -> measure::Report {
    let h = Humanoid::new(r).unwrap();
    let clip = gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()).unwrap();
    let b = bake::bake(&h.body, Some(&h), &clip);
    let m = measure::measure(&measure::track(&h, &b));
    assert!(m.max_slip_cm <= 1.0, "slip {} cm", m.max_slip_cm);
    assert_eq!(measure::violations(&h.body, &b.poses), 0);
    assert!(m.slip_cm[0].len() >= 4 && m.slip_cm[1].len() >= 4, "stances {:?}", m.slip_cm);
    assert!(m.sink_cm < 0.1, "sinks {} cm", m.sink_cm);
    m
}

#[test]
fn a_bird_resting_on_one_leg_stands_on_both_and_walks() {
    let Some(r) = rig_metric("corpus/flamingo_vtk.3ds") else { return };
    assert!(
        r.warnings
            .iter()
            .any(|w| w.starts_with("the leg hip_l→knee_l→ankle_l rested 52 % of its length off the ground")),
        "{:?}",
        r.warnings
    );
    let joint = |n: &str| &r.skeleton.joints[r.skeleton.find(n).unwrap()];
    let leg = joint("hip_r").position.y - joint("ankle_r").position.y;
    // The tucked leg stands as the other's mirror, its foot under its hip and on the ground.
    let (hip, ankle) = (joint("hip_l").position, joint("ankle_l").position);
    assert!((ankle.x - hip.x).abs() < 0.02 * leg, "ankle {ankle} under hip {hip}");
    assert!((ankle.y - joint("ankle_r").position.y).abs() < 0.01 * leg, "ankle {ankle}");
    assert!((joint("knee_l").rest.bend - joint("knee_r").rest.bend).abs() < 1f32.to_radians());
    assert!((hip.x + joint("hip_r").position.x).abs() < 1e-3, "hips mirrored: {hip}");
    // Its neck (the beak on the head) rests as modelled: the bird profile measures from there.
    let neck = joint("neck").rest;
    assert_eq!([neck.bend, neck.askew, neck.roll], [0.0; 3]);
    let m = walks_on_both_feet(&r);
    assert!(m.speed_mps > 0.2, "{} m/s", m.speed_mps);
}

#[test]
fn animals_and_insects_are_not_walked_as_bipeds() {
    let Some(r) = rig_asset("corpus/kenney_cubepet_dog.glb") else { return };
    let e = Humanoid::new(&r).unwrap_err().to_string();
    assert!(e.contains("body plan is quadruped (4 legs)"), "{e}");
}

#[test]
fn a_model_in_millimetres_is_read_as_such_and_walks_in_metres() {
    let Some(bytes) = asset("3ds/knight.3ds") else { return };
    let model = actorkit::import::import(actorkit::import::Format::Tds, &bytes, &|_| None).unwrap();
    let as_is = actorkit::rig::rig(&model, &Default::default()).unwrap();
    assert_eq!((as_is.unit.name, (as_is.height * 100.0).round()), ("mm", 76474.0), "764.74 units tall");
    let metric = actorkit::rig::rig(&model, &actorkit::rig::RigOptions { metric: true, ..Default::default() }).unwrap();
    assert!((metric.height - 0.76474).abs() < 1e-4, "{}", metric.height);
    assert!(metric.warnings[0].contains("read as mm"), "{:?}", metric.warnings);
    // Four seconds are enough for a walk at a person's pace now (it needed 24.9 s as metres).
    let h = Humanoid::new(&metric).unwrap();
    let clip = gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()).unwrap();
    let b = bake::bake(&h.body, Some(&h), &clip);
    let m = measure::measure(&measure::track(&h, &b));
    assert!(m.max_slip_cm <= 1.0 && m.stances >= 6, "{} cm over {} stances", m.max_slip_cm, m.stances);
    assert!((0.4..1.5).contains(&m.speed_mps), "{} m/s", m.speed_mps);
}
