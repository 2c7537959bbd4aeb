//! Monte Carlo propagation: the inputs drawn from their normal distributions, every sample's
//! eigenvalues and critical speeds recomputed.
//!
//! Sample `s` draws its standard normal deviates from a ChaCha8 stream of its own (the run's
//! seed, stream `s`), so samples do not depend on how a run is split. Statistics are
//! accumulated in fixed chunks of [`CHUNK`] samples (sums of deviations from the nominal
//! values within a chunk, Chan's combination of chunks in index order), so a run split into parts along chunks and merged
//! ([`MonteCarloParts::merge`]) gives the same numbers bit for bit as one run.
//!
//! Each sample's eigenvalues at each speed are found by Newton's method on the factorization
//! of its characteristic polynomial into two real quadratics, started from the factors of the
//! nominal bicycle's pairs of eigenvalues at that speed (conjugate or real pairs), each
//! factor's roots given to its columns in the order nearer the nominal values; where that
//! does not converge, a Schur decomposition is matched to the nominal values. Near a double eigenvalue of the nominal set, which sample eigenvalue belongs to
//! which column is not defined, and neither are the columns' spreads. Its weave and capsize speeds are the roots, by Newton's method from the
//! nominal ones, of the same crossing functions as in first order: the nominal crossing
//! continued to the sample. A sample whose parameters are not a valid bicycle, or whose
//! crossing is not found, counts as failed for what it lacks.

use super::Uncertainty;
use super::first_order::{coefficients, crossing_function};
use crate::eigen::{
    CriticalSpeeds, Crossing, EigenSweep, Factors, match_to, newton_factors, pair_factors,
    quadratic_roots, schur_eigenvalues,
};
use crate::error::{BikeError, InputError};
use crate::linear::{CanonicalMatrices, LinearModel};
use crate::parameters::Parameters;
use crate::scalar::C64;
use num_dual::Dual64;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde::Serialize;

/// Samples per chunk of the statistics: the unit in which runs are split and merged.
pub const CHUNK: usize = 250;

/// Count, mean and sum of squared deviations of a set of values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Moments {
    n: f64,
    mean: f64,
    m2: f64,
}

impl Moments {
    /// From `[n, Σ d, Σ d²]` of the deviations `d = x − shift`.
    fn from_shifted_sums([n, s1, s2]: [f64; 3], shift: f64) -> Moments {
        if n == 0.0 {
            return Moments::default();
        }
        let mean = s1 / n;
        Moments {
            n,
            mean: shift + mean,
            m2: (s2 - s1 * mean).max(0.0),
        }
    }

    fn push(&mut self, x: f64) {
        self.n += 1.0;
        let d = x - self.mean;
        self.mean += d / self.n;
        self.m2 += d * (x - self.mean);
    }

    /// Chan et al.'s combination of two sets of moments.
    fn merge(&mut self, o: &Moments) {
        if o.n == 0.0 {
            return;
        }
        if self.n == 0.0 {
            *self = *o;
            return;
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        self.mean += d * o.n / n;
        self.m2 += o.m2 + d * d * self.n * o.n / n;
        self.n = n;
    }

    fn sigma(&self) -> f64 {
        if self.n > 1.0 {
            (self.m2 / (self.n - 1.0)).sqrt()
        } else {
            f64::NAN
        }
    }
}

/// What one chunk of samples gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// Index of the chunk's first sample.
    pub first: usize,
    /// Each sample's weave speed, m/s (NaN where not found).
    pub weave_speeds: Vec<f64>,
    /// Each sample's capsize speed, m/s (NaN where not found).
    pub capsize_speeds: Vec<f64>,
    /// Samples whose parameters are not a valid bicycle.
    pub invalid: usize,
    /// Per speed and column: moments of Re λ and Im λ.
    moments: Vec<[[Moments; 2]; 4]>,
}

/// Monte Carlo settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarloOptions {
    /// Number of samples.
    pub samples: usize,
    /// Seed of the generator.
    pub seed: u64,
}

impl Default for MonteCarloOptions {
    fn default() -> Self {
        MonteCarloOptions {
            samples: 10_000,
            seed: 0,
        }
    }
}

/// Statistics of one critical speed over the samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedSamples {
    /// Mean, m/s.
    pub mean: f64,
    /// Sample standard deviation, m/s.
    pub sigma: f64,
    /// The 2.5 % and 97.5 % quantiles (linear interpolation between order statistics), m/s.
    pub interval: [f64; 2],
    /// Samples in which it was found.
    pub samples: usize,
}

