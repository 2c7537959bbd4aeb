// The design explorer: a bicycle's design on the left, its analyses on the right, every
// number from the server's JSON API (the `bike` command's analyses). This file holds the
// page's state and wiring; plots.js draws.

import { chart, el, extent, legend, size } from "./plots.js";

const COLORS = {
  weave: "#1f77b4", capsize: "#d62728", caster: "#2ca02c",
  "capsize-caster": "#9467bd", "weave-capsize": "#ff7f0e", "weave-caster": "#8c564b",
};
const REFERENCE = "#b0b0b0";
const $ = (id) => document.getElementById(id);

// What the page shows: the bicycle as a request names it, the last valid answers, the
// pinned reference, the measured slider-to-plot times.
const state = {
  spec: "benchmark", design: null, info: null, eig: null, response: null,
  sim: null, turns: null, sweep: null, pinned: null, units: {}, designUnits: {}, limits: {},
};
window.bikeTimings = [];
// The same, in parts: [waiting for the load before, request and JSON, redraw] in ms.
window.bikeTimingParts = [];
window.bikeState = state;

// ---------------------------------------------------------------- requests

let inFlight = 0;
function busy(delta) {
  inFlight += delta;
  $("busy").hidden = inFlight === 0;
}

const controllers = {};
/** POST to the API; a newer request of the same `slot` aborts the older one. */
async function api(path, body, slot = path) {
  if (controllers[slot]) controllers[slot].abort();
  const controller = new AbortController();
  controllers[slot] = controller;
  busy(1);
  try {
    const r = await fetch(path, {
      method: "POST", body: JSON.stringify(body), signal: controller.signal,
      headers: { "Content-Type": "application/json" },
    });
    const kind = r.headers.get("Content-Type") || "";
    const value = kind.includes("json") ? await r.json() : await r.blob();
    if (!r.ok) throw new Error(value.error || `${r.status}`);
    return value;
  } finally {
    busy(-1);
    if (controllers[slot] === controller) delete controllers[slot];
  }
}

function say(id, message) {
  const e = $(id);
  e.textContent = message || "";
  e.hidden = !message;
}

// ---------------------------------------------------------------- the bicycle

/** The request form of the bicycle after a change of one geometric name. */
function withSet(key, value) {
  const design = { ...state.design };
  delete design.trail;
  return { base: "road-bike", design, set: { [key]: value } };
}

/** Load a bicycle: its description first, then every plot; errors keep the last plots. */
async function load(spec, { from = null, timing = null } = {}) {
  let info;
  try {
    await refreshEig(spec, timing);
    info = await api("/api/design", { bicycle: spec });
  } catch (e) {
    if (e.name === "AbortError") return;
    say(from ? `${from}-error` : "message", e.message);
    if (from) say("message", e.message);
    return;
  }
  say("message", "");
  if (from) say(`${from}-error`, "");
  state.info = info;
  state.design = info.design;
  // Canonical form for later requests: the design's fields, or the benchmark keys.
  if (info.design) {
    const design = { ...info.design, name: info.label };
    delete design.trail;
    state.spec = { base: "road-bike", design };
  } else {
    state.spec = info.bicycle;
  }
  history.replaceState(null, "", `#bicycle=${encodeURIComponent(JSON.stringify(state.spec))}`);
  // The preset menu names the preset shown, or says the bicycle is the user's own.
  const select = $("preset");
  const preset = typeof spec === "string" ? spec : null;
  let custom = select.querySelector("option[value='']");
  if (!custom) {
    custom = document.createElement("option");
    custom.value = "";
    custom.textContent = "(your bicycle)";
    select.prepend(custom);
  }
  if (preset) select.value = preset;
  else if (from !== "preset") select.value = "";
  showBicycle();
  refreshResponse();
}

async function refreshEig(spec, timing) {
  const sent = performance.now();
  const eig = await api("/api/eig", { bicycle: spec, speeds: $("speeds").value });
  const got = performance.now();
  state.eig = eig;
  drawEig();
  const drawn = performance.now();
  if (timing !== null) {
    window.bikeTimings.push(drawn - timing);
    window.bikeTimingParts.push([sent - timing, got - sent, drawn - got]);
  }
  return eig;
}

