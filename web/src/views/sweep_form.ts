// The form that launches a sweep: policies and scene kinds from GET /api/defaults, episodes per
// cell, first seed, criterion, grasp detectors, presets (the sweeps' default, the paper's, alone
// sends none), threads, overrides (JSON, checked here before sending). An error, the page's own
// or the server's 400/422, shows beside the field it names.
import { api, ApiError } from '../api';
import { el } from '../dom';
import { describeError, showError } from '../notify';

// The server's own default sets (sim_sweep_backend.cpp), the paper's: checked at first.
const DEFAULT_POLICIES = ['naive', 'random', 'breyer', 'actpermoma'];
const DEFAULT_KINDS = ['simple', 'complex', 'complex_hard'];

type FieldName = 'policies' | 'scene_kinds' | 'episodes' | 'seed_start' | 'criteria' | 'detectors' | 'presets' | 'threads' | 'overrides';

class FieldError extends Error {
  constructor(readonly field: FieldName, message: string) { super(message); }
}

interface Defaults {
  policies: string[]; kinds: string[]; criteria: string[]; detectors: string[];
  presets: string[]; defaultPresets: string[];
}

function defaultsOf(json: Record<string, any>): Defaults {
  return {
    policies: Object.keys(json.policies ?? {}),
    kinds: Array.isArray(json.scene_kinds) ? json.scene_kinds.map(String) : [],
    criteria: Array.isArray(json.criteria) ? json.criteria.map((c: any) => String(c.name)) : ['reference'],
    detectors: Array.isArray(json.detectors) ? json.detectors.map((c: any) => String(c.name)) : ['geometric'],
    presets: Array.isArray(json.presets) ? json.presets.map((p: any) => String(p.name)) : ['reference'],
    defaultPresets: Array.isArray(json.default_sweep_presets) ? json.default_sweep_presets.map(String) : ['reference'],
  };
}

function checkboxes(prefix: string, names: string[], checked: (n: string) => boolean): HTMLElement {
  return el('span', { class: 'sweeps-checks' }, ...names.map((n) =>
    el('label', {}, el('input', { type: 'checkbox', value: n, 'data-testid': `${prefix}-${n}`, checked: checked(n) }), n)));
}

function field(name: FieldName, label: string, control: HTMLElement, hint?: string): HTMLElement {
  return el('div', { class: 'sweeps-field', 'data-field': name },
    el('span', { class: 'sweeps-label' }, label), el('div', {}, control,
      hint ? el('div', { class: 'muted sweeps-hint' }, hint) : null,
      el('div', { class: 'sweeps-field-error', 'data-testid': `sweep-error-${name}`, hidden: true })));
}

const checked = (box: HTMLElement): string[] =>
  [...box.querySelectorAll<HTMLInputElement>('input[type=checkbox]:checked')].map((i) => i.value);

function integerOf(input: HTMLInputElement, name: FieldName, min: number): number {
  const v = Number(input.value);
  if (input.value.trim() === '' || !Number.isInteger(v) || v < min)
    throw new FieldError(name, `must be a whole number ≥ ${min}`);
  return v;
}

// The spec's overrides: an array of objects (one object alone is taken as a list of one).
function overridesOf(text: string): Record<string, unknown>[] | undefined {
  if (text.trim() === '') return undefined;
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (err) {
    throw new FieldError('overrides', `not JSON: ${(err as Error).message}`);
  }
  const list = Array.isArray(value) ? value : [value];
  list.forEach((o, i) => {
    if (o === null || typeof o !== 'object' || Array.isArray(o))
      throw new FieldError('overrides', `item ${i} must be an object such as {"momentum": 400}`);
  });
  return list as Record<string, unknown>[];
}

