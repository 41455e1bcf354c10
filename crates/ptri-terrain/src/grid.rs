//! Height grids and their readers: ESRI ASCII grids, 8/16-bit grayscale PNG heightmaps, Mapbox
//! Terrain-RGB and Terrarium PNG tiles. Errors say what and where; no reader panics.

use std::fmt;

/// A regular grid of heights, row-major, row 0 first (the northernmost row for a DEM). `NaN` marks
/// a NODATA sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Samples per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Distance between neighbouring samples (map units).
    pub cell_size: f64,
    /// Heights (already multiplied by any z-scale), `NaN` for NODATA.
    pub heights: Vec<f64>,
}

/// A bad terrain file or grid.
#[derive(Clone, Debug, PartialEq)]
pub enum GridError {
    /// A text file is malformed at `line`.
    Ascii {
        /// 1-based line.
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// A PNG could not be decoded.
    Png(String),
    /// A PNG's colour type or bit depth does not fit the encoding asked for.
    PngFormat(String),
    /// A grid whose size and data disagree, or is empty.
    Shape(String),
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::Ascii { line, what } => write!(f, "line {line}: {what}"),
            GridError::Png(m) => write!(f, "PNG: {m}"),
            GridError::PngFormat(m) => write!(f, "PNG: {m}"),
            GridError::Shape(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for GridError {}

impl Grid {
    /// Sets the sample spacing: any positive double for which the grid's extent
    /// (`cell × (side − 1)`) is finite, so that every output position is a number.
    ///
    /// # Errors
    /// A message naming the spacing otherwise.
    pub fn set_cell_size(&mut self, cell: f64) -> Result<(), String> {
        if !(cell.is_finite() && cell > 0.0) {
            return Err(format!("cellsize {cell:e} must be positive"));
        }
        let side = (self.width.max(self.height) - 1) as f64;
        if !(cell * side).is_finite() {
            return Err(format!(
                "cellsize {cell:e} times {side} samples overflows a double: the positions would be infinite"
            ));
        }
        self.cell_size = cell;
        Ok(())
    }

    /// A grid from heights (row-major); checks the size and that heights are finite or NaN.
    ///
    /// # Errors
    /// [`GridError::Shape`] if `heights.len() != width * height`, the grid is empty, or a height is
    /// infinite.
    pub fn new(width: usize, height: usize, heights: Vec<f64>) -> Result<Grid, GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::Shape(format!("a {width} x {height} grid has no samples")));
        }
        if width.checked_mul(height) != Some(heights.len()) {
            return Err(GridError::Shape(format!("{} heights for a {width} x {height} grid", heights.len())));
        }
        if width > 1 << 20 || height > 1 << 20 {
            return Err(GridError::Shape(format!("a {width} x {height} grid is too large (at most 2^20 per side)")));
        }
        if let Some(i) = heights.iter().position(|h| h.is_infinite()) {
            return Err(GridError::Shape(format!("height {i} (row {}, column {}) is infinite", i / width, i % width)));
        }
        Ok(Grid { width, height, cell_size: 1.0, heights })
    }

    /// The height at column `x`, row `y`.
    #[must_use]
    pub fn at(&self, x: usize, y: usize) -> f64 {
        self.heights[y * self.width + x]
    }

    /// Multiplies every height by `s`.
    #[must_use]
    pub fn scaled(mut self, s: f64) -> Grid {
        for h in &mut self.heights {
            *h *= s;
        }
        self
    }

    /// The lowest and highest valid heights.
    #[must_use]
    pub fn range(&self) -> (f64, f64) {
        self.heights.iter().filter(|h| !h.is_nan()).fold((f64::MAX, f64::MIN), |(a, b), &h| (a.min(h), b.max(h)))
    }
}

