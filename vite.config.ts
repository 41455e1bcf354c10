import { defineConfig } from 'vite';
import { facadeSource } from './vite.facade';
import { sharedPages } from './vite.pages';
import { fileURLToPath } from 'node:url';


const page = (p: string) => fileURLToPath(new URL(`./web/${p}`, import.meta.url));

// COOP and COEP: the pages are cross-origin isolated, so their workers may load the threaded build
// (shared memory); every resource they load is their own.
const isolation = { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };

// The web app: Vite root is web/, static assets come from public/.
export default defineConfig({
  root: 'web',
  plugins: [facadeSource, sharedPages],
  publicDir: '../public',
  server: { port: 5173, strictPort: true, headers: isolation },
  preview: { port: 4173, strictPort: true, headers: isolation },
  build: {
    outDir: '../dist/web',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1200,
    rolldownOptions: { input: { main: page('index.html'), terrain: page('terrain.html'), delaunay: page('delaunay.html') } },
  },
  worker: { format: 'es', plugins: () => [facadeSource] },
});
