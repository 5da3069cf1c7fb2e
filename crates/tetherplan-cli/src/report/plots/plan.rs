//! The plots of a plan: θ over time (of one plan, or of a constrained and an unconstrained
//! plan of one task), and the cable-induced joint torques.

use super::figure::{styled, write_figure, Drawn, Figure, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use tetherplan::error::Result;
use tetherplan::plan::{Plan, Segment, ToolState};

/// Segment boundaries: light grey vertical lines.
const BOUNDARY: RGBColor = RGBColor(200, 200, 200);

/// Writes θ (degrees) over the plan's time, the threshold `threshold_deg` as a horizontal red
/// line and the segment boundaries as light vertical lines, to `path` (`.png` or `.svg`).
pub fn theta_plot(plan: &Plan, threshold_deg: f64, path: &Path) -> Result<()> {
    write_figure(
        &ThetaFigure {
            plans: vec![plan],
            threshold_deg,
        },
        (1000, 500),
        path,
    )
}

/// As [`theta_plot`], with the θ of two plans of one task on the same axes: the
/// `constrained` plan's (blue, with its segment boundaries) and the `unconstrained` one's
/// (orange).
pub fn theta_comparison_plot(
    constrained: &Plan,
    unconstrained: &Plan,
    threshold_deg: f64,
    path: &Path,
) -> Result<()> {
    write_figure(
        &ThetaFigure {
            plans: vec![constrained, unconstrained],
            threshold_deg,
        },
        (1000, 500),
        path,
    )
}

/// Writes the cable-induced joint torques |τ| of each arm in `arms` while it holds the tool,
/// one line per joint, the `constrained` plan's panel beside the `unconstrained` one's on the
/// same scales, to `path` (`.png` or `.svg`).
pub fn torque_plot(
    constrained: &Plan,
    unconstrained: &Plan,
    arms: &[&str],
    path: &Path,
) -> Result<()> {
    write_figure(
        &TorqueFigure {
            plans: [constrained, unconstrained],
            arms,
        },
        (1400, 550),
        path,
    )
}

fn mode_name(plan: &Plan) -> &'static str {
    if plan.constrained {
        "constrained"
    } else {
        "unconstrained"
    }
}

/// Times at which a segment after the first starts.
fn boundaries(plan: &Plan) -> impl Iterator<Item = (usize, f64)> + '_ {
    plan.segments
        .iter()
        .enumerate()
        .skip(1)
        .filter_map(|(i, s)| s.times.first().map(|&t| (i, t)))
}

struct ThetaFigure<'a> {
    /// One plan, or a constrained and an unconstrained plan of one task.
    plans: Vec<&'a Plan>,
    threshold_deg: f64,
}

/// The colours of [`ThetaFigure`]'s plans, in order.
const THETA_COLOURS: [RGBColor; 2] = [BLUE, RGBColor(230, 120, 0)];

