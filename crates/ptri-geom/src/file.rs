//! The one container of every saved history (hull, terrain, Delaunay): a header, a body of
//! little-endian words, a checksum.
//!
//! ```text
//!   offset  size  field
//!        0     8  magic "PTRIHIST"
//!        8     4  format version (1)
//!       12     4  kind (1 hull, 2 terrain, 3 Delaunay)
//!       16     4  variant (0: the store itself; what a kind defines)
//!       20     8  body length in bytes
//!       28     …  body
//!      end     4  CRC-32 (IEEE) of every byte before it
//! ```
//!
//! A body is written and read in one order by its kind's code, value by value. Arrays of `u32`
//! shared between the histories of one file (the arenas' chunks a fork shares with its parent)
//! are written once and referred to afterwards ([`Writer::shared_u32s`]), so a loaded family of
//! histories shares exactly what the saved one shared. Every read is bounds-checked, every count
//! checked against the bytes left before anything is allocated: a bad file gives a
//! [`FileError`], never a panic or a huge allocation.

use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

/// The first eight bytes of a history file.
pub const MAGIC: [u8; 8] = *b"PTRIHIST";
/// The format version this code writes and reads.
pub const FORMAT_VERSION: u32 = 1;
/// Header bytes before the body.
pub const HEADER: usize = 28;

/// What a history file holds.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A hull history and the futures forked from it.
    Hull = 1,
    /// A terrain history.
    Terrain = 2,
    /// A Delaunay history.
    Delaunay = 3,
}

impl Kind {
    fn of(k: u32) -> Option<Kind> {
        match k {
            1 => Some(Kind::Hull),
            2 => Some(Kind::Terrain),
            3 => Some(Kind::Delaunay),
            _ => None,
        }
    }
    /// Its name in messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Kind::Hull => "hull",
            Kind::Terrain => "terrain",
            Kind::Delaunay => "Delaunay",
        }
    }
}

/// Why a history file could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FileError {
    /// Fewer bytes than the header, or than the header says.
    Truncated {
        /// Bytes the file should have.
        need: u64,
        /// Bytes it has.
        have: u64,
    },
    /// Not a ptri history file.
    BadMagic,
    /// A format version this code does not read.
    Version(u32),
    /// A history of another kind (or an unknown kind).
    Kind {
        /// The kind asked for.
        expected: Kind,
        /// The kind word found.
        found: u32,
    },
    /// The checksum does not match: the file is damaged.
    Checksum {
        /// The checksum stored in the file.
        stored: u32,
        /// The checksum of its bytes.
        computed: u32,
    },
    /// The body does not describe a history (a value out of range, a count past the end).
    Malformed(String),
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Truncated { need, have } => {
                write!(f, "truncated history file: {have} bytes, it should have {need}")
            }
            FileError::BadMagic => write!(f, "not a ptri history file (its first 8 bytes are not \"PTRIHIST\")"),
            FileError::Version(v) => {
                write!(f, "history file format version {v}: this ptri reads version {FORMAT_VERSION}")
            }
            FileError::Kind { expected, found } => match Kind::of(*found) {
                Some(k) => write!(f, "a {} history file, not a {} history", k.name(), expected.name()),
                None => write!(f, "history file of unknown kind {found} (expected {})", expected.name()),
            },
            FileError::Checksum { stored, computed } => write!(
                f,
                "damaged history file: checksum {computed:08x} does not match the stored {stored:08x} (flipped or \
                 changed bytes)"
            ),
            FileError::Malformed(m) => write!(f, "malformed history file: {m}"),
        }
    }
}

impl std::error::Error for FileError {}

/// The kind a history file's header names (`None`: not a history file, or a kind unknown here),
/// without reading further.
#[must_use]
pub fn kind_of(bytes: &[u8]) -> Option<Kind> {
    if bytes.len() < 16 || bytes[..8] != MAGIC {
        return None;
    }
    Kind::of(u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]))
}

/// The CRC-32 (IEEE 802.3, reflected, as zlib and PNG) of `bytes`.
#[must_use]
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut h = crc32fast::Hasher::new();
    h.update(bytes);
    h.finalize()
}

/// Writes a history file's body after its header; [`finish`](Self::finish) seals it.
pub struct Writer {
    buf: Vec<u8>,
    /// Shared arrays already written, by address: their number.
    shared: HashMap<usize, u32>,
}

