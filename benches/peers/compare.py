"""Run the same work in bikedyn and in peer tools, check agreement, print and write a table.

Invoked by ``benches/peers/run``. Each comparison times both tools on this machine in this
run (best of several repetitions, wall time of one process on one core) and fails loudly
(exit status 1) when the results disagree beyond the stated tolerance.
"""

import argparse
import datetime
import os
import platform
import sys
import time
from importlib import metadata

import numpy as np

import bikedyn


class Seconds(float):
    """A best time (s) that remembers the median and the number of its repetitions."""


def best_time(f, repeat):
    """Smallest wall time of ``repeat`` calls of ``f`` (s, with its median and count), and
    the last result."""
    times = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    best = Seconds(min(times))
    best.median = float(np.median(times))
    best.runs = repeat
    return best, out


def shown(t):
    """A time in ms (in s from 10 s) with the median of its runs (or of what else its
    ``what`` names)."""
    what = getattr(t, "what", "runs")
    if t >= 10.0:
        return f"{t:.1f} s (median {t.median:.1f}, {t.runs} {what})"
    digits = 2 if t < 0.1 else 1
    return f"{t * 1e3:.{digits}f} ms (median {t.median * 1e3:.{digits}f}, {t.runs} {what})"


def criterion_median(root, bench):
    """Median (s) and 95 % interval of a criterion bench of ``benches/`` from its last run
    (``target/criterion``), or None when it has not run."""
    import json

    path = os.path.join(root, "target", "criterion", bench, "new", "estimates.json")
    try:
        with open(path) as f:
            m = json.load(f)["median"]
    except (OSError, KeyError, ValueError):
        return None
    ci = m["confidence_interval"]
    return m["point_estimate"] * 1e-9, ci["lower_bound"] * 1e-9, ci["upper_bound"] * 1e-9


def criterion_shown(root, bench, label):
    c = criterion_median(root, bench)
    if c is None:
        return f"{label}: not run"
    med, lo, hi = c
    unit, scale = ("µs", 1e6) if med < 1e-3 else ("ms", 1e3) if med < 1.0 else ("s", 1.0)
    return f"{label}: {med * scale:.3g} {unit} ({lo * scale:.3g}–{hi * scale:.3g})"


def sorted_eigenvalues(ev):
    """Each row sorted by (real, imaginary) part, so two solvers' columns line up."""
    out = np.empty_like(ev)
    for i, row in enumerate(ev):
        out[i] = sorted(row, key=lambda z: (round(z.real, 8), z.imag))
    return out


def eigen_sweep():
    """Eigenvalues of the benchmark over 10,001 speeds: BicycleParameters' Meijaard2007Model."""
    from bicycleparameters.models import Meijaard2007Model
    from bicycleparameters.parameter_sets import Meijaard2007ParameterSet

    bike = bikedyn.Bicycle.benchmark()
    par = dict(bike.parameters)
    par["v"] = 0.0
    model = Meijaard2007Model(Meijaard2007ParameterSet(par, True))
    speeds = np.linspace(0.0, 10.0, 10_001)

    def batched():
        # What a numpy user writes: the canonical matrices once, the state matrices A(v) of
        # every speed stacked by broadcasting, one batched eigvals call.
        m, c1, k0, k2 = model.form_reduced_canonical_matrices()
        minv = np.linalg.inv(m)
        v = speeds[:, None, None]
        a = np.zeros((len(speeds), 4, 4))
        a[:, 0, 2] = a[:, 1, 3] = 1.0
        a[:, 2:, :2] = -minv @ (par["g"] * k0 + v**2 * k2)
        a[:, 2:, 2:] = -v * (minv @ c1)
        return np.linalg.eigvals(a)

    t_slow, (ev_slow, _) = best_time(lambda: model.calc_eigen(v=speeds), 3)
    t_peer, ev_peer = best_time(batched, 10)
    t_ours, ev_ours = best_time(lambda: bike.eigenvalues(speeds), 20)
    diff_slow = np.abs(sorted_eigenvalues(ev_slow) - sorted_eigenvalues(ev_peer)).max()
    diff = np.abs(sorted_eigenvalues(ev_ours) - sorted_eigenvalues(ev_peer))
    # Near the double real roots (0.684 m/s for the benchmark) the eigenvalues are sensitive as the square root
    # of any perturbation, so the comparison is relative to that sensitivity there: LAPACK's
    # eigenvalues of A carry errors of about sqrt(eps |A|) at a double root.
    scale = np.maximum(1.0, np.abs(ev_peer).max(axis=1, keepdims=True))
    err = (diff / scale).max()
    double_roots = [c["speed"] for c in bike.critical_speeds(speeds)["coalescences"]]
    near_double = np.zeros(len(speeds), dtype=bool)
    for v in double_roots:
        near_double |= np.abs(speeds - v) < 0.01
    err_regular = (diff / scale)[~near_double].max()
    ok = err_regular <= 1e-10 and err <= 1e-7 and diff_slow <= 1e-7
    bp = f"BicycleParameters {metadata.version('bicycleparameters')}"
    return {
        "work": "eigenvalues of the benchmark at 10,001 speeds (0 to 10 m/s)",
        "peer": f"numpy {np.__version__} `linalg.eigvals` batched over the 10,001 stacked "
        f"state matrices, built from {bp}'s canonical matrices",
        "ours": "`Bicycle.eigenvalues` (eigenvalues followed continuously, mode order)",
        "t_peer": t_peer,
        "t_ours": t_ours,
        "goal": 10.0,
        "agreement": f"largest eigenvalue difference over max(1, modulus) = {err_regular:.1e} "
        f"(within 0.01 m/s of a double root: {err:.1e})",
        "criterion": ("eigen/sweep_10001_speeds_with_critical_speeds", "sweep with critical speeds"),
        "context": f"{bp} `Meijaard2007Model.calc_eigen` (numpy.linalg.eig per speed): "
        f"{t_slow * 1e3:.0f} ms, {t_slow / t_ours:.0f}× bikedyn",
        "ok": ok,
    }


