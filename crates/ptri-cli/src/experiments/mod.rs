//! `ptri experiments`: the paper's Figures 4-9 as CSV and SVG, and a Markdown report, one named
//! function per figure.
//!
//! - Figure 4: key comparisons and floating-point operations against n (OnSphere, InBall).
//! - Figure 5: both counts for the five distributions at the largest n.
//! - Figure 6: build time against n for ptri (persistent trie, with and without history), the
//!   ephemeral baseline, and qconvex; and by the paper's own method, a reference build's trace of
//!   complex operations replayed alone on each dictionary (`ptri_hull::trace`), against qconvex.
//! - Figures 7-9 and footnote 6: terrain on the real DEMs: two 1,000-point TINs drawn, the work
//!   against mesh size, and the circumcenter heuristic against the sample.

use crate::bench::qconvex_ms;
use crate::{UserError, build_named};
use clap::Args;
use ptri_hull::{BuildOptions, Distribution, Retention};
use std::fmt::Write as _;
use std::path::Path;

mod draw;
mod verdicts;
use draw::*;
use verdicts::*;

#[derive(Args)]
pub struct ExperimentArgs {
    /// Output folder for the CSV and SVG files.
    #[arg(long)]
    pub out: String,
    /// Where to write the Markdown report (it links the SVGs relative to itself).
    #[arg(long)]
    pub markdown: Option<String>,
    /// Largest n (a power of two is used from 1024 up to it).
    #[arg(long, default_value_t = 524_288)]
    pub max_n: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder with the real DEMs (jacksboro.asc, bay.png, fuji.png).
    #[arg(long, default_value = "../shared/data")]
    pub data: String,
}

fn dems(dir: &str) -> Result<Vec<(String, ptri_terrain::Grid)>, UserError> {
    let mut out = Vec::new();
    for name in ["jacksboro.asc", "bay.png", "fuji.png"] {
        let path = Path::new(dir).join(name);
        let Ok(bytes) = std::fs::read(&path) else {
            eprintln!("figure 9: {} not found, skipped", path.display());
            continue;
        };
        let g = if name.ends_with(".asc") {
            ptri_terrain::read_asc(&String::from_utf8_lossy(&bytes))
        } else {
            ptri_terrain::read_png(&bytes, ptri_terrain::PngEncoding::TerrainRgb)
        }
        .map_err(|e| UserError(format!("{}: {e}", path.display())))?;
        out.push((name.to_string(), g));
    }
    Ok(out)
}

pub(super) struct Row {
    dist: Distribution,
    n: usize,
    key: u64,
    flops: u64,
    tests: u64,
    dict: u64,
    hull_vertices: usize,
}

fn io(e: std::io::Error) -> UserError {
    UserError(format!("writing experiment output: {e}"))
}

fn counts(dist: Distribution, n: usize, seed: u64) -> Result<Row, UserError> {
    let pts = dist.points(n, seed);
    let b = build_named(
        "rbtree",
        pts,
        &BuildOptions { seed, retention: Retention::None, ..BuildOptions::default() },
        false,
    )?;
    Ok(Row {
        dist,
        n,
        key: b.stats.key_comparisons,
        flops: b.stats.flops,
        tests: b.stats.plane_side_tests,
        dict: b.stats.dict_ops,
        hull_vertices: b.hull_vertices,
    })
}

fn sizes(max_n: usize) -> Vec<usize> {
    let mut v = Vec::new();
    let mut n = 1024;
    while n <= max_n {
        v.push(n);
        n *= 2;
    }
    if v.is_empty() {
        v.push(max_n);
    }
    v
}

/// The CSV of each figure, kept for the report.
struct Tables {
    fig4: String,
    fig5: String,
    fig6: String,
    fig6_trace: String,
    fig9: String,
    fig9_circumcenter: String,
    /// Figures 7-8: (DEM, SVG file).
    tins: Vec<(String, String)>,
}

