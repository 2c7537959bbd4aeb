"""Step-by-step numbers of BicycleParameters' seating of a Yeadon rider on a measured bicycle.

BicycleParameters 1.5.2 (`Bicycle(bicycle, pathToData, forceRawCalc=True).add_rider(rider,
reCalc=True)`, i.e. `rider.configure_rider` -> `rider.rider_on_bike` -> `inertia.
combine_bike_rider`) seats a yeadon 2.0.1 `Human` on the bicycle. This script runs exactly
that on a temporary data directory built from the files stored here (bicycles from
`../measured/raw/bicycles/`, riders from `../../yeadon/riders/`) and prints every intermediate number
that SEATING_SPEC.md (at the repository root) names, recomputed independently and checked
against the package:

 1. the inputs: the bicycle's measured values (nominal) and benchmark geometry, the rider's
    yeadon measurements that enter the equations, the somersault angle of the CFG file;
 2. the points in the benchmark frame (x forward, y right, z down, origin at the rear contact
    point): rear and front hubs, bottom bracket, seat point (= yeadon origin), grips;
 3. the same targets in yeadon's frame (x left, y backward, z up, origin at the seat point);
 4. fsolve's start, its solution, the residuals of BicycleParameters' own 10 equations and of
    an independent compact re-implementation (rotation matrices, SEATING_SPEC.md section 4),
    fsolve's report (ier, nfev, message) and the closed-form grips;
 5. the configuration handed to yeadon (set_CFG_dict) and where yeadon's configured model
    then puts the hands (base of the thumb), the feet (heel level), shoulders, elbows, hips
    and knees, compared with the targets;
 6. the whole-body mass, mass centre and inertia in yeadon's frame and in the bicycle's
    frame (inertia_transformed with BicycleParameters' rotation matrix), and the same inertia
    with every segment's own inertia rotated R I R^T instead of yeadon 2.0.1's R^T I R;
 7. the rear frame before and after, and the combination recomputed by hand.

Usage (peer venv; default pair Jason Browser):

    benches/peers/.venv/bin/python tests/data/bicycleparameters/riders/intermediates.py [Rider Bicycle]

The output for Jason Browser is stored as intermediates_Jason_Browser.txt. make_reference.py
imports the helpers below to store the same intermediates for every pair in reference.json.
"""

import contextlib
import copy
import io
import math
import os
import pathlib
import shutil
import sys
import tempfile
import warnings

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
from uncertainties import UFloat  # noqa: E402

import bicycleparameters  # noqa: E402
import yeadon  # noqa: E402
from bicycleparameters import main, rider  # noqa: E402
from yeadon import inertia as yinertia  # noqa: E402

# yeadon 2.0.1's Human.scale_human_by_mass (run by the constructor when the measurement file
# has `totalmass`) multiplies the CLASS attribute Human.segmental_densities in place, so every
# Human built in a process changes the densities the next one starts from (same final mass,
# last bits different; and its round(mass, 2) check can then fail, e.g. for Charlie's 78.745
# kg). fresh_densities() puts back the densities a new process starts with, so that every
# number here is what a user gets seating that one pair in a fresh Python.
PRISTINE_DENSITIES = copy.deepcopy(yeadon.Human.segmental_densities)


def fresh_densities():
    yeadon.Human.segmental_densities = copy.deepcopy(PRISTINE_DENSITIES)

HERE = pathlib.Path(__file__).resolve().parent
BICYCLES = HERE.parent / "measured" / "raw" / "bicycles"
# The riders' files are those of tests/data/yeadon/riders/ (BicycleParameters'
# data/riders/<Rider>/RawData/, flattened).
RIDERS = HERE.parent.parent / "yeadon" / "riders"

# BicycleParameters' rotation matrix between yeadon's frame and the benchmark frame
# (rider.py): v_bike = ROT @ v_yeadon (and, ROT being its own inverse, v_yeadon = ROT @ v_bike).
ROT = np.array([[0.0, -1.0, 0.0],
                [-1.0, 0.0, 0.0],
                [0.0, 0.0, -1.0]])

UNKNOWNS = ["PJ1extension", "J1J2flexion", "CA1extension", "CA1adduction", "CA1rotation",
            "A1A2extension", "alpha_y", "alpha_z", "beta_y", "beta_z"]
MEASURED_KEYS = ["hbb", "lcs", "lsp", "lst", "lamst", "whb", "LhbR", "LhbF"]
BENCHMARK_KEYS = ["w", "rR", "rF"]
HUMAN_KEYS = ["Lj3L", "Lj5L", "Lj6L", "Ls4L", "Ls4w", "La2L", "La4L", "La5L"]


def nom(x):
    return float(x.nominal_value) if isinstance(x, UFloat) else float(x)


