// The head camera's view of a scene before any episode: the colour picture and the depth picture
// (GET /api/scenes/{id}/camera/{color|depth}.png), with the target boxes drawn over them. A
// click asks the server what that pixel shows (GET /api/scenes/{id}/pick) and reports it.
import './camera_panel.css';
import { ApiError, api } from '../api';
import { el } from '../dom';
import { showError, showMessage } from '../notify';
import type { TargetBox } from '../api';
import type { Xyz } from '../scene_geometry';
import { BOX_EDGES, boxCorners, projectToFraction, type Camera } from './run_camera_projection';

export interface PickAnswer {
  object_index: number | null; id: string | null; point_m: number[] | null; is_target: boolean; surface?: string | null;
}
export interface CameraOverlay { sceneBox: TargetBox | null; choiceBox: TargetBox | null; point_m: Xyz | null }

type View = 'color' | 'depth';
const PICTURE_WIDTH_PX = 640;
const ZOOMS = [2, 3, 1];         // the zoom button cycles through these; the first is the start
const DEFAULT_ASPECT = 4 / 3;
const RETRY_MS = 2000;          // while the server answers 503 (still loading, or busy)
const MAX_RETRIES = 15;
const SVG_NS = 'http://www.w3.org/2000/svg';

interface Picture {
  view: View; img: HTMLImageElement; svg: SVGSVGElement; frame: HTMLElement; zoomer: HTMLElement; retries: number; timer?: number;
}

export class CameraPanel {
  readonly element: HTMLElement;
  readonly tools: HTMLElement;  // the zoom button, for the panel's heading
  private readonly pictures: Picture[];
  private sceneId: string | null = null;
  private camera: Camera | null = null;
  private size: [number, number] = [PICTURE_WIDTH_PX, Math.round(PICTURE_WIDTH_PX / DEFAULT_ASPECT)];
  private overlay: CameraOverlay = { sceneBox: null, choiceBox: null, point_m: null };
  private picking = false;
  private zoom = ZOOMS[0];
  private readonly zoomButton: HTMLButtonElement;

  constructor(private readonly onPick: (answer: PickAnswer) => void) {
    this.pictures = (['color', 'depth'] as View[]).map((view) => this.makePicture(view));
    this.zoomButton = el('button', { type: 'button', class: 'cp-zoom-button', title: 'magnify around the target (clicks still pick)' });
    this.zoomButton.onclick = () => {
      this.zoom = ZOOMS[(ZOOMS.indexOf(this.zoom) + 1) % ZOOMS.length];
      this.applyZoom();
    };
    this.tools = el('span', { class: 'cp-tools' }, this.zoomButton);
    this.element = el('div', { class: 'cp-panel' },
      ...this.pictures.map((p) => el('figure', { class: 'cp-figure' }, p.frame,
        el('figcaption', { class: 'muted' }, p.view === 'color'
          ? 'head camera (the first view): click an object to choose it'
          : 'depth from the same camera (colour-mapped); click works here too'))));
  }

  // A scene to show (null: none); camera is its geometry's head camera when known (the boxes
  // are drawn only then).
  show(sceneId: string | null, camera: Camera | null): void {
    this.sceneId = sceneId;
    this.camera = camera;
    const k = camera?.intrinsics;
    const aspect = k && k.width_px > 0 && k.height_px > 0 ? k.width_px / k.height_px : DEFAULT_ASPECT;
    this.size = [PICTURE_WIDTH_PX, Math.round(PICTURE_WIDTH_PX / aspect)];
    for (const p of this.pictures) this.load(p);
    this.drawOverlay();
  }

  setOverlay(overlay: CameraOverlay): void {
    this.overlay = overlay;
    this.drawOverlay();
  }

  destroy(): void {
    for (const p of this.pictures) window.clearTimeout(p.timer);
  }

  private makePicture(view: View): Picture {
    const img = el('img', { 'data-testid': `camera-${view}`, alt: `head camera ${view} picture`, class: 'cp-img' });
    const svg = document.createElementNS(SVG_NS, 'svg');
    svg.classList.add('cp-overlay');
    const zoomer = el('div', { class: 'cp-zoom' }, img);
    zoomer.append(svg);
    const frame = el('div', { class: 'cp-frame empty' }, zoomer);
    const picture: Picture = { view, img, svg, frame, zoomer, retries: 0 };
    img.addEventListener('load', () => frame.classList.remove('loading', 'empty', 'failed'));
    img.addEventListener('error', () => void this.loadFailed(picture));
    img.addEventListener('click', (e) => void this.pick(picture, e));
    return picture;
  }

  private load(p: Picture): void {
    window.clearTimeout(p.timer);
    p.retries = 0;
    const [w, h] = this.size;
    p.frame.style.aspectRatio = `${w} / ${h}`;
    p.svg.setAttribute('viewBox', `0 0 ${w} ${h}`);
    if (!this.sceneId) {
      p.img.removeAttribute('src');
      p.frame.className = 'cp-frame empty';
      return;
    }
    p.frame.className = 'cp-frame loading';
    p.img.src = api.sceneCameraUrl(this.sceneId, p.view, w, h);
  }

