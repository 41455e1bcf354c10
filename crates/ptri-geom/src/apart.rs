//! Work handed to a thread apart, batch by batch: a build goes on while a second thread applies
//! what it sends to a recorder it owns for the while (the terrain's persistent record, the
//! hull's persistent store). The thread is the standard library's natively, or one of a pool the
//! host set up ([`set_spawner`]; WebAssembly cannot start one itself).
//!
//! The queues wait on a mutex and condition variables: the standard library's channels park the
//! thread, and a parked pool thread of the threaded wasm build was never woken (measured: `recv`
//! on a worker slept through the sends; condition variables wake). A pool's job waits in the
//! pool's queue until a thread is free, and the pool's threads may all be busy with jobs of other
//! builds that wait on this very thread: so a build never waits for a job that has not started.
//! Where the queue of batches is full, or at the end, and the job has not yet taken the recorder,
//! the build takes it back and applies the batches in line.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};

/// A batch of work for recorder `R`.
pub trait Batch<R>: Send + 'static {
    /// Applies the batch to the recorder.
    fn apply(self, r: &mut R);
}

/// Runs a job on another thread; false if it cannot (then the build records in line).
pub type Spawner = fn(Box<dyn FnOnce() + Send + 'static>) -> bool;

static SPAWNER: std::sync::OnceLock<Spawner> = std::sync::OnceLock::new();

/// Where `std::thread` cannot start a thread (WebAssembly, whose threads are the host's
/// workers), builds hand their jobs to `spawn` instead: the WebAssembly binding sets it once its
/// worker pool runs (a host's pool comes before standard threads). Returns false if one was set
/// before (the first stays).
pub fn set_spawner(spawn: Spawner) -> bool {
    SPAWNER.set(spawn).is_ok()
}

/// The host's pool if it set one; else, where there are two cores, a standard thread.
fn spawner() -> Option<Spawner> {
    if let Some(s) = SPAWNER.get() {
        return Some(*s);
    }
    #[cfg(not(target_arch = "wasm32"))]
    if std::thread::available_parallelism().map_or(1, usize::from) > 1 {
        return Some(std_thread);
    }
    None
}

/// Whether a job started now would have a thread apart: a host's pool or a second core.
#[must_use]
pub fn available() -> bool {
    spawner().is_some()
}

#[cfg(not(target_arch = "wasm32"))]
fn std_thread(job: Box<dyn FnOnce() + Send + 'static>) -> bool {
    std::thread::Builder::new().name("ptri-apart".into()).spawn(job).is_ok()
}

/// How long a build whose queue is full waits for a job that has not started before it takes
/// the recorder back.
const START_WAIT: std::time::Duration = std::time::Duration::from_millis(50);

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
    /// Queues `t`, waiting about `within` at most for room (in ten waits: WebAssembly has no
    /// clock to read, only waits that time out); closed or still full, gives it back.
    fn push_within(&self, t: T, within: std::time::Duration) -> Result<(), T> {
        let mut g = self.lock();
        for _ in 0..10 {
            if g.0.len() < self.cap || g.1 {
                break;
            }
            g = self.emptied.wait_timeout(g, within / 10).unwrap_or_else(std::sync::PoisonError::into_inner).0;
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

/// The build's side of a recorder on a thread apart.
pub struct Side<R: Send + 'static, B: Batch<R>> {
    batches: Arc<Queue<B>>,
    give: Arc<Queue<Box<R>>>,
    back: Arc<Queue<Option<Box<R>>>>,
    /// The recorder, taken back from a job that had not started.
    inline: Option<Box<R>>,
}

/// Closes the job's queues when it ends, panicking or not: the build then never waits on it.
struct Ends<R, B>(Arc<Queue<B>>, Arc<Queue<Option<Box<R>>>>);

impl<R, B> Drop for Ends<R, B> {
    fn drop(&mut self) {
        self.0.close();
        self.1.close();
    }
}

/// Recorder `r` on a thread apart, at most `cap` batches queued for it; or `r` back if there is
/// no thread apart or it refused the job.
///
/// # Errors
/// The recorder, given back, where no thread takes it: apply the batches in line.
pub fn start<R: Send + 'static, B: Batch<R>>(r: Box<R>, cap: usize) -> Result<Side<R, B>, Box<R>> {
    let Some(spawn) = spawner() else { return Err(r) };
    let batches = Queue::<B>::new(cap.max(1));
    let give = Queue::<Box<R>>::new(1);
    let back = Queue::<Option<Box<R>>>::new(1);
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
        None => lost(),
    }
}

