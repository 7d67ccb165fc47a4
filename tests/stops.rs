//! `stop when`: a run ends once its condition has held for the time given.

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn model(text: &str) -> Model {
    let src = match model::load_str("test.dmp", text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    src.build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

const FREE: &str = r#"
scene s { dimension 2; timestep 1 us; steps 10000 }
type bead { mass 1e-11 kg }
particle p { at (0 um, 0 um); type bead; velocity (1 mm/s, 0 mm/s) }
sensor x { record position; of p; component x; every 1 us }
"#;

#[test]
fn a_run_stops_when_its_condition_has_held_for_the_time_given() {
    // Without the condition: the first step past 3.5 um.
    let mut free = Simulation::new(&model(FREE)).unwrap();
    let mut first = None;
    free.run(|s| {
        if first.is_none() && s.state.pos[0][0] > 3.5e-6 {
            first = Some(s.step_index());
        }
    })
    .unwrap();
    let first = first.expect("it gets there");
    for (hold, extra) in [("", 0), (" for 2 us", 2), (" for 25 us", 25)] {
        let m = model(&format!("{FREE}stop when x > 3.5 um{hold}\n"));
        let mut s = Simulation::new(&m).unwrap();
        s.run(|_| {}).unwrap();
        let why = s.stopped().expect("stopped");
        assert_eq!(why.step, first + extra, "{hold}");
        assert_eq!(s.step_index(), first + extra, "{hold}");
    }
}

#[test]
fn a_condition_on_the_time_or_one_that_never_holds() {
    let m = model(&format!("{FREE}stop when t >= 1 ms\n"));
    let mut s = Simulation::new(&m).unwrap();
    s.run(|_| {}).unwrap();
    assert_eq!(s.step_index(), 1000);
    // A condition that never holds lets the run reach its end; one that
    // holds for a while and then not again starts its count anew.
    let m = model(&format!(
        "{FREE}stop when x < 0 um\nstop when x > 2 um for 20 ms\n"
    ));
    let mut s = Simulation::new(&m).unwrap();
    s.run(|_| {}).unwrap();
    assert!(s.stopped().is_none());
    assert_eq!(s.step_index(), 10000);
}
