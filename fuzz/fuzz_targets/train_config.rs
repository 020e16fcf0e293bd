//! `--config FILE`: arbitrary text merged over a preset's training configuration, then the
//! configuration's own checks; an error or a configuration that passes them, never a panic.
#![no_main]

use eqln_core::data::BuiltinTask;
use eqln_core::train::TrainConfig;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let base = TrainConfig::tuned_for_task(BuiltinTask::Phi1);
    if let Ok(config) = base.with_json_patch(text) {
        let _ = config.check();
    }
});
