//! The language reference (`grammar/README.md`) lists, for every registered
//! potential, the table the registry gives: its keyword, formula and keys;
//! and the registered sensor quantities with their units.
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

#[test]
fn every_parameter_example_is_a_quantity_of_its_dimension() {
    // The examples are what the reference and the "add `k 0.2 N/m`" hints
    // show: each must parse and have its parameter's dimension.
    use dmp::potentials::{angle::Angle, bond::Bond, dihedral::Dihedral, pair::Pair, Param};
    let mut params: Vec<(&str, &Param)> = Vec::new();
    for (name, ps) in Bond::REGISTRY
        .iter()
        .map(|e| (e.name, e.params))
        .chain(Angle::REGISTRY.iter().map(|e| (e.name, e.params)))
        .chain(Dihedral::REGISTRY.iter().map(|e| (e.name, e.params)))
        .chain(Pair::REGISTRY.iter().map(|e| (e.name, e.params)))
        .chain([("rigid", dmp::potentials::bond::RIGID_PARAMS)])
    {
        params.extend(ps.iter().map(|p| (name, p)));
    }
    let mut text = String::from("scene s { dimension 2; timestep 1 us; steps 1 }\n");
    for (k, (_, p)) in params.iter().enumerate() {
        text += &format!("param p{k} = {}\n", p.example);
    }
    let src = dmp::model::load_str("examples.dmp", &text)
        .unwrap_or_else(|e| panic!("{}", e.0.sources.render(&e.1, false)));
    let m = src
        .build(&dmp::model::Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    for (k, (name, p)) in params.iter().enumerate() {
        let got = &m.parameters[k];
        assert_eq!(
            got.dimension, p.dimension,
            "{name}: `{}`'s example `{}` has the wrong dimension",
            p.key, p.example
        );
        assert!(
            p.check(got.value[0]).is_none(),
            "{name}: `{}` example out of range",
            p.key
        );
    }
}
