//! Parameter files (TOML, JSON, YAML, BicycleParameters text) and design files: parsing never
//! panics, a file that parses and validates writes back to TOML and reads back equal, and a
//! design either builds a bicycle or says why not.
#![no_main]

use bike_core::geometry::files::DesignFile;
use bike_core::{LinearModel, Parameters};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for parsed in [
        Parameters::from_toml_str(text),
        Parameters::from_json_str(text),
        Parameters::from_bicycleparameters_str(text),
        Parameters::from_yaml_str(text),
    ] {
        let Ok(p) = parsed else { continue };
        if p.validate_linear().is_ok() {
            let model = LinearModel::new(&p).expect("validated for the linear model");
            let _ = model.eigenvalues(5.0);
        }
        if p.validate().is_ok() {
            let back = Parameters::from_toml_str(&p.to_toml_string()).expect("own TOML parses");
            assert_eq!(back, p, "TOML round trip");
        }
    }
    if let Ok(serde_json::Value::Object(map)) = serde_json::from_str(text) {
        if let Ok(file) = DesignFile::from_map(&map) {
            let _ = file.design.parameters(file.name);
        }
    }
});
