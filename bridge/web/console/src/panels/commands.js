// Commands to the control architecture: the reactive layer's behaviours (control/behaviors: a
// BehaviorCommand is the complete set, a behaviour not listed is off) with their parameters, and
// the mission (mission/request: start, pause, resume, abort, replan, add a waypoint task). Shows
// control/behavior_status, mission/status and the plan.

import { el, fmt, logLine, setText } from "../util.js";
import { TOPICS } from "../contract.js";
import { zeroHeader } from "../codec.js";

const TASK_ID = "console"; // task_id of the console's behaviour commands

// A scenario value as a parameter number (follow_wall's side: port -1, starboard 1).
function paramNumber(key, value) {
  if (typeof value === "number") return value;
  if (key === "side" && typeof value === "string") return value === "port" ? -1 : value === "starboard" ? 1 : NaN;
  if (typeof value === "boolean") return value ? 1 : 0;
  return NaN;
}

export class CommandsPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.root = root;
    this.behaviors = new Map(); // name -> {card, enabled, priority, params: Map(key -> input), status, dirty}
    this.taskCounter = 1;
    const b = (label, testid, onclick, cls) => ctx.cmd(el("button", { testid, onclick, class: cls }, label));
    root.append(
      el("h3", {}, "Behaviours ", el("small", { class: "dim" }, "control/behaviors, the complete set")),
      ctx.note(),
      (this.inForce = el("div", { class: "dim", testid: "behaviors-in-force" }, "no command in force yet")),
      (this.cards = el("div", { testid: "behaviors" })),
      el(
        "div",
        { class: "row" },
        b("Send behaviours", "behaviors-send", () => this.sendBehaviors(), "primary"),
        b("All off", "behaviors-all-off", () => this.sendBehaviors(true)),
        el("button", { testid: "behaviors-revert", onclick: () => this.revert() }, "Revert to in force"),
      ),
      el("h3", {}, "Mission ", el("small", { class: "dim" }, "mission/status, mission/request")),
      ctx.note(),
      (this.missionList = el("dl", { class: "kv", testid: "mission-status" })),
      (this.progress = el("div", { class: "progress" }, el("i", { style: { width: "0%" } }))),
      el(
        "div",
        { class: "row" },
        b("Start", "mission-start", () => this.request("REQUEST_START"), "primary"),
        b("Pause", "mission-pause", () => this.request("REQUEST_PAUSE")),
        b("Resume", "mission-resume", () => this.request("REQUEST_RESUME")),
        b("Abort", "mission-abort", () => this.request("REQUEST_ABORT"), "danger"),
        b("Replan", "mission-replan", () => this.request("REQUEST_REPLAN")),
      ),
      el("h3", {}, "Add a waypoint ", el("small", { class: "dim" }, "the deliberative layer places it")),
      this.taskForm(),
      el("h3", {}, "Plan ", el("small", { class: "dim" }, TOPICS.missionPlan)),
      (this.planInfo = el("div", { class: "dim", testid: "mission-plan" }, "no plan")),
      (this.planList = el("ol", { class: "history" })),
      el("h3", {}, "History"),
      (this.history = el("ol", { class: "history", testid: "mission-history" })),
    );
    this.missionFields = {};
    for (const [label, key] of [
      ["mission", "mission_id"],
      ["revision", "revision"],
      ["state", "state"],
      ["task", "current_task"],
      ["task time", "task_elapsed_s"],
    ]) {
      const dd = el("dd", { testid: `mission-${key === "current_task" ? "task" : key}` }, "-");
      this.missionFields[key] = dd;
      this.missionList.append(el("dt", {}, label), dd);
    }
  }

  taskForm() {
    const num = (key, value, step = "0.1") => el("input", { type: "number", step, value: String(value), testid: `task-${key}` });
    this.task = {
      id: el("input", { size: 8, value: "wp1", testid: "task-id" }),
      x: num("x", 0),
      y: num("y", 0),
      depth: num("depth", 0),
      speed: num("speed", 1.0),
      tolerance: num("tolerance", 1.5),
      timeout: num("timeout", 0, "1"),
      free: el("input", { type: "checkbox", checked: true, testid: "task-free" }),
    };
    const t = this.task;
    const lab = (text, input) => el("label", {}, `${text} `, input);
    return el(
      "div",
      {},
      el("div", { class: "row" }, lab("id", t.id), lab("x m", t.x), lab("y m", t.y), lab("depth m", t.depth)),
      el(
        "div",
        { class: "row" },
        lab("speed m/s", t.speed),
        lab("tolerance m", t.tolerance),
        lab("timeout s", t.timeout),
        lab("free", t.free),
        this.ctx.cmd(el("button", { testid: "mission-add", onclick: () => this.addTask() }, "Add task")),
      ),
    );
  }

  onScenario(scenario) {
    if (scenario?.behaviors) this.contract = scenario.behaviors;
    const section = scenario?.reactive?.behaviors;
    if (section && typeof section === "object") {
      for (const [name, config] of Object.entries(section)) this.addBehavior(name, config || {});
    }
  }

  addBehavior(name, config) {
    if (this.behaviors.has(name)) return this.behaviors.get(name);
    const kind = config.kind ?? "";
    const ctx = this.ctx;
    const enabled = ctx.cmd(el("input", { type: "checkbox", checked: !!config.enabled, testid: `behavior-${name}-enabled` }));
    const priority = ctx.cmd(
      el("input", { type: "number", step: "0.1", min: "0", value: String(config.priority ?? 1), testid: `behavior-${name}-priority` }),
    );
    const params = new Map();
    const keys = new Map(); // key -> [scenario value, default]
    // The contract's parameters (devre/behaviors.h, from /api/scenario): a key of the section that
    // no behaviour takes (kind, rules, priority, ...) is not a parameter.
    const contract = this.contract ?? { kinds: {}, common: {}, params: {} };
    for (const [key, value] of Object.entries(config)) {
      if (key in contract.params) keys.set(key, [paramNumber(key, value), null]);
    }
    for (const [key, def] of Object.entries({ ...(contract.kinds[kind] || {}), ...contract.common })) {
      if (!keys.has(key)) keys.set(key, [NaN, def]);
      else keys.get(key)[1] = def;
    }
    const paramBox = el("div", { class: "params" });
    for (const [key, [value, def]] of keys) {
      const input = ctx.cmd(
        el("input", {
          type: "number",
          step: "any",
          value: Number.isFinite(value) ? String(value) : "",
          placeholder: def === null || def === undefined ? "unset" : String(def),
          title:
            `${contract.params[key]?.meaning ?? key}${contract.params[key]?.unit ? ` [${contract.params[key].unit}]` : ""}` +
            (key === "side" ? "; 1 starboard, -1 port" : def === null || def === undefined ? "; no default" : `; default ${def}`),
          testid: `behavior-${name}-param-${key}`,
        }),
      );
      params.set(key, input);
      paramBox.append(el("label", {}, key, input));
    }
    const status = el("span", { class: "dim", testid: `behavior-${name}-status` }, "");
    const bar = el("span", { class: "bar", title: "activation" }, el("i", { style: { width: "0%" } }));
    const card = el(
      "div",
      { class: "card", testid: `behavior-${name}` },
      el(
        "div",
        { class: "head" },
        enabled,
        el("span", { class: "name" }, name),
        el("span", { class: "dim" }, kind + (config.dominant ? ", dominant" : "")),
        el("span", { style: { marginLeft: "auto" } }, bar),
        el("label", { class: "dim" }, "priority ", priority),
      ),
      paramBox,
      status,
    );
    const entry = { name, kind, card, enabled, priority, params, status, bar, dirty: false, scenario: config };
    const markDirty = () => {
      entry.dirty = true;
      card.classList.add("dirty");
    };
    enabled.addEventListener("change", markDirty);
    priority.addEventListener("input", markDirty);
    for (const input of params.values()) input.addEventListener("input", markDirty);
    this.behaviors.set(name, entry);
    this.cards.append(card);
    return entry;
  }

  // The command in force (latched control/behaviors) shown in the cards the operator has not edited.
  applyInForce(command) {
    const listed = new Map(command.behaviors.map((a) => [a.name, a]));
    for (const entry of this.behaviors.values()) {
      if (entry.dirty) continue;
      const a = listed.get(entry.name);
      entry.enabled.checked = !!a?.enabled;
      if (a) {
        entry.priority.value = String(a.priority);
        for (const p of a.parameters) {
          const input = entry.params.get(p.key);
          if (input) input.value = String(p.value);
        }
      }
    }
  }

  revert() {
    for (const entry of this.behaviors.values()) {
      entry.dirty = false;
      entry.card.classList.remove("dirty");
    }
    const command = this.ctx.store.latest[TOPICS.behaviors];
    if (command) this.applyInForce(command);
  }

  sendBehaviors(allOff = false) {
    const behaviors = [];
    for (const entry of this.behaviors.values()) {
      const parameters = [];
      for (const [key, input] of entry.params) {
        if (input.value.trim() === "") continue;
        const value = Number(input.value);
        if (!Number.isFinite(value)) {
          logLine(`behaviour ${entry.name}: ${key} '${input.value}' is not a number; nothing sent`, "error");
          return;
        }
        parameters.push({ key, value });
      }
      const priority = Number(entry.priority.value);
      behaviors.push({
        name: entry.name,
        enabled: allOff ? false : entry.enabled.checked,
        priority: Number.isFinite(priority) && priority >= 0 ? priority : 1,
        parameters,
      });
    }
    const sent = this.ctx.publish(TOPICS.behaviors, { header: zeroHeader(), task_id: TASK_ID, behaviors });
    if (sent) {
      const on = behaviors.filter((x) => x.enabled).map((x) => x.name);
      logLine(`behaviours sent: ${on.length ? on.join(", ") : "all off"}`);
      for (const entry of this.behaviors.values()) {
        entry.dirty = false;
        entry.card.classList.remove("dirty");
        if (allOff) entry.enabled.checked = false;
      }
    }
  }

  request(kindName, newTask = {}) {
    const what = `mission request ${kindName.replace(/^REQUEST_/, "").toLowerCase()}`;
    return this.ctx.publishKind(TOPICS.missionRequest, "RequestKind", kindName, { new_task: newTask }, what);
  }

  addTask() {
    const t = this.task;
    const codec = this.ctx.conn.codec(TOPICS.missionRequest);
    if (!codec) return this.ctx.publish(TOPICS.missionRequest, {});
    const id = t.id.value.trim();
    const x = Number(t.x.value);
    const y = Number(t.y.value);
    const depth = Number(t.depth.value);
    if (!id || ![x, y, depth].every(Number.isFinite)) {
      logLine("add task: an id and numeric x, y and depth are needed", "error");
      return;
    }
    const task = {
      id,
      kind: codec.enumValue("TaskKind", "TASK_GOTO"),
      has_target: true,
      has_depth: true,
      target_E_m: { x, y, z: depth },
      speed_mps: Number(t.speed.value) || 0,
      tolerance_m: Number(t.tolerance.value) || 0,
      timeout_s: Number(t.timeout.value) || 0,
      free: t.free.checked,
      behaviors: [],
    };
    if (this.request("REQUEST_ADD_TASK", task)) {
      const m = id.match(/^(.*?)(\d+)$/);
      t.id.value = m ? `${m[1]}${Number(m[2]) + 1}` : `${id}2`;
    }
  }

  onMessage(topic, sample) {
    if (topic === TOPICS.behaviors) {
      for (const a of sample.behaviors) if (!this.behaviors.has(a.name)) this.addBehavior(a.name, {});
      this.applyInForce(sample);
      const on = sample.behaviors.filter((a) => a.enabled).map((a) => a.name);
      setText(
        this.inForce,
        `in force: ${on.length ? on.join(", ") : "all off"}${sample.task_id ? ` (task ${sample.task_id})` : ""} from ${sample.header.source_id || "?"}`,
      );
    } else if (topic === TOPICS.behaviorStatus) {
      for (const s of sample.behaviors) if (!this.behaviors.has(s.name)) this.addBehavior(s.name, { enabled: s.enabled });
    }
  }

  update() {
    const store = this.ctx.store;
    const status = store.latest[TOPICS.behaviorStatus];
    if (status) {
      for (const s of status.behaviors) {
        const entry = this.behaviors.get(s.name);
        if (!entry) continue;
        entry.bar.firstChild.style.width = `${Math.round(100 * Math.max(0, Math.min(1, s.activation)))}%`;
        const c = s.contribution;
        const parts = [];
        if (c.heading_active) parts.push(`heading ${fmt(c.heading_deg, 0)} deg`);
        if (c.depth_active) parts.push(`depth ${fmt(c.depth_m, 1)} m`);
        if (c.surge_active) parts.push(`surge ${fmt(c.surge_mps, 2)} m/s`);
        if (c.sway_active) parts.push(`sway ${fmt(c.sway_mps, 2)} m/s`);
        setText(
          entry.status,
          `${s.enabled ? "on" : "off"}, activation ${fmt(s.activation, 2)}${parts.length ? `: ${parts.join(", ")}` : ""}`,
        );
      }
    }
    const mission = store.latest[TOPICS.missionStatus];
    if (mission) {
      const codec = this.ctx.conn.codec(TOPICS.missionStatus);
      const state = codec ? codec.enumName("MissionState", mission.state).replace(/^MISSION_/, "") : mission.state;
      setText(this.missionFields.mission_id, mission.mission_id || "-");
      setText(this.missionFields.revision, mission.revision);
      setText(this.missionFields.state, state);
      setText(this.missionFields.current_task, mission.current_task || "-");
      setText(this.missionFields.task_elapsed_s, `${fmt(mission.task_elapsed_s, 1)} s`);
      this.progress.firstChild.style.width = `${Math.round(100 * Math.max(0, Math.min(1, mission.task_progress)))}%`;
      const lines = mission.history.join("\n");
      if (this.history.dataset.lines !== lines) {
        this.history.dataset.lines = lines;
        this.history.replaceChildren(...mission.history.map((h) => el("li", {}, h)));
      }
    }
    const plan = store.latest[TOPICS.missionPlan];
    if (plan && this.planList.dataset.revision !== `${plan.mission_id}/${plan.revision}`) {
      this.planList.dataset.revision = `${plan.mission_id}/${plan.revision}`;
      const codec = this.ctx.conn.codec(TOPICS.missionPlan);
      setText(this.planInfo, `${plan.mission_id} revision ${plan.revision}: ${plan.reason || "-"}, cost ${fmt(plan.estimated_cost, 1)} m`);
      this.planList.replaceChildren(
        ...plan.tasks.map((task) => {
          const kind = codec ? codec.enumName("TaskKind", task.kind).replace(/^TASK_/, "").toLowerCase() : task.kind;
          const where = task.has_target ? ` (${fmt(task.target_E_m.x, 1)}, ${fmt(task.target_E_m.y, 1)})` : "";
          const depth = task.has_depth ? ` at ${fmt(task.target_E_m.z, 1)} m` : "";
          return el("li", {}, `${task.id}: ${kind}${where}${depth}${task.free ? ", free" : ""}`);
        }),
      );
    }
  }
}
