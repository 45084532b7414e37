//! The `actorkit` binary: the default actor, bad input (one clear message, non-zero exit, no
//! output file), and JSON reports.

use actorkit::import::RawObject;
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_actorkit"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("actorkit-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn mannequin_command_reproduces_the_committed_file_byte_for_byte() {
    let out = temp("mannequin").join("m.3ds");
    let s = bin().args(["mannequin", "--out"]).arg(&out).status().unwrap();
    assert!(s.success());
    let made = std::fs::read(&out).unwrap();
    let committed = std::fs::read(root().join("examples/mannequin.3ds")).expect("examples/mannequin.3ds is committed");
    assert!(made == committed, "examples/mannequin.3ds differs from what `actorkit mannequin` writes; regenerate it");
}

#[test]
fn rig_json_report_has_the_documented_fields() {
    let o = bin().args(["rig", "--json"]).arg(root().join("examples/mannequin.3ds")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["root"], "chest");
    assert!((v["height"].as_f64().unwrap() - 1.678).abs() < 1e-3);
    assert!(v["warnings"].as_array().unwrap().is_empty());
    assert_eq!(v["joints"].as_array().unwrap().len(), 16);
    let knee = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "knee_l").unwrap();
    assert_eq!(knee["kind"], "knee");
    assert_eq!(knee["side"], "left");
    assert_eq!(knee["parent"], "hip_l");
    assert_eq!(knee["found_by"], "boundary");
    assert_eq!(knee["limits"]["bend"], serde_json::json!([0.0, 135.0]));
    assert!(knee["limits"].get("askew").is_none(), "locked axes are absent");
    let p = &v["parts"].as_array().unwrap()[0];
    for k in ["name", "object", "triangles", "open_loops", "role", "joint"] {
        assert!(p.get(k).is_some(), "part field {k}");
    }
    let shoulder = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "shoulder_r").unwrap();
    assert!((shoulder["rest"]["askew"].as_f64().unwrap() - 90.0).abs() < 0.5);
}

#[test]
fn rig_writes_a_glb_and_a_summary() {
    let out = temp("glb").join("m.glb");
    let o = bin().arg("rig").arg(root().join("examples/mannequin.3ds")).arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("16 joints, root \"chest\""), "{text}");
    assert!(std::fs::read(&out).unwrap().starts_with(b"glTF"));
}

/// A 3DS file with one triangle, laid out as `export::tds::write` lays it (offsets used below).
fn triangle_3ds() -> Vec<u8> {
    let o = RawObject {
        name: "t".into(),
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        triangles: vec![[0, 1, 2]],
        ..Default::default()
    };
    actorkit::export::tds::write(&[o]).unwrap()
}

const POINTS_LEN: usize = 58; // u32 length of chunk 0x4110
const POINT_COUNT: usize = 62; // u16 vertex count
const FIRST_COORD: usize = 64;
const FIRST_FACE: usize = 162;

fn expect_failure(name: &str, bytes: &[u8], want: &[&str]) {
    let dir = temp(&format!("bad-{}", name.replace('.', "-")));
    let file = dir.join(name);
    std::fs::write(&file, bytes).unwrap();
    let out = dir.join("out.glb");
    let o = bin().arg("rig").arg(&file).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{name} should fail");
    assert_eq!(o.status.code(), Some(1));
    assert!(err.contains(name), "{name}: the message names the file: {err}");
    for w in want {
        assert!(err.contains(w), "{name}: expected \"{w}\" in: {err}");
    }
    assert_eq!(err.lines().count(), 1, "one message: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{name}: no output file");
    let leftovers: Vec<_> =
        std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).filter(|e| e.file_name() != *name).collect();
    assert!(leftovers.is_empty(), "no temporary files left: {leftovers:?}");
}

fn patch(mut b: Vec<u8>, at: usize, with: &[u8]) -> Vec<u8> {
    b[at..at + with.len()].copy_from_slice(with);
    b
}

#[test]
fn the_reference_triangle_is_valid() {
    // The corruptions below only mean something if the untouched file rigs.
    let dir = temp("ok");
    let f = dir.join("t.3ds");
    std::fs::write(&f, triangle_3ds()).unwrap();
    let o = bin().arg("rig").arg(&f).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("single part"));
    assert_eq!(&triangle_3ds()[POINTS_LEN - 2..POINTS_LEN], &0x4110u16.to_le_bytes());
}

#[test]
fn truncated_3ds() {
    let b = triangle_3ds();
    expect_failure("cut.3ds", &b[..120], &["3DS", "past where the file ends", "byte offset"]);
}

#[test]
fn chunk_longer_than_its_parent() {
    expect_failure(
        "long.3ds",
        &patch(triangle_3ds(), POINTS_LEN, &5000u32.to_le_bytes()),
        &["chunk 0x4110 claims 5000 bytes, past where", "byte offset 56"],
    );
}

