//! Benchmarks live in `benches/`; the workloads they share with the profiling example
//! (`examples/profile.rs`) are defined here once.

use bike_core::simulate::SimOptions;
use bike_core::simulate::dop853::Tolerances;
use bike_core::{Parameters, ReducedState, Torques};

/// A generic state of the benchmark: leaned, steered, rolling at about 4 m/s with lean and
/// steer rates (rad, rad/s).
pub fn generic_state() -> ReducedState {
    ReducedState {
        lean: 0.2,
        steer: -0.3,
        lean_rate: 0.4,
        steer_rate: -0.8,
        rear_wheel_rate: -13.0,
        ..Default::default()
    }
}

/// The torques (N m) applied at [`generic_state`].
pub const GENERIC_TORQUES: Torques = Torques {
    lean: 0.5,
    steer: 1.0,
    drive: 0.0,
};

/// IFToMM manoeuvre M2 on bicycle `p`: the start (4.6 m/s, lean rate 0.5 rad/s) and the
/// options of the 20 s run with 100 Hz output at the peer's tolerances rtol = atol = 1e-10.
pub fn iftomm_m2(p: &Parameters) -> (ReducedState, SimOptions) {
    let start = ReducedState {
        lean_rate: 0.5,
        rear_wheel_rate: -4.6 / p.rR,
        ..Default::default()
    };
    let opts = SimOptions {
        duration: 20.0,
        rate: 100.0,
        tolerances: Tolerances {
            rtol: 1e-10,
            atol: 1e-10,
            ..Default::default()
        },
        contact_forces: false,
        ..Default::default()
    };
    (start, opts)
}
