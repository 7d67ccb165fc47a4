//! Particles named by where they stand in the scene: the innermost group
//! that holds a particle and its index there, `cell.membrane[3]`, the way a
//! selection picks one particle out of a group (grammar §9).

use crate::model::Model;

/// The name of every particle, by index: its innermost group (the one with
/// the most levels; of equally deep ones, the first made, which is the
/// generator's before any `group x = …` selection) and its index in it,
/// `cilia.up[3].root[0]`. A particle in no group is `p17` (its index).
pub fn particle_names(model: &Model) -> Vec<String> {
    let n = model.particles.len();
    // (levels, group, index in it) of the best group so far.
    let mut best: Vec<Option<(usize, usize, usize)>> = vec![None; n];
    for (g, group) in model.groups.iter().enumerate() {
        let levels = 1 + group.path.matches(['.', '[']).count();
        for (k, &m) in group.members.iter().enumerate() {
            let slot = &mut best[m as usize];
            if slot.is_none_or(|(l, _, _)| levels > l) {
                *slot = Some((levels, g, k));
            }
        }
    }
    best.iter()
        .enumerate()
        .map(|(i, b)| match b {
            Some((_, g, k)) => format!("{}[{k}]", model.groups[*g].path),
            None => format!("p{i}"),
        })
        .collect()
}

/// A signal's channel label with the particle named: the engine labels the
/// channels of `reduce none` by index, `p17.x`, `p17`; this gives
/// `cell.membrane[3].x`. Other labels (`sum.x`, `mean`) are kept.
pub fn channel_name(label: &str, names: &[String]) -> String {
    let (head, tail) = match label.find('.') {
        Some(i) => label.split_at(i),
        None => (label, ""),
    };
    let index = head
        .strip_prefix('p')
        .filter(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|d| d.parse::<usize>().ok());
    match index.and_then(|i| names.get(i)) {
        Some(name) => format!("{name}{tail}"),
        None => label.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{self, Realization};

    #[test]
    fn particles_are_named_by_their_innermost_group() {
        let src = model::load_str(
            "t.dmp",
            r#"
scene s { dimension 2; timestep 1 us; steps 1 }
type bead { mass 1 kg }
component cell() {
  ring skin { center (0 um, 0 um); radius 3 um; count 4; type bead }
}
for i in 0..2 { place cell() as cells[i] at (i * 10 um, 0 um) }
particle lone { at (50 um, 0 um); type bead }
group front = nearest(cells[1].skin, (13 um, 0 um))
"#,
        )
        .unwrap_or_else(|e| panic!("{:?}", e.1));
        let m = src.build(&Realization::default()).unwrap();
        let names = particle_names(&m);
        assert_eq!(names[0], "cells[0].skin[0]");
        assert_eq!(names[5], "cells[1].skin[1]");
        // The selection `front` is shallower than the generator's group.
        assert!(names[4].starts_with("cells[1].skin["), "{names:?}");
        assert_eq!(names[8], "lone[0]");
        assert_eq!(channel_name("p5.x", &names), "cells[1].skin[1].x");
        assert_eq!(channel_name("p8", &names), "lone[0]");
        assert_eq!(channel_name("sum.x", &names), "sum.x");
        assert_eq!(channel_name("p99.x", &names), "p99.x");
    }
}
