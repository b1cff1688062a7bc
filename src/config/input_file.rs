//! Reading a file gearscope is pointed at (a config, a CSV, a table of the disk cache): a
//! regular file only, and never more than a limit.
//!
//! The size a file reports is not trusted: a file of `/proc` reports 0 bytes and reads on for
//! gigabytes, a device never ends. The read itself stops one byte past the limit, and a file
//! that delivers that byte is refused. A directory, pipe (FIFO), socket or device is refused by
//! name before it is opened (opening a FIFO waits for a writer). A symbolic link is followed:
//! what counts is the file it leads to.

use std::fs::{File, Metadata};
use std::io::Read;
use std::path::Path;

/// Why a file was not read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReadRefusal {
    /// Nothing exists at the path.
    NotFound,
    /// Something exists but cannot be used: why, in words.
    Refused(String),
}

impl std::fmt::Display for ReadRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadRefusal::NotFound => f.write_str("no such file"),
            ReadRefusal::Refused(why) => f.write_str(why),
        }
    }
}

fn io_refusal(e: std::io::Error) -> ReadRefusal {
    if e.kind() == std::io::ErrorKind::NotFound {
        ReadRefusal::NotFound
    } else {
        ReadRefusal::Refused(e.to_string())
    }
}

/// An error unless `meta` is a regular file's.
fn regular(meta: &Metadata) -> Result<(), ReadRefusal> {
    if meta.is_file() {
        return Ok(());
    }
    Err(ReadRefusal::Refused(if meta.is_dir() {
        "it is a directory, not a file".into()
    } else {
        "not a regular file (a device, pipe or socket)".into()
    }))
}

/// The bytes of the regular file at `path`, at most `limit` of them: a larger file, or one that
/// delivers more than `limit` bytes whatever size it reports, is refused.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadRefusal> {
    let too_large = |what: String| {
        ReadRefusal::Refused(format!(
            "{what}, more than the {limit} bytes such a file may have"
        ))
    };
    let meta = std::fs::metadata(path).map_err(io_refusal)?;
    regular(&meta)?;
    if meta.len() > limit {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    let mut file = File::open(path).map_err(io_refusal)?;
    // What was opened may not be what was looked at (the path replaced in between).
    regular(&file.metadata().map_err(io_refusal)?)?;
    // Within the limit (checked above), so the capacity is bounded too.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // Whole chunks, not `Read::take(limit + 1)`: some files refuse reads of odd lengths
    // (`/proc/self/pagemap` wants multiples of 8). The file is read at most one chunk past
    // the limit.
    let mut chunk = vec![0; READ_CHUNK_BYTES];
    loop {
        let n = match file.read(&mut chunk) {
            Ok(0) => return Ok(bytes),
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io_refusal(e)),
        };
        bytes.extend_from_slice(&chunk[..n]);
        if bytes.len() as u64 > limit {
            return Err(too_large(format!(
                "it reads on past {limit} bytes although it reports {}",
                meta.len()
            )));
        }
    }
}

/// The size of one read [bytes].
const READ_CHUNK_BYTES: usize = 64 * 1024;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_within_the_limit_is_read_whole_and_one_byte_more_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.csv");
        std::fs::write(&path, b"0123456789").unwrap();
        assert_eq!(read_bounded(&path, 10).unwrap(), b"0123456789");
        let e = read_bounded(&path, 9).unwrap_err();
        assert!(e.to_string().contains("10 bytes"), "{e}");
    }

    #[test]
    fn a_missing_file_and_a_directory_are_told_apart() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            read_bounded(&dir.path().join("none"), 10),
            Err(ReadRefusal::NotFound)
        );
        let e = read_bounded(dir.path(), 10).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_file_that_reports_no_size_is_read_only_to_the_limit() {
        // /proc files report 0 bytes; /proc/self/maps of a test process is longer than 16 bytes.
        let e = read_bounded(Path::new("/proc/self/maps"), 16).unwrap_err();
        assert!(e.to_string().contains("reads on past 16 bytes"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_refused_by_name_even_through_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("zero.csv");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let e = read_bounded(&link, 1 << 20).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
}
