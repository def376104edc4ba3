// The 3-D scene: the robot from the exported geometry (collision shapes, bones, line feet), posed
// per frame from the exported body poses (no kinematics here), the terrain, footholds, the stance
// feet's ground reaction forces, the push and the CoM path. World is z-up, as in stride.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export const FOOT_COLORS = [0xd62728, 0x1f77b4];  // right, left
export const GRF_SCALE = 1 / 400;                  // m of arrow per N
export const PUSH_SCALE = 1 / 50;                  // m of arrow per N

function material(color, opts = {}) {
  return new THREE.MeshStandardMaterial({ color, roughness: 0.7, metalness: 0.05, ...opts });
}

// a cylinder from a to b (three's cylinders run along +y)
function segment(a, b, radius, mat) {
  const va = new THREE.Vector3(...a), vb = new THREE.Vector3(...b);
  const len = va.distanceTo(vb);
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, len, 12), mat);
  mesh.position.copy(va).add(vb).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vb.clone().sub(va).normalize());
  return mesh;
}

function capsule(a, b, radius, mat) {
  const va = new THREE.Vector3(...a), vb = new THREE.Vector3(...b);
  const len = va.distanceTo(vb);
  const mesh = new THREE.Mesh(new THREE.CapsuleGeometry(radius, len, 4, 12), mat);
  mesh.position.copy(va).add(vb).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vb.clone().sub(va).normalize());
  return mesh;
}

function shapeMesh(shape, mat) {
  let geom;
  const s = shape.size;
  if (shape.type === 'box') geom = new THREE.BoxGeometry(s[0], s[1], s[2]);
  else if (shape.type === 'sphere') geom = new THREE.SphereGeometry(s[0], 20, 14);
  else geom = new THREE.CylinderGeometry(s[0], s[0], s[1], 20);
  const mesh = new THREE.Mesh(geom, mat);
  const holder = new THREE.Group();
  if (shape.type === 'cylinder') mesh.rotation.x = Math.PI / 2;  // URDF cylinders run along z
  holder.add(mesh);
  holder.position.set(...shape.position);
  const q = shape.quaternion_wxyz;
  holder.quaternion.set(q[1], q[2], q[3], q[0]);
  return holder;
}

// a solid arrow (shaft and head) from `origin` along `dir` with total length `len`; ArrowHelper's
// one-pixel line is too thin to read in a screenshot
class Arrow extends THREE.Group {
  constructor(color, shaftRadius, headRadius) {
    super();
    const mat = new THREE.MeshStandardMaterial({ color, roughness: 0.5 });
    this.shaft = new THREE.Mesh(new THREE.CylinderGeometry(shaftRadius, shaftRadius, 1, 12), mat);
    this.head = new THREE.Mesh(new THREE.ConeGeometry(headRadius, 1, 16), mat);
    this.headRadius = headRadius;
    this.add(this.shaft, this.head);
  }

  set(origin, dir, len) {
    const head = Math.min(0.4 * len, 3 * this.headRadius);
    const shaft = Math.max(len - head, 1e-4);
    this.position.copy(origin);
    this.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
    this.shaft.scale.set(1, shaft, 1);
    this.shaft.position.set(0, shaft / 2, 0);
    this.head.scale.set(1, head, 1);
    this.head.position.set(0, shaft + head / 2, 0);
  }
}

function buildRobot(model) {
  const robot = new THREE.Group();
  robot.name = 'robot';
  const shapeMat = material(0x8a94a6, { transparent: true, opacity: 0.85 });
  const toeHeelMat = material(0x8a94a6, { transparent: true, opacity: 0.35 });
  const boneMat = material(0x3c4250);
  const jointMat = material(0xe0a030);
  const bodies = model.bodies.map((b) => {
    const g = new THREE.Group();
    g.name = b.name;
    g.matrixAutoUpdate = true;
    for (const s of b.shapes) {
      const toeOrHeel = /_(toe|heel)$/.test(s.link);
      g.add(shapeMesh(s, toeOrHeel ? toeHeelMat : shapeMat));
    }
    for (const end of b.bones) g.add(segment([0, 0, 0], end, 0.012, boneMat));
    if (b.parent >= 0) g.add(new THREE.Mesh(new THREE.SphereGeometry(0.02, 14, 10), jointMat));
    robot.add(g);
    return g;
  });
  for (const [i, f] of model.feet.entries()) {
    const mat = material(FOOT_COLORS[i]);
    bodies[f.body].add(capsule(f.heel, f.toe, Math.max(f.radius, 0.004), mat));
  }
  return { robot, bodies };
}

