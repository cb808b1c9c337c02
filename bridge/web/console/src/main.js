// DEVRE operator console: wires the connection to the store, the views and the panels, runs the
// render loop and exposes window.devre for tests and tools.
//
//   GET api/scenario   the scenario (instances, reactive section, behaviour contract, world, publish)
//   GET api/world      the world's depths (world.js)
//   WS  /              Foxglove WebSocket protocol v1 (connection.js); ?token= passed on
//
// window.devre = {connected, channels, latest: {topic: sample}, frames, fps, xy, scenario, ...}

import { Connection } from "./connection.js";
import { Store, Series, Track } from "./store.js";
import { World } from "./world.js";
import { TOPICS } from "./contract.js";
import { XYView } from "./views/xy.js";
import { ZView } from "./views/z.js";
import { ThreeView } from "./views/three_view.js";
import { MonitorPanel } from "./panels/monitor.js";
import { CommandsPanel } from "./panels/commands.js";
import { TeleopPanel } from "./panels/teleop.js";
import { CalibrationPanel } from "./panels/calibration.js";
import { SourcesPanel } from "./panels/sources.js";
import { LoggingPanel } from "./panels/logging.js";
import { SafetyPanel } from "./panels/safety.js";
import { el, logLine, rad, setText } from "./util.js";
import { zeroHeader } from "./codec.js";
import { Fleet, splitTopic } from "./fleet.js";

const PANEL_PERIOD_MS = 200; // panels refresh at 5 Hz; views at the frame rate when something moved
const SONAR_STALE_MS = 2000; // a transducer silent this long is not drawn

const params = new URLSearchParams(location.search);
const token = params.get("token");
const tokenQuery = token ? `?token=${encodeURIComponent(token)}` : "";

async function loadScenario() {
  try {
    const response = await fetch(`api/scenario${tokenQuery}`);
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    return await response.json();
  } catch (err) {
    logLine(`/api/scenario: ${err.message}; showing what the bus says`, "warn");
    return null;
  }
}

// What every view and panel shares.
function makeState(store, conn) {
  const state = {
    store,
    conn,
    scenario: null,
    world: null,
    navTrack: new Track(),
    truthTrack: new Track(),
    fleet: new Fleet(), // a fleet's vehicles (fleet.js); empty for one vehicle
    series: {
      navDepth: new Series(),
      trueDepth: new Series(),
      setpointDepth: new Series(),
      bottom: new Series(),
    },
    sonar: new Map(), // transducer -> {sample, arrival}
    lastStampArrival: null,
    // newest scenario time on the time axes [s], advanced smoothly between samples
    nowS() {
      if (store.lastStampNs === null || store.t0Ns === null) return null;
      const base = (store.lastStampNs - store.t0Ns) / 1e9;
      const since = this.lastStampArrival === null ? 0 : Math.min(1, (performance.now() - this.lastStampArrival) / 1000);
      return base + since;
    },
    // The sonar's latest readings as beams in {E}, placed at the navigation pose.
    sonarBeams(nav) {
      const beams = [];
      const now = performance.now();
      const codec = conn.codec(TOPICS.sonar);
      const psi = rad(nav.heading_deg);
      const c = Math.cos(psi);
      const s = Math.sin(psi);
      for (const [transducer, { sample: r, arrival }] of this.sonar) {
        if (now - arrival > SONAR_STALE_MS) continue;
        const m = r.mount_G_m;
        const a = r.axis_G;
        const echo = codec ? codec.enumName("RangeStatus", r.status) === "RANGE_ECHO" : r.status === 0;
        const x0 = nav.x_m + m.x * c - m.y * s;
        const y0 = nav.y_m + m.x * s + m.y * c;
        const z0 = nav.depth_m + m.z;
        const ax = a.x * c - a.y * s;
        const ay = a.x * s + a.y * c;
        beams.push({
          transducer,
          horizontal: Math.hypot(a.x, a.y) > 0.7,
          bearing_G: Math.atan2(a.y, a.x),
          aperture_deg: r.aperture_deg,
          mount_G: m,
          axis_G: a,
          x0,
          y0,
          z0,
          echo,
          length_m: echo ? r.range_m : r.max_range_m,
          hitX: x0 + ax * r.range_m,
          hitY: y0 + ay * r.range_m,
          hitZ: z0 + a.z * r.range_m,
        });
      }
      return beams;
    },
  };
  return state;
}

