//! The shape of the source tree, held as a test.
//!
//! 1. **Layers point one way.** Each top-level module of the library stands on a layer
//!    ([`LAYERS`], bottom first); a module imports only from layers below its own. The binary's
//!    modules (`src/main.rs`: `plot`, then `cli`) stand above the whole library.
//! 2. **No cycle between sibling modules.** Inside every module, the graph of its child modules
//!    (an edge where a file of one names an item of another) has no cycle.
//! 3. **Functions read as named stages**: none outside test code is longer than
//!    [`MAX_FUNCTION_LINES`] lines, from its `fn` keyword to its closing brace.
//!
//! The sources are parsed with `syn` (paths in `use` trees, in code and in macro arguments), so
//! comments, strings and doc links never count as imports. Each rule is also run on a small
//! synthetic tree that breaks it, so that a checker which finds nothing fails here.

use proc_macro2::{TokenStream, TokenTree};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use syn::visit::Visit;

/// The library's layers, bottom first. A module may import from the layers below its own, never
/// from its own layer's other modules or from above.
const LAYERS: &[&[&str]] = &[
    // Every error type of the crate.
    &["error"],
    // Plain data: the parameters and the modification types; atomic output files.
    &["params", "output"],
    // Involute teeth, the pair, the active path of contact.
    &["geometry"],
    // The contact search from the deformed positions (eqs 1–17).
    &["contact"],
    // The parameter table, its limits and the config file.
    &["config"],
    // Finite-element and Hertz compliance, the contact forces (eqs 30–31).
    &["compliance"],
    // Equations of motion and their integration (eqs 18–29).
    &["dynamics"],
    // Static, steady-state and sweep analyses and what is derived from them (eqs 32–47).
    &["analysis"],
    // What is drawn, built from the analysis.
    &["scene"],
    // The consumers of the scene: the GPU renderer and the Rerun recorder.
    &["render", "record"],
    // The explorer; the regression gate.
    &["app", "compare"],
    // The browser's entry point.
    &["web"],
];

/// The binary's own modules (src/main.rs), bottom first; all of them stand above the library.
const BINARY_LAYERS: &[&[&str]] = &[&["plot"], &["cli"]];

/// The longest function allowed outside test code [lines].
const MAX_FUNCTION_LINES: usize = 100;

/// The library's re-exports at its root (`gearscope::Error`, …) and the module each comes from.
const ROOT_REEXPORTS: &[(&str, &str)] = &[
    ("Error", "error"),
    ("Result", "error"),
    ("Params", "params"),
];

/// One source file: its path under `src/` and its text.
struct SourceFile {
    path: PathBuf,
    text: String,
}

/// Which crate a file belongs to, and its module path inside it.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct ModulePath {
    binary: bool,
    segments: Vec<String>,
}

fn module_path_of(path: &Path) -> ModulePath {
    let mut segments: Vec<String> = path
        .with_extension("")
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    let binary = segments
        .first()
        .is_some_and(|s| s == "main" || s == "cli" || s == "plot");
    if matches!(
        segments.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        segments.pop();
    }
    ModulePath { binary, segments }
}

/// A reference from one module to another: where it was written and what it names.
#[derive(Debug, Clone)]
struct Reference {
    file: PathBuf,
    line: usize,
    from: ModulePath,
    /// The absolute path named (module segments, possibly ending in an item).
    to: ModulePath,
}

/// Collects the paths of one file, resolving `crate::`, `super::`, `self::` and `gearscope::`.
struct PathCollector<'a> {
    file: &'a Path,
    /// The module being visited: the file's, plus the inline `mod`s entered.
    module: ModulePath,
    out: Vec<Reference>,
    /// Every module declared (file or inline).
    modules: BTreeSet<ModulePath>,
}

