// The episode page's head: which episode (policy with its preset's badge, scene), its status, outcome
// and steps, why it ended, and its controls: Stop while it is active, Step for a manual one.
import type { EpisodeView } from '../api';
import { api } from '../api';
import { el } from '../dom';
import { showError } from '../notify';
import { setData, setText } from './episode_dom';
import { isActive, outcomeReason } from './episode_words';
import { presetBadge, presetOf } from './preset_badge';

const STEP_CATCH_UP_MS = 400;  // after Step: if no live message brought the step, fetch it

export interface HeaderHandlers {
  onView(view: EpisodeView): void;  // a view the server answered with
  onStepped(): Promise<void>;       // a manual step was taken
  onStopped(): void;                // the server took the stop (its answer may still say running)
}

export class EpisodeHeader {
  readonly element: HTMLElement;
  private readonly title = el('h2', {});
  private readonly policy = el('span', { class: 'muted', 'data-testid': 'episode-policy' });
  private readonly preset = presetBadge('');
  private readonly labels = el('span', { class: 'muted' });
  private readonly status = el('span', { class: 'ep-status', 'data-testid': 'episode-status' }, '…');
  private readonly outcome = el('span', { class: 'ep-outcome', 'data-testid': 'episode-outcome' });
  private readonly steps = el('span', { 'data-testid': 'episode-steps' }, '0');
  private readonly reason = el('div', { class: 'ep-reason', 'data-testid': 'outcome-reason' }, 'loading');
  private readonly stop = el('button', { type: 'button', class: 'stop', 'data-testid': 'stop-episode', hidden: true }, 'Stop');
  private readonly stepOnce = el('button', { type: 'button', class: 'primary', 'data-testid': 'step-once', hidden: true }, 'Step');
  private shownSteps = 0;

  constructor(private readonly id: string, private readonly handlers: HeaderHandlers) {
    this.title.textContent = id;
    this.stop.addEventListener('click', () => void this.stopEpisode());
    this.stepOnce.addEventListener('click', () => void this.stepManually());
    const field = (name: string, value: HTMLElement) => el('span', { class: 'ep-field' }, el('span', { class: 'muted' }, name), value);
    this.element = el('section', { class: 'panel ep-header' },
      el('div', { class: 'ep-title' }, this.title, el('span', {}, this.policy, this.preset), this.labels, el('span', { class: 'ep-buttons' }, this.stepOnce, this.stop)),
      el('div', { class: 'ep-fields' }, field('status', this.status), field('outcome', this.outcome), field('steps', this.steps)),
      this.reason);
  }

  // Called up to once per frame: writes only what changed.
  show(view: EpisodeView | null, stepsShown: number): void {
    this.shownSteps = stepsShown;
    setText(this.steps, String(stepsShown));
    if (!view) return;
    const l = view.labels;
    setText(this.policy, l?.policy ?? '');
    setText(this.labels, l ? [`${l.criterion} criterion`,
      `scene ${l.scene_id} (${l.scene_kind}, seed ${l.scene_seed})`, `seed ${l.seed}`, view.manual && 'manual']
      .filter(Boolean).join(' · ') : '');
    this.showPreset(presetOf(view));
    setText(this.status, view.status);
    setData(this.status, 'status', view.status);
    const ended = !isActive(view.status);
    const outcome = ended ? view.result?.outcome ?? '' : '';
    setText(this.outcome, outcome);
    setData(this.outcome, 'outcome', outcome);
    setText(this.reason, outcomeReason(view, stepsShown));
    if (this.stop.hidden !== ended) this.stop.hidden = ended;
    const stepHidden = !(view.manual && !ended);
    if (this.stepOnce.hidden !== stepHidden) this.stepOnce.hidden = stepHidden;
  }

  private showPreset(preset: string): void {
    setText(this.preset, preset);
    setData(this.preset, 'preset', preset);
    if (this.preset.hidden !== !preset) this.preset.hidden = !preset;
  }

  // The server answers the stop before its worker halts: the answer may still say running, so
  // the page waits for the end (the feed never lets an active view replace an ended one).
  private async stopEpisode(): Promise<void> {
    const view = await this.act(this.stop, () => api.stopEpisode(this.id), 'stop episode');
    if (view) this.handlers.onStopped();
  }

  private async stepManually(): Promise<void> {
    const before = this.shownSteps;
    const view = await this.act(this.stepOnce, () => api.step(this.id), 'step');
    if (!view) return;
    setTimeout(() => { if (this.shownSteps <= before && view.steps > before) void this.handlers.onStepped(); }, STEP_CATCH_UP_MS);
  }

  private async act(button: HTMLButtonElement, call: () => Promise<EpisodeView>, what: string): Promise<EpisodeView | null> {
    button.disabled = true;
    try {
      const view = await call();
      this.handlers.onView(view);
      return view;
    } catch (err) {
      showError(err, what);
      return null;
    } finally {
      button.disabled = false;
    }
  }
}
