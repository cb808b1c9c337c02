// Sensor calibration on hmi/calibration (nav::Calibration): take the current pressure as zero
// depth (CALIBRATE_ZERO_DEPTH_HERE), set the zero-depth pressure to a value
// (CALIBRATE_ZERO_DEPTH_VALUE), reset dead reckoning to a position (CALIBRATE_RESET_POSITION).
// Shows the calibration in force (nav/calibration, latched), the pressure and nav/state's depth.

import { el, kv, fmt, setText, logLine } from "../util.js";
import { TOPICS } from "../contract.js";

export class CalibrationPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.valueEdited = false;
    const dd = (testid) => el("dd", { testid }, "-");
    this.fields = {
      depth: dd("calib-nav-depth"),
      calibrated: dd("calib-calibrated"),
      pressure: dd("calib-pressure"),
      zero: dd("calib-zero-pressure"),
      kind: dd("calib-kind"),
      by: dd("calib-by"),
    };
    this.value = ctx.cmd(el("input", { type: "number", step: "0.0001", min: "0", testid: "calib-value-input", title: "absolute pressure [bar]" }));
    this.value.addEventListener("input", () => {
      this.valueEdited = true;
    });
    this.resetX = ctx.cmd(el("input", { type: "number", step: "0.1", value: "0", testid: "calib-reset-x" }));
    this.resetY = ctx.cmd(el("input", { type: "number", step: "0.1", value: "0", testid: "calib-reset-y" }));
    root.append(
      el("h3", {}, "Depth ", el("small", { class: "dim" }, "zero-depth pressure")),
      ctx.note(),
      kv(
        ["depth (nav/state)", this.fields.depth],
        ["depth calibrated", this.fields.calibrated],
        ["pressure (sensors/depth)", this.fields.pressure],
        ["zero-depth pressure in force", this.fields.zero],
        ["calibration kind", this.fields.kind],
        ["published by", this.fields.by],
      ),
      el(
        "div",
        { class: "row" },
        ctx.cmd(el("button", { class: "primary", testid: "calib-zero-here", onclick: () => this.send("CALIBRATE_ZERO_DEPTH_HERE") }, "Zero depth here")),
        el("span", { class: "dim" }, "takes the pressure now as depth 0"),
      ),
      el(
        "div",
        { class: "row" },
        el("label", {}, "zero-depth pressure ", this.value, " bar"),
        ctx.cmd(el("button", { testid: "calib-value-send", onclick: () => this.sendValue() }, "Set")),
      ),
      el("h3", {}, "Position ", el("small", { class: "dim" }, "dead reckoning")),
      el(
        "div",
        { class: "row" },
        el("label", {}, "x ", this.resetX, " m"),
        el("label", {}, "y ", this.resetY, " m"),
        ctx.cmd(el("button", { testid: "calib-reset-position", onclick: () => this.sendReset() }, "Reset position")),
      ),
    );
  }

  send(kindName, extra = {}) {
    const what = `calibration ${kindName.replace(/^CALIBRATE_/, "").toLowerCase()}`;
    return this.ctx.publishKind(TOPICS.calibration, "CalibrationKind", kindName, { zero_depth_pressure_bar: 0, x_m: 0, y_m: 0, ...extra }, what);
  }

  sendValue() {
    const bar = Number(this.value.value);
    if (!(Number.isFinite(bar) && bar > 0)) {
      logLine(`zero-depth pressure '${this.value.value}' is not a positive number of bar; nothing sent`, "error");
      return;
    }
    if (this.send("CALIBRATE_ZERO_DEPTH_VALUE", { zero_depth_pressure_bar: bar })) this.valueEdited = false;
  }

  sendReset() {
    const x = Number(this.resetX.value);
    const y = Number(this.resetY.value);
    if (![x, y].every(Number.isFinite)) {
      logLine("reset position: x and y must be numbers", "error");
      return;
    }
    this.send("CALIBRATE_RESET_POSITION", { x_m: x, y_m: y });
  }

  update(now) {
    const store = this.ctx.store;
    const nav = store.latest[TOPICS.navState];
    if (nav) {
      setText(this.fields.depth, `${fmt(nav.depth_m, 3)} m`);
      setText(this.fields.calibrated, nav.depth_calibrated ? "yes" : "no");
    }
    const p = store.latest[TOPICS.depth];
    if (p) setText(this.fields.pressure, `${fmt(p.pressure_bar, 4)} bar (${p.header.source_id})`);
    const cal = store.latest[TOPICS.navCalibration];
    if (cal) {
      const codec = this.ctx.conn.codec(TOPICS.navCalibration);
      setText(this.fields.zero, `${fmt(cal.zero_depth_pressure_bar, 4)} bar`);
      setText(this.fields.kind, codec ? codec.enumName("CalibrationKind", cal.kind).replace(/^CALIBRATE_/, "") : cal.kind);
      const e = store.entry(TOPICS.navCalibration, cal.header.source_id);
      setText(this.fields.by, `${cal.header.source_id}${e ? `, received ${((now - e.arrival) / 1000).toFixed(0)} s ago` : ""}`);
      if (!this.valueEdited && document.activeElement !== this.value) this.value.value = cal.zero_depth_pressure_bar.toFixed(4);
    }
  }
}
