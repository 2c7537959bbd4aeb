// A sweep of one parameter: the weave and capsize speeds and the stable band.

import { chart, extent, legend } from "./plots.js";
import { $, COLORS, api, say, state } from "./state.js";

export async function runSweep() {
  const key = $("sweep-key").value;
  const unit = key === "head_angle" || key === "lam" ? "deg" : "";
  const grid = [$("sweep-from").value, $("sweep-to").value, $("sweep-step").value].map((v) => `${v}${unit}`).join(":");
  try {
    state.sweep = await api("/api/sweep", { bicycle: state.spec, vary: `${key}=${grid}`, speeds: "0:10:0.05" });
    say("sweep-error", "");
    drawSweep();
  } catch (e) {
    if (e.name !== "AbortError") say("sweep-error", e.message);
  }
}

function drawSweep() {
  const s = state.sweep;
  const key = s.vary[0];
  const angle = key === "head_angle" || key === "lam";
  const xs = s.points.map((p) => (angle ? (p.values[0] * 180) / Math.PI : p.values[0]));
  const unit = angle ? "°" : (state.designUnits[key] || state.units[key] || "");
  const c = chart($("sweep-plot"), {
    x: extent(xs, 0), y: [0, 10], xLabel: `${key.replace(/_/g, " ")} [${unit}]`, yLabel: "forward speed [m/s]",
  });
  // The stable band, filled between the ends of the first stable range.
  const upper = [];
  const lower = [];
  s.points.forEach((p, i) => {
    const r = p.stable_speed_ranges ? p.stable_speed_ranges[0] : null;
    if (r) {
      lower.push([xs[i], r[0] ?? 0]);
      upper.push([xs[i], r[1] ?? 10]);
    } else if (lower.length) {
      c.polygon([...lower, ...upper.reverse()]);
      lower.length = 0;
      upper.length = 0;
    }
  });
  if (lower.length) c.polygon([...lower, ...upper.reverse()]);
  c.line(s.points.map((p, i) => [xs[i], p.weave_speed ?? NaN]), { color: COLORS.weave });
  c.line(s.points.map((p, i) => [xs[i], p.capsize_speed ?? NaN]), { color: COLORS.capsize });
  legend($("sweep-legend"), [["weave speed", COLORS.weave, false], ["capsize speed", COLORS.capsize, false], ["stable", "#bee4be", false]]);
}