/// What a Monte Carlo run gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarlo {
    /// Samples drawn.
    pub samples: usize,
    /// Samples whose parameters are not a valid bicycle (left out of everything).
    pub invalid: usize,
    /// The weave speed over the samples (where the nominal set has one).
    pub weave_speed: Option<SpeedSamples>,
    /// The capsize speed over the samples (where the nominal set has one).
    pub capsize_speed: Option<SpeedSamples>,
    /// Sample standard deviations `[σ(Re λ), σ(Im λ)]` (1/s) per speed and column, the
    /// columns of the nominal sweep.
    pub eigenvalue_sigmas: Vec<[[f64; 2]; 4]>,
}

/// The chunks of a run, in order; what the parts of a split run give and are merged from.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloParts {
    /// The chunks, by increasing first sample.
    pub chunks: Vec<Chunk>,
}

/// The nominal problem every sample is compared with.
struct Nominal<'a> {
    uncertainty: &'a Uncertainty,
    parameters: &'a Parameters,
    sweep: &'a EigenSweep,
    weave: Option<f64>,
    capsize: Option<f64>,
    seed: u64,
    /// Per speed: the nominal roots' pairs and quadratic factors.
    factors: Vec<Option<([[usize; 2]; 2], Factors)>>,
}

/// Quantile `q` of sorted finite values, interpolating linearly between order statistics.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let i = pos.floor() as usize;
    let f = pos - i as f64;
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

fn speed_samples(values: impl Iterator<Item = f64>) -> Option<SpeedSamples> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.len() < 2 {
        return None;
    }
    let mut m = Moments::default();
    for &x in &v {
        m.push(x);
    }
    v.sort_by(f64::total_cmp);
    Some(SpeedSamples {
        mean: m.mean,
        sigma: m.sigma(),
        interval: [quantile(&v, 0.025), quantile(&v, 0.975)],
        samples: v.len(),
    })
}

impl MonteCarloParts {
    /// The statistics of all chunks, combined in order.
    pub fn merge(&self, nominal: &CriticalSpeeds) -> MonteCarlo {
        let speeds = self.chunks.first().map_or(0, |c| c.moments.len());
        let mut moments = vec![[[Moments::default(); 2]; 4]; speeds];
        for c in &self.chunks {
            for (acc, m) in moments.iter_mut().zip(&c.moments) {
                for k in 0..4 {
                    for r in 0..2 {
                        acc[k][r].merge(&m[k][r]);
                    }
                }
            }
        }
        let all = |f: fn(&Chunk) -> &Vec<f64>| {
            self.chunks
                .iter()
                .flat_map(move |c| f(c).iter().copied())
                .collect::<Vec<f64>>()
        };
        let weave = all(|c| &c.weave_speeds);
        let capsize = all(|c| &c.capsize_speeds);
        MonteCarlo {
            samples: weave.len(),
            invalid: self.chunks.iter().map(|c| c.invalid).sum(),
            weave_speed: nominal
                .weave_speed
                .and_then(|_| speed_samples(weave.into_iter())),
            capsize_speed: nominal
                .capsize_speed
                .and_then(|_| speed_samples(capsize.into_iter())),
            eigenvalue_sigmas: moments
                .iter()
                .map(|m| m.map(|[re, im]| [re.sigma(), im.sigma()]))
                .collect(),
        }
    }
}

impl MonteCarloParts {
    /// The parts of several runs' pieces as one, in chunk order; an error where two pieces
    /// hold the same chunk or the chunks are of different sweeps.
    pub fn concat(pieces: Vec<MonteCarloParts>) -> Result<MonteCarloParts, InputError> {
        let mut chunks: Vec<Chunk> = pieces.into_iter().flat_map(|p| p.chunks).collect();
        chunks.sort_by_key(|c| c.first);
        for w in chunks.windows(2) {
            if w[0].first == w[1].first {
                return Err(InputError::InvalidOption {
                    reason: format!("Monte Carlo chunk {} given twice", w[0].first / CHUNK),
                });
            }
            if w[0].moments.len() != w[1].moments.len() {
                return Err(InputError::InvalidOption {
                    reason: "Monte Carlo parts of sweeps over different speeds".into(),
                });
            }
        }
        Ok(MonteCarloParts { chunks })
    }

    /// The parts as flat arrays, for transport between processes (a Dask cluster): per
    /// chunk its first sample, its sample count and its invalid count (`integers`, three
    /// per chunk), then every chunk's weave speeds, capsize speeds and moments (count, mean,
    /// sum of squared deviations of Re λ and Im λ per speed and column) in `floats`. Exact:
    /// [`from_flat`](Self::from_flat) gives the same bits back.
    pub fn to_flat(&self) -> (Vec<u64>, Vec<f64>) {
        let mut integers = Vec::with_capacity(3 * self.chunks.len());
        let mut floats = Vec::new();
        for c in &self.chunks {
            integers.extend([
                c.first as u64,
                c.weave_speeds.len() as u64,
                c.invalid as u64,
            ]);
            floats.extend(&c.weave_speeds);
            floats.extend(&c.capsize_speeds);
            for row in &c.moments {
                for column in row {
                    for m in column {
                        floats.extend([m.n, m.mean, m.m2]);
                    }
                }
            }
        }
        (integers, floats)
    }

