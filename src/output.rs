//! Output files that are complete or absent.
//!
//! [`write_atomically`] writes into a temporary file beside the target (`.NAME.partial-PID`),
//! syncs it and renames it over the target, so an interrupted or failed write leaves the target
//! untouched (absent, or the previous complete file), never a truncated file under its name.
//! The temporary files in flight are registered, so that a signal handler can remove them
//! ([`remove_in_flight`]); [`remove_stale_partials`] removes those an earlier, killed process
//! left behind. [`check_writable`] and [`check_folder`] let a command refuse an unusable output
//! path before it computes anything, and [`same_file`] tells whether two paths name one file
//! (an output that would overwrite an input or another output). Every output file of gearscope
//! is written through [`write_atomically`]: one temporary naming scheme, one clean-up.

use crate::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written now (removed by [`remove_in_flight`] on a signal).
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

const PARTIAL_INFIX: &str = ".partial-";

fn file_name(target: &Path) -> String {
    target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into())
}

/// The temporary name [`write_atomically`] writes to: `.NAME.partial-PID` beside `target`.
pub fn partial_path(target: &Path) -> PathBuf {
    target.with_file_name(format!(
        ".{}{PARTIAL_INFIX}{}",
        file_name(target),
        std::process::id()
    ))
}

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Runs `write` on a temporary file beside `target`, syncs it and renames it to `target`; on
/// any failure removes the temporary file and leaves `target` as it was. Returns the size of
/// the file written [bytes].
pub fn write_atomically(
    target: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<u64> {
    let partial = partial_path(target);
    register(&partial);
    let result = (|| {
        let file = File::create(&partial).map_err(|e| io(&partial, e))?;
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| io(&partial, e.into_error()))?;
        file.sync_all().map_err(|e| io(&partial, e))?;
        let size = file.metadata().map_err(|e| io(&partial, e))?.len();
        drop(file);
        std::fs::rename(&partial, target).map_err(|e| io(target, e))?;
        Ok(size)
    })();
    if result.is_err() {
        // Best effort: the error that matters is the one returned.
        let _ = std::fs::remove_file(&partial);
    }
    unregister(&partial);
    result
}

/// [`write_atomically`] for text.
pub fn write_text_atomically(target: &Path, text: &str) -> Result<u64> {
    write_atomically(target, |w| {
        w.write_all(text.as_bytes()).map_err(|e| io(target, e))
    })
}

fn register(partial: &Path) {
    if let Ok(mut list) = IN_FLIGHT.lock() {
        list.push(partial.to_path_buf());
    }
}

fn unregister(partial: &Path) {
    if let Ok(mut list) = IN_FLIGHT.lock() {
        list.retain(|p| p != partial);
    }
}

/// Removes every temporary file being written now (for a SIGINT/SIGTERM handler, before the
/// process exits). Returns how many were removed.
pub fn remove_in_flight() -> usize {
    let list = match IN_FLIGHT.try_lock() {
        Ok(list) => list.clone(),
        Err(_) => return 0,
    };
    list.iter()
        .filter(|p| std::fs::remove_file(p).is_ok())
        .count()
}

/// Removes temporary files of `target`'s naming pattern (`.NAME.partial-PID`) whose process is
/// no longer running (checked through `/proc`; where there is no `/proc`, nothing is removed).
/// Returns the files removed.
pub fn remove_stale_partials(target: &Path) -> Vec<PathBuf> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let prefix = format!(".{}{PARTIAL_INFIX}", file_name(target));
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    if !Path::new("/proc/self").exists() {
        return Vec::new();
    }
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = name.strip_prefix(&prefix) else {
            continue;
        };
        let Ok(pid) = pid.parse::<u32>() else {
            continue;
        };
        let alive = pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists();
        if !alive && std::fs::remove_file(entry.path()).is_ok() {
            removed.push(entry.path());
        }
    }
    removed
}

