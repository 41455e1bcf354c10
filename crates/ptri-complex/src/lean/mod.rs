//! The lean persistent record: the same complex as [`Complex`](crate::Complex) (a map from an apex
//! vertex to its association list `second → (third, data)`, every triangle under its three
//! rotations), stored without reference counts in arenas of `u32` that a history owns.
//!
//! ```text
//!   Store (one per history, shared by its forks chunk by chunk)
//!   ├── nodes: Pool<[u32; 16]>   16-way radix trie over vertex ids; a leaf slot holds a list run
//!   └── runs:  RunPool           association lists, `[d, second, third, data, ...]`, 12 B an entry
//!   Version { root, height, triangles, vertices }   16 bytes, Copy: one version of the complex
//! ```
//!
//! - **Persistence by a watermark.** Everything below [`Store::freeze`]'s watermark belongs to a
//!   kept version and is never written again: a change path-copies those nodes (as the `Arc` trie
//!   does). Nodes and runs above it belong only to the working version and are changed in place,
//!   so a build that keeps no versions (or every K-th) copies nothing it need not, and frees the
//!   association lists it replaces for reuse.
//! - **Sharing between histories.** A [`Pool`] is a vector of `Arc` chunks. [`Store::fork`] clones
//!   the vector (one reference count per chunk, not per node); the first write into a shared chunk
//!   copies that chunk. Dropping a history drops its chunks: its memory comes back, while chunks
//!   a fork still uses stay alive.
//! - **Data** on a triangle is a `u32` (a face id for the hull; the caller keeps what it indexes).

use std::sync::Arc;

mod diff;
mod file;

/// The empty slot / no value.
pub const NIL: u32 = u32::MAX;

/// A chunked arena of `Copy` values addressed by `u32`, shared between forks chunk by chunk.
#[derive(Clone, Debug)]
pub struct Pool<T: Copy + Default, const BITS: u32> {
    chunks: Vec<Arc<[T]>>,
    len: u32,
    /// Where full-size chunks come from, made ahead by another thread (none: made here).
    supply: Option<Arc<ChunkSupply<T>>>,
}

impl<T: Copy + Default, const BITS: u32> Default for Pool<T, BITS> {
    fn default() -> Self {
        Pool { chunks: Vec::new(), len: 0, supply: None }
    }
}

/// Full-size chunks of default values made ahead, by a thread with time to spare, for the pools
/// of a store written on another thread: a new chunk's allocation, its filling and its pages'
/// first-touch faults then cost the thread that makes them, not the one writing the store (a
/// quarter of a persistent Delaunay's store work, measured). A pool takes one only when it
/// would make a chunk of that size; nothing a version holds depends on where a chunk came from.
#[derive(Debug)]
pub struct ChunkSupply<T> {
    chunks: std::sync::Mutex<Vec<Arc<[T]>>>,
    len: usize,
    made: std::sync::atomic::AtomicUsize,
}

impl<T: Copy + Default> ChunkSupply<T> {
    /// A supply of chunks of `len` values (the pools' chunk size: `1 << BITS`).
    #[must_use]
    pub fn new(len: usize) -> Arc<ChunkSupply<T>> {
        Arc::new(ChunkSupply { chunks: std::sync::Mutex::new(Vec::new()), len, made: Default::default() })
    }

    /// A chunk made ahead, if one waits.
    fn take(&self) -> Option<Arc<[T]>> {
        self.chunks.lock().ok()?.pop()
    }

    /// Makes chunks until `keep` wait (each made outside the lock); the number made.
    pub fn top_up(&self, keep: usize) -> usize {
        let have = self.chunks.lock().map_or(keep, |c| c.len());
        for _ in have..keep {
            let chunk: Arc<[T]> = std::iter::repeat_n(T::default(), self.len).collect();
            if let Ok(mut c) = self.chunks.lock() {
                c.push(chunk);
            }
        }
        let n = keep.saturating_sub(have);
        self.made.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        n
    }

