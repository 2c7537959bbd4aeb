//! `--speeds`/`--radii` of `bike turns torque-map` (a grid or numbers separated by commas):
//! parsing never panics and accepted values are finite.
#![no_main]

use bike_core::sweep::parse_values;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(v) = parse_values(text) {
        assert!(!v.is_empty() && v.iter().all(|x| x.is_finite()));
    }
});