class PeerModel:
    """The SymPy ``KanesMethod`` Whipple model (``whipple_sympy``) and the functions generated
    from it: ``lambdify`` with common subexpressions (vectorized over states) and PyDy's
    Cython ODE function (one state at a time). Records the one-off generation times."""

    def __init__(self, bike):
        import sympy as sm
        from pydy.codegen.ode_function_generators import CythonODEFunctionGenerator

        import whipple_sympy

        mp = bike.moore_parameters()
        self.lam = bike.parameters["lam"]
        self.constants = np.array([mp[k] for k in whipple_sympy.CONSTANTS])
        t = time.perf_counter()
        s = whipple_sympy.build()
        self.t_kane = time.perf_counter() - t
        mm, ff = s["mass_matrix_full"], s["forcing_full"]
        self.entries = [(i, j) for i in range(16) for j in range(16) if mm[i, j] != 0]
        args = [s["q"], s["u"], s["constants"], s["torques"]]
        exprs = [mm[i, j] for i, j in self.entries] + list(ff)
        t = time.perf_counter()
        self._vectorized = sm.lambdify(args, exprs, cse=True, modules="numpy")
        self.t_lambdify = time.perf_counter() - t
        t = time.perf_counter()
        generator = CythonODEFunctionGenerator(
            ff,
            s["q"],
            s["u"],
            s["constants"] + s["torques"],
            mass_matrix=mm,
            constants_arg_type="array",
        )
        self.rhs = generator.generate()
        # The compiled evaluation of M and F at one state, without PyDy's wrapper and solve
        # (it writes into the same two arrays at every call).
        self._eval = generator.eval_arrays
        self.t_cython = time.perf_counter() - t
        self._energy = sm.lambdify([s["q"], s["u"], s["constants"]], s["energy"], cse=True)
        self._holonomic = sm.lambdify([s["q"], s["constants"]], s["holonomic"], cse=True)

    def udot_vectorized(self, qm, um, torques):
        """All accelerations at states given as (n, 8) arrays: lambdified M and F, batched solve."""
        n = len(qm)
        vals = self._vectorized(list(qm.T), list(um.T), list(self.constants), list(torques.T))
        full = np.zeros((n, 16, 16))
        for (i, j), v in zip(self.entries, vals):
            full[:, i, j] = v
        forcing = np.stack([np.broadcast_to(v, (n,)) for v in vals[len(self.entries) :]], axis=1)
        return np.linalg.solve(full, forcing[..., None])[:, 8:, 0]

    def udot_cython_batched(self, qm, um, torques):
        """All accelerations: the compiled M and F evaluated state by state into stacked
        arrays, then one batched ``numpy.linalg.solve``."""
        n = len(qm)
        mm = np.empty((n, 16, 16))
        ff = np.empty((n, 16))
        p = np.concatenate([self.constants, [0.0, 0.0]])
        ev = self._eval
        for k in range(n):
            p[-2:] = torques[k]
            mm[k], ff[k] = ev(qm[k], um[k], p)
        return np.linalg.solve(mm, ff[..., None])[:, 8:, 0]

    def udot_cython(self, qm, um, torques):
        """All accelerations, one PyDy right-hand side call per state."""
        out = np.empty_like(qm)
        p = np.concatenate([self.constants, [0.0, 0.0]])
        for k in range(len(qm)):
            p[-2:] = torques[k]
            out[k] = self.rhs(np.concatenate([qm[k], um[k]]), 0.0, p)[8:]
        return out

    def energy(self, x):
        """Total energy at states ``x`` of shape (16, n) (Moore's q and u), J."""
        return self._energy(list(x[:8]), list(x[8:]), list(self.constants))

    def holonomic(self, x):
        """Height of the front contact above the ground at states (16, n), m."""
        return self._holonomic(list(x[:8]), list(self.constants))