    /// The chunks made so far.
    #[must_use]
    pub fn made(&self) -> usize {
        self.made.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl<T: Copy + Default, const BITS: u32> Pool<T, BITS> {
    const CHUNK: u32 = 1 << BITS;
    const MASK: u32 = (1 << BITS) - 1;

    /// The number of slots handed out.
    #[must_use]
    pub fn len(&self) -> u32 {
        self.len
    }

    /// Whether no slot has been handed out.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The value at `i` (`i < len`).
    #[inline]
    #[must_use]
    pub fn get(&self, i: u32) -> T {
        self.chunks[(i >> BITS) as usize][(i & Self::MASK) as usize]
    }

    /// The value at `i` (`i < len`), by reference (no copy of a large `T`).
    #[inline]
    #[must_use]
    pub fn at(&self, i: u32) -> &T {
        &self.chunks[(i >> BITS) as usize][(i & Self::MASK) as usize]
    }

    /// `n` values from `i`, within one chunk.
    #[inline]
    #[must_use]
    pub fn slice(&self, i: u32, n: u32) -> &[T] {
        let o = (i & Self::MASK) as usize;
        &self.chunks[(i >> BITS) as usize][o..o + n as usize]
    }

    /// The chunk holding `i`, writable (a chunk shared with another history is copied first).
    #[inline]
    fn chunk_mut(&mut self, c: usize) -> &mut [T] {
        let arc = &mut self.chunks[c];
        if Arc::get_mut(arc).is_none() {
            *arc = Arc::from(&arc[..]);
        }
        Arc::get_mut(arc).unwrap_or(&mut [])
    }

    /// The value at `i`, writable.
    #[inline]
    pub fn get_mut(&mut self, i: u32) -> &mut T {
        let o = (i & Self::MASK) as usize;
        &mut self.chunk_mut((i >> BITS) as usize)[o]
    }

    /// `n` values from `i` (one chunk), writable.
    #[inline]
    pub fn slice_mut(&mut self, i: u32, n: u32) -> &mut [T] {
        let o = (i & Self::MASK) as usize;
        &mut self.chunk_mut((i >> BITS) as usize)[o..o + n as usize]
    }

    /// Hands out `n` (`1 ..= 2^BITS`) consecutive slots in one chunk, default-initialised.
    pub fn alloc(&mut self, n: u32) -> u32 {
        debug_assert!(n >= 1 && n <= Self::CHUNK);
        let off = self.len & Self::MASK;
        if self.len > 0 && off != 0 && off + n > Self::CHUNK {
            // does not fit in the rest of this chunk: start the next one
            self.len = (self.len | Self::MASK) + 1;
        }
        let start = self.len;
        let end = start + n;
        let c = (start >> BITS) as usize;
        let need = ((end - 1) & Self::MASK) as usize + 1;
        if c == self.chunks.len() {
            // the first chunk starts small and grows (a small history stays small); later ones
            // are made at full size, in one allocation
            let size =
                if c == 0 { need.next_power_of_two().max(16).min(Self::CHUNK as usize) } else { Self::CHUNK as usize };
            let made = if c == 0 { None } else { self.supply.as_ref().and_then(|s| s.take()) };
            match made {
                // made ahead: unshared and full of default values, as one made here would be
                Some(chunk) if chunk.len() == size => self.chunks.push(chunk),
                _ => self.chunks.push(std::iter::repeat_n(T::default(), size).collect()),
            }
        } else if self.chunks[c].len() < need {
            let size = need.next_power_of_two().min(Self::CHUNK as usize);
            let old = &self.chunks[c];
            self.chunks[c] = old.iter().copied().chain(std::iter::repeat_n(T::default(), size - old.len())).collect();
        }
        self.len = end;
        start
    }

    /// Appends one value; its index.
    pub fn push(&mut self, v: T) -> u32 {
        let i = self.alloc(1);
        *self.get_mut(i) = v;
        i
    }

    /// Bytes held by the chunks (shared chunks counted in full). O(1): every chunk after the
    /// first is made at full size.
    #[must_use]
    pub fn bytes(&self) -> usize {
        match self.chunks.len() {
            0 => 0,
            n => (self.chunks[0].len() + (n - 1) * Self::CHUNK as usize) * std::mem::size_of::<T>(),
        }
    }
}

/// Runs of `u32` (a length word, then the values) in a [`Pool`], with free lists for the runs the
/// working version gives up. Runs longer than a chunk live in their own allocations.
#[derive(Clone, Debug, Default)]
pub struct RunPool {
    pool: Pool<u32, 14>,
    big: Vec<Arc<[u32]>>,
    free: Vec<Vec<u32>>,
    frozen: u32,
    frozen_big: u32,
}

const BIG: u32 = 1 << 31;
const EXACT_CLASSES: u32 = 256;

impl RunPool {
    /// The size class of a run of `n` words (header included), and its rounded size.
    fn class(n: u32) -> (usize, u32) {
        if n <= EXACT_CLASSES {
            (n as usize, n)
        } else {
            ((EXACT_CLASSES + n.div_ceil(64)) as usize, n.div_ceil(64) * 64)
        }
    }

    /// The values of run `r` (`NIL`: none).
    #[inline]
    #[must_use]
    pub fn get(&self, r: u32) -> &[u32] {
        if r == NIL {
            return &[];
        }
        if r & BIG != 0 {
            let b = &self.big[(r & !BIG) as usize];
            return &b[1..];
        }
        let n = self.pool.get(r);
        self.pool.slice(r + 1, n)
    }

    /// A new run holding `values`; its handle (`NIL` for no values).
    pub fn put(&mut self, values: &[u32]) -> u32 {
        if values.is_empty() {
            return NIL;
        }
        let n = values.len() as u32 + 1;
        if n > (1 << 14) {
            let mut v = Vec::with_capacity(values.len() + 1);
            v.push(values.len() as u32);
            v.extend_from_slice(values);
            self.big.push(Arc::from(v));
            return BIG | (self.big.len() as u32 - 1);
        }
        let (class, size) = Self::class(n);
        let r = match self.free.get_mut(class).and_then(Vec::pop) {
            Some(r) => r,
            None => self.pool.alloc(size),
        };
        let s = self.pool.slice_mut(r, n);
        s[0] = values.len() as u32;
        s[1..].copy_from_slice(values);
        r
    }

    /// Gives run `r` back when no kept version can see it (it was made after the last freeze).
    pub fn release(&mut self, r: u32) {
        if r == NIL {
            return;
        }
        if r & BIG != 0 {
            let i = r & !BIG;
            if i >= self.frozen_big {
                self.big[i as usize] = Arc::from([]);
            }
            return;
        }
        if r < self.frozen {
            return;
        }
        let (class, _) = Self::class(self.pool.get(r) + 1);
        if self.free.len() <= class {
            self.free.resize_with(class + 1, Vec::new);
        }
        self.free[class].push(r);
    }

    /// Whether run `r` may be changed in place (no kept version can see it).
    #[must_use]
    pub fn is_own(&self, r: u32) -> bool {
        r != NIL && if r & BIG != 0 { r & !BIG >= self.frozen_big } else { r >= self.frozen }
    }

    /// The values of an own run, writable.
    pub fn get_mut(&mut self, r: u32) -> &mut [u32] {
        if r & BIG != 0 {
            let b = &mut self.big[(r & !BIG) as usize];
            if Arc::get_mut(b).is_none() {
                *b = Arc::from(&b[..]);
            }
            return Arc::get_mut(b).map_or(&mut [], |s| &mut s[1..]);
        }
        let n = self.pool.get(r);
        self.pool.slice_mut(r + 1, n)
    }

    /// Makes every run made so far immutable (part of a kept version).
    pub fn freeze(&mut self) {
        self.frozen = self.pool.len();
        self.frozen_big = self.big.len() as u32;
        // the free runs stay free: no version refers to them
    }

    /// A copy that shares every run; writes go to new chunks (or copies of shared ones).
    #[must_use]
    pub fn fork(&self) -> RunPool {
        let mut f = self.clone();
        f.freeze();
        f.free.clear();
        f
    }

    /// Bytes held.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.pool.bytes() + self.big.iter().map(|b| b.len() * 4 + 16).sum::<usize>()
    }
}

/// One version of a lean complex: 16 bytes, `Copy`. Read it through the [`Store`] it was made in
/// (or a fork of that store).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Version {
    root: u32,
    height: u32,
    triangles: u32,
    vertices: u32,
}

