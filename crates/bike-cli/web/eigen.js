// The eigenvalues against speed, with the modes in their colours, the critical speeds and
// the stable range, and for a bicycle with an uncertainty the ±σ bands of the real parts and
// the critical speeds with their σ; and the same as CSV.

import { chart, extent, legend } from "./plots.js";
import { $, COLORS, REFERENCE, say, state } from "./state.js";
import { drawBudget } from "./uncertainty.js";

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
  // Runs of speeds with one label per column, each drawn in its mode's colour.
  const runs = [];
  for (let k = 0; k < 4; k++) {
    let start = 0;
    for (let i = 1; i <= speeds.length; i++) {
      if (i < speeds.length && e.modes[i][k] === e.modes[start][k]) continue;
      runs.push({ k, start, end: Math.min(i + 1, speeds.length), label: e.modes[start][k] });
      start = i;
    }
  }
  // A bicycle with an uncertainty (a bench measurement file, a file with +/-): Re λ ± σ(Re λ)
  // shaded under the lines, broken where σ is not finite (null: a double eigenvalue).
  const sigmas = e.eigenvalue_sigmas;
  if (sigmas) {
    for (const { k, start, end, label } of runs) {
      let upper = [];
      let lower = [];
      const flush = () => {
        if (upper.length > 1) {
          c.polygon([...upper, ...lower.reverse()], { color: COLORS[label], opacity: 0.25, cls: `sigma-band mode-${label}` });
        }
        upper = [];
        lower = [];
      };
      for (let j = start; j < end; j++) {
        const s = sigmas[j][k][0];
        const re = e.eigenvalues[j][k][0];
        if (s === null || !Number.isFinite(s) || !Number.isFinite(re)) {
          flush();
          continue;
        }
        upper.push([speeds[j], re + s]);
        lower.push([speeds[j], re - s]);
      }
      flush();
    }
  }
  const seen = new Set();
  for (const { k, start, end, label } of runs) {
    seen.add(label);
    const re = [];
    const im = [];
    for (let j = start; j < end; j++) {
      re.push([speeds[j], e.eigenvalues[j][k][0]]);
      const v = e.eigenvalues[j][k][1];
      im.push([speeds[j], v > 0 ? v : NaN]);
    }
    c.line(re, { color: COLORS[label], cls: `mode-${label}` });
    c.line(im, { color: COLORS[label], dash: "6 4" });
  }
  const critical = [["weave", e.weave_speed, e.weave_speed_sigma], ["capsize", e.capsize_speed, e.capsize_speed_sigma]];
  for (const [name, v, s] of critical) {
    if (v === null) continue;
    if (s) c.band(v - s, v + s, { color: "#000", opacity: 0.08, cls: `speed-band ${name}-band` });
    c.vline(v);
  }
  for (const [name, v, s] of critical) $(`${name}-speed`).textContent = withSigma(v, s);
  let note = "";
  if (e.method) {
    note = `± one standard deviation (${e.method}${e.samples ? `, ${e.samples} samples` : ""}), resting on ${e.basis}.`;
    const all = [];
    for (const row of sigmas) for (const [s] of row) if (s !== null && Number.isFinite(s)) all.push(s);
    all.sort((a, b) => a - b);
    if (all.length) {
      const typical = all[Math.floor(all.length / 2)];
      const most = all[all.length - 1];
      // The typical band (2σ wide) narrower than a line (2 px) hides under it.
      const thin = Math.abs(c.sy(0) - c.sy(2 * typical)) < 2;
      const g = (v) => Number(v.toPrecision(2));
      note += ` Shaded: Re λ ± σ(Re λ), σ typically ${g(typical)} and at most ${g(most)} 1/s${thin ? ": the bands are mostly thinner than the lines at this scale" : ""}.`;
    }
  }
  say("uncertainty-note", note);
  const last = speeds[speeds.length - 1];
  $("stable-range").textContent = e.stable_speed_ranges.length
    ? e.stable_speed_ranges.map(([a, b]) =>
      `${a === null ? `at most ${speeds[0]}` : a.toFixed(4)} to ${b === null ? `at least ${last}` : b.toFixed(4)} m/s`).join("; ")
    : "none in range";
  const keys = [...seen].map((m) => [m, COLORS[m], false]);
  if (sigmas) keys.push(["± σ of the real part", "#777", false, true]);
  if (ref) keys.push([`pinned: ${state.pinned.label}`, REFERENCE, false]);
  legend($("eig-legend"), keys);
  drawBudget();
}

/**
 * A speed in m/s, with its standard deviation when it has one: σ to two significant digits
 * and the value to the same decimal (`4.195 ± 0.045 m/s`); without, to four decimals.
 */
export function withSigma(v, s) {
  if (v === null || v === undefined) return "none in range";
  if (!(s > 0) || !Number.isFinite(s)) return `${v.toFixed(4)} m/s`;
  const rounded = Number(s.toPrecision(2));
  const decimals = Math.max(0, 1 - Math.floor(Math.log10(rounded)));
  return `${v.toFixed(decimals)} ± ${rounded.toFixed(decimals)} m/s`;
}

/** The eigenvalues as CSV; with an uncertainty, σ of each part after the modes (empty where not finite). */
export function eigCsv() {
  const e = state.eig;
  const sigmas = e.eigenvalue_sigmas;
  let head = "speed,eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im,mode1,mode2,mode3,mode4";
  if (sigmas) head += ",eig1_re_sigma,eig1_im_sigma,eig2_re_sigma,eig2_im_sigma,eig3_re_sigma,eig3_im_sigma,eig4_re_sigma,eig4_im_sigma";
  const lines = [head];
  e.speeds.forEach((v, i) => {
    const row = [v, ...e.eigenvalues[i].flat(), ...e.modes[i]];
    if (sigmas) row.push(...sigmas[i].flat().map((s) => s ?? ""));
    lines.push(row.join(","));
  });
  return `${lines.join("\n")}\n`;
}
