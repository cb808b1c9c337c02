// Z view (canvas 2D): depth against time over the last 60 s of the scenario clock, depth down.
// Series: sensed depth (nav/state), true depth (sim/state), the depth set point
// (control/setpoint, while its depth axis is active) and the bottom under the vehicle (world).

import { fitCanvas } from "../util.js";
import { XY_COLORS } from "./xy.js";

const WINDOW_S = 60;
const MAX_RATE_HZ = 20; // the view scrolls: it redraws at this rate while the clock runs

export const Z_SERIES = [
  { key: "navDepth", label: "sensed (nav/state)", color: XY_COLORS.sensed, width: 1.8 },
  { key: "trueDepth", label: "true (sim/state)", color: XY_COLORS.truth, width: 1.2 },
  { key: "setpointDepth", label: "set point", color: "#ff6bd6", width: 1.5, step: true },
  { key: "bottom", label: "bottom", color: "#b08a5a", width: 1.2 },
];

export class ZView {
  constructor(canvas, state) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.state = state; // state.series: {navDepth, trueDepth, setpointDepth, bottom} Series
    this.lastDrawn = null;
    this.lastRenderMs = -Infinity;
  }

  render() {
    const size = fitCanvas(this.canvas);
    const now = this.state.nowS(); // newest scenario time seen [s]
    if (now === null) return false;
    // the view scrolls with the clock: redraw at most MAX_RATE_HZ and only when something moved
    const stamp = `${size.w}x${size.h}:${now.toFixed(2)}`;
    if (!size.changed && stamp === this.lastDrawn) return false;
    const wall = performance.now();
    if (!size.changed && wall - this.lastRenderMs < 1000 / MAX_RATE_HZ) return false;
    this.lastRenderMs = wall;
    this.lastDrawn = stamp;

    const g = this.ctx;
    const { w, h, dpr } = size;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#0a1119";
    g.fillRect(0, 0, w, h);
    const left = 46;
    const right = w - 10;
    const top = 10;
    const bottom = h - 22;
    const t1 = now;
    const t0 = now - WINDOW_S;

    // depth range: 0 .. the deepest value shown (at least 5 m), a little above the surface
    let dMax = 5;
    let dMin = -0.5;
    for (const s of Z_SERIES) {
      this.state.series[s.key].forEach((t, v) => {
        if (Number.isFinite(v)) {
          if (v + 0.5 > dMax) dMax = v + 0.5;
          if (v - 0.3 < dMin) dMin = v - 0.3;
        }
      }, t0);
    }
    dMax = Math.ceil(dMax);
    const X = (t) => left + ((t - t0) / WINDOW_S) * (right - left);
    const Y = (d) => top + ((d - dMin) / (dMax - dMin)) * (bottom - top);

    // grid
    g.font = "11px system-ui, sans-serif";
    g.lineWidth = 1;
    const dStep = dMax - dMin > 20 ? 5 : dMax - dMin > 8 ? 2 : 1;
    for (let d = Math.ceil(dMin); d <= dMax; d += dStep) {
      g.strokeStyle = d === 0 ? "#5d7d9c" : "#1f2c3a";
      g.beginPath();
      g.moveTo(left, Y(d));
      g.lineTo(right, Y(d));
      g.stroke();
      g.fillStyle = "#8797a8";
      g.fillText(`${d} m`, 4, Y(d) + 4);
    }
    for (let t = Math.ceil(t0 / 10) * 10; t <= t1; t += 10) {
      g.strokeStyle = "#1f2c3a";
      g.beginPath();
      g.moveTo(X(t), top);
      g.lineTo(X(t), bottom);
      g.stroke();
      g.fillStyle = "#8797a8";
      g.fillText(`${t.toFixed(0)} s`, X(t) - 10, h - 6);
    }

    g.save();
    g.beginPath();
    g.rect(left, top, right - left, bottom - top);
    g.clip();
    for (const s of Z_SERIES) {
      g.strokeStyle = s.color;
      g.lineWidth = s.width;
      g.beginPath();
      let pen = false;
      let lastY = null;
      this.state.series[s.key].forEach((t, v) => {
        if (!Number.isFinite(v)) {
          pen = false;
          return;
        }
        const x = X(t);
        const y = Y(v);
        if (!pen) g.moveTo(x, y);
        else if (s.step && lastY !== null) g.lineTo(x, lastY), g.lineTo(x, y);
        else g.lineTo(x, y);
        pen = true;
        lastY = y;
      }, t0 - 1);
      if (s.step && pen) g.lineTo(right, lastY);
      g.stroke();
    }
    g.restore();

    // legend, on as many lines as the width needs
    let lx = left + 8;
    let ly = top + 6;
    for (const s of Z_SERIES) {
      const width = g.measureText(s.label).width + 32;
      if (lx + width > right && lx > left + 8) {
        lx = left + 8;
        ly += 14;
      }
      g.fillStyle = s.color;
      g.fillRect(lx, ly, 12, 3);
      g.fillStyle = "#c8d3de";
      g.fillText(s.label, lx + 16, ly + 5);
      lx += width;
    }
    return true;
  }
}
