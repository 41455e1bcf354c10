//! Writing a hull's faces: qhull's `i` layout, OFF, OBJ and PLY. The CLI writes these, and the
//! WASM binding (so the explorer) calls the same functions; [`crate::input`] reads the points.
//!
//! Coordinates are written in the shortest decimal that reads back exactly. OFF, OBJ and PLY hold
//! only the vertices the faces use, renumbered in ascending input order.

use crate::Point;
use std::fmt::Write as _;

/// A file format for a hull's faces.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum HullFormat {
    /// The face count, then `a b c` per face (input indices, counter-clockwise from outside), as
    /// `qconvex Qt i` writes it.
    QhullI,
    /// Geomview OFF.
    Off,
    /// Wavefront OBJ.
    Obj,
    /// ASCII PLY.
    Ply,
    /// ASCII STL: each face with its unit normal, outward.
    Stl,
}

impl HullFormat {
    /// Every format, by name. A new format is a variant, its row here, its line in
    /// [`description`](Self::description) and its branch in [`write`]: the CLI's `--format`, the
    /// WASM binding's `exportHull` and so the package take their formats from this list.
    pub const ALL: [(&'static str, HullFormat); 5] = [
        ("qhull-i", HullFormat::QhullI),
        ("off", HullFormat::Off),
        ("obj", HullFormat::Obj),
        ("ply", HullFormat::Ply),
        ("stl", HullFormat::Stl),
    ];

    /// The format's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        HullFormat::ALL.iter().find(|(_, f)| *f == self).map_or("", |(n, _)| n)
    }

    /// One line saying what the format holds (the CLI's help).
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            HullFormat::QhullI => "The layout of `qconvex Qt i` (counter-clockwise from outside)",
            HullFormat::Off => "Geomview OFF of the hull's vertices and faces",
            HullFormat::Obj => "Wavefront OBJ of the hull's vertices and faces",
            HullFormat::Ply => "ASCII PLY of the hull's vertices and faces",
            HullFormat::Stl => "ASCII STL of the hull's faces, with outward unit normals",
        }
    }
}

impl std::str::FromStr for HullFormat {
    type Err = ptri_complex::OptionError;
    fn from_str(s: &str) -> Result<Self, ptri_complex::OptionError> {
        HullFormat::ALL.iter().find(|(n, _)| *n == s).map(|&(_, f)| f).ok_or_else(|| {
            let names: Vec<&str> = HullFormat::ALL.iter().map(|(n, _)| *n).collect();
            ptri_complex::OptionError::word("format", s, format!("one of {}", names.join(", ")))
        })
    }
}

/// A face names a point that is not there.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadFace {
    /// The face's position in the list.
    pub face: usize,
    /// The index it names.
    pub index: u32,
    /// The number of points.
    pub points: usize,
}

impl std::fmt::Display for BadFace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "face {} names point {}, but there are {} points", self.face, self.index, self.points)
    }
}

/// `faces` over `points` in `format`.
///
/// # Errors
/// A face naming a point past the end of `points` ([`BadFace`]).
pub fn write(format: HullFormat, points: &[Point], faces: &[[u32; 3]]) -> Result<String, BadFace> {
    if let Some((face, &index)) =
        faces.iter().enumerate().find_map(|(i, f)| f.iter().find(|&&v| v as usize >= points.len()).map(|v| (i, v)))
    {
        return Err(BadFace { face, index, points: points.len() });
    }
    let mut s = String::with_capacity(faces.len() * 24 + 64);
    if format == HullFormat::QhullI {
        let _ = writeln!(s, "{}", faces.len());
        for f in faces {
            let _ = writeln!(s, "{} {} {}", f[0], f[1], f[2]);
        }
        return Ok(s);
    }
    if format == HullFormat::Stl {
        return Ok(stl(points, faces));
    }
    let mut verts: Vec<u32> = faces.iter().flatten().copied().collect();
    verts.sort_unstable();
    verts.dedup();
    let index = |v: u32| verts.binary_search(&v).unwrap_or(0);
    match format {
        HullFormat::Off => {
            let _ = writeln!(s, "OFF\n{} {} 0", verts.len(), faces.len());
        }
        HullFormat::Obj => s.push_str("# ptri convex hull\n"),
        _ => {
            let _ = write!(
                s,
                "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n\
                 element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                verts.len(),
                faces.len()
            );
        }
    }
    let prefix = if format == HullFormat::Obj { "v " } else { "" };
    for &v in &verts {
        let p = points[v as usize];
        let _ = writeln!(s, "{prefix}{:?} {:?} {:?}", p[0], p[1], p[2]);
    }
    for f in faces {
        let [a, b, c] = f.map(index);
        let _ = if format == HullFormat::Obj {
            writeln!(s, "f {} {} {}", a + 1, b + 1, c + 1)
        } else {
            writeln!(s, "3 {a} {b} {c}")
        };
    }
    Ok(s)
}

