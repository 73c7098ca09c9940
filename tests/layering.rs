//! The layers of moit-core (docs/architecture.md): each module imports only modules on
//! its own floor or below, and no two files import each other round a cycle. The table
//! in docs/architecture.md is the data; a fixture crate with a deliberately wrong import
//! shows the check fails when it should.
//!
//! The scan reads `use crate::…` / `use super::…` lines and inline `crate::…` paths with
//! comments and `#[cfg(test)] mod tests { … }` blocks removed (tests may use anything),
//! and resolves each path to the file that defines its module (a path that names an item
//! resolves to the deepest module file it reaches).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One import of a file: the line it is on and the module path it names.
struct Import {
    line: usize,
    module: Vec<String>,
}

/// A crate's source files: relative path (`sim/step.rs`) to text.
struct Crate {
    files: BTreeMap<String, String>,
}

impl Crate {
    fn read(src: &Path) -> Crate {
        let mut files = BTreeMap::new();
        let mut stack = vec![src.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let rel = path
                        .strip_prefix(src)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/");
                    files.insert(rel, std::fs::read_to_string(&path).unwrap());
                }
            }
        }
        Crate { files }
    }

    /// The module path of a file: `sim/step.rs` -> [sim, step]; `models/mod.rs` -> [models].
    fn module_of(file: &str) -> Vec<String> {
        let mut parts: Vec<String> = file
            .trim_end_matches(".rs")
            .split('/')
            .map(String::from)
            .collect();
        if matches!(
            parts.last().map(String::as_str),
            Some("mod" | "lib" | "main")
        ) {
            parts.pop();
        }
        parts
    }

    /// The file that defines the deepest module of `path` that has one.
    fn file_of(&self, path: &[String]) -> Option<String> {
        (1..=path.len()).rev().find_map(|k| {
            let base = path[..k].join("/");
            [format!("{base}.rs"), format!("{base}/mod.rs")]
                .into_iter()
                .find(|c| self.files.contains_key(c))
        })
    }
}

/// The text with `//` comments blanked and everything from a `#[cfg(test)] mod … {` on
/// dropped (test modules sit at the end of their files), lines kept in place.
fn strip(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let trimmed = line.trim();
        if trimmed == "#[cfg(test)]"
            && lines.peek().is_some_and(|next| {
                let n = next.trim_start();
                n.starts_with("mod ") && n.ends_with('{')
            })
        {
            break;
        }
        let code = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// Expand a use tree `a::{b, c::{d}}` into its paths.
fn expand(prefix: &[String], body: &str, out: &mut Vec<Vec<String>>) {
    let mut parts = Vec::new();
    let (mut depth, mut cur) = (0i32, String::new());
    for ch in body.chars() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if ch == ',' && depth == 0 {
            parts.push(std::mem::take(&mut cur));
        } else {
            cur.push(ch);
        }
    }
    parts.push(cur);
    for part in parts {
        let part = part.trim();
        if part.is_empty() {
            continue;
        }
        if let (Some(open), true) = (part.find("::{"), part.ends_with('}')) {
            let mut p = prefix.to_vec();
            p.extend(
                part[..open]
                    .split("::")
                    .filter(|s| !s.is_empty())
                    .map(String::from),
            );
            expand(&p, &part[open + 3..part.len() - 1], out);
        } else {
            let name = part.split(" as ").next().unwrap_or(part);
            let mut p = prefix.to_vec();
            p.extend(
                name.split("::")
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(String::from),
            );
            out.push(p);
        }
    }
}

