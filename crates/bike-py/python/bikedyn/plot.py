"""Matplotlib figures of bikedyn results (optional: ``pip install bikedyn[plot]``).

matplotlib is imported when a function is called, not when ``bikedyn`` is, so the package
works without it. Each function draws on the given ``ax`` (or a new figure) and returns the
axes it drew on.

- :func:`eigenvalues`: real and imaginary parts of the eigenvalues against speed (the
  benchmark paper's Figure 3), with the stable speed range shaded, and for a measured
  bicycle the ±σ bands of the real parts.
- :func:`simulation`: lean, steer and forward speed of a :class:`bikedyn.Simulation`
  against time.
- :func:`families`: steady hands-free turns, lean against speed, stable parts thick
  (Basu-Mandal et al. 2007, Figure 6).
- :func:`orbits`: the branch of periodic weave motions, lean amplitude against mean speed,
  stable parts thick, the Hopf point and the notable points of the branch marked.
- :func:`manoeuvre`: an optimal manoeuvre (``Bicycle.optimize_lane_change``,
  ``Bicycle.optimize_path``): the rear contact's path (and the tracked path), lean and
  steer, and the torques at the nodes.
"""

from typing import Any, Optional, Sequence

import numpy as np


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised without matplotlib only
        raise ImportError(
            "bikedyn.plot needs matplotlib: pip install 'bikedyn[plot]'"
        ) from e
    return plt


def _column_modes(labels: Sequence[Sequence[str]]) -> list[str]:
    """The mode of each eigenvalue column: its most frequent label that is not a merged
    pair's (``weave``, ``capsize``, ``caster``), or its most frequent label."""
    out = []
    for k in range(len(labels[0])):
        column = [row[k] for row in labels]
        plain = [m for m in column if "-" not in m] or column
        out.append(max(set(plain), key=plain.count))
    return out


def _range_text(lo: Optional[float], hi: Optional[float], first: float, last: float) -> str:
    """A stable range as ``bike eig`` writes it: ``4.2924 to 6.0243 m/s``, an open end as
    ``at most`` the grid's first or ``at least`` its last speed."""
    a = f"at most {first:g}" if lo is None else f"{lo:.4f}"
    b = f"at least {last:g} m/s (the end of the speed grid)" if hi is None else f"{hi:.4f} m/s"
    return f"{a} to {b}"


