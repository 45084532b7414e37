//! Rig known answers on tiny models built here.

use actorkit::model::{Model, Part};
use actorkit::rig::{rig, FoundBy};
use glam::Vec3;

fn part(name: &str, (positions, triangles): (Vec<Vec3>, Vec<[u32; 3]>)) -> Part {
    Part { name: name.into(), object: name.into(), positions, triangles, ..Default::default() }
}

/// An open tube of `n` sides along Y from y0 to y1, radius r, centred on (x, z).
fn tube(n: u32, r: f32, y0: f32, y1: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for y in [y0, y1] {
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            p.push(Vec3::new(r * a.cos(), y, r * a.sin()));
        }
    }
    let t = (0..n).flat_map(|i| [[i, (i + 1) % n, n + (i + 1) % n], [i, n + (i + 1) % n, n + i]]).collect();
    (p, t)
}

use actorkit::geom::box_mesh as cube;

#[test]
fn two_tubes_sharing_a_ring_meet_at_its_centre() {
    let model = Model {
        parts: vec![part("upper", tube(24, 0.1, 1.0, 2.0)), part("lower", tube(24, 0.1, 0.0, 1.0))],
        notes: vec![],
    };
    let r = rig(&model, &Default::default()).unwrap();
    assert_eq!(r.skeleton.joints.len(), 2, "a root and one joint");
    let j = &r.skeleton.joints[1];
    assert_eq!(j.found_by, FoundBy::Boundary);
    assert!(j.position.distance(Vec3::new(0.0, 1.0, 0.0)) < 1e-5, "{}", j.position);
    assert_eq!(r.parts.iter().map(|p| p.open_loops).collect::<Vec<_>>(), vec![2, 2]);
}

#[test]
fn a_closed_box_on_another_meets_it_at_the_contact_centre() {
    // A 1 m block and a 0.4 m block standing on it, off centre: they touch over x 0.5..0.9,
    // z 0.2..0.6 at y = 1.
    let model = Model {
        parts: vec![
            part("base", cube(Vec3::ZERO, Vec3::ONE)),
            part("top", cube(Vec3::new(0.5, 1.0, 0.2), Vec3::new(0.9, 1.4, 0.6))),
        ],
        notes: vec![],
    };
    let r = rig(&model, &Default::default()).unwrap();
    assert_eq!(r.skeleton.joints.len(), 2);
    let j = &r.skeleton.joints[1];
    assert_eq!(j.found_by, FoundBy::Contact);
    assert_eq!(r.parts[j.part].name, "top");
    assert!(j.position.distance(Vec3::new(0.7, 1.0, 0.4)) < 0.01, "{}", j.position);
}

#[test]
fn a_floor_far_wider_than_the_body_is_scenery() {
    let floor = (
        vec![
            Vec3::new(-20.0, 0.0, -20.0),
            Vec3::new(20.0, 0.0, -20.0),
            Vec3::new(20.0, 0.0, 20.0),
            Vec3::new(-20.0, 0.0, 20.0),
        ],
        vec![[0, 2, 1], [0, 3, 2]],
    );
    let model = Model {
        parts: vec![
            part("upper", tube(24, 0.1, 1.0, 2.0)),
            part("lower", tube(24, 0.1, 0.0, 1.0)),
            part("floor", floor),
        ],
        notes: vec![],
    };
    let r = rig(&model, &Default::default()).unwrap();
    assert_eq!(r.parts[2].role, actorkit::rig::Role::Scenery);
    assert_eq!(r.parts[2].joint, None);
    assert!((r.height - 2.0).abs() < 1e-6, "the floor does not count in the height");
}
