// A sweep launched from the sweeps page (2 policies x 1 scene kind x 1 episode): its progress
// reaches done == total, the results table has a row per policy, the charts are drawn, and the
// CSV link downloads the results with their header.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { attr, openRoute, poll, tid, waitText } from '../support/page.mjs';

const POLICIES = ['naive', 'actpermoma'];
const KIND = 'simple';


const env = serverAndBrowser();

// Checks exactly the wanted boxes among those whose data-testid starts with prefix.
async function checkOnly(page, prefix, wanted) {
  const boxes = page.locator(`[data-testid^="${prefix}"]`);
  const ids = await boxes.evaluateAll((list) => list.map((e) => e.dataset.testid));
  for (const name of wanted) assert.ok(ids.includes(`${prefix}${name}`), `no ${prefix}${name} among ${ids}`);
  for (const id of ids) await tid(page, id).setChecked(wanted.includes(id.slice(prefix.length)));
}

test('launch a sweep, watch it finish, read its table, charts and CSV', { timeout: 120000 }, async () => {
  await withPage(env.browser, env.server, 'sweep', async (page) => {
    await openRoute(page, env.server, '#/sweeps');
    await tid(page, 'sweep-start').waitFor();
    await checkOnly(page, 'sweep-policy-', POLICIES);
    await checkOnly(page, 'sweep-kind-', [KIND]);
    await tid(page, 'sweep-episodes').fill('1');
    await tid(page, 'sweep-seed').fill('0');

    const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/sweeps');
    await tid(page, 'sweep-start').click();
    const request = await requestPromise;
    const spec = request.postDataJSON();
    assert.deepEqual([...spec.policies].sort(), [...POLICIES].sort(), `policies sent: ${JSON.stringify(spec)}`);
    assert.deepEqual(spec.scene_kinds, [KIND]);
    assert.equal(spec.episodes, 1);
    const response = await request.response();
    assert.equal(response.status(), 201, `POST /api/sweeps answered ${response.status()}: ${await response.text()}`);
    const sweepId = (await response.json()).id;
    await page.waitForURL((url) => url.hash === `#/sweep/${sweepId}`, { timeout: 15000 });

    const total = POLICIES.length;
    await poll('sweep-progress done == total', async () => {
      const done = Number(await attr(page, 'sweep-progress', 'data-done'));
      const shownTotal = Number(await attr(page, 'sweep-progress', 'data-total'));
      return shownTotal === total && done === total;
    }, { timeoutMs: 90000, intervalMs: 200 });
    await waitText(page, 'sweep-status', (t) => t === 'finished', { timeoutMs: 15000 });
    const view = await env.server.get(`api/sweeps/${sweepId}`);
    assert.equal(view.status, 'finished');
    assert.equal(view.progress.done, total);

    const rows = tid(page, 'sweep-table-row');
    await poll(`${total} sweep-table rows`, async () => (await rows.count()) === total, { timeoutMs: 15000 });
    // Each row starts with its cell (the policy, no overrides here).
    const rowCells = await rows.evaluateAll((list) => list.map((r) => r.cells[0]?.textContent.trim()));
    assert.deepEqual([...rowCells].sort(), [...POLICIES].sort(), `the rows' first cells: ${rowCells}`);

    const charts = page.locator('[data-testid^="sweep-chart-"]');
    assert.ok((await charts.count()) > 0, 'no sweep-chart-<metric>');
    const tags = await charts.evaluateAll((list) => list.map((e) => e.tagName.toLowerCase()));
    assert.ok(tags.every((t) => t === 'svg'), `charts are not svg: ${tags}`);
    const drawn = await charts.evaluateAll((list) => list.map((e) => e.querySelectorAll('rect, path, line').length));
    assert.ok(drawn.every((n) => n > 0), `an empty chart: ${drawn}`);

    const expectedCsv = await env.server.get(`api/sweeps/${sweepId}/results?format=csv`);
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), tid(page, 'sweep-csv').click()]);
    const csv = readFileSync(await download.path(), 'utf8');
    const header = csv.split('\n')[0];
    assert.match(header, /^scene_kind,cell,policy,/, `CSV header: ${header}`);
    assert.equal(csv, expectedCsv, 'the downloaded CSV differs from GET .../results?format=csv');
    assert.equal(csv.trim().split('\n').length, 1 + total, `CSV rows: ${csv}`);
  });
});
