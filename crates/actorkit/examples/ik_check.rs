use actorkit::import::{import, Format};
use actorkit::motion::body::{solve_leg, Humanoid};
use glam::Vec3;
fn main() {
    let p = std::env::args().nth(1).unwrap();
    let model = import(Format::from_file_name(&p).unwrap(), &std::fs::read(&p).unwrap(), &|_| None).unwrap();
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let b = &h.body;
    let leg = h.legs[0].clone();
    println!(
        "hip {} knee {} ankle {:?} l1 {} l2 {} heel {} toe {}",
        b.bind[leg.hip],
        b.bind[leg.knee],
        leg.ankle.map(|a| b.bind[a]),
        leg.thigh,
        leg.shank,
        leg.heel,
        leg.toe
    );
    println!(
        "rest hip {:?} knee {:?} bone hip {} bone knee {}",
        b.rest[leg.hip], b.rest[leg.knee], b.bone[leg.hip], b.bone[leg.knee]
    );
    let mut pose = b.rest_pose();
    let end = leg.end_bind(b);
    for lift in [0.0, 0.1, 0.3] {
        let target = end + Vec3::new(0.0, lift, 0.1);
        solve_leg(&h, &mut pose, &leg, target);
        let t = b.fk(&pose);
        let got = leg.ankle.map(|a| t[a].pos).unwrap();
        println!(
            "target {target} got {got} hip {:?} knee {:.1}",
            pose.angles[leg.hip],
            pose.angles[leg.knee].bend.to_degrees()
        );
    }
}
