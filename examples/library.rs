//! Using dmp as a library: build a scene from text, run it for a few
//! thousand steps, and read a recorded signal.
//!
//! `cargo run --release --example library`

use dmp::engine::Simulation;
use dmp::model::{self, Realization};

const SCENE: &str = r#"
scene pendulum {
  dimension 2
  timestep 1 us
  steps 20000
}
type bob { mass 1e-11 kg }
type pivot { mass 1e-11 kg; frozen }
particle top { at (0 um, 0 um); type pivot }
line arm { from (2 um, 0 um); direction (1, 0); spacing 2 um; count 10; type bob }
bond rigid along top, arm
fix accel gravity { on arm; accel (0 m/s^2, -50 m/s^2) }
sensor tip { record position; of arm[-1]; component all; every 1 ms }
"#;

fn main() {
    let src = match model::load_str("pendulum.dmp", SCENE) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{}", e.0.sources.render(&e.1, false));
            std::process::exit(1);
        }
    };
    let model = match src.build(&Realization::default()) {
        Ok(m) => m,
        Err(d) => {
            eprintln!("{}", src.sources.render(&d, false));
            std::process::exit(1);
        }
    };
    let mut sim = match Simulation::new(&model) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = sim.run(|_| {}) {
        eprintln!("{e}\nhelp: {}", e.hint());
        std::process::exit(1);
    }
    let tip = sim.signals().next().expect("the scene records the tip");
    println!("time (ms)   tip x (um)   tip y (um)");
    for (f, t) in tip.times.iter().enumerate() {
        println!(
            "{:8.1} {:12.3} {:12.3}",
            t * 1e3,
            tip.values[2 * f] * 1e6,
            tip.values[2 * f + 1] * 1e6
        );
    }
    println!("largest bond-length error: {:.1e}", sim.max_rod_error());
}