impl Version {
    /// Trie nodes a lookup in this version visits (its height plus one; 0 when empty): what the
    /// lean record counts as its key comparisons, beside the list entries it compares.
    #[inline]
    #[must_use]
    pub fn depth(&self) -> u64 {
        if self.root == NIL { 0 } else { u64::from(self.height) + 1 }
    }
}

impl Default for Version {
    fn default() -> Self {
        Version { root: NIL, height: 0, triangles: 0, vertices: 0 }
    }
}

impl Version {
    /// The empty complex.
    #[must_use]
    pub fn empty() -> Self {
        Self::default()
    }
    /// The number of triangles.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.triangles as usize
    }
    /// The number of vertices.
    #[must_use]
    pub fn vertices(&self) -> usize {
        self.vertices as usize
    }
    /// Sets the triangle count (the caller's replace knows it).
    pub fn set_triangles(&mut self, t: usize) {
        self.triangles = t as u32;
    }
}

const W: u32 = 4;
const SLOTS: u32 = 1 << W;

#[inline]
fn digit(k: u32, level: u32) -> u32 {
    ((u64::from(k) >> (W * level)) & u64::from(SLOTS - 1)) as u32
}

/// A node with every slot.
const FULL: u32 = (1 << SLOTS) - 1;

/// The number of set bits of a 16-bit bitmap: WebAssembly has an instruction for it; a portable
/// x86-64 build has none (no `popcnt` before x86-64-v2), so there it is two table loads.
#[inline]
fn ones(m: u32) -> u32 {
    #[cfg(target_arch = "wasm32")]
    {
        m.count_ones()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        const BYTE: [u8; 256] = {
            let mut t = [0u8; 256];
            let mut i = 0;
            while i < 256 {
                t[i] = (i as u32).count_ones() as u8;
                i += 1;
            }
            t
        };
        u32::from(BYTE[(m & 0xff) as usize]) + u32::from(BYTE[(m >> 8 & 0xff) as usize])
    }
}

