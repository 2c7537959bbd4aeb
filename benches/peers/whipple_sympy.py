"""The peer's Whipple–Carvallo bicycle: SymPy ``KanesMethod`` in Moore's (2012) coordinates.

Written for the comparison harness from the model's description (Moore 2012; the project's
``reference/coordinates.md``), independently of bikedyn's Rust code. Coordinates ``q1..q8``
(rear contact x, y; yaw; roll; rear frame pitch with ``q5 = pitch + lam``; rear wheel angle;
steer; front wheel angle), speeds ``u_i = q_i'``, z axis down. Independent speeds ``u4, u6,
u7``; the five nonholonomic constraints (rolling of both wheels, the front one's vertical
component being the rate of the holonomic constraint) make ``u1, u2, u3, u5, u8`` dependent.

The dependent speeds are listed as ``u1, u2, u8, u3, u5`` so that SymPy's symbolic LU solve
of the constraints (no pivoting on expressions) divides by the rear rolling coefficients,
the front wheel rate's part in the forward contact velocity, the yaw rate's in the lateral
one and the pitch rate's in the vertical one: all far from zero near upright running. In the
natural order ``u1, u2, u3, u5, u8`` it divides by an expression that vanishes identically
(the yaw rate moves no point vertically) and the generated numbers are wrong.

``build()`` returns the full first-order system ``M(x) x' = F(x)`` of the 16 states
``x = [q1..q8, u1..u8]`` (Kane's equations for the independent speeds, the differentiated
constraints for the dependent ones), the way PyDy simulates this model.
"""

import sympy as sm
import sympy.physics.mechanics as me

#: Moore's constants in the order the generated functions take them, then the two torques.
CONSTANTS = (
    "rf rr d1 d2 d3 l1 l2 l3 l4 mc md me mf id11 id22 if11 if22 "
    "ic11 ic22 ic33 ic31 ie11 ie22 ie33 ie31 g"
).split()
TORQUES = ("T4", "T7")


def build():
    """Form the equations of motion; returns a dict of symbols and the full system."""
    q = me.dynamicsymbols("q1:9")
    u = me.dynamicsymbols("u1:9")
    q1, q2, q3, q4, q5, q6, q7, q8 = q
    u1, u2, u3, u4, u5, u6, u7, u8 = u
    c = {name: sm.Symbol(name, real=True) for name in CONSTANTS}
    T4, T7 = sm.symbols("T4 T7", real=True)

    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q3, N.z))  # yaw
    B = A.orientnew("B", "Axis", (q4, A.x))  # roll
    C = B.orientnew("C", "Axis", (q5, B.y))  # rear frame; c3 along the steer axis
    D = C.orientnew("D", "Axis", (q6, C.y))  # rear wheel
    E = C.orientnew("E", "Axis", (q7, C.z))  # front frame (steer)
    F = E.orientnew("F", "Axis", (q8, E.y))  # front wheel
    # With u = q' the angular velocities are written directly in the speeds.
    A.set_ang_vel(N, u3 * N.z)
    B.set_ang_vel(A, u4 * A.x)
    C.set_ang_vel(B, u5 * B.y)
    D.set_ang_vel(C, u6 * C.y)
    E.set_ang_vel(C, u7 * C.z)
    F.set_ang_vel(E, u8 * E.y)

    O = me.Point("O")
    O.set_vel(N, 0)
    dn = O.locatenew("dn", q1 * N.x + q2 * N.y)  # rear contact
    do = dn.locatenew("do", -c["rr"] * B.z)  # rear wheel centre
    co = do.locatenew("co", c["l1"] * C.x + c["l2"] * C.z)  # rear frame mass centre
    ce = do.locatenew("ce", c["d1"] * C.x)  # on the steer axis
    fo = ce.locatenew("fo", c["d2"] * E.z + c["d3"] * E.x)  # front wheel centre
    eo = fo.locatenew("eo", c["l3"] * E.x + c["l4"] * E.z)  # front frame mass centre
    # Front contact: the lowest point of the front wheel, along the ground normal's part
    # in the wheel plane.
    down = N.z - N.z.dot(E.y) * E.y
    fn = fo.locatenew("fn", c["rf"] * down.normalize())

    kd_map = dict(zip((qi.diff() for qi in q), u))
    for p in (dn, do, co, ce, fo, eo):
        p.set_vel(N, p.pos_from(O).dt(N).subs(kd_map))

    # Rolling: the wheels' material points at the contacts have no velocity.
    v_rear = do.vel(N) + D.ang_vel_in(N).cross(c["rr"] * B.z)
    v_front = fo.vel(N) + F.ang_vel_in(N).cross(fn.pos_from(fo))
    nonholonomic = [
        v_rear.dot(N.x),
        v_rear.dot(N.y),
        v_front.dot(N.x),
        v_front.dot(N.y),
        v_front.dot(N.z),
    ]
    holonomic = [fn.pos_from(O).dot(N.z)]

    def planar(frame, i11, i22, i33, i31):
        return me.inertia(frame, i11, i22, i33, 0, 0, i31)

    bodies = [
        me.RigidBody("C", co, C, c["mc"], (planar(C, c["ic11"], c["ic22"], c["ic33"], c["ic31"]), co)),
        me.RigidBody("D", do, D, c["md"], (me.inertia(D, c["id11"], c["id22"], c["id11"]), do)),
        me.RigidBody("E", eo, E, c["me"], (planar(E, c["ie11"], c["ie22"], c["ie33"], c["ie31"]), eo)),
        me.RigidBody("F", fo, F, c["mf"], (me.inertia(F, c["if11"], c["if22"], c["if11"]), fo)),
    ]
    g = c["g"]
    loads = [
        (co, c["mc"] * g * N.z),
        (do, c["md"] * g * N.z),
        (eo, c["me"] * g * N.z),
        (fo, c["mf"] * g * N.z),
        (C, T4 * A.x - T7 * C.z),  # lean torque on the rear frame; steer torque's reaction
        (E, T7 * C.z),
    ]
    kane = me.KanesMethod(
        N,
        q_ind=[q1, q2, q3, q4, q6, q7, q8],
        u_ind=[u4, u6, u7],
        kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)],
        q_dependent=[q5],
        configuration_constraints=holonomic,
        u_dependent=[u1, u2, u8, u3, u5],
        velocity_constraints=nonholonomic,
    )
    kane.kanes_equations(bodies, loads)
    # KanesMethod orders the states as [q_ind, q_dep, u_ind, u_dep]; the harness wants
    # [q1..q8, u1..u8], so the rows and columns are permuted here.
    states = list(kane.q) + list(kane.u)
    order = [states.index(s) for s in q + u]
    mm = kane.mass_matrix_full.extract(order, order)
    ff = kane.forcing_full.extract(order, [0])
    # Energy for the drift check of simulations.
    kinetic = sum(b.kinetic_energy(N) for b in bodies)
    potential = -g * (
        c["mc"] * co.pos_from(O).dot(N.z)
        + c["md"] * do.pos_from(O).dot(N.z)
        + c["me"] * eo.pos_from(O).dot(N.z)
        + c["mf"] * fo.pos_from(O).dot(N.z)
    )
    return {
        "q": q,
        "u": u,
        "constants": [c[k] for k in CONSTANTS],
        "torques": [T4, T7],
        "mass_matrix_full": mm,
        "forcing_full": ff,
        "energy": kinetic + potential,
        "holonomic": holonomic[0],
        "nonholonomic": nonholonomic,
        "dependent_speeds": [u1, u2, u3, u5, u8],
    }
