//! `make bench`: rigging speed, one core, medians of several runs:
//!  - the default mannequin (open boundaries) subdivided to growing sizes, with the ratio to one
//!    plain pass over the same index buffer measured in the same run (so machine noise cancels);
//!  - a generated chain of 40 closed boxes, overlapping at each joint (every joint by contact),
//!    subdivided to growing sizes up to 2 M triangles;
//!  - every model of ../shared/assets (skipped, with a note, where they are missing).

use actorkit::import::{import, Format};
use actorkit::model::{Model, Part};
use actorkit::rig::{rig_owned, RigOptions};
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let base = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).expect("mannequin imports");
    let mut model = base.clone();
    println!("rig benchmark: default mannequin, subdivided (1 core, median of runs)");
    println!("{:>10} {:>12} {:>14} {:>14} {:>10}", "triangles", "rig ms", "triangles/s", "plain pass ms", "ratio");
    for level in 1..=5 {
        for p in &mut model.parts {
            let (pos, tris) = actorkit::geom::subdivide(&p.positions, &p.triangles);
            p.positions = pos;
            p.triangles = tris;
        }
        let n = model.triangle_count();
        let runs = if n > 1_000_000 { 5 } else { 9 };
        let mut rig_ms = Vec::new();
        let mut pass_ms = Vec::new();
        for _ in 0..runs {
            let input = model.clone(); // the rig keeps its model; copying the input is not rigging
            let t = Instant::now();
            let r = rig_owned(black_box(input), &RigOptions::default()).expect("rigs");
            rig_ms.push(t.elapsed().as_secs_f64() * 1e3);
            assert_eq!(r.skeleton.joints.len(), 16, "level {level}");
            let t = Instant::now();
            let mut acc = 0u64;
            for p in &model.parts {
                for tri in black_box(&p.triangles) {
                    acc = acc.wrapping_add((tri[0] ^ tri[1] ^ tri[2]) as u64);
                }
            }
            black_box(acc);
            pass_ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (r, p) = (median(rig_ms), median(pass_ms));
        println!("{:>10} {:>12.2} {:>14.0} {:>14.3} {:>10.0}", n, r, n as f64 / (r / 1e3), p, r / p);
    }
    closed_parts();
    shared_models();
}

/// 40 closed boxes in a chain along Y, each 2 cm into the next.
fn chain_of_boxes() -> Model {
    let parts = (0..40)
        .map(|i| {
            let y = i as f32;
            let (positions, triangles) =
                actorkit::geom::box_mesh(glam::Vec3::new(0.0, y, 0.0), glam::Vec3::new(0.3, y + 1.02, 0.3));
            Part { name: format!("box{i}"), object: format!("box{i}"), positions, triangles, ..Default::default() }
        })
        .collect();
    Model { parts, notes: vec![] }
}

fn closed_parts() {
    println!("\nrig benchmark: 40 closed boxes in a chain, joined by contact (1 core, median of runs)");
    println!("{:>10} {:>12} {:>14}", "triangles", "rig ms", "triangles/s");
    let mut model = chain_of_boxes();
    for level in 1..=6 {
        for p in &mut model.parts {
            let (pos, tris) = actorkit::geom::subdivide(&p.positions, &p.triangles);
            p.positions = pos;
            p.triangles = tris;
        }
        if level < 3 {
            continue;
        }
        let n = model.triangle_count();
        let mut ms = Vec::new();
        for _ in 0..if n > 1_000_000 { 3 } else { 5 } {
            let input = model.clone();
            let t = Instant::now();
            let r = rig_owned(black_box(input), &RigOptions::default()).expect("rigs");
            ms.push(t.elapsed().as_secs_f64() * 1e3);
            assert_eq!(r.skeleton.joints.len(), 40, "level {level}");
        }
        let m = median(ms);
        println!("{:>10} {:>12.2} {:>14.0}", n, m, n as f64 / (m / 1e3));
    }
}

fn shared_models() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets");
    println!("\nrig benchmark: the models of ../shared/assets (1 core, median of 7 runs)");
    let files = [
        "3ds/knight.3ds",
        "3ds/robot_arm.3ds",
        "3ds/ant.3ds",
        "3ds/spider.3ds",
        "obj/spider.obj",
        "gltf/RobotExpressive.glb",
        "corpus/kenney_platformer_character.glb",
        "corpus/kenney_graveyard_skeleton.glb",
        "corpus/kenney_minidungeon_orc.obj",
        "corpus/kenney_cubepet_dog.glb",
        "corpus/kenney_cubepet_elephant.glb",
        "corpus/kenney_cubepet_parrot.glb",
        "corpus/cow_viewpoint.obj",
        "corpus/flamingo_vtk.3ds",
    ];
    for f in files {
        let path = dir.join(f);
        let Ok(bytes) = std::fs::read(&path) else {
            println!("{f:<44} missing (see shared/assets/README.md)");
            continue;
        };
        let folder = path.parent().unwrap().to_path_buf();
        let companion = move |n: &str| std::fs::read(folder.join(n)).ok();
        let model = import(Format::from_file_name(f).unwrap(), &bytes, &companion).expect("imports");
        let mut ms = Vec::new();
        for _ in 0..7 {
            let input = model.clone();
            let t = Instant::now();
            black_box(rig_owned(black_box(input), &RigOptions::default()).expect("rigs"));
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        println!("{f:<44} {:>8.1} ms  ({} triangles)", median(ms), model.triangle_count());
    }
}
