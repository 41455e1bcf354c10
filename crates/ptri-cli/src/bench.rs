//! `ptri bench hull`: build times per backend, with and without history, against qconvex on the
//! same points in the same run.

use crate::{Run, UserError, build_named, build_named_run, dist};
use clap::Args;
use ptri_hull::{BuildOptions, Distribution, Point, Retention};
use std::process::{Command, Stdio};

#[derive(Args)]
pub struct BenchHullArgs {
    /// Number of points.
    #[arg(short, long, default_value_t = 524_288)]
    pub n: usize,
    /// Distributions (comma separated); all five by default.
    #[arg(long, value_delimiter = ',')]
    pub dists: Vec<String>,
    /// Engines: `lean` (the fast engine) and reference-engine backends (comma separated).
    #[arg(long, value_delimiter = ',', default_value = "lean")]
    pub backends: Vec<String>,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Interleaved rounds; each figure is the best of them.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Also time the lean engine with `--light furthest` (no history).
    #[arg(long)]
    pub furthest: bool,
    /// Also time the lean engine (the paper's random light) on each of these thread counts (comma
    /// separated), keeping no version and every one: on two threads each step is planned on a
    /// mirror of the surface and made on the store by a second thread, the same versions as one
    /// thread.
    #[arg(long, value_delimiter = ',')]
    pub threads: Vec<usize>,
}

/// qconvex's own "CPU seconds to compute hull (after input)", in ms, or None when not installed.
pub fn qconvex_ms(pts: &[Point]) -> Option<f64> {
    let mut child = Command::new("qconvex")
        .arg("Qt")
        .arg("s")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    {
        use std::io::Write;
        let mut stdin = child.stdin.take()?;
        let text = crate::input::format_points(pts);
        stdin.write_all(text.as_bytes()).ok()?;
    }
    let out = child.wait_with_output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    let line = text.lines().find(|l| l.contains("CPU seconds to compute hull"))?;
    let secs: f64 = line.rsplit(':').next()?.trim().parse().ok()?;
    Some(secs * 1e3)
}

fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() { b } else { a.min(b) }
}

/// One round on backend `b`: build ms keeping no version, keeping every one, and the full
/// history's bytes per step.
fn time_backend(b: &str, pts: &[ptri_hull::Point], seed: u64) -> Result<(f64, f64, f64), UserError> {
    let none = build_named(
        b,
        pts.to_vec(),
        &BuildOptions { seed, retention: Retention::None, ..BuildOptions::default() },
        false,
    )?
    .stats
    .build_ms;
    // an ephemeral map copies the whole table per kept version: O(n^2), not run
    if b == "ephemeral" {
        return Ok((none, f64::NAN, f64::NAN));
    }
    let r = build_named(
        b,
        pts.to_vec(),
        &BuildOptions { seed, retention: Retention::FULL, ..BuildOptions::default() },
        true,
    )?;
    Ok((none, r.stats.build_ms, r.retained_bytes as f64 / r.stats.steps.max(1) as f64))
}