def random_states(bike, n, seed):
    """``n`` valid states of the benchmark and torques: lean and steer up to 0.6 rad, any yaw,
    position and wheel angles, rates up to 2 rad/s and rear wheel rates for 0 to 6 m/s."""
    rng = np.random.default_rng(seed)
    q = np.empty((n, 8))
    u = np.empty((n, 8))
    for k in range(n):
        q[k], u[k] = bike.state(
            lean=rng.uniform(-0.6, 0.6),
            steer=rng.uniform(-0.6, 0.6),
            yaw=rng.uniform(-np.pi, np.pi),
            x=rng.uniform(-10, 10),
            y=rng.uniform(-10, 10),
            rear_wheel=rng.uniform(-np.pi, np.pi),
            front_wheel=rng.uniform(-np.pi, np.pi),
            lean_rate=rng.uniform(-2, 2),
            steer_rate=rng.uniform(-2, 2),
            rear_wheel_rate=rng.uniform(-20, 0),
        )
    torques = rng.uniform(-5, 5, size=(n, 2))
    return q, u, torques


def moore(bike, q, u, udot=None):
    """Rows of our (q, u[, udot]) in Moore's coordinates."""
    lam = bike.parameters["lam"]
    udot = np.zeros_like(q) if udot is None else udot
    rows = [bikedyn.to_moore(a, b, c, lam=lam) for a, b, c in zip(q, u, udot)]
    return tuple(np.array([r[i] for r in rows]) for i in range(3))


def accelerations(bike, peer):
    """Nonlinear accelerations at 10,000 random valid states with random torques."""
    n = 10_000
    q, u, torques = random_states(bike, n, seed=7)
    qm, um, _ = moore(bike, q, u)
    qm, um = np.ascontiguousarray(qm), np.ascontiguousarray(um)
    t_vec, peer_vec = best_time(lambda: peer.udot_vectorized(qm, um, torques), 5)
    t_cyb, peer_cyb = best_time(lambda: peer.udot_cython_batched(qm, um, torques), 5)
    t_cy, peer_cy = best_time(lambda: peer.udot_cython(qm, um, torques), 3)
    # Ours is the cheapest call of the table: 30 repetitions, so that its best is that of a
    # quiet machine (on this two-core machine the spread of 10 was up to 40 %).
    t_batch, ours = best_time(lambda: bike.accelerations_batch(q, u, torques), 30)

    def one_at_a_time():
        return [
            bike.accelerations((q[k], u[k]), tuple(torques[k]), method="kane")["udot"]
            for k in range(n)
        ]

    t_one, _ = best_time(one_at_a_time, 3)
    _, _, ours_m = moore(bike, q, u, ours)
    scale = np.maximum(1.0, np.abs(ours_m).max(axis=1))

    def err(theirs):
        return (np.abs(theirs - ours_m).max(axis=1) / scale).max()

    pydy, sympy_ = metadata.version("pydy"), metadata.version("sympy")
    variants = [
        (t_cyb, err(peer_cyb), f"PyDy {pydy} generated Cython evaluating M and F state by state "
         "(its `eval_arrays`, no Python wrapper), one batched `numpy.linalg.solve` of the 16×16 systems"),
        (t_vec, err(peer_vec), f"SymPy {sympy_} `KanesMethod`, `lambdify(cse=True)` over numpy "
         "arrays, batched `numpy.linalg.solve`"),
        (t_cy, err(peer_cy), f"PyDy {pydy} `generate_ode_function` (Cython) called per state, "
         "its own solve each call"),
    ]
    best = min(variants)
    others = "; ".join(
        f"{name}: {t * 1e3:.0f} ms, {t / t_batch:.0f}× bikedyn" for t, _, name in variants if t != best[0]
    )
    agree = "largest difference of the 8 accelerations over max(1, largest of them)"
    return [
        {
            "work": "nonlinear accelerations at 10,000 random valid states",
            "peer": best[2],
            "ours": "`Bicycle.accelerations_batch` (Kane's equations, GIL released, one thread)",
            "t_peer": best[0],
            "t_ours": t_batch,
            "goal": 5.0,
            "agreement": f"{agree}: best peer {best[1]:.1e}, every peer form ≤ "
            f"{max(e for _, e, _ in variants):.1e}",
            "criterion": ("dynamics_fast_path_kane", "one state, pitch given"),
            "context": f"{others}; bikedyn one state per Python call (`accelerations`, a dict "
            f"of results and the contact forces each): {t_one * 1e3:.0f} ms",
            "ok": max(e for _, e, _ in variants) <= 1e-10,
        },
    ]


