//! The documentation is true to the program: the README's command table names commands the binary
//! has, every relative link in `README.md` and `docs/*.md` reaches a file (and a `#anchor` a
//! heading of it, by GitHub's slug rule), and no ticket numbers (`issue 14`, `#14`) appear there;
//! dates and history live in `CHANGELOG.md`.
//!
//! The files are read when the test runs (not compiled in), so an edit to the docs needs no
//! rebuild to be checked. Commands behind a feature this build lacks (`explore` and `snapshot`
//! need `gui`, `record` needs `rerun`) must say which feature builds them.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root.
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Reads a file of the repository, naming it on failure.
fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `README.md` and every `docs/*.md`, sorted.
fn documents() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.expect("docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    docs.insert(0, root().join("README.md"));
    docs
}

/// The subcommand named in each row of the README's command table (the table under
/// `## Commands`): the word after `gearscope` in the row's first code span.
fn readme_commands(readme: &str) -> Vec<String> {
    let section = readme
        .split("\n## ")
        .find(|s| s.starts_with("Commands\n"))
        .expect("README has a `## Commands` section");
    section
        .lines()
        .filter_map(|line| line.strip_prefix("| `gearscope "))
        .filter_map(|rest| rest.split(['`', ' ']).next())
        .map(str::to_owned)
        .collect()
}

/// The feature a subcommand needs, where it needs one.
fn feature_of(command: &str) -> Option<&'static str> {
    match command {
        "explore" | "snapshot" => Some("gui"),
        "record" => Some("rerun"),
        _ => None,
    }
}

/// Whether this test build has `feature`.
fn enabled(feature: &str) -> bool {
    (feature == "gui" && cfg!(feature = "gui")) || (feature == "rerun" && cfg!(feature = "rerun"))
}

/// `gearscope ARGS`: exit status and stdout + stderr.
fn gearscope(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("the gearscope binary runs");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

#[test]
fn every_command_of_the_readme_table_exists() {
    let commands = readme_commands(&read(&root().join("README.md")));
    assert!(
        commands.len() >= 15,
        "the README's command table lists only {commands:?}"
    );
    let mut missing = Vec::new();
    for command in &commands {
        if let Some(feature) = feature_of(command) {
            if !enabled(feature) {
                // This build lacks the subcommand: it says which feature builds it (exit 2).
                let (ok, text) = gearscope(&[command]);
                if ok || !text.contains(&format!("feature `{feature}`")) {
                    missing.push(format!(
                        "`gearscope {command}` without the `{feature}` feature does not name it:\n{text}"
                    ));
                }
                continue;
            }
        }
        let (ok, text) = gearscope(&[command, "--help"]);
        if !ok {
            missing.push(format!("`gearscope {command} --help` failed:\n{text}"));
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

/// In the solver-only build (the release pass of `scripts/test.sh`, which runs the ignored
/// tests), the subcommands of the missing features are still listed, and say what builds them.
#[cfg(not(any(feature = "gui", feature = "rerun")))]
#[test]
#[ignore = "runs in the solver-only pass of scripts/test.sh"]
fn a_solver_only_build_names_the_feature_of_each_missing_subcommand() {
    for (command, feature) in [("explore", "gui"), ("snapshot", "gui"), ("record", "rerun")] {
        let (ok, text) = gearscope(&[command, "--out", "x"]);
        assert!(
            !ok,
            "`gearscope {command}` succeeded in a build without `{feature}`"
        );
        assert!(
            text.contains(&format!("no `{command}` (feature `{feature}`)"))
                && text.contains(&format!("--features {feature}")),
            "{text}"
        );
    }
    let (ok, text) = gearscope(&[]);
    assert!(!ok && text.contains("feature `gui`"), "{text}");
}

#[test]
fn every_command_of_the_binary_is_in_the_readme_table() {
    let commands = readme_commands(&read(&root().join("README.md")));
    let (ok, help) = gearscope(&["--help"]);
    assert!(ok, "gearscope --help failed:\n{help}");
    let listed: Vec<&str> = help
        .split("Commands:\n")
        .nth(1)
        .expect("--help has a Commands section")
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(listed.len() >= 15, "--help lists only {listed:?}");
    let absent: Vec<&&str> = listed
        .iter()
        .filter(|c| !commands.iter().any(|r| r == *c))
        .collect();
    assert!(
        absent.is_empty(),
        "commands missing from the README's table: {absent:?}"
    );
}

/// The text outside fenced code blocks, with inline code spans blanked (so that a `[x](y)` or a
/// `# comment` inside code is neither a link nor a heading).
fn prose(markdown: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            out.push('\n');
            continue;
        }
        if fenced {
            out.push('\n');
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
                out.push(' ');
            } else {
                out.push(if in_code { ' ' } else { c });
            }
        }
        out.push('\n');
    }
    out
}

/// GitHub's anchor for a heading: lowercase, spaces to `-`, punctuation other than `-` and `_`
/// dropped (markup such as backticks is punctuation too).
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a document's headings, a repeated one numbered `-1`, `-2`, … as GitHub does.
fn anchors(markdown: &str) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let text = line.trim_start_matches('#');
        if fenced || !line.starts_with('#') || !text.starts_with(' ') {
            continue;
        }
        let base = slug(text);
        let n = seen
            .iter()
            .filter(|s| {
                **s == base
                    || s.strip_prefix(&format!("{base}-"))
                        .is_some_and(|k| k.parse::<u32>().is_ok())
            })
            .count();
        seen.push(if n == 0 { base } else { format!("{base}-{n}") });
    }
    seen
}

