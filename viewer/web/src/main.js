// stride-view: replays one run (window.STRIDE_RUN, written by stride-view-export as run.js).
// Playback shows the last frame at or before the current time: every drawn pose is a logged one.
import { Scene, FOOT_COLORS, GRF_SCALE, PUSH_SCALE } from './scene.js';
import { Plots } from './plots.js';

const $ = (id) => document.getElementById(id);

// the largest k with t[k] <= time (t sorted)
function frameAt(t, time) {
  let lo = 0, hi = t.length - 1;
  if (time <= t[0]) return 0;
  if (time >= t[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= time + 1e-9) lo = mid; else hi = mid;
  }
  return lo;
}

function fmt(v) {
  if (v === null || v === undefined) return '—';
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (typeof v === 'object') {
    const parts = Object.entries(v).map(([k, x]) => `${k}: ${fmt(x)}`);
    return parts.length ? parts.join(', ') : 'none';
  }
  return String(v);
}

function fillSummary(run) {
  const table = $('summary');
  const add = (k, v, bad = false) => {
    const tr = document.createElement('tr');
    if (bad) tr.className = 'bad';
    const a = document.createElement('td'), b = document.createElement('td');
    a.textContent = k;
    b.textContent = fmt(v);
    tr.append(a, b);
    table.appendChild(tr);
  };
  const s = run.summary;
  if (!s) {
    add('summary', 'no <name>_summary.json in the run folder');
    return;
  }
  const first = ['scenario', 'end_reason', 'fell', 'fall_time_s', 'sim_time_s', 'real_time_factor',
                 'min_torso_height_m', 'max_abs_pitch_rad', 'max_abs_roll_rad', 'max_com_drift_m',
                 'final_com_drift_m', 'deadline_misses', 'torque_saturation', 'terrain'];
  for (const k of first) if (k in s) add(k, k === 'torque_saturation' ? s[k].total : s[k], k === 'fell' && s[k]);
  for (const [k, v] of Object.entries(s)) if (!first.includes(k)) add(k, v);
}

function fillLegend(run) {
  const items = [
    [FOOT_COLORS[0], `right foot: line foot, ground reaction force (${(1 / GRF_SCALE).toFixed(0)} N per m), footholds`],
    [FOOT_COLORS[1], 'left foot: the same'],
    [0xff7f0e, `push at its point (the run's summary) while it acts (${(1 / PUSH_SCALE).toFixed(0)} N per m)`],
    [0x2ca02c, 'CoM path, CoM now'],
  ];
  const legend = $('legend');
  for (const [c, text] of items) {
    const d = document.createElement('div');
    d.innerHTML = `<span class="sw" style="background:#${c.toString(16).padStart(6, '0')}"></span>`;
    d.appendChild(document.createTextNode(text));
    legend.appendChild(d);
  }
  const d = document.createElement('div');
  d.textContent = run.footsteps.planned
    ? 'rings: footholds of the latest plan'
    : 'no planned footholds in this run (no footsteps_planned.csv)';
  legend.appendChild(d);
  for (const w of run.run.warnings) {
    const e = document.createElement('div');
    e.textContent = w;
    $('warnings').appendChild(e);
  }
}

function start() {
  const run = window.STRIDE_RUN;
  if (!run || run.format !== 'stride-view/1') {
    document.body.textContent = 'stride-view: run.js is missing or not a stride-view/1 export ' +
                                '(run stride-view RUN_DIR).';
    return;
  }
  const t = run.frames.t;
  const t0 = t[0], t1 = t[t.length - 1];
  $('subtitle').textContent = `${run.run.name} — ${run.run.dir} — ${t.length} frames, ` +
                              `${(t1 - t0).toFixed(2)} s`;
  fillSummary(run);
  fillLegend(run);

  const scene = new Scene($('scene'), run);
  const state = { time: t0, frame: 0, playing: false, speed: 1, lastWall: null };
  const timeline = $('timeline');
  timeline.min = t0;
  timeline.max = t1;
  timeline.step = 'any';

  let plots = null;
  const show = (time, fromTimeline = false) => {
    state.time = Math.min(Math.max(time, t0), t1);
    state.frame = frameAt(t, state.time);
    scene.setFrame(state.frame);
    if (!fromTimeline) timeline.value = state.time;
    $('clock').textContent = `${state.time.toFixed(3)} s`;
    if (plots) plots.setTime(state.time);
  };
  plots = new Plots($('plots'), run, (time) => show(time));

  const setPlaying = (on) => {
    if (on && state.time >= t1) show(t0);
    state.playing = on;
    state.lastWall = null;
    $('play').innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
  };
  $('play').addEventListener('click', () => setPlaying(!state.playing));
  $('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
  $('follow').addEventListener('change', (e) => { scene.follow = e.target.checked; });
  timeline.addEventListener('input', () => { setPlaying(false); show(Number(timeline.value), true); });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target.tagName !== 'INPUT') { e.preventDefault(); setPlaying(!state.playing); }
  });

  const tick = (wall) => {
    if (state.playing) {
      if (state.lastWall !== null) {
        show(state.time + state.speed * (wall - state.lastWall) / 1000);
        if (state.time >= t1) setPlaying(false);
      }
      state.lastWall = wall;
    } else {
      scene.render();
    }
    requestAnimationFrame(tick);
  };
  show(t0);
  requestAnimationFrame(tick);

  // the page's state, for people at the console and for the browser test
  window.strideViewer = {
    ready: true,
    get time() { return state.time; },
    get frame() { return state.frame; },
    get frameTime() { return t[state.frame]; },
    get csvRow() { return run.frames.csv_row[state.frame]; },
    get playing() { return state.playing; },
    bodyNames: run.model.bodies.map((b) => b.name),
    drawnPose: (name) => scene.drawnPose(name),
    project: (p) => scene.project(p),
    arrows: () => ({ right: scene.grf[0].visible, left: scene.grf[1].visible, push: scene.push.visible }),
    footholds: () => ({ actual: scene.actual.filter((x) => x.mesh.visible).length,
                        planned: scene.planned.filter((x) => x.mesh.visible).length }),
    terrain: run.terrain.type,
    plotCount: document.querySelectorAll('.plot .u-over').length,
    seek: (time) => show(time),
  };
}

start();