def eigenvalues(
    bicycle: Any,
    speeds: Optional[Any] = None,
    ax: Any = None,
    label: Optional[str] = None,
    uncertainty: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
) -> Any:
    """Eigenvalues (1/s) of ``bicycle`` against speed (m/s, default 0 to 10 in 0.01; a
    number or any sequence, in any order, sorted here): the figure of ``bike eig --plot``
    (Meijaard et al. 2007, Figure 3).

    Real parts solid, imaginary parts (positive) dotted, one colour per mode (the two
    columns of the weave pair share one); the stable speed ranges shaded and named in the
    legend (``stable from 4.2924 to 6.0243 m/s``); the weave and capsize speeds marked by
    dashed vertical lines with their values; the band of eigenvalues around zero that
    decides stability (at most ±10 1/s) shown, as in the paper. On a new figure the title
    names the bicycle (``label``, else its name). ``label`` also starts every legend entry,
    so that two bicycles drawn on one ``ax`` tell apart (``label="benchmark"``,
    ``label="road bike"``).

    With ``uncertainty`` (``"first-order"`` or ``"monte-carlo"``, with ``samples`` and
    ``seed``, as :meth:`bikedyn.Bicycle.eigenvalues` takes them; a bicycle read from a file
    that gives standard deviations), each real part is drawn with a band from Re λ − σ to
    Re λ + σ (1/s) in its colour (``fill_between``; one legend entry, ``±1σ of the real
    parts (first-order)``), and the weave and capsize speeds' legend entries give their σ
    (``weave speed 4.1954 ± 0.0453 m/s``). Returns the axes.
    """
    plt = _pyplot()
    if speeds is None:
        v = np.linspace(0.0, 10.0, 1001)
    else:
        v = np.sort(np.atleast_1d(np.asarray(speeds, dtype=float)).ravel())
    sigma = None
    if uncertainty is None and samples is None and seed is None:
        ev = bicycle.eigenvalues(v)
        critical = bicycle.critical_speeds(v)
    else:
        # `samples` or `seed` without `uncertainty="monte-carlo"`: the bindings refuse them.
        options = {"uncertainty": uncertainty, "samples": samples, "seed": seed}
        if isinstance(uncertainty, str) and uncertainty.replace("_", "-") == "monte-carlo":
            # One run gives the eigenvalues' and the critical speeds' σ alike.
            ev = bicycle.eigenvalues(v)
            critical = bicycle.critical_speeds(v)
            run = bicycle.monte_carlo(
                v, samples=10_000 if samples is None else samples,
                seed=0 if seed is None else seed)
            sigma = run["eigenvalue_sigmas"]
            for key in ("weave_speed_sigma", "capsize_speed_sigma"):
                critical[key] = run[key]
        else:
            ev, sigma = bicycle.eigenvalues(v, **options)
            critical = bicycle.critical_speeds(v, **options)
    name = label if label is not None else (bicycle.name or "the bicycle")
    prefix = f"{label}: " if label is not None else ""
    fresh = ax is None or not (ax.lines or ax.patches)
    if ax is None:
        _, ax = plt.subplots()
    colours: dict[str, Any] = {}
    for k, mode in enumerate(_column_modes(bicycle.modes(v))):
        first = mode not in colours
        line = ax.plot(
            v,
            ev[:, k].real,
            color=colours.get(mode),
            label=f"{prefix}{mode} (real part)" if first else "_nolegend_",
        )[0]
        colours.setdefault(mode, line.get_color())
        if sigma is not None:
            ax.fill_between(
                v, ev[:, k].real - sigma[:, k, 0], ev[:, k].real + sigma[:, k, 0],
                color=line.get_color(), alpha=0.25, lw=0,
                label=f"{prefix}±1σ of the real parts ({uncertainty})" if k == 0 else "_nolegend_",
            )
        imag = np.where(ev[:, k].imag > 0, ev[:, k].imag, np.nan)
        oscillates = first and bool(np.isfinite(imag).any())
        ax.plot(v, imag, ":", color=line.get_color(),
                label=f"{prefix}{mode} (imaginary part)" if oscillates else "_nolegend_")
    for lo, hi in critical["stable_speed_ranges"]:
        # An end of None: still stable at the end of the grid.
        ax.axvspan(v[0] if lo is None else lo, v[-1] if hi is None else hi,
                   color="#bee4be", alpha=0.7, zorder=0,
                   label=f"{prefix}stable from {_range_text(lo, hi, v[0], v[-1])}")
    for what in ["weave", "capsize"]:
        speed = critical[f"{what}_speed"]
        if np.isfinite(speed):
            # Black for one bicycle; in an overlay, in the colour of its weave.
            colour = "k" if label is None else colours.get("weave", "k")
            spread = critical.get(f"{what}_speed_sigma", float("nan"))
            text = f"{speed:.4f} ± {spread:.4f}" if np.isfinite(spread) else f"{speed:.4f}"
            ax.axvline(speed, color=colour, ls="--", lw=1,
                       label=f"{prefix}{what} speed {text} m/s")
    # The band around zero that decides stability, as bike eig draws it (and the band of
    # the bicycles already drawn on these axes).
    finite = ev[np.isfinite(ev)]
    reach = float(np.max(np.abs(finite.imag), initial=0.0))
    lo = min(float(np.min(finite.real, initial=0.0)), -reach)
    hi = max(float(np.max(finite.real, initial=0.0)), reach)
    y0, y1 = max(lo, -10.0) - 0.5, min(hi, 10.0) + 0.5
    if not fresh:
        y0, y1 = min(y0, ax.get_ylim()[0]), max(y1, ax.get_ylim()[1])
    ax.set_ylim(y0, y1)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("forward speed v (m/s)")
    ax.set_ylabel("eigenvalue: real part (solid), imaginary part (dotted) (1/s)")
    if fresh:
        ax.set_title(f"Eigenvalues of {name} against forward speed")
    elif ax.get_title() and not ax.get_title().startswith("Eigenvalues against"):
        ax.set_title("Eigenvalues against forward speed")
    ax.legend(fontsize="small")
    return ax


