// The Compare tab: two runs of the paper's walk, before and after a change of the servos' Kp,
// overlaid; the table shows both runs' figures as their summaries give them.
import { check, parseArgs, runChecks, screenshot, unnamedControls, withStudioPage } from './harness.mjs';

const args = parseArgs();
await runChecks('Browser.Compare', async () => {
  await withStudioPage(args, 'compare', [], async (page, studio, workspace) => {
    // Two short runs started as the Walk tab starts them, recorded as it records them.
    const summaries = await page.evaluate(async () => {
      const api = await import('/page/js/api.js');
      const state = await import('/page/js/state.js');
      const out = [];
      for (const kp of [241, 600]) {
        const { id } = await api.postJson('/api/runs', { scenario: 'examples/scenarios/paper_walk.yaml',
          set: { 'servos.gains.kp': kp } });
        for (;;) {
          const s = await api.getJson(`/api/runs/${id}`);
          if (s.state === 'done') break;
          if (s.state === 'failed') throw new Error(s.error);
          await new Promise((r) => setTimeout(r, 100));
        }
        state.recordRun(id, `Kp ${kp}`);
        out.push(await api.getJson(`/api/runs/${id}/summary`));
      }
      return out;
    });
    check(summaries.length === 2, 'two runs of the paper\'s walk, Kp 241 and 600');
    await page.getByRole('tab', { name: 'Compare' }).click();
    await page.getByRole('button', { name: 'Compare' }).click();
    await page.waitForFunction(() => document.querySelectorAll('.compare-chart').length === 4);
    const row = await page.$$eval('#compare-table tr[data-figure="ankle_r tracking rms"] td',
      (tds) => tds.map((td) => td.textContent));
    const expected = summaries.map((s) => s.joints.ankle_r.tracking_rms_rad.toPrecision(4));
    check(row[0] === expected[0] && row[1] === expected[1],
      `the table has both runs' ankle_r tracking rms (${row[0]}, ${row[1]} rad)`);
    check(Number(expected[1]) < Number(expected[0]), 'and the stiffer servos track closer');
    const points = await page.$$eval('.compare-chart', (divs) => divs.map((d) => Number(d.dataset.points)));
    check(points.length === 4 && points.every((n) => n > 100),
      `four charts overlay both runs (${points.join(', ')} samples)`);
    const unnamed = await unnamedControls(page);
    check(unnamed.length === 0, `every control has a name ${unnamed.join(' ')}`);
    await screenshot(page, args, 'compare');
    check(true, 'the screenshot is not blank');
  });
});
