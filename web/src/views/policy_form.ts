// The episode's policy and its settings, built from GET /api/defaults: policy, success criterion,
// preset (sent only when not the server's default), the grasp rule over the preset's (sent only
// when chosen), grasp detector (params.detector, sent only when not the default), episode seed,
// manual stepping, the chosen policy's ranged parameters and (folded away) the judge's. read()
// gives what POST /api/episodes takes, only changed values, nested by path.
import './policy_form.css';
import { el } from '../dom';
import { ParamField, type ParamSpec } from './run_param_field';

export interface Defaults {
  policies: Record<string, { params?: ParamSpec[]; fixed?: { path: string; reason: string }[] }>;
  default_policy?: string;
  criteria?: { name: string; description?: string }[];
  default_criterion?: string;
  detectors?: { name: string; description?: string }[];
  presets?: { name: string; description?: string; setups?: Record<string, Record<string, unknown>> }[];
  default_preset?: string;
  grasp_rules?: { name: string; description?: string }[];
  judge?: { params?: ParamSpec[]; description?: string };
}

export interface PolicyChoice {
  policy: string; criterion: string; preset?: string; grasp_rule?: string; seed?: number; manual: boolean;
  params?: Record<string, unknown>; judge?: Record<string, unknown>;
}

// A value the form will not send, with the input to show it at.
export class FormProblem extends Error {
  constructor(message: string, readonly input: HTMLElement) {
    super(message);
  }
}

const MAX_SEED = 9007199254740991;

export class PolicyForm {
  readonly element: HTMLElement;
  private readonly policy: HTMLSelectElement;
  private readonly criterion: HTMLSelectElement;
  private readonly criterionNote: HTMLElement;
  private readonly preset: HTMLSelectElement;
  private readonly presetNote: HTMLElement;
  private readonly graspRule: HTMLSelectElement;
  private readonly detector: HTMLSelectElement;
  private readonly detectorNote: HTMLElement;
  private readonly seed: HTMLInputElement;
  private readonly manual: HTMLInputElement;
  private readonly paramsBox: HTMLElement;
  private readonly judgeBox: HTMLDetailsElement;
  private params: ParamField[] = [];
  private readonly judge: ParamField[];

  constructor(private readonly defaults: Defaults, private readonly onChange: () => void = () => {}) {
    const names = Object.keys(defaults.policies);
    this.policy = el('select', { id: 'pf-policy', 'data-testid': 'policy' }, ...names.map((n) => el('option', { value: n }, n)));
    this.policy.value = defaults.default_policy && names.includes(defaults.default_policy) ? defaults.default_policy : names[0];
    const criteria = defaults.criteria ?? [{ name: 'reference' }, { name: 'physical' }];
    this.criterion = el('select', { id: 'pf-criterion', 'data-testid': 'criterion' },
      ...criteria.map((c) => el('option', { value: c.name, title: c.description ?? '' }, c.name)));
    this.criterion.value = defaults.default_criterion ?? criteria[0].name;
    this.criterionNote = el('div', { class: 'pf-hint muted' });
    // The default first: what a run is unless the user asks for the authors' experiment.
    const presets = [...(defaults.presets ?? [{ name: this.defaultPreset() }])]
      .sort((a, b) => Number(b.name === this.defaultPreset()) - Number(a.name === this.defaultPreset()));
    this.preset = el('select', { id: 'pf-preset', 'data-testid': 'preset' },
      ...presets.map((p) => el('option', { value: p.name, title: p.description ?? '' }, p.name)));
    this.preset.value = this.defaultPreset();
    this.presetNote = el('div', { class: 'pf-hint muted' });
    this.graspRule = el('select', { id: 'pf-grasp-rule', 'data-testid': 'grasp-rule' },
      el('option', { value: '' }, "the preset's rule"),
      ...(defaults.grasp_rules ?? []).map((r) => el('option', { value: r.name, title: r.description ?? '' }, r.name.replaceAll('_', ' '))));
    const detectors = defaults.detectors ?? [{ name: 'geometric' }];
    this.detector = el('select', { id: 'pf-detector', 'data-testid': 'detector' },
      ...detectors.map((d) => el('option', { value: d.name, title: d.description ?? '' }, d.name)));
    this.detectorNote = el('div', { class: 'pf-hint muted' });
    this.seed = el('input', { id: 'pf-seed', 'data-testid': 'episode-seed', type: 'number', min: 0, step: 1, placeholder: "the scene's seed" });
    this.manual = el('input', { id: 'pf-manual', 'data-testid': 'manual', type: 'checkbox' });
    this.paramsBox = el('div', { class: 'pf-params', 'data-testid': 'params' });
    this.judge = (defaults.judge?.params ?? []).map((s) => new ParamField(s, `judge-${s.path}`));
    this.judgeBox = el('details', { class: 'pf-judge' },
      el('summary', {}, `Judge parameters (${this.judge.length})`),
      defaults.judge?.description ? el('div', { class: 'pf-hint muted' }, defaults.judge.description) : null,
      ...groupRows(this.judge));
    this.element = el('div', { class: 'pf' }, this.mainRows(), this.paramsHeader(), this.paramsBox, this.judgeBox);
    this.policy.addEventListener('change', () => this.showPolicy());
    this.criterion.addEventListener('change', () => this.showCriterionNote());
    this.preset.addEventListener('change', () => this.showPresetNote());
    this.detector.addEventListener('change', () => this.showDetectorNote());
    this.element.addEventListener('input', () => this.onChange());
    this.element.addEventListener('change', () => this.onChange());
    this.showPolicy();
    this.showCriterionNote();
    this.showPresetNote();
    this.showDetectorNote();
  }

