// The web bridge against real clients (issue: the console over a Foxglove-compatible WebSocket):
// `devre console` as a real process on a private domain, the npm @foxglove/ws-protocol client,
// samples decoded with the schema each channel advertises, commands that reach a real DDS reader
// (`devre echo`), and bad input from a raw WebSocket: each gets a status or a close, the bridge
// keeps serving the other clients, and its health counts every one.
//
//   node tests/web/bridge_test.mjs --devre build/bin/devre --domain 33
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import WebSocket from "ws";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import https from "node:https";
import os from "node:os";
import path from "node:path";

import { TOPICS as T } from "../../bridge/web/console/src/contract.js";
import { args, bridge_address, check, connect, devre, eventually, failed, header, stop } from "./support.mjs";

const opt = args({ devre: "build/bin/devre", domain: "33" });
const domain = ["--domain", opt.domain];
const TOKEN = "s3cret-token";

const bridge = devre(opt.devre, ["console", "--port", "0", "--token", TOKEN, ...domain]);
const procs = [bridge];
try {
  const address = await bridge_address(bridge);
  console.log(`bridge at ${address}`);

  // 1. Channels: every topic, cdr with its omgidl schema, each schema decodable.
  const c = await connect(address, `?token=${TOKEN}`);
  check(c.info.capabilities.includes("clientPublish"), "serverInfo offers clientPublish with the token", c.info.capabilities.join(","));
  check(c.info.supportedEncodings?.includes("cdr"), "serverInfo: supported encoding cdr");
  const expected = [T.simState, T.compass, T.navState, T.thrusters, T.teleop, T.calibration, T.health, T.sources, T.localMap];
  check(expected.every((t) => c.channels.has(t)), "every contract topic is a channel", [...c.channels.keys()].join(" "));
  let schemas = 0;
  for (const ch of c.channels.values()) {
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") continue;
    try {
      new MessageReader(ch.schemaName, parseIDL(ch.schema));
      schemas += 1;
    } catch (e) {
      check(false, `schema of ${ch.topic} parses`, String(e));
    }
  }
  check(schemas === c.channels.size, "each channel is cdr with an omgidl schema that parses", `${schemas} of ${c.channels.size}`);

  // 2. Subscribe and decode a sample a real DDS writer publishes.
  c.subscribe(T.compass);
  const pub = devre(opt.devre, ["pub", T.compass, '{"heading_deg": 123.5}', "--rate", "20", "--duration", "60", "--from", "compass9", ...domain]);
  procs.push(pub);
  const got = await eventually(() => c.messages.get(T.compass)?.length > 0, 15000);
  const first = c.messages.get(T.compass)?.[0]?.msg;
  check(got && first.heading_deg === 123.5 && first.header.source_id === "compass9",
    "a subscribed sample arrives and decodes against the advertised schema", JSON.stringify(first, (k, v) => (typeof v === "bigint" ? String(v) : v)));

  // 3. Publish a command that reaches a DDS reader: devre echo, a separate process.
  const echo = devre(opt.devre, ["echo", T.calibration, "--json", "--count", "1", "--timeout", "20", ...domain]);
  procs.push(echo);
  // The reader is volatile: it gets what is written once discovery has matched it with the
  // bridge's writer, which nothing here can see. So the command goes again every 0.25 s until
  // the reader prints one (within its own --timeout, 20 s).
  const send = c.writer(T.calibration);
  let echoed = null;
  const echoEnd = Date.now() + 20000;
  while (!echoed && Date.now() < echoEnd) {
    send({ header: header(), kind: 1, zero_depth_pressure_bar: 1.234, x_m: 0, y_m: 0 });
    echoed = await eventually(() => /^\{.*\}$/m.exec(echo.log), 250);
  }
  const cal = echoed ? JSON.parse(echoed[0]) : null;
  check(cal && cal.kind === "CALIBRATE_ZERO_DEPTH_VALUE" && cal.zero_depth_pressure_bar === 1.234,
    "a published command reaches a DDS reader", echoed ? echoed[0] : echo.log);
  check(cal && cal.header.source_id === "console" && cal.header.stamp_ns > 0 && cal.header.seq >= 1,
    "the bridge stamps the command's header (source_id console, scenario stamp, its sequence)", cal ? JSON.stringify(cal.header) : "");

  // 4. Without the token: watch, never command. A new subscriber to a latched topic gets each
  //    writer's newest sample at once, as a late DDS reader would (published before it came).
  //    The first client, subscribed before the sample is published, sees when the bridge has it.
  c.subscribe(T.navCalibration);
  const fromNavigation7 = (m) => m.msg.header.source_id === "navigation7";
  const latched = devre(opt.devre, ["pub", T.navCalibration, '{"zero_depth_pressure_bar": 1.0125}', "--from", "navigation7", ...domain]);
  procs.push(latched);
  await latched.exited;
  const bridged = await eventually(() => c.messages.get(T.navCalibration)?.find(fromNavigation7), 5000);
  const watcher = await connect(address);
  // The bridge takes one connection's requests in order and replays a topic's kept samples as it
  // takes its subscribe: anything replayed on hmi/calibration comes before nav/calibration's.
  watcher.subscribe(T.calibration);
  watcher.subscribe(T.navCalibration);
  const late = await eventually(() => watcher.messages.get(T.navCalibration)?.[0]?.msg, 3000);
  check(late && late.zero_depth_pressure_bar === 1.0125 && late.header.source_id === "navigation7",
    "a new subscriber to a latched topic gets its newest sample at once",
    late ? String(late.zero_depth_pressure_bar) : `nothing (the bridge ${bridged ? "had forwarded it to the first client" : "never forwarded it, within 5 s of the publisher's exit"})`);
  check(late && !watcher.messages.has(T.calibration), "a command topic's old samples are not replayed to a new subscriber",
    late ? String(watcher.messages.get(T.calibration)?.length) : "no replay came at all");
  check(!watcher.info.capabilities.includes("clientPublish"), "without the token serverInfo does not offer clientPublish", watcher.info.capabilities.join(","));
  watcher.subscribe(T.compass);
  check(await eventually(() => watcher.messages.get(T.compass)?.length > 0, 10000), "without the token a client still watches");
  const before = watcher.statuses.length;
  const sendWithout = watcher.writer(T.calibration);
  sendWithout({ header: header(), kind: 1, zero_depth_pressure_bar: 9.99, x_m: 0, y_m: 0 });
  check(await eventually(() => watcher.statuses.slice(before).some((s) => s.level === 2 && /may not publish/.test(s.message)), 5000),
    "a publish without the token gets an error status", JSON.stringify(watcher.statuses.slice(before)));

  // 5. Bad input on a raw WebSocket: each gets a status (or the connection is closed), and the
  //    first client keeps receiving all the while.
  const raw = new WebSocket(`ws://${address}/?token=${TOKEN}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const rawStatus = [];
  let rawClose = null;
  raw.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(String(data));
    if (m.op === "status") rawStatus.push(m);
  });
  raw.on("close", (code, reason) => (rawClose = { code, reason: String(reason) }));
  await new Promise((r, j) => { raw.on("open", r); raw.on("error", j); });
  const cases = [
    ["malformed JSON", () => raw.send("{not json"), /not JSON/],
    ["a JSON array", () => raw.send("[1,2]"), /not a JSON object/],
    ["an unknown op", () => raw.send(JSON.stringify({ op: "launchMissiles" })), /unknown operation/],
    ["an op the server does not offer", () => raw.send(JSON.stringify({ op: "getParameters", parameterNames: [] })), /not offered/],
    ["subscribe with a bad id", () => raw.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: -1, channelId: 1 }] })), /out of range/],
    ["subscribe to no channel", () => raw.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99999 }] })), /no channel/],
    ["advertise a topic clients may not publish", () => raw.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: T.simState, encoding: "cdr", schemaName: "devre::sim::State" }] })), /is not a topic clients may publish/],
    ["binary data on a channel never advertised", () => raw.send(Buffer.from([1, 7, 0, 0, 0, 1, 2, 3])), /never advertised/],
    ["binary frame with an unknown opcode", () => raw.send(Buffer.from([9, 0, 0])), /unknown opcode/],
    ["a payload that is not the topic's type", () => {
      raw.send(JSON.stringify({ op: "advertise", channels: [{ id: 5, topic: T.teleop, encoding: "cdr", schemaName: "devre::control::Teleop" }] }));
      raw.send(Buffer.from([1, 5, 0, 0, 0, 0, 1, 0, 0, 1, 2]));
    }, /not a devre::control::Teleop/],
  ];
  for (const [what, send_bad, pattern] of cases) {
    const n = rawStatus.length;
    const seen = (c.messages.get(T.compass) ?? []).length;
    send_bad();
    const st = await eventually(() => rawStatus.slice(n).find((s) => pattern.test(s.message)), 5000);
    check(st && st.level === 2, `${what}: an error status`, st ? st.message : JSON.stringify(rawStatus.slice(n)));
    check(await eventually(() => (c.messages.get(T.compass) ?? []).length > seen, 3000), `${what}: the other client is still served`);
  }
  const n = rawStatus.length;
  raw.send(Buffer.alloc(2 * 1024 * 1024 + 10, 1));  // over the 1 MiB limit
  await eventually(() => rawClose, 5000);
  check(rawClose && rawClose.code === 1009, "a frame over the size limit closes that connection (1009)", JSON.stringify(rawClose));
  const seen = (c.messages.get(T.compass) ?? []).length;
  check(await eventually(() => (c.messages.get(T.compass) ?? []).length > seen, 3000), "after that close the other clients are still served");

  // 6. Health counts every one of them under `websocket`.
  c.subscribe(T.health);
  const reasons = ["message", "op", "subscribe", "advertise", "channel", "binary", "payload", "publish", "frame"];
  const health = await eventually(() => {
    const list = (c.messages.get(T.health) ?? []).filter((m) => m.msg.header.source_id === "console");
    const last = list[list.length - 1]?.msg;
    if (!last) return null;
    const ws = last.rejects.filter((r) => r.topic === "websocket");
    return reasons.every((f) => ws.some((r) => r.reason.startsWith(f + ":"))) ? last : null;
  }, 8000);
  const counted = health ? health.rejects.filter((r) => r.topic === "websocket").reduce((s, r) => s + Number(r.count), 0) : 0;
  check(health && counted >= cases.length + 2, "the bridge's health counts each kind of bad input",
    health ? health.rejects.map((r) => `${r.reason} x${r.count}`).join("; ") : "no heartbeat with all of them");
  check(health && health.state === 2, "the bridge stays ACTIVE", health ? String(health.state) : "");

  c.client.close();
  watcher.client.close();

  // 7. Beyond loopback without a token: the bridge makes one up and logs it; without it a client
  //    only watches, with it it may publish.
  const open = devre(opt.devre, ["console", "--listen", "0.0.0.0", "--port", "0", ...domain], { DEVRE_CONSOLE_TOKEN: "" });
  procs.push(open);
  const line = await eventually(() => /console at http:\/\/HOST:(\d+)\/\?token=([0-9a-f]{32})/.exec(open.log), 20000);
  check(!!line, "listening beyond loopback without a token, the bridge makes one up and logs it", line ? line[0] : open.log);
  if (line) {
    const anyone = await connect(`127.0.0.1:${line[1]}`);
    check(!anyone.info.capabilities.includes("clientPublish"), "  and a client without it may not publish", anyone.info.capabilities.join(","));
    const holder = await connect(`127.0.0.1:${line[1]}`, `?token=${line[2]}`);
    check(holder.info.capabilities.includes("clientPublish"), "  and a client with it may", holder.info.capabilities.join(","));
    anyone.client.close();
    holder.client.close();
  }

  // 8. Over TLS (--tls-cert, --tls-key): the page over https, the Foxglove client over wss with
  //    the token; plain ws and http on the same port get nothing.
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "devre-tls-"));
  const cert = path.join(dir, "cert.pem"), key = path.join(dir, "key.pem");
  const made = spawnSync("openssl", ["req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:P-256", "-nodes",
    "-keyout", key, "-out", cert, "-days", "1", "-subj", "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1"]);
  check(made.status === 0, "a self-signed certificate for 127.0.0.1 (openssl)", made.status === 0 ? "" : String(made.stderr));
  const tls = devre(opt.devre, ["console", "--port", "0", "--token", TOKEN, "--tls-cert", cert, "--tls-key", key, ...domain]);
  procs.push(tls);
  const tlsLine = await eventually(() => /console at https:\/\/([0-9.]+:\d+)\//.exec(tls.log), 20000);
  check(!!tlsLine, "with --tls-cert the console is at https://", tls.log);
  if (tlsLine) {
    const ca = fs.readFileSync(cert);
    const secure = await connect(tlsLine[1], `?token=${TOKEN}`, { ca });
    check(secure.info.capabilities.includes("clientPublish"), "  the npm Foxglove client over wss, with the token, may publish",
      secure.info.capabilities.join(","));
    check(secure.channels.has(T.thrusters), "  and sees the channels", [...secure.channels.keys()].length + " channels");
    secure.client.close();
    const page = await new Promise((resolve) => {
      https.get(`https://${tlsLine[1]}/api/scenario`, { ca }, (res) => resolve(res.statusCode)).on("error", (e) => resolve(String(e)));
    });
    check(typeof page === "number", "  https answers a GET", String(page));
    const plain = await new Promise((resolve) => {
      const ws = new WebSocket(`ws://${tlsLine[1]}/?token=${TOKEN}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
      ws.on("open", () => resolve("opened"));
      ws.on("error", () => resolve("refused"));
      ws.on("close", () => resolve("refused"));
    });
    check(plain === "refused", "  a plain ws:// connection to it gets nothing", plain);
  }
  fs.rmSync(dir, { recursive: true, force: true });
} catch (e) {
  check(false, "test ran to the end", e.stack);
} finally {
  for (const p of procs.slice(1)) await stop(p);
  const r = await stop(bridge);
  check(r.code === 0, "devre console exits 0 on SIGINT", JSON.stringify(r));
  if (failed()) console.log(`--- devre console output ---\n${bridge.log}`);
}
console.log(failed() ? `${failed()} checks failed` : "all checks passed");
process.exit(failed() ? 1 : 0);
