// The stop buttons: the shell's stop-all halts every running episode (a manual one and one
// running on its own), and an episode page's stop-episode halts that episode only.
import test from 'node:test';
import assert from 'node:assert/strict';
import { LONG_EPISODE_PARAMS } from '../support/server.mjs';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, tid, waitText } from '../support/page.mjs';


const env = serverAndBrowser();

const startLong = (seed) =>
  env.server.post('api/episodes', { scene: { kind: 'simple', seed }, policy: 'actpermoma', params: LONG_EPISODE_PARAMS });

test('stop-all halts a manual and a running episode', { timeout: 90000 }, async () => {
  const manual = await env.server.post('api/episodes', { scene: { kind: 'simple', seed: 3 }, policy: 'actpermoma', manual: true });
  const running = await startLong(4);
  await withPage(env.browser, env.server, 'stop-all', async (page) => {
    await openRoute(page, env.server, `#/episode/${running.id}`);
    await waitText(page, 'episode-status', (t) => t === 'running', { timeoutMs: 20000 });
    await waitText(page, 'episode-steps', (t) => Number(t) > 0, { timeoutMs: 20000 });
    assert.equal((await env.server.get(`api/episodes/${manual.id}`)).status, 'paused', 'the manual episode is not waiting');

    await tid(page, 'stop-all').click();
    for (const id of [manual.id, running.id]) await env.server.waitEpisode(id, ['stopped'], 15000);
    await waitText(page, 'episode-status', (t) => t === 'stopped', { timeoutMs: 15000 });

    await openRoute(page, env.server, `#/episode/${manual.id}`);
    await waitText(page, 'episode-status', (t) => t === 'stopped', { timeoutMs: 15000 });
  });
});

test('stop-episode halts that episode only', { timeout: 90000 }, async () => {
  const target = await startLong(5);
  const other = await startLong(6);
  try {
    await withPage(env.browser, env.server, 'stop-episode', async (page) => {
      await openRoute(page, env.server, `#/episode/${target.id}`);
      await waitText(page, 'episode-status', (t) => t === 'running', { timeoutMs: 20000 });
      await tid(page, 'stop-episode').click();
      const stopped = await env.server.waitEpisode(target.id, ['stopped'], 15000);
      await waitText(page, 'episode-status', (t) => t === 'stopped', { timeoutMs: 15000 });
      await waitText(page, 'episode-steps', (t) => Number(t) === stopped.steps, { timeoutMs: 10000 });
      const otherStatus = (await env.server.get(`api/episodes/${other.id}`)).status;
      assert.ok(['running', 'queued'].includes(otherStatus), `stop-episode left the other episode ${otherStatus}`);
    });
  } finally {
    await env.server.call('POST', `api/episodes/${other.id}/stop`);
  }
});
