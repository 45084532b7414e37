//! The `actorkit` command line: files and flags live here; every stage is the core library's.

use actorkit::import::{self, Format};
use actorkit::rig::{anatomy::Profile, report::report, Rig, RigOptions, Role};
use actorkit::scene::stage::{stage_with, Cast, Loaders, Staged};
use clap::{Parser, Subcommand};

mod animate;
mod compare;
mod retarget;
mod serve;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "actorkit",
    version,
    about = "Virtual actors from chunked surface models: automatic skeleton, motion, export."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the skeleton of a chunked model (3DS, PRJ, OBJ, glTF, GLB) and optionally write a rigged glb.
    Rig {
        model: PathBuf,
        /// Write the rigged actor (bind pose) as glTF binary.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the rig report as JSON instead of the summary.
        #[arg(long)]
        json: bool,
        /// Use this part as the root instead of the chest-like part.
        #[arg(long)]
        root: Option<String>,
        /// Rescale the actor to this height in metres.
        #[arg(long)]
        height: Option<f32>,
        /// Joint limit profile (JSON, same schema as the bundled GB 10000-88 table).
        #[arg(long)]
        limits: Option<PathBuf>,
    },
    /// Make a motion for a rigged model and write it as glb (skin + animation) or BVH.
    Animate {
        model: PathBuf,
        /// walk | run | jump | mark-time | stand; a sequence walk,run,walk; a blend walk:60+run:40.
        #[arg(long)]
        motion: String,
        #[arg(long)]
        out: PathBuf,
        /// Length of each motion in seconds.
        #[arg(long, default_value_t = 6.0)]
        seconds: f32,
        #[arg(long, default_value_t = 30.0)]
        fps: f32,
        /// linear (the paper's Eq. 2) | slerp | cubic.
        #[arg(long, default_value = "linear")]
        interp: String,
        /// NAME=t: multiply the rotations of a joint, a joint kind or `all` by t (repeatable).
        #[arg(long)]
        amplitude: Vec<String>,
        /// Number of in-between frames between keys (fewer = faster).
        #[arg(long)]
        inbetweens: Option<u32>,
        /// Joint limit profile (JSON), instead of the bundled table for the body plan.
        #[arg(long)]
        limits: Option<PathBuf>,
        /// Print what was made as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Put a motion capture (BVH) on a rigged model: joints matched by name, feet planted, limits kept.
    Retarget {
        mocap: PathBuf,
        /// The model to move (rigged in metres).
        #[arg(long)]
        to: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// The capture's frames A..B (default: all, a leading T-pose left out).
        #[arg(long)]
        frames: Option<String>,
        /// Keep the actor on the spot.
        #[arg(long)]
        in_place: bool,
        /// Rig joint → capture joint pairs (JSON object) that overrule the matching by name.
        #[arg(long)]
        map: Option<PathBuf>,
        /// Print what was matched and measured as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Measure a motion file (BVH or glb): foot slip, knee flexion, cadence, speed, limit violations.
    Check {
        file: PathBuf,
        /// The rigged model a BVH belongs to (for joint limits).
        #[arg(long)]
        rig: Option<PathBuf>,
        /// In a scene glb (`scene play --out`), the actor to measure (default: the first).
        #[arg(long)]
        actor: Option<String>,
        /// Compare the knee and hip curves over the gait cycle with another motion (a BVH
        /// capture or a glb): RMS after phase alignment, cadence and speed of both.
        #[arg(long)]
        against: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Scenes: actors on path points on one timeline (JSON, version 1; see docs/scene.md).
    Scene {
        #[command(subcommand)]
        command: SceneCommand,
    },
    /// Serve the studio (the built web app, static files) on this machine.
    Studio {
        /// The built studio (`make studio` writes it).
        #[arg(long, default_value = "studio/dist")]
        dir: PathBuf,
        /// Port to listen on (0 = any free port).
        #[arg(long, default_value_t = 8080)]
        port: u16,
        /// Address to bind; the default keeps the studio on this machine.
        #[arg(long, default_value = "127.0.0.1")]
        host: String,
    },
    /// Write the bundled default actor, a chunked humanoid in T-pose, as a 3DS file.
    Mannequin {
        #[arg(long, default_value = "mannequin.3ds")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum SceneCommand {
    /// Validate a scene and print each actor's schedule: point, frame, time, speed, gait.
    Check {
        scene: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Play a scene: write the time–position report (CSV).
    Play {
        scene: PathBuf,
        /// Playback frame rate (the positions do not depend on it).
        #[arg(long)]
        fps: Option<f32>,
        /// Write the time–position report here (CSV: t,actor,x,y,z,heading_deg,speed_mps,action).
        #[arg(long)]
        report: Option<PathBuf>,
        /// Seconds between report rows.
        #[arg(long, default_value_t = 0.05)]
        report_step: f32,
        /// Line of sight ACTOR:TARGET (TARGET an actor or x,y,z), repeatable: written beside the
        /// report as <report>.los.csv (t,from,to,visible,distance_m,blocked_by).
        #[arg(long)]
        los: Vec<String>,
        /// Write the animated scene here (GLB: every actor walking its schedule, the box props).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Rig { model, out, json, root, height, limits } => rig_command(model, out, json, root, height, limits),
        Command::Animate { model, motion, out, seconds, fps, interp, amplitude, inbetweens, limits, json } => {
            let a = animate::Args { model, motion, out, seconds, fps, interp, amplitude, inbetweens, limits, json };
            animate::animate_command(a)
        }
        Command::Retarget { mocap, to, out, frames, in_place, map, json } => {
            retarget::retarget_command(retarget::Args { mocap, to, out, frames, in_place, map, json })
        }
        Command::Check { file, rig, actor, against, json } => check_command(file, rig, actor, against, json),
        Command::Scene { command } => match command {
            SceneCommand::Check { scene, json } => {
                let (st, _) = load_scene(&scene)?;
                let text = if json {
                    serde_json::to_string_pretty(&st.schedule_json()).unwrap() + "\n"
                } else {
                    schedule_text(&scene, &st.scene, &st.schedules)
                };
                let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
                Ok(())
            }
            SceneCommand::Play { scene, fps, report, report_step, los, out } => {
                scene_play_command(scene, fps, report, report_step, los, out)
            }
        },
        Command::Studio { dir, port, host } => serve::run(&dir, &host, port),
        Command::Mannequin { out } => {
            write_atomic(&out, &actorkit::mannequin::tds_bytes())?;
            let _ = std::io::Write::write_all(&mut std::io::stdout(), format!("wrote {}\n", out.display()).as_bytes());
            Ok(())
        }
    }
}

/// `actorkit rig`: the rig report or summary, and the rigged glb.
fn rig_command(
    model: PathBuf,
    out: Option<PathBuf>,
    json: bool,
    root: Option<String>,
    height: Option<f32>,
    limits: Option<PathBuf>,
) -> Result<(), String> {
    let profile = load_profile(limits.as_deref())?;
    let m = load_model(&model)?;
    let rig = actorkit::rig::rig_owned(m, &RigOptions { root, height, profile, metric: false })
        .map_err(|e| format!("{}: {e}", model.display()))?;
    if let Some(out) = &out {
        write_atomic(out, &actorkit::export::gltf::write_glb(&rig))?;
    }
    let text = if json {
        serde_json::to_string_pretty(&report(&rig)).expect("report serialises") + "\n"
    } else {
        summary(&model, &rig, out.as_deref())
    };
    // A closed pipe (`| head`) is not an error worth a message.
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}

/// `actorkit check`: the measurements of a BVH or glb motion file.
fn check_command(
    file: PathBuf,
    rig: Option<PathBuf>,
    actor: Option<String>,
    against: Option<PathBuf>,
    json: bool,
) -> Result<(), String> {
    let name = file.display().to_string();
    let mut motion = compare::read_motion(&file, actor.as_deref())?;
    let body = match &rig {
        Some(r) => {
            let m = load_model(r)?;
            // In metres, as `animate` and `retarget` rig it: the rig's soles go onto a BVH.
            let rg = actorkit::rig::rig_owned(m, &RigOptions { metric: true, ..Default::default() })
                .map_err(|e| format!("{}: {e}", r.display()))?;
            if let Ok(h) = actorkit::motion::humanoid::Humanoid::new(&rg) {
                actorkit::motion::check::soles_from_rig(&mut motion, &h);
            }
            Some(actorkit::pose::Body::new(&rg))
        }
        None => None,
    };
    let c = actorkit::motion::check::check(&motion, body.as_ref()).map_err(|e| format!("{name}: {e}"))?;
    if let Some((legs, r)) = &c.legs {
        let v = r.to_json(legs, c.violations.unwrap_or(0));
        let text = if json {
            serde_json::to_string_pretty(
                &serde_json::json!({"file": name, "frames": c.frames, "fps": c.fps, "measurements": v}),
            )
            .unwrap()
                + "\n"
        } else {
            let feet: Vec<String> =
                legs.iter().zip(&r.duty).zip(&r.phase).map(|((l, d), p)| format!("{l} {d:.2}@{p:.2}")).collect();
            format!(
                "{name}: {} frames at {:.1} fps, {} legs\nworst slip {:.2} cm, {:.2} strides/s, {:.2} m/s, sink {:.2} cm\nduty@phase per foot: {}\n{}\n",
                c.frames,
                c.fps,
                legs.len(),
                r.max_slip_cm,
                r.stride_hz,
                r.speed_mps,
                r.sink_cm,
                feet.join(", "),
                c.violations.map_or("limit violations: unknown (no anatomy)".into(), |v| format!("limit violations: {v}"))
            )
        };
        let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
        return Ok(());
    }
    let compared = against.as_deref().map(|r| compare::against(&file, &motion, r)).transpose()?;
    let text = if json {
        let mut v = serde_json::json!({"file": name, "frames": c.frames, "fps": c.fps, "measurements": c.report.to_json(c.violations)});
        if let Some((cmp, _)) = &compared {
            v["comparison"] = cmp.clone();
        }
        serde_json::to_string_pretty(&v).unwrap() + "\n"
    } else {
        let more = compared.map(|(_, t)| t).unwrap_or_default();
        format!("{name}: {} frames at {:.1} fps\n{}{more}", c.frames, c.fps, measurement_text(&c.report, c.violations))
    };
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}

/// `actorkit scene play`: the scene glb, the time–position report and its sight lines.
fn scene_play_command(
    scene: PathBuf,
    fps: Option<f32>,
    report: Option<PathBuf>,
    report_step: f32,
    los: Vec<String>,
    out: Option<PathBuf>,
) -> Result<(), String> {
    if !(report_step.is_finite() && report_step >= 0.001) {
        return Err(format!("--report-step must be at least 0.001 seconds, not {report_step}"));
    }
    if let Some(f) = fps {
        if !(f.is_finite() && f > 0.0) {
            return Err(format!("--fps must be positive, not {f}"));
        }
    }
    let (st, mut cast) = load_scene(&scene)?;
    let at = |e: actorkit::Error| format!("{}: {e}", scene.display());
    if let Some(out) = &out {
        if out.extension().and_then(|e| e.to_str()) != Some("glb") {
            return Err(format!("{}: --out must end in .glb", out.display()));
        }
        let glb = st.glb(&mut cast, fps.unwrap_or(st.scene.fps)).map_err(at)?;
        write_atomic(out, &glb)?;
        println!("{}: {} actors; wrote {}", scene.display(), st.schedules.len(), out.display());
        if report.is_none() {
            return Ok(());
        }
    }
    let csv = st.report(report_step);
    // Sight lines first, so a bad --los leaves no report behind.
    let sight = if los.is_empty() {
        None
    } else {
        let report = report.as_ref().ok_or("--los writes beside the report: give --report FILE.csv too")?;
        Some((report.with_extension("los.csv"), st.sight_csv(&cast, &los, report_step).map_err(at)?))
    };
    match &report {
        Some(path) => {
            if let Some((p, text)) = &sight {
                write_atomic(p, text.as_bytes())?;
            }
            write_atomic(path, csv.as_bytes())?;
            println!("{}: {} actors, {:.2} s; wrote {}", scene.display(), st.schedules.len(), st.end(), path.display());
        }
        None => {
            let _ = std::io::Write::write_all(&mut std::io::stdout(), csv.as_bytes());
        }
    }
    Ok(())
}

/// Reads a scene file and stages it: each actor's model rigged (paths relative to the scene file),
/// the captured clips it plays retargeted onto it, and scheduled; each prop's model loaded.
fn load_scene(path: &Path) -> Result<(Staged, Cast), String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    let sc = actorkit::scene::format::parse(&text).map_err(|e| format!("{name}: {e}"))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut load = |f: &str| -> Result<actorkit::Model, String> {
        let file = dir.join(f);
        if !file.exists() {
            return Err(format!("{} does not exist", file.display()));
        }
        load_model(&file)
    };
    let mut capture = |f: &str| -> Result<actorkit::import::bvh::Bvh, String> {
        let file = dir.join(f);
        let bytes = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        actorkit::import::bvh::read(&bytes).map_err(|e| format!("{}: {e}", file.display()))
    };
    let mut cast = Cast::default();
    let loaders = Loaders { model: &mut load, capture: &mut capture };
    let st = stage_with(sc, &mut cast, loaders).map_err(|e| format!("{name}: {e}"))?;
    Ok((st, cast))
}

fn schedule_text(
    path: &Path,
    sc: &actorkit::scene::format::Scene,
    schedules: &[actorkit::scene::schedule::Schedule],
) -> String {
    use std::fmt::Write;
    let mut t = format!("{}: {} actors at {} fps\n", path.display(), schedules.len(), sc.fps);
    for (s, a) in schedules.iter().zip(&sc.actors) {
        let Some(p) = a.path.as_ref() else {
            let end = s.state(s.end());
            let n = a.input.as_ref().map(Vec::len).unwrap_or(0);
            let _ = writeln!(
                t,
                "{}: replays {n} recorded commands; at {:.3} s it is at ({:.2}, {:.2}) heading {:.0}°",
                s.actor,
                s.end(),
                end.pos.x,
                end.pos.y,
                end.heading_deg
            );
            continue;
        };
        let _ = writeln!(t, "{}: starts at ({}, {}) heading {:.0}°", s.actor, p[0].at[0], p[0].at[1], s.start_heading);
        let _ = writeln!(
            t,
            "  {:>5} {:>16} {:>10} {:>8} {:>8} {:>8}  gait",
            "point", "at", "action", "frame", "time s", "m/s"
        );
        for g in &s.segments {
            let at = p[g.entry].at;
            let _ = writeln!(
                t,
                "  {:>5} {:>16} {:>10} {:>8.1} {:>8.3} {:>8.2}  {}",
                g.entry,
                format!("({:.2}, {:.2})", at[0], at[1]),
                g.action.as_str(),
                g.end * sc.fps,
                g.end,
                g.speed,
                g.gait
            );
        }
        for w in &s.warnings {
            let _ = writeln!(t, "  warning: {w}");
        }
    }
    t
}

pub(crate) fn measurement_text(r: &actorkit::motion::measure::Report, violations: Option<usize>) -> String {
    format!(
        "foot slip: worst {:.2} cm over {} stances; deepest sole {:.2} cm below the ground\npeak knee flexion: left {:.1}°, right {:.1}°; fastest {:.0} / {:.0}°/s\ncadence {:.1} steps/min, speed {:.2} m/s\nlimit violations: {}\n",
        r.max_slip_cm,
        r.stances,
        r.sink_cm,
        r.knee_peak_deg[0],
        r.knee_peak_deg[1],
        r.knee_speed_dps[0],
        r.knee_speed_dps[1],
        r.cadence_spm,
        r.speed_mps,
        violations.map(|v| v.to_string()).unwrap_or_else(|| "unknown (no anatomy: pass --rig MODEL)".into())
    )
}

/// Reads a model file and the files it refers to (an OBJ's .mtl, a .gltf's buffers) beside it.
/// A `--limits` file as a limit profile (none given: none).
pub(crate) fn load_profile(path: Option<&Path>) -> Result<Option<Profile>, String> {
    let Some(p) = path else { return Ok(None) };
    let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(Some(Profile::from_json(&text).map_err(|e| format!("{}: {e}", p.display()))?))
}

pub(crate) fn load_model(path: &Path) -> Result<actorkit::Model, String> {
    let name = path.display().to_string();
    let format = Format::from_file_name(&name)
        .ok_or_else(|| format!("{name}: unknown model format (expected .3ds, .prj, .obj, .gltf or .glb)"))?;
    let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let companion = move |rel: &str| -> Option<Vec<u8>> {
        let rel = Path::new(rel);
        if rel.is_absolute() || rel.components().any(|c| matches!(c, std::path::Component::ParentDir)) {
            return None; // a model may only refer to files beside it
        }
        std::fs::read(dir.join(rel)).ok()
    };
    import::import(format, &bytes, &companion).map_err(|e| format!("{name}: {e}"))
}

/// Writes to a temporary name beside the target, then renames: no partial output on failure.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let tmp =
        dir.join(format!(".{}.{}.tmp", path.file_name().and_then(|n| n.to_str()).unwrap_or("out"), std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: {e}", path.display())
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: {e}", path.display())
    })
}

fn summary(path: &Path, rig: &Rig, out: Option<&Path>) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let j = &rig.skeleton.joints;
    let count = |r: Role| rig.parts.iter().filter(|p| p.role == r).count();
    let _ = writeln!(
        s,
        "{}: {} parts ({} body, {} accessories, {} scenery), {} triangles",
        path.display(),
        rig.parts.len(),
        count(Role::Body),
        count(Role::Accessory),
        count(Role::Scenery),
        rig.model.triangle_count()
    );
    let _ = writeln!(
        s,
        "height {:.3} m, facing {}, {}, {} legs ({}){}",
        rig.height,
        rig.facing,
        rig.body_plan.as_str(),
        rig.legs.len(),
        rig.legs.iter().map(|l| rig.skeleton.joints[l[0]].name.as_str()).collect::<Vec<_>>().join(", "),
        if rig.humanoid { ", humanoid" } else { "" }
    );
    let _ = writeln!(s, "{} joints, root \"{}\":", j.len(), j.first().map(|x| x.name.as_str()).unwrap_or("-"));
    fn walk(s: &mut String, j: &[actorkit::rig::Joint], rig: &Rig, i: usize, depth: usize) {
        let x = &j[i];
        let _ = writeln!(
            s,
            "  {}{:<14} {:<9} {:<6} at ({:7.3}, {:7.3}, {:7.3})  by {:<8} part \"{}\"",
            "  ".repeat(depth),
            x.name,
            x.kind.as_str(),
            format!("{:?}", x.side).to_lowercase(),
            x.position.x,
            x.position.y,
            x.position.z,
            x.found_by.as_str(),
            rig.parts[x.part].name
        );
        for k in 0..j.len() {
            if j[k].parent == Some(i) {
                walk(s, j, rig, k, depth + 1);
            }
        }
    }
    if !j.is_empty() {
        walk(&mut s, j, rig, 0, 0);
    }
    for p in rig.parts.iter().filter(|p| p.role == Role::Accessory) {
        let _ =
            writeln!(s, "  accessory \"{}\" rides on {}", p.name, p.joint.map(|k| j[k].name.as_str()).unwrap_or("-"));
    }
    for w in &rig.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    if let Some(o) = out {
        let _ = writeln!(s, "wrote {}", o.display());
    }
    s
}
