//! A history file read by mapping it into memory (`ptri open`): the loader reads the page cache
//! itself, where `fs::read` would first copy the whole file into fresh pages (for a 700 MB file,
//! the kernel clearing 700 MB of pages, then a copy). Falls back to reading it when it cannot be
//! mapped (an empty file, a pipe).
#![allow(unsafe_code)]

use std::ops::Deref;

/// A file's bytes: mapped, or read.
pub enum FileBytes {
    Mapped(memmap2::Mmap),
    Read(Vec<u8>),
}

impl Deref for FileBytes {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            FileBytes::Mapped(m) => m,
            FileBytes::Read(v) => v,
        }
    }
}

/// The bytes of the file at `path`.
///
/// # Errors
/// The file cannot be opened or read.
pub fn read(path: &str) -> std::io::Result<FileBytes> {
    let file = std::fs::File::open(path)?;
    if file.metadata()?.is_file() && file.metadata()?.len() > 0 {
        // SAFETY: the map is read-only and lives as long as the bytes are borrowed. Another
        // process changing the file meanwhile could change what is read, never where: the loader
        // checks the checksum, copies what it reads into its own arenas and checks those, so a
        // file changed under it is refused or read as some other valid history, as any changed
        // file is.
        if let Ok(m) = unsafe { memmap2::Mmap::map(&file) } {
            return Ok(FileBytes::Mapped(m));
        }
    }
    std::fs::read(path).map(FileBytes::Read)
}
