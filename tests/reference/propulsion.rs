//! Propulsion: the drive torque on the rear wheel in the three formulations (against the
//! closed form of an upright bicycle rolling as one mass) and the energy balance of runs
//! with input torques, `E(t) = E(0) + W(t)`.

use bike_core::kinematics::coordinate::*;
use bike_core::simulate::dop853::Tolerances;
use bike_core::simulate::{Controller, Inputs, Signal, SimOptions, SimulationEnd};
use bike_core::{Formulation, LinearModel, NonlinearModel, Parameters, ReducedState, Torques};

/// Upright and straight, the bicycle under a drive torque `T_d` is one rolling mass: by the
/// balance of power, `T_d v / rR = (m + IRyy / rR² + IFyy / rF²) v v'` with `m` the total
/// mass, lean and steer stay zero by symmetry, and the front wheel, rolling freely, is
/// pushed back by the ground with `IFyy v' / rF²` while the rear contact carries the rest
/// of `m v'`. Every formulation matches this to 1e-12 relative (round-off of a few hundred
/// operations).
#[test]
fn an_upright_bicycle_under_a_drive_torque_accelerates_as_one_rolling_mass() {
    for p in [Parameters::benchmark(), {
        let mut q = Parameters::benchmark();
        q.rR = 0.35;
        q.IRyy = 0.2;
        q.mB = 70.0;
        q
    }] {
        let bike = NonlinearModel::new(&p).unwrap();
        let mass = p.mR + p.mB + p.mH + p.mF;
        let equivalent = mass + p.IRyy / (p.rR * p.rR) + p.IFyy / (p.rF * p.rF);
        for (speed, drive) in [(3.0, 5.0), (0.5, -12.0), (7.0, 1.0)] {
            let s = bike.state(&ReducedState::rolling(speed, p.rR)).unwrap();
            let acceleration = drive / (p.rR * equivalent);
            let tau = Torques {
                drive,
                ..Default::default()
            };
            for method in [
                Formulation::NewtonEuler,
                Formulation::Lagrange,
                Formulation::Kane,
            ] {
                let a = bike.accelerations(&s, tau, method).unwrap();
                let forward = -p.rR * a.udot[REAR_WHEEL];
                assert!(
                    (forward - acceleration).abs() < 1e-12 * acceleration.abs(),
                    "{method:?} at {speed} m/s: {forward} against {acceleration}"
                );
                assert!(
                    a.udot[LEAN].abs() < 1e-12 && a.udot[STEER].abs() < 1e-12,
                    "{method:?}: {:?}",
                    a.udot
                );
                if let Some(f) = a.contact_forces {
                    let front = -p.IFyy * acceleration / (p.rF * p.rF);
                    let rear = mass * acceleration - front;
                    let scale = mass * acceleration.abs();
                    assert!(
                        (f.front[0] - front).abs() < 1e-12 * scale
                            && (f.rear[0] - rear).abs() < 1e-12 * scale,
                        "{method:?}: forces {f:?}, expected x {rear} and {front}"
                    );
                }
            }
        }
    }
}

