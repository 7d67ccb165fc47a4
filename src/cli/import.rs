//! `dmp import lammps`: write a scene from a LAMMPS data file and input script.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::interop::lammps::import::{self, Options};
use crate::interop::lammps::units::LjScale;
use crate::units::Dimension;

/// Arguments of `dmp import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    #[command(subcommand)]
    from: From,
}

#[derive(Debug, clap::Subcommand)]
enum From {
    /// Read a LAMMPS data file (and the input script that runs it) and
    /// write a scene; what cannot be mapped is listed at the top of the
    /// scene and on standard error.
    Lammps {
        /// The data file (`read_data`).
        data: PathBuf,
        /// The input script (`lmp -in IN`): units, styles, coefficients, fixes, run.
        #[arg(long)]
        input: Option<PathBuf>,
        /// The scene to write.
        #[arg(long)]
        out: PathBuf,
        /// A variable of the script, as `lmp -var NAME VALUE` (repeatable).
        #[arg(long = "var", num_args = 2, value_names = ["NAME", "VALUE"])]
        var: Vec<String>,
        /// The unit style when there is no script or it sets none (LAMMPS's default is lj).
        #[arg(long)]
        units: Option<String>,
        /// `units lj`: the length σ stands for, with its unit (`3.4e-10m`, `0.34nm`).
        #[arg(long)]
        lj_sigma: Option<String>,
        /// `units lj`: the energy ε stands for (`1.65e-21J`).
        #[arg(long)]
        lj_epsilon: Option<String>,
        /// `units lj`: the mass m stands for (`6.63e-26kg`).
        #[arg(long)]
        lj_mass: Option<String>,
        /// Give the angles dmp's exact gradient instead of LAMMPS's sin θ floor.
        #[arg(long)]
        exact_angles: bool,
        /// The scene's name (default: the data file's).
        #[arg(long)]
        name: Option<String>,
    },
}

/// A quantity `NUMBER[UNIT]` of dimension `dim`, in SI.
fn quantity(text: &str, dim: Dimension, what: &str) -> Result<f64, String> {
    let t = text.trim();
    let end = t
        .char_indices()
        .find(|&(k, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || ((c == 'e' || c == 'E')
                    && t[k + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+'))
                || ((c == '-' || c == '+') && (k == 0 || t[..k].ends_with(['e', 'E']))))
        })
        .map_or(t.len(), |(k, _)| k);
    let (n, u) = t.split_at(end);
    let x: f64 = n
        .parse()
        .map_err(|_| format!("{what} `{text}`: expected a number and a unit, e.g. `0.34nm`"))?;
    let u = u.trim();
    let unit = if u.is_empty() {
        crate::units::Unit { factor: 1.0, dim }
    } else {
        crate::units::parse_unit(u).map_err(|e| format!("{what} `{text}`: {e}"))?
    };
    if unit.dim != dim {
        return Err(format!(
            "{what} `{text}`: expected {}, found {}",
            dim.unit(),
            unit.dim.unit()
        ));
    }
    let v = x * unit.factor;
    if !(v > 0.0 && v.is_finite()) {
        return Err(format!("{what} `{text}`: must be positive"));
    }
    Ok(v)
}

/// Run `dmp import`.
pub fn run(a: ImportArgs) -> ExitCode {
    let From::Lammps {
        data,
        input,
        out,
        var,
        units,
        lj_sigma,
        lj_epsilon,
        lj_mass,
        exact_angles,
        name,
    } = a.from;
    let lj = match (lj_sigma, lj_epsilon, lj_mass) {
        (None, None, None) => None,
        (Some(s), Some(e), Some(m)) => {
            let scale = (|| {
                Ok::<_, String>(LjScale {
                    sigma: quantity(&s, Dimension::LENGTH, "--lj-sigma")?,
                    epsilon: quantity(&e, Dimension::ENERGY, "--lj-epsilon")?,
                    mass: quantity(&m, Dimension::MASS, "--lj-mass")?,
                })
            })();
            match scale {
                Ok(s) => Some(s),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            }
        }
        _ => {
            eprintln!(
                "error: `units lj` needs all three of --lj-sigma, --lj-epsilon and --lj-mass"
            );
            return ExitCode::from(2);
        }
    };
    let opts = Options {
        data: data.clone(),
        input,
        vars: var
            .chunks(2)
            .map(|kv| (kv[0].clone(), vec![kv.get(1).cloned().unwrap_or_default()]))
            .collect(),
        units,
        lj,
        exact_angles,
        name,
    };
    let im = match import::import(&opts) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("{:?}", miette::Report::new(e));
            return ExitCode::from(2);
        }
    };
    if let Err(e) = crate::io::atomic::write(&out, im.scene.as_bytes()) {
        eprintln!("error: cannot write the scene: {e}");
        return ExitCode::from(2);
    }
    for u in &im.unmapped {
        eprintln!("not mapped: {}: {} — {}", u.at, u.text, u.why);
    }
    if !im.ignored.is_empty() {
        eprintln!(
            "ignored: {} output and performance lines (listed at the top of the scene)",
            im.ignored.len()
        );
    }
    println!(
        "{}: {} atoms, {} bonds, {} angles, {} dihedrals (units {} → SI); wrote {}{}",
        data.display(),
        im.counts[0],
        im.counts[1],
        im.counts[2],
        im.counts[3],
        im.units,
        out.display(),
        if im.unmapped.is_empty() {
            String::new()
        } else {
            format!("; {} line(s) not mapped (see above)", im.unmapped.len())
        }
    );
    ExitCode::SUCCESS
}
