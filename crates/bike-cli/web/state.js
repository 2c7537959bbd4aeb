// The page's shared state and its requests: the bicycle as a request names it, the last
// valid answers, the pinned reference, the measured slider-to-plot times; the API call, the
// error lines and file downloads. Every panel module reads and writes this state.

export const COLORS = {
  weave: "#1f77b4", capsize: "#d62728", caster: "#2ca02c",
  "capsize-caster": "#9467bd", "weave-capsize": "#ff7f0e", "weave-caster": "#8c564b",
};
export const REFERENCE = "#b0b0b0";
export const $ = (id) => document.getElementById(id);

export const state = {
  spec: "benchmark", design: null, info: null, eig: null, response: null,
  sim: null, turns: null, sweep: null, pinned: null, units: {}, designUnits: {}, limits: {},
};
window.bikeTimings = [];
// The same, in parts: [waiting for the load before, request and JSON, redraw] in ms.
window.bikeTimingParts = [];
window.bikeState = state;

let inFlight = 0;
function busy(delta) {
  inFlight += delta;
  $("busy").hidden = inFlight === 0;
}

const controllers = {};
/** POST to the API; a newer request of the same `slot` aborts the older one. */
export async function api(path, body, slot = path) {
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

export function say(id, message) {
  const e = $(id);
  e.textContent = message || "";
  e.hidden = !message;
}

export function save(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
