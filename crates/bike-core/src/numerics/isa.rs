//! Hot code compiled for the processor's instruction set, chosen at run time.
//!
//! The innermost functions of a simulation (Kane's equations with the pitch solve, the pose
//! and the speed map inlined into them) are straight-line floating-point code. In the
//! baseline x86-64 instruction set (SSE2) arithmetic has two operands, so that code is two
//! fifths `movapd` (a third of them copies between registers, the rest loads and spills);
//! compiled with AVX's three-operand (VEX) forms, a simulation takes a fifth fewer
//! instructions. `Isa::run` runs a closure compiled for AVX2 where the processor has it.
//! Nothing else changes: Rust never fuses a multiply and an add on its own (no `mul_add` is
//! written in these paths), and every operation is the same IEEE one in either encoding, so
//! both give the same numbers bit for bit (checked in the tests of the simulation and here).
//! `BIKE_ISA=baseline` in the environment ([`ISA_VARIABLE`]) keeps a process in the baseline
//! code.
//!
//! Only code inlined into the closure is compiled for AVX2, so the functions those closures
//! call (the speed map and the dependent block's solve, the world inertias, the pose, the
//! pitch solve, the energies, the contact forces, `solve3`) are `#[inline(always)]`: a call
//! out to baseline code would also spill every live floating-point register around it.

/// An instruction set to run hot code in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The target's baseline.
    Baseline,
    /// AVX2, which x86-64 processors have had since 2013 (Intel) and 2015 (AMD). Made only
    /// by [`Isa::detect`] on a processor that has it: the soundness of [`Isa::run`] rests on
    /// that.
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

/// The environment variable that, set to `baseline`, keeps every run in the baseline
/// instruction set: for tools that emulate the processor and do not know every AVX
/// instruction (Valgrind 3.19 stops at a register-to-register `vmovq`).
pub(crate) const ISA_VARIABLE: &str = "BIKE_ISA";

impl Isa {
    /// The best instruction set of this processor, unless [`ISA_VARIABLE`] is `baseline`
    /// (decided once per process).
    #[inline]
    pub(crate) fn detect() -> Self {
        static CHOSEN: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *CHOSEN.get_or_init(|| {
            if std::env::var(ISA_VARIABLE).is_ok_and(|v| v.eq_ignore_ascii_case("baseline")) {
                return Isa::Baseline;
            }
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
            Isa::Baseline
        })
    }

    /// `f()`, compiled for this instruction set where `f` is an `#[inline(always)]` closure
    /// (and what it calls is inlined into it).
    #[inline(always)]
    pub(crate) fn run<R>(self, f: impl FnOnce() -> R) -> R {
        match self {
            Isa::Baseline => f(),
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: `Isa::Avx2` exists only where the processor has AVX2 (`detect`).
            Isa::Avx2 => unsafe { avx2(f) },
        }
    }
}

/// `f()` with AVX2 enabled in what is inlined into it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::kane;
    use crate::kinematics::pose;
    use crate::{NonlinearModel, Parameters, ReducedState};

    /// Kane's equations give the same numbers bit for bit in every instruction set this
    /// processor has, at states spread over lean, steer and their rates.
    #[test]
    fn kane_s_equations_are_the_same_in_every_instruction_set() {
        let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
        let geo = bike.geometry();
        let mut compared = 0;
        for i in 0..50 {
            let f = i as f64;
            let r = ReducedState {
                lean: 0.6 * (0.37 * f).sin(),
                steer: 0.9 * (0.53 * f).cos(),
                lean_rate: 2.0 * (0.71 * f).sin(),
                steer_rate: 3.0 * (0.29 * f).cos(),
                rear_wheel_rate: -3.0 - f,
                ..Default::default()
            };
            let Ok(s) = bike.state(&r) else { continue };
            let x = pose(geo, &s.q);
            let w = [s.u[3], s.u[5], s.u[6]];
            let tau = [0.3, -1.2, 0.5];
            let baseline = Isa::Baseline.run(|| kane::accelerations(geo, &x, w, tau));
            let best = Isa::detect().run(
                #[inline(always)]
                || kane::accelerations(geo, &x, w, tau),
            );
            assert!(baseline.is_some());
            assert_eq!(best, baseline, "state {i}");
            compared += 1;
        }
        assert!(compared > 40, "{compared} states");
    }
}
