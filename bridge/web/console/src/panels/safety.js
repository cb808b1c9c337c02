// Safety: the supervisor's state (safety/status: its level, the rules tripped since the last reset
// with when and why, the rules holding now), its reset (safety/request: refused by the supervisor
// while a rule holds, and the refusal shown from its health), and the run's faults
// (system/faults: the scenario's and those injected with `devre fault`, each with its interval).

import { el, kv, fmt, logLine, setText } from "../util.js";
import { TOPICS } from "../contract.js";
import { zeroHeader } from "../codec.js";

const FOREVER = 9223372036854775807n;

export class SafetyPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.lastKey = "";
    root.append(
      el("h3", {}, "Safety supervisor ", el("small", { class: "dim" }, `${TOPICS.safetyStatus}, ${TOPICS.safetyRequest}`)),
      ctx.note(),
      el(
        "div",
        { class: "row" },
        (this.level = el("span", { class: "safety-level", testid: "safety-level" }, "no supervisor")),
        ctx.cmd(el("button", { testid: "safety-reset", onclick: () => this.reset() }, "Reset")),
      ),
      kv(
        ["holding now", (this.active = el("dd", { testid: "safety-active" }, "-"))],
        ["resets", (this.resets = el("dd", { testid: "safety-resets" }, "-"))],
        ["last refusal", (this.refusal = el("dd", { testid: "safety-refusal" }, "-"))],
      ),
      el("h4", {}, "Tripped since the last reset"),
      (this.trips = el("table", { class: "grid", testid: "safety-trips" })),
      el("h3", {}, "Faults ", el("small", { class: "dim" }, `${TOPICS.faults} (devre fault DEVICE KIND)`)),
      (this.faults = el("table", { class: "grid", testid: "faults-list" })),
    );
  }

  reset() {
    const ok = this.ctx.publish(TOPICS.safetyRequest, { header: zeroHeader(), kind: 0, reason: "console" });
    if (ok) logLine("safety: reset sent");
  }

  update() {
    const store = this.ctx.store;
    const codec = this.ctx.conn.codec(TOPICS.safetyStatus);
    const st = store.latest[TOPICS.safetyStatus];
    const list = store.latest[TOPICS.faults];
    const health = store.ofTopic(TOPICS.health).find((e) => e.sample.kind === "safety")?.sample;
    const clock = store.latest[TOPICS.clock];  // fault times are scenario times, from the start
    const nowS = clock ? Number(clock.scenario_time_ns) / 1e9 : null;
    const key = `${st?.header?.seq}:${list?.header?.seq}:${health?.rejected}:${nowS === null ? "" : Math.floor(nowS)}`;
    if (key === this.lastKey) return;
    this.lastKey = key;
    const levelName = (v) => (codec ? codec.enumName("SafetyLevel", v) : ["SAFETY_OK", "SAFETY_WARN", "SAFETY_ABORT", "SAFETY_EMERGENCY"][v] ?? String(v)).replace(/^SAFETY_/, "");
    if (st) {
      const name = levelName(st.level);
      setText(this.level, name);
      this.level.className = `safety-level level-${name}`;
      setText(this.active, st.active.length ? st.active.join(", ") : "none");
      setText(this.resets, String(st.resets));
      const rows = st.trips.map((t) =>
        el("tr", {}, el("td", {}, t.rule), el("td", {}, levelName(t.level)), el("td", { class: "num" }, `${fmt(Number(t.since_ns) / 1e9, 1)} s`), el("td", {}, t.detail)),
      );
      this.trips.replaceChildren(el("tr", {}, el("th", {}, "rule"), el("th", {}, "level"), el("th", {}, "at"), el("th", {}, "why")), ...rows);
    }
    if (health?.last_reject) setText(this.refusal, health.last_reject);
    if (list) {
      const rows = list.faults.map((f) => {
        const from = Number(f.start_ns) / 1e9;
        const forever = BigInt(f.end_ns) >= FOREVER;
        const to = forever ? null : Number(f.end_ns) / 1e9;
        const inForce = nowS !== null && nowS >= from && (to === null || nowS < to);
        return el(
          "tr",
          { class: inForce ? "in-force" : "" },
          el("td", {}, f.device + (f.thruster >= 0 ? ` #${f.thruster}` : "")),
          el("td", {}, f.kind + (f.value ? ` ${fmt(f.value, 3)}` : "")),
          el("td", { class: "num" }, `${fmt(from, 1)} s`),
          el("td", { class: "num" }, to === null ? "end" : `${fmt(to, 1)} s`),
          el("td", {}, f.origin),
          el("td", {}, inForce ? "in force" : nowS !== null && to !== null && nowS >= to ? "ended" : "to come"),
        );
      });
      this.faults.replaceChildren(
        el("tr", {}, el("th", {}, "device"), el("th", {}, "kind"), el("th", {}, "from"), el("th", {}, "to"), el("th", {}, "by"), el("th", {}, "")),
        ...rows,
      );
    }
  }
}
