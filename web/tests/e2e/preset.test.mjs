// The preset an episode runs with: the run page offers the presets of /api/defaults with the
// server's default (robot) chosen, sends preset only when another is chosen (and grasp_rule only
// when one is chosen over the preset's), and the episode page and the episodes list show the
// preset as a badge beside the policy; the sweeps page runs one cell per preset.
import test from 'node:test';
import assert from 'node:assert/strict';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import { attr, openRoute, poll, tid, waitText } from '../support/page.mjs';

const ENDED = ['finished', 'stopped', 'error'];
const env = serverAndBrowser();

const optionValues = (page, id) => tid(page, id).locator('option').evaluateAll((o) => o.map((x) => x.value));

// Starts a naive episode on simple scene 2 from the run page with the preset and grasp rule
// selects at the given values (null: untouched); the request sent and the episode's id.
async function startWith(page, { preset = null, graspRule = null } = {}) {
  await openRoute(page, env.server, '#/run');
  await tid(page, 'scene-kind').selectOption('simple');
  await tid(page, 'scene-seed').fill('2');
  await tid(page, 'policy').selectOption('naive');
  if (preset) await tid(page, 'preset').selectOption(preset);
  if (graspRule) await tid(page, 'grasp-rule').selectOption(graspRule);
  const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/episodes');
  await tid(page, 'start-episode').click();
  const request = await requestPromise;
  const created = await (await request.response()).json();
  assert.ok(created.id, `no episode was created: ${JSON.stringify(created)}`);
  await page.waitForURL((url) => url.hash === `#/episode/${created.id}`, { timeout: 15000 });
  return { sent: request.postDataJSON(), id: created.id };
}

async function waitBadge(page, preset) {
  await waitText(page, 'episode-preset', (t) => t === preset, { timeoutMs: 15000 });
  assert.equal(await attr(page, 'episode-preset', 'data-preset'), preset);
}

test('the run page offers the presets, robot by default, and the episode shows its preset', { timeout: 180000 }, async () => {
  await withPage(env.browser, env.server, 'preset-run', async (page) => {
    await openRoute(page, env.server, '#/run');
    await tid(page, 'preset').waitFor();
    assert.deepEqual(await optionValues(page, 'preset'), ['robot', 'reference'], 'the presets are /api/defaults\', the default first');
    assert.equal(await tid(page, 'preset').inputValue(), 'robot');
    assert.deepEqual(await optionValues(page, 'grasp-rule'), ['', 'any', 'side_only', 'actpermoma_side_only']);
    assert.equal(await tid(page, 'grasp-rule').inputValue(), '', 'the preset\'s rule is not the default');

    const reference = await startWith(page, { preset: 'reference' });
    assert.equal(reference.sent.preset, 'reference', `preset was not sent: ${JSON.stringify(reference.sent)}`);
    assert.equal(reference.sent.grasp_rule, undefined, 'the preset\'s rule was sent as an override');
    await waitBadge(page, 'reference');
    await waitText(page, 'episode-status', (t) => ENDED.includes(t), { timeoutMs: 90000 });
    const view = await env.server.get(`api/episodes/${reference.id}`);
    assert.equal(view.result.spec.preset, 'reference');
    assert.equal(JSON.parse(view.result.config_json).setup.baseline_arms, 'reference');

    const robot = await startWith(page, { graspRule: 'side_only' });
    assert.equal(robot.sent.preset, undefined, `the default preset was sent: ${JSON.stringify(robot.sent)}`);
    assert.equal(robot.sent.grasp_rule, 'side_only');
    await waitBadge(page, 'robot');
    await waitText(page, 'episode-status', (t) => ENDED.includes(t), { timeoutMs: 90000 });
    const robotView = await env.server.get(`api/episodes/${robot.id}`);
    assert.equal(robotView.result.spec.preset, 'robot');
    assert.equal(robotView.result.spec.overrides.grasp_rule, 'side_only');

    await openRoute(page, env.server, '#/episodes');
    const badgeOf = async (id) => {
      const badge = page.locator(`tr[data-id="${id}"] [data-testid="episode-preset"]`);
      return (await badge.count()) === 1 ? (await badge.textContent()).trim() : null;
    };
    await poll('the list\'s preset badges', async () =>
      (await badgeOf(reference.id)) === 'reference' && (await badgeOf(robot.id)) === 'robot', { timeoutMs: 15000 });
  });
});

test('a sweep launched with both presets runs one cell per preset', { timeout: 180000 }, async () => {
  await withPage(env.browser, env.server, 'preset-sweep', async (page) => {
    await openRoute(page, env.server, '#/sweeps');
    await tid(page, 'sweep-start').waitFor();
    for (const box of await page.locator('[data-testid^="sweep-policy-"]').all())
      await box.setChecked((await box.getAttribute('data-testid')) === 'sweep-policy-naive');
    for (const box of await page.locator('[data-testid^="sweep-kind-"]').all())
      await box.setChecked((await box.getAttribute('data-testid')) === 'sweep-kind-simple');
    assert.equal(await tid(page, 'sweep-preset-reference').isChecked(), true, 'the sweeps\' default preset is not checked');
    assert.equal(await tid(page, 'sweep-preset-robot').isChecked(), false);
    await tid(page, 'sweep-episodes').fill('1');
    await waitText(page, 'sweep-planned', (t) => t === 'plans 1 episodes', { timeoutMs: 5000 });
    await tid(page, 'sweep-preset-robot').setChecked(true);
    await waitText(page, 'sweep-planned', (t) => t === 'plans 2 episodes', { timeoutMs: 5000 });
    const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/sweeps');
    await tid(page, 'sweep-start').click();
    const request = await requestPromise;
    assert.deepEqual(request.postDataJSON().presets, ['reference', 'robot']);
    const sweepId = (await (await request.response()).json()).id;
    await page.waitForURL((url) => url.hash === `#/sweep/${sweepId}`, { timeout: 15000 });
    await waitText(page, 'sweep-status', (t) => t === 'finished', { timeoutMs: 120000 });
    const rows = tid(page, 'sweep-table-row');
    await poll('2 sweep-table rows', async () => (await rows.count()) === 2, { timeoutMs: 15000 });
    const cells = await rows.evaluateAll((list) => list.map((r) => r.cells[0]?.textContent.trim()));
    assert.deepEqual([...cells].sort(), ['naive', 'naive robot'], `table rows: ${JSON.stringify(cells)}`);
  });
});
