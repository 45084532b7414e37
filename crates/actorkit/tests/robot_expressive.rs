//! Ground truth: RobotExpressive.glb's rigid parts are each parented to one bone. Rig the meshes
//! from geometry alone (the file's hierarchy stripped) and compare with the bones.

mod common;
use actorkit::import::{import, Format};
use actorkit::rig::{rig, Rig, RigOptions, Role};
use common::asset;
use glam::Vec3;
use std::collections::BTreeMap;

fn rigged() -> Option<(Rig, f32)> {
    let bytes = asset("gltf/RobotExpressive.glb")?;
    let mut model = import(Format::Gltf, &bytes, &|_| None).expect("imports");
    for p in &mut model.parts {
        p.parent_hint = None; // geometry alone
    }
    let r = rig(&model, &RigOptions::default()).expect("rigs");
    let h = r.height;
    Some((r, h))
}

/// The file's bone for each object (mesh node), and the joint through which that object's pieces
/// hang from the rest of the body: the first joint, in tree order, whose parent moves no piece of
/// the same object.
fn entries(r: &Rig) -> BTreeMap<String, (String, Vec3, usize)> {
    let mut out = BTreeMap::new();
    let object_of_joint = |j: usize| r.parts[r.skeleton.joints[j].part].object.clone();
    for (j, joint) in r.skeleton.joints.iter().enumerate() {
        let obj = object_of_joint(j);
        let part = &r.model.parts[joint.part];
        let Some((bone, origin)) = part.anchor_hint.clone() else {
            continue;
        };
        let entry = joint.parent.is_none_or(|p| object_of_joint(p) != obj);
        if entry {
            out.entry(obj).or_insert((bone, origin, j));
        }
    }
    out
}

#[test]
fn robot_links_follow_the_body() {
    let Some((r, _)) = rigged() else { return };
    let e = entries(&r);
    let parent_object = |obj: &str| -> String {
        let (_, _, j) = &e[obj];
        let p = r.skeleton.joints[*j].parent.expect("not the root");
        r.parts[r.skeleton.joints[p].part].object.clone()
    };
    for side in ["L", "R"] {
        assert_eq!(parent_object(&format!("LowerLeg{side}_1")), format!("Leg{side}"), "thigh → shank ({side})");
        assert_eq!(parent_object(&format!("Foot{side}_1")), format!("LowerLeg{side}_1"), "shank → foot ({side})");
        assert!(parent_object(&format!("Leg{side}")).starts_with("Torso"), "torso → thigh ({side})");
        assert!(parent_object(&format!("Shoulder{side}_1")).starts_with("Torso"), "torso → shoulder ({side})");
        assert_eq!(parent_object(&format!("Arm{side}")), format!("Shoulder{side}_1"), "shoulder → arm ({side})");
    }
    let head = e.keys().filter(|k| k.starts_with("Head")).min_by_key(|k| e[*k].2).unwrap();
    assert!(parent_object(head).starts_with("Torso"), "torso → head");
    // Small pieces (bolts, rivets) ride on what they sit on.
    assert!(r.parts.iter().filter(|p| p.role == Role::Accessory).count() >= 20);
}

/// Per file bone: the joint through which the pieces that bone moves hang from the rest.
fn bone_entries(r: &Rig) -> BTreeMap<String, (Vec3, usize)> {
    let mut out = BTreeMap::new();
    let bone_of = |j: usize| r.model.parts[r.skeleton.joints[j].part].anchor_hint.as_ref().map(|a| a.0.clone());
    for (j, joint) in r.skeleton.joints.iter().enumerate() {
        let Some((bone, origin)) = r.model.parts[joint.part].anchor_hint.clone() else {
            continue;
        };
        if joint.parent.is_none_or(|p| bone_of(p).as_deref() != Some(bone.as_str())) {
            out.entry(bone).or_insert((origin, j));
        }
    }
    out
}