/// The number of slots before `bit` in bitmap `bm`.
#[inline]
fn rank(bm: u32, bit: u32) -> u32 {
    ones(bm & (bit - 1))
}

/// The trie's nodes, compressed: a node is `[bitmap, child...]`, one child per set bit of its
/// 16-bit bitmap, in digit order (as in a hash array mapped trie), so that a sparse node costs
/// what it holds: a copied path over scattered vertex ids is a few words a level, not 64 bytes.
/// Nodes made after the freeze watermark are changed in place; a node that grows or shrinks
/// moves, and its old place goes back to a free list of its size.
#[derive(Clone, Debug, Default)]
struct NodePool {
    pool: Pool<u32, 14>,
    free: [Vec<u32>; SLOTS as usize + 2],
    frozen: u32,
}

impl NodePool {
    #[inline]
    fn size(&self, x: u32) -> u32 {
        ones(self.pool.get(x)) + 1
    }

    /// Node `x`'s words, copied (room for one more child), and how many there are.
    #[inline]
    fn words(&self, x: u32) -> ([u32; SLOTS as usize + 1], usize) {
        let mut w = [0u32; SLOTS as usize + 1];
        let n = self.size(x) as usize;
        w[..n].copy_from_slice(self.pool.slice(x, n as u32));
        (w, n)
    }

