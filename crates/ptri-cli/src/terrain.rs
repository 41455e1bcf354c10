//! `ptri terrain`: greedy insertion on a DEM, written as OBJ, STL, PLY or GLB.

use crate::UserError;
use clap::Args;
use ptri_complex::backend::Trie;
use ptri_terrain::export::ExportOptions;
use ptri_terrain::{Grid, Limits, MeshFormat, PngEncoding, TerrainBuild, read_dem, spade_baseline};
use std::sync::Arc;

#[derive(Args)]
pub struct TerrainArgs {
    /// A DEM: ESRI ASCII grid (.asc) or PNG (grayscale 8/16-bit, Terrain-RGB or Terrarium).
    #[arg(long, required_unless_present = "synthetic", default_value = "")]
    pub input: String,
    /// Instead of a file: a synthetic N x N terrain (smooth hills plus ridges), for scale tests.
    #[arg(long)]
    pub synthetic: Option<usize>,
    /// How a PNG encodes heights: gray, terrain-rgb, terrarium (default: gray for grayscale
    /// images, terrain-rgb for colour ones).
    #[arg(long)]
    pub encoding: Option<String>,
    /// Stop once every sample is within this error (height units).
    #[arg(long, allow_negative_numbers = true)]
    pub max_error: Option<f64>,
    /// Stop at this many points.
    #[arg(long)]
    pub max_points: Option<usize>,
    /// Stop before exceeding this many triangles.
    #[arg(long)]
    pub max_triangles: Option<usize>,
    /// persistent (every version kept, the fast core), reference (every version kept, every change
    /// made on the paper's complex: the operations Figure 9 counts) or spade (ephemeral baseline).
    /// Default: persistent.
    #[arg(long)]
    pub backend: Option<String>,
    /// The Delaunay step of each insertion: `flip` (split, then Lawson flips by incircle; the
    /// default) or `lift` (the paper's: a hull step on the samples lifted to a paraboloid,
    /// replacing the triangles whose circumcircle holds the sample by the fan from it), on the
    /// persistent and the reference build (the same meshes); not on the spade baseline.
    #[arg(long)]
    pub method: Option<String>,
    /// The point each step inserts: `sample` (the worst one) or `circumcenter` (the paper's
    /// footnote 6: the circumcenter of the worst sample's triangle, a vertex off the grid with its
    /// height interpolated from the grid; takes --method lift, and refuses --method flip).
    #[arg(long, default_value = "sample")]
    pub insert: String,
    /// Output mesh (.obj, .stl, .ply or .glb).
    #[arg(long)]
    pub out: Option<String>,
    /// Multiply heights by this (after reading).
    #[arg(long, default_value_t = 1.0)]
    pub z_scale: f64,
    /// Exaggerate heights in the output.
    #[arg(long, default_value_t = 1.0)]
    pub exaggerate: f64,
    /// Sample spacing, overriding the file's.
    #[arg(long)]
    pub cell_size: Option<f64>,
    /// Add walls down from the boundary.
    #[arg(long)]
    pub skirt: bool,
    /// Close the model with a flat base (for printing).
    #[arg(long)]
    pub base: bool,
    /// Print one JSON object of figures on stderr.
    #[arg(long)]
    pub stats: bool,
    /// Check the last version exactly (a triangulation of the grid, Delaunay by exact `incircle`,
    /// every sample within the max error it reports) and fail if it is not.
    #[arg(long)]
    pub verify: bool,
    /// Memory budget of the build in bytes (the persistent backend): past it the build stops
    /// with an error saying how far it got.
    #[arg(long)]
    pub max_bytes: Option<u64>,
    /// Threads of the persistent build: 1 inserts and records on one thread; 2 (the default where
    /// the machine has two cores) records the versions on a second thread while the first
    /// inserts. The versions are the same either way; more than 2 do no more yet.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Save every version to this history file (the persistent backend): `ptri open F --step K
    /// --out mesh.obj` writes any of them without building again.
    #[arg(long)]
    pub save: Option<String>,
}

