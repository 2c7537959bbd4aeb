// The design panel: the bicycle's name, warnings and notes, its geometric sliders or its 26
// parameters, the whole bicycle and front assembly, and the side view.

import { drawSideView } from "./side-view.js";
import { $, say, state } from "./state.js";

/** The request form of the bicycle after a change of one geometric name. */
function withSet(key, value) {
  const design = { ...state.design };
  delete design.trail;
  return { base: "road-bike", design, set: { [key]: value } };
}

export function showBicycle() {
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

/**
 * The preset menu, the geometric sliders and the parameter table; a change asks
 * `reload(spec, from, slider)` for the bicycle (a slider's moves coalesce).
 */
export function buildControls(presets, reload) {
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
        reload(withSet(key, value), key, true);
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
      reload(p, key, false);
    });
  }
}
