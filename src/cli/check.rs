//! `dmp check`: validate scenes and summarise them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::model::{Distribution, Model, PairStyle, Selection, SwitchTrigger};
use crate::potentials::{Default, Param, Range};
use crate::units::Dimension;

/// Check every file, and unless `untrained` the files of the trained
/// networks it names; exit 2 if any could not be read, else 1 if any has
/// errors, else 0.
pub fn run(files: &[PathBuf], set: &[String], quiet: bool, untrained: bool) -> ExitCode {
    let mut worst = 0u8;
    for f in files {
        let src = match super::load(f, set) {
            Ok(s) => s,
            Err(code) => {
                worst = worst.max(if code == ExitCode::from(2) { 2 } else { 1 });
                continue;
            }
        };
        // The files of trained networks the scene names are part of it.
        let checked = src.nominal().and_then(|m| {
            if untrained {
                return Ok(m);
            }
            crate::io::network::scene_networks(&src, &m, &[]).map(|_| m)
        });
        match checked {
            Ok(m) => {
                if !quiet {
                    print!("{}", summary(&f.display().to_string(), &m));
                }
            }
            Err(diags) => {
                super::report(&src, &diags);
                worst = worst.max(1);
            }
        }
    }
    ExitCode::from(worst)
}

/// `dmp check --json`: one JSON document on standard output, the same exit
/// codes as [`run`].
pub fn json(files: &[PathBuf], set: &[String], untrained: bool) -> ExitCode {
    use serde_json::{json, Value};
    let mut worst = 0u8;
    let mut out = Vec::new();
    let diagnostics = |src: &crate::model::SceneSource,
                       diags: &[crate::diagnostics::Diagnostic]| {
        diags
            .iter()
            .map(|d| {
                let (line, column) = src.sources.line_col(d.span.file, d.span.start);
                json!({
                    "code": d.code.as_str(),
                    "message": d.message,
                    "file": src.sources.get(d.span.file).name,
                    "line": line,
                    "column": column,
                    "label": d.label,
                    "help": d.help,
                })
            })
            .collect::<Vec<Value>>()
    };
    for f in files {
        let file = f.display().to_string();
        let src = match super::try_load(f, set) {
            Ok(s) => s,
            Err(super::Unloaded::Usage(why)) => {
                worst = 2;
                out.push(json!({ "file": file, "status": "unreadable", "error": why }));
                continue;
            }
            Err(super::Unloaded::Invalid(src, diags)) => {
                worst = worst.max(1);
                out.push(json!({ "file": file, "status": "errors", "diagnostics": diagnostics(&src, &diags) }));
                continue;
            }
        };
        let checked = src.nominal().and_then(|m| {
            if untrained {
                return Ok(m);
            }
            crate::io::network::scene_networks(&src, &m, &[]).map(|_| m)
        });
        match checked {
            Ok(m) => out.push(json!({
                "file": file,
                "status": "ok",
                "scene": m.scene.name,
                "hash": src.hash(),
                "dimension": m.scene.dimension,
                "particles": m.particles.len(),
                "steps": m.scene.steps,
                "timestep_s": m.scene.timestep,
                "networks": m.networks.iter().map(|n| n.name.clone()).collect::<Vec<_>>(),
                "experiments": m.experiments.iter().map(|e| e.name.clone())
                    .chain(m.learning.iter().map(|l| l.name.clone())).collect::<Vec<_>>(),
            })),
            Err(diags) => {
                worst = worst.max(1);
                out.push(json!({ "file": file, "status": "errors", "diagnostics": diagnostics(&src, &diags) }));
            }
        }
    }
    match serde_json::to_string_pretty(&out) {
        Ok(text) => println!("{text}"),
        Err(e) => {
            eprintln!("error: cannot write JSON: {e}");
            return ExitCode::from(2);
        }
    }
    ExitCode::from(worst)
}

fn count_line<'a>(items: impl Iterator<Item = &'a str>) -> String {
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for i in items {
        *counts.entry(i).or_default() += 1;
    }
    if counts.is_empty() {
        return "none".into();
    }
    counts
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(" · ")
}

/// A value with the unit its dimension is usually written in.
pub fn si(x: f64, d: Dimension) -> String {
    crate::units::format_quantity(x, d)
}

