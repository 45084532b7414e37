//! Animals in a scene: the dog, the spider and the ant of ../shared/assets on path points, each
//! gait within its speeds, the feet held, passing every point on its frame; the birds (bipeds) on
//! path points and under live control.

mod common;
use actorkit::import::{import, Format};
use actorkit::motion::{legged::Legged, measure, measure_legs};
use actorkit::scene::stage::{stage, Cast, Mover};
use common::*;

const SCENE: &str = r#"{
  "version": 1, "fps": 30,
  "actors": [
    { "name": "dog", "model": "corpus/kenney_cubepet_dog.glb",
      "path": [
        { "at": [0, 0] },
        { "at": [0, 3], "action": "walk", "speed": 0.7 },
        { "at": [3, 6], "action": "trot", "speed": 1.5 },
        { "at": [3, 6], "action": "stand", "frames": 20 },
        { "at": [8, 6], "action": "gallop", "speed": 2.8 },
        { "at": [8, 6], "action": "mark-time", "frames": 30 }
      ] },
    { "name": "spider", "model": "obj/spider.obj",
      "path": [ { "at": [2, 0] }, { "at": [2, 1], "action": "walk", "speed": 0.15 },
                { "at": [2.5, 1.5], "action": "wave", "speed": 0.08 } ] },
    { "name": "ant", "model": "3ds/ant.3ds",
      "path": [ { "at": [-1, 0] }, { "at": [-1, 0.5], "action": "walk", "speed": 0.1 } ] }
  ]
}"#;

fn load(rel: &str) -> Result<actorkit::Model, String> {
    let bytes = asset(rel).ok_or("missing")?;
    let dir = assets_dir().join(rel).parent().unwrap().to_path_buf();
    let companion = move |name: &str| std::fs::read(dir.join(name)).ok();
    import(Format::from_file_name(rel).unwrap(), &bytes, &companion).map_err(|e| e.to_string())
}

#[test]
fn animals_and_insects_follow_their_paths_without_sliding() {
    if asset("corpus/kenney_cubepet_dog.glb").is_none() {
        return;
    }
    let scene = actorkit::scene::format::parse(SCENE).unwrap();
    let mut cast = Cast::default();
    let st = stage(scene, &mut cast, &mut |m: &str| load(m)).unwrap();
    assert_eq!(
        st.schedules[0].segments.iter().map(|s| s.gait.as_str()).collect::<Vec<_>>(),
        ["walk", "trot", "stand", "gallop", "mark-time"]
    );
    let bodies = st.bodies(&mut cast, 30.0).unwrap();
    for (i, b) in bodies.iter().enumerate() {
        let m = &cast.members[st.members[i]];
        let Mover::Legged(g) = &m.mover else { panic!("{} is many-legged", b.name) };
        let g: &Legged = g;
        let r = measure_legs::measure(g, &b.poses, b.fps);
        assert!(r.max_slip_cm <= 1.0, "{}: slip {} cm", b.name, r.max_slip_cm);
        assert!(r.sink_cm <= 0.1, "{}: sinks {} cm", b.name, r.sink_cm);
        assert_eq!(measure::violations(&g.body, &b.poses), 0, "{}", b.name);
        // It passes each path point on its frame (the root over the point, within a tenth of a leg).
        let path = st.scene.actors[i].path.as_ref().unwrap();
        for seg in &st.schedules[i].segments {
            let f = ((seg.end * b.fps).round() as usize).min(b.frames() - 1);
            let at = path[seg.entry].at;
            let root = b.poses[f].root;
            let off = glam::Vec2::new(root.x - at[0], root.z - at[1]).length();
            assert!(off < 0.1 * g.leg_length + 0.01, "{} at point {}: {off} m off", b.name, seg.entry);
        }
    }
    // A motion or speed the body does not have is an error naming what it can do.
    let bad = SCENE.replace(r#""action": "trot", "speed": 1.5"#, r#""action": "run", "speed": 1.5"#);
    let e = stage(actorkit::scene::format::parse(&bad).unwrap(), &mut cast, &mut |m: &str| load(m)).err().unwrap();
    assert!(e.to_string().contains("a quadruped cannot run: its motions are walk, trot, gallop"), "{e}");
    let fast = SCENE.replace(r#""action": "trot", "speed": 1.5"#, r#""action": "trot", "speed": 5.5"#);
    let e = stage(actorkit::scene::format::parse(&fast).unwrap(), &mut cast, &mut |m: &str| load(m)).err().unwrap();
    assert!(e.to_string().contains("outside its speeds") && e.to_string().contains("gallop 2.32–4.92 m/s"), "{e}");
}

#[test]
fn recorded_live_input_drives_a_dog_the_gait_following_the_speed() {
    if asset("corpus/kenney_cubepet_dog.glb").is_none() {
        return;
    }
    let text = r#"{"version": 1, "actors": [{"name": "D", "model": "corpus/kenney_cubepet_dog.glb", "input": [
        {"step": 0, "command": "walk"}, {"step": 240, "command": "turn-left"}, {"step": 360, "command": "straight"},
        {"step": 480, "command": "run"}, {"step": 840, "command": "stop"}]}]}"#;
    let mut cast = Cast::default();
    let st = stage(actorkit::scene::format::parse(text).unwrap(), &mut cast, &mut |m: &str| load(m)).unwrap();
    let b = &st.bodies(&mut cast, 30.0).unwrap()[0];
    let Mover::Legged(g) = &cast.members[0].mover else { panic!("a dog is many-legged") };
    let r = measure_legs::measure(g, &b.poses, b.fps);
    assert!(r.max_slip_cm <= 1.0, "slip {} cm {:?}", r.max_slip_cm, r.slip_cm);
    assert_eq!(measure::violations(&g.body, &b.poses), 0);
    let s = &st.schedules[0];
    // Live walking and running speeds: a walk, then the trot the running speed calls for.
    let walk = s.state(3.0);
    let run = s.state(6.0);
    let gait = |st: actorkit::scene::state::State| {
        actorkit::scene::legged::gait_for(g, st.action, st.speed).map(|p| p.name).unwrap_or("none")
    };
    assert_eq!((gait(walk), gait(run)), ("walk", "trot"), "{} and {} m/s", walk.speed, run.speed);
    // The body stays on the controller's track.
    for f in (0..b.frames()).step_by(5) {
        let st = s.state(f as f32 / 30.0);
        let p = b.poses[f].root;
        assert!(((p.x - st.pos.x).powi(2) + (p.z - st.pos.y).powi(2)).sqrt() < 0.05, "frame {f}");
    }
}

