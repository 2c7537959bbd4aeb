//! Named, published parameter sets ("presets").

use super::Parameters;
use crate::error::ParameterError;

/// Names accepted by [`Parameters::preset`].
pub const PRESETS: [&str; 2] = ["benchmark", "road-bike"];

impl Parameters {
    /// The benchmark bicycle of Meijaard, Papadopoulos, Ruina & Schwab (2007), Table 1,
    /// with `lam = pi/10` exactly and `g = 9.81 m/s²`.
    pub fn benchmark() -> Self {
        Parameters {
            name: Some("benchmark".to_string()),
            w: 1.02,
            c: 0.08,
            lam: std::f64::consts::PI / 10.0,
            g: 9.81,
            rR: 0.3,
            mR: 2.0,
            IRxx: 0.0603,
            IRyy: 0.12,
            xB: 0.3,
            zB: -0.9,
            mB: 85.0,
            IBxx: 9.2,
            IByy: 11.0,
            IBzz: 2.8,
            IBxz: 2.4,
            xH: 0.9,
            zH: -0.7,
            mH: 4.0,
            IHxx: 0.05892,
            IHyy: 0.06,
            IHzz: 0.00708,
            IHxz: -0.00756,
            rF: 0.35,
            mF: 3.0,
            IFxx: 0.1405,
            IFyy: 0.28,
        }
    }

    /// A preset by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "benchmark" => Some(Self::benchmark()),
            // Built from its dimensions by the geometric model (valid by construction).
            "road-bike" => crate::geometry::Design::preset(name)?
                .parameters(Some(name.to_string()))
                .ok(),
            _ => None,
        }
    }

    /// A preset name or the path of a parameter file (see [`Parameters::from_path`]),
    /// validated. This is what the CLI's `--bicycle` takes.
    pub fn from_preset_or_path(name: &str) -> Result<Self, ParameterError> {
        let p = match Self::preset(name) {
            Some(p) => p,
            None if std::path::Path::new(name).exists() => Self::from_path(name)?,
            None => {
                return Err(ParameterError::UnknownBicycle {
                    name: name.to_string(),
                    presets: PRESETS.join(", "),
                });
            }
        };
        p.validate()?;
        Ok(p)
    }
}
