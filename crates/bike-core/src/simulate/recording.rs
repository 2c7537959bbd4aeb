//! The samples of a run: what [`Trajectory`] keeps at each one, recorded either on the
//! integrating thread or on a second thread that follows it.
//!
//! A sample costs about as much as a right-hand side evaluation (the pitch solve, the
//! dependent speeds, the energy and, with contact forces, Kane's accelerations and the force
//! balance), and at 100 Hz a run records one sample for every two or three evaluations. The
//! integrator needs nothing back from a sample, only whether it ends the run, so the two can
//! run as a pipeline: the integrating thread interpolates the state at each sample time and
//! queues it ([`Sampler::Queued`]), in batches of [`BATCH`] samples; the sample thread
//! ([`follow`]) records the queue in order, and sleeps between batches.
//! Both threads do exactly the arithmetic the single-threaded run does, in the same order on
//! each of the two chains of pitch guesses (the evaluations' and the samples'), so the
//! trajectory is the same to the bit. Where a sample ends the run (a wheel that lifted and
//! landed again between two step ends, which only a sample sees, or a state it cannot
//! record), the integrator may have gone up to a batch further; the run is cut
//! back to that sample with the counters of the step it fell in, as the single-threaded run
//! would have stopped there.

use super::evaluation::{SamplePoint, sample};
use super::{Inputs, SimOptions, SimulationEnd, Trajectory};
use crate::dynamics::ContactForces;
use crate::kinematics::coordinate::REAR_WHEEL;
use crate::kinematics::{Geometry, PitchGuess};
use crate::numerics::isa::Isa;
use crate::simulate::dop853::Statistics;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};

/// What recording one sample found.
pub(super) enum Sample {
    Ok,
    Invalid,
    WheelLift,
}

impl Sample {
    /// The end of the run this sample at `time` (s) calls for, if any.
    pub(super) fn end(self, time: f64) -> Option<(SimulationEnd, f64)> {
        match self {
            Sample::Ok => None,
            Sample::Invalid => Some((SimulationEnd::NoContact, time)),
            Sample::WheelLift => Some((SimulationEnd::WheelLift, time)),
        }
    }
}

/// Records samples into a [`Trajectory`], with the running largest energy drift and
/// constraint residual.
pub(super) struct Recorder<'a, const N: usize> {
    geo: &'a Geometry<f64>,
    inputs: &'a Inputs,
    contact_forces: bool,
    isa: Isa,
    /// Total energy at the start, J.
    e0: f64,
    /// The pitch of the last sample, where the next one's solve starts.
    pitch: PitchGuess,
    /// The samples so far.
    pub(super) out: Trajectory,
}

impl<'a, const N: usize> Recorder<'a, N> {
    /// An empty record of a run of `opts` with start energy `e0` (J), the first pitch solve
    /// starting from `pitch`.
    pub(super) fn new(
        geo: &'a Geometry<f64>,
        inputs: &'a Inputs,
        opts: &SimOptions,
        isa: Isa,
        e0: f64,
        pitch: PitchGuess,
    ) -> Self {
        // Samples at the rate, the start and a possible event time; capped so that a huge
        // rate grows the vectors as it goes instead of reserving up front.
        let expected = expected_samples(opts);
        let out = Trajectory {
            time: Vec::with_capacity(expected),
            q: Vec::with_capacity(expected),
            u: Vec::with_capacity(expected),
            energy: Vec::with_capacity(expected),
            work: Vec::with_capacity(expected),
            speed: Vec::with_capacity(expected),
            end_reason: SimulationEnd::EndTime,
            end_time: opts.duration,
            steps: 0,
            rejected_steps: 0,
            evaluations: 0,
            energy_drift: 0.0,
            max_constraint_residual: 0.0,
            inputs: Vec::with_capacity(expected),
            contact_forces: Vec::with_capacity(if opts.contact_forces { expected } else { 0 }),
        };
        Recorder {
            geo,
            inputs,
            contact_forces: opts.contact_forces,
            isa,
            e0,
            pitch,
            out,
        }
    }

