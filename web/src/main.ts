// The page's shell: the hash router between pages, the connection light, the stop button.
import './style.css';
import { api, withToken } from './api';
import { showError, showMessage } from './notify';
import { live } from './ws';
import * as runPage from './pages/run';
import * as episodePage from './pages/episode';
import * as episodesPage from './pages/episodes';
import * as sweepsPage from './pages/sweeps';
import * as sweepPage from './pages/sweep';

// A page draws into root and returns what undoes it (subscriptions, timers) when the route changes.
export type Unmount = () => void;
export interface Route { name: string; id?: string; query: URLSearchParams }

interface PageModule { mount(root: HTMLElement, route: Route): Unmount }
const pages: Record<string, PageModule> = {
  run: runPage, episode: episodePage, episodes: episodesPage, sweeps: sweepsPage, sweep: sweepPage,
};

export function parseRoute(hash: string): Route {
  const [path, query = ''] = hash.replace(/^#\/?/, '').split('?');
  const [name = 'run', id] = path.split('/').map(decodeURIComponent);
  return { name: pages[name] ? name : 'run', id, query: new URLSearchParams(query) };
}

let unmount: Unmount | null = null;

function render(): void {
  unmount?.();
  const root = document.getElementById('page')!;
  root.replaceChildren();
  const route = parseRoute(location.hash);
  for (const a of document.querySelectorAll<HTMLAnchorElement>('header nav a'))
    a.classList.toggle('active', a.getAttribute('href') === `#/${route.name}`);
  try {
    unmount = pages[route.name].mount(root, route);
  } catch (err) {
    unmount = null;
    showError(err, `cannot show ${route.name}`);
  }
}

function wireConnectionLight(): void {
  const light = document.getElementById('connection')!;
  live.onState((state, reconnected) => {
    light.dataset.state = state;
    light.textContent = state === 'open' ? 'live' : state;
    if (reconnected) showMessage('reconnected to the server', 'info');
  });
}

function wireStopButton(): void {
  const button = document.getElementById('stop-all') as HTMLButtonElement;
  button.onclick = async () => {
    button.disabled = true;
    try {
      const answer = await api.stopAll();
      showMessage(`stop sent: ${JSON.stringify(answer)}`, 'info');
    } catch (err) {
      showError(err, 'stop');
    } finally {
      button.disabled = false;
    }
  };
}

// The API document's link carries the token too, when the page has one.
function wireApiLink(): void {
  const link = document.querySelector<HTMLAnchorElement>('header nav a[href="api/openapi.json"]');
  if (link) link.onclick = () => { link.href = withToken('api/openapi.json'); };
}

wireConnectionLight();
wireStopButton();
wireApiLink();
live.start();
window.addEventListener('hashchange', render);
render();
