//! Any text as a scene file: parsed and scheduled (the paths, corners and recorded input), or one
//! error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else { return };
    if let Ok(scene) = actorkit::scene::format::parse(text) {
        for (i, a) in scene.actors.iter().enumerate() {
            let _ = actorkit::scene::schedule::schedule(a, i, scene.fps, 0.9);
        }
    }
});
