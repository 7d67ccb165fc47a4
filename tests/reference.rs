//! The language reference (`grammar/README.md`) lists, for every registered
//! potential, the table the registry gives: its keyword, formula and keys.
//! Each table stands between `<!-- registry:KIND -->` and
//! `<!-- /registry:KIND -->`; `DMP_BLESS=1 cargo test --test reference`
//! rewrites them from the registry, to be reviewed in the diff.

use dmp::potentials::reference::tables;

#[test]
fn the_reference_lists_every_registered_potential_with_its_keys() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/README.md");
    let text = std::fs::read_to_string(path).expect("grammar/README.md");
    let mut out = text.clone();
    for (kind, table) in tables() {
        let open = format!("<!-- registry:{kind} -->\n");
        let close = format!("<!-- /registry:{kind} -->");
        let a = out
            .find(&open)
            .unwrap_or_else(|| panic!("no `{}` in the reference", open.trim()))
            + open.len();
        let b = a + out[a..]
            .find(&close)
            .unwrap_or_else(|| panic!("no `{close}` in the reference"));
        out.replace_range(a..b, &table);
    }
    if std::env::var_os("DMP_BLESS").is_some() {
        std::fs::write(path, &out).expect("write grammar/README.md");
    } else {
        assert!(
            out == text,
            "grammar/README.md's registry tables differ from the registry; \
             run `DMP_BLESS=1 cargo test --test reference` and review the diff"
        );
    }
}
