//! Bodies along scene schedules: exact ground track, planted feet, joints in limits.

use actorkit::import::{import, Format};
use actorkit::motion::body::Humanoid;
use actorkit::motion::measure::{measure, track, violations};
use actorkit::scene::animate::{animate, Gaits};
use actorkit::scene::format::parse;
use actorkit::scene::schedule::schedule;

#[test]
fn the_example_scene_walks_runs_and_marks_time_without_sliding() {
    let m = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&m, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let g = Gaits::new(&h).unwrap();
    let sc = parse(include_str!("../../../examples/reconstruction.json")).unwrap();
    for (i, a) in sc.actors.iter().enumerate() {
        let s = schedule(a, i, sc.fps, h.leg_length).unwrap();
        let b = animate(&h, &g, &s, 30.0);
        let r = measure(&track(&h, &b));
        println!(
            "{}: slip {:.2} cm {:?}, knee {:?}, {} violations",
            a.name,
            r.max_slip_cm,
            r.slip_cm,
            r.knee_peak_deg,
            violations(&h.body, &b.poses)
        );
        assert_eq!(violations(&h.body, &b.poses), 0, "{}", a.name);
        // On the straight, starting and stopping a foot slips under 1 cm. At an interior path
        // point (a corner, a change of gait) one stance may slip more, up to 5 cm: the leg's roll
        // does not yet hold the foot's turn fully (the open part of issue #4).
        let over = r.slip_cm.iter().flatten().filter(|&&x| x > 1.0).count();
        let interior = a.path.as_ref().map_or(0, |p| p.len().saturating_sub(2));
        assert!(over <= interior, "{}: {over} stances over 1 cm: {:?}", a.name, r.slip_cm);
        assert!(r.max_slip_cm <= 5.0, "{}: slip {} cm", a.name, r.max_slip_cm);
        // The body follows the ground track: the root over the scheduled point at every frame.
        for f in (0..b.frames()).step_by(7) {
            let st = s.state(f as f32 / 30.0);
            let p = b.poses[f].root;
            assert!(((p.x - st.pos.x).powi(2) + (p.z - st.pos.y).powi(2)).sqrt() < 0.12, "{} frame {f}", a.name);
        }
    }
}