/// The parrot and the flamingo (which rests on one leg as modelled) each walk a path with a turn
/// and a stop, then follow recorded keys: the feet held, the joints in limits, on their track.
#[test]
fn birds_walk_their_paths_and_under_live_control() {
    if asset("corpus/flamingo_vtk.3ds").is_none() {
        return;
    }
    let scene = r#"{"version": 1, "fps": 30, "actors": [
        {"name": "parrot", "model": "corpus/kenney_cubepet_parrot.glb",
         "path": [{"at": [0, 0]}, {"at": [0, 1.5], "action": "walk", "speed": 0.5}, {"at": [1, 2], "action": "walk", "speed": 0.4},
                  {"at": [1, 2], "action": "stand", "frames": 20}]},
        {"name": "flamingo", "model": "corpus/flamingo_vtk.3ds",
         "path": [{"at": [3, 0]}, {"at": [3, 1.5], "action": "walk", "speed": 0.5}, {"at": [4, 2], "action": "walk", "speed": 0.4},
                  {"at": [4, 2], "action": "stand", "frames": 20}]},
        {"name": "live flamingo", "model": "corpus/flamingo_vtk.3ds", "start": [6, 0], "input": [
            {"step": 0, "command": "walk"}, {"step": 90, "command": "turn-left"},
            {"step": 150, "command": "straight"}, {"step": 240, "command": "stop"}]}
    ]}"#;
    let mut cast = Cast::default();
    let st = stage(actorkit::scene::format::parse(scene).unwrap(), &mut cast, &mut |m: &str| load(m)).unwrap();
    let bodies = st.bodies(&mut cast, 30.0).unwrap();
    for (i, b) in bodies.iter().enumerate() {
        let name = &st.scene.actors[i].name;
        let Mover::Biped { human, .. } = &cast.members[st.members[i]].mover else { panic!("{name} is a biped") };
        let r = measure::measure(&measure::track(human, b));
        println!(
            "{name}: slip {:.2} cm over {:?} stances, {} frames",
            r.max_slip_cm,
            r.slip_cm.each_ref().map(|s| s.len()),
            b.frames()
        );
        assert!(r.max_slip_cm <= 1.0, "{name}: slip {} cm {:?}", r.max_slip_cm, r.slip_cm);
        assert!(r.slip_cm[0].len() >= 3 && r.slip_cm[1].len() >= 3, "{name}: stances {:?}", r.slip_cm);
        assert_eq!(measure::violations(&human.body, &b.poses), 0, "{name}");
        let s = &st.schedules[i];
        for f in (0..b.frames()).step_by(5) {
            let at = s.state(f as f32 / 30.0).pos;
            let p = b.poses[f].root;
            let off = glam::Vec2::new(p.x - at.x, p.z - at.y).length();
            assert!(off < 0.1 * human.leg_length + 0.01, "{name} frame {f}: {off} m off its track");
        }
    }
}

