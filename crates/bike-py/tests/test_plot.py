"""bikedyn.plot: the figures carry the data they claim (matplotlib, Agg backend)."""

import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import bikedyn  # noqa: E402
from bikedyn import plot  # noqa: E402


def test_import_is_lazy():
    # bikedyn.plot imports matplotlib only when a function is called.
    code = "import sys, bikedyn, bikedyn.plot; print('matplotlib' in sys.modules)"
    import subprocess

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_eigenvalue_plot_draws_the_eigenvalues():
    bike = bikedyn.Bicycle.benchmark()
    v = np.linspace(0, 10, 101)
    ax = plot.eigenvalues(bike, v)
    ev = bike.eigenvalues(v)
    real = [line.get_ydata() for line in ax.get_lines()][0:8:2]
    for k in range(4):
        np.testing.assert_array_equal(real[k], ev[:, k].real)
    # The stable range 4.29 to 6.02 m/s is shaded.
    assert len(ax.patches) == 1
    # A legend of the modes, the weave pair's two columns in one colour.
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    c = bike.critical_speeds(v)
    assert labels == [
        "weave (real part)", "weave (imaginary part)", "capsize (real part)", "caster (real part)",
        "stable from 4.2924 to 6.0243 m/s",
        f"weave speed {c['weave_speed']:.4f} m/s", f"capsize speed {c['capsize_speed']:.4f} m/s",
    ]
    lines = ax.get_lines()
    assert lines[0].get_color() == lines[2].get_color() != lines[4].get_color()
    # The weave and capsize speeds drawn where critical_speeds puts them, the shaded band
    # between them; the title names the bicycle, as bike eig --plot does.
    assert lines[8].get_xdata()[0] == c["weave_speed"] and lines[9].get_xdata()[0] == c["capsize_speed"]
    band = ax.patches[0].get_x(), ax.patches[0].get_x() + ax.patches[0].get_width()
    assert band == pytest.approx(c["stable_speed_ranges"][0], abs=1e-12)
    assert ax.get_title() == "Eigenvalues of benchmark against forward speed"
    # The band around zero (the caster's real part, below -10 1/s at speed, runs off it).
    assert ax.get_ylim() == (-10.5, 10.5)


def test_eigenvalue_plot_of_two_bicycles_tells_them_apart():
    import matplotlib.pyplot as plt
    _, ax = plt.subplots()
    road = bikedyn.geometry.Design.road_bike().bicycle("road")
    plot.eigenvalues(bikedyn.Bicycle.benchmark(), ax=ax, label="benchmark")
    plot.eigenvalues(road, ax=ax, label="road bike")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(labels) == len(set(labels))
    assert "benchmark: weave speed 4.2924 m/s" in labels
    assert f"road bike: weave speed {road.critical_speeds()['weave_speed']:.4f} m/s" in labels
    assert ax.get_title() == "Eigenvalues against forward speed"


def test_eigenvalue_plot_takes_one_speed():
    bike = bikedyn.Bicycle.benchmark()
    ax = plot.eigenvalues(bike, 5.0)
    np.testing.assert_array_equal(ax.get_lines()[0].get_xdata(), [5.0])
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), bike.eigenvalues([5.0])[:, 0].real)


def test_eigenvalue_plot_takes_speeds_in_any_order():
    bike = bikedyn.Bicycle.benchmark()
    v = np.linspace(0, 10, 101)
    ax = plot.eigenvalues(bike, v[::-1])
    np.testing.assert_array_equal(ax.get_lines()[0].get_xdata(), v)
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), bike.eigenvalues(v)[:, 0].real)


def test_simulation_plot_draws_lean_steer_and_speed():
    run = bikedyn.Bicycle.benchmark().simulate(4.6, lean_rate=0.5, duration=1.0)
    top, bottom = plot.simulation(run)
    np.testing.assert_allclose(top.get_lines()[0].get_ydata(), np.degrees(run["q"][:, 3]))
    np.testing.assert_allclose(bottom.get_lines()[0].get_ydata(), run["speed"])


def test_families_plot_has_one_line_pair_per_family():
    fams = bikedyn.Bicycle.benchmark().circular_families()
    ax = plot.families(fams)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [f["label"] for f in fams]
    assert len(ax.get_lines()) == 2 * len(fams)


def test_orbits_plot_draws_the_branch_and_its_points(tmp_path):
    branch = bikedyn.Bicycle.benchmark().periodic_orbits(max_orbits=14, continuation="arclength")
    ax = plot.orbits(branch)
    lines = ax.get_lines()
    orbits = branch["orbits"]
    np.testing.assert_array_equal(lines[0].get_xdata()[1:], [o["mean_speed"] for o in orbits])
    np.testing.assert_array_equal(lines[0].get_ydata()[1:], [o["lean_amplitude"] for o in orbits])
    assert lines[0].get_xdata()[0] == branch["hopf"]["speed"] and lines[0].get_ydata()[0] == 0.0
    # Thick where stable, broken where not.
    thick = lines[1].get_ydata()[1:]
    assert [not np.isnan(y) for y in thick] == [o["stable"] for o in orbits]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "Hopf point (supercritical)" in labels
    assert {p["kind"] for p in branch["points"]} <= set(labels)
    ax.figure.savefig(tmp_path / "orbits.png")


def test_manoeuvre_plot_draws_the_nodes(tmp_path):
    bike = bikedyn.Bicycle.benchmark()
    fast = bike.optimize_lane_change(nodes=40, objective="time")
    axes = plot.manoeuvre(fast)
    path_line = axes[0].get_lines()[0]
    np.testing.assert_array_equal(path_line.get_xdata(), fast["x"])
    np.testing.assert_array_equal(path_line.get_ydata(), fast["y"])
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), np.degrees(fast["lean"]))
    torques = axes[2].get_lines()
    assert [line.get_label() for line in torques] == ["steer torque", "drive torque"]
    np.testing.assert_array_equal(torques[1].get_ydata(), fast["drive_torque"])
    a = np.linspace(0.0, 1.2, 40)
    arc = np.column_stack([15 * np.sin(a), 15 * (1 - np.cos(a))])
    turn = bike.optimize_path(arc, nodes=40)
    axes = plot.manoeuvre(turn, path=arc)
    assert axes[0].get_lines()[0].get_label() == "tracked path"
    np.testing.assert_array_equal(axes[0].get_lines()[1].get_xdata(), turn["x"])
    assert len(axes[2].get_lines()) == 1
    axes[0].figure.savefig(tmp_path / "manoeuvre.png")
