//! `make corpus`: one row per model under a folder (default ../shared/assets): milliseconds to
//! rig (median of 5 on this machine), parts, joints (inferred ones), body plan, legs, and for a
//! plan with gaits the walk's worst slip and limit violations (as `animate` makes it, in
//! metres) — or why it has none.

use actorkit::import::{import, Format};
use actorkit::motion::{bake, gait, humanoid::Humanoid, measure};
use actorkit::rig::{rig, BodyPlan, FoundBy, RigOptions, Role};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn models(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            models(&p, out);
        } else if p.to_str().and_then(Format::from_file_name).is_some() {
            out.push(p);
        }
    }
}

/// Every stepping gait of a many-legged rig: `walk 0.71/0` (worst slip in cm / limit violations).
fn legged_gaits(r: &actorkit::rig::Rig) -> String {
    use actorkit::motion::{footfalls, legged, measure_legs};
    let g = match legged::Legged::new(r) {
        Ok(g) => g,
        Err(e) => return e.to_string().replace("no gait for this rig: ", "no gait: "),
    };
    let mut out = Vec::new();
    for p in footfalls::patterns(g.plan) {
        let row = match footfalls::synthesize(&g, p.name, &gait::Options::default()) {
            Err(e) => e.to_string(),
            Ok(clip) => {
                let b = legged::bake(&g, &clip);
                let m = measure_legs::measure(&g, &b.poses, b.fps);
                format!("{} {:.2}/{}", p.name, m.max_slip_cm, measure::violations(&g.body, &b.poses))
            }
        };
        out.push(row);
    }
    out.join(", ")
}

/// A capture retargeted onto the rig: `; capture: worst slip cm, violations, knee peak (the capture's)`.
fn captured(h: &Humanoid, b: &actorkit::import::bvh::Bvh) -> String {
    match actorkit::motion::retarget::retarget(h, b, &Default::default()) {
        Err(e) => format!("; capture: {e}"),
        Ok(r) => {
            let baked = actorkit::motion::retarget::bake(h, &r);
            let m = measure::measure(&measure::track(h, &baked));
            let v = measure::violations(&h.body, &baked.poses);
            let knee = m.knee_peak_deg[0].max(m.knee_peak_deg[1]);
            let theirs = r.source.knee_peak_deg[0].max(r.source.knee_peak_deg[1]);
            format!("; capture {:.2} cm, {v}, knee {knee:.0}° ({theirs:.0}°)", m.max_slip_cm)
        }
    }
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "../shared/assets".into()));
    let mut files = Vec::new();
    models(&dir, &mut files);
    if files.is_empty() {
        eprintln!("no models under {}", dir.display());
        std::process::exit(1);
    }
    println!(
        "{:<44} {:>8} {:>11} {:>10} {:<10} {:>4}  {}",
        "model",
        "rig ms",
        "parts b/a",
        "joints(i)",
        "plan",
        "legs",
        "walk: worst slip, violations, the knee's fastest turn (many legs: each gait, cm/violations); the CMU walk retargeted: slip, violations, knee peak (capture's)"
    );
    // The CMU walk, retargeted onto every biped that walks.
    let capture =
        std::fs::read(dir.join("motion/cmu_07_02_walk.bvh")).ok().and_then(|b| actorkit::import::bvh::read(&b).ok());
    for path in files {
        let name = path.strip_prefix(&dir).unwrap_or(&path).display().to_string();
        let row = (|| -> Result<String, String> {
            let bytes = std::fs::read(&path).map_err(|e| e.to_string())?;
            let folder = path.parent().unwrap_or(Path::new(".")).to_path_buf();
            let companion = move |n: &str| std::fs::read(folder.join(n)).ok();
            let format = Format::from_file_name(path.to_str().unwrap_or_default()).ok_or("unknown format")?;
            let model = import(format, &bytes, &companion).map_err(|e| e.to_string())?;
            let mut times = Vec::new();
            let mut rigged = None;
            for _ in 0..5 {
                let t = Instant::now();
                rigged = Some(rig(&model, &RigOptions::default()).map_err(|e| e.to_string())?);
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(f64::total_cmp);
            let r = rigged.unwrap();
            let count = |role: Role| r.parts.iter().filter(|p| p.role == role).count();
            let inferred = r.skeleton.joints.iter().filter(|j| j.found_by == FoundBy::Inferred).count();
            // The walk as `animate` makes it: the model read in its guessed unit, rigged in metres.
            let metric = rig(&model, &RigOptions { metric: true, ..Default::default() }).map_err(|e| e.to_string())?;
            let legged = !matches!(metric.body_plan, BodyPlan::Biped | BodyPlan::None);
            let walk = if legged {
                legged_gaits(&metric)
            } else {
                match Humanoid::new(&metric) {
                    Err(e) => e.to_string().replace("no gait for this rig: ", "no gait: "),
                    Ok(h) => match gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()) {
                        Err(e) => e.to_string(),
                        Ok(clip) => {
                            let b = bake::bake(&h.body, Some(&h), &clip);
                            let m = measure::measure(&measure::track(&h, &b));
                            let v = measure::violations(&h.body, &b.poses);
                            format!(
                                "{:.2} cm, {v}, knee ≤ {:.0}°/s{}",
                                m.max_slip_cm,
                                m.knee_speed_dps[0].max(m.knee_speed_dps[1]),
                                capture.as_ref().map(|c| captured(&h, c)).unwrap_or_default()
                            )
                        }
                    },
                }
            };
            Ok(format!(
                "{:>8.1} {:>11} {:>10} {:<10} {:>4}  {}",
                times[2],
                format!("{}/{}", count(Role::Body), count(Role::Accessory)),
                format!("{}({})", r.skeleton.joints.len(), inferred),
                r.body_plan.as_str(),
                r.legs.len(),
                walk
            ))
        })();
        match row {
            Ok(r) => println!("{name:<44} {r}"),
            Err(e) => println!("{name:<44} error: {e}"),
        }
    }
}