    /// Record the integrated state `y` at `time` (s).
    pub(super) fn record(&mut self, time: f64, y: &[f64; N]) -> Sample {
        let (geo, inputs, forces, guess) = (self.geo, self.inputs, self.contact_forces, self.pitch);
        let point = self.isa.run(
            #[inline(always)]
            || sample(geo, inputs, forces, &guess, time, y),
        );
        let Some(SamplePoint {
            q,
            u,
            tau,
            forces,
            energy: e,
            residual,
            pitch,
        }) = point
        else {
            return Sample::Invalid;
        };
        self.pitch = pitch;
        let out = &mut self.out;
        out.max_constraint_residual = out.max_constraint_residual.max(residual);
        let work: [f64; 3] = std::array::from_fn(|k| y.get(10 + k).copied().unwrap_or(0.0));
        out.energy_drift = out
            .energy_drift
            .max((e - self.e0 - work.iter().sum::<f64>()).abs() / self.e0.abs().max(1e-300));
        out.time.push(time);
        out.q.push(q);
        out.u.push(u);
        out.energy.push(e);
        out.work.push(work);
        out.speed.push(-geo.rR * u[REAR_WHEEL]);
        out.inputs.push(tau);
        if let Some(f) = forces {
            out.contact_forces.push(ContactForces::from(f));
            // z is down: the ground pushes with a negative z component.
            if f[0].z > 0.0 || f[1].z > 0.0 {
                return Sample::WheelLift;
            }
        }
        Sample::Ok
    }
}

/// The samples a run of `opts` records at most, if it runs to the end (the start, one per
/// period, and an event time), capped at a million.
pub(super) fn expected_samples(opts: &SimOptions) -> usize {
    ((opts.duration * opts.rate).min(1e6) as usize) + 2
}

/// A sample the integrator asks for: the integrated state `y` at `time` (s), from the
/// accepted step with index `step`; `checked` where a sample that ends the run ends it there
/// (the start and the fall are recorded without that check).
pub(super) struct Request<const N: usize> {
    time: f64,
    y: [f64; N],
    step: usize,
    checked: bool,
}

/// Where the integrating thread puts its samples.
pub(super) enum Sampler<'r, 'a, const N: usize> {
    /// Recorded at once, on this thread.
    Here(&'r mut Recorder<'a, N>),
    /// Queued for the sample thread ([`follow`]).
    Queued {
        queue: Sender<Vec<Request<N>>>,
        /// The samples not sent yet.
        batch: Vec<Request<N>>,
        /// Set by the sample thread when a sample ended the run.
        ended: &'r AtomicBool,
        /// The integrator's counters after each accepted step, by step index.
        steps: Vec<Statistics>,
        /// Time of the last sample queued, s.
        last: Option<f64>,
    },
}

impl<const N: usize> Sampler<'_, '_, N> {
    /// Note an accepted step with the counters so far; returns its index.
    pub(super) fn step(&mut self, stats: &Statistics) -> usize {
        match self {
            Sampler::Here(_) => 0,
            Sampler::Queued { steps, .. } => {
                steps.push(*stats);
                steps.len() - 1
            }
        }
    }

    /// Record (or queue) the sample of `y` at `time` (s) in step `step`; the end of the run
    /// it calls for, if `checked` (a queued sample's end is found by the sample thread).
    pub(super) fn take(
        &mut self,
        time: f64,
        y: &[f64; N],
        step: usize,
        checked: bool,
    ) -> Option<(SimulationEnd, f64)> {
        match self {
            Sampler::Here(recorder) => {
                let found = recorder.record(time, y);
                if checked { found.end(time) } else { None }
            }
            Sampler::Queued {
                queue, batch, last, ..
            } => {
                *last = Some(time);
                batch.push(Request {
                    time,
                    y: *y,
                    step,
                    checked,
                });
                if batch.len() >= BATCH {
                    send(queue, batch);
                }
                None
            }
        }
    }

    /// Whether a queued sample already ended the run.
    pub(super) fn ended(&self) -> bool {
        match self {
            Sampler::Here(_) => false,
            Sampler::Queued { ended, .. } => ended.load(Ordering::Acquire),
        }
    }

    /// Time of the last sample recorded or queued, s.
    pub(super) fn last_time(&self) -> Option<f64> {
        match self {
            Sampler::Here(recorder) => recorder.out.time.last().copied(),
            Sampler::Queued { last, .. } => *last,
        }
    }

    /// The counters after each accepted step, by step index (none where the samples are
    /// recorded on this thread); sends the last batch and closes the queue, so that the
    /// sample thread finishes.
    pub(super) fn into_steps(self) -> Vec<Statistics> {
        match self {
            Sampler::Here(_) => Vec::new(),
            Sampler::Queued {
                queue,
                mut batch,
                steps,
                ..
            } => {
                send(&queue, &mut batch);
                steps
            }
        }
    }
}

