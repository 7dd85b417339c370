// The browser UI's benchmark (prints figures, asserts nothing about time):
//  (a) snapshot-to-drawn latency: episodes run (complex scene, seed 7, actpermoma) with their
//      episode page open from before their first step; window.__apm.drawLatenciesMs holds, per live
//      step, the time from the server's sent_unix_ms to the page's next animation frame after
//      drawing it. Target p99 < 100 ms. Also printed: the same steps' arrival at a worker's socket.
//  (b) the 3D view's frame rate while it replays a finished episode (play, else the slider moved
//      every 250 ms): window.__apm.frameTimesMs over a window of seconds. Target >= 30 fps.
// Usage: node tests/bench/bench_ui.mjs [--episodes N] [--replay-s S] [--width W --height H]
import { setTimeout as sleep } from 'node:timers/promises';
import { LONG_EPISODE_PARAMS, Server } from '../support/server.mjs';
import { launchBrowser, saveScreenshot } from '../support/browser.mjs';
import { openRoute, poll, setRange, text, tid, waitText } from '../support/page.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? Number(args[i + 1]) : fallback;
};
const EPISODES = option('episodes', 4);
const REPLAY_S = option('replay-s', 10);
const VIEWPORT = { width: option('width', 1400), height: option('height', 900) };
const SLIDER_PERIOD_MS = 250;

function percentile(sorted, p) {
  if (sorted.length === 0) return NaN;
  const rank = Math.min(sorted.length - 1, Math.max(0, Math.ceil((p / 100) * sorted.length) - 1));
  return sorted[rank];
}

const f1 = (x) => (Number.isFinite(x) ? x.toFixed(1) : 'n/a');

// The page must be live before the episode's first step (a step sent before the page subscribed
// reaches it as backlog, not live): both workers are kept busy so the measured episode waits
// queued while its page opens and subscribes, then they are stopped and it runs.
async function runWhileWatched(page, server, sceneId, seed) {
  const blockers = [];
  for (let i = 0; i < 2; i++)
    blockers.push(await server.post('api/episodes', { scene: { kind: 'simple', seed: 100 + i }, policy: 'actpermoma', params: LONG_EPISODE_PARAMS }));
  const episode = await server.post('api/episodes', { scene_id: sceneId, policy: 'actpermoma', seed });
  const queued = episode.status === 'queued';
  await page.evaluate((id) => { location.hash = `#/episode/${id}`; }, episode.id);
  await waitText(page, 'episode-status', (t) => ['queued', 'running', 'finished'].includes(t), { timeoutMs: 30000 });
  await tid(page, 'step-slider').waitFor({ timeout: 30000 });
  await sleep(500);  // the page's own subscription (sent when it mounted) is through
  await startWireWatch(page, episode.id);
  for (const b of blockers) await server.call('POST', `api/episodes/${b.id}/stop`);  // 409 once ended
  await waitText(page, 'episode-status', (t) => ['finished', 'stopped', 'error'].includes(t), { timeoutMs: 120000 });
  await sleep(300);  // the last step's frame
  return { episode, queued, wire: await collectWireWatch(page) };
}

// A dedicated worker in the page with its own WebSocket on the episode's topic: its event loop is
// not the page's, so when a step reached it tells the server's and the wire's part of the latency
// from the page's own. The samples stay in the worker until collected.
const WORKER_SOURCE = `
  let socket = null; const samples = []; let ready = false;
  onmessage = (e) => {
    if (e.data.op === 'watch') {
      socket = new WebSocket(e.data.url);
      socket.onopen = () => socket.send(JSON.stringify({ op: 'subscribe', topic: e.data.topic }));
      socket.onmessage = (m) => {
        if (typeof m.data !== 'string') return;
        const msg = JSON.parse(m.data);
        if (msg.type === 'subscribed') ready = true;
        if (msg.type === 'step') samples.push(Date.now() - msg.sent_unix_ms);
      };
    } else if (e.data.op === 'ready') postMessage(ready);
    else if (e.data.op === 'collect') { socket?.close(); postMessage(samples); }
  };`;

async function startWireWatch(page, episodeId) {
  await page.evaluate(({ source, topic }) => {
    const worker = new Worker(URL.createObjectURL(new Blob([source], { type: 'text/javascript' })));
    const ask = (op) => new Promise((resolve) => {
      worker.onmessage = (e) => resolve(e.data);
      worker.postMessage({ op });
    });
    window.__benchWire = { ask, worker };
    const url = new URL('ws', location.href);
    url.protocol = 'ws:';
    worker.postMessage({ op: 'watch', url: url.toString(), topic });
  }, { source: WORKER_SOURCE, topic: `episode:${episodeId}` });
  await poll('the worker to subscribe', () => page.evaluate(() => window.__benchWire.ask('ready')), { timeoutMs: 30000 });
}

const collectWireWatch = (page) => page.evaluate(async () => {
  const samples = await window.__benchWire.ask('collect');
  window.__benchWire.worker.terminate();
  return samples;
});

function summary(samples) {
  const sorted = [...samples].sort((a, b) => a - b);
  return `n ${sorted.length}  p50 ${f1(percentile(sorted, 50))} ms  p99 ${f1(percentile(sorted, 99))} ms  max ${f1(sorted[sorted.length - 1])} ms`;
}

