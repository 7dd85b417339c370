// The REST client: one function per route the page uses, every failure an ApiError carrying the
// server's {"error": {code, message, field}} (or a network failure, code "network"). With a token
// on the server, a 401 asks for it once (token_dialog.ts).
import type { EpisodeView } from './generated/episode_view';
import { accessToken, askToken } from './token_dialog';
import type { StepSnapshot } from './generated/step_snapshot';

export type { EpisodeView, StepSnapshot };

export class ApiError extends Error {
  constructor(readonly status: number, readonly code: string, message: string, readonly field?: string) {
    super(message);
  }
}

export { accessToken };

async function send(method: string, path: string, body: unknown, token: string | null): Promise<Response> {
  const headers: Record<string, string> = {};
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  try {
    return await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  } catch (err) {
    throw new ApiError(0, 'network', `the server did not answer ${method} ${path} (${(err as Error).message})`);
  }
}

// A 401 asks for the token (token_dialog.ts) and tries once more with what was entered.
async function request<T>(method: string, path: string, body?: unknown): Promise<T> {
  const token = accessToken();
  let response = await send(method, path, body, token);
  if (response.status === 401) {
    const entered = await askToken(token !== null);
    if (entered) response = await send(method, path, body, entered);
  }
  const text = await response.text();
  if (!response.ok) throw errorFrom(response.status, text, `${method} ${path}`);
  if (!text) return undefined as T;
  const type = response.headers.get('Content-Type') ?? '';
  return (type.includes('json') ? JSON.parse(text) : text) as T;
}

function errorFrom(status: number, text: string, what: string): ApiError {
  try {
    const e = JSON.parse(text).error;
    if (e && typeof e.message === 'string') return new ApiError(status, e.code ?? 'error', e.message, e.field);
  } catch {
    // not the API's error body: fall through
  }
  return new ApiError(status, 'http', `${what} answered ${status}${text ? `: ${text.slice(0, 200)}` : ''}`);
}

const q = (params: Record<string, string | number | undefined | null>): string => {
  const s = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) if (v !== undefined && v !== null && v !== '') s.set(k, String(v));
  const text = s.toString();
  return text ? `?${text}` : '';
};
const enc = encodeURIComponent;

export interface SceneRecord { id: string; kind: string; seed: number; scene: Record<string, unknown> }
export interface EpisodeList { total: number; offset: number; episodes: EpisodeView[] }
export interface TargetBox { min_m: [number, number, number]; max_m: [number, number, number] }
export interface EpisodeRequest {
  scene_id?: string;
  scene?: { kind: string; seed: number };
  policy: string;
  criterion?: string;
  preset?: string;  // GET /api/defaults: presets, default_preset
  grasp_rule?: string;
  baseline_arms?: string;
  exec_check?: boolean;
  seed?: number;
  manual?: boolean;
  params?: Record<string, unknown>;
  judge?: Record<string, unknown>;
  target?: TargetBox | { point_m: [number, number, number] };
}
export interface EpisodeFilter { status?: string; policy?: string; scene_kind?: string; outcome?: string; offset?: number; limit?: number }

export const api = {
  health: () => request<Record<string, unknown>>('GET', 'api/health'),
  defaults: () => request<Record<string, any>>('GET', 'api/defaults'),
  createScene: (kind: string, seed: number) => request<SceneRecord>('POST', 'api/scenes', { kind, seed }),
  scene: (id: string) => request<SceneRecord>('GET', `api/scenes/${enc(id)}`),
  sceneGeometry: (id: string) => request<Record<string, any>>('GET', `api/scenes/${enc(id)}/geometry`),
  scenePick: (id: string, u: number, v: number, w: number, h: number) =>
    request<{ object_index: number | null; id: string | null; point_m: number[] | null; is_target: boolean }>(
      'GET', `api/scenes/${enc(id)}/pick${q({ u, v, w, h })}`),
  sceneCameraUrl: (id: string, view: 'color' | 'depth', w: number, h: number) =>
    withToken(`api/scenes/${enc(id)}/camera/${view}.png${q({ w, h })}`),
  createEpisode: (body: EpisodeRequest) => request<EpisodeView>('POST', 'api/episodes', body),
  episodes: (filter: EpisodeFilter = {}) => request<EpisodeList>('GET', `api/episodes${q({ ...filter })}`),
  episode: (id: string) => request<EpisodeView>('GET', `api/episodes/${enc(id)}`),
  steps: (id: string) => request<StepSnapshot[]>('GET', `api/episodes/${enc(id)}/steps`),
  step: (id: string) => request<EpisodeView>('POST', `api/episodes/${enc(id)}/step`),
  stopEpisode: (id: string) => request<EpisodeView>('POST', `api/episodes/${enc(id)}/stop`),
  deleteEpisode: (id: string) => request<void>('DELETE', `api/episodes/${enc(id)}`),
  stopAll: () => request<Record<string, unknown>>('POST', 'api/stop'),
  surface: (id: string, step: number) =>
    request<{ step: number; voxel_size_m: number; vertices_m: number[]; normals: number[]; triangles: number[] }>(
      'GET', `api/episodes/${enc(id)}/surface.json${q({ step })}`),
  renderUrl: (id: string, view: string, step: number, w: number, h: number) =>
    withToken(`api/episodes/${enc(id)}/render/${enc(view)}.png${q({ step, w, h })}`),
  createSweep: (spec: Record<string, unknown>) => request<Record<string, any>>('POST', 'api/sweeps', spec),
  sweeps: () => request<Record<string, any>>('GET', 'api/sweeps'),
  sweep: (id: string) => request<Record<string, any>>('GET', `api/sweeps/${enc(id)}`),
  sweepResults: (id: string) => request<Record<string, any>>('GET', `api/sweeps/${enc(id)}/results?format=json`),
  sweepResultsUrl: (id: string, format: 'csv' | 'episodes.csv' | 'md') =>
    withToken(`api/sweeps/${enc(id)}/results${q({ format })}`),
  stopSweep: (id: string) => request<Record<string, any>>('POST', `api/sweeps/${enc(id)}/stop`),
};

// Images and downloads are plain URLs (an <img> cannot send a header): the token rides along.
export function withToken(url: string): string {
  const token = accessToken();
  if (!token) return url;
  return `${url}${url.includes('?') ? '&' : '?'}access_token=${enc(token)}`;
}