/// A potential's parameters as ` key value` pairs, keywords by their
/// word; a 2-D slab is left out of a 3-D scene's.
fn params(params: &[Param], values: &[f64], dimension: usize) -> String {
    let mut s = String::new();
    let mut at = 0;
    for p in params {
        let n = if p.vector { 3 } else { 1 };
        let v = &values[at..(at + n).min(values.len())];
        at += n;
        let shown = match (p.range, p.default) {
            (_, Default::Slab) if dimension != 2 => continue,
            // An optional vector left out (a tether's `anchor`): NaN.
            _ if p.vector && v.iter().all(|x| x.is_nan()) => continue,
            (Range::Keyword(words), _) => {
                words.get(v[0] as usize).copied().unwrap_or("?").to_string()
            }
            _ if p.vector => format!(
                "({})",
                v.iter()
                    .map(|x| si(*x, p.dimension))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            _ => si(v[0], p.dimension),
        };
        let _ = write!(s, " {} {shown}", p.key);
    }
    s
}

/// The summary `dmp check` prints for a valid scene.
pub fn summary(file: &str, m: &Model) -> String {
    let mut s = String::new();
    let sc = &m.scene;
    let _ = writeln!(
        s,
        "{file}: ok: scene `{}`, {}-D, {} particles, {} steps of {}",
        sc.name,
        sc.dimension,
        m.particles.len(),
        sc.steps,
        si(sc.timestep, Dimension::TIME)
    );
    // Types in declaration order, with their counts.
    let mut per_type = vec![0usize; m.types.len()];
    for &k in &m.particles.kind {
        per_type[k as usize] += 1;
    }
    let types = m
        .types
        .iter()
        .zip(&per_type)
        .map(|(t, n)| format!("{} {n}{}", t.name, if t.frozen { " (frozen)" } else { "" }))
        .collect::<Vec<_>>()
        .join(" · ");
    let _ = writeln!(s, "  particles  {types}");
    let _ = writeln!(
        s,
        "  bonds      {}",
        count_line(m.bonds.iter().map(|b| b.style.name()))
    );
    let _ = writeln!(
        s,
        "  angles     {}",
        count_line(m.angles.iter().map(|a| a.potential.name()))
    );
    // Torsions exist in 3-D only.
    if sc.dimension == 3 {
        let _ = writeln!(
            s,
            "  dihedrals  {}",
            count_line(m.dihedrals.iter().map(|d| d.potential.name()))
        );
    }
    for p in &m.pairs {
        let n = m.particles.len();
        let side = |x: &Selection| match x {
            Selection::All => "all".to_string(),
            Selection::Members(v) if v.len() == n => "all".into(),
            Selection::Members(v) => format!("{} particles", v.len()),
        };
        let what = match p.style {
            PairStyle::Central(pot) => {
                format!(
                    "{}{}",
                    pot.name(),
                    params(pot.entry().params, &pot.values(), sc.dimension)
                )
            }
            PairStyle::Method(b) => {
                let e = b.method.entry();
                let reach = if b.method.meta().radius {
                    "reach"
                } else {
                    "range"
                };
                format!(
                    "{}{} ({reach} {})",
                    e.name,
                    params(e.params, &b.method.values(), sc.dimension),
                    si(p.style.cutoff(), Dimension::LENGTH)
                )
            }
        };
        let _ = writeln!(
            s,
            "  kernel     {}: {what}, between {} and {}{}{}",
            m.interactions[p.interaction as usize].name,
            side(&p.a),
            side(&p.b),
            if p.exclude.bonded {
                ", bonded pairs excluded"
            } else {
                ""
            },
            if p.exclude.types.is_empty() {
                String::new()
            } else {
                let pairs: Vec<String> = p
                    .exclude
                    .types
                    .iter()
                    .map(|&[a, b]| {
                        let name = |t: u32| m.types[t as usize].name.as_str();
                        format!("({}, {})", name(a), name(b))
                    })
                    .collect();
                format!(", types {} excluded", pairs.join(", "))
            }
        );
    }
    let _ = writeln!(
        s,
        "  fixes      {}",
        count_line(m.fixes.iter().map(|f| f.style.name()))
    );
    for x in &m.sensors {
        // An agent's sensors are listed once, on its first copy.
        let each = match agent_of(m, &x.name) {
            Some((0, k)) => format!(" (and so in each of {k} agents)"),
            Some(_) => continue,
            None => String::new(),
        };
        let frames = match x.frames {
            Some(f) => format!("{f} frames"),
            None => "until the end".into(),
        };
        let frames = match x.sample {
            crate::model::Sampling::Instant => frames,
            crate::model::Sampling::Mean => format!("{frames} (means)"),
        };
        let _ = writeln!(
            s,
            "  sensor     {}: {} of {}, {} channels, {frames} every {} from {}{}{each}",
            x.name,
            x.quantity.name(),
            x.reads(),
            x.channels,
            si(x.every, Dimension::TIME),
            si(x.start, Dimension::TIME),
            x.size().map_or(String::new(), |n| format!(" ({n} values)")),
        );
    }
    let mut listed: Vec<&str> = Vec::new();
    for n in &m.networks {
        // The copies of an `each` network are one line.
        if n.agent.is_some() {
            if listed.contains(&n.family()) {
                continue;
            }
            listed.push(n.family());
        }
        let acts = n
            .layers
            .iter()
            .skip(1)
            .map(|l| {
                let a = format!("{:?}", l.activation).to_lowercase();
                if l.recurrent {
                    format!("{a} recurrent")
                } else {
                    a
                }
            })
            .collect::<Vec<_>>()
            .join(", ");
        let mut input = n.layers[0]
            .from
            .iter()
            .map(|&i| {
                let name = &m.sensors[i as usize].name;
                // A copy reads its own agent's sensors: say which, once.
                match &n.agent {
                    Some(a) => name
                        .strip_prefix(a.instance.as_str())
                        .and_then(|r| r.strip_prefix('.'))
                        .map_or(name.clone(), |r| format!("its {r}")),
                    None => name.clone(),
                }
            })
            .collect::<Vec<_>>()
            .join(" + ");
        if let Some(e) = n.every {
            input = format!(
                "{input} (its latest {} frame(s)), firing every {}",
                n.layers[0].window,
                si(e.interval, Dimension::TIME)
            );
        }
        let trained = n
            .trained
            .as_ref()
            .map_or(String::new(), |t| format!(", trained {}", t.shown));
        let (name, copies) = match &n.agent {
            Some(a) => {
                let k = m.networks.iter().filter(|x| x.family() == a.family).count();
                (
                    a.family.as_str(),
                    format!(", one copy on each of {k} agents"),
                )
            }
            None => (n.name.as_str(), String::new()),
        };
        let _ = writeln!(
            s,
            "  network    {name}: {} ({acts}), input {input}{trained}{copies}",
            n.shape()
        );
    }
    for w in &m.switches {
        let names = w
            .targets
            .iter()
            .map(|&t| m.interactions[t as usize].name.clone())
            .collect::<Vec<_>>()
            .join(", ");
        let when = match &w.trigger {
            SwitchTrigger::At { time, step } => {
                format!("at {} (step {step})", si(*time, Dimension::TIME))
            }
            SwitchTrigger::When {
                network,
                layer,
                neuron,
                compare,
                threshold,
            } => {
                let net = &m.networks[*network as usize];
                let op = compare.symbol();
                format!(
                    "when {}.{}[{neuron}] {op} {threshold}",
                    net.name, net.layers[*layer as usize].name
                )
            }
        };
        let _ = writeln!(
            s,
            "  switch     {} {names} {when}",
            if w.on { "on" } else { "off" }
        );
    }
    for d in &m.drives {
        let reads = if d.value.iter().any(|e| e.reads_neurons()) {
            "neurons"
        } else if d.value.iter().any(|e| e.reads_sensors()) {
            "sensors"
        } else if d.value.iter().all(|e| e.as_constant().is_some()) {
            "constants"
        } else {
            "the time"
        };
        let names: Vec<&str> = d
            .targets
            .iter()
            .map(|&t| m.interactions[t as usize].name.as_str())
            .collect();
        let each = match names.first().and_then(|n| agent_of(m, n)) {
            Some((0, k)) => format!(" (and so in each of {k} agents)"),
            Some(_) => continue,
            None => String::new(),
        };
        let lag = d
            .smooth
            .map(|tau| format!(", following with a lag of {}", si(tau, Dimension::TIME)))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "  drive      `{}` of {}, from {reads}{lag}{each}",
            d.key,
            names.join(", ")
        );
    }
    for st in &m.stops {
        let _ = writeln!(s, "  stop       `{}`", st.text);
    }
    for t in &m.transitions {
        let column = &m.particles.properties[t.property as usize];
        let bond = match &t.bond {
            Some(b) => format!(
                ", bonding within {} (k {})",
                si(b.within, Dimension::LENGTH),
                si(b.k, Dimension::STIFFNESS)
            ),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "  transition {}: {} → {} when {} {} {}{bond}",
            t.name,
            m.types[t.from as usize].name,
            m.types[t.to as usize].name,
            column.name,
            t.compare.symbol(),
            si(t.threshold, column.dimension)
        );
    }
    for e in &m.experiments {
        let pops = e
            .populations
            .iter()
            .map(|p| {
                let sets: Vec<String> = p
                    .overrides
                    .iter()
                    .map(|(n, v)| format!("{n} = {v}"))
                    .collect();
                format!("{} ({})", p.name, sets.join(", "))
            })
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "  experiment {}: {} runs ({} train, {} validate), populations [{pops}], target {}, batch {}, {} epochs",
            e.name, e.runs, e.train, e.validate, e.target, e.training.batch, e.training.epochs
        );
        if let Some(o) = &e.outcome {
            let names: Vec<&str> = o.regions.iter().map(|r| r.name.as_str()).collect();
            let _ = writeln!(
                s,
                "  outcome    the region of sensor {}'s last frame: {}",
                m.sensors[o.sensor as usize].name,
                names.join(", ")
            );
        }
    }
    for l in &m.learning {
        let t = &l.training;
        let method = match t.method {
            crate::model::RlMethod::Ppo => "PPO",
            crate::model::RlMethod::Reinforce => "REINFORCE",
        };
        let actions = match t.actions {
            crate::model::Actions::Bernoulli => "on/off actions".to_string(),
            crate::model::Actions::Gaussian { spread } => {
                format!("Gaussian actions (σ from {spread})")
            }
        };
        let baselines: Vec<&str> = l.baselines.iter().map(|b| b.name.as_str()).collect();
        let _ = writeln!(
            s,
            "  experiment {}: policy {} learns by {method} with {actions}: {} episodes in batches of {}, then {} evaluation episodes each against baselines [{}]; reward in {}",
            l.name,
            m.networks[l.network as usize].family(),
            l.episodes,
            t.batch,
            l.evaluate,
            baselines.join(", "),
            l.reward_dimension.unit()
        );
    }
    for p in &m.parameters {
        let value = match p.value.as_slice() {
            [] => p.source.clone(),
            [x] => si(*x, p.dimension),
            v => format!("{v:?} {}", p.dimension.unit()),
        };
        let dist = match p.distribution {
            Some(Distribution::Uniform { lo, hi }) => {
                format!(
                    "  uniform({}, {})",
                    si(lo, p.dimension),
                    si(hi, p.dimension)
                )
            }
            Some(Distribution::Normal { mean, sd }) => {
                format!(
                    "  normal({}, {})",
                    si(mean, p.dimension),
                    si(sd, p.dimension)
                )
            }
            None if p.random => "  random".into(),
            None => String::new(),
        };
        let _ = writeln!(s, "  param      {} = {value}{dist}", p.name);
    }
    s
}

/// Which agent of an `each` network the statement `name` stands in (the
/// agent's index, and how many agents its family has), if any.
fn agent_of(m: &Model, name: &str) -> Option<(usize, usize)> {
    let n = m.networks.iter().find(|n| {
        n.agent.as_ref().is_some_and(|a| {
            name.strip_prefix(a.instance.as_str())
                .is_some_and(|rest| rest.starts_with('.'))
        })
    })?;
    let a = n.agent.as_ref()?;
    let k = m.networks.iter().filter(|x| x.family() == a.family).count();
    Some((a.index, k))
}
