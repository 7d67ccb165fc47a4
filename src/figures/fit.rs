//! Data against network output (paper Figs. 10 and 11): for each run, in
//! run order, the true normalised target k* and the network's output, with
//! the 0.5 line that splits the two classes; and the same as CSV.

use plotters::prelude::*;

use super::{plot_error, Canvas};
use crate::experiment::RunResult;
use crate::neural::Trained;

/// Draw the runs `rs`; the output of a closed-loop run is the one the
/// network gave in its time loop.
pub fn draw(t: &Trained, rs: &[RunResult], what: &str, target: &str) -> std::io::Result<Vec<u8>> {
    let mut c = Canvas::new(900, 420);
    {
        let area = c.area();
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!("{what}: data (k*, `{target}` normalised) and network output"),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(-0.5..rs.len() as f64 - 0.5, -0.1..1.1)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("run (in order)")
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_desc(format!("k* (normalised {target})"))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(LineSeries::new(
                [(-0.5, 0.5), (rs.len() as f64 - 0.5, 0.5)],
                BLACK.mix(0.4),
            ))
            .map_err(plot_error)?;
        let truth: Vec<(f64, f64)> = rs
            .iter()
            .enumerate()
            .map(|(i, r)| (i as f64, t.targets.apply(&[r.target])[0]))
            .collect();
        let out: Vec<(f64, f64)> = rs
            .iter()
            .enumerate()
            .map(|(i, r)| (i as f64, output(t, r)))
            .collect();
        chart
            .draw_series(truth.iter().map(|&p| Circle::new(p, 4, BLUE.filled())))
            .map_err(plot_error)?
            .label("data k*")
            .legend(|(x, y)| Circle::new((x, y), 4, BLUE.filled()));
        chart
            .draw_series(
                out.iter()
                    .map(|&(x, y)| Cross::new((x, y), 5, RED.stroke_width(2))),
            )
            .map_err(plot_error)?
            .label("network output")
            .legend(|(x, y)| Cross::new((x, y), 5, RED.stroke_width(2)));
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(plot_error)?;
        area.present().map_err(plot_error)?;
    }
    c.png()
}

/// The network's output for run `r`: the one it gave in its time loop, if
/// the run was in closed loop.
fn output(t: &Trained, r: &RunResult) -> f64 {
    match &r.closed_loop {
        Some(c) => c.output.first().copied().unwrap_or(f64::NAN),
        None => t.predict(&r.fingerprint)[0],
    }
}

/// The figure's data: per run its index, population, target (SI), k* and
/// the network's output.
pub fn csv(t: &Trained, rs: &[RunResult], target: &str) -> String {
    use std::fmt::Write as _;
    let mut s = format!("run,population,{target},k_star,output\n");
    for r in rs {
        let k = t.targets.apply(&[r.target])[0];
        let _ = writeln!(
            s,
            "{},{},{:e},{k:e},{:e}",
            r.run,
            r.population,
            r.target,
            output(t, r)
        );
    }
    s
}