function buildTerrain(terrain, bounds) {
  const group = new THREE.Group();
  group.name = 'terrain';
  if (terrain.grid) {
    const g = terrain.grid;
    const geom = new THREE.BufferGeometry();
    const pos = new Float32Array(g.nx * g.ny * 3);
    const col = new Float32Array(g.nx * g.ny * 3);
    let zmin = Infinity, zmax = -Infinity;
    for (const z of g.z) { zmin = Math.min(zmin, z); zmax = Math.max(zmax, z); }
    const c0 = new THREE.Color(0x9fb59a), c1 = new THREE.Color(0x6d5b45), c = new THREE.Color();
    for (let iy = 0; iy < g.ny; ++iy) {
      for (let ix = 0; ix < g.nx; ++ix) {
        const k = iy * g.nx + ix;
        pos[3 * k] = g.x0 + ix * g.step;
        pos[3 * k + 1] = g.y0 + iy * g.step;
        pos[3 * k + 2] = g.z[k];
        c.copy(c0).lerp(c1, zmax > zmin ? (g.z[k] - zmin) / (zmax - zmin) : 0);
        col.set([c.r, c.g, c.b], 3 * k);
      }
    }
    const idx = [];
    for (let iy = 0; iy + 1 < g.ny; ++iy) {
      for (let ix = 0; ix + 1 < g.nx; ++ix) {
        const a = iy * g.nx + ix, b = a + 1, d = a + g.nx, e = d + 1;
        idx.push(a, b, e, a, e, d);
      }
    }
    geom.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geom.setAttribute('color', new THREE.BufferAttribute(col, 3));
    geom.setIndex(idx);
    geom.computeVertexNormals();
    group.add(new THREE.Mesh(geom, material(0xffffff, { vertexColors: true, side: THREE.DoubleSide })));
  } else {
    const size = Math.max(8, 2 * Math.max(Math.abs(bounds.xmin), Math.abs(bounds.xmax),
                                          Math.abs(bounds.ymin), Math.abs(bounds.ymax)) + 4);
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(size, size), material(0xc9cfc2));
    group.add(plane);
    const grid = new THREE.GridHelper(size, Math.round(size / 0.5), 0x888888, 0xaaaaaa);
    grid.rotation.x = Math.PI / 2;
    grid.position.z = 0.001;
    group.add(grid);
  }
  return group;
}

function footprint(position, foot, yaw, opts) {
  const geom = new THREE.PlaneGeometry(0.135, 0.04);
  const mat = new THREE.MeshBasicMaterial({ color: FOOT_COLORS[foot], transparent: true,
                                            opacity: opts.opacity, side: THREE.DoubleSide,
                                            depthWrite: false });
  const m = opts.ring
    ? new THREE.Mesh(new THREE.RingGeometry(0.03, 0.042, 24), mat)
    : new THREE.Mesh(geom, mat);
  m.position.set(position[0], position[1], position[2] + 0.003);
  m.rotation.z = yaw || 0;
  return m;
}

