//! Drawing the figures: SVG charts, bars and TINs, and Markdown tables.

#[allow(clippy::wildcard_imports)]
use super::*;

/// A TIN drawn from above: its triangles, north up, shaded by mean height, edges in white.
pub(super) fn tin_svg(m: &ptri_terrain::Mesh, name: &str) -> String {
    let p = &m.positions;
    let n = p.len() / 3;
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    for i in 0..n {
        for k in 0..3 {
            lo[k] = lo[k].min(p[3 * i + k]);
            hi[k] = hi[k].max(p[3 * i + k]);
        }
    }
    let w = 640.0;
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let s = w / span;
    let h = (hi[1] - lo[1]) * s;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{:.0}\" viewBox=\"0 0 {w:.0} {:.0}\">\n\
         <title>{name}: {} points, {} triangles, max error {:.3}</title>\n",
        h + 24.0,
        h + 24.0,
        m.level.points,
        m.level.triangles,
        m.level.max_error
    );
    let xy = |i: u32| ((p[3 * i as usize] - lo[0]) * s, (hi[1] - p[3 * i as usize + 1]) * s);
    for t in m.indices.chunks_exact(3) {
        let z = t.iter().map(|&i| p[3 * i as usize + 2]).sum::<f64>() / 3.0;
        let g = (40.0 + 200.0 * (z - lo[2]) / (hi[2] - lo[2]).max(f64::MIN_POSITIVE)) as u8;
        let ((ax, ay), (bx, by), (cx, cy)) = (xy(t[0]), xy(t[1]), xy(t[2]));
        let _ = writeln!(
            out,
            "<polygon points=\"{ax:.1},{ay:.1} {bx:.1},{by:.1} {cx:.1},{cy:.1}\" fill=\"rgb({g},{g},{g})\" stroke=\"#fff\" stroke-width=\"0.3\"/>"
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"4\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"13\">{name}: {} points, {} triangles, max error {:.2}</text>\n</svg>",
        h + 18.0,
        m.level.points,
        m.level.triangles,
        m.level.max_error
    );
    out
}

pub(super) fn relative(out: &Path, base: &Path) -> String {
    out.strip_prefix(base).map(|p| p.display().to_string()).unwrap_or_else(|_| out.display().to_string())
}

/// A CSV as a Markdown table.
pub(super) fn table(csv: &str) -> String {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let mut s = format!("| {} |\n|{}\n", head.join(" | "), "---|".repeat(head.len()));
    for l in lines {
        s += &format!("| {} |\n", l.split(',').collect::<Vec<_>>().join(" | "));
    }
    s
}

/// A log-log (or linear) line chart as SVG.
pub(super) fn chart(title: &str, xl: &str, yl: &str, series: &[(String, Vec<(f64, f64)>)], log: bool) -> String {
    let (w, h, l, r, t, b) = (760.0, 480.0, 80.0, 250.0, 40.0, 50.0);
    let f = |v: f64| if log { v.max(1e-9).log10() } else { v };
    let pts: Vec<(f64, f64)> = series.iter().flat_map(|s| s.1.iter().map(|&(x, y)| (f(x), f(y)))).collect();
    let (x0, x1) = pts.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (y0, y1) = pts.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    let (x0, x1) = if x1 > x0 { (x0, x1) } else { (x0 - 1.0, x0 + 1.0) };
    let (y0, y1) = if y1 > y0 { (y0.floor(), y1.ceil()) } else { (y0 - 1.0, y0 + 1.0) };
    let px = |x: f64| l + (f(x) - x0) / (x1 - x0) * (w - l - r);
    let py = |y: f64| h - b - (f(y) - y0) / (y1 - y0) * (h - t - b);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{}\" y=\"22\" font-size=\"15\">{title}</text>\n",
        l
    );
    let _ = writeln!(s, "<line x1=\"{l}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>", h - b, w - r, h - b);
    let _ = writeln!(s, "<line x1=\"{l}\" y1=\"{t}\" x2=\"{l}\" y2=\"{}\" stroke=\"black\"/>", h - b);
    if log {
        let mut e = y0 as i32;
        while f64::from(e) <= y1 {
            let y = h - b - (f64::from(e) - y0) / (y1 - y0) * (h - t - b);
            let _ = writeln!(
                s,
                "<line x1=\"{l}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>",
                w - r,
                l - 6.0,
                y + 4.0
            );
            e += 1;
        }
        for &(x, _) in series.first().map(|s| s.1.as_slice()).unwrap_or(&[]) {
            let _ =
                writeln!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", px(x), h - b + 16.0, short(x));
        }
    }
    let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{xl}</text>", (l + w - r) / 2.0, h - 8.0);
    let _ = writeln!(
        s,
        "<text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">{yl}</text>",
        (t + h - b) / 2.0,
        (t + h - b) / 2.0
    );
    for (i, (name, data)) in series.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let path: Vec<String> = data.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect();
        let _ =
            writeln!(s, "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>", path.join(" "));
        for &(x, y) in data {
            let _ = writeln!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{c}\"/>", px(x), py(y));
        }
        let ly = t + 10.0 + 18.0 * i as f64;
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{c}\"/><text x=\"{}\" y=\"{}\">{name}</text>",
            w - r + 10.0,
            ly - 10.0,
            w - r + 28.0,
            ly
        );
    }
    s + "</svg>\n"
}

