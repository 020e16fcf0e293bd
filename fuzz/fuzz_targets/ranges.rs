//! The `name=lo:hi,...` parser of `--box`, `--train-box`, `--feature-box` and `--workspace`:
//! an error or finite, ordered ranges for known names; never a panic.
#![no_main]

use eqln_core::syntax::parse_ranges;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let names = vec!["g1".to_string(), "g2".to_string(), "x".to_string()];
    if let Ok(ranges) = parse_ranges("--box", text, &names) {
        assert_eq!(ranges.len(), names.len());
        for [lo, hi] in ranges.into_iter().flatten() {
            assert!(lo.is_finite() && hi.is_finite() && lo <= hi);
        }
    }
});