/// The targets of the inline links and images of a document's prose: `[text](target)`.
fn link_targets(markdown: &str) -> Vec<String> {
    let text = prose(markdown);
    let mut targets = Vec::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let end = rest.find([')', '\n']).unwrap_or(rest.len());
        let target = rest[..end].split_whitespace().next().unwrap_or("");
        targets.push(target.to_owned());
        rest = &rest[end..];
    }
    targets
}

/// Every broken relative link of `doc`, as `doc: target (why)`.
fn broken_links(doc: &Path) -> Vec<String> {
    let markdown = read(doc);
    let dir = doc.parent().expect("a document's folder");
    let name = doc
        .strip_prefix(root())
        .unwrap_or(doc)
        .display()
        .to_string();
    let mut broken = Vec::new();
    for target in link_targets(&markdown) {
        if target.is_empty() {
            broken.push(format!("{name}: an empty link"));
            continue;
        }
        if target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let (file, anchor) = match target.split_once('#') {
            Some((f, a)) => (f, Some(a)),
            None => (target.as_str(), None),
        };
        let path = if file.is_empty() {
            doc.to_path_buf()
        } else {
            dir.join(file)
        };
        if !path.exists() {
            broken.push(format!("{name}: {target} (no file {})", path.display()));
            continue;
        }
        if let Some(anchor) = anchor {
            let is_markdown = path.extension().is_some_and(|x| x == "md");
            if !is_markdown || !anchors(&read(&path)).iter().any(|a| a == anchor) {
                broken.push(format!("{name}: {target} (no heading #{anchor} there)"));
            }
        }
    }
    broken
}

#[test]
fn github_slugs_follow_its_rule() {
    assert_eq!(slug("Dynamics (eqs 18–29)"), "dynamics-eqs-1829");
    assert_eq!(
        slug("`compare`: a regression gate"),
        "compare-a-regression-gate"
    );
    assert_eq!(
        slug("Sweeps, the waterfall and the report"),
        "sweeps-the-waterfall-and-the-report"
    );
    assert_eq!(slug("Dynamic factor K_v"), "dynamic-factor-k_v");
    assert_eq!(
        anchors("# A\n## Notes\n```\n# not a heading\n```\n## Notes\n#not one either\n"),
        ["a", "notes", "notes-1"]
    );
}

#[test]
fn every_relative_link_of_the_readme_and_the_docs_resolves() {
    let docs = documents();
    assert!(docs.len() > 5, "docs/ holds only {docs:?}");
    let mut links = 0;
    let mut broken = Vec::new();
    for doc in &docs {
        links += link_targets(&read(doc)).len();
        broken.extend(broken_links(doc));
    }
    assert!(
        links > 20,
        "only {links} links found: is the link parser broken?"
    );
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

/// Each ticket reference of `text` (`issue 14`, `issues 13`, `issue #9`, `#14`), with its line
/// number (one per line).
fn ticket_references(text: &str) -> Vec<(usize, String)> {
    let starts_with_digit = |r: &str| r.starts_with(|d: char| d.is_ascii_digit());
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let lower = line.to_lowercase();
        let hit = lower.char_indices().any(|(b, _)| {
            let word_start = lower[..b]
                .chars()
                .next_back()
                .is_none_or(|p| !p.is_alphanumeric());
            let rest = &lower[b..];
            let hash = rest.strip_prefix('#').is_some_and(starts_with_digit);
            let issue = rest
                .strip_prefix("issue")
                .map(|r| r.strip_prefix('s').unwrap_or(r))
                .and_then(|r| r.strip_prefix(' '))
                .map(|r| r.strip_prefix('#').unwrap_or(r))
                .is_some_and(starts_with_digit);
            word_start && (hash || issue)
        });
        if hit {
            found.push((n + 1, line.trim().to_owned()));
        }
    }
    found
}

#[test]
fn no_ticket_numbers_in_the_readme_or_the_docs() {
    assert_eq!(
        ticket_references("see issue 14\nIssues 3\nfixed #12\n# Heading\nan issue\nissue #9"),
        [
            (1, "see issue 14".to_owned()),
            (2, "Issues 3".to_owned()),
            (3, "fixed #12".to_owned()),
            (6, "issue #9".to_owned())
        ]
    );
    let mut found = Vec::new();
    for doc in documents() {
        let name = doc
            .strip_prefix(root())
            .unwrap_or(&doc)
            .display()
            .to_string();
        for (line, text) in ticket_references(&read(&doc)) {
            found.push(format!("{name}:{line}: {text}"));
        }
    }
    assert!(
        found.is_empty(),
        "ticket numbers belong in CHANGELOG.md, not here:\n{}",
        found.join("\n")
    );
}
