//! `ptri`: point distributions, convex hulls with histories, benchmarks and experiments.
//!
//! Errors: exit status 2 and one line on stderr saying what is wrong and where.

mod alloc;
mod bench;
mod delaunay;
mod experiments;
mod mapped;
use ptri_hull::input;
mod terrain;

use clap::{Args, Parser, Subcommand, ValueEnum};
use ptri_complex::backend::{BTree, Ephemeral, RbTree, Trie};
use ptri_hull::export::HullFormat;
use ptri_hull::{
    BuildOptions, ComplexStore, Degenerate, Distribution, FaceStore, Hull, HullError, Lean, Point, Retention, Started,
};
use std::io::{Read, Write};
use std::process::ExitCode;

#[global_allocator]
static GLOBAL: alloc::Counting = alloc::Counting;

#[derive(Parser)]
#[command(name = "ptri", version, about = "Persistent triangulations: bulldozer convex hulls with their full history")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Print points of a distribution in qhull/rbox format.
    Points {
        #[command(flatten)]
        points: Gen,
    },
    /// Build the convex hull of points read from a file, standard input, or a distribution.
    Hull(HullArgs),
    /// Benchmarks (tables with ratios against peers measured in the same run).
    Bench {
        #[command(subcommand)]
        what: BenchCmd,
    },
    /// Reproduce the paper's Figures 4-9 (and footnote 6) as CSV and SVG, and write docs/experiments.md.
    Experiments(experiments::ExperimentArgs),
    /// Approximate a DEM by a Delaunay TIN (greedy insertion), every resolution a version.
    Terrain(terrain::TerrainArgs),
    /// The Delaunay triangulation of 2D points (the lower hull of their lifting), every insertion
    /// a version.
    Delaunay(delaunay::DelaunayArgs),
    /// Write any version of a saved history (`ptri hull --save F`, `ptri terrain --save F`,
    /// `ptri delaunay --save F`), recomputing nothing (a compact hull file, `--save F
    /// --compact`, is replayed: the build's store work, no predicate).
    Open(OpenArgs),
}

#[derive(Args)]
struct OpenArgs {
    /// The history file.
    file: String,
    /// Write version K (0 = the first tetrahedron; default: the last).
    #[arg(long)]
    step: Option<usize>,
    /// Which future of the file (as saved: 0 is the first).
    #[arg(long, default_value_t = 0)]
    future: usize,
    /// Output format (a hull history; written on standard output).
    #[arg(long, value_enum, default_value = "qhull-i")]
    format: Format,
    /// A terrain history: write the version as this mesh (.obj, .stl, .ply or .glb).
    #[arg(long)]
    out: Option<String>,
    /// Check the version written exactly; exit status 2 if it is not a hull of its points (or
    /// not a Delaunay triangulation within its reported error, for a terrain).
    #[arg(long)]
    verify: bool,
    /// Print one JSON object on stderr: the file's versions, bytes and the time to read it.
    #[arg(long)]
    stats: bool,
}

#[derive(Subcommand)]
enum BenchCmd {
    /// Hull build times per backend, with and without history, against qconvex.
    Hull(bench::BenchHullArgs),
    /// Delaunay build times, with and without history, against spade.
    Delaunay(delaunay::BenchDelaunayArgs),
}

#[derive(Args, Clone)]
struct Gen {
    /// Distribution: on-sphere, eq-heavy, pol-heavy, in-ball, bord-heavy.
    #[arg(long)]
    dist: String,
    /// Number of points.
    #[arg(short, long)]
    n: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// `--format`: a file format of the hull crate's (every one of `HullFormat::ALL`, so a new one
/// needs nothing here), or JSON, or nothing.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Format {
    File(HullFormat),
    Json,
    None,
}