    /// A node holding `words` (`[bitmap, children...]`).
    fn make(&mut self, words: &[u32]) -> u32 {
        let n = words.len() as u32;
        let x = match self.free[n as usize].pop() {
            Some(x) => x,
            None => self.pool.alloc(n),
        };
        self.pool.slice_mut(x, n).copy_from_slice(words);
        x
    }

    /// Gives node `x` back if no kept version can see it.
    fn release(&mut self, x: u32) {
        if x >= self.frozen {
            let n = self.size(x);
            self.free[n as usize].push(x);
        }
    }

    /// Node `x` with the slot for digit `bit` (absent) added, holding `child`: a new node; the
    /// old one is released.
    fn with_child(&mut self, x: u32, bit: u32, child: u32) -> u32 {
        let (mut w, n) = self.words(x);
        let rank = rank(w[0], bit) as usize + 1;
        w.copy_within(rank..n, rank + 1);
        w[rank] = child;
        w[0] |= bit;
        self.release(x);
        self.make(&w[..=n])
    }

    /// Node `x` without the slot for digit `bit` (present): a new node; the old one released.
    fn without_child(&mut self, x: u32, bit: u32) -> u32 {
        let (mut w, n) = self.words(x);
        let rank = rank(w[0], bit) as usize + 1;
        w.copy_within(rank + 1..n, rank);
        w[0] &= !bit;
        self.release(x);
        self.make(&w[..n - 1])
    }

    /// An own copy of node `x` (itself if it is own).
    fn own(&mut self, x: u32) -> u32 {
        if x >= self.frozen {
            return x;
        }
        let (w, n) = self.words(x);
        self.make(&w[..n])
    }

    /// The child of node `x` for digit `d`, `NIL` if none.
    #[inline]
    fn child(&self, x: u32, d: u32) -> u32 {
        let bm = self.pool.get(x);
        if bm == FULL {
            // a full node (the usual one in a dense trie): no rank to count
            return self.pool.get(x + 1 + d);
        }
        let bit = 1u32 << d;
        if bm & bit == 0 {
            return NIL;
        }
        self.pool.get(x + 1 + rank(bm, bit))
    }
}

/// The arenas of a family of lean complexes (one history and what it shares with its forks).
#[derive(Clone, Debug)]
pub struct Store {
    nodes: NodePool,
    /// Words per list entry: 3 (`second, third, data`) or 2 (`second, third`: a complex whose
    /// triangles carry no data).
    stride: usize,
    /// The association lists: runs of `(second, third, data)` triples (or pairs).
    pub lists: RunPool,
}

impl Default for Store {
    fn default() -> Self {
        Store { nodes: NodePool::default(), stride: 3, lists: RunPool::default() }
    }
}

impl Store {
    /// An empty store whose triangles each carry a `u32` of data.
    #[must_use]
    pub fn new() -> Self {
        Store::default()
    }

    /// An empty store whose triangles carry no data (lists of `(second, third)` pairs, 8 bytes
    /// an entry); [`find_edge`](Store::find_edge) and the walks give `NIL` for the data.
    #[must_use]
    pub fn without_data() -> Self {
        Store { stride: 2, ..Store::default() }
    }

    /// Words per list entry (3 with data, 2 without).
    #[must_use]
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Makes every node and list made so far part of the kept versions: later changes copy them.
    pub fn freeze(&mut self) {
        self.nodes.frozen = self.nodes.pool.len();
        self.lists.freeze();
    }

