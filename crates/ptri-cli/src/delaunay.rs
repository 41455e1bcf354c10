//! `ptri delaunay` (a persistent Delaunay triangulation of 2D points) and `ptri bench delaunay`
//! (its build time, with and without history, against spade in the same run).

use crate::UserError;
use clap::{Args, ValueEnum};
use ptri_delaunay::{self as delaunay, Built, Family, Point, io::TriFormat};
use std::io::Write;

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq)]
pub enum Format2 {
    /// The triangle count, then one `a b c` line per triangle (counter-clockwise), as qhull's `i`.
    Tri,
    /// OFF of the points (z = 0) and triangles.
    Off,
    /// JSON: triangles, hull, duplicates (or the lower-dimensional result).
    Json,
    /// Nothing (for timing).
    None,
}

#[derive(Args)]
pub struct DelaunayArgs {
    /// Input file of `x y` lines (qhull's `2` / count header allowed); `-` for standard input.
    #[arg(long, conflicts_with = "dist")]
    pub input: Option<String>,
    /// Generate the points: uniform, gaussian, grid or degenerate.
    #[arg(long, requires = "n")]
    pub dist: Option<String>,
    /// Number of points to generate.
    #[arg(short, long)]
    pub n: Option<usize>,
    /// Seed for the points.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Versions kept: full, none, or every:K.
    #[arg(long, default_value = "full")]
    pub history: String,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format2::Tri)]
    pub format: Format2,
    /// Write version K instead of the last (0 = the first triangle).
    #[arg(long)]
    pub step: Option<usize>,
    /// Check the written version exactly (counter-clockwise, one convex boundary, every point a
    /// vertex, every edge locally Delaunay); exit status 2 if it is not.
    #[arg(long)]
    pub verify: bool,
    /// Print one JSON object of counters on stderr.
    #[arg(long)]
    pub stats: bool,
    /// Memory budget of the build in bytes: past it the build stops, and the command fails
    /// saying how far it got (like `ptri hull --max-bytes`).
    #[arg(long)]
    pub max_bytes: Option<u64>,
    /// Save every version to this history file: `ptri open F --step K` writes any of them
    /// without building again.
    #[arg(long)]
    pub save: Option<String>,
    /// Threads of the build: 1; 2 (the default where the machine has two cores), each insertion
    /// planned on this thread (on a mirror of the triangulation) and made on the persistent store
    /// by a second thread; the versions, counters and saved file are the one-thread build's, word
    /// for word. More than 2 do no more yet.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Reads `x y` lines; a first line `2` and a count line (qhull/rbox) are allowed. Errors name the
/// line.
fn read(a: &DelaunayArgs) -> Result<Vec<Point>, UserError> {
    if let Some(d) = &a.dist {
        let f: Family = d.parse().map_err(|e: ptri_complex::OptionError| UserError(e.named("--dist")))?;
        return Ok(f.points(a.n.unwrap_or(0), a.seed));
    }
    let path = a.input.as_deref().unwrap_or("-");
    let text = if path == "-" {
        let mut t = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut t)
            .map_err(|e| UserError(format!("reading standard input: {e}")))?;
        t
    } else {
        std::fs::read_to_string(path).map_err(|e| UserError(format!("{path}: {e}")))?
    };
    delaunay::io::parse_points(&text)
        .map_err(|e| UserError(format!("{}: {e}", if path == "-" { "<stdin>" } else { path })))
}

/// `--verify`: the version checked exactly (a past version holds the points inserted so far, the
/// last one every point).
fn verify(pts: &[Point], snap: &delaunay::Snapshot, tris: &[[u32; 3]], last: bool) -> Result<(), UserError> {
    let check = if last {
        delaunay::verify(pts, tris)
    } else {
        let verts = snap.vertices();
        let sub: Vec<Point> = verts.iter().map(|&v| pts[v as usize]).collect();
        let idx = |v: u32| verts.binary_search(&v).map_or(u32::MAX, |i| i as u32);
        let local: Vec<[u32; 3]> = tris.iter().map(|t| t.map(idx)).collect();
        delaunay::verify(&sub, &local)
    };
    check.map_err(|e| UserError(format!("--verify: version {}: {e}", snap.step())))
}

