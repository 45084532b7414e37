//! `actorkit retarget`: a shared CMU capture onto the default actor, and its bad input.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_actorkit"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shared capture: required under CI, a printed skip elsewhere.
fn capture(name: &str) -> Option<PathBuf> {
    let p = root().join("../shared/assets/motion").join(name);
    if p.exists() {
        return Some(p);
    }
    assert!(std::env::var("CI").as_deref() != Ok("true"), "asset {} is missing under CI", p.display());
    eprintln!("SKIP: asset {} is missing; see shared/assets/README.md", p.display());
    None
}

/// A fresh directory for one test's files.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("actorkit-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_capture_onto_the_mannequin_writes_a_glb_and_says_what_it_matched() {
    let Some(walk) = capture("cmu_07_12_walk.bvh") else { return };
    let dir = temp("retarget");
    let out = dir.join("walk.glb");
    let o = bin()
        .arg("retarget")
        .arg(&walk)
        .arg("--to")
        .arg(root().join("examples/mannequin.3ds"))
        .arg("--out")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["skipped_t_pose"], true);
    assert_eq!(v["frames"], serde_json::json!([1, 131]));
    let matched = v["matched"].as_array().unwrap();
    assert!(matched.iter().any(|m| m["rig"] == "knee_l" && m["capture"] == "CC_Base_L_Calf"), "{matched:?}");
    assert_eq!(v["measurements"]["limit_violations"], 0);
    assert!(v["measurements"]["slip_cm"]["max"].as_f64().unwrap() <= 1.0);
    let glb = std::fs::read(&out).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    // Bad input: one message naming the file, a non-zero exit, no output file.
    let bad = dir.join("bad.bvh");
    std::fs::write(&bad, "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 x\n").unwrap();
    let none = dir.join("none.glb");
    let o = bin()
        .arg("retarget")
        .arg(&bad)
        .arg("--to")
        .arg(root().join("examples/mannequin.3ds"))
        .arg("--out")
        .arg(&none)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.bvh") && err.contains("not a number"), "{err}");
    assert!(!none.exists());
}

/// The default actor's 8 s walk (written as BVH in a fresh directory `name`) and
/// `check --against reference --json` of it.
fn default_walk_against(name: &str, reference: &std::path::Path) -> (PathBuf, serde_json::Value) {
    default_against("walk", name, reference)
}

/// The default actor's 8 s `motion` and `check --against reference --json` of it.
fn default_against(motion: &str, name: &str, reference: &std::path::Path) -> (PathBuf, serde_json::Value) {
    model_against(&root().join("examples/mannequin.3ds"), motion, name, reference)
}

/// A model's 8 s `motion` (written as BVH in a fresh directory `name`) and `check --against
/// reference --json` of it.
fn model_against(
    model: &std::path::Path,
    motion: &str,
    name: &str,
    reference: &std::path::Path,
) -> (PathBuf, serde_json::Value) {
    let walk = temp(name).join(format!("{motion}.bvh"));
    let made = bin()
        .arg("animate")
        .arg(model)
        .args(["--motion", motion, "--seconds", "8", "--out"])
        .arg(&walk)
        .output()
        .unwrap();
    assert!(made.status.success());
    let o = bin().arg("check").arg(&walk).arg("--against").arg(reference).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (walk, serde_json::from_slice(&o.stdout).unwrap())
}