// The server names fields like "policies[1]" or "overrides[0].momentum": the part before [ or .
// Some of its messages name the field only in front ("overrides.momentum: must be ...").
function fieldOfServer(err: ApiError): FieldName | null {
  const name = err.field ?? /^([a-z_]+[[.a-z_0-9\]]*):/.exec(err.message)?.[1] ?? '';
  const head = name.split(/[[.]/)[0];
  const known: FieldName[] = ['policies', 'scene_kinds', 'episodes', 'seed_start', 'criteria', 'detectors', 'presets', 'threads', 'overrides'];
  return known.includes(head as FieldName) ? (head as FieldName) : null;
}

export function sweepForm(onStarted: (id: string) => void): HTMLElement {
  const form = el('form', { class: 'panel sweeps-form', novalidate: true }, el('h2', {}, 'Launch a sweep'),
    el('p', { class: 'muted' }, 'loading the policies and scene kinds…'));
  api.defaults().then((json) => fill(form, defaultsOf(json), onStarted)).catch((err) => showError(err, 'GET /api/defaults'));
  return form;
}

function fill(form: HTMLFormElement, d: Defaults, onStarted: (id: string) => void): void {
  const hasDefaults = DEFAULT_POLICIES.some((p) => d.policies.includes(p));
  const policies = checkboxes('sweep-policy', d.policies, (n) => (hasDefaults ? DEFAULT_POLICIES.includes(n) : true));
  const hasDefaultKinds = DEFAULT_KINDS.some((k) => d.kinds.includes(k));
  const kinds = checkboxes('sweep-kind', d.kinds, (n) => (hasDefaultKinds ? DEFAULT_KINDS.includes(n) : true));
  const episodes = el('input', { type: 'number', min: 1, value: 5, 'data-testid': 'sweep-episodes', class: 'sweeps-num' });
  const seed = el('input', { type: 'number', min: 0, value: 0, 'data-testid': 'sweep-seed', class: 'sweeps-num' });
  const criterion = el('select', { 'data-testid': 'sweep-criterion' },
    ...d.criteria.map((c) => el('option', { value: c }, c)),
    d.criteria.length > 1 ? el('option', { value: '*' }, 'each (one cell per criterion)') : null);
  const detectors = checkboxes('sweep-detector', d.detectors, (n) => n === d.detectors[0]);
  const presets = checkboxes('sweep-preset', d.presets, (n) => d.defaultPresets.includes(n));
  const threads = el('input', { type: 'number', min: 1, placeholder: 'every core', 'data-testid': 'sweep-threads', class: 'sweeps-num' });
  const overrides = el('textarea', { rows: 3, cols: 60, 'data-testid': 'sweep-overrides', spellcheck: 'false',
    placeholder: '[{"momentum": 400}, {"quality_threshold": 0.9}]' });
  const planned = el('span', { class: 'muted', 'data-testid': 'sweep-planned' });
  const start = el('button', { type: 'submit', class: 'primary', 'data-testid': 'sweep-start' }, 'Start sweep');

  const readSpec = (): Record<string, unknown> => {
    const spec: Record<string, unknown> = {
      policies: checked(policies), scene_kinds: checked(kinds),
      episodes: integerOf(episodes, 'episodes', 1), seed_start: integerOf(seed, 'seed_start', 0),
      criteria: criterion.value === '*' ? d.criteria : [criterion.value],
    };
    if ((spec.policies as string[]).length === 0) throw new FieldError('policies', 'choose at least one policy');
    if ((spec.scene_kinds as string[]).length === 0) throw new FieldError('scene_kinds', 'choose at least one scene kind');
    const chosen = checked(detectors);
    if (chosen.length === 0) throw new FieldError('detectors', 'choose at least one grasp detector');
    if (chosen.length > 1 || chosen[0] !== d.detectors[0]) spec.detectors = chosen;  // else the default
    const chosenPresets = checked(presets);
    if (chosenPresets.length === 0) throw new FieldError('presets', 'choose at least one preset');
    if (chosenPresets.join() !== d.defaultPresets.join()) spec.presets = chosenPresets;  // else the default
    if (threads.value.trim() !== '') spec.threads = integerOf(threads, 'threads', 1);
    const o = overridesOf(overrides.value);
    if (o) spec.overrides = o;
    return spec;
  };

  const clearErrors = () => {
    for (const e of form.querySelectorAll<HTMLElement>('.sweeps-field-error')) e.hidden = true;
    for (const f of form.querySelectorAll<HTMLElement>('.sweeps-field')) f.classList.remove('sweeps-invalid');
  };
  const showFieldError = (name: FieldName, text: string) => {
    const f = form.querySelector<HTMLElement>(`.sweeps-field[data-field="${name}"]`);
    const box = f?.querySelector<HTMLElement>('.sweeps-field-error');
    if (!f || !box) return;
    f.classList.add('sweeps-invalid');
    box.textContent = text;
    box.hidden = false;
  };

  // How many episodes the spec plans: policies x kinds x (1 + override sets) x criteria x detectors
  // x presets x episodes.
  const updatePlanned = () => {
    try {
      const s = readSpec();
      const sets = 1 + ((s.overrides as unknown[] | undefined)?.length ?? 0);
      const n = (s.policies as string[]).length * (s.scene_kinds as string[]).length * sets *
        (s.criteria as string[]).length * ((s.detectors as string[] | undefined)?.length ?? 1) *
        ((s.presets as string[] | undefined)?.length ?? d.defaultPresets.length) * (s.episodes as number);
      planned.textContent = `plans ${n} episodes`;
    } catch {
      planned.textContent = '';
    }
  };

  form.replaceChildren(el('h2', {}, 'Launch a sweep'),
    field('policies', 'Policies', policies),
    field('scene_kinds', 'Scene kinds', kinds),
    field('episodes', 'Episodes per cell', episodes, 'seeds per policy and scene kind'),
    field('seed_start', 'First seed', seed, 'cell seeds run first seed … first seed + episodes − 1'),
    field('criteria', 'Success criterion', criterion),
    field('detectors', 'Grasp detectors', detectors, 'each one more cell per policy (vgn: the learnt detector)'),
    field('presets', 'Presets', presets, 'each one more cell per policy (reference: the authors\' experiment; robot: what serves a real robot)'),
    field('threads', 'Threads', threads, 'empty: the server\'s default'),
    field('overrides', 'Overrides (JSON)', overrides,
      'optional: a list of objects, each one more cell per policy (quality_threshold, stable_window, ig_weight, momentum, max_views, grasp_rule, baseline_arms, exec_check)'),
    el('div', { class: 'row sweeps-actions' }, start, planned));
  form.addEventListener('input', () => { clearErrors(); updatePlanned(); });
  updatePlanned();

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    clearErrors();
    let spec: Record<string, unknown>;
    try {
      spec = readSpec();
    } catch (err) {
      if (!(err instanceof FieldError)) throw err;
      showFieldError(err.field, err.message);
      return;
    }
    start.disabled = true;
    try {
      const view = await api.createSweep(spec);
      onStarted(String(view.id));
    } catch (err) {
      const name = err instanceof ApiError ? fieldOfServer(err) : null;
      if (name) showFieldError(name, describeError(err));
      showError(err, 'start the sweep');
    } finally {
      start.disabled = false;
    }
  });
}
