//! Joints inferred inside whole-limb chunks: a blocky humanoid whose legs and arms are one box
//! each gets knees, ankles, elbows and wrists, and walks.

use actorkit::geom::box_mesh;
use actorkit::model::{Model, Part};
use actorkit::motion::{bake, gait, humanoid::Humanoid, measure};
use actorkit::rig::anatomy::JointKind;
use actorkit::rig::{rig, FoundBy, Rig};
use glam::Vec3;

fn part(name: &str, min: [f32; 3], max: [f32; 3]) -> Part {
    let (positions, triangles) = box_mesh(Vec3::from(min), Vec3::from(max));
    Part { name: name.into(), object: name.into(), positions, triangles, ..Default::default() }
}

/// 1.75 m tall: torso, head, whole legs from the hips (0.92 m) to the ground, T-pose whole arms.
fn blocky() -> Model {
    let parts = vec![
        part("torso", [-0.2, 0.9, -0.1], [0.2, 1.5, 0.1]),
        part("head", [-0.1, 1.5, -0.1], [0.1, 1.75, 0.1]),
        part("leg-a", [0.03, 0.0, -0.08], [0.17, 0.92, 0.08]),
        part("leg-b", [-0.17, 0.0, -0.08], [-0.03, 0.92, 0.08]),
        part("arm-a", [0.19, 1.35, -0.05], [0.85, 1.45, 0.05]),
        part("arm-b", [-0.85, 1.35, -0.05], [-0.19, 1.45, 0.05]),
    ];
    Model { parts, notes: vec![] }
}

fn joint<'a>(r: &'a Rig, name: &str) -> &'a actorkit::rig::Joint {
    let i = r.skeleton.find(name).unwrap_or_else(|| panic!("no joint {name}"));
    &r.skeleton.joints[i]
}

#[test]
fn whole_legs_and_arms_get_knees_ankles_elbows_and_wrists_at_human_proportions() {
    let r = rig(&blocky(), &Default::default()).unwrap();
    assert!(r.humanoid);
    for side in ["l", "r"] {
        let hip = joint(&r, &format!("hip_{side}"));
        let knee = joint(&r, &format!("knee_{side}"));
        let ankle = joint(&r, &format!("ankle_{side}"));
        assert_eq!((knee.kind, knee.found_by), (JointKind::Knee, FoundBy::Inferred));
        assert_eq!((ankle.kind, ankle.found_by), (JointKind::Ankle, FoundBy::Inferred));
        // No foot stands out of the column: the ankle at the human foot height (44 of 878 mm of
        // leg below the hip), the knee at 465 / (465 + 369) of the way from hip to ankle.
        let want_ankle = hip.position.y * 44.0 / 878.0;
        assert!((ankle.position.y - want_ankle).abs() < 1e-3, "{side}: ankle {} want {want_ankle}", ankle.position);
        let want_knee = hip.position.y + (ankle.position.y - hip.position.y) * 465.0 / 834.0;
        assert!((knee.position.y - want_knee).abs() < 1e-3, "{side}: knee {} want {want_knee}", knee.position);
        // A straight leg stands straight: no bend, no askew at the knee.
        assert!(knee.rest.bend.abs() < 0.5f32.to_radians() && knee.rest.askew.abs() < 0.5f32.to_radians(), "{knee:?}");
        let shoulder = joint(&r, &format!("shoulder_{side}"));
        let elbow = joint(&r, &format!("elbow_{side}"));
        let wrist = joint(&r, &format!("wrist_{side}"));
        assert_eq!((elbow.found_by, wrist.found_by), (FoundBy::Inferred, FoundBy::Inferred));
        // Elbow and wrist at 313 and 550 of 733 mm from the shoulder to the tip.
        let tip = 0.85 * shoulder.position.x.signum();
        let reach = tip - shoulder.position.x;
        let at = |j: &actorkit::rig::Joint| (j.position.x - shoulder.position.x) / reach;
        assert!((at(elbow) - 313.0 / 733.0).abs() < 0.01, "{side}: elbow at {}", at(elbow));
        assert!((at(wrist) - 550.0 / 733.0).abs() < 0.01, "{side}: wrist at {}", at(wrist));
    }
    // Each limb box became three pieces of the same object; the torso and head stay whole.
    assert_eq!(r.model.parts.len(), 6 + 4 * 2);
    assert_eq!(r.model.parts.iter().filter(|p| p.object == "leg-a").count(), 3);
    assert!(r.warnings.iter().all(|w| !w.contains("knee") && !w.contains("elbow")), "{:?}", r.warnings);
}

#[test]
fn a_blocky_humanoid_with_whole_legs_walks_without_slipping() {
    let r = rig(&blocky(), &Default::default()).unwrap();
    let h = Humanoid::new(&r).expect("legs with knees");
    let clip = gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()).unwrap();
    let b = bake::bake(&h.body, Some(&h), &clip);
    let m = measure::measure(&measure::track(&h, &b));
    assert!(m.max_slip_cm <= 1.0, "slip {} cm", m.max_slip_cm);
    assert!(m.stances >= 6, "{} stances", m.stances);
    assert!(m.speed_mps > 0.5, "{} m/s", m.speed_mps);
    assert_eq!(measure::violations(&h.body, &b.poses), 0);
}

#[test]
fn limbs_that_have_their_joints_are_not_cut() {
    // The default mannequin has a chunk per segment: nothing is inferred.
    let bytes = actorkit::mannequin::tds_bytes();
    let model = actorkit::import::import(actorkit::import::Format::Tds, &bytes, &|_| None).unwrap();
    let r = rig(&model, &Default::default()).unwrap();
    assert!(r.skeleton.joints.iter().all(|j| j.found_by != FoundBy::Inferred));
    assert_eq!(r.model.parts.len(), model.parts.len());
}

