//! The simulation's innermost work: the rates of the integrated state at one evaluation
//! ([`rates`]) and the quantities recorded at one sample ([`sample`]). Everything they call
//! is inlined into them, so that the simulation runs them compiled for the processor's
//! instruction set (`crate::numerics::isa::Isa::run`); every instruction set gives the same numbers
//! (checked in the tests).

use super::Inputs;
use super::inputs::segment_time;
use crate::dynamics::energy::{kinetic_energy, potential_energy};
use crate::dynamics::kane::{self, WheelForces};
use crate::kinematics::{
    Geometry, PitchGuess, PitchSolution, Pose, contact_velocities, coordinate::*, motion,
    pitch_solution, pose_from,
};
use std::cell::Cell;

/// The speeds the input torques may use, from an integrated state vector: feedback needs the
/// lean and steer rates and the rear wheel rate, which are states (the others are left
/// zero).
#[inline(always)]
fn known_rates<const N: usize>(y: &[f64; N]) -> [f64; 8] {
    let mut u = [0.0; 8];
    u[LEAN] = y[7];
    u[STEER] = y[8];
    u[REAR_WHEEL] = y[9];
    u
}

/// Why the equations of motion could not be evaluated at a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum RhsFailure {
    /// No pitch puts the front wheel on the ground at this lean and steer: the state has
    /// left the configurations with both wheels in contact.
    NoContact,
    /// The speed partition (the rear wheel rate independent) is singular at this
    /// configuration, or the reduced mass matrix is: a limit of the formulation.
    SingularPartition,
}

/// Coordinates and pose of a reduced state vector, the pitch solved from `guess`. (Inlined:
/// returned through a call, the pose is a copy of 600 bytes per evaluation.)
#[inline(always)]
fn configuration<const N: usize>(
    geo: &Geometry<f64>,
    y: &[f64; N],
    guess: &PitchGuess,
) -> Result<([f64; 8], Pose<f64>, PitchSolution), RhsFailure> {
    let p = pitch_solution(geo, y[3], y[4], guess).map_err(|_| RhsFailure::NoContact)?;
    let q = [y[0], y[1], y[2], y[3], p.pitch, y[4], y[5], y[6]];
    let x = pose_from(geo, &q, p.lean_sin_cos, p.pitch_sin_cos, &p.steer_rotation);
    Ok((q, x, p))
}

/// The rates of the integrated state `y` (the reduced state, then the inputs' work when `N`
/// is 13) at time `t` (s) of the input piece `segment`: the coordinates' rates from the
/// speeds, the independent speeds' from Kane's equations ([`kane::accelerations`]), the
/// work's from the input powers. The pitch is solved from the last evaluation's, which
/// `last_pitch` holds and is given this one's. An error says why the state has none.
#[inline(always)]
pub(super) fn rates<const N: usize>(
    geo: &Geometry<f64>,
    inputs: &Inputs,
    last_pitch: &Cell<PitchGuess>,
    segment: (f64, f64),
    t: f64,
    y: &[f64; N],
) -> Result<[f64; N], RhsFailure> {
    let (q, x, solution) = configuration(geo, y, &last_pitch.get())?;
    last_pitch.set(PitchGuess::from_solution(&solution));
    let tau = inputs.torques(
        segment_time(t, segment),
        &q,
        &known_rates(y),
        -geo.rR * y[9],
    );
    let (u, udot) = kane::accelerations(geo, &x, [y[7], y[8], y[9]], tau)
        .ok_or(RhsFailure::SingularPartition)?;
    let rates = [
        u[X],
        u[Y],
        u[YAW],
        u[LEAN],
        u[STEER],
        u[REAR_WHEEL],
        u[FRONT_WHEEL],
        udot[LEAN],
        udot[STEER],
        udot[REAR_WHEEL],
    ];
    let powers = Inputs::powers(&tau, &u);
    Ok(std::array::from_fn(|k| {
        if k < 10 { rates[k] } else { powers[k - 10] }
    }))
}

/// The normal forces `[rear, front]` (N, positive while the ground pushes) at the integrated
/// state `y` at time `t` (s) of the input piece `segment`, from Kane's accelerations in
/// closed form ([`kane::accelerations_and_contact_forces`]), the pitch solved from `guess`:
/// the wheel-lift event function, zero where a wheel leaves the ground.
#[inline(always)]
pub(super) fn normal_forces<const N: usize>(
    geo: &Geometry<f64>,
    inputs: &Inputs,
    guess: &PitchGuess,
    segment: (f64, f64),
    t: f64,
    y: &[f64; N],
) -> Result<[f64; 2], RhsFailure> {
    let (q, x, _) = configuration(geo, y, guess)?;
    let tau = inputs.torques(
        segment_time(t, segment),
        &q,
        &known_rates(y),
        -geo.rR * y[9],
    );
    let (_, _, f) = kane::accelerations_and_contact_forces(geo, &x, [y[7], y[8], y[9]], tau)
        .ok_or(RhsFailure::SingularPartition)?;
    // z is down: the ground pushes with a negative z component.
    Ok([-f[0].z, -f[1].z])
}

