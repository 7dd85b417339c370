// Moving through an episode's steps: a range input (value = step index), "step k / n", a play
// button stepping at PLAY_STEPS_PER_S, and the left/right arrow keys. It reports every move a
// person (or the player) makes; follow() says whether the newest step should be shown as it arrives.
import './step_slider.css';
import { el } from '../dom';
import { setData, setText } from './episode_dom';

const PLAY_STEPS_PER_S = 4;

export class StepSlider {
  readonly element: HTMLElement;
  private readonly input = el('input', { type: 'range', min: 0, max: 0, step: 1, value: 0, 'data-testid': 'step-slider', disabled: true });
  private readonly label = el('span', { class: 'ss-label', 'data-testid': 'step-label' }, 'no step yet');
  private readonly play = el('button', { type: 'button', class: 'ss-play', 'data-testid': 'play', title: 'replay the steps in order (4 per second)' }, '▶ play');
  private count = 0;
  private index = 0;
  private timer: number | null = null;
  private readonly onKey = (e: KeyboardEvent) => this.key(e);

  // onMove(index): the person or the player chose a step (the page draws it on its next frame).
  constructor(private readonly onMove: (index: number) => void) {
    this.input.addEventListener('input', () => this.move(Number(this.input.value), false));
    this.play.addEventListener('click', () => (this.timer === null ? this.startPlaying() : this.stopPlaying()));
    document.addEventListener('keydown', this.onKey);
    this.element = el('div', { class: 'ss' }, this.play, this.input, this.label);
  }

  // The steps known and the one shown (without reporting a move).
  // Called up to once per frame: writes only what changed (max before value: the range clamps).
  set(count: number, index: number): void {
    const shown = Math.max(0, Math.min(index, count - 1));
    if (count === this.count && shown === this.index && this.input.value === String(shown)) return;
    this.count = count;
    this.index = shown;
    if (this.input.max !== String(Math.max(0, count - 1))) this.input.max = String(Math.max(0, count - 1));
    if (this.input.value !== String(this.index)) this.input.value = String(this.index);
    this.input.disabled = count === 0;
    this.play.disabled = count < 2;
    setText(this.label, count === 0 ? 'no step yet' : `step ${this.index} / ${count}`);
    setData(this.label, 'step', String(this.index));
    setData(this.label, 'steps', String(count));
  }

  // The step the slider is at (the person's or the player's choice).
  current(): number {
    return this.index;
  }

  // At the newest step: new steps are shown as they come.
  atEnd(): boolean {
    return this.index >= this.count - 1;
  }

  playing(): boolean {
    return this.timer !== null;
  }

  dispose(): void {
    this.stopPlaying();
    document.removeEventListener('keydown', this.onKey);
  }

  private move(index: number, fromPlayer: boolean): void {
    if (!fromPlayer) this.stopPlaying();
    this.set(this.count, index);
    this.onMove(this.index);
  }

  private startPlaying(): void {
    if (this.count < 2) return;
    if (this.atEnd()) this.move(0, true);
    this.play.textContent = '❚❚ pause';
    this.play.classList.add('playing');
    this.timer = window.setInterval(() => {
      if (!this.atEnd()) this.move(this.index + 1, true);
      if (this.atEnd()) this.stopPlaying();
    }, 1000 / PLAY_STEPS_PER_S);
  }

  private stopPlaying(): void {
    if (this.timer !== null) window.clearInterval(this.timer);
    this.timer = null;
    this.play.textContent = '▶ play';
    this.play.classList.remove('playing');
  }

  // Arrows move one step, except where they already mean something (the slider itself, a field).
  private key(e: KeyboardEvent): void {
    if (e.key !== 'ArrowLeft' && e.key !== 'ArrowRight') return;
    const t = e.target as HTMLElement | null;
    if (t && (t === this.input || t.closest('input, select, textarea, [contenteditable]'))) return;
    if (this.count === 0) return;
    e.preventDefault();
    this.move(this.index + (e.key === 'ArrowRight' ? 1 : -1), false);
  }
}
