// Mutations by hand: each breaks one promise of the README in the product (not in a test), runs
// the test that holds the promise, and expects it to fail; the file is restored whatever happens.
// Prints a table (docs/promises.md keeps the last one). Run: node scripts/mutations.mjs [name...]
// (after `npm test` has built everything once). A mutation whose test still passes is a hole.
import { execSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const cargo = (args) => `cargo test --quiet --manifest-path crates/Cargo.toml ${args}`;
const vitest = (file, name = '') => `npx vitest run ${file}${name ? ` -t "${name}"` : ''}`;

// name, promise, file, what is replaced, by what, the test command
const MUTATIONS = [
  ['seed ignored', 'builds are reproducible from their seed, the same as the CLI', 'js/hull.ts', 'return [xyz, seed, history, light, maxBytes];', 'return [xyz, 1, history, light, maxBytes];', vitest('tests/hull.test.ts', 'agrees with the native CLI')],
  ['budget ignored', 'builds stop cleanly at maxBytes', 'js/hull.ts', 'return [xyz, seed, history, light, maxBytes];', 'return [xyz, seed, history, light, Infinity];', vitest('tests/hull.test.ts', 'budget')],
  ['step type', 'a step out of range gets a clear error (TypeError / RangeError)', 'js/core.ts', 'throw new TypeError(`${what} must be an integer, got ${got}`);', 'throw new RangeError(`${what} must be an integer, got ${got}`);', vitest('tests/abuse.test.ts', 'succeeds on valid calls')],
  ['union unchecked', 'a freed history is named as such', 'js/hull.ts', 'const theirs = live<WasmHistory>(other);', 'const theirs = (other as unknown as { inner: WasmHistory }).inner;', vitest('tests/abuse.test.ts', 'succeeds on valid calls')],
  ['edited patch dropped', 'a fork shows at once: the view patched from its parent (HullView)', 'js/hull.ts', '      edited: p.edited,', '      edited: false,', vitest('tests/hull.test.ts', 'patches a viewer')],
  ['z exaggeration ignored', 'terrain export with z exaggeration', 'js/terrain.ts', 'exaggerate, !!skirt, !!base);', '1, !!skirt, !!base);', vitest('tests/terrain.test.ts', 'every export format')],
  ['Delaunay fork keeps removed points', 'Delaunay forks drop the pending points they name', 'js/delaunay.ts', "inner.fork(step, add, indexArray(edit.removePoints, 'removePoints'), maxBytes)", 'inner.fork(step, add, new Uint32Array(0), maxBytes)', vitest('tests/delaunay.test.ts', 'forks and a fork of a fork')],
  ['Delaunay fork drops a kept point', 'a Delaunay fork keeps every pending point it does not name (held by the independent checker)', 'js/delaunay.ts', "inner.fork(step, add, indexArray(edit.removePoints, 'removePoints'), maxBytes)", "inner.fork(step, add, Uint32Array.from(new Set([...indexArray(edit.removePoints, 'removePoints'), ...inner.pending(step).slice(-1)])), maxBytes)", vitest('tests/delaunay.test.ts', 'forks and a fork of a fork')],
  ['counters always on', 'the counters feature off counts nothing', 'crates/ptri-complex/src/counters.rs', 'pub const ENABLED: bool = cfg!(feature = "counters");', 'pub const ENABLED: bool = true;', cargo('-p ptri-complex --no-default-features --test counters')],
  ['removals not patched', 'time travel on screen: a patch from any version to any other equals the snapshot', 'crates/ptri-hull/src/history/cursor.rs', '    others.extend_from_slice(out_of_one);', '    let _ = out_of_one;', cargo('-p ptri-hull --lib cursor')],
  ['union misses pending points', "a union is the hull of both point sets (the other's pending points too)", 'crates/ptri-hull/src/history/futures.rs', 'origin.extend(other.pending().into_iter().map(|(q, _)| q));', '', cargo('-p ptri-hull --test history union_of_two_snapshots')],
  ['exit status 1', 'bad input: exit status 2 and one line saying what and where', 'crates/ptri-cli/src/main.rs', 'ExitCode::from(2)', 'ExitCode::from(1)', cargo('-p ptri-cli --test cli bad_input')],
  ['terrain error halved', "each terrain version's max error is its true one", 'crates/ptri-terrain/src/build/lean/mod.rs', '        Some(s) => w.info[s as usize].err,', '        Some(s) => w.info[s as usize].err * 0.5,', cargo('-p ptri-terrain --test terrain jacksboro')],
  ['OBJ faces turned', 'the hull files read back as the hull (vertices exact, faces oriented)', 'crates/ptri-hull/src/export.rs', 'writeln!(s, "f {} {} {}", a + 1, b + 1, c + 1)', 'writeln!(s, "f {} {} {}", a + 1, c + 1, b + 1)', cargo('-p ptri-cli --test cli every_hull_format')],
  ['replay one step short', 'retention policies: a version not kept is replayed exactly', 'crates/ptri-hull/src/history/mod.rs', '    for r in &records[from - start..step - start] {', '    for r in &records[from - start..step - start - 1] {', cargo('-p ptri-hull --test history sparse_retention')],
  ['polygon called a segment', 'lower-dimensional inputs give a typed result (coplanar points: a polygon, dimension 2)', 'crates/ptri-hull/src/setup.rs', '            Degenerate::Polygon { .. } => 2,', '            Degenerate::Polygon { .. } => 1,', cargo('-p ptri-cli --test cli formats_and_lower')],
  // the builder's incircle never "inside": no edge is ever flipped. Held by the Rust tests (which
  // share the builder's predicate, but compare with spade too) and by the independent checker,
  // through the wasm build.
  ['incircle never inside (Rust tests)', 'every Delaunay version is exactly Delaunay (Rust tests)', 'crates/ptri-delaunay/src/lib.rs', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0 && *n == 0', cargo('-p ptri-delaunay --lib')],
  ['incircle never inside (independent checker)', 'every Delaunay version is exactly Delaunay — by the independent checker', 'crates/ptri-delaunay/src/lib.rs', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0 && *n == 0', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/delaunay.test.ts', 'holds every 97th version of uniform')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  // the every-input issue: exact on every finite double, no input refused, no option ignored
  ['orient3d fast range too wide', 'every finite coordinate, every test exact: doubles only where they are exact', 'crates/ptri-geom/src/exact.rs', '-250, 300) {', '-400, 300) {', cargo('-p ptri-geom --lib exact')],
  ['incircle fast range too wide', 'every finite coordinate, every test exact (the Delaunay predicate)', 'crates/ptri-geom/src/exact.rs', '-170, 200) {', '-330, 200) {', cargo('-p ptri-geom --lib exact')],
  ['no big-integer fallback', 'every finite coordinate works: 1e-300 beside 1e300 is exact', 'crates/ptri-geom/src/exact.rs', '        big::orient3d(&[&[*a], &[*b], &[*c], &[*d]])', '        let p = |q: &[f64; 3]| robust::Coord3D { x: q[0], y: q[1], z: q[2] };\n        sign(robust::orient3d(p(a), p(b), p(c), p(d)))', cargo('-p ptri-hull --test fuzz_props coordinates_across_the_whole_exponent_range')],
  // histories as files: the checksum, and the body's own checks past it
  ['checksum not checked', 'a damaged history file is named, never read as a history', 'crates/ptri-geom/src/file.rs', '        let (variant, body) = header(bytes, kind, true)?;', '        let (variant, body) = header(bytes, kind, false)?;', cargo('-p ptri-hull --test file every_kind_of_bad_file')],
  ['loaded hull versions unchecked', 'a changed hull file is refused or reads without a panic', 'crates/ptri-hull/src/history/file.rs', '        surface.store.check_version(v, n as u32, &|x| (x as usize) < n, &data_ok, &mut seen)?;', '        let _ = (v, &data_ok, &mut seen);', cargo('-p ptri-hull --test file changed_bodies')],
  ['loaded terrain keys unchecked', 'a changed terrain file is refused or reads without a panic', 'crates/ptri-terrain/src/build/lean/file.rs', '        (s as usize) < vertices && ids.key(s) == k', '        let _ = (s, vertices);\n        true', cargo('-p ptri-terrain --test file bad_terrain')],
  // the compact file: the tape must give back every sign as it was recorded
  ['the tape\'s zero read as -1', 'a compact file replays into the same history (coplanar tests included)', 'crates/ptri-hull/src/history/tape.rs', '        } else if !t.ternary || t.bit() {', '        } else if !t.ternary || t.bit() || true {', cargo('-p ptri-hull --test file compact_files_of_hard_inputs')],
  ['an exact sign left off the tape', 'a compact file replays into the same history (tests the filter cannot tell included)', 'crates/ptri-hull/src/kernel.rs', '            K::note(s);\n', '            let _ = s;\n', cargo('-p ptri-hull --test file compact_files')],
  ['an opened link lands on the last step', "a link ?history=URL&step=K opens the served history at version K", 'web/main.ts', "if (root) go(root.local, l.kind === 'step' ? Math.min(l.step, root.length - 1) : root.length - 1, l.kind === 'step' ? l.phase : 'tent');", "if (root) go(root.local, root.length - 1);", vitest('tests/browser.test.ts', 'saves a 200K history')],
  ['symbolic center dropped', 'a sliver first tetrahedron (no double point inside) gives its hull', 'crates/ptri-hull/src/kernel.rs', '            Some(t) if o == 0 => t.iter().map(f).find(|&o| o != 0).unwrap_or(0),', '            Some(_) if o == 0 => 0,', cargo('-p ptri-hull --test fuzz_props sliver')],
  ['scaling loses the smallest', 'every finite coordinate works (scaling never drops bits)', 'crates/ptri-geom/src/pow2.rs', '        k.max((-1022 - exponent(lo)).min(0))', '        k', cargo('-p ptri-geom --lib pow2')],
  ['Delaunay budget ignored', 'buildDelaunay(xy, { maxBytes }) stops with a RangeError keeping what fits', 'js/delaunay.ts', 'wasm.wasmBuildDelaunay(xy, history, onProgress, maxBytes, threads)', 'wasm.wasmBuildDelaunay(xy, history, onProgress, Infinity, threads)', vitest('tests/delaunay.test.ts', 'keeps a memory budget')],
  ['unknown option keys ignored', 'an option the build cannot honour is an error, never ignored (package)', 'js/core.ts', '    if (!allowed.includes(k)) throw new TypeError(', '    if (false) throw new TypeError(', vitest('tests/delaunay.test.ts', 'refuses options it would not honour')],
  ['circumcenters override flip', 'an option pair that cannot be honoured is refused (--insert circumcenter --method flip)', 'crates/ptri-terrain/src/model/mod.rs', '            (Insert::Circumcenter, Some(Method::Flip)) => Err(', '            (Insert::Circumcenter, Some(Method::Flip)) if false => Err(', cargo('-p ptri-cli --test cli bad_input')],
  ['the furthest light ignored', 'every store honours --light (the same steps)', 'crates/ptri-hull/src/history/construction.rs', '            Light::Furthest => self.o.frame.furthest_above(*f, pts),', '            Light::Furthest => pts[self.rng.below(pts.len())],', cargo('-p ptri-hull --test history the_furthest_light_source')],
  // (an error bound of 0 would send every test to the exact predicate: the filter treats a bound
  // under PLANE_TINY as "unknown"; a bound 400 times too small is the mutant)
  ['plane filter bound too small', 'exact on every input: a plane test in doubles is trusted only beyond its error bound', 'crates/ptri-hull/src/kernel.rs', 'const PLANE_ERR: f64 = 4.0 * f64::EPSILON;', 'const PLANE_ERR: f64 = 0.01 * f64::EPSILON;', cargo('-p ptri-hull --test hull nearly_coplanar')],
  ["a fork's base read from its parent", 'a fork starts from its own edited version, its past shared', 'crates/ptri-hull/src/history/mod.rs', 'if step < inner.o.start || (step == inner.o.start && inner.o.base_is_parents) {', 'if step <= inner.o.start {', cargo('-p ptri-hull --test history forks_share_the_past')],
  ['the page shows the step before', 'the explorer shows the version asked for, far and near', 'web/worker.ts', '  const step = Math.min(m.step, last);', '  const step = Math.max(0, Math.min(m.step, last) - (m.step > 50 ? 1 : 0));', vitest('tests/browser.test.ts', 'builds 20K and shows the library version')],
  ['no phone layout', 'phones get the view first and full width, the controls below', 'web/style.css', '@media (max-width: 760px) {', '@media (max-width: 300px) {', vitest('tests/browser.test.ts', 'the view first and full width, the timeline under it')],
  ['16-bit PNG little-endian', '16-bit grayscale PNG heightmaps read as their values', 'crates/ptri-terrain/src/grid.rs', '            f64::from(u16::from_be_bytes([row[i], row[i + 1]]))', '            f64::from(u16::from_le_bytes([row[i], row[i + 1]]))', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/terrain.test.ts', 'decodes 8- and 16-bit gray heightmaps')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['README example', "the README's Rust example runs", 'README.md', 'assert_eq!((v1.len(), v2.len()), (1, 2)); // v1 is untouched', 'assert_eq!((v1.len(), v2.len()), (2, 2)); // v1 is untouched', cargo('-p ptri-complex --doc')],
  // the issue of tests that can fail: rows that had no mutation
  ['the complex store numbers its tent backwards', 'the two stores take the same steps', 'crates/ptri-hull/src/engine/complex.rs', '        for (id, &(i, k)) in (first_id..).zip(horizon) {', '        for (id, &(i, k)) in (first_id..).zip(horizon.iter().rev()) {', cargo('-p ptri-hull --test hull the_fast_engine_takes')],
  ['--stats key renamed', '`--stats` prints `n`, `hull_vertices`, `faces`, every counter, `retained_bytes`, `hull_ms`', 'crates/ptri-cli/src/main.rs', '"retained_bytes": b.retained_bytes,', '"retained": b.retained_bytes,', cargo('-p ptri-cli --test cli hull_matches_qconvex')],
  ['some outside points discarded', "the result's vertices are exactly the extreme points", 'crates/ptri-hull/src/engine/mod.rs', '        Some(k) if own_side(&own[k], &faces[k], qq) > 0 => lists[k].push(q),', '        Some(k) if own_side(&own[k], &faces[k], qq) > 0 && q % 101 != 7 => lists[k].push(q),', cargo('-p ptri-hull --test hull five_distributions_every_version')],
  ['snapshot one step behind', 'time travel: `snapshot(k)` is the hull so far', 'crates/ptri-hull/src/history/mod.rs', '        if let Some(v) = inner.kept.get(step) {', '        if let Some(v) = inner.kept.get(step.saturating_sub(usize::from(step > 1))) {', cargo('-p ptri-hull --test history snapshots_are_the_hulls_so_far')],
  ['a wrong dimension panics', 'typed errors, never a panic', 'crates/ptri-complex/src/complex.rs', '    pub fn add_mut(&mut self, t: &Simplex, data: T) -> Result<(), ComplexError> {\n        need_dim(t, 2)?;', '    pub fn add_mut(&mut self, t: &Simplex, data: T) -> Result<(), ComplexError> {\n        assert!(need_dim(t, 2).is_ok());', cargo('-p ptri-complex --test model')],
  ['ordered map loses a key', 'four backends, one trait, the same answers', 'crates/ptri-complex/src/backend/ordered.rs', '                self.0.get(&super::CountedKey(k.id()))', '                self.0.get(&super::CountedKey(k.id())).filter(|_| k.id() % 5 != 3)', cargo('-p ptri-complex --test model')],
  ['incircle never inside (against delaunator)', 'agrees with delaunator where the triangulation is unique', 'crates/ptri-delaunay/src/lib.rs', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0', '        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0 && *n == 0', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/delaunay.test.ts', 'agrees with delaunator')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['fork step off by one', "the README's JS example prints what its comments say", 'js/hull.ts', 'return id === undefined || step === undefined ? null : { id, step };', 'return id === undefined || step === undefined ? null : { id, step: step + 1 };', vitest('tests/package.test.ts', 'runs the README example')],
  ['buildHull typed wrong', 'the package type-checks for a TypeScript user', 'js/hull.ts', 'export function buildHull(pts: Float64Array | number[], options: BuildOptions = {}): History {', 'export function buildHull(pts: Float64Array | number[], options: BuildOptions = {}): History | Snapshot {', vitest('tests/package.test.ts', 'has types')],
  ['terrain page left out of the build', 'the pages a user hosts (`npm run build`) work', 'vite.config.ts', "terrain: page('terrain.html'), ", '', vitest('tests/browser.test.ts', 'serves the three pages')],
  ['trie clone copies its root', '`clone` is O(1) and shares structure', 'crates/ptri-complex/src/backend/trie.rs', 'impl<V> Clone for TrieMap<V> {\n    fn clone(&self) -> Self {\n        TrieMap { root: self.root.clone(), height: self.height, len: self.len }', 'impl<V: Clone> Clone for TrieMap<V> {\n    fn clone(&self) -> Self {\n        TrieMap { root: self.root.as_ref().map(|r| Arc::new(Node::clone(r))), height: self.height, len: self.len }', cargo('-p ptri-complex --test persistence')],
  // (tried: a fork's `frozen` mark halved, so that it would write into nodes its parent keeps —
  // it survives as an equivalent mutant: the arenas' chunks are copy-on-write (`Arc::make_mut`),
  // so safe code cannot write into a shared version; the type system holds that promise)
  ['ephemeral map loses a key', 'the same hull for every backend, history and light', 'crates/ptri-complex/src/backend/ephemeral.rs', '            Some(slot) => slot.as_ref(),', '            Some(slot) => slot.as_ref().filter(|_| k.id() % 5 != 3),', cargo('-p ptri-cli --test cli formats_and_lower')],
  ['export one version behind', 'export straight after a build (the version shown)', 'web/worker.ts', '  const s = h.snapshot(Math.min(m.step, h.length - 1));', '  const s = h.snapshot(Math.max(0, Math.min(m.step, h.length - 1) - 1));', vitest('tests/browser.test.ts', 'exports the shown version straight after a build')],
  ['flip by the wrong side', 'every terrain version is Delaunay (exact incircle), on every store', 'crates/ptri-terrain/src/build/insert.rs', '        if g.incircle_sign(u, v, p, q, st) > 0 {', '        if g.incircle_sign(u, v, p, q, st) < 0 {', cargo('-p ptri-terrain --test terrain jacksboro_every_version')],
  ['lifted cavity cut short', "the paper's lifted step gives a Delaunay triangulation, on every store", 'crates/ptri-terrain/src/build/insert.rs', '            if g.incircle_sign(v, u, q, p, st) > 0 {', '            if g.incircle_sign(v, u, q, p, st) > 0 && lit.len() < 3 {', cargo('-p ptri-terrain --test terrain the_papers_method_lifted')],
  ['priority light takes the highest', 'the priority light takes the pending point of lowest priority', 'crates/ptri-hull/src/options/mod.rs', '            && let Some(lowest) = pts.iter().map(|&q| (r.prio[q as usize], q)).min()', '            && let Some(lowest) = pts.iter().map(|&q| (r.prio[q as usize], q)).max()', cargo('-p ptri-hull --test history priority')],
  ['a stale plan committed', 'rounds of steps on several threads take the serial priority build\'s steps', 'crates/ptri-hull/src/history/rounds.rs', '            if holds {', '            if holds || i > 0 {', cargo('-p ptri-hull --test hull rounds')],
  ['the next round reaches below this one', 'rounds of steps on several threads take the serial priority build\'s steps', 'crates/ptri-hull/src/history/rounds.rs', '            let aside = self.pop_below(floor);', '            let aside = self.pop_below((floor.0, 0).min((0, 0)));', cargo('-p ptri-hull --test hull rounds')],
  ['lookups in rewritten lists not recounted', 'rounds of steps on several threads take the serial priority build\'s steps', 'crates/ptri-hull/src/engine/lean.rs', '            if changed.contains(b) {', '            if changed.contains(b) && b == u32::MAX {', cargo('-p ptri-hull --test hull rounds')],
  ['resumed from the version before', 'versions stay complete; `resume` goes on from any version', 'crates/ptri-terrain/src/build/lean/resume.rs', '        let ver = r.versions[k];', '        let ver = r.versions[k.saturating_sub(1)];', cargo('-p ptri-terrain --test terrain a_build_resumed')],
  ['a first visit lands on the last step', 'opens on a small build at an early step, in two halves, lit faces visible', 'web/main.ts', "  landing = { kind: 'early' };", "  landing = { kind: 'last' };", vitest('tests/browser.test.ts', 'opens on a small build')],
  ['not the worst sample', 'the same greedy rule as delatin (insert the worst-approximated sample)', 'crates/ptri-terrain/src/model/scan.rs', '                if err > info.err {', '                if err > info.err && (info.cand == NONE || err > 2.0 * info.err) {', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/terrain.test.ts', 'decodes Terrain-RGB tiles')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['a refused n still builds', 'refused input changes nothing (the old history intact and answering)', 'web/main.ts', "  const n = readInt('n', 'n', 4, 2_000_000);\n  if (n === null) return;", "  const n = readInt('n', 'n', 4, 2_000_000);\n  if (n === null) return void send({ type: 'build', dist: 'on-sphere', n: 4, seed: 1 });", vitest('tests/browser.test.ts', 'refuses a bad n')],
  ['wasm-opt skipped', 'the wasm is optimised by `wasm-opt`', 'scripts/build-wasm.sh', 'node "$WASM_OPT" -O3 "$OUT/ptri_wasm_bg.wasm" -o "$OUT/ptri_wasm_bg.wasm"', 'true', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/wasm.test.ts', 'is optimised by wasm-opt')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['a budget stop unmarked', 'a budget stop is told from other RangeErrors by its field (`budget: true`), not its message', 'crates/ptri-wasm/src/errors.rs', '            HullError::OverBudget { .. } => Class::Budget,', '            HullError::OverBudget { .. } => Class::Range,', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/hull.test.ts', 'budget')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  // threads (issue 24): the threaded wasm build, its pool, the pages' use of it
  ['the pool record drops its batches', "with threads every version is the single-threaded build's (the terrain recorded on a pool thread)", 'crates/ptri-terrain/src/build/lean/record.rs', '                batch.apply(&mut r);', '                drop(batch);', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/threads.test.ts')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['a pooled build waits for a job not started', 'a build never waits on a pool job that has not started (two builds taking turns on one thread)', 'crates/ptri-terrain/src/build/lean/record.rs', '            if self.take_back().is_some() {', '            if false && self.take_back().is_some() {', cargo('-p ptri-terrain --features pool --test pool')],
  ['initThreads ignores the count', 'initThreads({ threads }) starts that many pool threads', 'js/threads.ts', 'const n = asked ?? Math.max(1, Math.min(16, cores));', 'const n = Math.max(1, Math.min(16, cores));', `bash scripts/build-wasm.sh > /dev/null 2>&1 && ${vitest('tests/threads.test.ts')}`, 'bash scripts/build-wasm.sh > /dev/null 2>&1'],
  ['the terrain page ignores isolation', 'the terrain page uses the threads where it is isolated, and says how many', 'web/terrain-worker.ts', '    loading = self.crossOriginIsolated', '    loading = false', vitest('tests/browser.test.ts', "loads a user's DEM file")],
  ['the shim never registers', 'a plain static host gets the threads too (the service-worker shim)', 'public/coi.js', '  if (!sw || !window.isSecureContext) return;', '  if (sw || !sw) return;', vitest('tests/browser.test.ts', 'serves the three pages')],
];

const only = process.argv.slice(2);
const rows = [];
for (const [name, promise, file, from, to, test, after] of MUTATIONS) {
  if (only.length && !only.includes(name)) continue;
  const path = `${root}${file}`;
  const before = readFileSync(path, 'utf8');
  const at = before.split(from).length - 1;
  if (at !== 1) {
    rows.push({ name, promise, file, test, result: `NOT APPLIED (the text occurs ${at} times)` });
    continue;
  }
  writeFileSync(path, before.replace(from, to));
  let result;
  const t0 = Date.now();
  try {
    // a mutant that does not compile proves nothing: build it first (Rust; doc tests build as they run)
    if (test.startsWith('cargo') && !test.includes('--doc')) {
      try {
        execSync(`${test} --no-run`, { cwd: root, stdio: 'ignore' });
      } catch {
        result = 'NOT COMPILED (no evidence)';
      }
    }
    if (!result) {
      try {
        execSync(test, { cwd: root, stdio: 'ignore', env: { ...process.env, PTRI_ABUSE_RUNS: '30' } });
        result = 'SURVIVED (the test passed: a hole)';
      } catch {
        result = 'killed (the test failed)';
      }
    }
  } finally {
    writeFileSync(path, before);
    // a mutant's failures are not regressions to keep: proptest's files back as committed
    execSync("git checkout -- ':(glob)crates/**/*.proptest-regressions'", { cwd: root, stdio: 'ignore' });
    // what the mutant left built (the wasm), rebuilt from the restored source
    if (after) execSync(after, { cwd: root, stdio: 'ignore' });
  }
  rows.push({ name, promise, file, test, result: `${result}, ${((Date.now() - t0) / 1000).toFixed(0)} s` });
  console.error(`${name}: ${result}`);
}
console.log('| promise | mutation (in the product) | test | result |\n|---|---|---|---|');
for (const r of rows) console.log(`| ${r.promise} | ${r.name} (\`${r.file}\`) | \`${r.test.replace('--quiet --manifest-path crates/Cargo.toml ', '')}\` | ${r.result} |`);
process.exit(rows.some((r) => !r.result.startsWith('killed')) ? 1 : 0);
