// Choosing the scene on the run page: a new one from kind and seed (POST /api/scenes), or one
// the server already holds, by id (the recent ones offered: those this tab made and those the
// server's episodes ran on).
import { api } from '../api';
import { el } from '../dom';
import { showError } from '../notify';

export interface SceneSummary { id: string; kind: string; seed: number }

const KINDS = ['simple', 'complex', 'complex_hard', 'complex_occluded'];
const RECENT_KEY = 'apm-run-recent-scenes';
const RECENT_MAX = 20;
const EPISODES_LOOKED_AT = 200;

export class SceneChooser {
  readonly element: HTMLElement;
  private readonly kind: HTMLSelectElement;
  private readonly seed: HTMLInputElement;
  private readonly load: HTMLButtonElement;
  private readonly openId: HTMLInputElement;
  private readonly recent: HTMLDataListElement;
  private readonly status: HTMLElement;

  constructor(kinds: string[], handlers: { load(kind: string, seed: number): void; open(id: string): void }) {
    const list = kinds.length ? kinds : KINDS;
    this.kind = el('select', { id: 'run-kind', 'data-testid': 'scene-kind' }, ...list.map((k) => el('option', { value: k }, k)));
    this.seed = el('input', { id: 'run-seed', 'data-testid': 'scene-seed', type: 'number', min: 0, step: 1, value: 1 });
    this.load = el('button', { class: 'primary', 'data-testid': 'scene-load', type: 'button' }, 'Load');
    this.load.onclick = () => {
      const seed = Number(this.seed.value);
      if (!Number.isInteger(seed) || seed < 0) {
        showError(new Error('scene seed: must be a whole number ≥ 0'), 'load scene');
        this.seed.focus();
        return;
      }
      handlers.load(this.kind.value, seed);
    };
    this.seed.addEventListener('keydown', (e) => { if (e.key === 'Enter') this.load.click(); });
    this.recent = el('datalist', { id: 'run-recent-scenes' });
    this.openId = el('input', { id: 'run-open-id', type: 'text', list: 'run-recent-scenes', placeholder: 'scene-1', size: 12 });
    const open = el('button', { type: 'button' }, 'Open');
    open.onclick = () => { if (this.openId.value.trim()) handlers.open(this.openId.value.trim()); };
    this.openId.addEventListener('keydown', (e) => { if (e.key === 'Enter') open.click(); });
    this.status = el('span', { class: 'run-scene-status muted' }, 'no scene loaded');
    this.element = el('div', { class: 'run-chooser' },
      el('label', { for: 'run-kind' }, 'Scene'), this.kind,
      el('label', { for: 'run-seed' }, 'seed'), this.seed, this.load,
      el('span', { class: 'run-or muted' }, 'or open'), this.openId, open, this.recent, this.status);
    this.fillRecent();
  }

  // The scene shown: its kind and seed go into the inputs, the tab remembers it.
  showScene(scene: SceneSummary | null, note = ''): void {
    this.status.textContent = scene ? `${scene.id}: ${scene.kind}, seed ${scene.seed}${note ? ` · ${note}` : ''}` : note || 'no scene loaded';
    if (!scene) return;
    if ([...this.kind.options].some((o) => o.value === scene.kind)) this.kind.value = scene.kind;
    this.seed.value = String(scene.seed);
    this.openId.value = '';
    remember(scene);
  }

  setBusy(busy: boolean): void {
    this.load.disabled = busy;
  }

  get kindValue(): string { return this.kind.value; }
  get seedValue(): number { return Number(this.seed.value); }

  private async fillRecent(): Promise<void> {
    const scenes = new Map(recentScenes().map((s) => [s.id, s]));
    try {
      const list = await api.episodes({ limit: EPISODES_LOOKED_AT });
      for (const { labels: l } of list.episodes)
        if (!scenes.has(l.scene_id)) scenes.set(l.scene_id, { id: l.scene_id, kind: l.scene_kind, seed: l.scene_seed });
    } catch (err) {
      showError(err, 'list recent scenes');
    }
    this.recent.replaceChildren(...[...scenes.values()].map((s) => el('option', { value: s.id }, `${s.kind}, seed ${s.seed}`)));
  }
}

function recentScenes(): SceneSummary[] {
  try {
    const parsed = JSON.parse(sessionStorage.getItem(RECENT_KEY) ?? '[]');
    return Array.isArray(parsed) ? parsed : [];
  } catch {
    return [];  // a damaged entry is forgotten
  }
}

function remember(scene: SceneSummary): void {
  const list = [scene, ...recentScenes().filter((s) => s.id !== scene.id)].slice(0, RECENT_MAX);
  sessionStorage.setItem(RECENT_KEY, JSON.stringify(list));
}
