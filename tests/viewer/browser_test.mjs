// The replay page in a real browser (Debian's chromium, headless, driven by playwright-core):
// stride-view builds the page of the committed run, the browser opens it from file://, waits for
// the scene, scrubs the timeline, and the drawn pose of every body (three.js world matrices) must
// equal common/model's forward kinematics of the logged row at that time, computed separately by
// stride-model eval. No console error may be logged. Screenshots go to the build folder.
//
//   node tests/viewer/browser_test.mjs SOURCE_DIR BUILD_DIR
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [source, build] = process.argv.slice(2);
const fail = (msg) => { console.error(`FAIL: ${msg}`); process.exitCode = 1; };
const runDir = join(source, 'tests', 'data', 'view_push_xy');
const outDir = join(build, 'viewer_browser');
const pageDir = join(outDir, 'page');
const chromiumPath = process.env.STRIDE_CHROMIUM || '/usr/bin/chromium';
const pw = join(source, 'viewer', 'web', 'node_modules', 'playwright-core', 'index.mjs');
for (const [p, why] of [[chromiumPath, 'Debian chromium (deploy/install-deps.sh installs it)'],
                        [pw, 'playwright-core (deploy/install-deps.sh runs npm ci in viewer/web)'],
                        [join(build, 'viewer', 'web', 'viewer.js'), 'the bundled page (target stride_viewer_web)']]) {
  if (!existsSync(p)) { console.error(`FAIL: ${p} missing: ${why}`); process.exit(1); }
}
const { chromium } = await import(pathToFileURL(pw).href);

rmSync(outDir, { recursive: true, force: true });
mkdirSync(outDir, { recursive: true });
execFileSync(join(build, 'bin', 'stride-view'), [runDir, '--out', pageDir], { stdio: 'inherit' });

// the log, read here independently of the exporter
const csvText = readFileSync(join(runDir, 'push_xy.csv'), 'utf8').trim().split('\n');
const header = csvText[0].split(',');
const rows = csvText.slice(1).map((l) => l.split(',').map(Number));
const col = (name) => { const i = header.indexOf(name); if (i < 0) throw new Error(`no column ${name}`); return i; };
const jointNames = JSON.parse(execFileSync(join(build, 'bin', 'stride-model'), ['summary', '--json']))
  .joints.map((j) => j.name);