impl<R: Send + 'static, B: Batch<R>> Side<R, B> {
    /// Hands `b` to the thread apart (applied here if its job has not started and the queue is full).
    pub fn send(&mut self, b: B) {
        if let Some(r) = self.inline.as_mut() {
            return b.apply(r);
        }
        let Err(b) = self.batches.push(b, false) else { return };
        // full: a job not started yet is most often starting (a thread's start or wake-up takes
        // longer than a build takes to fill the queue); it gets a moment before the batches are
        // taken back (measured: natively, a third of 100K-point builds took their store back)
        if let Err(b) = self.batches.push_within(b, START_WAIT) {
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
    fn take_back(&mut self) -> Option<&mut R> {
        if self.inline.is_none() {
            let mut r = self.give.close_with(VecDeque::pop_front)?;
            for b in self.batches.close_with(std::mem::take) {
                b.apply(&mut r);
            }
            self.inline = Some(r);
        }
        self.inline.as_deref_mut()
    }
    /// Every batch applied: the recorder back (none if the job panicked).
    #[must_use]
    pub fn join(mut self) -> Option<Box<R>> {
        if self.take_back().is_some() {
            return self.inline.take();
        }
        self.batches.close();
        self.back.pop().flatten()
    }
}

impl<R: Send + 'static, B: Batch<R>> Drop for Side<R, B> {
    fn drop(&mut self) {
        // a build dropped unjoined: the job ends once it has taken what is queued
        self.batches.close();
        self.give.close();
    }
}

/// Where a recorder went: applied in line (one core), or on a thread apart.
pub enum Sink<R: Send + 'static, B: Batch<R>> {
    /// In line, on the build's thread.
    Inline(Box<R>),
    /// On a thread apart: the recorder comes back when it is joined.
    Apart(Side<R, B>),
}

impl<R: Send + 'static, B: Batch<R>> Sink<R, B> {
    /// Recorder `r` on a thread apart if `apart` and there is one, else in line.
    pub fn new(r: R, apart: bool, cap: usize) -> Sink<R, B> {
        if !apart {
            return Sink::Inline(Box::new(r));
        }
        match start(Box::new(r), cap) {
            Ok(side) => Sink::Apart(side),
            Err(r) => Sink::Inline(r),
        }
    }
    /// Whether the batches go to a thread apart.
    #[must_use]
    pub fn is_apart(&self) -> bool {
        matches!(self, Sink::Apart(side) if side.inline.is_none())
    }
    /// Applies `b`, here or apart.
    pub fn send(&mut self, b: B) {
        match self {
            Sink::Inline(r) => b.apply(r),
            Sink::Apart(side) => side.send(b),
        }
    }
    /// Every batch applied: the recorder back (the thread, if any, done with it).
    #[must_use]
    pub fn join(self) -> R {
        match self {
            Sink::Inline(r) => *r,
            Sink::Apart(side) => *side.join().unwrap_or_else(|| lost()),
        }
    }
}

#[cold]
fn lost() -> ! {
    // the recorder is queued before the job starts, and kept by the job until it returns it (or
    // taken back before it starts): reached only if the job's thread panicked, a bug
    panic!("ptri: internal error: the recorder of a build was lost (its thread panicked)")
}
