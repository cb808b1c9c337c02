// The XY view's drawing of a fleet (fleet.js): the other vehicles, their tracks and names, and
// each vehicle's last acoustic fix at the surface station. `view` is the XYView; what was drawn is
// left in view.fleetDrawn and view.fixesDrawn for its exposed() (tests and tools).

import { rad } from "../util.js";
import { XY_COLORS } from "./xy.js";

// The other vehicles: their tracks dimmed, their hulls at their nav/state poses, named.
export function drawFleet(view, g) {
  view.fleetDrawn = {};
  for (const [name, v] of view.state.fleet.vehicles) {
    if (name === view.state.conn.vehicle) continue;
    if (view.layers.truth) view.drawTrack(g, v.truthTrack, XY_COLORS.otherTruth);
    if (view.layers.sensed) view.drawTrack(g, v.navTrack, XY_COLORS.other);
    if (!v.nav) continue;
    const [px, py] = view.drawHull(g, v.nav.x_m, v.nav.y_m, rad(v.nav.heading_deg), XY_COLORS.other, "#111");
    drawName(g, px, py, name, XY_COLORS.other);
    view.fleetDrawn[name] = { x: v.nav.x_m, y: v.nav.y_m, heading_deg: v.nav.heading_deg, px, py };
  }
}

// Each vehicle's last acoustic fix: a cross in its colour (the selected vehicle's, or the others').
export function drawFixes(view, g) {
  view.fixesDrawn = {};
  for (const [name, v] of view.state.fleet.vehicles) {
    if (!v.fix) continue;
    const [px, py] = view.toCanvas(v.fix.x_m, v.fix.y_m);
    g.strokeStyle = name === view.state.conn.vehicle ? XY_COLORS.vehicle : XY_COLORS.other;
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(px - 6, py - 6);
    g.lineTo(px + 6, py + 6);
    g.moveTo(px + 6, py - 6);
    g.lineTo(px - 6, py + 6);
    g.stroke();
    view.fixesDrawn[name] = { x: v.fix.x_m, y: v.fix.y_m, px, py };
  }
}

// A vehicle's name beside its hull, on a dark shadow.
export function drawName(g, px, py, name, color) {
  g.font = "bold 12px system-ui, sans-serif";
  g.fillStyle = "#0a1119";
  g.fillText(name, px + 13, py - 9);
  g.fillStyle = color;
  g.fillText(name, px + 12, py - 10);
}
