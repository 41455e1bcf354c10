//! `ptri terrain`: greedy insertion on a DEM, written as OBJ, STL, PLY or GLB.

use crate::UserError;
use clap::Args;
use ptri_complex::backend::Trie;
use ptri_terrain::export::{ExportOptions, glb, obj, ply, stl};
use ptri_terrain::{Grid, Limits, PngEncoding, TerrainBuild, read_asc, read_png, spade_baseline};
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
    #[arg(long, default_value = "persistent")]
    pub backend: String,
    /// The Delaunay step of each insertion: `flip` (split, then Lawson flips by incircle) or
    /// `lift` (the paper's: a hull step on the samples lifted to a paraboloid, replacing the
    /// triangles whose circumcircle holds the sample by the fan from it). `lift` runs on the
    /// reference build (the paper's complex), also when --backend is left at its default.
    #[arg(long, default_value = "flip")]
    pub method: String,
    /// The point each step inserts: `sample` (the worst one) or `circumcenter` (the paper's
    /// footnote 6: the circumcenter of the worst sample's triangle, a vertex off the grid with its
    /// height interpolated from the grid; implies --method lift).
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
    /// Memory budget of the build in bytes (the persistent backend): past it the build stops
    /// with an error saying how far it got.
    #[arg(long)]
    pub max_bytes: Option<u64>,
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
    let bytes = std::fs::read(&a.input).map_err(|e| UserError(format!("{}: {e}", a.input)))?;
    let err = |e: ptri_terrain::GridError| UserError(format!("{}: {e}", a.input));
    let mut g = if bytes.starts_with(b"\x89PNG") {
        let enc = match a.encoding.as_deref() {
            None => None,
            Some("gray") => Some(PngEncoding::Gray),
            Some("terrain-rgb") => Some(PngEncoding::TerrainRgb),
            Some("terrarium") => Some(PngEncoding::Terrarium),
            Some(o) => return Err(UserError(format!("--encoding '{o}': expected gray, terrain-rgb or terrarium"))),
        };
        match enc {
            Some(e) => read_png(&bytes, e).map_err(err)?,
            None => read_png(&bytes, PngEncoding::Gray)
                .or_else(|_| read_png(&bytes, PngEncoding::TerrainRgb))
                .map_err(err)?,
        }
    } else {
        let text =
            String::from_utf8(bytes).map_err(|_| UserError(format!("{}: neither a PNG nor a text grid", a.input)))?;
        read_asc(&text).map_err(err)?
    };
    if let Some(c) = a.cell_size {
        g.set_cell_size(c).map_err(|e| UserError(format!("--cell-size: {e}")))?;
    }
    if !a.z_scale.is_finite() {
        return Err(UserError("--z-scale must be finite".into()));
    }
    Ok(g.scaled(a.z_scale))
}

pub fn run(a: &TerrainArgs) -> Result<(), UserError> {
    let grid = Arc::new(read_grid(a)?);
    for (name, v) in [("--max-error", a.max_error)] {
        if let Some(v) = v
            && !(v.is_finite() && v >= 0.0)
        {
            return Err(UserError(format!("{name} {v} must be a non-negative number")));
        }
    }
    let limits = Limits {
        max_error: a.max_error.unwrap_or(0.0),
        max_points: a.max_points.unwrap_or(usize::MAX),
        max_triangles: a.max_triangles.unwrap_or(usize::MAX),
    };
    // bytes the build retains (allocator count, grid excluded) and its versions
    let mut retained = (0i64, 0usize);
    let mut record = (0usize, 0usize);
    if a.max_bytes.is_some() && a.backend != "persistent" {
        return Err(UserError(format!(
            "--max-bytes: only the persistent backend has it (not --backend {})",
            a.backend
        )));
    }
    let insert: ptri_terrain::Insert = a.insert.parse().map_err(|e: String| UserError(format!("--{e}")))?;
    let mut method: ptri_terrain::Method = a.method.parse().map_err(|e: String| UserError(format!("--{e}")))?;
    if insert == ptri_terrain::Insert::Circumcenter {
        method = ptri_terrain::Method::Lift;
    }
    let backend = match (method, a.backend.as_str()) {
        (ptri_terrain::Method::Lift, "persistent" | "reference") => "reference",
        (ptri_terrain::Method::Lift, o) => {
            return Err(UserError(format!(
                "--method lift / --insert circumcenter: the reference build has it (not --backend {o})"
            )));
        }
        (_, o) => o,
    };
    let (level, mesh, counters, ms) = match backend {
        "persistent" => {
            let build = || {
                let mut b = TerrainBuild::new(Arc::clone(&grid), limits);
                b.set_max_bytes(a.max_bytes);
                match b.run() {
                    (t, None) => Ok(t),
                    (_, Some(e)) => Err(e),
                }
            };
            let (t, held) = crate::alloc::retained(a.stats, build);
            let t = t.map_err(|e| UserError(e.to_string()))?;
            retained = (held, t.len());
            record = t.record_bytes();
            let k = t.len() - 1;
            let mesh = a.out.as_ref().map(|_| t.mesh(k));
            (t.level(k), mesh, t.stats(), t.build_ms())
        }
        "reference" => {
            let (t, held) = crate::alloc::retained(a.stats, || {
                ptri_terrain::reference::Terrain::<Trie>::build_rules(Arc::clone(&grid), limits, method, insert)
            });
            retained = (held, t.len());
            let k = t.len() - 1;
            let mesh = a.out.as_ref().map(|_| t.mesh(k));
            (t.level(k), mesh, t.stats(), t.build_ms())
        }
        "spade" => {
            if a.out.is_some() {
                return Err(UserError("--out: the spade baseline writes no mesh; use --backend persistent".into()));
            }
            let s = spade_baseline::build(Arc::clone(&grid), limits);
            let l = ptri_terrain::Level {
                points: s.points,
                triangles: s.triangles,
                max_error: s.max_error,
                rmse: f64::NAN,
                flops: s.stats.flops,
                key_comparisons: 0,
            };
            (l, None, s.stats, s.build_ms)
        }
        o => return Err(UserError(format!("--backend '{o}': expected persistent, reference or spade"))),
    };
    if let (Some(out), Some(mesh)) = (&a.out, &mesh) {
        let o = ExportOptions { z_scale: a.exaggerate, skirt: a.skirt, base: a.base, ..ExportOptions::default() };
        let bytes = match out.rsplit('.').next().map(str::to_ascii_lowercase).as_deref() {
            Some("obj") => obj(mesh, &o),
            Some("stl") => stl(mesh, &o),
            Some("ply") => ply(mesh, &o),
            Some("glb") => glb(mesh, &o),
            _ => return Err(UserError(format!("--out {out}: expected a .obj, .stl, .ply or .glb file name"))),
        };
        std::fs::write(out, bytes).map_err(|e| UserError(format!("{out}: {e}")))?;
    }
    if a.stats {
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
            "build_ms": ms,
            "versions": retained.1,
            "retained_bytes": retained.0,
            "record_node_bytes": record.0,
            "record_list_bytes": record.1,
            "bytes_per_version": if retained.1 > 0 { retained.0 as f64 / retained.1 as f64 } else { 0.0 },
        });
        eprintln!("{j}");
    }
    Ok(())
}