/// Every `use crate|super|self::…;` and inline `crate::…` path of a file, with its line.
fn imports(file: &str, text: &str) -> Vec<Import> {
    let here = Crate::module_of(file);
    let is_mod_file = file.ends_with("mod.rs") || file == "lib.rs";
    let text = strip(text);
    let line_at = |offset: usize| text[..offset].matches('\n').count() + 1;
    let mut found: Vec<(usize, Vec<String>)> = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find("use ") {
        let start = from + i;
        from = start + 4;
        let before_ok = start == 0
            || !text.as_bytes()[start - 1].is_ascii_alphanumeric()
                && text.as_bytes()[start - 1] != b'_';
        let rest = &text[start + 4..];
        let rest_trim = rest.trim_start();
        if !before_ok
            || !["crate::", "super::", "self::"]
                .iter()
                .any(|p| rest_trim.starts_with(p))
        {
            continue;
        }
        let Some(end) = rest.find(';') else { continue };
        let mut paths = Vec::new();
        expand(&[], &rest[..end], &mut paths);
        found.extend(paths.into_iter().map(|p| (line_at(start), p)));
    }
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(i) = text[from..].find("crate::") {
        let start = from + i;
        from = start + 7;
        if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_') {
            continue;
        }
        let path: String = text[start..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let parts: Vec<String> = path
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        found.push((line_at(start), parts));
    }
    // A `use crate::a::B;` is seen by both scans: keep each (line, path) once.
    found.sort();
    found.dedup();
    found
        .into_iter()
        .filter_map(|(line, path)| {
            let module = match path.first().map(String::as_str) {
                Some("crate") => path[1..].to_vec(),
                Some("super" | "self") => {
                    let mut base = if is_mod_file {
                        here.clone()
                    } else {
                        here[..here.len().saturating_sub(1)].to_vec()
                    };
                    let mut k = 0;
                    while k < path.len() && matches!(path[k].as_str(), "super" | "self") {
                        if path[k] == "super" {
                            base.pop();
                        }
                        k += 1;
                    }
                    base.extend(path[k..].iter().cloned());
                    base
                }
                _ => return None,
            };
            Some(Import { line, module })
        })
        .collect()
}

/// The floors of docs/architecture.md's table: module name -> floor (1 = lowest). Rows
/// look like `| 3 | `sim` `compose` | … |`.
fn floors(markdown: &str) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for line in markdown.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 4 {
            continue;
        }
        let Ok(floor) = cells[1].parse::<usize>() else {
            continue;
        };
        for name in cells[2].split('`').skip(1).step_by(2) {
            out.insert(name.trim_end_matches('/').to_string(), floor);
        }
    }
    out
}

/// Every import from a lower floor to a higher one, as `file:line: …`, and every file a
/// floor table does not place.
fn layering_violations(krate: &Crate, floors: &BTreeMap<String, usize>) -> Vec<String> {
    let mut out = Vec::new();
    for (file, text) in &krate.files {
        let module = Crate::module_of(file);
        if module.last().is_some_and(|m| m == "tests") {
            continue; // a `#[cfg(test)] mod tests;` file: tests may use anything
        }
        let Some(top) = module.first() else { continue }; // lib.rs: the root may name all
        let Some(&floor) = floors.get(top) else {
            out.push(format!(
                "{file}: module `{top}` is on no floor of the table"
            ));
            continue;
        };
        for import in imports(file, text) {
            let Some(target) = import.module.first() else {
                continue;
            };
            if let Some(&to) = floors.get(target)
                && to > floor
            {
                out.push(format!(
                    "{file}:{}: `{top}` (floor {floor}) imports `{}` (floor {to})",
                    import.line,
                    import.module.join("::")
                ));
            }
        }
    }
    out
}

/// The file-level import cycles (Tarjan's strongly connected components), each as its
/// sorted file list.
fn file_cycles(krate: &Crate) -> Vec<Vec<String>> {
    let names: Vec<&String> = krate.files.keys().collect();
    let index_of: BTreeMap<&String, usize> =
        names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let edges: Vec<BTreeSet<usize>> = names
        .iter()
        .map(|file| {
            if Crate::module_of(file).last().is_some_and(|m| m == "tests") {
                return BTreeSet::new();
            }
            imports(file, &krate.files[*file])
                .into_iter()
                .filter_map(|i| krate.file_of(&i.module))
                .filter(|f| f != *file && f != "lib.rs")
                .map(|f| index_of[&f])
                .collect()
        })
        .collect();
    Tarjan::new(&edges)
        .run()
        .into_iter()
        .filter(|c| c.len() > 1)
        .map(|c| {
            let mut files: Vec<String> = c.into_iter().map(|i| names[i].clone()).collect();
            files.sort();
            files
        })
        .collect()
}

