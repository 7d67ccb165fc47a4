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

/// `stop when decided`: the run ends once the outcome's sensor has lain in
/// one of its regions for the time given, at the step the same comparison
/// written out by hand ends it; the region is the run's outcome. A region
/// the sensor never reaches lets the run go to its end.
#[test]
fn a_run_stops_when_its_outcome_is_decided() {
    let experiment = |lo: &str| {
        format!(
            r#"
param speed = 1 mm/s
sensor seen {{ record position; of p; component x; every 1 us; frames 3 }}
network guess {{ layer input {{ from seen }}; layer output {{ size 1 }} }}
experiment drift {{
  runs 10
  train 10
  population slow {{ speed = 1 mm/s }}
  population fast {{ speed = 2 mm/s }}
  target speed
  outcome {{
    of x
    region slow {{ value {lo} .. 1 mm }}
    region fast {{ value -1 mm .. -1 um }}
  }}
}}
"#
        )
    };
    for hold in ["", " for 25 us"] {
        let by_hand = model(&format!("{FREE}stop when x >= 3.5 um{hold}\n"));
        let mut s = Simulation::new(&by_hand).unwrap();
        s.run(|_| {}).unwrap();
        let expected = s.stopped().expect("stopped").step;
        let m = model(&format!(
            "{FREE}{}stop when decided{hold}\n",
            experiment("3.5 um")
        ));
        let mut s = Simulation::new(&m).unwrap();
        s.run(|_| {}).unwrap();
        let why = s.stopped().expect("decided");
        assert_eq!(why.step, expected, "{hold}");
        assert_eq!(why.text, format!("stop when decided{hold}"));
        let o = m.experiments[0].outcome.as_ref().unwrap();
        let last = s.signals().next().unwrap().values.last().copied().unwrap();
        assert_eq!(o.classify(&[last]).map(|r| r.name.as_str()), Some("slow"));
    }
    let m = model(&format!(
        "{FREE}{}stop when decided drift for 1 us\n",
        experiment("20 um")
    ));
    let mut s = Simulation::new(&m).unwrap();
    s.run(|_| {}).unwrap();
    assert!(s.stopped().is_none());
    assert_eq!(s.step_index(), 10000);
}