pub fn bench_hull(a: &BenchHullArgs) -> Result<(), UserError> {
    let dists: Vec<Distribution> = if a.dists.is_empty() {
        Distribution::ALL.to_vec()
    } else {
        a.dists.iter().map(|d| dist(d)).collect::<Result<_, _>>()?
    };
    let rounds = a.repeat.max(1);
    println!(
        "ptri bench hull: n = {}, seed {}; build time in ms (after input), best of {rounds} interleaved rounds",
        a.n, a.seed
    );
    println!();
    let mut header = String::from("| distribution |");
    let mut rule = String::from("|---|");
    for b in &a.backends {
        header += &format!(" {b} none | {b} full | {b} full B/step |");
        rule += "---:|---:|---:|";
    }
    let first = a.backends.first().cloned().unwrap_or_default();
    if a.furthest {
        header += " lean none, furthest |";
        rule += "---:|";
    }
    for t in &a.threads {
        header += &format!(" none, {t} thr | full, {t} thr |");
        rule += "---:|---:|";
    }
    header += &format!(" qconvex Qt | {first} none / qconvex | {first} full / qconvex |");
    rule += "---:|---:|---:|";
    if a.furthest {
        header += " furthest / qconvex |";
        rule += "---:|";
    }
    for t in &a.threads {
        header += &format!(" none {t} thr / qconvex | full {t} thr / qconvex |");
        rule += "---:|---:|";
    }
    if let (Some(t0), true) = (a.threads.first(), a.threads.len() > 1) {
        for t in &a.threads[1..] {
            header += &format!(" none: speed-up, {t} thr vs {t0} | full: speed-up, {t} thr vs {t0} |");
            rule += "---:|---:|";
        }
    }
    println!("{header}\n{rule}");
    for d in dists {
        let pts = d.points(a.n, a.seed);
        let mut best: Vec<(f64, f64, f64)> = vec![(f64::NAN, f64::NAN, f64::NAN); a.backends.len()];
        let mut q = f64::NAN;
        let mut far = f64::NAN;
        let mut prio: Vec<(f64, f64)> = vec![(f64::NAN, f64::NAN); a.threads.len()];
        for _ in 0..rounds {
            for (k, &t) in a.threads.iter().enumerate() {
                for (full, retention) in [(false, Retention::None), (true, Retention::FULL)] {
                    let o = BuildOptions { seed: a.seed, retention, light: ptri_hull::Light::Random };
                    let run = Run { threads: t.max(1), ..Run::counted(false) };
                    let ms = build_named_run("lean", pts.clone(), &o, run)?.stats.build_ms;
                    if full {
                        prio[k].1 = min(prio[k].1, ms);
                    } else {
                        prio[k].0 = min(prio[k].0, ms);
                    }
                }
            }
            if a.furthest {
                let o = BuildOptions { seed: a.seed, retention: Retention::None, light: ptri_hull::Light::Furthest };
                far = min(far, build_named("lean", pts.clone(), &o, false)?.stats.build_ms);
            }
            for (k, b) in a.backends.iter().enumerate() {
                let (none, full, bytes) = time_backend(b, &pts, a.seed)?;
                best[k] = (min(best[k].0, none), min(best[k].1, full), bytes);
            }
            q = min(q, qconvex_ms(&pts).unwrap_or(f64::NAN));
        }
        let mut row = format!("| {} |", d.paper_name());
        for &(none, full, bytes) in &best {
            row += &format!(" {} | {} | {} |", fmt(none), fmt(full), fmt(bytes));
        }
        let (n0, f0, _) = best.first().copied().unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        if a.furthest {
            row += &format!(" {} |", fmt(far));
        }
        for &(none, full) in &prio {
            row += &format!(" {} | {} |", fmt(none), fmt(full));
        }
        row += &format!(" {} | {} | {} |", fmt(q), ratio(n0, q), ratio(f0, q));
        if a.furthest {
            row += &format!(" {} |", ratio(far, q));
        }
        for &(none, full) in &prio {
            row += &format!(" {} | {} |", ratio(none, q), ratio(full, q));
        }
        if let Some(&(n1, f1)) = prio.first() {
            for &(none, full) in prio.iter().skip(1) {
                // a speed-up: the first count's time over this one's
                row += &format!(" {} | {} |", ratio(n1, none), ratio(f1, full));
            }
        }
        println!("{row}");
    }
    println!();
    println!(
        "B/step: bytes retained by the full history per step (allocator count). n/a: not run (the ephemeral \
         map cannot keep versions cheaply) or qconvex not installed (Debian: qhull-bin)."
    );
    Ok(())
}

pub fn fmt(x: f64) -> String {
    if x.is_nan() { "n/a".into() } else { format!("{x:.0}") }
}

pub fn ratio(a: f64, b: f64) -> String {
    if a.is_nan() || b.is_nan() || b == 0.0 { "n/a".into() } else { format!("{:.2}", a / b) }
}