export class Scene {
  constructor(container, run) {
    this.run = run;
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdfe6ec);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.02, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667766, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);

    const f = run.frames;
    this.nb = run.model.bodies.length;
    const bounds = { xmin: Infinity, xmax: -Infinity, ymin: Infinity, ymax: -Infinity };
    for (let k = 0; k < f.count; ++k) {
      const x = f.body_pose[k * this.nb * 7], y = f.body_pose[k * this.nb * 7 + 1];
      bounds.xmin = Math.min(bounds.xmin, x); bounds.xmax = Math.max(bounds.xmax, x);
      bounds.ymin = Math.min(bounds.ymin, y); bounds.ymax = Math.max(bounds.ymax, y);
    }
    this.scene.add(buildTerrain(run.terrain, bounds));
    const { robot, bodies } = buildRobot(run.model);
    this.robot = robot;
    this.bodies = bodies;
    this.scene.add(robot);

    // CoM path (the whole run) and the CoM now with its ground projection
    const pts = [];
    for (let k = 0; k < f.count; ++k) pts.push(new THREE.Vector3(f.com[3 * k], f.com[3 * k + 1], f.com[3 * k + 2]));
    const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                                new THREE.LineBasicMaterial({ color: 0x2ca02c }));
    path.name = 'com_path';
    this.scene.add(path);
    this.comMarker = new THREE.Mesh(new THREE.SphereGeometry(0.025, 16, 12),
                                    new THREE.MeshBasicMaterial({ color: 0x2ca02c }));
    this.scene.add(this.comMarker);
    this.comShadow = new THREE.Mesh(new THREE.RingGeometry(0.015, 0.025, 20),
                                    new THREE.MeshBasicMaterial({ color: 0x2ca02c, side: THREE.DoubleSide }));
    this.scene.add(this.comShadow);

    // footholds: actual (filled, appear at touchdown), planned (rings, from the latest plan)
    this.actual = run.footsteps.actual.map((s) => {
      const m = footprint(s.position, s.foot, s.yaw, { opacity: 0.55 });
      m.visible = false;
      this.scene.add(m);
      return { step: s, mesh: m };
    });
    this.planned = [];
    if (run.footsteps.planned) {
      this.planned = run.footsteps.planned.map((s) => {
        const m = footprint(s.position, s.foot, s.yaw, { opacity: 0.9, ring: true });
        m.visible = false;
        this.scene.add(m);
        return { step: s, mesh: m };
      });
    }

    // arrows: ground reaction force per foot, the push
    this.grf = FOOT_COLORS.map((c) => {
      const a = new Arrow(c, 0.006, 0.016);
      a.visible = false;
      this.scene.add(a);
      return a;
    });
    this.push = new Arrow(0xff7f0e, 0.01, 0.025);
    this.push.visible = false;
    this.scene.add(this.push);

    this.follow = true;
    this.lastBase = null;
    const p0 = this.basePosition(0);
    this.controls.target.set(p0[0], p0[1], p0[2] - 0.2);
    this.camera.position.set(p0[0] + 1.0, p0[1] - 1.6, p0[2] + 0.25);
    this.controls.update();
    this.resize();
    window.addEventListener('resize', () => this.resize());
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  basePosition(k) {
    const o = k * this.nb * 7;
    const p = this.run.frames.body_pose;
    return [p[o], p[o + 1], p[o + 2]];
  }

  // shows frame k at sim time t (t is the frame's own time; footholds and plans are by time)
  setFrame(k) {
    const f = this.run.frames, s = this.run.signals, t = f.t[k];
    for (let b = 0; b < this.nb; ++b) {
      const o = (k * this.nb + b) * 7;
      const p = f.body_pose;
      this.bodies[b].position.set(p[o], p[o + 1], p[o + 2]);
      this.bodies[b].quaternion.set(p[o + 4], p[o + 5], p[o + 6], p[o + 3]);
    }
    this.robot.updateMatrixWorld(true);
    this.comMarker.position.set(f.com[3 * k], f.com[3 * k + 1], f.com[3 * k + 2]);
    this.comShadow.position.set(f.com[3 * k], f.com[3 * k + 1], 0.002);

    ['right', 'left'].forEach((side, i) => {
      const a = this.grf[i];
      const fz = s[side + '_fz'];
      const inContact = s[side + '_contact'] ? s[side + '_contact'][k] > 0.5 : (fz && fz[k] > 1);
      if (!fz || !inContact || !(fz[k] > 1)) { a.visible = false; return; }
      const F = new THREE.Vector3(s[side + '_fx'][k], s[side + '_fy'][k], fz[k]);
      const at = new THREE.Vector3(s[side + '_cop_x'][k], s[side + '_cop_y'][k], s[side + '_cop_z'][k]);
      a.set(at, F.clone().normalize(), F.length() * GRF_SCALE);
      a.visible = true;
    });

    // the push, drawn ending at its application point (push_point) while it acts
    const fx = s.dist_fx, fy = s.dist_fy, fzd = s.dist_fz;
    if (fx && (fx[k] || fy[k] || fzd[k])) {
      const F = new THREE.Vector3(fx[k], fy[k], fzd[k]);
      const len = F.length() * PUSH_SCALE;
      const dir = F.clone().normalize();
      const at = new THREE.Vector3(f.push_point[3 * k], f.push_point[3 * k + 1], f.push_point[3 * k + 2]);
      this.push.set(at.clone().addScaledVector(dir, -len), dir, len);
      this.push.visible = true;
    } else {
      this.push.visible = false;
    }

    for (const a of this.actual) a.mesh.visible = a.step.t_on <= t + 1e-9;
    if (this.planned.length) {
      let latest = -Infinity;
      for (const p of this.planned) if (p.step.time <= t + 1e-9) latest = Math.max(latest, p.step.time);
      for (const p of this.planned) p.mesh.visible = p.step.time === latest;
    }

    const base = this.basePosition(k);
    if (this.follow && this.lastBase) {
      const d = new THREE.Vector3(base[0] - this.lastBase[0], base[1] - this.lastBase[1], 0);
      this.camera.position.add(d);
      this.controls.target.add(d);
    }
    this.lastBase = base;
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  render() {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  // the drawn pose of a body: its object's world matrix, as three.js renders it
  drawnPose(name) {
    const g = this.bodies.find((b) => b.name === name);
    if (!g) return null;
    g.updateWorldMatrix(true, false);
    const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
    g.matrixWorld.decompose(p, q, s);
    const m = new THREE.Matrix4().makeRotationFromQuaternion(q).elements;  // column-major
    return { position: [p.x, p.y, p.z],
             rotation: [[m[0], m[4], m[8]], [m[1], m[5], m[9]], [m[2], m[6], m[10]]] };
  }

  // where a world point lands on the canvas, in CSS pixels (for the test: is the robot in view)
  project(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    const w = this.container.clientWidth, h = this.container.clientHeight;
    return { x: (v.x + 1) / 2 * w, y: (1 - v.y) / 2 * h, inFront: v.z < 1 };
  }
}
