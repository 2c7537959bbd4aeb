// The design explorer: a bicycle's design on the left, its analyses on the right, every
// number from the server's JSON API (the `bike` command's analyses). This file loads a
// bicycle and wires the page; state.js holds what the panels share, one module draws each
// panel (design.js, eigen.js, uncertainty.js, side-view.js, response.js, simulation.js,
// turns.js, sweep.js) and plots.js the charts.

import { buildControls, showBicycle } from "./design.js";
import { drawEig, eigCsv } from "./eigen.js";
import { drawBode, drawModes, refreshResponse } from "./response.js";
import { drawSideView } from "./side-view.js";
import { downloadMcap, runSim } from "./simulation.js";
import { $, api, save, say, state } from "./state.js";
import { runSweep } from "./sweep.js";
import { runTurns } from "./turns.js";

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
  // Canonical form for later requests: the design's fields, or the benchmark keys; a
  // bicycle with an uncertainty keeps its file, which the benchmark keys would lose.
  if (state.eig.method) {
    state.spec = spec;
  } else if (info.design) {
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

// The bicycles (their request form) known to carry an uncertainty: their eigenvalues are
// asked with the budget at once. Others learn it from their first answer, which then has
// the σ but not the budget (asking for a budget of a bicycle without an uncertainty is
// refused), and are asked again.
const uncertain = new Set();

async function refreshEig(spec, timing) {
  const sent = performance.now();
  const request = { bicycle: spec, speeds: $("speeds").value };
  const key = JSON.stringify(spec);
  let eig = await api("/api/eig", uncertain.has(key) ? { ...request, budget: true } : request);
  if (eig.method && !eig.budget) {
    uncertain.add(key);
    eig = await api("/api/eig", { ...request, budget: true });
  }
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

/** A change of the bicycle from the design panel: sliders coalesce, edits load at once. */
function reload(spec, from, slider) {
  if (slider) scheduleLoad(spec, from);
  else load(spec, { from });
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
  buildControls(presets, reload);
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