/// Reads an ESRI ASCII grid (`ncols`, `nrows`, `xllcorner`/`xllcenter`, `yllcorner`/`yllcenter`,
/// `cellsize`, optional `NODATA_value`, then `nrows` rows of `ncols` numbers, northernmost first).
///
/// # Errors
/// [`GridError::Ascii`] naming the line of the first problem.
pub fn read_asc(text: &str) -> Result<Grid, GridError> {
    let mut ncols = None;
    let mut nrows = None;
    let mut cell = 1.0;
    let mut nodata: Option<f64> = None;
    let mut heights = Vec::new();
    let mut header_done = false;
    let mut last_line = 0;
    for (i, line) in text.lines().enumerate() {
        let no = i + 1;
        last_line = no;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let first = line.split_whitespace().next().unwrap_or("");
        let key = first.to_ascii_lowercase();
        if !header_done && first.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            let val = line
                .split_whitespace()
                .nth(1)
                .ok_or_else(|| GridError::Ascii { line: no, what: format!("'{first}' has no value") })?;
            let num = |v: &str| {
                v.parse::<f64>().map_err(|_| GridError::Ascii { line: no, what: format!("'{v}' is not a number") })
            };
            match key.as_str() {
                "ncols" | "nrows" => {
                    let n = num(val)?;
                    if !(1.0..=f64::from(1u32 << 20)).contains(&n) || n.fract() != 0.0 {
                        let what = format!("{first} {val} must be an integer from 1 to 2^20");
                        return Err(GridError::Ascii { line: no, what });
                    }
                    if key == "ncols" {
                        ncols = Some(n as usize);
                    } else {
                        nrows = Some(n as usize);
                    }
                }
                "cellsize" => cell = num(val)?,
                "nodata_value" => nodata = Some(num(val)?),
                "xllcorner" | "xllcenter" | "yllcorner" | "yllcenter" | "dx" | "dy" => {
                    num(val)?;
                }
                _ => return Err(GridError::Ascii { line: no, what: format!("unknown header key '{first}'") }),
            }
            continue;
        }
        header_done = true;
        let (Some(w), Some(_)) = (ncols, nrows) else {
            return Err(GridError::Ascii { line: no, what: "data before the ncols and nrows header lines".into() });
        };
        let before = heights.len();
        for t in line.split_whitespace() {
            let v: f64 =
                t.parse().map_err(|_| GridError::Ascii { line: no, what: format!("'{t}' is not a number") })?;
            if !v.is_finite() {
                return Err(GridError::Ascii { line: no, what: format!("'{t}' is not finite") });
            }
            heights.push(if nodata == Some(v) { f64::NAN } else { v });
        }
        let _ = (before, w);
    }
    let (Some(w), Some(h)) = (ncols, nrows) else {
        return Err(GridError::Ascii { line: last_line.max(1), what: "missing ncols or nrows".into() });
    };
    if Some(heights.len()) != w.checked_mul(h) {
        return Err(GridError::Ascii {
            line: last_line.max(1),
            what: format!("the header says {w} x {h} values but the file has {} (truncated?)", heights.len()),
        });
    }
    let mut g = Grid::new(w, h, heights)?;
    g.set_cell_size(cell).map_err(|what| GridError::Ascii { line: 1, what })?;
    Ok(g)
}

/// How a PNG encodes heights.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PngEncoding {
    /// 8- or 16-bit grayscale: height = value.
    Gray,
    /// Mapbox Terrain-RGB: height = (R·65536 + G·256 + B) / 10 − 10000 m.
    TerrainRgb,
    /// Mapzen Terrarium: height = R·256 + G + B / 256 − 32768 m.
    Terrarium,
}

impl std::str::FromStr for PngEncoding {
    type Err = ptri_complex::OptionError;
    fn from_str(s: &str) -> Result<Self, ptri_complex::OptionError> {
        match s {
            "gray" => Ok(PngEncoding::Gray),
            "terrain-rgb" => Ok(PngEncoding::TerrainRgb),
            "terrarium" => Ok(PngEncoding::Terrarium),
            _ => Err(ptri_complex::OptionError::word("encoding", s, "gray, terrain-rgb or terrarium")),
        }
    }
}

/// Decodes a DEM file: a PNG (by its signature) in `encoding`, or else an ESRI ASCII grid. With
/// no encoding a PNG is read as grayscale, or as Terrain-RGB when it is in colour.
///
/// # Errors
/// As [`read_png`] and [`read_asc`]; [`GridError::Shape`] for bytes that are neither a PNG nor
/// text.
pub fn read_dem(bytes: &[u8], encoding: Option<PngEncoding>) -> Result<Grid, GridError> {
    if bytes.starts_with(b"\x89PNG") {
        match encoding {
            Some(e) => read_png(bytes, e),
            None => read_png(bytes, PngEncoding::Gray).or_else(|_| read_png(bytes, PngEncoding::TerrainRgb)),
        }
    } else {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| GridError::Shape("neither a PNG nor a text (ESRI ASCII) grid".into()))?;
        read_asc(text)
    }
}

