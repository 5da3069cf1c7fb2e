//! Plots of the task level, in the style of [`report::plots`](crate::report::plots): the
//! planning time distribution and the success rate of each planner configuration.

use super::report::{median, ConfigSummary};
use super::task::TaskRun;
use crate::report::plots::{styled, write_figure, Drawn, Figure, FONT};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use tetherplan::error::Result;

/// Writes the planning time of every run, one column of points per configuration (spread
/// sideways so that they do not hide each other; certified runs blue, others red) with each
/// column's median as a black bar, to `path` (`.png` or `.svg`).
pub fn time_plot(runs: &[TaskRun], summaries: &[ConfigSummary], path: &Path) -> Result<()> {
    write_figure(&TimeFigure { runs, summaries }, (1100, 550), path)
}

/// Writes the success rate of each configuration as bars, to `path` (`.png` or `.svg`).
pub fn success_plot(summaries: &[ConfigSummary], path: &Path) -> Result<()> {
    write_figure(&SuccessFigure { summaries }, (1100, 550), path)
}

/// The label of column `x` (a configuration's index) on a categorical axis.
fn column_label(summaries: &[ConfigSummary], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() > 1e-3 || i < 0.0 {
        return String::new();
    }
    summaries
        .get(i as usize)
        .map_or(String::new(), |s| s.config.clone())
}

/// A chart on `f64` axes.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart with one labelled column per configuration and y from 0 to `y_max`.
fn column_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    caption: &str,
    summaries: &[ConfigSummary],
    y_max: f64,
    y_desc: &str,
) -> std::result::Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let columns = summaries.len().max(1);
    let mut chart = ChartBuilder::on(root)
        .caption(caption, (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..(columns as f64 - 0.5), 0.0..y_max)?;
    let label = |x: &f64| column_label(summaries, *x);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(columns + 1)
        .x_label_formatter(&label)
        .y_desc(y_desc)
        .label_style((FONT, 15))
        .draw()?;
    Ok(chart)
}

struct TimeFigure<'a> {
    runs: &'a [TaskRun],
    summaries: &'a [ConfigSummary],
}

impl Figure for TimeFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let y_max = self
            .runs
            .iter()
            .map(|r| r.planning_time_s)
            .filter(|t| t.is_finite())
            .fold(1e-3, f64::max)
            * 1.1;
        let mut chart = column_chart(
            root,
            "planning time of each run (task level, regrasp planner)",
            self.summaries,
            y_max,
            "planning time (s)",
        )?;
        for (i, summary) in self.summaries.iter().enumerate() {
            let mine: Vec<&TaskRun> = self
                .runs
                .iter()
                .filter(|r| r.config == summary.config)
                .collect();
            let n = mine.len().max(1) as f64;
            let points = mine.iter().enumerate().map(|(k, r)| {
                // Spread evenly over ±0.3 of the column, in run order.
                let dx = if n > 1.0 {
                    0.6 * k as f64 / (n - 1.0) - 0.3
                } else {
                    0.0
                };
                let colour = if r.success() { BLUE } else { RED };
                Circle::new(
                    (i as f64 + dx, r.planning_time_s),
                    4,
                    colour.mix(0.7).filled(),
                )
            });
            chart.draw_series(points)?;
            let times: Vec<f64> = mine.iter().map(|r| r.planning_time_s).collect();
            if let Some(m) = median(&times) {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(i as f64 - 0.35, m), (i as f64 + 0.35, m)],
                    BLACK.stroke_width(3),
                )))?;
            }
        }
        Ok(())
    }
}

struct SuccessFigure<'a> {
    summaries: &'a [ConfigSummary],
}

impl Figure for SuccessFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let mut chart = column_chart(
            root,
            "success rate of each planner configuration (certified plans)",
            self.summaries,
            110.0,
            "success (%)",
        )?;
        for (i, s) in self.summaries.iter().enumerate() {
            let x = i as f64;
            let rate = 100.0 * s.success_rate;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.35, 0.0), (x + 0.35, rate)],
                RGBColor(120, 170, 220).filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                format!("{rate:.0}% ({}/{})", s.successes, s.runs),
                (x, rate + 2.0),
                styled(15, Pos::new(HPos::Center, VPos::Bottom)),
            )))?;
        }
        Ok(())
    }
}
