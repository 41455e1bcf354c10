import { defineConfig } from 'vitest/config';
import { facadeSource } from './vite.facade';

// Headless checks in Node: they load the WASM built into dist/wasm by scripts/build-wasm.sh.

export default defineConfig({
  plugins: [facadeSource],
  test: {
    include: ['tests/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
  },
});