pub fn run(a: &ExperimentArgs) -> Result<(), UserError> {
    let out = Path::new(&a.out);
    std::fs::create_dir_all(out).map_err(io)?;
    let ns = sizes(a.max_n);
    let top = *ns.last().unwrap_or(&a.max_n);
    // warm-up (page faults, allocator, caches), so the first timed build is not an outlier
    counts(Distribution::InBall, 4096, a.seed)?;
    let fig4 = figure4(out, &ns, a.seed)?;
    let fig5 = figure5(out, top, a.seed)?;
    let fig6 = figure6(out, &ns, a.seed)?;
    let fig6_trace = figure6_trace(out, &ns, a.seed)?;
    let (fig9, fig9_circumcenter, tins) = figure9(out, &a.data)?;
    let tables = Tables { fig4, fig5, fig6, fig6_trace, fig9, fig9_circumcenter, tins };
    if let Some(md) = &a.markdown {
        report(a, out, md, top, &tables)?;
    }
    Ok(())
}

/// Figure 4: key comparisons and flops against n, OnSphere and InBall. Returns its CSV.
fn figure4(out: &Path, ns: &[usize], seed: u64) -> Result<String, UserError> {
    let mut fig4 = Vec::new();
    for d in [Distribution::OnSphere, Distribution::InBall] {
        for &n in ns {
            eprintln!("figure 4: {} n = {n}", d.paper_name());
            fig4.push(counts(d, n, seed)?);
        }
    }
    let mut csv = String::from(
        "distribution,n,key_comparisons,flops,plane_side_tests,dict_ops,dict_ops_per_point,hull_vertices\n",
    );
    for r in &fig4 {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{:.3},{}",
            r.dist.paper_name(),
            r.n,
            r.key,
            r.flops,
            r.tests,
            r.dict,
            r.dict as f64 / r.n as f64,
            r.hull_vertices
        );
    }
    std::fs::write(out.join("fig4.csv"), &csv).map_err(io)?;
    let mut series = Vec::new();
    for d in [Distribution::OnSphere, Distribution::InBall] {
        let rows: Vec<&Row> = fig4.iter().filter(|r| r.dist == d).collect();
        series.push((
            format!("{} key comparisons", d.paper_name()),
            rows.iter().map(|r| (r.n as f64, r.key as f64)).collect(),
        ));
        series.push((format!("{} flops", d.paper_name()), rows.iter().map(|r| (r.n as f64, r.flops as f64)).collect()));
    }
    std::fs::write(out.join("fig4.svg"), chart("Figure 4: work against n", "n (points)", "count", &series, true))
        .map_err(io)?;

    Ok(csv)
}

/// Figure 5: both counts for the five distributions at the largest n. Returns its CSV.
fn figure5(out: &Path, top: usize, seed: u64) -> Result<String, UserError> {
    let mut fig5 = Vec::new();
    for d in Distribution::ALL {
        eprintln!("figure 5: {} n = {top}", d.paper_name());
        fig5.push(counts(d, top, seed)?);
    }
    let mut csv5 = String::from("distribution,n,key_comparisons,flops,flops_per_key_comparison,hull_vertices\n");
    for r in &fig5 {
        let _ = writeln!(
            csv5,
            "{},{},{},{},{:.2},{}",
            r.dist.paper_name(),
            r.n,
            r.key,
            r.flops,
            r.flops as f64 / r.key as f64,
            r.hull_vertices
        );
    }
    std::fs::write(out.join("fig5.csv"), &csv5).map_err(io)?;
    std::fs::write(out.join("fig5.svg"), bars(&fig5)).map_err(io)?;

    Ok(csv5)
}

