// Debian's chromium, headless, driven by playwright-core (no browser download): one browser per
// test file, one fresh context and page per test, a screenshot per test whatever the outcome, and
// the page's uncaught errors failing the test.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { buildDir } from './server.mjs';

export const artifactsDir = join(buildDir, 'web-test-artifacts');
export const DEFAULT_VIEWPORT = { width: 1400, height: 900 };
const ACTION_TIMEOUT_MS = 30000;

export function launchBrowser() {
  const runningAsRoot = typeof process.getuid === 'function' && process.getuid() === 0;
  return chromium.launch({
    executablePath: process.env.APM_CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: runningAsRoot ? ['--no-sandbox'] : [],
  });
}

export async function saveScreenshot(page, name) {
  mkdirSync(artifactsDir, { recursive: true });
  const path = join(artifactsDir, `${name.replace(/[^A-Za-z0-9_.-]+/g, '_')}.png`);
  await page.screenshot({ path, fullPage: true, timeout: 10000 });
  return path;
}

// Runs fn(page, probe) on a new page of its own context; probe.pageErrors and probe.consoleErrors
// collect what the page reported. Saves <name>.png (also on failure), then fails on any uncaught
// page error. A failure's message carries the page's console errors and the server's stderr.
export async function withPage(browser, server, name, fn, { viewport = DEFAULT_VIEWPORT } = {}) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  page.setDefaultTimeout(ACTION_TIMEOUT_MS);
  const probe = { pageErrors: [], consoleErrors: [] };
  page.on('pageerror', (err) => probe.pageErrors.push(`${err.message}\n${err.stack ?? ''}`));
  page.on('console', (m) => {
    if (m.type() === 'error') probe.consoleErrors.push(m.text());
  });
  try {
    await fn(page, probe);
  } catch (err) {
    err.message += `\n-- page url: ${page.url()}` +
      `\n-- page errors: ${JSON.stringify(probe.pageErrors)}` +
      `\n-- console errors: ${JSON.stringify(probe.consoleErrors.slice(-10))}` +
      `\n-- server stderr (tail): ${server?.log() ?? ''}`;
    throw err;
  } finally {
    try {
      const path = await saveScreenshot(page, name);
      console.log(`screenshot: ${path}`);
    } catch (err) {
      console.log(`screenshot of ${name} failed: ${err.message}`);
    }
    await context.close();
  }
  if (probe.pageErrors.length > 0)
    throw new Error(`${name}: uncaught page errors:\n${probe.pageErrors.join('\n')}`);
}
