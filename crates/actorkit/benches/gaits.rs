//! `make bench`: the time to synthesise and bake each gait of every many-legged model in
//! ../shared/assets (rigged in metres, as `animate` does; a 4 s clip at 30 frames/s; one core,
//! median of 5), skipped with a note where the assets are missing. Then a biped's walk (the default
//! actor and RobotExpressive) and the CMU walk retargeted onto them.

use actorkit::import::{import, Format};
use actorkit::motion::{footfalls, gait, legged};
use actorkit::rig::{rig, RigOptions};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

const MODELS: [&str; 5] = [
    "3ds/ant.3ds",
    "obj/spider.obj",
    "corpus/kenney_cubepet_dog.glb",
    "corpus/kenney_cubepet_elephant.glb",
    "corpus/cow_viewpoint.obj",
];

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets");
    println!("many-legged gaits: synthesis + bake of a 4 s clip at 30 fps (1 core, median of 5)");
    for rel in MODELS {
        let Ok(bytes) = std::fs::read(dir.join(rel)) else {
            println!("  {rel}: missing, skipped (see shared/assets/README.md)");
            continue;
        };
        let folder = dir.join(rel).parent().unwrap().to_path_buf();
        let companion = move |n: &str| std::fs::read(folder.join(n)).ok();
        let model = import(Format::from_file_name(rel).unwrap(), &bytes, &companion).expect("imports");
        let r = rig(&model, &RigOptions { metric: true, ..Default::default() }).expect("rigs");
        let g = legged::Legged::new(&r).expect("legs");
        let mut row = Vec::new();
        for name in footfalls::motions(g.plan) {
            let mut ms = Vec::new();
            for _ in 0..5 {
                let t = Instant::now();
                let clip = footfalls::synthesize(&g, name, &gait::Options::default()).expect("gait");
                black_box(legged::bake(&g, &clip));
                ms.push(t.elapsed().as_secs_f64() * 1e3);
            }
            ms.sort_by(f64::total_cmp);
            row.push(format!("{name} {:.1}", ms[2]));
        }
        println!("  {rel:<38} ms: {}", row.join(", "));
    }
    bipeds(&dir);
}

/// The median of 5 runs of `f`, in ms.
fn median_ms(mut f: impl FnMut()) -> f64 {
    let mut ms: Vec<f64> = (0..5)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    ms[2]
}

fn bipeds(dir: &std::path::Path) {
    println!("bipeds (birds too): a 4 s walk synthesised + baked; the CMU walk 07_02 (164 frames at 60 fps) retargeted + baked (1 core, median of 5)");
    let capture = std::fs::read(dir.join("motion/cmu_07_02_walk.bvh"))
        .ok()
        .map(|b| actorkit::import::bvh::read(&b).expect("reads"));
    let mannequin = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).expect("imports");
    let asset = |rel: &str| {
        std::fs::read(dir.join(rel))
            .ok()
            .map(|b| import(Format::from_file_name(rel).expect("a model"), &b, &|_| None).expect("imports"))
    };
    let mut bipeds = vec![("mannequin", Some(mannequin))];
    for rel in ["gltf/RobotExpressive.glb", "corpus/kenney_cubepet_parrot.glb", "corpus/flamingo_vtk.3ds"] {
        bipeds.push((rel, asset(rel)));
    }
    for (name, model) in bipeds {
        let Some(model) = model else {
            println!("  {name}: missing, skipped (see shared/assets/README.md)");
            continue;
        };
        let r = rig(&model, &RigOptions { metric: true, ..Default::default() }).expect("rigs");
        let h = actorkit::motion::humanoid::Humanoid::new(&r).expect("a biped");
        let walk = median_ms(|| {
            let c = gait::synthesize(&h, gait::Gait::Walk, &gait::Options::default()).expect("walks");
            black_box(actorkit::motion::bake::bake(&h.body, Some(&h), &c));
        });
        let retarget = capture.as_ref().map(|b| {
            median_ms(|| {
                let t = actorkit::motion::retarget::retarget(&h, b, &Default::default()).expect("retargets");
                black_box(actorkit::motion::retarget::bake(&h, &t));
            })
        });
        let retarget = retarget.map(|ms| format!("{ms:.1}")).unwrap_or_else(|| "capture missing".into());
        println!("  {name:<38} walk {walk:.1} ms, retarget {retarget} ms");
    }
}