impl PathCollector<'_> {
    fn resolve(&self, segments: &[String], line: usize) -> Option<Reference> {
        let (first, rest) = segments.split_first()?;
        let to = match first.as_str() {
            "crate" => ModulePath {
                binary: self.module.binary,
                segments: rest.to_vec(),
            },
            "gearscope" if self.module.binary => ModulePath {
                binary: false,
                segments: rest.to_vec(),
            },
            "self" => {
                let mut s = self.module.segments.clone();
                s.extend_from_slice(rest);
                ModulePath {
                    binary: self.module.binary,
                    segments: s,
                }
            }
            "super" => {
                let mut s = self.module.segments.clone();
                let mut rest = segments;
                while rest.first().is_some_and(|x| x == "super") {
                    s.pop()?;
                    rest = &rest[1..];
                }
                s.extend_from_slice(rest);
                ModulePath {
                    binary: self.module.binary,
                    segments: s,
                }
            }
            _ => return None,
        };
        Some(Reference {
            file: self.file.to_path_buf(),
            line,
            from: self.module.clone(),
            to,
        })
    }

    fn push(&mut self, segments: Vec<String>, line: usize) {
        if let Some(r) = self.resolve(&segments, line) {
            self.out.push(r);
        }
    }

    /// Every path of a `use` tree, as segment lists.
    fn use_paths(tree: &syn::UseTree, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
        match tree {
            syn::UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                Self::use_paths(&p.tree, prefix, out);
                prefix.pop();
            }
            syn::UseTree::Name(n) => {
                let mut v = prefix.clone();
                if n.ident != "self" {
                    v.push(n.ident.to_string());
                }
                out.push(v);
            }
            syn::UseTree::Rename(r) => {
                let mut v = prefix.clone();
                v.push(r.ident.to_string());
                out.push(v);
            }
            syn::UseTree::Glob(_) => out.push(prefix.clone()),
            syn::UseTree::Group(g) => {
                for t in &g.items {
                    Self::use_paths(t, prefix, out);
                }
            }
        }
    }

    /// Paths written inside a macro's arguments (`matches!(x, crate::a::B)`), as token runs
    /// `crate :: a :: B`.
    fn macro_paths(&mut self, tokens: TokenStream) {
        let tokens: Vec<TokenTree> = tokens.into_iter().collect();
        let mut i = 0;
        while i < tokens.len() {
            match &tokens[i] {
                TokenTree::Group(g) => self.macro_paths(g.stream()),
                TokenTree::Ident(id)
                    if ["crate", "super", "self", "gearscope"]
                        .contains(&id.to_string().as_str()) =>
                {
                    let line = id.span().start().line;
                    let mut segments = vec![id.to_string()];
                    let mut j = i + 1;
                    loop {
                        let colons = matches!(
                            (tokens.get(j), tokens.get(j + 1)),
                            (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)))
                                if a.as_char() == ':' && b.as_char() == ':'
                        );
                        match (colons, tokens.get(j + 2)) {
                            (true, Some(TokenTree::Ident(next))) => {
                                segments.push(next.to_string());
                                j += 3;
                            }
                            _ => break,
                        }
                    }
                    if segments.len() > 1 {
                        self.push(segments, line);
                    }
                    i = j;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
    }
}

impl<'ast> Visit<'ast> for PathCollector<'_> {
    fn visit_item_use(&mut self, item: &'ast syn::ItemUse) {
        let line = item.use_token.span.start().line;
        let mut paths = Vec::new();
        Self::use_paths(&item.tree, &mut Vec::new(), &mut paths);
        for p in paths {
            self.push(p, line);
        }
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let segments: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
        let line = path
            .segments
            .first()
            .map_or(0, |s| s.ident.span().start().line);
        self.push(segments, line);
        syn::visit::visit_path(self, path);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        self.macro_paths(mac.tokens.clone());
        syn::visit::visit_macro(self, mac);
    }

    fn visit_item_mod(&mut self, item: &'ast syn::ItemMod) {
        self.module.segments.push(item.ident.to_string());
        self.modules.insert(self.module.clone());
        syn::visit::visit_item_mod(self, item);
        self.module.segments.pop();
    }
}

