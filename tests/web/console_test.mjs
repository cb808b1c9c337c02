// The operator console against a running system: `devre run` hosts a scenario with a `console`
// component (the web bridge, port 0, a token from $DEVRE_CONSOLE_TOKEN); Debian's chromium,
// headless under Playwright, opens the page with the token; a Node-side Foxglove client (the npm
// @foxglove/ws-protocol client, decoding with the advertised schemas on its own) watches the bus
// through the same bridge and judges what the page's commands did:
//   page loads and connects, shows the latched state in force; without the token it only watches
//   sensor values update (compass value changes, its age stays small)
//   the XY view: north up, east right over the world's terrain; the vehicle drawn where nav/state says
//   the 3D view renders (its canvas is not blank; saved to out/console/3d.png)
//   the render loop's frames per second while the run goes on (printed)
//   calibration: a zero-depth pressure entered, then "zero depth here", each seen on nav/state
//   sources: compass1 off, then virtual again, seen on sensors/compass
//   teleoperation: the on-screen joystick dragged gives thrust on actuators/thrusters; released,
//   zero within 0.5 s; the same with a gamepad's deadman (the Gamepad API faked in the page)
//   commands: a behaviour enabled with a parameter (control/behaviors, control/behavior_status),
//   all off, a mission start (mission/request); logging: the recorder started and stopped;
//   safety: a leak injected with `devre fault` warns, Reset refused while it holds, accepted after
// One line per check; exit 1 if any failed.
//
//   node tests/web/console_test.mjs --devre build/bin/devre \
//        --scenario tests/data/scenarios/console_dock.yaml --domain 32
//   options: --chromium /usr/bin/chromium  --out out/console  --headful 1
import fs from "node:fs";
import path from "node:path";
import crypto from "node:crypto";
import { chromium } from "playwright-core";
import { parseIDL } from "@foxglove/omgidl-parser";

import { CHROMIUM_ARGS, bridge_address, check, connect, consoleArgs, devre, eventually, failed, stop } from "./support.mjs";
import { decodePng, luminanceStddev, pixelAt } from "./png.mjs";
import { TOPICS as T } from "../../bridge/web/console/src/contract.js";

const opt = consoleArgs({ scenario: "tests/data/scenarios/console_dock.yaml", domain: "32", out: "out/console" });
fs.mkdirSync(opt.out, { recursive: true });

const VIEWPORT = { width: 1600, height: 950 };
const RHO_G = 1025 * 9.81; // the vehicle file's water (scenarios/vehicles/garbi.yaml)
const TOKEN = crypto.randomBytes(12).toString("hex");

const seconds = (ms) => `${(ms / 1000).toFixed(2)} s`;
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;

// The enumerators of a channel's schema: {EnumShortName: {ENUMERATOR: value}}.
function enums(channel) {
  const out = {};
  for (const d of parseIDL(channel.schema)) {
    if (d.aggregatedKind === "module" && d.definitions.every((c) => c.isConstant)) {
      out[d.name.split("::").pop()] = Object.fromEntries(d.definitions.map((c) => [c.name, c.value]));
    }
  }
  return out;
}

// Messages of a topic the Node client received, {t: arrival (Date.now() ms), msg}, oldest first.
const arrivals = new Map();
function track(bus, topic) {
  bus.subscribe(topic);
  arrivals.set(topic, []);
}
function since(topic, t0, filter = () => true) {
  return (arrivals.get(topic) || []).filter((m) => m.t >= t0 && filter(m.msg));
}
function latest(topic, filter = () => true) {
  const list = arrivals.get(topic) || [];
  for (let i = list.length - 1; i >= 0; i--) if (filter(list[i].msg)) return list[i];
  return null;
}
const num = (v) => (typeof v === "bigint" ? Number(v) : v);
const escapeRe = (s) => s.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");

// Time in the system is read off the samples' stamps [ns, BigInt], never off a sleep: the
// scenario's clock "now" is the newest nav/state stamp (navigation publishes at 20 Hz here).
const stampOf = (msg) => BigInt(msg.header.stamp_ns);
const ns = (s) => BigInt(Math.round(s * 1e9));
function clockNs() {
  const n = latest(T.navState);
  return n ? stampOf(n.msg) : null;
}
// A sample of `topic` stamped at or after `atNs` once one has arrived, or null after `ms`.
async function reaches(topic, atNs, ms) {
  return (await eventually(() => latest(topic, (m) => stampOf(m) >= atNs), ms)) ?? null;
}
// Waits until the scenario's clock is `s` seconds past `fromNs` (now by default); throws if it
// does not get there within `ms`.
async function scenarioAdvances(s, fromNs = clockNs(), ms = 5000 + 2000 * s) {
  if (fromNs === null) throw new Error("no nav/state sample yet: the scenario's clock is not known");
  const got = await reaches(T.navState, fromNs + ns(s), ms);
  if (!got) throw new Error(`the scenario's clock did not get ${s} s further within ${seconds(ms)} (newest nav/state stamp ${clockNs()})`);
  return got;
}