def simulation(run: Any, axes: Any = None) -> Any:
    """Lean and steer (deg) and forward speed (m/s) of a simulated ``run`` against time.

    ``axes`` is a sequence of two axes (angles, speed) or None for a new figure. Returns the
    two axes.
    """
    plt = _pyplot()
    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True)
    t, q = run["time"], run["q"]
    axes[0].plot(t, np.degrees(q[:, 3]), label="lean")
    axes[0].plot(t, np.degrees(q[:, 5]), label="steer")
    axes[0].set_ylabel("angle (deg)")
    axes[0].legend()
    axes[1].plot(t, run["speed"])
    axes[1].set_ylabel("speed (m/s)")
    axes[1].set_xlabel("time (s)")
    return axes


def families(families: Sequence[Any], ax: Any = None) -> Any:
    """Steady hands-free turns (from :meth:`bikedyn.Bicycle.circular_families`): lean (rad)
    against rear contact speed (m/s), one colour per family, stable points thick. Returns the
    axes."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    for fam in families:
        p = fam["points"]
        line = ax.plot(p["speed"], p["lean"], lw=1, label=fam["label"])[0]
        stable = np.where(p["stable"], p["lean"], np.nan)
        ax.plot(p["speed"], stable, lw=3, color=line.get_color())
    ax.set_xlabel("rear contact speed (m/s)")
    ax.set_ylabel("lean (rad)")
    ax.legend()
    return ax


def orbits(branch: Any, ax: Any = None) -> Any:
    """The branch of periodic weave motions (from :meth:`bikedyn.Bicycle.periodic_orbits`):
    lean amplitude (rad) against mean forward speed (m/s), the stable orbits thick, the Hopf
    point at zero amplitude on the weave speed, and, for ``continuation="arclength"``, each
    notable point (between two orbits) marked and named in the legend. Returns the axes."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    hopf = branch["hopf"]
    speed = np.array([hopf["speed"]] + [o["mean_speed"] for o in branch["orbits"]])
    amplitude = np.array([0.0] + [o["lean_amplitude"] for o in branch["orbits"]])
    stable = np.array([True] + [o["stable"] for o in branch["orbits"]])
    line = ax.plot(speed, amplitude, lw=1, label="periodic weave motions")[0]
    ax.plot(speed, np.where(stable, amplitude, np.nan), lw=3, color=line.get_color(),
            label="stable")
    ax.plot([hopf["speed"]], [0.0], "o", color="k",
            label=f"Hopf point ({hopf['criticality']})")
    markers = {"energy-fold": "s", "cyclic-fold": "^", "period-doubling": "v", "torus": "D"}
    for kind, marker in markers.items():
        at = [p["index"] for p in branch.get("points", []) if p["kind"] == kind]
        if at:
            # Midway between the orbits on either side (index + 1 counts the Hopf point).
            x = [0.5 * (speed[i] + speed[i + 1]) for i in at]
            y = [0.5 * (amplitude[i] + amplitude[i + 1]) for i in at]
            ax.plot(x, y, marker, ls="none", mfc="none", color="C3", label=kind)
    ax.set_xlabel("mean forward speed (m/s)")
    ax.set_ylabel("lean amplitude (rad)")
    ax.legend()
    return ax


def manoeuvre(result: Any, path: Any = None, axes: Any = None) -> Any:
    """An optimal manoeuvre ``result`` (the dict of ``Bicycle.optimize_lane_change`` or
    ``Bicycle.optimize_path``): the rear contact's path y against x (m, with the tracked
    ``path``, an (n, 2) array of x, y points, when given), lean and steer (deg) against time,
    and the steer torque (and the drive torque when there is one, N m) against time.

    ``axes`` is a sequence of three axes or None for a new figure. Returns the three axes.
    """
    plt = _pyplot()
    if axes is None:
        _, axes = plt.subplots(3, 1, figsize=(7, 8))
    if path is not None:
        target = np.asarray(path, dtype=float)
        axes[0].plot(target[:, 0], target[:, 1], "--", color="0.5", label="tracked path")
    axes[0].plot(result["x"], result["y"], label="rear contact")
    axes[0].set_xlabel("x (m)")
    axes[0].set_ylabel("y (m, right)")
    axes[0].legend()
    t = result["time"]
    axes[1].plot(t, np.degrees(result["lean"]), label="lean")
    axes[1].plot(t, np.degrees(result["steer"]), label="steer")
    axes[1].set_ylabel("angle (deg)")
    axes[1].legend()
    axes[2].plot(t, result["steer_torque"], label="steer torque")
    if "drive_torque" in result:
        axes[2].plot(t, result["drive_torque"], label="drive torque")
    axes[2].set_ylabel("torque (N m)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend()
    return axes