/// Every reference of every file, and every module declared.
fn collect(files: &[SourceFile]) -> (Vec<Reference>, BTreeSet<ModulePath>) {
    let mut refs = Vec::new();
    let mut modules = BTreeSet::new();
    for f in files {
        let ast = syn::parse_file(&f.text)
            .unwrap_or_else(|e| panic!("{}: does not parse: {e}", f.path.display()));
        let module = module_path_of(&f.path);
        modules.insert(module.clone());
        let mut c = PathCollector {
            file: &f.path,
            module,
            out: Vec::new(),
            modules: BTreeSet::new(),
        };
        c.visit_file(&ast);
        refs.extend(c.out);
        modules.extend(c.modules);
    }
    (refs, modules)
}

/// The layer of a top-level module, counting the binary's layers above the library's.
fn layer_of(binary: bool, top: &str) -> Option<usize> {
    let find = |layers: &[&[&str]]| layers.iter().position(|l| l.contains(&top));
    if binary {
        find(BINARY_LAYERS).map(|i| LAYERS.len() + i)
    } else {
        find(LAYERS)
    }
}

/// The top-level module a path names (a root re-export counts as its module).
fn top_module(p: &ModulePath) -> Option<String> {
    let first = p.segments.first()?;
    Some(
        ROOT_REEXPORTS
            .iter()
            .find(|(name, _)| name == first)
            .map_or(first.as_str(), |(_, m)| m)
            .to_string(),
    )
}

/// Imports that run up a layer (or sideways within one), and modules on no layer.
fn layer_violations(refs: &[Reference], modules: &BTreeSet<ModulePath>) -> Vec<String> {
    let mut out = BTreeSet::new();
    for m in modules {
        if let Some(top) = m.segments.first() {
            if m.segments.len() == 1 && layer_of(m.binary, top).is_none() {
                out.insert(format!(
                    "module `{top}` stands on no layer: add it to LAYERS"
                ));
            }
        }
    }
    for r in refs {
        let (Some(from), Some(to)) = (top_module(&r.from), top_module(&r.to)) else {
            continue;
        };
        if from == to && r.from.binary == r.to.binary {
            continue;
        }
        let (Some(lf), Some(lt)) = (layer_of(r.from.binary, &from), layer_of(r.to.binary, &to))
        else {
            continue;
        };
        if lt >= lf {
            out.insert(format!(
                "{}:{}: `{from}` (layer {lf}) imports `{}` (layer {lt}), which is not below it",
                r.file.display(),
                r.line,
                r.to.segments.join("::"),
            ));
        }
    }
    out.into_iter().collect()
}

/// Cycles among the child modules of each module.
fn sibling_cycles(refs: &[Reference], modules: &BTreeSet<ModulePath>) -> Vec<String> {
    // parent → child → children it names, with one example reference per edge.
    let mut graphs: BTreeMap<ModulePath, BTreeMap<String, BTreeMap<String, String>>> =
        BTreeMap::new();
    for r in refs {
        if r.from.binary != r.to.binary {
            continue;
        }
        let (a, b) = (&r.from.segments, &r.to.segments);
        let common = a.iter().zip(b).take_while(|(x, y)| x == y).count();
        if common >= a.len() || common >= b.len() {
            continue;
        }
        let parent = ModulePath {
            binary: r.from.binary,
            segments: a[..common].to_vec(),
        };
        let target = ModulePath {
            binary: r.to.binary,
            segments: b[..=common].to_vec(),
        };
        if !modules.contains(&target) {
            continue; // an item of the parent itself, not a sibling module
        }
        graphs
            .entry(parent)
            .or_default()
            .entry(a[common].clone())
            .or_default()
            .entry(b[common].clone())
            .or_insert_with(|| format!("{}:{}", r.file.display(), r.line));
    }
    let mut out = Vec::new();
    for (parent, graph) in &graphs {
        for cycle in find_cycles(graph) {
            let name = if parent.segments.is_empty() {
                if parent.binary {
                    "the binary".to_string()
                } else {
                    "the crate".to_string()
                }
            } else {
                format!("`{}`", parent.segments.join("::"))
            };
            let edges: Vec<String> = cycle
                .windows(2)
                .map(|w| format!("{} → {} ({})", w[0], w[1], graph[&w[0]][&w[1]]))
                .collect();
            out.push(format!("cycle in {name}: {}", edges.join(", ")));
        }
    }
    out
}

