// XY plane view (canvas 2D): north up, east right. Layers, bottom to top: the world's bathymetry
// and its contour lines every metre of depth (cached in an offscreen canvas per view transform),
// the local map (map/local), the plan's waypoints, the true (sim/state) and sensed (nav/state)
// trajectories, the sonar beams and their hits, the vehicle at its nav/state pose (and its true
// pose, outlined). Drag pans, the wheel zooms about the pointer, double-click fits the world.
//
// Transform (CSS pixels of the canvas, origin top-left):
//   px = w/2 + (y - centre.y) * scale,  py = h/2 - (x - centre.x) * scale

import { fitCanvas, clamp, rad } from "../util.js";
import { depthColor } from "../world.js";
import { TOPICS } from "../contract.js";
import { drawFixes, drawFleet, drawName } from "./xy_fleet.js";

// GARBI seen from above in {G} (x forward, y starboard) [m]: 1.3 m long, 0.7 m wide, a pointed bow.
const HULL_G = [
  [0.65, 0],
  [0.4, 0.35],
  [-0.65, 0.35],
  [-0.65, -0.35],
  [0.4, -0.35],
];
const MAX_RATE_HZ = 30; // redraws at most this often (sim/state alone comes at 50 Hz)
const MIN_HULL_PX = 18; // the symbol's length on screen at least, so the vehicle is visible zoomed out

export const XY_COLORS = {
  sensed: "#ffb000",
  truth: "#3ee0d0",
  vehicle: "#ffd23f",
  hit: "#ff4d6d",
  waypoint: "#d58cff",
  other: "#8fb8ff", // a fleet's other vehicles
  otherTruth: "rgba(62,224,208,0.45)",
};

