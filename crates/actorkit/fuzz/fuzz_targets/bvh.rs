//! Any bytes as a BVH file: parsed or one error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let _ = actorkit::import::bvh::read(bytes);
});
