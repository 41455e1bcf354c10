// ptri/three: a Snapshot as a three.js BufferGeometry, updated in place from a diff so that moving
// through a history never rebuilds buffers.
import { BufferAttribute, BufferGeometry } from 'three';
import type { Diff, Snapshot } from './index.js';

/** What a geometry made by snapshotGeometry keeps: each face's slot, and the faces in use. */
interface State {
  slots: Map<string, number>;
  count: number;
}

const key = (a: number, b: number, c: number): string => {
  // rotation-independent key of an oriented triangle (smallest index first)
  if (a < b && a < c) return `${a},${b},${c}`;
  if (b < c) return `${b},${c},${a}`;
  return `${c},${a},${b}`;
};

/**
 * A BufferGeometry for `snapshot` over `positions` (the history's points, xyz interleaved). Its index
 * buffer has room for every face any version of a hull of these points can have (2n - 4), so
 * `applyDiff` only writes into it.
 */
export function snapshotGeometry(snapshot: Snapshot, positions: Float32Array | Float64Array, geometry: BufferGeometry = new BufferGeometry()): BufferGeometry {
  if (!(positions instanceof Float64Array || positions instanceof Float32Array)) {
    throw new TypeError('positions must be a Float32Array or Float64Array (xyz interleaved)');
  }
  if (positions.length % 3 !== 0) throw new RangeError(`positions length ${positions.length} is not a multiple of 3`);
  const n = positions.length / 3;
  const pos = positions instanceof Float32Array ? positions : Float32Array.from(positions);
  geometry.setAttribute('position', new BufferAttribute(pos, 3));
  const capacity = Math.max(2 * n - 4, snapshot.faceCount, 4);
  const index = new BufferAttribute(new Uint32Array(3 * capacity), 1);
  geometry.setIndex(index);
  const slots = new Map<string, number>();
  const tri = snapshot.indices;
  for (let f = 0; f < tri.length / 3; f++) {
    index.array.set(tri.subarray(3 * f, 3 * f + 3), 3 * f);
    slots.set(key(tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]), f);
  }
  geometry.userData.ptri = { slots, count: tri.length / 3 } satisfies State;
  geometry.setDrawRange(0, tri.length);
  geometry.computeBoundingSphere();
  return geometry;
}

/** Applies `diff` (from `history.diff(a, b)`) to a geometry showing version `a`: it then shows `b`. */
export function applyDiff(geometry: BufferGeometry, diff: Diff): BufferGeometry {
  const state = geometry.userData.ptri as State | undefined;
  if (!state) throw new Error('applyDiff: the geometry was not made by snapshotGeometry');
  const index = geometry.getIndex()!;
  const arr = index.array;
  const { slots } = state;
  let lo = Infinity;
  let hi = -1;
  const touch = (f: number) => {
    lo = Math.min(lo, f);
    hi = Math.max(hi, f);
  };
  const r = diff.removed;
  for (let i = 0; i < r.length; i += 3) {
    const k = key(r[i], r[i + 1], r[i + 2]);
    const f = slots.get(k);
    if (f === undefined) throw new Error(`applyDiff: face ${k} is not in the geometry (wrong base version?)`);
    const last = state.count - 1;
    if (f !== last) {
      arr.copyWithin(3 * f, 3 * last, 3 * last + 3);
      slots.set(key(arr[3 * f], arr[3 * f + 1], arr[3 * f + 2]), f);
      touch(f);
    }
    slots.delete(k);
    state.count = last;
  }
  const a = diff.added;
  for (let i = 0; i < a.length; i += 3) {
    const f = state.count;
    if (3 * f + 3 > arr.length) throw new RangeError('applyDiff: more faces than a hull of these points can have');
    arr[3 * f] = a[i];
    arr[3 * f + 1] = a[i + 1];
    arr[3 * f + 2] = a[i + 2];
    slots.set(key(a[i], a[i + 1], a[i + 2]), f);
    state.count = f + 1;
    touch(f);
  }
  if (hi >= 0) {
    // Ranges add up until the next upload (several diffs may be applied between two frames); past
    // a few dozen, one upload of the used part is cheaper.
    if (index.updateRanges && index.updateRanges.length >= 32) {
      index.clearUpdateRanges();
      index.addUpdateRange(0, 3 * Math.max(state.count, hi + 1));
    } else {
      index.addUpdateRange?.(3 * lo, 3 * (hi - lo + 1));
    }
    index.needsUpdate = true;
  }
  geometry.setDrawRange(0, 3 * state.count);
  return geometry;
}

/** The faces currently in a geometry made by snapshotGeometry (three indices each). */
export function geometryFaces(geometry: BufferGeometry): Uint32Array {
  const state = geometry.userData.ptri as State;
  return (geometry.getIndex()!.array as Uint32Array).slice(0, 3 * state.count);
}
