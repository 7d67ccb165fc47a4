//! Figures of a reinforcement-learning experiment: the learning curve
//! (each training episode's return, the mean of each batch, and the
//! evaluation means of the policy and of each baseline as lines) and a
//! kymograph of an evaluation episode (each output's action over time: for
//! a tube whose outputs are its segments, a travelling wave is a
//! diagonal).

use plotters::prelude::*;

use super::{plot_error, Canvas};
use crate::experiment::learning::{EpisodeRow, LearningReport};
use crate::units::{format_quantity, Dimension};

/// Colours of the evaluation lines, policy first.
const LINES: [RGBColor; 7] = [
    RGBColor(214, 39, 40),
    RGBColor(127, 127, 127),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

/// The learning curve of `training` (the training episodes, in order).
pub fn curve(
    r: &LearningReport,
    training: &[EpisodeRow],
    dimension: Dimension,
) -> std::io::Result<Vec<u8>> {
    let mut c = Canvas::new(900, 520);
    {
        let area = c.area();
        let mut ys: Vec<f64> = training.iter().map(|e| e.total_reward).collect();
        ys.extend(r.evaluation.iter().map(|e| e.mean));
        let ys: Vec<f64> = ys.into_iter().filter(|y| y.is_finite()).collect();
        let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo < hi {
            (lo, hi)
        } else {
            (lo - 1.0, hi + 1.0)
        };
        let pad = 0.05 * (hi - lo);
        let n = training.len().max(1) as f64;
        let unit = dimension.unit();
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!("{}: return per episode", r.experiment),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..n, (lo - pad)..(hi + pad))
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("training episode")
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_desc(format!("return ({unit})"))
            // A tick at zero computed as lo + k step is a rounding error
            // away from it: print it as 0.
            .y_label_formatter(&|y| {
                let y = if y.abs() < 1e-9 * (hi - lo) { 0.0 } else { *y };
                format_quantity(y, dimension)
            })
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(training.iter().enumerate().map(|(i, e)| {
                Circle::new((i as f64 + 0.5, e.total_reward), 2, BLUE.mix(0.35).filled())
            }))
            .map_err(plot_error)?
            .label("training episode")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.mix(0.5).filled()));
        // An update's episodes are its agents' (several per run with
        // `each`); the points are runs.
        let agents = training.first().map_or(1, |e| e.agents().count()).max(1);
        let mut mean = Vec::new();
        let mut start = 0usize;
        for u in &r.curve {
            let runs = u.episodes / agents;
            mean.push((start as f64 + runs as f64 / 2.0, u.mean_return));
            start += runs;
        }
        chart
            .draw_series(LineSeries::new(mean, BLUE.stroke_width(2)))
            .map_err(plot_error)?
            .label("batch mean")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        for (k, e) in r.evaluation.iter().enumerate() {
            let colour = LINES[k % LINES.len()];
            chart
                .draw_series(LineSeries::new(
                    [(0.0, e.mean), (n, e.mean)],
                    colour.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(format!("{} (evaluation)", e.controller))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(plot_error)?;
        area.present().map_err(plot_error)?;
    }
    c.png()
}

/// A kymograph of one episode's actions: output index across, time down
/// (s, from the control steps and the time step `dt`), the action's value
/// as grey (0 white, 1 black, clamped), with a colour bar.
pub fn kymograph(row: &EpisodeRow, dt: f64, title: &str) -> std::io::Result<Vec<u8>> {
    let mut c = Canvas::new(560, 640);
    {
        let area = c.area();
        let (plot, bar) = area.split_horizontally(470);
        let e = &row.episode;
        let outputs = e.action_size.max(1);
        let times: Vec<f64> = e.steps.iter().map(|&s| s as f64 * dt).collect();
        let end = row.steps as f64 * dt;
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5..outputs as f64 - 0.5, end..0.0)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("output (segment)")
            .y_desc("time (s)")
            .x_labels(outputs.min(20))
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        let grey = |a: f64| {
            let v = (255.0 * (1.0 - a.clamp(0.0, 1.0))).round() as u8;
            RGBColor(v, v, v)
        };
        for (k, &t0) in times.iter().enumerate() {
            let t1 = times.get(k + 1).copied().unwrap_or(end);
            chart
                .draw_series((0..outputs).map(|j| {
                    Rectangle::new(
                        [(j as f64 - 0.5, t0), (j as f64 + 0.5, t1)],
                        grey(e.action(k)[j]).filled(),
                    )
                }))
                .map_err(plot_error)?;
        }
        let mut legend = ChartBuilder::on(&bar)
            .margin_top(44)
            .margin_bottom(52)
            .margin_right(30)
            .y_label_area_size(30)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(plot_error)?;
        legend
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(3)
            .y_desc("action")
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(plot_error)?;
        legend
            .draw_series((0..50).map(|k| {
                let a = k as f64 / 50.0;
                Rectangle::new([(0.0, a), (1.0, a + 0.02)], grey(a).filled())
            }))
            .map_err(plot_error)?;
        area.present().map_err(plot_error)?;
    }
    c.png()
}
