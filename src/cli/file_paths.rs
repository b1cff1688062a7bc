//! The files a subcommand reads and writes, checked before any work: each subcommand's `Args`
//! says which they are ([`FilePaths`]), and `main` checks them all at once before it runs the
//! subcommand.
//!
//! An output is refused (exit code 2, naming its flag) when its folder is missing or is a file,
//! when the path is a folder, when the name does not end as the flag requires (`.rrd`, a figure
//! format), or when it names the same file as an input or as another output (after resolving
//! `..`, symbolic and hard links; both flags named). The temporaries an earlier, killed
//! gearscope left beside an output are removed once every check has passed.

use gearscope::output;
use std::path::{Path, PathBuf};

/// What an output flag requires of its path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Any file name.
    File,
    /// A name ending in one of these extensions (any case).
    Extension(&'static [&'static str]),
    /// A figure: `.png` or `.svg`, in a build with the `plot` feature.
    Figure,
}

/// One path of a subcommand: the flag that gave it (as the user writes it) and the path.
#[derive(Debug, Clone)]
struct Named {
    flag: String,
    path: PathBuf,
}

/// The input files, output files and output folders of one command line.
#[derive(Debug, Default)]
pub struct FilePaths {
    inputs: Vec<Named>,
    outputs: Vec<(Named, Kind)>,
    /// Output folders, checked before the files in them.
    folders: Vec<Named>,
}

impl FilePaths {
    /// No files.
    pub fn new() -> Self {
        Self::default()
    }

    /// A file read by `flag`, if given.
    pub fn input(mut self, flag: &str, path: Option<&Path>) -> Self {
        if let Some(path) = path {
            self.inputs.push(Named {
                flag: flag.into(),
                path: path.into(),
            });
        }
        self
    }

    /// A file written by `flag`, if given.
    pub fn output(mut self, flag: &str, path: Option<&Path>, kind: Kind) -> Self {
        if let Some(path) = path {
            self.outputs.push((
                Named {
                    flag: flag.into(),
                    path: path.into(),
                },
                kind,
            ));
        }
        self
    }

    /// A folder given by `flag` (created by the subcommand if missing) and the `files` the
    /// subcommand writes in it.
    pub fn folder<I>(mut self, flag: &str, dir: &Path, files: I) -> Self
    where
        I: IntoIterator,
        I::Item: AsRef<Path>,
    {
        self.folders.push(Named {
            flag: flag.into(),
            path: dir.into(),
        });
        for f in files {
            self = self.output(flag, Some(&dir.join(f)), Kind::File);
        }
        self
    }

    /// Refuses, before any work, an output that cannot be written or that names the same file
    /// as an input or another output (exit code 2, the flags named); then removes the stale
    /// temporaries of every output.
    pub fn check(&self) -> anyhow::Result<()> {
        for f in &self.folders {
            output::check_folder(&f.flag, &f.path)?;
        }
        for (o, kind) in &self.outputs {
            check_output(o, *kind, self.is_in_new_folder(&o.path))?;
        }
        self.check_distinct()?;
        for (o, _) in &self.outputs {
            super::remove_stale_temporaries(&o.path);
        }
        Ok(())
    }

    /// Whether `path` lies in one of the output folders that does not exist yet (its files are
    /// checked when the subcommand has created it).
    fn is_in_new_folder(&self, path: &Path) -> bool {
        self.folders
            .iter()
            .any(|f| !f.path.exists() && path.parent() == Some(f.path.as_path()))
    }

    /// No output names an input's file, nor another output's.
    fn check_distinct(&self) -> anyhow::Result<()> {
        for (i, (o, _)) in self.outputs.iter().enumerate() {
            for input in &self.inputs {
                refuse_alias(o, input, "it would overwrite the input")?;
            }
            for (other, _) in &self.outputs[..i] {
                refuse_alias(o, other, "one would overwrite the other")?;
            }
        }
        Ok(())
    }
}

