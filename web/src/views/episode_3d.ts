// The episode's 3D view: the View3D with the TSDF surface of the step shown, fetched per step
// (cached; one request at a time, the newest wanted step next) so the step's paths, views and
// grasps draw at once and the surface follows when it arrives. It can be switched off (a
// software-rendered WebGL frame can hold the page for a while); without WebGL it is a note.
import { api } from '../api';
import { el } from '../dom';
import { showError } from '../notify';
import type { SceneGeometry } from '../scene_geometry';
import type { StepSnapshot } from '../api';
import { View3D, type Surface } from './view3d';

const MAX_CACHED_SURFACES = 64;  // a long episode's meshes would otherwise pile up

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
  private disposed = false;

  constructor(private readonly episodeId: string, on: boolean) {
    this.toggle.checked = on;
    this.toggle.addEventListener('change', () => this.enable(this.toggle.checked));
    this.element = el('div', { class: 'ep-3d-body' },
      el('label', { class: 'ep-3d-toggle', title: 'the 3D view draws continuously; without a GPU that costs the page time' },
        this.toggle, 'show the 3D view'),
      this.host);
    this.enable(on);
  }

  setScene(geometry: SceneGeometry | null): void {
    this.geometry = geometry;
    this.view?.setScene(geometry);
  }

  show(step: number, snapshot: StepSnapshot): void {
    this.shown = { step, snapshot };
    if (!this.view) return;
    const surface = this.surfaces.get(step) ?? null;
    this.view.setStep(snapshot, surface);
    if (!surface && !this.surfacesOff) {
      this.wanted = step;
      if (!this.loading) void this.load();
    }
  }

  dispose(): void {
    this.disposed = true;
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
      this.view = new View3D(this.host);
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
        if (this.shown?.step === step && this.view) this.view.setStep(this.shown.snapshot, s);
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
