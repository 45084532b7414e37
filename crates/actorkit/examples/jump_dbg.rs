use actorkit::import::{import, Format};
use actorkit::motion::{
    bake::{bake, soles},
    body::Humanoid,
    gait,
};
fn main() {
    let model = import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let clip = gait::synthesize(&h, gait::Gait::Jump, &gait::Options { seconds: 6.0, ..Default::default() }).unwrap();
    let b = bake(&h.body, Some(&h), &clip);
    for f in (0..b.frames()).step_by(3) {
        let s = soles(&h, &b.poses[f]);
        println!("{f} R heel {:.3?} toe {:.3?} c {:?}", s[1][0].to_array(), s[1][1].to_array(), b.contact[f]);
    }
}
