//! `actorkit check FILE --against REF`: a motion's knee, hip and ankle curves over the gait cycle
//! beside another's (a capture's), RMS after phase alignment, with both cadences and speeds.

use actorkit::import::motion::{self, Motion};
use actorkit::motion::check;
use actorkit::motion::curves;
use actorkit::motion::measure::{measure, Trace};
use std::path::Path;

/// A motion file (BVH, or glb: one actor of a scene glb by name).
pub(crate) fn read_motion(file: &Path, actor: Option<&str>) -> Result<Motion, String> {
    let name = file.display().to_string();
    let bytes = std::fs::read(file).map_err(|e| format!("{name}: {e}"))?;
    match file.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("bvh") => Ok(motion::from_bvh(&actorkit::import::bvh::read(&bytes).map_err(|e| format!("{name}: {e}"))?)),
        Some("glb") => motion::from_glb_actor(&bytes, actor).map_err(|e| format!("{name}: {e}")),
        _ => Err(format!("{name}: check reads .bvh or .glb files")),
    }
}

/// A reference motion's legs: a BVH or glb as `check` reads it, or a DeepMimic clip (.txt or
/// .json, a loop repeated).
fn reference_trace(reference: &Path) -> Result<Trace, String> {
    let name = reference.display().to_string();
    match reference.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("txt" | "json") => {
            let bytes = std::fs::read(reference).map_err(|e| format!("{name}: {e}"))?;
            let clip = actorkit::import::deepmimic::read(&bytes).map_err(|e| format!("{name}: {e}"))?;
            Ok(check::deepmimic_trace(&clip))
        }
        _ => check::trace(&read_motion(reference, None)?).map_err(|e| format!("{name}: {e}")),
    }
}

/// The comparison as JSON and as text.
pub(crate) fn against(file: &Path, m: &Motion, reference: &Path) -> Result<(serde_json::Value, String), String> {
    let ta = check::trace(m).map_err(|e| format!("{}: {e}", file.display()))?;
    let tb = reference_trace(reference)?;
    let cycles = |t, p: &Path| {
        curves::of(t).ok_or_else(|| format!("{}: no step to measure (a strike of each foot)", p.display()))
    };
    let (ca, cb) = (cycles(&ta, file)?, cycles(&tb, reference)?);
    let c = curves::compare(&ca, &cb);
    let (ma, mb) = (measure(&ta), measure(&tb));
    let v = serde_json::json!({
        "against": reference.display().to_string(),
        "knee_rms_deg": {"left": c.knee_rms[0], "right": c.knee_rms[1]},
        "hip_rms_deg": {"left": c.hip_rms[0], "right": c.hip_rms[1]},
        "ankle_rms_deg": c.ankle_rms.map(|a| serde_json::json!({"left": a[0], "right": a[1]})),
        "phase_shift": c.shift as f32 / curves::PHASES as f32,
        "cycles": [ca.cycles, cb.cycles],
        "cycle_s": [ca.cycle_s, cb.cycle_s],
        "cadence_spm": [ma.cadence_spm, mb.cadence_spm],
        "speed_mps": [ma.speed_mps, mb.speed_mps],
        "curves": {"motion": curves_json(&ca, 0), "against": curves_json(&cb, c.shift)},
    });
    let ankle = c.ankle_rms.map_or(String::new(), |a| format!(", ankle RMS {:.1}° / {:.1}°", a[0], a[1]));
    let text = format!(
        "against {}: knee RMS {:.1}° / {:.1}°, hip RMS {:.1}° / {:.1}°{ankle} (left / right, phase shifted {:.0} %)\ncycle {:.2} s vs {:.2} s ({} and {} cycles), cadence {:.1} vs {:.1} steps/min, speed {:.2} vs {:.2} m/s\n",
        reference.display(),
        c.knee_rms[0],
        c.knee_rms[1],
        c.hip_rms[0],
        c.hip_rms[1],
        100.0 * c.shift as f32 / curves::PHASES as f32,
        ca.cycle_s,
        cb.cycle_s,
        ca.cycles,
        cb.cycles,
        ma.cadence_spm,
        mb.cadence_spm,
        ma.speed_mps,
        mb.speed_mps,
    );
    Ok((v, text))
}

/// A motion's knee, hip and ankle curves (degrees per phase, left and right), read from `shift`
/// phases on (the reference's, so both line up).
fn curves_json(c: &curves::Curves, shift: usize) -> serde_json::Value {
    let at = |v: &[f32]| -> Vec<f32> { (0..curves::PHASES).map(|i| v[(i + shift) % curves::PHASES]).collect() };
    serde_json::json!({
        "knee_deg": {"left": at(&c.knee[0]), "right": at(&c.knee[1])},
        "hip_deg": {"left": at(&c.hip[0]), "right": at(&c.hip[1])},
        "ankle_deg": c.ankle.as_ref().map(|a| serde_json::json!({"left": at(&a[0]), "right": at(&a[1])})),
    })
}