pub(super) fn short(x: f64) -> String {
    if x >= 1e6 {
        format!("{}M", x / 1e6)
    } else if x >= 1e3 {
        format!("{}K", (x / 1e3).round())
    } else {
        format!("{x}")
    }
}

/// Figure 5 as grouped bars (log scale).
pub(super) fn bars(rows: &[Row]) -> String {
    let (w, h, l, b, t) = (760.0, 420.0, 80.0, 60.0, 40.0);
    let vals: Vec<f64> = rows.iter().flat_map(|r| [r.key as f64, r.flops as f64]).collect();
    let lo = vals.iter().cloned().fold(f64::MAX, f64::min).log10().floor();
    let hi = vals.iter().cloned().fold(f64::MIN, f64::max).log10().ceil();
    let y = |v: f64| h - b - (v.log10() - lo) / (hi - lo) * (h - t - b);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{l}\" y=\"22\" font-size=\"15\">Figure 5: key comparisons and flops, n = {}</text>\n",
        rows.first().map_or(0, |r| r.n)
    );
    let mut e = lo as i32;
    while f64::from(e) <= hi {
        let yy = y(10f64.powi(e));
        let _ = writeln!(
            s,
            "<line x1=\"{l}\" y1=\"{yy}\" x2=\"{}\" y2=\"{yy}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>",
            w - 20.0,
            l - 6.0,
            yy + 4.0
        );
        e += 1;
    }
    let gw = (w - l - 20.0) / rows.len() as f64;
    for (i, r) in rows.iter().enumerate() {
        let x = l + gw * i as f64 + gw * 0.15;
        for (k, v) in [r.key as f64, r.flops as f64].iter().enumerate() {
            let bx = x + k as f64 * gw * 0.35;
            let _ = writeln!(
                s,
                "<rect x=\"{bx:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"/>",
                y(*v),
                gw * 0.33,
                h - b - y(*v),
                COLORS[k]
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            x + gw * 0.35,
            h - b + 16.0,
            r.dist.paper_name()
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">flops/key {:.1}</text>",
            x + gw * 0.35,
            h - b + 32.0,
            r.flops as f64 / r.key as f64
        );
    }
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"30\" width=\"12\" height=\"12\" fill=\"{}\"/><text x=\"{}\" y=\"40\">key comparisons</text>",
        w - 220.0,
        COLORS[0],
        w - 202.0
    );
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"48\" width=\"12\" height=\"12\" fill=\"{}\"/><text x=\"{}\" y=\"58\">floating-point operations</text>",
        w - 220.0,
        COLORS[1],
        w - 202.0
    );
    s + "</svg>\n"
}
