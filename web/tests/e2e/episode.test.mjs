// Pick a target object in the run page's top view, start the episode, watch its steps arrive live
// until it finishes, check the metrics shown against GET /api/episodes/{id}; then replay it with
// the step slider and check each panel follows the step's log.
import test from 'node:test';
import assert from 'node:assert/strict';
import { withPage } from '../support/browser.mjs';
import { serverAndBrowser } from '../support/fixture.mjs';
import {
  attr, clickWorld, insidePolygon, openRoute, poll, polygonCentre, readRecord, recordDom, setRange, text,
  tid, waitText,
} from '../support/page.mjs';

const METRIC_KEYS = ['outcome', 'steps', 'views', 'base_distance_m', 'wall_s', 'plan_ms_mean', 'plan_ms_max', 'detail'];
const ENDED = ['finished', 'stopped', 'error'];
const MAX_VIEWS = 90;

let episodeId = null;  // the episode the first test ran, replayed by the second

const env = serverAndBrowser();

// A non-target object whose footprint centre is on it and on no other object (so a click there
// picks it alone), the largest such.
function pickableObject(geometry) {
  const candidates = geometry.objects
    .filter((o) => !o.is_target)
    .map((o) => ({ object: o, centre: polygonCentre(o.footprint_m) }))
    .filter(({ object, centre }) => insidePolygon(centre, object.footprint_m) &&
      geometry.objects.every((other) => other === object || !insidePolygon(centre, other.footprint_m)))
    .map((c) => ({ ...c, area: Math.abs(polygonArea(c.object.footprint_m)) }));
  candidates.sort((a, b) => b.area - a.area);
  assert.ok(candidates.length > 0, `no pickable non-target object among ${geometry.objects.map((o) => o.id)}`);
  return candidates[0];
}

function polygonArea(points) {
  let twice = 0;
  for (let i = 0, j = points.length - 1; i < points.length; j = i++)
    twice += points[j][0] * points[i][1] - points[i][0] * points[j][1];
  return twice / 2;
}

const distanceXy = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);

// The target the page sent must be on the clicked object.
function assertTargetOn(target, object, centre) {
  assert.ok(target, 'POST /api/episodes carried no target');
  if (target.point_m) {
    assert.ok(insidePolygon(target.point_m, object.footprint_m) || distanceXy(target.point_m, centre) < 0.05,
      `target point ${target.point_m} is not on ${object.id} (centre ${centre})`);
  } else {
    const { min_m: lo, max_m: hi } = target;
    assert.ok(lo[0] <= centre[0] && centre[0] <= hi[0] && lo[1] <= centre[1] && centre[1] <= hi[1],
      `target box ${JSON.stringify(target)} does not contain ${object.id}'s centre ${centre}`);
  }
}

// The server planned around the clicked object: the head looks at the rough target's centre,
// which must lie by that object (nearest of all objects' centres).
function assertServerAimedAt(steps, geometry, object, centre) {
  const lookAt = steps[0]?.decision?.look_at_m;
  assert.ok(lookAt, 'the first step has no decision.look_at_m');
  const nearest = geometry.objects
    .map((o) => ({ id: o.id, d: distanceXy(lookAt, polygonCentre(o.footprint_m)) }))
    .sort((a, b) => a.d - b.d)[0];
  assert.equal(nearest.id, object.id, `the head looked at ${lookAt}, nearest to ${nearest.id}, not the clicked ${object.id}`);
  assert.ok(distanceXy(lookAt, centre) < 0.08, `look_at ${lookAt} is ${distanceXy(lookAt, centre)} m from ${object.id}`);
}

