// The run page (#/run?scene=<id>): choose a scene, see it from above and through the head
// camera, pick the target (an object, or a dragged box), choose the policy and its settings,
// and start an episode (POST /api/episodes), which opens #/episode/<id>.
import './run.css';
import { ApiError, api, type EpisodeRequest, type SceneRecord } from '../api';
import { el } from '../dom';
import type { Route, Unmount } from '../main';
import { showError, showMessage } from '../notify';
import type { SceneGeometry, Xyz } from '../scene_geometry';
import { live } from '../ws';
import { CameraPanel, type PickAnswer } from '../views/camera_panel';
import { FormProblem, PolicyForm, type Defaults } from '../views/policy_form';
import { SceneChooser } from '../views/run_scene_chooser';
import { TargetBar } from '../views/run_target_bar';
import { objectBox, requestTarget, type TargetChoice } from '../views/run_target';
import { RunTopView } from '../views/run_topview_panel';

class RunPage {
  private sceneId: string | null = null;
  private geometry: SceneGeometry | null = null;
  private choice: TargetChoice | null = null;
  private pickedPoint: Xyz | null = null;  // the camera pixel's surface point, drawn as a ring
  private form: PolicyForm | null = null;
  private opening = 0;                     // the latest scene request; older answers are dropped
  private alive = true;
  private readonly chooser: SceneChooser;
  private readonly topView: RunTopView;
  private readonly targetBar: TargetBar;
  private readonly camera: CameraPanel;
  private readonly formBox = el('div', { class: 'run-form' }, el('span', { class: 'muted' }, 'loading the policies…'));
  private readonly start = el('button', { class: 'primary run-start', 'data-testid': 'start-episode', type: 'button' }, 'Start episode');
  private readonly startNote = el('span', { class: 'muted run-start-note' });
  private readonly preview = el('pre', { class: 'run-preview' });
  private readonly unsubscribe: () => void;

  constructor(root: HTMLElement, route: Route) {
    this.chooser = new SceneChooser([], { load: (k, s) => void this.loadScene(k, s), open: (id) => void this.openScene(id) });
    this.topView = new RunTopView((c) => this.choose(c));
    this.targetBar = new TargetBar({ choose: (c) => this.choose(c), clear: () => this.choose(null) });
    this.camera = new CameraPanel((a) => this.picked(a));
    this.start.onclick = () => void this.startEpisode();
    root.append(this.layout());
    this.chooser.element.addEventListener('input', () => this.refresh());
    this.unsubscribe = live.onState((_state, reconnected) => {
      if (reconnected && this.sceneId) void this.openScene(this.sceneId, true);
    });
    void this.loadDefaults();
    const scene = route.query.get('scene');
    if (scene) void this.openScene(scene);
    this.refresh();
  }

  destroy(): void {
    this.alive = false;
    this.unsubscribe();
    this.topView.destroy();
    this.camera.destroy();
  }

  private layout(): HTMLElement {
    return el('div', { class: 'run' },
      el('section', { class: 'panel run-scene' }, this.chooser.element),
      el('div', { class: 'run-grid' },
        el('section', { class: 'panel run-top' }, el('h2', {}, 'From above'), this.topView.element, this.targetBar.element),
        el('section', { class: 'panel run-cams' },
          el('div', { class: 'run-head' }, el('h2', {}, 'Head camera'), this.camera.tools), this.camera.element),
        el('section', { class: 'panel run-policy' }, el('h2', {}, 'Policy'), this.formBox,
          el('div', { class: 'run-start-row' }, this.start, this.startNote),
          el('details', { class: 'run-preview-box' }, el('summary', {}, 'request'), this.preview))));
  }

  private async loadDefaults(): Promise<void> {
    try {
      const defaults = (await api.defaults()) as Defaults;
      if (!this.alive) return;
      this.form = new PolicyForm(defaults, () => this.refresh());
      this.formBox.replaceChildren(this.form.element);
    } catch (err) {
      showError(err, 'load the policies (GET /api/defaults)');
      const retry = el('button', { type: 'button' }, 'try again');
      retry.onclick = () => void this.loadDefaults();
      this.formBox.replaceChildren(el('span', { class: 'muted' }, 'the policies did not load '), retry);
    }
    this.refresh();
  }

  private async loadScene(kind: string, seed: number): Promise<void> {
    this.chooser.setBusy(true);
    try {
      const record = await api.createScene(kind, seed);
      if (this.alive) await this.openScene(record.id, false, record);
    } catch (err) {
      showError(err, `load a ${kind} scene with seed ${seed}`);
    } finally {
      this.chooser.setBusy(false);
    }
  }

