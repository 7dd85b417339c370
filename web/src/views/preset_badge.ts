// The preset an episode ran with, as a small badge beside its policy: "robot" (the server's
// default for episodes) or "reference" (the authors' experiment). The spec is what ran; the
// labels say what was asked, for a view whose record has no spec yet.
import type { EpisodeView } from '../api';
import { el } from '../dom';
import './preset_badge.css';

// Empty for an episode stored before presets.
export function presetOf(view: EpisodeView): string {
  return view.result?.spec?.preset ?? view.labels?.preset ?? '';
}

export function presetBadge(preset: string, testid = 'episode-preset'): HTMLElement {
  return el('span', { class: 'preset-badge', 'data-preset': preset, 'data-testid': testid, title: 'the episode\'s preset', hidden: !preset }, preset);
}