test('pick a target in the top view, run the episode live, metrics equal the API', { timeout: 120000 }, async () => {
  await withPage(env.browser, env.server, 'episode-live', async (page) => {
    const responses = [];
    page.on('response', (r) => responses.push(r));
    await recordDom(page, { texts: ['episode-steps', 'episode-status'] });
    await openRoute(page, env.server, '#/run');

    await tid(page, 'scene-kind').selectOption('complex');
    await tid(page, 'scene-seed').fill('7');
    await tid(page, 'scene-load').click();
    const sceneResponse = await poll('POST /api/scenes {complex, 7}', () => responses.find((r) =>
      r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/scenes' &&
      r.request().postDataJSON()?.seed === 7));
    assert.equal(sceneResponse.status(), 201, `POST /api/scenes answered ${sceneResponse.status()}`);
    const scene = await sceneResponse.json();
    assert.equal(scene.kind, 'complex');
    const geometryPath = `/api/scenes/${scene.id}/geometry`;
    await poll(`the page to fetch ${geometryPath}`, () =>
      responses.find((r) => new URL(r.url()).pathname === geometryPath && r.ok()));
    await poll('run-topview data-viewport', () => attr(page, 'run-topview', 'data-viewport'));
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

    const geometry = await env.server.get(geometryPath.slice(1));
    const { object, centre } = pickableObject(geometry);
    await clickWorld(page, 'run-topview', centre[0], centre[1]);
    await waitText(page, 'target-label', (t) => t === object.id, { timeoutMs: 10000 });

    // A larger view budget than the default 30 keeps it running long enough to watch.
    await tid(page, 'param-max_views').fill(String(MAX_VIEWS));
    const requestPromise = page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/api/episodes');
    await tid(page, 'start-episode').click();
    const request = await requestPromise;
    const sent = request.postDataJSON();
    assert.equal(sent.scene_id, scene.id, `the episode was not started on the loaded scene: ${JSON.stringify(sent)}`);
    assert.equal(sent.params?.max_views, MAX_VIEWS, `param-max_views was not sent: ${JSON.stringify(sent.params)}`);
    assertTargetOn(sent.target, object, centre);
    const created = await (await request.response()).json();
    episodeId = created.id;
    await page.waitForURL((url) => url.hash === `#/episode/${episodeId}`, { timeout: 15000 });

    await waitText(page, 'episode-status', (t) => ENDED.includes(t), { timeoutMs: 90000 });
    const view = await env.server.get(`api/episodes/${episodeId}`);
    assert.equal(view.status, 'finished', `the episode ended ${view.status}: ${view.result?.detail}`);
    assert.ok(view.steps <= MAX_VIEWS, `${view.steps} steps, over the view budget ${MAX_VIEWS} sent`);
    assert.equal(await text(page, 'episode-status'), 'finished');
    await waitText(page, 'episode-steps', (t) => Number(t) === view.steps, { timeoutMs: 10000 });

    // Steps arrived while it ran: some record shows steps > 0 with the status still running.
    const record = await readRecord(page);
    const live = record.filter((r) => r['episode-status'] === 'running' && Number(r['episode-steps']) > 0);
    assert.ok(live.length > 0, `no step was shown while the episode ran; seen: ${JSON.stringify(record.slice(0, 40))}`);
    const counts = record.map((r) => Number(r['episode-steps'])).filter((n) => Number.isFinite(n));
    assert.ok(counts.every((n, i) => i === 0 || n >= counts[i - 1]), `episode-steps went back: ${counts}`);

    for (const key of METRIC_KEYS) {
      assert.ok(key in view.result, `GET /api/episodes/${episodeId} result has no ${key}`);
      assert.equal(await attr(page, `metric-${key}`, 'data-value'), String(view.result[key]), `metric-${key}`);
    }
    assert.equal(await text(page, 'episode-outcome'), view.result.outcome);

    const steps = await env.server.get(`api/episodes/${episodeId}/steps`);
    assertServerAimedAt(steps, geometry, object, centre);
  });
});

// The slider's step k of n: "step k / n" with k the index or the index + 1 (either, consistently).
function parseStepLabel(label) {
  const m = label.match(/step\s+(\d+)\s*\/\s*(\d+)/i);
  assert.ok(m, `step-label "${label}" is not "step k / n"`);
  return { k: Number(m[1]), n: Number(m[2]) };
}

async function assertStepShown(page, steps, index, offset) {
  const { k, n } = parseStepLabel(await waitText(page, 'step-label', (t) => {
    const m = t.match(/step\s+(\d+)/i);
    return m && Number(m[1]) - index === offset;
  }, { timeoutMs: 10000 }));
  assert.equal(k, index + offset);
  assert.equal(n, steps.length, `step-label "${k} / ${n}" for an episode of ${steps.length} steps`);
  const decision = steps[index].decision;
  const shown = await waitText(page, 'step-decision', (t) => t.toLowerCase().includes(decision.kind.toLowerCase()), { timeoutMs: 10000 });
  if (decision.abort_reason) assert.ok(shown.includes(decision.abort_reason), `step-decision "${shown}" lacks ${decision.abort_reason}`);
}

test('replay the finished episode with the step slider', { timeout: 90000 }, async () => {
  assert.ok(episodeId, 'the live test did not create an episode');
  await withPage(env.browser, env.server, 'episode-replay', async (page) => {
    await openRoute(page, env.server, `#/episode/${episodeId}`);
    await page.reload();
    await tid(page, 'step-slider').waitFor();
    await waitText(page, 'episode-status', (t) => t === 'finished');
    const steps = await env.server.get(`api/episodes/${episodeId}/steps`);
    assert.ok(steps.length >= 3, `only ${steps.length} steps to replay`);
    const slider = tid(page, 'step-slider');
    assert.equal(Number(await slider.getAttribute('max')), steps.length - 1, 'step-slider max is not the last step index');

    await setRange(page, 'step-slider', 0);
    const first = parseStepLabel(await waitText(page, 'step-label', (t) => /step\s+[01]\s*\//i.test(t), { timeoutMs: 10000 }));
    const offset = first.k;  // 0 or 1: how the label counts
    assert.ok(offset === 0 || offset === 1, `step-label at index 0 says ${first.k}`);
    await assertStepShown(page, steps, 0, offset);

    const last = steps.length - 1;
    await setRange(page, 'step-slider', last);
    assert.equal(await slider.inputValue(), String(last));
    await assertStepShown(page, steps, last, offset);
    const reason = await text(page, 'outcome-reason');
    assert.ok(reason.length > 0, 'outcome-reason is empty for a finished episode');

    const middle = Math.floor(last / 2);
    await setRange(page, 'step-slider', middle);
    await assertStepShown(page, steps, middle, offset);
  });
});
