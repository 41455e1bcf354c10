import { defineConfig } from 'vitest/config';

// Headless checks in Node: they load the WASM built into dist/wasm by scripts/build-wasm.sh.
// the package's facade from its TypeScript source (js/*.ts), not from the compiled js/*.js that
// scripts/build-wasm.sh writes for Node scripts and the packed package
const facade = { find: /^(.*\/js\/(?:index|core|hull|terrain|delaunay|three))\.js$/, replacement: '$1.ts' };

export default defineConfig({
  resolve: { alias: [facade] },
  test: {
    include: ['tests/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
  },
});
