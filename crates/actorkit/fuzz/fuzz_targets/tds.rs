//! Any bytes as a tds file: the reader and the rig end in a model or one error, never a panic,
//! in time and memory bounded by the input (the harness's -timeout and -rss_limit_mb).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    if let Ok(model) = actorkit::import::import(actorkit::import::Format::Tds, bytes, &|_| None) {
        let _ = actorkit::rig::rig_owned(model, &Default::default());
    }
});
