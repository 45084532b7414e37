//! End-to-end rigging of real third-party models (see shared/assets/README.md).

mod common;
use actorkit::rig::anatomy::Side;
use actorkit::rig::Role;
use common::*;

fn role(r: &actorkit::Rig, part: &str) -> Role {
    r.parts.iter().find(|p| p.name == part).unwrap_or_else(|| panic!("no part {part}")).role
}

/// Every link of the file's keyframer between body parts is a joint link, and an accessory rides
/// on the part the file puts it under or on that part's own host.
fn check_file_links(r: &actorkit::Rig) -> usize {
    let mut checked = 0;
    for (i, p) in r.model.parts.iter().enumerate() {
        let Some(h) = &p.parent_hint else { continue };
        let info = &r.parts[i];
        let Some(hp) = r.parts.iter().position(|q| &q.object == h) else {
            continue;
        };
        let (mine, theirs) = (info.joint, r.parts[hp].joint);
        let ok = if info.role == Role::Accessory || r.parts[hp].role == Role::Accessory {
            mine == theirs || mine.and_then(|j| r.skeleton.joints[j].parent) == theirs
        } else {
            mine.and_then(|j| r.skeleton.joints[j].parent) == theirs
        };
        assert!(ok, "file link {} → {h} not found", p.name);
        checked += 1;
    }
    checked
}

#[test]
fn knight_closed_boxes_join_by_contact_and_floor_is_scenery() {
    for file in ["3ds/knight.prj", "3ds/knight.3ds"] {
        let Some(r) = rig_asset(file) else { return };
        assert_eq!(role(&r, "FLOOR"), Role::Scenery, "{file}");
        assert_eq!(check_file_links(&r), 10, "{file}: the keyframer has 10 parent links");
        assert_eq!(r.parts[r.skeleton.joints[0].part].name, "Uppertorso");
        assert!(r.humanoid);
        assert_eq!(role(&r, "glasses01"), Role::Accessory);
        // Legs hang from the waist; the arms' second chunk is an elbow.
        assert_eq!(parent_part(&r, "upper leg").as_deref(), Some("guts"));
        let elbow = r.skeleton.joints[joint_of(&r, "lower arm").unwrap()].kind;
        assert_eq!(elbow, actorkit::rig::anatomy::JointKind::Elbow);
        // 3DS front (−Y) is +Z after import: the glasses sit in front of the head.
        let head = r.parts.iter().find(|p| p.name == "Head").unwrap().centre;
        let glasses = r.parts.iter().find(|p| p.name == "glasses01").unwrap().centre;
        assert!(glasses.z > head.z, "{file}: the face looks to +Z");
        assert_eq!(r.skeleton.joints.len(), 11);
    }
}

#[test]
fn robot_arm_is_a_chain_from_its_base() {
    let Some(r) = rig_asset("3ds/robot_arm.3ds") else {
        return;
    };
    assert_eq!(role(&r, "Floor"), Role::Scenery);
    assert!(r.model.notes.iter().any(|n| n.contains("camera")), "{:?}", r.model.notes);
    let chain = ["Base", "V-Shaft", "Hinge", "H-Arm", "H-Shaft", "Hand", "Box"];
    assert_eq!(r.parts[r.skeleton.joints[0].part].name, "Base");
    for w in chain.windows(2) {
        assert_eq!(parent_part(&r, w[1]).as_deref(), Some(w[0]), "{} should hang from {}", w[1], w[0]);
    }
    assert!(!r.humanoid);
    assert_eq!(check_file_links(&r), 6);
}

fn check_spider(file: &str) {
    let Some(r) = rig_asset(file) else { return };
    // A whole leg standing on the ground is cut at its knee: the first piece hangs from the body.
    let leg_parts: Vec<_> = r.parts.iter().filter(|p| p.object.starts_with("Bein")).collect();
    let on_body = |p: &&actorkit::rig::PartInfo| {
        let j = &r.skeleton.joints[p.joint.unwrap()];
        !r.parts[r.skeleton.joints[j.parent.unwrap()].part].object.starts_with("Bein")
    };
    let legs: Vec<_> = leg_parts.iter().copied().filter(on_body).collect();
    assert_eq!(legs.len(), 8, "{file}");
    assert_eq!(leg_parts.len(), 8 + r.legs.len(), "{file}: one knee piece per standing leg");
    for leg in &legs {
        assert_eq!(leg.role, Role::Body, "{file}: {}", leg.name);
        let j = &r.skeleton.joints[leg.joint.unwrap()];
        // A leg hangs from the body (cephalothorax or sternum) where it meets it.
        let parent = &r.parts[r.skeleton.joints[j.parent.unwrap()].part].object;
        assert!(parent.starts_with("OK") || parent.starts_with("Brust"), "{file}: {} hangs from {parent}", leg.name);
        // Sides: the legs named Li on one side, Re on the other. A standing leg's side is its
        // place on the body turned to face +Z (the model names them as seen from the front),
        // another's (the 3DS file lies on its side) comes from its name.
        let standing = r.legs.iter().any(|l| l[0] == leg.joint.unwrap());
        let named = if leg.object.contains("Li") { Side::Left } else { Side::Right };
        let want = match (standing, named) {
            (false, s) => s,
            (true, Side::Left) => Side::Right,
            (true, _) => Side::Left,
        };
        if r.body_plan == actorkit::rig::BodyPlan::Octopod || !standing {
            assert_eq!(j.side, want, "{file}: {}", leg.name);
        }
        if standing {
            let root = r.skeleton.joints[0].position;
            assert_eq!(j.side == Side::Left, j.position.x > root.x, "{file}: {} left is +X", leg.name);
        }
        // The joint is on the leg's surface near the body, not at its far end.
        let body = r.parts[r.skeleton.joints[0].part].centre;
        assert!(j.position.distance(body) < leg.centre.distance(body) + 1.0, "{file}: {}", leg.name);
    }
    for acc in ["Auge", "Duplicate05", "Zahn", "Zahn2", "klZahn", "klZahn2"] {
        let p = r
            .parts
            .iter()
            .find(|p| p.object.starts_with(acc) && p.object[acc.len()..].starts_with(['_', '\0']) || p.object == acc)
            .unwrap();
        assert_eq!(p.role, Role::Accessory, "{file}: {}", p.name);
    }
}

#[test]
fn spider_obj_legs_sides_and_accessories() {
    check_spider("obj/spider.obj");
}

#[test]
fn spider_3ds_legs_sides_and_accessories() {
    check_spider("3ds/spider.3ds");
}

#[test]
fn ant_has_eight_limbs_on_one_body() {
    let Some(r) = rig_asset("3ds/ant.3ds") else {
        return;
    };
    assert_eq!(r.parts[r.skeleton.joints[0].part].name, "mesh01");
    let limbs: Vec<_> = r.skeleton.joints.iter().filter(|j| j.parent == Some(0)).collect();
    assert_eq!(limbs.len(), 8);
    // The six legs, each cut at an inferred knee, and the two antennae.
    assert_eq!(r.skeleton.joints.len(), 9 + 6);
    assert_eq!(r.skeleton.joints.iter().filter(|j| j.found_by == actorkit::rig::FoundBy::Inferred).count(), 6);
}
