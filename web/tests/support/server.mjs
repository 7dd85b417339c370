// The real actpermoma-server from the build tree as a child process for the browser tests: its own
// temp folder and database, a small reachability map (built once and cached), the URL read from
// the line it prints, restart on the same port and database, and its stderr for failure messages.
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, renameSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { setTimeout as sleep } from 'node:timers/promises';

export const buildDir = process.env.APM_BUILD_DIR ?? '/work/main/build';
const serverBinary = join(buildDir, 'apps', 'actpermoma-server');
const mapBuilder = join(buildDir, 'apps', 'apm_reachability_build');

const START_TIMEOUT_MS = 30000;
const STOP_TIMEOUT_MS = 10000;
const STDERR_KEEP_CHARS = 20000;

// 20,000 samples per arm (about 2 s, the flags the C++ server tests use): the tests need a map to
// run episodes, not a good one. Cached in the build tree (whoever builds owns it: a folder under
// /tmp may belong to another user), keyed by the builder's mtime so a rebuilt builder makes a new
// map; written to a temp name and renamed so a half-written file is never read.
export function smallMapPath() {
  const stamp = Math.round(statSync(mapBuilder).mtimeMs);
  const dir = join(buildDir, 'web-test-cache');
  const file = join(dir, `reachability_20k_${stamp}.bin`);
  if (existsSync(file)) return file;
  mkdirSync(dir, { recursive: true });
  const partial = `${file}.${process.pid}.partial`;
  try {
    execFileSync(mapBuilder, ['--out', partial, '--samples', '20000', '--ik-fill-s', '0', '--threads', '1'],
      { stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (err) {
    rmSync(partial, { force: true });
    throw new Error(`${mapBuilder} could not build the small reachability map: ${err.stderr?.toString().slice(-2000) ?? err.message}`);
  }
  renameSync(partial, file);
  for (const old of readdirSync(dir))  // maps of older builders
    if (old.startsWith('reachability_20k_') && join(dir, old) !== file && old.endsWith('.bin')) rmSync(join(dir, old), { force: true });
  return file;
}

export class Server {
  // extraArgs: more flags for the server (e.g. ['--token', 'T']); token: sent by call() when set.
  constructor(dir, map, { extraArgs = [], token = null } = {}) {
    this.dir = dir;
    this.map = map;
    this.extraArgs = extraArgs;
    this.token = token;
    this.db = join(dir, 'db.sqlite');
    this.port = 0;
    this.url = '';
    this.child = null;
    this.stderrText = '';
  }

  // A fresh server in a fresh temp folder; with a token it is started with --token.
  static async start({ token = null } = {}) {
    const map = smallMapPath();  // before the temp folder, which a failed build would leave behind
    const extraArgs = token ? ['--token', token] : [];
    const server = new Server(mkdtempSync(join(tmpdir(), 'apm-web-e2e-')), map, { extraArgs, token });
    try {
      await server.launch(0);
    } catch (err) {
      await server.stop();
      throw err;
    }
    return server;
  }

  async launch(port) {
    const args = ['--host', '127.0.0.1', '--port', String(port), '--db', this.db,
      '--web', join(buildDir, 'web'), '--reachability', this.map, ...this.extraArgs];
    const child = spawn(serverBinary, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    this.child = child;
    child.once('exit', (code, signal) => {
      if (this.child === child) this.stderrText += `\n[actpermoma-server exited by itself: code ${code}, signal ${signal}]\n`;
    });
    child.stderr.setEncoding('utf8');
    child.stderr.on('data', (chunk) => {
      this.stderrText = (this.stderrText + chunk).slice(-STDERR_KEEP_CHARS);
    });
    const url = await this.readUrl(child);
    this.url = url;
    this.port = Number(new URL(url).port);
    await this.waitHealthy();
  }

  readUrl(child) {
    return new Promise((resolve, reject) => {
      let out = '';
      const timer = setTimeout(() => fail(`printed no URL within ${START_TIMEOUT_MS} ms`), START_TIMEOUT_MS);
      const fail = (why) => {
        clearTimeout(timer);
        reject(new Error(`actpermoma-server ${why}; stdout: ${out.slice(-2000)}; stderr: ${this.stderrText.slice(-2000)}`));
      };
      child.stdout.setEncoding('utf8');
      let found = false;
      child.stdout.on('data', (chunk) => {
        if (found) return;  // later lines are drained, not kept
        out += chunk;
        const m = out.match(/listening; open (http:\/\/127\.0\.0\.1:\d+)/);
        if (m) {
          found = true;
          clearTimeout(timer);
          resolve(`${m[1]}/`);
        }
      });
      child.once('exit', (code, signal) => fail(`exited (code ${code}, signal ${signal})`));
      child.once('error', (err) => fail(`did not start: ${err.message}`));
    });
  }

  async waitHealthy() {
    const deadline = Date.now() + START_TIMEOUT_MS;
    let last = '';
    while (Date.now() < deadline) {
      try {
        const r = await fetch(new URL('api/health', this.url));
        if (r.ok) return;
        last = `status ${r.status}`;
      } catch (err) {
        last = err.message;
      }
      await sleep(100);
    }
    throw new Error(`GET /api/health never answered 200 (${last}); stderr: ${this.stderrText.slice(-2000)}`);
  }

  // Stops (SIGTERM, SIGKILL when it hangs) and starts again on the same port and database.
  async restart(signal = 'SIGTERM') {
    const port = this.port;
    await this.halt(signal);
    // The port may linger a moment after the old process: retry the bind a few times.
    let lastError = null;
    for (let attempt = 0; attempt < 20; attempt++) {
      try {
        await this.launch(port);
        return;
      } catch (err) {
        lastError = err;
        await this.halt('SIGKILL');
        await sleep(250);
      }
    }
    throw lastError;
  }

  async halt(signal = 'SIGTERM') {
    const child = this.child;
    this.child = null;
    if (!child || child.exitCode !== null || child.signalCode !== null) return;
    const exited = new Promise((resolve) => child.once('exit', resolve));
    child.kill(signal);
    const timer = setTimeout(() => child.kill('SIGKILL'), STOP_TIMEOUT_MS);
    await exited;
    clearTimeout(timer);
  }

  async stop() {
    await this.halt('SIGTERM');
    rmSync(this.dir, { recursive: true, force: true });
  }

  // The last part of what the server wrote to stderr (for failure messages).
  log() {
    return this.stderrText.slice(-4000);
  }

  // A REST call: {status, body} (JSON parsed when the answer is JSON, else the text).
  async call(method, path, body) {
    const init = { method, headers: {} };
    if (this.token) init.headers.Authorization = `Bearer ${this.token}`;
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    const r = await fetch(new URL(path.replace(/^\//, ''), this.url), init);
    const text = await r.text();
    const type = r.headers.get('content-type') ?? '';
    return { status: r.status, body: type.includes('json') && text ? JSON.parse(text) : text };
  }

  // A REST call that must succeed (2xx): its body.
  async api(method, path, body) {
    const { status, body: answer } = await this.call(method, path, body);
    if (status < 200 || status >= 300)
      throw new Error(`${method} ${path} answered ${status}: ${JSON.stringify(answer).slice(0, 500)}`);
    return answer;
  }

  get(path) {
    return this.api('GET', path);
  }

  post(path, body) {
    return this.api('POST', path, body);
  }

  // Polls GET /api/episodes/{id} until its status is one of statuses; the episode view.
  async waitEpisode(id, statuses, timeoutMs = 60000) {
    const deadline = Date.now() + timeoutMs;
    let view = null;
    while (Date.now() < deadline) {
      view = await this.get(`api/episodes/${id}`);
      if (statuses.includes(view.status)) return view;
      await sleep(100);
    }
    throw new Error(`${id} did not reach ${statuses.join('|')} within ${timeoutMs} ms (status ${view?.status})`);
  }
}

// The parameters that keep an episode running for many seconds (1000 views, a grasp quality it
// does not reach), for tests that need one still running when they act.
export const LONG_EPISODE_PARAMS = { max_views: 1000, perception: { stability: { quality_threshold: 0.999 } } };
