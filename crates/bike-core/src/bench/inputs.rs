//! The uncertain inputs of a parameter set: bench measurements or stated standard deviations,
//! and the exact Jacobian of the 26 parameters with respect to them. What is carried to the
//! eigenvalues and critical speeds from here is in [`crate::uncertainty`].

use crate::error::ParameterError;
use crate::parameters::{PARAMETER_KEYS, Parameters};

/// One independent uncertain input: a bench measurement or a parameter with a stated
/// standard deviation.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// Its key: the measurement's (`TcB1`, `alphaH2`, `dF`, …) or the parameter's (`IBxx`).
    pub name: String,
    /// Nominal value, in the file's units (SI; degrees for the bench angles `alpha…`,
    /// `gamma`).
    pub value: f64,
    /// Standard deviation, same units.
    pub sigma: f64,
}

/// Where the uncertain inputs of a parameter set come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The parameters' own standard deviations as a file states them (BicycleParameters'
    /// `*Benchmark.txt`), taken as independent: the correlations that the measurements would
    /// carry are not known.
    Stated,
    /// Bench measurements, carried through every step of the computation of the parameters.
    Bench(Box<super::BenchMeasurements>),
}

/// The uncertain inputs of a parameter set and the exact Jacobian of the 26 parameters with
/// respect to them.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// The independent inputs with a standard deviation above zero.
    pub inputs: Vec<Input>,
    /// `jacobian[i][k] = ∂p_k/∂u_i`, parameters in [`PARAMETER_KEYS`] order (SI units per
    /// the input's units).
    pub jacobian: Vec<[f64; 26]>,
    /// Where the inputs come from.
    pub source: Source,
}

impl Uncertainty {
    /// Independent standard deviations of the parameters themselves (`sigma` in
    /// [`PARAMETER_KEYS`] order, SI units; zero for an exact parameter). Refuses a negative
    /// or non-finite standard deviation, naming the key.
    ///
    /// ```
    /// use bike_core::{Parameters, bench::Uncertainty};
    /// let mut sigma = [0.0; 26];
    /// sigma[0] = 0.002; // w ± 2 mm
    /// let u = Uncertainty::stated(&Parameters::benchmark(), &sigma)?;
    /// assert_eq!(u.sigma()[0], 0.002);
    /// # Ok::<(), bike_core::ParameterError>(())
    /// ```
    pub fn stated(p: &Parameters, sigma: &[f64; 26]) -> Result<Self, ParameterError> {
        let values = p.values();
        let mut inputs = Vec::new();
        let mut jacobian = Vec::new();
        for (k, (&key, &s)) in PARAMETER_KEYS.iter().zip(sigma).enumerate() {
            if !s.is_finite() {
                return Err(ParameterError::NonFinite {
                    field: key,
                    value: s,
                });
            }
            if s < 0.0 {
                return Err(ParameterError::OutOfRange {
                    field: key,
                    value: s,
                    requirement: "a standard deviation must not be negative",
                });
            }
            if s > 0.0 {
                inputs.push(Input {
                    name: key.to_string(),
                    value: values[k],
                    sigma: s,
                });
                let mut row = [0.0; 26];
                row[k] = 1.0;
                jacobian.push(row);
            }
        }
        Ok(Uncertainty {
            inputs,
            jacobian,
            source: Source::Stated,
        })
    }

    /// From bench measurements: every measurement with a standard deviation above zero is an
    /// input, and the Jacobian comes from one dual-number pass of
    /// [`BenchMeasurements::benchmark`](super::BenchMeasurements::benchmark) per input.
    pub fn from_bench(bench: &super::BenchMeasurements) -> Result<Self, ParameterError> {
        use num_dual::Dual64;
        let all = &bench.measurements;
        let uncertain = bench.uncertain();
        let mut jacobian = Vec::with_capacity(uncertain.len());
        for &i in &uncertain {
            let x: Vec<Dual64> = all
                .iter()
                .enumerate()
                .map(|(j, m)| {
                    let d = Dual64::from(m.value);
                    if j == i { d.derivative() } else { d }
                })
                .collect();
            let p = bench.benchmark(&x)?;
            jacobian.push(p.map(|d| d.eps));
        }
        let inputs = uncertain
            .iter()
            .map(|&i| Input {
                name: all[i].key.clone(),
                value: all[i].value,
                sigma: all[i].sigma,
            })
            .collect();
        Ok(Uncertainty {
            inputs,
            jacobian,
            source: Source::Bench(Box::new(bench.clone())),
        })
    }

    /// Standard deviations of the 26 parameters, [`PARAMETER_KEYS`] order, SI units.
    pub fn sigma(&self) -> [f64; 26] {
        let c = self.covariance();
        std::array::from_fn(|k| c[k][k].sqrt())
    }

    /// Covariance `Σ_p = J diag(σ_u²) Jᵀ` of the 26 parameters, [`PARAMETER_KEYS`] order.
    pub fn covariance(&self) -> [[f64; 26]; 26] {
        let mut c = [[0.0; 26]; 26];
        for (input, row) in self.inputs.iter().zip(&self.jacobian) {
            let s2 = input.sigma * input.sigma;
            for a in 0..26 {
                if row[a] == 0.0 {
                    continue;
                }
                for b in 0..26 {
                    c[a][b] += row[a] * row[b] * s2;
                }
            }
        }
        c
    }

    /// The parameters when the inputs take the values `u` (in [`inputs`](Self::inputs)
    /// order): recomputed from the bench measurements, or the nominal set `nominal` with the
    /// stated parameters replaced. Not validated.
    pub fn parameters_at(
        &self,
        nominal: &Parameters,
        u: &[f64],
    ) -> Result<Parameters, ParameterError> {
        match &self.source {
            Source::Stated => {
                let mut values = nominal.values();
                for (row, &x) in self.jacobian.iter().zip(u) {
                    let k = row.iter().position(|&d| d == 1.0).expect("a unit row");
                    values[k] = x;
                }
                Ok(Parameters::from_values(values, nominal.name.clone()))
            }
            Source::Bench(bench) => {
                let mut x: Vec<f64> = bench.measurements.iter().map(|m| m.value).collect();
                for (&i, &value) in bench.uncertain().iter().zip(u) {
                    x[i] = value;
                }
                let p = bench.benchmark(&x)?;
                Ok(Parameters::from_values(p, nominal.name.clone()))
            }
        }
    }

    /// A short phrase for output: what the standard deviations rest on.
    pub fn describe(&self) -> &'static str {
        match self.source {
            Source::Stated => {
                "the parameters' standard deviations as the file states them, taken as independent"
            }
            Source::Bench(_) => "the bench measurements' standard deviations, carried exactly",
        }
    }
}
