// The paper's "simple switch" between real and virtual environments, per device and all at once,
// on system/sources (system::SourceSelection, latched: the latest sample is the complete
// selection in force). The console reads the selection from the topic and publishes a whole new
// one; the devices obey it without a restart.

import { el, kv, setText, logLine } from "../util.js";
import { TOPICS } from "../contract.js";
import { zeroHeader } from "../codec.js";

const CHOICES = ["real", "virtual", "off"];
const MODE_ENUM = { off: "SOURCE_MODE_OFF", real: "SOURCE_MODE_REAL", virtual: "SOURCE_MODE_VIRTUAL", replay: "SOURCE_MODE_REPLAY" };

export class SourcesPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.scenario = null;
    this.rows = new Map(); // device -> {tr, current, buttons}
    this.pending = null; // {device -> mode} sent, not yet in force
    root.append(
      el("h3", {}, "Sources ", el("small", { class: "dim" }, "system/sources: real, virtual or off per device")),
      ctx.note(),
      kv(["selection", (this.modeDd = el("dd", { testid: "sources-mode" }, "-"))], ["from", (this.byDd = el("dd", { testid: "sources-by" }, "-"))]),
      el(
        "div",
        { class: "row" },
        el("span", { class: "dim" }, "all devices:"),
        ...CHOICES.map((m) => ctx.cmd(el("button", { testid: `source-all-${m}`, onclick: () => this.setAll(m) }, m))),
      ),
      el(
        "table",
        { testid: "sources-table" },
        el("thead", {}, el("tr", {}, ["device", "role", "in force", "switch"].map((h) => el("th", {}, h)))),
        (this.body = el("tbody")),
      ),
      (this.pendingNote = el("div", { class: "dim", testid: "sources-pending" }, "")),
    );
  }

  onScenario(scenario) {
    this.scenario = scenario;
    this.rebuild();
  }

  onMessage(topic) {
    if (topic === TOPICS.sources) this.rebuild();
  }

  // The selection in force as [{device_id, mode: "real"|...}]: the topic's, else the scenario's.
  current() {
    const sel = this.ctx.store.latest[TOPICS.sources];
    const codec = this.ctx.conn.codec(TOPICS.sources);
    if (sel) {
      return sel.entries.map((e) => ({
        device_id: e.device_id,
        mode: codec ? codec.enumName("SourceMode", e.mode).replace(/^SOURCE_MODE_/, "").toLowerCase() : String(e.mode),
      }));
    }
    return (this.scenario?.instances || [])
      .filter((i) => i.role === "sensor" || i.role === "actuator")
      .map((i) => ({ device_id: i.name, mode: i.source }));
  }

  roleOf(device) {
    return (this.scenario?.instances || []).find((i) => i.name === device)?.role ?? "";
  }

  // A fleet: the selected vehicle's devices only (named alpha/compass1).
  onVehicle() {
    this.rebuild();
  }

  rebuild() {
    const vehicle = this.ctx.conn.vehicle;
    const entries = this.current().filter((e) => !vehicle || e.device_id.startsWith(`${vehicle}/`));
    const devices = entries.map((e) => e.device_id);
    if (devices.join("\n") !== [...this.rows.keys()].join("\n")) {
      this.body.replaceChildren();
      this.rows.clear();
      for (const device of devices) {
        const buttons = {};
        const seg = el("span", { class: "seg" });
        for (const m of CHOICES) {
          buttons[m] = this.ctx.cmd(el("button", { class: `m-${m}`, testid: `source-${device}-${m}`, onclick: () => this.set({ [device]: m }) }, m));
          seg.append(buttons[m]);
        }
        const current = el("td", { testid: `source-mode-${device}` }, "-");
        const tr = el("tr", { testid: `source-${device}` }, el("td", {}, device), el("td", { class: "dim" }, this.roleOf(device)), current, el("td", {}, seg));
        this.body.append(tr);
        this.rows.set(device, { tr, current, buttons });
      }
    }
    for (const e of entries) {
      const row = this.rows.get(e.device_id);
      setText(row.current, e.mode);
      row.current.className = `src-${e.mode.toUpperCase()}`;
      for (const m of CHOICES) row.buttons[m].classList.toggle("on", e.mode === m);
    }
    const sel = this.ctx.store.latest[TOPICS.sources];
    setText(this.modeDd, sel ? sel.mode || "-" : `${this.scenario?.mode ?? "-"} (from the scenario; no selection on the bus yet)`);
    setText(this.byDd, sel ? sel.header.source_id || "-" : "-");
    if (this.pending) {
      const inForce = new Map(entries.map((e) => [e.device_id, e.mode]));
      if (Object.entries(this.pending).every(([d, m]) => inForce.get(d) === m)) this.pending = null;
    }
    setText(this.pendingNote, this.pending ? `sent, waiting for it on system/sources: ${Object.entries(this.pending).map(([d, m]) => `${d}=${m}`).join(" ")}` : "");
  }

  setAll(mode) {
    const changes = {};
    for (const e of this.current()) changes[e.device_id] = mode;
    this.set(changes);
  }

  // Publishes the whole selection with `changes` ({device: mode}) applied.
  set(changes) {
    const codec = this.ctx.conn.codec(TOPICS.sources);
    if (!codec) return this.ctx.publish(TOPICS.sources, {}); // logs why not
    const entries = this.current().map((e) => ({ device_id: e.device_id, mode: changes[e.device_id] ?? e.mode }));
    let idl;
    try {
      idl = entries.map((e) => ({ device_id: e.device_id, mode: codec.enumValue("SourceMode", MODE_ENUM[e.mode]) }));
    } catch (err) {
      logLine(err.message, "error");
      return false;
    }
    const ok = this.ctx.publish(TOPICS.sources, { header: zeroHeader(), mode: this.modeName(entries), entries: idl });
    if (ok) {
      this.pending = { ...(this.pending || {}), ...changes };
      logLine(`sources: ${Object.entries(changes).map(([d, m]) => `${d}=${m}`).join(" ")}`);
      this.rebuild();
    }
    return ok;
  }

  // "real" / "virtual" when every device that is on is, "hybrid" when the actuators are real and
  // some sensor is virtual (the paper's hybrid mode), else "custom". For display only.
  modeName(entries) {
    const on = entries.filter((e) => e.mode !== "off");
    if (on.length && on.every((e) => e.mode === "real")) return "real";
    if (on.length && on.every((e) => e.mode === "virtual")) return "virtual";
    const actuators = on.filter((e) => this.roleOf(e.device_id) === "actuator");
    if (actuators.length && actuators.every((e) => e.mode === "real") && on.some((e) => e.mode === "virtual")) return "hybrid";
    return "custom";
  }

  update() {}
}
