// The docs that are drawn from the source stay true to it.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
// @ts-expect-error: a plain ES module script without types
import { graph, mermaid } from '../scripts/module-graph.mjs';

describe('docs/ARCHITECTURE.md', () => {
  const doc = readFileSync(new URL('../docs/ARCHITECTURE.md', import.meta.url), 'utf8');
  for (const crate of ['ptri-geom', 'ptri-complex', 'ptri-hull', 'ptri-delaunay', 'ptri-terrain', 'ptri-wasm']) {
    it(`draws ${crate}'s module graph as its source has it`, () => {
      const g = graph(crate) as Map<string, Set<string>>;
      expect(g.size).toBeGreaterThan(3);
      const block = doc.match(new RegExp(`<!-- module-graph:${crate} -->\\n([\\s\\S]*?)\\n<!-- /module-graph -->`));
      expect(block, `no module-graph block for ${crate}`).not.toBeNull();
      expect(block![1]).toBe(mermaid(crate));
    });
  }
});
