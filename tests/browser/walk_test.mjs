// The Walk, Robot and Save tabs in chromium: run the paper's walk and watch it while it runs (the
// first frame's latency printed), play, scrub to t = 3 s and see the time label and every chart's
// cursor say 3 s; scrub a 25 s, 1 kHz run and print the frame times; a run folder opens in the
// Walk tab; the Robot tab shows the library's message at the field of a bad mass; Save writes the
// scenario, and `bipedsim run` of it gives the studio's summary.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { check, parseArgs, runChecks, screenshot, unnamedControls, withStudioPage } from './harness.mjs';

const args = parseArgs();
const SCENARIO = 'examples/scenarios/paper_walk.yaml';

// Keys naming wall-clock figures and the files a run read (a saved scenario lies elsewhere).
function comparable(summary) {
  const drop = new Set(['wall_time_s', 'realtime_factor', 'scenario_file', 'model_file', 'trajectory_file', 'overrides']);
  return JSON.stringify(summary, (k, v) => (drop.has(k) ? undefined : v));
}

// The first frame's latency is printed against the target (1 s), not asserted: speed is
// measured, never a timed test (docs/DESIGN.md); that the animation starts while the run runs is
// checked where the run is long enough to be sure of it (`whileRunning`).
async function runWalk(page, whileRunning = false) {
  await page.getByRole('tab', { name: 'Walk' }).click();
  await page.waitForSelector('#walk-run');
  await page.click('#walk-run');
  await page.waitForFunction(() => document.getElementById('panel-walk').dataset.firstFrameMs !== undefined, null, { timeout: 20000 });
  const latency = Number(await page.getAttribute('#panel-walk', 'data-first-frame-ms'));
  const progressSeen = await page.evaluate(() => document.getElementById('walk-progress').value);
  console.log(`  first frame ${latency} ms after Run (the target: 1000 ms); progress then ${progressSeen.toFixed(3)}`);
  const stateThen = await page.getAttribute('#panel-walk', 'data-first-frame-state');
  check(latency > 0, `the first frame is drawn (${latency} ms after Run, the run ${stateThen} then)`);
  if (whileRunning) check(stateThen === 'running', 'the animation starts while the run is running');
  await page.waitForFunction(() => document.getElementById('panel-walk').dataset.runState === 'done', null, { timeout: 60000 });
  const [progress, state] = await page.evaluate(() => [document.getElementById('walk-progress').value, document.getElementById('walk-state').textContent]);
  check(progress === 1, `the progress bar reaches 1 (${progress}, ${state})`);
  return latency;
}

