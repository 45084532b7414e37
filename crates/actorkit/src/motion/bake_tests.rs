//! Known answers for the foot locking ([`FootLock`]) on the bundled mannequin.

use super::*;
use crate::motion::humanoid::clear_foot;

fn mannequin() -> Humanoid {
    let m = crate::import::import(crate::import::Format::Tds, &crate::mannequin::tds_bytes(), &|_| None).unwrap();
    Humanoid::new(&crate::rig::rig(&m, &Default::default()).unwrap()).unwrap()
}

fn lowest(h: &Humanoid, pose: &Pose, k: usize) -> f32 {
    let s = h.soles(pose)[k];
    s[0].y.min(s[1].y) - h.ground
}

#[test]
fn a_planted_foot_stays_where_it_came_down_while_the_body_moves_over_it() {
    let h = mannequin();
    let mut lock = FootLock::new(30.0);
    let rest = h.body.rest_pose();
    let mut first = rest.clone();
    lock.hold(&h, &mut first, [true, true]);
    let down = h.soles(&first);
    // The keys carry the whole body 1 cm forward a frame for 3 frames: the legs take it up.
    for f in 1..=3 {
        let mut pose = rest.clone();
        pose.root.z += 0.01 * f as f32;
        lock.hold(&h, &mut pose, [true, true]);
        let now = h.soles(&pose);
        for k in 0..2 {
            for i in 0..2 {
                assert!(
                    now[k][i].distance(down[k][i]) < 1e-3,
                    "frame {f}, foot {k}: {} from {}",
                    now[k][i],
                    down[k][i]
                );
            }
        }
        assert!((pose.root.z - 0.01 * f as f32).abs() < 1e-6, "the root goes where the keys put it");
    }
}

#[test]
fn a_swinging_foot_that_skims_the_ground_is_lifted_just_clear() {
    let h = mannequin();
    let mut lock = FootLock::new(30.0);
    let mut pose = h.body.rest_pose();
    lock.hold(&h, &mut pose, [true, true]);
    // Foot 1 swings but its keys leave it on the ground: lifted to the swing clearance.
    let mut pose = h.body.rest_pose();
    lock.hold(&h, &mut pose, [true, false]);
    let clear = swing_clearance(h.leg_length);
    assert!((lowest(&h, &pose, 1) - clear).abs() < 1e-3, "{} m up, want {clear}", lowest(&h, &pose, 1));
    assert!(lowest(&h, &pose, 0).abs() < 1e-3, "the planted foot stays down");
    // Keyed well up, it is left where the keys put it.
    let mut up = h.body.rest_pose();
    clear_foot(&h, &mut up, 1, h.ground, 0.1);
    let keyed = lowest(&h, &up, 1);
    lock.hold(&h, &mut up, [true, false]);
    assert!((lowest(&h, &up, 1) - keyed).abs() < 1e-4);
}

#[test]
fn a_foot_that_must_let_go_while_the_other_lands_has_the_other_set_down_first() {
    let h = mannequin();
    let mut lock = FootLock::new(30.0);
    // Foot 0 planted; foot 1 coming down, keyed 2 cm over the ground and still.
    let mut landing = h.body.rest_pose();
    clear_foot(&h, &mut landing, 1, h.ground, 0.02);
    for _ in 0..2 {
        let mut pose = landing.clone();
        lock.hold(&h, &mut pose, [true, false]);
    }
    // The body turns 150° about foot 1 in one frame: foot 0 cannot follow (out of its leg's
    // reach), so it lets go, and foot 1, about to land, is set down on the ground first.
    let s = h.soles(&landing)[1];
    let about = (s[0] + s[1]) * 0.5;
    let mut pose = landing.clone();
    pose.root -= about.with_y(0.0);
    let mut pose = crate::scene::animate::turned(&h, pose, 150.0);
    pose.root += about.with_y(0.0);
    lock.hold(&h, &mut pose, [true, false]);
    assert!(
        lowest(&h, &pose, 1).abs() < 2e-3,
        "foot 1 down: {} m (foot 0 {} m, released {:?})",
        lowest(&h, &pose, 1),
        lowest(&h, &pose, 0),
        lock.released
    );
    assert!(lowest(&h, &pose, 0) > 0.02, "foot 0 let go: {} m", lowest(&h, &pose, 0));
}
