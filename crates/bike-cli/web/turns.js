// The hands-free steady-turn families, stable parts thick.

import { chart, legend } from "./plots.js";
import { $, api, say, state } from "./state.js";

export async function runTurns() {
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
