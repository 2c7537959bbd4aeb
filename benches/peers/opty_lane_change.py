"""The lane change of ``bike optimize lane-change`` solved by opty (direct collocation,
IPOPT through cyipopt) on the harness's SymPy Whipple model (``whipple_sympy``).

The same discrete problem as bikedyn's ``collocation="backward-euler"``: opty's backward
Euler evaluates every equation at the later node, so the peer is posed with the
constraints as algebraic equations at each node (the holonomic one for the pitch, the five
nonholonomic ones for the dependent speeds) and with the dependent accelerations as
algebraic unknowns ``w`` (Kane's equations and the differentiated constraints, both
linear in them); then its nodes satisfy exactly the equations bikedyn's reduced model
(pitch and dependent speeds from the constraints, Kane's equations) satisfies at its
nodes. Objective: the trapezoidal sum ``h Σ ω_k T_k²`` of the steer torque, as bikedyn's.
"""

import time

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

import whipple_sympy


def build(bike, speed=5.0, shift=1.0, length=18.0, nodes=180):
    """The opty problem; returns (problem, initial guess, timings, index helpers)."""
    from opty import Problem

    t0 = time.perf_counter()
    s = whipple_sympy.build()
    t_kane = time.perf_counter() - t0
    q, u = s["q"], s["u"]
    mm, ff = s["mass_matrix_full"], s["forcing_full"]
    T4, T7 = s["torques"]
    dep = s["dependent_speeds"]
    w = me.dynamicsymbols("w1:6")
    t = me.dynamicsymbols._t
    accel = {ui: (w[dep.index(ui)] if ui in dep else ui.diff(t)) for ui in u}
    eom = [qi.diff(t) - ui for i, (qi, ui) in enumerate(zip(q, u)) if i != 4]
    eom.append(s["holonomic"])
    eom += list(s["nonholonomic"])
    for r in range(8, 16):
        row = sum(mm[r, 8 + j] * accel[u[j]] for j in range(8) if mm[r, 8 + j] != 0)
        eom.append(row - ff[r])
    # The steer torque as a trajectory (a plain symbol would be a parameter to opty).
    steer_torque = me.dynamicsymbols("T7")
    eom = sm.Matrix(eom).subs({T4: 0, T7: steer_torque})

    mp = bike.moore_parameters()
    constants = {c: mp[str(c)] for c in s["constants"]}
    lam = bike.parameters["lam"]
    duration = length / speed
    h = duration / (nodes - 1)
    q0, u0 = bike.state(rear_wheel_rate=-speed / bike.parameters["rR"])
    import bikedyn

    qm0, um0, _ = bikedyn.to_moore(q0, u0, np.zeros(8), lam=lam)
    start = [qi.func(0.0) - v for qi, v in zip(q, qm0)] + [
        ui.func(0.0) - v for ui, v in zip(u, um0)
    ]
    tf = duration
    end = [q[1].func(tf) - shift, q[2].func(tf), q[3].func(tf), q[6].func(tf),
           u[3].func(tf), u[6].func(tf)]

    states = list(q) + list(u)
    t1 = time.perf_counter()
    prob = Problem(
        lambda x: 0.0,
        lambda x: np.zeros_like(x),
        eom,
        states,
        nodes,
        h,
        known_parameter_map=constants,
        instance_constraints=start + end,
        integration_method="backward euler",
    )
    t_generate = time.perf_counter() - t1
    inputs = list(prob.collocator.unknown_input_trajectories)
    ns = len(states)
    weights = np.full(nodes, h)
    weights[[0, -1]] *= 0.5
    steer = ns * nodes + inputs.index(steer_torque) * nodes
    # The dependent accelerations at node 0 enter no equation (backward Euler uses node k+1):
    # a term w_i(0)² fixes them at zero without changing the optimum.
    first_w = [ns * nodes + inputs.index(wi) * nodes for wi in w]

    def objective(x):
        return float(weights @ x[steer:steer + nodes] ** 2 + sum(x[i] ** 2 for i in first_w))

    def gradient(x):
        g = np.zeros_like(x)
        g[steer:steer + nodes] = 2.0 * weights * x[steer:steer + nodes]
        for i in first_w:
            g[i] = 2.0 * x[i]
        return g

    prob.obj = objective
    prob.obj_grad = gradient
    # The starting point of bikedyn's lane change: linear in x and y, upright at the speed.
    guess = np.zeros(prob.num_free)
    ramp = np.linspace(0.0, 1.0, nodes)
    for k, v in enumerate(list(qm0) + list(um0)):
        guess[k * nodes:(k + 1) * nodes] = v
    guess[0:nodes] = length * ramp
    guess[nodes:2 * nodes] = shift * ramp
    prob.add_option("tol", 1e-9)
    prob.add_option("constr_viol_tol", 1e-9)
    prob.add_option("print_level", 0)
    return prob, guess, {"kane": t_kane, "generate": t_generate}, (steer, nodes)
