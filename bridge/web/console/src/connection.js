// The console's side of the Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1),
// as the DEVRE web bridge speaks it:
//   server text ops   serverInfo, advertise, unadvertise, status, removeStatus
//   server binary     0x01 u32 subscriptionId | u64 timestamp ns | CDR payload;  0x02 u64 time ns
//   client text ops   subscribe, unsubscribe, advertise, unadvertise
//   client binary     0x01 u32 clientChannelId | CDR payload
// Every advertised channel is subscribed; each sample is decoded with its channel's schema and
// handed to the listeners as (topic, sample, info). Reconnects every 2 s after a loss.

import { vehicleTopic } from "./fleet.js";
import { TopicCodec } from "./codec.js";
import { logLine } from "./util.js";

const SUBPROTOCOL = "foxglove.websocket.v1";
const RECONNECT_MS = 2000;

export class Connection {
  // url: ws://host:port/ (with ?token=... when the page has one)
  constructor(url) {
    this.url = url;
    this.ws = null;
    this.state = "connecting"; // connecting | connected | closed
    this.serverInfo = null;
    this.channels = new Map(); // channel id -> {id, topic, schemaName, encoding, codec, error}
    this.byTopic = new Map(); // topic -> channel
    this.subscriptions = new Map(); // subscription id -> channel
    this.nextSubscriptionId = 1;
    this.clientChannels = new Map(); // topic -> client channel id (advertised by us)
    this.nextClientChannelId = 1;
    this.serverTimeNs = null; // the latest time message (op 0x02) and when it came (performance.now())
    this.serverTimeAt = 0;
    this.received = 0; // samples decoded since the page loaded
    this.decodeErrors = 0;
    this.listeners = { message: [], state: [], channels: [], status: [] };
    // A fleet (fleet.js): the vehicle whose topics the page means by the declared names, and the
    // topics every vehicle shares.
    this.vehicle = "";
    this.shared = new Set();
  }

  // The bus topic the page means by `topic`: the selected vehicle's own in a fleet.
  busTopic(topic) {
    return vehicleTopic(topic, this.vehicle, this.shared);
  }

  on(event, fn) {
    this.listeners[event].push(fn);
  }

  emit(event, ...args) {
    for (const fn of this.listeners[event]) {
      try {
        fn(...args);
      } catch (err) {
        console.error(`console: a ${event} listener failed`, err);
      }
    }
  }

  get connected() {
    return this.state === "connected";
  }

  // The bridge says whether this client may publish (capability clientPublish).
  get canPublish() {
    return this.connected && !!this.serverInfo?.capabilities?.includes("clientPublish");
  }