  // Shows a scene: its record, then its geometry, then the camera pictures. keepChoice: a
  // refresh of the same scene (after a reconnect) keeps the chosen target.
  private async openScene(id: string, keepChoice = false, known?: SceneRecord): Promise<void> {
    const ticket = ++this.opening;
    let record: SceneRecord;
    try {
      record = known ?? (await api.scene(id));
    } catch (err) {
      if (ticket === this.opening) showError(err, `open scene ${id}`);
      return;
    }
    if (!this.alive || ticket !== this.opening) return;
    this.sceneId = record.id;
    history.replaceState(null, '', `#/run?scene=${encodeURIComponent(record.id)}`);
    this.chooser.showScene(record, 'loading its geometry…');
    if (!keepChoice) this.choose(null);
    const geometry = await this.fetchGeometry(record.id);
    if (!this.alive || ticket !== this.opening) return;
    this.geometry = geometry;
    this.topView.emptyText = geometry ? '' : 'no geometry for this scene (see the message)';
    this.chooser.showScene(record, geometry ? `${geometry.objects.length} objects, ${geometry.obstacles.length} obstacles` : 'no geometry');
    this.topView.setGeometry(geometry);
    this.targetBar.setGeometry(geometry);
    if (keepChoice) this.choose(this.rebind(this.choice));
    this.camera.show(record.id, geometry?.camera ?? null);
    this.refresh();
  }

  private async fetchGeometry(id: string): Promise<SceneGeometry | null> {
    try {
      return (await api.sceneGeometry(id)) as SceneGeometry;
    } catch (err) {
      showError(err, `the geometry of ${id} (the top view needs it)`);
      return null;
    }
  }

  // The same object in a freshly fetched geometry (a chosen object keeps its index).
  private rebind(c: TargetChoice | null): TargetChoice | null {
    if (c?.kind !== 'object') return c;
    const o = this.geometry?.objects.find((x) => x.index === c.object.index && x.id === c.object.id);
    return o ? { kind: 'object', object: o } : null;
  }

  private choose(c: TargetChoice | null, pickedPoint: Xyz | null = null): void {
    this.choice = c;
    this.pickedPoint = pickedPoint;
    this.topView.showChoice(c);
    this.targetBar.show(c);
    this.refresh();
  }

  private picked(a: PickAnswer): void {
    const point = a.point_m && a.point_m.length === 3 ? (a.point_m as Xyz) : null;
    if (a.object_index === null || a.object_index === undefined) {
      showMessage(`that pixel shows ${a.surface ? `the ${a.surface}` : 'nothing'}, not an object: click on an object`, 'info');
      return;
    }
    const o = this.geometry?.objects.find((x) => x.index === a.object_index);
    if (o) this.choose({ kind: 'object', object: o }, point);
    else if (point) this.choose({ kind: 'point', point_m: point, id: a.id }, point);
  }

  // What POST /api/episodes gets; throws FormProblem for a value the form will not send.
  private request(): EpisodeRequest {
    if (!this.form) throw new FormProblem('the policies have not loaded yet', this.start);
    const body: EpisodeRequest = this.sceneId
      ? { scene_id: this.sceneId, ...this.form.read() }
      : { scene: { kind: this.chooser.kindValue, seed: this.chooser.seedValue }, ...this.form.read() };
    if (this.choice) body.target = requestTarget(this.choice);
    return body;
  }

  private async startEpisode(): Promise<void> {
    let body: EpisodeRequest;
    try {
      body = this.request();
    } catch (err) {
      if (!(err instanceof FormProblem)) throw err;
      showError(err, 'not started');
      err.input.closest('details')?.setAttribute('open', '');
      err.input.focus();
      return;
    }
    this.start.disabled = true;
    try {
      const episode = await api.createEpisode(body);
      location.hash = `#/episode/${encodeURIComponent(episode.id)}`;
    } catch (err) {
      const loading = err instanceof ApiError && err.status === 503;
      showError(err, loading ? 'start episode: the server is still loading; try again in a moment' : 'start episode');
      if (err instanceof ApiError) this.form?.markServerError(err.field, err.message);
    } finally {
      this.start.disabled = false;
    }
  }

  // The derived parts: camera boxes, the start button's note, the request preview.
  private refresh(): void {
    const c = this.choice;
    const choiceBox = c && c.kind !== 'point' ? (c.kind === 'object' ? objectBox(c.object) : c.box) : null;
    this.camera.setOverlay({ sceneBox: this.geometry?.target_rough_box ?? null, choiceBox, point_m: this.pickedPoint });
    this.startNote.textContent = this.sceneId
      ? `on ${this.sceneId}${c ? '' : ", the scene's own target"}`
      : `no scene loaded: starts on a new ${this.chooser.kindValue} scene, seed ${this.chooser.seedValue}`;
    try {
      this.preview.textContent = `POST /api/episodes\n${JSON.stringify(this.request(), null, 1)}`;
    } catch (err) {
      this.preview.textContent = err instanceof Error ? err.message : String(err);
    }
  }
}

export function mount(root: HTMLElement, route: Route): Unmount {
  const page = new RunPage(root, route);
  return () => page.destroy();
}
