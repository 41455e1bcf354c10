//! The record's writer: versions committed to the lean store, natively on a second thread, with the bytes they hold.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The record side of a build: the lean store, the working version and every version made.
pub(super) struct Recorder {
    pub(super) store: LeanRecord,
    pub(super) ver: Version,
    pub(super) versions: Vec<Version>,
    /// The record's key comparisons up to each version (trie nodes visited, list entries
    /// compared: [`LeanRecord::replace_cached`]'s count), cumulative.
    pub(super) keys: Vec<u64>,
    pub(super) ids: Ids,
    /// Each sample's list run in the working version (`NIL`: not a vertex).
    pub(super) runs: Vec<u32>,
    pub(super) scratch: ReplaceScratch,
    /// What the record holds and how many versions it has, for the build's memory budget (the
    /// record may be on another thread).
    pub(super) held: Arc<Held>,
}

/// The record's bytes and versions, as the record side last saw them.
#[derive(Default, Debug)]
pub(super) struct Held {
    pub(super) bytes: std::sync::atomic::AtomicU64,
    pub(super) versions: std::sync::atomic::AtomicU64,
    /// Bytes and versions when the build started (a resumed build starts with its prefix's).
    pub(super) start: std::sync::atomic::AtomicU64,
    pub(super) start_versions: std::sync::atomic::AtomicU64,
    /// Key comparisons so far.
    pub(super) keys: std::sync::atomic::AtomicU64,
}

impl Recorder {
    /// A recorder going on from `ver` (the last of `versions`), its table of runs `runs`, with
    /// what it holds now published as the build's start.
    pub(super) fn new(
        store: LeanRecord,
        ver: Version,
        versions: Vec<Version>,
        keys: Vec<u64>,
        ids: Ids,
        runs: Vec<u32>,
    ) -> Recorder {
        use std::sync::atomic::Ordering::Relaxed;
        let rec = Recorder {
            store,
            ver,
            versions,
            keys,
            ids,
            runs,
            scratch: ReplaceScratch::default(),
            held: Arc::default(),
        };
        rec.publish();
        rec.held.start.store(rec.bytes(), Relaxed);
        rec.held.start_versions.store(rec.versions.len() as u64, Relaxed);
        rec
    }

    pub(super) fn bytes(&self) -> u64 {
        (self.store.bytes()
            + self.versions.capacity() * std::mem::size_of::<Version>()
            + self.keys.capacity() * 8
            + self.runs.capacity() * 4) as u64
    }
    pub(super) fn publish(&self) {
        use std::sync::atomic::Ordering::Relaxed;
        self.held.bytes.store(self.bytes(), Relaxed);
        self.held.versions.store(self.versions.len() as u64, Relaxed);
        self.held.keys.store(self.keys.last().copied().unwrap_or(0), Relaxed);
    }
}

impl Recorder {
    /// One version: the triangles removed and added (keys), then frozen and kept.
    pub(super) fn commit(&mut self, removed: &[[u32; 3]], added: &[([u32; 3], u32)]) {
        let ids = self.ids;
        if ids.off_grid {
            // a new vertex off the grid: its place in the table of runs
            let top = added.iter().flat_map(|t| t.0).max().map_or(0, |k| ids.sample(k) as usize + 1);
            if top > self.runs.len() {
                self.runs.resize(top, NIL);
            }
        }
        let at = move |k: u32| ids.sample(k) as usize;
        let keys =
            self.store.replace_cached(&mut self.ver, removed, added, &mut self.scratch, Some((&mut self.runs, &at)));
        self.store.freeze();
        self.versions.push(self.ver);
        self.keys.push(self.keys.last().copied().unwrap_or(0) + keys);
    }
}

/// Versions waiting to be committed: each insertion's removed and added triangles, flat.
#[derive(Default)]
pub(super) struct Batch {
    pub(super) removed: Vec<[u32; 3]>,
    pub(super) added: Vec<([u32; 3], u32)>,
    /// Per version, where its removed and added triangles end.
    pub(super) ends: Vec<(u32, u32)>,
}

impl Batch {
    pub(super) fn apply_to(&self, r: &mut Recorder) {
        let (mut a, mut b) = (0usize, 0usize);
        for &(ra, rb) in &self.ends {
            r.commit(&self.removed[a..ra as usize], &self.added[b..rb as usize]);
            (a, b) = (ra as usize, rb as usize);
        }
        r.publish();
    }
}

/// Where versions go: committed in line (one core), or by a second thread that commits batches
/// while this one goes on inserting (versions are immutable once made, so the two sides share
/// nothing but the batches): [`ptri_geom::apart`], whose thread is the standard library's
/// natively, or one of a pool the host set up ([`set_record_spawner`]).
pub(super) enum Sink {
    Live(apart::Sink<Recorder, Batch>),
    /// Only while switching.
    Gone,
}

impl apart::Batch<Recorder> for Batch {
    fn apply(self, r: &mut Recorder) {
        self.apply_to(r);
    }
}

/// Whether builds may record on a thread apart (the default); see [`record_apart`].
static APART: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Whether the builds started from now on record their versions on a second thread while the
/// first inserts (`true`, the default, where the machine has two cores or a pool is set) or in
/// line on the one thread (`false`: one core's work, as `ptri terrain --threads 1` asks). The
/// versions are the same either way. Returns the setting it replaced.
pub fn record_apart(apart: bool) -> bool {
    APART.swap(apart, std::sync::atomic::Ordering::Relaxed)
}

impl Sink {
    pub(super) fn new(r: Recorder) -> Sink {
        Sink::Live(apart::Sink::new(r, APART.load(std::sync::atomic::Ordering::Relaxed), 8))
    }

    pub(super) fn send(&mut self, b: Batch) {
        if let Sink::Live(s) = self {
            s.send(b);
        }
    }

    /// Every version committed: the recorder back (the thread, if any, done with it).
    pub(super) fn join(self) -> Recorder {
        match self {
            Sink::Live(s) => s.join(),
            Sink::Gone => unreachable_recorder(),
        }
    }
}

/// Where `std::thread` cannot start the record thread (WebAssembly, whose threads are the host's
/// workers), builds hand their record to `spawn` instead (the hull's store too: one spawner for
/// every build); returns false if one was set before (the first stays).
#[cfg(feature = "pool")]
pub fn set_record_spawner(spawn: Spawner) -> bool {
    apart::set_spawner(spawn)
}
#[cfg(feature = "pool")]
pub use apart::Spawner;
use ptri_geom::apart;

#[cold]
pub(super) fn unreachable_recorder() -> ! {
    // the recorder is kept by the sink until it is joined: reached only if it was joined twice, a bug
    panic!("ptri-terrain: internal error: the record of a build was lost")
}
