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
    pub(super) fn apply(&self, r: &mut Recorder) {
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
/// nothing but the batches). The thread is the standard library's natively, or one of a pool the
/// host set up ([`set_record_spawner`]; WebAssembly cannot start one itself); the same queues
/// either way ([`apart`]).
pub(super) enum Sink {
    Inline(Box<Recorder>),
    /// On a thread apart: the recorder comes back when it is joined.
    Apart(apart::Side),
    /// Only while switching.
    Gone,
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
        if !APART.load(std::sync::atomic::Ordering::Relaxed) {
            return Sink::Inline(Box::new(r));
        }
        match apart::start(Box::new(r)) {
            Ok(side) => Sink::Apart(side),
            Err(r) => Sink::Inline(r),
        }
    }

    pub(super) fn send(&mut self, b: Batch) {
        match self {
            Sink::Inline(r) => b.apply(r),
            Sink::Apart(side) => side.send(b),
            Sink::Gone => {}
        }
    }

    /// Every version committed: the recorder back (the thread, if any, done with it).
    pub(super) fn join(self) -> Recorder {
        match self {
            Sink::Inline(r) => *r,
            Sink::Apart(side) => side.join().unwrap_or_else(|| unreachable_recorder()),
            Sink::Gone => unreachable_recorder(),
        }
    }
}

#[cfg(feature = "pool")]
pub use apart::{Spawner, set_record_spawner};

/// The record on a thread apart: a standard thread natively, or a thread of a pool the host set up
/// (WebAssembly's workers). Its queues wait on a mutex and condition variables: the standard
/// library's channels park the thread, and a parked pool thread of the threaded wasm build was
/// never woken (measured: `recv` on a worker slept through the sends; condition variables wake).
mod apart {
    use super::{Batch, Recorder};
    use std::collections::VecDeque;
    use std::sync::{Arc, Condvar, Mutex, MutexGuard};

