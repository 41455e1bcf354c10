// Terrain in WASM: DEM decoding, every resolution on demand, agreement with the native CLI, errors.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import Delatin from 'delatin';
import { PNG } from 'pngjs';
import { buildTerrain, decodeDem, init, startTerrain } from '../js/index.js';
import { canon } from './faces';
import { cli } from './support';

const asc = fileURLToPath(new URL('../crates/ptri-terrain/tests/data/jacksboro.asc', import.meta.url));
const bay = fileURLToPath(new URL('../crates/ptri-terrain/tests/data/bay.png', import.meta.url));

beforeAll(async () => {
  await init();
});


describe('buildTerrain', () => {
  it('gives every resolution of the Jacksboro DEM, matching the native build', () => {
    const g = decodeDem(readFileSync(asc));
    expect([g.width, g.height]).toEqual([403, 344]);
    const t = buildTerrain(g.heights, g.width, g.height, { maxError: 5 });
    const levels = t.levels;
    expect(levels.length).toBe(t.length);
    const fine = t.meshAtError(5);
    expect(fine.maxError).toBeLessThanOrEqual(5);
    const coarse = t.meshAt(1000);
    expect(coarse.points).toBe(1000);
    expect(coarse.indices.length).toBe(3 * coarse.triangles);
    expect(coarse.positions.length).toBe(3 * coarse.points);
    // finer and coarser freely, in either order
    expect(t.meshAt(200).points).toBe(200);
    expect(t.meshAtError(50).maxError).toBeLessThanOrEqual(50);
    expect(t.meshAtError(50).points).toBeLessThan(t.meshAtError(10).points);
    const out = execFileSync('sh', ['-c', `"${cli()}" terrain --input "${asc}" --max-error 5 --stats 2>&1 >/dev/null`], { encoding: 'utf8' });
    const native = JSON.parse(out.trim());
    const last = levels[levels.length - 1];
    expect([last.points, last.triangles]).toEqual([native.points, native.triangles]);
    expect(last.rmse).toBeCloseTo(native.rmse, 9);
    t.free();
    expect(() => t.length).toThrowError(/freed/);
  });

  it("does the paper's lifted step and footnote 6's circumcenters, as the native build, each checked version exact", () => {
    const g = decodeDem(readFileSync(asc));
    for (const [opts, flag] of [
      [{ method: 'lift' as const }, '--method lift'],
      [{ insert: 'circumcenter' as const }, '--insert circumcenter'],
    ] as const) {
      const t = buildTerrain(g.heights, g.width, g.height, { maxPoints: 1500, ...opts });
      expect([t.method, t.insert]).toEqual(['lift', 'insert' in opts ? 'circumcenter' : 'sample']);
      for (let k = 0; k < t.length; k += 149) t.verify(k);
      t.verify(t.length - 1);
      const out = execFileSync('sh', ['-c', `"${cli()}" terrain --input "${asc}" --max-points 1500 ${flag} --stats 2>&1 >/dev/null`], { encoding: 'utf8' });
      const native = JSON.parse(out.trim());
      const last = t.levels[t.length - 1];
      expect([last.points, last.triangles, last.maxError, t.circumcenters]).toEqual([native.points, native.triangles, native.max_error, native.circumcenters]);
      if ('insert' in opts) {
        expect(t.circumcenters).toBeGreaterThan(1000);
        // vertices off the grid: positions no sample has
        const m = t.version(t.length - 1);
        let off = 0;
        for (let i = 0; i < m.positions.length; i += 3) if (!Number.isInteger(m.positions[i] / g.cellSize) || !Number.isInteger(m.positions[i + 1] / g.cellSize)) off++;
        expect(off).toBeGreaterThan(500);
      }
      t.free();
    }
    // a pair that cannot be honoured, and unknown words, are refused by name
    expect(() => buildTerrain(g.heights, g.width, g.height, { method: 'flip', insert: 'circumcenter' })).toThrowError(/'flip': expected 'lift' with insert 'circumcenter'/);
    expect(() => buildTerrain(g.heights, g.width, g.height, { method: 'bend' as 'flip' })).toThrowError(/method 'bend': expected 'flip' or 'lift'/);
    expect(() => startTerrain(g.heights, g.width, g.height, { insert: 'centroid' as 'sample' })).toThrowError(/insert 'centroid'/);
  });

  it('builds the same versions when advanced a chunk at a time, and exports files', () => {
    const g = decodeDem(readFileSync(asc));
    const whole = buildTerrain(g.heights, g.width, g.height, { maxError: 20 });
    const b = startTerrain(g.heights, g.width, g.height, { maxError: 20 });
    let chunks = 0;
    while (b.advance(500)) chunks++;
    expect(chunks).toBeGreaterThan(2);
    const t = b.finish();
    expect(t.levels).toEqual(whole.levels);
    const glb = t.export(t.length - 1, 'glb', { base: true, skirt: true });
    expect(new TextDecoder().decode(glb.subarray(0, 4))).toBe('glTF');
    const stl = t.export(100, 'stl');
    expect(stl.length).toBe(84 + 50 * new DataView(stl.buffer, stl.byteOffset).getUint32(80, true));
    expect(() => t.export(0, 'gif' as 'obj')).toThrowError(/format 'gif'/);
  });

  it('writes every export format so that it reads back as the version: vertices, triangles, z exaggeration', () => {
    const g = decodeDem(readFileSync(asc));
    const t = buildTerrain(g.heights, g.width, g.height, { maxError: 20 });
    const k = Math.floor(t.length / 2);
    const v = t.version(k);
    const n = v.positions.length / 3;
    const want = canon(v.indices);
    expect(want.length).toBe(v.triangles);
    const dec = new TextDecoder();
    for (const ex of [1, 2.5]) {
      const xyz = (i: number) => [v.positions[3 * i], v.positions[3 * i + 1], v.positions[3 * i + 2] * ex];
      // OBJ and PLY (text, every double written exactly)
      const obj = dec.decode(t.export(k, 'obj', { exaggerate: ex })).split('\n');
      const ov = obj.filter((l) => l.startsWith('v ')).map((l) => l.slice(2).split(' ').map(Number));
      expect(ov).toEqual(Array.from({ length: n }, (_, i) => xyz(i)));
      expect(canon(obj.filter((l) => l.startsWith('f ')).flatMap((l) => l.slice(2).split(' ').map((x) => Number(x.split('/')[0]) - 1)))).toEqual(want);
      const ply = dec.decode(t.export(k, 'ply', { exaggerate: ex })).split('\n');
      const body = ply.slice(ply.indexOf('end_header') + 1).filter((l) => l !== '');
      expect(ply).toContain(`element vertex ${n}`);
      expect(body.slice(0, n).map((l) => l.split(' ').map(Number))).toEqual(Array.from({ length: n }, (_, i) => xyz(i)));
      expect(canon(body.slice(n).flatMap((l) => l.split(' ').slice(1).map(Number)))).toEqual(want);
      // STL (binary, float32): each triangle's corners, and a unit normal square to it
      const stl = t.export(k, 'stl', { exaggerate: ex });
      const dv = new DataView(stl.buffer, stl.byteOffset, stl.byteLength);
      const count = dv.getUint32(80, true);
      expect(count).toBe(v.triangles);
      const key = (p: number[]) => p.map(Math.fround).join(',');
      const index = new Map(Array.from({ length: n }, (_, i) => [key(xyz(i)), i]));
      const got: number[] = [];
      for (let f = 0; f < count; f++) {
        const o = 84 + 50 * f;
        const nrm = [0, 1, 2].map((j) => dv.getFloat32(o + 4 * j, true));
        const c = [0, 1, 2].map((q) => [0, 1, 2].map((j) => dv.getFloat32(o + 12 + 12 * q + 4 * j, true)));
        for (const p of c) got.push(index.get(p.join(','))!);
        expect(Math.hypot(...nrm)).toBeCloseTo(1, 5);
        const e1 = [0, 1, 2].map((j) => c[1][j] - c[0][j]);
        expect(Math.abs(nrm[0] * e1[0] + nrm[1] * e1[1] + nrm[2] * e1[2])).toBeLessThan(1e-3 * Math.hypot(...e1));
      }
      expect(canon(got)).toEqual(want);
      // GLB: the JSON chunk's accessors and the binary chunk (float32 positions, y up: x, z, -y)
      const glb = t.export(k, 'glb', { exaggerate: ex });
      const gv = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
      expect([dec.decode(glb.subarray(0, 4)), gv.getUint32(4, true), gv.getUint32(8, true)]).toEqual(['glTF', 2, glb.length]);
      const jsonLen = gv.getUint32(12, true);
      const gltf = JSON.parse(dec.decode(glb.subarray(20, 20 + jsonLen)));
      const bin = 20 + jsonLen + 8;
      const [pos, idx] = gltf.accessors;
      expect([pos.count, pos.componentType, idx.count, idx.componentType]).toEqual([n, 5126, v.indices.length, 5125]);
      const pv = gltf.bufferViews[pos.bufferView];
      const iv = gltf.bufferViews[idx.bufferView];
      for (let i = 0; i < n; i++) {
        const p = xyz(i);
        const q = [0, 1, 2].map((j) => gv.getFloat32(bin + pv.byteOffset + 12 * i + 4 * j, true));
        expect(q).toEqual([Math.fround(p[0]), Math.fround(p[2]), Math.fround(-p[1])]);
      }
      expect(canon(Array.from({ length: idx.count }, (_, i) => gv.getUint32(bin + iv.byteOffset + 4 * i, true)))).toEqual(want);
    }
    t.free();
  });

  it('decodes Terrain-RGB tiles and rejects bad input with messages', () => {
    const g = decodeDem(readFileSync(bay), { encoding: 'terrain-rgb' });
    expect([g.width, g.height]).toEqual([512, 512]);
    const t = buildTerrain(g.heights, g.width, g.height, { maxError: 1 });
    // delatin, live on the same heights: the same greedy rule, so the point counts agree closely
    const d = new Delatin(Array.from(g.heights), g.width, g.height);
    d.run(1);
    const ours = t.meshAtError(1).points;
    expect(d.coords.length / 2).toBeGreaterThan(1000);
    expect(Math.abs(ours - d.coords.length / 2) / (d.coords.length / 2)).toBeLessThan(0.01);
    expect(d.getMaxError()).toBeLessThanOrEqual(1);
    expect(() => decodeDem(readFileSync(bay).subarray(0, 5000))).toThrowError(/PNG/);
    expect(() => decodeDem(new TextEncoder().encode('ncols 2\nnrows 2\n1 2\n3\n'))).toThrowError(/line \d+:.*truncated/);
    expect(() => buildTerrain(new Float64Array(5), 2, 2)).toThrowError(RangeError);
    expect(() => buildTerrain(new Float64Array(4), 2, 2, { maxError: -1 })).toThrowError(/maxError/);
    expect(() => buildTerrain(Float64Array.of(0, 1, Infinity, 2), 2, 2)).toThrowError(/infinite/);
    const line = buildTerrain(Float64Array.of(1, 2, 3, 4), 4, 1);
    expect(line.meshAt(10).triangles).toBe(0);
  });

  it('decodes 8- and 16-bit gray heightmaps and Terrarium tiles exactly, and names what is wrong with a damaged PNG', () => {
    const [w, h] = [7, 5];
    const encode = (bitDepth: 8 | 16, colorType: 0 | 2 | 6, data: Buffer) => {
      const png = new PNG({ width: w, height: h, bitDepth, colorType, inputColorType: colorType, inputHasAlpha: colorType === 6 });
      png.data = data;
      return new Uint8Array(PNG.sync.write(png, { bitDepth, colorType, inputColorType: colorType, inputHasAlpha: colorType === 6 }));
    };
    // 16-bit gray: every sample its value
    const v16 = Uint16Array.from({ length: w * h }, (_, i) => (i * 2011 + 13) % 65536);
    expect(Array.from(decodeDem(encode(16, 0, Buffer.from(v16.buffer)), { encoding: 'gray' }).heights)).toEqual(Array.from(v16));
    // 8-bit gray
    const v8 = Uint8Array.from({ length: w * h }, (_, i) => (i * 37) % 256);
    expect(Array.from(decodeDem(encode(8, 0, Buffer.from(v8)), { encoding: 'gray' }).heights)).toEqual(Array.from(v8));
    // Terrarium: height = r * 256 + g + b / 256 - 32768, alpha 0 is NODATA
    const rgba = Buffer.alloc(4 * w * h);
    const want: number[] = [];
    for (let i = 0; i < w * h; i++) {
      const [r, g, b] = [(i * 7) % 256, (i * 53) % 256, (i * 101) % 256];
      rgba.set([r, g, b, i === 3 ? 0 : 255], 4 * i);
      want.push(i === 3 ? NaN : r * 256 + g + b / 256 - 32768);
    }
    expect(Array.from(decodeDem(encode(8, 6, rgba), { encoding: 'terrarium' }).heights)).toEqual(want);
    // damaged files: cut short, a flipped byte in the image data, not a PNG at all
    const good = encode(16, 0, Buffer.from(v16.buffer));
    expect(() => decodeDem(good.subarray(0, good.length - 20), { encoding: 'gray' })).toThrowError(/PNG: the file ends before the image does/);
    const flipped = good.slice();
    const idat = Buffer.from(flipped).indexOf('IDAT');
    flipped[idat + 12] ^= 0x55;
    expect(() => decodeDem(flipped, { encoding: 'gray' })).toThrowError(/PNG: (the image data is damaged|not a readable PNG image)/);
    expect(() => decodeDem(encode(8, 2, Buffer.alloc(3 * w * h)), { encoding: 'gray' })).toThrowError(/must be 8- or 16-bit gray, this is 8-bit RGB/);
  });

  it('stops at its memory budget with a RangeError that keeps the versions that fit', () => {
    const g = decodeDem(readFileSync(bay), { encoding: 'terrain-rgb' });
    const full = buildTerrain(g.heights, g.width, g.height, { maxError: 0.5 });
    let caught: unknown;
    try {
      buildTerrain(g.heights, g.width, g.height, { maxError: 0.5, maxBytes: 4e6 });
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(RangeError);
    const err = caught as RangeError & { terrain: typeof full };
    expect(err.message).toMatch(/out of memory budget: the terrain build stopped after \d+ versions/);
    const part = err.terrain;
    expect(part.length).toBeGreaterThan(10);
    expect(part.length).toBeLessThan(full.length);
    // the versions that fit are the full build's, mesh for mesh
    for (const k of [0, part.length >> 1, part.length - 1]) {
      expect(part.version(k).indices).toEqual(full.version(k).indices);
    }
    // step by step: advance throws, finish still gives every version made, the module goes on
    const b = startTerrain(g.heights, g.width, g.height, { maxError: 0.5, maxBytes: 4e6 });
    let steps = 0;
    expect(() => {
      while (b.advance(100)) steps++;
    }).toThrowError(expect.objectContaining({ name: 'RangeError', budget: true }));
    expect(steps).toBeGreaterThan(0);
    const made = b.finish();
    expect(made.length).toBeGreaterThan(10);
    expect(made.length).toBeLessThan(full.length);
    expect(made.version(made.length - 1).indices).toEqual(full.version(made.length - 1).indices);
    expect(buildTerrain(g.heights, g.width, g.height, { maxError: 2 }).length).toBeGreaterThan(100);
    expect(full.version(full.length - 1).maxError).toBeLessThanOrEqual(0.5);
    expect(() => buildTerrain(g.heights, g.width, g.height, { maxBytes: 0 })).toThrowError(/maxBytes/);
    expect(() => startTerrain(g.heights, g.width, g.height, { maxBytes: NaN })).toThrowError(/maxBytes/);
  });
});