impl Writer {
    /// A file of `kind`, variant `variant`.
    #[must_use]
    pub fn new(kind: Kind, variant: u32) -> Writer {
        let mut buf = Vec::with_capacity(1 << 16);
        buf.extend_from_slice(&MAGIC);
        buf.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        buf.extend_from_slice(&(kind as u32).to_le_bytes());
        buf.extend_from_slice(&variant.to_le_bytes());
        buf.extend_from_slice(&0u64.to_le_bytes());
        Writer { buf, shared: HashMap::new() }
    }
    /// A `u32`.
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// A `u64`.
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// An `i32`.
    pub fn i32(&mut self, v: i32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// An `f64`, bit for bit.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    /// A count or index that fits in 32 bits.
    ///
    /// # Panics
    /// Past `u32::MAX` (no history of this library holds as many).
    pub fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).expect("a history's counts fit in 32 bits"));
    }
    /// A string (its UTF-8 bytes, counted).
    pub fn str(&mut self, s: &str) {
        self.len(s.len());
        self.buf.extend_from_slice(s.as_bytes());
    }
    /// An array of `u32`, counted.
    pub fn u32s(&mut self, v: &[u32]) {
        self.len(v.len());
        self.buf.reserve(v.len() * 4);
        for x in v {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    /// An array of `f64`, counted, bit for bit.
    pub fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        self.buf.reserve(v.len() * 8);
        for x in v {
            self.buf.extend_from_slice(&x.to_bits().to_le_bytes());
        }
    }
    /// An array of bytes, counted (a packed stream: [`Varints`], bits).
    pub fn bytes(&mut self, v: &[u8]) {
        self.len(v.len());
        self.buf.extend_from_slice(v);
    }
    /// A history's retention: 0 for none, `K` for every `K`-th version.
    pub fn retention(&mut self, r: crate::Retention) {
        self.u64(match r {
            crate::Retention::None => 0,
            crate::Retention::Every(k) => k.get() as u64,
        });
    }
    /// A shared array: in full the first time this allocation is written, its number after.
    pub fn shared_u32s(&mut self, v: &Arc<[u32]>) {
        let key = Arc::as_ptr(v).cast::<u32>() as usize;
        // an empty slice's address may be dangling and reused: never shared
        if !v.is_empty()
            && let Some(&k) = self.shared.get(&key)
        {
            self.u32(k + 1);
            return;
        }
        self.u32(0);
        self.u32s(v);
        if !v.is_empty() {
            let k = self.shared.len() as u32;
            self.shared.insert(key, k);
        }
    }
    /// Bytes written so far.
    #[must_use]
    pub fn written(&self) -> usize {
        self.buf.len()
    }
    /// The file: its body's length in the header, the checksum appended.
    #[must_use]
    pub fn finish(mut self) -> Vec<u8> {
        let body = (self.buf.len() - HEADER) as u64;
        self.buf[20..28].copy_from_slice(&body.to_le_bytes());
        let c = crc32(&self.buf);
        self.buf.extend_from_slice(&c.to_le_bytes());
        self.buf
    }
}

/// Reads a history file's body, value by value, every read checked.
pub struct Reader<'a> {
    body: &'a [u8],
    at: usize,
    shared: Vec<Arc<[u32]>>,
    /// The header's variant word.
    pub variant: u32,
}

/// The header's fields, checked: the variant and the body.
fn header(bytes: &[u8], kind: Kind, check_sum: bool) -> Result<(u32, &[u8]), FileError> {
    let word = |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    if bytes.len() < 8 || bytes[..8] != MAGIC {
        if bytes.len() < 8 && MAGIC.starts_with(bytes) {
            return Err(FileError::Truncated { need: (HEADER + 4) as u64, have: bytes.len() as u64 });
        }
        return Err(FileError::BadMagic);
    }
    if bytes.len() < HEADER + 4 {
        return Err(FileError::Truncated { need: (HEADER + 4) as u64, have: bytes.len() as u64 });
    }
    let version = word(8);
    if version != FORMAT_VERSION {
        return Err(FileError::Version(version));
    }
    let found = word(12);
    if found != kind as u32 {
        return Err(FileError::Kind { expected: kind, found });
    }
    let variant = word(16);
    let body = u64::from_le_bytes(bytes[20..28].try_into().unwrap_or([0; 8]));
    let need = body.saturating_add((HEADER + 4) as u64);
    if need != bytes.len() as u64 {
        if need > bytes.len() as u64 {
            return Err(FileError::Truncated { need, have: bytes.len() as u64 });
        }
        return Err(FileError::Malformed(format!(
            "{} bytes after the checksum the header places at byte {}",
            bytes.len() as u64 - need,
            need - 4
        )));
    }
    let end = bytes.len() - 4;
    if check_sum {
        let stored = word(end);
        let computed = crc32(&bytes[..end]);
        if stored != computed {
            return Err(FileError::Checksum { stored, computed });
        }
    }
    Ok((variant, &bytes[HEADER..end]))
}