    /// Runs a job on another thread; false if it cannot (then the build records in line).
    pub type Spawner = fn(Box<dyn FnOnce() + Send + 'static>) -> bool;

    #[cfg(feature = "pool")]
    static SPAWNER: std::sync::OnceLock<Spawner> = std::sync::OnceLock::new();

    /// Where `std::thread` cannot start the record thread (WebAssembly, whose threads are the
    /// host's workers), builds hand their record to `spawn` instead: the WebAssembly binding sets
    /// it once its worker pool runs (a host's pool comes before standard threads). Returns false
    /// if one was set before (the first stays).
    #[cfg(feature = "pool")]
    pub fn set_record_spawner(spawn: Spawner) -> bool {
        SPAWNER.set(spawn).is_ok()
    }

    /// The host's pool if it set one; else, where there are two cores, a standard thread.
    fn spawner() -> Option<Spawner> {
        #[cfg(feature = "pool")]
        if let Some(s) = SPAWNER.get() {
            return Some(*s);
        }
        #[cfg(not(target_arch = "wasm32"))]
        if std::thread::available_parallelism().map_or(1, usize::from) > 1 {
            return Some(std_thread);
        }
        None
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn std_thread(job: Box<dyn FnOnce() + Send + 'static>) -> bool {
        std::thread::Builder::new().name("ptri-terrain-record".into()).spawn(job).is_ok()
    }

    /// A queue of at most `cap` items; closed, it takes no more and gives what it holds.
    struct Queue<T> {
        held: Mutex<(VecDeque<T>, bool)>,
        filled: Condvar,
        emptied: Condvar,
        cap: usize,
    }

    impl<T> Queue<T> {
        fn new(cap: usize) -> Arc<Queue<T>> {
            Arc::new(Queue {
                held: Mutex::new((VecDeque::new(), false)),
                filled: Condvar::new(),
                emptied: Condvar::new(),
                cap,
            })
        }
        fn lock(&self) -> MutexGuard<'_, (VecDeque<T>, bool)> {
            // a poisoned lock only means the other side panicked: its items are still whole
            self.held.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
        }
        /// Queues `t`, waiting for room if `wait` (else giving it back when full); closed, gives it back.
        fn push(&self, t: T, wait: bool) -> Result<(), T> {
            let mut g = self.lock();
            while wait && g.0.len() >= self.cap && !g.1 {
                g = self.emptied.wait(g).unwrap_or_else(std::sync::PoisonError::into_inner);
            }
            if g.1 || g.0.len() >= self.cap {
                return Err(t);
            }
            g.0.push_back(t);
            self.filled.notify_one();
            Ok(())
        }
        fn pop(&self) -> Option<T> {
            let mut g = self.lock();
            loop {
                if let Some(t) = g.0.pop_front() {
                    self.emptied.notify_one();
                    return Some(t);
                }
                if g.1 {
                    return None;
                }
                g = self.filled.wait(g).unwrap_or_else(std::sync::PoisonError::into_inner);
            }
        }
        /// Closes the queue (waking every waiter) and gives what `f` takes of the items; never waits.
        fn close_with<R>(&self, f: impl FnOnce(&mut VecDeque<T>) -> R) -> R {
            let mut g = self.lock();
            g.1 = true;
            let r = f(&mut g.0);
            self.filled.notify_all();
            self.emptied.notify_all();
            r
        }
        fn close(&self) {
            self.close_with(|_| ());
        }
    }

    /// The build's side of a record on a thread apart. A pool's job waits in the pool's queue
    /// until a thread is free, and the pool's threads may all be busy with records of other builds
    /// that wait on this very thread (the caller's next slice of another build): so the build never
    /// waits for a job that has not started. Where the queue of batches is full, or at the end,
    /// and the job has not yet taken the recorder, the build takes it back and records in line.
    pub(in crate::build::lean) struct Side {
        batches: Arc<Queue<Batch>>,
        give: Arc<Queue<Box<Recorder>>>,
        back: Arc<Queue<Option<Box<Recorder>>>>,
        /// The recorder, taken back from a job that had not started.
        inline: Option<Box<Recorder>>,
    }

    /// Closes the job's queues when it ends, panicking or not: the build then never waits on it.
    struct Ends(Arc<Queue<Batch>>, Arc<Queue<Option<Box<Recorder>>>>);

    impl Drop for Ends {
        fn drop(&mut self) {
            self.0.close();
            self.1.close();
        }
    }

    /// The record of `r` on a thread apart, or `r` back if there is none or it refused the job.
    pub(super) fn start(r: Box<Recorder>) -> Result<Side, Box<Recorder>> {
        let Some(spawn) = spawner() else { return Err(r) };
        let batches = Queue::<Batch>::new(8);
        let give = Queue::<Box<Recorder>>::new(1);
        let back = Queue::<Option<Box<Recorder>>>::new(1);
        give.push(r, false)?;
        let (g, ends) = (Arc::clone(&give), Ends(Arc::clone(&batches), Arc::clone(&back)));
        let job = Box::new(move || {
            // none: the build took its recorder back before this job started (it records in line)
            let Some(mut r) = g.pop() else { return };
            while let Some(batch) = ends.0.pop() {
                batch.apply(&mut r);
            }
            // nobody waits for it if the build was dropped: nothing to say then
            let _ = ends.1.push(Some(r), false);
        });
        if spawn(job) {
            return Ok(Side { batches, give, back, inline: None });
        }
        // refused: the job was dropped with its queues' ends, and the recorder is still queued
        match give.close_with(VecDeque::pop_front) {
            Some(r) => Err(r),
            None => super::unreachable_recorder(),
        }
    }

    impl Side {
        pub(super) fn send(&mut self, b: Batch) {
            if let Some(r) = self.inline.as_mut() {
                return b.apply(r);
            }
            if let Err(b) = self.batches.push(b, false) {
                match self.take_back() {
                    Some(r) => b.apply(r),
                    // the job runs: it empties the queue (closed only by join, drop or the job's
                    // end, after which the batch has nowhere to go: join says the record was lost)
                    None => {
                        let _ = self.batches.push(b, true);
                    }
                }
            }
        }
        /// The recorder, if the job has not started: the batches it would have applied applied here.
        fn take_back(&mut self) -> Option<&mut Recorder> {
            if self.inline.is_none() {
                let mut r = self.give.close_with(VecDeque::pop_front)?;
                for b in self.batches.close_with(std::mem::take) {
                    b.apply(&mut r);
                }
                self.inline = Some(r);
            }
            self.inline.as_deref_mut()
        }
        /// Every batch committed: the recorder back (none if the job panicked).
        pub(super) fn join(mut self) -> Option<Recorder> {
            if self.take_back().is_some() {
                return self.inline.take().map(|r| *r);
            }
            self.batches.close();
            self.back.pop().flatten().map(|r| *r)
        }
    }

    impl Drop for Side {
        fn drop(&mut self) {
            // a build dropped unjoined: the record job ends once it has taken what is queued
            self.batches.close();
            self.give.close();
        }
    }
}

#[cold]
pub(super) fn unreachable_recorder() -> ! {
    // the recorder is queued before the job starts, and kept by the job until it returns it (or
    // taken back before it starts): reached only if the record's thread panicked, a bug
    panic!("ptri-terrain: internal error: the record of a build was lost (its thread panicked)")
}
