//! The lean record in a history file ([`ptri_geom::file`]): its arenas as they are, chunk by
//! chunk (a chunk two stores share is written once, and shared again when read), so that reading
//! it back is only copying words. What is read is checked before any version is used: every
//! node and run a version reaches lies inside its arena, every vertex is below the vertex bound
//! and every datum passes the caller's check, so that no lookup or walk of a loaded version can
//! index out of bounds.

use super::{FULL, NIL, NodePool, Pool, RunPool, Store, Version, W, ones};
use ptri_geom::file::{FileError, Reader, Writer, malformed};

impl<const BITS: u32> Pool<u32, BITS> {
    /// Writes the pool: its length and its chunks.
    pub fn write(&self, w: &mut Writer) {
        w.u32(self.len);
        w.len(self.chunks.len());
        for c in &self.chunks {
            w.shared_u32s(c);
        }
    }

    /// Reads a pool written by [`write`](Self::write), checking its chunks' sizes.
    ///
    /// # Errors
    /// A chunk of the wrong size, a length beyond the chunks.
    pub fn read(r: &mut Reader<'_>, what: &str) -> Result<Self, FileError> {
        let len = r.u32(what)?;
        let n = r.len(4, what)?;
        let mut chunks = Vec::with_capacity(n);
        for i in 0..n {
            let c = r.shared_u32s(what)?;
            let ok = if i == 0 {
                c.len().is_power_of_two() && c.len() <= Self::CHUNK as usize
            } else {
                c.len() == Self::CHUNK as usize
            };
            if !ok {
                return Err(malformed(format!("{what}: chunk {i} holds {} words", c.len())));
            }
            chunks.push(c);
        }
        // chunk `c` holds the slots from `c * CHUNK`; only the first may be short (a run that
        // did not fit in its rest started the next chunk)
        let cap = match chunks.len() {
            0 => 0,
            1 => chunks[0].len() as u64,
            k => k as u64 * u64::from(Self::CHUNK),
        };
        if u64::from(len) > cap || (len == 0) != chunks.is_empty() {
            return Err(malformed(format!("{what}: {len} slots in {cap}")));
        }
        Ok(Pool { chunks, len, supply: None })
    }

    /// Whether `n` slots from `i` lie in one chunk, below the length.
    fn holds(&self, i: u32, n: u32) -> bool {
        let c = (i >> BITS) as usize;
        let o = (i & Self::MASK) as usize;
        u64::from(i) + u64::from(n) <= u64::from(self.len)
            && c < self.chunks.len()
            && o + n as usize <= self.chunks[c].len()
    }
}

impl RunPool {
    /// Writes the runs (the free lists are not written: a loaded pool is read, or forked).
    pub fn write(&self, w: &mut Writer) {
        self.pool.write(w);
        w.len(self.big.len());
        for b in &self.big {
            w.shared_u32s(b);
        }
    }

    /// Reads runs written by [`write`](Self::write), all of them frozen (part of kept versions).
    ///
    /// # Errors
    /// As [`Pool::read`].
    pub fn read(r: &mut Reader<'_>, what: &str) -> Result<Self, FileError> {
        let pool = Pool::read(r, what)?;
        let n = r.len(4, what)?;
        let mut big = Vec::with_capacity(n);
        for _ in 0..n {
            let b = r.shared_u32s(what)?;
            if b.is_empty() || b[0] as usize != b.len() - 1 {
                // a released big run is empty; any other has its length word
                if !b.is_empty() {
                    return Err(malformed(format!("{what}: a long run's length word is {}", b[0])));
                }
            }
            big.push(b);
        }
        let (frozen, frozen_big) = (pool.len, big.len() as u32);
        Ok(RunPool { pool, big, free: Vec::new(), frozen, frozen_big })
    }

    /// Whether `r` is a run of this pool (or `NIL`), and its values if so.
    #[must_use]
    pub fn checked(&self, r: u32) -> Option<&[u32]> {
        if r == NIL {
            return Some(&[]);
        }
        if r & super::BIG != 0 {
            let b = self.big.get((r & !super::BIG) as usize)?;
            return if b.is_empty() { None } else { Some(&b[1..]) };
        }
        if !self.pool.holds(r, 1) {
            return None;
        }
        let n = self.pool.get(r);
        if n == 0 || !self.pool.holds(r, n.checked_add(1)?) {
            return None;
        }
        Some(self.get(r))
    }
}