#[test]
fn check_against_a_capture_compares_the_knee_and_hip_curves() {
    let Some(cmu) = capture("cmu_07_02_walk.bvh") else { return };
    let (walk, v) = default_walk_against("against", &cmu);
    let c = &v["comparison"];
    // The synthesised walk against this brisker capture (1.56 m/s, a 40° loading knee): knee
    // 10.8 / 13.4° RMS, hip 7.3 / 8.2° (before the walk straightened its stance knee: 22°, 12°).
    for side in ["left", "right"] {
        let knee = c["knee_rms_deg"][side].as_f64().unwrap();
        assert!((8.0..14.0).contains(&knee), "knee RMS {knee}");
        let hip = c["hip_rms_deg"][side].as_f64().unwrap();
        assert!((3.0..10.0).contains(&hip), "hip RMS {hip}");
    }
    // Both motions' curves, the reference's shifted into line: 50 phases each.
    for who in ["motion", "against"] {
        let knee = c["curves"][who]["knee_deg"]["left"].as_array().unwrap();
        assert_eq!(knee.len(), 50, "{who}");
        let peak = knee.iter().map(|x| x.as_f64().unwrap()).fold(0.0, f64::max);
        assert!((60.0..80.0).contains(&peak), "{who} knee peak {peak}");
    }
    // The capture itself read by its names, in metres: CMU 07_02 walks at about 1.5 m/s.
    let speed = c["speed_mps"][1].as_f64().unwrap();
    assert!((1.3..1.8).contains(&speed), "capture speed {speed}");
    // Against itself: the same curves.
    let o = bin().arg("check").arg(&walk).arg("--against").arg(&walk).arg("--json").output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["comparison"]["knee_rms_deg"]["left"].as_f64().unwrap() < 0.01);
}

/// #13's targets, against the DeepMimic walk (a loop of a person walking at 0.98 m/s): the
/// default actor's walk within 8° RMS at the knee and the hip and 10° at the ankle (today knee
/// 6.0 / 6.4°, hip 4.8 / 5.1°, ankle 8.9 / 9.5°; before its stance knee straightened, 16–18° at
/// the knee; before its swinging foot hung from the ankle, 19.2 / 19.8° at the ankle).
#[test]
fn the_default_walk_is_within_eight_degrees_of_a_captured_walk() {
    let Some(reference) = capture("deepmimic_walk.txt") else { return };
    let (walk, v) = default_walk_against("deepmimic", &reference);
    let c = &v["comparison"];
    for side in ["left", "right"] {
        let knee = c["knee_rms_deg"][side].as_f64().unwrap();
        let hip = c["hip_rms_deg"][side].as_f64().unwrap();
        assert!(knee <= 8.0 && hip <= 8.0, "{side}: knee {knee}°, hip {hip}° RMS");
        // The ankle: the shank's lean plus the foot's pitch from flat.
        let ankle = c["ankle_rms_deg"][side].as_f64().unwrap();
        assert!(ankle <= 10.0, "{side}: ankle {ankle}° RMS");
    }
    // The clip read as the loop it is (repeated): about 95 steps/min at 0.98 m/s.
    let (cadence, speed) = (c["cadence_spm"][1].as_f64().unwrap(), c["speed_mps"][1].as_f64().unwrap());
    assert!((90.0..100.0).contains(&cadence) && (0.9..1.05).contains(&speed), "{cadence} steps/min, {speed} m/s");
    // A clip that is not one: one error naming the file.
    let bad = walk.with_file_name("bad.txt");
    std::fs::write(&bad, "{\"Frames\": [[0.03, 0.0]]}").unwrap();
    let o = bin().arg("check").arg(&walk).arg("--against").arg(&bad).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.txt") && err.contains("DeepMimic"), "{err}");
}

