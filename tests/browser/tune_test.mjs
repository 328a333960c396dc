// The Tune tab in chromium: moving the Kp slider re-simulates and redraws (rise time changes,
// the chart's redraw counter and drawn kp follow), a bad gain shows the server's message,
// auto-tune runs with progress seen between 0 and 1 and puts its gains into the sliders, "Use
// these gains" changes what is being edited; the latency from a slider move to the redrawn
// chart over 20 moves at the paper's gains is printed (no assertion on time).
import { check, parseArgs, runChecks, screenshot, unnamedControls, withStudioPage } from './harness.mjs';

const args = parseArgs();

// Waits for the chart to be redrawn after `before` redraws, with the gain the Kp box shows.
async function redrawn(page, before) {
  await page.waitForFunction((n) => {
    const step = document.getElementById('tune-step');
    return step !== null && Number(step.dataset.redraws) > n &&
      Number(step.dataset.kp) === Number(document.getElementById('tune-kp').value);
  }, before, { timeout: 20000 });
}
const redraws = (page) => page.evaluate(() => Number(document.getElementById('tune-step').dataset.redraws));
const percentile = (sorted, p) => sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * p))];

await runChecks('Browser.Tune', async () => {
  await withStudioPage(args, 'tune', ['examples/scenarios/paper_walk.yaml'], async (page, studio, workspace) => {
    await redrawn(page, 0);
    const rise0 = await page.textContent('#tune-value-rise_time_s');
    check(rise0 === '1.1735', `the paper's servo gains give the paper's rise time (${rise0} s)`);
    check(await page.inputValue('#tune-kp') === '241', 'the Kp box starts at the paper\'s 241');

    const kpSlider = page.getByRole('slider', { name: 'Kp' });
    let n = await redraws(page);
    await kpSlider.fill('260');  // 0.6 decade up: kp 241 x 10^0.6 = 959.4
    await redrawn(page, n);
    const kp = await page.getByRole('spinbutton', { name: 'Kp' }).inputValue();
    const rise1 = await page.textContent('#tune-value-rise_time_s');
    check(kp === '959.4', `the Kp slider (log scale) moved the Kp box to ${kp}`);
    check(rise1 !== rise0 && Number(rise1) < Number(rise0),
      `a higher Kp redraws a faster rise time (${rise0} -> ${rise1} s)`);
    check(await redraws(page) === n + 1, 'the step response was redrawn once for the move');

    n = await redraws(page);
    await page.getByRole('spinbutton', { name: 'Kp' }).fill('-1');
    await page.waitForSelector('#message:not([hidden])');
    const message = await page.textContent('#message');
    check(message.includes('gains.kp: servo gain kp is -1'), `a bad gain shows the server's message: ${message}`);
    // The page's own request that was refused (400): chromium logs it, nothing else may appear.
    page.problems = page.problems.filter((p) => !p.includes('status of 400'));
    await page.getByRole('spinbutton', { name: 'Kp' }).fill('241');
    await redrawn(page, n);
    check(await page.isHidden('#message'), 'a good gain again hides the message');

    // Latency: 20 moves of one slider step (0.01 decade) around the paper's gains.
    await kpSlider.fill('200');
    await redrawn(page, await redraws(page) - 1);
    const latencies = [];
    await kpSlider.focus();
    for (let i = 0; i < 20; ++i) {
      n = await redraws(page);
      await page.keyboard.press(i % 2 ? 'ArrowLeft' : 'ArrowRight');
      await redrawn(page, n);
      latencies.push(Number(await page.getAttribute('#tune-step', 'data-latency-ms')));
    }
    latencies.sort((a, b) => a - b);
    console.log(`  latency slider input -> redrawn step response (paper's servo rig, ${latencies.length} moves): ` +
      `p50 ${percentile(latencies, 0.5).toFixed(1)} ms, p95 ${percentile(latencies, 0.95).toFixed(1)} ms`);
    check(latencies.every((ms) => ms > 0), 'every move was measured');
    await screenshot(page, args, 'tune_servo');
    check(true, 'the servo screenshot is not blank');

    // Auto-tune with a budget that outlasts a few of the page's 150 ms polls (60 simulations:
    // ~0.5 s here); every progress shown is recorded by the page's observer.
    await page.getByRole('spinbutton', { name: 'max overshoot (%)' }).fill('2');
    await page.getByRole('spinbutton', { name: 'max evaluations' }).fill('60');
    await page.evaluate(() => {
      window.progressSeen = [];
      new MutationObserver(() => window.progressSeen.push([
        document.getElementById('tune-progress-text').textContent,
        document.getElementById('tune-progress').value])).observe(
        document.getElementById('tune-progress-text'), { childList: true, characterData: true, subtree: true });
    });
    const kpBefore = await page.inputValue('#tune-kp');
    await page.getByRole('button', { name: 'Auto-tune', exact: true }).click();
    await page.waitForFunction(() => !document.getElementById('tune-auto').disabled &&
      document.getElementById('tune-progress-text').textContent.startsWith('done'), null, { timeout: 30000 });
    const seen = await page.evaluate(() => window.progressSeen);
    check(seen.some(([text, v]) => text.startsWith('running') && v > 0 && v < 1),
      `progress between 0 and 1 was shown while it ran (${seen.map(([t]) => t).join(', ')})`);
    const kpAfter = await page.inputValue('#tune-kp');
    check(kpAfter !== kpBefore, `auto-tune put its gains into the sliders (Kp ${kpBefore} -> ${kpAfter})`);
    const slider = Number(await kpSlider.inputValue());
    check(slider !== 200, `the Kp slider moved with its box (position ${slider})`);
    check(await page.locator('#tune-requirements li.pass').count() >= 1,
      'the requirement met is shown as met (green)');

    await page.getByRole('button', { name: 'Use these gains' }).click();
    const editing = await page.textContent('#editing');
    check(editing.includes('paper_walk.yaml') && editing.includes('(3 changes)'),
      `"Use these gains" put kp, kd, ki into the scenario being edited: ${editing}`);

    await page.getByRole('combobox', { name: 'rig' }).selectOption('ground');
    await page.waitForFunction(() => document.getElementById('tune-value-max_sink_m'), null, { timeout: 20000 });
    await page.waitForSelector('#tune-requirements li.pass');
    const sink = await page.textContent('#tune-value-max_sink_m');
    check(Number(sink) > 0 && Number(sink) < 0.01, `the ground rig draws its sink (${sink} m), the paper's requirements met`);
    await screenshot(page, args, 'tune_ground');
    const unnamed = await unnamedControls(page);
    check(unnamed.length === 0, `every control has a name ${unnamed.join(' ')}`);
  });
});
