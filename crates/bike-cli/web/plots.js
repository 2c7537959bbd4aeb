// Hand-written SVG plots: axes with ticks and labels, lines, bands, markers, text.
// No library: a chart is a function of its data, redrawn whole on every update.

const SVG = "http://www.w3.org/2000/svg";

/** Create an SVG element with attributes. */
export function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

/** Round ticks covering [lo, hi], about n of them. */
export function ticks(lo, hi, n = 6) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / n;
  const base = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * base).find((s) => s >= raw);
  const out = [];
  for (let k = Math.ceil(lo / step); k * step <= hi + 1e-9 * step; k++) out.push(k * step);
  return out;
}

function fmt(x) {
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1e4 || a < 1e-3) return x.toExponential(1);
  return String(Number(x.toPrecision(6)));
}

// Each plot's size in CSS pixels, measured once it is laid out and then kept: reading
// clientWidth on every redraw would force a layout of the whole page per slider move. The
// viewBox scales the drawing if the page is resized later.
const sizes = new WeakMap();

/** The `[width, height]` a chart in `svg` is drawn for. */
export function size(svg) {
  const known = sizes.get(svg);
  if (known) return known;
  const measured = [svg.clientWidth, svg.clientHeight];
  if (measured[0] > 0 && measured[1] > 0) {
    sizes.set(svg, measured);
    return measured;
  }
  return [Number(svg.getAttribute("width")) || 480, Number(svg.getAttribute("height")) || 300];
}

/**
 * A chart in `svg` (emptied): `x`, `y` ranges, axis labels with units, optional log x.
 * Returns drawing functions in data coordinates.
 */
export function chart(svg, { x, y, xLabel, yLabel, logX = false, title = null }) {
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  const [width, height] = size(svg);
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  const m = { left: 62, right: 12, top: title ? 26 : 12, bottom: 44 };
  const w = width - m.left - m.right;
  const h = height - m.top - m.bottom;
  const tx = logX ? (v) => Math.log10(v) : (v) => v;
  const [x0, x1] = [tx(x[0]), tx(x[1])];
  const sx = (v) => m.left + ((tx(v) - x0) / (x1 - x0 || 1)) * w;
  const sy = (v) => m.top + h - ((v - y[0]) / (y[1] - y[0] || 1)) * h;
  const plot = el("g", { class: "plot" }, svg);
  const clipId = `clip-${svg.id}`;
  const defs = el("defs", {}, svg);
  const clip = el("clipPath", { id: clipId }, defs);
  el("rect", { x: m.left, y: m.top, width: w, height: h }, clip);
  const data = el("g", { "clip-path": `url(#${clipId})` }, svg);
  el("rect", { x: m.left, y: m.top, width: w, height: h, class: "frame" }, plot);
  // Ticks and grid.
  const xt = logX
    ? ticks(x0, x1, 5).filter((k) => Number.isInteger(k)).map((k) => Math.pow(10, k))
    : ticks(x[0], x[1]);
  for (const t of xt) {
    el("line", { x1: sx(t), x2: sx(t), y1: m.top, y2: m.top + h, class: "grid" }, plot);
    el("text", { x: sx(t), y: m.top + h + 16, class: "tick", "text-anchor": "middle" }, plot)
      .textContent = fmt(t);
  }
  for (const t of ticks(y[0], y[1], 5)) {
    el("line", { x1: m.left, x2: m.left + w, y1: sy(t), y2: sy(t), class: "grid" }, plot);
    el("text", { x: m.left - 6, y: sy(t) + 4, class: "tick", "text-anchor": "end" }, plot)
      .textContent = fmt(t);
  }
  el("text", { x: m.left + w / 2, y: height - 8, class: "label", "text-anchor": "middle" }, plot)
    .textContent = xLabel;
  el("text", {
    x: 14, y: m.top + h / 2, class: "label", "text-anchor": "middle",
    transform: `rotate(-90 14 ${m.top + h / 2})`,
  }, plot).textContent = yLabel;
  if (title) {
    el("text", { x: m.left, y: 16, class: "title" }, plot).textContent = title;
  }
  // Points to an SVG points list, at 0.1 px (a plain loop: this runs for every point of every
  // line on each slider move).
  const path = (points) => {
    let out = "";
    for (const [a, b] of points) {
      if (!Number.isFinite(a) || !Number.isFinite(b) || (logX && a <= 0)) continue;
      if (out) out += " ";
      out += `${Math.round(sx(a) * 10) / 10},${Math.round(sy(b) * 10) / 10}`;
    }
    return out;
  };
  return {
    sx, sy, svg, data,
    /**
     * A polyline through [x, y] points; NaN breaks it. It is cut where it leaves the plot
     * area and starts again where it comes back (Liang–Barsky on each segment, in pixels), so
     * nothing is drawn outside the axes and no point is far off the page.
     */
    line(points, { color = "#1f77b4", width = 2, dash = null, opacity = 1, cls = "" } = {}) {
      let run = "";
      let count = 0;
      const flush = () => {
        if (count > 1) {
          const a = { points: run, fill: "none", stroke: color, "stroke-width": width, opacity, class: cls };
          if (dash) a["stroke-dasharray"] = dash;
          el("polyline", a, data);
        }
        run = "";
        count = 0;
      };
      const put = (px, py) => {
        if (run) run += " ";
        run += `${Math.round(px * 10) / 10},${Math.round(py * 10) / 10}`;
        count += 1;
      };
      const [left, right, top, bottom] = [m.left, m.left + w, m.top, m.top + h];
      let last = null;
      for (const [a, b] of points) {
        if (!Number.isFinite(a) || !Number.isFinite(b) || (logX && a <= 0)) {
          flush();
          last = null;
          continue;
        }
        const p = [sx(a), sy(b)];
        if (!last) {
          if (p[0] >= left && p[0] <= right && p[1] >= top && p[1] <= bottom) put(p[0], p[1]);
          last = p;
          continue;
        }
        const seg = clipSegment(last, p, left, right, top, bottom);
        if (!seg) {
          flush();
        } else {
          if (seg.entered) {
            flush();
            put(seg.from[0], seg.from[1]);
          }
          put(seg.to[0], seg.to[1]);
          if (seg.left) flush();
        }
        last = p;
      }
      flush();
    },
    /** A filled polygon through [x, y] points. */
    polygon(points, { color = "#bee4be", opacity = 1, cls = "" } = {}) {
      el("polygon", { points: path(points), fill: color, opacity, class: cls }, data);
    },
    /** A vertical band from x = a to x = b. */
    band(a, b, { color = "#bee4be", opacity = 0.7, cls = "band" } = {}) {
      el("rect", {
        x: Math.min(sx(a), sx(b)), y: m.top, width: Math.abs(sx(b) - sx(a)), height: h,
        fill: color, opacity, class: cls,
      }, data);
    },
    /** A vertical line at x. */
    vline(v, { color = "#000", dash = "4 3", width = 1 } = {}) {
      el("line", { x1: sx(v), x2: sx(v), y1: m.top, y2: m.top + h, stroke: color, "stroke-dasharray": dash, "stroke-width": width }, data);
    },
    /** A horizontal line at y. */
    hline(v, { color = "#000", width = 1 } = {}) {
      el("line", { x1: m.left, x2: m.left + w, y1: sy(v), y2: sy(v), stroke: color, "stroke-width": width }, data);
    },
    /** A circle of data radius r (x and y scales equal where this is used). */
    circle([cx, cz], r, { stroke = "#333", fill = "none", width = 2, opacity = 1 } = {}) {
      el("ellipse", {
        cx: sx(cx), cy: sy(cz), rx: Math.abs(sx(cx + r) - sx(cx)), ry: Math.abs(sy(cz + r) - sy(cz)),
        stroke, fill, "stroke-width": width, opacity,
      }, data);
    },
    /** An ellipse with data semi-axes [a, b], turned by `angle` (rad, counterclockwise). */
    ellipse([cx, cz], [a, b], angle, { stroke = "#888", fill = "none", opacity = 1 } = {}) {
      const px = Math.abs(sx(cx + 1) - sx(cx));
      el("ellipse", {
        cx: sx(cx), cy: sy(cz), rx: a * px, ry: b * px, stroke, fill, opacity,
        transform: `rotate(${(-angle * 180) / Math.PI} ${sx(cx)} ${sy(cz)})`,
      }, data);
    },
    /** A marker dot. */
    dot([px, py], { color = "#000", r = 4, label = null } = {}) {
      el("circle", { cx: sx(px), cy: sy(py), r, fill: color }, data);
      if (label) el("text", { x: sx(px) + 6, y: sy(py) - 6, class: "note" }, data).textContent = label;
    },
    /** Text at a data point. */
    text([px, py], s, { cls = "note", anchor = "start" } = {}) {
      el("text", { x: sx(px), y: sy(py), class: cls, "text-anchor": anchor }, data).textContent = s;
    },
  };
}