async function refreshResponse() {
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

// ---------------------------------------------------------------- the design panel

function showBicycle() {
  const info = state.info;
  $("bicycle-name").textContent = info.label;
  for (const w of ["warnings", "notes"]) {
    const list = $(w);
    list.innerHTML = "";
    for (const text of info[w]) {
      const li = document.createElement("li");
      li.textContent = text;
      list.appendChild(li);
    }
  }
  say("nonlinear-note", info.nonlinear ? `The nonlinear model refuses this bicycle: ${info.nonlinear}` : "");
  // Geometric sliders, for a bicycle built from its dimensions.
  const geometry = $("geometry");
  geometry.hidden = !info.design;
  if (info.design) {
    for (const input of geometry.querySelectorAll("input[data-key]")) {
      const key = input.dataset.key;
      const value = key === "head_angle" ? (info.design[key] * 180) / Math.PI : info.design[key];
      if (document.activeElement !== input) input.value = Number(value.toPrecision(6));
    }
  }
  // The 26 benchmark parameters, editable.
  const table = $("parameters");
  for (const [key, value] of Object.entries(info.bicycle)) {
    if (key === "name") continue;
    const input = table.querySelector(`input[data-key="${key}"]`);
    if (input && document.activeElement !== input) input.value = value;
  }
  // The whole bicycle and the front assembly about the steer axis.
  const wb = info.whole_bicycle;
  const rows = [
    ["total mass mT", wb.mT, "kg"], ["total mass centre xT", wb.xT, "m"], ["zT", wb.zT, "m"],
    ["front assembly mass mA", wb.mA, "kg"], ["its mass centre xA", wb.xA, "m"], ["zA", wb.zA, "m"],
    ["its offset ahead of the steer axis uA", wb.uA, "m"],
    ["its inertia about the steer axis IAll", wb.IAll, "kg m²"],
    ["wheel angular momentum per speed, rear", wb.angular_momentum_per_speed[0], "kg m"],
    ["front", wb.angular_momentum_per_speed[1], "kg m"],
  ];
  const body = $("assembly");
  body.innerHTML = "";
  for (const [name, value, unit] of rows) {
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${name}</td><td class="num">${value.toPrecision(6)}</td><td>${unit}</td>`;
    body.appendChild(tr);
  }
  drawSideView();
}

function buildControls(presets) {
  const select = $("preset");
  for (const p of presets.presets) {
    const o = document.createElement("option");
    o.value = p.name;
    o.textContent = p.name;
    select.appendChild(o);
  }
  // Geometric names: a slider and a number box each (angles in degrees).
  const ranges = {
    trail: [-0.05, 0.2, 0.001], head_angle: [60, 80, 0.1], wheelbase: [0.8, 1.4, 0.005],
    front_wheel_diameter: [0.3, 0.8, 0.005], fork_offset: [-0.05, 0.1, 0.001],
    chainstay: [0.35, 0.55, 0.005], rider_mass: [0, 150, 1], rider_height: [0, 2.2, 0.01],
  };
  const geometry = $("geometry-controls");
  for (const key of presets.design_keys) {
    const unit = key === "head_angle" ? "°" : presets.design_units[key];
    const [lo, hi, step] = ranges[key] || [0, 1, 0.01];
    const row = document.createElement("div");
    row.className = "control";
    row.innerHTML = `<label for="slider-${key}">${key.replace(/_/g, " ")} [${unit}]</label>
      <input type="range" id="slider-${key}" data-key="${key}" min="${lo}" max="${hi}" step="${step}">
      <input type="number" id="number-${key}" data-key="${key}" step="${step}">
      <span class="error" id="${key}-error" hidden></span>`;
    geometry.appendChild(row);
    for (const input of row.querySelectorAll("input")) {
      input.addEventListener("input", () => {
        const other = input.type === "range" ? $(`number-${key}`) : $(`slider-${key}`);
        other.value = input.value;
        const value = key === "head_angle" ? `${input.value}deg` : Number(input.value);
        scheduleLoad(withSet(key, value), key);
      });
    }
  }
  const table = $("parameters");
  for (const key of presets.parameter_keys) {
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${key}</td><td><input data-key="${key}" id="param-${key}" type="number" step="any"></td>
      <td>${presets.parameter_units[key]}</td><td><span class="error" id="${key}-error" hidden></span></td>`;
    table.appendChild(tr);
    tr.querySelector("input").addEventListener("change", (ev) => {
      const p = { ...state.info.bicycle, [key]: Number(ev.target.value) };
      load(p, { from: key });
    });
  }
}

// Slider updates: at most one load in flight; a move during it is sent when it ends, and
// only the latest value is (no request is aborted or queued behind stale ones).
let pending = null;
let loading = false;
function scheduleLoad(spec, from) {
  pending = { spec, from, start: performance.now() };
  if (!loading) drain();
}

async function drain() {
  loading = true;
  try {
    while (pending) {
      const p = pending;
      pending = null;
      await load(p.spec, { from: p.from, timing: p.start });
    }
  } finally {
    loading = false;
  }
}

// ---------------------------------------------------------------- plots

function drawEig() {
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

function drawSideView() {
  const v = state.info.side_view;
  const ref = state.pinned ? state.pinned.info.side_view : null;
  const xs = [v.wheels[0].centre[0] - v.wheels[0].radius, v.wheels[1].centre[0] + v.wheels[1].radius, v.steer_axis[0][0]];
  const zs = [0, ...v.segments.flatMap((s) => [s.ends[0][1], s.ends[1][1]]), v.steer_axis[1][1]];
  if (v.head) zs.push(v.head.centre[1] - v.head.radius);
  const svg = $("side-view");
  const [width, height] = size(svg);
  // Equal scales: fit the drawing into the box.
  const [x0, x1] = [Math.min(...xs) - 0.1, Math.max(...xs) + 0.1];
  const up = -Math.min(...zs) + 0.1;
  const span = Math.max((x1 - x0) / (width - 74), (up + 0.05) / (height - 56));
  const c = chart(svg, {
    x: [x0, x0 + span * (width - 74)], y: [-0.05, -0.05 + span * (height - 56)],
    xLabel: "x forward [m]", yLabel: "height −z [m]",
  });
  // The chart's y is height (−z): draw with z negated.
  const p = ([x, z]) => [x, -z];
  const draw = (view, faint) => {
    const color = (body) => (faint ? REFERENCE : body === "H" ? "#d62728" : "#333");
    for (const w of view.wheels) c.circle(p(w.centre), w.radius, { stroke: faint ? REFERENCE : "#333" });
    for (const s of view.segments) c.line([p(s.ends[0]), p(s.ends[1])], { color: color(s.body), width: s.part === "rider" ? 4 : 2.5 });
    if (view.head) c.circle(p(view.head.centre), view.head.radius, { stroke: faint ? REFERENCE : "#333" });
    c.line([p(view.steer_axis[0]), p(view.steer_axis[1])], { color: faint ? REFERENCE : "#555", dash: "6 4", width: 1 });
    c.line([p(view.trail[0]), p(view.trail[1])], { color: faint ? REFERENCE : "#ff7f0e", width: 3 });
    for (const mc of view.mass_centres) {
      c.dot(p(mc.centre), { color: faint ? REFERENCE : "#000", r: 4, label: faint ? null : mc.body });
      if ($("ellipses").checked && mc.semi_axes[0] > 0) {
        c.ellipse(p(mc.centre), mc.semi_axes, mc.angle, { stroke: faint ? REFERENCE : "#1f77b4" });
      }
    }
  };
  c.hline(0, { color: "#999" });
  if (ref) draw(ref, true);
  draw(v, false);
  const trail = v.trail[1][0] - v.trail[0][0];
  $("trail-text").textContent = `trail ${(trail * 1000).toFixed(1)} mm`;
}

function drawModes() {
  const r = state.response;
  const svg = $("mode-plot");
  const c = chart(svg, { x: [-1.15, 1.15], y: [-1.15, 1.15], xLabel: "real part (normalized)", yLabel: "imaginary part" });
  // One phasor diagram: lean (solid) and steer (dashed) components of each eigenvector,
  // scaled so the largest of the two is 1, one colour per eigenvalue.
  const modes = state.eig ? nearestLabels(r.speed) : [];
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

/** The mode labels of the eigenvalues at a speed, as /api/eig labelled them (nearest speed). */
function nearestLabels(v) {
  const e = state.eig;
  let best = 0;
  e.speeds.forEach((s, i) => { if (Math.abs(s - v) < Math.abs(e.speeds[best] - v)) best = i; });
  // Match the response's eigenvalues to the sweep's columns at that speed.
  const row = e.eigenvalues[best];
  return state.response.eigenvalues.map(([re, im]) => {
    let k = 0;
    row.forEach((z, j) => { if (Math.hypot(z[0] - re, z[1] - im) < Math.hypot(row[k][0] - re, row[k][1] - im)) k = j; });
    return e.modes[best][k];
  });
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

function drawBode() {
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

function simRequest() {
  return {
    bicycle: state.spec, speed: Number($("sim-speed").value), lean_rate: Number($("sim-lean-rate").value),
    duration: Number($("sim-duration").value), linear: true,
  };
}

async function runSim() {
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

async function downloadMcap() {
  try {
    const blob = await api("/api/sim", { ...simRequest(), format: "mcap" }, "mcap");
    save(blob, `${state.info.label}.mcap`);
  } catch (e) {
    if (e.name !== "AbortError") say("sim-error", e.message);
  }
}

async function runTurns() {
  $("turns-busy").hidden = false;
  try {
    state.turns = await api("/api/turns", { bicycle: state.spec });
    say("turns-error", "");
    drawTurns();
  } catch (e) {
    if (e.name !== "AbortError") say("turns-error", e.message);
  } finally {
    $("turns-busy").hidden = true;
  }
}

function drawTurns() {
  const fams = state.turns.families;
  const palette = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];
  for (const [id, key, lim] of [["turns-lean", "lean", Math.PI / 2], ["turns-steer", "steer", Math.PI]]) {
    const c = chart($(id), {
      x: [-Math.PI / 2, Math.PI / 2], y: [-lim, lim],
      xLabel: "arctan(front wheel speed / 4 m/s) [rad]", yLabel: `${key} [rad]`,
    });
    fams.forEach((f, k) => {
      const pts = f.points;
      // Stable parts thick, the rest thin.
      let run = [];
      let stable = pts.stable[0];
      const flush = () => { c.line(run, { color: palette[k % 6], width: stable ? 5 : 1.5 }); };
      for (let i = 0; i < pts.lean.length; i++) {
        const point = [Math.atan(pts.front_contact_speed[i] / 4), pts[key][i]];
        if (pts.stable[i] !== stable || (run.length && Math.abs(point[1] - run[run.length - 1][1]) > Math.PI)) {
          if (pts.stable[i] !== stable) run.push(point);
          flush();
          run = [];
          stable = pts.stable[i];
        }
        run.push(point);
      }
      flush();
    });
  }
  legend($("turns-legend"), fams.map((f, k) => [`${f.label} (handlebar ${f.handlebar}), thick: stable`, palette[k % 6], false]));
}

async function runSweep() {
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

// ---------------------------------------------------------------- files, links, pinning

function save(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function eigCsv() {
  const e = state.eig;
  const lines = ["speed,eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im,mode1,mode2,mode3,mode4"];
  e.speeds.forEach((v, i) => lines.push([v, ...e.eigenvalues[i].flat(), ...e.modes[i]].join(",")));
  return `${lines.join("\n")}\n`;
}

function wire() {
  $("preset").addEventListener("change", (ev) => load(ev.target.value, { from: "preset" }));
  $("upload").addEventListener("change", async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    const text = await file.text();
    load({ file: { name: file.name, text } }, { from: "upload" });
    ev.target.value = "";
  });
  $("download-toml").addEventListener("click", () => {
    const text = state.info.design_toml && $("download-design").checked ? state.info.design_toml : state.info.toml;
    save(new Blob([text], { type: "application/toml" }), `${state.info.label}.toml`);
  });
  $("download-json").addEventListener("click", () => {
    save(new Blob([`${JSON.stringify(state.info.bicycle, null, 2)}\n`], { type: "application/json" }), `${state.info.label}.json`);
  });
  $("download-eig-csv").addEventListener("click", () => save(new Blob([eigCsv()], { type: "text/csv" }), `${state.info.label}-eigenvalues.csv`));
  $("download-eig-json").addEventListener("click", () => save(new Blob([JSON.stringify(state.eig)], { type: "application/json" }), `${state.info.label}-eigenvalues.json`));
  $("share").addEventListener("click", async () => {
    const url = location.href;
    $("share-url").value = url;
    $("share-url").hidden = false;
    try { await navigator.clipboard.writeText(url); } catch (e) { /* the box shows it */ }
  });
  $("pin").addEventListener("click", () => {
    state.pinned = state.pinned ? null : { eig: state.eig, info: state.info, response: state.response, label: state.info.label };
    $("pin").textContent = state.pinned ? "unpin reference" : "pin as reference";
    drawEig();
    drawSideView();
    if (state.response) drawBode();
  });
  $("ellipses").addEventListener("change", drawSideView);
  $("speeds").addEventListener("change", () => load(state.spec, { from: "speeds" }));
  $("mode-speed").addEventListener("input", () => refreshResponse());
  $("sim-run").addEventListener("click", runSim);
  $("sim-mcap").addEventListener("click", downloadMcap);
  $("turns-run").addEventListener("click", runTurns);
  $("sweep-run").addEventListener("click", runSweep);
  window.addEventListener("resize", () => {
    if (state.eig) drawEig();
    if (state.info) drawSideView();
    if (state.response) { drawModes(); drawBode(); }
  });
}

async function main() {
  const presets = await fetch("/api/presets").then((r) => r.json());
  state.units = presets.parameter_units;
  state.designUnits = presets.design_units;
  state.limits = presets.limits;
  buildControls(presets);
  const sweepKey = $("sweep-key");
  for (const key of [...presets.design_keys, ...presets.parameter_keys]) {
    const o = document.createElement("option");
    o.value = key;
    o.textContent = key;
    sweepKey.appendChild(o);
  }
  wire();
  // A shared link names its bicycle in the fragment.
  let spec = presets.default;
  const match = location.hash.match(/^#bicycle=(.*)$/);
  if (match) {
    try { spec = JSON.parse(decodeURIComponent(match[1])); } catch (e) { say("message", "the link's bicycle cannot be read"); }
  }
  await load(spec);
  document.body.dataset.ready = "true";
}

main().catch((e) => say("message", `the page could not start: ${e.message}`));
