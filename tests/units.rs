//! The units a scene can write, read through the whole language: each
//! parses after a number, has its value in SI and its dimension, and a
//! wrong use is `dmp::unit::mismatch`. (The unit table alone is tested in
//! `src/units.rs`.)

use dmp::model::{self, Model};
use dmp::units::Dimension;

const HEAD: &str = "scene s { dimension 2; timestep 1 us; steps 1 }\n";

/// The model of `HEAD` + `text`, or the codes of its diagnostics.
fn build(text: &str) -> Result<Model, Vec<(String, String)>> {
    let text = format!("{HEAD}{text}");
    let src = match model::load_str("units.dmp", &text) {
        Ok(s) => s,
        Err(e) => {
            return Err(e
                .1
                .iter()
                .map(|d| (d.code.as_str().to_string(), d.message.clone()))
                .collect())
        }
    };
    src.nominal().map_err(|ds| {
        ds.iter()
            .map(|d| {
                let help = d.help.clone().unwrap_or_default();
                (
                    d.code.as_str().to_string(),
                    format!("{} / {help}", d.message),
                )
            })
            .collect()
    })
}

/// The value and dimension of a property `x = EXPR` of one particle.
fn value(expr: &str) -> (f64, Dimension) {
    let m = build(&format!(
        "type t {{ mass 1 kg; x = {expr} }}\nparticle p {{ at (0 um, 0 um); type t }}"
    ))
    .unwrap_or_else(|e| panic!("`{expr}`: {e:?}"));
    let c = &m.particles.properties[0];
    (c.values[0], c.dimension)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-14 * a.abs().max(b.abs())
}

/// The codes of a scene that must not build.
fn codes(text: &str) -> Vec<(String, String)> {
    match build(text) {
        Ok(_) => panic!("`{text}` built"),
        Err(e) => e,
    }
}

