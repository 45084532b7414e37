//! Any bytes as a BVH file: parsed or one error, never a panic; a parsed capture retargeted onto
//! the default actor (its names may match a skeleton's) gives a clip or one error. The same bytes
//! as a DeepMimic clip: read and measured, or one error.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn mannequin() -> &'static actorkit::motion::humanoid::Humanoid {
    static H: OnceLock<actorkit::motion::humanoid::Humanoid> = OnceLock::new();
    H.get_or_init(|| {
        let bytes = actorkit::mannequin::tds_bytes();
        let model = actorkit::import::import(actorkit::import::Format::Tds, &bytes, &|_| None).unwrap();
        let rig = actorkit::rig::rig(&model, &Default::default()).unwrap();
        actorkit::motion::humanoid::Humanoid::new(&rig).unwrap()
    })
}

fuzz_target!(|bytes: &[u8]| {
    if let Ok(d) = actorkit::import::deepmimic::read(bytes) {
        let _ = actorkit::motion::curves::of(&actorkit::motion::check::deepmimic_trace(&d));
    }
    if let Ok(b) = actorkit::import::bvh::read(bytes) {
        let _ = actorkit::motion::retarget::retarget(mannequin(), &b, &Default::default());
    }
});