  // The request's policy part; throws FormProblem for the first value out of range.
  read(): PolicyChoice {
    const choice: PolicyChoice = { policy: this.policy.value, criterion: this.criterion.value, manual: this.manual.checked };
    const seedText = this.seed.value.trim();
    if (seedText !== '') {
      const seed = Number(seedText);
      if (!Number.isInteger(seed) || seed < 0 || seed > MAX_SEED)
        throw new FormProblem('episode seed: must be a whole number ≥ 0', this.seed);
      choice.seed = seed;
    }
    if (this.preset.value !== this.defaultPreset()) choice.preset = this.preset.value;
    if (this.graspRule.value) choice.grasp_rule = this.graspRule.value;
    const params = overridesOf(this.params, 'params');
    const judge = overridesOf(this.judge, 'judge');
    const detector = this.detector.value;
    const defaultDetector = (this.defaults.detectors ?? [])[0]?.name ?? 'geometric';
    const sent = detector === defaultDetector ? params : { ...params, detector };
    if (sent) choice.params = sent;
    if (judge) choice.judge = judge;
    return choice;
  }

  // Marks the input the server's error names ("params.max_views", "judge.lift_m", "seed", ...);
  // false when no input matches.
  markServerError(field: string | undefined, message: string): boolean {
    if (!field) return false;
    const [head, ...rest] = field.split('.');
    const path = rest.join('.');
    const fields = head === 'params' ? this.params : head === 'judge' ? this.judge : [];
    const match = fields.find((f) => f.spec.path === path);
    if (match) {
      if (head === 'judge') this.judgeBox.open = true;
      match.mark(message);
      match.input.focus();
      return true;
    }
    if (field === 'params.detector' || field.startsWith('params.vgn_detector')) {
      this.detector.focus();
      return true;
    }
    const plain: Record<string, HTMLElement> = { seed: this.seed, policy: this.policy, criterion: this.criterion, preset: this.preset,
      grasp_rule: this.graspRule, manual: this.manual };
    plain[field]?.focus();
    return plain[field] !== undefined;
  }

  private mainRows(): HTMLElement {
    return el('div', { class: 'pf-main' },
      el('label', { for: 'pf-policy' }, 'Policy'), this.policy,
      el('label', { for: 'pf-criterion' }, 'Success criterion'), el('div', {}, this.criterion, this.criterionNote),
      el('label', { for: 'pf-preset' }, 'Preset'), el('div', {}, this.preset, this.presetNote),
      el('label', { for: 'pf-grasp-rule' }, 'Grasp rule'), this.graspRule,
      el('label', { for: 'pf-detector' }, 'Grasp detector'), el('div', {}, this.detector, this.detectorNote),
      el('label', { for: 'pf-seed' }, 'Episode seed'), this.seed,
      el('label', { for: 'pf-manual' }, 'Manual'),
      el('label', { class: 'pf-check' }, this.manual, el('span', { class: 'muted' }, 'wait for each step (step button)')));
  }

