// Low-level teleoperation on hmi/teleop (control::Teleop, each axis a demand in [-1, 1] of full
// thrust, obeyed only while deadman is true and samples keep coming). The on-screen joystick:
// up/down = surge, left/right = yaw; the heave slider (down +); or a gamepad (left stick surge
// and yaw, right stick heave and sway, deadman on A or a shoulder button). While a control is
// held the console publishes at 20 Hz with deadman true; on release it sends deadman false with
// every axis zero, once, and stops.

import { clamp, el, fmt, setText } from "../util.js";
import { TOPICS } from "../contract.js";
import { zeroHeader } from "../codec.js";

const RATE_HZ = 20;
const GAMEPAD_DEADZONE = 0.08;
const GAMEPAD_DEADMAN_BUTTONS = [0, 4, 5]; // A, LB, RB (standard mapping)

export class TeleopPanel {
  constructor(root, ctx) {
    this.ctx = ctx;
    this.pad = { held: false, surge: 0, yaw: 0 };
    this.slider = { held: false };
    this.gamepad = { held: false, surge: 0, yaw: 0, heave: 0, sway: 0, id: "" };
    this.timer = null;
    this.sent = 0;
    this.sending = false;

    this.knob = el("div", { class: "knob" });
    this.joystick = el(
      "div",
      { class: "joystick", testid: "joystick", title: "hold and drag: up/down surge, left/right yaw" },
      el("div", { class: "cross" }),
      el("span", { class: "lbl", style: { left: "47%", top: "3%" } }, "fwd"),
      el("span", { class: "lbl", style: { left: "45%", bottom: "3%" } }, "back"),
      el("span", { class: "lbl", style: { left: "3%", top: "46%" } }, "port"),
      el("span", { class: "lbl", style: { right: "3%", top: "46%" } }, "stbd"),
      this.knob,
    );
    this.heave = el("input", { type: "range", min: "-1", max: "1", step: "0.01", value: "0", testid: "heave-slider", title: "heave: up -, down +" });
    this.readout = {};
    const dl = el("dl", { class: "kv" });
    for (const [label, key] of [
      ["state", "state"],
      ["surge", "surge"],
      ["yaw", "yaw"],
      ["heave", "heave"],
      ["sway", "sway"],
      ["sent", "sent"],
      ["gamepad", "gamepad"],
      ["thrusters rad/s", "thrusters"],
    ]) {
      this.readout[key] = el("dd", { testid: `teleop-${key}` }, "-");
      dl.append(el("dt", {}, label), this.readout[key]);
    }
    root.append(
      el("h3", {}, "Teleoperation ", el("small", { class: "dim" }, "hmi/teleop, deadman while held")),
      (this.note = ctx.note()),
      el(
        "div",
        { class: "teleop" },
        this.joystick,
        el("div", { class: "heave" }, el("span", { class: "dim" }, "up"), this.heave, el("span", { class: "dim" }, "down"), el("span", { class: "dim" }, "heave")),
        dl,
      ),
      el(
        "p",
        { class: "dim" },
        "Release to stop: the console then sends deadman off with zero demands. The low-level controller obeys only while samples keep coming.",
      ),
    );
    this.attachPointer();
    // gamepads are polled at the publishing rate while one is connected
    this.gamepadTimer = null;
    window.addEventListener("gamepadconnected", (e) => {
      setText(this.readout.gamepad, e.gamepad.id);
      if (!this.gamepadTimer) this.gamepadTimer = setInterval(() => this.pollGamepad(), 1000 / RATE_HZ);
    });
    window.addEventListener("blur", () => this.releaseAll());
    document.addEventListener("visibilitychange", () => {
      if (document.hidden) this.releaseAll();
    });
  }

  attachPointer() {
    const pad = this.joystick;
    const move = (e) => {
      const r = pad.getBoundingClientRect();
      const radius = r.width / 2;
      let dx = (e.clientX - (r.left + radius)) / radius;
      let dy = (e.clientY - (r.top + r.height / 2)) / radius;
      const len = Math.hypot(dx, dy);
      if (len > 1) {
        dx /= len;
        dy /= len;
      }
      this.pad.surge = clamp(-dy, -1, 1);
      this.pad.yaw = clamp(dx, -1, 1);
      this.knob.style.left = `${50 + 50 * dx}%`;
      this.knob.style.top = `${50 + 50 * dy}%`;
    };
    pad.addEventListener("pointerdown", (e) => {
      if (!this.ctx.canPublish()) return;
      e.preventDefault();
      pad.setPointerCapture(e.pointerId);
      this.pad.held = true;
      pad.classList.add("held");
      move(e);
      this.changed();
    });
    pad.addEventListener("pointermove", (e) => {
      if (this.pad.held) move(e);
    });
    const release = () => {
      if (!this.pad.held) return;
      this.pad = { held: false, surge: 0, yaw: 0 };
      pad.classList.remove("held");
      this.knob.style.left = "50%";
      this.knob.style.top = "50%";
      this.changed();
    };
    pad.addEventListener("pointerup", release);
    pad.addEventListener("pointercancel", release);
    pad.addEventListener("lostpointercapture", release);

    const s = this.heave;
    s.addEventListener("pointerdown", () => {
      if (!this.ctx.canPublish()) return;
      this.slider.held = true;
      this.changed();
    });
    const sliderRelease = () => {
      if (!this.slider.held) return;
      this.slider.held = false;
      s.value = "0"; // springs back, like the stick
      this.changed();
    };
    s.addEventListener("pointerup", sliderRelease);
    s.addEventListener("pointercancel", sliderRelease);
    s.addEventListener("lostpointercapture", sliderRelease);
  }

