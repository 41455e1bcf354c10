//! A build on two threads whose history is the serial one: this thread plans every step on a
//! mirror of the current surface ([`engine::mirror`]: the lit faces, the push, the horizon, the
//! light's next pick), and a thread apart ([`ptri_geom::apart`]) makes each step on the lean
//! store — the same lookups, counted as the serial build counts them, the same tent — and keeps
//! its version, record and counters. Both threads do their share of every step; they share only
//! the batches of planned steps. Any light: the picks read the faces that have points, which the
//! mirror tells as the store does.

use super::construction::{held_by, index_step, keep_step, pick_on};
#[allow(clippy::wildcard_imports)]
use super::*;
use crate::engine::mirror::{self, Mirror};
use ptri_complex::lean::Version;
use ptri_geom::apart;

/// The mirror of a build on two threads, kept between calls to `advance`.
pub(super) struct Mirrored {
    mirror: Mirror,
    scratch: Scratch<Mirror>,
    /// The steps the mirror has made (it is the surface after them).
    at: usize,
}

/// The store's side: the lean store, the working version and what the serial build keeps of
/// each step.
struct Keeper {
    start: usize,
    retention: Retention,
    surface: Lean,
    ver: Version,
    scratch: Scratch<Lean>,
    records: Vec<LeanRecord>,
    rec_buf: Vec<u32>,
    kept: Kept<Version>,
    per_step: Vec<StepCounters>,
    cumulative: StepCounters,
    /// The store's counts of the steps made here.
    ops: u64,
    keys: u64,
    error: Option<HullError>,
    /// The bytes it holds, as of its last batch (for the build's memory budget).
    held: Arc<std::sync::atomic::AtomicU64>,
}

/// Planned steps, one after another ([`mirror::encode`]).
struct Steps {
    words: Vec<u32>,
    /// Where the emptied buffer goes back, for a later batch (fresh pages cost the planning
    /// thread their faults).
    spare: Arc<std::sync::Mutex<Vec<Vec<u32>>>>,
}

/// The steps a batch carries at most.
const BATCH: usize = 64;

impl apart::Batch<Keeper> for Steps {
    fn apply(self, k: &mut Keeper) {
        let mut at = 0;
        while at < self.words.len() && k.error.is_none() {
            let step = mirror::decode(&self.words, &mut at, &mut k.scratch);
            if let Err(e) = k.make(&step) {
                k.error = Some(e);
            }
        }
        let held = held_by(&k.surface, &k.records, &k.rec_buf, &k.per_step);
        k.held.store(held, std::sync::atomic::Ordering::Relaxed);
        let mut words = self.words;
        words.clear();
        if let Ok(mut spare) = self.spare.lock() {
            spare.push(words);
        }
    }
}

impl Keeper {
    /// The decoded step made on the store, and kept.
    fn make(&mut self, d: &mirror::Decoded) -> Result<(), HullError> {
        mirror::look_up(&self.surface, &self.ver, &mut self.scratch)?;
        let rec = engine::commit(
            &mut self.surface,
            &mut self.ver,
            &d.plan,
            d.first_id,
            &mut self.scratch,
            &mut self.rec_buf,
        )?;
        let (ops, keys) = <Lean as FaceStore>::counted(&self.scratch.store);
        self.ops += ops;
        self.keys += keys;
        keep_step(
            self.start,
            self.retention,
            &mut self.surface,
            &self.ver,
            &mut self.records,
            &mut self.kept,
            &mut self.per_step,
            &mut self.cumulative,
            rec,
            (ops, keys, d.tests),
        );
        Ok(())
    }
}