/// One output's own checks: the name's ending, then (unless its folder is still to be
/// created) the folder and the path.
fn check_output(o: &Named, kind: Kind, folder_to_create: bool) -> anyhow::Result<()> {
    match kind {
        Kind::File => {}
        Kind::Extension(allowed) => check_extension(&o.flag, &o.path, allowed)?,
        Kind::Figure => super::check_figure_flag(&o.flag, Some(&o.path))?,
    }
    // In a folder still to be created, nothing is there to be in the way.
    if !folder_to_create {
        output::check_writable(&o.flag, &o.path)?;
    }
    Ok(())
}

/// Refuses a path of `flag` whose extension is none of `allowed` (exit code 2).
pub fn check_extension(flag: &str, path: &Path, allowed: &[&str]) -> anyhow::Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ext.is_some_and(|e| allowed.contains(&e.as_str())) {
        return Ok(());
    }
    let endings: Vec<String> = allowed.iter().map(|e| format!(".{e}")).collect();
    Err(gearscope::Error::out_of_range(
        flag,
        path.display(),
        format!("a file name ending in {}", endings.join(" or ")),
    )
    .into())
}

/// Refuses output `o` when it names the same file as `other` (an input or an earlier output).
fn refuse_alias(o: &Named, other: &Named, why: &str) -> anyhow::Result<()> {
    if !output::same_file(&o.path, &other.path) {
        return Ok(());
    }
    let also = if o.path == other.path {
        String::new()
    } else {
        format!(" {}", other.path.display())
    };
    Err(gearscope::Error::out_of_range(
        &o.flag,
        o.path.display(),
        format!(
            "a file other than that of {}{also}: both name one file, and {why}",
            other.flag
        ),
    )
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(r: anyhow::Result<()>) -> String {
        format!("{:#}", r.unwrap_err())
    }

    #[test]
    fn an_output_that_names_an_input_or_another_output_is_refused_naming_both_flags() {
        let dir = tempfile::tempdir().unwrap();
        let config = dir.path().join("tr.toml");
        std::fs::write(&config, "").unwrap();
        let spelled = dir.path().join(".").join("tr.toml");
        let m = message(
            FilePaths::new()
                .input("--config", Some(&config))
                .output("--csv", Some(&spelled), Kind::File)
                .check(),
        );
        assert!(m.contains("--csv") && m.contains("--config"), "{m}");
        let csv = dir.path().join("x.csv");
        let m = message(
            FilePaths::new()
                .output("--csv", Some(&csv), Kind::File)
                .output("--events", Some(&csv), Kind::File)
                .check(),
        );
        assert!(m.contains("--events") && m.contains("--csv"), "{m}");
        FilePaths::new()
            .input("--config", Some(&config))
            .output("--csv", Some(&csv), Kind::File)
            .output("--events", Some(&dir.path().join("e.csv")), Kind::File)
            .check()
            .unwrap();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn an_ending_the_flag_requires_is_checked_in_any_case() {
        check_extension("--out", Path::new("a.RRD"), &["rrd"]).unwrap();
        let m = message(check_extension("--out", Path::new("s.txt"), &["rrd"]));
        assert!(m.contains("--out") && m.contains(".rrd"), "{m}");
        assert!(check_extension("--out", Path::new("rrd"), &["rrd"]).is_err());
    }

    #[test]
    fn the_files_of_a_folder_to_be_created_are_checked_against_the_inputs() {
        let dir = tempfile::tempdir().unwrap();
        let rep = dir.path().join("rep");
        FilePaths::new()
            .folder("--out", &rep, &["index.html", "run.csv"])
            .check()
            .unwrap();
        std::fs::create_dir_all(rep.join("run.csv")).unwrap();
        let m = message(
            FilePaths::new()
                .folder("--out", &rep, &["index.html", "run.csv"])
                .check(),
        );
        assert!(m.contains("--out") && m.contains("is a folder"), "{m}");
        let file = dir.path().join("taken");
        std::fs::write(&file, "x").unwrap();
        let m = message(FilePaths::new().folder("--out", &file, &["a"]).check());
        assert!(m.contains("--out") && m.contains("is a file"), "{m}");
    }
}