fn mismatch(text: &str) -> String {
    let e = codes(text);
    assert!(
        e.iter().any(|(c, _)| c == "dmp::unit::mismatch"),
        "`{text}`: {e:?}"
    );
    e.iter()
        .map(|(_, m)| m.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn each_new_unit_has_its_value_and_dimension() {
    let cases: &[(&str, f64, Dimension)] = &[
        ("2 u", 2.0 * 1.660_539_066_60e-27, Dimension::MASS),
        ("2 Da", 2.0 * 1.660_539_066_60e-27, Dimension::MASS),
        ("66.5 kDa", 66.5e3 * 1.660_539_066_60e-27, Dimension::MASS),
        ("3.4 Å", 3.4e-10, Dimension::LENGTH),
        ("3.4 Å", 3.4e-10, Dimension::LENGTH),
        ("3.4Å", 3.4e-10, Dimension::LENGTH),
        ("1 Å/fs", 1e5, Dimension::VELOCITY),
        ("2 A", 2.0, Dimension::CURRENT),
        ("1.5 bar", 1.5e5, Dimension::PRESSURE),
        ("1013.25 mbar", 101_325.0, Dimension::PRESSURE),
        ("1 atm", 101_325.0, Dimension::PRESSURE),
        ("1 cal", 4.184, Dimension::ENERGY),
        ("0.25 kcal", 1046.0, Dimension::ENERGY),
        ("1 kcal/mol", 4184.0, Dimension::MOLAR_ENERGY),
        ("18 g/mol", 0.018, Dimension::MOLAR_MASS),
        ("2 mol", 2.0, Dimension::AMOUNT),
        ("N_A", 6.022_140_76e23, Dimension::PER_AMOUNT),
        ("0.89 cP", 0.89e-3, Dimension::VISCOSITY),
        // Per particle: the molar energy over Avogadro's constant.
        (
            "1 kcal/mol / N_A",
            4184.0 / 6.022_140_76e23,
            Dimension::ENERGY,
        ),
        ("18 g/mol / N_A", 0.018 / 6.022_140_76e23, Dimension::MASS),
        ("2 mol * N_A", 2.0 * 6.022_140_76e23, Dimension::NONE),
        (
            "1 atm * 22.4 L / (1 mol * 273.15 K)",
            101_325.0 * 22.4e-3 / 273.15,
            Dimension([2, 1, -2, 0, -1, -1]),
        ),
    ];
    for &(expr, want, dim) in cases {
        let (v, d) = value(expr);
        assert!(close(v, want), "`{expr}`: {v:e}, expected {want:e}");
        assert_eq!(d, dim, "`{expr}`");
    }
    // The gas constant from the two constants: N_A k_B = 8.314 J/(mol K).
    let (r, d) = value("N_A * k_B");
    assert!(close(r, 8.314_462_618_153_24), "{r}");
    assert_eq!(d, Dimension([2, 1, -2, 0, -1, -1]));
}

#[test]
fn the_units_stand_where_their_dimension_is_read() {
    let m = build(
        "type argon { mass 39.948 u; radius 1.88 Å }\n\
         particle a { at (3.4 Å, 0 Å); type argon }\n\
         particle b { at (0 Å, 0 Å); type argon }\n\
         pair lj between all { epsilon 0.238 kcal/mol / N_A; sigma 3.4 Å; rc 8.5 Å }\n\
         fix stokes { on all; mu 0.89 cP; diameter 1 nm }",
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    assert!(close(m.types[0].mass, 39.948 * 1.660_539_066_60e-27));
    assert!(close(m.types[0].radius, 1.88e-10));
    assert!(close(m.particles.position[0][0], 3.4e-10));
}

#[test]
fn a_wrong_use_of_each_unit_is_a_unit_mismatch() {
    for (bad, what) in [
        ("2 u", "mass"),
        ("2 Da", "mass"),
        ("2 Å", "length"),
        ("2 bar", "pressure"),
        ("2 atm", "pressure"),
        ("2 kcal", "energy"),
        ("2 cal", "energy"),
        ("2 mol", "amount"),
        ("2 cP", "viscosity"),
    ] {
        // A tether's stiffness is none of these.
        let text = format!(
            "type t {{ mass 1 kg }}\nparticle p {{ at (0 um, 0 um); type t }}\nfix tether {{ on p; k {bad} }}"
        );
        let msg = mismatch(&text);
        assert!(
            msg.contains("expected stiffness (N/m)"),
            "{bad} ({what}): {msg}"
        );
    }
    // A mass in a length, a length in a mass.
    mismatch("type t { mass 2 Å }");
    mismatch("type t { mass 1 kg; radius 2 u }\nparticle p { at (0 um, 0 um); type t }");
}

#[test]
fn a_molar_energy_where_an_energy_is_read_says_to_divide_by_avogadro() {
    let msg = mismatch(
        "type t { mass 1 kg }\nparticle p { at (0 um, 0 um); type t }\n\
         pair lj between all { epsilon 0.238 kcal/mol; sigma 3.4 Å; rc 8.5 Å }",
    );
    assert!(
        msg.contains("expected energy (J), found molar energy (J/mol)"),
        "{msg}"
    );
    assert!(msg.contains("/ N_A"), "{msg}");
}

#[test]
fn celsius_is_refused_with_the_temperature_in_kelvin() {
    let msg = mismatch("param t = 20 degC");
    assert!(msg.contains("`degC` is an offset scale"), "{msg}");
    assert!(msg.contains("293.15 K"), "{msg}");
    let msg = mismatch("param t = 20 °C");
    assert!(msg.contains("`°C` is an offset scale"), "{msg}");
    let msg = mismatch("param c = 4.2 J/degC");
    assert!(msg.contains("`J/K`"), "{msg}");
    // `°` alone is still the degree of angle.
    let (v, d) = value("90°");
    assert!(close(v, std::f64::consts::FRAC_PI_2) && d == Dimension::NONE);
}

#[test]
fn avogadros_constant_is_reserved() {
    let e = codes("param N_A = 6e23");
    assert!(e.iter().any(|(c, _)| c == "dmp::name::reserved"), "{e:?}");
}