/// A closed cylinder along Y at (x, z): `rings` rings of `n` sides, capped, wound outward.
fn cylinder(name: &str, x: f32, z: f32, r: f32, y0: f32, y1: f32, n: u32, rings: u32) -> Part {
    let mut positions = Vec::new();
    for k in 0..rings {
        let y = y0 + (y1 - y0) * k as f32 / (rings - 1) as f32;
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            positions.push(Vec3::new(x + r * a.cos(), y, z + r * a.sin()));
        }
    }
    let (bottom, top) = (positions.len() as u32, positions.len() as u32 + 1);
    positions.push(Vec3::new(x, y0, z));
    positions.push(Vec3::new(x, y1, z));
    let mut triangles = Vec::new();
    for k in 0..rings - 1 {
        for i in 0..n {
            let (a, b) = (k * n + i, k * n + (i + 1) % n);
            let (c, d) = (a + n, b + n);
            triangles.push([a, c, b]);
            triangles.push([b, c, d]);
        }
    }
    for i in 0..n {
        let (a, b) = (i, (i + 1) % n);
        triangles.push([bottom, a, b]);
        let (c, d) = ((rings - 1) * n + i, (rings - 1) * n + (i + 1) % n);
        triangles.push([top, d, c]);
    }
    Part { name: name.into(), object: name.into(), positions, triangles, ..Default::default() }
}

/// Signed volume of a closed surface made of several parts' posed vertices.
fn volume(pieces: &[(Vec<Vec3>, &[[u32; 3]])]) -> f64 {
    pieces
        .iter()
        .flat_map(|(p, t)| t.iter().map(move |tri| tri.map(|i| p[i as usize].as_dvec3())))
        .map(|[a, b, c]| a.dot(b.cross(c)) / 6.0)
        .sum()
}

#[test]
fn a_cylinder_leg_bent_ninety_degrees_at_its_inferred_knee_keeps_its_volume_and_no_triangle_flips() {
    let mut model = blocky();
    model.parts.retain(|p| !p.name.starts_with("leg"));
    model.parts.push(cylinder("leg-a", 0.1, 0.0, 0.07, 0.0, 0.92, 24, 47));
    model.parts.push(cylinder("leg-b", -0.1, 0.0, 0.07, 0.0, 0.92, 24, 47));
    let r = rig(&model, &Default::default()).unwrap();
    let knee = r.skeleton.find("knee_l").expect("an inferred knee");
    assert_eq!(r.skeleton.joints[knee].found_by, FoundBy::Inferred);
    let leg = r.parts[r.skeleton.find("hip_l").map(|h| r.skeleton.joints[h].part).unwrap()].object.clone();
    let pieces: Vec<usize> = (0..r.parts.len()).filter(|&i| r.parts[i].object == leg).collect();
    assert_eq!(pieces.len(), 3, "thigh, shank and foot");
    // The pieces near the knee are smooth-skinned, with weights summing to 1.
    for &i in &pieces {
        let w = actorkit::rig::skin::part_weights(&r, i).expect("smooth");
        assert!(w.iter().all(|x| (x.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5));
        assert!(w.iter().any(|x| x.weights[1] > 0.2), "part {} blends two joints somewhere", r.parts[i].name);
    }
    let body = actorkit::pose::Body::new(&r);
    let mut pose = body.rest_pose();
    let rest_t = body.fk(&pose);
    pose.angles[knee].bend += 90f32.to_radians();
    let bent_t = body.fk(&pose);
    let posed = |t: &[actorkit::pose::Transform]| -> Vec<(Vec<Vec3>, &[[u32; 3]])> {
        pieces
            .iter()
            .map(|&i| (actorkit::pose::deform(&r, i, t, &body.bind), r.model.parts[i].triangles.as_slice()))
            .collect()
    };
    let (v0, v1) = (volume(&posed(&rest_t)), volume(&posed(&bent_t)));
    let want = std::f64::consts::PI * 0.07f64.powi(2) * 0.92;
    assert!((v0 / want - 1.0).abs() < 0.02, "rest volume {v0} vs the cylinder's {want}");
    assert!((v1 / v0 - 1.0).abs() < 0.10, "bent volume {v1} vs rest {v0}");
    // No triangle turns over: each keeps facing the way its dominant joint turns it.
    let mut flipped = 0;
    for (k, &i) in pieces.iter().enumerate() {
        let w = actorkit::rig::skin::part_weights(&r, i).unwrap();
        let (rest, bent) = (&posed(&rest_t)[k].0, &posed(&bent_t)[k].0);
        for t in &r.model.parts[i].triangles {
            let n = |p: &[Vec3]| {
                let [a, b, c] = t.map(|v| p[v as usize]);
                (b - a).cross(c - a)
            };
            let turn = bent_t[w[t[0] as usize].joints[0] as usize].rot;
            if n(bent).dot(turn * n(rest)) < 0.0 {
                flipped += 1;
            }
        }
    }
    assert_eq!(flipped, 0, "inverted triangles");
    // The knee really bent: the ankle moved behind the knee.
    let ankle = r.skeleton.find("ankle_l").unwrap();
    assert!(bent_t[ankle].pos.z < bent_t[knee].pos.z - 0.2, "{} vs {}", bent_t[ankle].pos, bent_t[knee].pos);
}
