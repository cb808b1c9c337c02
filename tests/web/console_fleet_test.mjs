// The operator console with a fleet: `devre run` hosts two vehicles (alpha, bravo: each its
// dynamics, navigation and sensors) and the web bridge; Debian's chromium, headless under
// Playwright, opens the page; a Node-side Foxglove client watches the bus through the same bridge:
//   the page offers a vehicle selector with both vehicles, alpha selected first
//   the XY view draws both vehicles where each one's nav/state says (alpha/nav/state, bravo/nav/state)
//   an acoustic fix received at the surface station (comms/acoustic_rx, from `devre pub`) is drawn
//   where its report says, apart from the vehicle's own pose
//   bravo selected: "zero depth here" reaches bravo's navigation only (bravo/nav/calibration
//   changes, alpha/nav/calibration does not); the Sources tab lists bravo's devices only
// One line per check; exit 1 if any failed.
//
//   node tests/web/console_fleet_test.mjs --devre build/bin/devre --domain 71
import fs from "node:fs";
import crypto from "node:crypto";
import { chromium } from "playwright-core";

import { CHROMIUM_ARGS, bridge_address, check, connect, consoleArgs, devre, eventually, failed, stop } from "./support.mjs";
import { TOPICS as T } from "../../bridge/web/console/src/contract.js";

const opt = consoleArgs({ scenario: "tests/data/scenarios/console_fleet.yaml", domain: "71", out: "out/console_fleet" });
fs.mkdirSync(opt.out, { recursive: true });

const TOKEN = crypto.randomBytes(12).toString("hex");
const of = (vehicle, topic) => `${vehicle}/${topic}`;
const newest = (bus, topic) => bus.messages.get(topic)?.at(-1)?.msg ?? null;