  releaseAll() {
    this.pad = { held: false, surge: 0, yaw: 0 };
    this.joystick.classList.remove("held");
    this.knob.style.left = "50%";
    this.knob.style.top = "50%";
    this.slider.held = false;
    this.heave.value = "0";
    this.changed();
  }

  held() {
    return this.pad.held || this.slider.held || this.gamepad.held;
  }

  // The demand now: the pad (or the gamepad's sticks), the slider (or the gamepad's right stick).
  demand() {
    const g = this.gamepad.held ? this.gamepad : null;
    const heaveSlider = this.slider.held || this.pad.held ? Number(this.heave.value) : 0;
    return {
      surge: this.pad.held ? this.pad.surge : g ? g.surge : 0,
      yaw: this.pad.held ? this.pad.yaw : g ? g.yaw : 0,
      heave: heaveSlider !== 0 || !g ? heaveSlider : g.heave,
      sway: g ? g.sway : 0,
    };
  }

  // Starts the 20 Hz stream when a control is taken, sends the stop when the last one is let go.
  changed() {
    if (this.held() && !this.sending) {
      this.sending = true;
      this.streamStartedMs = Date.now();
      this.lastTickMs = null;
      this.longestTickGapMs = 0;
      this.tick();
      this.timer = setInterval(() => this.tick(), 1000 / RATE_HZ);
    } else if (!this.held() && this.sending) {
      clearInterval(this.timer);
      this.timer = null;
      this.sending = false;
      this.send(false, { surge: 0, yaw: 0, heave: 0, sway: 0 });
      this.releasedMs = Date.now();
    }
  }

  tick() {
    // The page's own timer can stall (a busy machine, a background tab): the longest gap between
    // two samples of this stream says so, the vehicle's deadman timeout acts on it.
    const t = Date.now();
    if (this.lastTickMs !== null) this.longestTickGapMs = Math.max(this.longestTickGapMs, t - this.lastTickMs);
    this.lastTickMs = t;
    if (!this.ctx.canPublish()) {
      this.releaseAll();
      return;
    }
    this.send(true, this.demand());
  }

  send(deadman, d) {
    const ok = this.ctx.publish(TOPICS.teleop, {
      header: zeroHeader(),
      deadman,
      surge: clamp(d.surge, -1, 1),
      sway: clamp(d.sway, -1, 1),
      heave: clamp(d.heave, -1, 1),
      yaw: clamp(d.yaw, -1, 1),
    });
    if (ok) this.sent++;
    this.last = { deadman, ...d };
  }

  pollGamepad() {
    const pads = navigator.getGamepads ? navigator.getGamepads() : [];
    const gp = [...pads].find((p) => p && p.connected);
    if (!gp) {
      clearInterval(this.gamepadTimer);
      this.gamepadTimer = null;
      setText(this.readout.gamepad, "none");
      if (this.gamepad.held) {
        this.gamepad = { held: false, surge: 0, yaw: 0, heave: 0, sway: 0, id: "" };
        this.changed();
      }
      return;
    }
    const axis = (i) => {
      const v = gp.axes[i] ?? 0;
      return Math.abs(v) < GAMEPAD_DEADZONE ? 0 : clamp(v, -1, 1);
    };
    const deadman = GAMEPAD_DEADMAN_BUTTONS.some((i) => gp.buttons[i]?.pressed) && this.ctx.canPublish();
    this.gamepad = { held: deadman, surge: -axis(1), yaw: axis(0), heave: axis(3), sway: axis(2), id: gp.id };
    setText(this.readout.gamepad, `${gp.id.slice(0, 28)}${deadman ? " (deadman)" : ""}`);
    this.changed();
  }

  update() {
    const d = this.sending ? this.demand() : { surge: 0, yaw: 0, heave: 0, sway: 0 };
    setText(this.readout.state, this.sending ? "sending, deadman held" : this.last ? "released (deadman off sent)" : "idle");
    this.readout.state.className = this.sending ? "src-REAL" : "";
    setText(this.readout.surge, fmt(d.surge, 2));
    setText(this.readout.yaw, fmt(d.yaw, 2));
    setText(this.readout.heave, fmt(d.heave, 2));
    setText(this.readout.sway, fmt(d.sway, 2));
    setText(this.readout.sent, this.sent);
    const cmd = this.ctx.store.latest[TOPICS.thrusters];
    if (cmd) setText(this.readout.thrusters, Array.from(cmd.omega_radps, (w) => w.toFixed(0)).join(" "));
  }

  // For tests: what the panel is doing; times in ms of the Unix epoch (Date.now()).
  exposed() {
    return { sending: this.sending, sent: this.sent, streamStartedMs: this.streamStartedMs ?? null, releasedMs: this.releasedMs ?? null, longestTickGapMs: this.longestTickGapMs ?? null, last: this.last ?? null };
  }

  onPublishState(can) {
    this.joystick.style.opacity = can ? "" : "0.45";
    this.heave.disabled = !can;
    if (!can) this.releaseAll();
  }
}