  private paramsHeader(): HTMLElement {
    const reset = el('button', { type: 'button', class: 'pf-reset', title: 'every parameter back to its default' }, 'defaults');
    reset.onclick = () => {
      for (const f of [...this.params, ...this.judge]) f.reset();
      this.onChange();
    };
    return el('div', { class: 'pf-params-head' }, el('h3', {}, 'Policy parameters'),
      el('span', { class: 'muted' }, 'only changed values are sent'), reset);
  }

  // Rebuilds the parameter rows for the chosen policy, keeping edited values of shared paths.
  private showPolicy(): void {
    const edited = new Map(this.params.filter((f) => f.changedValue() !== undefined).map((f) => [f.spec.path, f.rawValue()]));
    const specs = uniqueByPath(this.defaults.policies[this.policy.value]?.params ?? []);
    this.params = specs.map((s) => new ParamField(s, `param-${s.path}`));
    for (const f of this.params) {
      const raw = edited.get(f.spec.path);
      if (raw !== undefined) f.setRaw(raw);
    }
    const fixed = this.defaults.policies[this.policy.value]?.fixed ?? [];
    this.paramsBox.replaceChildren(...groupRows(this.params));
    if (fixed.length)
      this.paramsBox.append(el('div', { class: 'pf-hint muted', title: fixed.map((f) => `${f.path}: ${f.reason}`).join('\n') },
        `fixed: ${fixed.map((f) => f.path).join(', ')}`));
  }

  private showCriterionNote(): void {
    const c = this.defaults.criteria?.find((x) => x.name === this.criterion.value);
    this.criterionNote.textContent = c?.description ?? '';
  }

  // The server's default for episodes (robot: what serves a real robot), else the first listed.
  private defaultPreset(): string {
    const names = (this.defaults.presets ?? []).map((p) => p.name);
    const wanted = this.defaults.default_preset ?? 'robot';
    return names.length === 0 || names.includes(wanted) ? wanted : names[0];
  }

  private showPresetNote(): void {
    const p = this.defaults.presets?.find((x) => x.name === this.preset.value);
    this.presetNote.textContent = p?.description ?? '';
  }

  private showDetectorNote(): void {
    const d = this.defaults.detectors?.find((x) => x.name === this.detector.value);
    this.detectorNote.textContent = d?.description ?? '';
  }
}

// Rows under a heading per path prefix ("perception.stability"), top-level ones first.
function groupRows(fields: ParamField[]): HTMLElement[] {
  const groups = new Map<string, ParamField[]>();
  for (const f of fields) {
    const prefix = f.spec.path.includes('.') ? f.spec.path.slice(0, f.spec.path.lastIndexOf('.')) : '';
    if (!groups.has(prefix)) groups.set(prefix, []);
    groups.get(prefix)!.push(f);
  }
  const names = [...groups.keys()].sort((a, b) => (a === '' ? -1 : b === '' ? 1 : a.localeCompare(b)));
  return names.map((name) => el('div', { class: 'pf-group' },
    name ? el('div', { class: 'pf-group-name' }, name) : null, ...groups.get(name)!.map((f) => f.row)));
}

function uniqueByPath(specs: ParamSpec[]): ParamSpec[] {
  const seen = new Set<string>();
  return specs.filter((s) => !seen.has(s.path) && seen.add(s.path));
}

// The changed values as a nested object ({"perception": {"tsdf": {"resolution": 48}}}), or
// undefined when nothing changed; throws FormProblem for a value out of range.
function overridesOf(fields: ParamField[], what: 'params' | 'judge'): Record<string, unknown> | undefined {
  const out: Record<string, unknown> = {};
  let any = false;
  for (const f of fields) {
    const problem = f.problem();
    if (problem) {
      f.mark(problem);
      throw new FormProblem(`${what}.${f.spec.path}: ${problem}`, f.input);
    }
    const value = f.changedValue();
    if (value === undefined) continue;
    setPath(out, f.spec.path.split('.'), value);
    any = true;
  }
  return any ? out : undefined;
}

function setPath(target: Record<string, unknown>, keys: string[], value: unknown): void {
  let node = target;
  for (const key of keys.slice(0, -1)) node = (node[key] ??= {}) as Record<string, unknown>;
  node[keys[keys.length - 1]] = value;
}