fn synthetic(n: usize) -> Result<Grid, UserError> {
    if !(2..=8193).contains(&n) {
        return Err(UserError(format!("--synthetic {n}: expected 2 to 8193")));
    }
    let mut h = Vec::with_capacity(n * n);
    for y in 0..n {
        for x in 0..n {
            let (u, v) = (x as f64 / n as f64, y as f64 / n as f64);
            let hills = (u * 6.3).sin() * (v * 4.1).cos() * 300.0 + (u * 17.0 + v * 11.0).sin() * 40.0;
            let ridge = (1.0 - ((u - v) * 9.0).sin().abs()) * 120.0;
            h.push(1000.0 + hills + ridge);
        }
    }
    Grid::new(n, n, h).map_err(|e| UserError(e.to_string()))
}

fn read_grid(a: &TerrainArgs) -> Result<Grid, UserError> {
    if let Some(n) = a.synthetic {
        return Ok(synthetic(n)?.scaled(a.z_scale));
    }
    let encoding: Option<PngEncoding> = a.encoding.as_deref().map(str::parse).transpose()?;
    let bytes = std::fs::read(&a.input).map_err(|e| UserError(format!("{}: {e}", a.input)))?;
    let mut g = read_dem(&bytes, encoding).map_err(|e| UserError(format!("{}: {e}", a.input)))?;
    if let Some(c) = a.cell_size {
        g.set_cell_size(c).map_err(|e| UserError(format!("--cell-size: {e}")))?;
    }
    if !a.z_scale.is_finite() {
        return Err(UserError("--z-scale must be finite".into()));
    }
    Ok(g.scaled(a.z_scale))
}

/// What a build made, for the output and the figures.
struct Built {
    level: ptri_terrain::Level,
    mesh: Option<ptri_terrain::Mesh>,
    counters: ptri_terrain::TinStats,
    ms: f64,
    /// Bytes the build retains (allocator count, grid excluded) and its versions.
    retained: (i64, usize),
    /// The persistent record's node and list bytes.
    record: (usize, usize),
    /// What `--verify` found wrong with the last version.
    violation: Option<String>,
    /// The history as a file (`--save`).
    saved: Option<Vec<u8>>,
}

pub fn run(a: &TerrainArgs) -> Result<(), UserError> {
    let format = a.out.as_deref().map(MeshFormat::of_path).transpose().map_err(|e| UserError(e.named("--out")))?;
    let grid = Arc::new(read_grid(a)?);
    let limits = Limits::new(
        a.max_error.unwrap_or(0.0),
        a.max_points.unwrap_or(usize::MAX),
        a.max_triangles.unwrap_or(usize::MAX),
    )
    .map_err(|e| UserError(e.named("--max-error")))?;
    let insert: ptri_terrain::Insert = a.insert.parse()?;
    let asked: Option<ptri_terrain::Method> = a.method.as_deref().map(str::parse).transpose()?;
    // the pair is checked in the core (the package would say the same)
    let method = insert.method(asked).map_err(|e| UserError(e.named("--method")))?;
    let backend = a.backend.as_deref().unwrap_or("persistent");
    match a.threads {
        Some(0) => return Err(UserError("--threads 0: expected at least 1".into())),
        Some(t) if backend != "persistent" => {
            return Err(UserError(format!(
                "--threads {t}: only the persistent backend records on a second thread (not --backend {backend})"
            )));
        }
        Some(t) => {
            ptri_terrain::record_apart(t > 1);
        }
        None => {}
    }
    if method == ptri_terrain::Method::Lift && backend == "spade" {
        return Err(UserError(
            "--method lift / --insert circumcenter: the spade baseline inserts by its own flips (use --backend \
             persistent or reference)"
                .into(),
        ));
    }
    if a.max_bytes.is_some() && backend != "persistent" {
        return Err(UserError(format!("--max-bytes: only the persistent backend has it (not --backend {backend})")));
    }
    if a.verify && backend == "spade" {
        return Err(UserError("--verify: the spade baseline keeps no versions to check".into()));
    }
    if a.save.is_some() && backend != "persistent" {
        return Err(UserError(format!(
            "--save: only the persistent backend saves its versions (not --backend {backend})"
        )));
    }
    let built = build(a, &grid, limits, backend, method, insert)?;
    if let (Some(path), Some(bytes)) = (&a.save, &built.saved) {
        std::fs::write(path, bytes).map_err(|e| UserError(format!("--save {path}: {e}")))?;
    }
    if let Some(e) = &built.violation {
        return Err(UserError(format!("--verify: the last version: {e}")));
    }
    if let (Some(out), Some(format), Some(mesh)) = (&a.out, format, &built.mesh) {
        let o = ExportOptions { z_scale: a.exaggerate, skirt: a.skirt, base: a.base, ..ExportOptions::default() };
        std::fs::write(out, format.write(mesh, &o)).map_err(|e| UserError(format!("{out}: {e}")))?;
    }
    if a.stats {
        print_stats(a, &grid, &built, backend, method);
    }
    Ok(())
}

