//! Times the rig's per-part passes on the mannequin subdivided to ~1.9 M triangles.
use actorkit::import::{import, Format};
use std::time::Instant;
fn main() {
    let mut model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    for _ in 0..5 {
        for p in &mut model.parts {
            let (pos, tris) = actorkit::geom::subdivide(&p.positions, &p.triangles);
            p.positions = pos;
            p.triangles = tris;
        }
    }
    let t = Instant::now();
    for p in &model.parts {
        std::hint::black_box(actorkit::rig::boundary::count_edges(p.positions.len(), &p.triangles));
    }
    println!("count_edges {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let t = Instant::now();
    for p in &model.parts {
        std::hint::black_box(actorkit::geom::surface_centroid(&p.positions, &p.triangles));
    }
    println!("centroid {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let t = Instant::now();
    for p in &model.parts {
        std::hint::black_box(actorkit::geom::Aabb::of(p.positions.iter().copied()));
    }
    println!("bounds {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let t = Instant::now();
    let r = actorkit::rig::rig(&model, &Default::default()).unwrap();
    println!("rig {:.1} ms ({} tris)", t.elapsed().as_secs_f64() * 1e3, model.triangle_count());
    std::hint::black_box(r);
}
