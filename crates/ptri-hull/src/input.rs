//! Reading and writing point files: qhull/rbox format (a dimension line, a count line, then the
//! points) or plain `x y z` lines, detected from the first line. Errors name the line. (The CLI's
//! reader, here so that a fuzz target can reach it.)

use crate::Point;
use std::fmt;

/// A bad input file, with the 1-based line number where it went wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// The 1-based line.
    pub line: usize,
    /// What is wrong there.
    pub what: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.what)
    }
}

fn err(line: usize, what: impl Into<String>) -> InputError {
    InputError { line, what: what.into() }
}

fn parse_coord(tok: &str, line: usize) -> Result<f64, InputError> {
    let x: f64 = tok.parse().map_err(|_| err(line, format!("'{tok}' is not a number")))?;
    if !x.is_finite() {
        return Err(err(line, format!("coordinate '{tok}' is not finite")));
    }
    Ok(x)
}

/// Parses points from text.
pub fn parse_points(text: &str) -> Result<Vec<Point>, InputError> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let Some(&(first_no, first)) = lines.first() else {
        return Ok(Vec::new());
    };
    let toks: Vec<&str> = first.split_whitespace().collect();
    let is_header = toks.len() == 1 || toks.get(1).is_some_and(|t| t.parse::<f64>().is_err());
    if !is_header {
        return plain(&lines);
    }
    let dim: usize =
        toks[0].parse().map_err(|_| err(first_no, format!("expected the dimension, found '{}'", toks[0])))?;
    if dim != 3 {
        return Err(err(first_no, format!("dimension {dim}: only 3-dimensional points are supported")));
    }
    let &(count_no, count_line) = lines.get(1).ok_or_else(|| err(first_no + 1, "missing the point count"))?;
    let count: usize = count_line
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .ok_or_else(|| err(count_no, format!("expected the point count, found '{count_line}'")))?;
    let body = &lines[2..];
    if body.len() != count {
        let at = body.get(count).map_or(body.last().map_or(count_no, |l| l.0) + 1, |l| l.0);
        return Err(err(at, format!("the header says {count} points but the file has {}", body.len())));
    }
    plain(body)
}

fn plain(lines: &[(usize, &str)]) -> Result<Vec<Point>, InputError> {
    let mut out = Vec::with_capacity(lines.len());
    for &(no, l) in lines {
        let toks: Vec<&str> = l.split_whitespace().collect();
        if toks.len() != 3 {
            return Err(err(no, format!("expected 3 coordinates, found {}", toks.len())));
        }
        out.push([parse_coord(toks[0], no)?, parse_coord(toks[1], no)?, parse_coord(toks[2], no)?]);
    }
    Ok(out)
}

/// Points in qhull/rbox format, each coordinate in the shortest decimal that reads back exactly.
pub fn format_points(points: &[Point]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(points.len() * 60 + 16);
    let _ = writeln!(s, "3\n{}", points.len());
    for p in points {
        let _ = writeln!(s, "{:?} {:?} {:?}", p[0], p[1], p[2]);
    }
    s
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn both_formats() {
        assert_eq!(parse_points("3 rbox 2 D3\n2\n1 2 3\n4 5 6\n").unwrap(), vec![[1., 2., 3.], [4., 5., 6.]]);
        assert_eq!(parse_points("1 2 3\n4 5 6\n").unwrap(), vec![[1., 2., 3.], [4., 5., 6.]]);
        assert!(parse_points("").unwrap().is_empty());
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(parse_points("1 2 3\n4 x 6\n").unwrap_err().line, 2);
        assert_eq!(parse_points("1 2 3\n4 5\n").unwrap_err().line, 2);
        assert_eq!(parse_points("3\n3\n1 2 3\n4 5 6\n").unwrap_err().line, 5);
        assert_eq!(parse_points("2\n1\n1 2\n").unwrap_err().line, 1);
        assert_eq!(parse_points("1 2 nan\n").unwrap_err().line, 1);
        assert_eq!(parse_points("3\n2\n1 2 3\n4 5 6\n7 8 9\n").unwrap_err().line, 5);
    }

    #[test]
    fn round_trip_is_exact() {
        let pts = vec![[0.1, -1e-300, 1.0 / 3.0], [1e300, 5e-324, -0.0]];
        assert_eq!(parse_points(&format_points(&pts)).unwrap(), pts);
    }
}
