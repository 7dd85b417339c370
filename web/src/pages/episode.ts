// The episode page (#/episode/<id>): a running episode drawn step by step as the server sends
// it, a finished one replayed with the step slider; every panel shows the slider's step.
import './episode.css';
import { api, type StepSnapshot } from '../api';
import { el } from '../dom';
import type { Route, Unmount } from '../main';
import { showError } from '../notify';
import { recordStepDrawn } from '../probes';
import type { SceneGeometry } from '../scene_geometry';
import { Episode3D } from '../views/episode_3d';
import { EpisodeFeed } from '../views/episode_feed';
import { EpisodeHeader } from '../views/episode_header';
import { EpisodeTopView } from '../views/episode_topview';
import { setData, setText } from '../views/episode_dom';
import { decisionText, isActive } from '../views/episode_words';
import { MetricsPanel } from '../views/metrics_panel';
import { RendersPanel } from '../views/renders_panel';
import { StepSlider } from '../views/step_slider';
import { TimingBar } from '../views/timing_bar';

export function mount(root: HTMLElement, route: Route): Unmount {
  const id = route.id;
  if (!id) {
    root.append(el('p', { class: 'muted' }, 'No episode given: open one from ', el('a', { href: '#/episodes' }, 'Episodes'), '.'));
    return () => {};
  }
  // ?view3d=off opens without the 3D view (a machine without a GPU draws it in software);
  // ?view3d=continuous draws it every frame rather than on change (the benchmark compares them).
  const view3d = route.query.get('view3d');
  const page = new EpisodePage(id, view3d !== 'off', view3d === 'continuous');
  root.append(page.element);
  page.start();
  return () => page.dispose();
}

// Every change (a live step, a refetch, a new view, a slider move) only marks what changed; the
// panels are drawn at most once per animation frame, at the step the slider says (the newest one
// while it follows). Live steps that come faster than frames are kept (the steps, the count) but
// not drawn: only the newest of them is, and only it counts as drawn for the latency probe.
class EpisodePage {
  readonly element: HTMLElement;
  private readonly header: EpisodeHeader;
  private readonly topview = new EpisodeTopView();
  private readonly view3d: Episode3D;
  private readonly renders: RendersPanel;
  private readonly timing = new TimingBar();
  private readonly metrics = new MetricsPanel();
  private readonly slider: StepSlider;
  private readonly decision = el('div', { class: 'ep-decision', 'data-testid': 'step-decision' }, 'no step yet');
  private readonly feed: EpisodeFeed;
  private sceneId: string | null = null;
  private index = -1;          // the step drawn last
  private stepsShown: StepSnapshot[] | null = null;  // the array drawn last (a refetch replaces it)
  private viewChanged = true;  // a view came since the last draw
  private newestLive: { index: number; sentUnixMs?: number } | null = null;  // not drawn yet
  private frame = 0;
  private disposed = false;

  constructor(id: string, with3d: boolean, continuous3d: boolean) {
    this.header = new EpisodeHeader(id, {
      onView: (view) => this.feed.applyView(view),
      onStepped: () => this.feed.fetchSteps(),
      onStopped: () => this.feed.awaitEnd(),
    });
    this.view3d = new Episode3D(id, with3d, continuous3d);
    this.renders = new RendersPanel(id);
    this.slider = new StepSlider(() => this.requestDraw());
    this.feed = new EpisodeFeed(id, {
      onView: () => { this.viewChanged = true; this.requestDraw(); },
      onSteps: (steps, appended) => this.stepsChanged(steps, appended),
    });
    this.element = this.layout();
  }

  start(): void {
    this.feed.start();
  }

  dispose(): void {
    this.disposed = true;
    if (this.frame) cancelAnimationFrame(this.frame);
    this.feed.dispose();
    this.slider.dispose();
    this.renders.dispose();
    this.view3d.dispose();
  }

  private layout(): HTMLElement {
    const panel = (cls: string, title: string | null, ...children: HTMLElement[]) =>
      el('section', { class: `panel ${cls}` }, title ? el('h3', {}, title) : null, ...children);
    const decision = el('div', { class: 'ep-decision-row' }, el('span', { class: 'muted' }, 'decision '), this.decision);
    return el('div', { class: 'ep-page' },
      this.header.element,
      el('div', { class: 'ep-main' },
        panel('ep-left', null, this.slider.element, decision, this.topview.element, this.timing.element),
        el('div', { class: 'ep-right' },
          panel('ep-3d', '3D view', this.view3d.element),
          panel('ep-metrics', 'metrics', this.metrics.element))),
      panel('ep-renders', null, this.renders.element));
  }

  private stepsChanged(steps: StepSnapshot[], appended: { sentUnixMs?: number } | null): void {
    this.newestLive = appended ? { index: steps.length - 1, sentUnixMs: appended.sentUnixMs } : null;
    this.requestDraw();
  }

  private requestDraw(): void {
    if (this.frame || this.disposed) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      if (!this.disposed) this.draw();
    });
  }

  private draw(): void {
    const steps = this.feed.steps;
    const view = this.feed.view;
    if (this.viewChanged && view) {
      this.viewChanged = false;
      this.metrics.show(view);
      const sceneId = view.labels?.scene_id;
      if (sceneId && sceneId !== this.sceneId) void this.loadScene(sceneId);
    }
    // The slider still knows the count drawn last: at its end means the person did not move it back.
    const index = this.slider.atEnd() ? steps.length - 1 : Math.min(this.slider.current(), steps.length - 1);
    this.slider.set(steps.length, index);
    this.header.show(view, steps.length);
    if (index !== this.index || steps !== this.stepsShown) this.showStep(steps, index);
    this.renders.show(index, this.liveFollowing(index));
    // The probe counts a live step as drawn only when it is the one on screen now; the ones that
    // came and went between two frames (or while the person looked at an older step) are not.
    const live = this.newestLive;
    this.newestLive = null;
    if (live && live.index === index) recordStepDrawn(live.sentUnixMs);
  }

  // The step's panels (the 3D surface and the renders follow when they arrive).
  private showStep(steps: StepSnapshot[], index: number): void {
    this.index = index;
    this.stepsShown = steps;
    const s: StepSnapshot | undefined = steps[index];
    this.topview.show(steps, index);
    this.timing.show(s);
    setText(this.decision, decisionText(s));
    setData(this.decision, 'kind', s?.decision.kind ?? '');
    if (s) this.view3d.show(index, s);
  }

  // The episode runs and its newest step is on screen: renders come as live frames.
  private liveFollowing(index: number): boolean {
    return isActive(this.feed.view?.status) && index === this.feed.steps.length - 1;
  }

  private async loadScene(sceneId: string): Promise<void> {
    this.sceneId = sceneId;
    try {
      const geometry = (await api.sceneGeometry(sceneId)) as unknown as SceneGeometry;
      if (this.disposed) return;
      this.topview.setGeometry(geometry);
      this.view3d.setScene(geometry);
    } catch (err) {
      if (!this.disposed) showError(err, `geometry of scene ${sceneId}`);
    }
  }
}
