use actorkit::import::{import, Format};
fn main() {
    for path in std::env::args().skip(1) {
        let bytes = std::fs::read(&path).unwrap();
        let dir = std::path::Path::new(&path).parent().unwrap().to_path_buf();
        let companion = move |n: &str| std::fs::read(dir.join(n)).ok();
        let model = import(Format::from_file_name(&path).unwrap(), &bytes, &companion).unwrap();
        println!("== {path}");
        for p in &model.parts {
            let b = actorkit::geom::Aabb::of(p.positions.iter().copied());
            if std::env::var("PART").ok().as_deref() == Some(p.name.as_str()) {
                let mut v = p.positions.clone();
                v.sort_by(|a, b| a.y.total_cmp(&b.y));
                for q in v {
                    println!("   {:.3} {:.3} {:.3}", q.x, q.y, q.z);
                }
            }
            println!(
                "{:24} v{:5} t{:5} min {:?} max {:?}",
                p.name,
                p.positions.len(),
                p.triangles.len(),
                b.min.to_array().map(|x| (x * 1000.0).round() / 1000.0),
                b.max.to_array().map(|x| (x * 1000.0).round() / 1000.0)
            );
        }
    }
}
#[allow(dead_code)]
fn dump() {}
