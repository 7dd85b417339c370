// Server errors show as messages naming what was wrong, and the page keeps working (no uncaught
// page error: withPage fails on one).
import test from 'node:test';
import assert from 'node:assert/strict';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { openRoute, poll, tid } from '../support/page.mjs';


const env = serverAndBrowser();

// Waits for an error-message whose text satisfies predicate; that text.
async function waitError(page, what, predicate) {
  let seen = [];
  try {
    return await poll(`an error-message ${what}`, async () => {
      seen = await tid(page, 'error-message').allTextContents();
      return seen.find(predicate);
    }, { timeoutMs: 15000 });
  } catch (err) {
    err.message += `; error messages shown: ${JSON.stringify(seen)}`;
    throw err;
  }
}

// The page still answers: the episodes list renders its total.
async function assertPageWorks(page) {
  await tid(page, 'nav-episodes').click();
  await page.waitForURL((url) => url.hash === '#/episodes');
  await tid(page, 'episodes-total').waitFor({ timeout: 15000 });
}

test('a bad scene seed shows a message naming the seed, the server\'s error too', { timeout: 60000 }, async () => {
  await withPage(env.browser, env.server, 'errors-scene-seed', async (page) => {
    await openRoute(page, env.server, '#/run');
    // -1: the page may refuse it itself or pass the server's 422 on; either way the seed is named.
    await tid(page, 'scene-seed').fill('-1');
    await tid(page, 'scene-load').click();
    await waitError(page, 'about the seed -1', (t) => /seed/.test(t));

    // 2^53: a whole number the page sends and the server refuses (out of its range).
    const responsePromise = page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/scenes');
    await tid(page, 'scene-seed').fill('9007199254740992');
    await tid(page, 'scene-load').click();
    const response = await responsePromise;
    assert.equal(response.status(), 422, `POST /api/scenes with seed 2^53 answered ${response.status()}`);
    const expected = (await response.json()).error;
    assert.equal(expected.field, 'seed');
    const message = await waitError(page, 'with the server\'s message', (t) => t.includes(expected.message));
    assert.match(message, /422/);
    await assertPageWorks(page);
  });
});

test('an unknown episode shows a 404 message', { timeout: 60000 }, async () => {
  await withPage(env.browser, env.server, 'errors-unknown-episode', async (page) => {
    await openRoute(page, env.server, '#/episode/episode-999999');
    const message = await waitError(page, 'about episode-999999', (t) => t.includes('episode-999999'));
    assert.match(message, /404|not.found/i);
    await assertPageWorks(page);
  });
});

test('a bad sweep override shows the 422 naming its field', { timeout: 60000 }, async () => {
  await withPage(env.browser, env.server, 'errors-sweep-override', async (page) => {
    await openRoute(page, env.server, '#/sweeps');
    await tid(page, 'sweep-episodes').fill('1');
    await tid(page, 'sweep-overrides').fill('[{"quality_threshold": 7}]');
    const responsePromise = page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/sweeps');
    await tid(page, 'sweep-start').click();
    const response = await responsePromise;
    assert.equal(response.status(), 422, `the bad override answered ${response.status()}: ${await response.text()}`);
    const message = await waitError(page, 'about quality_threshold', (t) => t.includes('quality_threshold'));
    assert.match(message, /422/);
    assert.equal(new URL(page.url()).hash, '#/sweeps', 'the page left the form after a refused sweep');
    const sweeps = await env.server.get('api/sweeps');
    assert.equal(sweeps.sweeps.length, 0, 'a refused sweep was queued');
    await assertPageWorks(page);
  });
});

test('malformed override JSON shows a message, not a crash', { timeout: 60000 }, async () => {
  await withPage(env.browser, env.server, 'errors-sweep-json', async (page) => {
    await openRoute(page, env.server, '#/sweeps');
    await tid(page, 'sweep-overrides').fill('[{"quality_threshold": ');
    await tid(page, 'sweep-start').click();
    // Either way is a clear message: a shell error box, or the form's note beside the field.
    await poll('a message about the malformed overrides', async () => {
      const boxes = await tid(page, 'error-message').allTextContents();
      const field = tid(page, 'sweep-error-overrides');
      const note = (await field.count()) > 0 && (await field.isVisible()) ? await field.textContent() : '';
      return [...boxes, note].some((t) => /overrides|JSON/i.test(t ?? ''));
    }, { timeoutMs: 15000 });
    assert.equal((await env.server.get('api/sweeps')).sweeps.length, 0, 'a sweep was queued from malformed overrides');
    await assertPageWorks(page);
  });
});
