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
/// nothing but the batches). Natively the thread is the standard library's; where it cannot start
/// one (WebAssembly), a pool the host set up runs it ([`set_record_spawner`]).
pub(super) enum Sink {
    Inline(Box<Recorder>),
    #[cfg(not(target_arch = "wasm32"))]
    Thread {
        tx: std::sync::mpsc::SyncSender<Batch>,
        done: std::thread::JoinHandle<Option<Recorder>>,
    },
    /// On a thread of the host's pool: the recorder comes back through `back`.
    #[cfg(feature = "pool")]
    Pooled(pool::Side),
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
        // a pool the host set up comes first (the threaded WebAssembly build's; a test's natively)
        #[cfg(feature = "pool")]
        let r = match pool::start(Box::new(r)) {
            Ok(side) => return Sink::Pooled(side),
            Err(r) => *r,
        };
        #[cfg(not(target_arch = "wasm32"))]
        if std::thread::available_parallelism().map_or(1, usize::from) > 1 {
            let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(8);
            let (give, take) = std::sync::mpsc::channel::<Recorder>();
            let spawned = std::thread::Builder::new()
                .name("ptri-terrain-record".into())
                .spawn(move || record_batches(&take, &rx));
            // the recorder goes to the thread only once it runs: if none could start, it stays
            if let Ok(done) = spawned {
                if let Err(back) = give.send(r) {
                    return Sink::Inline(Box::new(back.0));
                }
                return Sink::Thread { tx, done };
            }
        }
        Sink::Inline(Box::new(r))
    }

    pub(super) fn send(&mut self, b: Batch) {
        match self {
            Sink::Inline(r) => b.apply(r),
            #[cfg(not(target_arch = "wasm32"))]
            Sink::Thread { tx, .. } => {
                if let Err(e) = tx.send(b) {
                    // the record thread is gone (it panicked): say so where it is joined
                    drop(e);
                }
            }
            #[cfg(feature = "pool")]
            Sink::Pooled(side) => side.send(b),
            Sink::Gone => {}
        }
    }

    /// Every version committed: the recorder back (the thread, if any, joined).
    pub(super) fn join(self) -> Recorder {
        match self {
            Sink::Inline(r) => *r,
            #[cfg(not(target_arch = "wasm32"))]
            Sink::Thread { tx, done } => {
                drop(tx);
                match done.join() {
                    Ok(Some(r)) => r,
                    Ok(None) => unreachable_recorder(),
                    Err(e) => std::panic::resume_unwind(e),
                }
            }
            #[cfg(feature = "pool")]
            Sink::Pooled(side) => side.join().unwrap_or_else(|| unreachable_recorder()),
            Sink::Gone => unreachable_recorder(),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
/// The record thread's loop: the recorder, then batches until the build hangs up; the recorder back.
fn record_batches(
    take: &std::sync::mpsc::Receiver<Recorder>,
    rx: &std::sync::mpsc::Receiver<Batch>,
) -> Option<Recorder> {
    let mut r = take.recv().ok();
    while let Ok(b) = rx.recv() {
        if let Some(r) = r.as_mut() {
            b.apply(r);
        }
    }
    r
}

#[cfg(feature = "pool")]
pub use pool::{Spawner, set_record_spawner};

/// The record on a thread of a pool the host set up (WebAssembly's workers). Its queues wait on a
/// mutex and condition variables: the standard library's channels park the thread, and a parked
/// pool thread of the threaded wasm build was never woken (measured: `recv` on a worker slept
/// through the sends; condition variables wake).
#[cfg(feature = "pool")]
mod pool {
    use super::{Batch, Recorder};
    use std::collections::VecDeque;
    use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock};

    /// Runs a job on another thread of a pool; false if it cannot (then the build records in line).
    pub type Spawner = fn(Box<dyn FnOnce() + Send + 'static>) -> bool;

    static SPAWNER: OnceLock<Spawner> = OnceLock::new();

    /// Where `std::thread` cannot start the record thread (WebAssembly, whose threads are the
    /// host's workers), builds hand their record to `spawn` instead: the WebAssembly binding sets
    /// it once its worker pool runs. Returns false if one was set before (the first stays).
    pub fn set_record_spawner(spawn: Spawner) -> bool {
        SPAWNER.set(spawn).is_ok()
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
        fn push(&self, t: T) -> Result<(), T> {
            let mut g = self.lock();
            while g.0.len() >= self.cap && !g.1 {
                g = self.emptied.wait(g).unwrap_or_else(std::sync::PoisonError::into_inner);
            }
            if g.1 {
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
        fn close(&self) {
            self.lock().1 = true;
            self.filled.notify_all();
            self.emptied.notify_all();
        }
        /// Queues `t` if there is room now; never waits.
        fn try_push(&self, t: T) -> Result<(), T> {
            let mut g = self.lock();
            if g.1 || g.0.len() >= self.cap {
                return Err(t);
            }
            g.0.push_back(t);
            self.filled.notify_one();
            Ok(())
        }
        /// Closes the queue and gives its first item, if it holds one; never waits.
        fn close_taking(&self) -> Option<T> {
            let mut g = self.lock();
            g.1 = true;
            let t = g.0.pop_front();
            self.filled.notify_all();
            self.emptied.notify_all();
            t
        }
        /// Closes the queue and gives every item it holds; never waits.
        fn close_draining(&self) -> Vec<T> {
            let mut g = self.lock();
            g.1 = true;
            let all = g.0.drain(..).collect();
            self.filled.notify_all();
            self.emptied.notify_all();
            all
        }
    }

    /// The build's side of a record running on the pool. A job waits in the pool's queue until a
    /// thread is free, and the pool's threads may all be busy with records of other builds that
    /// wait on this very thread (the caller's next slice of another build): so the build never
    /// waits for a job that has not started. Where the queue of batches is full, or at the end,
    /// and the job has not yet taken the recorder, the build takes it back and records in line.
    pub(in crate::build::lean) struct Side {
        batches: Arc<Queue<Batch>>,
        give: Arc<Queue<Box<Recorder>>>,
        back: Arc<Queue<Option<Box<Recorder>>>>,
        /// The recorder, taken back from a job that had not started.
        inline: Option<Box<Recorder>>,
    }

    /// The record of `r` on the pool, or `r` back if there is no pool or it refused the job.
    pub(super) fn start(r: Box<Recorder>) -> Result<Side, Box<Recorder>> {
        let Some(spawn) = SPAWNER.get() else { return Err(r) };
        let batches = Queue::<Batch>::new(8);
        let give = Queue::<Box<Recorder>>::new(1);
        let back = Queue::<Option<Box<Recorder>>>::new(1);
        give.push(r)?;
        let (b, g, k) = (Arc::clone(&batches), Arc::clone(&give), Arc::clone(&back));
        let job = Box::new(move || {
            // none: the build took its recorder back before this job started (it records in line)
            let Some(mut r) = g.pop() else {
                let _ = k.push(None);
                return;
            };
            while let Some(batch) = b.pop() {
                batch.apply(&mut r);
            }
            // nobody waits for it if the build was dropped: nothing to say then
            let _ = k.push(Some(r));
        });
        if spawn(job) {
            return Ok(Side { batches, give, back, inline: None });
        }
        // refused: the job was dropped with its queues' ends, and the recorder is still queued
        match give.close_taking() {
            Some(r) => Err(r),
            None => super::unreachable_recorder(),
        }
    }

    impl Side {
        pub(super) fn send(&mut self, b: Batch) {
            if let Some(r) = self.inline.as_mut() {
                return b.apply(r);
            }
            if let Err(b) = self.batches.try_push(b) {
                match self.take_back() {
                    Some(r) => b.apply(r),
                    // the job runs: it empties the queue (closed only by join or drop, after the last send)
                    None => {
                        let _ = self.batches.push(b);
                    }
                }
            }
        }
        /// The recorder, if the job has not started: the batches it would have applied applied here.
        fn take_back(&mut self) -> Option<&mut Recorder> {
            if self.inline.is_none() {
                let mut r = self.give.close_taking()?;
                for b in self.batches.close_draining() {
                    b.apply(&mut r);
                }
                self.inline = Some(r);
            }
            self.inline.as_deref_mut()
        }
        /// Every batch committed: the recorder back.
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
    // the recorder is sent before the thread's handle is kept, and kept by the thread until it
    // returns it: a bug if reached
    panic!("ptri-terrain: internal error: the record of a build was lost")
}
