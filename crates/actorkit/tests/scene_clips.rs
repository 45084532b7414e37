//! A captured clip in a scene (`"clips"` and `"action": "clip:NAME"`): the CMU walk of
//! ../shared/assets retargeted onto the default actor and played along a segment or in place,
//! between synthesised gaits, the feet held, within the limits.

mod common;
use actorkit::import::{bvh, import, Format};
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::measure::{measure, track, violations};
use actorkit::scene::format::parse;
use actorkit::scene::stage::{stage_with, Cast, Loaders, Staged};

const CAPTURE: &str = "motion/cmu_07_02_walk.bvh";

fn scene(path: &str) -> String {
    format!(
        r#"{{"version": 1, "clips": {{"cmu": "cmu_07_02_walk.bvh"}},
        "actors": [{{"name": "A", "model": "mannequin.3ds", "path": [{path}]}}]}}"#
    )
}

/// Stages a scene whose one model is the default actor and whose one clip is the CMU walk.
fn staged(text: &str, cast: &mut Cast) -> actorkit::Result<Staged> {
    let capture = common::asset(CAPTURE).expect("checked by the caller");
    let mut model =
        |_: &str| import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).map_err(|e| e.to_string());
    let mut capture = |_: &str| bvh::read(&capture).map_err(|e| e.to_string());
    stage_with(parse(text)?, cast, Loaders { model: &mut model, capture: &mut capture })
}

fn humanoid(cast: &Cast) -> Humanoid {
    Humanoid::new(&cast.members[0].rig).unwrap()
}

#[test]
fn a_captured_walk_plays_along_a_segment_between_synthesised_gaits() {
    if common::asset(CAPTURE).is_none() {
        return;
    }
    let mut cast = Cast::default();
    let text = scene(
        r#"{"at": [0, 0]}, {"at": [0, 3], "action": "walk", "frames": 90},
           {"at": [0, 6], "action": "clip:cmu"}, {"at": [0, 6], "action": "stand", "frames": 30}"#,
    );
    let st = staged(&text, &mut cast).unwrap();
    // The clip lasts as long as the capture (163 frames at 60 fps after its T-pose): 2.73 s.
    let seg = &st.schedules[0].segments[1];
    assert_eq!(seg.clip, Some(0));
    assert!((seg.end - seg.start - 2.7).abs() < 0.05, "{} s", seg.end - seg.start);
    let json = st.schedule_json();
    assert_eq!(json["actors"][0]["points"][1]["action"], "clip:cmu");
    let b = &st.bodies(&mut cast, 30.0).unwrap()[0];
    let h = humanoid(&cast);
    assert_eq!(violations(&h.body, &b.poses), 0);
    let m = measure(&track(&h, b));
    assert!(m.max_slip_cm <= 1.0, "slip {} cm {:?}", m.max_slip_cm, m.slip_cm);
    // Along the segment: from (0, 3) to (0, 6), the capture's 3.8 m of travel stretched to 3 m.
    let root_z = |t: f32| b.poses[(t * 30.0).round() as usize].root.z;
    assert!(
        (root_z(3.0) - 3.0).abs() < 0.1 && (root_z(seg.end) - 6.0).abs() < 0.1,
        "{} → {}",
        root_z(3.0),
        root_z(seg.end)
    );
    // It moves as captured: the knee bends as the capture's (its peak ≈ 73°), more than standing.
    let knee = h.legs[0].knee;
    let peak = (90..(seg.end * 30.0) as usize).map(|f| b.poses[f].angles[knee].bend.to_degrees()).fold(0.0, f32::max);
    println!(
        "along: slip {:.2} cm, z {:.2} → {:.2}, knee peak {peak:.1}°",
        m.max_slip_cm,
        root_z(3.0),
        root_z(seg.end)
    );
    assert!((55.0..90.0).contains(&peak), "knee peak {peak}° in the clip");
}

#[test]
fn a_clip_in_place_keeps_its_own_travel_turned_to_the_actor() {
    if common::asset(CAPTURE).is_none() {
        return;
    }
    let mut cast = Cast::default();
    // Facing +X after walking there, the capture (which walks forward) plays on the spot: it
    // goes its own way, turned to +X.
    let text = scene(
        r#"{"at": [0, 0]}, {"at": [3, 0], "action": "walk", "frames": 90}, {"at": [3, 0], "action": "clip:cmu", "frames": 60}"#,
    );
    let st = staged(&text, &mut cast).unwrap();
    let b = &st.bodies(&mut cast, 30.0).unwrap()[0];
    let h = humanoid(&cast);
    assert_eq!(violations(&h.body, &b.poses), 0);
    let end = b.poses.last().unwrap().root;
    let m = measure(&track(&h, b));
    println!("in place: ends at {end}, slip {:.2} cm", m.max_slip_cm);
    assert!(m.max_slip_cm <= 1.0, "slip {} cm {:?}", m.max_slip_cm, m.slip_cm);
    assert!(end.x > 3.5 && end.z.abs() < 0.5, "ends at {end}");
}

#[test]
fn a_clip_that_is_not_there_or_not_for_this_body_is_one_clear_error() {
    if common::asset(CAPTURE).is_none() {
        return;
    }
    let e = parse(&scene(r#"{"at": [0, 0]}, {"at": [0, 3], "action": "clip:fall"}"#)).unwrap_err().to_string();
    assert!(e.contains("actors[0].path[1].action") && e.contains("no clip \"fall\"") && e.contains("cmu"), "{e}");
    let e = parse(&scene(r#"{"at": [0, 0]}, {"at": [0, 3], "action": "crawl", "frames": 9}"#)).unwrap_err().to_string();
    assert!(e.contains("unknown variant `crawl`") && e.contains("clip:NAME"), "{e}");
    // A capture that does not read: the clip's name and the reader's message.
    let mut cast = Cast::default();
    let mut model =
        |_: &str| import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).map_err(|e| e.to_string());
    let mut capture = |f: &str| bvh::read(b"HIERARCHY\nROOT").map_err(|e| format!("{f}: {e}"));
    let text = scene(r#"{"at": [0, 0]}, {"at": [0, 3], "action": "clip:cmu"}"#);
    let Err(e) = stage_with(parse(&text).unwrap(), &mut cast, Loaders { model: &mut model, capture: &mut capture })
    else {
        panic!("a broken capture staged")
    };
    let e = e.to_string();
    assert!(e.contains("clips.cmu") && e.contains("cmu_07_02_walk.bvh"), "{e}");
}
