//! The `--networks x,y,z;qw,qx` parser: an error or valid output indices; never a panic.
#![no_main]

use eqln_core::syntax::parse_groups;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let outputs = vec!["x".to_string(), "y".to_string(), "qw".to_string()];
    if let Ok(groups) = parse_groups(text, &outputs) {
        assert!(groups.iter().flatten().all(|&i| i < outputs.len()));
    }
});