#: The IFToMM uncontrolled-bicycle manoeuvres: forward speed (m/s) and initial lean rate (rad/s).
MANOEUVRES = [("M1", 4.0, 0.05), ("M2", 4.6, 0.5), ("M3", 8.0, 0.05)]


def simulations(bike, peer):
    """20 s hands-free runs of the IFToMM manoeuvres at rtol = atol = 1e-10, 100 Hz output."""
    from scipy.integrate import solve_ivp

    tol = 1e-10
    samples = np.linspace(0.0, 20.0, 2001)
    p = np.concatenate([peer.constants, [0.0, 0.0]])
    rows = []
    for name, v, lean_rate in MANOEUVRES:

        def ours_run(v=v, lean_rate=lean_rate, contact_forces=False):
            return bike.simulate(
                v,
                lean_rate=lean_rate,
                duration=20.0,
                rate=100.0,
                rtol=tol,
                atol=tol,
                contact_forces=contact_forces,
            )

        # The peer computes no contact forces, so neither does the timed run; the time with
        # them (Newton-Euler at every sample) is reported beside it.
        t_ours, run = best_time(ours_run, 15)
        t_forces, _ = best_time(lambda: ours_run(contact_forces=True), 3)
        qm, um, _ = moore(bike, run.q[:1], run.u[:1])
        x0 = np.concatenate([qm[0], um[0]])

        def peer_run(x0=x0, **sampling):
            return solve_ivp(
                lambda t, x: peer.rhs(x, t, p),
                (0.0, 20.0),
                x0,
                method="DOP853",
                rtol=tol,
                atol=tol,
                **sampling,
            )

        def peer_t_eval():
            sol = peer_run(t_eval=samples)
            return sol, sol.y

        def peer_dense():
            # No t_eval: the steps' interpolants kept, sampled at 100 Hz in one call.
            sol = peer_run(dense_output=True)
            return sol, sol.sol(samples)

        variants = []
        for label, run_peer in (
            ("`dense_output=True`, sampled at 100 Hz in one call", peer_dense),
            ("`t_eval` at 100 Hz", peer_t_eval),
        ):
            t_peer, (sol, y) = best_time(run_peer, 7)
            e = peer.energy(y)
            variants.append(
                {
                    "label": label,
                    "t": t_peer,
                    "sol": sol,
                    "y": y,
                    "drift": np.abs(e - e[0]).max() / abs(e[0]),
                    "holonomic": np.abs(peer.holonomic(y)).max(),
                }
            )
        best = min(variants, key=lambda r: r["t"])
        other = [r for r in variants if r is not best][0]
        sol, y = best["sol"], best["y"]
        qm_end, _, _ = moore(bike, run.q[-1:], run.u[-1:])
        d_lean = abs(y[3, -1] - qm_end[0, 3])
        d_steer = abs(y[6, -1] - qm_end[0, 6])
        rows.append(
            {
                "work": f"20 s hands-free simulation, IFToMM {name} ({v} m/s, lean rate "
                f"{lean_rate} rad/s), rtol = atol = 1e-10, 100 Hz output",
                "peer": f"SciPy {metadata.version('scipy')} `solve_ivp` DOP853 on the PyDy "
                f"Cython model (16 states, no projection), {best['label']}",
                "ours": "`Bicycle.simulate(contact_forces=False)` (DOP853 on the reduced state, "
                "pitch and dependent speeds solved at every evaluation)",
                "t_peer": best["t"],
                "t_ours": t_ours,
                "goal": 20.0,
                "agreement": f"final lean differs by {d_lean:.1e} rad, steer by {d_steer:.1e} "
                f"rad; energy drift at the samples: bikedyn {run.energy_drift:.1e} "
                f"({run.steps} steps, {run.evaluations} evaluations), peer {best['drift']:.1e} "
                f"({sol.nfev} evaluations); front contact height: peer's drifts to "
                f"{best['holonomic']:.1e} m, ours {run.max_constraint_residual:.1e}",
                "criterion": ("simulate/iftomm_4p6_20s_100hz", "M2") if name == "M2" else None,
                "context": f"peer with {other['label']}: {other['t'] * 1e3:.0f} ms, energy "
                f"drift {other['drift']:.1e}; bikedyn with contact forces at the samples "
                f"{t_forces * 1e3:.1f} ms",
                "ok": bool(sol.success) and d_lean <= 1e-7 and d_steer <= 1e-7,
            }
        )
    return rows


