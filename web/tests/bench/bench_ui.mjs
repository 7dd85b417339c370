// The browser UI's benchmark (prints figures, asserts nothing about time):
//  (a) snapshot-to-drawn latency: episodes run (complex scene, seed 7, actpermoma) with their
//      episode page open from before their first step; window.__apm.drawLatenciesMs holds, per live
//      step drawn, the time from the server's sent_unix_ms to the page's next animation frame after
//      drawing it. Target p99 < 100 ms. The page draws at most once per frame, the newest step:
//      steps that came between two frames are received (counted from the page's WebSocket) but
//      not drawn, so they have no latency sample. The sample covers the 2D panels (top view,
//      slider, decision, timing bar, head); the 3D view follows a frame later, at most 5 new
//      steps per second (fewer when its software-drawn frames hold the page up). Also printed:
//      the same steps' arrival at a worker's socket (the server's and the wire's part).
//  (b) the page while the 3D view replays a finished episode (play, else the slider moved every
//      250 ms), as the page runs it (the 3D view draws on demand) and, for comparison, with the 3D
//      view drawing every frame (?view3d=continuous): the page's frame rate (requestAnimationFrame
//      callbacks per second: what a person sees as smoothness; target >= 30 fps), the 3D frames
//      drawn and their main-thread cost (window.__apm.view3dRenderMs: setStep + render), and the
//      CPU the browser's GPU process (software WebGL draws there) and renderer used meanwhile.
// Usage: node tests/bench/bench_ui.mjs [--episodes N] [--replay-s S] [--width W --height H]
//        [--no-continuous] (skip the continuous-mode comparison) [--latency-only | --replay-only]
import { loadavg } from 'node:os';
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
const WITH_CONTINUOUS = !args.includes('--no-continuous');
const WITH_LATENCY = !args.includes('--replay-only');
const WITH_REPLAY = !args.includes('--latency-only');
// --view3d-off: the live latency with the 3D view hidden (the 2D panels alone).
const LIVE_QUERY = args.includes('--view3d-off') ? '?view3d=off' : '';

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
  await page.evaluate(([id, query]) => { location.hash = `#/episode/${id}${query}`; }, [episode.id, LIVE_QUERY]);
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
    const url = new URL('ws?bench-watch', location.href);  // marked: the page's own count skips it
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

// Live step messages the page's own WebSocket received, per episode (the server's text starts
// {"type":"step","episode":"<id>",...}).
function countReceivedSteps(page) {
  const received = new Map();
  page.on('websocket', (ws) => !ws.url().includes('bench-watch') && ws.on('framereceived', ({ payload }) => {
    if (typeof payload !== 'string' || !payload.startsWith('{"type":"step","episode":"')) return;
    const id = payload.slice(26, payload.indexOf('"', 26));
    received.set(id, (received.get(id) ?? 0) + 1);
  }));
  return received;
}

async function measureLatency(page, server) {
  const received = countReceivedSteps(page);
  const scene = await server.post('api/scenes', { kind: 'complex', seed: 7 });
  const wire = [];
  await openRoute(page, server, '#/episodes');
  const perEpisode = [];
  const totals = { received: 0, drawn: 0 };
  for (let i = 0; i < EPISODES; i++) {
    const before = await page.evaluate(() => window.__apm.drawLatenciesMs.length);
    const { episode, queued, wire: arrived } = await runWhileWatched(page, server, scene.id, 7 + i);
    wire.push(...arrived);
    const view = await server.get(`api/episodes/${episode.id}`);
    const drawn = (await page.evaluate(() => window.__apm.drawLatenciesMs.length)) - before;
    const got = received.get(episode.id) ?? 0;
    totals.received += got;
    totals.drawn += drawn;
    perEpisode.push(`${episode.id}: ${view.steps} steps, ${got} received live, ${drawn} drawn live` +
      `${queued ? '' : ' (was not queued: early steps missed)'}, ${view.status} ${view.result.outcome}, wall ${f1(view.result.wall_s)} s`);
  }
  const samples = await page.evaluate(() => window.__apm.drawLatenciesMs.slice());
  console.log(`== (a) snapshot-to-drawn latency (complex seed 7, actpermoma, episode page open before the first step${LIVE_QUERY ? ', 3D view off' : ''})`);
  for (const line of perEpisode) console.log(`   ${line}`);
  console.log(`   live steps received ${totals.received}, drawn ${totals.drawn} (the others came between two frames: kept, not drawn)`);
  console.log(`   drawn (sent_unix_ms to the frame after drawing the 2D panels; the 3D view follows): ${summary(samples)}  (target p99 < 100 ms)`);
  console.log(`   server + wire alone (sent_unix_ms to a worker's own socket in the page): ${summary(wire)}`);
  await saveScreenshot(page, 'bench-latency');
  return scene;
}

// CPU seconds per process type (browser, renderer, gpu, ...) from the browser's own accounting.
async function cpuByType(browserCdp) {
  const { processInfo } = await browserCdp.send('SystemInfo.getProcessInfo');
  const byType = {};
  for (const p of processInfo) byType[p.type] = (byType[p.type] ?? 0) + p.cpuTime;
  return byType;
}

// Counts the page's animation frames from now on (its own requestAnimationFrame loop).
const startFrameCounter = (page) => page.evaluate(() => {
  const times = [];
  window.__benchFrames = times;
  const tick = (t) => { times.push(t); if (window.__benchFrames === times) requestAnimationFrame(tick); };
  requestAnimationFrame(tick);
});