    /// The parts from [`to_flat`](Self::to_flat)'s arrays, for a sweep of `speeds` speeds;
    /// an error where the arrays do not fit together.
    pub fn from_flat(
        integers: &[u64],
        floats: &[f64],
        speeds: usize,
    ) -> Result<MonteCarloParts, InputError> {
        let bad = || InputError::InvalidOption {
            reason: format!(
                "Monte Carlo parts: {} integers and {} numbers do not describe chunks of a sweep over {speeds} speeds",
                integers.len(),
                floats.len()
            ),
        };
        if integers.len() % 3 != 0 {
            return Err(bad());
        }
        let mut chunks = Vec::with_capacity(integers.len() / 3);
        let mut at = 0;
        for c in integers.chunks(3) {
            let (first, n, invalid) = (c[0] as usize, c[1] as usize, c[2] as usize);
            let need = 2 * n + speeds * 24;
            let f = floats.get(at..at + need).ok_or_else(bad)?;
            at += need;
            let moments = f[2 * n..]
                .chunks(24)
                .map(|r| {
                    std::array::from_fn(|k| {
                        std::array::from_fn(|j| {
                            let i = 6 * k + 3 * j;
                            Moments {
                                n: r[i],
                                mean: r[i + 1],
                                m2: r[i + 2],
                            }
                        })
                    })
                })
                .collect();
            chunks.push(Chunk {
                first,
                weave_speeds: f[..n].to_vec(),
                capsize_speeds: f[n..2 * n].to_vec(),
                invalid,
                moments,
            });
        }
        if at != floats.len() {
            return Err(bad());
        }
        Ok(MonteCarloParts { chunks })
    }
}

/// Newton's method on a sample's crossing function from the nominal critical speed.
fn crossing_speed(cm: &CanonicalMatrices, g: f64, start: f64, crossing: Crossing) -> f64 {
    let cmd = CanonicalMatrices {
        m: cm.m.map(Dual64::from),
        c1: cm.c1.map(Dual64::from),
        k0: cm.k0.map(Dual64::from),
        k2: cm.k2.map(Dual64::from),
    };
    let f = |v: f64| {
        let (g, v) = (Dual64::from(g), Dual64::from(v).derivative());
        let h = crossing_function(&cmd, g, v, crossing);
        let [_, a1, _, a3, _] = coefficients(&cmd, g, v);
        (h.re, h.eps, a1.re / a3.re)
    };
    let mut v = start;
    for _ in 0..30 {
        let (h, dh, ratio) = f(v);
        let step = h / dh;
        if !step.is_finite() {
            return f64::NAN;
        }
        v -= step;
        if step.abs() <= 1e-13 * v.abs().max(1.0) {
            let (_, _, ratio_at) = f(v);
            // An oscillatory crossing is a complex pair on the axis: a1/a3 > 0 there.
            let oscillatory = ratio_at > 0.0 || ratio > 0.0;
            return if crossing == Crossing::Real || oscillatory {
                v
            } else {
                f64::NAN
            };
        }
    }
    f64::NAN
}

/// The roots of the quartic `a` near `nominal`, from Newton's method on its factorization
/// into the two quadratic factors `start` of the nominal roots' pairs `groups`; each factor's
/// two roots go to its two columns in the order nearer the nominal values. `None` where the
/// factorization does not converge.
fn factored_roots(
    a: &[f64; 5],
    nominal: &[C64; 4],
    (groups, start): &([[usize; 2]; 2], Factors),
) -> Option<[C64; 4]> {
    let b = [a[3] / a[4], a[2] / a[4], a[1] / a[4], a[0] / a[4]];
    let factors = newton_factors(&b, *start)?;
    let mut roots = [C64::new(0.0, 0.0); 4];
    for ([i, j], [p, q]) in groups.iter().zip(factors) {
        let [x, y] = quadratic_roots(p, q);
        let straight = (x - nominal[*i]).norm_sqr() + (y - nominal[*j]).norm_sqr();
        let crossed = (y - nominal[*i]).norm_sqr() + (x - nominal[*j]).norm_sqr();
        let (x, y) = if straight <= crossed { (x, y) } else { (y, x) };
        roots[*i] = x;
        roots[*j] = y;
    }
    Some(roots)
}