pub fn run(a: &DelaunayArgs) -> Result<(), UserError> {
    let retention = crate::parse_history(&a.history)?;
    let pts = read(a)?;
    let n = pts.len();
    let threads = match a.threads {
        Some(0) => return Err(UserError("--threads 0: expected at least 1".into())),
        Some(t) => t,
        None => crate::default_threads(),
    };
    let (built, stopped) =
        delaunay::build_on(pts.clone(), retention, a.max_bytes, threads, &mut delaunay::no_progress)?;
    if let Some(e) = stopped {
        return Err(UserError(format!("--max-bytes: {e}")));
    }
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let w = |e: std::io::Error| UserError(format!("writing output: {e}"));
    let d = match built {
        Built::Degenerate(g) => {
            if a.save.is_some() {
                return Err(UserError(
                    "--save: the points have no triangle (all on a line): there is no history to save".into(),
                ));
            }
            if a.format == Format2::Json {
                writeln!(out, "{}", serde_json::json!({ "dimension": g.dim, "vertices": g.vertices, "triangles": [] }))
                    .map_err(w)?;
            } else if a.format == Format2::Tri {
                writeln!(out, "0").map_err(w)?;
            }
            out.flush().map_err(w)?;
            if a.stats {
                eprintln!(
                    "{}",
                    serde_json::json!({ "n": n, "dimension": g.dim, "vertices": g.vertices.len(), "triangles": 0 })
                );
            }
            return Ok(());
        }
        Built::Planar(d) => d,
    };
    if let Some(path) = &a.save {
        std::fs::write(path, d.save()).map_err(|e| UserError(format!("--save {path}: {e}")))?;
    }
    let snap = match a.step {
        Some(k) => d.snapshot(k)?,
        None => d.last(),
    };
    let tris = snap.triangles();
    if a.verify {
        verify(&pts, &snap, &tris, a.step.is_none())?;
    }
    match a.format {
        Format2::None => {}
        Format2::Tri => out.write_all(delaunay::io::write(TriFormat::Tri, &pts, &tris).as_bytes()).map_err(w)?,
        Format2::Off => out.write_all(delaunay::io::write(TriFormat::Off, &pts, &tris).as_bytes()).map_err(w)?,
        Format2::Json => {
            let j = serde_json::json!({
                "dimension": 2,
                "step": snap.step(),
                "versions": d.len(),
                "triangles": tris,
                "hull": snap.hull(),
                "duplicates": d.duplicates(),
            });
            writeln!(out, "{j}").map_err(w)?;
        }
    }
    out.flush().map_err(w)?;
    if a.stats {
        let s = d.stats();
        eprintln!(
            "{}",
            serde_json::json!({
                "n": n,
                "dimension": 2,
                "history": a.history,
                "versions": d.len(),
                "triangles": tris.len(),
                "hull_vertices": snap.hull().len(),
                "duplicates": s.duplicates,
                "orient_tests": s.orient_tests,
                "incircle_tests": s.incircle_tests,
                "walk_steps": s.walk_steps,
                "faces_removed": s.faces_removed,
                "faces_added": s.faces_added,
                "store_bytes": d.store_bytes(),
                "build_ms": s.build_ms,
            })
        );
    }
    Ok(())
}

#[derive(Args)]
pub struct BenchDelaunayArgs {
    /// Point counts.
    #[arg(long, value_delimiter = ',', default_values_t = [100_000usize, 1_000_000])]
    pub n: Vec<usize>,
    /// Families (default: all four).
    #[arg(long, value_delimiter = ',')]
    pub families: Vec<String>,
    /// Rounds (best of), interleaved.
    #[arg(long, default_value_t = 2)]
    pub rounds: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Skip the exact check of each result (it takes about as long as a build).
    #[arg(long)]
    pub no_verify: bool,
    /// Thread counts of the ptri builds (e.g. `1,2`: a column pair for each, and the ratio of
    /// the last to the first).
    #[arg(long, value_delimiter = ',', default_values_t = [1usize])]
    pub threads: Vec<usize>,
}

fn spade_ms(pts: &[Point]) -> (f64, usize) {
    use spade::{DelaunayTriangulation, Point2 as SP, Triangulation};
    let t = std::time::Instant::now();
    let v: Vec<SP<f64>> = pts.iter().map(|p| SP::new(p[0], p[1])).collect();
    let tri: DelaunayTriangulation<SP<f64>> = DelaunayTriangulation::bulk_load(v).unwrap_or_default();
    let ms = t.elapsed().as_secs_f64() * 1e3;
    (ms, tri.num_inner_faces())
}

/// spade inserting one point at a time, located through its hierarchy (its fast incremental
/// mode; the default last-vertex hint walks O(√n) per point on unordered input).
fn spade_incremental_ms(pts: &[Point]) -> f64 {
    use spade::{DelaunayTriangulation, HierarchyHintGenerator, Point2 as SP, Triangulation};
    let t = std::time::Instant::now();
    let mut tri: DelaunayTriangulation<SP<f64>, (), (), (), HierarchyHintGenerator<f64>> = DelaunayTriangulation::new();
    for p in pts {
        let _ = tri.insert(SP::new(p[0], p[1]));
    }
    std::hint::black_box(tri.num_inner_faces());
    t.elapsed().as_secs_f64() * 1e3
}

