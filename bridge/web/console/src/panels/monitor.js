// Monitoring control panel (the paper's Fig. 5): every sensor's latest value with its unit,
// source (REAL / VIRTUAL / REPLAY from header.source), source id, age and health; the logical
// sensors (nav/state); the thruster set points; the component table from system/health.

import { el, fmt, setText } from "../util.js";
import { SENSOR_READOUTS, TOPICS, sourceLabel } from "../contract.js";

const STALE_S = 1.0; // a sensor silent this long is shown stale
const HEALTH_SILENT_S = 3.5; // heartbeats come once a second

const testKey = (entry) => (entry.sub === undefined ? entry.sourceId : `${entry.sourceId}-${entry.sub}`);

export class MonitorPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.scenario = null;
    this.sensorRows = new Map(); // key -> {tr, cells}
    this.componentRows = new Map();
    root.append(
      el("h3", {}, "Sensors ", el("small", { class: "dim" }, "latest value, producer, age")),
      el(
        "table",
        { testid: "sensor-table" },
        el("thead", {}, el("tr", {}, ["sensor", "topic", "value", "source", "age s", "health"].map((h) => el("th", {}, h)))),
        (this.sensorBody = el("tbody")),
      ),
      el("h3", {}, "Navigation ", el("small", { class: "dim" }, "nav/state, the logical sensors")),
      (this.navList = el("dl", { class: "kv", testid: "nav-readout" })),
      el("h3", {}, "Thrusters ", el("small", { class: "dim" }, "set points (actuators/thrusters) and applied (sim/thrusters)")),
      (this.thrusterList = el("dl", { class: "kv", testid: "thruster-readout" })),
      el("h3", {}, "Components ", el("small", { class: "dim" }, TOPICS.health)),
      el(
        "table",
        { testid: "component-table" },
        el(
          "thead",
          {},
          el("tr", {}, ["component", "kind", "state", "in", "out", "rej", "err", "last error"].map((h) => el("th", {}, h))),
        ),
        (this.componentBody = el("tbody")),
      ),
    );
    this.navFields = {};
    const navRows = [
      ["x", "x_m", "m", 2],
      ["y", "y_m", "m", 2],
      ["depth", "depth_m", "m", 2],
      ["depth rate", "depth_rate_mps", "m/s", 3],
      ["heading", "heading_deg", "deg", 1],
      ["yaw rate", "yaw_rate_degps", "deg/s", 2],
      ["speed", "speed_mps", "m/s", 2],
      ["depth calibrated", "depth_calibrated", "", 0],
    ];
    for (const [label, field, unit, digits] of navRows) {
      const dd = el("dd", { testid: `nav-${field}` }, "-");
      this.navFields[field] = { dd, unit, digits };
      this.navList.append(el("dt", {}, label), dd);
    }
    this.thrusterDd = el("dd", { testid: "thrusters-setpoint" }, "-");
    this.appliedDd = el("dd", { testid: "thrusters-applied" }, "-");
    this.thrusterList.append(el("dt", {}, "set point rad/s"), this.thrusterDd, el("dt", {}, "applied rad/s"), this.appliedDd);
  }

  onScenario(scenario) {
    this.scenario = scenario;
  }

  update(now) {
    this.updateSensors(now);
    this.updateNav();
    this.updateComponents(now);
  }

  healthOf(sourceId, now) {
    const h = this.ctx.store.entry(TOPICS.health, sourceId);
    if (!h) return { text: "-", cls: "dim" };
    const codec = this.ctx.conn.codec(TOPICS.health);
    const state = codec ? codec.enumName("ComponentState", h.sample.state).replace(/^STATE_/, "") : String(h.sample.state);
    const silent = (now - h.arrival) / 1000 > HEALTH_SILENT_S;
    let text = state;
    if (h.sample.rejected > 0) text += ` (${h.sample.rejected} rej)`;
    if (silent) text += " silent";
    const cls = silent || state === "FAULT" ? "dead" : state === "ACTIVE" ? "" : "stale";
    return { text, cls, sample: h.sample };
  }

  updateSensors(now) {
    const store = this.ctx.store;
    const entries = [];
    for (const e of store.entries.values()) if (e.topic.startsWith("sensors/")) entries.push(e);
    entries.sort((a, b) => a.topic.localeCompare(b.topic) || a.sourceId.localeCompare(b.sourceId) || (a.sub ?? 0) - (b.sub ?? 0));
    // sensor instances of the scenario that have not published (off, or not yet)
    const seen = new Set(entries.map((e) => e.sourceId));
    const silent = (this.scenario?.instances || []).filter((i) => i.role === "sensor" && !seen.has(i.name));
    const keys = [...entries.map((e) => e.key), ...silent.map((i) => `silent|${i.name}`)];
    if (keys.join("\n") !== [...this.sensorRows.keys()].join("\n")) {
      this.sensorBody.replaceChildren();
      this.sensorRows.clear();
      for (const e of entries) this.addSensorRow(e.key, testKey(e), e.sub === undefined ? e.sourceId : `${e.sourceId} #${e.sub}`, e.topic);
      for (const i of silent) this.addSensorRow(`silent|${i.name}`, i.name, i.name, "");
    }
    for (const e of entries) {
      const row = this.sensorRows.get(e.key);
      const codec = this.ctx.conn.codec(e.topic);
      const readout = SENSOR_READOUTS[e.topic];
      let value;
      let unit = "";
      if (readout) {
        [value, unit] = readout(e.sample, codec);
      } else {
        const first = Object.entries(e.sample).find(([k, v]) => k !== "header" && typeof v === "number");
        value = first ? `${first[0]} ${fmt(first[1], 3)}` : "-";
      }
      setText(row.value, unit ? `${value} ${unit}` : value);
      const src = sourceLabel(this.ctx.conn.codec(e.topic), e.sample.header.source);
      setText(row.source, src);
      row.source.className = `src-${src}`;
      // age on the clock the stamps are on (a sample the bridge kept and sent on subscription is
      // as old as its stamp), else since it arrived
      const serverNow = this.ctx.conn.serverNowNs();
      const stamp = e.sample.header.stamp_ns;
      const age = serverNow !== null && stamp > 0 ? Math.max(0, (serverNow - stamp) / 1e9) : (now - e.arrival) / 1000;
      setText(row.age, age.toFixed(1));
      row.age.className = `num ${age > 5 * STALE_S ? "dead" : age > STALE_S ? "stale" : ""}`;
      const health = this.healthOf(e.sourceId, now);
      setText(row.health, health.text);
      row.health.className = health.cls;
      row.tr.title = `${e.topic} from ${e.sourceId}: ${e.count} samples, ${e.rateHz.toFixed(1)} Hz, stamp ${(stamp / 1e9).toFixed(3)} s, arrived ${((now - e.arrival) / 1000).toFixed(1)} s ago`;
    }
    for (const i of silent) {
      const row = this.sensorRows.get(`silent|${i.name}`);
      setText(row.value, "no data");
      setText(row.source, i.source);
      setText(row.age, "-");
      const health = this.healthOf(i.name, now);
      setText(row.health, health.text);
      row.health.className = health.cls;
    }
  }

  addSensorRow(key, tk, label, topic) {
    const cells = {
      value: el("td", { class: "num", testid: `sensor-value-${tk}` }),
      source: el("td", { testid: `sensor-source-${tk}` }),
      age: el("td", { class: "num", testid: `sensor-age-${tk}` }),
      health: el("td", { testid: `sensor-health-${tk}` }),
    };
    const tr = el(
      "tr",
      { testid: `sensor-${tk}` },
      el("td", { testid: `sensor-id-${tk}` }, label),
      el("td", { class: "dim" }, topic.replace(/^sensors\//, "")),
      cells.value,
      cells.source,
      cells.age,
      cells.health,
    );
    this.sensorBody.append(tr);
    this.sensorRows.set(key, { tr, ...cells });
  }

  updateNav() {
    const nav = this.ctx.store.latest[TOPICS.navState];
    if (nav) {
      for (const [field, { dd, unit, digits }] of Object.entries(this.navFields)) {
        setText(dd, `${fmt(nav[field], digits)}${unit ? ` ${unit}` : ""}`);
      }
    }
    const cmd = this.ctx.store.latest[TOPICS.thrusters];
    if (cmd) setText(this.thrusterDd, Array.from(cmd.omega_radps, (w) => w.toFixed(1)).join("  "));
    const applied = this.ctx.store.latest[TOPICS.simThrusters];
    if (applied) setText(this.appliedDd, Array.from(applied.omega_radps, (w) => w.toFixed(1)).join("  "));
  }

  updateComponents(now) {
    const store = this.ctx.store;
    const health = store.ofTopic(TOPICS.health).sort((a, b) => a.sourceId.localeCompare(b.sourceId));
    const names = health.map((h) => h.sourceId);
    for (const i of this.scenario?.instances || []) if (!names.includes(i.name)) names.push(i.name);
    if (names.join("\n") !== [...this.componentRows.keys()].join("\n")) {
      this.componentBody.replaceChildren();
      this.componentRows.clear();
      for (const name of names) {
        const cells = {};
        const tr = el("tr", { testid: `component-${name}` }, el("td", {}, name));
        for (const k of ["kind", "state", "in", "out", "rej", "err", "error"]) {
          cells[k] = el("td", { class: ["in", "out", "rej", "err"].includes(k) ? "num" : k === "error" ? "err" : "", testid: `component-${k}-${name}` });
          tr.append(cells[k]);
        }
        const links = el("tr", { class: "sub", hidden: true }, el("td", { colspan: 8 }));
        this.componentBody.append(tr, links);
        this.componentRows.set(name, { tr, cells, links });
      }
    }
    for (const name of names) {
      const row = this.componentRows.get(name);
      const h = store.entry(TOPICS.health, name);
      const instance = (this.scenario?.instances || []).find((i) => i.name === name);
      if (!h) {
        setText(row.cells.kind, instance?.kind ?? "");
        setText(row.cells.state, "no heartbeat");
        row.cells.state.className = "stale";
        continue;
      }
      const s = h.sample;
      const hs = this.healthOf(name, now);
      setText(row.cells.kind, s.kind);
      setText(row.cells.state, hs.text.replace(/ \(\d+ rej\)/, ""));
      row.cells.state.className = hs.cls;
      setText(row.cells.in, s.samples_in);
      setText(row.cells.out, s.samples_out);
      setText(row.cells.rej, s.rejected);
      setText(row.cells.err, s.errors);
      setText(row.cells.error, s.last_error || "");
      row.cells.error.title = [s.last_error, s.last_reject && `last reject: ${s.last_reject}`].filter(Boolean).join("\n");
      row.tr.title = `${instance ? `${instance.role}, source ${instance.source}; ` : ""}uptime ${fmt(s.uptime_s, 0)} s, overruns ${s.overruns}, deadlines missed ${s.deadline_missed}`;
      if (s.links?.length) {
        row.links.hidden = false;
        setText(
          row.links.firstChild,
          s.links
            .map((l) => `${l.port}: ${l.connected ? "open" : "closed"}, ${l.good} good, ${l.bad_checksum} bad sum, ${l.malformed} malformed, silent ${fmt(l.silent_s, 1)} s${l.last_error ? ` (${l.last_error})` : ""}`)
            .join("; "),
        );
      } else {
        row.links.hidden = true;
      }
    }
  }
}