// Waits until fn(arg) holds in the page (checked every frame); throws naming `what` if it does
// not within `ms`.
async function pageUntil(page, what, fn, arg, ms = 10000) {
  try {
    return await page.waitForFunction(fn, arg, { timeout: ms });
  } catch (e) {
    throw new Error(`${what}: not within ${seconds(ms)} (${String(e.message).split("\n")[0]})`);
  }
}
// Waits until the page has drawn `view` (xy, z, three or panels) again after this call, so that
// what it shows reflects the page's state as of the call.
async function drawnAgain(page, view, ms = 5000) {
  const n = await page.evaluate((v) => window.devre.renders[v] ?? 0, view);
  await pageUntil(page, `the page drawing its ${view} again`, ([v, k]) => (window.devre.renders[v] ?? 0) > k, [view, n], ms);
}

const bin = opt.devre;
const argv = ["run", opt.scenario, "--domain", opt.domain];
if (!fs.existsSync(opt.devre)) {
  console.log(`FAIL the devre binary ${opt.devre} does not exist`);
  process.exit(1);
}
const started = Date.now();
const system = devre(bin, argv, { DEVRE_CONSOLE_TOKEN: TOKEN });
let browser = null;
let bus = null;
const pageErrors = [];
try {
  // --- the system and the bridge
  const address = await bridge_address(system, 60000);
  const base = `http://${address}/`;
  console.log(`bridge at ${base} (${seconds(Date.now() - started)} after start)`);

  bus = await connect(address, `?token=${TOKEN}`);
  const topics = [T.navState, T.navCalibration, T.thrusters, T.compass, T.depth, T.sources, T.teleop];
  for (const t of topics) track(bus, t);
  // support.mjs keeps every message per topic (after this listener's turn has come, listeners run
  // in order); note each one's arrival on the wall clock the page's Date.now() also reads
  bus.client.on("message", () => {
    for (const [topic, list] of bus.messages) {
      const mine = arrivals.get(topic);
      if (!mine) continue;
      while (mine.length < list.length) mine.push({ t: Date.now(), msg: list[mine.length].msg });
    }
  });
  const E = {
    source: enums(bus.channels.get(T.compass)).Source,
    sourceMode: enums(bus.channels.get(T.sources)).SourceMode,
  };
  const scenario = await (await fetch(`${base}api/scenario?token=${TOKEN}`)).json();
  const world = scenario.world;
  const depths = world ? new Float32Array((await (await fetch(`${base}api/world`)).arrayBuffer())) : null;
  check(!!world && depths.length === world.rows * world.cols, "the bridge serves the scenario and its world",
    world ? `${scenario.name}: ${world.rows} x ${world.cols} cells of ${world.resolution_m} m` : "no world");

  // --- the page
  browser = await chromium.launch({ executablePath: opt.chromium, headless: !opt.headful, args: CHROMIUM_ARGS });
  const context = await browser.newContext({ viewport: VIEWPORT });
  const page = await context.newPage();
  page.on("pageerror", (e) => pageErrors.push(`page error: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error") pageErrors.push(`console error: ${m.text()}`);
  });
  const t0 = Date.now();
  await page.goto(`${base}?token=${TOKEN}`);
  const up = await eventually(() => page.evaluate(() => window.devre?.connected && window.devre.channels.length > 0 && window.devre.canPublish), 15000, 100);
  const nch = await page.evaluate(() => window.devre?.channels.length ?? 0);
  check(!!up, "the page loads, connects and may publish with the token", `${nch} channels in ${seconds(Date.now() - t0)}`);
  if (!up) throw new Error("the page did not connect; nothing more to check");

  // --- the latched state in force when the page came (the bridge sends each writer's newest sample
  // on subscription): the source selection and the calibration
  {
    const got = await eventually(async () => {
      const by = await page.locator("[data-testid=sources-by]").textContent();
      const zero = await page.locator("[data-testid=calib-zero-pressure]").textContent();
      return by !== "-" && zero !== "-" ? { by, zero } : null;
    }, 5000, 100);
    const modes = await page.locator("[data-testid=source-mode-compass1]").textContent().catch(() => "?");
    check(!!got, "the page shows the latched state in force: the source selection (system/sources) and the calibration (nav/calibration)",
      got ? `selection from ${got.by} (compass1 ${modes}), zero-depth pressure ${got.zero}` : "not within 5 s");
  }

  // --- watch only without the token
  {
    const watcher = await context.newPage();
    await watcher.goto(base);
    const watching = await eventually(() => watcher.evaluate(() => window.devre?.connected && !window.devre.canPublish), 15000, 100);
    const state = await watcher.evaluate(() => ({
      note: !document.querySelector("[data-testid=watch-only-note]").hidden,
      badge: document.querySelector("[data-testid=publish-state]").textContent,
      disabled: [...document.querySelectorAll(".cmd")].every((b) => b.disabled),
      commands: document.querySelectorAll(".cmd").length,
      zero: document.querySelector("[data-testid=calib-zero-here]").disabled,
    }));
    check(!!watching && state.note && state.disabled && state.zero && state.commands > 10,
      "without the token the page only watches: every command control disabled, the note shown",
      `${state.commands} controls, badge '${state.badge}'`);
    await watcher.close();
  }

  // --- sensor values update
  {
    const testid = "sensor-value-compass1";
    const seen = new Set();
    const tStart = Date.now();
    const ok = await eventually(async () => {
      const v = await page.locator(`[data-testid=${testid}]`).textContent({ timeout: 1000 }).catch(() => null);
      if (v) seen.add(v);
      return seen.size >= 3;
    }, 8000, 150);
    // its age at five panel refreshes, 0.2 s of the scenario apart
    const ages = [];
    for (let i = 0; i < 5; i++) {
      if (i > 0) await scenarioAdvances(0.2);
      await drawnAgain(page, "panels");
      ages.push(Number(await page.locator("[data-testid=sensor-age-compass1]").textContent()));
    }
    const src = await page.locator("[data-testid=sensor-source-compass1]").textContent();
    check(!!ok && Math.max(...ages) <= 1.0 && src === "VIRTUAL", "sensor values update: compass1's value changes, its age stays small",
      `${seen.size} values in ${seconds(Date.now() - tStart)} (${[...seen].slice(0, 3).join(", ")}), ages ${ages.join(" ")} s, source ${src}`);
  }

  // --- XY view: the terrain where north-up, east-right puts it
  const xyBox = await page.locator("[data-testid=view-xy]").boundingBox();
  const toCanvas = (xy, x, y) => [xy.width / 2 + (y - xy.center.y) * xy.scale_px_per_m, xy.height / 2 - (x - xy.center.x) * xy.scale_px_per_m];
  if (world) {
    await pageUntil(page, "the page loading the world", () => window.devre.world !== null);
    await page.locator("[data-testid=xy-fit]").click();
    await drawnAgain(page, "xy"); // with the world fitted to the view
    const xy = await page.evaluate(() => window.devre.xy);
    const shot = decodePng(await page.locator("[data-testid=view-xy]").screenshot({ path: path.join(opt.out, "xy.png") }));
    // a cell deep in water and one of land, each with neighbours like it, away from the vehicle
    const cell = (r, c) => depths[r * world.cols + c];
    const uniform = (r, c, pred) => [-2, 0, 2].every((dr) => [-2, 0, 2].every((dc) => pred(cell(r + dr, c + dc))));
    let land = null;
    let water = null;
    for (let r = 3; r < world.rows - 3 && !(land && water); r += 2) {
      for (let c = 3; c < world.cols - 3; c += 2) {
        const x = world.x_max_m - (r + 0.5) * world.resolution_m;
        const y = world.y_min_m + (c + 0.5) * world.resolution_m;
        if (Math.hypot(x, y) < 8) continue;
        if (!land && uniform(r, c, (d) => d < -0.5)) land = { x, y };
        if (!water && uniform(r, c, (d) => d > 5)) water = { x, y };
      }
    }
    const colourAt = (p) => {
      const [px, py] = toCanvas(xy, p.x, p.y);
      return pixelAt(shot, (px * shot.width) / xyBox.width, (py * shot.height) / xyBox.height);
    };
    const lc = land ? colourAt(land) : null;
    const wc = water ? colourAt(water) : null;
    check(!!lc && !!wc && lc[0] > lc[2] && wc[2] > wc[0] + 30,
      "the XY view draws the world north up, east right (land and deep water where /api/world has them)",
      `land (${land?.x.toFixed(1)}, ${land?.y.toFixed(1)}) rgb ${lc}, water (${water?.x.toFixed(1)}, ${water?.y.toFixed(1)}) rgb ${wc}`);
  }

  // --- the 3D view renders
  {
    await eventually(() => page.evaluate(() => window.devre.renders.three > 3), 10000, 200);
    const file = path.join(opt.out, "3d.png");
    const png = decodePng(await page.locator("[data-testid=view-3d]").screenshot({ path: file }));
    const sd = luminanceStddev(png);
    check(sd > 6, "the 3D view renders (its canvas is not blank)", `luminance stddev ${sd.toFixed(1)} (> 6; a blank canvas has 0) over ${png.width} x ${png.height}, ${file}`);
  }

  // --- frames per second while the run goes on
  {
    // the page's next six fps windows of about 1 s each, every one as the render loop ends it (it
    // sets window.devre.fps once a window; the test notes each value set, then puts fps back)
    await page.evaluate(() => {
      const d = window.devre;
      let fps = d.fps;
      d.fpsWindows = [];
      Object.defineProperty(d, "fps", {
        configurable: true,
        enumerable: true,
        get: () => fps,
        set: (v) => {
          fps = v;
          d.fpsWindows.push(v);
        },
      });
    });
    await pageUntil(page, "six fps windows of the page's render loop", () => window.devre.fpsWindows.length >= 6, undefined, 20000);
    const readings = await page.evaluate(() => {
      const d = window.devre;
      const fps = d.fps;
      const windows = d.fpsWindows.slice(0, 6);
      Object.defineProperty(d, "fps", { configurable: true, enumerable: true, writable: true, value: fps });
      delete d.fpsWindows;
      return windows;
    });
    const info = await page.evaluate(() => ({ timing: window.devre.timing, rx: document.querySelector("[data-testid=rx-rate]").textContent }));
    const timing = Object.entries(info.timing).map(([k, v]) => `${k} ${v.toFixed(1)} ms`).join(", ");
    check(mean(readings) >= 5, "the page's render loop runs with the scenario going",
      `fps ${mean(readings).toFixed(1)} (min ${Math.min(...readings).toFixed(1)}, max ${Math.max(...readings).toFixed(1)}) over 6 windows of ~1 s; ${info.rx} samples/s in; draw cost ${timing}`);
  }

  // --- calibration: a value, then zero depth here. Navigation publishes the calibration in force
  // on nav/calibration (as the zero-depth pressure it now uses) and nav/state's depth follows:
  // depth = (p - zero) / (rho g), less the depth sensor's known bias, which navigation removes
  // (Table 1: 0.068 m). The floating vehicle still bobs, so p is measured over the same 0.5 s.
  {
    await page.locator("[data-testid=tab-calibration]").click();
    await eventually(() => since(T.depth, 0).length >= 10 && latest(T.navState), 5000);
    const windowMean = (topic, field) => {
      const v = since(topic, Date.now() - 500).map((m) => m.msg[field]);
      return v.length ? mean(v) : NaN;
    };
    const depthNow = () => windowMean(T.navState, "depth_m");
    // how far nav/state's depth is from what the pressure and `zero` make it
    const offBy = (zero) => depthNow() - ((windowMean(T.depth, "pressure_bar") - zero) * 1e5) / RHO_G;
    // waits until nav/state agrees with the zero in force (its depth filter takes a second or so
    // to get there), then a second more of the scenario, and says where it is then
    const settled = async (zero) => {
      if (!(await eventually(() => Math.abs(offBy(zero)) < 0.15, 6000, 100))) return null;
      if (!(await reaches(T.navState, clockNs() + ns(1.0), 5000))) return null;
      const r = { depth: depthNow(), off: offBy(zero) };
      return Math.abs(r.off) < 0.15 ? r : null;
    };

    const before = depthNow();
    const pSet = Math.round((windowMean(T.depth, "pressure_bar") - 0.2) * 1e4) / 1e4; // 0.2 bar below the pressure here: about 2 m deep
    await page.locator("[data-testid=calib-value-input]").fill(String(pSet));
    const tValue = Date.now();
    await page.locator("[data-testid=calib-value-send]").click();
    const calValue = await eventually(() => since(T.navCalibration, tValue, (c) => Math.abs(c.zero_depth_pressure_bar - pSet) < 1e-9)[0], 5000);
    const atValue = calValue ? await settled(pSet) : null;
    const tSettled = Date.now();
    const shown = await page.locator("[data-testid=calib-zero-pressure]").textContent();
    check(!!calValue && !!atValue && atValue.depth > 1.0 && shown.startsWith(pSet.toFixed(4)),
      "a zero-depth pressure entered on the page is in force and nav/state's depth follows",
      `set ${pSet} bar: on nav/calibration after ${calValue ? seconds(calValue.t - tValue) : "never"}; depth ${before.toFixed(3)} -> ${atValue?.depth.toFixed(3)} m, ${atValue?.off.toFixed(3)} m from (p - zero) / rho g, after ${seconds(tSettled - tValue)}; the page shows ${shown}`);

    const pHere = windowMean(T.depth, "pressure_bar");
    const tHere = Date.now();
    await page.locator("[data-testid=calib-zero-here]").click();
    // navigation takes its own latest reading, less the sensor's bias (0.0068 bar): near, not
    // equal to, pHere. The floating vehicle still heaves after its start, so "zero here" means:
    // the new zero is the pressure where the command was given, and from then on nav/state's
    // depth is what the pressure and that zero make it (0 where the command was given). Within
    // 0.03 bar (0.3 m of water: the bias and half a second of heave) of the pressure at the click;
    // the zero before was 0.2 bar away.
    const calHere = await eventually(() => since(T.navCalibration, tHere)[0], 5000);
    const after = calHere ? await settled(calHere.msg.zero_depth_pressure_bar) : null;
    const zeroOff = calHere ? calHere.msg.zero_depth_pressure_bar - pHere : NaN;
    check(!!calHere && Math.abs(zeroOff) < 0.03 && !!after,
      "\"zero depth here\" makes the depth seen on nav/state zero where it was given",
      `zero ${calHere ? `${calHere.msg.zero_depth_pressure_bar.toFixed(4)} bar, ${((zeroOff * 1e5) / RHO_G).toFixed(3)} m of water from the pressure at the click (${pHere.toFixed(4)}), on nav/calibration after ${seconds(calHere.t - tHere)}` : "never on nav/calibration"}; depth ${atValue?.depth.toFixed(3)} -> ${after?.depth.toFixed(3)} m ${seconds(Date.now() - tHere)} later, ${after?.off.toFixed(3)} m from (p - zero) / rho g`);
  }

  // --- sources: compass1 off, then virtual again
  {
    await page.locator("[data-testid=tab-sources]").click();
    const fromCompass1 = (m) => m.header.source_id === "compass1";
    const isCompass1 = (mode) => (s) => s.entries.some((e) => e.device_id === "compass1" && e.mode === mode);
    await eventually(() => latest(T.compass, fromCompass1), 5000);
    const tOff = Date.now();
    await page.locator("[data-testid=source-compass1-off]").click();
    const sel = await eventually(() => since(T.sources, tOff, isCompass1(E.sourceMode.SOURCE_MODE_OFF))[0], 5000);
    const shownOff = await eventually(async () => (await page.locator("[data-testid=source-mode-compass1]").textContent()) === "off", 5000);
    // quiet from 0.5 s after the selection until the scenario's clock is 2 s past it
    await scenarioAdvances(2.0, sel ? stampOf(sel.msg) : clockNs());
    const last = latest(T.compass, fromCompass1);
    const quietFrom = sel ? sel.t + 500 : Date.now();
    const during = since(T.compass, quietFrom, fromCompass1).length;
    const others = since(T.compass, quietFrom, (m) => m.header.source_id === "compass2").length;
    check(!!sel && !!shownOff && during === 0 && others > 5,
      "compass1 switched off on the page: its samples stop on sensors/compass (compass2's go on)",
      `system/sources after ${sel ? seconds(sel.t - tOff) : "never"}; last compass1 sample ${last && sel ? seconds(last.t - sel.t) : "?"} after it; in the next ${seconds(Date.now() - quietFrom)} ${during} from compass1, ${others} from compass2`);

    const tOn = Date.now();
    await page.locator("[data-testid=source-compass1-virtual]").click();
    const back = await eventually(() => since(T.compass, tOn, (m) => fromCompass1(m) && m.header.source === E.source.SOURCE_VIRTUAL)[0], 5000);
    const shownOn = await eventually(async () => (await page.locator("[data-testid=source-mode-compass1]").textContent()) === "virtual", 5000);
    check(!!back && !!shownOn, "compass1 switched back to virtual: its samples come back",
      back ? `first compass1 sample ${seconds(back.t - tOn)} after the click, source VIRTUAL, heading ${back.msg.heading_deg.toFixed(1)} deg` : "none within 5 s");
  }

  // --- teleoperation: the on-screen joystick
  {
    await page.locator("[data-testid=tab-teleop]").click();
    const box = await page.locator("[data-testid=joystick]").boundingBox();
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    const r = box.width / 2;
    const biggest = (m) => Math.max(...Array.from(m.omega_radps, (w) => Math.abs(num(w))));
    await page.mouse.move(cx, cy);
    const logAtPress = system.log.length;
    const tDown = Date.now();
    const clockDown = clockNs();
    await page.mouse.down();
    await page.mouse.move(cx + 0.3 * r, cy - 0.8 * r, { steps: 8 });
    // the first sample of each kind since the event (the drag itself takes a while to send)
    const moving = await eventually(() => since(T.thrusters, tDown, (m) => biggest(m) > 5)[0], 5000);
    const stream = await page.evaluate(() => window.devre.teleop);
    const firstTeleop = since(T.teleop, tDown, (m) => m.deadman)[0];
    const pushed = since(T.teleop, tDown, (m) => m.deadman && m.surge > 0.5)[0];
    // held until a set point stamped 3 s of the scenario after the press
    const heldTo = await reaches(T.thrusters, clockDown + ns(3.0), 8000);
    const held = since(T.thrusters, tDown + 1000);
    const heldMin = held.length ? Math.min(...held.map((m) => biggest(m.msg))) : 0;
    // Thrust may drop during the hold for one reason only: the stream went silent past the low
    // level's deadman timeout (a page starved of CPU on a loaded machine), which the low level
    // logs; then it must come back while the joystick is still held.
    const silences = [...system.log.slice(logAtPress).matchAll(/lowlevel: teleop silent for ([0-9.]+) s/g)].map((m) => Number(m[1]));
    const back = held.length > 0 && biggest(held[held.length - 1].msg) > 5;
    const gap = (await page.evaluate(() => window.devre.teleop)).longestTickGapMs;
    const explained = heldMin <= 5 && silences.length > 0 && back;
    check(!!moving && !!heldTo && (heldMin > 5 || explained), "dragging the on-screen joystick gives thrust on actuators/thrusters",
      moving ? `first after ${seconds(moving.t - tDown)} (the page's stream began ${stream.streamStartedMs ? seconds(stream.streamStartedMs - tDown) : "?"} after the press, on hmi/teleop after ${firstTeleop ? seconds(firstTeleop.t - tDown) : "?"}, surge > 0.5 after ${pushed ? seconds(pushed.t - tDown) : "?"}): ${Array.from(moving.msg.omega_radps, (w) => num(w).toFixed(1)).join(" ")} rad/s; ${heldTo ? "held 3 s" : "no set point stamped 3 s after the press"}, the smallest largest set point ${heldMin.toFixed(1)} rad/s; the page's longest gap between teleop samples ${gap ?? "?"} ms` +
        (silences.length ? `; the low level saw the stream silent ${silences.length} time(s), for ${silences.join(", ")} s (its deadman timeout), thrust ${back ? "back" : "not back"} while held` : "") : "no thrust within 5 s");

    const tUp = Date.now();
    await page.mouse.up();
    const zero = await eventually(() => since(T.thrusters, tUp, (m) => biggest(m) < 1e-6)[0], 3000);
    // and after it: the set points until one stamped 0.6 s of the scenario later
    const zeroTo = zero ? await reaches(T.thrusters, stampOf(zero.msg) + ns(0.6), 5000) : null;
    const after = zero ? since(T.thrusters, zero.t + 1) : [];
    const stayed = after.every((m) => biggest(m.msg) < 1e-6);
    const state = await page.locator("[data-testid=teleop-state]").textContent();
    const released = await page.evaluate(() => window.devre.teleop.releasedMs);
    check(!!zero && !!zeroTo && zero.t - tUp <= 500 && stayed && after.length > 3,
      "released, the thruster set points are zero within 0.5 s and stay zero",
      zero ? `zero ${seconds(zero.t - tUp)} after release (the page sent deadman off ${released ? seconds(released - tUp) : "?"} after it), then ${after.length} samples${zeroTo ? "" : " (none stamped 0.6 s after it)"} all zero: ${stayed}; page says '${state}'` : "not zero within 3 s");
  }

  // --- teleoperation: a gamepad (the Gamepad API, faked in the page: headless Chromium has no pads)
  {
    const biggest = (m) => Math.max(...Array.from(m.omega_radps, (w) => Math.abs(num(w))));
    await page.evaluate(() => {
      const pad = { id: "test pad (STANDARD GAMEPAD)", index: 0, connected: true, mapping: "standard", timestamp: 0,
        axes: [0.2, -0.7, 0, 0], buttons: Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 })) };
      pad.buttons[0] = { pressed: true, touched: true, value: 1 }; // deadman held
      window.__testPad = pad;
      navigator.getGamepads = () => [window.__testPad];
      window.dispatchEvent(Object.assign(new Event("gamepadconnected"), { gamepad: pad }));
    });
    const tHold = Date.now();
    const moving = await eventually(() => since(T.thrusters, tHold, (m) => biggest(m) > 5)[0], 5000);
    // driven a while: until a set point stamped 1 s of the scenario after the first thrust
    const driven = moving ? await reaches(T.thrusters, stampOf(moving.msg) + ns(1.0), 5000) : null;
    const tLet = Date.now();
    await page.evaluate(() => {
      window.__testPad.buttons[0] = { pressed: false, touched: false, value: 0 };
    });
    const zero = await eventually(() => since(T.thrusters, tLet, (m) => biggest(m) < 1e-6)[0], 3000);
    await page.evaluate(() => {
      navigator.getGamepads = () => [];
    });
    check(!!moving && !!driven && !!zero && zero.t - tLet <= 500, "a gamepad with its deadman held drives the thrusters; let go, zero within 0.5 s",
      `thrust ${moving ? `${seconds(moving.t - tHold)} after the deadman${driven ? ", held 1 s" : ", no set point stamped 1 s after it"}` : "never"}; zero ${zero ? `${seconds(zero.t - tLet)} after it was let go` : "not within 3 s"}`);
  }

  // --- the XY view: the vehicle where nav/state says (it has moved and turned under teleop). The
  // position is read, then the view screenshotted: the vehicle must have come to rest first (it
  // coasts after the gamepad's thrust), or the hull may have moved off the pixel meanwhile.
  {
    await page.locator("[data-testid=xy-fit]").click();
    await eventually(() => {
      const n = latest(T.navState);
      return n && Math.abs(n.msg.speed_mps) < 0.02 && Math.abs(n.msg.yaw_rate_degps) < 0.5;
    }, 20000);
    // Two frames drawn after the fit: the view's state below is the fitted one.
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const { xy, nav } = await page.evaluate((topic) => ({ xy: window.devre.xy, nav: window.devre.latest[topic] }), T.navState);
    const node = latest(T.navState).msg;
    const v = xy.vehicle;
    // canvas -> {E} with the console's convention, north up and east right
    const x = xy.center.x - (v.py - xy.height / 2) / xy.scale_px_per_m;
    const y = xy.center.y + (v.px - xy.width / 2) / xy.scale_px_per_m;
    const err = Math.hypot(x - node.x_m, y - node.y_m);
    const shot = decodePng(await page.locator("[data-testid=view-xy]").screenshot({ path: path.join(opt.out, "xy_vehicle.png") }));
    const rgb = pixelAt(shot, (v.px * shot.width) / xyBox.width, (v.py * shot.height) / xyBox.height);
    const yellow = rgb[0] > 180 && rgb[1] > 140 && rgb[2] < 120; // the hull's fill, #ffd23f
    check(err < 0.5 && yellow,
      "the XY view draws the vehicle where nav/state says",
      `drawn at (${x.toFixed(2)}, ${y.toFixed(2)}) m, nav/state (${node.x_m.toFixed(2)}, ${node.y_m.toFixed(2)}) m (page's ${nav.x_m.toFixed(2)}, ${nav.y_m.toFixed(2)}): ${err.toFixed(3)} m; pixel there rgb ${rgb}`);
  }

  // --- commands: a behaviour enabled with a parameter, a mission request, the recorder
  {
    await page.locator("[data-testid=tab-commands]").click();
    // The bridge takes one connection's subscribes in order: once a behaviour status (the reactive
    // layer's, 10 Hz) has come, the command topics subscribed before it are in force too.
    track(bus, T.behaviors);
    track(bus, T.missionRequest);
    track(bus, T.behaviorStatus);
    if (!(await eventually(() => since(T.behaviorStatus, 0).length > 0, 5000))) {
      throw new Error("no control/behavior_status within 5 s of subscribing: the bus client's subscriptions are not known to be in force");
    }
    // The behaviour forms follow the contract the bridge serves (devre/behaviors.h): go_to_point's
    // card has exactly that kind's parameters and those every kind takes, with their defaults.
    {
      const contract = scenario.behaviors;
      const want = { ...contract.kinds.go_to_point, ...contract.common };
      const shown = await page.$$eval("[data-testid^=behavior-goto-param-]", (inputs) =>
        Object.fromEntries(inputs.map((i) => [i.dataset.testid.replace("behavior-goto-param-", ""), i.placeholder])));
      const keysOk = JSON.stringify(Object.keys(shown).sort()) === JSON.stringify(Object.keys(want).sort());
      const defaultsOk = Object.entries(want).every(([k, d]) => (d === null ? shown[k] === "unset" : shown[k] === String(d)));
      check(keysOk && defaultsOk && want.radius_m === 1 && shown.radius_m === "1",
        "behaviours: a card's parameters and defaults are the contract's (api/scenario behaviors)",
        `go_to_point on the page ${JSON.stringify(shown)}; the contract ${JSON.stringify(want)}`);
    }
    await page.locator("[data-testid=behavior-depth-enabled]").check();
    await page.locator("[data-testid=behavior-depth-param-depth_m]").fill("1.5");
    const tSend = Date.now();
    await page.locator("[data-testid=behaviors-send]").click();
    const cmd = await eventually(() => since(T.behaviors, tSend)[0], 5000);
    const depth = cmd?.msg.behaviors.find((b) => b.name === "depth");
    const param = depth?.parameters.find((p) => p.key === "depth_m");
    check(!!depth && depth.enabled && param?.value === 1.5 && cmd.msg.behaviors.filter((b) => b.enabled).length === 1,
      "behaviours: keep depth enabled with depth_m 1.5 on the page is the complete set on control/behaviors",
      cmd ? JSON.stringify(cmd.msg.behaviors.map((b) => [b.name, b.enabled, b.parameters.map((p) => `${p.key}=${p.value}`).join(" ")])) : "nothing");
    const status = await eventually(() => since(T.behaviorStatus, tSend, (m) => m.behaviors.some((b) => b.name === "depth" && b.enabled))[0], 5000);
    check(!!status, "  and the reactive layer reports it enabled on control/behavior_status", status ? `${seconds(status.t - tSend)} after the click` : "not within 5 s");
    const tOff = Date.now();
    await page.locator("[data-testid=behaviors-all-off]").click();
    const off = await eventually(() => since(T.behaviors, tOff, (m) => m.behaviors.every((b) => !b.enabled))[0], 5000);
    check(!!off, "behaviours: all off on the page turns every one off", off ? `${seconds(off.t - tOff)}` : "nothing");
    const tStart = Date.now();
    await page.locator("[data-testid=mission-start]").click();
    const req = await eventually(() => since(T.missionRequest, tStart)[0], 5000);
    const kinds = enums(bus.channels.get(T.missionRequest)).RequestKind;
    check(req && req.msg.kind === kinds.REQUEST_START && req.msg.header.source_id === "console",
      "mission: Start on the page is a REQUEST_START on mission/request from the console", req ? JSON.stringify({ kind: req.msg.kind, from: req.msg.header.source_id }) : "nothing");

    await page.locator("[data-testid=tab-logging]").click();
    const file = path.join(opt.out, "console_test.mcap");
    fs.rmSync(file, { force: true });
    await page.locator("[data-testid=recorder-path]").fill(path.resolve(file));
    await page.locator("[data-testid=recorder-start]").click();
    const opened = await eventually(() => fs.existsSync(file), 5000);
    // recording until the scenario's clock is 2 s past the file's opening
    if (opened) await scenarioAdvances(2.0);
    await page.locator("[data-testid=recorder-stop]").click();
    // the recorder logs "NAME: N messages (M MB) in PATH" once it has closed the file
    const closedLine = new RegExp(`: \\d+ messages \\([0-9.]+ MB\\) in ${escapeRe(path.resolve(file))}$`, "m");
    const closed = opened ? await eventually(() => closedLine.exec(system.log), 5000) : null;
    const info = closed ? devre(opt.devre, ["info", file]) : null;
    const r = info ? await info.exited : null;
    check(opened && closed && r.code === 0 && /state\s+complete/.test(info.log) && /nav\/state/.test(info.log),
      "logging: Start and Stop on the page record a complete MCAP file",
      info ? info.log.split("\n").filter((l) => /state|messages/.test(l)).join("; ") : opened ? "the recorder never said it closed the file (within 5 s of Stop)" : "no file");

    // Safety: a leak injected with `devre fault` warns; Reset on the page is refused while it holds
    // (the supervisor says why) and accepted once `devre fault leak clear` has ended it.
    track(bus, T.safetyRequest);
    await page.locator("[data-testid=tab-safety]").click();
    const within = (fn, arg, ms = 10000) => page.waitForFunction(fn, arg, { timeout: ms }).then(() => true, () => false);
    const levelIs = (name) => within((n) => document.querySelector("[data-testid=safety-level]")?.textContent === n, name);
    check(await levelIs("OK"), "safety: the Safety tab shows the supervisor at OK", await page.locator("[data-testid=safety-level]").textContent());
    const fault = async (...a) => {
      const p = devre(opt.devre, ["fault", ...a, "--domain", opt.domain]);
      const r = await p.exited;
      return { code: r.code, log: p.log };
    };
    let f = await fault("leak", "wrong", "1");
    check(f.code === 0, "safety: devre fault leak wrong 1 is accepted", f.log.trim());
    check(await levelIs("WARN"), "  the supervisor warns (the leak rule's level), shown on the Safety tab", "");
    const faultRow = await page.locator("[data-testid=faults-list]").textContent();
    check(/leak\s*wrong 1/.test(faultRow) && /in force/.test(faultRow), "  the Safety tab lists the fault, in force", faultRow.slice(0, 160));
    const tReset = Date.now();
    await page.locator("[data-testid=safety-reset]").click();
    const sent = await eventually(() => since(T.safetyRequest, tReset)[0], 5000);
    check(!!sent && sent.msg.header.source_id === "console", "  Reset on the page is a request on safety/request from the console", sent ? "" : "nothing");
    const refused = await within(() => /refused: leak still holds/.test(document.querySelector("[data-testid=safety-refusal]")?.textContent ?? ""), null);
    const still = await page.locator("[data-testid=safety-level]").textContent();
    check(refused && still === "WARN", "  refused while the leak holds, with why, and the level stays WARN",
      `${await page.locator("[data-testid=safety-refusal]").textContent()}; level ${still}`);
    f = await fault("leak", "clear");
    check(f.code === 0, "safety: devre fault leak clear ends it", f.log.trim());
    const cleared = await within(() => document.querySelector("[data-testid=safety-active]")?.textContent === "none", null);
    await page.locator("[data-testid=safety-reset]").click();
    check(cleared && (await levelIs("OK")), "  Reset on the page, once nothing holds, brings the level back to OK",
      await page.locator("[data-testid=safety-level]").textContent());
  }

  await page.locator("[data-testid=tab-monitor]").click();
  await drawnAgain(page, "panels"); // the monitor tab filled in
  await page.screenshot({ path: path.join(opt.out, "page.png") });
  check(pageErrors.length === 0, "no errors in the page", pageErrors.slice(0, 5).join(" | "));
} catch (e) {
  check(false, "the test ran to its end", e.stack ?? String(e));
} finally {
  if (browser) await browser.close().catch(() => {});
  bus?.client.close();
  const r = await stop(system);
  check(r.signal === null && r.code === 0, "the scenario stops on SIGINT", `exit ${r.code ?? r.signal}`);
  fs.writeFileSync(path.join(opt.out, "devre.log"), system.log);
  if (failed() > 0) console.log(`the system's output: ${path.join(opt.out, "devre.log")}`);
}
console.log(`${failed() === 0 ? "ok" : "FAILED"}: ${failed()} check(s) failed, ${seconds(Date.now() - started)}`);
process.exit(failed() === 0 ? 0 : 1);