const FORMATS: [Format; HullFormat::ALL.len() + 2] = {
    let mut v = [Format::None; HullFormat::ALL.len() + 2];
    let mut i = 0;
    while i < HullFormat::ALL.len() {
        v[i] = Format::File(HullFormat::ALL[i].1);
        i += 1;
    }
    v[i] = Format::Json;
    v
};

impl ValueEnum for Format {
    fn value_variants<'a>() -> &'a [Self] {
        &FORMATS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        use clap::builder::PossibleValue;
        Some(match self {
            Format::File(f) => PossibleValue::new(f.name()).help(f.description()),
            Format::Json => {
                PossibleValue::new("json").help("JSON: vertices and faces (or the lower-dimensional result)")
            }
            Format::None => PossibleValue::new("none").help("Nothing (for timing)"),
        })
    }
}

#[derive(Args)]
struct HullArgs {
    /// Input file (qhull/rbox format or `x y z` lines); `-` for standard input.
    #[arg(long, conflicts_with = "dist")]
    input: Option<String>,
    /// Generate the points instead of reading them.
    #[arg(long, requires = "n")]
    dist: Option<String>,
    /// Number of points to generate.
    #[arg(short, long)]
    n: Option<usize>,
    /// Seed for the points and the build.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output format.
    #[arg(long, value_enum, default_value = "qhull-i")]
    format: Format,
    /// Print one JSON object of counters on stderr.
    #[arg(long)]
    stats: bool,
    /// Engine: `lean` (the fast engine, default), or the reference engine on the paper's complex
    /// with vertex-map backend trie, rbtree, btree or ephemeral (same hull, its own counters).
    #[arg(long, default_value = "lean")]
    backend: String,
    /// Versions kept: full, none, or every:K.
    #[arg(long, default_value = "full")]
    history: String,
    /// Light source of each step: `random` (a random point of a random face, the paper's rule),
    /// `furthest` (that face's point furthest above it, qhull's rule) or `priority` (the pending
    /// point of lowest priority, a hash of the seed and its index: the random-order incremental
    /// hull, whose order does not depend on the state); every engine.
    #[arg(long, default_value = "random")]
    light: String,
    /// Write version K instead of the last (0 = the first tetrahedron); `--verify` checks it.
    #[arg(long)]
    step: Option<usize>,
    /// Threads of the build: 1, one step at a time; 2 (the default where the machine has two
    /// cores), each step planned on this thread (on a mirror of the surface) and made on the
    /// persistent store by a second thread, any light; the versions are the one-thread build's,
    /// word for word (docs/benchmarks.md has the speed). More than 2 do no more without --rounds.
    #[arg(long)]
    threads: Option<usize>,
    /// With `--threads` and `--light priority`: plan rounds of the next steps in parallel instead
    /// (the same versions; on two cores slower than one thread, docs/benchmarks.md).
    #[arg(long)]
    rounds: bool,
    /// Memory budget of the build in bytes (the lean engine): past it the build stops with an
    /// error saying how far it got and how much more it would need.
    #[arg(long)]
    max_bytes: Option<u64>,
    /// Check the last version exactly (a closed convex surface, every face outward, every point on
    /// or below the face its ray from the center leaves through); exit status 2 if it is not.
    #[arg(long)]
    verify: bool,
    /// Save the whole history to this file (the lean engine): `ptri open F --step K` writes any
    /// version of it without building again.
    #[arg(long)]
    save: Option<String>,
    /// With --save: the compact file (the input, the options and one bit per plane-side test,
    /// ~50 bytes a version; opening it replays the build's dictionary work, no predicate) in
    /// place of the full one (the store itself, ~1.4 KB a version; opening it only reads).
    #[arg(long, requires = "save")]
    compact: bool,
}

/// `ptri hull --verify`: set once by the command, read by the builds (one command per process).
static VERIFY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The exact check of a built history's last version, when `--verify` asked for it.
fn check_last<S: ptri_hull::verify::Checkable>(last: &S) -> Option<String> {
    VERIFY
        .load(std::sync::atomic::Ordering::Relaxed)
        .then(|| ptri_hull::verify::check_snapshot(last).err().map(String::from))
        .flatten()
}

