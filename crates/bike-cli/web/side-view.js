// The side view of the bicycle to scale, with the pinned reference faint behind it.

import { chart, size } from "./plots.js";
import { $, REFERENCE, state } from "./state.js";

export function drawSideView() {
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
