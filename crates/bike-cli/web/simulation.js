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
  const c = chart($("sim-plot"), {
    x: [0, t.time[t.time.length - 1] || 1], y: extent([...t.lean.map(deg), ...t.steer.map(deg)]),
    xLabel: "time [s]", yLabel: "angle [°]",
  });
  c.line(t.time.map((s, i) => [s, deg(t.lean[i])]), { color: COLORS.capsize });
  c.line(t.time.map((s, i) => [s, deg(t.steer[i])]), { color: COLORS.weave });
  if (t.linear) {
    c.line(t.linear.time.map((s, i) => [s, deg(t.linear.lean[i])]), { color: COLORS.capsize, dash: "5 3", width: 1.5 });
    c.line(t.linear.time.map((s, i) => [s, deg(t.linear.steer[i])]), { color: COLORS.weave, dash: "5 3", width: 1.5 });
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
