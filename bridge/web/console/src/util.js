// Small helpers shared by the panels and views: DOM building, number formatting, sizing canvases.

// el("div", {class: "x", dataset: {testid: "y"}, onclick: f}, child, "text", ...)
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === "class") node.className = value;
    else if (key === "testid") node.dataset.testid = value;
    else if (key === "dataset") Object.assign(node.dataset, value);
    else if (key === "style" && typeof value === "object") Object.assign(node.style, value);
    else if (key.startsWith("on") && typeof value === "function") node.addEventListener(key.slice(2), value);
    else if (key in node && typeof value !== "string") node[key] = value;
    else node.setAttribute(key, value === true ? "" : value);
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

// A definition list of labels and values (class kv): kv(["resets", node], ["by", node2]).
export function kv(...pairs) {
  return el("dl", { class: "kv" }, pairs.flatMap(([label, value]) => [el("dt", {}, label), value]));
}

// Sets textContent only when it changed (panels refresh a few times a second).
export function setText(node, text) {
  const s = String(text);
  if (node.textContent !== s) node.textContent = s;
}

export function fmt(value, digits = 2) {
  if (value === undefined || value === null) return "-";
  if (typeof value === "boolean") return value ? "yes" : "no";
  if (typeof value !== "number") return String(value);
  if (!Number.isFinite(value)) return String(value);
  return value.toFixed(digits);
}

// Decoded samples carry 64-bit integers as BigInt; the console works in Numbers (a stamp in ns
// loses a few hundred ns of precision, far below anything shown).
export function normalize(value) {
  if (typeof value === "bigint") return Number(value);
  if (Array.isArray(value)) {
    for (let i = 0; i < value.length; i++) value[i] = normalize(value[i]);
    return value;
  }
  if (value instanceof BigInt64Array || value instanceof BigUint64Array) return Array.from(value, Number);
  if (ArrayBuffer.isView(value)) return value;
  if (value && typeof value === "object") {
    for (const key of Object.keys(value)) value[key] = normalize(value[key]);
  }
  return value;
}

export const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
export const deg = (rad) => (rad * 180) / Math.PI;
export const rad = (d) => (d * Math.PI) / 180;

// Keeps a canvas' backing store at its CSS size times the device pixel ratio. Returns the CSS
// size and whether it changed.
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth));
  const h = Math.max(1, Math.round(canvas.clientHeight));
  const bw = Math.round(w * dpr);
  const bh = Math.round(h * dpr);
  const changed = canvas.width !== bw || canvas.height !== bh;
  if (changed) {
    canvas.width = bw;
    canvas.height = bh;
  }
  return { w, h, dpr, changed };
}

// Every numeric leaf of a sample as [path, value] ("position_E_m.x", "covariance[3]"), for the
// plot panel. Long arrays (maps) are skipped.
export function numericFields(sample, prefix = "", out = [], depth = 0) {
  if (depth > 4 || sample === null || sample === undefined) return out;
  if (typeof sample === "number") {
    out.push([prefix, sample]);
  } else if (typeof sample === "boolean") {
    out.push([prefix, sample ? 1 : 0]);
  } else if (Array.isArray(sample) || ArrayBuffer.isView(sample)) {
    if (sample.length <= 36) {
      for (let i = 0; i < sample.length; i++) numericFields(sample[i], `${prefix}[${i}]`, out, depth + 1);
    }
  } else if (typeof sample === "object") {
    for (const [key, value] of Object.entries(sample)) {
      numericFields(value, prefix ? `${prefix}.${key}` : key, out, depth + 1);
    }
  }
  return out;
}

// Reads a field by the paths numericFields makes.
export function getPath(sample, path) {
  let v = sample;
  for (const part of path.match(/[^.[\]]+/g) || []) {
    if (v === undefined || v === null) return undefined;
    v = v[part];
  }
  return typeof v === "boolean" ? (v ? 1 : 0) : v;
}

// Appends a line to the event log at the bottom of the side panel.
export function logLine(text, level = "info") {
  const log = document.getElementById("log");
  if (!log) return;
  const t = new Date().toLocaleTimeString();
  log.append(el("div", { class: level }, `${t} ${text}`));
  while (log.childElementCount > 200) log.firstElementChild.remove();
  log.scrollTop = log.scrollHeight;
}
