// bench_console: does the console page hold 30 frames per second while the state arrives at
// 100 Hz? Debian's chromium (headless, Playwright) opens the page twice in one run:
//   baseline  against `devre console` on an empty domain (nothing arrives: the page's own cost)
//   load      against tests/bench/console_100hz.yaml (sim/state and nav/state at 100 Hz, every
//             sensor, the sonar, the local map; the page draws XY, Z and 3D at once)
// Reported for each: frames per second over 1-s windows (median, lowest), the draw cost per
// view, and samples per second received. Target (issue: the console): 30 fps with 100 Hz state.
//
//   node tests/bench/bench_console.mjs [--devre build/bin/devre] [--seconds 20] [--domain 96]
import { chromium } from "../web/node_modules/playwright-core/index.mjs";

import { TOPICS as T } from "../../bridge/web/console/src/contract.js";
import { CHROMIUM_ARGS as ARGS, args, bridge_address, devre, eventually, sleep, stop } from "../web/support.mjs";

const opt = args({ devre: "build/bin/devre", seconds: "20", domain: "96", chromium: "/usr/bin/chromium" });
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.floor(s.length / 2)] : 0;
};

async function measure(browser, address, seconds) {
  const page = await (await browser.newContext({ viewport: { width: 1600, height: 950 } })).newPage();
  await page.goto(`http://${address}/`);
  await eventually(() => page.evaluate(() => window.devre?.connected && window.devre.channels.length > 0), 15000, 100);
  await sleep(3000);  // the world, the mesh, the first samples
  // Frames counted by a requestAnimationFrame loop of our own, per 1-s window.
  const windows = await page.evaluate(
    (ms) =>
      new Promise((done) => {
        const out = [];
        let start = performance.now();
        let frames = 0;
        const end = start + ms;
        function tick(now) {
          frames++;
          if (now - start >= 1000) {
            out.push((frames * 1000) / (now - start));
            frames = 0;
            start = now;
          }
          if (now < end) requestAnimationFrame(tick);
          else done(out);
        }
        requestAnimationFrame(tick);
      }),
    seconds * 1000,
  );
  const info = await page.evaluate((topics) => {
    const d = window.devre;
    return { timing: d.timing, rx: document.querySelector("[data-testid=rx-rate]")?.textContent, nav: !!d.latest[topics.nav], sim: !!d.latest[topics.sim] };
  }, { nav: T.navState, sim: T.simState });
  await page.context().close();
  return { windows, info };
}

const browser = await chromium.launch({ executablePath: opt.chromium, headless: true, args: ARGS });
const seconds = Number(opt.seconds);
const rows = [];
{
  const idle = devre(opt.devre, ["console", "--port", "0", "--domain", String(Number(opt.domain) + 1)]);
  const r = await measure(browser, await bridge_address(idle), seconds);
  rows.push(["baseline (nothing arriving)", r]);
  await stop(idle);
}
{
  const run = devre(opt.devre, ["run", "tests/bench/console_100hz.yaml", "--domain", opt.domain]);
  const r = await measure(browser, await bridge_address(run, 60000), seconds);
  rows.push(["load (state at 100 Hz)", r]);
  await stop(run);
}
await browser.close();
console.log(`${"page".padEnd(30)} ${"fps median".padStart(10)} ${"fps lowest".padStart(10)} ${"samples/s".padStart(10)}  draw cost per view [ms]`);
for (const [name, r] of rows) {
  const t = Object.entries(r.info.timing || {}).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(", ");
  console.log(`${name.padEnd(30)} ${median(r.windows).toFixed(1).padStart(10)} ${Math.min(...r.windows).toFixed(1).padStart(10)} ${String(r.info.rx).padStart(10)}  ${t}`);
}
