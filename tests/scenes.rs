//! Every shipped scene is valid, and the sorter's model is the device the
//! paper describes.

use dmp::model::{self, BondStyle, FixStyle, Model, PairStyle, Realization, SceneSource};
use dmp::potentials::{angle::Angle, fixes::Fix, pair::Pair};

fn load(path: &str) -> SceneSource {
    match model::load(std::path::Path::new(path)) {
        Ok(s) => s,
        Err(model::LoadError::Invalid(src, d)) => {
            panic!("{path}:\n{}", src.sources.render(&d, false))
        }
        Err(model::LoadError::Io(p, e)) => panic!("{}: {e}", p.display()),
    }
}

fn build(src: &SceneSource, r: &Realization) -> Model {
    src.build(r)
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn run(i: u64) -> Realization {
    Realization {
        seed: None,
        run_index: Some(i),
        population: None,
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn every_shipped_scene_builds_nominally_and_for_sampled_runs() {
    let mut n = 0;
    for entry in std::fs::read_dir("scenes").unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "dmp") {
            let src = load(p.to_str().unwrap());
            let m = build(&src, &Realization::default());
            assert!(!m.particles.is_empty(), "{} has no particles", p.display());
            for i in 0..3 {
                build(&src, &run(i));
            }
            n += 1;
        }
    }
    assert!(n >= 5, "expected at least 5 shipped scenes, found {n}");
}

fn count(m: &Model, ty: &str) -> usize {
    let t = m.types.iter().position(|t| t.name == ty).unwrap() as u32;
    m.particles.kind.iter().filter(|&&k| k == t).count()
}

fn group<'a>(m: &'a Model, path: &str) -> &'a [u32] {
    &m.groups
        .iter()
        .find(|g| g.path == path)
        .unwrap_or_else(|| panic!("no group {path}"))
        .members
}

fn param(m: &Model, name: &str) -> f64 {
    m.parameters.iter().find(|p| p.name == name).unwrap().value[0]
}

#[test]
fn sorter_has_the_papers_particles_and_cilia() {
    let m = build(&load("scenes/sorter_case1.dmp"), &Realization::default());
    // Paper: 776 / 154 / 44 / 47 / 48; the scene states why roots and gates differ.
    assert_eq!(count(&m, "wall"), 819);
    assert_eq!(count(&m, "cilium"), 154);
    assert_eq!(count(&m, "membrane"), 44);
    assert_eq!(count(&m, "root"), 11);
    assert_eq!(count(&m, "gate"), 30);
    assert!(m.types.iter().find(|t| t.name == "wall").unwrap().frozen);

    // 6 cilia up, 5 down, 20 um apart along each wall, roots 2 um off the wall.
    let root = |path: &str| {
        let g = group(&m, path);
        assert_eq!(g.len(), 1, "{path} is one particle");
        m.particles.position[g[0] as usize]
    };
    let tip = |path: &str| {
        let g = group(&m, path);
        assert_eq!(g.len(), 14, "{path} has 14 particles");
        m.particles.position[*g.last().unwrap() as usize]
    };
    for i in 0..6 {
        let r = root(&format!("cilia.up[{i}].root"));
        assert!(
            close(r[0], 20e-6 + 20e-6 * i as f64) && close(r[1], 48e-6),
            "up[{i}] root at {r:?}"
        );
        let t = tip(&format!("cilia.up[{i}].stem"));
        assert!(
            close(t[0], r[0]) && close(t[1], 20e-6),
            "up[{i}] hangs down to y = 20 um: {t:?}"
        );
    }
    for i in 0..5 {
        let r = root(&format!("cilia.down[{i}].root"));
        assert!(
            close(r[0], 30e-6 + 20e-6 * i as f64) && close(r[1], 2e-6),
            "down[{i}] root at {r:?}"
        );
        let t = tip(&format!("cilia.down[{i}].stem"));
        assert!(close(t[1], 30e-6), "down[{i}] rises to y = 30 um: {t:?}");
    }
    assert!(m.groups.iter().all(|g| g.path != "cilia.up[6]"));

    // Parameter values, in SI.
    assert!(close(param(&m, "cilium_k"), 2.5e-14));
    assert!(close(param(&m, "k_cell"), 2e-15));
    assert!(close(param(&m, "d_cell"), 30e-6));
    assert!(close(m.scene.timestep, 2e-5));
    let tethers: Vec<f64> = m
        .fixes
        .iter()
        .filter_map(|f| match f.style {
            FixStyle::Body(Fix::Tether(t)) => Some(t.k),
            _ => None,
        })
        .collect();
    // The 11 cilium roots (eq. 4) and the latches of the two gates.
    assert_eq!(tethers.len(), 13);
    assert!(tethers.iter().all(|&k| close(k, 0.01)));
    match m.pairs[0].style {
        PairStyle::Central(Pair::Soft(s)) => assert!(close(s.a, 5e-15) && close(s.rc, 2e-6)),
        other => panic!("expected the soft repulsion, found {other:?}"),
    }
    // Every cilium angle has the paper's stiffness and a straight rest angle.
    let clamp: Vec<_> = m
        .angles
        .iter()
        .filter(|a| {
            m.interactions[a.interaction as usize]
                .name
                .ends_with(".clamp")
        })
        .collect();
    assert_eq!(clamp.len(), 11 * 14);
    assert!(clamp
        .iter()
        .all(|a| matches!(a.potential, Angle::Harmonic(h)
            if close(h.k, 2.5e-14) && close(h.theta0, std::f64::consts::PI))));
    // Bonds are rigid, and the cilium ones are 2 um.
    assert!(m
        .bonds
        .iter()
        .all(|b| matches!(b.style, BondStyle::Rigid { .. })));

    // 11 roots × 15 frames feed the 165-3-1 network; the hinges are switchable.
    let s = m.sensors.iter().find(|s| s.name == "fingerprint").unwrap();
    assert_eq!((s.channels, s.frames, s.size()), (11, Some(15), Some(165)));
    assert_eq!(m.networks[0].shape(), "165-3-1");
    let hinges: Vec<&str> = m
        .switches
        .iter()
        .flat_map(|w| {
            w.targets
                .iter()
                .map(|&t| m.interactions[t as usize].name.as_str())
        })
        .collect();
    assert_eq!(
        hinges,
        [
            "gates.upper.hinge",
            "gates.upper.latch",
            "gates.lower.hinge",
            "gates.lower.latch"
        ]
    );
    let e = &m.experiments[0];
    assert_eq!((e.runs, e.train, e.validate), (300, 150, 150));
}