def basins(bike, peer):
    """The basin of straight running at 5 m/s over a 100 x 100 grid of lean (-0.35 to 0.35
    rad) and lean rate (-3 to 3 rad/s), 20 s horizons: bikedyn's whole grid, against SciPy's
    DOP853 on the PyDy model at an evenly spread sample of the grid's points, extrapolated."""
    from scipy.integrate import solve_ivp

    lean = np.linspace(-0.35, 0.35, 100)
    lean_rate = np.linspace(-3.0, 3.0, 100)
    # bikedyn's recovery: within 0.01 rad and rad/s for a second (at 5 m/s straight running
    # is linearly stable at every speed the runs reach).
    speed, horizon, tolerance, settle = 5.0, 20.0, 1e-2, 1.0
    # The grid alone (no boundary refinement), as the peer computes it.
    t_ours, b = best_time(
        lambda: bike.basin(speed, {"lean": lean, "lean_rate": lean_rate}, duration=horizon, rays=0),
        2,
    )
    p = np.concatenate([peer.constants, [0.0, 0.0]])
    rr = bike.parameters["rR"]
    samples = np.linspace(0.0, horizon, int(horizon * 20) + 1)
    fall_angle = np.radians(60.0)

    def fell(t, x):
        return abs(x[3]) - fall_angle

    fell.terminal = True

    def peer_point(phi, phi_dot):
        """One grid point as a skilled SciPy user would: the whole horizon with a terminal
        fall event, sampled at 20 Hz like bikedyn's runs, judged recovered when lean, steer
        and their rates stay below the tolerance over the last second."""
        q, u = bike.state(lean=phi, lean_rate=phi_dot, rear_wheel_rate=-speed / rr)
        qm, um, _ = moore(bike, q[None], u[None])
        sol = solve_ivp(
            lambda t, x: peer.rhs(x, t, p),
            (0.0, horizon),
            np.concatenate([qm[0], um[0]]),
            method="DOP853",
            rtol=1e-8,
            atol=1e-10,
            t_eval=samples,
            events=fell,
        )
        if sol.status == 1 or not sol.success:
            return False
        last = sol.t >= horizon - settle - 1e-12
        deviation = np.abs(sol.y[[3, 6, 11, 14]][:, last]).max()
        return bool(deviation < tolerance)

    picked = np.linspace(0, len(b["values"]) - 1, 60).round().astype(int)
    per_point = []
    agree = compared = 0
    for k in picked:
        phi, phi_dot = b["values"][k]
        t = time.perf_counter()
        recovered = peer_point(phi, phi_dot)
        per_point.append(time.perf_counter() - t)
        # The peer's model has no contact forces: where bikedyn stops at a wheel lift (or a
        # loss of contact) the peer runs on through, so those are not compared; nor a
        # numerical failure of ours (counted in the context column).
        if b["end_reason"][k] not in ("wheel_lift", "no_contact", "failed"):
            compared += 1
            agree += recovered == bool(b["recovered"][k])
    n = len(b["values"])
    # One process on one core; a pool of two processes on this 2-core machine halves it at best.
    t_peer = Seconds(np.mean(per_point) * n / 2)
    t_peer.median = float(np.median(per_point)) * n / 2
    t_peer.runs = len(picked)
    t_peer.what = "points timed, the median per point extrapolated alike"
    outcomes = {r: b["end_reason"].count(r) for r in sorted(set(b["end_reason"]))}
    return [
        {
            "work": "basin of straight running at 5 m/s, 100 x 100 grid of lean (±0.35 rad) and "
            "lean rate (±3 rad/s), 20 s horizons, rtol 1e-8, atol 1e-10",
            "peer": f"SciPy {metadata.version('scipy')} `solve_ivp` DOP853 on the PyDy Cython model, "
            "a terminal fall event, `t_eval` at 20 Hz, recovery judged over the last second; "
            f"{len(picked)} evenly spread grid points timed and extrapolated to the {n}, halved "
            "for a pool of 2 processes",
            "ours": "`Bicycle.basin(5.0, {...}, rays=0)` (2 threads, early ends)",
            "t_peer": t_peer,
            "t_ours": t_ours,
            "goal": None,
            "agreement": f"recovered or not: the same at {agree} of the {compared} sampled points "
            f"that neither lift a wheel nor lose contact in bikedyn (the peer's model has no "
            f"contact forces and runs on through the other {len(picked) - compared})",
            "context": f"peer per point: mean {np.mean(per_point) * 1e3:.0f} ms, median "
            f"{np.median(per_point) * 1e3:.0f} ms (one process: {np.mean(per_point) * n:.0f} s "
            f"for the grid); bikedyn's outcomes: "
            + ", ".join(f"{k} {v}" for k, v in outcomes.items()),
            "ok": compared > 0 and agree >= compared - 1,
        }
    ]


