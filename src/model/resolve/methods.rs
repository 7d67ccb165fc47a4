//! The particle methods beyond the lattice spring model: SPH, DEM and heat
//! conduction kernels, the Langevin thermostat and property holds. Each
//! reads its keys here and checks that every particle it acts on carries
//! the properties it reads and writes.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast;
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::props::Props;
use super::super::types::*;

/// W/K.
const CONDUCTANCE: Dimension = Dimension([2, 1, -3, 0, -1, 0]);
/// W/(m·K).
const CONDUCTIVITY: Dimension = Dimension([1, 1, -3, 0, -1, 0]);

impl<'a> Builder<'a> {
    pub(in crate::model) fn sph(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<PairStyle> {
        let h = p
            .require(self, "h", "1.3 mm")
            .and_then(|x| self.prop_positive(x, Dimension::LENGTH, true, scope));
        let rho0 = p
            .require(self, "rho0", "1000 kg/m^3")
            .and_then(|x| self.prop_positive(x, Dimension::DENSITY, true, scope));
        let c0 = p
            .require(self, "c0", "20 m/s")
            .and_then(|x| self.prop_positive(x, Dimension::VELOCITY, true, scope));
        let exponent = match p.get(self, "exponent") {
            Some(x) => self.prop_positive(x, Dimension::NONE, true, scope),
            None => Some(7.0),
        };
        let background = self.optional(p, "background", Dimension::PRESSURE, scope);
        let mu = self.optional(p, "mu", Dimension::VISCOSITY, scope);
        let alpha = self.optional(p, "alpha", Dimension::NONE, scope);
        let delta = self.optional(p, "delta", Dimension::NONE, scope);
        let kernel = self.smoothing_kernel(p)?;
        let thickness = self.slab(p, scope);
        Some(PairStyle::Sph(Sph {
            h: h?,
            kernel,
            rho0: rho0?,
            c0: c0?,
            exponent: exponent?,
            background: background?,
            mu: mu?,
            alpha: alpha?,
            delta: delta?,
            thickness: thickness?,
            density: 0,
        }))
    }

    /// The `kernel` key of an SPH kernel (Wendland unless it says cubic).
    fn smoothing_kernel(&mut self, p: &mut Props<'a>) -> Option<SmoothingKernel> {
        match p.get(self, "kernel") {
            Some(k) => match self.prop_keyword(k, &["wendland", "cubic"])? {
                "cubic" => Some(SmoothingKernel::Cubic),
                _ => Some(SmoothingKernel::Wendland),
            },
            None => Some(SmoothingKernel::Wendland),
        }
    }

    /// The slab `thickness` of a 2-D SPH kernel (required there, refused
    /// in 3-D, where it is 1).
    fn slab(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<f64> {
        match (self.dim, p.get(self, "thickness")) {
            (2, Some(t)) => self.prop_positive(t, Dimension::LENGTH, true, scope),
            (2, None) => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyMissing,
                        p.head(),
                        "a 2-D SPH fluid is a slab: this `pair sph` needs `thickness`",
                    )
                    .label("no `thickness`")
                    .help("add `thickness 1 mm`; a particle's mass is spread over it (m = ρ0 · dx² · thickness)"),
                );
                None
            }
            (_, Some(t)) => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyConflict,
                        t.span,
                        "`thickness` is for 2-D scenes only",
                    )
                    .label("a 3-D scene")
                    .help("remove `thickness`: in 3-D a particle's mass fills its own volume"),
                );
                None
            }
            (_, None) => Some(1.0),
        }
    }

    pub(in crate::model) fn dem(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<PairStyle> {
        let kn = p
            .require(self, "kn", "1000 N/m")
            .and_then(|x| self.prop_positive(x, Dimension::STIFFNESS, true, scope));
        let restitution = match p.get(self, "restitution") {
            Some(x) => {
                let e = self.prop_positive(x, Dimension::NONE, true, scope)?;
                if e > 1.0 {
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            x.span,
                            format!("`restitution` must be at most 1, found {e}"),
                        )
                        .label("more than 1")
                        .help("a contact cannot give back more energy than it took: write a value in (0, 1]"),
                    );
                    return None;
                }
                Some(e)
            }
            None => Some(1.0),
        };
        let friction = self.optional(p, "friction", Dimension::NONE, scope);
        let rolling = self.optional(p, "rolling", Dimension::NONE, scope);
        Some(PairStyle::Dem {
            kn: kn?,
            restitution: restitution?,
            friction: friction?,
            rolling: rolling?,
            reach: 0.0,
        })
    }

    pub(in crate::model) fn conduction(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
    ) -> Option<PairStyle> {
        // A conductivity makes it the SPH form; a conductance, the lattice.
        if let Some(k) = p.get(self, "conductivity") {
            if let Some(c) = p.get(self, "conductance").or_else(|| p.get(self, "rc")) {
                self.error(
                    Diagnostic::new(
                        Code::PropertyConflict,
                        c.key.span,
                        "`conductivity` (the SPH form) and `conductance`/`rc` (the lattice form) do not go together",
                    )
                    .label("lattice form")
                    .help("keep `conductivity` with `h`, or `conductance` with `rc`"),
                );
                return None;
            }
            let conductivity = self.prop_positive(k, CONDUCTIVITY, true, scope);
            let h = p
                .require(self, "h", "1.3 mm")
                .and_then(|x| self.prop_positive(x, Dimension::LENGTH, true, scope));
            let kernel = self.smoothing_kernel(p)?;
            let thickness = self.slab(p, scope);
            return Some(PairStyle::SphConduction {
                conductivity: conductivity?,
                h: h?,
                kernel,
                thickness: thickness?,
                temperature: 0,
                specific_heat: 0,
                density: 0,
            });
        }
        for key in ["h", "kernel", "thickness"] {
            if let Some(x) = p.get(self, key) {
                self.error(
                    Diagnostic::new(
                        Code::PropertyConflict,
                        x.key.span,
                        format!("`{key}` belongs to the SPH form of `pair conduction`, which `conductivity` selects"),
                    )
                    .label("not used by the lattice form")
                    .help("remove it, or write `conductivity` instead of `conductance` and `rc`"),
                );
                return None;
            }
        }
        let g = p
            .require(self, "conductance", "1e-3 W/K")
            .and_then(|x| self.prop_positive(x, CONDUCTANCE, true, scope));
        let rc = p
            .require(self, "rc", "1.5 mm")
            .and_then(|x| self.prop_positive(x, Dimension::LENGTH, true, scope));
        Some(PairStyle::Conduction {
            conductance: g?,
            rc: rc?,
            temperature: 0,
            specific_heat: 0,
        })
    }

    pub(in crate::model) fn langevin(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
    ) -> Option<FixStyle> {
        let t = p
            .require(self, "temperature", "300 K")
            .and_then(|x| self.prop_positive(x, Dimension::TEMPERATURE, true, scope));
        let g = p
            .require(self, "gamma", "1e-9 kg/s")
            .and_then(|x| self.prop_positive(x, Dimension::DAMPING, true, scope));
        Some(FixStyle::Langevin {
            temperature: t?,
            gamma: g?,
        })
    }

    /// `fix hold { NAME = value }`: exactly one property, carried by every
    /// particle held.
    pub(in crate::model) fn hold(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
        on: Option<&[u32]>,
    ) -> Option<FixStyle> {
        let bindings = p.assignments();
        let b = match bindings.as_slice() {
            [b] => *b,
            [] => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyMissing,
                        p.head(),
                        "this `fix hold` holds nothing",
                    )
                    .label("no `NAME = value`")
                    .help("write the property and its value: `temperature = 250 K`"),
                );
                return None;
            }
            [_, second, ..] => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyConflict,
                        second.span,
                        "a `fix hold` holds one property",
                    )
                    .label("a second property")
                    .help("write one `fix hold` per property"),
                );
                return None;
            }
        };
        let name = b.name.name.clone();
        let column = self.column_of(&name, on?, b.name.span, "fix hold")?;
        let dim = self.particles.properties[column as usize].dimension;
        let value = self.eval_scalar(&b.value, dim, scope)?;
        Some(FixStyle::Hold {
            property: column,
            value,
        })
    }

    /// An optional non-negative key, 0 by default.
    fn optional(
        &mut self,
        p: &mut Props<'a>,
        key: &'static str,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<f64> {
        match p.get(self, key) {
            Some(x) => self.prop_positive(x, dim, false, scope),
            None => Some(0.0),
        }
    }

    /// The column of property `name`, which every particle in `members`
    /// must carry; a diagnostic at `span` otherwise.
    pub(in crate::model) fn column_of(
        &mut self,
        name: &str,
        members: &[u32],
        span: crate::syntax::Span,
        what: &str,
    ) -> Option<u32> {
        let carries = |t: &ParticleType| t.properties.iter().any(|q| q.name == name);
        let lacking = members
            .iter()
            .map(|&m| self.particles.kind[m as usize] as usize)
            .find(|&k| !carries(&self.types[k]));
        if let Some(k) = lacking {
            let tname = self.types[k].name.clone();
            self.error(
                Diagnostic::new(
                    Code::ValueKind,
                    span,
                    format!("`{what}` reads `{name}`, which type `{tname}` does not carry"),
                )
                .label("some particles lack the property")
                .help(format!(
                    "declare `{name} = …` in type `{tname}`{}",
                    example_value(name)
                )),
            );
            return None;
        }
        self.particles
            .properties
            .iter()
            .position(|c| c.name == name)
            .map(|c| c as u32)
    }

    /// Fill in what a pair kernel reads from its particles: property
    /// columns (checked for their dimension) and, for DEM, the contact reach.
    pub(in crate::model) fn bind_pair(
        &mut self,
        style: PairStyle,
        a: &[u32],
        b: &[u32],
        types: &(Option<Vec<u32>>, Option<Vec<u32>>),
        i: &ast::Interaction,
    ) -> Option<PairStyle> {
        let span = i.style.span;
        let what = format!("pair {}", i.style.name);
        let all: Vec<u32> = a.iter().chain(b).copied().collect();
        // Types a transition brings into the kernel must carry what it reads.
        let joining: Vec<u32> = types
            .0
            .iter()
            .chain(types.1.iter())
            .flatten()
            .copied()
            .filter(|t| self.model.transitions.iter().any(|x| x.to == *t))
            .collect();
        let column = |s: &mut Self, name: &str, dim: Dimension| -> Option<u32> {
            if let Some(&t) = joining.iter().find(|&&t| {
                !s.types[t as usize]
                    .properties
                    .iter()
                    .any(|q| q.name == name)
            }) {
                let tname = s.types[t as usize].name.clone();
                s.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        span,
                        format!("`{what}` reads `{name}`, which type `{tname}` (reached by a transition) does not carry"),
                    )
                    .label("some particles would lack the property")
                    .help(format!("declare `{name} = …` in type `{tname}`{}", example_value(name))),
                );
                return None;
            }
            let c = s.column_of(name, &all, span, &what)?;
            let have = s.particles.properties[c as usize].dimension;
            if have != dim {
                s.error(
                    Diagnostic::new(
                        Code::UnitMismatch,
                        span,
                        format!("`{what}` reads `{name}` as {dim}, but the particles carry it as {have}"),
                    )
                    .label("wrong dimension")
                    .help(format!("declare `{name}`{}", example_value(name))),
                );
                return None;
            }
            Some(c)
        };
        match style {
            PairStyle::Sph(mut s) => {
                s.density = column(self, "density", Dimension::DENSITY)?;
                Some(PairStyle::Sph(s))
            }
            PairStyle::Conduction {
                conductance, rc, ..
            } => Some(PairStyle::Conduction {
                conductance,
                rc,
                temperature: column(self, "temperature", Dimension::TEMPERATURE)?,
                specific_heat: column(self, "specific_heat", Dimension::SPECIFIC_HEAT)?,
            }),
            PairStyle::SphConduction {
                conductivity,
                h,
                kernel,
                thickness,
                ..
            } => Some(PairStyle::SphConduction {
                conductivity,
                h,
                kernel,
                thickness,
                temperature: column(self, "temperature", Dimension::TEMPERATURE)?,
                specific_heat: column(self, "specific_heat", Dimension::SPECIFIC_HEAT)?,
                density: column(self, "density", Dimension::DENSITY)?,
            }),
            PairStyle::Dem {
                kn,
                restitution,
                friction,
                rolling,
                ..
            } => {
                // Particles may join a side of types later: count the
                // types' radii too.
                let radius = |s: &Self, m: &[u32], t: &Option<Vec<u32>>| {
                    m.iter()
                        .map(|&p| s.types[s.particles.kind[p as usize] as usize].radius)
                        .chain(t.iter().flatten().map(|&k| s.types[k as usize].radius))
                        .fold(0.0, f64::max)
                };
                if let Some(&p) = all
                    .iter()
                    .find(|&&p| self.types[self.particles.kind[p as usize] as usize].radius <= 0.0)
                {
                    let tname = self.types[self.particles.kind[p as usize] as usize]
                        .name
                        .clone();
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            span,
                            format!("a DEM contact needs a radius, but type `{tname}` has none"),
                        )
                        .label("particles without radius")
                        .help(format!(
                            "give type `{tname}` a `radius`, e.g. `radius 0.5 mm`"
                        )),
                    );
                    return None;
                }
                Some(PairStyle::Dem {
                    kn,
                    restitution,
                    friction,
                    rolling,
                    reach: radius(self, a, &types.0) + radius(self, b, &types.1),
                })
            }
            other => Some(other),
        }
    }
}

/// How a property the methods read is usually declared.
fn example_value(name: &str) -> &'static str {
    match name {
        "density" => ", e.g. `density = 1000 kg/m^3`",
        "temperature" => ", e.g. `temperature = 300 K`",
        "specific_heat" => ", e.g. `specific_heat = 4186 J/kg/K`",
        _ => "",
    }
}
