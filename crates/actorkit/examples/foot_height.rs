use actorkit::import::{import, Format};
use actorkit::motion::{
    bake::{bake, soles},
    body::Humanoid,
    gait,
};
fn main() {
    let model = match std::env::var("MODEL") {
        Ok(p) => import(Format::from_file_name(&p).unwrap(), &std::fs::read(&p).unwrap(), &|_| None).unwrap(),
        Err(_) => import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap(),
    };
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    let g = gait::Gait::parse(&std::env::args().nth(1).unwrap_or("walk".into())).unwrap();
    let clip = gait::synthesize(&h, g, &gait::Options { seconds: 6.0, ..Default::default() }).unwrap();
    for k in &clip.keys {
        if (40..=50).contains(&k.frame) {
            let s = soles(&h, &k.pose);
            println!(
                "key {} L heel {:.3} toe {:.3} R heel {:.3} toe {:.3} root y {:.3} contact {:?}",
                k.frame, s[0][0].y, s[0][1].y, s[1][0].y, s[1][1].y, k.pose.root.y, k.contact
            );
            let l = &h.legs[0];
            println!(
                "    hipL {:?} kneeL {:.1} ankleL {:?}",
                [k.pose.angles[l.hip].bend.to_degrees(), k.pose.angles[l.hip].askew.to_degrees()],
                k.pose.angles[l.knee].bend.to_degrees(),
                l.ankle.map(|a| k.pose.angles[a].bend.to_degrees() + 90.0)
            );
        }
    }
    let b = bake(&h.body, Some(&h), &clip);
    for (f, p) in b.poses.iter().enumerate() {
        let s = soles(&h, p);
        let t = h.body.fk(p);
        println!("{f:3} L heel {:6.3} toe {:6.3} z {:6.3} | R heel {:6.3} toe {:6.3} z {:6.3} | root y {:6.3} z {:6.3} c {:?} kneeL {:5.1}",
          s[0][0].y, s[0][1].y, s[0][0].z, s[1][0].y, s[1][1].y, s[1][0].z, p.root.y, p.root.z, b.contact[f], p.angles[h.legs[0].knee].bend.to_degrees());
        let _ = t;
    }
}
#[allow(dead_code)]
fn keys_only() {}
