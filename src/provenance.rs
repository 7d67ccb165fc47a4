//! What a result was made from: the dmp version, the scene (every file's
//! text, imports included, and the `--set` overrides, hashed), the seed and
//! the overrides as given. Every `runs.jsonl` row, `results.json`,
//! `network.json` and `summary.json` carries one, and `--resume` keeps a
//! logged run only when its provenance is the current one. A report also
//! says how it was made ([`Invocation`]: the command and the scene's file),
//! which `--resume` does not compare (`--jobs` may change, a folder move).

use serde::{Deserialize, Serialize};

use crate::model::SceneSource;

/// The provenance of a run or a report.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Provenance {
    /// `dmp` version (the crate's).
    pub dmp_version: String,
    /// [`SceneSource::hash`]: every file read, in load order, and the
    /// overrides.
    pub scene_hash: String,
    /// The seed in force (the `--seed` given, or the scene's).
    pub seed: u64,
    /// `--set NAME=VALUE` overrides, in the order given.
    pub overrides: Vec<String>,
}

impl Provenance {
    /// The provenance of results made from `src` with `seed`.
    pub fn of(src: &SceneSource, seed: u64) -> Provenance {
        Provenance {
            dmp_version: env!("CARGO_PKG_VERSION").to_string(),
            scene_hash: src.hash(),
            seed,
            overrides: src.override_texts(),
        }
    }

    /// How `other` (a logged provenance) differs from this one, in words;
    /// `None` when they are the same. The most telling difference is named:
    /// overrides and seed before the hash, which both change.
    pub fn difference(&self, other: &Provenance) -> Option<String> {
        let list = |o: &[String]| {
            if o.is_empty() {
                "none".to_string()
            } else {
                o.join(" ")
            }
        };
        if other.scene_hash.is_empty() {
            Some("it records no provenance (an older dmp wrote it)".into())
        } else if other.overrides != self.overrides {
            Some(format!(
                "it was made with other --set overrides ({}; now {})",
                list(&other.overrides),
                list(&self.overrides)
            ))
        } else if other.seed != self.seed {
            Some(format!(
                "it was made with seed {} (now {})",
                other.seed, self.seed
            ))
        } else if other.scene_hash != self.scene_hash {
            Some(format!(
                "it was made from another scene: its files hash to {} (now {})",
                other.scene_hash, self.scene_hash
            ))
        } else if other.dmp_version != self.dmp_version {
            Some(format!(
                "it was made by dmp {} (this is {})",
                other.dmp_version, self.dmp_version
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_difference_named_is_the_telling_one() {
        let now = Provenance {
            dmp_version: "1".into(),
            scene_hash: "aa".into(),
            seed: 7,
            overrides: vec![],
        };
        assert_eq!(now.difference(&now.clone()), None);
        let seed = Provenance {
            seed: 8,
            ..now.clone()
        };
        assert!(now.difference(&seed).unwrap().contains("seed 8"));
        let set = Provenance {
            overrides: vec!["k=2".into()],
            scene_hash: "bb".into(),
            ..now.clone()
        };
        assert!(now.difference(&set).unwrap().contains("k=2"));
        let scene = Provenance {
            scene_hash: "bb".into(),
            ..now.clone()
        };
        assert!(now.difference(&scene).unwrap().contains("another scene"));
        assert!(now
            .difference(&Provenance::default())
            .unwrap()
            .contains("no provenance"));
    }
}

/// How a report was made: the command and the scene's file.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Invocation {
    /// The command, `dmp` first, less the options that do not change the
    /// results (so `--jobs 1` and `--jobs 2` write the same reports); empty
    /// when a library call made it.
    pub command: Vec<String>,
    /// The scene's file, as the command named it.
    pub scene: String,
}

impl Invocation {
    /// A report on `src` asked for by `command`.
    pub fn now(src: &SceneSource, command: &[String]) -> Invocation {
        Invocation {
            command: command.to_vec(),
            scene: src.root_name().to_string(),
        }
    }
}

/// The command line `args` (the program first) as a report records it:
/// the program as `dmp`, without the options that change where and how
/// fast results are made but not what they are (`--jobs`, `--out`,
/// `--resume`, `--quiet`, `--no-figures`).
pub fn recorded_command(args: impl IntoIterator<Item = String>) -> Vec<String> {
    const VALUED: [&str; 2] = ["--jobs", "--out"];
    const FLAGS: [&str; 4] = ["--resume", "--quiet", "-q", "--no-figures"];
    let mut out = vec!["dmp".to_string()];
    let mut args = args.into_iter().skip(1);
    while let Some(a) = args.next() {
        if VALUED.contains(&a.as_str()) {
            args.next();
        } else if !FLAGS.contains(&a.as_str())
            && !VALUED.iter().any(|v| a.starts_with(&format!("{v}=")))
        {
            out.push(a);
        }
    }
    out
}

/// One line for a report's reader: what made it and from what.
pub fn made_line(p: &Provenance, by: &Invocation) -> String {
    let sets = if p.overrides.is_empty() {
        String::new()
    } else {
        format!(", with --set {}", p.overrides.join(" "))
    };
    let command = if by.command.is_empty() {
        String::new()
    } else {
        format!(" by `{}`", by.command.join(" "))
    };
    format!(
        "Made{command} from `{}` (scene hash {}{sets}), seed {}, dmp {}.",
        by.scene, p.scene_hash, p.seed, p.dmp_version
    )
}

#[cfg(test)]
mod command_tests {
    use super::recorded_command;

    #[test]
    fn the_recorded_command_leaves_out_what_does_not_change_results() {
        let args = "target/release/dmp ensemble s.dmp --jobs 2 --out=o --runs 10 -q --set k=2 --resume --out x"
            .split(' ')
            .map(String::from);
        assert_eq!(
            recorded_command(args),
            ["dmp", "ensemble", "s.dmp", "--runs", "10", "--set", "k=2"]
        );
    }
}