async function main() {
  const store = new Store();
  const wsUrl = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/${tokenQuery}`;
  const conn = new Connection(wsUrl);
  const state = makeState(store, conn);

  const xy = new XYView(document.getElementById("canvas-xy"), state);
  const z = new ZView(document.getElementById("canvas-z"), state);
  let three = null;
  try {
    three = new ThreeView(document.getElementById("canvas-three"), state);
  } catch (err) {
    logLine(`3D view unavailable: ${err.message}`, "error");
  }

  // Publishing: the bridge decides (serverInfo capability clientPublish); /api/scenario says the
  // same before the socket is up. Every command control carries class "cmd".
  const ctx = {
    conn,
    store,
    state,
    publish: (topic, sample) => conn.publish(topic, sample),
    // Publishes `fields` with its `kind` the enumerator `kindName` of `enumName` and a zero header,
    // and logs "`what` sent"; false (said in the log) when the contract has no such enumerator.
    publishKind(topic, enumName, kindName, fields, what) {
      const codec = conn.codec(topic);
      if (!codec) return conn.publish(topic, {}); // logs why not
      let kind;
      try {
        kind = codec.enumValue(enumName, kindName);
      } catch (err) {
        logLine(err.message, "error");
        return false;
      }
      const sent = conn.publish(topic, { header: zeroHeader(), ...fields, kind });
      if (sent) logLine(`${what} sent`);
      return sent;
    },
    canPublish: () => conn.canPublish,
    cmd(node) {
      node.classList.add("cmd");
      node.disabled = !conn.canPublish;
      return node;
    },
    note() {
      return el("div", { class: "disabled-note watch-note", hidden: conn.canPublish }, "Watch only: commands are disabled.");
    },
  };

  const teleop = new TeleopPanel(document.getElementById("tab-teleop"), ctx);
  const panels = [
    new MonitorPanel(document.getElementById("tab-monitor"), ctx),
    new CommandsPanel(document.getElementById("tab-commands"), ctx),
    teleop,
    new CalibrationPanel(document.getElementById("tab-calibration"), ctx),
    new SourcesPanel(document.getElementById("tab-sources"), ctx),
    new LoggingPanel(document.getElementById("tab-logging"), ctx),
    new SafetyPanel(document.getElementById("tab-safety"), ctx),
  ];

  // window.devre: read-only views of the console's state for tests and tools
  const devre = {
    get connected() {
      return conn.connected;
    },
    get canPublish() {
      return conn.canPublish;
    },
    get channels() {
      return [...conn.channels.values()].map((c) => ({ id: c.id, topic: c.topic, schemaName: c.schemaName, error: c.error }));
    },
    get latest() {
      return store.latest;
    },
    get received() {
      return conn.received;
    },
    frames: 0,
    fps: 0,
    get xy() {
      return xy.exposed();
    },
    get teleop() {
      return teleop.exposed();
    },
    get scenario() {
      return state.scenario;
    },
    // a fleet: the selected vehicle, and each vehicle's newest pose and acoustic fix
    get vehicle() {
      return conn.vehicle;
    },
    get fleet() {
      const out = {};
      for (const [name, v] of state.fleet.vehicles) {
        out[name] = { nav: v.nav ? { x_m: v.nav.x_m, y_m: v.nav.y_m, depth_m: v.nav.depth_m } : null, fix: v.fix, fixes: v.fixes };
      }
      return out;
    },
    get world() {
      const w = state.world;
      return w ? { rows: w.rows, cols: w.cols, res: w.res, minDepth: w.minDepth, maxDepth: w.maxDepth } : null;
    },
    renders: { xy: 0, z: 0, three: 0, panels: 0 },
    timing: {},
  };
  window.devre = devre;
  Object.defineProperty(devre, "views", { value: { xy, z, three }, enumerable: false }); // for debugging

  // A fleet: the vehicle whose panels, commands and views the page shows.
  const vehicleSelect = document.getElementById("vehicle-select");
  function selectVehicle(name) {
    const v = state.fleet.get(name);
    if (!v) return;
    conn.vehicle = name;
    vehicleSelect.value = name;
    state.navTrack = v.navTrack;
    state.truthTrack = v.truthTrack;
    for (const topic of Object.keys(store.latest)) {
      if (!conn.shared.has(topic)) delete store.latest[topic];
    }
    for (const s of Object.values(state.series)) s.clear();
    state.sonar.clear();
    xy.clearHits?.();
    if (v.localMap) xy.setLocalMap(v.localMap);
    xy.dirty = true;
    if (three) three.dirty = true;
    for (const p of panels) p.onVehicle?.(name);
    logLine(`vehicle ${name}: its panels and commands`);
  }
  vehicleSelect.addEventListener("change", () => selectVehicle(vehicleSelect.value));

  // Store feeding and the derived series.
  conn.on("message", (busTopic, sample, info) => {
    // A fleet's vehicle's topic: kept for the views; the selected vehicle's goes on to the panels
    // under its declared name.
    const { vehicle, topic: declared } = splitTopic(busTopic);
    if (state.fleet.size > 0) {
      if (vehicle) {
        if (state.fleet.add(vehicle, declared, sample, TOPICS)) {
          xy.dirty = true;
          if (three) three.dirty = true;
        }
        if (vehicle !== conn.vehicle) return;
      } else if (busTopic === TOPICS.acousticRx && state.fleet.addReception(sample)) {
        xy.dirty = true;
      }
    }
    const topic = vehicle && vehicle === conn.vehicle ? declared : busTopic;
    const inFleet = state.fleet.size > 0; // the fleet's tracks are the selected vehicle's already
    if (topic === TOPICS.clock) {
      // time axes in scenario seconds: from its start (real time) or its own clock (lockstep)
      const origin = sample.lockstep || !(sample.epoch_ns > 0) ? 0 : sample.epoch_ns;
      if (store.setOrigin(origin)) for (const s of Object.values(state.series)) s.clear();
    }
    store.add(topic, sample, info.arrival);
    if (sample.header && sample.header.stamp_ns === store.lastStampNs) state.lastStampArrival = info.arrival;
    const t = store.t(sample);
    switch (topic) {
      case TOPICS.navState:
        if (!inFleet) state.navTrack.push(sample.x_m, sample.y_m, sample.depth_m);
        if (t !== null) {
          state.series.navDepth.push(t, sample.depth_m);
          const bottom = state.world?.depthAt(sample.x_m, sample.y_m);
          state.series.bottom.push(t, bottom ?? NaN);
        }
        xy.dirty = true;
        break;
      case TOPICS.simState:
        if (!inFleet) state.truthTrack.push(sample.position_E_m.x, sample.position_E_m.y, sample.position_E_m.z);
        if (t !== null) state.series.trueDepth.push(t, sample.position_E_m.z);
        xy.dirty = true;
        break;
      case TOPICS.setpoint:
        if (t !== null) state.series.setpointDepth.push(t, sample.depth_active ? sample.depth_m : NaN);
        break;
      case TOPICS.sonar: {
        state.sonar.set(sample.transducer, { sample, arrival: info.arrival });
        const nav = store.latest[TOPICS.navState];
        if (nav) {
          const beam = state.sonarBeams(nav).find((b) => b.transducer === sample.transducer);
          if (beam?.echo) {
            if (beam.horizontal) xy.addHit(beam.hitX, beam.hitY);
            three?.addHit(beam.hitX, beam.hitY, beam.hitZ);
          }
        }
        xy.dirty = true;
        if (three) three.dirty = true;
        break;
      }
      case TOPICS.localMap:
        xy.setLocalMap(sample);
        break;
      case TOPICS.missionPlan:
        xy.dirty = true;
        break;
      case TOPICS.missionEvents: {
        const codec = conn.codec(topic);
        const kind = codec ? codec.enumName("EventKind", sample.kind).replace(/^EVENT_/, "") : sample.kind;
        logLine(`event ${kind}${sample.task_id ? ` [${sample.task_id}]` : ""}: ${sample.detail}`);
        break;
      }
      case TOPICS.simContact:
        logLine(`contact with the ${sample.surface} at ${sample.speed_mps.toFixed(2)} m/s (${sample.count} so far)`, "warn");
        break;
      default:
        break;
    }
    for (const p of panels) p.onMessage?.(topic, sample);
  });

  // Connection and publish state in the top bar, the watch-only note, the command controls.
  const connBadge = document.getElementById("conn-state");
  const pubBadge = document.getElementById("publish-state");
  const watchNote = document.getElementById("watch-only");
  function showPublishState() {
    const connected = conn.connected;
    setText(connBadge, connected ? "connected" : conn.state === "connecting" ? "connecting" : "disconnected");
    connBadge.className = `badge ${connected ? "good" : "bad"}`;
    const scenarioSaysNo = state.scenario && state.scenario.publish === false;
    const can = conn.canPublish;
    setText(pubBadge, !connected ? "-" : can ? "commands enabled" : "watch only");
    pubBadge.className = `badge ${!connected ? "" : can ? "good" : "warn"}`;
    pubBadge.title = token ? "opened with a token" : "opened without a token";
    watchNote.hidden = !(connected ? !can : scenarioSaysNo);
    for (const node of document.querySelectorAll(".cmd")) node.disabled = !can;
    for (const node of document.querySelectorAll(".watch-note")) node.hidden = can;
    for (const p of panels) p.onPublishState?.(can);
  }
  conn.on("state", showPublishState);
  conn.on("channels", () => {
    for (const p of panels) p.onChannels?.();
  });

  document.getElementById("token-form").addEventListener("submit", (e) => {
    e.preventDefault();
    const value = document.getElementById("token-input").value.trim();
    const next = new URLSearchParams(location.search);
    if (value) next.set("token", value);
    else next.delete("token");
    location.search = next.toString();
  });

  // Layout and view toolbar.
  const grid = document.getElementById("view-grid");
  for (const button of document.querySelectorAll("[data-layout]")) {
    button.addEventListener("click", () => {
      grid.className = `layout-${button.dataset.layout}`;
      for (const b of document.querySelectorAll("[data-layout]")) b.classList.toggle("on", b === button);
      xy.dirty = true;
      if (three) three.dirty = true;
    });
  }
  const toggles = document.getElementById("xy-toggles");
  const layerNames = { bathymetry: "depths", contours: "contours", localMap: "local map", sensed: "sensed", truth: "true", sonar: "sonar", plan: "plan" };
  for (const [key, label] of Object.entries(layerNames)) {
    const box = el("input", { type: "checkbox", checked: xy.layers[key], testid: `layer-${key}` });
    box.addEventListener("change", () => {
      xy.layers[key] = box.checked;
      xy.dirty = true;
    });
    toggles.append(el("label", {}, box, ` ${label}`));
  }
  document.getElementById("xy-fit").addEventListener("click", () => {
    xy.setFollow(false);
    xy.fit();
  });
  document.getElementById("xy-follow").addEventListener("change", (e) => xy.setFollow(e.target.checked));
  document.getElementById("three-follow").addEventListener("change", (e) => {
    if (three) {
      three.follow = e.target.checked;
      three.dirty = true;
    }
  });
  for (const tab of document.querySelectorAll("[data-tab]")) {
    tab.addEventListener("click", () => {
      for (const t of document.querySelectorAll("[data-tab]")) t.classList.toggle("on", t === tab);
      for (const s of document.querySelectorAll(".tab")) s.classList.toggle("on", s.id === `tab-${tab.dataset.tab}`);
    });
  }

  // Render loop: views redraw when something moved; fps measured over ~1 s windows.
  const fpsNode = document.getElementById("fps");
  const rxNode = document.getElementById("rx-rate");
  const timeNode = document.getElementById("server-time");
  let windowStart = performance.now();
  let windowFrames = 0;
  let windowReceived = 0;
  let lastPanels = 0;
  const visible = (canvas) => canvas.offsetParent !== null && canvas.clientWidth > 0;
  // what each part of a frame costs when it draws [ms, moving average]
  function timed(name, fn) {
    const start = performance.now();
    let drew = false;
    try {
      drew = fn();
    } catch (err) {
      console.error(err);
    }
    if (!drew) return;
    devre.renders[name] = (devre.renders[name] || 0) + 1;
    const ms = performance.now() - start;
    devre.timing[name] = devre.timing[name] === undefined ? ms : 0.9 * devre.timing[name] + 0.1 * ms;
  }
  function frame(now) {
    devre.frames++;
    windowFrames++;
    if (now - windowStart >= 1000) {
      devre.fps = (windowFrames * 1000) / (now - windowStart);
      setText(fpsNode, devre.fps.toFixed(0));
      setText(rxNode, (((conn.received - windowReceived) * 1000) / (now - windowStart)).toFixed(0));
      windowReceived = conn.received;
      windowStart = now;
      windowFrames = 0;
    }
    timed("xy", () => visible(xy.canvas) && xy.render());
    timed("z", () => visible(z.canvas) && z.render());
    if (three) timed("three", () => visible(three.canvas) && three.render());
    if (now - lastPanels >= PANEL_PERIOD_MS) {
      lastPanels = now;
      timed("panels", () => {
        for (const p of panels) {
          try {
            p.update(now);
          } catch (err) {
            console.error(err);
          }
        }
        return true;
      });
      const ns = conn.serverTimeNs ?? store.lastStampNs;
      if (ns !== null && ns !== undefined) {
        setText(timeNode, ns > 1e17 ? new Date(ns / 1e6).toLocaleTimeString() : `${(ns / 1e9).toFixed(1)} s`);
      }
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  // The scenario and its world, then the socket.
  showPublishState();
  const scenario = await loadScenario();
  state.scenario = scenario;
  if (scenario) {
    setText(document.getElementById("scenario-name"), scenario.name || "(no scenario)");
    document.getElementById("scenario-name").title = scenario.description || "";
    setText(document.getElementById("scenario-mode"), scenario.mode || "-");
    document.getElementById("scenario-lockstep").hidden = !scenario.lockstep;
    document.title = `DEVRE console - ${scenario.name || "bus"}`;
    conn.shared = new Set(scenario.shared_topics ?? []);
    if (scenario.vehicles?.length) {
      state.fleet = new Fleet(scenario.vehicles);
      for (const name of scenario.vehicles) vehicleSelect.append(el("option", { value: name }, name));
      vehicleSelect.parentElement.hidden = false;
      selectVehicle(scenario.vehicles[0]);
    }
  }
  for (const p of panels) p.onScenario?.(scenario);
  showPublishState();
  conn.connect();
  if (scenario?.world) {
    try {
      const world = await World.load(scenario.world, tokenQuery);
      state.world = world;
      xy.setWorld(world);
      three?.setWorld(world);
      logLine(`world ${world.name}: ${world.rows} x ${world.cols} cells of ${world.res} m, depth ${world.minDepth.toFixed(1)} .. ${world.maxDepth.toFixed(1)} m`);
    } catch (err) {
      logLine(`world: ${err.message}`, "error");
    }
  }
}

main();