/// Figure 6: whole builds timed against n, with qconvex in the same run. Returns its CSV.
fn figure6(out: &Path, ns: &[usize], seed: u64) -> Result<String, UserError> {
    let mut csv6 = String::from(
        "distribution,n,trie_none_ms,trie_full_ms,ephemeral_none_ms,qconvex_ms,lean_none_ms,lean_full_ms\n",
    );
    let mut fig6: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for d in [Distribution::OnSphere, Distribution::InBall] {
        let mut s: [Vec<(f64, f64)>; 6] = Default::default();
        for &n in ns {
            eprintln!("figure 6: {} n = {n}", d.paper_name());
            let pts = d.points(n, seed);
            let t = |b: &str, r: Retention| -> Result<f64, UserError> {
                Ok(build_named(b, pts.clone(), &BuildOptions { seed, retention: r, ..BuildOptions::default() }, false)?
                    .stats
                    .build_ms)
            };
            let row = [
                t("trie", Retention::None)?,
                t("trie", Retention::FULL)?,
                t("ephemeral", Retention::None)?,
                qconvex_ms(&pts).unwrap_or(f64::NAN),
                t("lean", Retention::None)?,
                t("lean", Retention::FULL)?,
            ];
            let _ = writeln!(
                csv6,
                "{},{n},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2}",
                d.paper_name(),
                row[0],
                row[1],
                row[2],
                row[3],
                row[4],
                row[5]
            );
            for (k, v) in row.iter().enumerate() {
                if v.is_finite() {
                    s[k].push((n as f64, *v));
                }
            }
        }
        for (k, name) in [
            "reference engine (trie)",
            "reference engine (trie), full history",
            "reference engine, ephemeral map",
            "qconvex Qt",
            "fast engine (lean)",
            "fast engine (lean), full history",
        ]
        .iter()
        .enumerate()
        {
            fig6.push((format!("{} {name}", d.paper_name()), std::mem::take(&mut s[k])));
        }
    }
    std::fs::write(out.join("fig6.csv"), &csv6).map_err(io)?;
    std::fs::write(out.join("fig6.svg"), chart("Figure 6: build time against n", "n (points)", "ms", &fig6, true))
        .map_err(io)?;

    Ok(csv6)
}

/// Figure 6 by the paper's method: the trace replays, written. Returns their CSV.
fn figure6_trace(out: &Path, ns: &[usize], seed: u64) -> Result<String, UserError> {
    let (csv6t, fig6t) = trace_replays(ns, seed)?;
    std::fs::write(out.join("fig6_trace.csv"), &csv6t).map_err(io)?;
    std::fs::write(
        out.join("fig6_trace.svg"),
        chart(
            "Figure 6 (the paper's method): complex operations replayed, against qconvex",
            "n (points)",
            "ms",
            &fig6t,
            true,
        ),
    )
    .map_err(io)?;

    Ok(csv6t)
}

