// The server's token, asked for once: when a request is refused with 401 the page shows a small
// dialog, and what is entered stays in sessionStorage for the tab's life (not on disk). fetch
// sends it as "Authorization: Bearer <token>"; what cannot send a header (an <img>, a download
// link, the WebSocket) carries it as ?access_token=<token>. A token given once as ?token=T in the
// page's URL is kept the same way.
import './token_dialog.css';
import { el } from './dom';

const TOKEN_KEY = 'apm-token';
let asking: Promise<string | null> | null = null;

export function accessToken(): string | null {
  const fromUrl = new URLSearchParams(location.search).get('token');
  if (fromUrl) sessionStorage.setItem(TOKEN_KEY, fromUrl);
  return sessionStorage.getItem(TOKEN_KEY);
}

// The token entered, or null when the dialog was cancelled; one dialog however many ask.
export function askToken(refused: boolean): Promise<string | null> {
  asking ??= showDialog(refused).finally(() => {
    asking = null;
  });
  return asking;
}

function showDialog(refused: boolean): Promise<string | null> {
  return new Promise((resolve) => {
    const input = el('input', { type: 'password', autocomplete: 'off', 'data-testid': 'token-input', required: true });
    const dialog = el('dialog', { class: 'token-dialog', 'data-testid': 'token-dialog' },
      el('form', { method: 'dialog' },
        el('p', {}, refused ? 'The server refused that token. Enter it again:'
          : 'This server needs its access token (the one it was started with, --token or $APM_TOKEN):'),
        input,
        el('div', { class: 'buttons' },
          el('button', { value: 'cancel', formnovalidate: true, 'data-testid': 'token-cancel' }, 'Cancel'),
          el('button', { value: 'ok', class: 'primary', 'data-testid': 'token-submit' }, 'Use token'))));
    dialog.addEventListener('close', () => {
      const token = dialog.returnValue === 'ok' ? input.value.trim() : '';
      dialog.remove();
      if (token) sessionStorage.setItem(TOKEN_KEY, token);
      resolve(token || null);
    });
    document.body.append(dialog);
    dialog.showModal();
    input.focus();
  });
}
