// Messages to the person at the page: every server error shows here, never only in the console.
import { ApiError } from './api';

const LIFETIME_MS = 12000;

function container(): HTMLElement {
  return document.getElementById('messages')!;
}

export function showMessage(text: string, kind: 'error' | 'info' = 'info'): void {
  const box = document.createElement('div');
  box.className = `message ${kind}`;
  box.dataset.testid = kind === 'error' ? 'error-message' : 'info-message';
  box.textContent = text;
  const close = document.createElement('button');
  close.textContent = '×';
  close.title = 'dismiss';
  close.onclick = () => box.remove();
  box.append(close);
  container().append(box);
  // Errors stay until dismissed or replaced by many newer ones; notes fade.
  if (kind === 'info') setTimeout(() => box.remove(), LIFETIME_MS);
  while (container().children.length > 5) container().firstElementChild!.remove();
}

export function describeError(err: unknown): string {
  if (err instanceof ApiError) {
    const field = err.field ? ` (field ${err.field})` : '';
    return `${err.status} ${err.code}: ${err.message}${field}`;
  }
  if (err instanceof Error) return err.message;
  return String(err);
}

export function showError(err: unknown, context?: string): void {
  showMessage(context ? `${context}: ${describeError(err)}` : describeError(err), 'error');
}