/// A user error: exit status 2, one line.
struct UserError(String);

impl From<HullError> for UserError {
    fn from(e: HullError) -> Self {
        UserError(e.to_string())
    }
}

impl From<ptri_delaunay::DelaunayError> for UserError {
    fn from(e: ptri_delaunay::DelaunayError) -> Self {
        UserError(e.to_string())
    }
}

/// The core names each option as its flag, so the message is the flag's.
impl From<ptri_complex::OptionError> for UserError {
    fn from(e: ptri_complex::OptionError) -> Self {
        UserError(format!("--{e}"))
    }
}

fn main() -> ExitCode {
    alloc::configure();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let r = match cli.cmd {
        Cmd::Points { points } => cmd_points(&points),
        Cmd::Hull(a) => cmd_hull(&a),
        Cmd::Bench { what: BenchCmd::Hull(a) } => bench::bench_hull(&a),
        Cmd::Experiments(a) => experiments::run(&a),
        Cmd::Terrain(a) => terrain::run(&a),
        Cmd::Delaunay(a) => delaunay::run(&a),
        Cmd::Open(a) => cmd_open(&a),
        Cmd::Bench { what: BenchCmd::Delaunay(a) } => delaunay::bench(&a),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(UserError(m)) => {
            eprintln!("ptri: error: {m}");
            ExitCode::from(2)
        }
    }
}

fn dist(name: &str) -> Result<Distribution, UserError> {
    name.parse::<Distribution>().map_err(|e| UserError(e.to_string()))
}

fn cmd_points(g: &Gen) -> Result<(), UserError> {
    let pts = dist(&g.dist)?.points(g.n, g.seed);
    let mut out = std::io::stdout().lock();
    out.write_all(input::format_points(&pts).as_bytes()).map_err(|e| UserError(format!("writing output: {e}")))
}

pub(crate) fn parse_history(s: &str) -> Result<Retention, UserError> {
    Ok(s.parse()?)
}

fn read_input(path: &str) -> Result<Vec<Point>, UserError> {
    let mut text = String::new();
    if path == "-" {
        std::io::stdin().read_to_string(&mut text).map_err(|e| UserError(format!("reading standard input: {e}")))?;
    } else {
        text = std::fs::read_to_string(path).map_err(|e| UserError(format!("{path}: {e}")))?;
    }
    let name = if path == "-" { "<stdin>" } else { path };
    input::parse_points(&text).map_err(|e| UserError(format!("{name}: {e}")))
}

/// The result of a build, backend-independent.
pub(crate) struct Built {
    /// What `--verify` found wrong with the written version (`None`: nothing, or not asked).
    pub check: Option<String>,
    pub hull_vertices: usize,
    pub faces: Vec<[u32; 3]>,
    pub degenerate: Option<Degenerate>,
    pub stats: ptri_hull::HullStats,
    pub versions: usize,
    pub retained_bytes: i64,
    /// The history as a file, when asked for (the lean store).
    pub saved: Option<Vec<u8>>,
}

fn degenerate_built(d: Degenerate, retained: i64) -> Built {
    let hull_vertices = d.vertices().len();
    Built {
        check: None,
        hull_vertices,
        faces: Vec::new(),
        degenerate: Some(d),
        stats: Default::default(),
        versions: 1,
        retained_bytes: retained,
        saved: None,
    }
}

/// How a build runs, beside its options: whether its memory is counted, its memory budget (bytes
/// the build may hold), the version written (`None`: the last) and the threads planning rounds of
/// steps (with `--light priority`; 1: one step at a time).
#[derive(Clone, Copy)]
pub(crate) struct Run {
    pub count: bool,
    pub max_bytes: Option<u64>,
    pub step: Option<usize>,
    pub threads: usize,
    /// With threads: rounds of steps planned in parallel rather than the store written apart.
    pub rounds: bool,
    /// Save the history as a file.
    pub save: bool,
    /// The compact file, not the full one.
    pub compact: bool,
}

