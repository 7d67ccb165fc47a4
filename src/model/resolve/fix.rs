//! `fix`: one-body fixes.

use crate::syntax::ast::{self};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::props::Props;
use super::super::select::empty;
use super::super::types::*;
use super::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn fix(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        // A set: naming a particle twice does not apply the fix twice.
        let on_prop = p.require(self, "on", "GROUP");
        let on_types = on_prop.and_then(|o| self.types_of_args(&o.args));
        let on = on_prop.and_then(|o| self.chain(o, scope)).map(dedupe);
        let style = match i.style.name.as_str() {
            "tether" => p
                .require(self, "k", "0.01 N/m")
                .and_then(|k| self.prop_positive(k, Dimension::STIFFNESS, true, scope))
                .map(|k| FixStyle::Tether { k }),
            "drag" | "stokes" => {
                let flow = match p.get(self, "flow") {
                    Some(f) => self
                        .prop_vector(f, Dimension::VELOCITY, scope)
                        .map(|v| scope.transform.direction(v)),
                    None => Some([0.0; 3]),
                };
                let gamma = if i.style.name == "drag" {
                    p.require(self, "gamma", "2e-8 kg/s")
                        .and_then(|g| self.prop_positive(g, Dimension::DAMPING, true, scope))
                } else {
                    // Stokes' law F = 3πμdv for the whole body, shared equally (eq. 2).
                    let mu = p
                        .require(self, "mu", "1 mPa*s")
                        .and_then(|m| self.prop_positive(m, Dimension::VISCOSITY, true, scope));
                    let d = p
                        .require(self, "diameter", "30 um")
                        .and_then(|d| self.prop_positive(d, Dimension::LENGTH, true, scope));
                    match (mu, d, &on) {
                        (Some(mu), Some(d), Some(on)) if !on.is_empty() => {
                            Some(3.0 * std::f64::consts::PI * mu * d / on.len() as f64)
                        }
                        _ => None,
                    }
                };
                match (gamma, flow) {
                    (Some(gamma), Some(flow)) => Some(FixStyle::Drag { gamma, flow }),
                    _ => None,
                }
            }
            "force" => p
                .require(self, "force", "(2e-11 N, 0 N)")
                .and_then(|f| self.prop_vector(f, Dimension::FORCE, scope))
                .map(|f| FixStyle::Force {
                    force: scope.transform.direction(f),
                }),
            "accel" => p
                .require(self, "accel", "(4e-3 m/s^2, 0 m/s^2)")
                .and_then(|f| self.prop_vector(f, Dimension::ACCELERATION, scope))
                .map(|a| FixStyle::Accel {
                    accel: scope.transform.direction(a),
                }),
            "langevin" => self.langevin(p, scope),
            "hold" => self.hold(p, scope, on.as_deref()),
            // The schema admitted only the styles above and `freeze`.
            _ => Some(FixStyle::Freeze),
        };
        let (Some(on), Some(style)) = (on, style) else {
            return;
        };
        if on.is_empty() && !self.fillable(&on_types) {
            self.error(empty(i.span, "this fix acts on an empty group"));
            return;
        }
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Fix, active) else {
            return;
        };
        let on = if on.len() == self.particles.len() {
            Selection::All
        } else {
            Selection::Members(on)
        };
        self.model.fixes.push(Fix {
            interaction: id,
            on,
            style,
            on_types,
        });
    }
}