  // An <img> cannot read the error: ask again with fetch for the server's message.
  private async loadFailed(p: Picture): Promise<void> {
    const url = p.img.getAttribute('src');
    if (!url || !this.sceneId) return;
    let error: ApiError;
    try {
      const response = await fetch(url);
      if (response.ok && p.retries < MAX_RETRIES) return this.retry(p, url);
      error = await apiErrorOf(response);
    } catch (err) {
      error = new ApiError(0, 'network', `the server did not answer (${(err as Error).message})`);
    }
    if (url !== p.img.getAttribute('src')) return;  // another scene meanwhile
    if (error.status === 503 && p.retries < MAX_RETRIES) {
      if (p.retries === 0) showMessage(`camera ${p.view}: ${error.message}; trying again`, 'info');
      return this.retry(p, url);
    }
    p.frame.className = 'cp-frame failed';
    showError(error, `camera ${p.view} picture`);
  }

  private retry(p: Picture, url: string): void {
    p.retries++;
    p.timer = window.setTimeout(() => {
      if (p.img.getAttribute('src') === url) p.img.src = `${url}${url.includes('?') ? '&' : '?'}retry=${p.retries}`;
    }, RETRY_MS);
  }

  // The clicked pixel in the picture's own pixels (natural size vs the size shown).
  private async pick(p: Picture, e: MouseEvent): Promise<void> {
    const { img } = p;
    if (!this.sceneId || this.picking || !img.naturalWidth || !img.naturalHeight) return;
    const r = img.getBoundingClientRect();
    const clamp = (x: number, n: number) => Math.min(n - 1, Math.max(0, Math.floor(x)));
    const u = clamp(((e.clientX - r.left) / r.width) * img.naturalWidth, img.naturalWidth);
    const v = clamp(((e.clientY - r.top) / r.height) * img.naturalHeight, img.naturalHeight);
    this.picking = true;
    try {
      this.onPick(await api.scenePick(this.sceneId, u, v, img.naturalWidth, img.naturalHeight));
    } catch (err) {
      showError(err, 'pick in the camera picture');
    } finally {
      this.picking = false;
    }
  }

  // Magnifies around the projected centre of the scene's rough box (the head looks at it).
  private applyZoom(): void {
    const box = this.overlay.sceneBox;
    const centre = box ? (box.min_m.map((v, i) => (v + box.max_m[i]) / 2) as Xyz) : null;
    const f = centre && this.camera ? projectToFraction(this.camera, centre) : null;
    const [ox, oy] = f ? f.map((x) => Math.min(1, Math.max(0, x)) * 100) : [50, 50];
    for (const p of this.pictures) {
      p.zoomer.style.transformOrigin = `${ox.toFixed(1)}% ${oy.toFixed(1)}%`;
      p.zoomer.style.transform = this.zoom === 1 ? '' : `scale(${this.zoom})`;
    }
    this.zoomButton.textContent = `zoom ×${this.zoom}`;
  }

  private drawOverlay(): void {
    this.applyZoom();
    for (const p of this.pictures) {
      p.svg.replaceChildren();
      if (!this.camera) continue;
      const { sceneBox, choiceBox, point_m } = this.overlay;
      if (sceneBox) this.drawBox(p.svg, sceneBox, choiceBox ? 'cp-replaced-box' : 'cp-scene-box');
      if (choiceBox) this.drawBox(p.svg, choiceBox, 'cp-choice-box');
      if (point_m) this.drawPoint(p.svg, point_m);
    }
  }

  private drawBox(svg: SVGSVGElement, box: TargetBox, cls: string): void {
    const corners = boxCorners(box.min_m, box.max_m).map((c) => this.toPicture(c));
    if (corners.some((c) => c === null)) return;
    for (const [a, b] of BOX_EDGES) {
      const line = document.createElementNS(SVG_NS, 'line');
      const [x1, y1] = corners[a]!;
      const [x2, y2] = corners[b]!;
      Object.entries({ x1, y1, x2, y2 }).forEach(([k, v]) => line.setAttribute(k, v.toFixed(1)));
      line.classList.add(cls);
      svg.append(line);
    }
  }

  private drawPoint(svg: SVGSVGElement, point: Xyz): void {
    const c = this.toPicture(point);
    if (!c) return;
    const circle = document.createElementNS(SVG_NS, 'circle');
    circle.setAttribute('cx', c[0].toFixed(1));
    circle.setAttribute('cy', c[1].toFixed(1));
    circle.setAttribute('r', '6');
    circle.classList.add('cp-point');
    svg.append(circle);
  }

  private toPicture(p: Xyz): [number, number] | null {
    const f = this.camera ? projectToFraction(this.camera, p) : null;
    return f ? [f[0] * this.size[0], f[1] * this.size[1]] : null;
  }
}

async function apiErrorOf(response: Response): Promise<ApiError> {
  const text = await response.text();
  try {
    const e = JSON.parse(text).error;
    if (e && typeof e.message === 'string') return new ApiError(response.status, e.code ?? 'error', e.message, e.field);
  } catch {
    // not the API's error body
  }
  return new ApiError(response.status, 'http', `answered ${response.status}${text ? `: ${text.slice(0, 200)}` : ''}`);
}
