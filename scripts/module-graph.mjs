// The module graph of each core crate, from its source: an arrow A --> B when a file of module A
// names `crate::B` in library code (its test modules, `tests.rs` files and `#[cfg(test)] mod … {`
// blocks at a file's end, left out: they may reach across the crate to compare its parts). `node scripts/module-graph.mjs` prints the graphs as Mermaid blocks;
// `--check FILE` exits 1 if FILE's blocks (between the `module-graph:CRATE` markers) differ.
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', 'crates');
const CRATES = ['ptri-geom', 'ptri-complex', 'ptri-hull', 'ptri-delaunay', 'ptri-terrain', 'ptri-wasm'];

function files(dir) {
  return readdirSync(dir).flatMap((n) => {
    const p = join(dir, n);
    return statSync(p).isDirectory() ? files(p) : p.endsWith('.rs') ? [p] : [];
  });
}

/** Module name → the crate modules its files name. */
export function graph(crate) {
  const src = join(root, crate, 'src');
  const mods = new Map();
  for (const n of readdirSync(src).sort()) {
    const m = n.replace(/\.rs$/, '');
    if (m === 'lib' || m === 'main') continue;
    if (n.endsWith('.rs') || statSync(join(src, n)).isDirectory()) mods.set(m, new Set());
  }
  // names the crate root re-exports (`pub use vertex::{Vertex, Vertices};`) stand for their module
  const alias = new Map();
  const lib = readFileSync(join(src, exists(join(src, 'lib.rs')) ? 'lib.rs' : 'main.rs'), 'utf8');
  for (const [, m, names] of lib.matchAll(/pub use (\w+)::(\{[^}]*\}|\w+);/g))
    for (const [, n] of names.matchAll(/(\w+)/g)) if (mods.has(m)) alias.set(n, m);
  const target = (d) => (mods.has(d) ? d : alias.get(d));
  for (const [m, deps] of mods) {
    const p = join(src, m);
    const list = statSync(src).isDirectory() && mods.has(m) && exists(p) ? files(p) : [];
    if (exists(p + '.rs')) list.push(p + '.rs');
    for (const f of list.filter((f) => !/(^|\/)tests?\.rs$/.test(f))) {
      const text = readFileSync(f, 'utf8')
        .replace(/#\[cfg\(test\)\]\s*mod \w+ \{[\s\S]*$/, '')
        .replace(/\/\/.*$/gm, '');
      const add = (d) => {
        const x = target(d);
        if (x && x !== m) deps.add(x);
      };
      for (const [, d] of text.matchAll(/crate::(\w+)/g)) add(d);
      // `use crate::{a, b::c}`
      for (const [, inner] of text.matchAll(/crate::\{([^}]*)\}/g))
        for (const [, d] of inner.matchAll(/(?:^|,)\s*(\w+)/g)) add(d);
    }
  }
  return mods;
}

function exists(p) {
  try {
    statSync(p);
    return true;
  } catch {
    return false;
  }
}

export function mermaid(crate) {
  const g = graph(crate);
  const lines = ['```mermaid', 'flowchart TD'];
  for (const [m, deps] of g) {
    if (deps.size === 0) lines.push(`  ${m}`);
    for (const d of [...deps].sort()) lines.push(`  ${m} --> ${d}`);
  }
  lines.push('```');
  return lines.join('\n');
}

function blocks(text) {
  const out = new Map();
  for (const [, crate, body] of text.matchAll(/<!-- module-graph:([\w-]+) -->\n([\s\S]*?)\n<!-- \/module-graph -->/g)) out.set(crate, body);
  return out;
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const i = process.argv.indexOf('--check');
  if (i < 0) {
    for (const c of CRATES) console.log(`<!-- module-graph:${c} -->\n${mermaid(c)}\n<!-- /module-graph -->\n`);
  } else {
    const have = blocks(readFileSync(process.argv[i + 1], 'utf8'));
    let bad = 0;
    for (const c of CRATES) {
      if (have.get(c) !== mermaid(c)) {
        console.error(`${c}: the module graph in ${process.argv[i + 1]} is not the source's; run node scripts/module-graph.mjs`);
        bad++;
      }
    }
    process.exit(bad ? 1 : 0);
  }
}
