//! `actorkit retarget`: a motion capture (BVH) onto a rigged model, feet planted, written as glb
//! or BVH, with what was matched with what.

use crate::animate::{motion_kind, write_biped_motion};
use crate::{load_model, measurement_text};
use actorkit::motion::retarget::{self, Options};
use actorkit::rig::RigOptions;
use std::path::PathBuf;

/// What `actorkit retarget` was asked (its flags).
pub(crate) struct Args {
    pub mocap: PathBuf,
    pub to: PathBuf,
    pub out: PathBuf,
    pub frames: Option<String>,
    pub in_place: bool,
    pub map: Option<PathBuf>,
    pub json: bool,
}

/// A `--map` file: `{"rig joint": "capture joint", …}`.
fn read_map(path: &std::path::Path) -> Result<Vec<(String, String)>, String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(e.to_string()))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| at(e.to_string()))?;
    let pairs = v.as_object().ok_or_else(|| at("a map is an object {\"rig joint\": \"capture joint\"}".into()))?;
    pairs
        .iter()
        .map(|(k, c)| {
            Ok((k.clone(), c.as_str().ok_or_else(|| at(format!("\"{k}\": the capture joint is a name")))?.to_string()))
        })
        .collect()
}

/// `--frames A..B` as a pair.
fn frames(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--frames \"{text}\": write A..B, e.g. 1..240");
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    Ok((a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?))
}

pub(crate) fn retarget_command(args: Args) -> Result<(), String> {
    let Args { mocap, to, out, frames: range, in_place, map, json } = args;
    let map = map.as_deref().map(read_map).transpose()?.unwrap_or_default();
    let kind = motion_kind(&out)?;
    let frames = range.as_deref().map(frames).transpose()?;
    let bytes = std::fs::read(&mocap).map_err(|e| format!("{}: {e}", mocap.display()))?;
    let bvh = actorkit::import::bvh::read(&bytes).map_err(|e| format!("{}: {e}", mocap.display()))?;
    let m = load_model(&to)?;
    let at = |e: actorkit::Error| format!("{}: {e}", to.display());
    let rig = actorkit::rig::rig_owned(m, &RigOptions { metric: true, ..Default::default() }).map_err(at)?;
    let h = actorkit::motion::humanoid::Humanoid::new(&rig).map_err(at)?;
    let r = retarget::retarget(&h, &bvh, &Options { frames, in_place, map })
        .map_err(|e| format!("{}: {e}", mocap.display()))?;
    let mut baked = retarget::bake(&h, &r);
    baked.name = mocap.file_stem().and_then(|s| s.to_str()).unwrap_or("capture").to_string();
    let (report, violations) = write_biped_motion(&rig, &h, &baked, &out, kind)?;
    let text = if json {
        let v = serde_json::json!({
            "frames": [r.frames.0, r.frames.1],
            "skipped_t_pose": r.skipped_t_pose,
            "fps": baked.fps,
            "keys": r.clip.keys.len(),
            "matched": r.mapping.pairs.iter().map(|(a, b)| serde_json::json!({"rig": a, "capture": b})).collect::<Vec<_>>(),
            "left_out": r.mapping.left_out,
            "clamps": r.clamps,
            "capture": r.source.to_json(None),
            "measurements": report.to_json(Some(violations)),
            "out": out.display().to_string(),
        });
        serde_json::to_string_pretty(&v).unwrap() + "\n"
    } else {
        format!(
            "{}: frames {}..{} at {} fps{}, {} keys; {} joints matched, {} of the capture's left out; {} values clamped into the limits\nthe capture at the actor's size: feet skate up to {:.1} cm, cadence {:.1} steps/min, {:.2} m/s\n{}wrote {}\n",
            mocap.display(),
            r.frames.0,
            r.frames.1,
            baked.fps,
            if r.skipped_t_pose { " (its T-pose frame 0 left out)" } else { "" },
            r.clip.keys.len(),
            r.mapping.pairs.len(),
            r.mapping.left_out.len(),
            r.clamps,
            r.source.max_slip_cm,
            r.source.cadence_spm,
            r.source.speed_mps,
            measurement_text(&report, Some(violations)),
            out.display()
        )
    };
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}
