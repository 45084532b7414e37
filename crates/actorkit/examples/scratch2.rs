use actorkit::import::{import, Format};
use actorkit::motion::{bake, body::Humanoid, gait, measure};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let motion = std::env::args().nth(2).unwrap_or("walk".into());
    let bytes = std::fs::read(&path).unwrap();
    let dir = std::path::Path::new(&path).parent().unwrap().to_path_buf();
    let companion = move |n: &str| std::fs::read(dir.join(n)).ok();
    let model = import(Format::from_file_name(&path).unwrap(), &bytes, &companion).unwrap();
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    println!("leg {} ground {} heel {:?} toe {:?}", h.leg_length, h.ground, h.legs[0].heel, h.legs[0].toe);
    let clip = gait::synthesize(&h, gait::Gait::parse(&motion).unwrap(), &gait::Options::default()).unwrap();
    let b = bake::bake(&h.body, Some(&h), &clip);
    let t = measure::track(&h, &b);
    for f in 0..b.poses.len() {
        let s = h.soles(&b.poses[f]);
        println!(
            "{f:3} c{:?} L heel {:.3} toe {:.3}  R heel {:.3} toe {:.3} knee {:?}",
            b.contact[f],
            s[0][0].y,
            s[0][1].y,
            s[1][0].y,
            s[1][1].y,
            (t.knee[0][f].y)
        );
    }
}
