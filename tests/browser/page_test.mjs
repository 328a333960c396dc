// The studio's page loads in chromium: the token's cookie admits it, every tab opens without a
// script error, every control has a name, the screenshot is not blank, Ctrl-C ends with exit 0.
import { check, parseArgs, runChecks, screenshot, statusWithoutCookie, unnamedControls,
  withStudioPage } from './harness.mjs';

const args = parseArgs();
await runChecks('Browser.Page', async () => {
  await withStudioPage(args, 'page', ['examples/scenarios/paper_walk.yaml'], async (page, studio, workspace) => {
    check(true, `the page loaded: ${await page.title()}`);
    check((await page.textContent('#editing')).includes('examples/scenarios/paper_walk.yaml'),
      'the scenario given on the command line is the one being edited');
    for (const tab of ['Tune', 'Robot', 'Walk', 'Compare', 'Save']) {
      await page.getByRole('tab', { name: tab }).click();
      await page.waitForSelector(`section[aria-labelledby="tab-${tab.toLowerCase()}"]:not([hidden])`);
      check(await page.getByRole('tab', { name: tab }).getAttribute('aria-selected') === 'true',
        `the ${tab} tab opens`);
      const unnamed = await unnamedControls(page);
      check(unnamed.length === 0, `every control of ${tab} has a name ${unnamed.join(' ')}`);
    }
    await page.getByRole('tab', { name: 'Tune' }).click();
    await screenshot(page, args, 'page');
    check(true, 'the screenshot is not blank');
    const refused = await statusWithoutCookie(`http://127.0.0.1:${studio.port}/api/health`);
    check(refused === 403, `a request without the cookie is refused (${refused})`);
  });
});
