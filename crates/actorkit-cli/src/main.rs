//! The `actorkit` command line: files and flags live here; every stage is the core library's.

use actorkit::import::{self, Format};
use actorkit::rig::{anatomy::Profile, report::report, Rig, RigOptions, Role};
use clap::{Parser, Subcommand};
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
    /// Write the bundled default actor, a chunked humanoid in T-pose, as a 3DS file.
    Mannequin {
        #[arg(long, default_value = "mannequin.3ds")]
        out: PathBuf,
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
        Command::Rig { model, out, json, root, height, limits } => {
            let profile = match &limits {
                Some(p) => {
                    let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
                    Some(Profile::from_json(&text).map_err(|e| format!("{}: {e}", p.display()))?)
                }
                None => None,
            };
            let m = load_model(&model)?;
            let rig = actorkit::rig::rig_owned(m, &RigOptions { root, height, profile })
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
        Command::Mannequin { out } => {
            write_atomic(&out, &actorkit::mannequin::tds_bytes())?;
            let _ = std::io::Write::write_all(&mut std::io::stdout(), format!("wrote {}\n", out.display()).as_bytes());
            Ok(())
        }
    }
}

/// Reads a model file and the files it refers to (an OBJ's .mtl, a .gltf's buffers) beside it.
fn load_model(path: &Path) -> Result<actorkit::Model, String> {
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
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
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
        "height {:.3} m, facing {}, {}",
        rig.height,
        rig.facing,
        if rig.humanoid { "humanoid" } else { "not humanoid (generic joint names)" }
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