export class XYView {
  constructor(canvas, state) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.state = state; // shared console state (world, tracks, store, sonar, ...)
    this.center = { x: 0, y: 0 };
    this.scale = 4; // px per m
    this.follow = false;
    this.fitted = false;
    this.size = { w: 1, h: 1, dpr: 1 };
    this.layers = { bathymetry: true, contours: true, localMap: true, sensed: true, truth: true, sonar: true, plan: true };
    this.dirty = true;
    this.lastRenderMs = -Infinity;
    this.cache = null; // {key, canvas}: bathymetry + contours at the current transform
    this.bathymetry = null; // an offscreen canvas, one pixel per world cell
    this.contourSets = null;
    this.mapCanvas = null; // map/local as an image, one pixel per cell
    this.mapMeta = null;
    this.vehicleDrawn = null; // {x, y, px, py, heading_deg}: where the vehicle was last drawn
    this.hits = new Float64Array(2 * 600); // recent sonar hits in {E}, a ring
    this.hitCount = 0;
    this.hitNext = 0;
    this.attachInput();
  }

  setWorld(world) {
    this.contourSets = null;
    this.bathymetry = null;
    this.cache = null;
    if (world) {
      this.contourSets = world.contours(world.levels(1));
      const img = document.createElement("canvas");
      img.width = world.cols;
      img.height = world.rows;
      const g = img.getContext("2d");
      const data = g.createImageData(world.cols, world.rows);
      for (let i = 0; i < world.depths.length; i++) {
        const [r, gg, b] = depthColor(world.depths[i], world.maxDepth);
        data.data[4 * i] = r;
        data.data[4 * i + 1] = gg;
        data.data[4 * i + 2] = b;
        data.data[4 * i + 3] = 255;
      }
      g.putImageData(data, 0, 0);
      this.bathymetry = img;
    }
    this.fitted = false;
    this.dirty = true;
  }

  setLocalMap(map) {
    const nx = map.size_x;
    const ny = map.size_y;
    const occ = map.occupancy;
    if (!nx || !ny || !occ || occ.length < nx * ny) return;
    if (!this.mapCanvas || this.mapCanvas.width !== ny || this.mapCanvas.height !== nx) {
      this.mapCanvas = document.createElement("canvas");
      this.mapCanvas.width = ny; // columns: j along y (east)
      this.mapCanvas.height = nx; // rows: i along x (north), flipped so north is up
    }
    const g = this.mapCanvas.getContext("2d");
    const img = g.createImageData(ny, nx);
    const px = img.data;
    for (let i = 0; i < nx; i++) {
      const row = nx - 1 - i;
      for (let j = 0; j < ny; j++) {
        const v = occ[i * ny + j];
        const k = 4 * (row * ny + j);
        if (v === 255) continue; // unknown: transparent
        if (v >= 50) {
          px[k] = 255; px[k + 1] = 60; px[k + 2] = 60; px[k + 3] = Math.round(90 + 1.6 * v);
        } else {
          px[k] = 200; px[k + 1] = 230; px[k + 2] = 255; px[k + 3] = Math.round(40 - 0.6 * v);
        }
      }
    }
    g.putImageData(img, 0, 0);
    this.mapMeta = { res: map.resolution_m, ox: map.origin_x_m, oy: map.origin_y_m, nx, ny };
    this.dirty = true;
  }

  clearHits() {
    this.hitCount = 0;
    this.hitNext = 0;
    this.dirty = true;
  }

  addHit(x, y) {
    this.hits[2 * this.hitNext] = x;
    this.hits[2 * this.hitNext + 1] = y;
    this.hitNext = (this.hitNext + 1) % (this.hits.length / 2);
    this.hitCount = Math.min(this.hitCount + 1, this.hits.length / 2);
  }

  // {E} -> canvas CSS pixels
  toCanvas(x, y) {
    return [this.size.w / 2 + (y - this.center.y) * this.scale, this.size.h / 2 - (x - this.center.x) * this.scale];
  }

  // canvas CSS pixels -> {E}
  toWorld(px, py) {
    return [this.center.x - (py - this.size.h / 2) / this.scale, this.center.y + (px - this.size.w / 2) / this.scale];
  }

  fit() {
    const world = this.state.world;
    const { w, h } = this.size;
    if (world) {
      this.center = { x: (world.xMin + world.xMax) / 2, y: (world.yMin + world.yMax) / 2 };
      this.scale = 0.95 * Math.min(w / (world.yMax - world.yMin), h / (world.xMax - world.xMin));
    } else {
      const nav = this.state.store.latest[TOPICS.navState];
      this.center = nav ? { x: nav.x_m, y: nav.y_m } : { x: 0, y: 0 };
      this.scale = Math.min(w, h) / 60;
    }
    this.fitted = true;
    this.dirty = true;
  }

  attachInput() {
    const c = this.canvas;
    let drag = null;
    c.addEventListener("pointerdown", (e) => {
      drag = { x: e.clientX, y: e.clientY, center: { ...this.center } };
      c.setPointerCapture(e.pointerId);
    });
    c.addEventListener("pointermove", (e) => {
      const r = c.getBoundingClientRect();
      const [x, y] = this.toWorld(e.clientX - r.left, e.clientY - r.top);
      const cursor = document.getElementById("xy-cursor");
      if (cursor) cursor.textContent = `x ${x.toFixed(1)} m  y ${y.toFixed(1)} m`;
      if (!drag) return;
      this.center = {
        x: drag.center.x + (e.clientY - drag.y) / this.scale,
        y: drag.center.y - (e.clientX - drag.x) / this.scale,
      };
      if (this.follow) this.setFollow(false);
      this.dirty = true;
    });
    const end = () => {
      drag = null;
    };
    c.addEventListener("pointerup", end);
    c.addEventListener("pointercancel", end);
    c.addEventListener("dblclick", () => this.fit());
    c.addEventListener(
      "wheel",
      (e) => {
        e.preventDefault();
        const r = c.getBoundingClientRect();
        const px = e.clientX - r.left;
        const py = e.clientY - r.top;
        const [x, y] = this.toWorld(px, py);
        this.scale = clamp(this.scale * Math.exp(-e.deltaY * 0.0015), 0.5, 400);
        // keep the point under the pointer where it is
        this.center = { x: x + (py - this.size.h / 2) / this.scale, y: y - (px - this.size.w / 2) / this.scale };
        this.dirty = true;
      },
      { passive: false },
    );
  }

  setFollow(on) {
    this.follow = on;
    const box = document.getElementById("xy-follow");
    if (box) box.checked = on;
    this.dirty = true;
  }

  render() {
    const size = fitCanvas(this.canvas);
    if (size.changed) this.dirty = true;
    this.size = size;
    if (!this.fitted && size.w > 10) this.fit();
    const nav = this.state.store.latest[TOPICS.navState];
    if (this.follow && nav) {
      if (this.center.x !== nav.x_m || this.center.y !== nav.y_m) this.dirty = true;
      this.center = { x: nav.x_m, y: nav.y_m };
    }
    if (!this.dirty) return false;
    const now = performance.now();
    if (now - this.lastRenderMs < 1000 / MAX_RATE_HZ) return false;
    this.lastRenderMs = now;
    this.dirty = false;

    const g = this.ctx;
    g.setTransform(size.dpr, 0, 0, size.dpr, 0, 0);
    g.fillStyle = "#0a1119";
    g.fillRect(0, 0, size.w, size.h);
    this.drawBackground(g);
    if (this.layers.localMap) this.drawLocalMap(g);
    this.drawGrid(g);
    if (this.layers.plan) this.drawPlan(g);
    drawFleet(this, g);
    if (this.layers.truth) this.drawTrack(g, this.state.truthTrack, XY_COLORS.truth);
    if (this.layers.sensed) this.drawTrack(g, this.state.navTrack, XY_COLORS.sensed);
    if (this.layers.sonar) this.drawSonar(g, nav);
    const sim = this.state.store.latest[TOPICS.simState];
    if (sim && this.layers.truth) {
      this.drawHull(g, sim.position_E_m.x, sim.position_E_m.y, sim.orientation.yaw_rad, null, XY_COLORS.truth);
    }
    if (nav) {
      const [px, py] = this.drawHull(g, nav.x_m, nav.y_m, rad(nav.heading_deg), XY_COLORS.vehicle, "#111");
      this.vehicleDrawn = { x: nav.x_m, y: nav.y_m, heading_deg: nav.heading_deg, px, py };
      if (this.state.fleet.size > 0) drawName(g, px, py, this.state.conn.vehicle, XY_COLORS.vehicle);
    } else {
      this.vehicleDrawn = null;
    }
    drawFixes(this, g);
    this.drawLegend(g);
    return true;
  }

  // Bathymetry and contours, rendered into an offscreen canvas twice the view's size about a
  // centre and re-rendered only when the scale or the size changes or the view has moved beyond
  // that margin (following the vehicle only shifts the image).
  drawBackground(g) {
    const world = this.state.world;
    if (!world) return;
    const { w, h, dpr } = this.size;
    const key = `${w}x${h}@${dpr}:${this.scale}:${this.layers.bathymetry}${this.layers.contours}`;
    let cache = this.cache;
    const shift = (c) => [(this.center.y - c.y) * this.scale, (c.x - this.center.x) * this.scale];
    if (cache && cache.key === key) {
      const [dx, dy] = shift(cache.center);
      if (Math.abs(dx) > w / 2 || Math.abs(dy) > h / 2) cache = null;
    } else {
      cache = null;
    }
    if (!cache) {
      const off = this.cache?.canvas ?? document.createElement("canvas");
      const W = 2 * w;
      const H = 2 * h;
      off.width = Math.round(W * dpr);
      off.height = Math.round(H * dpr);
      const o = off.getContext("2d");
      o.setTransform(dpr, 0, 0, dpr, 0, 0);
      o.clearRect(0, 0, W, H);
      const centre = { ...this.center };
      const at = (x, y) => [W / 2 + (y - centre.y) * this.scale, H / 2 - (x - centre.x) * this.scale];
      if (this.layers.bathymetry && this.bathymetry) {
        const [left, top] = at(world.xMax, world.yMin);
        o.imageSmoothingEnabled = this.scale < 2 / world.res;
        o.drawImage(this.bathymetry, left, top, world.cols * world.res * this.scale, world.rows * world.res * this.scale);
      }
      if (this.layers.contours && this.contourSets) {
        for (const { level, segments } of this.contourSets) {
          o.beginPath();
          for (let i = 0; i < segments.length; i += 4) {
            const [ax, ay] = at(segments[i], segments[i + 1]);
            const [bx, by] = at(segments[i + 2], segments[i + 3]);
            o.moveTo(ax, ay);
            o.lineTo(bx, by);
          }
          if (level === 0) {
            o.strokeStyle = "#e8e2c8";
            o.lineWidth = 1.6;
          } else {
            o.strokeStyle = level % 5 === 0 ? "rgba(170,210,255,0.75)" : "rgba(140,185,230,0.38)";
            o.lineWidth = level % 5 === 0 ? 1.1 : 0.7;
          }
          o.stroke();
        }
      }
      cache = { key, canvas: off, center: centre };
      this.cache = cache;
    }
    const [dx, dy] = shift(cache.center);
    g.drawImage(cache.canvas, -w / 2 - dx, -h / 2 - dy, 2 * w, 2 * h);
  }

  drawLocalMap(g) {
    const m = this.mapMeta;
    if (!m || !this.mapCanvas) return;
    const [left, top] = this.toCanvas(m.ox + m.nx * m.res, m.oy);
    g.imageSmoothingEnabled = false;
    g.drawImage(this.mapCanvas, left, top, m.ny * m.res * this.scale, m.nx * m.res * this.scale);
    g.imageSmoothingEnabled = true;
  }

  // A scale bar and a north arrow.
  drawGrid(g) {
    const { w, h } = this.size;
    const steps = [0.5, 1, 2, 5, 10, 20, 50, 100, 200];
    const lenM = steps.find((s) => s * this.scale >= 60) ?? 200;
    const len = lenM * this.scale;
    g.strokeStyle = "#d8e1ea";
    g.fillStyle = "#d8e1ea";
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(12, h - 14);
    g.lineTo(12 + len, h - 14);
    g.moveTo(12, h - 18);
    g.lineTo(12, h - 10);
    g.moveTo(12 + len, h - 18);
    g.lineTo(12 + len, h - 10);
    g.stroke();
    g.font = "11px system-ui, sans-serif";
    g.fillText(`${lenM} m`, 16 + len, h - 10);
    g.beginPath();
    g.moveTo(w - 20, 12);
    g.lineTo(w - 26, 28);
    g.lineTo(w - 14, 28);
    g.closePath();
    g.fill();
    g.fillText("N", w - 24, 40);
  }

  drawTrack(g, track, color) {
    if (!track || track.length < 2) return;
    g.strokeStyle = color;
    g.lineWidth = 1.6;
    g.beginPath();
    let [px, py] = this.toCanvas(track.x[0], track.y[0]);
    g.moveTo(px, py);
    for (let i = 1; i < track.length; i++) {
      [px, py] = this.toCanvas(track.x[i], track.y[i]);
      g.lineTo(px, py);
    }
    g.stroke();
  }

  drawPlan(g) {
    const plan = this.state.store.latest[TOPICS.missionPlan];
    if (!plan?.tasks) return;
    g.font = "11px system-ui, sans-serif";
    for (const task of plan.tasks) {
      if (!task.has_target) continue;
      const [px, py] = this.toCanvas(task.target_E_m.x, task.target_E_m.y);
      g.strokeStyle = XY_COLORS.waypoint;
      g.lineWidth = 1.5;
      g.beginPath();
      g.arc(px, py, Math.max(4, (task.tolerance_m || 0) * this.scale), 0, 2 * Math.PI);
      g.stroke();
      g.fillStyle = XY_COLORS.waypoint;
      g.fillText(task.id, px + 6, py - 6);
    }
  }

  drawSonar(g, nav) {
    // hits first, then the beams of the latest readings over them
    g.fillStyle = XY_COLORS.hit;
    for (let k = 0; k < this.hitCount; k++) {
      const [px, py] = this.toCanvas(this.hits[2 * k], this.hits[2 * k + 1]);
      g.fillRect(px - 1, py - 1, 2, 2);
    }
    if (!nav) return;
    const psi = rad(nav.heading_deg);
    for (const beam of this.state.sonarBeams(nav)) {
      if (!beam.horizontal) continue;
      const half = rad(beam.aperture_deg / 2);
      const [ox, oy] = this.toCanvas(beam.x0, beam.y0);
      const a = psi + beam.bearing_G;
      const len = beam.length_m * this.scale;
      // canvas angle of a direction at {E} angle a (from north, clockwise): (sin a, -cos a)
      g.beginPath();
      g.moveTo(ox, oy);
      for (let k = -4; k <= 4; k++) {
        const b = a + (half * k) / 4;
        g.lineTo(ox + Math.sin(b) * len, oy - Math.cos(b) * len);
      }
      g.closePath();
      g.fillStyle = beam.echo ? "rgba(80,255,160,0.20)" : "rgba(160,180,200,0.08)";
      g.strokeStyle = beam.echo ? "rgba(80,255,160,0.55)" : "rgba(160,180,200,0.25)";
      g.lineWidth = 1;
      g.fill();
      g.stroke();
      if (beam.echo) {
        const [hx, hy] = this.toCanvas(beam.hitX, beam.hitY);
        g.fillStyle = XY_COLORS.hit;
        g.beginPath();
        g.arc(hx, hy, 3.5, 0, 2 * Math.PI);
        g.fill();
      }
    }
  }

  // Draws the hull at (x, y) heading psi [rad]; returns its canvas position.
  drawHull(g, x, y, psi, fill, stroke) {
    const [cx, cy] = this.toCanvas(x, y);
    const k = Math.max(this.scale, MIN_HULL_PX / 1.3); // px per m of the symbol
    const c = Math.cos(psi);
    const s = Math.sin(psi);
    g.beginPath();
    HULL_G.forEach(([a, b], i) => {
      // {G} (a forward, b starboard) -> {E} offsets (north, east) -> canvas (east, -north)
      const north = a * c - b * s;
      const east = a * s + b * c;
      const px = cx + east * k;
      const py = cy - north * k;
      if (i === 0) g.moveTo(px, py);
      else g.lineTo(px, py);
    });
    g.closePath();
    if (fill) {
      g.fillStyle = fill;
      g.fill();
    }
    g.strokeStyle = stroke;
    g.lineWidth = fill ? 1.2 : 1.6;
    g.stroke();
    return [cx, cy];
  }

  drawLegend(g) {
    const items = [
      ["sensed (nav/state)", XY_COLORS.sensed],
      ["true (sim/state)", XY_COLORS.truth],
      ["sonar hits", XY_COLORS.hit],
    ];
    if (this.state.fleet.size > 0) {
      items.push(["other vehicles (sensed)", XY_COLORS.other], ["x acoustic fix (surface)", XY_COLORS.vehicle]);
    }
    g.font = "11px system-ui, sans-serif";
    let y = 16;
    for (const [label, color] of items) {
      g.fillStyle = color;
      g.fillRect(10, y - 7, 14, 3);
      g.fillStyle = "#c8d3de";
      g.fillText(label, 30, y - 2);
      y += 15;
    }
  }

  // For tests and tools: the transform and where the vehicle was drawn (CSS px of the canvas).
  exposed() {
    return {
      center: { ...this.center },
      scale_px_per_m: this.scale,
      width: this.size.w,
      height: this.size.h,
      vehicle: this.vehicleDrawn ? { ...this.vehicleDrawn } : null,
      fleet: { ...(this.fleetDrawn ?? {}) }, // the other vehicles, where drawn
      fixes: { ...(this.fixesDrawn ?? {}) },
    };
  }
}