const qOfRow = (r) => [...['base_x', 'base_y', 'base_z', 'quat_w', 'quat_x', 'quat_y', 'quat_z'],
                       ...jointNames.map((j) => `q_${j}`)].map((c) => rows[r][col(c)]);

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files'],
});
const errors = [];
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('request', (r) => { if (!r.url().startsWith('file://')) errors.push(`network request: ${r.url()}`); });
  const t0 = Date.now();
  await page.goto(pathToFileURL(join(pageDir, 'index.html')).href);
  await page.waitForFunction(() => window.strideViewer && window.strideViewer.ready, null, { timeout: 20000 });
  console.log(`scene ready in ${Date.now() - t0} ms`);

  const scrub = async (time) => {
    await page.$eval('#timeline', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input')); }, time);
    return page.evaluate(() => ({ time: strideViewer.time, frameTime: strideViewer.frameTime,
                                  row: strideViewer.csvRow, arrows: strideViewer.arrows() }));
  };

  // during the y push (3.0 s to 3.2 s): the drawn pose against forward kinematics of the log
  const T = 3.1;
  const at = await scrub(T);
  const clock = await page.textContent('#clock');
  if (Math.abs(at.time - T) > 1e-9) fail(`timeline at ${at.time}, asked ${T}`);
  if (clock.trim() !== `${T.toFixed(3)} s`) fail(`clock shows '${clock}'`);
  // the frame shown is the last logged row at or before T
  const tcol = col('time');
  let expectRow = 0;
  for (let r = 0; r < rows.length; ++r) if (rows[r][tcol] <= T + 1e-9) expectRow = r;
  if (at.row !== expectRow) fail(`frame shows CSV row ${at.row}, the last row at or before ${T} s is ${expectRow}`);
  if (Math.abs(rows[at.row][tcol] - at.frameTime) > 1e-6) fail(`frame time ${at.frameTime} vs row time ${rows[at.row][tcol]}`);
  const names = await page.evaluate(() => strideViewer.bodyNames);
  const fk = JSON.parse(execFileSync(join(build, 'bin', 'stride-model'),
    ['eval', JSON.stringify({ q: qOfRow(at.row), frames: names })]));
  let worstP = 0, worstR = 0;
  for (const name of names) {
    const drawn = await page.evaluate((n) => strideViewer.drawnPose(n), name);
    const want = fk.frames[name];
    for (let i = 0; i < 3; ++i) {
      worstP = Math.max(worstP, Math.abs(drawn.position[i] - want.position[i]));
      for (let j = 0; j < 3; ++j) worstR = Math.max(worstR, Math.abs(drawn.rotation[i][j] - want.rotation[i][j]));
    }
  }
  console.log(`drawn pose vs stride-model FK at t = ${at.frameTime} s (row ${at.row}), ${names.length} bodies: ` +
              `worst position error ${worstP.toExponential(2)} m, rotation ${worstR.toExponential(2)}`);
  // the file rounds to 1e-6; three.js keeps 32-bit floats in its matrices (~1e-7 relative)
  if (!(worstP < 1e-6)) fail(`drawn position differs from FK by ${worstP} m (bound 1e-6: 2x the measured 4.8e-7)`);
  if (!(worstR < 2.5e-6)) fail(`drawn rotation differs from FK by ${worstR} (bound 2.5e-6: 2x the measured 1.25e-6)`);
  if (!at.arrows.push) fail('the push arrow is not drawn during the push');
  if (!at.arrows.right || !at.arrows.left) fail(`ground reaction arrows not drawn while standing: ${JSON.stringify(at.arrows)}`);
  // the robot is in view
  const base = fk.frames[names[0]].position;
  const px = await page.evaluate((p) => strideViewer.project(p), base);
  const box = await page.$eval('#scene', (el) => ({ w: el.clientWidth, h: el.clientHeight }));
  if (!(px.inFront && px.x > 0 && px.x < box.w && px.y > 0 && px.y < box.h)) fail(`torso off screen: ${JSON.stringify(px)}`);
  await page.screenshot({ path: join(outDir, 'viewer_push_y.png') });

  // outside the pushes: no push arrow
  const calm = await scrub(2.0);
  if (calm.arrows.push) fail('a push arrow is drawn at 2.0 s, between the pushes');
  await scrub(1.1);
  await page.screenshot({ path: join(outDir, 'viewer_push_x.png') });

  // play advances time; pause stops it
  await scrub(0.0);
  await page.screenshot({ path: join(outDir, 'viewer_start.png') });
  await page.click('#play');
  await page.waitForTimeout(600);
  const playing = await page.evaluate(() => ({ t: strideViewer.time, on: strideViewer.playing }));
  await page.click('#play');
  if (!playing.on || !(playing.t > 0.05)) fail(`play did not advance time: ${JSON.stringify(playing)}`);
  const paused = await page.evaluate(() => strideViewer.time);
  await page.waitForTimeout(200);
  if ((await page.evaluate(() => strideViewer.time)) !== paused) fail('time moves while paused');

  // a click on a plot seeks there
  const plot = page.locator('.plot .u-over').first();
  const pb = await plot.boundingBox();
  await plot.click({ position: { x: pb.width * 0.5, y: pb.height * 0.5 } });
  const seeked = await page.evaluate(() => strideViewer.time);
  if (!(seeked > 1.5 && seeked < 4.5)) fail(`a click mid-plot seeks to ${seeked} s`);

  // the same run with what a walking stack adds (planned footholds, solver times, miss events) on
  // the wave field's heightfield (its ridges start at x = 0.6 m, ahead of the standing robot)
  const full = join(outDir, 'full_run');
  mkdirSync(full, { recursive: true });
  for (const f of ['push_xy.csv', 'push_xy_summary.json']) copyFileSync(join(runDir, f), join(full, f));
  copyFileSync(join(source, 'deploy', 'scenarios', 'wave_field.yaml'), join(full, 'wave_field.yaml'));
  writeFileSync(join(full, 'footsteps_planned.csv'),
                'time,foot,x,y,touchdown_time\n0.5,0,0.25,-0.09,0.9\n0.5,1,0.5,0.09,1.3\n2.0,0,0.3,-0.1,2.4\n');
  let solver = 'time,service,solve_us,deadline_us\n';
  for (let k = 0; k < 150; ++k) solver += `${(k * 0.04).toFixed(2)},mpc,${800 + 200 * Math.sin(k)},20000\n`;
  writeFileSync(join(full, 'solver_times.csv'), solver);
  writeFileSync(join(full, 'deadline_misses.csv'), 'time,source\n2.5,stride/joint_command\n');
  execFileSync(join(build, 'bin', 'stride-view'), [full, '--out', join(outDir, 'page_full')], { stdio: 'inherit' });
  await page.goto(pathToFileURL(join(outDir, 'page_full', 'index.html')).href);
  await page.waitForFunction(() => window.strideViewer && window.strideViewer.ready, null, { timeout: 20000 });
  const info = await page.evaluate(() => ({ terrain: strideViewer.terrain, plots: strideViewer.plotCount }));
  if (info.terrain !== 'wave_field') fail(`terrain drawn: ${info.terrain}`);
  if (info.plots !== 4) fail(`${info.plots} plots drawn with solver times, expected 4`);
  await scrub(1.0);
  const marks = await page.evaluate(() => strideViewer.footholds());
  if (marks.planned !== 2) fail(`at 1.0 s the plan of 0.5 s shows ${marks.planned} planned footholds, expected 2`);
  if (marks.actual !== 2) fail(`at 1.0 s ${marks.actual} actual footholds shown, expected 2 (both feet stand)`);
  await scrub(2.2);
  if ((await page.evaluate(() => strideViewer.footholds())).planned !== 1) fail('at 2.2 s the plan of 2.0 s (one foothold) is not the one shown');
  await page.screenshot({ path: join(outDir, 'viewer_optional.png') });
} finally {
  await browser.close();
}
for (const e of errors) fail(e);
console.log(`screenshots: ${['viewer_start', 'viewer_push_x', 'viewer_push_y', 'viewer_optional'].map((n) => join(outDir, n + '.png')).join(', ')}`);
console.log(process.exitCode ? 'browser test: FAILED' : 'browser test: passed');
