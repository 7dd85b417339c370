// One ranged parameter from GET /api/defaults as a form row: the input (a number with its bounds,
// a checkbox for a boolean, a select for a choice), its unit and range beside it, and the
// problem when the value is out of range. Only a value that differs from the default is sent.
import { el } from '../dom';

export interface ParamSpec {
  path: string;
  type: 'number' | 'integer' | 'boolean' | 'string';
  default: unknown;
  description?: string;
  unit?: string;
  min?: number;
  max?: number;
  min_exclusive?: boolean;
  max_exclusive?: boolean;
  enum?: string[];
}

type Input = HTMLInputElement | HTMLSelectElement;

export class ParamField {
  readonly row: HTMLElement;
  readonly input: Input;
  private readonly note: HTMLElement;
  private readonly rangeText: string;

  constructor(readonly spec: ParamSpec, testid: string) {
    this.input = makeInput(spec);
    this.input.dataset.testid = testid;
    this.input.id = `pf-${testid}`;
    this.input.classList.add('pf-input');
    this.rangeText = rangeOf(spec);
    this.note = el('span', { class: 'pf-note muted' }, this.rangeText);
    const name = spec.path.split('.').pop()!;
    const title = `${spec.path}${spec.description ? `: ${spec.description}` : ''} (default ${String(spec.default)})`;
    this.row = el('div', { class: 'pf-row', title },
      el('label', { for: this.input.id, class: 'pf-name' }, name), this.input, this.note);
    this.input.addEventListener('input', () => this.mark(this.problem()));
    this.input.addEventListener('change', () => this.mark(this.problem()));
  }

  // What is sent: undefined when the input holds the default (or is empty).
  changedValue(): unknown {
    const value = this.value();
    return value === undefined || value === this.spec.default ? undefined : value;
  }

  // A sentence naming the problem, or null when the input is fine.
  problem(): string | null {
    const { spec } = this;
    if (spec.type !== 'number' && spec.type !== 'integer') return null;
    const text = (this.input as HTMLInputElement).value.trim();
    if (text === '') return null;
    const x = Number(text);
    if (!Number.isFinite(x)) return 'not a number';
    if (spec.type === 'integer' && !Number.isInteger(x)) return 'must be a whole number';
    const low = spec.min !== undefined && (spec.min_exclusive ? x <= spec.min : x < spec.min);
    const high = spec.max !== undefined && (spec.max_exclusive ? x >= spec.max : x > spec.max);
    return low || high ? `must be in ${this.rangeText}` : null;
  }

  // Shows a problem (the page's check or the server's answer) beside the input; null clears it.
  mark(problem: string | null): void {
    this.row.classList.toggle('pf-bad', problem !== null);
    this.input.setAttribute('aria-invalid', String(problem !== null));
    this.note.textContent = problem ?? this.rangeText;
  }

  rawValue(): string {
    return this.input instanceof HTMLInputElement && this.input.type === 'checkbox' ? String(this.input.checked) : this.input.value;
  }

  setRaw(raw: string): void {
    if (this.input instanceof HTMLInputElement && this.input.type === 'checkbox') this.input.checked = raw === 'true';
    else this.input.value = raw;
    this.mark(this.problem());
  }

  reset(): void {
    this.setRaw(String(this.spec.default));
  }

  private value(): unknown {
    const { spec, input } = this;
    if (spec.type === 'boolean') return (input as HTMLInputElement).checked;
    if (spec.type === 'string') return input.value;
    const text = input.value.trim();
    return text === '' ? undefined : Number(text);
  }
}

function makeInput(spec: ParamSpec): Input {
  if (spec.type === 'boolean') {
    const box = el('input', { type: 'checkbox' });
    box.checked = spec.default === true;
    return box;
  }
  if (spec.enum) {
    const select = el('select', {}, ...spec.enum.map((v) => el('option', { value: v }, v)));
    select.value = String(spec.default);
    return select;
  }
  if (spec.type === 'string') return el('input', { type: 'text', value: String(spec.default ?? '') });
  const input = el('input', { type: 'number', step: stepOf(spec), inputmode: spec.type === 'integer' ? 'numeric' : 'decimal' });
  if (spec.min !== undefined && !spec.min_exclusive) input.min = String(spec.min);
  if (spec.max !== undefined && !spec.max_exclusive) input.max = String(spec.max);
  input.value = String(spec.default);
  return input;
}

// The arrow keys' step: 1 for whole numbers, else a round tenth of the default's size.
function stepOf(spec: ParamSpec): string {
  if (spec.type === 'integer') return '1';
  const size = Math.abs(Number(spec.default)) || Math.abs(spec.max ?? 1) || 1;
  return String(10 ** (Math.floor(Math.log10(size)) - 1));
}

// "[1, 1000] views", "(0, 1)", "≥ 0 m", "> 0 N", or just the unit.
export function rangeOf(spec: ParamSpec): string {
  const unit = spec.unit ? ` ${spec.unit}` : '';
  const n = (x: number) => String(Number(x.toPrecision(4)));
  const { min, max } = spec;
  if (min !== undefined && max !== undefined)
    return `${spec.min_exclusive ? '(' : '['}${n(min)}, ${n(max)}${spec.max_exclusive ? ')' : ']'}${unit}`;
  if (min !== undefined) return `${spec.min_exclusive ? '>' : '≥'} ${n(min)}${unit}`;
  if (max !== undefined) return `${spec.max_exclusive ? '<' : '≤'} ${n(max)}${unit}`;
  return unit.trim();
}
