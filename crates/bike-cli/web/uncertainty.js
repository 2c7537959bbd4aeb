// The uncertainty budget of a bicycle with an uncertainty (a bench measurement file, a file
// with +/-): each measurement's share of the first-order variance of the weave and capsize
// speeds, as horizontal bars, the largest ten named and the rest in one grey bar.

import { el, size, ticks } from "./plots.js";
import { $, COLORS, state } from "./state.js";

/** Bars named one by one; the others are summed into one. */
export const TOP = 10;

export function drawBudget() {
  const budget = state.eig && state.eig.budget;
  $("budget-card").hidden = !budget;
  if (!budget) return;
  bars($("budget-weave"), "weave speed", budget.weave_speed, COLORS.weave);
  bars($("budget-capsize"), "capsize speed", budget.capsize_speed, COLORS.capsize);
}

/** `entries` ([{measurement, share}], largest first, shares summing to 1) as bars in `svg`. */
function bars(svg, what, entries, color) {
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  const [width, height] = size(svg);
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  const m = { left: 80, right: 56, top: 24, bottom: 36 };
  if (!entries.length) {
    el("text", { x: width / 2, y: height / 2, class: "note", "text-anchor": "middle" }, svg)
      .textContent = `no ${what} in range`;
    return;
  }
  const rows = entries.slice(0, TOP).map((e) => ({ ...e, rest: false }));
  if (entries.length > TOP) {
    const others = entries.slice(TOP);
    rows.push({
      measurement: `${others.length} others`, share: others.reduce((a, e) => a + e.share, 0), rest: true,
    });
  }
  const w = width - m.left - m.right;
  const h = height - m.top - m.bottom;
  const most = Math.max(...rows.map((r) => r.share)) * 100;
  const xt = ticks(0, most, 4);
  const top = Math.max(most, xt[xt.length - 1]);
  const sx = (v) => m.left + (v / top) * w;
  const step = h / rows.length;
  el("text", { x: m.left, y: 15, class: "title" }, svg).textContent = entries.length > TOP
    ? `${what}: the ${TOP} largest of ${entries.length} measurements`
    : `${what}: all ${entries.length} measurements`;
  for (const t of xt) {
    el("line", { x1: sx(t), x2: sx(t), y1: m.top, y2: m.top + h, class: "grid" }, svg);
    el("text", { x: sx(t), y: m.top + h + 14, class: "tick", "text-anchor": "middle" }, svg)
      .textContent = String(t);
  }
  el("text", { x: m.left + w / 2, y: height - 6, class: "label", "text-anchor": "middle" }, svg)
    .textContent = "share of the variance [%]";
  rows.forEach((r, i) => {
    const y = m.top + i * step;
    const percent = r.share * 100;
    el("rect", {
      x: m.left, y: y + step * 0.15, width: Math.max(0.5, sx(percent) - m.left), height: step * 0.7,
      fill: r.rest ? "#b0b0b0" : color, class: r.rest ? "budget-bar budget-rest" : "budget-bar",
      "data-measurement": r.measurement, "data-share": r.share,
    }, svg);
    el("text", { x: m.left - 6, y: y + step / 2 + 4, class: "tick", "text-anchor": "end" }, svg)
      .textContent = r.measurement;
    el("text", { x: sx(percent) + 4, y: y + step / 2 + 4, class: "tick budget-share" }, svg)
      .textContent = `${percent.toFixed(1)} %`;
  });
  el("line", { x1: m.left, x2: m.left, y1: m.top, y2: m.top + h, stroke: "#999" }, svg);
}