pub fn bench(a: &BenchDelaunayArgs) -> Result<(), UserError> {
    let fams: Vec<Family> = if a.families.is_empty() {
        Family::ALL.to_vec()
    } else {
        a.families
            .iter()
            .map(|f| f.parse().map_err(|e: ptri_complex::OptionError| UserError(e.named("--families"))))
            .collect::<Result<_, _>>()?
    };
    let threads: Vec<usize> = a.threads.iter().map(|&t| t.max(1)).collect();
    let mut head = String::from("| family | n | triangles |");
    let mut rule = String::from("|---|---:|---:|");
    for &t in &threads {
        head += &format!(" ptri none ms {t} thr | ptri full ms {t} thr |");
        rule += "---:|---:|";
    }
    head += " spade bulk ms | spade insert (hierarchy) ms | none / bulk | full / bulk |";
    rule += "---:|---:|---:|---:|";
    if threads.len() > 1 {
        head += &format!(
            " none {} vs {} thr | full {} vs {} thr |",
            threads[threads.len() - 1],
            threads[0],
            threads[threads.len() - 1],
            threads[0]
        );
        rule += "---:|---:|";
    }
    println!("{head} full B/version | exact check |");
    println!("{rule}---:|---|");
    for f in fams {
        for &n in &a.n {
            let pts = f.points(n, a.seed);
            let mut best = vec![(f64::INFINITY, f64::INFINITY); threads.len()];
            let (mut bulk, mut ins) = (f64::INFINITY, f64::INFINITY);
            let mut tris = 0;
            let mut spade_tris = 0;
            let mut bytes = 0usize;
            let mut versions = 1usize;
            let mut check = String::from("skipped");
            for round in 0..a.rounds.max(1) {
                for (ti, &th) in threads.iter().enumerate() {
                    let t = std::time::Instant::now();
                    let d = delaunay::build_on(
                        pts.clone(),
                        ptri_hull::Retention::None,
                        None,
                        th,
                        &mut delaunay::no_progress,
                    )?;
                    best[ti].0 = best[ti].0.min(t.elapsed().as_secs_f64() * 1e3);
                    drop(d);
                    let t = std::time::Instant::now();
                    let (d, _) = delaunay::build_on(
                        pts.clone(),
                        ptri_hull::Retention::FULL,
                        None,
                        th,
                        &mut delaunay::no_progress,
                    )?;
                    best[ti].1 = best[ti].1.min(t.elapsed().as_secs_f64() * 1e3);
                    if let Built::Planar(d) = &d {
                        let last = d.last();
                        tris = last.triangle_count();
                        bytes = d.store_bytes();
                        versions = d.len();
                        if round == 0 && ti == 0 && !a.no_verify {
                            check = match delaunay::verify(&pts, &last.triangles()) {
                                Ok(()) => "Delaunay".into(),
                                Err(e) => format!("FAILED: {e}"),
                            };
                        }
                    }
                    drop(d);
                }
                let (ms, t2) = spade_ms(&pts);
                bulk = bulk.min(ms);
                spade_tris = t2;
                ins = ins.min(spade_incremental_ms(&pts));
            }
            if spade_tris != tris {
                check += &format!(" ({tris} triangles, spade {spade_tris})");
            }
            let mut row = format!("| {} | {n} | {tris} |", f.name());
            for (none, full) in &best {
                row += &format!(" {none:.0} | {full:.0} |");
            }
            let (none, full) = best[0];
            row += &format!(" {bulk:.0} | {ins:.0} | {:.2} | {:.2} |", none / bulk, full / bulk);
            if let (Some(first), Some(last)) = (best.first(), best.last())
                && best.len() > 1
            {
                row += &format!(" {:.2} | {:.2} |", first.0 / last.0, first.1 / last.1);
            }
            println!("{row} {} | {check} |", bytes / versions.max(1));
        }
    }
    Ok(())
}

/// `ptri open` of a Delaunay history: version `step` (default: the last) as `format` (`tri`,
/// `off`, `json`, `none`) on standard output.
pub(crate) fn open(
    bytes: &[u8],
    name: &str,
    step: Option<usize>,
    format: &str,
    verify_it: bool,
    stats: bool,
) -> Result<(), UserError> {
    let t0 = std::time::Instant::now();
    let d = delaunay::Delaunay::load(bytes).map_err(|e| UserError(format!("{name}: {e}")))?;
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let snap = match step {
        Some(k) => d.snapshot(k)?,
        None => d.last(),
    };
    let pts = d.points();
    let tris = snap.triangles();
    if verify_it {
        verify(pts, &snap, &tris, snap.step() + 1 == d.len())?;
    }
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let w = |e: std::io::Error| UserError(format!("writing output: {e}"));
    match format {
        "none" => {}
        "off" => out.write_all(delaunay::io::write(TriFormat::Off, pts, &tris).as_bytes()).map_err(w)?,
        "json" => {
            let j = serde_json::json!({ "dimension": 2, "step": snap.step(), "versions": d.len(), "triangles": tris, "hull": snap.hull() });
            writeln!(out, "{j}").map_err(w)?;
        }
        // the Delaunay's own text format, as `ptri delaunay` writes it by default
        _ => out.write_all(delaunay::io::write(TriFormat::Tri, pts, &tris).as_bytes()).map_err(w)?,
    }
    out.flush().map_err(w)?;
    if stats {
        let j = serde_json::json!({
            "kind": "delaunay",
            "file_bytes": bytes.len(),
            "versions": d.len(),
            "step": snap.step(),
            "triangles": tris.len(),
            "load_ms": load_ms,
            "bytes_per_version": bytes.len() as f64 / d.len() as f64,
        });
        eprintln!("{j}");
    }
    Ok(())
}
