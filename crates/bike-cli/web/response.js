// At one speed: the mode shapes (the eigenvectors' lean and steer phasors, each mode in its
// colour as the server labels it) and the Bode plots of the steer-torque responses.

import { chart, extent, legend } from "./plots.js";
import { $, COLORS, REFERENCE, api, say, state } from "./state.js";

export async function refreshResponse() {
  try {
    state.response = await api("/api/response", {
      bicycle: state.spec, speed: Number($("mode-speed").value),
    });
    say("response-error", "");
  } catch (e) {
    if (e.name !== "AbortError") say("response-error", e.message);
    return;
  }
  drawModes();
  drawBode();
}

export function drawModes() {
  const r = state.response;
  const svg = $("mode-plot");
  const c = chart(svg, { x: [-1.15, 1.15], y: [-1.15, 1.15], xLabel: "real part (normalized)", yLabel: "imaginary part" });
  // One phasor diagram: lean (solid) and steer (dashed) components of each eigenvector,
  // scaled so the largest of the two is 1, one colour per eigenvalue.
  const modes = r.modes;
  const rows = [];
  r.eigenvectors.forEach((vec, i) => {
    const [lean, steer] = [vec[0], vec[1]];
    const mag = (z) => Math.hypot(z[0], z[1]);
    const scale = Math.max(mag(lean), mag(steer)) || 1;
    const color = COLORS[modes[i]] || ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"][i];
    c.line([[0, 0], [lean[0] / scale, lean[1] / scale]], { color, width: 3 });
    c.line([[0, 0], [steer[0] / scale, steer[1] / scale]], { color, width: 3, dash: "5 3" });
    const [re, im] = r.eigenvalues[i];
    const phase = ((Math.atan2(steer[1], steer[0]) - Math.atan2(lean[1], lean[0])) * 180) / Math.PI;
    rows.push(`<tr><td style="color:${color}">${modes[i] || ""}</td><td class="num">${re.toFixed(3)} ${im >= 0 ? "+" : "−"} ${Math.abs(im).toFixed(3)}i</td>
      <td class="num">${(mag(steer) / (mag(lean) || 1)).toPrecision(3)}</td><td class="num">${(((phase + 540) % 360) - 180).toFixed(1)}°</td></tr>`);
  });
  $("mode-table").innerHTML = `<tr><th>mode</th><th>eigenvalue [1/s]</th><th>|steer|/|lean|</th><th>steer phase − lean phase</th></tr>${rows.join("")}`;
  $("mode-speed-text").textContent = `${r.speed.toFixed(2)} m/s`;
}

function bode(r) {
  const mag = (z) => 20 * Math.log10(Math.hypot(z[0], z[1]));
  const unwrap = (zs) => {
    let last = null;
    let shift = 0;
    return zs.map((z) => {
      let p = (Math.atan2(z[1], z[0]) * 180) / Math.PI;
      if (last !== null) {
        while (p + shift - last > 180) shift -= 360;
        while (p + shift - last < -180) shift += 360;
      }
      last = p + shift;
      return last;
    });
  };
  return {
    lean: r.lean.map(mag), steer: r.steer.map(mag), leanPhase: unwrap(r.lean), steerPhase: unwrap(r.steer),
  };
}

export function drawBode() {
  const r = state.response;
  const b = bode(r);
  const ref = state.pinned && state.pinned.response ? bode(state.pinned.response) : null;
  const w = r.omega;
  const x = [w[0], w[w.length - 1]];
  const m = chart($("bode-magnitude"), {
    x, y: extent([...b.lean, ...b.steer]), logX: true,
    xLabel: "frequency ω [rad/s]", yLabel: "magnitude [dB rad/(N m)]",
  });
  if (ref) {
    m.line(w.map((o, i) => [o, ref.lean[i]]), { color: REFERENCE });
    m.line(w.map((o, i) => [o, ref.steer[i]]), { color: REFERENCE, dash: "6 4" });
  }
  m.line(w.map((o, i) => [o, b.lean[i]]), { color: COLORS.capsize });
  m.line(w.map((o, i) => [o, b.steer[i]]), { color: COLORS.weave, dash: "6 4" });
  const p = chart($("bode-phase"), {
    x, y: extent([...b.leanPhase, ...b.steerPhase]), logX: true,
    xLabel: "frequency ω [rad/s]", yLabel: "phase [°]",
  });
  if (ref) {
    p.line(w.map((o, i) => [o, ref.leanPhase[i]]), { color: REFERENCE });
    p.line(w.map((o, i) => [o, ref.steerPhase[i]]), { color: REFERENCE, dash: "6 4" });
  }
  p.line(w.map((o, i) => [o, b.leanPhase[i]]), { color: COLORS.capsize });
  p.line(w.map((o, i) => [o, b.steerPhase[i]]), { color: COLORS.weave, dash: "6 4" });
  legend($("bode-legend"), [["lean / steer torque", COLORS.capsize, false], ["steer / steer torque", COLORS.weave, true]]);
}