async function finishedEpisode(server, scene) {
  const episode = await server.post('api/episodes', { scene_id: scene.id, policy: 'actpermoma', seed: 7 });
  return server.waitEpisode(episode.id, ['finished'], 120000);
}

function frameFigures(frames) {
  const intervals = frames.slice(1).map((t, i) => t - frames[i]).sort((a, b) => a - b);
  const spanMs = frames.length > 1 ? frames[frames.length - 1] - frames[0] : NaN;
  return {
    n: frames.length, spanMs, fps: frames.length > 1 ? ((frames.length - 1) * 1000) / spanMs : NaN,
    p50: percentile(intervals, 50), p95: percentile(intervals, 95), max: intervals[intervals.length - 1],
  };
}

async function measureReplay(page, server, browserCdp, view, mode3d) {
  const query = mode3d === 'continuous' ? '?view3d=continuous' : '';
  await openRoute(page, server, `#/episode/${view.id}${query}`);
  await tid(page, 'view3d').waitFor({ timeout: 30000 });
  await waitText(page, 'episode-status', (t) => t === 'finished');
  const canvas = await poll('a canvas in view3d', () => tid(page, 'view3d').locator('canvas').first().evaluate(
    (c) => ({ width: c.width, height: c.height, cssWidth: c.clientWidth, cssHeight: c.clientHeight })), { timeoutMs: 30000 });
  await setRange(page, 'step-slider', 0);
  await sleep(1000);  // the first surfaces and renders are in

  // The replay lasts steps / 4 s (the player's pace); the window ends with it or after REPLAY_S.
  const windowS = Math.min(REPLAY_S, (view.steps - 1) / 4);
  const play = tid(page, 'play');
  const usePlay = (await play.count()) > 0;
  await startFrameCounter(page);
  const start = await page.evaluate(() => ({ n: window.__apm.view3dRenderMs?.length ?? 0, t: performance.now() }));
  const cpu0 = await cpuByType(browserCdp);
  const wall0 = Date.now();
  let how;
  if (usePlay) {
    how = 'play button';
    await play.first().click();
    await sleep(windowS * 1000);
  } else {
    how = `slider moved every ${SLIDER_PERIOD_MS} ms`;
    for (let t = 0, i = 0; t < windowS * 1000; t += SLIDER_PERIOD_MS, i++) {
      await setRange(page, 'step-slider', i % view.steps);
      await sleep(SLIDER_PERIOD_MS);
    }
  }
  const cpu1 = await cpuByType(browserCdp);
  const wallS = (Date.now() - wall0) / 1000;
  const { frames, render } = await page.evaluate(({ n }) => {
    const out = { frames: window.__benchFrames.slice(), render: window.__apm.view3dRenderMs?.slice(n) ?? null };
    window.__benchFrames = null;
    return out;
  }, start);
  const label = await text(page, 'step-label');
  await saveScreenshot(page, `bench-replay-${mode3d}`);

  const f = frameFigures(frames);
  const r = [...(render ?? [])].sort((a, b) => a - b);
  const meanRender = r.reduce((a, b) => a + b, 0) / Math.max(1, r.length);
  const share = (type) => `${f1((100 * ((cpu1[type] ?? 0) - (cpu0[type] ?? 0))) / wallS)} %`;
  console.log(`== (b) replay of ${view.id} (${view.steps} steps; ${how}; ${f1(windowS)} s; 3D view ${mode3d}; ended at ${label})`);
  console.log(`   viewport ${VIEWPORT.width}x${VIEWPORT.height} CSS px, 3D canvas ${canvas.width}x${canvas.height} px ` +
    `(shown ${canvas.cssWidth}x${canvas.cssHeight})`);
  console.log(`   page frames (rAF) ${f.n} over ${f1(f.spanMs / 1000)} s: mean ${f1(f.fps)} fps; interval p50 ${f1(f.p50)} ms, ` +
    `p95 ${f1(f.p95)} ms (5th-percentile rate ${f1(1000 / f.p95)} fps), max ${f1(f.max)} ms  (target >= 30 fps)`);
  if (!render) console.log('   3D frames drawn: n/a (this build has no view3dRenderMs probe)');
  else console.log(`   3D frames drawn ${r.length} (${f1(r.length / windowS)} per s); main-thread ms per frame (setStep + render): ` +
    `mean ${f1(meanRender)}, p50 ${f1(percentile(r, 50))}, p95 ${f1(percentile(r, 95))}, max ${f1(r[r.length - 1])}`);
  console.log(`   CPU over the window (100 % = one core): gpu process ${share('GPU')}, renderer ${share('renderer')}, browser ${share('browser')}`);
}

const server = await Server.start();
const browser = await launchBrowser();
console.log(`bench_ui: viewport ${VIEWPORT.width}x${VIEWPORT.height}, load average at start ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
try {
  const context = await browser.newContext({ viewport: VIEWPORT });
  const page = await context.newPage();
  page.setDefaultTimeout(30000);
  page.on('pageerror', (err) => console.log(`page error: ${err.message}`));
  const scene = WITH_LATENCY ? await measureLatency(page, server) : await server.post('api/scenes', { kind: 'complex', seed: 7 });
  if (WITH_REPLAY) {
    const browserCdp = await browser.newBrowserCDPSession();
    const view = await finishedEpisode(server, scene);
    await measureReplay(page, server, browserCdp, view, 'on-demand');
    if (WITH_CONTINUOUS) await measureReplay(page, server, browserCdp, view, 'continuous');
  }
  await context.close();
} catch (err) {
  console.error(`bench_ui failed: ${err.stack}\nserver stderr (tail): ${server.log()}`);
  process.exitCode = 1;
} finally {
  await browser.close();
  await server.stop();
}
