// A fleet in the console (docs/ARCHITECTURE.md, "A fleet"): each vehicle's topics are
// <vehicle>/<topic> on the bus. The page's panels and the selected vehicle's views work with the
// declared names (nav/state); the connection maps them to the selected vehicle's
// (Connection.vehicle), and every vehicle's pose, tracks, local map and last acoustic fix are kept
// here for the XY and 3D views. The topics the whole run shares come from /api/scenario
// (shared_topics), the registry's word.

import { Track } from "./store.js";

// The topic on the bus that the page means by `topic` for `vehicle` ("" for none).
export function vehicleTopic(topic, vehicle, shared) {
  if (!vehicle || shared.has(topic) || topic.split("/").length !== 2) return topic;
  return `${vehicle}/${topic}`;
}

// A bus topic as {vehicle, topic}: alpha/nav/state -> {alpha, nav/state}; nav/state -> {"", nav/state}.
export function splitTopic(busTopic) {
  const parts = busTopic.split("/");
  if (parts.length !== 3) return { vehicle: "", topic: busTopic };
  return { vehicle: parts[0], topic: `${parts[1]}/${parts[2]}` };
}

// A position report's payload (comms/position_report.h: "POS x y depth"), or null.
export function decodeFix(payload) {
  const text = String.fromCharCode(...(payload ?? []));
  const m = /^POS (-?[0-9.]+) (-?[0-9.]+) (-?[0-9.]+)$/.exec(text);
  return m ? { x_m: Number(m[1]), y_m: Number(m[2]), depth_m: Number(m[3]) } : null;
}

// Each vehicle as the views draw it.
export class Fleet {
  constructor(names = []) {
    this.vehicles = new Map();
    for (const name of names) {
      this.vehicles.set(name, { name, navTrack: new Track(), truthTrack: new Track(), nav: null, truth: null, localMap: null, fix: null, fixes: 0 });
    }
  }

  get size() {
    return this.vehicles.size;
  }

  get(name) {
    return this.vehicles.get(name) ?? null;
  }

  // A sample of one vehicle's topic (declared name): true if it changes what is drawn.
  add(name, topic, sample, topics) {
    const v = this.vehicles.get(name);
    if (!v) return false;
    if (topic === topics.navState) {
      v.nav = sample;
      v.navTrack.push(sample.x_m, sample.y_m, sample.depth_m);
      return true;
    }
    if (topic === topics.simState) {
      v.truth = sample;
      v.truthTrack.push(sample.position_E_m.x, sample.position_E_m.y, sample.position_E_m.z);
      return true;
    }
    if (topic === topics.localMap) {
      v.localMap = sample;
      return false;
    }
    return false;
  }

  // A reception at the surface station: the fix of the vehicle whose modem sent it (a fleet's
  // vehicle's modem has its name).
  addReception(sample) {
    const v = this.vehicles.get(sample.from_modem);
    const fix = decodeFix(sample.payload);
    if (!v || !fix) return false;
    v.fix = { ...fix, stamp_ns: sample.header?.stamp_ns ?? null };
    v.fixes++;
    return true;
  }
}
