//! `actorkit scene check|play`: schedules, the time–position report, determinism, bad scenes.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_actorkit"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("actorkit-scene-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn play(fps: &str, out: &PathBuf) -> String {
    let o = bin()
        .args(["scene", "play"])
        .arg(root().join("examples/reconstruction.json"))
        .args(["--fps", fps, "--report"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn the_report_is_the_same_at_every_frame_rate_and_every_run() {
    let d = temp("fps");
    let a = play("24", &d.join("a.csv"));
    let b = play("30", &d.join("b.csv"));
    let c = play("60", &d.join("c.csv"));
    let again = play("30", &d.join("d.csv"));
    assert_eq!(a, b);
    assert_eq!(b, c);
    assert_eq!(b, again, "byte-identical on a second run");
    assert!(b.starts_with("t,actor,x,y,z,heading_deg,speed_mps,action\n"));
}

#[test]
fn every_path_point_is_passed_on_schedule() {
    let o = bin().args(["scene", "check", "--json"]).arg(root().join("examples/reconstruction.json")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let d = temp("points");
    let out = d.join("r.csv");
    // A report step of one frame: every scheduled frame is a row.
    let p = bin()
        .args(["scene", "play"])
        .arg(root().join("examples/reconstruction.json"))
        .args(["--report-step", "0.0333333333"])
        .arg("--report")
        .arg(&out)
        .output()
        .unwrap();
    assert!(p.status.success());
    let csv = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
    let mut checked = 0;
    for actor in v["actors"].as_array().unwrap() {
        let name = actor["name"].as_str().unwrap();
        for pt in actor["points"].as_array().unwrap() {
            let frame = pt["frame"].as_f64().unwrap();
            let at = pt["at"].as_array().unwrap();
            let (x, z) = (at[0].as_f64().unwrap(), at[1].as_f64().unwrap());
            // The nearest report frame to the scheduled one (±1 frame).
            let best = rows
                .iter()
                .filter(|r| r[1] == name)
                .filter(|r| (r[0].parse::<f64>().unwrap() * 30.0 - frame).abs() <= 1.0)
                .map(|r| {
                    ((r[2].parse::<f64>().unwrap() - x).powi(2) + (r[4].parse::<f64>().unwrap() - z).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(best < 0.02, "{name} misses ({x}, {z}) at frame {frame} by {best} m");
            checked += 1;
        }
    }
    assert_eq!(checked, 8);
}

fn scene_with(actor: &str) -> String {
    format!(r#"{{"version": 1, "actors": [{actor}]}}"#)
}

fn expect_bad(name: &str, text: &str, want: &[&str]) {
    let d = temp(name);
    let file = d.join("scene.json");
    std::fs::write(&file, text).unwrap();
    std::fs::copy(root().join("examples/mannequin.3ds"), d.join("mannequin.3ds")).unwrap();
    let out = d.join("report.csv");
    let o = bin().args(["scene", "play"]).arg(&file).arg("--report").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{name}: {err}");
    for w in want {
        assert!(err.contains(w), "{name}: expected \"{w}\" in: {err}");
    }
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out.exists(), "{name}: no report written");
}

const GOOD: &str = r#"{"name": "A", "model": "mannequin.3ds", "path": [{"at": [0, 0]}, {"at": [0, 4], "action": "walk", "frames": 120}]}"#;

#[test]
fn bad_scenes_name_the_field() {
    expect_bad(
        "missing-model",
        &scene_with(&GOOD.replace("mannequin.3ds", "nobody.3ds")),
        &["actors[0].model", "nobody.3ds", "does not exist"],
    );
    expect_bad(
        "unknown-action",
        &scene_with(&GOOD.replace("\"walk\"", "\"crawl\"")),
        &["actors[0].path[1].action", "unknown variant `crawl`"],
    );
    expect_bad(
        "one-point",
        &scene_with(r#"{"name": "A", "model": "mannequin.3ds", "path": [{"at": [0, 0]}]}"#),
        &["actors[0].path", "at least two points"],
    );
    expect_bad("negative-frames", &scene_with(&GOOD.replace("120", "-5")), &["actors[0].path[1].frames", "positive"]);
    expect_bad("nan", &scene_with(&GOOD.replace("[0, 4]", "[0, NaN]")), &["scene:", "line 1"]);
    expect_bad(
        "nan-string",
        &scene_with(&GOOD.replace("[0, 4]", "[0, \"NaN\"]")),
        &["actors[0].path[1].at[1]", "expected f32"],
    );
    expect_bad(
        "unknown-field",
        &scene_with(&GOOD.replace("\"name\"", "\"colour\": \"red\", \"name\"")),
        &["actors[0]", "unknown field `colour`"],
    );
    expect_bad(
        "newer",
        &scene_with(GOOD).replace("\"version\": 1", "\"version\": 7"),
        &["version 7 is newer", "version 1"],
    );
    let full = scene_with(GOOD);
    expect_bad("truncated", &full[..full.len() / 2], &["scene:", "EOF"]);
    expect_bad("too-fast", &scene_with(&GOOD.replace("120", "12")), &["actors[0].path[1]", "m/s", "walking goes"]);
    // Lengths from the file are checked before anything is made for them.
    expect_bad(
        "a-year-long",
        &scene_with(
            r#"{"name": "A", "model": "mannequin.3ds", "path": [{"at": [0, 0]}, {"at": [0, 0], "action": "stand", "arrive": 3e7}]}"#,
        ),
        &["actors[0].path", "the most is 3600 s"],
    );
    expect_bad(
        "far-step",
        &scene_with(r#"{"name": "A", "model": "mannequin.3ds", "input": [{"step": 100000000000, "command": "walk"}]}"#),
        &["actors[0].input[0].step", "past an hour"],
    );
    expect_bad(
        "two-timings",
        &scene_with(&GOOD.replace("\"frames\": 120", "\"frames\": 120, \"speed\": 1")),
        &["exactly one of frames, arrive or speed"],
    );
}

/// When B of the sight scenes has walked `d` of its 8 m in 8 s: it speeds up at 3 m/s² to the
/// cruising speed v that still covers 8 m in 8 s (8 = v·8 − v²/3), cruises, and slows at 3 m/s².
fn when_walked(d: f32) -> f32 {
    let v = (8.0 - (64.0f32 - 2.0 * 2.0 * 8.0 / 3.0).sqrt()) * 3.0 / 2.0;
    let up = v / 3.0;
    up + (d - 0.5 * v * up) / v
}

#[test]
fn line_of_sight_is_blocked_while_the_wall_is_between() {
    let d = temp("sight");
    std::fs::copy(root().join("examples/mannequin.3ds"), d.join("mannequin.3ds")).unwrap();
    // A stands at the origin; B walks along z = 5 from x = −4 to 4 in 8 s (setting off and
    // stopping at 3 m/s²); a 2 m wide wall, 3 m tall, stands across z = 2.5. Eyes at the same
    // height: the sight line crosses the wall's faces (z 2.4 and 2.6) at 0.48 x and 0.52 x, so the
    // wall hides B while |x| < 1 / 0.48.
    let scene = r#"{"version": 1, "actors": [
        {"name": "A", "model": "mannequin.3ds", "path": [{"at": [0, 0]}, {"at": [0, 0], "action": "stand", "frames": 240}]},
        {"name": "B", "model": "mannequin.3ds", "path": [{"at": [-4, 5]}, {"at": [4, 5], "action": "walk", "frames": 240}]}],
      "props": [{"name": "wall", "box": [2, 3, 0.2], "position": [0, 1.5, 2.5]}]}"#;
    std::fs::write(d.join("scene.json"), scene).unwrap();
    let o = bin()
        .args(["scene", "play"])
        .arg(d.join("scene.json"))
        .arg("--report")
        .arg(d.join("r.csv"))
        .args(["--los", "A:B"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let los = std::fs::read_to_string(d.join("r.los.csv")).unwrap();
    assert!(los.starts_with("t,from,to,visible,distance_m,blocked_by\n"));
    let rows: Vec<(f32, bool, String)> = los
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].parse().unwrap(), c[3] == "true", c[5].to_string())
        })
        .collect();
    let hidden: Vec<f32> = rows.iter().filter(|r| !r.1).map(|r| r.0).collect();
    let (first, last) = (hidden[0], *hidden.last().unwrap());
    let edge = 1.0 / 0.48;
    assert!((first - when_walked(4.0 - edge)).abs() <= 0.05 + 1e-4, "hidden from {first}");
    assert!((last - when_walked(4.0 + edge)).abs() <= 0.05 + 1e-4, "hidden until {last}");
    assert!(rows.iter().filter(|r| !r.1).all(|r| r.2 == "wall"));
    assert_eq!(hidden.len(), ((last - first) / 0.05).round() as usize + 1, "one hidden stretch");
}

#[test]
fn recorded_input_replays_exactly() {
    let d = temp("live");
    std::fs::copy(root().join("examples/mannequin.3ds"), d.join("mannequin.3ds")).unwrap();
    let scene = r#"{"version": 1, "actors": [{"name": "L", "model": "mannequin.3ds", "input": [
        {"step": 0, "command": "walk"}, {"step": 240, "command": "turn-left"}, {"step": 360, "command": "straight"},
        {"step": 480, "command": "run"}, {"step": 720, "command": "stop"}]}]}"#;
    std::fs::write(d.join("scene.json"), scene).unwrap();
    let run = |fps: &str, out: &str| {
        let o = bin()
            .args(["scene", "play"])
            .arg(d.join("scene.json"))
            .args(["--fps", fps, "--report"])
            .arg(d.join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(d.join(out)).unwrap()
    };
    let (a, b) = (run("24", "a.csv"), run("60", "b.csv"));
    assert_eq!(a, b, "the same numbers at any display rate");
    let last: Vec<f64> = a.lines().last().unwrap().split(',').skip(2).take(3).map(|v| v.parse().unwrap()).collect();
    // 2 s walking up to 1.2 m/s along +Z, a 90° left turn (+Z → +X) over 1 s, then a run: the actor ends east of its start.
    assert!(last[0] > 5.0 && last[2] > 2.0, "{last:?}");
    let bad = r#"{"version": 1, "actors": [{"name": "L", "model": "mannequin.3ds", "input": [{"step": 0, "command": "fly"}]}]}"#;
    std::fs::write(d.join("bad.json"), bad).unwrap();
    let o = bin().args(["scene", "play"]).arg(d.join("bad.json")).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("actors[0].input[0].command: unknown command \"fly\""));
}