def lane_change(bike):
    """The least-effort lane change (5 m/s, 1 m to the right in 18 m, 180 nodes) by opty
    with IPOPT on the harness's SymPy model, against ``optimize_lane_change`` with the
    same (backward Euler) collocation and objective."""
    import opty
    import cyipopt

    import opty_lane_change

    nodes = 180
    print("generating opty's lane change (about two minutes) ...", file=sys.stderr)
    prob, guess, gen, (steer, n) = opty_lane_change.build(bike, nodes=nodes)
    t_peer, (x, info) = best_time(lambda: prob.solve(guess.copy()), 3)
    solve = lambda rule: bike.optimize_lane_change(nodes=nodes, collocation=rule)
    t_ours, ours = best_time(lambda: solve("backward-euler"), 5)
    t_trap, trap = best_time(lambda: solve("trapezoidal"), 5)
    rel = abs(info["obj_val"] - ours["objective"]) / ours["objective"]
    torque = x[steer:steer + n]
    # Moore's steer torque acts on the front frame about the steer axis as ours does.
    dt = min(np.abs(torque - ours["steer_torque"]).max(), np.abs(torque + ours["steer_torque"]).max())
    ok = ours["converged"] and info["status"] in (0, 1) and rel < 1e-6
    return [{
        "work": f"least-effort lane change, 5 m/s, 1 m in 18 m, {nodes} nodes, backward Euler",
        "peer": f"opty {opty.__version__} with IPOPT (cyipopt {cyipopt.__version__}, "
                "Debian's IPOPT with MUMPS) on the SymPy model, constraints and dependent "
                "accelerations as algebraic unknowns at the nodes, tol 1e-9",
        "t_peer": t_peer,
        "t_ours": t_ours,
        "goal": None,
        "criterion": ("manoeuvres/lane_change_180_nodes", "trapezoidal"),
        "agreement": f"objective {ours['objective']:.10f} vs {info['obj_val']:.10f} "
                     f"(relative {rel:.1e}); steer torque at the nodes within {dt:.1e} N m",
        "context": f"IPOPT status {info['status']} ({info['status_msg'].decode()}); bikedyn "
                   f"{ours['iterations']} iterations, trapezoidal {shown(t_trap)} "
                   f"({trap['iterations']} iterations, objective {trap['objective']:.6f}); the "
                   f"peer's one-off generation {gen['kane'] + gen['generate']:.0f} s "
                   f"(KanesMethod {gen['kane']:.1f} s, opty's code {gen['generate']:.1f} s)",
        "ok": ok,
    }]


#: BicycleParameters' bench measurements of the Browser, copied into the tests' data.
MEASURED_RAW = os.path.join("tests", "data", "bicycleparameters", "measured", "raw")


