//! The training loss after each epoch, on a log scale, with the epochs at
//! which a stage of streamed training took in more runs.

use plotters::prelude::*;

use super::{plot_error, Canvas};
use crate::neural::Stage;

/// Draw the loss history; `stages` mark where new runs came in.
pub fn draw(history: &[f64], stages: &[Stage]) -> std::io::Result<Vec<u8>> {
    let mut c = Canvas::new(720, 420);
    {
        let area = c.area();
        let good: Vec<f64> = history
            .iter()
            .copied()
            .filter(|x| *x > 0.0 && x.is_finite())
            .collect();
        let lo = good.iter().copied().fold(f64::INFINITY, f64::min).min(1.0);
        let hi = good.iter().copied().fold(0.0, f64::max).max(lo * 10.0);
        let n = history.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&area)
            .caption("training loss", ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..n, (lo * 0.8..hi * 1.2).log_scale())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("epoch")
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_desc("loss (log scale)")
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        let mut at = 0usize;
        for s in stages.iter().take(stages.len().saturating_sub(1)) {
            at += s.epochs;
            chart
                .draw_series(LineSeries::new(
                    [(at as f64, lo * 0.8), (at as f64, hi * 1.2)],
                    BLACK.mix(0.3),
                ))
                .map_err(plot_error)?;
        }
        chart
            .draw_series(LineSeries::new(
                history
                    .iter()
                    .enumerate()
                    .filter(|(_, y)| **y > 0.0 && y.is_finite())
                    .map(|(i, &y)| (i as f64 + 1.0, y)),
                BLUE.stroke_width(2),
            ))
            .map_err(plot_error)?;
        area.present().map_err(plot_error)?;
    }
    c.png()
}

/// The loss history as CSV: epoch (from 1) and loss.
pub fn csv(history: &[f64]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("epoch,loss\n");
    for (i, l) in history.iter().enumerate() {
        let _ = writeln!(s, "{},{l:e}", i + 1);
    }
    s
}
