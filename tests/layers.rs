//! Dependencies run one way. Each top-level module of `src/` has a layer;
//! a module may use only modules of lower layers (and itself). Checked by
//! reading every `crate::NAME` a source file names outside comments, so a
//! new upward dependency fails here with the file that makes it.

use std::path::Path;

/// The layers, bottom first; modules on one line are peers that do not
/// use each other.
const LAYERS: &[&[&str]] = &[
    &["units", "source", "limit", "interrupt"],
    &["potentials", "diagnostics"],
    &["syntax"],
    &["model"],
    &["provenance"],
    &["neural"],
    &["engine"],
    &["io", "cluster"],
    &["experiment"],
    &["figures", "runner", "interop"],
    &["cli"],
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src is readable") {
        let p = e.expect("a directory entry").path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_uses_one_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut wrong = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(&src).expect("under src");
        let first = rel.components().next().expect("a path");
        let module = first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let own = layer(&module)
            .unwrap_or_else(|| panic!("src/{module} has no layer in tests/layers.rs"));
        let text = std::fs::read_to_string(f).expect("readable");
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for (at, _) in code.match_indices("crate::") {
                let name: String = code[at + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if name == module || name.is_empty() {
                    continue;
                }
                let theirs = layer(&name).unwrap_or_else(|| panic!("crate::{name} has no layer"));
                if theirs >= own {
                    wrong.push(format!(
                        "src/{}:{}: {module} uses crate::{name}",
                        rel.display(),
                        n + 1
                    ));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "dependencies that run up or sideways:\n{}",
        wrong.join("\n")
    );
}
