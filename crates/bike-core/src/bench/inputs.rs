//! The uncertain inputs of a parameter set: bench measurements or stated standard deviations,
//! and the exact Jacobian of the 26 parameters with respect to them. What is carried to the
//! eigenvalues and critical speeds from here is in [`crate::uncertainty`].

use crate::bodies::RigidBody;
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
    /// A body added to the rear frame after the parameters are computed (a seated rider, in
    /// the benchmark axes), taken as exact: [`parameters_at`](Self::parameters_at) adds it,
    /// and the Jacobian is that of the composite.
    pub rear_frame_addition: Option<RigidBody>,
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
            rear_frame_addition: None,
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
            rear_frame_addition: None,
        })
    }

    /// The uncertainty of `nominal` (the parameters it belongs to) once `body` is added to
    /// its rear frame ([`Parameters::with_rear_frame_addition`]), the body exact: the
    /// Jacobian is chained through the composite's rear frame, `∂p'/∂u = ∂p'/∂p ∂p/∂u`, the
    /// derivatives by dual numbers.
    pub fn with_rear_frame_addition(&self, nominal: &Parameters, body: &RigidBody) -> Self {
        use num_dual::Dual64;
        // ∂p'_k/∂p_j, one dual pass per parameter that the composite depends on (the rear
        // frame's seven; the others pass through unchanged).
        let rear = ["mB", "xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"].map(|key| {
            PARAMETER_KEYS
                .iter()
                .position(|k| *k == key)
                .expect("a parameter key")
        });
        let values = nominal.values();
        let columns: Vec<(usize, [f64; 26])> = rear
            .iter()
            .map(|&j| {
                let p = Parameters::from_values(
                    std::array::from_fn(|i| {
                        let d = Dual64::from(values[i]);
                        if i == j { d.derivative() } else { d }
                    }),
                    None,
                );
                (j, p.with_rear_frame_addition(body).values().map(|d| d.eps))
            })
            .collect();
        let jacobian = self
            .jacobian
            .iter()
            .map(|row| {
                let mut out = *row;
                for &k in &rear {
                    out[k] = columns.iter().map(|(j, d)| row[*j] * d[k]).sum();
                }
                out
            })
            .collect();
        let body = match &self.rear_frame_addition {
            Some(before) => RigidBody::combine(&[*before, *body]),
            None => *body,
        };
        Uncertainty {
            inputs: self.inputs.clone(),
            jacobian,
            source: self.source.clone(),
            rear_frame_addition: Some(body),
        }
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
                let mut values = self.without_addition(nominal).values();
                for (input, &x) in self.inputs.iter().zip(u) {
                    let k = PARAMETER_KEYS
                        .iter()
                        .position(|key| *key == input.name)
                        .expect("a stated input is a parameter");
                    values[k] = x;
                }
                let p = Parameters::from_values(values, nominal.name.clone());
                Ok(self.with_addition(p))
            }
            Source::Bench(bench) => {
                let mut x: Vec<f64> = bench.measurements.iter().map(|m| m.value).collect();
                for (&i, &value) in bench.uncertain().iter().zip(u) {
                    x[i] = value;
                }
                let p = bench.benchmark(&x)?;
                Ok(self.with_addition(Parameters::from_values(p, nominal.name.clone())))
            }
        }
    }

    /// `p` with the rear frame addition, if any.
    fn with_addition(&self, p: Parameters) -> Parameters {
        match &self.rear_frame_addition {
            Some(body) => p.with_rear_frame_addition(body),
            None => p,
        }
    }

    /// `p` without the rear frame addition, if any (the parameters before it was added).
    fn without_addition(&self, p: &Parameters) -> Parameters {
        match &self.rear_frame_addition {
            Some(body) => {
                let b = p.rear_frame().without(&[*body]);
                let [xx, yy, zz, xz] = b.planar_inertia();
                let mut q = p.clone();
                (q.mB, q.xB, q.zB) = (b.mass, b.centre.x, b.centre.z);
                (q.IBxx, q.IByy, q.IBzz, q.IBxz) = (xx, yy, zz, xz);
                q
            }
            None => p.clone(),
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