impl Run {
    pub fn counted(count: bool) -> Run {
        Run { count, max_bytes: None, step: None, threads: 1, rounds: false, save: false, compact: false }
    }
}

/// A build on store `S` (the lean store, or the paper's complex on a backend): one function for
/// every store, one result. With several threads it runs on a pool of that many.
pub(crate) fn build_on<S: FaceStore>(pts: Vec<Point>, opts: &BuildOptions, r: Run) -> Result<Built, HullError> {
    let pts: std::sync::Arc<[Point]> = pts.into();
    let run = || -> Result<Hull<S>, HullError> {
        Ok(match ptri_hull::start_build_on::<S>(std::sync::Arc::clone(&pts), opts)? {
            Started::Construction(mut c) => {
                c.set_max_bytes(r.max_bytes);
                c.set_threads(r.threads);
                c.set_rounds(r.rounds);
                Hull::Polytope(c.finish()?)
            }
            Started::Degenerate(d) => Hull::Degenerate(d),
        })
    };
    let pooled = || {
        if r.threads > 1 {
            match rayon::ThreadPoolBuilder::new().num_threads(r.threads).build() {
                Ok(pool) => pool.install(run),
                Err(e) => Err(HullError::Internal(format!("a pool of {} threads: {e}", r.threads))),
            }
        } else {
            run()
        }
    };
    let (hull, retained) = alloc::retained(r.count, pooled);
    Ok(match hull? {
        Hull::Polytope(h) => {
            let last = match r.step {
                Some(k) => h.snapshot(k)?,
                None => h.last(),
            };
            Built {
                check: check_last(&last),
                hull_vertices: last.vertex_count(),
                faces: last.faces(),
                degenerate: None,
                stats: h.stats(),
                versions: h.len(),
                retained_bytes: retained,
                saved: if r.save {
                    let lean = (&h as &dyn std::any::Any).downcast_ref::<ptri_hull::History<Lean>>();
                    let lean = lean.ok_or_else(|| HullError::Internal("only the lean store saves".into()))?;
                    Some(if r.compact { lean.save_compact()? } else { lean.save() })
                } else {
                    None
                },
            }
        }
        Hull::Degenerate(d) => match r.step {
            Some(k) if k > 0 => return Err(HullError::StepOutOfRange { step: k, len: 1 }),
            _ => degenerate_built(d, retained),
        },
    })
}

/// [`build_on`] the store named by `--backend`: `lean`, or the complex on a vertex-map backend.
pub(crate) fn build_named(
    backend: &str,
    pts: Vec<Point>,
    opts: &BuildOptions,
    count: bool,
) -> Result<Built, UserError> {
    build_named_run(backend, pts, opts, Run::counted(count))
}

pub(crate) fn build_named_run(backend: &str, pts: Vec<Point>, opts: &BuildOptions, r: Run) -> Result<Built, UserError> {
    let r = match backend {
        "lean" => build_on::<Lean>(pts, opts, r),
        "trie" => build_on::<ComplexStore<Trie>>(pts, opts, r),
        "rbtree" => build_on::<ComplexStore<RbTree>>(pts, opts, r),
        "btree" => build_on::<ComplexStore<BTree>>(pts, opts, r),
        "ephemeral" => build_on::<ComplexStore<Ephemeral>>(pts, opts, r),
        _ => {
            return Err(UserError(format!(
                "--backend '{backend}': expected one of lean, {}",
                ptri_complex::backend::NAMES.join(", ")
            )));
        }
    };
    Ok(r?)
}

