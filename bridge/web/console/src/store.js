// What the console knows of the bus: the newest sample of every topic, of every (topic, source_id)
// pair and, for the sonar, of every transducer; the time each arrived (browser clock, for the
// ages shown) and a rate estimate. Views and panels read it; main.js feeds it.

import { TOPICS } from "./contract.js";

export class Store {
  constructor() {
    this.latest = {}; // topic -> newest sample (any source); window.devre.latest
    this.entries = new Map(); // key -> {topic, sourceId, sample, arrival, count, rateHz}
    this.listeners = []; // fn(topic, sample, entry) for every sample
    this.t0Ns = null; // origin of the time axes: the scenario's start (sim/clock), else the first stamp seen
    this.originFromClock = false;
    this.lastStampNs = null; // newest header stamp seen (scenario clock)
  }

  static key(topic, sourceId, sub) {
    return sub === undefined ? `${topic}|${sourceId}` : `${topic}|${sourceId}|${sub}`;
  }

  onAny(fn) {
    this.listeners.push(fn);
  }

  add(topic, sample, arrival) {
    this.latest[topic] = sample;
    const header = sample.header;
    const sourceId = header?.source_id ?? "";
    // the sonar's transducers share one source id; each is its own reading
    const sub = topic === TOPICS.sonar ? sample.transducer : undefined;
    const key = Store.key(topic, sourceId, sub);
    let entry = this.entries.get(key);
    if (!entry) {
      entry = { key, topic, sourceId, sub, sample, arrival, count: 0, rateHz: 0 };
      this.entries.set(key, entry);
    } else {
      const dt = (arrival - entry.arrival) / 1000;
      if (dt > 0) entry.rateHz = entry.rateHz === 0 ? 1 / dt : 0.9 * entry.rateHz + 0.1 / dt;
    }
    entry.sample = sample;
    entry.arrival = arrival;
    entry.count++;
    if (header && Number.isFinite(header.stamp_ns) && header.stamp_ns > 0) {
      if (this.t0Ns === null && topic !== TOPICS.clock) this.t0Ns = header.stamp_ns;
      if (this.lastStampNs === null || header.stamp_ns > this.lastStampNs) this.lastStampNs = header.stamp_ns;
    }
    for (const fn of this.listeners) fn(topic, sample, entry);
  }

  // The scenario clock says where its time starts: Unix epoch of the start in real time, 0 in
  // lockstep (stamps are scenario time). Returns true when the origin moved.
  setOrigin(ns) {
    if (this.originFromClock && this.t0Ns === ns) return false;
    this.t0Ns = ns;
    this.originFromClock = true;
    return true;
  }

  // Seconds on the console's time axes (scenario clock, from the first stamp seen).
  t(sample) {
    const ns = sample?.header?.stamp_ns;
    if (!Number.isFinite(ns) || this.t0Ns === null) return null;
    return (ns - this.t0Ns) / 1e9;
  }

  // Entries of one topic, by source id (and transducer).
  ofTopic(topic) {
    const out = [];
    for (const e of this.entries.values()) if (e.topic === topic) out.push(e);
    return out;
  }

  entry(topic, sourceId, sub) {
    return this.entries.get(Store.key(topic, sourceId, sub));
  }
}

// A time series in a fixed ring of (t, v) pairs, for the Z view and the plot panel.
export class Series {
  constructor(capacity = 4000) {
    this.t = new Float64Array(capacity);
    this.v = new Float64Array(capacity);
    this.capacity = capacity;
    this.start = 0;
    this.length = 0;
  }

  push(t, v) {
    if (this.length > 0 && t < this.lastT() - 1) this.clear(); // the clock went back: a new run
    const i = (this.start + this.length) % this.capacity;
    this.t[i] = t;
    this.v[i] = v;
    if (this.length < this.capacity) this.length++;
    else this.start = (this.start + 1) % this.capacity;
  }

  lastT() {
    return this.length ? this.t[(this.start + this.length - 1) % this.capacity] : -Infinity;
  }

  lastV() {
    return this.length ? this.v[(this.start + this.length - 1) % this.capacity] : NaN;
  }

  clear() {
    this.start = 0;
    this.length = 0;
  }

  // fn(t, v) for every point with t >= since, oldest first
  forEach(fn, since = -Infinity) {
    for (let k = 0; k < this.length; k++) {
      const i = (this.start + k) % this.capacity;
      if (this.t[i] >= since) fn(this.t[i], this.v[i]);
    }
  }
}

// A trajectory in {E}: a point is kept when it is min_step_m from the last one kept.
export class Track {
  constructor(capacity = 20000, minStepM = 0.05) {
    this.x = new Float64Array(capacity);
    this.y = new Float64Array(capacity);
    this.z = new Float64Array(capacity);
    this.capacity = capacity;
    this.length = 0;
    this.minStepM = minStepM;
    this.version = 0;
  }

  push(x, y, z) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) return;
    const n = this.length;
    if (n > 0) {
      const dx = x - this.x[n - 1];
      const dy = y - this.y[n - 1];
      const dz = z - this.z[n - 1];
      if (dx * dx + dy * dy + dz * dz < this.minStepM * this.minStepM) return;
    }
    if (n === this.capacity) {
      // keep every other point of the older half: the shape stays, the memory does not grow
      const half = n >> 1;
      let j = 0;
      for (let i = 0; i < half; i += 2, j++) {
        this.x[j] = this.x[i];
        this.y[j] = this.y[i];
        this.z[j] = this.z[i];
      }
      for (let i = half; i < n; i++, j++) {
        this.x[j] = this.x[i];
        this.y[j] = this.y[i];
        this.z[j] = this.z[i];
      }
      this.length = j;
    }
    this.x[this.length] = x;
    this.y[this.length] = y;
    this.z[this.length] = z;
    this.length++;
    this.version++;
  }

  clear() {
    this.length = 0;
    this.version++;
  }
}
