// Cross-origin isolation on a plain static host. The pages' workers load the threaded build only
// where the page is cross-origin isolated, which takes two response headers (COOP: same-origin,
// COEP: require-corp) that `npm start` and `vite preview` send but a plain host (GitHub Pages, a
// bucket) does not. This file, loaded first by every page, registers itself as a service worker
// over the site; the worker answers the site's own requests with those two headers added. The
// first visit reloads once, when the worker takes control; where that cannot work (no service
// workers, not a secure context, a private window that refuses them, or still not isolated after
// the reload) the page stays as it is and runs on one thread, and the terrain page says why.
/* global self, caches */
(() => {
  if (typeof window === 'undefined') {
    // --- the service worker ---------------------------------------------------------------------
    self.addEventListener('install', () => self.skipWaiting());
    self.addEventListener('activate', (e) => e.waitUntil(self.clients.claim()));
    self.addEventListener('fetch', (e) => {
      const r = e.request;
      // only the site's own requests: a cross-origin one is left to the browser as it is
      if (new URL(r.url).origin !== self.location.origin) return;
      if (r.cache === 'only-if-cached' && r.mode !== 'same-origin') return;
      e.respondWith(
        fetch(r).then((res) => {
          if (res.status === 0) return res;
          const headers = new Headers(res.headers);
          headers.set('Cross-Origin-Opener-Policy', 'same-origin');
          headers.set('Cross-Origin-Embedder-Policy', 'require-corp');
          headers.set('Cross-Origin-Resource-Policy', 'same-origin');
          return new Response(res.body, { status: res.status, statusText: res.statusText, headers });
        }),
      );
    });
    return;
  }
  // --- the page ---------------------------------------------------------------------------------
  const KEY = 'ptri-coi-reloaded';
  if (window.crossOriginIsolated) {
    sessionStorage.removeItem(KEY);
    return;
  }
  const sw = navigator.serviceWorker;
  if (!sw || !window.isSecureContext) return;
  // one reload a session at most: if the worker's headers did not isolate the page, stay as it is
  if (sessionStorage.getItem(KEY)) return;
  const me = document.currentScript && document.currentScript.src;
  if (!me) return;
  sw.register(me, { scope: new URL('./', me).pathname }).then(
    (reg) => {
      const reload = () => {
        sessionStorage.setItem(KEY, '1');
        location.reload();
      };
      // controlled already (the worker is there but this response came from the network or a
      // cache without it): reload once; else reload when it takes control
      if (sw.controller) reload();
      else sw.addEventListener('controllerchange', reload, { once: true });
      void reg;
    },
    () => {},
  );
})();
