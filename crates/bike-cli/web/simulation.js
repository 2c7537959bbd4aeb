// A nonlinear run with its linear companion: lean and steer against time, the path from
// above, and the run as an MCAP file.

import { chart, extent, legend } from "./plots.js";
import { $, COLORS, api, save, say, state } from "./state.js";

function simRequest() {
  return {
    bicycle: state.spec, speed: Number($("sim-speed").value), lean_rate: Number($("sim-lean-rate").value),
    duration: Number($("sim-duration").value), linear: true,
  };
}

export async function runSim() {
  try {
    state.sim = await api("/api/sim", { ...simRequest(), trajectory: true });
    say("sim-error", "");
  } catch (e) {
    if (e.name !== "AbortError") say("sim-error", e.message);
    return;
  }
  drawSim();
}

function drawSim() {
  const t = state.sim.trajectory;
  const deg = (v) => (v * 180) / Math.PI;
  const y = extent([...t.lean.map(deg), ...t.steer.map(deg)]);
  const end = t.time[t.time.length - 1] || 1;
  const c = chart($("sim-plot"), { x: [0, end], y, xLabel: "time [s]", yLabel: "angle [°]" });
  c.line(t.time.map((s, i) => [s, deg(t.lean[i])]), { color: COLORS.capsize });
  c.line(t.time.map((s, i) => [s, deg(t.steer[i])]), { color: COLORS.weave });
  if (t.linear) {
    // The linear companion up to its first sample outside the nonlinear run's angles: past
    // it, a growing linear weave would only cross the plot as strokes.
    const l = t.linear;
    const inside = (v) => deg(v) >= y[0] && deg(v) <= y[1];
    const exit = l.time.findIndex((_, i) => !inside(l.lean[i]) || !inside(l.steer[i]));
    const last = exit < 0 ? l.time.length : exit + 1;
    const shown = (values) => l.time.slice(0, last).map((s, i) => [s, deg(values[i])]);
    c.line(shown(l.lean), { color: COLORS.capsize, dash: "5 3", width: 1.5 });
    c.line(shown(l.steer), { color: COLORS.weave, dash: "5 3", width: 1.5 });
    if (exit >= 0) {
      c.text([end, y[1] - 0.08 * (y[1] - y[0])], `linear model leaves the axes at ${l.time[exit].toFixed(2)} s`,
        { cls: "note linear-exit", anchor: "end" });
    }
  }
  legend($("sim-legend"), [["lean", COLORS.capsize, false], ["steer", COLORS.weave, false], ["linear model", "#666", true]]);
  // The path seen from above: x forward, y to the right (drawn downwards, as on a map
  // seen from above with x to the right).
  const [ylo, yhi] = extent(t.y);
  const [xlo, xhi] = extent(t.x);
  const half = Math.max(yhi - ylo, (xhi - xlo) * 0.3) / 2;
  const mid = (ylo + yhi) / 2;
  const p = chart($("path-plot"), {
    x: [xlo, xhi], y: [-(mid + half), -(mid - half)], xLabel: "x forward [m]", yLabel: "−y, to the left [m]",
  });
  p.line(t.x.map((x, i) => [x, -t.y[i]]), { color: "#333" });
  $("sim-summary").textContent = `ended by ${state.sim.end_reason.replace(/_/g, " ")} at ${state.sim.end_time.toFixed(2)} s; energy drift ${state.sim.energy_drift.toExponential(1)}`;
}

export async function downloadMcap() {
  try {
    const blob = await api("/api/sim", { ...simRequest(), format: "mcap" }, "mcap");
    save(blob, `${state.info.label}.mcap`);
  } catch (e) {
    if (e.name !== "AbortError") say("sim-error", e.message);
  }
}
