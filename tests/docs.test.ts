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
    it(`has no cycle in ${crate}'s module graph (layers, not a tangle)`, () => {
      const g = graph(crate) as Map<string, Set<string>>;
      const state = new Map<string, 1 | 2>();
      const cycle = (m: string, path: string[]): string[] | null => {
        state.set(m, 1);
        for (const d of g.get(m) ?? []) {
          if (state.get(d) === 1) return [...path, m, d];
          if (!state.has(d)) {
            const c = cycle(d, [...path, m]);
            if (c) return c;
          }
        }
        state.set(m, 2);
        return null;
      };
      for (const m of g.keys()) if (!state.has(m)) expect(cycle(m, []), `${crate}: a cycle`).toBeNull();
    });
  }
});

describe('the pages explain what they offer', () => {
  it("names every insertion rule of the terrain page's 'each step' choice in its 'What am I looking at?'", () => {
    const html = readFileSync(new URL('../web/terrain.html', import.meta.url), 'utf8');
    const help = html.match(/<summary>What am I looking at\?<\/summary>([\s\S]*?)<\/details>/);
    expect(help, 'no help on the terrain page').not.toBeNull();
    const select = html.match(/<select id="t-rule"[^>]*>([\s\S]*?)<\/select>/);
    expect(select, 'no rule choice on the terrain page').not.toBeNull();
    const labels = [...select![1].matchAll(/<option value="([^"]+)">([^<]+)<\/option>/g)].map((m) => m[2]);
    expect(labels.length).toBeGreaterThanOrEqual(3);
    for (const label of labels) {
      // the rule's own word: what follows "worst sample, ", before any parenthesis
      const word = label.replace(/^worst sample, /, '').replace(/\(.*\)/, '').trim().split(/\s+/)[0];
      expect(help![1].toLowerCase(), `the help does not explain "${label}"`).toContain(word.toLowerCase());
    }
  });
});