impl<'a> Reader<'a> {
    /// The body of `bytes`, a history file of `kind` whose header and checksum hold.
    ///
    /// # Errors
    /// Truncated, wrong magic, version or kind, a checksum that does not match.
    pub fn open(bytes: &'a [u8], kind: Kind) -> Result<Reader<'a>, FileError> {
        let (variant, body) = header(bytes, kind, true)?;
        Ok(Reader { body, at: 0, shared: Vec::new(), variant })
    }
    /// [`open`](Self::open) without the checksum (for the fuzzer, which must reach the body).
    ///
    /// # Errors
    /// As [`open`](Self::open), but for the checksum.
    #[doc(hidden)]
    pub fn open_unchecked(bytes: &'a [u8], kind: Kind) -> Result<Reader<'a>, FileError> {
        let (variant, body) = header(bytes, kind, false)?;
        Ok(Reader { body, at: 0, shared: Vec::new(), variant })
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], FileError> {
        if self.body.len() - self.at < n {
            return Err(FileError::Malformed(format!("{what} runs past the end of the body (byte {})", self.at)));
        }
        let s = &self.body[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    /// A `u32`.
    ///
    /// # Errors
    /// Past the end.
    pub fn u32(&mut self, what: &str) -> Result<u32, FileError> {
        let s = self.take(4, what)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    /// A `u64`.
    ///
    /// # Errors
    /// Past the end.
    pub fn u64(&mut self, what: &str) -> Result<u64, FileError> {
        let s = self.take(8, what)?;
        Ok(u64::from_le_bytes(s.try_into().unwrap_or([0; 8])))
    }
    /// An `i32`.
    ///
    /// # Errors
    /// Past the end.
    pub fn i32(&mut self, what: &str) -> Result<i32, FileError> {
        Ok(self.u32(what)? as i32)
    }
    /// An `f64`.
    ///
    /// # Errors
    /// Past the end.
    pub fn f64(&mut self, what: &str) -> Result<f64, FileError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    /// A count of items of `size` bytes each that the rest of the body can hold.
    ///
    /// # Errors
    /// Past the end, or more items than bytes left.
    pub fn len(&mut self, size: usize, what: &str) -> Result<usize, FileError> {
        let n = self.u32(what)? as usize;
        if n.saturating_mul(size) > self.body.len() - self.at {
            return Err(FileError::Malformed(format!("{what}: {n} items run past the end of the body")));
        }
        Ok(n)
    }
    /// `N` `u64`s (a struct's counters, say).
    ///
    /// # Errors
    /// Past the end.
    pub fn u64_array<const N: usize>(&mut self, what: &str) -> Result<[u64; N], FileError> {
        let mut out = [0u64; N];
        for x in &mut out {
            *x = self.u64(what)?;
        }
        Ok(out)
    }
    /// An array of bytes ([`Writer::bytes`]), borrowed from the file.
    ///
    /// # Errors
    /// Past the end.
    pub fn bytes(&mut self, what: &str) -> Result<&'a [u8], FileError> {
        let n = self.len(1, what)?;
        self.take(n, what)
    }
    /// A history's retention ([`Writer::retention`]).
    ///
    /// # Errors
    /// Past the end, or a step count beyond `usize`.
    pub fn retention(&mut self) -> Result<crate::Retention, FileError> {
        Ok(match self.u64("the retention")? {
            0 => crate::Retention::None,
            k => crate::Retention::Every(
                usize::try_from(k).ok().and_then(std::num::NonZeroUsize::new).ok_or_else(|| malformed("retention"))?,
            ),
        })
    }
    /// A string.
    ///
    /// # Errors
    /// Past the end, or not UTF-8.
    pub fn str(&mut self, what: &str) -> Result<String, FileError> {
        let n = self.len(1, what)?;
        let s = self.take(n, what)?;
        String::from_utf8(s.to_vec()).map_err(|_| FileError::Malformed(format!("{what} is not UTF-8")))
    }
    /// An array of `u32`.
    ///
    /// # Errors
    /// Past the end.
    pub fn u32s(&mut self, what: &str) -> Result<Vec<u32>, FileError> {
        let n = self.len(4, what)?;
        let s = self.take(4 * n, what)?;
        Ok(s.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    }
    /// An array of `f64`.
    ///
    /// # Errors
    /// Past the end.
    pub fn f64s(&mut self, what: &str) -> Result<Vec<f64>, FileError> {
        let n = self.len(8, what)?;
        let s = self.take(8 * n, what)?;
        Ok(s.chunks_exact(8).map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])))).collect())
    }
    /// A shared array ([`Writer::shared_u32s`]): the same allocation each time it is named.
    ///
    /// # Errors
    /// Past the end, or a reference to an array not yet read.
    pub fn shared_u32s(&mut self, what: &str) -> Result<Arc<[u32]>, FileError> {
        match self.u32(what)? {
            0 => {
                let n = self.len(4, what)?;
                let s = self.take(4 * n, what)?;
                // straight into the shared allocation (an exact-size iterator: one allocation, no copy)
                let v: Arc<[u32]> = s.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
                if !v.is_empty() {
                    self.shared.push(Arc::clone(&v));
                }
                Ok(v)
            }
            k => self.shared.get(k as usize - 1).cloned().ok_or_else(|| {
                FileError::Malformed(format!("{what} refers to shared array {k}, of {} so far", self.shared.len()))
            }),
        }
    }
    /// Every byte of the body read.
    ///
    /// # Errors
    /// Bytes left over.
    pub fn end(&self) -> Result<(), FileError> {
        if self.at == self.body.len() {
            Ok(())
        } else {
            Err(FileError::Malformed(format!("{} bytes after the last value", self.body.len() - self.at)))
        }
    }
}