def vec(a):
    return [float(x) for x in np.asarray(a, dtype=float).reshape(-1)]


def mat(a):
    return [[float(x) for x in row] for row in np.asarray(a, dtype=float)]


# ---------------------------------------------------------------------------------------
# running BicycleParameters


def build_data_dir(tmp, rider_name, bicycle_name):
    """A BicycleParameters data directory (bicycles/<B>, riders/<R>) from the stored files."""
    data = os.path.join(tmp, "data")
    shutil.copytree(BICYCLES / bicycle_name, os.path.join(data, "bicycles", bicycle_name))
    raw = os.path.join(data, "riders", rider_name, "RawData")
    os.makedirs(raw)
    for f in RIDERS.glob(f"{rider_name}*Yeadon*.txt"):
        shutil.copy(f, raw)
    return data


@contextlib.contextmanager
def capture_fsolve(store):
    """Make rider.rider_on_bike's fsolve also report (full_output=True runs the same MINPACK
    hybrd iteration and returns the same x; the package only sees x)."""
    real = rider.fsolve

    def fsolve(func, x0, *args, **kwargs):
        x, info, ier, mesg = real(func, x0, *args, full_output=True, **kwargs)
        store.update(func=func, x0=[float(v) for v in x0], x=np.array(x, dtype=float),
                     nfev=int(info["nfev"]), fvec=np.array(info["fvec"], dtype=float),
                     ier=int(ier), mesg=str(mesg), kwargs=dict(kwargs))
        return x

    rider.fsolve = fsolve
    try:
        yield store
    finally:
        rider.fsolve = real


def run_bp(data, rider_name, bicycle_name, capture=True):
    """Bicycle(...forceRawCalc=True) then add_rider(..., reCalc=True), as a user would.
    Returns the bicycle, a copy of its benchmark parameters before the rider, what fsolve
    reported, the package's printed output and its warnings (apart from numpy's
    matrix-subclass deprecation warnings that uncertainties' matrix code emits)."""
    out = io.StringIO()
    store = {}
    with contextlib.redirect_stdout(out), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bike = main.Bicycle(bicycle_name, pathToData=data, forceRawCalc=True)
        before = dict(bike.parameters["Benchmark"])
        out_bicycle = out.getvalue()
        fresh_densities()
        if capture:
            with capture_fsolve(store):
                bike.add_rider(rider_name, reCalc=True)
        else:
            bike.add_rider(rider_name, reCalc=True)
    msgs = []
    for w in caught:
        m = f"{w.category.__name__}: {w.message}"
        if "matrix subclass" in m or "std_dev==0" in m:
            continue
        if m not in msgs:
            msgs.append(m)
    return {"bike": bike, "before": before, "fsolve": store,
            "stdout_bicycle": out_bicycle, "stdout_add_rider": out.getvalue()[len(out_bicycle):],
            "warnings": msgs}


# ---------------------------------------------------------------------------------------
# the geometry BicycleParameters uses (nominal values)


def seat_inputs(measured, benchmark, human):
    mp = {k: nom(measured[k]) for k in MEASURED_KEYS}
    bp = {k: nom(benchmark[k]) for k in BENCHMARK_KEYS}
    hm = {k: float(human.meas[k]) for k in HUMAN_KEYS}
    return mp, bp, hm


def bike_points(mp, bp):
    """Points in the benchmark frame (x forward, y right, z down; origin: rear contact)."""
    x_bb = math.sqrt(mp["lcs"] ** 2 - (-mp["hbb"] + bp["rR"]) ** 2)
    ls = -mp["lsp"] - mp["lst"]
    seat = np.array([x_bb + ls * math.cos(mp["lamst"]), 0.0,
                     -mp["hbb"] + ls * math.sin(mp["lamst"])])
    return {
        "rear_hub": np.array([0.0, 0.0, -bp["rR"]]),
        "front_hub": np.array([bp["w"], 0.0, -bp["rF"]]),
        "bottom_bracket": np.array([x_bb, 0.0, -mp["hbb"]]),
        "seat_yeadon_origin": seat,
        "x_bb": x_bb,
        "seat_to_bb_length": mp["lsp"] + mp["lst"],
    }


