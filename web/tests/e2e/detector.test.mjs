// The run page's grasp detector choice: picking the learnt detector sends params.detector, the
// episode runs with it to its end, and the stored config names the shipped weights by path and
// SHA-256; the default sends no detector and runs the geometric one.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, poll, tid, waitText } from '../support/page.mjs';

const ENDED = ['finished', 'stopped', 'error'];
const env = serverAndBrowser();

// Starts an episode from the run page with the detector select at `detector` (null: untouched);
// the request sent and GET /api/episodes/{id} once it ended.
async function runWith(page, detector) {
  await openRoute(page, env.server, '#/run');
  await tid(page, 'scene-kind').selectOption('simple');
  await tid(page, 'scene-seed').fill('2');
  const options = await tid(page, 'detector').locator('option').evaluateAll((o) => o.map((x) => x.value));
  assert.deepEqual(options, ['geometric', 'vgn'], 'the detector choices are /api/defaults\' detectors');
  if (detector) await tid(page, 'detector').selectOption(detector);
  const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/episodes');
  await tid(page, 'start-episode').click();
  const request = await requestPromise;
  const created = await (await request.response()).json();
  await page.waitForURL((url) => url.hash === `#/episode/${created.id}`, { timeout: 15000 });
  await waitText(page, 'episode-status', (t) => ENDED.includes(t), { timeoutMs: 90000 });
  return { sent: request.postDataJSON(), view: await env.server.get(`api/episodes/${created.id}`) };
}

test('the learnt detector chosen in the run page runs the episode with the shipped weights', { timeout: 180000 }, async () => {
  await withPage(env.browser, env.server, 'detector-vgn', async (page) => {
    const { sent, view } = await runWith(page, 'vgn');
    assert.equal(sent.params?.detector, 'vgn', `params.detector was not sent: ${JSON.stringify(sent)}`);
    assert.equal(view.status, 'finished', `the episode ended ${view.status}: ${view.result?.detail}`);
    assert.equal(view.result.spec.detector, 'vgn');
    const policy = JSON.parse(view.result.config_json).policy;
    assert.equal(policy.detector, 'vgn');
    const weights = policy.vgn_detector.weights;
    assert.match(weights, /models\/vgn\/actpermoma_vgn\.vgnw$/);
    const digest = createHash('sha256').update(readFileSync(weights)).digest('hex');
    assert.equal(policy.vgn_detector.weights_digest, digest);

    const geometric = await runWith(page, null);
    assert.equal(geometric.sent.params?.detector, undefined, 'the default detector was sent');
    assert.equal(JSON.parse(geometric.view.result.config_json).policy.detector, 'geometric');
  });
});

test('a sweep launched with both detectors runs one cell per detector', { timeout: 180000 }, async () => {
  await withPage(env.browser, env.server, 'detector-sweep', async (page) => {
    await openRoute(page, env.server, '#/sweeps');
    await tid(page, 'sweep-start').waitFor();
    for (const box of await page.locator('[data-testid^="sweep-policy-"]').all())
      await box.setChecked((await box.getAttribute('data-testid')) === 'sweep-policy-naive');
    for (const box of await page.locator('[data-testid^="sweep-kind-"]').all())
      await box.setChecked((await box.getAttribute('data-testid')) === 'sweep-kind-simple');
    assert.equal(await tid(page, 'sweep-detector-geometric').isChecked(), true, 'the default detector is not checked');
    assert.equal(await tid(page, 'sweep-detector-vgn').isChecked(), false);
    await tid(page, 'sweep-detector-vgn').setChecked(true);
    await tid(page, 'sweep-episodes').fill('1');
    await waitText(page, 'sweep-planned', (t) => t === 'plans 2 episodes', { timeoutMs: 5000 });
    const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/sweeps');
    await tid(page, 'sweep-start').click();
    const request = await requestPromise;
    assert.deepEqual(request.postDataJSON().detectors, ['geometric', 'vgn']);
    const sweepId = (await (await request.response()).json()).id;
    await page.waitForURL((url) => url.hash === `#/sweep/${sweepId}`, { timeout: 15000 });
    await waitText(page, 'sweep-status', (t) => t === 'finished', { timeoutMs: 120000 });
    const rows = tid(page, 'sweep-table-row');
    await poll('2 sweep-table rows', async () => (await rows.count()) === 2, { timeoutMs: 15000 });
    const cells = await rows.evaluateAll((list) => list.map((r) => r.cells[0]?.textContent.trim()));
    assert.deepEqual([...cells].sort(), ['naive', 'naive vgn'], `table rows: ${JSON.stringify(cells)}`);
  });
});