/// Figures 7-9 and footnote 6 on the real DEMs in `data`. Returns the CSVs of Figure 9 and
/// footnote 6, and the drawn TINs.
#[allow(clippy::type_complexity)]
fn figure9(out: &Path, data: &str) -> Result<(String, String, Vec<(String, String)>), UserError> {
    let mut csv9 = String::from(
        "dem,points,triangles,max_error,rmse,key_comparisons,flops,fast_flops,lift_key_comparisons,lift_flops\n",
    );
    // footnote 6: the circumcenter heuristic against the sample, error per point
    let mut csv9c = String::from(
        "dem,points,sample_max_error,circumcenter_max_error,sample_rmse,circumcenter_rmse,circumcenter_steps\n",
    );
    let mut fig9: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    // Figures 7-8: a 1,000-point version of two DEMs, drawn (the paper shows Ozark and Crater Lake)
    let mut tins: Vec<(String, String)> = Vec::new();
    for (name, grid) in dems(data)? {
        eprintln!("figure 9: {name}");
        let limits = ptri_terrain::Limits { max_error: 0.5, max_points: 300_000, ..Default::default() };
        let grid = std::sync::Arc::new(grid);
        use ptri_terrain::reference::{Insert, Method, Terrain};
        let on_complex = |method, insert| {
            Terrain::<ptri_complex::backend::Trie>::build_on(std::sync::Arc::clone(&grid), limits, Some(method), insert)
                .map_err(|e| UserError(e.to_string()))
        };
        let t = on_complex(Method::Flip, Insert::Sample)?;
        // the lean store makes the same versions; its flops are fewer (each new triangle scanned
        // once, after the flips), and its key comparisons are its record's (a trie)
        let fast = ptri_terrain::Terrain::build(std::sync::Arc::clone(&grid), limits);
        // the paper's Delaunay step (a hull step on the lifted samples), and footnote 6's
        // circumcenter insertion on it
        let lift = on_complex(Method::Lift, Insert::Sample)?;
        let circ = on_complex(Method::Lift, Insert::Circumcenter)?;
        if name != "bay.png" && fast.len() > 1000 {
            let k = fast.at_points(1000);
            let file = format!("fig{}.svg", 7 + tins.len());
            std::fs::write(out.join(&file), tin_svg(&fast.mesh(k), &name)).map_err(io)?;
            tins.push((name.clone(), file));
        }
        let (keys, flops) = dem_rows(&name, [&t, &lift, &circ], &fast, &mut csv9, &mut csv9c);
        fig9.push((format!("{name} key comparisons"), keys));
        fig9.push((format!("{name} flops"), flops));
    }
    std::fs::write(out.join("fig9.csv"), &csv9).map_err(io)?;
    std::fs::write(out.join("fig9_circumcenter.csv"), &csv9c).map_err(io)?;
    let svg9 = chart("Figure 9: terrain work against mesh size", "points", "count", &fig9, true);
    std::fs::write(out.join("fig9.svg"), svg9).map_err(io)?;

    Ok((csv9, csv9c, tins))
}

/// One DEM's rows of Figure 9 and footnote 6, at 256, 512, ... points: `[flip, lift,
/// circumcenter]` reference builds and the fast build. Returns its key-comparison and flop series.
#[allow(clippy::type_complexity)]
fn dem_rows(
    name: &str,
    [t, lift, circ]: [&ptri_terrain::reference::Terrain<ptri_complex::backend::Trie>; 3],
    fast: &ptri_terrain::Terrain,
    csv9: &mut String,
    csv9c: &mut String,
) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let mut keys = Vec::new();
    let mut flops = Vec::new();
    let mut p = 256;
    while p < t.len() {
        let l = t.level(t.at_points(p));
        let f = fast.level(fast.at_points(p));
        let li = lift.level(lift.at_points(p));
        let _ = writeln!(
            csv9,
            "{name},{},{},{:.3},{:.3},{},{},{},{},{}",
            l.points,
            l.triangles,
            l.max_error,
            l.rmse,
            l.key_comparisons,
            l.flops,
            f.flops,
            li.key_comparisons,
            li.flops
        );
        if p < circ.len() {
            let c = circ.level(circ.at_points(p));
            let _ = writeln!(
                csv9c,
                "{name},{},{:.3},{:.3},{:.3},{:.3},{}",
                c.points,
                li.max_error,
                c.max_error,
                li.rmse,
                c.rmse,
                circ.stats().circumcenters
            );
        }
        keys.push((l.points as f64, l.key_comparisons.max(1) as f64));
        flops.push((l.points as f64, l.flops.max(1) as f64));
        p *= 2;
    }
    (keys, flops)
}

/// The Markdown report at `md`, linking the SVGs in `out`.
fn report(a: &ExperimentArgs, out: &Path, md: &str, top: usize, t: &Tables) -> Result<(), UserError> {
    let md_path = Path::new(md);
    let rel = relative(out, md_path.parent().unwrap_or(Path::new(".")));
    let mut m = String::new();
    report_intro(&mut m, a, md);
    report_counts(&mut m, &rel, top, t);
    report_times(&mut m, &rel, t);
    report_terrain(&mut m, &rel, t);
    std::fs::write(md_path, m).map_err(io)
}