/// ASCII STL: a facet per face, its vertices counter-clockwise from outside, with its unit normal
/// (the zero vector for a face of no area).
fn stl(points: &[Point], faces: &[[u32; 3]]) -> String {
    let mut s = String::with_capacity(faces.len() * 200 + 32);
    s.push_str("solid ptri\n");
    for f in faces {
        let [a, b, c] = f.map(|v| points[v as usize]);
        let (u, w) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if len > 0.0 { n.map(|x| x / len) } else { [0.0; 3] };
        let _ = writeln!(s, "facet normal {:?} {:?} {:?}\n outer loop", n[0], n[1], n[2]);
        for p in [a, b, c] {
            let _ = writeln!(s, "  vertex {:?} {:?} {:?}", p[0], p[1], p[2]);
        }
        s.push_str(" endloop\nendfacet\n");
    }
    s.push_str("endsolid ptri\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const PTS: [Point; 5] = [[9.0, 9.0, 9.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.1]];
    const FACES: [[u32; 3]; 4] = [[1, 3, 2], [1, 2, 4], [2, 3, 4], [3, 1, 4]];

    #[test]
    fn every_format_writes_the_faces_over_the_used_vertices() {
        assert_eq!(write(HullFormat::QhullI, &PTS, &FACES).unwrap(), "4\n1 3 2\n1 2 4\n2 3 4\n3 1 4\n");
        assert_eq!(
            write(HullFormat::Off, &PTS, &FACES).unwrap(),
            "OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 0.1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"
        );
        let obj = write(HullFormat::Obj, &PTS, &FACES).unwrap();
        assert!(obj.starts_with("# ptri convex hull\nv 0.0 0.0 0.0\n"), "{obj}");
        assert!(obj.ends_with("f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"), "{obj}");
        let ply = write(HullFormat::Ply, &PTS, &FACES).unwrap();
        assert!(ply.contains("element vertex 4\n") && ply.contains("element face 4\n"), "{ply}");
        assert!(ply.ends_with("3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"), "{ply}");
        let stl = write(HullFormat::Stl, &PTS, &FACES).unwrap();
        assert_eq!(stl.matches("facet normal").count(), 4);
        assert!(
            stl.starts_with(
                "solid ptri\nfacet normal 0.0 0.0 -1.0\n outer loop\n  vertex 0.0 0.0 0.0\n  vertex 0.0 1.0 0.0\n"
            ),
            "{stl}"
        );
        assert!(stl.ends_with("endfacet\nendsolid ptri\n"), "{stl}");
    }

    #[test]
    fn a_face_past_the_points_is_an_error_naming_it() {
        let e = write(HullFormat::Obj, &PTS[..3], &FACES).unwrap_err();
        assert_eq!(e, BadFace { face: 0, index: 3, points: 3 });
        assert_eq!(e.to_string(), "face 0 names point 3, but there are 3 points");
        assert_eq!(
            "stla".parse::<HullFormat>().unwrap_err().to_string(),
            "format 'stla': expected one of qhull-i, off, obj, ply, stl"
        );
    }
}
