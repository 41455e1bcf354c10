//! Reading and writing 2D point sets and their triangulations: `x y` files (qhull's `2` / count
//! header allowed; errors name the line), and the triangles in qhull's `i` layout or as OFF. The
//! CLI reads and writes through these.

use super::Point;
use std::fmt::Write as _;

/// A file format for a triangulation.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TriFormat {
    /// The triangle count, then one `a b c` line per triangle (counter-clockwise), as qhull's `i`.
    Tri,
    /// OFF of the points (z = 0) and triangles.
    Off,
}

/// `tris` over `points` in `format` (coordinates in the shortest decimal that reads back exactly).
#[must_use]
pub fn write(format: TriFormat, points: &[Point], tris: &[[u32; 3]]) -> String {
    let mut s = String::with_capacity(tris.len() * 24 + points.len() * 40 + 32);
    match format {
        TriFormat::Tri => {
            let _ = writeln!(s, "{}", tris.len());
            for t in tris {
                let _ = writeln!(s, "{} {} {}", t[0], t[1], t[2]);
            }
        }
        TriFormat::Off => {
            let _ = writeln!(s, "OFF\n{} {} 0", points.len(), tris.len());
            for p in points {
                let _ = writeln!(s, "{:?} {:?} 0", p[0], p[1]);
            }
            for t in tris {
                let _ = writeln!(s, "3 {} {} {}", t[0], t[1], t[2]);
            }
        }
    }
    s
}

/// Parses `x y` points (finite numbers; `#` starts a comment).
///
/// # Errors
/// A message naming the line: a wrong count of numbers, a bad or infinite number, a header of
/// another dimension or a count the file does not have.
pub fn parse_points(text: &str) -> Result<Vec<Point>, String> {
    let mut rows: Vec<(usize, Vec<&str>)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").split_whitespace().collect::<Vec<_>>()))
        .filter(|(_, w)| !w.is_empty())
        .collect();
    let mut expect = None;
    if rows.len() >= 2 && rows[0].1.len() == 1 && rows[1].1.len() == 1 {
        if rows[0].1[0] != "2" {
            return Err(format!("line {}: dimension {}, expected 2", rows[0].0, rows[0].1[0]));
        }
        let n: usize =
            rows[1].1[0].parse().map_err(|_| format!("line {}: '{}' is not a count", rows[1].0, rows[1].1[0]))?;
        expect = Some(n);
        rows.drain(..2);
    }
    let mut out = Vec::with_capacity(rows.len());
    for (line, w) in rows {
        if w.len() != 2 {
            return Err(format!("line {line}: {} numbers, expected 2 (x y)", w.len()));
        }
        let mut p = [0.0; 2];
        for k in 0..2 {
            let x: f64 = w[k].parse().map_err(|_| format!("line {line}: '{}' is not a number", w[k]))?;
            if !x.is_finite() {
                return Err(format!("line {line}: '{}' is not finite", w[k]));
            }
            p[k] = x;
        }
        out.push(p);
    }
    if let Some(n) = expect
        && n != out.len()
    {
        return Err(format!("the header says {n} points, the file has {}", out.len()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_it_is_given_and_names_the_line_otherwise() {
        assert_eq!(parse_points("# two\n0 0\n1.5 -2 # c\n").unwrap(), vec![[0.0, 0.0], [1.5, -2.0]]);
        assert_eq!(parse_points("2\n1\n3 4\n").unwrap(), vec![[3.0, 4.0]]);
        assert_eq!(parse_points("0 0\n1 x\n").unwrap_err(), "line 2: 'x' is not a number");
        assert_eq!(parse_points("0 0 0\n").unwrap_err(), "line 1: 3 numbers, expected 2 (x y)");
        assert_eq!(parse_points("3\n1\n0 0\n").unwrap_err(), "line 1: dimension 3, expected 2");
        assert_eq!(parse_points("2\n3\n0 0\n").unwrap_err(), "the header says 3 points, the file has 1");
        assert_eq!(parse_points("1 inf\n").unwrap_err(), "line 1: 'inf' is not finite");
    }

    #[test]
    fn writes_the_triangles_in_each_format() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]];
        assert_eq!(write(TriFormat::Tri, &pts, &[[0, 1, 2]]), "1\n0 1 2\n");
        assert_eq!(write(TriFormat::Off, &pts, &[[0, 1, 2]]), "OFF\n3 1 0\n0.0 0.0 0\n1.0 0.0 0\n0.0 0.5 0\n3 0 1 2\n");
    }
}