/// Tarjan's algorithm, iterative enough for a crate's few hundred files.
struct Tarjan<'a> {
    edges: &'a [BTreeSet<usize>],
    index: Vec<Option<usize>>,
    low: Vec<usize>,
    stack: Vec<usize>,
    on_stack: Vec<bool>,
    next: usize,
    components: Vec<Vec<usize>>,
}

impl<'a> Tarjan<'a> {
    fn new(edges: &'a [BTreeSet<usize>]) -> Self {
        let n = edges.len();
        Tarjan {
            edges,
            index: vec![None; n],
            low: vec![0; n],
            stack: vec![],
            on_stack: vec![false; n],
            next: 0,
            components: vec![],
        }
    }
    fn run(mut self) -> Vec<Vec<usize>> {
        for v in 0..self.edges.len() {
            if self.index[v].is_none() {
                self.visit(v);
            }
        }
        self.components
    }
    fn visit(&mut self, v: usize) {
        self.index[v] = Some(self.next);
        self.low[v] = self.next;
        self.next += 1;
        self.stack.push(v);
        self.on_stack[v] = true;
        for &w in self.edges[v].iter() {
            match self.index[w] {
                None => {
                    self.visit(w);
                    self.low[v] = self.low[v].min(self.low[w]);
                }
                Some(iw) if self.on_stack[w] => self.low[v] = self.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(self.low[v]) == self.index[v] {
            let mut component = Vec::new();
            while let Some(w) = self.stack.pop() {
                self.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            self.components.push(component);
        }
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn moit_core_imports_only_its_own_floor_and_below() {
    let table = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    let floors = floors(&table);
    assert!(floors.len() >= 20, "the floor table lost rows: {floors:?}");
    let krate = Crate::read(&root().join("crates/moit-core/src"));
    let bad = layering_violations(&krate, &floors);
    assert!(
        bad.is_empty(),
        "imports against the floors of docs/architecture.md:\n{}",
        bad.join("\n")
    );
}

#[test]
fn moit_core_has_no_file_level_import_cycle() {
    let krate = Crate::read(&root().join("crates/moit-core/src"));
    let cycles = file_cycles(&krate);
    assert!(cycles.is_empty(), "import cycles: {cycles:?}");
}

/// The check on a fixture crate whose lowest floor imports a higher one, and whose two
/// files import each other: it must name the file and line (each import once), and find
/// the cycle; a test module's file (`tests.rs`) is not checked.
#[test]
fn the_checks_fail_on_a_wrong_way_import() {
    let krate = Crate::read(&root().join("tests/fixtures/layering/src"));
    let floors = floors(
        "| floor | modules |  |\n|---|---|---|\n| 2 | `high` | up |\n| 1 | `low` `other` | down |\n",
    );
    let bad = layering_violations(&krate, &floors);
    assert_eq!(
        bad,
        [
            "low.rs:5: `low` (floor 1) imports `high::Up` (floor 2)",
            "low.rs:9: `low` (floor 1) imports `high::lift` (floor 2)"
        ],
        "{bad:?}"
    );
    let cycles = file_cycles(&krate);
    assert_eq!(cycles, [vec!["high.rs".to_string(), "low.rs".to_string()]]);
    // Comments and test modules are not imports; neither is an import within a floor.
    assert!(
        !bad.iter()
            .any(|b| b.contains("other") || b.contains("Down"))
    );
}