def grips_closed_form(mp, bp):
    """The grips from the four alpha/beta equations alone (they do not involve the rider):
    the point at lateral offset whb/2 whose distances from the rear and front hub centres
    are LhbR and LhbF; in the x-z plane, the intersection of two circles of radii
    rho = sqrt(L^2 - whb^2/4) about the hubs, the one above the line of the hubs."""
    rhoR = math.sqrt(mp["LhbR"] ** 2 - 0.25 * mp["whb"] ** 2)
    rhoF = math.sqrt(mp["LhbF"] ** 2 - 0.25 * mp["whb"] ** 2)
    p0 = np.array([0.0, -bp["rR"]])   # rear hub (x, z)
    p1 = np.array([bp["w"], -bp["rF"]])  # front hub (x, z)
    d = float(np.hypot(*(p1 - p0)))
    a = (rhoR ** 2 - rhoF ** 2 + d ** 2) / (2 * d)
    h = math.sqrt(rhoR ** 2 - a ** 2)
    e = (p1 - p0) / d
    n_up = np.array([e[1], -e[0]])  # normal with negative z component (upward) for e_x > 0
    if n_up[1] > 0:
        n_up = -n_up
    g = p0 + a * e + h * n_up
    return {"rho_R": rhoR, "rho_F": rhoF, "hub_distance": d, "along": a, "height": h,
            "grip_x": float(g[0]), "grip_z": float(g[1])}


def to_yeadon(p_bike, origin):
    return ROT @ (np.asarray(p_bike, dtype=float) - origin)


def to_bike(p_yeadon, origin):
    return origin + ROT @ np.asarray(p_yeadon, dtype=float).reshape(3)


# ---------------------------------------------------------------------------------------
# an independent compact form of rider_on_bike's equations (SEATING_SPEC.md section 4)


def rx(a):
    return yinertia.euler_123([a, 0.0, 0.0])


def arm_chain(angles, hm, somersault, side=+1):
    """Left (side=+1) or right (side=-1) shoulder, elbow and hand (base of the thumb) in
    yeadon's frame for CA1extension, CA1adduction, CA1rotation, A1A2extension (the right arm
    gets BicycleParameters' mirror: CB1abduction = -CA1adduction, CB1rotation =
    -CA1rotation)."""
    ext, add, rot, elb = angles
    RP = rx(somersault)
    RA1 = RP @ yinertia.euler_123([ext, side * add, side * rot])
    RA2 = RA1 @ rx(elb)
    shoulder = RP @ np.array([side * hm["Ls4w"] / 2.0, 0.0, hm["Ls4L"]])
    elbow = shoulder + RA1 @ np.array([0.0, 0.0, -hm["La2L"]])
    hand = elbow + RA2 @ np.array([0.0, 0.0, -(hm["La4L"] + hm["La5L"] - hm["La2L"])])
    return shoulder, elbow, hand, RA1, RA2


def leg_chain(angles, hm, somersault):
    """Knee and foot point (heel level: ankle + Lj6L along the shank) in the sagittal plane
    of yeadon's frame (x, the hip's lateral offset, is left out as BicycleParameters does)."""
    j1, j2 = angles
    knee = rx(somersault + j1) @ np.array([0.0, 0.0, -hm["Lj3L"]])
    foot = knee + rx(somersault + j1 + j2) @ np.array(
        [0.0, 0.0, -(hm["Lj5L"] + hm["Lj6L"] - hm["Lj3L"])])
    return knee, foot


def compact_residuals(x, mp, bp, hm, somersault):
    """BicycleParameters' 10 residuals, same order and signs, from the chains above."""
    pts = bike_points(mp, bp)
    o = pts["seat_yeadon_origin"]
    bb = to_yeadon(pts["bottom_bracket"], o)
    _, foot = leg_chain(x[0:2], hm, somersault)
    _, _, hand, RA1, _ = arm_chain(x[2:6], hm, somersault, +1)
    ay, az, by, bz = x[6:10]
    # grip in yeadon's frame from beta (grip minus rear hub, yeadon axes)
    rear_hub = to_yeadon(pts["rear_hub"], o)
    grip = np.array([mp["whb"] / 2.0, rear_hub[1] + by, rear_hub[2] + bz])
    return np.array([
        -(foot[1] - bb[1]),
        -(foot[2] - bb[2]),
        math.sqrt(ay ** 2 + az ** 2 + 0.25 * mp["whb"] ** 2) - mp["LhbF"],
        math.sqrt(by ** 2 + bz ** 2 + 0.25 * mp["whb"] ** 2) - mp["LhbR"],
        ay - by - bp["w"],
        az - bz + bp["rF"] - bp["rR"],
        hand[0] - grip[0],
        hand[1] - grip[1],
        hand[2] - grip[2],
        RA1[2, 0],
    ])