impl NodePool {
    fn write(&self, w: &mut Writer) {
        self.pool.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, FileError> {
        let pool = Pool::read(r, "trie nodes")?;
        let frozen = pool.len;
        Ok(NodePool { pool, free: Default::default(), frozen })
    }
}

impl Store {
    /// Writes the arenas.
    pub fn write(&self, w: &mut Writer) {
        w.len(self.stride);
        self.nodes.write(w);
        self.lists.write(w);
    }

    /// Reads arenas written by [`write`](Store::write): everything in them frozen, as in a kept
    /// history. Check each version read against it with [`check_version`](Store::check_version).
    ///
    /// # Errors
    /// As [`Pool::read`]; a stride other than 2 or 3.
    pub fn read(r: &mut Reader<'_>) -> Result<Store, FileError> {
        let stride = r.u32("the lists' stride")? as usize;
        if stride != 2 && stride != 3 {
            return Err(malformed(format!("list entries of {stride} words")));
        }
        let nodes = NodePool::read(r)?;
        let lists = RunPool::read(r, "association lists")?;
        Ok(Store { nodes, stride, lists })
    }

    /// Checks that version `v` can be read through this store: every node and list it reaches
    /// lies in the arenas, its vertices (trie keys and list entries) pass `vertex_ok`, each
    /// list's data passes `data_ok`, its counts are at most what `vertices` vertices hold. `seen` ([`Store::seen`]) holds the nodes already
    /// checked at each level (the versions of one history share most nodes): O(new nodes and
    /// lists).
    ///
    /// # Errors
    /// What is out of place.
    pub fn check_version(
        &self,
        v: &Version,
        vertices: u32,
        vertex_ok: &impl Fn(u32) -> bool,
        data_ok: &impl Fn(u32) -> bool,
        seen: &mut Seen,
    ) -> Result<(), FileError> {
        if v.root == NIL {
            return if v.triangles == 0 && v.vertices == 0 {
                Ok(())
            } else {
                Err(malformed("an empty version counts triangles"))
            };
        }
        if v.height >= 32 / W {
            return Err(malformed(format!("a trie of height {}", v.height)));
        }
        if v.vertices > vertices || u64::from(v.triangles) > 2 * u64::from(vertices) {
            return Err(malformed(format!("a version of {} vertices and {} triangles", v.vertices, v.triangles)));
        }
        self.check_node(v.root, v.height, 0, vertex_ok, data_ok, seen)
    }

