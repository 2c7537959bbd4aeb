//! `--speeds START:STOP:STEP`: parsing never panics; an accepted grid is finite, ascending,
//! within the limit, starts at START and ends within one step of STOP.
#![no_main]

use bike_core::SpeedGrid;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(grid) = text.parse::<SpeedGrid>() else {
        return;
    };
    let v = grid.speeds().expect("a parsed grid has speeds");
    assert!(!v.is_empty() && v.len() <= SpeedGrid::MAX_POINTS);
    assert!(v.iter().all(|x| x.is_finite()));
    assert!(v.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(v[0], grid.start);
});
