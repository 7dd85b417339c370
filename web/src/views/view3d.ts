// The 3D view of an episode (three.js, world frame, z up): the true scene, and per step the TSDF
// surface, the robot and its head camera, the candidate paths, views and grasps, over a floor grid
// with the world axes. Orbit with the mouse; the camera the user chose survives every setStep.
// By default it renders every animation frame while on screen; with { continuous: false } it
// draws only frames in which something changed (a step, the camera, the size) and runs no frame
// loop in between: on software WebGL a continuously drawn frame costs the GPU process about a
// core, which the rest of the page lacks. Either way it stops when the canvas leaves the screen
// or the view is disposed. Each frame drawn feeds the probes: recordFrame (its timestamp) and
// recordView3dRender (main-thread ms of the setStep calls since the last frame plus the render).
import {
  AxesHelper, Box3, Color, LineSegments, PerspectiveCamera, Scene,
  Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { recordFrame, recordView3dRender } from '../probes';
import type { SceneGeometry } from '../scene_geometry';
import type { StepSnapshot } from '../generated/step_snapshot';
import { disposeGrid, floorGrid } from './view3d_grid';
import { SceneModel } from './view3d_scene';
import { StepModel } from './view3d_step';
import type { Surface } from './view3d_step';
import './view3d.css';

export type { Surface } from './view3d_step';

const BACKGROUND = 0xf4f4f0;
const FOV_DEG = 50;
const ELEVATION_RAD = 0.8;    // the first view looks down at about 46 degrees
const FRAME_MARGIN = 1.6;     // the framed region fills about 1 / FRAME_MARGIN of the view
const GRID = { size_m: 10, cell_m: 0.5, segment_m: 1, major_every: 2 };

export interface View3DOptions {
  continuous?: boolean;  // default true: draw every animation frame; false: only changed ones
}

export class View3D {
  private readonly container: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(FOV_DEG, 1, 0.02, 60);
  private readonly controls: OrbitControls;
  private readonly grid: LineSegments;
  private readonly axes = new AxesHelper(0.5);
  private readonly step = new StepModel();
  private sceneModel: SceneModel | null = null;
  private framed = false;  // the camera was placed once; from then on it is the user's
  private framedScene = '';  // which scene the camera was placed for (a new scene frames anew)
  private raf = 0;
  private readonly continuous: boolean;
  private dirty = true;  // something changed since the last frame drawn
  private updateMs = 0;  // setStep time since the last frame drawn (the probe adds it to the render's)
  // How long the last frame drawn held the page up: from its render to the start of the next
  // frame. Without GPU compositing the page's commit reads the canvas back and so waits for the
  // GPU process to finish the frame; on software WebGL that is tens to hundreds of ms.
  lastFrameHoldMs = 0;
  private onScreen = true;
  private disposed = false;
  private readonly resizeObserver: ResizeObserver;
  private readonly intersectionObserver: IntersectionObserver;

  constructor(container: HTMLElement, options: View3DOptions = {}) {
    this.container = container;
    this.continuous = options.continuous ?? true;
    this.canvas = document.createElement('canvas');
    this.canvas.className = 'view3d-canvas';
    const gl = this.canvas.getContext('webgl2', { antialias: false, alpha: false, powerPreference: 'high-performance' });
    if (!gl) throw new Error('WebGL is unavailable in this browser (no WebGL 2 context): the 3D view is off, the 2D views work');
    try {
      this.renderer = new WebGLRenderer({ canvas: this.canvas, context: gl, antialias: false });
    } catch (err) {
      throw new Error(`WebGL is unavailable: ${err instanceof Error ? err.message : String(err)}`);
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.classList.add('view3d-host');
    container.append(this.canvas);

    this.scene.background = new Color(BACKGROUND);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(-2, -2, 2);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.15;
    this.controls.maxPolarAngle = Math.PI / 2 - 0.02;  // stay above the floor
    this.controls.addEventListener('change', this.changed);  // a drag, a zoom, damping going on

    this.grid = floorGrid(GRID);
    this.axes.position.z = 0.002;
    // No lights: every mesh has its diffuse light baked into vertex colours (view3d_shading.ts).
    this.scene.add(this.grid, this.axes, this.step.group);

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.intersectionObserver = new IntersectionObserver((entries) => {
      this.onScreen = entries[entries.length - 1]?.isIntersecting ?? true;
      if (this.onScreen) this.start();
    });
    this.intersectionObserver.observe(this.canvas);
    this.resize();
    this.warmUp();
    this.start();
  }

  // The true scene; a scene other than the last frames its table and target box (the same scene
  // again, as after a reconnect, keeps the user's camera).
  setScene(geometry: SceneGeometry | null): void {
    this.sceneModel?.dispose();
    this.sceneModel = null;
    if (!geometry) return;
    this.sceneModel = new SceneModel(geometry);
    this.scene.add(this.sceneModel.group);
    this.changed();
    this.step.setIntrinsics(geometry.camera.intrinsics);
    // Centred between the robot's start and the target: where an episode moves.
    const t = geometry.target_rough_box;
    this.grid.position.set(Math.round((geometry.robot_start.x_m + (t.min_m[0] + t.max_m[0]) / 2) / 2),
      Math.round((geometry.robot_start.y_m + (t.min_m[1] + t.max_m[1]) / 2) / 2), 0);
    const key = JSON.stringify([geometry.table, geometry.target_rough_box, geometry.robot_start]);
    if (key !== this.framedScene) this.frameScene(geometry);
    this.framedScene = key;
    this.warmUp();
  }

  // One step replaces the last; surface null keeps the last surface shown.
  setStep(snapshot: StepSnapshot, surface: Surface | null): void {
    const t0 = performance.now();
    this.step.update(snapshot, surface);
    if (!this.framed) this.frameStep(snapshot);
    this.updateMs += performance.now() - t0;
    this.changed();
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stop();
    this.resizeObserver.disconnect();
    this.intersectionObserver.disconnect();
    this.controls.dispose();
    this.sceneModel?.dispose();
    this.step.dispose();
    disposeGrid(this.grid);
    this.axes.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
    this.canvas.remove();
    this.container.classList.remove('view3d-host');
  }

  private warmUp(): void {
    this.step.warmUp(() => this.renderer.render(this.scene, this.camera));
  }

  private start(): void {
    this.dirty = true;
    this.requestFrame();
  }

  private requestFrame(): void {
    if (this.raf || this.disposed) return;
    this.raf = requestAnimationFrame(this.tick);
  }

  private stop(): void {
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = 0;
  }

  private drawable(): boolean {
    return !this.disposed && this.onScreen && this.canvas.isConnected;
  }

  // Off screen or detached: no frame and no loop (the intersection observer starts it again).
  private readonly tick = (timestampMs: number): void => {
    this.raf = 0;
    if (!this.drawable()) return;
    this.controls.update();  // damping moves the camera on after the pointer stops ('change' asks for the next frame)
    if (this.continuous || this.dirty) this.render(timestampMs);
    if (this.continuous) this.requestFrame();
  };

  private render(timestampMs: number): void {
    const t0 = performance.now();
    this.renderer.render(this.scene, this.camera);
    recordView3dRender(this.updateMs + performance.now() - t0);
    requestAnimationFrame((next) => { this.lastFrameHoldMs = Math.max(0, next - t0); });
    recordFrame(timestampMs);
    this.updateMs = 0;
    this.dirty = false;
  }

  private readonly changed = (): void => {
    this.dirty = true;
    this.requestFrame();
  };

  private resize(): void {
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.changed();
  }

  private frameScene(g: SceneGeometry): void {
    const box = new Box3(new Vector3(...g.target_rough_box.min_m), new Vector3(...g.target_rough_box.max_m));
    for (const [x, y] of g.table.footprint_m) box.expandByPoint(new Vector3(x, y, g.table.top_z_m));
    const from = new Vector3(g.robot_start.x_m, g.robot_start.y_m, 0);
    this.frame3(box, from);
  }

  // No scene: the robot and where it looks.
  private frameStep(s: StepSnapshot): void {
    const look = s.decision.look_at_m;
    const at = new Vector3(look[0], look[1], look[2]);
    const box = new Box3(at.clone(), at.clone()).expandByScalar(0.4);
    this.frame3(box, new Vector3(s.base.x_m, s.base.y_m, 0));
  }

  // Looks at the box's centre from the side `from` lies on, far enough for the box to fit.
  private frame3(box: Box3, from: Vector3): void {
    const centre = box.getCenter(new Vector3());
    const radius = Math.max(0.4, box.getSize(new Vector3()).length() / 2);
    const distance = (radius / Math.sin((FOV_DEG * Math.PI) / 360)) * FRAME_MARGIN;
    const dir = new Vector3(from.x - centre.x, from.y - centre.y, 0);
    if (dir.lengthSq() < 1e-9) dir.set(-1, -1, 0);
    dir.normalize().multiplyScalar(Math.cos(ELEVATION_RAD));
    dir.z = Math.sin(ELEVATION_RAD);
    this.camera.position.copy(centre).addScaledVector(dir, distance);
    this.controls.target.copy(centre);
    this.controls.update();
    this.framed = true;
  }
}
