// Small helpers the browser tests share: polling until a condition holds, reading data-testid
// elements, moving a range input, clicking a world point on a top-view canvas, and recording every
// value some elements showed (to see steps arrive even when they come fast).
import { setTimeout as sleep } from 'node:timers/promises';

export const tid = (page, id) => page.getByTestId(id, { exact: true });

// Calls fn until it returns something other than undefined/null/false; that value. On timeout the
// error names what was awaited and the last value or error fn gave.
export async function poll(what, fn, { timeoutMs = 30000, intervalMs = 100 } = {}) {
  const deadline = Date.now() + timeoutMs;
  let last;
  for (;;) {
    try {
      const value = await fn();
      if (value !== undefined && value !== null && value !== false) return value;
      last = value;
    } catch (err) {
      last = `error: ${err.message.split('\n')[0]}`;
    }
    if (Date.now() > deadline) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what} (last: ${JSON.stringify(last)})`);
    await sleep(intervalMs);
  }
}

export async function text(page, id) {
  return ((await tid(page, id).first().textContent({ timeout: 5000 })) ?? '').trim();
}

export async function attr(page, id, name) {
  return tid(page, id).first().getAttribute(name, { timeout: 5000 });
}

// Waits until the element's text satisfies predicate; that text. On timeout the error says the
// last text shown.
export async function waitText(page, id, predicate, options = {}) {
  let shown = null;
  try {
    return await poll(`${id} text to satisfy ${predicate}`, async () => {
      shown = await text(page, id);
      return predicate(shown) ? shown : undefined;
    }, options);
  } catch (err) {
    err.message += `; ${id} shows ${JSON.stringify(shown)}`;
    throw err;
  }
}

// Opens the page at a route (e.g. '#/run') and waits for the shell.
export async function openRoute(page, server, hash) {
  await page.goto(new URL(hash, server.url).toString());
  await tid(page, 'stop-all').waitFor();
}

export async function waitConnection(page, state, options = {}) {
  return poll(`connection data-state=${state}`, async () =>
    (await attr(page, 'connection', 'data-state')) === state, options);
}

// Sets an <input type=range> the way a drag does: value, then input and change events.
export async function setRange(page, id, value) {
  await tid(page, id).first().evaluate((input, v) => {
    input.value = String(v);
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, value);
}

// The canvas pixel of a world point from its data-viewport {cx_m, cy_m, px_per_m} and its
// width/height attributes, scaled to the size the canvas is shown at; clicks there.
export async function clickWorld(page, id, x_m, y_m) {
  const canvas = tid(page, id).first();
  const { viewport, w, h } = await canvas.evaluate((c) => ({
    viewport: JSON.parse(c.dataset.viewport ?? 'null'), w: c.width, h: c.height,
  }));
  if (!viewport) throw new Error(`${id} has no data-viewport`);
  const box = await canvas.boundingBox();
  if (!box) throw new Error(`${id} is not visible`);
  const u = w / 2 + (x_m - viewport.cx_m) * viewport.px_per_m;
  const v = h / 2 - (y_m - viewport.cy_m) * viewport.px_per_m;
  if (u < 0 || u > w || v < 0 || v > h) throw new Error(`(${x_m}, ${y_m}) m is outside ${id} (pixel ${u}, ${v} of ${w}x${h})`);
  await page.mouse.click(box.x + (u * box.width) / w, box.y + (v * box.height) / h);
  return { u, v };
}

// Area-weighted centre of a polygon [[x, y], ...] (the vertex mean when it has no area).
export function polygonCentre(points) {
  let area = 0;
  let cx = 0;
  let cy = 0;
  for (let i = 0, j = points.length - 1; i < points.length; j = i++) {
    const [xi, yi] = points[i];
    const [xj, yj] = points[j];
    const cross = xj * yi - xi * yj;
    area += cross;
    cx += (xj + xi) * cross;
    cy += (yj + yi) * cross;
  }
  if (Math.abs(area) < 1e-12) {
    const n = points.length;
    return [points.reduce((s, p) => s + p[0], 0) / n, points.reduce((s, p) => s + p[1], 0) / n];
  }
  return [cx / (3 * area), cy / (3 * area)];
}

export function insidePolygon([x, y], polygon) {
  let inside = false;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [xi, yi] = polygon[i];
    const [xj, yj] = polygon[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

// Before the page loads: records what the given data-testid elements show each time the DOM
// changes and any of it differs from the last record (window.__e2eRecord, rows of {key: value}):
// texts by id (key = id), attributes as [id, name] (key = "id@name"); null while absent.
export async function recordDom(page, { texts = [], attributes = [] }) {
  await page.addInitScript(({ textIds, attributePairs }) => {
    const record = [];
    window.__e2eRecord = record;
    const find = (id) => document.querySelector(`[data-testid="${id}"]`);
    const snapshot = () => {
      const row = {};
      for (const id of textIds) row[id] = find(id) ? (find(id).textContent ?? '').trim() : null;
      for (const [id, name] of attributePairs) row[`${id}@${name}`] = find(id)?.getAttribute(name) ?? null;
      const last = record[record.length - 1];
      if (!last || Object.keys(row).some((k) => last[k] !== row[k])) record.push(row);
    };
    new MutationObserver(snapshot).observe(document, { subtree: true, childList: true, characterData: true, attributes: true });
  }, { textIds: texts, attributePairs: attributes });
}

export const readRecord = (page) => page.evaluate(() => window.__e2eRecord ?? []);
