//! The house rules the code keeps (issue #10): no import circles between the core's modules —
//! neither between files nor between the pipeline's top-level stages — and no source file over
//! 600 lines outside tests.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src");

/// Every non-test source file as its module path (`rig::humanoid`; `""` for lib.rs) and text
/// up to its test module.
fn modules() -> BTreeMap<String, String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("src is readable").flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(Path::new(SRC), &mut files);
    let mut out = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(SRC).unwrap().with_extension("");
        let rel = rel.to_string_lossy().replace('\\', "/");
        if rel.ends_with("_tests") {
            continue;
        }
        let module = rel.trim_end_matches("/mod").trim_end_matches("lib").trim_end_matches('/').replace('/', "::");
        let text = std::fs::read_to_string(&f).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("").to_string();
        out.insert(module, code);
    }
    out
}

/// The modules `code` (in `module`) names through `crate::` or `super::` paths: the longest
/// prefix of each path that is a module, leaving out the module's own ancestors.
fn uses(module: &str, code: &str, known: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes = code.as_bytes();
    for start in ["crate::", "super::"] {
        for (at, _) in code.match_indices(start) {
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
                continue;
            }
            let path: String =
                code[at..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':').collect();
            let mut parts: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
            let mut base: Vec<&str> = if module.is_empty() { vec![] } else { module.split("::").collect() };
            if parts[0] == "crate" {
                base.clear();
                parts.remove(0);
            } else {
                while parts.first() == Some(&"super") {
                    base.pop();
                    parts.remove(0);
                }
            }
            let full: Vec<&str> = base.into_iter().chain(parts).collect();
            let target = (1..=full.len()).rev().map(|k| full[..k].join("::")).find(|m| known.contains(m));
            if let Some(t) = target {
                if t != module && !module.starts_with(&format!("{t}::")) {
                    out.insert(t);
                }
            }
        }
    }
    out
}

/// A circle in `graph`, if there is one (depth-first search for a back edge).
fn circle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        v: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        path.push(v.to_string());
        for w in g.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => return Some(path[path.iter().position(|x| x == w).unwrap()..].to_vec()),
                0 => {
                    if let Some(c) = visit(w, g, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    graph.keys().find_map(|v| if state.contains_key(v) { None } else { visit(v, graph, &mut state, &mut Vec::new()) })
}

#[test]
fn the_core_has_no_import_circles_between_files_or_stages() {
    let mods = modules();
    let known: BTreeSet<String> = mods.keys().filter(|m| !m.is_empty()).cloned().collect();
    let files: BTreeMap<String, BTreeSet<String>> =
        mods.iter().map(|(m, code)| (m.clone(), uses(m, code, &known))).collect();
    assert!(files.get("rig::tree").is_some_and(|u| u.contains("rig::links")), "the reader sees imports: {files:?}");
    let two: BTreeMap<String, BTreeSet<String>> =
        [("a", "b"), ("b", "a")].iter().map(|(x, y)| (x.to_string(), BTreeSet::from([y.to_string()]))).collect();
    assert_eq!(circle(&two), Some(vec!["a".to_string(), "b".to_string()]), "the search finds a circle");
    assert_eq!(circle(&files), None, "a circle between files");
    let top = |m: &str| m.split("::").next().unwrap_or("").to_string();
    let mut stages: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, used) in &files {
        let e = stages.entry(top(m)).or_default();
        e.extend(used.iter().map(|u| top(u)).filter(|u| *u != top(m)));
    }
    assert!(stages["scene"].contains("motion"), "{stages:?}");
    assert_eq!(circle(&stages), None, "a circle between the core's top-level modules");
}

#[test]
fn no_source_file_is_over_600_lines_outside_its_tests() {
    let long: Vec<(String, usize)> =
        modules().into_iter().map(|(m, code)| (m, code.lines().count())).filter(|(_, n)| *n > 600).collect();
    assert!(long.is_empty(), "{long:?}");
}