/// What the CLI reports of a build's last version, whichever build made it: its level and mesh
/// (made only when written), the summary's counters and time, the bytes retained (`held`) and in
/// the record, and what `--verify`'s `check` finds.
fn last_version(
    a: &TerrainArgs,
    s: &ptri_terrain::Summary,
    (level, mesh): (ptri_terrain::Level, impl FnOnce() -> ptri_terrain::Mesh),
    (held, record): (i64, (usize, usize)),
    check: impl FnOnce() -> Option<String>,
) -> Built {
    Built {
        level,
        mesh: a.out.as_ref().map(|_| mesh()),
        counters: s.stats(),
        ms: s.build_ms(),
        retained: (held, s.len()),
        record,
        violation: a.verify.then(check).flatten(),
        saved: None,
    }
}

/// The build on the store `S` (the persistent backend's lean store, the reference's complex).
fn build_on<S: ptri_terrain::build::Store + 'static>(
    a: &TerrainArgs,
    grid: &Arc<Grid>,
    limits: Limits,
    method: ptri_terrain::Method,
    insert: ptri_terrain::Insert,
) -> Result<Built, UserError> {
    let build = || {
        let mut b = TerrainBuild::<S>::start_on(Arc::clone(grid), limits, Some(method), insert)
            .map_err(|e| UserError(e.named("--method")))?;
        b.set_max_bytes(a.max_bytes);
        match b.run() {
            (t, None) => Ok(t),
            (_, Some(e)) => Err(UserError(e.to_string())),
        }
    };
    let (t, held) = crate::alloc::retained(a.stats, build);
    let t = t?;
    let k = t.len() - 1;
    let check = || ptri_terrain::verify::check_version(&t, k).err().map(String::from);
    let mut built = last_version(a, &t, (t.level(k), || t.mesh(k)), (held, t.record_bytes()), check);
    if a.save.is_some() {
        let lean = (&t as &dyn std::any::Any).downcast_ref::<ptri_terrain::Terrain>();
        built.saved = Some(lean.ok_or_else(|| UserError("--save: only the persistent backend saves".into()))?.save());
    }
    Ok(built)
}