impl Nominal<'_> {
    /// The standard normal deviates of sample `s`.
    fn deviates(&self, s: usize) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(s as u64);
        (0..self.uncertainty.inputs.len())
            .map(|_| StandardNormal.sample(&mut rng))
            .collect()
    }

    fn chunk(&self, first: usize, end: usize) -> Chunk {
        let speeds = &self.sweep.speeds;
        let nominal = &self.sweep.eigenvalues;
        let mut chunk = Chunk {
            first,
            weave_speeds: Vec::with_capacity(end - first),
            capsize_speeds: Vec::with_capacity(end - first),
            invalid: 0,
            moments: Vec::new(),
        };
        // Per speed, column and part: count, and sums of the deviations from the nominal
        // value and of their squares (shifted sums, accurate because the samples scatter
        // about the nominal value; no division per sample), turned into moments at the end.
        let mut sums = vec![[[[0.0f64; 3]; 2]; 4]; speeds.len()];
        for s in first..end {
            let z = self.deviates(s);
            let u: Vec<f64> = self
                .uncertainty
                .inputs
                .iter()
                .zip(&z)
                .map(|(i, z)| i.value + i.sigma * z)
                .collect();
            let model = self
                .uncertainty
                .parameters_at(self.parameters, &u)
                .and_then(|p| LinearModel::new(&p));
            let Ok(model) = model else {
                chunk.invalid += 1;
                chunk.weave_speeds.push(f64::NAN);
                chunk.capsize_speeds.push(f64::NAN);
                continue;
            };
            let (cm, g) = (model.matrices, model.g);
            let at = |v: Option<f64>, crossing| {
                v.map_or(f64::NAN, |v| crossing_speed(&cm, g, v, crossing))
            };
            chunk
                .weave_speeds
                .push(at(self.weave, Crossing::Oscillatory));
            chunk.capsize_speeds.push(at(self.capsize, Crossing::Real));
            for (i, &v) in speeds.iter().enumerate() {
                let start = &nominal[i];
                let a = coefficients(&cm, g, v);
                let factored = self.factors[i]
                    .as_ref()
                    .and_then(|f| factored_roots(&a, start, f));
                let roots = factored.or_else(|| {
                    schur_eigenvalues(&model.state_space(v).0, v)
                        .ok()
                        .map(|r| match_to(start, &r))
                });
                let Some(roots) = roots else { continue };
                for k in 0..4 {
                    for (sum, d) in sums[i][k]
                        .iter_mut()
                        .zip([roots[k].re - start[k].re, roots[k].im - start[k].im])
                    {
                        sum[0] += 1.0;
                        sum[1] += d;
                        sum[2] += d * d;
                    }
                }
            }
        }
        chunk.moments = sums
            .iter()
            .zip(nominal)
            .map(|(row, values)| {
                std::array::from_fn(|k| {
                    let shift = [values[k].re, values[k].im];
                    std::array::from_fn(|j| Moments::from_shifted_sums(row[k][j], shift[j]))
                })
            })
            .collect();
        chunk
    }
}

impl Uncertainty {
    /// The chunks `first_chunk..end_chunk` of a Monte Carlo run about the nominal set `p`
    /// and its sweep (samples `first_chunk·CHUNK` up to `options.samples`), computed in
    /// parallel; a part of a split run.
    pub fn monte_carlo_parts(
        &self,
        p: &Parameters,
        sweep: &EigenSweep,
        critical: &CriticalSpeeds,
        options: &MonteCarloOptions,
        chunks: std::ops::Range<usize>,
    ) -> Result<MonteCarloParts, BikeError> {
        if options.samples < 2 {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "Monte Carlo needs at least 2 samples, got {}",
                    options.samples
                ),
            }
            .into());
        }
        let nominal = Nominal {
            uncertainty: self,
            parameters: p,
            sweep,
            weave: critical.weave_speed,
            capsize: critical.capsize_speed,
            seed: options.seed,
            factors: sweep.eigenvalues.iter().map(pair_factors).collect(),
        };
        let n = options.samples;
        let chunks = chunks
            .into_par_iter()
            .filter(|c| c * CHUNK < n)
            .map(|c| nominal.chunk(c * CHUNK, ((c + 1) * CHUNK).min(n)))
            .collect();
        Ok(MonteCarloParts { chunks })
    }

    /// Number of chunks of a run of `samples` samples.
    pub fn monte_carlo_chunks(samples: usize) -> usize {
        samples.div_ceil(CHUNK)
    }

    /// A whole Monte Carlo run about the nominal set `p`, its sweep and critical speeds.
    pub fn monte_carlo(
        &self,
        p: &Parameters,
        sweep: &EigenSweep,
        critical: &CriticalSpeeds,
        options: &MonteCarloOptions,
    ) -> Result<MonteCarlo, BikeError> {
        let parts = self.monte_carlo_parts(
            p,
            sweep,
            critical,
            options,
            0..Self::monte_carlo_chunks(options.samples),
        )?;
        Ok(parts.merge(critical))
    }
}
