//! The bundled default actor: generated, written as 3DS, read back and rigged.

use actorkit::import::{import, Format};
use actorkit::rig::anatomy::{JointKind, Side};
use actorkit::rig::{rig, FoundBy, RigOptions};

fn rigged() -> actorkit::Rig {
    let bytes = actorkit::mannequin::tds_bytes();
    let model = import(Format::Tds, &bytes, &|_| None).unwrap();
    rig(&model, &RigOptions::default()).unwrap()
}

#[test]
fn every_joint_is_found_where_the_generator_put_it() {
    let r = rigged();
    let expected = actorkit::mannequin::expected_joints();
    assert_eq!(r.skeleton.joints.len(), 16, "15 joints + the root");
    for (name, at) in expected {
        let j = r.skeleton.find(name).unwrap_or_else(|| panic!("joint {name} missing"));
        let d = r.skeleton.joints[j].position.distance(at);
        assert!(d < 0.01, "{name} is {d} m from where the generator put it");
        assert_eq!(r.skeleton.joints[j].found_by, FoundBy::Boundary);
    }
}

#[test]
fn kinds_sides_and_root_are_humanoid() {
    let r = rigged();
    assert!(r.humanoid);
    let root = &r.skeleton.joints[0];
    assert_eq!(root.name, "chest");
    assert_eq!(r.parts[root.part].name, "chest");
    let kind = |n: &str| r.skeleton.joints[r.skeleton.find(n).unwrap()].kind;
    let side = |n: &str| r.skeleton.joints[r.skeleton.find(n).unwrap()].side;
    for (n, k) in [
        ("neck", JointKind::Neck),
        ("waist", JointKind::Waist),
        ("shoulder_l", JointKind::Shoulder),
        ("elbow_r", JointKind::Elbow),
        ("wrist_l", JointKind::Wrist),
        ("hip_r", JointKind::Hip),
        ("knee_l", JointKind::Knee),
        ("ankle_r", JointKind::Ankle),
    ] {
        assert_eq!(kind(n), k, "{n}");
    }
    assert_eq!(side("shoulder_l"), Side::Left);
    assert_eq!(side("knee_r"), Side::Right);
    assert_eq!(side("neck"), Side::Center);
    // Left is +X (glTF convention).
    assert!(r.skeleton.joints[r.skeleton.find("hip_l").unwrap()].position.x > 0.0);
    assert!((r.height - 1.678).abs() < 1e-4);
    assert!(r.facing.starts_with("+Z (from the feet"), "{}", r.facing);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn t_pose_rest_angles_and_limits() {
    let r = rigged();
    let j = |n: &str| &r.skeleton.joints[r.skeleton.find(n).unwrap()];
    for s in ["shoulder_l", "shoulder_r"] {
        assert!((j(s).rest.askew.to_degrees() - 90.0).abs() < 0.5, "{s}: {:?}", j(s).rest);
        assert!(j(s).rest.bend.abs() < 1e-3);
    }
    for n in ["elbow_l", "wrist_r", "hip_l", "knee_r", "neck", "waist"] {
        assert!(j(n).rest.bend.abs() < 1e-3 && j(n).rest.askew.abs() < 1e-3, "{n}: {:?}", j(n).rest);
    }
    // The ankle's absolute angle is 90° for a foot flat on the ground.
    let a = j("ankle_l");
    assert!((a.rest.bend.to_degrees() + a.limits.bend_zero - 90.0).abs() < 0.5);
    assert_eq!(j("knee_l").limits.bend, Some([0.0, 135.0]));
    assert_eq!(j("elbow_l").limits.askew, None, "a hinge's askew is locked");
    assert_eq!(j("neck").limits.bend, Some([-35.0, 40.0]));
    // Leaves end at the far end of their part: the top of the head.
    let head_end = j("neck").end.unwrap();
    assert!((head_end.y - 1.678).abs() < 0.005, "{head_end}");
}

#[test]
fn rescaling_to_a_height_scales_the_joints() {
    let model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let r = rig(&model, &RigOptions { height: Some(1.8), ..Default::default() }).unwrap();
    assert!((r.height - 1.8).abs() < 1e-5);
    let knee = r.skeleton.joints[r.skeleton.find("knee_l").unwrap()].position;
    assert!((knee.y - 0.439 * 1.8 / 1.678).abs() < 0.005, "{knee}");
}

#[test]
fn a_chosen_root_is_honoured_and_a_wrong_one_named() {
    let model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let r = rig(&model, &RigOptions { root: Some("Pelvis".into()), ..Default::default() }).unwrap();
    assert_eq!(r.parts[r.skeleton.joints[0].part].name, "pelvis");
    let e = rig(&model, &RigOptions { root: Some("tail".into()), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("no part of that name"), "{e}");
}

#[test]
fn a_single_part_gets_a_root_only_skeleton_and_a_warning() {
    let mut model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    model.parts.truncate(1);
    let r = rig(&model, &RigOptions::default()).unwrap();
    assert_eq!(r.skeleton.joints.len(), 1);
    assert!(r.warnings[0].contains("single part"), "{:?}", r.warnings);
}

#[test]
fn the_glb_holds_one_node_per_joint_and_a_skin() {
    let r = rigged();
    let glb = actorkit::export::gltf::write_glb(&r);
    let g = gltf::Gltf::from_slice(&glb).expect("valid glTF");
    let skin = g.skins().next().unwrap();
    assert_eq!(skin.joints().count(), 16);
    assert_eq!(g.meshes().count(), 16);
    let names: Vec<_> = g.nodes().filter_map(|n| n.name().map(str::to_string)).collect();
    assert!(names.contains(&"knee_l".to_string()));
}

#[test]
fn subdivided_mannequin_rigs_the_same() {
    let mut model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    for p in &mut model.parts {
        let (pos, tris) = actorkit::geom::subdivide(&p.positions, &p.triangles);
        p.positions = pos;
        p.triangles = tris;
    }
    let r = rig(&model, &RigOptions::default()).unwrap();
    for (name, at) in actorkit::mannequin::expected_joints() {
        let j = r.skeleton.find(name).unwrap();
        assert!(r.skeleton.joints[j].position.distance(at) < 0.01, "{name}");
    }
}

#[test]
fn rigging_names_its_steps_in_order_and_gives_the_same_rig() {
    let bytes = actorkit::mannequin::tds_bytes();
    let model = import(Format::Tds, &bytes, &|_| None).unwrap();
    let mut steps = Vec::new();
    let r = actorkit::rig::rig_reporting(model, &RigOptions::default(), &mut |s| steps.push(s.to_string())).unwrap();
    assert_eq!(steps, ["loops", "contacts", "anatomy"]);
    assert_eq!(r.skeleton, rigged().skeleton);
}
