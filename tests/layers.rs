//! The layer order ARCHITECTURE.md declares, held against the code: every `crate::` (and,
//! in the kernels, `super::`) reference of a module names a module of a lower layer. A
//! reference upward (a circle in the module graph) fails, naming the file and the edge.

use std::collections::BTreeSet;

use crate::common;
use std::path::{Path, PathBuf};

/// The modules of one declared order, lowest first: the line of ARCHITECTURE.md that starts
/// with `label`, e.g. "Layer order: error < files < ...".
fn declared(label: &str) -> Vec<String> {
    let arch =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("ARCHITECTURE.md"))
            .unwrap();
    let line = arch
        .lines()
        .find_map(|l| l.trim().trim_matches('`').strip_prefix(label))
        .unwrap_or_else(|| panic!("ARCHITECTURE.md declares `{label}`"));
    line.split('<').map(|m| m.trim().to_string()).collect()
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    common::files_under(dir)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect()
}

/// The source without comments (doc links name modules without using them).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The identifiers that follow each occurrence of `prefix` (e.g. "crate::" -> "settings").
fn after<'a>(code: &'a str, prefix: &str) -> Vec<Vec<&'a str>> {
    code.match_indices(prefix)
        .filter(|(i, _)| {
            // a whole path segment: not `gaswalk_crate::`
            code[..*i]
                .chars()
                .last()
                .is_none_or(|c| !(c.is_alphanumeric() || c == '_'))
        })
        .map(|(i, _)| {
            code[i + prefix.len()..]
                .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .next()
                .unwrap_or("")
                .split("::")
                .filter(|s| !s.is_empty())
                .collect()
        })
        .collect()
}

/// Check every edge against the order; `module_of` names a file's module, `target` the
/// module a path names (None: not a module of the order, e.g. a macro).
fn check(
    order: &[String],
    files: &[PathBuf],
    skip_tests: bool,
    module_of: impl Fn(&Path) -> Option<String>,
    target: impl Fn(&Path, &str, &[&str]) -> Option<String>,
) -> Vec<String> {
    let rank = |m: &str| order.iter().position(|o| o == m);
    let mut bad = BTreeSet::new();
    for f in files {
        let Some(from) = module_of(f) else { continue };
        let from_rank = rank(&from).unwrap_or_else(|| {
            panic!(
                "{}: module `{from}` is not in the declared order",
                f.display()
            )
        });
        let text = std::fs::read_to_string(f).unwrap();
        // a folder's order holds for its code; a test module may reach anything
        let text = code(match skip_tests {
            true => text.split("#[cfg(test)]").next().unwrap_or(""),
            false => &text,
        });
        for prefix in ["crate::", "super::"] {
            for path in after(&text, prefix) {
                let Some(to) = target(f, prefix, &path) else {
                    continue;
                };
                if to == from {
                    continue;
                }
                match rank(&to) {
                    Some(r) if r < from_rank => {}
                    Some(_) => {
                        bad.insert(format!(
                            "{}: {from} -> {to} ({prefix}{})",
                            f.display(),
                            path.join("::")
                        ));
                    }
                    None => panic!("{}: `{to}` is not in the declared order", f.display()),
                }
            }
        }
    }
    bad.into_iter().collect()
}

/// The two crates' source folders: the core (core/src) and the crate above it (src), whose
/// root re-exports the core's modules, so one order spans both.
const CRATE_SOURCES: [&str; 2] = ["core/src", "src"];

