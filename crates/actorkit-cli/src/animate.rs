//! `actorkit animate`: a motion made for a rigged model — a biped's gaits, or a many-legged
//! body's — baked, measured and written as glb or BVH.

use crate::{load_model, load_profile, measurement_text, write_atomic};
use actorkit::rig::RigOptions;
use std::path::{Path, PathBuf};

/// What `actorkit animate` was asked (its flags).
pub(crate) struct Args {
    pub model: PathBuf,
    pub motion: String,
    pub out: PathBuf,
    pub seconds: f32,
    pub fps: f32,
    pub interp: String,
    pub amplitude: Vec<String>,
    pub inbetweens: Option<u32>,
    pub limits: Option<PathBuf>,
    pub json: bool,
}

/// `actorkit animate`: a motion made for the rig (rigged in metres), baked, measured, written.
pub(crate) fn animate_command(args: Args) -> Result<(), String> {
    let Args { model, motion, out, seconds, fps, interp, amplitude, inbetweens, limits, json } = args;
    let profile = load_profile(limits.as_deref())?;
    let interp = actorkit::clip::Interp::parse(&interp)
        .ok_or_else(|| format!("--interp \"{interp}\": use linear, slerp or cubic"))?;
    let mut amps = Vec::new();
    for a in &amplitude {
        let (name, t) = a.split_once('=').ok_or_else(|| format!("--amplitude \"{a}\": write NAME=t, e.g. knee=1.5"))?;
        let t: f32 = t.parse().map_err(|_| format!("--amplitude \"{a}\": \"{t}\" is not a number"))?;
        amps.push((name.to_string(), t));
    }
    let kind = motion_kind(&out)?;
    let m = load_model(&model)?;
    let at = |e: actorkit::Error| format!("{}: {e}", model.display());
    // Motions in metres: a model in millimetres walks at a person's pace, not a giant's.
    let rig = actorkit::rig::rig_owned(m, &RigOptions { metric: true, profile, ..Default::default() }).map_err(at)?;
    let req = actorkit::motion::spec::Request {
        spec: motion,
        options: actorkit::motion::gait::Options { fps, seconds, key_every: 2 },
        interp,
        amplitude: amps,
        inbetweens,
    };
    if !matches!(rig.body_plan, actorkit::rig::BodyPlan::Biped | actorkit::rig::BodyPlan::None) {
        return animate_legged(&rig, &req, &out, kind, json).map_err(at);
    }
    let h = actorkit::motion::humanoid::Humanoid::new(&rig).map_err(at)?;
    let made = actorkit::motion::spec::make(&h, &req).map_err(at)?;
    let baked = actorkit::motion::bake::bake(&h.body, Some(&h), &made.clip);
    let (report, violations) = write_biped_motion(&rig, &h, &baked, &out, kind)?;
    let v = serde_json::json!({
        "clip": baked.name,
        "limits_profile": rig.profile,
        "frames": baked.frames(),
        "fps": baked.fps,
        "seconds": (baked.frames().saturating_sub(1)) as f32 / baked.fps,
        "keys": made.clip.keys.len(),
        "interp": made.clip.interp.as_str(),
        "transitions": made.transitions.iter().map(|t| serde_json::json!({"at": t.at, "target": t.target, "frames": t.frames})).collect::<Vec<_>>(),
        "clamps": made.clamps.iter().map(|c| serde_json::json!({"frame": c.frame, "joint": c.joint, "axis": c.axis.as_str(), "by_deg": c.by_deg})).collect::<Vec<_>>(),
        "measurements": report.to_json(Some(violations)),
        "out": out.display().to_string(),
    });
    let text = if json {
        serde_json::to_string_pretty(&v).unwrap() + "\n"
    } else {
        format!(
            "{}: {} frames at {} fps ({} keys), {} transitions, {} clamps\n{}wrote {}\n",
            baked.name,
            baked.frames(),
            baked.fps,
            made.clip.keys.len(),
            made.transitions.len(),
            made.clamps.len(),
            measurement_text(&report, Some(violations)),
            out.display()
        )
    };
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}

/// The motion file an `--out` names: `glb` or `bvh`.
pub(crate) fn motion_kind(out: &Path) -> Result<&'static str, String> {
    match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("glb") => Ok("glb"),
        Some("bvh") => Ok("bvh"),
        _ => Err(format!("{}: --out must end in .glb or .bvh", out.display())),
    }
}

/// Measures a biped's baked motion and writes it (glb with the skin, or BVH); returns the
/// measurements and the limit violations.
pub(crate) fn write_biped_motion(
    rig: &actorkit::rig::Rig,
    h: &actorkit::motion::humanoid::Humanoid,
    baked: &actorkit::motion::bake::Baked,
    out: &Path,
    kind: &str,
) -> Result<(actorkit::motion::measure::Report, usize), String> {
    let report = actorkit::motion::measure::measure(&actorkit::motion::measure::track(h, baked));
    let violations = actorkit::motion::measure::violations(&h.body, &baked.poses);
    let bytes = match kind {
        "glb" => actorkit::export::gltf::write_glb_animated(rig, std::slice::from_ref(baked)),
        _ => actorkit::export::bvh::write(rig, baked).into_bytes(),
    };
    write_atomic(out, &bytes)?;
    Ok((report, violations))
}

/// `animate` for a body with more than two legs: its gaits, the legged bake, per-foot measurements.
fn animate_legged(
    rig: &actorkit::rig::Rig,
    req: &actorkit::motion::spec::Request,
    out: &Path,
    kind: &str,
    json: bool,
) -> actorkit::Result<()> {
    use actorkit::motion::{legged, measure_legs, spec};
    let g = legged::Legged::new(rig)?;
    let made = spec::make_legged(&g, req, &[])?;
    let baked = legged::bake(&g, &made.clip);
    let report = measure_legs::measure(&g, &baked.poses, baked.fps);
    let violations = actorkit::motion::measure::violations(&g.body, &baked.poses);
    let bytes = match kind {
        "glb" => actorkit::export::gltf::write_glb_animated(rig, std::slice::from_ref(&baked)),
        _ => actorkit::export::bvh::write(rig, &baked).into_bytes(),
    };
    write_atomic(out, &bytes).map_err(actorkit::Error::Input)?;
    let names: Vec<String> = g.legs.iter().map(|l| g.body.names[l.upper].clone()).collect();
    let v = serde_json::json!({
        "clip": baked.name,
        "body_plan": rig.body_plan.as_str(),
        "limits_profile": rig.profile,
        "frames": baked.frames(),
        "fps": baked.fps,
        "seconds": (baked.frames().saturating_sub(1)) as f32 / baked.fps,
        "keys": made.clip.keys.len(),
        "transitions": made.transitions.len(),
        "clamps": made.clamps.len(),
        "measurements": report.to_json(&names, violations),
        "out": out.display().to_string(),
    });
    let text = if json {
        serde_json::to_string_pretty(&v).unwrap() + "\n"
    } else {
        let duty: Vec<String> = report.duty.iter().map(|d| format!("{d:.2}")).collect();
        format!(
            "{} ({} legs): {} frames at {} fps, {} transitions, {} clamps\nworst slip {:.2} cm, duty {}, {:.2} strides/s, {:.2} m/s, {} limit violations\nwrote {}\n",
            baked.name,
            g.legs.len(),
            baked.frames(),
            baked.fps,
            made.transitions.len(),
            made.clamps.len(),
            report.max_slip_cm,
            duty.join(" "),
            report.stride_hz,
            report.speed_mps,
            violations,
            out.display()
        )
    };
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}