/// A PNG decoder's error in words.
fn png_error(e: minipng::Error) -> GridError {
    use minipng::Error as E;
    GridError::Png(match e {
        E::NotPng => "not a PNG file (it has no PNG signature)".to_string(),
        E::UnexpectedEof | E::BadChunkSize | E::CompressedSizeTooSmall => {
            "the file ends before the image does (cut short?)".to_string()
        }
        E::UnsupportedInterlace => {
            "an interlaced (Adam7) PNG, which this reader does not decode: save it without interlacing".to_string()
        }
        E::BadAdlerChecksum => "the image data is damaged (its checksum does not match)".to_string(),
        E::TooLargeForUsize | E::BufferTooSmall => "the image is too large to decode".to_string(),
        e => format!("not a readable PNG image: the file is damaged ({e})"),
    })
}

/// A PNG pixel format in words: "8-bit RGB".
fn pixel_format(c: minipng::ColorType, d: minipng::BitDepth) -> String {
    use minipng::ColorType as C;
    let kind = match c {
        C::Gray => "gray",
        C::GrayAlpha => "gray with alpha",
        C::Rgb => "RGB",
        C::Rgba => "RGBA",
        C::Indexed => "indexed (palette)",
    };
    format!("{}-bit {kind}", d as u8)
}

/// The most samples a PNG grid may have (a 16K × 16K tile).
const MAX_PNG_SAMPLES: usize = 1 << 28;

/// Decodes a PNG heightmap or elevation tile (non-interlaced: `minipng`, chosen for its size: the
/// WebAssembly module is 53 KB gzipped smaller than with the `png` crate).
///
/// # Errors
/// [`GridError::Png`] for a malformed, truncated, interlaced or too large file,
/// [`GridError::PngFormat`] when the colour type does not fit the encoding.
pub fn read_png(bytes: &[u8], enc: PngEncoding) -> Result<Grid, GridError> {
    let header = minipng::decode_png_header(bytes).map_err(png_error)?;
    if (header.width() as usize).saturating_mul(header.height() as usize) > MAX_PNG_SAMPLES {
        return Err(GridError::Png(format!(
            "the image is too large to decode ({} × {})",
            header.width(),
            header.height()
        )));
    }
    let mut buf = vec![0u8; header.required_bytes()];
    let img = minipng::decode_png(bytes, &mut buf).map_err(png_error)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let line = img.bytes_per_row();
    use minipng::{BitDepth as D, ColorType as C};
    let channels = match img.color_type() {
        C::Gray | C::Indexed => 1,
        C::GrayAlpha => 2,
        C::Rgb => 3,
        C::Rgba => 4,
    };
    let depth16 = img.bit_depth() == D::Sixteen;
    let pixels = img.pixels();
    let sample = |row: &[u8], x: usize, c: usize| -> f64 {
        if depth16 {
            let i = 2 * (x * channels + c);
            f64::from(u16::from_be_bytes([row[i], row[i + 1]]))
        } else {
            f64::from(row[x * channels + c])
        }
    };
    let mut heights = Vec::with_capacity(w * h);
    match enc {
        PngEncoding::Gray => {
            if !matches!(img.color_type(), C::Gray | C::GrayAlpha) || !matches!(img.bit_depth(), D::Eight | D::Sixteen)
            {
                return Err(GridError::PngFormat(format!(
                    "a grayscale heightmap must be 8- or 16-bit gray, this is {}",
                    pixel_format(img.color_type(), img.bit_depth())
                )));
            }
            for y in 0..h {
                let row = &pixels[y * line..(y + 1) * line];
                for x in 0..w {
                    heights.push(sample(row, x, 0));
                }
            }
        }
        PngEncoding::TerrainRgb | PngEncoding::Terrarium => {
            if !matches!(img.color_type(), C::Rgb | C::Rgba) || depth16 {
                return Err(GridError::PngFormat(format!(
                    "an elevation tile must be 8-bit RGB or RGBA, this is {}",
                    pixel_format(img.color_type(), img.bit_depth())
                )));
            }
            for y in 0..h {
                let row = &pixels[y * line..(y + 1) * line];
                for x in 0..w {
                    let (r, g, b) = (sample(row, x, 0), sample(row, x, 1), sample(row, x, 2));
                    let alpha = if channels == 4 { sample(row, x, 3) } else { 255.0 };
                    heights.push(if alpha == 0.0 {
                        f64::NAN
                    } else if enc == PngEncoding::TerrainRgb {
                        (r * 65536.0 + g * 256.0 + b) / 10.0 - 10000.0
                    } else {
                        r * 256.0 + g + b / 256.0 - 32768.0
                    });
                }
            }
        }
    }
    Grid::new(w, h, heights)
}