/**
 * The part of the segment p → q inside the rectangle [left, right] × [top, bottom]
 * (Liang–Barsky): `from` and `to`, with `entered` when p is outside (the segment comes in)
 * and `left` when q is outside (it goes out); null when no part is inside.
 */
function clipSegment(p, q, left, right, top, bottom) {
  const dx = q[0] - p[0];
  const dy = q[1] - p[1];
  let t0 = 0;
  let t1 = 1;
  for (const [den, num] of [[-dx, p[0] - left], [dx, right - p[0]], [-dy, p[1] - top], [dy, bottom - p[1]]]) {
    if (den === 0) {
      if (num < 0) return null;
    } else {
      const t = num / den;
      if (den < 0) t0 = Math.max(t0, t); else t1 = Math.min(t1, t);
    }
  }
  if (t0 > t1) return null;
  return {
    from: [p[0] + t0 * dx, p[1] + t0 * dy], to: [p[0] + t1 * dx, p[1] + t1 * dy],
    entered: t0 > 0, left: t1 < 1,
  };
}

/**
 * A legend of [label, color, dashed, filled] entries under or beside a chart (`filled`: a
 * translucent box, for a band).
 */
export function legend(div, entries) {
  div.innerHTML = "";
  for (const [label, color, dashed, filled = false] of entries) {
    const item = document.createElement("span");
    item.className = "key";
    const swatch = document.createElement("i");
    if (filled) {
      swatch.style.height = "10px";
      swatch.style.background = color;
      swatch.style.opacity = "0.35";
    } else {
      swatch.style.borderTop = `3px ${dashed ? "dashed" : "solid"} ${color}`;
    }
    item.appendChild(swatch);
    item.appendChild(document.createTextNode(label));
    div.appendChild(item);
  }
}

/** Extent [lo, hi] of finite values, padded. */
export function extent(values, pad = 0.05) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (Number.isFinite(v)) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi === lo) return [lo - 1, hi + 1];
  const d = (hi - lo) * pad;
  return [lo - d, hi + d];
}