/// One cycle through each strongly connected group of the graph (depth-first search), as a
/// closed walk `a, b, …, a`.
fn find_cycles(graph: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<Vec<String>> {
    fn walk(
        v: &str,
        graph: &BTreeMap<String, BTreeMap<String, String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
        out: &mut Vec<Vec<String>>,
    ) {
        stack.push(v.to_string());
        for w in graph.get(v).into_iter().flat_map(|m| m.keys()) {
            if let Some(i) = stack.iter().position(|s| s == w) {
                let mut c = stack[i..].to_vec();
                c.push(w.clone());
                out.push(c);
            } else if !done.contains(w) {
                walk(w, graph, stack, done, out);
            }
        }
        stack.pop();
        done.insert(v.to_string());
    }
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for v in graph.keys() {
        if !done.contains(v) {
            walk(v, graph, &mut Vec::new(), &mut done, &mut out);
        }
    }
    out
}

/// Functions outside test code longer than [`MAX_FUNCTION_LINES`].
fn long_functions(files: &[SourceFile]) -> Vec<String> {
    struct Lengths<'a> {
        file: &'a Path,
        out: Vec<String>,
    }
    fn is_test(attrs: &[syn::Attribute]) -> bool {
        attrs.iter().any(|a| {
            a.path().is_ident("test")
                || (a.path().is_ident("cfg")
                    && a.parse_args::<syn::Ident>().is_ok_and(|i| i == "test"))
        })
    }
    impl Lengths<'_> {
        fn check(&mut self, name: &syn::Ident, fn_token: &syn::token::Fn, block: &syn::Block) {
            let (start, end) = (
                fn_token.span.start().line,
                block.brace_token.span.close().end().line,
            );
            let lines = end - start + 1;
            if lines > MAX_FUNCTION_LINES {
                self.out.push(format!(
                    "{}:{start}: `{name}` is {lines} lines",
                    self.file.display()
                ));
            }
        }
    }
    impl<'ast> Visit<'ast> for Lengths<'_> {
        fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
            if !is_test(&m.attrs) {
                syn::visit::visit_item_mod(self, m);
            }
        }
        fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
            if !is_test(&f.attrs) {
                self.check(&f.sig.ident, &f.sig.fn_token, &f.block);
                syn::visit::visit_item_fn(self, f);
            }
        }
        fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
            if !is_test(&f.attrs) {
                self.check(&f.sig.ident, &f.sig.fn_token, &f.block);
                syn::visit::visit_impl_item_fn(self, f);
            }
        }
        fn visit_trait_item_fn(&mut self, f: &'ast syn::TraitItemFn) {
            if let Some(block) = &f.default {
                self.check(&f.sig.ident, &f.sig.fn_token, block);
            }
            syn::visit::visit_trait_item_fn(self, f);
        }
    }
    let mut out = Vec::new();
    for f in files {
        let ast = syn::parse_file(&f.text)
            .unwrap_or_else(|e| panic!("{}: does not parse: {e}", f.path.display()));
        let mut l = Lengths {
            file: &f.path,
            out: Vec::new(),
        };
        l.visit_file(&ast);
        out.extend(l.out);
    }
    out
}

/// Every `.rs` file under `src/`, with its path relative to `src/`.
fn source_tree() -> Vec<SourceFile> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<SourceFile>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(SourceFile {
                    path: p.strip_prefix(root).expect("under src/").to_path_buf(),
                    text: std::fs::read_to_string(&p)
                        .unwrap_or_else(|e| panic!("{}: {e}", p.display())),
                });
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    walk(&root, &root, &mut out);
    out
}

fn synthetic(files: &[(&str, &str)]) -> Vec<SourceFile> {
    files
        .iter()
        .map(|(p, t)| SourceFile {
            path: PathBuf::from(p),
            text: (*t).to_string(),
        })
        .collect()
}

