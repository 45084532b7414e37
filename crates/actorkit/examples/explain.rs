//! Prints the joint tree the rigger builds for a model: `cargo run --release --example explain --
//! FILE [--geometry-only]` (the latter ignores the file's own hierarchy, as the tests do).

use actorkit::import::{import, Format};
use actorkit::rig::{rig, RigOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: explain FILE [--geometry-only]");
        std::process::exit(2);
    };
    let bytes = std::fs::read(path).expect("readable file");
    let dir = std::path::Path::new(path).parent().unwrap().to_path_buf();
    let companion = move |n: &str| std::fs::read(dir.join(n)).ok();
    let mut model = import(Format::from_file_name(path).expect("known format"), &bytes, &companion).expect("imports");
    if args.iter().any(|a| a == "--geometry-only") {
        for p in &mut model.parts {
            p.parent_hint = None;
        }
    }
    let r = rig(&model, &RigOptions::default()).expect("rigs");
    for j in &r.skeleton.joints {
        let depth = std::iter::successors(j.parent, |&p| r.skeleton.joints[p].parent).count();
        println!(
            "{}{} [{}] {:?} by {}",
            "  ".repeat(depth),
            j.name,
            r.parts[j.part].name,
            j.position.to_array(),
            j.found_by.as_str()
        );
    }
}
