// Measurements the page keeps for the benchmark and the tests (window.__apm): how long a step's
// snapshot took from leaving the server to being drawn, and the 3D view's frame times.
export interface Probes {
  drawLatenciesMs: number[];  // per drawn live step: drawn time - the server's sent_unix_ms
  frameTimesMs: number[];     // the 3D view's timestamps of the frames it drew
  view3dRenderMs: number[];   // per frame the 3D view drew: main-thread ms of its setStep(s) + render
  stepsDrawn: number;
}

const MAX_SAMPLES = 10000;
const probes: Probes = { drawLatenciesMs: [], frameTimesMs: [], view3dRenderMs: [], stepsDrawn: 0 };
(window as unknown as { __apm: Probes }).__apm = probes;

// Call once the step is on screen: the next frame is when the browser paints it.
export function recordStepDrawn(sentUnixMs: number | undefined): void {
  probes.stepsDrawn++;
  if (sentUnixMs === undefined) return;
  requestAnimationFrame(() => {
    if (probes.drawLatenciesMs.length < MAX_SAMPLES)
      probes.drawLatenciesMs.push(performance.timeOrigin + performance.now() - sentUnixMs);
  });
}

export function recordFrame(timestampMs: number): void {
  if (probes.frameTimesMs.length >= MAX_SAMPLES) probes.frameTimesMs.shift();
  probes.frameTimesMs.push(timestampMs);
}

export function recordView3dRender(ms: number): void {
  if (probes.view3dRenderMs.length >= MAX_SAMPLES) probes.view3dRenderMs.shift();
  probes.view3dRenderMs.push(ms);
}
