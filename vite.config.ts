import { defineConfig } from 'vite';
import { facadeSource } from './vite.facade';
import { sharedPages } from './vite.pages';
import { fileURLToPath } from 'node:url';


const page = (p: string) => fileURLToPath(new URL(`./web/${p}`, import.meta.url));

// The web app: Vite root is web/, static assets come from public/.
export default defineConfig({
  root: 'web',
  plugins: [facadeSource, sharedPages],
  publicDir: '../public',
  server: { port: 5173, strictPort: true },
  preview: { port: 4173, strictPort: true },
  build: {
    outDir: '../dist/web',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1200,
    rolldownOptions: { input: { main: page('index.html'), terrain: page('terrain.html'), delaunay: page('delaunay.html') } },
  },
  worker: { format: 'es', plugins: () => [facadeSource] },
});
