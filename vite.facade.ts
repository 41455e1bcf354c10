// The package's facade read from its TypeScript source (js/*.ts) by the dev server, the app's
// build and Vitest: an import of js/X.js — from the page, a test, or the facade itself — resolves
// to js/X.ts when that exists (the compiled js/*.js, written by scripts/build-wasm.sh, are for
// Node scripts and the packed package).
import { existsSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Plugin } from 'vite';

const js = fileURLToPath(new URL('./js/', import.meta.url));

export const facadeSource: Plugin = {
  name: 'ptri-facade-source',
  enforce: 'pre',
  resolveId(source, importer) {
    if (!importer || !source.startsWith('.') || !source.endsWith('.js')) return null;
    const path = resolve(dirname(importer.split('?')[0]), source);
    const ts = path.replace(/\.js$/, '.ts');
    return path.startsWith(js) && existsSync(ts) ? ts : null;
  },
};