def polish(func, x, iterations=40):
    """Damped Gauss-Newton steps (central-difference Jacobian) from x: for a converged pair
    the exact root next to fsolve's answer (to see how far fsolve's stopping point, xtol =
    1.49012e-08, is from it); for a pair without a root (the grips out of reach) the nearby
    least-squares point."""
    x = np.array(x, dtype=float)

    def norm(v):
        return float(np.sqrt(np.sum(np.asarray(func(v), dtype=float) ** 2)))

    for _ in range(iterations):
        f = np.asarray(func(x), dtype=float)
        J = np.empty((len(x), len(x)))
        for j in range(len(x)):
            h = 1e-7 * max(1.0, abs(x[j]))
            xp, xm = x.copy(), x.copy()
            xp[j] += h
            xm[j] -= h
            J[:, j] = (np.asarray(func(xp)) - np.asarray(func(xm))) / (2 * h)
        step = np.linalg.lstsq(J, -f, rcond=None)[0]
        n0, t = norm(x), 1.0
        while t > 1e-6 and norm(x + t * step) > n0:
            t *= 0.5
        if t <= 1e-6:
            break
        x = x + t * step
        if np.max(np.abs(t * step)) < 1e-15:
            break
    return x, np.asarray(func(x), dtype=float)


def closed_form_leg(target_yz, hm, somersault):
    """PJ1extension, J1J2flexion putting the heel-level point at target (y, z), hip at the
    origin: two-link inverse kinematics, knee flexion in [0, pi] (yeadon's bound)."""
    a = hm["Lj3L"]
    b = hm["Lj5L"] + hm["Lj6L"] - hm["Lj3L"]
    ty, tz = target_yz
    d = math.hypot(ty, tz)
    cj2 = (d * d - a * a - b * b) / (2 * a * b)
    j2 = math.acos(cj2) if abs(cj2) <= 1 else float("nan")
    # direction angle t of a limb vector L (sin t, -cos t): complex (-z) + i y = L e^{it}
    a1 = math.atan2(ty, -tz) - math.atan2(b * math.sin(j2), a + b * math.cos(j2))
    return {"distance_hip_to_target": d, "reach_max": a + b, "reach_min": abs(a - b),
            "thigh": a, "shank_to_heel": b, "PJ1extension": a1 - somersault,
            "J1J2flexion": j2}


def euler_123_angles(R):
    """Angles of yeadon's inertia.euler_123 matrix R (phi, theta, psi)."""
    return (math.atan2(-R[1, 2], R[2, 2]), math.asin(max(-1.0, min(1.0, R[0, 2]))),
            math.atan2(-R[0, 1], R[0, 0]))


def closed_form_arm(target, hm, somersault):
    """CA1extension, CA1adduction, CA1rotation, A1A2extension putting the left base of the
    thumb at target with the elbow axis (upper arm's x axis) horizontal: the forearm is the
    upper arm turned by the elbow angle e <= 0 about the elbow axis n, so the arm lies in the
    vertical plane through shoulder and target, n = +-(z x (H - S))/|..|; one solution per
    sign of n (both listed; BicycleParameters' start picks one)."""
    a = hm["La2L"]
    b = hm["La4L"] + hm["La5L"] - hm["La2L"]
    RP = rx(somersault)
    S = RP @ np.array([hm["Ls4w"] / 2.0, 0.0, hm["Ls4L"]])
    v = np.asarray(target, dtype=float) - S
    d = float(np.linalg.norm(v))
    ce = (d * d - a * a - b * b) / (2 * a * b)
    out = {"shoulder": vec(S), "distance_shoulder_to_target": d, "reach_max": a + b,
           "reach_min": abs(a - b), "upper_arm": a, "forearm_to_thumb": b,
           "reachable": bool(abs(ce) <= 1.0), "branches": []}
    if abs(ce) > 1.0:
        return out
    e = -math.acos(ce)
    h = v / d
    nz = np.cross(np.array([0.0, 0.0, 1.0]), v)
    for sign in (+1.0, -1.0):
        n = sign * nz / np.linalg.norm(nz)
        m = np.cross(n, h)  # h rotated by +90 deg about n
        delta = -math.atan2(b * math.sin(e), a + b * math.cos(e))
        u = math.cos(delta) * h + math.sin(delta) * m
        RA1 = np.column_stack([n, np.cross(n, u), -u])
        ext, add, rot = euler_123_angles(RP.T @ RA1)
        out["branches"].append({"elbow_axis_sign_x": sign * float(np.sign(nz[0])),
                                "elbow_axis": vec(n), "elbow": vec(S + a * u),
                                "CA1extension": ext, "CA1adduction": add,
                                "CA1rotation": rot, "A1A2extension": e})
    return out


# ---------------------------------------------------------------------------------------
# where yeadon's configured model puts things