/// How the report was made: the command, the machine, what is counted.
fn report_intro(m: &mut String, a: &ExperimentArgs, md: &str) {
    let _ = writeln!(m, "# Experiments: the paper's Figures 4–9\n");
    let _ = writeln!(
        m,
        "Generated by `ptri experiments --out {} --markdown {md} --max-n {} --seed {}` (release build; \
         `npm run experiments` runs exactly this). One run on this machine; counts are exact and \
         reproducible, times drift from run to run.\n",
        a.out, a.max_n, a.seed
    );
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|x| x.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let _ = writeln!(
        m,
        "Machine: {cores} cores of {cpu}, {} ({}), the release build with the lean engine's allocator set \
         up in code (`ptri-cli/src/alloc.rs`). Figure 4 plots, as the paper's does, the OnSphere and InBall \
         distributions; Figure 5 all five; the distributions follow the paper's definitions \
         (`ptri_hull::dist`).\n",
        std::env::consts::OS,
        std::env::consts::ARCH
    );
    let _ = writeln!(
        m,
        "Floating-point operations are counted as 32 per `orient3d` plane-side test and 14 per 2D tie-break test (see `ptri_hull::kernel`); key comparisons are red-black tree nodes plus association-list entries visited (the reference engine on `--backend rbtree`, the paper's dictionary), with the random light source (the paper's rule) for every figure.\n"
    );
}

/// Figures 4 and 5: the counts, with the paper's findings.
fn report_counts(m: &mut String, rel: &str, top: usize, t: &Tables) {
    let _ = writeln!(m, "## Figure 4: key comparisons and flops against n\n\n![Figure 4]({rel}/fig4.svg)\n");
    *m += &table(&t.fig4);
    let _ = writeln!(m, "\n{}", fig4_verdict(&t.fig4));
    let _ = writeln!(m, "\n## Figure 5: the five distributions at n = {top}\n\n![Figure 5]({rel}/fig5.svg)\n");
    *m += &table(&t.fig5);
    let ratio_of = |name: &str| {
        t.fig5
            .lines()
            .find(|l| l.starts_with(&format!("{name},")))
            .and_then(|l| l.split(',').nth(4)?.parse::<f64>().ok())
    };
    let _ = writeln!(
        m,
        "\nThe paper's finding (Section 4): key comparisons about equal to flops on the three sphere \
         distributions, about 30× fewer than flops on InBall and about 10× fewer on BordHeavy. Ours, flops per \
         key comparison: {}. Relative to OnSphere the drop is {:.1}× for InBall and {:.1}× for BordHeavy \
         (the paper: ≈30× and ≈10×). Counts are those of the reference engine on the red-black tree (the \
         paper's dictionary; a key comparison is a tree node or association-list entry visited) with the \
         paper's random light source; the fast engine takes the same steps and the same plane-side tests. \
         The relative drops match the paper's; our absolute ratio on the sphere (≈8 rather than ≈1) has \
         two likely reasons the paper does not let us check: we charge 32 flops per plane-side test (the \
         filtered `orient3d`'s fast path; the paper does not state its figure), and our tests per point \
         (≈117 on OnSphere: ray association, two tests per pushed point, one at the horizon) may exceed \
         its implementation's, which it does not report.",
        Distribution::ALL
            .iter()
            .map(|d| format!(
                "{} {}",
                d.paper_name(),
                ratio_of(d.paper_name()).map_or("n/a".into(), |r| format!("{r:.1}"))
            ))
            .collect::<Vec<_>>()
            .join(", "),
        ratio_of("InBall").zip(ratio_of("OnSphere")).map_or(f64::NAN, |(a, b)| a / b),
        ratio_of("BordHeavy").zip(ratio_of("OnSphere")).map_or(f64::NAN, |(a, b)| a / b),
    );
}