#[test]
fn no_module_imports_from_its_own_layer_or_above() {
    let (refs, modules) = collect(&source_tree());
    let bad = layer_violations(&refs, &modules);
    assert!(
        bad.is_empty(),
        "{} imports against the layers:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn no_module_is_in_an_import_cycle_with_its_siblings() {
    let (refs, modules) = collect(&source_tree());
    let bad = sibling_cycles(&refs, &modules);
    assert!(
        bad.is_empty(),
        "{} import cycles:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn no_function_outside_tests_is_longer_than_a_hundred_lines() {
    let bad = long_functions(&source_tree());
    assert!(
        bad.is_empty(),
        "{} functions too long:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn the_layer_check_finds_an_import_from_above_in_code_and_in_a_macro() {
    let tree = synthetic(&[
        ("lib.rs", "pub mod geometry; pub mod analysis;"),
        ("analysis/mod.rs", "use crate::geometry::GearPair; pub struct Run;"),
        (
            "geometry/mod.rs",
            "// crate::analysis::Run in a comment does not count\n\
             pub struct GearPair;\n\
             fn f() { let _ = \"crate::analysis::Run\"; }\n\
             fn g() -> bool { matches!(1, _ if { let _r: Option<crate::analysis::Run> = None; true }) }\n\
             fn h() { let _ = super::analysis::Run; }",
        ),
    ]);
    let (refs, modules) = collect(&tree);
    let bad = layer_violations(&refs, &modules);
    assert_eq!(bad.len(), 2, "{bad:#?}");
    assert!(
        bad[0].contains("geometry/mod.rs:4: `geometry` (layer 2) imports `analysis::Run`"),
        "{bad:#?}"
    );
    assert!(bad[1].contains("geometry/mod.rs:5:"), "{bad:#?}");
}

#[test]
fn the_layer_check_refuses_a_module_on_no_layer_and_a_sideways_import() {
    let tree = synthetic(&[
        ("lib.rs", "pub mod render; pub mod record; pub mod gadgets;"),
        ("render/mod.rs", "use crate::record::Sink;"),
        ("record/mod.rs", "pub struct Sink;"),
        ("gadgets.rs", ""),
    ]);
    let (refs, modules) = collect(&tree);
    let bad = layer_violations(&refs, &modules);
    assert_eq!(bad.len(), 2, "{bad:#?}");
    assert!(
        bad.iter()
            .any(|b| b.contains("`gadgets` stands on no layer")),
        "{bad:#?}"
    );
    assert!(
        bad.iter()
            .any(|b| b.contains("`render` (layer 9) imports `record::Sink` (layer 9)")),
        "{bad:#?}"
    );
}

#[test]
fn the_cycle_check_finds_two_siblings_that_import_each_other() {
    let tree = synthetic(&[
        ("app/mod.rs", "pub mod explorer; pub mod events_panel; pub mod legend; pub struct Shared;"),
        ("app/explorer.rs", "use super::events_panel::events_ui; pub enum Command { A }"),
        (
            "app/events_panel.rs",
            "use super::legend::colour; use super::Shared; pub fn events_ui() { let _ = super::explorer::Command::A; }",
        ),
        ("app/legend.rs", "pub fn colour() {}"),
    ]);
    let (refs, modules) = collect(&tree);
    let bad = sibling_cycles(&refs, &modules);
    assert_eq!(bad.len(), 1, "{bad:#?}");
    assert!(
        bad[0].starts_with("cycle in `app`: events_panel → explorer"),
        "{bad:#?}"
    );
}

#[test]
fn the_length_check_counts_from_fn_to_the_closing_brace_and_skips_tests() {
    let body = |n: usize| "    let _x = 1;\n".repeat(n);
    let text = format!(
        "/// doc\n/// doc\nfn ninety_nine() {{\n{}}}\n\
         fn a_hundred_and_one() {{\n{}}}\n\
         #[cfg(test)]\nmod tests {{\n    fn long_test_helper() {{\n{}    }}\n}}\n\
         struct S;\nimpl S {{\n    fn method() {{\n{}    }}\n}}\n",
        body(97),
        body(99),
        body(200),
        body(120),
    );
    let bad = long_functions(&synthetic(&[("lib.rs", &text)]));
    assert_eq!(bad.len(), 2, "{bad:#?}");
    assert!(
        bad[0].contains("`a_hundred_and_one` is 101 lines"),
        "{bad:#?}"
    );
    assert!(bad[1].contains("`method` is 122 lines"), "{bad:#?}");
}