def human_points(human):
    """Joint centres and the contact points in yeadon's frame, read off yeadon's segments.
    Limb segments are built toward their local -z, so a solid's `pos` is its distal end."""
    return {
        "hip_left": human.J1.pos, "hip_right": human.K1.pos,
        "knee_left": human.J2.pos, "knee_right": human.K2.pos,
        "foot_left_heel_level": human.J2.solids[2].pos,   # j5 (ankle -> heel) distal end
        "foot_right_heel_level": human.K2.solids[2].pos,
        "shoulder_left": human.A1.pos, "shoulder_right": human.B1.pos,
        "elbow_left": human.A2.pos, "elbow_right": human.B2.pos,
        "hand_left_base_of_thumb": human.A2.solids[2].pos,  # a4 (wrist -> thumb) distal end
        "hand_right_base_of_thumb": human.B2.solids[2].pos,
        "fingertips_left": human.A2.end_pos, "toes_left": human.J2.end_pos,
    }


def human_record(human):
    return {"mass": float(human.mass), "center_of_mass": vec(human.center_of_mass),
            "inertia_about_com": mat(human.inertia)}


def segment_records(human):
    out = {}
    for s in human.segments:
        out[s.label] = {"mass": float(s.mass), "pos": vec(s.pos), "end_pos": vec(s.end_pos),
                        "rot_mat": mat(s.rot_mat), "center_of_mass": vec(s.center_of_mass),
                        "inertia_about_segment_com": mat(s.inertia)}
    return out


def whole_body_inertia(human, correct):
    """Human.calc_properties' sum over the 11 segments, with each segment's own inertia put
    into yeadon's frame either as yeadon 2.0.1 does it, rotate_inertia(R, I_rel) = R^T I_rel R
    (correct=False; reproduces human.inertia), or as the rotation R = segment.rot_mat (local
    -> global, the one yeadon uses for positions and mass centres) requires, R I_rel R^T
    (correct=True)."""
    c = human.center_of_mass
    total = np.zeros((3, 3))
    for s in human.segments:
        R = s.rot_mat
        own = R @ s.rel_inertia @ R.T if correct else R.T @ s.rel_inertia @ R
        d = c - s.center_of_mass
        total += yinertia.parallel_axis(own, s.mass, [d[0, 0], d[1, 0], d[2, 0]])
    return total


def rotation_check(human):
    """yeadon's segment inertias against the correctly rotated ones, whole body, in yeadon's
    frame and as BicycleParameters' rider values."""
    I_y = whole_body_inertia(human, correct=False)
    I_c = whole_body_inertia(human, correct=True)
    Ib_y, Ib_c = ROT.T @ I_y @ ROT, ROT.T @ I_c @ ROT
    keys = {"IBxx": (0, 0), "IByy": (1, 1), "IBzz": (2, 2), "IBxz": (2, 0)}
    return {
        "yeadon_sum_minus_human_inertia": float(np.max(np.abs(I_y - human.inertia))),
        "inertia_yeadon_frame_correct_rotation": mat(I_c),
        "rider_correct_rotation": {k: float(Ib_c[i, j]) for k, (i, j) in keys.items()},
        "rider_yeadon_minus_correct": {k: float(Ib_y[i, j] - Ib_c[i, j])
                                       for k, (i, j) in keys.items()},
        "max_segment_difference": {s.label: float(np.max(np.abs(
            s.inertia - s.rot_mat @ s.rel_inertia @ s.rot_mat.T))) for s in human.segments},
    }


