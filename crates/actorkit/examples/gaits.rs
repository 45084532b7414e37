//! Prints the measurements of each synthesised gait on a model: `cargo run --release --example
//! gaits -- [MODEL]` (the default mannequin without one).
use actorkit::import::{import, Format};
use actorkit::motion::{bake::bake, gait, humanoid::Humanoid, measure};

fn main() {
    let model = match std::env::args().nth(1) {
        Some(p) => import(Format::from_file_name(&p).unwrap(), &std::fs::read(&p).unwrap(), &|_| None).unwrap(),
        None => import(Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap(),
    };
    let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    println!("leg length {:.3} m", h.leg_length);
    for g in [gait::Gait::Walk, gait::Gait::Run, gait::Gait::MarkTime, gait::Gait::Jump, gait::Gait::Stand] {
        let clip = gait::synthesize(&h, g, &gait::Options { seconds: 6.0, ..Default::default() }).unwrap();
        let b = bake(&h.body, Some(&h), &clip);
        let r = measure::measure(&measure::track(&h, &b));
        let v = measure::violations(&h.body, &b.poses);
        println!(
            "{:<10} frames {:>4} keys {:>3}  slip max {:5.2} cm  knee {:5.1}/{:5.1}°  cadence {:6.1}  speed {:5.2} m/s  stances {}  violations {}",
            g.as_str(), b.frames(), clip.keys.len(), r.max_slip_cm, r.knee_peak_deg[0], r.knee_peak_deg[1], r.cadence_spm, r.speed_mps, r.stances, v
        );
        println!(
            "           slips L {:?} R {:?}",
            r.slip_cm[0].iter().map(|x| (x * 100.0).round() / 100.0).collect::<Vec<_>>(),
            r.slip_cm[1].iter().map(|x| (x * 100.0).round() / 100.0).collect::<Vec<_>>()
        );
    }
}
