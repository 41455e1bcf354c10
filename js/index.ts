// ptri: persistent triangulations in WebAssembly. A thin facade over the wasm-bindgen classes:
// typed arrays in and out, JavaScript errors with messages, explicit free() and Symbol.dispose.
// Written in TypeScript against wasm-bindgen's generated declarations; the package's own
// declarations are generated from it (`tsc -p js`).
export {
  DISTRIBUTIONS,
  HULL_FORMATS,
  MESH_FORMATS,
  POINT_FAMILIES,
  init,
  wasmLiveBytes,
  wasmMemoryBytes,
  type BudgetStop,
  type DistributionName,
  type HullFormatName,
  type InitSource,
  type JobOptions,
  type MeshFormatName,
  type PointFamily,
} from './core.js';
export * from './hull.js';
export * from './terrain.js';
export * from './delaunay.js';
export { initThreads, threadCount, type Threads, type ThreadsOptions } from './threads.js';
