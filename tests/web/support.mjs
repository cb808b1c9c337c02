// Shared by the web tests: real processes (the devre binary), the bridge's address from its log,
// a Foxglove WebSocket client from the npm @foxglove/ws-protocol package, and CDR decoding with
// each channel's own schema (@foxglove/omgidl-parser + @foxglove/omgidl-serialization).
import { spawn } from "node:child_process";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import WebSocket from "ws";

export function args(defaults) {
  const out = { ...defaults };
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith("--")) throw new Error(`unexpected argument ${argv[i]}`);
    out[argv[i].slice(2)] = argv[i + 1];
  }
  return out;
}

let failures = 0;
export function check(ok, what, detail = "") {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}${detail ? `: ${detail}` : ""}`);
  if (!ok) failures += 1;
  return ok;
}
export function failed() {
  return failures;
}

// A fixed pause: eventually's, between its polls. Not for the tests, which wait on conditions,
// never on a sleep; exported only because tests/bench/bench_console.mjs imports it.
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Polls `fn` until it returns a truthy value or `ms` pass; returns the value (or undefined).
export async function eventually(fn, ms, step = 50) {
  const end = Date.now() + ms;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > end) return undefined;
    await sleep(step);
  }
}

// A devre process; its output is kept (and shown on failure).
export function devre(bin, argv, env = {}) {
  const p = spawn(bin, argv, { env: { ...process.env, ...env }, stdio: ["ignore", "pipe", "pipe"] });
  p.log = "";
  p.stdout.on("data", (d) => (p.log += d));
  p.stderr.on("data", (d) => (p.log += d));
  p.exited = new Promise((r) => p.on("exit", (code, signal) => r({ code, signal })));
  return p;
}

// Waits for the bridge's "console at http(s)://ADDR:PORT/" line; returns "ADDR:PORT".
export async function bridge_address(p, ms = 30000) {
  const found = await eventually(() => /console at https?:\/\/([0-9.]+:\d+)\//.exec(p.log), ms);
  if (!found) throw new Error(`no "console at" line within ${ms} ms; output:\n${p.log}`);
  return found[1];
}

export async function stop(p, ms = 15000) {
  if (p.exitCode !== null || p.signalCode !== null) return p.exited;
  p.kill("SIGINT");
  const t = setTimeout(() => p.kill("SIGKILL"), ms);
  const r = await p.exited;
  clearTimeout(t);
  return r;
}

// A connected FoxgloveClient with its serverInfo, channels by topic, statuses and decoded
// messages per topic. With `tls: {ca}` over wss, trusting that certificate authority (PEM).
export async function connect(address, query = "", tls = null) {
  const ws = tls
    ? new WebSocket(`wss://${address}/${query}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], { ca: tls.ca })
    : new WebSocket(`ws://${address}/${query}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const c = { client, ws, info: null, channels: new Map(), byId: new Map(), statuses: [], messages: new Map(), closed: null };
  const readers = new Map();
  const subs = new Map();
  client.on("serverInfo", (i) => (c.info = i));
  client.on("status", (s) => c.statuses.push(s));
  client.on("close", (e) => (c.closed = e));
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      c.channels.set(ch.topic, ch);
      c.byId.set(ch.id, ch);
    }
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const ch = subs.get(subscriptionId);
    if (!ch) return;
    if (!readers.has(ch.id)) readers.set(ch.id, new MessageReader(ch.schemaName, parseIDL(ch.schema)));
    const msg = readers.get(ch.id).readMessage(data);
    const list = c.messages.get(ch.topic) ?? [];
    list.push({ msg, timestamp, received: process.hrtime.bigint() });
    c.messages.set(ch.topic, list);
  });
  c.subscribe = (topic) => {
    const ch = c.channels.get(topic);
    if (!ch) throw new Error(`no channel ${topic}`);
    subs.set(client.subscribe(ch.id), ch);
  };
  c.writer = (topic) => {
    const ch = c.channels.get(topic);
    const writer = new MessageWriter(ch.schemaName, parseIDL(ch.schema), { kind: 0x01 /* CDR_LE */ });
    const id = client.advertise({ topic, encoding: "cdr", schemaName: ch.schemaName });
    return (msg) => client.sendMessage(id, writer.writeMessage(msg));
  };
  const ok = await eventually(() => c.info && c.channels.size > 0, 10000);
  if (!ok) throw new Error(`no serverInfo and advertise from ${address}`);
  return c;
}

// Debian's chromium for the console's tests: WebGL through SwiftShader (no GPU here), compositing
// in software: with --use-angle=swiftshader alone the compositor and every 2D canvas also go
// through SwiftShader's GL, at a few frames per second for a full-size canvas (measured: a 669 x
// 849 fillRect per frame, 3 fps against 57).
export const CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-gpu-compositing", "--no-sandbox"];

// The options every console test takes, with its own defaults for the scenario, domain and output.
export function consoleArgs(defaults) {
  return args({ devre: "build/bin/devre", chromium: "/usr/bin/chromium", headful: "", ...defaults });
}

export function header() {
  return { stamp_ns: 0n, seq: 0n, source: 0, source_id: "" };
}
