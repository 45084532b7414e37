//! Known answers for the motion stages on the default mannequin: the two-bone leg solver, the
//! foot lock, the bake's root travel from a planted foot, and a blend.

use actorkit::clip::{Clip, Feet, Key};
use actorkit::motion::bake::{bake, lock_feet};
use actorkit::motion::edit;
use actorkit::motion::humanoid::{set_foot, solve_leg, Humanoid};
use actorkit::pose::Pose;
use glam::Vec3;

fn mannequin() -> Humanoid {
    let model =
        actorkit::import::import(actorkit::import::Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    Humanoid::new(&actorkit::rig::rig(&model, &Default::default()).unwrap()).unwrap()
}

fn ankle_at(h: &Humanoid, pose: &Pose, k: usize) -> Vec3 {
    h.body.fk(pose)[h.legs[k].ankle.unwrap()].pos
}

#[test]
fn the_leg_solver_reaches_a_target_with_the_knee_the_law_of_cosines_gives() {
    let h = mannequin();
    let leg = h.legs[0].clone();
    let rest = h.body.rest_pose();
    let hip = h.body.fk(&rest)[leg.hip].pos;
    let (l1, l2) = (leg.thigh, leg.shank);
    // Straight below the hip at 90 % of the leg's reach, then 30 cm ahead of that.
    for target in [hip - Vec3::Y * 0.9 * (l1 + l2), hip + Vec3::new(0.0, -0.75, 0.3)] {
        let mut pose = rest.clone();
        solve_leg(&h, &mut pose, &leg, target);
        let got = ankle_at(&h, &pose, 0);
        assert!(got.distance(target) < 1e-3, "ankle at {got}, target {target}");
        let d = target.distance(hip);
        let want = std::f32::consts::PI - ((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2)).acos();
        let bend = pose.angles[leg.knee].bend;
        assert!((bend - want).abs() < 0.5f32.to_radians(), "knee {}° want {}°", bend.to_degrees(), want.to_degrees());
        // The knee bends forward of the hip-ankle line (a person's, not a bird's).
        let knee = h.body.fk(&pose)[leg.knee].pos;
        let line = (target - hip).normalize();
        let off = (knee - hip) - line * (knee - hip).dot(line);
        assert!(off.z > 0.0, "knee ahead of the line: {off}");
    }
    // Out of reach: the leg straightens toward the target.
    let mut pose = rest.clone();
    solve_leg(&h, &mut pose, &leg, hip - Vec3::Y * 3.0 * (l1 + l2));
    assert!(pose.angles[leg.knee].bend.to_degrees() < 2.0, "{}", pose.angles[leg.knee].bend.to_degrees());
}

#[test]
fn the_foot_lock_holds_planted_feet_where_they_landed_while_the_body_moves_on() {
    let h = mannequin();
    // Knees a little bent (the hips 4 cm lower), feet where they stand.
    let mut stand = h.body.rest_pose();
    let feet = [0, 1].map(|k| ankle_at(&h, &stand, k));
    stand.root.y -= 0.04;
    for k in 0..2 {
        solve_leg(&h, &mut stand, &h.legs[k].clone(), feet[k]);
    }
    let start = h.soles(&stand);
    // The body drifts forward 3 mm a frame with the legs as they were: the feet would slide 3 cm.
    let mut poses: Vec<Pose> = (0..11)
        .map(|f| {
            let mut p = stand.clone();
            p.root.z += 0.003 * f as f32;
            p
        })
        .collect();
    let contact = vec![Feet::all(2); poses.len()];
    lock_feet(&h, &mut poses, &contact, 30.0);
    for p in &poses {
        let now = h.soles(p);
        for k in 0..2 {
            for i in 0..2 {
                let d = Vec3::new(now[k][i].x - start[k][i].x, 0.0, now[k][i].z - start[k][i].z).length();
                assert!(d < 1e-3, "foot {k} point {i} slid {d} m");
            }
        }
    }
    assert!((poses[10].root.z - stand.root.z - 0.03).abs() < 1e-6, "the body still moved on");
}

#[test]
fn the_bake_moves_the_root_by_what_the_planted_foot_moves_back() {
    let h = mannequin();
    let leg = h.legs[0].clone();
    // Two keys, left foot down throughout: the left thigh swings back 20°, carrying the body
    // forward over the planted foot.
    let mut a = h.body.rest_pose();
    let mut b = a.clone();
    a.angles[leg.hip].bend += 10f32.to_radians();
    b.angles[leg.hip].bend -= 10f32.to_radians();
    // The foot flat in both keys, so heel and toe stay down together.
    set_foot(&h, &mut a, &leg, Vec3::Z);
    set_foot(&h, &mut b, &leg, Vec3::Z);
    let mut clip = Clip::new("step", 30.0);
    clip.planted = true;
    clip.keys = vec![
        Key { frame: 0, pose: a.clone(), contact: Feet::from([true, false]) },
        Key { frame: 10, pose: b.clone(), contact: Feet::from([true, false]) },
    ];
    let baked = bake(&h.body, Some(&h), &clip);
    // With the root held still, the left heel moves back by this much between the keys.
    let heel = |p: &Pose| h.soles(p)[0][0];
    let back = heel(&b) - heel(&a);
    let moved = baked.poses[10].root - baked.poses[0].root;
    assert!(back.z < -0.05, "the heel moves back {back}");
    let sole = h.soles(&b)[0];
    assert!((sole[0].y - sole[1].y).abs() < 1e-3, "a flat foot: {sole:?}");
    assert!((moved.z + back.z).abs() < 2e-3, "root moved {moved}, the heel moved back {back}");
    assert!(moved.x.abs() < 2e-3);
}

#[test]
fn a_blend_of_two_key_poses_is_their_weighted_mean_per_axis() {
    let h = mannequin();
    let knee = h.legs[0].knee;
    let clip = |deg: f32| {
        let mut p = h.body.rest_pose();
        p.angles[knee].bend = deg.to_radians();
        let mut c = Clip::new("c", 30.0);
        c.keys = vec![
            Key { frame: 0, pose: p.clone(), contact: Feet::NONE },
            Key { frame: 20, pose: p, contact: Feet::NONE },
        ];
        c
    };
    let (a, b) = (clip(20.0), clip(60.0));
    let mixed = edit::blend(&h.body, &[(&a, 0.25), (&b, 0.75)]).unwrap();
    for f in [0.0, 10.0, 20.0] {
        let bend = mixed.sample(&h.body, f).angles[knee].bend.to_degrees();
        assert!((bend - 50.0).abs() < 1e-3, "frame {f}: {bend}°");
    }
    assert!(edit::blend(&h.body, &[(&a, 0.5), (&b, 0.6)]).unwrap_err().to_string().contains("add up to 100 %"));
}

#[test]
fn a_toe_pointed_into_the_floor_is_tipped_back_by_the_least_angle() {
    use actorkit::motion::humanoid::tip_clear;
    let h = mannequin();
    let ankle = h.legs[0].ankle.unwrap();
    let lowest = |p: &Pose| {
        let s = h.soles(p)[0];
        s[0].y.min(s[1].y)
    };
    // Standing, the sole flat on the ground; the toe then pointed 15° down, into the floor.
    let rest = h.body.rest_pose();
    let flat = lowest(&rest);
    let mut pointed = rest.clone();
    pointed.angles[ankle].bend += 15f32.to_radians();
    assert!(lowest(&pointed) < flat - 0.02, "the toe goes {} m into the floor", flat - lowest(&pointed));
    // Back to the ground: the ankle returns to where the sole is flat, to a fraction of a degree.
    let any = [f32::NEG_INFINITY, f32::INFINITY];
    let (back, clear) = tip_clear(&h, &pointed, 0, flat - 1e-4, any);
    assert!(clear);
    let left = (back.angles[ankle].bend - rest.angles[ankle].bend).to_degrees();
    assert!(left.abs() < 0.5, "{left}° from flat");
    // Held at 5° of plantarflexion at the least: as far as that goes, and not clear.
    let floor = rest.angles[ankle].bend + 5f32.to_radians();
    let (partly, clear) = tip_clear(&h, &pointed, 0, flat - 1e-4, [floor, f32::INFINITY]);
    assert!(!clear && (partly.angles[ankle].bend - floor).abs() < 1e-4);
    assert!(lowest(&partly) > lowest(&pointed) && lowest(&partly) < flat);
    // A foot already clear is left as it is.
    let (same, clear) = tip_clear(&h, &rest, 0, flat - 0.01, any);
    assert!(clear && same == rest);
}

#[test]
fn a_foot_is_lifted_by_the_least_bend_of_hip_and_knee_the_way_asked() {
    use actorkit::motion::humanoid::bend_clear;
    let h = mannequin();
    let (hip, knee, ankle) = (h.legs[0].hip, h.legs[0].knee, h.legs[0].ankle.unwrap());
    let rest = h.body.rest_pose();
    let lowest = |p: &Pose| h.lowest_sole(p, 0);
    let (flat, height) = (lowest(&rest), lowest(&rest) + 0.03);
    // The ankle held: the knee alone (way 90°) bends by r, the hip not at all.
    let held = [rest.angles[ankle].bend; 2];
    let (r, lifted) = bend_clear(&h, &rest, 0, height, std::f32::consts::FRAC_PI_2, held, f32::INFINITY).unwrap();
    assert!(lowest(&lifted) >= height - 1e-4, "{} below {height}", lowest(&lifted));
    assert!((lifted.angles[knee].bend - rest.angles[knee].bend - r).abs() < 1e-4);
    assert!((lifted.angles[hip].bend - rest.angles[hip].bend).abs() < 1e-5);
    // The least: a degree less does not clear.
    let mut less = rest.clone();
    less.angles[knee].bend += r - 1f32.to_radians();
    assert!(lowest(&less) < height, "{}° of knee is enough", (r - 1f32.to_radians()).to_degrees());
    // The hip alone (way 0) swings the straight leg forward: 3 cm up at the sole is about
    // acos(1 − 0.03 / leg) of hip.
    let (r, by_hip) = bend_clear(&h, &rest, 0, height, 0.0, held, f32::INFINITY).unwrap();
    let expected = (1.0 - 0.03 / h.leg_length).acos();
    assert!((r - expected).abs() < 0.1, "{r} rad of hip, against about {expected}");
    assert!((by_hip.angles[knee].bend - rest.angles[knee].bend).abs() < 1e-5);
    // A metre up is out of reach of a radian's bend.
    assert!(bend_clear(&h, &rest, 0, flat + 1.0, std::f32::consts::FRAC_PI_2, held, f32::INFINITY).is_none());
    // Nor is a lift asked to cost less than it does.
    assert!(bend_clear(&h, &rest, 0, height, 0.0, held, 0.5 * r).is_none());
}

/// A walking foot hangs from its ankle as people's does (issue #13's ankle curve): from the
/// dorsiflexion its roll onto the toe leaves it in at toe-off (about 25°, the shank leaning far
/// forward over a foot pitched 21°) it turns to about neutral (−2°, toe down from square to the
/// shank) by mid-swing. It used to stay 25–35° dorsiflexed a third into the swing, level with
/// the ground, and then tip to 18° plantarflexed.
/// (The stopping step, slower and lower, is left out.)
#[test]
fn a_walking_foot_turns_to_neutral_from_its_shank_by_mid_swing() {
    use actorkit::motion::gait::{synthesize, Gait, Options};
    let h = mannequin();
    let clip = synthesize(&h, Gait::Walk, &Options { seconds: 6.0, ..Default::default() }).unwrap();
    let n = clip.keys.last().unwrap().frame as usize + 1;
    // The ankle's dorsiflexion (°): the shank's lean forward plus the sole's pitch (flat at rest).
    let ankle = |f: usize, k: usize| -> f32 {
        let pose = clip.sample(&h.body, f as f32);
        let w = h.body.fk(&pose);
        let leg = &h.legs[k];
        let shank = w[leg.knee].pos - w[leg.ankle.unwrap()].pos;
        let sole = h.sole(&pose, k);
        let d = sole[1] - sole[0];
        (shank.z.atan2(shank.y) + d.y.atan2(d.z)).to_degrees()
    };
    let (mut lift, mut early, mut middle) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..2 {
        let up: Vec<bool> = (0..n).map(|f| !clip.contact_at(f as u32).has(k)).collect();
        let swings: Vec<(usize, usize)> =
            (1..n).filter(|&f| up[f] && !up[f - 1]).map(|f| (f, (f..n).find(|&g| !up[g]).unwrap_or(n))).collect();
        for &(a, b) in &swings[..swings.len() - 1] {
            lift.push(ankle(a, k));
            for g in a..b {
                let share = (g - a) as f32 / (b - a) as f32;
                if (0.25..0.35).contains(&share) {
                    early.push(ankle(g, k));
                } else if (0.45..0.7).contains(&share) {
                    middle.push(ankle(g, k));
                }
            }
        }
    }
    println!("toe-off {lift:.1?}\nearly swing {early:.1?}\nmid-swing {middle:.1?}");
    assert!(lift.len() >= 4 && early.len() >= 4 && middle.len() >= 10, "{lift:?} {early:?} {middle:?}");
    assert!(lift.iter().all(|a| (5.0..30.0).contains(a)), "dorsiflexed at toe-off: {lift:?}");
    assert!(early.iter().all(|a| *a < 2.0), "past neutral a third into the swing: {early:?}");
    assert!(middle.iter().all(|a| (a + 2.0).abs() < 2.0), "about neutral from mid-swing: {middle:?}");
}
