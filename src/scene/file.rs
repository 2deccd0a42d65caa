//! Reading input files safely: only regular files, and never more than a limit.
//!
//! A scene or an environment image named in a file may be anything the path points to:
//! `/dev/zero` (endless), a FIFO (blocks forever when opened), a directory, or a huge file.
//! [`read_regular_file`] looks at what the path is *before* opening it, and reads at most
//! the limit plus one byte, so none of these can hang or exhaust memory.

use std::fs::{File, FileType};
use std::io::{self, Read};
use std::path::Path;

/// The contents of the regular file at `path`, if it holds at most `max_bytes` bytes.
///
/// Anything else (a directory, a device, a FIFO, a socket) is refused without being
/// opened, and a file larger than the limit is refused without being read whole. The
/// error says which (the caller adds the file name).
pub fn read_regular_file(path: &Path, max_bytes: u64) -> io::Result<Vec<u8>> {
    // `metadata` follows symbolic links, so a link to a regular file is fine.
    let metadata = std::fs::metadata(path)?;
    refuse_special(metadata.file_type())?;
    too_large(metadata.len(), max_bytes)?;
    let file = File::open(path)?;
    // The path may have been replaced between the two looks; check what was opened.
    let opened = file.metadata()?;
    refuse_special(opened.file_type())?;
    let size = usize::try_from(opened.len().min(max_bytes)).unwrap_or(0);
    let mut bytes = Vec::new();
    bytes.try_reserve_exact(size).map_err(|_| {
        io::Error::new(
            io::ErrorKind::OutOfMemory,
            format!("not enough memory to read it ({})", crate::limits::fmt_bytes(size as u128)),
        )
    })?;
    file.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes)?;
    // The file may have grown since its size was read.
    too_large(bytes.len() as u64, max_bytes)?;
    Ok(bytes)
}

/// Why something is at `path` but is not a regular file that can be read: a directory, a
/// FIFO, a link that leads nowhere or loops. `None` if nothing is there, or a regular file.
#[must_use]
pub fn not_a_readable_file(path: &Path) -> Option<String> {
    std::fs::symlink_metadata(path).ok()?;
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => None,
        Ok(m) => Some(format!("not a regular file ({})", describe(m.file_type()))),
        Err(e) => Some(format!("a symbolic link that cannot be followed ({})", crate::limits::io_words(&e))),
    }
}

fn too_large(bytes: u64, max_bytes: u64) -> io::Result<()> {
    crate::limits::file_size(bytes, max_bytes)
        .map(|_| ())
        .map_err(|message| io::Error::new(io::ErrorKind::FileTooLarge, message))
}

fn refuse_special(kind: FileType) -> io::Result<()> {
    if kind.is_file() {
        return Ok(());
    }
    let message = format!("not a regular file ({})", describe(kind));
    Err(io::Error::new(io::ErrorKind::InvalidInput, message))
}

/// What kind of file something that is not a regular file is.
fn describe(kind: FileType) -> &'static str {
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_regular_file_is_read_whole() {
        let path = std::env::temp_dir().join(format!("rayscope-file-{}.txt", std::process::id()));
        std::fs::write(&path, b"0123456789").unwrap();
        assert_eq!(read_regular_file(&path, 10).unwrap(), b"0123456789");
        let e = read_regular_file(&path, 9).unwrap_err();
        assert_eq!(e.to_string(), "too large: 10 bytes, the limit is 9 bytes");
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn directories_and_devices_are_refused_without_reading() {
        let e = read_regular_file(Path::new("."), 100).unwrap_err();
        assert_eq!(e.to_string(), "not a regular file (a directory)");
        #[cfg(unix)]
        {
            let e = read_regular_file(Path::new("/dev/zero"), 100).unwrap_err();
            assert_eq!(e.to_string(), "not a regular file (a character device)");
        }
    }
}
