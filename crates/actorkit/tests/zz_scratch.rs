mod common;
use actorkit::motion::{gait, humanoid::Humanoid, measure};
#[test]
fn scratch() {
    for (name, rig) in [
        ("mannequin", {
            let m =
                actorkit::import::import(actorkit::import::Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None)
                    .unwrap();
            actorkit::rig::rig(&m, &Default::default()).unwrap()
        }),
        ("robot", common::rig_asset("gltf/RobotExpressive.glb").unwrap()),
        ("platformer", common::rig_asset("corpus/kenney_platformer_character.glb").unwrap()),
        ("orc", common::rig_asset("corpus/kenney_minidungeon_orc.obj").unwrap()),
    ] {
        let h = Humanoid::new(&rig).unwrap();
        for v in [0.9f32, 1.2, 1.6, 1.8] {
            let spec = gait::Spec::walk_at(v);
            let clip = gait::synthesize_with(
                &h,
                gait::Gait::Walk,
                spec,
                &gait::Options { seconds: 8.0, ..Default::default() },
            )
            .unwrap();
            let b = actorkit::motion::bake::bake(&h.body, Some(&h), &clip);
            let m = measure::measure(&measure::track(&h, &b));
            println!(
                "{name} v {v}: cadence {:.0} (spec {:.0}), speed {:.2}, slip {:.2}, violations {}, knee {:?}",
                m.cadence_spm,
                spec.cadence * (0.9 / h.leg_length).sqrt(),
                m.speed_mps,
                m.max_slip_cm,
                measure::violations(&h.body, &b.poses),
                m.knee_peak_deg
            );
        }
    }
}
