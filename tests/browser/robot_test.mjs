// The Robot tab in chromium: the scenario's model drawn standing (the canvas not blank) beside
// its bodies and joints; a torso mass of -1 shows the loader's own message at that cell and in
// the message line; a good mass redraws the total; "Save as" writes the edited model and puts it
// into the scenario being edited (the header counts the model override, and the scenario's model
// then resolves to the saved file).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { check, nonBackgroundShare, parseArgs, runChecks, screenshot, unnamedControls,
  withStudioPage } from './harness.mjs';

const args = parseArgs();
const draws = (page) => page.evaluate(() => Number(document.getElementById('robot-canvas').dataset.draws || 0));
const totalKg = (page) => page.evaluate(() => Number(document.getElementById('robot-total-mass').dataset.kg));

await runChecks('Browser.Robot', async () => {
  await withStudioPage(args, 'robot', ['examples/scenarios/paper_walk.yaml'], async (page, studio, workspace) => {
    await page.getByRole('tab', { name: 'Robot' }).click();
    await page.waitForFunction(() => Number(document.getElementById('robot-canvas')?.dataset.draws) >= 1,
      null, { timeout: 20000 });
    check(await page.inputValue('#robot-path') === 'examples/models/paper_biped.yaml',
      `the scenario's model is opened (${await page.inputValue('#robot-path')})`);
    check(await totalKg(page) === 37, `the paper's biped weighs 37 kg (${await totalKg(page)})`);
    const bodies = await page.locator('#robot-bodies tbody tr').count();
    const joints = await page.locator('#robot-joints tbody tr').count();
    check(bodies === 8 && joints === 8, `the table lists 8 bodies and 8 joints (${bodies}, ${joints})`);
    const canvasShare = nonBackgroundShare(await page.locator('#robot-canvas').screenshot());
    check(canvasShare >= 0.01, `the robot is drawn (${(100 * canvasShare).toFixed(1)} % of the canvas is not background)`);
    await screenshot(page, args, 'robot');

    const mass = page.getByRole('textbox', { name: 'mass of torso (kg)' });
    await mass.fill('-1');
    await page.waitForSelector('#robot-bodies input.field-error');
    const message = await page.textContent('#message');
    const expected = "examples/models/paper_biped.yaml:32:5: body 'torso': mass_kg must be a positive finite number";
    check(message === expected, `the loader's message is shown: ${message}`);
    check(await mass.evaluate((el) => el.classList.contains('field-error') && el.getAttribute('aria-invalid') === 'true'),
      'the torso\'s mass cell is marked');
    const beside = await page.textContent('#robot-body-torso-mass_kg-msg');
    check(beside === expected, `the message stands beside the cell: ${beside}`);
    page.problems = page.problems.filter((p) => !p.includes('status of 400'));  // the refused check
    await screenshot(page, args, 'robot_error');

    const before = await draws(page);
    await mass.fill('12');
    await page.waitForFunction((n) => Number(document.getElementById('robot-canvas').dataset.draws) > n &&
      document.querySelectorAll('#robot-bodies .field-error').length === 0, before, { timeout: 20000 });
    check(await totalKg(page) === 39, `a 12 kg torso makes 39 kg in all (${await totalKg(page)})`);
    check(await page.isHidden('#message'), 'a good mass hides the message');

    await page.getByRole('textbox', { name: 'New model file' }).fill('examples/models/heavy_torso.yaml');
    await page.getByRole('button', { name: 'Save as' }).click();
    await page.waitForFunction(() => document.getElementById('editing').textContent.includes('(1 change)'),
      null, { timeout: 20000 });
    const editing = await page.textContent('#editing');
    check(editing.includes('paper_walk.yaml'), `the header counts the model override: ${editing}`);
    const set = await page.evaluate(async () => (await import('/page/js/state.js')).editing.set);
    check(set.model === '../models/heavy_torso.yaml', `the override names the saved model from the scenario's folder (${set.model})`);
    const saved = readFileSync(join(workspace, 'examples/models/heavy_torso.yaml'), 'utf8');
    check(saved.includes('mass_kg: 12') && saved.includes("# The paper's planar biped"),
      'the saved model is the original with the torso\'s mass changed');
    const resolved = await page.evaluate(async (s) => (await fetch('/api/model/check', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ scenario: 'examples/scenarios/paper_walk.yaml', set: s }),
    }).then((r) => r.json())).path, set);
    check(resolved === 'examples/models/heavy_torso.yaml', `the scenario with the override loads the saved model (${resolved})`);
    check(await page.inputValue('#robot-path') === 'examples/models/heavy_torso.yaml', 'the tab shows the saved model');

    const unnamed = await unnamedControls(page);
    check(unnamed.length === 0, `every control has a name ${unnamed.join(' ')}`);
  });
});