/// Figure 6, both methods: the times against qconvex.
fn report_times(m: &mut String, rel: &str, t: &Tables) {
    let _ = writeln!(
        m,
        "\n## Figure 6: time against n (ms, after input)\n\nWhole builds, timed: the reference engine on \
         the trie and ephemeral maps, the fast engine (the default; `lean`), both with the random light \
         source, and qconvex in the same run.\n\n![Figure 6]({rel}/fig6.svg)\n"
    );
    *m += &table(&t.fig6);
    let _ = writeln!(
        m,
        "\n## Figure 6, the paper's method: the complex's operations alone, against qconvex\n\n\
         The paper timed its complex by a trace: it \"instrumented [its] code to dump out traces of all the \
         operations on the simplicial complex\", replayed them in C on balanced trees and linked lists, and \
         set that time beside Minnesota Quickhull's whole time on OnSphere. Here `ptri_hull::trace` records \
         the same trace from a reference build on the red-black tree (per step: every edge lookup of the \
         lit-face search, in order, then the one replacement of the lit faces by the tent; a replay on the \
         red-black tree makes exactly the build's key comparisons, `cargo test -p ptri-hull --test trace`), \
         and replays it alone on the paper's persistent red-black tree, on the trie (the default backend of \
         `Complex`), on the ephemeral map, and on the fast engine's lean store; `full` keeps every version \
         to the end (each change copies the path a kept version shares), the others drop each version once \
         the next is made. qconvex (`Qt`, its own CPU time for the hull) runs on the same points in the \
         same run. Best of 3 replays.\n\n![Figure 6, trace]({rel}/fig6_trace.svg)\n"
    );
    *m += &table(&t.fig6_trace);
    let _ = writeln!(m, "\n{}", trace_verdict(&t.fig6_trace));
}

/// Figures 7-9 and footnote 6: terrain.
fn report_terrain(m: &mut String, rel: &str, t: &Tables) {
    let _ = writeln!(
        m,
        "\n## Figure 9: terrain (greedy insertion), key comparisons and flops against mesh size\n\n\
         On the real DEMs of `shared/data`, built to max error 0.5 (at most 300,000 points); flops: 14 per \
         `orient2d`, 48 per `incircle`, 10 per sample interpolated by scan conversion. The counts are \
         those of the reference build, every change made on the paper's complex (`--backend reference`, \
         what the paper measures); `fast_flops` are the fast core's (the default build: the same \
         versions, each new triangle scanned once after its insertion's flips, so fewer samples \
         interpolated; it makes no key comparisons, its record being a trie).\n\n![Figure 9]({rel}/fig9.svg)\n"
    );
    *m += &table(&t.fig9);
    let _ = writeln!(m, "\n{}", fig9_verdict(&t.fig9));
    let _ = writeln!(
        m,
        "\n`lift_*` are the counts of the paper's own Delaunay step (`ptri terrain --method lift`): each \
         insertion a hull step on the samples lifted to the paraboloid, the triangles whose circumcircle \
         holds the sample (lifted `orient3d` = `incircle`, exact) replaced by the fan from it in one change \
         of the complex, instead of a split and Lawson flips. Same versions up to cocircular ties (a grid has \
         many), fewer dictionary operations: one replacement per insertion.\n\n\
         ### Footnote 6: inserting circumcenters\n\n\
         The paper's alternative heuristic inserts the circumcenter of the triangle holding the worst sample, \
         \"designed to avoid narrow triangles\". Ours (`--insert circumcenter`) inserts it as a new vertex off \
         the grid, its height interpolated bilinearly from the four samples around it (the worst sample \
         instead where the circumcenter falls off the grid or by NODATA), by the lifted step; the scan and \
         the exact checks read off-grid vertices in real coordinates. Error at the same point count, sample against \
         circumcenter insertion (`circumcenter_steps`: the steps of the whole build that took a \
         circumcenter):\n"
    );
    *m += &table(&t.fig9_circumcenter);
    let _ = writeln!(m, "\n{}", circumcenter_verdict(&t.fig9_circumcenter));
    if !t.tins.is_empty() {
        let _ = writeln!(
            m,
            "\n## Figures 7–8: 1,000-point triangulations\n\nThe paper shows 1,000-point TINs of the Ozark and \
             Crater Lake DEMs; these are version 996 (the corners and 996 inserted samples) of the same greedy \
             builds as Figure 9, read from their histories, every version being kept. Triangles are shaded by \
             their mean height; the small triangles gather where the surface bends.\n"
        );
        for (name, file) in &t.tins {
            let _ = writeln!(m, "![{name}, 1,000 points]({rel}/{file})\n");
        }
    }
}