#[test]
fn robot_joints_are_near_the_files_bones() {
    let Some((r, h)) = rigged() else { return };
    let mut worst = (0.0f32, String::new());
    let mut sum = 0.0;
    let mut n = 0;
    for (obj, (origin, j)) in bone_entries(&r) {
        let bone = &obj;
        if j == 0 {
            continue; // the root sits at its part's centre, not at a joint
        }
        let d = r.skeleton.joints[j].position.distance(origin) / h;
        println!("{obj:<14} bone {bone:<12} joint {:<16} {:5.2} % of height", r.skeleton.joints[j].name, d * 100.0);
        sum += d;
        n += 1;
        if d > worst.0 {
            worst = (d, obj.clone());
        }
    }
    println!("mean {:.2} %, worst {:.2} % ({}), over {n} parts", sum / n as f32 * 100.0, worst.0 * 100.0, worst.1);
    assert!(n >= 12, "compared {n} bones");
    assert!(worst.0 < 0.05, "worst {} at {:.2} % of height", worst.1, worst.0 * 100.0);
}

/// The gaits on the robot rigged from geometry. Its feet are two thirds of its leg long.
#[test]
fn robot_gaits_stay_in_limits_and_keep_their_long_feet_still() {
    use actorkit::motion::bake::bake;
    use actorkit::motion::humanoid::Humanoid;
    use actorkit::motion::measure::{measure, track, violations};
    use actorkit::motion::spec::{make, Request};
    let Some((r, _)) = rigged() else { return };
    let h = Humanoid::new(&r).expect("a humanoid");
    use actorkit::clip::Interp;
    for (spec, tweak) in common::motion_cases() {
        let mut req = Request {
            spec: spec.into(),
            options: actorkit::motion::gait::Options { seconds: 6.0, ..Default::default() },
            interp: Interp::Linear,
            amplitude: vec![],
            inbetweens: None,
        };
        tweak(&mut req);
        let b = bake(&h.body, Some(&h), &make(&h, &req).unwrap().clip);
        let m = measure(&track(&h, &b));
        println!("robot {spec}: slip {:.2} cm {:?}, sink {:.2} cm", m.max_slip_cm, m.slip_cm, m.sink_cm);
        assert_eq!(violations(&h.body, &b.poses), 0, "{spec}");
        assert!(m.sink_cm < 2.0, "{spec}: sink {} cm", m.sink_cm);
        // Today at most 0.34 cm over these (walk 0.22, ×2 amplitude 0.21): the long toe clears the
        // ground in early swing by raising the foot up and forward.
        assert!(m.max_slip_cm <= 1.0, "{spec}: slip {} cm {:?}", m.max_slip_cm, m.slip_cm);
    }
}

#[test]
fn a_robot_transition_is_five_to_ten_frames_and_no_faster_than_its_clips() {
    use actorkit::motion::edit;
    use actorkit::motion::gait::{synthesize, Gait, Options};
    use actorkit::motion::humanoid::Humanoid;
    let Some((r, _)) = rigged() else { return };
    let h = Humanoid::new(&r).expect("a humanoid");
    let o = Options { seconds: 6.0, ..Default::default() };
    let (walk, run) = (synthesize(&h, Gait::Walk, &o).unwrap(), synthesize(&h, Gait::Run, &o).unwrap());
    let last = run.last_frame();
    let (c, t) = edit::transition_within(&h.body, &walk, 100, &run, last / 4..=last * 3 / 4).unwrap();
    assert!((5..=10).contains(&t.frames), "{t:?}");
    let b = &h.body;
    let inside = common::fastest_turn(b, &c, t.at..t.at + t.frames + 1);
    let own =
        common::fastest_turn(b, &walk, 0..walk.last_frame()).max(common::fastest_turn(b, &run, 0..run.last_frame()));
    println!("robot walk -> run: {} frames, {inside:.4} rad/frame inside, clips {own:.4}", t.frames);
    assert!(inside <= own + 1e-4, "transition turns {inside} rad/frame, the clips at most {own}");
}
