//! `outcome { of SENSOR; region NAME { x lo .. hi; … } … }` in an
//! experiment: what physically happened in a run, read from the last frame
//! of a sensor and named after the population whose region it lies in.
//! Nothing here knows about cells or chambers: a region is a box in the
//! sensor's channels (x, y, z of a reduced vector sensor, or the single
//! `value` of a one-channel sensor).

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Arg};
use crate::syntax::Span;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::{keys, Props};
use super::super::types::*;

impl<'a> Builder<'a> {
    /// The experiment's `outcome` block, if any. `None` also after an error
    /// (which is reported).
    pub(in crate::model) fn outcome_blocks(
        &mut self,
        p: &mut Props<'a>,
        populations: &[Population],
        scope: &Scope,
    ) -> Option<Outcome> {
        let blocks = p.blocks("outcome");
        if let Some(extra) = blocks.get(1) {
            self.error(catalogue::second_experiment_block(
                extra.kind.span,
                "outcome",
                blocks[0].kind.span,
            ));
        }
        let b = blocks.first()?;
        self.outcome(b, populations, scope)
    }

    fn outcome(
        &mut self,
        b: &'a ast::Block,
        populations: &[Population],
        scope: &Scope,
    ) -> Option<Outcome> {
        let mut p = Props::new(&b.body, "outcome", keys::OUTCOME);
        let sensor = p.require(self, "of", "SENSOR").and_then(|f| {
            // A sensor that failed to build has had its errors reported.
            let failed = self.one_arg(f).is_some_and(|e| {
                let text = super::super::params::source_text(self.sources, e.span);
                self.declared_sensors.contains(&text)
                    && !self.model.sensors.iter().any(|s| s.name == text)
            });
            if failed {
                return None;
            }
            self.sensor_ref(f, scope)
        });
        let regions = p.blocks("region");
        let head = p.head();
        p.finish(self);
        let sensor = sensor?;
        let axes = self.outcome_axes(sensor, b)?;
        let (sensor_name, dim) = {
            let s = &self.model.sensors[sensor as usize];
            (s.name.clone(), s.dimension)
        };
        let mut out: Vec<Region> = Vec::new();
        let mut spans: Vec<Span> = Vec::new();
        let mut ok = true;
        for r in regions {
            let Some(name) = &r.name else {
                self.error(catalogue::unnamed_region(r.kind.span));
                ok = false;
                continue;
            };
            let Some(pop) = populations.iter().position(|q| q.name == name.name) else {
                let help = did_you_mean(
                    &name.name,
                    populations.iter().map(|q| q.name.as_str()),
                    || "a region is named after a population of the experiment".into(),
                );
                self.error(catalogue::not_a_population(name.span, &name.name, help));
                ok = false;
                continue;
            };
            if let Some(k) = out.iter().position(|q| q.name == name.name) {
                self.error(catalogue::duplicate_region(name.span, &name.name, spans[k]));
                ok = false;
                continue;
            }
            let mut rp = Props::new(&r.body, "region", keys::REGION);
            let mut bounds = vec![None; axes.len()];
            let mut any = false;
            for key in keys::REGION {
                let Some(prop) = rp.get(self, key) else {
                    continue;
                };
                let Some(c) = axes.iter().position(|a| a == key) else {
                    self.error(catalogue::no_such_channel(
                        prop.key.span,
                        &sensor_name,
                        key,
                        &axes,
                    ));
                    ok = false;
                    continue;
                };
                match self.outcome_range(prop, dim, scope) {
                    Some(range) => {
                        bounds[c] = Some(range);
                        any = true;
                    }
                    None => ok = false,
                }
            }
            rp.finish(self);
            if !any && ok {
                self.error(catalogue::region_bounds_nothing(
                    r.kind.span,
                    &name.name,
                    axes[0],
                ));
                ok = false;
                continue;
            }
            out.push(Region {
                name: name.name.clone(),
                population: pop,
                bounds,
            });
            spans.push(name.span);
        }
        if !ok {
            return None;
        }
        // Two regions that share a point would make the outcome ambiguous.
        for i in 0..out.len() {
            for j in i + 1..out.len() {
                let meet = out[i]
                    .bounds
                    .iter()
                    .zip(&out[j].bounds)
                    .all(|(a, b)| match (a, b) {
                        (Some((a0, a1)), Some((b0, b1))) => a0.max(*b0) < a1.min(*b1),
                        _ => true,
                    });
                if meet {
                    self.error(catalogue::regions_overlap(
                        spans[j],
                        &out[i].name,
                        &out[j].name,
                        spans[i],
                    ));
                    return None;
                }
            }
        }
        if let Some(q) = populations
            .iter()
            .find(|q| !out.iter().any(|r| r.name == q.name))
        {
            self.error(catalogue::population_without_region(head, &q.name));
            return None;
        }
        Some(Outcome {
            sensor,
            regions: out,
        })
    }

    /// The channel names of a sensor an outcome can read: `x`, `y`(, `z`)
    /// for one vector per frame, `value` for one number per frame.
    fn outcome_axes(&mut self, sensor: u32, b: &ast::Block) -> Option<Vec<&'static str>> {
        let s = &self.model.sensors[sensor as usize];
        let d = self.model.scene.dimension;
        if s.component == SensorComponent::All && s.one_point() {
            return Some(["x", "y", "z"][..d].to_vec());
        }
        if s.channels == 1 {
            return Some(vec!["value"]);
        }
        let name = s.name.clone();
        let channels = s.channels;
        self.error(catalogue::outcome_shape(b.kind.span, &name, channels));
        None
    }

    /// `x lo .. hi`: a half-open interval in the sensor's dimension.
    fn outcome_range(
        &mut self,
        prop: &ast::Property,
        dim: crate::units::Dimension,
        scope: &Scope,
    ) -> Option<(f64, f64)> {
        let [Arg::Range(a, b, span)] = prop.args.as_slice() else {
            self.error(catalogue::region_not_a_range(prop.span, &prop.key.name));
            return None;
        };
        let lo = self.eval_scalar(a, dim, scope);
        let hi = self.eval_scalar(b, dim, scope);
        let (lo, hi) = (lo?, hi?);
        if hi <= lo {
            self.error(catalogue::empty_region_range(*span, &prop.key.name));
            return None;
        }
        Some((lo, hi))
    }
}
