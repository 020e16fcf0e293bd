//! The CSV demonstration loader on arbitrary bytes: an error naming the place, or
//! demonstrations that satisfy the loader's contract; never a panic.
#![no_main]

use std::path::Path;

use eqln_core::data::csv_file::{read_demonstrations_from, CsvColumns};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The first byte chooses whether a demonstration column is named.
    let (with_demo, body) = match data.split_first() {
        Some((b, rest)) => (b & 1 == 1, rest),
        None => return,
    };
    let columns = CsvColumns {
        params: vec!["g".into()],
        time: "t".into(),
        outputs: vec!["x".into(), "y".into()],
        demo: with_demo.then(|| "demo".to_string()),
    };
    if let Ok(demos) = read_demonstrations_from(body, Path::new("fuzz.csv"), &columns) {
        for d in &demos {
            assert!(
                d.time.len() >= 2,
                "a demonstration with fewer than two steps"
            );
            assert!(
                d.time.windows(2).all(|w| w[0] < w[1]),
                "time not increasing"
            );
            assert!(d.gamma.iter().all(|v| v.is_finite()));
        }
    }
});
