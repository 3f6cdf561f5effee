/**
 * The offline copy (vite-plugin-pwa, Workbox): after one visit every lesson, figure chunk,
 * worker, height map and font comes from the service worker's cache. A newer deployment is
 * downloaded in the background and offered as "reload to update"; it never replaces the running
 * page mid-lesson.
 */
import { registerSW } from 'virtual:pwa-register';

export function installOffline(toolbar: HTMLElement): void {
  if (!('serviceWorker' in navigator)) return;
  const offer = document.createElement('button');
  offer.type = 'button';
  offer.className = 'update-offer';
  offer.textContent = 'New version: reload to update';
  offer.hidden = true;
  toolbar.prepend(offer);
  const updateServiceWorker = registerSW({
    onNeedRefresh() {
      offer.hidden = false;
    },
    onRegisterError(error: unknown) {
      console.warn('offline copy unavailable:', error);
    },
  });
  offer.addEventListener('click', () => {
    offer.disabled = true;
    void updateServiceWorker(true);
  });
}
