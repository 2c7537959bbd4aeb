// The eigenvalues against speed, with the modes in their colours, the critical speeds and
// the stable range; and the same as CSV.

import { chart, extent, legend } from "./plots.js";
import { $, COLORS, REFERENCE, state } from "./state.js";

export function drawEig() {
  const e = state.eig;
  const ref = state.pinned ? state.pinned.eig : null;
  const speeds = e.speeds;
  const all = e.eigenvalues.flat().flatMap(([re, im]) => [re, Math.abs(im)]);
  const [lo, hi] = extent(all.map((v) => Math.max(-10, Math.min(10, v))));
  const c = chart($("eig-plot"), {
    x: [speeds[0], speeds[speeds.length - 1]], y: [Math.min(lo, 0), Math.max(hi, 0)],
    xLabel: "forward speed v [m/s]", yLabel: "eigenvalue: real (solid), imaginary (dashed) [1/s]",
  });
  for (const [a, b] of e.stable_speed_ranges) {
    c.band(a ?? speeds[0], b ?? speeds[speeds.length - 1]);
  }
  c.hline(0);
  if (ref) {
    for (let k = 0; k < 4; k++) {
      c.line(ref.speeds.map((v, i) => [v, ref.eigenvalues[i][k][0]]), { color: REFERENCE, width: 1.5 });
    }
  }
  const seen = new Set();
  for (let k = 0; k < 4; k++) {
    // Runs of speeds with one label, each in its colour.
    let start = 0;
    for (let i = 1; i <= speeds.length; i++) {
      if (i < speeds.length && e.modes[i][k] === e.modes[start][k]) continue;
      const label = e.modes[start][k];
      seen.add(label);
      const end = Math.min(i + 1, speeds.length);
      const re = [];
      const im = [];
      for (let j = start; j < end; j++) {
        re.push([speeds[j], e.eigenvalues[j][k][0]]);
        const v = e.eigenvalues[j][k][1];
        im.push([speeds[j], v > 0 ? v : NaN]);
      }
      c.line(re, { color: COLORS[label], cls: `mode-${label}` });
      c.line(im, { color: COLORS[label], dash: "6 4" });
      start = i;
    }
  }
  if (e.weave_speed !== null) c.vline(e.weave_speed);
  if (e.capsize_speed !== null) c.vline(e.capsize_speed);
  const text = (v) => (v === null ? "none in range" : `${v.toFixed(4)} m/s`);
  $("weave-speed").textContent = text(e.weave_speed);
  $("capsize-speed").textContent = text(e.capsize_speed);
  const last = speeds[speeds.length - 1];
  $("stable-range").textContent = e.stable_speed_ranges.length
    ? e.stable_speed_ranges.map(([a, b]) =>
      `${a === null ? `at most ${speeds[0]}` : a.toFixed(4)} to ${b === null ? `at least ${last}` : b.toFixed(4)} m/s`).join("; ")
    : "none in range";
  const keys = [...seen].map((m) => [m, COLORS[m], false]);
  if (ref) keys.push([`pinned: ${state.pinned.label}`, REFERENCE, false]);
  legend($("eig-legend"), keys);
}

export function eigCsv() {
  const e = state.eig;
  const lines = ["speed,eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im,mode1,mode2,mode3,mode4"];
  e.speeds.forEach((v, i) => lines.push([v, ...e.eigenvalues[i].flat(), ...e.modes[i]].join(",")));
  return `${lines.join("\n")}\n`;
}