/// What one sample records of the integrated state, before it is stored.
#[derive(Debug, Clone, Copy)]
pub(super) struct SamplePoint {
    /// Coordinates (order of [`crate::kinematics::coordinate`]).
    pub q: [f64; 8],
    /// Speeds.
    pub u: [f64; 8],
    /// Input torques `[T_phi, T_delta, T_d]`, N m.
    pub tau: [f64; 3],
    /// Forces of the ground on the wheels, if asked for.
    pub forces: Option<WheelForces<f64>>,
    /// Total energy, J.
    pub energy: f64,
    /// The larger of the front contact's height (m) and the largest contact-point velocity
    /// (m/s).
    pub residual: f64,
    /// The pitch, where the next sample's solve starts.
    pub pitch: PitchGuess,
}

/// The coordinates, speeds, torques, energy and constraint residual of the integrated state
/// `y` at `time` (s), with the contact forces if `contact_forces` (from Kane's accelerations
/// in closed form, [`kane::accelerations_and_contact_forces`], whose speeds are then the
/// ones recorded), the pitch solved from `guess`. `None` where the state has no valid
/// configuration.
#[inline(always)]
pub(super) fn sample<const N: usize>(
    geo: &Geometry<f64>,
    inputs: &Inputs,
    contact_forces: bool,
    guess: &PitchGuess,
    time: f64,
    y: &[f64; N],
) -> Option<SamplePoint> {
    let (q, x, solution) = configuration(geo, y, guess).ok()?;
    let w = [y[7], y[8], y[9]];
    let tau = inputs.torques(time, &q, &known_rates(y), -geo.rR * y[9]);
    let (u, forces) = if contact_forces {
        let (u, _, f) = kane::accelerations_and_contact_forces(geo, &x, w, tau)?;
        (u, Some(f))
    } else {
        (kane::speeds(&x, w)?, None)
    };
    let m = motion(&x, &u);
    let rolling = contact_velocities(&x, &m)
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    Some(SamplePoint {
        q,
        u,
        tau,
        forces,
        energy: kinetic_energy(geo, &x, &m) + potential_energy(geo, &x),
        residual: x.front_contact.z.abs().max(rolling),
        pitch: PitchGuess::from_solution(&solution),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::isa::Isa;
    use crate::simulate::test_runs::{benchmark, rolling, steer_pulse};
    use crate::simulate::{RunControl, SimOptions};
    use crate::{Parameters, ReducedState};

    /// Rolling straight and upright at a steady speed nothing accelerates, so the normal
    /// forces are the static ones: the front carries `g (mB xB + mH xH + mF w) / w`, the
    /// rear the rest of the weight (moments about the rear contact). To 1e-10 relative,
    /// round-off of the closed-form contact forces.
    #[test]
    fn the_normal_forces_of_steady_rolling_are_the_static_loads() {
        let p = Parameters::benchmark();
        let bike = benchmark();
        let s = ReducedState::rolling(5.0, p.rR);
        let y = [
            0.0,
            0.0,
            0.0,
            s.lean,
            s.steer,
            0.0,
            0.0,
            0.0,
            0.0,
            s.rear_wheel_rate,
        ];
        let [rear, front] = normal_forces(
            bike.geometry(),
            &Inputs::default(),
            &PitchGuess::new(0.0),
            (0.0, 1.0),
            0.0,
            &y,
        )
        .unwrap();
        let weight = p.g * (p.mR + p.mB + p.mH + p.mF);
        let want_front = p.g * (p.mB * p.xB + p.mH * p.xH + p.mF * p.w) / p.w;
        assert!(
            (front - want_front).abs() < 1e-10 * weight,
            "{front} vs {want_front}"
        );
        assert!(
            (rear + front - weight).abs() < 1e-10 * weight,
            "{rear} + {front}"
        );
    }

    /// A state beyond the configurations with both wheels down (the rear wheel flat,
    /// |lean| > pi/2) is named as that, for the run's end.
    #[test]
    fn a_state_without_contact_is_named() {
        let bike = benchmark();
        let y = [0.0, 0.0, 0.0, 1.6, 0.1, 0.0, 0.0, 0.0, 0.0, -10.0];
        let pitch = Cell::new(PitchGuess::new(0.0));
        let r = rates(
            bike.geometry(),
            &Inputs::default(),
            &pitch,
            (0.0, 1.0),
            0.0,
            &y,
        );
        assert_eq!(r, Err(RhsFailure::NoContact));
    }

    /// Every instruction set this processor has gives the baseline's trajectory bit for bit:
    /// a hands-free run (ten states) and one with a steer torque pulse (thirteen), both with
    /// contact forces at the samples, and one without them.
    #[test]
    fn every_instruction_set_gives_the_same_numbers() {
        let (bike, start) = (benchmark(), rolling(4.6, 0.5));
        let pulse = steer_pulse();
        let opts = SimOptions {
            duration: 4.0,
            ..Default::default()
        };
        let run = |inputs: &Inputs, opts: &SimOptions, isa: Isa| {
            let control = RunControl::default();
            if inputs.is_hands_free() {
                bike.simulate_states::<10>(&start, inputs, opts, &control, isa)
            } else {
                bike.simulate_states::<13>(&start, inputs, opts, &control, isa)
            }
            .unwrap()
        };
        let without_forces = SimOptions {
            contact_forces: false,
            ..opts
        };
        for (inputs, opts) in [
            (&Inputs::default(), &opts),
            (&pulse, &opts),
            (&Inputs::default(), &without_forces),
        ] {
            let baseline = run(inputs, opts, Isa::Baseline);
            assert!(baseline.evaluations > 100 && baseline.time.len() == 401);
            assert_eq!(run(inputs, opts, Isa::detect()), baseline);
        }
    }
}
