//! `make bench`: rigging speed on the default mannequin subdivided to growing sizes, one core.
//! Prints the median of several runs per size, triangles per second, and the ratio to one plain
//! pass over the same index buffer measured in the same run (so machine noise cancels out).

use actorkit::import::{import, Format};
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
}