const system = devre(opt.devre, ["run", opt.scenario, "--domain", opt.domain], { DEVRE_CONSOLE_TOKEN: TOKEN });
let browser = null;
let bus = null;
const pageErrors = [];
try {
  const address = await bridge_address(system, 60000);
  const base = `http://${address}/`;
  bus = await connect(address, `?token=${TOKEN}`);
  for (const v of ["alpha", "bravo"]) {
    bus.subscribe(of(v, T.navState));
    bus.subscribe(of(v, T.navCalibration));
  }
  const scenario = await (await fetch(`${base}api/scenario?token=${TOKEN}`)).json();
  check(JSON.stringify(scenario.vehicles) === '["alpha","bravo"]' && scenario.shared_topics.includes(T.clock),
    "the bridge says the fleet: its vehicles and the topics they share", `${scenario.vehicles} / ${scenario.shared_topics.length} shared`);

  browser = await chromium.launch({ executablePath: opt.chromium, headless: !opt.headful, args: CHROMIUM_ARGS });
  const page = await (await browser.newContext({ viewport: { width: 1600, height: 950 } })).newPage();
  page.on("pageerror", (e) => pageErrors.push(`page error: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error") pageErrors.push(`console error: ${m.text()}`);
  });
  await page.goto(`${base}?token=${TOKEN}`);
  const up = await eventually(() => page.evaluate(() => window.devre?.connected && window.devre.canPublish), 15000, 100);
  const options = await page.locator("[data-testid=vehicle-select] option").allTextContents();
  const selected = await page.evaluate(() => window.devre.vehicle);
  check(!!up && options.join(",") === "alpha,bravo" && selected === "alpha",
    "the page offers the fleet's vehicles, alpha selected first", `options ${options}, selected ${selected}`);
  if (!up) throw new Error("the page did not connect; nothing more to check");

  // --- both vehicles drawn where their nav/state says
  {
    const drawn = await eventually(async () => {
      const xy = await page.evaluate(() => window.devre.xy);
      return xy.vehicle && xy.fleet.bravo ? xy : null;
    }, 10000, 100);
    const a = newest(bus, of("alpha", T.navState));
    const b = newest(bus, of("bravo", T.navState));
    const px = (xy, x, y) => [xy.width / 2 + (y - xy.center.y) * xy.scale_px_per_m, xy.height / 2 - (x - xy.center.x) * xy.scale_px_per_m];
    let detail = "not both drawn within 10 s";
    let ok = false;
    if (drawn && a && b) {
      const [apx, apy] = px(drawn, drawn.vehicle.x, drawn.vehicle.y);
      const [bpx, bpy] = px(drawn, drawn.fleet.bravo.x, drawn.fleet.bravo.y);
      // the vehicles float: what the page drew and the newest sample here within 0.3 m
      const near = (d, m) => Math.hypot(d.x - m.x_m, d.y - m.y_m) < 0.3;
      ok = near(drawn.vehicle, a) && near(drawn.fleet.bravo, b) && Math.abs(apx - drawn.vehicle.px) < 1 && Math.abs(apy - drawn.vehicle.py) < 1 &&
        Math.abs(bpx - drawn.fleet.bravo.px) < 1 && Math.abs(bpy - drawn.fleet.bravo.py) < 1 &&
        Math.hypot(drawn.vehicle.px - drawn.fleet.bravo.px, drawn.vehicle.py - drawn.fleet.bravo.py) > 20;
      detail = `alpha at (${drawn.vehicle.x.toFixed(2)}, ${drawn.vehicle.y.toFixed(2)}) m -> (${drawn.vehicle.px.toFixed(0)}, ${drawn.vehicle.py.toFixed(0)}) px, ` +
        `bravo at (${drawn.fleet.bravo.x.toFixed(2)}, ${drawn.fleet.bravo.y.toFixed(2)}) m -> (${drawn.fleet.bravo.px.toFixed(0)}, ${drawn.fleet.bravo.py.toFixed(0)}) px; ` +
        `nav/state alpha (${a.x_m.toFixed(2)}, ${a.y_m.toFixed(2)}), bravo (${b.x_m.toFixed(2)}, ${b.y_m.toFixed(2)})`;
    }
    check(ok, "the XY view draws both vehicles where their nav/state says", detail);
    await page.locator("#canvas-xy").screenshot({ path: `${opt.out}/xy.png` });
  }

  // --- an acoustic fix at the surface station, drawn apart from the vehicle
  {
    const report = Array.from(Buffer.from("POS 6.00 -4.00 1.50"));
    const pub = devre(opt.devre, ["pub", T.acousticRx, JSON.stringify({ from_modem: "bravo", to_modem: "surface", payload: report, sent_ns: 0, range_m: 10 }),
      "--domain", opt.domain, "--count", "3", "--rate", "5"]);
    const got = await eventually(() => page.evaluate(() => window.devre.xy.fixes.bravo ?? null), 10000, 100);
    await stop(pub);
    const nav = await page.evaluate(() => window.devre.fleet.bravo.nav);
    check(!!got && Math.abs(got.x - 6) < 1e-9 && Math.abs(got.y + 4) < 1e-9 && nav && Math.hypot(nav.x_m - 6, nav.y_m + 4) > 5,
      "bravo's acoustic fix is drawn where its report says, apart from bravo's own pose",
      got ? `fix (${got.x}, ${got.y}) m at (${got.px.toFixed(0)}, ${got.py.toFixed(0)}) px; bravo navigated at (${nav?.x_m.toFixed(2)}, ${nav?.y_m.toFixed(2)})` : `no fix drawn; devre pub said: ${pub.log.slice(-300)}`);
  }

  // --- a command to the selected vehicle only
  {
    await page.locator("[data-testid=vehicle-select]").selectOption("bravo");
    const now = await eventually(() => page.evaluate((nav) => (window.devre.vehicle === "bravo" && window.devre.latest[nav] ? true : null), T.navState), 5000, 50);
    const before = { alpha: (bus.messages.get(of("alpha", T.navCalibration)) ?? []).length, bravo: (bus.messages.get(of("bravo", T.navCalibration)) ?? []).length };
    await page.locator("[data-tab=calibration]").click();
    await page.locator("[data-testid=calib-zero-here]").click();
    const bravoGot = await eventually(() => (bus.messages.get(of("bravo", T.navCalibration)) ?? []).length > before.bravo, 5000, 50);
    // and alpha's navigation heard nothing for as long again (its latched calibration unchanged)
    const alphaLater = await eventually(() => (bus.messages.get(of("alpha", T.navCalibration)) ?? []).length > before.alpha, 2000, 50);
    check(!!now && !!bravoGot && !alphaLater, "bravo selected: \"zero depth here\" reaches bravo's navigation, never alpha's",
      `bravo/nav/calibration ${before.bravo} -> ${(bus.messages.get(of("bravo", T.navCalibration)) ?? []).length}, alpha/nav/calibration ${before.alpha} -> ${(bus.messages.get(of("alpha", T.navCalibration)) ?? []).length}`);
    await page.locator("[data-tab=sources]").click();
    const rows = await page.locator("[data-testid^=source-mode-]").evaluateAll((nodes) => nodes.map((n) => n.dataset.testid));
    check(rows.length === 6 && rows.every((r) => r.startsWith("source-mode-bravo/")), "the Sources tab lists bravo's devices only", rows.join(", "));
  }
  check(pageErrors.length === 0, "the page raised no error", pageErrors.slice(0, 3).join("; "));
} catch (err) {
  check(false, "the fleet console test ran to its end", `${err.stack}\n${system.log.slice(-2000)}`);
} finally {
  await bus?.client.close();
  await browser?.close();
  const r = await stop(system);
  check(r.signal === null && r.code === 0, "the scenario stops on SIGINT", `exit ${r.code ?? r.signal}`);
}
process.exit(failed() ? 1 : 0);
