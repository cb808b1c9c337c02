// Logging: start and stop recording (system/recorder, system::RecorderCommand: recorders follow
// the newest command naming them, "" = every recorder), and a plot of any numeric field of any
// topic over the last 60 s.

import { el, kv, fitCanvas, fmt, getPath, logLine, numericFields, setText } from "../util.js";
import { TOPICS } from "../contract.js";
import { zeroHeader } from "../codec.js";
import { Series } from "../store.js";

const PLOT_WINDOW_S = 60;

export class LoggingPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.scenario = null;
    this.recorderSelect = ctx.cmd(el("select", { testid: "recorder-name" }, el("option", { value: "" }, "every recorder")));
    this.path = ctx.cmd(el("input", { size: 26, placeholder: "the recorder's configured output", testid: "recorder-path" }));
    this.plot = { topic: "", field: "", source: "", series: new Series(6000) };
    this.topicSelect = el("select", { testid: "plot-topic" }, el("option", { value: "" }, "topic..."));
    this.fieldSelect = el("select", { testid: "plot-field" }, el("option", { value: "" }, "field..."));
    this.sourceSelect = el("select", { testid: "plot-source" }, el("option", { value: "" }, "any source"));
    this.canvas = el("canvas", { class: "plot", testid: "plot-canvas" });
    root.append(
      el("h3", {}, "Recording ", el("small", { class: "dim" }, TOPICS.recorder)),
      ctx.note(),
      el("div", { class: "row" }, el("label", {}, "recorder ", this.recorderSelect), el("label", {}, "file ", this.path)),
      el(
        "div",
        { class: "row" },
        ctx.cmd(el("button", { class: "primary", testid: "recorder-start", onclick: () => this.record(true) }, "Start recording")),
        ctx.cmd(el("button", { testid: "recorder-stop", onclick: () => this.record(false) }, "Stop")),
      ),
      kv(
        ["command in force", (this.recState = el("dd", { testid: "recorder-state" }, "none"))],
        ["recorders", (this.recHealth = el("dd", { testid: "recorder-health" }, "-"))],
      ),
      el("h3", {}, "Plot ", el("small", { class: "dim" }, "a numeric field over the last 60 s")),
      el("div", { class: "row" }, this.topicSelect, this.fieldSelect, this.sourceSelect),
      this.canvas,
      el("div", { class: "row" }, el("span", { class: "dim" }, "latest"), (this.plotValue = el("span", { class: "num", testid: "plot-value" }, "-"))),
    );
    this.topicSelect.addEventListener("change", () => this.selectTopic(this.topicSelect.value));
    this.fieldSelect.addEventListener("change", () => {
      this.plot.field = this.fieldSelect.value;
      this.plot.series.clear();
    });
    this.sourceSelect.addEventListener("change", () => {
      this.plot.source = this.sourceSelect.value;
      this.plot.series.clear();
    });
    ctx.store.onAny((topic, sample) => this.onSample(topic, sample));
    this.lastPlot = "";
  }

  onScenario(scenario) {
    this.scenario = scenario;
    for (const i of scenario?.instances || []) {
      if (i.kind === "recorder") this.recorderSelect.append(el("option", { value: i.name }, i.name));
    }
  }

  onChannels() {
    const topics = [...this.ctx.conn.channels.values()].map((c) => c.topic).sort();
    const have = [...this.topicSelect.options].slice(1).map((o) => o.value);
    if (topics.join("\n") === have.join("\n")) return;
    const keep = this.topicSelect.value;
    this.topicSelect.replaceChildren(el("option", { value: "" }, "topic..."), ...topics.map((t) => el("option", { value: t }, t)));
    this.topicSelect.value = topics.includes(keep) ? keep : "";
  }

  selectTopic(topic) {
    this.plot = { topic, field: "", source: "", series: new Series(6000) };
    this.refreshFields();
  }

  // Fields and sources from the latest sample of the topic picked.
  refreshFields() {
    const sample = this.ctx.store.latest[this.plot.topic];
    const fields = sample ? numericFields(sample).map(([p]) => p).filter((p) => !p.startsWith("header.seq") && p !== "header.source") : [];
    const haveFields = [...this.fieldSelect.options].slice(1).map((o) => o.value);
    if (fields.join("\n") !== haveFields.join("\n")) {
      this.fieldSelect.replaceChildren(el("option", { value: "" }, sample ? "field..." : "no sample yet"), ...fields.map((f) => el("option", { value: f }, f)));
      // a sensible first choice: the first non-header field
      this.plot.field = fields.includes(this.plot.field) ? this.plot.field : fields.find((f) => !f.startsWith("header.")) ?? "";
      this.fieldSelect.value = this.plot.field;
    }
    const sources = this.ctx.store.ofTopic(this.plot.topic).map((e) => e.sourceId);
    const uniq = [...new Set(sources)].sort();
    const haveSources = [...this.sourceSelect.options].slice(1).map((o) => o.value);
    if (uniq.join("\n") !== haveSources.join("\n")) {
      const keep = this.plot.source;
      this.sourceSelect.replaceChildren(el("option", { value: "" }, "any source"), ...uniq.map((s) => el("option", { value: s }, s)));
      this.sourceSelect.value = uniq.includes(keep) ? keep : "";
    }
  }

  onSample(topic, sample) {
    const p = this.plot;
    if (topic !== p.topic || !p.field) return;
    if (p.source && sample.header?.source_id !== p.source) return;
    const t = this.ctx.store.t(sample);
    const v = getPath(sample, p.field);
    if (t !== null && typeof v === "number") p.series.push(t, v);
  }

  record(on) {
    const ok = this.ctx.publish(TOPICS.recorder, { header: zeroHeader(), recorder: this.recorderSelect.value, record: on, path: on ? this.path.value.trim() : "" });
    if (ok) logLine(`recording ${on ? "start" : "stop"} sent${this.recorderSelect.value ? ` to ${this.recorderSelect.value}` : ""}`);
  }

  update() {
    const store = this.ctx.store;
    const cmd = store.latest[TOPICS.recorder];
    if (cmd) {
      setText(
        this.recState,
        `${cmd.record ? "recording" : "stopped"}${cmd.recorder ? ` (${cmd.recorder})` : " (every recorder)"}${cmd.record && cmd.path ? ` to ${cmd.path}` : ""}, from ${cmd.header.source_id || "?"}`,
      );
      this.recState.className = cmd.record ? "src-REAL" : "";
    }
    const recorders = store.ofTopic(TOPICS.health).filter((e) => e.sample.kind === "recorder");
    if (recorders.length) {
      setText(this.recHealth, recorders.map((e) => `${e.sourceId}: ${e.sample.samples_in} samples in${e.sample.last_error ? `, ${e.sample.last_error}` : ""}`).join("; "));
    }
    if (this.plot.topic) this.refreshFields();
    this.drawPlot();
  }

  drawPlot() {
    const size = fitCanvas(this.canvas);
    if (this.canvas.offsetParent === null) return;
    const s = this.plot.series;
    const now = this.ctx.state.nowS();
    const key = `${size.w}x${size.h}:${s.length}:${s.lastT()}:${now?.toFixed(1)}`;
    if (key === this.lastPlot) return;
    this.lastPlot = key;
    const g = this.canvas.getContext("2d");
    const { w, h, dpr } = size;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#0a1119";
    g.fillRect(0, 0, w, h);
    g.font = "11px system-ui, sans-serif";
    if (!s.length || now === null) {
      g.fillStyle = "#8797a8";
      g.fillText(this.plot.topic ? "waiting for samples" : "pick a topic and a field", 12, 20);
      setText(this.plotValue, "-");
      return;
    }
    const t1 = Math.max(now, s.lastT());
    const t0 = t1 - PLOT_WINDOW_S;
    let lo = Infinity;
    let hi = -Infinity;
    s.forEach((t, v) => {
      if (Number.isFinite(v)) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }, t0);
    if (!Number.isFinite(lo)) return;
    if (hi - lo < 1e-9) {
      hi += 0.5;
      lo -= 0.5;
    }
    const pad = 0.08 * (hi - lo);
    lo -= pad;
    hi += pad;
    const left = 52;
    const right = w - 8;
    const top = 8;
    const bottom = h - 20;
    const X = (t) => left + ((t - t0) / PLOT_WINDOW_S) * (right - left);
    const Y = (v) => bottom - ((v - lo) / (hi - lo)) * (bottom - top);
    g.strokeStyle = "#1f2c3a";
    g.fillStyle = "#8797a8";
    for (let k = 0; k <= 4; k++) {
      const v = lo + ((hi - lo) * k) / 4;
      g.beginPath();
      g.moveTo(left, Y(v));
      g.lineTo(right, Y(v));
      g.stroke();
      g.fillText(fmt(v, Math.abs(hi - lo) < 1 ? 3 : Math.abs(hi - lo) < 20 ? 2 : 0), 4, Y(v) + 4);
    }
    for (let t = Math.ceil(t0 / 10) * 10; t <= t1; t += 10) g.fillText(`${t.toFixed(0)} s`, X(t) - 10, h - 5);
    g.strokeStyle = "#4fb3ff";
    g.lineWidth = 1.5;
    g.beginPath();
    let first = true;
    s.forEach((t, v) => {
      if (!Number.isFinite(v)) return;
      if (first) g.moveTo(X(t), Y(v));
      else g.lineTo(X(t), Y(v));
      first = false;
    }, t0);
    g.stroke();
    setText(this.plotValue, `${this.plot.field} = ${fmt(s.lastV(), 4)}`);
  }
}