fn opts(duration: f64) -> SimOptions {
    SimOptions {
        duration,
        rate: 100.0,
        tolerances: Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// A constant drive torque does the work `-T_d (rear_wheel(t) - rear_wheel(0))`, read off
/// the integrated wheel angle: the energy gain matches it to 1e-10 of the energy at every
/// sample, and so does the work the simulation integrates from the power.
#[test]
fn a_constant_drive_torque_does_the_work_its_wheel_angle_says() {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    for drive in [4.0, -3.0] {
        let start = ReducedState {
            lean_rate: 0.4,
            ..ReducedState::rolling(5.0, p.rR)
        };
        let inputs = Inputs {
            drive: Signal::Constant(drive),
            ..Default::default()
        };
        let run = bike.simulate(&start, &inputs, &opts(4.0)).unwrap();
        assert_eq!(run.end_reason, SimulationEnd::EndTime);
        let e0 = run.energy[0];
        for i in 0..run.time.len() {
            let work = -drive * (run.q[i][REAR_WHEEL] - run.q[0][REAR_WHEEL]);
            assert!(
                (run.energy[i] - e0 - work).abs() < 1e-10 * e0,
                "{drive} N m at {} s: gain {} against work {work}",
                run.time[i],
                run.energy[i] - e0
            );
            let [lean, steer, drive_work] = run.work[i];
            assert!(lean == 0.0 && steer == 0.0 && (drive_work - work).abs() < 1e-10 * e0);
        }
        // The speed changed by what the work says (a real effect, not round-off).
        let gain = run.energy.last().unwrap() - e0;
        assert!(
            gain.abs() > 0.05 * e0.abs() && gain.signum() == drive.signum(),
            "{gain}"
        );
        assert!(run.energy_drift < 1e-10, "{:e}", run.energy_drift);
    }
}

/// Lean, steer and drive torques varying in time and a balance controller: the energy
/// changes by the integrated work of all of them, to 1e-10 of the energy. The energy comes
/// from the velocities, the work from the torques' power alone, so the balance checks the
/// placement of every torque in the equations of motion.
#[test]
fn the_energy_gain_is_the_work_of_every_input() {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let linear = LinearModel::new(&p).unwrap();
    for controller in [Controller::None, Controller::Lqr, Controller::Scheduled] {
        let inputs = Inputs {
            lean: "pulse:0.5:0.3:4".parse().unwrap(),
            steer: "sine:0.8:1.2".parse().unwrap(),
            drive: "ramp:1:3:6".parse().unwrap(),
            feedback: controller.feedback(&linear, 4.0).unwrap(),
            ..Default::default()
        };
        let start = ReducedState {
            lean_rate: 0.2,
            ..ReducedState::rolling(4.0, p.rR)
        };
        let run = bike.simulate(&start, &inputs, &opts(4.0)).unwrap();
        assert_eq!(run.end_reason, SimulationEnd::EndTime, "{controller:?}");
        // Each input does work of its own (the drive's ramp the most).
        let work = *run.work.last().unwrap();
        assert!(
            work.iter().all(|w| w.abs() > 1e-3),
            "{controller:?}: work {work:?}"
        );
        assert!(
            run.energy_drift < 1e-10,
            "{controller:?}: balance off by {:e}",
            run.energy_drift
        );
    }
}

/// Riding support: from walking pace (1 m/s) under a drive torque, the scheduled steer
/// controller keeps the bicycle up while it speeds up past 5 m/s; without it the same start
/// collapses within two seconds (lean growing, the front wheel turning into the fall until
/// it stands across the frame, where the rolling constraints leave no forward motion and the
/// equations are singular, or a wheel lifts first).
#[test]
fn the_scheduled_controller_carries_the_bicycle_from_walking_pace() {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let linear = LinearModel::new(&p).unwrap();
    let start = ReducedState {
        lean: 0.05,
        ..ReducedState::rolling(1.0, p.rR)
    };
    let drive = Signal::Pulse {
        start: 0.0,
        duration: 10.0,
        value: 12.0,
    };
    let controlled = Inputs {
        drive: drive.clone(),
        feedback: Controller::Scheduled.feedback(&linear, 1.0).unwrap(),
        ..Default::default()
    };
    let run = bike.simulate(&start, &controlled, &opts(20.0)).unwrap();
    assert_eq!(run.end_reason, SimulationEnd::EndTime);
    let peak_lean = run.q.iter().map(|q| q[LEAN].abs()).fold(0.0, f64::max);
    assert!(peak_lean < 0.1, "peak lean {peak_lean}");
    let last = run.q.last().unwrap();
    let rates = run.u.last().unwrap();
    assert!(last[LEAN].abs().max(rates[LEAN].abs()) < 1e-6, "{last:?}");
    let speed = *run.speed.last().unwrap();
    assert!(speed > 5.0, "final speed {speed}");
    assert!(run.energy_drift < 1e-10, "{:e}", run.energy_drift);

    let free = Inputs {
        drive,
        ..Default::default()
    };
    let fell = bike.simulate(&start, &free, &opts(20.0)).unwrap();
    assert!(
        matches!(
            fell.end_reason,
            SimulationEnd::Fell | SimulationEnd::WheelLift | SimulationEnd::SingularPartition
        ) && fell.end_time < 2.0,
        "{:?} at {}",
        fell.end_reason,
        fell.end_time
    );
    let end = fell.q.last().unwrap();
    assert!(end[LEAN].abs() > 0.25 && end[STEER].abs() > 1.0, "{end:?}");
}

/// The riding-support study on the benchmark: the ride from 1 m/s reaches the cruising
/// speed upright, the same start without the controller falls, and the push tolerance says
/// what the controller adds. Its hands-free half is checked against the linear model: the
/// lowest speed from which the hands-free bicycle recovers is the first grid speed above
/// the weave speed.
#[test]
fn the_riding_support_study_of_the_benchmark() {
    use bike_core::control::GainSchedule;
    use bike_core::riding_support::{RidingSupportOptions, riding_support};
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let linear = LinearModel::new(&p).unwrap();
    let schedule = GainSchedule::riding_support(&linear).unwrap();
    let opts = RidingSupportOptions::default();
    let study = riding_support(&bike, &schedule, &opts, None).unwrap();
    let ride = &study.ride;
    assert_eq!(ride.end_reason, SimulationEnd::EndTime);
    let cruise = opts.cruise.speed;
    assert!((ride.speed.last().unwrap() - cruise).abs() < 0.01 * cruise);
    assert!(study.time_to_cruise.is_some_and(|t| t < opts.duration));
    assert!(ride.energy_drift < 1e-10, "{:e}", ride.energy_drift);
    // The drive did the work of the speed-up; the steer controller little.
    let [lean, steer, drive] = study.work;
    let gain = ride.energy.last().unwrap() - ride.energy[0];
    assert!(lean == 0.0 && steer.abs() < 1e-3 * drive);
    assert!((gain - lean - steer - drive).abs() < 1e-10 * ride.energy[0].abs());
    assert!(study.peak_steer_torque > 0.0 && study.rms_steer_torque < study.peak_steer_torque);
    let (end, time) = (study.uncontrolled_end.reason, study.uncontrolled_end.time);
    assert!(
        matches!(end, SimulationEnd::Fell | SimulationEnd::WheelLift) && time < 2.0,
        "{end:?} at {time}"
    );
    // The controller holds the ride's start speed against the hold push, and never makes a
    // push harder to survive than hands free.
    assert!(
        study
            .lowest_held_speed
            .is_some_and(|v| v <= opts.start_speed),
        "{:?}",
        study.lowest_held_speed
    );
    for t in &study.tolerance {
        assert!(t.controlled >= t.hands_free, "{t:?}");
    }
    // Hands free, the pushes are survived in the self-stable range only, whose lower end
    // is the weave speed of the linear model.
    let weave = linear
        .eigen_sweep(&(0..=1000).map(|i| 0.01 * i as f64).collect::<Vec<_>>())
        .unwrap()
        .critical_speeds()
        .unwrap()
        .weave_speed
        .unwrap();
    let first_above = opts.speeds.iter().copied().find(|&v| v > weave);
    assert_eq!(study.lowest_hands_free_speed, first_above, "weave {weave}");
}