/// Checks, before any computing, that `target` can be written: its folder exists and takes a
/// new file, and the path is not a folder. The error names `flag` (as the user typed it) and
/// the path, and says what is wrong (a missing folder, a folder in the way, …).
pub fn check_writable(flag: &str, target: &Path) -> Result<()> {
    let refuse = |why: String| {
        Error::out_of_range(
            flag,
            target.display(),
            format!("a file that can be written ({why})"),
        )
    };
    if target.is_dir() {
        return Err(refuse("it is a folder".into()));
    }
    if target.file_name().is_none() {
        return Err(refuse("no file name".into()));
    }
    let dir = folder_of(target);
    if !dir.exists() {
        return Err(refuse(format!(
            "the folder {} does not exist",
            dir.display()
        )));
    }
    if !dir.is_dir() {
        return Err(refuse(format!("{} is a file, not a folder", dir.display())));
    }
    let probe = partial_path(target);
    File::create(&probe)
        .map_err(|e| refuse(format!("cannot create a file in {}: {e}", dir.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Checks, before any computing, that `dir` is a folder or can be created as one: an existing
/// path must be a folder; for a missing one, the nearest existing folder above it must be a
/// folder (not a file). The error names `flag` and the path.
pub fn check_folder(flag: &str, dir: &Path) -> Result<()> {
    let refuse = |why: String| {
        Error::out_of_range(
            flag,
            dir.display(),
            format!("a folder that can be written ({why})"),
        )
    };
    if dir.exists() {
        return if dir.is_dir() {
            Ok(())
        } else {
            Err(refuse("it is a file".into()))
        };
    }
    let above = dir
        .ancestors()
        .skip(1)
        .map(|a| {
            if a.as_os_str().is_empty() {
                Path::new(".")
            } else {
                a
            }
        })
        .find(|a| a.exists());
    match above {
        Some(a) if !a.is_dir() => Err(refuse(format!("{} is a file, not a folder", a.display()))),
        _ => Ok(()),
    }
}

/// The folder a file `target` goes in (`.` for a bare file name).
fn folder_of(target: &Path) -> &Path {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// What a path names on disk, for telling whether two paths name one file.
#[derive(Debug, PartialEq, Eq)]
enum Identity {
    /// An existing file: its device and inode (so hard links are one file), where the platform
    /// has them, else its canonical path (symbolic links resolved).
    #[cfg_attr(not(unix), allow(dead_code))]
    Existing { device: u64, inode: u64 },
    #[cfg_attr(unix, allow(dead_code))]
    ExistingPath(PathBuf),
    /// A file not there yet: its folder's canonical path and its name.
    New(PathBuf),
    /// A path in a folder that does not exist: only the same spelling is the same file.
    Unresolved(PathBuf),
}

fn identity(path: &Path) -> Identity {
    if let Ok(meta) = std::fs::metadata(path) {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt as _;
            return Identity::Existing {
                device: meta.dev(),
                inode: meta.ino(),
            };
        }
        #[cfg(not(unix))]
        {
            let _ = meta;
            if let Ok(p) = path.canonicalize() {
                return Identity::ExistingPath(p);
            }
        }
    }
    match (folder_of(path).canonicalize(), path.file_name()) {
        (Ok(dir), Some(name)) => Identity::New(dir.join(name)),
        _ => Identity::Unresolved(path.to_path_buf()),
    }
}

/// Whether `a` and `b` name the same file: the same spelling, or after resolving them (`..`,
/// symbolic links, hard links to one file; for a file not there yet, its folder resolved).
pub fn same_file(a: &Path, b: &Path) -> bool {
    a == b || identity(a) == identity(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_neither_target_nor_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        let r = write_atomically(&target, |w| {
            w.write_all(b"half").unwrap();
            Err(Error::out_of_range("x", 1, "test failure"))
        });
        assert!(r.is_err());
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn stale_partials_of_dead_processes_are_removed_and_live_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("sweep.csv");
        // PID 4194304 is above Linux's pid_max limit (2^22): no process has it.
        let dead = dir.path().join(".sweep.csv.partial-4194304");
        let mine = partial_path(&target);
        let other = dir.path().join(".other.csv.partial-4194304");
        for p in [&dead, &mine, &other] {
            std::fs::write(p, "x").unwrap();
        }
        let removed = remove_stale_partials(&target);
        assert_eq!(removed, vec![dead.clone()]);
        assert!(!dead.exists() && mine.exists() && other.exists());
    }

    #[test]
    fn two_spellings_and_links_of_one_file_are_the_same_file_and_others_are_not() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("sub")).unwrap();
        std::fs::write(d.join("a.toml"), "x").unwrap();
        std::fs::write(d.join("b.toml"), "x").unwrap();
        std::os::unix::fs::symlink(d.join("a.toml"), d.join("sym.csv")).unwrap();
        std::fs::hard_link(d.join("a.toml"), d.join("hard.csv")).unwrap();
        let a = d.join("a.toml");
        for same in ["sub/../a.toml", "./a.toml", "sym.csv", "hard.csv"] {
            assert!(same_file(&a, &d.join(same)), "{same}");
        }
        assert!(!same_file(&a, &d.join("b.toml")));
        // Files not there yet: the same name in the same folder, however spelled.
        assert!(same_file(&d.join("new.csv"), &d.join("sub/../new.csv")));
        assert!(!same_file(&d.join("new.csv"), &d.join("sub/new.csv")));
        assert!(!same_file(&a, &d.join("new.csv")));
    }

    #[test]
    fn a_folder_to_create_needs_a_folder_above_it() {
        let dir = tempfile::tempdir().unwrap();
        check_folder("--out", &dir.path().join("new/deeper")).unwrap();
        check_folder("--out", dir.path()).unwrap();
        let file = dir.path().join("file");
        std::fs::write(&file, "x").unwrap();
        for bad in [file.clone(), file.join("below")] {
            let msg = check_folder("--out", &bad).unwrap_err().to_string();
            assert!(msg.contains("--out") && msg.contains("is a file"), "{msg}");
        }
    }

    #[test]
    fn an_output_in_a_missing_folder_is_refused_naming_the_flag() {
        let e = check_writable("--csv", Path::new("/nonexistent-dir-xyz/out.csv")).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("--csv") && msg.contains("does not exist"),
            "{msg}"
        );
        let dir = tempfile::tempdir().unwrap();
        assert!(check_writable("--csv", dir.path()).is_err());
        check_writable("--csv", &dir.path().join("ok.csv")).unwrap();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