def measured_bicycle(root):
    """A measured bicycle loaded from its bench measurements with its parameters' σ:
    BicycleParameters' own computation from the raw data (``uncertainties``' first-order
    propagation) against ``Bicycle.from_file`` of the same ``BrowserMeasured.txt`` (the exact
    Jacobian by dual numbers); and, with no peer, the first-order σ of its critical speeds and
    Monte Carlo, from the criterion benches ``--bench uncertainty``."""
    import contextlib
    import io
    import json
    import shutil
    import tempfile
    import warnings

    os.environ.setdefault("MPLBACKEND", "Agg")
    import bicycleparameters

    raw = os.path.join(root, MEASURED_RAW)
    path = os.path.join(raw, "bicycles", "Browser", "RawData", "BrowserMeasured.txt")
    with tempfile.TemporaryDirectory() as tmp:
        # The package may write into its data directory (Plots/, a rewritten measurement
        # file for a bicycle without periods): it gets a copy of raw/.
        data = os.path.join(tmp, "raw")
        shutil.copytree(raw, data)

        def peer_load():
            with contextlib.redirect_stdout(io.StringIO()):
                return bicycleparameters.Bicycle("Browser", pathToData=data, forceRawCalc=True)

        t_peer, theirs = best_time(peer_load, 20)
    with warnings.catch_warnings():
        # Each read says that the parameters come from bench measurements (a FileWarning).
        warnings.simplefilter("ignore")
        t_ours, ours = best_time(lambda: bikedyn.Bicycle.from_file(path), 50)
    bench = theirs.parameters["Benchmark"]
    keys = list(ours.parameters)
    nominal = max(abs(ours.parameters[k] - bench[k].nominal_value) / abs(bench[k].nominal_value)
                  for k in keys if bench[k].nominal_value != 0.0)
    # bikedyn does not give the parameters' σ to Python; bike-core's are held to
    # BicycleParameters' stored reference (tests/reference/bench.rs), which this run's σ
    # must equal.
    with open(os.path.join(root, "tests", "data", "bicycleparameters", "measured",
                           "reference.json")) as f:
        reference = json.load(f)["bicycles"]["Browser"]["benchmark"]
    sigma = max(abs(bench[k].std_dev - reference[k]["std"]) / reference[k]["std"]
                for k in keys if reference[k]["std"] > 0.0)
    bp = f"BicycleParameters {metadata.version('bicycleparameters')}"
    none = (f"none: {bp} gives the parameters' σ but no critical speeds and no uncertainty "
            "of critical speeds or eigenvalues at all")
    checked = ("first order against central differences and 4,000-sample Monte Carlo: "
               "`cargo test -p bike-tests --test reference uncertainty`")
    crit_c = criterion_median(root, "uncertainty/load_measured_browser")
    vs_rust = (f"; the peer against criterion's median in Rust: {t_peer / crit_c[0]:.0f}×"
               if crit_c else "")
    # Timings on a shared machine: how busy it was (the criterion benches ran just before).
    load = f"load average {os.getloadavg()[0]:.1f} during this run"
    return [
        {
            "work": "load a measured bicycle (Browser) and its parameter σ",
            "peer": f"{bp} `Bicycle('Browser', pathToData=<temp copy of raw>, "
            "forceRawCalc=True)` (`uncertainties`' first-order propagation from the bench "
            "measurements)",
            "t_peer": t_peer,
            "t_ours": t_ours,
            "goal": None,
            "criterion": ("uncertainty/load_measured_browser", "file, parameters and Jacobian"),
            "agreement": f"26 parameters to {nominal:.1e} relative; their σ: the peer's equal "
            f"to {sigma:.1e} the stored reference that bike-core's are tested against (to 1e-8: "
            "`cargo test -p bike-tests --test reference bench`)",
            "context": f"bikedyn `Bicycle.from_file` (the exact Jacobian of the 26 parameters "
            f"with respect to the bench measurements, by dual numbers){vs_rust}; {bp} gives no "
            f"uncertainty of the critical speeds; {load}",
            "ok": nominal <= 1e-12 and sigma <= 1e-12,
        },
        {
            "work": "first-order σ of both critical speeds of a measured bicycle (Browser)",
            "peer": none,
            "t_peer": None,
            "t_ours": None,
            "goal_time": 1e-3,
            "goal_of": "uncertainty/critical_speed_sigmas_browser",
            "criterion": ("uncertainty/critical_speed_sigmas_browser",
                          "σ of the loaded bicycle's weave and capsize speeds"),
            "criterion_more": [("uncertainty/browser_file_to_critical_speed_sigmas",
                                "from the file (parameters, Jacobian, sweep of 1,001 speeds, "
                                "critical speeds, σ)")],
            "agreement": checked,
            "context": "implicit function theorem on exact derivatives (dual numbers) of the "
            f"Hurwitz determinant and of a0; from Python `Bicycle.critical_speeds(uncertainty=\"first-order\")`; {load}",
            "ok": True,
        },
        {
            "work": "Monte Carlo of a measured bicycle (Browser): 10,000 samples × 1,001 speeds",
            "peer": none,
            "t_peer": None,
            "t_ours": None,
            "goal_time": 1.0,
            "goal_of": "uncertainty/monte_carlo_10000x1001_browser",
            "criterion": ("uncertainty/monte_carlo_10000x1001_browser",
                          "2 threads, every sample's parameters, eigenvalues and critical speeds"),
            "agreement": checked,
            "context": "each sample's 26 parameters recomputed from its drawn bench "
            f"measurements; from Python `Bicycle.monte_carlo`, split over Dask workers by `Bicycle.monte_carlo_part`; {load}",
            "ok": True,
        },
    ]