#[test]
fn the_crates_use_only_lower_layers() {
    let order = declared("Layer order:");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // the evolution modules are re-exported at the crate root (gaswalk::ga, ...)
    let evolution = [
        "ga", "engine", "evaluate", "pipeline", "run", "study", "trial",
    ];
    let files: Vec<PathBuf> = CRATE_SOURCES
        .iter()
        .flat_map(|d| rust_files(&root.join(d)))
        .collect();
    let bad = check(
        &order,
        &files,
        false,
        |f| {
            let src = CRATE_SOURCES
                .iter()
                .map(|d| root.join(d))
                .find(|d| f.starts_with(d))?;
            let rel = f.strip_prefix(&src).unwrap();
            let top = rel.iter().next()?.to_str()?.trim_end_matches(".rs");
            (top != "lib" && top != "main").then(|| top.to_string())
        },
        |_, prefix, path| {
            let first = *path.first()?;
            match (prefix, first) {
                ("crate::", "say" | "kernels") => None, // a macro; the kernels crate
                ("crate::", m) if evolution.contains(&m) => Some("evolution".into()),
                ("crate::", m) => Some(m.to_string()),
                _ => None, // super:: stays inside a module folder
            }
        },
    );
    assert!(
        bad.is_empty(),
        "references against the layer order:\n{}",
        bad.join("\n")
    );
    // the core is below everything of the crate above it: a module of src/ that the core
    // would need is in the wrong crate (the compiler refuses the reference; the order says
    // where the line is)
    let core_modules: Vec<String> = rust_files(&root.join("core/src"))
        .iter()
        .filter_map(|f| {
            let rel = f.strip_prefix(root.join("core/src")).ok()?;
            let top = rel
                .iter()
                .next()?
                .to_str()?
                .trim_end_matches(".rs")
                .to_string();
            (top != "lib").then_some(top)
        })
        .collect();
    let rank = |m: &str| order.iter().position(|o| o == m).unwrap();
    let highest_core = core_modules.iter().map(|m| rank(m)).max().unwrap();
    for f in rust_files(&root.join("src")) {
        let rel = f.strip_prefix(root.join("src")).unwrap();
        let top = rel
            .iter()
            .next()
            .unwrap()
            .to_str()
            .unwrap()
            .trim_end_matches(".rs");
        if top != "lib" && top != "main" {
            assert!(
                rank(top) > highest_core,
                "src/{top} is declared below a module of the core crate"
            );
        }
    }
}

#[test]
fn the_kernels_use_only_lower_layers() {
    let order = declared("Kernel layer order:");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("kernels/src");
    let biped_parts = ["model", "inertia", "validate"];
    let bad = check(
        &order,
        &rust_files(&src),
        false,
        |f| {
            let rel = f.strip_prefix(&src).unwrap();
            let parts: Vec<&str> = rel.iter().filter_map(|p| p.to_str()).collect();
            match parts.as_slice() {
                ["lib.rs"] => None,
                [file] => Some(file.trim_end_matches(".rs").to_string()),
                ["biped", file] if biped_parts.contains(&file.trim_end_matches(".rs")) => {
                    Some(file.trim_end_matches(".rs").to_string())
                }
                [folder, _] => Some(folder.to_string()),
                _ => None,
            }
        },
        |f, prefix, path| {
            let in_biped = f.parent().is_some_and(|p| p.ends_with("biped"));
            let named = |p: &[&str]| -> Option<String> {
                match p {
                    ["biped", part, ..] if biped_parts.contains(part) => Some(part.to_string()),
                    [first, ..] => Some(first.to_string()),
                    [] => None,
                }
            };
            match prefix {
                "crate::" => named(path),
                // super:: from biped/x.rs names a sibling or biped itself; from nets/ stays in nets
                _ if in_biped => match path.first() {
                    Some(p) if biped_parts.contains(p) => Some(p.to_string()),
                    _ => Some("biped".into()),
                },
                _ => None,
            }
        },
    );
    assert!(
        bad.is_empty(),
        "references against the kernel layer order:\n{}",
        bad.join("\n")
    );
}