fn cmd_hull(a: &HullArgs) -> Result<(), UserError> {
    let retention = parse_history(&a.history)?;
    let pts = match (&a.input, &a.dist) {
        (Some(p), _) => read_input(p)?,
        (None, Some(d)) => dist(d)?.points(a.n.unwrap_or(0), a.seed),
        (None, None) => read_input("-")?,
    };
    let n = pts.len();
    VERIFY.store(a.verify, std::sync::atomic::Ordering::Relaxed);
    let keep = matches!(a.format, Format::File(_)).then(|| pts.clone());
    // every engine honours every light rule (the same steps): nothing to police here
    let light: ptri_hull::Light = a.light.parse()?;
    let opts = BuildOptions { seed: a.seed, retention, light };
    if a.max_bytes.is_some() && a.backend != "lean" {
        // the complex's versions own their nodes: the store cannot count what a build holds
        return Err(UserError(format!("--max-bytes: only the lean store has it (not --backend {})", a.backend)));
    }
    let threads = match a.threads {
        Some(0) => return Err(UserError("--threads 0: expected at least 1".into())),
        Some(t) if t > 1 && a.rounds && light != ptri_hull::Light::Priority => {
            return Err(UserError(format!(
                "--threads {t} --rounds: only --light priority plans rounds of steps in parallel (its order does \
                 not depend on the state); without --rounds every light runs on two threads",
            )));
        }
        Some(t) => t,
        // two threads where there are two cores (the store written apart), but not for the
        // complex's backends, which build on one
        None if a.backend == "lean" => default_threads(),
        None => 1,
    };
    if a.save.is_some() && a.backend != "lean" {
        return Err(UserError(format!("--save: only the lean store saves its history (not --backend {})", a.backend)));
    }
    let run = Run {
        count: a.stats,
        max_bytes: a.max_bytes,
        step: a.step,
        threads,
        rounds: a.rounds,
        save: a.save.is_some(),
        compact: a.compact,
    };
    let b = build_named_run(&a.backend, pts, &opts, run)?;
    if let Some(path) = &a.save {
        let bytes = b.saved.as_deref().ok_or_else(|| {
            UserError("--save: the points are lower-dimensional: there is no history of a 3D hull to save".into())
        })?;
        std::fs::write(path, bytes).map_err(|e| UserError(format!("--save {path}: {e}")))?;
    }
    if let Some(e) = &b.check {
        let which = a.step.map_or_else(|| "the last version".to_string(), |k| format!("version {k}"));
        return Err(UserError(format!("--verify: {which}: {e}")));
    }
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let w = |e: std::io::Error| UserError(format!("writing output: {e}"));
    match a.format {
        Format::None => {}
        Format::File(f) => {
            let pts = keep.unwrap_or_default();
            let text = ptri_hull::export::write(f, &pts, &b.faces).map_err(|e| UserError(format!("internal: {e}")))?;
            out.write_all(text.as_bytes()).map_err(w)?;
        }
        Format::Json => {
            let j = match &b.degenerate {
                None => {
                    serde_json::json!({ "dimension": 3, "vertices": b.faces.iter().flatten().collect::<std::collections::BTreeSet<_>>(), "faces": b.faces })
                }
                Some(d) => degenerate_json(d),
            };
            writeln!(out, "{j}").map_err(w)?;
        }
    }
    out.flush().map_err(w)?;
    if a.stats {
        let s = &b.stats;
        let j = serde_json::json!({
            "n": n,
            "hull_vertices": b.hull_vertices,
            "faces": b.faces.len(),
            "dimension": b.degenerate.as_ref().map_or(3, Degenerate::dimension),
            "backend": a.backend,
            "history": a.history,
            "versions": b.versions,
            "steps": s.steps,
            "plane_side_tests": s.plane_side_tests,
            "flops": s.flops,
            "dict_ops": s.dict_ops,
            "key_comparisons": s.key_comparisons,
            "faces_visited": s.faces_visited,
            "points_discarded": s.points_discarded,
            "point_moves": s.point_moves,
            "faces_created": s.faces_created,
            "retained_bytes": b.retained_bytes,
            "threads": threads,
            "hull_ms": s.build_ms,
        });
        eprintln!("{j}");
    }
    Ok(())
}