/// Every legged model of ../shared/assets not walked above follows path points, and each of them
/// follows recorded live keys (walk, a turn, straight on, stop): feet held, joints in limits.
#[test]
fn every_legged_model_follows_path_points_and_live_keys() {
    if asset("corpus/kenney_cubepet_elephant.glb").is_none() {
        return;
    }
    let live = |name: &str, model: &str, x: f32| {
        format!(
            r#"{{"name": "{name}", "model": "{model}", "start": [{x}, -4], "input": [
            {{"step": 0, "command": "walk"}}, {{"step": 120, "command": "turn-left"}},
            {{"step": 200, "command": "straight"}}, {{"step": 320, "command": "stop"}}]}}"#
        )
    };
    let actors = [
        r#"{"name": "elephant", "model": "corpus/kenney_cubepet_elephant.glb", "path": [{"at": [-6, 0]},
            {"at": [-6, 3], "action": "walk", "speed": 0.6}, {"at": [-4, 5], "action": "trot", "speed": 1.4},
            {"at": [-1, 5], "action": "gallop", "speed": 2.6}]}"#
            .to_string(),
        live("live elephant", "corpus/kenney_cubepet_elephant.glb", -6.0),
        live("live dog", "corpus/kenney_cubepet_dog.glb", -3.0),
        live("live spider", "obj/spider.obj", 0.0),
        live("live ant", "3ds/ant.3ds", 2.0),
        live("live parrot", "corpus/kenney_cubepet_parrot.glb", 4.0),
    ];
    let scene = format!(r#"{{"version": 1, "fps": 30, "actors": [{}]}}"#, actors.join(","));
    let mut cast = Cast::default();
    let st = stage(actorkit::scene::format::parse(&scene).unwrap(), &mut cast, &mut |m: &str| load(m)).unwrap();
    let bodies = st.bodies(&mut cast, 30.0).unwrap();
    for (i, b) in bodies.iter().enumerate() {
        let name = &st.scene.actors[i].name;
        let (slip, stances, violations, leg) = match &cast.members[st.members[i]].mover {
            Mover::Legged(g) => {
                let r = measure_legs::measure(g, &b.poses, b.fps);
                (
                    r.max_slip_cm,
                    r.stances.iter().copied().min().unwrap_or(0),
                    measure::violations(&g.body, &b.poses),
                    g.leg_length,
                )
            }
            Mover::Biped { human, .. } => {
                let r = measure::measure(&measure::track(human, b));
                (
                    r.max_slip_cm,
                    r.slip_cm.iter().map(|s| s.len()).min().unwrap_or(0),
                    measure::violations(&human.body, &b.poses),
                    human.leg_length,
                )
            }
        };
        println!("{name}: slip {slip:.2} cm, at least {stances} stances a foot, {} frames", b.frames());
        assert!(slip <= 1.0, "{name}: slip {slip} cm");
        assert!(stances >= 2, "{name}: {stances} stances");
        assert_eq!(violations, 0, "{name}");
        let s = &st.schedules[i];
        for f in (0..b.frames()).step_by(5) {
            let at = s.state(f as f32 / 30.0).pos;
            let p = b.poses[f].root;
            let off = glam::Vec2::new(p.x - at.x, p.z - at.y).length();
            assert!(off < 0.1 * leg + 0.01, "{name} frame {f}: {off} m off its track");
        }
    }
}