/// The order inside one module folder of src (report/, evolution/, records/): the line of
/// ARCHITECTURE.md that starts with `label`, its file stems lowest first, `mod` for the
/// folder's mod.rs. `crate::<folder>::x`, `super::x` (and, for evolution, the crate-root
/// re-exports `crate::x`) name file x; `super::item` names mod.rs.
fn check_folder(label: &str, crate_src: &str, folder: &str, root_aliases: &[&str]) {
    let order = declared(label);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(crate_src)
        .join(folder);
    let files: Vec<PathBuf> = rust_files(&dir)
        .into_iter()
        .filter(|f| f.parent() == Some(dir.as_path()))
        .collect();
    let known = |m: &str| order.iter().any(|o| o == m);
    let bad = check(
        &order,
        &files,
        true,
        |f| Some(f.file_stem()?.to_str()?.to_string()),
        |_, prefix, path| match (prefix, path) {
            ("crate::", [top, m, ..]) if *top == folder && known(m) => Some(m.to_string()),
            ("crate::", [top, ..]) if *top == folder => Some("mod".into()),
            ("crate::", [m, ..]) if root_aliases.contains(m) => Some(m.to_string()),
            ("super::", [m, ..]) if known(m) => Some(m.to_string()),
            ("super::", [_, ..]) => Some("mod".into()),
            _ => None,
        },
    );
    assert!(
        bad.is_empty(),
        "references against the order inside {crate_src}/{folder}:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_report_files_use_only_lower_files() {
    check_folder("Report layer order:", "src", "report", &[]);
}

#[test]
fn the_evolution_files_use_only_lower_files() {
    let aliases = [
        "ga", "engine", "evaluate", "pipeline", "run", "study", "trial",
    ];
    check_folder("Evolution layer order:", "core/src", "evolution", &aliases);
}

#[test]
fn the_records_files_use_only_lower_files() {
    check_folder("Records layer order:", "core/src", "records", &[]);
}

/// Every name is imported from where it is defined: no glob import of the crate's own
/// modules (`use super::*` hides which file a name comes from and lets files import each
/// other in a circle the order above cannot see) and no re-export that keeps an old address,
/// outside `#[cfg(test)]` modules and the three crate roots.
#[test]
fn names_are_imported_from_their_definitions() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut bad = Vec::new();
    for dir in ["src", "core/src", "kernels/src"] {
        for f in rust_files(&root.join(dir)) {
            let text = std::fs::read_to_string(&f).unwrap();
            let before_tests = code(text.split("#[cfg(test)]").next().unwrap_or(""));
            let is_root = f.ends_with("src/lib.rs");
            for line in before_tests.lines().map(str::trim) {
                let own_glob = (line.starts_with("use super::") || line.starts_with("use crate::"))
                    && line.ends_with("::*;");
                let forwarding = line.starts_with("pub use ") && !is_root;
                if own_glob || forwarding {
                    bad.push(format!(
                        "{}: {line}",
                        f.strip_prefix(root).unwrap().display()
                    ));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "glob imports or forwarding re-exports:\n{}",
        bad.join("\n")
    );
}

/// The core's public surface is what something outside it uses: every `pub` function,
/// constant and static of core/src (outside `#[cfg(test)]` modules and the crate root) is
/// named in the crate above it, the Python module, the tests or the benches; the rest is
/// `pub(crate)`, so that the compiler names what nothing reads. (Types stay public where a
/// public signature names them, which the compiler's `private_interfaces` lint holds. By
/// name: a word used anywhere outside keeps an item public, so this test can only miss an
/// item, never refuse one that is used.)
#[test]
fn the_cores_public_items_are_used_outside_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let outside: String = ["src", "python/src", "tests", "benches"]
        .iter()
        .flat_map(|d| rust_files(&root.join(d)))
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect::<Vec<_>>()
        .join("\n");
    let used = |name: &str| {
        outside.match_indices(name).any(|(i, _)| {
            let before = outside[..i].chars().last();
            let after = outside[i + name.len()..].chars().next();
            let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
            !word(before) && !word(after)
        })
    };
    let mut unused = Vec::new();
    for f in rust_files(&root.join("core/src")) {
        if f.ends_with("core/src/lib.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let before_tests = text.split("#[cfg(test)]").next().unwrap_or("");
        for line in before_tests.lines() {
            let Some(rest) = line.trim_start().strip_prefix("pub ") else {
                continue;
            };
            let mut words = rest.split(|c: char| !(c.is_alphanumeric() || c == '_'));
            let kind = words.next().unwrap_or("");
            if !["fn", "const", "static"].contains(&kind) {
                continue;
            }
            let name = words.find(|w| !w.is_empty()).unwrap_or("");
            if !used(name) {
                unused.push(format!(
                    "{}: {kind} {name}",
                    f.strip_prefix(root).unwrap().display()
                ));
            }
        }
    }
    assert!(
        unused.is_empty(),
        "public items of the core that nothing outside it names (make them pub(crate)):\n{}",
        unused.join("\n")
    );
}
