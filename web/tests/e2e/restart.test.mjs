// The page survives a server restart (same port, same database): the connection light goes closed
// and open again, the episodes list gets new episodes live over the re-opened WebSocket, and an
// episode page shows what the restarted server says about its episode.
import test from 'node:test';
import assert from 'node:assert/strict';
import { LONG_EPISODE_PARAMS } from '../support/server.mjs';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, poll, readRecord, recordDom, tid, waitConnection, waitText } from '../support/page.mjs';

const STATE = 'connection@data-state';


const env = serverAndBrowser();

// Restarts the server and waits for the page's light to go closed, then open again.
async function restartAndReconnect(page) {
  const recordedBefore = (await readRecord(page)).length;
  await env.server.restart();
  await poll('the connection to close and open again', async () => {
    const states = (await readRecord(page)).slice(recordedBefore).map((r) => r[STATE]);
    const closedAt = states.indexOf('closed');
    return closedAt >= 0 && states.indexOf('open', closedAt) > closedAt;
  }, { timeoutMs: 30000, intervalMs: 100 });
  await waitConnection(page, 'open');
}

const rowIds = (page) => tid(page, 'episode-row').evaluateAll((rows) => rows.map((r) => r.dataset.id));

test('the episodes list reconnects and shows an episode created after the restart live', { timeout: 90000 }, async () => {
  const first = await env.server.post('api/episodes', { scene: { kind: 'simple', seed: 0 }, policy: 'naive' });
  await env.server.waitEpisode(first.id, ['finished']);
  await withPage(env.browser, env.server, 'restart-episodes', async (page) => {
    await recordDom(page, { attributes: [['connection', 'data-state']] });
    await openRoute(page, env.server, '#/episodes');
    await waitConnection(page, 'open', { timeoutMs: 15000 });
    await poll(`row ${first.id}`, async () => (await rowIds(page)).includes(first.id), { timeoutMs: 15000 });

    await restartAndReconnect(page);
    const second = await env.server.post('api/episodes', { scene: { kind: 'simple', seed: 1 }, policy: 'naive' });
    assert.notEqual(second.id, first.id);
    await poll(`row ${second.id} to appear without a reload`, async () => (await rowIds(page)).includes(second.id), { timeoutMs: 20000 });
    const ids = await rowIds(page);
    assert.ok(ids.includes(first.id), `the stored episode ${first.id} is gone from the list: ${ids}`);
    await env.server.waitEpisode(second.id, ['finished']);
    const total = (await env.server.get('api/episodes')).total;
    await waitText(page, 'episodes-total', (t) => new RegExp(`\\b${total}\\b`).test(t), { timeoutMs: 15000 });
  });
});

test('an episode page shows the restarted server\'s status of its episode', { timeout: 90000 }, async () => {
  const running = await env.server.post('api/episodes', { scene: { kind: 'simple', seed: 2 }, policy: 'actpermoma', params: LONG_EPISODE_PARAMS });
  await withPage(env.browser, env.server, 'restart-episode', async (page) => {
    await recordDom(page, { attributes: [['connection', 'data-state']] });
    await openRoute(page, env.server, `#/episode/${running.id}`);
    await waitConnection(page, 'open', { timeoutMs: 15000 });
    await waitText(page, 'episode-status', (t) => t === 'running', { timeoutMs: 20000 });

    await restartAndReconnect(page);
    const afterRestart = await env.server.get(`api/episodes/${running.id}`);
    assert.notEqual(afterRestart.status, 'running', 'the episode still runs after the restart');
    await waitText(page, 'episode-status', (t) => t === afterRestart.status, { timeoutMs: 15000 });
    await waitText(page, 'episode-steps', (t) => Number(t) === afterRestart.steps, { timeoutMs: 15000 });
  });
});
