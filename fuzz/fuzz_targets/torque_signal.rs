//! `--steer-torque SPEC` and `csv:` torque tables: parsing never panics, and an accepted
//! signal is finite at every time, including before, inside and after its table, and its
//! breakpoints are finite.
#![no_main]

use bike_core::simulate::Signal;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for parsed in [text.parse::<Signal>(), Signal::from_csv(text)] {
        let Ok(signal) = parsed else { continue };
        // Its breakpoints (where a simulation restarts its integrator) are finite times.
        assert!(signal.breakpoints().iter().all(|t| t.is_finite()));
        for t in [-1.0, 0.0, 1e-9, 0.5, 1.0, 2.5, 10.0, 1e6] {
            let value = signal.at(t);
            assert!(value.is_finite(), "signal {signal:?} at {t} is {value}");
        }
    }
});
