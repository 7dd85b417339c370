// The episode's 3D view: the View3D with the TSDF surface of the step shown, fetched per step
// drawn (cached; one request at a time, the newest wanted step next) so the step's paths, views and
// grasps draw at once and the surface follows when it arrives. It draws only frames in which
// something changed. It can be switched off (a software-rendered WebGL frame can hold the page
// for a while); without WebGL it is a note.
import { api } from '../api';
import { el } from '../dom';
import { showError } from '../notify';
import type { SceneGeometry } from '../scene_geometry';
import type { StepSnapshot } from '../api';
import { View3D, type Surface } from './view3d';

const MAX_CACHED_SURFACES = 64;  // a long episode's meshes would otherwise pile up
const MIN_STEP_INTERVAL_MS = 200;  // the 3D view draws at most 5 new steps per second (the player: 4)
const HOLD_SHARE = 0.25;           // ... and holds the page up at most this share of the time

export class Episode3D {
  readonly element: HTMLElement;
  private readonly host = el('div', { class: 'ep-view3d', 'data-testid': 'view3d' });
  private readonly toggle = el('input', { type: 'checkbox', 'data-testid': 'view3d-toggle' });
  private view: View3D | null = null;
  private geometry: SceneGeometry | null = null;
  private readonly surfaces = new Map<number, Surface>();
  private shown: { step: number; snapshot: StepSnapshot } | null = null;
  private wanted: number | null = null;
  private loading = false;
  private surfacesOff = false;  // the server has no renderer: stop asking
  private lastError = '';
  private lastDrawMs = -Infinity;      // performance.now() of the last step drawn
  private drawnStep = -1;
  private timer: number | null = null;  // a step waiting for MIN_STEP_INTERVAL_MS
  private disposed = false;

  // continuous: draw every frame (for comparison) rather than only frames with a change.
  constructor(private readonly episodeId: string, on: boolean, private readonly continuous = false) {
    this.toggle.checked = on;
    this.toggle.addEventListener('change', () => this.enable(this.toggle.checked));
    this.element = el('div', { class: 'ep-3d-body' },
      el('label', { class: 'ep-3d-toggle', title: 'without a GPU the 3D view is drawn in software, which costs the page time' },
        this.toggle, 'show the 3D view'),
      this.host);
    this.enable(on);
  }

  setScene(geometry: SceneGeometry | null): void {
    this.geometry = geometry;
    this.view?.setScene(geometry);
  }

  // A step sooner than MIN_STEP_INTERVAL_MS after the last (longer when the last 3D frame held
  // the page up: HOLD_SHARE) waits for the rest of that time, the newest winning: without GPU
  // compositing each WebGL frame is read back at the page's next commit, which waits for the
  // (software) GPU process to finish it, so every 3D frame holds up the whole page; and a person
  // cannot follow 60 steps a second in 3D anyway. The surface of the step drawn is drawn as
  // soon as it comes.
  show(step: number, snapshot: StepSnapshot): void {
    this.shown = { step, snapshot };
    if (!this.view) return;
    const intervalMs = Math.max(MIN_STEP_INTERVAL_MS, this.view.lastFrameHoldMs / HOLD_SHARE);
    const waitMs = this.lastDrawMs + intervalMs - performance.now();
    if (waitMs <= 0) this.drawShown();
    else this.timer ??= window.setTimeout(() => {
      this.timer = null;
      this.drawShown();
    }, waitMs);
  }

  // The View3D draws it on its next animation frame: not in the page's frame that draws the 2D
  // panels, whose commit would otherwise wait for the 3D frame (they show a step first, it follows).
  private drawShown(): void {
    if (!this.view || !this.shown || this.disposed) return;
    const { step, snapshot } = this.shown;
    this.lastDrawMs = performance.now();
    this.drawnStep = step;
    const surface = this.surfaces.get(step) ?? null;
    this.view.setStep(snapshot, surface);
    if (!surface && !this.surfacesOff) {
      this.wanted = step;
      if (!this.loading) void this.load();
    }
  }

  dispose(): void {
    this.disposed = true;
    if (this.timer !== null) clearTimeout(this.timer);
    this.view?.dispose();
    this.view = null;
  }

  private enable(on: boolean): void {
    this.view?.dispose();
    this.view = null;
    this.host.replaceChildren();
    this.host.classList.toggle('off', !on);
    if (!on) {
      this.host.append(el('p', { class: 'muted ep-view3d-note' }, '3D view off'));
      return;
    }
    try {
      this.view = new View3D(this.host, { continuous: this.continuous });
    } catch (err) {
      this.host.classList.add('off');
      this.host.append(el('p', { class: 'muted ep-view3d-note' }, err instanceof Error ? err.message : String(err)));
      return;
    }
    if (this.geometry) this.view.setScene(this.geometry);
    if (this.shown) this.show(this.shown.step, this.shown.snapshot);
  }

  private async load(): Promise<void> {
    this.loading = true;
    while (this.wanted !== null && !this.disposed) {
      const step = this.wanted;
      this.wanted = null;
      if (this.surfaces.has(step)) continue;
      try {
        const s = await api.surface(this.episodeId, step);
        this.surfaces.set(step, s);
        if (this.surfaces.size > MAX_CACHED_SURFACES) this.surfaces.delete(this.surfaces.keys().next().value!);
        this.lastError = '';
        if (this.shown?.step === step && this.drawnStep === step) this.view?.setStep(this.shown.snapshot, s);
      } catch (err) {
        this.reportOnce(err, step);
      }
    }
    this.loading = false;
  }

  // Scrubbing past a step the renderer refuses would say the same many times: once is enough.
  private reportOnce(err: unknown, step: number): void {
    if ((err as { status?: number }).status === 501) this.surfacesOff = true;
    const text = err instanceof Error ? err.message : String(err);
    if (text !== this.lastError) showError(err, `TSDF surface of step ${step}`);
    this.lastError = text;
  }
}
