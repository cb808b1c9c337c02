// 3D view (three.js): the world's height map as a mesh, the water surface, the vehicle at its
// nav/state pose (its true pose from sim/state as a wireframe), its sonar cones and the hit points,
// and both trajectories.
//
// Axes: three.js X = east ({E} y), Y = up (-{E} z), Z = south (-{E} x): right-handed, like NED.
// The vehicle's body {G} (a forward, b starboard, c down) maps to its group's local
// (X = b, Y = -c, Z = -a), and the group turns about Y by -heading.

import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { fitCanvas, rad } from "../util.js";
import { depthColor } from "../world.js";
import { TOPICS } from "../contract.js";
import { XY_COLORS } from "./xy.js";

const MAX_MESH_SIDE = 120; // vertices along a side of the terrain mesh (the grid is subsampled)
const HIT_CAPACITY = 3000;
const MAX_RATE_HZ = 20;
const TRACK_CAPACITY = 20000;

const toThree = (x, y, z) => new THREE.Vector3(y, -z, -x);

export class ThreeView {
  constructor(canvas, state) {
    this.canvas = canvas;
    this.state = state;
    this.dirty = true;
    this.follow = true;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x0b1a2a);
    this.camera = new THREE.PerspectiveCamera(50, 1, 0.1, 2000);
    this.camera.position.set(-5, 6, 9); // behind and above the start, looking north-east
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener("change", () => {
      this.dirty = true;
    });
    this.scene.add(new THREE.HemisphereLight(0xcfe6ff, 0x33291c, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(40, 80, 30);
    this.scene.add(sun);

    this.terrain = null;
    this.water = null;
    this.vehicle = this.makeVehicle(0xffd23f, false);
    this.scene.add(this.vehicle);
    this.truth = this.makeVehicle(0x3ee0d0, true);
    this.truth.visible = false;
    this.scene.add(this.truth);
    this.cones = new Map(); // transducer -> cone mesh (child of the vehicle)

    const hitGeometry = new THREE.BufferGeometry();
    hitGeometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * HIT_CAPACITY), 3));
    hitGeometry.setDrawRange(0, 0);
    this.hits = new THREE.Points(hitGeometry, new THREE.PointsMaterial({ color: XY_COLORS.hit, size: 0.35 }));
    this.hits.frustumCulled = false;
    this.hitNext = 0;
    this.hitCount = 0;
    this.scene.add(this.hits);

    this.navLine = this.makeLine(XY_COLORS.sensed);
    this.truthLine = this.makeLine(XY_COLORS.truth);
    this.lineVersions = { nav: -1, truth: -1 };
    this.others = new Map(); // a fleet's other vehicles: name -> {mesh, line}
    this.lastPose = "";
    this.lastRenderMs = -Infinity;
    new ResizeObserver(() => {
      this.dirty = true;
    }).observe(canvas);
  }

  // A fleet's other vehicles: each its navigated track and its hull at its nav/state pose.
  updateOthers() {
    for (const [name, v] of this.state.fleet.vehicles) {
      let o = this.others.get(name);
      if (!o) {
        o = { mesh: this.makeVehicle(0x8fb8ff, false), line: this.makeLine(XY_COLORS.other) };
        this.scene.add(o.mesh);
        this.others.set(name, o);
      }
      const selected = name === this.state.conn.vehicle;
      o.line.visible = !selected;
      o.mesh.visible = !selected && v.nav !== null;
      if (selected) continue;
      this.updateLine(o.line, v.navTrack, `other:${name}`);
      if (v.nav) {
        o.mesh.position.copy(toThree(v.nav.x_m, v.nav.y_m, v.nav.depth_m));
        o.mesh.rotation.set(0, -rad(v.nav.heading_deg), 0);
      }
    }
  }

  makeLine(color) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * TRACK_CAPACITY), 3));
    geometry.setDrawRange(0, 0);
    const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
    line.frustumCulled = false;
    this.scene.add(line);
    return line;
  }

  // GARBI's envelope box 1.3 x 0.7 x 0.9 m with a bow marker.
  makeVehicle(color, wireframe) {
    const group = new THREE.Group();
    const body = new THREE.Mesh(
      new THREE.BoxGeometry(0.7, 0.9, 1.3),
      wireframe
        ? new THREE.MeshBasicMaterial({ color, wireframe: true })
        : new THREE.MeshLambertMaterial({ color }),
    );
    group.add(body);
    if (!wireframe) {
      const bow = new THREE.Mesh(new THREE.ConeGeometry(0.3, 0.5, 16), new THREE.MeshLambertMaterial({ color: 0xff7a00 }));
      bow.rotation.x = -Math.PI / 2; // the cone's +Y to the group's -Z (forward)
      bow.position.set(0, 0, -0.9);
      group.add(bow);
    }
    return group;
  }

  setWorld(world, maxSide = MAX_MESH_SIDE) {
    if (this.terrain) {
      this.scene.remove(this.terrain);
      this.terrain.geometry.dispose();
      this.terrain = null;
    }
    if (this.water) {
      this.scene.remove(this.water);
      this.water = null;
    }
    if (!world) return;
    const stride = Math.max(1, Math.ceil(Math.max(world.rows, world.cols) / maxSide));
    const nr = Math.floor((world.rows - 1) / stride) + 1;
    const nc = Math.floor((world.cols - 1) / stride) + 1;
    const positions = new Float32Array(3 * nr * nc);
    const heights = new Float32Array(nr * nc);
    for (let i = 0, k = 0; i < nr; i++) {
      for (let j = 0; j < nc; j++, k++) {
        const d = world.depths[i * stride * world.cols + j * stride];
        const depth = Number.isFinite(d) ? d : world.maxDepth;
        heights[k] = -depth;
        const p = toThree(world.cellX(i * stride), world.cellY(j * stride), depth);
        positions.set([p.x, p.y, p.z], 3 * k);
      }
    }
    // Lighting baked into the vertex colours (an unlit material is what a software GPU draws
    // fastest): ambient + a sun from the north-west, from the height field's normals.
    const h = stride * world.res;
    const sun = new THREE.Vector3(-0.45, 0.8, -0.4).normalize();
    const colors = new Float32Array(3 * nr * nc);
    for (let i = 0, k = 0; i < nr; i++) {
      for (let j = 0; j < nc; j++, k++) {
        const east = (heights[i * nc + Math.min(nc - 1, j + 1)] - heights[i * nc + Math.max(0, j - 1)]) / (2 * h);
        const south = (heights[Math.min(nr - 1, i + 1) * nc + j] - heights[Math.max(0, i - 1) * nc + j]) / (2 * h);
        const n = new THREE.Vector3(-east, 1, -south).normalize();
        const light = 0.55 + 0.75 * Math.max(0, n.dot(sun));
        const [cr, cg, cb] = depthColor(-heights[k], world.maxDepth);
        colors[3 * k] = Math.min(1, (cr / 255) * 1.3 * light);
        colors[3 * k + 1] = Math.min(1, (cg / 255) * 1.3 * light);
        colors[3 * k + 2] = Math.min(1, (cb / 255) * 1.3 * light);
      }
    }
    const index = new Uint32Array(6 * (nr - 1) * (nc - 1));
    let q = 0;
    for (let i = 0; i + 1 < nr; i++) {
      for (let j = 0; j + 1 < nc; j++) {
        const a = i * nc + j;
        const b = a + 1;
        const c = a + nc;
        const d = c + 1;
        index.set([a, c, b, b, c, d], q);
        q += 6;
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute("color", new THREE.BufferAttribute(colors, 3));
    geometry.setIndex(new THREE.BufferAttribute(index, 1));
    this.terrain = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ vertexColors: true }));
    this.scene.add(this.terrain);

    const sx = world.yMax - world.yMin;
    const sz = world.xMax - world.xMin;
    this.water = new THREE.Mesh(
      new THREE.PlaneGeometry(sx, sz),
      new THREE.MeshBasicMaterial({ color: 0x3a8fd0, transparent: true, opacity: 0.1, depthWrite: false, side: THREE.DoubleSide }),
    );
    this.water.rotation.x = -Math.PI / 2;
    const centre = toThree((world.xMin + world.xMax) / 2, (world.yMin + world.yMax) / 2, 0);
    this.water.position.copy(centre);
    this.scene.add(this.water);
    this.dirty = true;
  }

  addHit(x, y, z) {
    const attr = this.hits.geometry.getAttribute("position");
    attr.setXYZ(this.hitNext, y, -z, -x);
    attr.needsUpdate = true;
    this.hitNext = (this.hitNext + 1) % HIT_CAPACITY;
    this.hitCount = Math.min(HIT_CAPACITY, this.hitCount + 1);
    this.hits.geometry.setDrawRange(0, this.hitCount);
    this.dirty = true;
  }

  updateLine(line, track, key) {
    if (!track || this.lineVersions[key] === track.version) return;
    this.lineVersions[key] = track.version;
    const attr = line.geometry.getAttribute("position");
    const n = Math.min(track.length, TRACK_CAPACITY);
    const from = track.length - n;
    for (let i = 0; i < n; i++) attr.setXYZ(i, track.y[from + i], -track.z[from + i], -track.x[from + i]);
    attr.needsUpdate = true;
    line.geometry.setDrawRange(0, n);
    this.dirty = true;
  }

  // A cone of unit length with its apex at the origin along -Y, scaled to the range.
  cone(beam) {
    let mesh = this.cones.get(beam.transducer);
    if (!mesh || mesh.userData.aperture !== beam.aperture_deg) {
      if (mesh) this.vehicle.remove(mesh);
      const radius = Math.tan(rad(beam.aperture_deg / 2));
      const geometry = new THREE.ConeGeometry(radius, 1, 24, 1, true);
      geometry.translate(0, -0.5, 0); // apex (cone's +Y end) at the origin, base at -1
      mesh = new THREE.Mesh(
        geometry,
        new THREE.MeshBasicMaterial({ color: 0x50ffa0, transparent: true, opacity: 0.18, depthWrite: false, side: THREE.DoubleSide }),
      );
      mesh.userData.aperture = beam.aperture_deg;
      this.cones.set(beam.transducer, mesh);
      this.vehicle.add(mesh);
    }
    return mesh;
  }

  render() {
    const size = fitCanvas(this.canvas);
    if (size.changed || this.lastSize !== `${size.w}x${size.h}`) {
      this.lastSize = `${size.w}x${size.h}`;
      this.renderer.setSize(size.w, size.h, false);
      this.camera.aspect = size.w / size.h;
      this.camera.updateProjectionMatrix();
      this.dirty = true;
    }
    const nav = this.state.store.latest[TOPICS.navState];
    const sim = this.state.store.latest[TOPICS.simState];
    const pose = nav ? `${nav.x_m},${nav.y_m},${nav.depth_m},${nav.heading_deg}` : "";
    if (pose !== this.lastPose) {
      this.lastPose = pose;
      this.dirty = true;
    }
    this.updateLine(this.navLine, this.state.navTrack, "nav");
    this.updateLine(this.truthLine, this.state.truthTrack, "truth");
    this.updateOthers();
    if (!this.dirty) return false;
    // at most MAX_RATE_HZ: a software-rendered GPU (headless, virtual machines) spends tens of
    // ms per frame, and the other views must keep their rate
    const now = performance.now();
    if (now - this.lastRenderMs < 1000 / MAX_RATE_HZ) return false;
    this.lastRenderMs = now;
    this.dirty = false;

    if (nav) {
      const p = toThree(nav.x_m, nav.y_m, nav.depth_m);
      if (this.follow) {
        // keep the camera's offset from the target, move both with the vehicle
        const offset = this.camera.position.clone().sub(this.controls.target);
        this.controls.target.copy(p);
        this.camera.position.copy(p).add(offset);
        this.controls.update();
      }
      this.vehicle.position.copy(p);
      this.vehicle.rotation.set(0, -rad(nav.heading_deg), 0);
      this.vehicle.visible = true;
      const shown = new Set();
      for (const beam of this.state.sonarBeams(nav)) {
        const mesh = this.cone(beam);
        const dir = new THREE.Vector3(beam.axis_G.y, -beam.axis_G.z, -beam.axis_G.x).normalize();
        mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, -1, 0), dir);
        mesh.position.set(beam.mount_G.y, -beam.mount_G.z, -beam.mount_G.x);
        mesh.scale.setScalar(Math.max(0.05, beam.length_m));
        mesh.material.color.set(beam.echo ? 0x50ffa0 : 0x90a4b8);
        mesh.material.opacity = beam.echo ? 0.22 : 0.07;
        mesh.visible = true;
        shown.add(beam.transducer);
      }
      for (const [t, mesh] of this.cones) if (!shown.has(t)) mesh.visible = false;
    } else {
      this.vehicle.visible = false;
    }
    if (sim) {
      this.truth.visible = true;
      this.truth.position.copy(toThree(sim.position_E_m.x, sim.position_E_m.y, sim.position_E_m.z));
      // ZYX (yaw, pitch, roll) in NED is, in these axes, rotations about Y (-yaw), X (pitch), Z (-roll)
      this.truth.rotation.set(sim.orientation.pitch_rad, -sim.orientation.yaw_rad, -sim.orientation.roll_rad, "YXZ");
    } else {
      this.truth.visible = false;
    }
    this.renderer.render(this.scene, this.camera);
    return true;
  }
}
