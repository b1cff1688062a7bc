//! Everything the subcommands print on stdout goes through [`emit`]: a closed pipe
//! (`gearscope static --json | head -1`) ends the output quietly, as `ls | head` does, and any
//! other failure (a full disk: `> /dev/full`) is an error that names stdout (exit code 1).
//!
//! After the reader has gone, what is left to print is dropped and the subcommand finishes its
//! files; the exit code is that of the work (0 when it succeeded).

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once a write found the reader gone: later output is dropped.
static CLOSED: AtomicBool = AtomicBool::new(false);

/// A failure to write the subcommand's output to stdout (not a closed pipe).
#[derive(Debug, thiserror::Error)]
#[error("cannot write to stdout")]
pub struct StdoutError(#[source] pub std::io::Error);

/// What became of a text given to [`deliver`].
#[derive(Debug, PartialEq, Eq)]
pub enum Delivered {
    /// Written and flushed.
    Written,
    /// The reader has gone (a closed pipe): dropped.
    ReaderGone,
}

/// Writes `text` to `w` and flushes it; a closed pipe is [`Delivered::ReaderGone`], any other
/// error a [`StdoutError`].
pub fn deliver(w: &mut impl Write, text: &str) -> Result<Delivered, StdoutError> {
    match w.write_all(text.as_bytes()).and_then(|()| w.flush()) {
        Ok(()) => Ok(Delivered::Written),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(Delivered::ReaderGone),
        Err(e) => Err(StdoutError(e)),
    }
}

/// Prints `text` on stdout (flushed); a closed pipe ends the output quietly, any other failure
/// is an error naming stdout.
pub fn emit(text: &str) -> anyhow::Result<()> {
    if CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    if deliver(&mut std::io::stdout().lock(), text)? == Delivered::ReaderGone {
        CLOSED.store(true, Ordering::Relaxed);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails every write with `kind`.
    struct Failing(std::io::ErrorKind);

    impl Write for Failing {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from(self.0))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_closed_pipe_is_a_quiet_end_and_a_full_disk_an_error_naming_stdout() {
        let mut pipe = Failing(std::io::ErrorKind::BrokenPipe);
        assert_eq!(deliver(&mut pipe, "x\n").unwrap(), Delivered::ReaderGone);
        let mut full = Failing(std::io::ErrorKind::StorageFull);
        let e = anyhow::Error::from(deliver(&mut full, "x\n").unwrap_err());
        assert!(format!("{e:#}").contains("stdout"), "{e:#}");
        let mut ok = Vec::new();
        assert_eq!(deliver(&mut ok, "x\n").unwrap(), Delivered::Written);
        assert_eq!(ok, b"x\n");
    }
}