/// Plays examples/reconstruction.json to a GLB at `out`.
fn play_example_glb(out: &std::path::Path) {
    let o = bin()
        .args(["scene", "play"])
        .arg(root().join("examples/reconstruction.json"))
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn the_animated_scene_glb_is_the_same_every_run() {
    let d = temp("glb");
    let run = |name: &str| {
        let out = d.join(name);
        play_example_glb(&out);
        std::fs::read(out).unwrap()
    };
    let (a, b) = (run("a.glb"), run("b.glb"));
    assert_eq!(&a[..4], b"glTF");
    assert_eq!(u32::from_le_bytes(a[8..12].try_into().unwrap()) as usize, a.len());
    assert!(a == b, "byte-identical on a second run");
    // Not a glb: one message, exit 1, no file.
    let o = bin()
        .args(["scene", "play"])
        .arg(root().join("examples/reconstruction.json"))
        .arg("--out")
        .arg(d.join("s.fbx"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("s.fbx: --out must end in .glb"));
    assert!(!d.join("s.fbx").exists());
}

#[test]
fn a_model_prop_blocks_sight_and_is_written_to_the_scene_glb() {
    let d = temp("fileprop");
    std::fs::copy(root().join("examples/mannequin.3ds"), d.join("mannequin.3ds")).unwrap();
    // The wall of the test above as an OBJ file (origin at its foot) placed at z = 2.5.
    let mut obj = String::from("o wall\n");
    for i in 0..8 {
        let (x, y, z) = (
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { 0.0 } else { 3.0 },
            if i & 4 == 0 { -0.1 } else { 0.1 },
        );
        obj.push_str(&format!("v {x} {y} {z}\n"));
    }
    for f in [[1, 3, 4, 2], [5, 6, 8, 7], [1, 2, 6, 5], [3, 7, 8, 4], [1, 5, 7, 3], [2, 4, 8, 6]] {
        obj.push_str(&format!("f {} {} {}\nf {} {} {}\n", f[0], f[1], f[2], f[0], f[2], f[3]));
    }
    std::fs::write(d.join("wall.obj"), obj).unwrap();
    let scene = r#"{"version": 1, "actors": [
        {"name": "A", "model": "mannequin.3ds", "path": [{"at": [0, 0]}, {"at": [0, 0], "action": "stand", "frames": 240}]},
        {"name": "B", "model": "mannequin.3ds", "path": [{"at": [-4, 5]}, {"at": [4, 5], "action": "walk", "frames": 240}]}],
      "props": [{"name": "wall", "file": "wall.obj", "position": [0, 0, 2.5]}]}"#;
    std::fs::write(d.join("scene.json"), scene).unwrap();
    let o = bin()
        .args(["scene", "play"])
        .arg(d.join("scene.json"))
        .arg("--report")
        .arg(d.join("r.csv"))
        .args(["--los", "A:B", "--out"])
        .arg(d.join("s.glb"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let los = std::fs::read_to_string(d.join("r.los.csv")).unwrap();
    let hidden: Vec<f32> = los
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(3) == Some("false"))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let edge = 1.0 / 0.48;
    assert!((hidden[0] - when_walked(4.0 - edge)).abs() <= 0.05 + 1e-4, "hidden from {}", hidden[0]);
    assert!(
        (hidden.last().unwrap() - when_walked(4.0 + edge)).abs() <= 0.05 + 1e-4,
        "hidden until {:?}",
        hidden.last()
    );
    let glb = std::fs::read(d.join("s.glb")).unwrap();
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let wall = doc["nodes"].as_array().unwrap().iter().find(|n| n["name"] == "wall").expect("a wall node");
    let mesh = &doc["meshes"][wall["mesh"].as_u64().unwrap() as usize];
    let pos = &doc["accessors"][mesh["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap() as usize];
    assert_eq!(pos["count"], 36, "12 flat-shaded triangles");
    let near = |v: &serde_json::Value, want: [f64; 3]| (0..3).all(|i| (v[i].as_f64().unwrap() - want[i]).abs() < 1e-6);
    assert!(near(&pos["min"], [-1.0, 0.0, 2.4]) && near(&pos["max"], [1.0, 3.0, 2.6]), "{} {}", pos["min"], pos["max"]);

    // A prop file that is not there: one message naming the field, exit 1, no output.
    std::fs::write(d.join("missing.json"), scene.replace("wall.obj", "gone.obj")).unwrap();
    let o =
        bin().args(["scene", "play"]).arg(d.join("missing.json")).arg("--out").arg(d.join("m.glb")).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("props[0].file:"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!d.join("m.glb").exists());
}

fn check_actor(glb: &std::path::Path, actor: &str) -> serde_json::Value {
    let o = bin().arg("check").arg(glb).args(["--actor", actor, "--json"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn each_actor_of_the_scene_glb_measures_clean() {
    let d = temp("check");
    let glb = d.join("s.glb");
    play_example_glb(&glb);
    for actor in ["A", "B"] {
        let v = check_actor(&glb, actor);
        let m = &v["measurements"];
        assert_eq!(m["limit_violations"], 0, "{actor}: {v}");
        assert!(m["slip_cm"]["max"].as_f64().unwrap() < 1.0, "{actor}: {v}");
    }
    let o = bin().arg("check").arg(&glb).args(["--actor", "Z"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no actor \"Z\""));
}

#[test]
fn robot_expressive_walks_and_runs_a_scene_path() {
    let model = root().join("../shared/assets/gltf/RobotExpressive.glb");
    if !model.exists() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("RobotExpressive.glb missing under CI");
        }
        eprintln!("SKIP: RobotExpressive.glb missing");
        return;
    }
    let d = temp("robot");
    let scene = format!(
        r#"{{"version": 1, "actors": [{{"name": "R", "model": {:?}, "path": [{{"at": [0, 0]}},
        {{"at": [0, 4], "action": "walk", "speed": 1.0}}, {{"at": [3, 7], "action": "run", "speed": 3.0}}]}}]}}"#,
        model.canonicalize().unwrap().display().to_string()
    );
    std::fs::write(d.join("scene.json"), scene).unwrap();
    let glb = d.join("r.glb");
    let o = bin().args(["scene", "play"]).arg(d.join("scene.json")).arg("--out").arg(&glb).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = check_actor(&glb, "R");
    let m = &v["measurements"];
    println!("RobotExpressive scene: {m}");
    assert_eq!(m["limit_violations"], 0, "{v}");
    // Its 0.95 m feet (two thirds of its leg) hold like the mannequin's: under 1 cm in every
    // stance (today 0.2 cm), and no sole sinks a centimetre into the floor (today 0.3 cm).
    assert!(m["slip_cm"]["max"].as_f64().unwrap() < 1.0, "{v}");
    assert!(m["sink_cm"].as_f64().unwrap() < 1.0, "{v}");
    assert!(m["stances"].as_u64().unwrap() >= 6, "{v}");
}