  connect() {
    this.setState("connecting");
    let ws;
    try {
      ws = new WebSocket(this.url, [SUBPROTOCOL]);
    } catch (err) {
      logLine(`connection: ${err.message}`, "error");
      setTimeout(() => this.connect(), RECONNECT_MS);
      return;
    }
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onopen = () => {
      if (ws.protocol !== SUBPROTOCOL) logLine(`connection: server chose subprotocol '${ws.protocol}'`, "warn");
    };
    ws.onmessage = (event) => {
      if (typeof event.data === "string") this.onText(event.data);
      else this.onBinary(event.data);
    };
    ws.onclose = (event) => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.serverInfo = null;
      this.channels.clear();
      this.byTopic.clear();
      this.subscriptions.clear();
      this.clientChannels.clear();
      this.emit("channels");
      this.setState("closed", event.reason || `code ${event.code}`);
      setTimeout(() => this.connect(), RECONNECT_MS);
    };
    ws.onerror = () => {}; // onclose follows and reports
  }

  setState(state, why = "") {
    if (this.state === state) return;
    this.state = state;
    if (state === "closed") logLine(`disconnected from the bridge (${why}); retrying`, "warn");
    this.emit("state", state);
  }

  send(op) {
    if (this.ws && this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(op));
  }

  onText(text) {
    let msg;
    try {
      msg = JSON.parse(text);
    } catch {
      logLine("bridge sent a text frame that is not JSON", "error");
      return;
    }
    switch (msg.op) {
      case "serverInfo":
        this.serverInfo = msg;
        logLine(`connected to ${msg.name || "the bridge"} (${(msg.capabilities || []).join(", ") || "no capabilities"})`);
        this.setState("connected");
        break;
      case "advertise":
        this.onAdvertise(msg.channels || []);
        break;
      case "unadvertise":
        for (const id of msg.channelIds || []) this.removeChannel(id);
        this.emit("channels");
        break;
      case "status": {
        const level = ["info", "warn", "error"][msg.level] || "info";
        logLine(`bridge: ${msg.message}`, level);
        this.emit("status", msg);
        break;
      }
      case "removeStatus":
        break;
      default:
        break; // parameters, services, connection graph: not used by the console
    }
  }

  onAdvertise(channels) {
    const subscribe = [];
    for (const ch of channels) {
      if (this.channels.has(ch.id)) this.removeChannel(ch.id);
      const channel = { id: ch.id, topic: ch.topic, schemaName: ch.schemaName, encoding: ch.encoding, codec: null, error: null };
      if (ch.encoding !== "cdr" || (ch.schemaEncoding && ch.schemaEncoding !== "omgidl")) {
        channel.error = `encoding ${ch.encoding}/${ch.schemaEncoding} is not cdr/omgidl`;
      } else {
        try {
          channel.codec = new TopicCodec(ch.schemaName, ch.schema);
        } catch (err) {
          channel.error = `schema of ${ch.schemaName} does not parse: ${err.message}`;
        }
      }
      if (channel.error) logLine(`${ch.topic}: ${channel.error}`, "error");
      this.channels.set(ch.id, channel);
      this.byTopic.set(ch.topic, channel);
      if (channel.codec) {
        const subId = this.nextSubscriptionId++;
        channel.subscriptionId = subId;
        this.subscriptions.set(subId, channel);
        subscribe.push({ id: subId, channelId: ch.id });
      }
    }
    if (subscribe.length) this.send({ op: "subscribe", subscriptions: subscribe });
    this.emit("channels");
  }

  removeChannel(id) {
    const channel = this.channels.get(id);
    if (!channel) return;
    this.channels.delete(id);
    if (this.byTopic.get(channel.topic) === channel) this.byTopic.delete(channel.topic);
    if (channel.subscriptionId !== undefined) this.subscriptions.delete(channel.subscriptionId);
  }

  onBinary(buffer) {
    const view = new DataView(buffer);
    const opcode = view.getUint8(0);
    if (opcode === 0x01) {
      const subId = view.getUint32(1, true);
      const timestampNs = Number(view.getBigUint64(5, true));
      const channel = this.subscriptions.get(subId);
      if (!channel) return; // a sample in flight across an unsubscribe
      let sample;
      try {
        sample = channel.codec.decode(new Uint8Array(buffer, 13));
      } catch (err) {
        this.decodeErrors++;
        if (this.decodeErrors === 1 || this.decodeErrors % 100 === 0) {
          logLine(`${channel.topic}: sample does not decode (${err.message}); ${this.decodeErrors} so far`, "error");
        }
        return;
      }
      this.received++;
      this.emit("message", channel.topic, sample, { timestampNs, channel, arrival: performance.now() });
    } else if (opcode === 0x02) {
      this.serverTimeNs = Number(view.getBigUint64(1, true));
      this.serverTimeAt = performance.now();
    }
  }

  // The bridge's clock now (the scenario clock the stamps are on), extrapolated from its latest
  // time message by at most 2 s; null without one.
  serverNowNs() {
    if (this.serverTimeNs === null) return null;
    const since = performance.now() - this.serverTimeAt;
    return since > 2000 ? null : this.serverTimeNs + since * 1e6;
  }

  // The advertised schema's codec of a topic (to look enumerators up), or null.
  codec(topic) {
    return (this.byTopic.get(this.busTopic(topic)) ?? this.byTopic.get(topic))?.codec ?? null;
  }

  // Why `topic` cannot be published now ("" if it can).
  whyNotPublish(topic) {
    if (!this.connected) return "not connected";
    if (!this.canPublish) return "watch only: the bridge does not let this console publish";
    if (!this.codec(topic)) return `the bridge does not advertise ${topic}`;
    return "";
  }

  // Encodes `sample` with the advertised schema of `topic` and sends it on a client channel,
  // advertised on first use. Returns true if sent; logs why not otherwise.
  publish(pageTopic, sample) {
    const topic = this.busTopic(pageTopic);
    const why = this.whyNotPublish(topic);
    if (why) {
      logLine(`${topic}: not sent (${why})`, "warn");
      return false;
    }
    const channel = this.byTopic.get(topic);
    let id = this.clientChannels.get(topic);
    if (id === undefined) {
      id = this.nextClientChannelId++;
      this.clientChannels.set(topic, id);
      this.send({ op: "advertise", channels: [{ id, topic, encoding: "cdr", schemaName: channel.schemaName }] });
    }
    let payload;
    try {
      payload = channel.codec.encode(sample);
    } catch (err) {
      logLine(`${topic}: cannot encode (${err.message})`, "error");
      return false;
    }
    const frame = new Uint8Array(5 + payload.byteLength);
    frame[0] = 0x01;
    new DataView(frame.buffer).setUint32(1, id, true);
    frame.set(payload, 5);
    this.ws.send(frame);
    return true;
  }
}
