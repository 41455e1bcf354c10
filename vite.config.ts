import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';

// the package's facade from its TypeScript source (js/*.ts), not from the compiled js/*.js that
// scripts/build-wasm.sh writes for Node scripts and the packed package
const facade = { find: /^(.*\/js\/(?:index|core|hull|terrain|delaunay|three))\.js$/, replacement: '$1.ts' };

const page = (p: string) => fileURLToPath(new URL(`./web/${p}`, import.meta.url));

// The web app: Vite root is web/, static assets come from public/.
export default defineConfig({
  root: 'web',
  resolve: { alias: [facade] },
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
  worker: { format: 'es' },
});
