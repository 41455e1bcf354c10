// End-to-end check of the pipeline: Node loads the WASM built from crates/ptri-wasm and calls the
// persistent complex through it.
import { existsSync, readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { describe, expect, it, beforeAll } from 'vitest';
import {
  initSync,
  version,
  octahedronAdd,
  octahedronIndices,
  octahedronVersionCounts,
  points,
} from '../dist/wasm/ptri_wasm.js';

const wasmPath = fileURLToPath(new URL('../dist/wasm/ptri_wasm_bg.wasm', import.meta.url));
const cargoToml = readFileSync(fileURLToPath(new URL('../crates/Cargo.toml', import.meta.url)), 'utf8');

beforeAll(() => {
  initSync({ module: readFileSync(wasmPath) });
});

/** A triangle as a rotation-independent key (its smallest vertex first, orientation kept). */
function key(t: number[]): string {
  const i = t.indexOf(Math.min(...t));
  return [t[i], t[(i + 1) % 3], t[(i + 2) % 3]].join(',');
}

describe('ptri-wasm in Node', () => {
  it('is optimised by wasm-opt: a second -O3 pass finds almost nothing left to shrink', () => {
    const again = `${fileURLToPath(new URL('../test-results/', import.meta.url))}reoptimised.wasm`;
    execFileSync('mkdir', ['-p', fileURLToPath(new URL('../test-results/', import.meta.url))]);
    const opt = fileURLToPath(new URL('../node_modules/binaryen/bin/wasm-opt', import.meta.url));
    execFileSync('node', [opt, '-O3', wasmPath, '-o', again]);
    const [have, best] = [readFileSync(wasmPath).length, readFileSync(again).length];
    // unoptimised (wasm-bindgen's output) the module is about 30% larger than after -O3
    expect(best / have).toBeGreaterThan(0.98);
  }, 120_000);

  it('reports the crate version', () => {
    const v = /\[workspace\.package\][^[]*?version = "([^"]+)"/s.exec(cargoToml)?.[1];
    expect(v).toBeDefined();
    expect(version()).toBe(v);
  });

  it('keeps every version of the complex intact', () => {
    expect(Array.from(octahedronVersionCounts())).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 8]);
  });

  it('reads the octahedron back as a closed oriented surface', () => {
    const idx = octahedronIndices();
    expect(idx).toBeInstanceOf(Uint32Array);
    expect(idx.length).toBe(24);
    const tris: number[][] = [];
    for (let i = 0; i < idx.length; i += 3) tris.push([idx[i], idx[i + 1], idx[i + 2]]);
    // every oriented edge appears once and its reverse once: closed and consistently oriented
    const edges = new Set<string>();
    for (const [a, b, c] of tris) {
      for (const [x, y] of [[a, b], [b, c], [c, a]]) {
        const e = `${x}>${y}`;
        expect(edges.has(e)).toBe(false);
        edges.add(e);
      }
    }
    for (const e of edges) {
      const [x, y] = e.split('>');
      expect(edges.has(`${y}>${x}`)).toBe(true);
    }
    expect(new Set(tris.map(key)).size).toBe(8);
    // V - E + F = 2
    expect(6 - edges.size / 2 + 8).toBe(2);
  });

  it('turns complex errors into JavaScript errors with messages', () => {
    expect(octahedronAdd(6, 7, 8)).toBe(9);
    expect(() => octahedronAdd(0, 2, 4)).toThrowError(/oriented edge \(v0, v2\) is already used/);
    expect(() => octahedronAdd(1, 1, 2)).toThrowError(/vertex v1 appears twice/);
    // an Error (not a trap), its message the complex's
    let caught: unknown;
    try {
      octahedronAdd(0, 2, 4);
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(Error);
    expect(caught).not.toBeInstanceOf(WebAssembly.RuntimeError);
    expect((caught as Error).message).toMatch(/already used/);
  });
});

describe('distributions in WASM', () => {
  it('are bit-for-bit the points the native CLI prints', () => {
    const cli = fileURLToPath(new URL('../crates/target/release/ptri', import.meta.url));
    const dbg = fileURLToPath(new URL('../crates/target/debug/ptri', import.meta.url));
    const exe = existsSync(dbg) ? dbg : cli; // the debug build is the one `cargo test` just made
    expect(existsSync(exe), `build the CLI first (${exe})`).toBe(true);
    for (const dist of ['on-sphere', 'eq-heavy', 'pol-heavy', 'in-ball', 'bord-heavy']) {
      const out = execFileSync(exe, ['points', '--dist', dist, '-n', '200', '--seed', '7'], { encoding: 'utf8' });
      const lines = out.trim().split('\n');
      expect(lines[0]).toBe('3');
      expect(lines[1]).toBe('200');
      const native = new Float64Array(lines.slice(2).flatMap((l) => l.split(' ').map(Number)));
      const wasm = points(dist, 200, 7);
      expect(wasm).toBeInstanceOf(Float64Array);
      expect(wasm.length).toBe(600);
      expect(new Uint8Array(wasm.buffer, wasm.byteOffset, wasm.byteLength)).toEqual(
        new Uint8Array(native.buffer),
      );
    }
  });

  it('reject bad arguments with a message', () => {
    expect(() => points('cube', 10, 1)).toThrowError(/unknown distribution 'cube'/);
    expect(() => points('in-ball', 10, 1.5)).toThrowError(/seed/);
    expect(() => points('in-ball', 10, -1)).toThrowError(/seed/);
  });
});