/// A scene that plays the CMU walk on one segment (issue #14): the glb's actor keeps its feet
/// and its limits; a capture that is not there is one error naming the clip, and no file.
#[test]
fn a_scene_plays_a_captured_clip_on_a_segment() {
    let capture = root().join("../shared/assets/motion/cmu_07_02_walk.bvh");
    if !capture.exists() {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "asset {} is missing under CI", capture.display());
        eprintln!("SKIP: asset {} is missing; see shared/assets/README.md", capture.display());
        return;
    }
    let d = temp("clip");
    let scene = |clip: &std::path::Path| {
        serde_json::json!({
            "version": 1,
            "clips": {"cmu": clip},
            "actors": [{"name": "A", "model": root().join("examples/mannequin.3ds"), "path": [
                {"at": [0, 0]}, {"at": [0, 3], "action": "walk", "frames": 90},
                {"at": [0, 6], "action": "clip:cmu"}, {"at": [0, 6], "action": "stand", "frames": 30}]}]
        })
        .to_string()
    };
    let file = d.join("clip.json");
    std::fs::write(&file, scene(&capture)).unwrap();
    let glb = d.join("clip.glb");
    let o = bin().args(["scene", "play"]).arg(&file).arg("--out").arg(&glb).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = bin().arg("check").arg(&glb).args(["--actor", "A", "--json"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m = &v["measurements"];
    assert!(m["slip_cm"]["max"].as_f64().unwrap() <= 1.0, "{m}");
    assert_eq!(m["limit_violations"], 0, "{m}");
    // The schedule names the clip and gives it the capture's length.
    let o = bin().args(["scene", "check"]).arg(&file).arg("--json").output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let point = &v["actors"][0]["points"][1];
    assert_eq!(point["action"], "clip:cmu");
    assert!((point["time"].as_f64().unwrap() - 5.73).abs() < 0.05, "{point}");
    // A capture that is not there.
    std::fs::write(&file, scene(&d.join("gone.bvh"))).unwrap();
    let none = d.join("none.glb");
    let o = bin().args(["scene", "play"]).arg(&file).arg("--out").arg(&none).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("clips.cmu") && err.contains("gone.bvh"), "{err}");
    assert!(!none.exists());
}