#[test]
fn chunk_length_under_six() {
    expect_failure(
        "short.3ds",
        &patch(triangle_3ds(), POINTS_LEN, &3u32.to_le_bytes()),
        &["chunk 0x4110 has length 3", "object \"t\""],
    );
}

#[test]
fn count_larger_than_the_chunk_holds() {
    expect_failure(
        "count.3ds",
        &patch(triangle_3ds(), POINT_COUNT, &60000u16.to_le_bytes()),
        &["vertex count 60000 needs 720002 bytes", "object \"t\""],
    );
}

#[test]
fn face_index_out_of_range() {
    expect_failure(
        "face.3ds",
        &patch(triangle_3ds(), FIRST_FACE, &9u16.to_le_bytes()),
        &["face 0 uses vertex 9 but the object has 3 vertices"],
    );
}

#[test]
fn nan_coordinates() {
    expect_failure(
        "nan.3ds",
        &patch(triangle_3ds(), FIRST_COORD, &f32::NAN.to_le_bytes()),
        &["vertex 0", "not a finite number", "object \"t\""],
    );
    expect_failure("inf.obj", b"v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &["not a finite number"]);
}

#[test]
fn obj_errors_name_line_and_byte() {
    expect_failure("idx.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 7\n", &["line 3", "vertex 7", "byte offset 16"]);
    expect_failure("num.obj", b"v 0 zero 0\n", &["line 1", "\"zero\" is not a number"]);
}

#[test]
fn empty_models() {
    expect_failure("empty.obj", b"# nothing here\nv 0 0 0\n", &["holds no triangles"]);
    let o = RawObject { name: "e".into(), ..Default::default() };
    expect_failure("empty.3ds", &actorkit::export::tds::write(&[o]).unwrap(), &["holds no triangles"]);
}

#[test]
fn files_that_are_not_their_extension() {
    expect_failure("text.3ds", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &["not a 3DS file"]);
    expect_failure("model.glb", &triangle_3ds(), &["not a glTF file"]);
    expect_failure("binary.obj", &triangle_3ds(), &["not an OBJ text file"]);
    expect_failure("broken.glb", b"glTF\x02\x00\x00\x00\x10\x00\x00\x00", &["glTF"]);
    expect_failure("model.fbx", b"Kaydara", &["unknown model format"]);
}

#[test]
fn missing_file_and_bad_options() {
    let o = bin().args(["rig", "/nonexistent/x.3ds"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/x.3ds"));
    let o = bin().arg("rig").arg(root().join("examples/mannequin.3ds")).arg("--height=-2").output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("height must be a positive number"));
    let dir = temp("limits");
    let bad = dir.join("limits.json");
    std::fs::write(&bad, br#"{"name":"x","source":"y","kinds":{"knee":{"bend":[10,0]}}}"#).unwrap();
    let o = bin().arg("rig").arg(root().join("examples/mannequin.3ds")).arg("--limits").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("knee.bend must be [min, max]"));
}

#[test]
fn another_limit_profile_is_used() {
    let dir = temp("profile");
    let p = dir.join("robot.json");
    std::fs::write(&p, br#"{"name":"stiff","source":"test","kinds":{"knee":{"bend":[0,90]}}}"#).unwrap();
    let o = bin()
        .args(["rig", "--json"])
        .arg(root().join("examples/mannequin.3ds"))
        .arg("--limits")
        .arg(&p)
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["limits_profile"], "stiff");
    let knee = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "knee_l").unwrap();
    assert_eq!(knee["limits"]["bend"], serde_json::json!([0.0, 90.0]));
    // animate takes --limits too: the walk is made and measured under the given table.
    let out = dir.join("stiff.glb");
    let o = bin()
        .arg("animate")
        .arg(root().join("examples/mannequin.3ds"))
        .args(["--motion", "walk", "--json", "--limits"])
        .arg(&p)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["limits_profile"], "stiff");
    assert_eq!(v["measurements"]["limit_violations"], 0);
    let o = bin()
        .arg("animate")
        .arg(root().join("examples/mannequin.3ds"))
        .args(["--motion", "walk", "--limits", "/nonexistent/l.json", "--out"])
        .arg(dir.join("no.glb"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/l.json") && !dir.join("no.glb").exists());
    let _ = Path::new("");
}

#[test]
fn lengths_past_an_hour_are_refused_before_anything_is_made() {
    let d = std::env::temp_dir().join(format!("actorkit-long-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let out = d.join("x.glb");
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/mannequin.3ds");
    for (flag, v) in [("--seconds", "1e9"), ("--fps", "1e9")] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_actorkit"))
            .args(["animate"])
            .arg(&model)
            .args(["--motion", "walk", flag, v, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{flag} {v}: {err}");
        assert!(err.contains("the most is 108000"), "{err}");
        assert!(!out.exists());
    }
}