async function measureLatency(page, server) {
  const scene = await server.post('api/scenes', { kind: 'complex', seed: 7 });
  const wire = [];
  await openRoute(page, server, '#/episodes');
  const perEpisode = [];
  for (let i = 0; i < EPISODES; i++) {
    const before = await page.evaluate(() => window.__apm.drawLatenciesMs.length);
    const { episode, queued, wire: arrived } = await runWhileWatched(page, server, scene.id, 7 + i);
    wire.push(...arrived);
    const view = await server.get(`api/episodes/${episode.id}`);
    const drawn = (await page.evaluate(() => window.__apm.drawLatenciesMs.length)) - before;
    perEpisode.push(`${episode.id}: ${view.steps} steps, ${drawn} drawn live${queued ? '' : ' (was not queued: early steps missed)'}, ` +
      `${view.status} ${view.result.outcome}, wall ${f1(view.result.wall_s)} s`);
  }
  const samples = await page.evaluate(() => window.__apm.drawLatenciesMs.slice());
  console.log('== (a) snapshot-to-drawn latency (complex seed 7, actpermoma, episode page open before the first step)');
  for (const line of perEpisode) console.log(`   ${line}`);
  console.log(`   drawn (sent_unix_ms to the frame after drawing): ${summary(samples)}  (target p99 < 100 ms)`);
  console.log(`   server + wire alone (sent_unix_ms to a worker's own socket in the page): ${summary(wire)}`);
  await saveScreenshot(page, 'bench-latency');
  return scene;
}

async function measureReplay(page, server, scene) {
  const episode = await server.post('api/episodes', { scene_id: scene.id, policy: 'actpermoma', seed: 7 });
  const view = await server.waitEpisode(episode.id, ['finished'], 120000);
  await openRoute(page, server, `#/episode/${episode.id}`);
  await tid(page, 'view3d').waitFor({ timeout: 30000 });
  await waitText(page, 'episode-status', (t) => t === 'finished');
  const canvas = await poll('a canvas in view3d', () => tid(page, 'view3d').locator('canvas').first().evaluate(
    (c) => ({ width: c.width, height: c.height, cssWidth: c.clientWidth, cssHeight: c.clientHeight })), { timeoutMs: 30000 });
  await setRange(page, 'step-slider', 0);
  await sleep(500);

  const start = await page.evaluate(() => ({ n: window.__apm.frameTimesMs.length, t: performance.now() }));
  const play = tid(page, 'play');
  const usePlay = (await play.count()) > 0;
  let mode;
  if (usePlay) {
    mode = 'play button';
    await play.first().click();
    await sleep(REPLAY_S * 1000);
  } else {
    mode = `slider moved every ${SLIDER_PERIOD_MS} ms`;
    for (let t = 0, i = 0; t < REPLAY_S * 1000; t += SLIDER_PERIOD_MS, i++) {
      await setRange(page, 'step-slider', i % view.steps);
      await sleep(SLIDER_PERIOD_MS);
    }
  }
  const frames = await page.evaluate(({ n, t }) =>
    window.__apm.frameTimesMs.slice(n).filter((x) => x >= t), start);
  const label = await text(page, 'step-label');
  await saveScreenshot(page, 'bench-replay');

  const intervals = frames.slice(1).map((t, i) => t - frames[i]).sort((a, b) => a - b);
  const spanMs = frames.length > 1 ? frames[frames.length - 1] - frames[0] : NaN;
  const fpsMean = frames.length > 1 ? ((frames.length - 1) * 1000) / spanMs : NaN;
  const p95Interval = percentile(intervals, 95);
  console.log(`== (b) 3D view frame rate while replaying ${episode.id} (${view.steps} steps; ${mode}; ${REPLAY_S} s; at ${label})`);
  console.log(`   viewport ${VIEWPORT.width}x${VIEWPORT.height} CSS px, 3D canvas ${canvas.width}x${canvas.height} px ` +
    `(shown ${canvas.cssWidth}x${canvas.cssHeight})`);
  console.log(`   frames ${frames.length} over ${f1(spanMs / 1000)} s: mean ${f1(fpsMean)} fps; frame interval p50 ` +
    `${f1(percentile(intervals, 50))} ms, p95 ${f1(p95Interval)} ms (5th-percentile frame rate ${f1(1000 / p95Interval)} fps), ` +
    `max ${f1(intervals[intervals.length - 1])} ms  (target >= 30 fps)`);
}

const server = await Server.start();
const browser = await launchBrowser();
try {
  const context = await browser.newContext({ viewport: VIEWPORT });
  const page = await context.newPage();
  page.setDefaultTimeout(30000);
  page.on('pageerror', (err) => console.log(`page error: ${err.message}`));
  const scene = await measureLatency(page, server);
  await measureReplay(page, server, scene);
  await context.close();
} catch (err) {
  console.error(`bench_ui failed: ${err.stack}\nserver stderr (tail): ${server.log()}`);
  process.exitCode = 1;
} finally {
  await browser.close();
  await server.stop();
}