#[test]
fn sorter_runs_sample_their_parameters_reproducibly() {
    let src = load("scenes/sorter_case1.dmp");
    let a = build(&src, &run(4));
    let b = build(&src, &run(4));
    let c = build(&src, &run(5));
    assert_eq!(a, b, "the same run index gives the same model");
    assert_ne!(param(&a, "d_cell"), param(&c, "d_cell"));
    for m in [&a, &c] {
        let d = param(m, "d_cell");
        assert!((27e-6..=33e-6).contains(&d));
        let y = param(m, "y_cell");
        assert!(y >= d / 2.0 + 2e-6 - 1e-12 && y <= 50e-6 - d / 2.0 - 2e-6 + 1e-12);
        // The membrane keeps 44 particles; its bonds follow the diameter.
        let BondStyle::Rigid { r0 } = m
            .bonds
            .iter()
            .find(|b| {
                m.interactions[b.interaction as usize]
                    .name
                    .starts_with("cell.")
            })
            .unwrap()
            .style
        else {
            panic!("membrane bonds are rigid")
        };
        assert!(close(r0, d * (std::f64::consts::PI / 44.0).sin()));
    }
    // A population's overrides apply to its runs.
    let rigid = build(
        &src,
        &Realization {
            seed: None,
            run_index: Some(4),
            population: Some("rigid".into()),
        },
    );
    let k = param(&rigid, "k_cell");
    assert!((18e-15..=22e-15).contains(&k), "rigid k = {k}");
    // Another seed gives other draws.
    let other = build(
        &src,
        &Realization {
            seed: Some(99),
            run_index: Some(4),
            population: None,
        },
    );
    assert_ne!(param(&other, "d_cell"), param(&a, "d_cell"));
}

#[test]
fn set_overrides_a_parameter_with_dimension_checking() {
    let mut src = load("scenes/sorter_case2.dmp");
    src.set_overrides(&[("d_cell".into(), "28 um".into())])
        .unwrap();
    let m = build(&src, &Realization::default());
    assert!(close(param(&m, "d_cell"), 28e-6));
    src.set_overrides(&[("d_cell".into(), "28 s".into())])
        .unwrap();
    let err = src.build(&Realization::default()).unwrap_err();
    assert_eq!(err.len(), 1, "one error, at the override: {err:?}");
    assert_eq!(err[0].code.as_str(), "dmp::unit::mismatch");
    assert_eq!(src.sources.get(err[0].span.file).name, "--set d_cell");
}

