//! The shape of the source tree: no two files or folders of `src/` import each other (at any
//! depth), and the library needs none of the command line's or the panel's crates.
//!
//! The imports are read from the source text: every `crate::a::b` path (in `use` trees and
//! inline), `super::` paths, and `use` of child modules, resolved to the longest module path
//! that exists. Two modules "import each other" when each uses the other or anything inside
//! it; siblings are compared at every folder level (files `a.rs`/`b.rs`, folders `a/`/`b/`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`geometry::centerline::nearest`) → its source text.
fn modules() -> BTreeMap<String, (String, bool)> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, (String, bool)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(root).unwrap().with_extension("");
                let mut parts: Vec<String> = rel
                    .iter()
                    .map(|s| s.to_string_lossy().into_owned())
                    .collect();
                // `main.rs` (the binary's root) keeps its name: `lib.rs` is the library's.
                let is_mod = matches!(parts.last().map(String::as_str), Some("mod" | "lib"));
                if is_mod {
                    parts.pop();
                }
                out.insert(
                    parts.join("::"),
                    (std::fs::read_to_string(&p).unwrap(), is_mod),
                );
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    walk(&root, &root, &mut out);
    out
}

/// The source without comments and string literals (so docs and messages do not count).
fn code_only(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let b = src.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && b.get(i + 2) == Some(&b'\'') {
            i += 3;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// Every path a `use` tree names, as segments (`use a::{b, c::d}` → `a::b`, `a::c::d`).
fn use_paths(tree: &str) -> Vec<Vec<String>> {
    fn expand(prefix: Vec<String>, body: &str, out: &mut Vec<Vec<String>>) {
        let (mut depth, mut cur, mut items) = (0, String::new(), Vec::new());
        for ch in body.chars() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    items.push(std::mem::take(&mut cur));
                    continue;
                }
                _ => {}
            }
            cur.push(ch);
        }
        items.push(cur);
        for it in items {
            let it = it.trim();
            if it.is_empty() {
                continue;
            }
            if let Some(open) = it.find('{') {
                let head = it[..open].trim_end_matches("::");
                let mut p = prefix.clone();
                p.extend(
                    head.split("::")
                        .filter(|s| !s.is_empty())
                        .map(str::to_string),
                );
                expand(p, &it[open + 1..it.len() - 1], out);
            } else {
                let it = it.split(" as ").next().unwrap().trim();
                let mut p = prefix.clone();
                p.extend(
                    it.split("::")
                        .map(str::trim)
                        .filter(|s| !s.is_empty() && *s != "self")
                        .map(str::to_string),
                );
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    expand(Vec::new(), tree, &mut out);
    out
}

/// Module → the modules it uses (not counting its own ancestors and itself).
fn edges() -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules();
    let resolve = |segs: &[String]| -> Option<String> {
        (1..=segs.len())
            .rev()
            .map(|k| segs[..k].join("::"))
            .find(|c| mods.contains_key(c))
    };
    let mut out = BTreeMap::new();
    for (name, (src, is_mod)) in &mods {
        let here: Vec<String> = if name.is_empty() {
            Vec::new()
        } else {
            name.split("::").map(str::to_string).collect()
        };
        // `super` of a file is its folder's parent module; of a mod.rs, its own parent.
        let parent: Vec<String> = here[..here.len().saturating_sub(1)].to_vec();
        let code = code_only(src);
        let mut used = BTreeSet::new();
        let mut add = |segs: Vec<String>| {
            if let Some(m) = resolve(&segs) {
                used.insert(m);
            }
        };
        let mut rest = code.as_str();
        while let Some(k) = rest.find("use ") {
            let before = rest[..k].chars().last();
            rest = &rest[k + 4..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let Some(end) = rest.find(';') else { break };
            for p in use_paths(&rest[..end]) {
                match p.first().map(String::as_str) {
                    Some("crate") => add(p[1..].to_vec()),
                    Some("super") => {
                        let mut base = parent.clone();
                        let mut q = &p[1..];
                        while q.first().is_some_and(|s| s == "super") {
                            base.pop();
                            q = &q[1..];
                        }
                        base.extend(q.iter().cloned());
                        add(base);
                    }
                    Some(_) if *is_mod => {
                        let mut c = here.clone();
                        c.extend(p.iter().cloned());
                        add(c);
                    }
                    _ => {}
                }
            }
        }
        for (marker, base) in [("crate::", Vec::new()), ("super::", parent.clone())] {
            let mut rest = code.as_str();
            while let Some(k) = rest.find(marker) {
                rest = &rest[k + marker.len()..];
                let path: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                    .collect();
                let mut segs = base.clone();
                segs.extend(
                    path.split("::")
                        .filter(|s| !s.is_empty())
                        .map(str::to_string),
                );
                add(segs);
            }
        }
        used.retain(|u| u != name && !name.starts_with(&format!("{u}::")) && !u.is_empty());
        out.insert(name.clone(), used);
    }
    out
}

#[test]
fn no_two_files_or_folders_import_each_other() {
    let e = edges();
    let depth = e.keys().map(|k| k.split("::").count()).max().unwrap_or(1);
    let mut pairs = Vec::new();
    for d in 1..=depth {
        // Folder (or file) at depth d → the sibling folders (or files) it uses.
        let group = |m: &str| -> Option<String> {
            let s: Vec<&str> = m.split("::").collect();
            (s.len() >= d).then(|| s[..d].join("::"))
        };
        let mut uses: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
        for (a, bs) in &e {
            for b in bs {
                let (Some(ga), Some(gb)) = (group(a), group(b)) else {
                    continue;
                };
                let parent = |g: &str| g.rsplit_once("::").map(|x| x.0.to_string());
                if ga != gb && parent(&ga) == parent(&gb) {
                    uses.entry(ga)
                        .or_default()
                        .entry(gb)
                        .or_insert(format!("{a} → {b}"));
                }
            }
        }
        for (a, bs) in &uses {
            for (b, why) in bs {
                if a < b
                    && let Some(back) = uses.get(b).and_then(|m| m.get(a))
                {
                    pairs.push(format!("{a} ↔ {b} ({why}; {back})"));
                }
            }
        }
    }
    assert!(pairs.is_empty(), "mutual imports:\n{}", pairs.join("\n"));
}

#[test]
fn the_library_needs_none_of_the_command_lines_or_the_panels_crates() {
    // The crates only the binary (feature `cli`) or the window (feature `teleop`) may use.
    let cli = ["clap::", "anyhow::", "indicatif::", "ctrlc::"];
    let gui = ["eframe::", "egui::", "egui_plot::"];
    for (name, (src, _)) in modules() {
        let code = code_only(&src);
        let binary = name == "main" || name.starts_with("cli");
        let window = name == "teleop::app" || name == "teleop::draw";
        for c in cli {
            assert!(binary || !code.contains(c), "{name} uses {c}");
        }
        for c in gui {
            assert!(window || !code.contains(c), "{name} uses {c}");
        }
    }
    // Each of them is an optional dependency, switched on by its feature only.
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    for dep in [
        "clap",
        "anyhow",
        "indicatif",
        "ctrlc",
        "eframe",
        "egui_plot",
    ] {
        let line = manifest
            .lines()
            .find(|l| l.starts_with(&format!("{dep} = ")))
            .unwrap_or_else(|| panic!("{dep} is not a dependency"));
        assert!(line.contains("optional = true"), "{line}");
    }
    let python =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/python/Cargo.toml")).unwrap();
    assert!(
        python.contains("default-features = false"),
        "the extension links the bare library"
    );
}