def intermediates(run, rider_name):
    """Everything SEATING_SPEC.md's worked example lists, as plain floats."""
    bike = run["bike"]
    human = bike.human
    fs = run["fsolve"]
    mp, bp, hm = seat_inputs(bike.parameters["Measured"], run["before"], human)
    somersault = float(human.CFG["somersault"])
    pts = bike_points(mp, bp)
    o = pts["seat_yeadon_origin"]
    x = fs["x"]
    grip_left_bike = np.array([-x[8], -mp["whb"] / 2.0, -bp["rR"] - x[9]])
    grip_right_bike = grip_left_bike * np.array([1.0, -1.0, 1.0])
    cf = grips_closed_form(mp, bp)
    res_bp_guess = np.asarray(fs["func"](np.array(fs["x0"])), dtype=float)
    res_bp = np.asarray(fs["func"](x), dtype=float)
    res_compact_guess = compact_residuals(np.array(fs["x0"]), mp, bp, hm, somersault)
    res_compact = compact_residuals(x, mp, bp, hm, somersault)
    xp, fp = polish(fs["func"], x)
    grip_cf = np.array([cf["grip_x"], -mp["whb"] / 2.0, cf["grip_z"]])
    targ = {"bb": to_yeadon(pts["bottom_bracket"], o), "grip": to_yeadon(grip_cf, o)}
    cleg = closed_form_leg(targ["bb"][1:], hm, somersault)
    carm = closed_form_arm(targ["grip"], hm, somersault)
    cf_x = [cleg["PJ1extension"], cleg["J1J2flexion"]]
    best = None
    for br in carm["branches"]:
        dx = max(abs(br[k] - x[i]) for i, k in ((2, "CA1extension"), (3, "CA1adduction"),
                                                (4, "CA1rotation"), (5, "A1A2extension")))
        br["max_abs_minus_fsolve"] = float(dx)
        if best is None or dx < best[0]:
            best = (dx, br)
    closed_x = None
    if best is not None:
        by = -cf["grip_x"]
        bz = -bp["rR"] - cf["grip_z"]
        closed_x = [cf_x[0], cf_x[1], best[1]["CA1extension"], best[1]["CA1adduction"],
                    best[1]["CA1rotation"], best[1]["A1A2extension"],
                    by + bp["w"], bz + bp["rR"] - bp["rF"], by, bz]
    hp = human_points(human)
    hp_bike = {k: to_bike(v, o) for k, v in hp.items()}
    sh, el, hand_l, _, _ = arm_chain(x[2:6], hm, somersault, +1)
    _, _, hand_r, _, _ = arm_chain(x[2:6], hm, somersault, -1)
    _, foot = leg_chain(x[0:2], hm, somersault)
    rp = bike.riderPar["Benchmark"]
    I_bike = human.inertia_transformed(rotmat=ROT)
    return {
        "inputs": {"measured": mp, "benchmark": bp, "human_meas": hm,
                   "somersault": somersault},
        "bike_frame_points": {
            "rear_hub": vec(pts["rear_hub"]), "front_hub": vec(pts["front_hub"]),
            "bottom_bracket": vec(pts["bottom_bracket"]),
            "seat_yeadon_origin": vec(o),
            "grip_left": vec(grip_left_bike), "grip_right": vec(grip_right_bike),
            "distance_grip_rear_hub": float(np.linalg.norm(grip_left_bike - pts["rear_hub"])),
            "distance_grip_front_hub": float(np.linalg.norm(grip_left_bike - pts["front_hub"])),
        },
        "yeadon_frame_targets": {
            "bottom_bracket": vec(to_yeadon(pts["bottom_bracket"], o)),
            "grip_left": vec(to_yeadon(grip_left_bike, o)),
            "grip_right": vec(to_yeadon(grip_right_bike, o)),
            "rear_hub": vec(to_yeadon(pts["rear_hub"], o)),
            "front_hub": vec(to_yeadon(pts["front_hub"], o)),
        },
        "grips_closed_form": cf,
        "leg_closed_form": dict(cleg, max_abs_minus_fsolve=float(max(
            abs(cf_x[0] - x[0]), abs(cf_x[1] - x[1])))),
        "arm_closed_form": carm,
        "closed_form_solution": closed_x,
        "residuals_bp_at_closed_form": (vec(fs["func"](np.array(closed_x)))
                                        if closed_x else None),
        "solution_minus_closed_form": vec(x - np.array(closed_x)) if closed_x else None,
        "grips_closed_form_minus_fsolve": [cf["grip_x"] - float(grip_left_bike[0]),
                                           cf["grip_z"] - float(grip_left_bike[2])],
        "solver": {
            "unknowns": UNKNOWNS,
            "x0": fs["x0"],
            "solution": vec(x),
            "solution_deg_angles": [math.degrees(v) for v in x[:6]],
            "residuals_bp_at_x0": vec(res_bp_guess),
            "residuals_bp_at_solution": vec(res_bp),
            "residuals_compact_at_x0": vec(res_compact_guess),
            "residuals_compact_at_solution": vec(res_compact),
            "max_abs_compact_minus_bp": float(max(np.max(np.abs(res_compact - res_bp)),
                                                  np.max(np.abs(res_compact_guess -
                                                                res_bp_guess)))),
            "fsolve_ier": fs["ier"], "fsolve_nfev": fs["nfev"], "fsolve_mesg": fs["mesg"],
            "fsolve_fvec": vec(fs["fvec"]),
            "newton_polished_root": vec(xp),
            "newton_polished_residuals": vec(fp),
            "solution_minus_polished": vec(x - xp),
        },
        "cfg_set": {k: float(v) for k, v in human.CFG.items()},
        "chains_compact_yeadon": {"shoulder_left": vec(sh), "elbow_left": vec(el),
                                  "hand_left": vec(hand_l), "hand_right": vec(hand_r),
                                  "foot_sagittal": vec(foot)},
        "yeadon_model_points": {k: vec(v) for k, v in hp.items()},
        "yeadon_model_points_bike_frame": {k: vec(v) for k, v in hp_bike.items()},
        "contact_errors_bike_frame": {
            "hand_left_minus_grip_left": vec(hp_bike["hand_left_base_of_thumb"] - grip_left_bike),
            "hand_right_minus_grip_right": vec(hp_bike["hand_right_base_of_thumb"] -
                                               grip_right_bike),
            "hand_left_minus_grip_left_closed_form": vec(
                hp_bike["hand_left_base_of_thumb"] - grip_cf),
            "foot_left_minus_bottom_bracket": vec(hp_bike["foot_left_heel_level"] -
                                                  pts["bottom_bracket"]),
            "foot_right_minus_bottom_bracket": vec(hp_bike["foot_right_heel_level"] -
                                                   pts["bottom_bracket"]),
        },
        "elbow_axis_left_yeadon": vec(human.A1.rot_mat[:, 0]),
        "human_yeadon_frame": human_record(human),
        "human_bike_frame": {
            "mass": float(human.mass),
            "center_of_mass": vec(to_bike(human.center_of_mass, o)),
            "inertia_about_com": mat(I_bike),
            "ROT_I_ROT_minus_inertia_transformed": float(np.max(np.abs(
                ROT @ human.inertia @ ROT - I_bike))),
        },
        "riderPar": {k: nom(v) for k, v in rp.items()},
        "segment_rotation_check": rotation_check(human),
    }


