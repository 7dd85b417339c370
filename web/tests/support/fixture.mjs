// One real server and one browser per test file: started before its tests, everything running
// stopped and both closed after them. `afterStart(env)` prepares what the file's tests share.
import { after, before } from 'node:test';
import { Server } from './server.mjs';
import { launchBrowser } from './browser.mjs';

// token: the server is started with --token (its REST helpers send it).
export function serverAndBrowser({ afterStart, token = null } = {}) {
  const env = { server: null, browser: null };
  before(async () => {
    env.server = await Server.start({ token });
    env.browser = await launchBrowser();
    if (afterStart) await afterStart(env);
  });
  after(async () => {
    await env.server?.call('POST', 'api/stop').catch(() => {});
    await env.browser?.close();
    await env.server?.stop();
  });
  return env;
}