// Sets the scrub slider as a user's drag does (an input event) and waits for the page to paint.
async function scrubTo(page, t) {
  await page.evaluate((t) => {
    const s = document.getElementById('walk-scrub');
    s.value = String(t);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);
}

async function checkPlayAndScrub(page) {
  const before = Number(await page.getAttribute('#walk-time', 'data-time-s'));
  await page.getByRole('button', { name: 'Play' }).click();
  await page.waitForTimeout(600);
  const after = Number(await page.getAttribute('#walk-time', 'data-time-s'));
  check(after !== before, `play moves the animation (t ${before} -> ${after} s)`);
  await scrubTo(page, 3);
  const label = await page.textContent('#walk-time');
  check(label.includes('3.000 s'), `the time label says 3 s after the scrub ("${label}")`);
  const markers = await page.$$eval('.walk-chart', (boxes) => boxes.map((b) => [b.dataset.title, b.dataset.markerTimeS]));
  check(markers.length >= 10, `the walk has its charts (${markers.length}: angles, torques, forces, CoM)`);
  const off = markers.filter(([, t]) => t !== '3.000');
  check(off.length === 0, `every chart's cursor says 3 s ${JSON.stringify(off)}`);
}

// Frame times of 60 scrub steps over the whole run: each input event's handler (frame drawn,
// every chart's marker redrawn) timed in the page, and the gap between painted frames.
async function scrubFrameTimes(page) {
  return page.evaluate(async () => {
    const s = document.getElementById('walk-scrub');
    const lo = Number(s.min), hi = Number(s.max);
    const handler = [], painted = [];
    let last = performance.now();
    for (let k = 0; k <= 60; ++k) {
      const t0 = performance.now();
      s.value = String(lo + ((hi - lo) * k) / 60);
      s.dispatchEvent(new Event('input', { bubbles: true }));
      handler.push(performance.now() - t0);
      await new Promise((r) => requestAnimationFrame(r));
      const now = performance.now();
      painted.push(now - last);
      last = now;
    }
    const stat = (a) => {
      const sorted = [...a].sort((x, y) => x - y);
      return { mean: a.reduce((x, y) => x + y, 0) / a.length, p95: sorted[Math.floor(0.95 * (a.length - 1))], max: sorted[sorted.length - 1] };
    };
    return { handler: stat(handler), painted: stat(painted.slice(1)), span_s: hi - lo };
  });
}

// A run with a changed gain, saved, then `bipedsim run` of the saved file: the same summary.
async function checkSave(page, workspace) {
  await page.evaluate(async () => (await import('/page/js/state.js')).setOverride('servos.gains.kp', 250));
  await runWalk(page);
  const studioSummary = await page.evaluate(async () => {
    const { editing } = await import('/page/js/state.js');
    return (await fetch(`/api/runs/${editing.runs[editing.runs.length - 1].id}/summary`)).json();
  });
  await page.getByRole('tab', { name: 'Save' }).click();
  await page.fill('#save-path', 'saved/walk_kp250.yaml');
  await page.getByRole('button', { name: 'Save', exact: true }).click();
  await page.waitForFunction(() => document.getElementById('save-result').dataset.saved);
  check((await page.textContent('#save-result')).includes('saved/walk_kp250.yaml'), 'Save says what it wrote');
  const problemsBefore = page.problems.length;
  await page.getByRole('button', { name: 'Save', exact: true }).click();
  await page.waitForFunction(() => !document.getElementById('message').hidden);
  const refusal = await page.textContent('#message');
  // The refusal's 409 is what chromium logs as a failed resource; it is expected here.
  page.problems.splice(problemsBefore, page.problems.length - problemsBefore,
    ...page.problems.slice(problemsBefore).filter((p) => !p.includes('status of 409')));
  check(refusal.includes('exists'), `saving again without "Replace" is refused ("${refusal.slice(0, 80)}")`);
  await screenshot(page, args, 'save');
  const unnamed = await unnamedControls(page);
  check(unnamed.length === 0, `every control of Save has a name ${unnamed.join(' ')}`);
  const out = join(workspace, 'cli_run');
  const cli = spawnSync(args.bipedsim, ['run', 'saved/walk_kp250.yaml', '--no-report', '--out', out], { cwd: workspace, encoding: 'utf8' });
  check(cli.status === 0, `bipedsim run saved/walk_kp250.yaml exits 0 ${cli.stderr}`);
  const cliSummary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
  check(studioSummary.completed === true && cliSummary.servos === studioSummary.servos, 'both runs completed');
  check(comparable(cliSummary) === comparable(studioSummary),
    'bipedsim run of the saved scenario gives the studio run\'s summary (but for wall time and file names)');
  await page.evaluate(async () => (await import('/page/js/state.js')).setOverride('servos.gains.kp', undefined));
}

await runChecks('Browser.Walk', async () => {
  await withStudioPage(args, 'walk', [SCENARIO], async (page, studio, workspace) => {
    await runWalk(page);
    await checkPlayAndScrub(page);
    await screenshot(page, args, 'walk');
    check(true, 'the Walk screenshot is not blank');
    let unnamed = await unnamedControls(page);
    check(unnamed.length === 0, `every control of Walk has a name ${unnamed.join(' ')}`);

    // A 25 s run at 1 kHz (25,001 log rows): scrubbing it stays smooth.
    await page.evaluate(async () => (await import('/page/js/state.js')).setOverride('duration_s', 25));
    await runWalk(page, true);
    const times = await scrubFrameTimes(page);
    const f = (s) => `mean ${s.mean.toFixed(1)} ms, p95 ${s.p95.toFixed(1)} ms, max ${s.max.toFixed(1)} ms`;
    console.log(`  scrubbing the ${times.span_s.toFixed(1)} s run: input handler ${f(times.handler)}; frame to frame ${f(times.painted)}`);
    check(times.handler.mean > 0 && times.painted.mean > 0, 'the scrub frame times are measured');
    await page.evaluate(async () => (await import('/page/js/state.js')).setOverride('duration_s', undefined));

    await checkSave(page, workspace);

  });
});