/// Appends `v` as a LEB128 varint (7 bits a byte, low first): small counts in one byte.
pub fn put_varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Reads the varints of [`put_varint`] from a byte array, every read checked.
pub struct Varints<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Varints<'a> {
    /// A reader at the start of `bytes`.
    #[must_use]
    pub fn new(bytes: &'a [u8]) -> Varints<'a> {
        Varints { bytes, at: 0 }
    }
    /// The next varint.
    ///
    /// # Errors
    /// Past the end, or more than 64 bits.
    pub fn next(&mut self, what: &str) -> Result<u64, FileError> {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let b = *self.bytes.get(self.at).ok_or_else(|| malformed(format!("{what} runs past its stream")))?;
            self.at += 1;
            v |= u64::from(b & 0x7f) << shift;
            if b < 0x80 {
                return Ok(v);
            }
        }
        Err(malformed(format!("{what}: a varint of more than 64 bits")))
    }
    /// Whether every byte was read.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.at == self.bytes.len()
    }
}

/// A malformed-file error: `what` and why.
#[must_use]
pub fn malformed(what: impl fmt::Display) -> FileError {
    FileError::Malformed(what.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let mut w = Writer::new(Kind::Hull, 0);
        let a: Arc<[u32]> = Arc::from(vec![1, 2, 3]);
        w.u32(7);
        w.f64(-0.0);
        w.str("root");
        w.shared_u32s(&a);
        w.shared_u32s(&a);
        w.f64s(&[1.5, f64::MIN_POSITIVE]);
        w.finish()
    }

    #[test]
    fn values_come_back_and_shared_arrays_stay_shared() {
        let f = sample();
        let mut r = Reader::open(&f, Kind::Hull).unwrap();
        assert_eq!(r.u32("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap().to_bits(), (-0.0f64).to_bits());
        assert_eq!(r.str("c").unwrap(), "root");
        let (x, y) = (r.shared_u32s("d").unwrap(), r.shared_u32s("e").unwrap());
        assert_eq!(&x[..], &[1, 2, 3]);
        assert!(Arc::ptr_eq(&x, &y));
        assert_eq!(r.f64s("f").unwrap(), vec![1.5, f64::MIN_POSITIVE]);
        r.end().unwrap();
    }

    #[test]
    fn every_bad_header_is_named() {
        let f = sample();
        let err = |b: &[u8]| Reader::open(b, Kind::Hull).err().unwrap();
        assert!(matches!(err(&f[..5]), FileError::Truncated { .. }));
        assert!(matches!(err(&f[..f.len() - 1]), FileError::Truncated { .. }));
        let mut m = f.clone();
        m[0] = b'X';
        assert_eq!(err(&m), FileError::BadMagic);
        let mut m = f.clone();
        m[8] = 9;
        assert_eq!(err(&m), FileError::Version(9));
        assert_eq!(
            Reader::open(&f, Kind::Terrain).err().unwrap().to_string(),
            "a hull history file, not a terrain history"
        );
        for i in HEADER..f.len() {
            let mut m = f.clone();
            m[i] ^= 0x10;
            assert!(matches!(err(&m), FileError::Checksum { .. }), "byte {i}");
        }
        // a count past the end is refused before anything is allocated
        let mut w = Writer::new(Kind::Hull, 0);
        w.u32(u32::MAX);
        let f = w.finish();
        let mut r = Reader::open(&f, Kind::Hull).unwrap();
        assert!(matches!(r.u32s("big"), Err(FileError::Malformed(_))));
        let mut w = Writer::new(Kind::Hull, 0);
        w.u32(5);
        let f = w.finish();
        let mut r = Reader::open(&f, Kind::Hull).unwrap();
        assert!(r.shared_u32s("ref").unwrap_err().to_string().contains("shared array 5"));
    }
}