fn cmd_open(a: &OpenArgs) -> Result<(), UserError> {
    let bytes = mapped::read(&a.file).map_err(|e| UserError(format!("{}: {e}", a.file)))?;
    // the kind word of the header: a terrain history goes to the terrain's reader
    let kind = ptri_geom::file::kind_of(&bytes);
    if kind == Some(ptri_geom::file::Kind::Terrain) {
        return terrain::open(&bytes, &a.file, a.step, a.out.as_deref(), a.verify, a.stats);
    }
    if kind == Some(ptri_geom::file::Kind::Delaunay) {
        // a Delaunay history: its own formats (tri by default, off, json, none)
        let format = match a.format {
            Format::File(f) if f.name() == "off" => "off",
            Format::Json => "json",
            Format::None => "none",
            _ => "tri",
        };
        return delaunay::open(&bytes, &a.file, a.step, format, a.verify, a.stats);
    }
    if a.out.is_some() {
        return Err(UserError("--out: a hull history is written on standard output (--format)".into()));
    }
    let t0 = std::time::Instant::now();
    let all = ptri_hull::History::load_all(&bytes).map_err(|e| UserError(format!("{}: {e}", a.file)))?;
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let h = all.get(a.future).ok_or_else(|| {
        UserError(format!("--future {}: the file holds futures 0 to {}", a.future, all.len().saturating_sub(1)))
    })?;
    let snap = match a.step {
        Some(k) => h.snapshot(k)?,
        None => h.last(),
    };
    if a.verify
        && let Err(e) = ptri_hull::verify::check_snapshot(&snap)
    {
        return Err(UserError(format!("--verify: version {}: {}", snap.step(), String::from(e))));
    }
    let faces = snap.faces();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let w = |e: std::io::Error| UserError(format!("writing output: {e}"));
    match a.format {
        Format::None => {}
        Format::File(f) => {
            let text =
                ptri_hull::export::write(f, snap.points(), &faces).map_err(|e| UserError(format!("internal: {e}")))?;
            out.write_all(text.as_bytes()).map_err(w)?;
        }
        Format::Json => {
            let vertices: std::collections::BTreeSet<_> = faces.iter().flatten().collect();
            let j = serde_json::json!({ "dimension": 3, "vertices": vertices, "faces": faces });
            writeln!(out, "{j}").map_err(w)?;
        }
    }
    out.flush().map_err(w)?;
    if a.stats {
        let j = serde_json::json!({
            "file_bytes": bytes.len(),
            "futures": all.len(),
            "versions": h.len(),
            "step": snap.step(),
            "faces": faces.len(),
            "load_ms": load_ms,
            "bytes_per_version": bytes.len() as f64 / h.len() as f64,
            // the header's variant word: the store itself (read) or the compact file (replayed)
            "variant": if bytes.get(16..20) == Some(&1u32.to_le_bytes()[..]) { "compact" } else { "store" },
        });
        eprintln!("{j}");
    }
    Ok(())
}

fn degenerate_json(d: &Degenerate) -> serde_json::Value {
    let mut j = serde_json::json!({ "dimension": d.dimension(), "kind": d.kind(), "vertices": d.vertices() });
    if let Degenerate::Polygon { axes, .. } = d {
        j["axes"] = serde_json::json!(axes);
    }
    j
}

/// The threads a build runs on when `--threads` is not given: 2 where the machine has two cores
/// or more (one plans each step, one writes the persistent store), else 1.
pub(crate) fn default_threads() -> usize {
    if std::thread::available_parallelism().map_or(1, usize::from) > 1 { 2 } else { 1 }
}