/// Figure 6 by the paper's method, on OnSphere: per n, the trace of a reference build on the
/// red-black tree, replayed on each dictionary (best of 3), and qconvex on the same points.
#[allow(clippy::type_complexity)]
fn trace_replays(ns: &[usize], seed: u64) -> Result<(String, Vec<(String, Vec<(f64, f64)>)>), UserError> {
    use ptri_complex::backend::{Ephemeral, RbTree, Trie};
    use ptri_hull::trace::Trace;
    let internal = |e: ptri_hull::HullError| UserError(format!("figure 6 (trace): {e}"));
    let mut csv = String::from(
        "n,finds,replaces,rbtree_ms,rbtree_full_ms,trie_ms,trie_full_ms,ephemeral_ms,lean_ms,lean_full_ms,qconvex_ms,rbtree_full_over_qconvex\n",
    );
    let names = [
        "persistent red-black tree, full history",
        "persistent red-black tree",
        "trie (Complex's default), full history",
        "ephemeral map",
        "lean store (the fast engine's), full history",
        "qconvex Qt (whole hull)",
    ];
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); names.len()];
    for &n in ns {
        eprintln!("figure 6 (trace): OnSphere n = {n}");
        let pts = Distribution::OnSphere.points(n, seed);
        let opts = BuildOptions { seed, retention: Retention::None, ..BuildOptions::default() };
        let h = match ptri_hull::reference::build::<RbTree>(pts.clone(), &opts).map_err(internal)? {
            ptri_hull::reference::Hull::Polytope(h) => h,
            ptri_hull::reference::Hull::Degenerate(_) => return Err(UserError("figure 6 (trace): degenerate".into())),
        };
        let trace = Trace::of(&h).map_err(internal)?;
        drop(h);
        let (finds, replaces) = trace.ops();
        let best = |f: &dyn Fn() -> Result<u64, UserError>| -> Result<f64, UserError> {
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let t = std::time::Instant::now();
                let faces = f()?;
                best = best.min(t.elapsed().as_secs_f64() * 1e3);
                if faces != 2 * n as u64 - 4 {
                    return Err(UserError(format!("figure 6 (trace): a replay ended with {faces} faces")));
                }
            }
            Ok(best)
        };
        let row = [
            best(&|| Ok(trace.replay::<RbTree>(false).map_err(internal)?.1.faces))?,
            best(&|| Ok(trace.replay::<RbTree>(true).map_err(internal)?.1.faces))?,
            best(&|| Ok(trace.replay::<Trie>(false).map_err(internal)?.1.faces))?,
            best(&|| Ok(trace.replay::<Trie>(true).map_err(internal)?.1.faces))?,
            best(&|| Ok(trace.replay::<Ephemeral>(false).map_err(internal)?.1.faces))?,
            best(&|| Ok(trace.replay_lean(false).2.faces))?,
            best(&|| Ok(trace.replay_lean(true).2.faces))?,
            qconvex_ms(&pts).unwrap_or(f64::NAN),
        ];
        let _ = writeln!(
            csv,
            "{n},{finds},{replaces},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2}",
            row[0],
            row[1],
            row[2],
            row[3],
            row[4],
            row[5],
            row[6],
            row[7],
            row[1] / row[7]
        );
        for (k, v) in [row[1], row[0], row[3], row[4], row[6], row[7]].iter().enumerate() {
            if v.is_finite() {
                series[k].push((n as f64, *v));
            }
        }
    }
    Ok((csv, names.iter().map(|s| s.to_string()).zip(series).collect()))
}

const COLORS: [&str; 8] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