def combination_by_hand(before, rp):
    """inertia.combine_bike_rider recomputed with plain floats (nominal values)."""
    mR, mB = nom(rp["mB"]), nom(before["mB"])
    rR = np.array([nom(rp["xB"]), nom(rp["yB"]), nom(rp["zB"])])
    rB = np.array([nom(before["xB"]), 0.0, nom(before["zB"])])
    mT = mR + mB
    cT = (mR * rR + mB * rB) / mT

    def tensor(p):
        return np.array([[nom(p["IBxx"]), 0.0, nom(p["IBxz"])],
                         [0.0, nom(p["IByy"]), 0.0],
                         [nom(p["IBxz"]), 0.0, nom(p["IBzz"])]])

    def shift(m, d):
        a, b, c = d
        return m * np.array([[b * b + c * c, -a * b, -a * c],
                             [-a * b, c * c + a * a, -b * c],
                             [-a * c, -b * c, a * a + b * b]])

    dR, dB = rR - cT, rB - cT
    I = tensor(rp) + shift(mR, dR) + tensor(before) + shift(mB, dB)
    return {"mB": mT, "xB": float(cT[0]), "yB_before_zeroing": float(cT[1]), "zB": float(cT[2]),
            "IBxx": float(I[0, 0]), "IBxz": float(I[0, 2]), "IByy": float(I[1, 1]),
            "IBzz": float(I[2, 2]), "IBxy_dropped": float(I[0, 1]),
            "IByz_dropped": float(I[1, 2]), "d_rider": vec(dR), "d_bicycle": vec(dB)}


# ---------------------------------------------------------------------------------------
# printing