    fn check_node(
        &self,
        x: u32,
        level: u32,
        base: u32,
        vertex_ok: &impl Fn(u32) -> bool,
        data_ok: &impl Fn(u32) -> bool,
        seen: &mut Seen,
    ) -> Result<(), FileError> {
        let p = &self.nodes.pool;
        if !p.holds(x, 1) {
            return Err(malformed(format!("trie node {x} is outside the arena")));
        }
        // a node is checked once, for the one place in the trie it has: its level and the key
        // prefix above it (whose low bits are clear: the level goes there)
        let tag = base | (level + 1);
        let mark = &mut seen.0[x as usize];
        if *mark == tag {
            return Ok(());
        }
        if *mark != 0 {
            return Err(malformed(format!("trie node {x} is reached along two paths")));
        }
        *mark = tag;
        let bm = p.get(x);
        if bm > FULL || !p.holds(x, ones(bm) + 1) {
            return Err(malformed(format!("trie node {x} (bitmap {bm:#x}) is outside the arena")));
        }
        let mut at = x + 1;
        let mut m = bm;
        while m != 0 {
            let i = m.trailing_zeros();
            m &= m - 1;
            let c = p.get(at);
            at += 1;
            let k = u64::from(base) | (u64::from(i) << (W * level));
            if level == 0 {
                if k > u64::from(u32::MAX) || !vertex_ok(k as u32) {
                    return Err(malformed(format!("vertex {k} is not one of the history's")));
                }
                if c & super::BIG == 0 && c != NIL && c < self.lists.pool.len() {
                    // a list is checked once, however many copied leaves hold it
                    let (w, b) = ((c / 64) as usize, c % 64);
                    if seen.1[w] >> b & 1 != 0 {
                        continue;
                    }
                    seen.1[w] |= 1 << b;
                }
                let list = self.lists.checked(c).ok_or_else(|| malformed(format!("list run {c} of vertex {k}")))?;
                if !list.len().is_multiple_of(self.stride) {
                    return Err(malformed(format!("vertex {k}'s list of {} words", list.len())));
                }
                for e in list.chunks_exact(self.stride) {
                    if !vertex_ok(e[0]) || !vertex_ok(e[1]) || (self.stride == 3 && !data_ok(e[2])) {
                        return Err(malformed(format!("vertex {k}'s list entry {e:?}")));
                    }
                }
            } else {
                self.check_node(c, level - 1, k as u32, vertex_ok, data_ok, seen)?;
            }
        }
        Ok(())
    }
}

/// The trie nodes [`Store::check_version`] has checked (each with its place: key prefix and
/// level), and the lists (a bit each).
pub struct Seen(Vec<u32>, Vec<u64>);

impl Store {
    /// No node checked yet.
    #[must_use]
    pub fn seen(&self) -> Seen {
        Seen(vec![0; self.nodes.pool.len() as usize], vec![0; self.lists.pool.len().div_ceil(64) as usize])
    }
}

impl Version {
    /// The version's four words (root, height, triangles, vertices), for a file.
    #[must_use]
    pub fn to_words(&self) -> [u32; 4] {
        [self.root, self.height, self.triangles, self.vertices]
    }
    /// A version from [`to_words`](Self::to_words); check it with [`Store::check_version`]
    /// before reading it.
    #[must_use]
    pub fn from_words(w: [u32; 4]) -> Version {
        Version { root: w[0], height: w[1], triangles: w[2], vertices: w[3] }
    }
    /// Writes the version's four words.
    pub fn write(&self, w: &mut Writer) {
        for x in self.to_words() {
            w.u32(x);
        }
    }
    /// Reads a version written by [`write`](Self::write) (check it with
    /// [`Store::check_version`] before reading it).
    ///
    /// # Errors
    /// Past the end.
    pub fn read(r: &mut Reader<'_>) -> Result<Version, FileError> {
        Ok(Version::from_words([r.u32("a version")?, r.u32("a version")?, r.u32("a version")?, r.u32("a version")?]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptri_geom::file::Kind;

    fn octahedron() -> (Store, Version) {
        let mut s = Store::new();
        let mut v = Version::empty();
        for (i, t) in [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1], [5, 2, 1], [5, 3, 2], [5, 4, 3], [5, 1, 4]]
            .into_iter()
            .enumerate()
        {
            s.add_triangle(&mut v, t, i as u32 * 100);
        }
        s.freeze();
        (s, v)
    }

    #[test]
    fn a_pool_whose_first_chunk_stayed_short_comes_back() {
        let mut runs = RunPool::default();
        let small = runs.put(&[7; 3000]);
        // does not fit in the first chunk's rest: the next chunk starts, the first stays short
        let big = runs.put(&[9; 15000]);
        let mut w = Writer::new(Kind::Hull, 0);
        runs.write(&mut w);
        let file = w.finish();
        let back = RunPool::read(&mut Reader::open(&file, Kind::Hull).unwrap(), "runs").unwrap();
        assert_eq!(back.checked(small).unwrap(), &[7; 3000][..]);
        assert_eq!(back.checked(big).unwrap(), &[9; 15000][..]);
    }

    #[test]
    fn a_store_comes_back_word_for_word_and_checked() {
        let (s, v) = octahedron();
        let mut f = s.fork();
        let mut v2 = v;
        f.update_data(&mut v2, [0, 1, 2], 7);
        let mut w = Writer::new(Kind::Hull, 0);
        s.write(&mut w);
        f.write(&mut w);
        let file = w.finish();
        let mut r = Reader::open(&file, Kind::Hull).unwrap();
        let (a, b) = (Store::read(&mut r).unwrap(), Store::read(&mut r).unwrap());
        r.end().unwrap();
        let tri = |s: &Store, v: &Version| {
            let mut out = Vec::new();
            s.for_each_triangle(v, &mut |t, d| out.push((t, d)));
            out
        };
        assert_eq!(tri(&a, &v), tri(&s, &v));
        assert_eq!(tri(&b, &v2), tri(&f, &v2));
        assert_eq!(tri(&b, &v), tri(&s, &v));
        let ok = |d: u32| d <= 700;
        let six = |x: u32| x < 6;
        a.check_version(&v, 6, &six, &ok, &mut a.seen()).unwrap();
        b.check_version(&v2, 6, &six, &ok, &mut b.seen()).unwrap();
        // too few vertices, a bad datum, a root outside the arena: named
        assert!(a.check_version(&v, 6, &|x| x < 5, &ok, &mut a.seen()).is_err());
        assert!(a.check_version(&v, 6, &six, &|d| d < 700, &mut a.seen()).is_err());
        let mut words = v.to_words();
        words[0] = 1 << 20;
        assert!(a.check_version(&Version::from_words(words), 6, &six, &ok, &mut a.seen()).is_err());
        words = v.to_words();
        words[1] = 9;
        assert!(a.check_version(&Version::from_words(words), 6, &six, &ok, &mut a.seen()).is_err());
    }
}
