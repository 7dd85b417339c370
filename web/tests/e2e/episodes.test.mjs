// The episodes list: episodes of several policies and outcomes (run over REST), the filters narrow
// the rows to what GET /api/episodes answers for the same query, and a row opens its replay.
import test from 'node:test';
import assert from 'node:assert/strict';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, poll, tid, waitText } from '../support/page.mjs';

// Simple scenes: naive aborts and actpermoma succeeds on seed 0 (their sweep cells); the others
// add policies, whatever their outcomes.
const RUNS = [
  { policy: 'naive', seed: 0 }, { policy: 'actpermoma', seed: 0 }, { policy: 'random', seed: 1 },
  { policy: 'breyer', seed: 2 }, { policy: 'naive', seed: 3 },
];

const ids = [];

const env = serverAndBrowser({
  afterStart: async () => {
    for (const { policy, seed } of RUNS)
      ids.push((await env.server.post('api/episodes', { scene: { kind: 'simple', seed }, policy })).id);
    for (const id of ids) await env.server.waitEpisode(id, ['finished', 'error'], 90000);
  },
});

const rowIds = (page) => tid(page, 'episode-row').evaluateAll((rows) => rows.map((r) => r.dataset.id));

async function expectedIds(query) {
  const list = await env.server.get(`api/episodes?${new URLSearchParams({ ...query, limit: '500' })}`);
  return list.episodes.map((e) => e.id).sort();
}

async function assertRowsMatch(page, query) {
  const expected = await expectedIds(query);
  let shown = [];
  try {
    await poll(`rows for ${JSON.stringify(query)}`, async () => {
      shown = (await rowIds(page)).sort();
      return JSON.stringify(shown) === JSON.stringify(expected);
    }, { timeoutMs: 15000 });
  } catch (err) {
    err.message += `; shown ${JSON.stringify(shown)}, GET /api/episodes gives ${JSON.stringify(expected)}`;
    throw err;
  }
  return expected;
}

// Selects the filter's option for value ('' = the option that shows all).
async function setFilter(page, name, value) {
  const select = tid(page, `filter-${name}`);
  if (value !== '') {
    await select.selectOption(value);
    return;
  }
  const values = await select.locator('option').evaluateAll((options) => options.map((o) => o.value));
  assert.ok(values.includes(''), `filter-${name} has no "all" option (value ""): ${values}`);
  await select.selectOption('');
}

test('filters narrow the rows to what the API returns; a row opens the replay', { timeout: 120000 }, async () => {
  const outcomes = new Set();
  for (const id of ids) outcomes.add((await env.server.get(`api/episodes/${id}`)).result.outcome);
  assert.ok(outcomes.size >= 2, `the episodes have one outcome only: ${[...outcomes]}`);

  await withPage(env.browser, env.server, 'episodes', async (page) => {
    await openRoute(page, env.server, '#/episodes');
    await assertRowsMatch(page, {});
    await waitText(page, 'episodes-total', (t) => new RegExp(`\\b${ids.length}\\b`).test(t));

    await setFilter(page, 'policy', 'naive');
    const naive = await assertRowsMatch(page, { policy: 'naive' });
    assert.equal(naive.length, 2);

    await setFilter(page, 'policy', '');
    for (const outcome of outcomes) {
      await setFilter(page, 'outcome', outcome);
      const rows = await assertRowsMatch(page, { outcome });
      assert.ok(rows.length > 0 && rows.length < ids.length, `outcome ${outcome} gives ${rows.length} rows`);
    }

    const [outcome] = outcomes;
    await setFilter(page, 'policy', 'naive');
    await setFilter(page, 'outcome', outcome);
    await assertRowsMatch(page, { policy: 'naive', outcome });

    await setFilter(page, 'policy', '');
    await setFilter(page, 'outcome', '');
    await assertRowsMatch(page, {});
    const target = ids[1];
    await tid(page, 'episode-row').and(page.locator(`[data-id="${target}"]`)).click();
    await page.waitForURL((url) => url.hash === `#/episode/${target}`, { timeout: 15000 });
    const view = await env.server.get(`api/episodes/${target}`);
    await waitText(page, 'episode-status', (t) => t === view.status, { timeoutMs: 15000 });
    await tid(page, 'step-slider').waitFor({ timeout: 15000 });
  });
});
