//! `--controller none|lqr|gains:...`: parsing never panics, nor does designing the feedback
//! on the benchmark's linear model (it may fail with an error).
#![no_main]

use bike_core::simulate::Controller;
use bike_core::{LinearModel, Parameters};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(controller) = text.parse::<Controller>() else {
        return;
    };
    let model = LinearModel::new(&Parameters::benchmark()).expect("the benchmark");
    let _ = controller.feedback(&model, 2.0);
});
