//! `--vary KEY=START:STOP:STEP`: parsing never panics; an accepted axis names a known key
//! and holds finite values.
#![no_main]

use bike_core::sweep::Axis;
use bike_core::PARAMETER_KEYS;
use bike_core::geometry::design::DESIGN_KEYS;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(axis) = text.parse::<Axis>() else {
        return;
    };
    assert!(PARAMETER_KEYS.contains(&axis.key) || DESIGN_KEYS.contains(&axis.key));
    assert!(!axis.values.is_empty() && axis.values.iter().all(|x| x.is_finite()));
});