def merge_rows(path, rows, table_line):
    """Replace (or append) the rows of ``rows`` in the table of an existing
    ``docs/performance.md``, matched by their work column."""
    with open(path) as f:
        lines = f.read().split("\n")
    for r in rows:
        line = table_line(r)
        key = f"| {r['work']} |"
        at = [i for i, l in enumerate(lines) if l.startswith(key)]
        if at:
            lines[at[0]] = line
        else:
            last = max(i for i, l in enumerate(lines) if l.startswith("| "))
            lines.insert(last + 1, line)
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", required=True)
    parser.add_argument("--no-write", action="store_true")
    parser.add_argument("--only", choices=["lane-change", "basin", "accelerations", "measured"],
                        help="run one comparison and merge its row into docs/performance.md")
    args = parser.parse_args()
    bike = bikedyn.Bicycle.benchmark()

    def table_line(r):
        crit = criterion_shown(args.root, *r["criterion"]) if r.get("criterion") else ""
        crit = "; ".join(x for x in [crit] + [criterion_shown(args.root, *c)
                                              for c in r.get("criterion_more", [])] if x)
        if r["t_peer"] is None:
            # No peer does this work: bikedyn's criterion time against a time goal.
            c = criterion_median(args.root, r["goal_of"])
            goal = r["goal_time"]
            limit = f"≤ {goal * 1e3:.0f} ms" if goal < 1.0 else f"≤ {goal:.0f} s"
            verdict = ("not run" if c is None else "met" if c[0] <= goal
                       else "short of the goal")
            return (
                f"| {r['work']} | {r['peer']} | — | — | — | {limit} ({verdict}) | {crit} | "
                f"{r['agreement']} | {r.get('context', '')} |"
            )
        ratio = r["t_peer"] / r["t_ours"]
        goal = r["goal"] or 0.0
        verdict = "" if ratio >= goal else " (short of the goal)"
        return (
            f"| {r['work']} | {r['peer']} | {shown(r['t_peer'])} | "
            f"{shown(r['t_ours'])} | {ratio:.0f}×{verdict} | "
            f"{f'≥ {goal:.0f}×' if r['goal'] else '—'} | {crit} | "
            f"{r['agreement']} | {r.get('context', '')} |"
        )

    if args.only:
        if args.only == "measured":
            rows = measured_bicycle(args.root)
        elif args.only in ("basin", "accelerations"):
            print("forming the peer's equations of motion and generating its code ...",
                  file=sys.stderr)
            study = basins if args.only == "basin" else accelerations
            rows = study(bike, PeerModel(bike))
        else:
            rows = lane_change(bike)
        path = os.path.join(args.root, "docs", "performance.md")
        text = merge_rows(path, rows, table_line)
        print("\n".join(table_line(r) for r in rows))
        if not args.no_write:
            with open(path + ".tmp", "w") as f:
                f.write(text)
            os.replace(path + ".tmp", path)
        if not all(r["ok"] for r in rows):
            print("DISAGREEMENT: " + rows[0]["work"], file=sys.stderr)
            sys.exit(1)
        return
    rows = [eigen_sweep()]
    print("forming the peer's equations of motion and generating its code ...", file=sys.stderr)
    peer = PeerModel(bike)
    rows += accelerations(bike, peer)
    rows += simulations(bike, peer)
    rows += basins(bike, peer)
    rows += lane_change(bike)
    rows += measured_bicycle(args.root)
    lines = [
        "# Performance against peer tools",
        "",
        "Generated by `benches/peers/run` (do not edit by hand): both tools run in one",
        "process on this machine in the same run.",
        "",
        f"- date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC",
        f"- machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"{platform.system()} {platform.release()}",
        f"- Python {platform.python_version()}, numpy {np.__version__}, "
        f"bikedyn {bikedyn.__version__}",
        "",
        "The peer column is the fastest form of the peer that we know how to write (what a",
        "skilled user of it would do); slower forms are listed as context, and the ratio is",
        "against the fastest. Times are the best of the repetitions, with their median; the",
        "criterion column is the same work in Rust without Python (`cargo bench -p",
        "bike-benches`, median and 95 % interval, from the run made by `benches/peers/run`).",
        "",
        "| work | peer (fastest form) | peer time | bikedyn time | ratio | goal | criterion (Rust) | agreement | slower forms and other figures |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    failed = []
    for r in rows:
        lines.append(table_line(r))
        if not r["ok"]:
            failed.append(r["work"])
    lines += [
        "",
        "Notes:",
        "",
        "- The peer's nonlinear model is `benches/peers/whipple_sympy.py`: the Whipple bicycle",
        "  in Moore's coordinates by SymPy's `KanesMethod` (independent speeds: lean, rear",
        "  wheel and steer rates), written for this harness independently of bikedyn. Its",
        "  full 16-state system `M x' = F` is what PyDy simulates. Our states are converted",
        "  with `bikedyn.to_moore` before the comparison.",
        f"- The peer's {peer.t_kane + peer.t_lambdify + peer.t_cython:.0f} s of one-off "
        f"generation: KanesMethod {peer.t_kane:.1f} s, lambdify (CSE) {peer.t_lambdify:.1f} s, "
        f"PyDy Cython {peer.t_cython:.1f} s; bikedyn needs none.",
        "- bikedyn's times are calls from Python, so they include converting the arrays.",
        "- Simulation times: the best of several runs of the whole call, each including",
        "  sampling at 100 Hz (SciPy: `t_eval`, or `dense_output=True` and one call of the",
        "  interpolant at the samples; bikedyn: its dense output, with the interpolant's",
        "  error held within the tolerances). Both use the same nominal tolerances; the",
        "  agreement column gives each one's energy drift at the samples, the accuracy",
        "  actually reached.",
        "- The peer simulates the full 16-state system (coordinates and all eight speeds",
        "  with the constraints differentiated); no reduced form of it is generated here.",
        "- The measured bicycle's rows (`benches/peers/run --only measured`): the criterion",
        "  benches `cargo bench -p bike-benches --bench uncertainty` (benches/benches/uncertainty.rs:",
        "  BicycleParameters' `BrowserMeasured.txt`, 1,001 speeds 0 to 10 m/s by 0.01, Monte Carlo",
        "  seed 0); BicycleParameters computes from a temporary copy of",
        "  tests/data/bicycleparameters/measured/raw. Their goals are times of bike-core itself.",
        "- Latency of the explorer's server, of the explorer in a browser and of Ctrl-C in Python:",
        "  [latency.md](latency.md), measured by `benches/latency/run`.",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if not args.no_write:
        path = os.path.join(args.root, "docs", "performance.md")
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    if failed:
        print("DISAGREEMENT: " + "; ".join(failed), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