#[test]
fn order_of_statements_does_not_matter() {
    // A selection used before it is declared, a switch and a network inside
    // a component found by their local names.
    let text = r#"
scene s {
  dimension 2
  timestep 1 us
  steps 10
}
group early = late
group late = dev.p
type bead { mass 1e-11 kg }
component device() {
  particle p { at (0 um, 0 um); type bead }
  fix tether spring { on p; k 0.01 N/m }
  sensor f { record tether_force; of p; every 1 us; frames 2 }
  network net { layer input { from f }; layer out { size 1 } }
  switch spring off when net.out < 0.5
}
place device() as dev at (1 um, 1 um)
switch dev.spring on when dev.net.out >= 0.5
"#;
    let src = dmp::model::load_str("order.dmp", text)
        .unwrap_or_else(|e| panic!("{}", e.0.sources.render(&e.1, false)));
    let m = build(&src, &Realization::default());
    assert_eq!(group(&m, "early"), group(&m, "dev.p"));
    assert_eq!(m.switches.len(), 2);
    for w in &m.switches {
        assert_eq!(m.interactions[w.targets[0] as usize].name, "dev.spring");
    }
    assert_eq!(m.networks[0].name, "dev.net");
    assert_eq!(m.networks[0].shape(), "2-1");
}

#[test]
fn the_outcome_example_of_the_reference_builds_and_classifies_points() {
    // The `outcome` example of grammar/README.md §17, as written there.
    let doc = std::fs::read_to_string("grammar/README.md").unwrap();
    let start = doc
        .find("scene outcome_demo")
        .expect("the example is there");
    let text = &doc[start..start + doc[start..].find("```").unwrap()];
    let src = model::load_str("outcome_demo.dmp", text)
        .unwrap_or_else(|b| panic!("{}", b.0.sources.render(&b.1, false)));
    let m = build(&src, &Realization::default());
    let o = m.experiments[0].outcome.as_ref().expect("an outcome");
    assert_eq!(m.sensors[o.sensor as usize].name, "centre");
    let name = |p: [f64; 2]| o.classify(&p).map(|r| r.name.as_str());
    assert_eq!(name([5e-6, 1e-6]), Some("soft"));
    assert_eq!(name([-5e-6, -1e-6]), Some("rigid"));
    // Half-open: 0 belongs to the region that begins there.
    assert_eq!(name([0.0, 0.0]), Some("soft"));
    assert_eq!(name([0.0, 2.0]), None);
    assert_eq!(o.regions[1].population, 1);
}

#[test]
fn the_sorter_cases_name_their_chambers() {
    for n in 1..=3 {
        let m = build(
            &load(&format!("scenes/sorter_case{n}.dmp")),
            &Realization::default(),
        );
        let o = m.experiments[0].outcome.as_ref().expect("an outcome");
        let at = |x: f64, y: f64| o.classify(&[x, y]).map(|r| r.name.clone());
        assert_eq!(at(240e-6, 37e-6).as_deref(), Some("soft"), "upper chamber");
        assert_eq!(at(240e-6, 12e-6).as_deref(), Some("rigid"), "lower chamber");
        assert_eq!(at(190e-6, 12e-6), None, "before the gates");
        // Between the gates and the separator's tip the chambers are not
        // yet divided: a cell there is in neither.
        assert_eq!(at(215e-6, 12e-6), None, "in the funnel of the flaps");
    }
}

#[test]
fn every_example_of_the_language_reference_builds() {
    // Each ```dmp block of grammar/README.md, under a minimal scene when it
    // has none (3-D when it places things in z), read as if it were in
    // scenes/ so that imports resolve; a block marked `// error:` shows a
    // diagnostic and must fail instead.
    let doc = std::fs::read_to_string("grammar/README.md").unwrap();
    let mut checked = 0;
    for (k, block) in doc.split("```dmp\n").skip(1).enumerate() {
        let body = &block[..block.find("```").expect("closed block")];
        let mut text = String::new();
        // An import brings its own scene block.
        if !body.lines().any(|l| {
            let l = l.trim_start();
            l.starts_with("scene ") || l.starts_with("import ")
        }) {
            let dim = if body.contains("about (") || body.contains("dimension 3") {
                3
            } else {
                2
            };
            text.push_str(&format!(
                "scene example {{ dimension {dim}; timestep 1 us }}\n"
            ));
        }
        if body.contains("type bead") && !body.contains("type bead {") {
            text.push_str("type bead { mass 1e-10 kg; radius 1 um }\n");
        }
        text.push_str(body);
        let built = model::load_str("scenes/example.dmp", &text)
            .map_err(|b| b.0.sources.render(&b.1, false))
            .and_then(|src| {
                src.build(&Realization::default())
                    .map(|_| ())
                    .map_err(|d| src.sources.render(&d, false))
            });
        match (body.contains("// error:"), built) {
            (false, Err(e)) => panic!("example {k} of the reference fails:\n{body}\n{e}"),
            (true, Ok(())) => panic!("example {k} is marked `// error:` but builds:\n{body}"),
            _ => checked += 1,
        }
    }
    assert!(checked >= 30, "only {checked} examples found");
}
