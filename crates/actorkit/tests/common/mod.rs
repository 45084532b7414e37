//! Shared helpers for tests that read the third-party models in `../shared/assets/`.

// Each test file uses some of these.
#![allow(dead_code)]

use actorkit::import::{import, Format};
use actorkit::rig::{rig, Rig, RigOptions};
use std::path::PathBuf;

pub fn assets_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets")
}

/// Reads an asset. Missing: fails under CI (`CI=true`), skips with a printed reason elsewhere.
pub fn asset(rel: &str) -> Option<Vec<u8>> {
    let path = assets_dir().join(rel);
    match std::fs::read(&path) {
        Ok(b) => Some(b),
        Err(e) => {
            if std::env::var("CI").map(|v| v == "true").unwrap_or(false) {
                panic!("asset {} is missing under CI: {e}", path.display());
            }
            eprintln!("SKIP: asset {} is missing ({e}); see shared/assets/README.md", path.display());
            None
        }
    }
}

pub fn rig_asset(rel: &str) -> Option<Rig> {
    rig_asset_with(rel, &RigOptions::default())
}

/// [`rig_asset`] in metres where the model's size says it is in other units (as the CLI rigs).
#[allow(dead_code)]
pub fn rig_metric(rel: &str) -> Option<Rig> {
    rig_asset_with(rel, &RigOptions { metric: true, ..Default::default() })
}

fn rig_asset_with(rel: &str, opts: &RigOptions) -> Option<Rig> {
    let bytes = asset(rel)?;
    let dir = assets_dir().join(rel).parent().unwrap().to_path_buf();
    let companion = move |name: &str| std::fs::read(dir.join(name)).ok();
    let model = import(Format::from_file_name(rel).unwrap(), &bytes, &companion).expect("imports");
    Some(rig(&model, opts).expect("rigs"))
}

/// The name of the part whose joint is the parent of the joint that moves `part`.
pub fn parent_part(r: &Rig, part: &str) -> Option<String> {
    let p = r.parts.iter().find(|p| p.name == part || p.object == part)?;
    let j = p.joint?;
    let parent = r.skeleton.joints[j].parent?;
    Some(r.parts[r.skeleton.joints[parent].part].name.clone())
}

pub fn joint_of(r: &Rig, part: &str) -> Option<usize> {
    r.parts.iter().find(|p| p.name == part || p.object == part).and_then(|p| p.joint)
}

/// The fastest any joint turns about any axis from one frame to the next over `frames` (rad).
pub fn fastest_turn(body: &actorkit::pose::Body, clip: &actorkit::clip::Clip, frames: std::ops::Range<u32>) -> f32 {
    use actorkit::rig::anatomy::Axis;
    frames
        .map(|f| {
            let (p, q) = (clip.sample(body, f as f32), clip.sample(body, f as f32 + 1.0));
            (1..body.len())
                .flat_map(|j| Axis::ALL.map(|a| (q.angles[j].get(a) - p.angles[j].get(a)).abs()))
                .fold(0.0, f32::max)
        })
        .fold(0.0, f32::max)
}

/// An edit of a motion request.
pub type Tweak = Box<dyn Fn(&mut actorkit::motion::spec::Request)>;

/// Every kind of motion and edit the slip and limit targets cover: each gait, a sequence with
/// transitions, a blend, amplitude ×0.5 and ×2 (whole clip, per kind, per joint), in-betweens
/// halved and doubled, and the other interpolations.
pub fn motion_cases() -> Vec<(&'static str, Tweak)> {
    use actorkit::clip::Interp;
    vec![
        ("walk", Box::new(|_| {})),
        ("run", Box::new(|_| {})),
        ("mark-time", Box::new(|_| {})),
        ("jump", Box::new(|_| {})),
        ("stand", Box::new(|_| {})),
        ("walk,run,walk", Box::new(|_| {})),
        ("walk:60+run:40", Box::new(|_| {})),
        ("walk", Box::new(|r| r.amplitude = vec![("all".into(), 0.5)])),
        ("walk", Box::new(|r| r.amplitude = vec![("all".into(), 2.0)])),
        ("walk", Box::new(|r| r.amplitude = vec![("knee".into(), 1.5), ("shoulder_l".into(), 2.0)])),
        ("walk", Box::new(|r| r.inbetweens = Some(0))),
        ("walk", Box::new(|r| r.inbetweens = Some(2))),
        ("walk", Box::new(|r| r.inbetweens = Some(3))),
        ("run", Box::new(|r| r.interp = Interp::Cubic)),
        ("walk", Box::new(|r| r.interp = Interp::Slerp)),
    ]
}