def fmt(v):
    if isinstance(v, (list, tuple)):
        if v and isinstance(v[0], (list, tuple)):
            return "\n      " + "\n      ".join("[" + ", ".join(repr(float(c)) for c in r) + "]"
                                              for r in v)
        return "[" + ", ".join(repr(float(c)) for c in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def print_section(title, d, keys=None):
    print(f"\n== {title}")
    for k in (keys or d):
        print(f"  {k} = {fmt(d[k])}")


def main_(rider_name="Jason", bicycle_name="Browser"):
    with tempfile.TemporaryDirectory() as tmp:
        data = build_data_dir(tmp, rider_name, bicycle_name)
        run = run_bp(data, rider_name, bicycle_name)
    inter = intermediates(run, rider_name)
    bike = run["bike"]
    print(f"BicycleParameters {bicycleparameters.__version__}: {rider_name} seated on "
          f"{bicycle_name}")
    print("units: m, kg, rad (degrees where said), kg m^2")
    print("benchmark frame: x forward, y right, z down, origin at the rear contact point")
    print("yeadon frame:    x left, y backward, z up, origin at the seat point "
          "(bottom centre of the pelvis, Ls0)")
    ins = inter["inputs"]
    print_section("1. inputs: measured (nominal)", ins["measured"])
    print_section("1. inputs: benchmark geometry (nominal)", ins["benchmark"])
    print_section("1. inputs: yeadon measurements used (after unit conversion and "
                  "left/right averaging)", ins["human_meas"])
    print(f"  somersault (CFG file) = {ins['somersault']!r}")
    print_section("2. points in the benchmark frame", inter["bike_frame_points"])
    print_section("3. targets in yeadon's frame", inter["yeadon_frame_targets"])
    print_section("4. grips in closed form (x-z plane, benchmark frame)",
                  inter["grips_closed_form"])
    print(f"  closed form minus fsolve (x, z) = {fmt(inter['grips_closed_form_minus_fsolve'])}")
    print_section("4. legs in closed form (two-link inverse kinematics, yeadon frame)",
                  inter["leg_closed_form"])
    ca = inter["arm_closed_form"]
    print_section("4. left arm in closed form (yeadon frame)",
                  {k: v for k, v in ca.items() if k != "branches"})
    for i, br in enumerate(ca["branches"]):
        print_section(f"4. left arm in closed form, branch {i + 1}", br)
    if inter["closed_form_solution"]:
        print_section("4. closed-form solution (the branch nearest fsolve's)", {
            k: inter[k] for k in ["closed_form_solution", "residuals_bp_at_closed_form",
                                  "solution_minus_closed_form"]})
    s = inter["solver"]
    print("\n== 4. the nonlinear system (scipy.optimize.fsolve, MINPACK hybrd, default options)")
    for i, name in enumerate(s["unknowns"]):
        deg = f"   ({s['solution_deg_angles'][i]!r} deg)" if i < 6 else ""
        print(f"  {name:14s} x0 = {s['x0'][i]!r:24s} solution = {s['solution'][i]!r}{deg}")
    for k in ["residuals_bp_at_x0", "residuals_compact_at_x0", "residuals_bp_at_solution",
              "residuals_compact_at_solution", "max_abs_compact_minus_bp", "fsolve_ier",
              "fsolve_nfev", "fsolve_mesg", "newton_polished_root",
              "newton_polished_residuals", "solution_minus_polished"]:
        print(f"  {k} = {fmt(s[k])}")
    print_section("5. configuration given to yeadon (set_CFG_dict), radians", inter["cfg_set"])
    print_section("5. compact chains (yeadon frame)", inter["chains_compact_yeadon"])
    print_section("5. yeadon's configured model: points (yeadon frame)",
                  inter["yeadon_model_points"])
    print_section("5. yeadon's configured model: points (benchmark frame)",
                  inter["yeadon_model_points_bike_frame"])
    print_section("5. contact errors (benchmark frame)", inter["contact_errors_bike_frame"])
    print(f"  left elbow axis (A1 x axis) in yeadon frame = "
          f"{fmt(inter['elbow_axis_left_yeadon'])}")
    print_section("6. human, yeadon frame (about its mass centre)",
                  inter["human_yeadon_frame"])
    print_section("6. human, benchmark frame (about its mass centre)",
                  inter["human_bike_frame"])
    print_section("6. riderPar (what BicycleParameters stores for the rider)",
                  inter["riderPar"])
    rc = inter["segment_rotation_check"]
    print("\n== 6. yeadon 2.0.1's segment inertia rotation (R^T I_rel R) against the correct "
          "R I_rel R^T")
    print(f"  sum with yeadon's rotation minus human.inertia = "
          f"{rc['yeadon_sum_minus_human_inertia']!r}")
    print(f"  whole body, yeadon frame, correct rotation = "
          f"{fmt(rc['inertia_yeadon_frame_correct_rotation'])}")
    print_section("6. rider with correctly rotated segments (benchmark frame)",
                  rc["rider_correct_rotation"])
    print_section("6. rider as BicycleParameters has it minus correct", rc["rider_yeadon_minus_correct"])
    before = {k: nom(run["before"][k]) for k in ["mB", "xB", "zB", "IBxx", "IBxz", "IByy",
                                                   "IBzz"]}
    after = {k: nom(bike.parameters["Benchmark"][k]) for k in
             ["mB", "xB", "yB", "zB", "IBxx", "IBxz", "IByy", "IBzz"]}
    print_section("7. rear frame B before the rider", before)
    hand = combination_by_hand(run["before"], bike.riderPar["Benchmark"])
    print_section("7. combination recomputed by hand", hand)
    print_section("7. rear frame B after (BicycleParameters)", after)
    print(f"  max |by hand - package| = "
          f"{max(abs(hand[k] - after[k]) for k in before)!r}")
    changed = sorted(k for k in run["before"]
                     if nom(run["before"][k]) != nom(bike.parameters["Benchmark"][k]))
    added = sorted(k for k in bike.parameters["Benchmark"] if k not in run["before"])
    print(f"  parameters changed: {changed}; added: {added}")
    if run["warnings"]:
        print(f"  warnings: {run['warnings']}")
    extra = [ln for ln in run["stdout_add_rider"].splitlines() if "Joint angle" in ln]
    if extra:
        print("  yeadon printed:\n    " + "\n    ".join(extra))


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) not in (0, 2):
        sys.exit("usage: intermediates.py [Rider Bicycle]")
    main_(*args)
