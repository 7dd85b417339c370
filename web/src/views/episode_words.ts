// The episode's state in words: what a step decided, why the episode ended.
import type { EpisodeView, StepSnapshot } from '../api';
import { fmt } from '../dom';

const ACTIVE = new Set(['queued', 'running', 'paused']);
export const isActive = (status: string | undefined): boolean => ACTIVE.has(status ?? '');

const ABORT_WORDS: Record<string, string> = {
  ViewBudget: 'the view budget ran out without an executable grasp',
  NoPath: 'no candidate goal could be reached',
  NoGraspInReach: 'no grasp within reach of the target',
  LowInformationGain: 'the best view gained too little information',
  None: 'no reason given',
};

// "Move to (x, y)", "Grasp: quality 0.99, width 3.9 cm", "Abort: ViewBudget (...)".
export function decisionText(s: StepSnapshot | undefined): string {
  if (!s) return 'no step yet';
  const d = s.decision;
  if (d.kind === 'Abort') {
    const reason = d.abort_reason ?? 'None';
    return `Abort: ${reason} (${ABORT_WORDS[reason] ?? reason})`;
  }
  if (d.kind === 'Grasp') {
    const g = d.grasp;
    const what = g ? `quality ${fmt(g.quality, 3)}, width ${fmt(g.width_m * 100, 1)} cm` : 'no grasp given';
    return `Grasp: ${what}${d.grasp_index !== undefined ? ` (grasp ${d.grasp_index} of ${s.grasps.length})` : ''}`;
  }
  const n = d.next_base;
  return `Move to (${fmt(n.x_m, 2)}, ${fmt(n.y_m, 2)}) m, yaw ${fmt(n.yaw_rad, 2)} rad` +
    `${s.chosen_path >= 0 ? ` along τ* (path ${s.chosen_path} of ${s.paths.length})` : ''}; mode ${s.mode}`;
}

const OUTCOME_WORDS: Record<string, string> = {
  success: 'succeeded', abort: 'aborted', slipped: 'grasp failed (slipped)', collided: 'grasp failed (collided)',
  missed: 'grasp failed (missed)', no_ik: 'grasp failed (no IK)', no_arm_plan: 'grasp failed (no arm plan)',
};

// Why the episode ended, or what it is doing.
export function outcomeReason(view: EpisodeView | null, stepsShown: number): string {
  if (!view) return 'loading';
  const r: Partial<EpisodeView['result']> = view.result ?? {};
  switch (view.status) {
    case 'queued': return 'queued: waiting for a worker';
    case 'running': return `running: ${stepsShown} steps so far`;
    case 'paused': return `paused (manual): ${stepsShown} steps so far; press Step for the next`;
    case 'error': return `error: ${view.error ?? 'the episode failed'}`;
  }
  const outcome = r.outcome ? OUTCOME_WORDS[r.outcome] ?? r.outcome : 'ended';
  const detail = r.detail ? `: ${r.detail}` : '';
  return `${view.status === 'stopped' ? 'stopped by a person; ' : ''}${outcome}${detail}`;
}
