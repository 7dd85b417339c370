// The run page's target line: what is chosen (data-testid target-label: the object's id, "box",
// or empty for the scene's own target), what the server will make of it, a list of the objects
// for choosing by keyboard, and Clear.
import { el, fmt } from '../dom';
import type { SceneGeometry } from '../scene_geometry';
import { judgedBy, objectBox, targetLabel, type TargetChoice } from './run_target';

export class TargetBar {
  readonly element: HTMLElement;
  private readonly label: HTMLElement;
  private readonly note: HTMLElement;
  private readonly objects: HTMLSelectElement;
  private readonly clear: HTMLButtonElement;
  private geometry: SceneGeometry | null = null;
  private choice: TargetChoice | null = null;

  constructor(handlers: { choose(choice: TargetChoice): void; clear(): void }) {
    this.label = el('strong', { 'data-testid': 'target-label', class: 'run-target-label' });
    this.note = el('span', { class: 'run-target-note muted' });
    this.objects = el('select', { id: 'run-target-object', 'aria-label': 'choose the target object' });
    this.objects.onchange = () => {
      const o = this.geometry?.objects.find((x) => String(x.index) === this.objects.value);
      if (o) handlers.choose({ kind: 'object', object: o });
      else handlers.clear();
    };
    this.clear = el('button', { type: 'button', title: "back to the scene's own target" }, 'Clear');
    this.clear.onclick = () => handlers.clear();
    this.element = el('div', { class: 'run-target' },
      el('span', {}, 'Target:'), this.label, this.note,
      el('span', { class: 'run-target-tools' }, this.objects, this.clear));
    this.show(null);
  }

  setGeometry(g: SceneGeometry | null): void {
    this.geometry = g;
    const objects = g?.objects ?? [];
    this.objects.replaceChildren(el('option', { value: '' }, "the scene's target"),
      el('option', { value: 'box', disabled: true, hidden: true }, 'a dragged box'),
      ...objects.map((o) => el('option', { value: String(o.index) }, `${o.id}${o.is_target ? ' (scene target)' : ''}`)));
    this.objects.disabled = objects.length === 0;
    this.show(this.choice);
  }

  show(choice: TargetChoice | null): void {
    this.choice = choice;
    this.label.textContent = targetLabel(choice);
    this.note.textContent = this.describe(choice);
    this.objects.value = choice?.kind === 'object' ? String(choice.object.index) : choice?.kind === 'box' ? 'box' : '';
    this.clear.disabled = choice === null;
  }

  private describe(choice: TargetChoice | null): string {
    const g = this.geometry;
    if (!choice) {
      const own = g?.objects.find((o) => o.is_target);
      return own ? `none chosen: the scene's own, ${own.id} (orange, dashed box)` : "none chosen: the scene's own target";
    }
    if (choice.kind === 'point') return `the object at (${choice.point_m.map((v) => fmt(v)).join(', ')}) m`;
    if (choice.kind === 'box') {
      const size = `${fmt(choice.box.max_m[0] - choice.box.min_m[0])} × ${fmt(choice.box.max_m[1] - choice.box.min_m[1])} m`;
      return choice.judged ? `${size}: selects ${choice.judged.id}` : `${size}: covers no object (the server will refuse it)`;
    }
    const judged = g ? judgedBy(g, objectBox(choice.object)) : choice.object;
    if (judged && judged.index !== choice.object.index) return `its box also holds ${judged.id}: the server takes ${judged.id}`;
    return choice.object.is_target ? "(also the scene's own target)" : '';
  }
}