/// Samples per batch. The sample thread sleeps between batches instead of waiting busily
/// (which leaves a core spinning and measured no faster), so each batch costs the integrating
/// thread one wake-up of it, a system call. 64 samples, a dozen steps and some 100 µs of the
/// sample thread's work, keep that to about thirty wake-ups in a 20 s run at 100 Hz and
/// leave at most that much work after the integration ends.
pub(super) const BATCH: usize = 64;

/// Send the samples of `batch` (if any) to the sample thread, leaving `batch` empty.
fn send<const N: usize>(queue: &Sender<Vec<Request<N>>>, batch: &mut Vec<Request<N>>) {
    if batch.is_empty() {
        return;
    }
    let full = std::mem::replace(batch, Vec::with_capacity(BATCH));
    // The sample thread closes the queue only after a sample ended the run, which `ended`
    // then reports.
    let _ = queue.send(full);
}

/// The sample thread: records the requests of `queue` in order until the queue closes or a
/// checked sample ends the run; then sets `ended` and returns that end with its step's
/// index.
pub(super) fn follow<const N: usize>(
    recorder: &mut Recorder<'_, N>,
    queue: Receiver<Vec<Request<N>>>,
    ended: &AtomicBool,
) -> Option<(SimulationEnd, f64, usize)> {
    for batch in queue {
        for request in batch {
            let found = recorder.record(request.time, &request.y);
            if !request.checked {
                continue;
            }
            if let Some((end, time)) = found.end(request.time) {
                ended.store(true, Ordering::Release);
                return Some((end, time, request.step));
            }
        }
    }
    None
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::dop853::Tolerances;
    use crate::simulate::test_runs::{benchmark, rolling, steer_pulse};
    use crate::simulate::{RunControl, SAMPLE_THREAD_MIN, Signal};

    /// The pipelined run gives the single-threaded trajectory bit for bit, counters and end
    /// included, for every way a run ends: at the end time (a duration that is no whole
    /// number of sample periods, so with an end sample), hands free and with a steer pulse
    /// (ten and thirteen states); by a fall; by a wheel lift (hands free and from a steer
    /// torque step, and without contact forces recorded), located by the integrating thread
    /// while the sample thread follows; and where the integrator gives up (too many steps),
    /// with a sample of the last state it reached.
    #[test]
    fn the_sample_thread_gives_the_same_trajectory() {
        let bike = benchmark();
        let pulse = steer_pulse();
        let yank = Inputs {
            steer: Signal::Step {
                start: 0.1,
                value: 20.0,
            },
            ..Default::default()
        };
        let opts = |duration: f64, contact_forces: bool| SimOptions {
            duration,
            contact_forces,
            ..Default::default()
        };
        let cases = [
            (
                rolling(4.6, 0.5),
                Inputs::default(),
                opts(6.005, true),
                SimulationEnd::EndTime,
            ),
            (
                rolling(4.6, 0.5),
                pulse,
                opts(3.0, true),
                SimulationEnd::EndTime,
            ),
            (
                rolling(8.0, 2.0),
                Inputs::default(),
                opts(20.0, false),
                SimulationEnd::Fell,
            ),
            (
                rolling(8.0, 0.0),
                yank,
                opts(3.0, true),
                SimulationEnd::WheelLift,
            ),
            (
                rolling(3.0, 0.5),
                Inputs::default(),
                opts(3.0, true),
                SimulationEnd::WheelLift,
            ),
            (
                rolling(1.0, 0.5),
                Inputs::default(),
                opts(10.0, false),
                SimulationEnd::WheelLift,
            ),
            (
                rolling(4.6, 0.5),
                Inputs::default(),
                SimOptions {
                    tolerances: Tolerances {
                        max_steps: 60,
                        ..Tolerances::default()
                    },
                    ..opts(10.0, true)
                },
                SimulationEnd::TooManySteps,
            ),
        ];
        for (start, inputs, opts, reason) in cases {
            assert!(expected_samples(&opts) >= SAMPLE_THREAD_MIN);
            let run = |sample_thread: bool| {
                let control = RunControl {
                    sample_thread,
                    ..Default::default()
                };
                bike.simulate_with(&start, &inputs, &opts, &control)
                    .unwrap()
            };
            let alone = run(false);
            assert_eq!(alone.end_reason, reason, "{:?}", alone.end_time);
            assert!(alone.time.len() > 10);
            assert_eq!(run(true), alone, "{reason:?}");
        }
    }
}
