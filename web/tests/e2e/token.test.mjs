// With a token on the server, the page asks for it once (a dialog on the first 401), keeps it for
// the tab, sends it on every REST call and the WebSocket, and asks again when it was refused.
import test from 'node:test';
import assert from 'node:assert/strict';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, poll, tid, waitConnection } from '../support/page.mjs';

const TOKEN = 'e2e-s3cret';
const env = serverAndBrowser({ token: TOKEN });

test('the page asks for the token once, and everything works with it', { timeout: 90000 }, async () => {
  const episode = await env.server.post('api/episodes', { scene: { kind: 'simple', seed: 0 }, policy: 'naive' });
  await env.server.waitEpisode(episode.id, ['finished']);
  await withPage(env.browser, env.server, 'token-asked-once', async (page) => {
    const unauthorised = [];
    page.on('response', (r) => {
      if (r.status() === 401) unauthorised.push(new URL(r.url()).pathname);
    });
    await openRoute(page, env.server, '#/episodes');
    const dialog = tid(page, 'token-dialog');
    await dialog.waitFor({ timeout: 15000 });

    // A wrong one: refused, and asked for again.
    await tid(page, 'token-input').fill('wrong');
    await tid(page, 'token-submit').click();
    await tid(page, 'error-message').first().waitFor({ timeout: 15000 });
    await tid(page, 'nav-run').click();
    await dialog.waitFor({ timeout: 15000 });
    assert.match(await dialog.textContent(), /refused/);

    await tid(page, 'token-input').fill(TOKEN);
    await tid(page, 'token-submit').click();
    await tid(page, 'nav-episodes').click();
    await poll(`row ${episode.id}`, async () =>
      (await tid(page, 'episode-row').evaluateAll((rows) => rows.map((r) => r.dataset.id))).includes(episode.id),
    { timeoutMs: 15000 });
    await waitConnection(page, 'open', { timeoutMs: 15000 });  // the WebSocket carries it too
    assert.equal(await page.evaluate(() => sessionStorage.getItem('apm-token')), TOKEN);

    // Kept for the tab: a reload asks nothing.
    const before = unauthorised.length;
    await page.reload();
    await tid(page, 'episodes-total').waitFor({ timeout: 15000 });
    await waitConnection(page, 'open', { timeoutMs: 15000 });
    assert.equal(await dialog.count(), 0, 'the dialog came back after a reload');
    assert.deepEqual(unauthorised.slice(before), [], 'requests were refused after the token was given');
  });
});

test('without the token the API refuses, the UI\'s files and health do not', { timeout: 30000 }, async () => {
  const base = env.server.url;
  assert.equal((await fetch(new URL('api/episodes', base))).status, 401);
  assert.equal((await fetch(new URL('api/health', base))).status, 200);
  assert.equal((await fetch(new URL('index.html', base))).status, 200);
  assert.equal((await fetch(new URL(`api/episodes?access_token=${TOKEN}`, base))).status, 200);
});
