// What the sweep routes answer (server/src/sweep_manager.cpp, apps/src/sim_sweep_backend.cpp):
// the sweep's view and its results as format=json gives them. No schema covers these yet, so the
// shapes are written down here, once, and read through asSweepView / asSweepResults.

export type SweepStatus = 'queued' | 'running' | 'finished' | 'stopped' | 'error';

export interface SweepProgress {
  planned: number;
  skipped: number;   // stored by an earlier run of the same plan
  done: number;
  failed: number;
  completed: number; // skipped + done + failed
  fraction: number;
  rate_per_min: number;
  eta_s: number | null;  // unknown until an episode of this run has ended
  elapsed_s: number;
}

export interface SweepSpec {
  policies: string[];
  scene_kinds: string[];
  episodes: number;
  seed_start: number;
  criteria: string[];
  overrides: Record<string, unknown>[];
  threads: number;
  planned: number;
  cells: string[];
}

export interface SweepView {
  id: string;
  status: SweepStatus;
  spec: SweepSpec;
  progress: SweepProgress;
  error?: string;
}

export interface RateEstimate { count: number; percent: number; lo_percent: number; hi_percent: number }
export interface MeanStd { mean: number | null; std: number | null }

// One (scene kind, cell) of the results: a cell is a policy with its overrides and criterion.
export interface CellResult {
  scene_kind: string;
  cell: string;
  policy: string;
  overrides: Record<string, unknown>;
  n: number;
  success: RateEstimate;
  abort: RateEstimate;
  grasp_failure: RateEstimate;
  base_distance_m: MeanStd;
  views: MeanStd;
  plan_ms_per_step: number;
  wall_s_mean: number;
  outcomes: Record<string, number>;
}

export interface SweepResults { episodes: number; planned: number; cells: CellResult[] }

export const isActiveSweep = (status: string): boolean => status === 'queued' || status === 'running';

export const asSweepView = (json: Record<string, unknown>): SweepView => json as unknown as SweepView;
export const asSweepResults = (json: Record<string, unknown>): SweepResults => {
  const r = json as unknown as SweepResults;
  return { episodes: r.episodes ?? 0, planned: r.planned ?? 0, cells: Array.isArray(r.cells) ? r.cells : [] };
};

// "45 s", "3 min 20 s", "2 h 05 min": an ETA a person reads at a glance.
export function humanDuration(seconds: number | null | undefined): string {
  if (seconds === null || seconds === undefined || !Number.isFinite(seconds)) return '–';
  const s = Math.max(0, Math.round(seconds));
  if (s < 60) return `${s} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${String(s % 60).padStart(2, '0')} s`;
  const h = Math.floor(s / 3600);
  const min = Math.floor((s % 3600) / 60);
  return h < 48 ? `${h} h ${String(min).padStart(2, '0')} min` : `${Math.floor(h / 24)} d ${h % 24} h`;
}