/// The build on `backend`, its last version's level and (when written) mesh.
fn build(
    a: &TerrainArgs,
    grid: &Arc<Grid>,
    limits: Limits,
    backend: &str,
    method: ptri_terrain::Method,
    insert: ptri_terrain::Insert,
) -> Result<Built, UserError> {
    match backend {
        "persistent" => build_on::<ptri_terrain::Lean>(a, grid, limits, method, insert),
        "reference" => build_on::<ptri_terrain::ComplexStore<Trie>>(a, grid, limits, method, insert),
        "spade" => {
            if a.out.is_some() {
                return Err(UserError("--out: the spade baseline writes no mesh; use --backend persistent".into()));
            }
            let s = spade_baseline::build(Arc::clone(grid), limits);
            let level = ptri_terrain::Level {
                points: s.points,
                triangles: s.triangles,
                max_error: s.max_error,
                rmse: f64::NAN,
                flops: s.stats.flops,
                key_comparisons: 0,
            };
            Ok(Built {
                level,
                mesh: None,
                counters: s.stats,
                ms: s.build_ms,
                retained: (0, 0),
                record: (0, 0),
                violation: None,
                saved: None,
            })
        }
        o => Err(UserError(format!("--backend '{o}': expected persistent, reference or spade"))),
    }
}

/// `--stats`: one JSON object of figures on stderr.
fn print_stats(a: &TerrainArgs, grid: &Grid, b: &Built, backend: &str, method: ptri_terrain::Method) {
    let (level, counters, retained, record) = (&b.level, &b.counters, b.retained, b.record);
    let j = serde_json::json!({
        "width": grid.width,
        "height": grid.height,
        "points": level.points,
        "triangles": level.triangles,
        "max_error": level.max_error,
        "rmse": if level.rmse.is_nan() { serde_json::Value::Null } else { level.rmse.into() },
        "backend": backend,
        "method": match method { ptri_terrain::Method::Flip => "flip", ptri_terrain::Method::Lift => "lift" },
        "insert": a.insert,
        "circumcenters": counters.circumcenters,
        "orient_tests": counters.orient_tests,
        "incircle_tests": counters.incircle_tests,
        "samples_scanned": counters.samples_scanned,
        "flops": counters.flops,
        "dict_ops": counters.dict_ops,
        "key_comparisons": counters.key_comparisons,
        "flips": counters.flips,
        "build_ms": b.ms,
        "versions": retained.1,
        "retained_bytes": retained.0,
        "record_node_bytes": record.0,
        "record_list_bytes": record.1,
        "bytes_per_version": if retained.1 > 0 { retained.0 as f64 / retained.1 as f64 } else { 0.0 },
    });
    eprintln!("{j}");
}

/// `ptri open` of a terrain history: version `step` (default: the last) as a mesh (`out`), its
/// figures on stderr with `stats`.
pub(crate) fn open(
    bytes: &[u8],
    name: &str,
    step: Option<usize>,
    out: Option<&str>,
    verify: bool,
    stats: bool,
) -> Result<(), UserError> {
    let t0 = std::time::Instant::now();
    let t = ptri_terrain::Terrain::load(bytes).map_err(|e| UserError(format!("{name}: {e}")))?;
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let k = step.unwrap_or(t.len() - 1);
    if k >= t.len() {
        return Err(UserError(format!("--step {k}: this terrain has versions 0 to {}", t.len() - 1)));
    }
    if verify && let Err(e) = ptri_terrain::verify::check_version(&t, k) {
        return Err(UserError(format!("--verify: version {k}: {}", String::from(e))));
    }
    if let Some(out) = out {
        let format = MeshFormat::of_path(out).map_err(|e| UserError(e.named("--out")))?;
        std::fs::write(out, format.write(&t.mesh(k), &ExportOptions::default()))
            .map_err(|e| UserError(format!("{out}: {e}")))?;
    }
    if stats {
        let l = t.level(k);
        let j = serde_json::json!({
            "kind": "terrain",
            "file_bytes": bytes.len(),
            "versions": t.len(),
            "step": k,
            "points": l.points,
            "triangles": l.triangles,
            "max_error": l.max_error,
            "load_ms": load_ms,
            "bytes_per_version": bytes.len() as f64 / t.len() as f64,
        });
        eprintln!("{j}");
    }
    Ok(())
}
