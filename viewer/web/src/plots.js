// The plots linked to the timeline: each has a cursor at the shown time, a click seeks there, and
// the pushes are shaded. A signal the run lacks is said so in the plot instead of drawn.
import uPlot from 'uplot';

const DEG = 180 / Math.PI;

function shadePushes(pushes) {
  return (u) => {
    const { ctx } = u;
    const top = u.bbox.top, h = u.bbox.height;
    ctx.save();
    ctx.fillStyle = 'rgba(255, 127, 14, 0.18)';
    for (const p of pushes) {
      const x0 = u.valToPos(p.start, 'x', true), x1 = u.valToPos(p.end, 'x', true);
      ctx.fillRect(x0, top, Math.max(1, x1 - x0), h);
    }
    ctx.restore();
  };
}

function panel(parent, title) {
  const div = document.createElement('div');
  div.className = 'plot';
  const h = document.createElement('h3');
  h.textContent = title;
  div.appendChild(h);
  parent.appendChild(div);
  return div;
}

function note(div, text) {
  const n = document.createElement('div');
  n.className = 'note';
  n.textContent = text;
  div.appendChild(n);
}

export class Plots {
  constructor(container, run, onSeek) {
    this.plots = [];
    this.onSeek = onSeek;
    const t = run.frames.t, s = run.signals, pushes = run.pushes || [];
    const width = Math.max(300, Math.floor(container.clientWidth / 2) - 8);
    const make = (div, series, data, opts = {}) => {
      const u = new uPlot({
        width, height: 170,
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        scales: { x: { time: false }, ...(opts.scales || {}) },
        axes: opts.axes || [{}, {}],
        series: [{ label: 't [s]' }, ...series],
        hooks: { drawAxes: [shadePushes(pushes)] },
      }, data, div);
      const cur = document.createElement('div');
      cur.className = 'cursor';
      u.over.appendChild(cur);
      u.over.addEventListener('click', (e) => this.onSeek(u.posToVal(e.offsetX, 'x')));
      this.plots.push({ u, cur });
      return u;
    };
    const has = (...names) => names.every((n) => Array.isArray(s[n]));
    const line = (label, stroke, extra = {}) => ({ label, stroke, width: 1.5, ...extra });

    // 1. velocity against the command
    let div = panel(container, 'velocity vs command (heading frame)');
    if (has('v_forward', 'v_lateral', 'yaw_rate')) {
      const series = [line('v fwd [m/s]', '#1f77b4'), line('v lat [m/s]', '#ff7f0e'),
                      line('yaw rate [rad/s]', '#2ca02c')];
      const data = [t, s.v_forward, s.v_lateral, s.yaw_rate];
      if (has('cmd_vx', 'cmd_vy', 'cmd_yaw_rate')) {
        series.push(line('cmd vx', '#1f77b4', { dash: [6, 4] }), line('cmd vy', '#ff7f0e', { dash: [6, 4] }),
                    line('cmd yaw rate', '#2ca02c', { dash: [6, 4] }));
        data.push(s.cmd_vx, s.cmd_vy, s.cmd_yaw_rate);
      } else {
        note(div, 'no velocity command in this run (no cmd_* columns, no scenario file)');
      }
      make(div, series, data);
    } else {
      note(div, 'no base twist in this log (v_B_*, omega_B_* columns)');
    }

    // 2. roll, pitch and height
    div = panel(container, 'torso roll / pitch [deg] and height [m]');
    {
      const series = [line('roll [deg]', '#9467bd', { scale: 'deg' }),
                      line('pitch [deg]', '#8c564b', { scale: 'deg' })];
      const data = [t, s.roll.map((x) => x * DEG), s.pitch.map((x) => x * DEG)];
      if (has('torso_height')) {
        series.push(line('height [m]', '#17becf', { scale: 'm' }));
        data.push(s.torso_height);
      } else {
        note(div, 'no torso height (no torso_height column and no scenario terrain)');
      }
      make(div, series, data, {
        scales: { deg: {}, m: {} },
        axes: [{}, { scale: 'deg' }, { scale: 'm', side: 1, grid: { show: false } }],
      });
    }

    // 3. stance-foot forces
    div = panel(container, 'foot forces [N]');
    if (has('right_fz', 'left_fz')) {
      const series = [line('right Fz', '#d62728'), line('left Fz', '#1f77b4')];
      const data = [t, s.right_fz, s.left_fz];
      if (has('right_fx', 'right_fy', 'left_fx', 'left_fy')) {
        const txy = (x, y) => x.map((v, i) => Math.hypot(v, y[i]));
        series.push(line('right |Fxy|', '#d62728', { dash: [4, 3] }),
                    line('left |Fxy|', '#1f77b4', { dash: [4, 3] }));
        data.push(txy(s.right_fx, s.right_fy), txy(s.left_fx, s.left_fy));
      }
      if (has('dist_fx', 'dist_fy')) {
        series.push(line('push |F|', '#ff7f0e'));
        data.push(s.dist_fx.map((v, i) => Math.hypot(v, s.dist_fy[i], s.dist_fz ? s.dist_fz[i] : 0)));
      }
      make(div, series, data);
    } else {
      note(div, 'no foot forces in this log (right_fz, left_fz columns)');
    }

    // 4. solver times and deadline misses
    div = panel(container, 'solver times [µs] and deadline misses');
    const misses = run.deadline_misses || {};
    if (misses.totals) {
      const parts = Object.entries(misses.totals).map(([k, v]) => `${k}: ${v}`);
      note(div, 'deadline misses (summary): ' + (parts.join(', ') || 'none'));
    }
    if (run.solver && Object.keys(run.solver).length) {
      // services solve at their own rates: put every series on the union of their times
      const names = Object.keys(run.solver);
      const times = [...new Set(names.flatMap((n) => run.solver[n].t))].sort((a, b) => a - b);
      const index = new Map(times.map((x, i) => [x, i]));
      const palette = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b'];
      const series = [], data = [times];
      names.forEach((n, i) => {
        const col = new Array(times.length).fill(null);
        run.solver[n].t.forEach((x, j) => { col[index.get(x)] = run.solver[n].solve_us[j]; });
        series.push(line(n + ' solve', palette[i % palette.length], { spanGaps: true }));
        data.push(col);
        if (run.solver[n].deadline_us) {
          series.push(line(n + ' deadline', palette[i % palette.length], { dash: [2, 3], width: 1 }));
          data.push(times.map(() => run.solver[n].deadline_us));
        }
      });
      make(div, series, data, { scales: { y: { distr: 3 } }, axes: [{}, { size: 70 }] });
    } else {
      note(div, 'no solver times in this run (no solver_times.csv in the run folder)');
    }
    if (misses.events && misses.events.length) {
      note(div, `${misses.events.length} deadline-miss events logged (deadline_misses.csv), first at ${misses.events[0].time.toFixed(3)} s`);
    } else if (!misses.events) {
      note(div, 'no deadline-miss events file (deadline_misses.csv): totals only');
    }
  }

  setTime(t) {
    for (const { u, cur } of this.plots) {
      const x = u.valToPos(t, 'x');
      cur.style.left = `${x}px`;
      cur.style.display = Number.isFinite(x) ? 'block' : 'none';
    }
  }
}