impl Construction<Lean> {
    /// [`advance`](Self::advance) on two threads: steps planned here on the mirror, made and
    /// kept on the store by a thread apart (in line where there is none). A memory budget is
    /// checked every 64 steps against what the store apart last said it holds (a few batches
    /// behind: the build stops a few hundred steps later than on one thread, never with a step
    /// half made).
    pub(super) fn advance_apart(&mut self, max_steps: usize) -> Result<usize, HullError> {
        if let Some(e) = self.over_budget() {
            return Err(e);
        }
        let held = Arc::new(std::sync::atomic::AtomicU64::new(self.held_bytes()));
        let steps_now = self.records.len();
        let mut m = match self.mirrored.take() {
            Some(m) if m.at == steps_now => m,
            _ => {
                let mirror = Mirror::of(&self.surface, &self.ver)?;
                Box::new(Mirrored { mirror, scratch: Scratch::default(), at: steps_now })
            }
        };
        let keeper = Keeper {
            start: self.o.start,
            retention: self.o.retention,
            surface: std::mem::take(&mut self.surface),
            ver: self.ver,
            scratch: std::mem::take(&mut self.scratch),
            records: std::mem::take(&mut self.records),
            rec_buf: std::mem::take(&mut self.rec_buf),
            kept: std::mem::replace(&mut self.kept, Kept::new(self.o.retention, self.o.start)),
            per_step: std::mem::take(&mut self.per_step),
            cumulative: self.cumulative,
            ops: 0,
            keys: 0,
            error: None,
            held: Arc::clone(&held),
        };
        let mut sink = apart::Sink::<Keeper, Steps>::new(keeper, true, 8);
        let points = Arc::clone(&self.o.frame.points);
        let center = self.o.frame.center;
        let spare = Arc::new(std::sync::Mutex::new(Vec::new()));
        let fresh = |spare: &std::sync::Mutex<Vec<Vec<u32>>>| {
            spare.lock().ok().and_then(|mut s| s.pop()).unwrap_or_else(|| Vec::with_capacity(BATCH * 64))
        };
        let mut words = fresh(&spare);
        let (mut taken, mut in_batch, mut ended) = (0, 0, false);
        let mut result = Ok(());
        let (mut over, mut cancelled) = (false, false);
        let Mirrored { mirror, scratch, .. } = &mut *m;
        while taken < max_steps {
            if self
                .max_bytes
                .is_some_and(|max| taken % 64 == 0 && held.load(std::sync::atomic::Ordering::Relaxed) > max)
            {
                over = true;
                break;
            }
            if taken % LOOK_EVERY == 0 && self.looked() {
                cancelled = true;
                break;
            }
            let Some((p, f0, id0)) = pick_on(&self.o, &mut self.nonempty, &mut self.rng, mirror) else {
                ended = true;
                break;
            };
            let t0 = kernel::counts().0;
            let space = engine::Space { pts: &points, c: &center, ext: &self.o.frame.ext };
            let plan = match engine::plan(mirror, &(), space, engine::Source { p, f0, face0: id0 }, scratch) {
                Ok(plan) => plan,
                Err(e) => {
                    result = Err(e);
                    break;
                }
            };
            let tests = kernel::counts().0 - t0;
            mirror::encode(scratch, &plan, self.next_face, tests, &mut words);
            let mut tent = std::mem::take(&mut scratch.tent);
            if let Err(e) = mirror.raise(scratch, &plan, self.next_face, &mut tent) {
                result = Err(e);
                break;
            }
            index_step(
                &mut self.nonempty,
                &mut self.stats,
                &mut self.next_face,
                plan.h as u32,
                plan.work,
                &mut tent,
                mirror,
            );
            scratch.tent = tent;
            taken += 1;
            in_batch += 1;
            if in_batch == BATCH {
                let full = std::mem::replace(&mut words, fresh(&spare));
                sink.send(Steps { words: full, spare: Arc::clone(&spare) });
                in_batch = 0;
            }
        }
        if !words.is_empty() {
            sink.send(Steps { words, spare: Arc::clone(&spare) });
        }
        let k = sink.join();
        self.surface = k.surface;
        self.ver = k.ver;
        self.scratch = k.scratch;
        self.records = k.records;
        self.rec_buf = k.rec_buf;
        self.kept = k.kept;
        self.per_step = k.per_step;
        self.cumulative = k.cumulative;
        self.stats.dict_ops += k.ops;
        self.stats.key_comparisons += k.keys;
        if let Some(e) = k.error {
            return Err(e);
        }
        result?;
        if ended {
            self.finish_steps();
            return Ok(taken);
        }
        m.at = self.records.len();
        self.mirrored = Some(m);
        if cancelled {
            return Err(HullError::Cancelled { steps: self.records.len() });
        }
        match self.over_budget() {
            Some(e) if over => Err(e),
            _ => Ok(taken),
        }
    }
}