/// The run against the DeepMimic run (3.56 m/s): today knee 11.8° / 14.9°, hip 10.3° / 12.1°
/// RMS (before the runner's foot placement and swing: 21–24° and 21°). Issue #13's 8° is not
/// met yet: with the hip's 15° of extension the push-off knee cannot straighten as a runner's.
#[test]
fn the_default_run_is_near_a_captured_run() {
    let Some(reference) = capture("deepmimic_run.txt") else { return };
    let (_, v) = default_against("run", "deepmimic-run", &reference);
    let c = &v["comparison"];
    for side in ["left", "right"] {
        let knee = c["knee_rms_deg"][side].as_f64().unwrap();
        let hip = c["hip_rms_deg"][side].as_f64().unwrap();
        assert!(knee <= 16.0 && hip <= 13.0, "{side}: knee {knee}°, hip {hip}° RMS");
        // The ankle, its swinging foot hanging from it: 22.3° / 22.0° (34.1° / 34.6° level with
        // the ground).
        let ankle = c["ankle_rms_deg"][side].as_f64().unwrap();
        assert!(ankle <= 25.0, "{side}: ankle {ankle}° RMS");
    }
    let peak = c["curves"]["motion"]["knee_deg"]["left"].as_array().unwrap();
    let peak = peak.iter().map(|x| x.as_f64().unwrap()).fold(0.0, f64::max);
    assert!((90.0..=130.0).contains(&peak), "swing knee peak {peak}°");
}

/// RobotExpressive's walk against the DeepMimic walk: today knee 11.8° / 14.1°, hip 10.9° /
/// 14.1° RMS (its straight mid-stance knee, and its knee and hip snapping 45° and 25° as its
/// long foot lets go at toe-off; issue #13's 8° is not met yet). Its swing's knee crests a
/// fifth in, people's three tenths: crested as people's, 13.2° / 15.0° and 12.2° / 14.9°.
#[test]
fn robot_expressive_walks_near_a_captured_walk() {
    let Some(reference) = capture("deepmimic_walk.txt") else { return };
    let model = root().join("../shared/assets/gltf/RobotExpressive.glb");
    assert!(model.exists() || std::env::var("CI").as_deref() != Ok("true"), "RobotExpressive.glb missing under CI");
    if !model.exists() {
        eprintln!("SKIP: RobotExpressive.glb missing; see shared/assets/README.md");
        return;
    }
    let (_, v) = model_against(&model, "walk", "robot-walk", &reference);
    let c = &v["comparison"];
    for side in ["left", "right"] {
        let knee = c["knee_rms_deg"][side].as_f64().unwrap();
        let hip = c["hip_rms_deg"][side].as_f64().unwrap();
        assert!(knee <= 17.0 && hip <= 17.0, "{side}: knee {knee}°, hip {hip}° RMS");
    }
}

/// A retargeted capture written as BVH and read back by `check --rig`: the rig gives the file its
/// heels and toes (a BVH carries neither), so `check` finds the strikes and stances where the
/// retarget measured them, and compares the curves as the core's tests do. Without `--rig` it
/// reads the ankle and its end site: other stances (today 1.40 cm of slip against 0.37) and
/// other steps (hip 3.8° / 3.9° against 3.0° / 2.9°).
#[test]
fn check_with_the_rig_reads_a_retargeted_bvh_as_the_retarget_measured_it() {
    let Some(walk) = capture("cmu_07_12_walk.bvh") else { return };
    let (model, out) = (root().join("examples/mannequin.3ds"), temp("retarget-check").join("walk.bvh"));
    let o =
        bin().arg("retarget").arg(&walk).arg("--to").arg(&model).arg("--out").arg(&out).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let made: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let check = |rig: bool| -> serde_json::Value {
        let mut c = bin();
        c.arg("check").arg(&out).arg("--against").arg(&walk).arg("--json");
        if rig {
            c.arg("--rig").arg(&model);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let slip = |v: &serde_json::Value| v["measurements"]["slip_cm"]["max"].as_f64().unwrap();
    let (with, without) = (check(true), check(false));
    assert!((slip(&with) - slip(&made)).abs() < 0.02, "{} against {}", slip(&with), slip(&made));
    assert!(slip(&without) > slip(&with) + 0.5, "{} / {}", slip(&without), slip(&with));
    for side in ["left", "right"] {
        let hip = with["comparison"]["hip_rms_deg"][side].as_f64().unwrap();
        let knee = with["comparison"]["knee_rms_deg"][side].as_f64().unwrap();
        assert!(hip < 3.5 && knee < 3.5, "{side}: knee {knee}°, hip {hip}°");
    }
}