    /// A store sharing every version of this one (O(chunks)); its changes are its own.
    #[must_use]
    pub fn fork(&self) -> Store {
        let mut nodes = self.nodes.clone();
        nodes.frozen = nodes.pool.len();
        for f in &mut nodes.free {
            f.clear();
        }
        nodes.pool.supply = None;
        let mut lists = self.lists.fork();
        lists.pool.supply = None;
        Store { nodes, stride: self.stride, lists }
    }

    /// The chunk size of the store's arenas, in words (what a [`ChunkSupply`] for it makes).
    pub const CHUNK_WORDS: usize = 1 << 14;

    /// Takes the arenas' new full-size chunks from `supply` while it has some (`None`: makes
    /// them here again). For a store written on one thread while another has time to spare.
    pub fn set_supply(&mut self, supply: Option<Arc<ChunkSupply<u32>>>) {
        self.nodes.pool.supply.clone_from(&supply);
        self.lists.pool.supply = supply;
    }

    /// Bytes held by the arenas.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.nodes.pool.bytes() + self.lists.bytes()
    }

    /// Bytes held by the trie's nodes and by the lists, apart.
    #[must_use]
    pub fn bytes_apart(&self) -> (usize, usize) {
        (self.nodes.pool.bytes(), self.lists.bytes())
    }

    /// The list run of vertex `a` in `v` (`NIL` if `a` is not a vertex).
    #[inline]
    #[must_use]
    pub fn run(&self, v: &Version, a: u32) -> u32 {
        if v.root == NIL || (W * (v.height + 1) < 32 && a >> (W * (v.height + 1)) != 0) {
            return NIL;
        }
        let mut x = v.root;
        let mut level = v.height;
        loop {
            x = self.nodes.child(x, digit(a, level));
            if x == NIL || level == 0 {
                return x;
            }
            level -= 1;
        }
    }

    /// The association list of `a`: `(second, third, data)` triples (pairs without data), flat.
    #[inline]
    #[must_use]
    pub fn list(&self, v: &Version, a: u32) -> &[u32] {
        self.lists.get(self.run(v, a))
    }

    /// The triangle `(a, b, w)` on the oriented edge `(a, b)`: `(w, data)` (`NIL` data in a store
    /// without data).
    #[inline]
    #[must_use]
    pub fn find_edge(&self, v: &Version, a: u32, b: u32) -> Option<(u32, u32)> {
        let s = self.stride;
        self.list(v, a).chunks_exact(s).find(|e| e[0] == b).map(|e| (e[1], if s == 3 { e[2] } else { NIL }))
    }

    /// Sets vertex `a`'s list run to `run` (`NIL` removes `a`); returns the run it had. Copies
    /// the frozen nodes on the path, changes own nodes in place.
    pub fn set_run(&mut self, v: &mut Version, a: u32, run: u32) -> u32 {
        if v.root == NIL {
            if run == NIL {
                return NIL;
            }
            v.height = 0;
            v.root = self.nodes.make(&[0]);
        }
        while W * (v.height + 1) < 32 && a >> (W * (v.height + 1)) != 0 {
            v.root = self.nodes.make(&[1, v.root]);
            v.height += 1;
        }
        v.root = self.nodes.own(v.root);
        // `parent`: the word that points at `x` (NIL: the version's root)
        let mut parent = NIL;
        let mut x = v.root;
        let mut level = v.height;
        loop {
            let bit = 1u32 << digit(a, level);
            let bm = self.nodes.pool.get(x);
            if bm & bit == 0 {
                if run == NIL {
                    return NIL;
                }
                // a new path down to the leaf slot
                let mut child = run;
                for l in 0..level {
                    child = self.nodes.make(&[1 << digit(a, l), child]);
                }
                let nx = self.nodes.with_child(x, bit, child);
                self.repoint(v, parent, nx);
                v.vertices += 1;
                return NIL;
            }
            let at = x + 1 + if bm == FULL { digit(a, level) } else { rank(bm, bit) };
            let c = self.nodes.pool.get(at);
            if level == 0 {
                if run == NIL {
                    let nx = self.nodes.without_child(x, bit);
                    self.repoint(v, parent, nx);
                    v.vertices -= 1;
                } else {
                    *self.nodes.pool.get_mut(at) = run;
                }
                return c;
            }
            let oc = self.nodes.own(c);
            if oc != c {
                *self.nodes.pool.get_mut(at) = oc;
            }
            parent = at;
            x = oc;
            level -= 1;
        }
    }

    fn repoint(&mut self, v: &mut Version, parent: u32, x: u32) {
        if parent == NIL {
            v.root = x;
        } else {
            *self.nodes.pool.get_mut(parent) = x;
        }
    }

    /// Replaces `a`'s list by `entries` (flat triples; empty removes `a`), giving back the old
    /// list's run when no kept version sees it.
    pub fn set_list(&mut self, v: &mut Version, a: u32, entries: &[u32]) {
        let run = self.lists.put(entries);
        let old = self.set_run(v, a, run);
        self.lists.release(old);
    }

    /// Calls `f(apex, run)` for every vertex in ascending order.
    pub fn for_each_run(&self, v: &Version, f: &mut dyn FnMut(u32, u32)) {
        fn walk(s: &Store, x: u32, base: u32, level: u32, f: &mut dyn FnMut(u32, u32)) {
            let mut bm = s.nodes.pool.get(x);
            let mut at = x + 1;
            while bm != 0 {
                let i = bm.trailing_zeros();
                bm &= bm - 1;
                let c = s.nodes.pool.get(at);
                at += 1;
                let k = base | (u64::from(i) << (W * level)) as u32;
                if level == 0 { f(k, c) } else { walk(s, c, k, level - 1, f) }
            }
        }
        if v.root != NIL {
            walk(self, v.root, 0, v.height, f);
        }
    }

    /// Every triangle once, as `([a, b, c], data)` with `a` its smallest vertex, in the order of
    /// [`Complex::triangles_with_data`](crate::Complex::triangles_with_data): by apex, then list.
    pub fn for_each_triangle(&self, v: &Version, f: &mut dyn FnMut([u32; 3], u32)) {
        self.for_each_run(v, &mut |a, run| {
            for e in self.lists.get(run).chunks_exact(self.stride) {
                if a < e[0] && a < e[1] {
                    f([a, e[0], e[1]], if self.stride == 3 { e[2] } else { NIL });
                }
            }
        });
    }

    /// The vertices, ascending.
    #[must_use]
    pub fn vertex_ids(&self, v: &Version) -> Vec<u32> {
        let mut out = Vec::with_capacity(v.vertices());
        self.for_each_run(v, &mut |a, _| out.push(a));
        out
    }

    /// Adds triangle `(a, b, c)` with `data` (three rotations appended to their lists). For
    /// building small complexes; the caller keeps the complex valid.
    pub fn add_triangle(&mut self, v: &mut Version, t: [u32; 3], data: u32) {
        let [a, b, c] = t;
        for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
            let mut l = self.list(v, x).to_vec();
            l.extend_from_slice(&[y, z, data][..self.stride]);
            self.set_list(v, x, &l);
        }
        v.triangles += 1;
    }

    /// Sets the data of triangle `t` under all three rotations, in place in each list.
    /// Whether the triangle was there (false too in a store without data).
    pub fn update_data(&mut self, v: &mut Version, t: [u32; 3], data: u32) -> bool {
        if self.stride != 3 {
            return false;
        }
        let [a, b, c] = t;
        let mut found = true;
        for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
            let mut l = self.list(v, x).to_vec();
            match l.chunks_exact_mut(3).find(|e| e[0] == y && e[1] == z) {
                Some(e) => e[2] = data,
                None => found = false,
            }
            self.set_list(v, x, &l);
        }
        found
    }
}

mod replace;
pub use file::Seen;
pub use replace::{ListOp, ReplaceScratch};

#[cfg(test)]
mod tests;
