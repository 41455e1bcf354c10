//! Mesh output: OBJ, binary STL, PLY and glTF 2.0 binary (`.glb`), with optional skirts (walls
//! down from the boundary), a solid base (for printing) and z exaggeration.

use crate::model::Mesh;
use ptri_complex::OptionError;

/// A mesh file format. Adding one is a variant, its row in [`MeshFormat::ALL`] and its writer's
/// arm in [`MeshFormat::write`]: the CLI (`--out` by extension), the WASM binding and the package
/// (`export(k, name)`) take it from here.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ.
    Obj,
    /// Binary STL.
    Stl,
    /// ASCII PLY.
    Ply,
    /// glTF 2.0 binary.
    Glb,
}

impl MeshFormat {
    /// Every format, by name (the name is also the file extension).
    pub const ALL: [(&'static str, MeshFormat); 4] =
        [("obj", MeshFormat::Obj), ("stl", MeshFormat::Stl), ("ply", MeshFormat::Ply), ("glb", MeshFormat::Glb)];

    /// The format of a file name, by its extension (any case).
    ///
    /// # Errors
    /// An extension that is none of the formats'.
    pub fn of_path(path: &str) -> Result<MeshFormat, OptionError> {
        let ext = path.rsplit('.').next().map(str::to_ascii_lowercase).unwrap_or_default();
        MeshFormat::ALL.iter().find(|(n, _)| *n == ext).map(|&(_, f)| f).ok_or_else(|| {
            let names: Vec<String> = MeshFormat::ALL.iter().map(|(n, _)| format!(".{n}")).collect();
            OptionError::word("output file", path, format!("a {} file name", or_list(&names)))
        })
    }

    /// The file's bytes.
    #[must_use]
    pub fn write(self, m: &Mesh, o: &ExportOptions) -> Vec<u8> {
        match self {
            MeshFormat::Obj => obj(m, o),
            MeshFormat::Stl => stl(m, o),
            MeshFormat::Ply => ply(m, o),
            MeshFormat::Glb => glb(m, o),
        }
    }
}

impl std::str::FromStr for MeshFormat {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        MeshFormat::ALL.iter().find(|(n, _)| *n == s).map(|&(_, f)| f).ok_or_else(|| {
            let names: Vec<String> = MeshFormat::ALL.iter().map(|(n, _)| (*n).to_string()).collect();
            OptionError::word("format", s, or_list(&names))
        })
    }
}

/// `a, b, c or d`.
fn or_list(names: &[String]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

/// Output options.
#[derive(Clone, Copy, Debug)]
pub struct ExportOptions {
    /// Multiply heights by this.
    pub z_scale: f64,
    /// Walls from the boundary down to the base (or this far below the lowest point).
    pub skirt: bool,
    /// Close the solid with a flat bottom (implies walls).
    pub base: bool,
    /// How far below the lowest point the base lies, as a fraction of the height range (min 1).
    pub base_depth: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions { z_scale: 1.0, skirt: false, base: false, base_depth: 0.1 }
    }
}

/// Positions and indices after z-scaling, with skirts and base added.
#[must_use]
pub fn prepare(m: &Mesh, o: &ExportOptions) -> (Vec<f64>, Vec<u32>) {
    let mut p: Vec<f64> = m.positions.clone();
    for z in p.iter_mut().skip(2).step_by(3) {
        *z *= o.z_scale;
    }
    let mut idx = m.indices.clone();
    if !(o.skirt || o.base) || idx.is_empty() {
        return (p, idx);
    }
    let zs: Vec<f64> = p.iter().skip(2).step_by(3).copied().collect();
    let (lo, hi) = zs.iter().fold((f64::MAX, f64::MIN), |(a, b), &z| (a.min(z), b.max(z)));
    let floor = lo - ((hi - lo) * o.base_depth).max(1.0);
    // boundary edges: oriented edges without a twin
    let mut edges = std::collections::HashSet::new();
    for t in idx.chunks_exact(3) {
        for k in 0..3 {
            edges.insert((t[k], t[(k + 1) % 3]));
        }
    }
    let boundary: Vec<(u32, u32)> = edges.iter().filter(|&&(a, b)| !edges.contains(&(b, a))).copied().collect();
    let n = (p.len() / 3) as u32;
    // a lowered copy of every boundary vertex
    let mut low = std::collections::HashMap::new();
    for &(a, _) in &boundary {
        low.entry(a).or_insert_with(|| {
            let i = n + low_len(&p, n);
            p.extend_from_slice(&[p[3 * a as usize], p[3 * a as usize + 1], floor]);
            i
        });
    }
    for &(a, b) in &boundary {
        let (la, lb) = (low[&a], low[&b]);
        idx.extend_from_slice(&[b, a, la, b, la, lb]);
    }
    if o.base {
        // fan the bottom around its centroid (the grid's outline is convex)
        let c = (p.len() / 3) as u32;
        let cnt = low.len() as f64;
        let (sx, sy) = low.values().fold((0.0, 0.0), |(x, y), &i| (x + p[3 * i as usize], y + p[3 * i as usize + 1]));
        p.extend_from_slice(&[sx / cnt, sy / cnt, floor]);
        for &(a, b) in &boundary {
            idx.extend_from_slice(&[low[&a], c, low[&b]]);
        }
    }
    (p, idx)
}

fn low_len(p: &[f64], n: u32) -> u32 {
    (p.len() / 3) as u32 - n
}

/// Wavefront OBJ.
#[must_use]
pub fn obj(m: &Mesh, o: &ExportOptions) -> Vec<u8> {
    use std::fmt::Write;
    let (p, idx) = prepare(m, o);
    let mut s = String::from("# ptri terrain\n");
    for v in p.chunks_exact(3) {
        let _ = writeln!(s, "v {} {} {}", v[0], v[1], v[2]);
    }
    for t in idx.chunks_exact(3) {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s.into_bytes()
}

/// ASCII PLY.
#[must_use]
pub fn ply(m: &Mesh, o: &ExportOptions) -> Vec<u8> {
    use std::fmt::Write;
    let (p, idx) = prepare(m, o);
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        p.len() / 3,
        idx.len() / 3
    );
    for v in p.chunks_exact(3) {
        let _ = writeln!(s, "{} {} {}", v[0], v[1], v[2]);
    }
    for t in idx.chunks_exact(3) {
        let _ = writeln!(s, "3 {} {} {}", t[0], t[1], t[2]);
    }
    s.into_bytes()
}

/// Binary STL.
#[must_use]
pub fn stl(m: &Mesh, o: &ExportOptions) -> Vec<u8> {
    let (p, idx) = prepare(m, o);
    let mut out = vec![0u8; 80];
    out[..14].copy_from_slice(b"ptri terrain  ");
    out.extend_from_slice(&((idx.len() / 3) as u32).to_le_bytes());
    let at = |i: u32| [p[3 * i as usize], p[3 * i as usize + 1], p[3 * i as usize + 2]];
    for t in idx.chunks_exact(3) {
        let (a, b, c) = (at(t[0]), at(t[1]), at(t[2]));
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(f64::MIN_POSITIVE);
        for x in n.iter().map(|x| x / l).chain(a).chain(b).chain(c) {
            out.extend_from_slice(&(x as f32).to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

/// glTF 2.0 binary: one mesh with float positions and u32 indices (z up is turned to glTF's y up).
#[must_use]
pub fn glb(m: &Mesh, o: &ExportOptions) -> Vec<u8> {
    let (p, idx) = prepare(m, o);
    let mut bin = Vec::with_capacity(p.len() * 4 + idx.len() * 4);
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for v in p.chunks_exact(3) {
        let g = [v[0] as f32, v[2] as f32, -v[1] as f32];
        for k in 0..3 {
            lo[k] = lo[k].min(g[k]);
            hi[k] = hi[k].max(g[k]);
            bin.extend_from_slice(&g[k].to_le_bytes());
        }
    }
    let pos_len = bin.len();
    for i in &idx {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let json = format!(
        concat!(
            r#"{{"asset":{{"version":"2.0","generator":"ptri"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"#,
            r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],"#,
            r#""accessors":[{{"bufferView":0,"componentType":5126,"count":{},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}},"#,
            r#"{{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}],"#,
            r#""bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{},"target":34962}},{{"buffer":0,"byteOffset":{},"byteLength":{},"target":34963}}],"#,
            r#""buffers":[{{"byteLength":{}}}]}}"#
        ),
        p.len() / 3,
        lo[0],
        lo[1],
        lo[2],
        hi[0],
        hi[1],
        hi[2],
        idx.len(),
        pos_len,
        pos_len,
        idx.len() * 4,
        bin.len()
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