impl Figure for ThetaFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let threshold = self.threshold_deg;
        let described: Vec<String> = self
            .plans
            .iter()
            .map(|p| format!("{} plan, max θ {:.1}°", mode_name(p), p.max_theta_deg()))
            .collect();
        let title = format!(
            "θ over time: {} while the tool moved, threshold {:.0}°",
            described.join("; "),
            threshold
        );
        let series: Vec<Vec<(f64, f64)>> = self
            .plans
            .iter()
            .map(|plan| {
                plan.segments
                    .iter()
                    .flat_map(|s| s.times.iter().copied().zip(s.theta_deg.iter().copied()))
                    .filter(|(t, theta)| t.is_finite() && theta.is_finite())
                    .collect()
            })
            .collect();
        let t_end = self.plans.iter().map(|p| p.duration()).fold(1e-3, f64::max);
        let y_max = series
            .iter()
            .flatten()
            .map(|p| p.1)
            .fold(threshold, f64::max)
            .max(1.0)
            * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, 0.0..y_max)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("time (s)")
            .y_desc("θ (°)")
            .label_style((FONT, 15))
            .draw()?;
        if let Some(first) = self.plans.first() {
            for (index, t) in boundaries(first) {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(t, 0.0), (t, y_max)],
                    BOUNDARY,
                )))?;
                chart.draw_series(std::iter::once(Text::new(
                    format!("{index}"),
                    (t, y_max),
                    (FONT, 13).into_font().color(&BLACK.mix(0.5)),
                )))?;
            }
        }
        let red = RED.stroke_width(2);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, threshold), (t_end, threshold)],
                red,
            )))?
            .label(format!("threshold {threshold:.0}°"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red));
        let single = self.plans.len() == 1;
        for ((plan, points), colour) in self.plans.iter().zip(series).zip(THETA_COLOURS) {
            let style = colour.stroke_width(2);
            let label = if single {
                "θ".to_string()
            } else {
                format!("θ, {}", mode_name(plan))
            };
            chart
                .draw_series(LineSeries::new(points, style))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .label_font((FONT, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
    }
}

struct TorqueFigure<'a> {
    plans: [&'a Plan; 2],
    arms: &'a [&'a str],
}

impl TorqueFigure<'_> {
    /// The segments of `plan` in which `arm` holds the tool.
    fn held<'p>(plan: &'p Plan, arm: &'p str) -> impl Iterator<Item = &'p Segment> + 'p {
        plan.segments.iter().filter(
            move |s| matches!(&s.tool, ToolState::Held { arm: holder, .. } if holder == arm),
        )
    }
}

impl Figure for TorqueFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let root = root.titled(
            "cable-induced joint torques |τ| of the arm holding the tool",
            (FONT, 22),
        )?;
        let mut y_max: f64 = 0.0;
        for plan in self.plans {
            for arm in self.arms {
                for segment in Self::held(plan, arm) {
                    let peak = segment.torques.iter().flatten().map(|t| t.abs());
                    y_max = peak.filter(|t| t.is_finite()).fold(y_max, f64::max);
                }
            }
        }
        let y_max = (y_max * 1.1).max(1e-3);
        let t_end = self.plans.iter().map(|p| p.duration()).fold(1e-3, f64::max);
        for (panel, plan) in root.split_evenly((1, 2)).iter().zip(self.plans) {
            let mut chart = ChartBuilder::on(panel)
                .caption(mode_name(plan), (FONT, 18))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(0.0..t_end, 0.0..y_max)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("time (s)")
                .y_desc("|τ| (N·m)")
                .label_style((FONT, 14))
                .draw()?;
            for (_, t) in boundaries(plan) {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(t, 0.0), (t, y_max)],
                    BOUNDARY,
                )))?;
            }
            let mut any = false;
            for (a, arm) in self.arms.iter().enumerate() {
                let joints = Self::held(plan, arm)
                    .flat_map(|s| s.torques.iter().map(Vec::len))
                    .max()
                    .unwrap_or(0);
                for joint in 0..joints {
                    let colour = Palette99::pick(a * joints + joint).stroke_width(2);
                    for (k, segment) in Self::held(plan, arm).enumerate() {
                        let line = segment
                            .times
                            .iter()
                            .zip(&segment.torques)
                            .filter_map(|(&t, tau)| tau.get(joint).map(|v| (t, v.abs())));
                        let series = chart.draw_series(LineSeries::new(line, colour))?;
                        if k == 0 {
                            series.label(format!("{arm} joint {}", joint + 1)).legend(
                                move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour),
                            );
                        }
                        any = true;
                    }
                }
            }
            if any {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font((FONT, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()?;
            } else {
                chart.draw_series(std::iter::once(Text::new(
                    "none of these arms holds the tool",
                    (t_end / 2.0, y_max / 2.0),
                    styled(16, Pos::new(HPos::Center, VPos::Center)),
                )))?;
            }
        }
        Ok(())
    }
}
